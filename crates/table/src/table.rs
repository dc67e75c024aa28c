//! The table itself: the rapier world, the steppers, the stall rule, grasping and stepping in
//! emulated time.

use rapier2d::prelude::*;

use crate::geometry::Obb;
use crate::scenario::{MAX_OPENING_IN, Scenario, ScenarioError};
use crate::sensors::{
    self, CONTACT_EPS_IN, ContactSensorSpec, LIMIT_JAW_SHUT, LIMIT_JAW_WIDE, LIMIT_X_MINUS,
    LIMIT_X_PLUS, LIMIT_Y_MINUS, LIMIT_Y_PLUS, PRESSURE_CHANNELS, PRESSURE_SENSOR_LEN_IN,
    PressureFilter, Sensors,
};
use crate::truth::{BlockTruth, JawsTruth, LostPulses, Truth};
use crate::units::{G_IN_PER_S2, PULSES_PER_INCH, STEP_NS, STEP_S};

/// A stepper motor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Motor {
    /// Moves the carriage along x (east is positive).
    X,
    /// Moves the carriage along y (north is positive).
    Y,
    /// Opens (positive) and closes (negative) the jaws.
    Jaw,
}

/// Which way a pulse turns a motor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Direction {
    /// +x, +y, or opening the jaws.
    Positive,
    /// −x, −y, or closing the jaws.
    Negative,
}

/// Why a pulse was lost (the motor stalled and its count did not change).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Stall {
    /// At the end of the motor's travel (its limit switch is closed).
    Limit,
    /// A finger (or a held or pushed block) would enter a wall.
    Wall,
    /// A pushed block would leave the table.
    Edge,
    /// Blocks in the way cannot move (jammed against each other or the jaws).
    Block,
    /// The jaws already squeeze their block as hard as the jaw motor can.
    Squeeze,
}

/// What one pulse did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum PulseOutcome {
    /// The motor stepped: its count changed by one.
    Moved,
    /// The motor stalled: the pulse is lost (and counted in [`Truth::lost_pulses`]).
    Lost(Stall),
}

/// Carriage and jaw slew per physics step, pulses: 0.25 pulse/ms = 2.5 in/s, a little faster
/// than the 200 pulses/s the motors accept, so the mechanism keeps up with any legal pulse rate
/// and a pulse's 0.01 in is covered in 4 ms rather than in one jump.
pub const SLEW_PULSES_PER_STEP: f64 = 0.25;
/// The grip spring: grams-force of squeeze per pulse the jaw command has closed past the
/// block's faces (finger pads and jaw drive in series; see `docs/table.md`).
pub const GRIP_GF_PER_PULSE: f64 = 100.0;
/// The furthest the jaw command can close past a held block's faces before the jaw motor
/// stalls, pulses (2000 gf of squeeze).
pub const MAX_OVERSHOOT_PULSES: f64 = 20.0;
/// rapier's `length_unit`: 0.2 in, which makes its allowed penetration 0.001 in and its
/// speculative margin 0.004 in: contact tolerances in thousandths of an inch.
pub const LENGTH_UNIT_IN: f32 = 0.2;
/// A pulse is refused if it would push something more than this (inches) further into a wall,
/// block or table edge than it already is.
pub const STALL_TOLERANCE_IN: f64 = 0.001;
/// Below this speed (in/s) a block always counts as stopped (frictionless blocks included).
const REST_SPEED: f32 = 1e-3;
/// Kinematic bodies further than this (inches) from every block move without a physics step.
const NEAR_MARGIN_IN: f64 = 0.05;
/// A step that leaves any free block overlapping anything by more than this (inches), and
/// deeper than before the step, is undone (see `roll_back`).
const OVERLAP_LIMIT_IN: f64 = 0.003;

const WALL_GROUP: Group = Group::GROUP_1;
const BLOCK_GROUP: Group = Group::GROUP_2;
const FINGER_GROUP: Group = Group::GROUP_3;

struct Block {
    name: String,
    body: RigidBodyHandle,
    collider: ColliderHandle,
    half: [f64; 2],
    friction: f64,
}

#[derive(Debug, Clone, Copy)]
struct Grip {
    block: usize,
    /// Block centre minus carriage centre, inches (x is 0: the block is centred on grasp).
    offset_y: f64,
    /// The block's extent along x, pulses: the opening at which both fingers touch it.
    width: f64,
    /// The block's rotation while held: its angle on grasp squared to a quarter turn.
    angle: f64,
}

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Finger(usize),
    Held(usize),
    Pushed(usize),
}

#[derive(Clone, Copy)]
struct Mover {
    old: Obb,
    new: Obb,
    kind: Kind,
    /// The motion that started the chain (inches): a pushed block is also tried moved by
    /// this much, because friction and rotation can carry it along the motion as well as
    /// along the contact normal.
    drive: [f64; 2],
    /// Which fingers this motion started from (bit 0 west, bit 1 east).
    origin: u8,
}

enum Plan {
    Go,
    Grasp(usize),
    Stop(Stall),
}

/// The plotting table: walls, blocks, the jaws and their sensors, advanced in emulated time.
pub struct Table {
    world: PhysicsWorld,
    walls: Vec<(String, Obb)>,
    edges: Vec<Obb>,
    blocks: Vec<Block>,
    fingers: [RigidBodyHandle; 2],
    finger_colliders: [ColliderHandle; 2],
    finger_size: [f64; 2],
    travel: [i32; 3],
    cmd: [i32; 3],
    phys: [f64; 3],
    grip: Option<Grip>,
    lost: [u64; 3],
    layout: Vec<ContactSensorSpec>,
    contacts: u16,
    contact_counts: Vec<u64>,
    filter: PressureFilter,
    raw_pressure: [f32; PRESSURE_CHANNELS],
    kinematic_poses: [Obb; 3],
    blocks_moving: bool,
    rolled_back: u64,
    time_ns: u64,
    steps: u64,
    physics_steps: u64,
}

impl std::fmt::Debug for Table {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Table")
            .field("time_ns", &self.time_ns)
            .field("cmd", &self.cmd)
            .finish_non_exhaustive()
    }
}

fn approach(from: f64, to: f64, step: f64) -> f64 {
    if (to - from).abs() <= step {
        to
    } else if to > from {
        from + step
    } else {
        from - step
    }
}

impl Table {
    /// Builds the world for a scenario (checking it again: a `Scenario` may have been edited).
    pub fn new(scenario: &Scenario) -> Result<Table, ScenarioError> {
        scenario.validate()?;
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::ZERO;
        world.integration_parameters.dt = STEP_S as f32;
        world.integration_parameters.length_unit = LENGTH_UNIT_IN;

        let groups_wall = InteractionGroups::new(WALL_GROUP, BLOCK_GROUP, InteractionTestMode::And);
        let add_fixed = |world: &mut PhysicsWorld, o: &Obb| {
            let body = world.insert_body(
                RigidBodyBuilder::fixed().translation(Vector::new(o.c[0] as f32, o.c[1] as f32)),
            );
            world.insert_collider(
                ColliderBuilder::cuboid(o.half[0] as f32, o.half[1] as f32)
                    .collision_groups(groups_wall)
                    .friction(0.3),
                Some(body),
            );
        };
        let mut walls = Vec::new();
        for w in &scenario.walls {
            let o = Obb::from_rect(w.min, w.max);
            add_fixed(&mut world, &o);
            walls.push((w.name.clone(), o));
        }
        let [tw, th] = scenario.table_size;
        let edges = vec![
            Obb::from_rect([-1.0, -1.0], [0.0, th + 1.0]),
            Obb::from_rect([tw, -1.0], [tw + 1.0, th + 1.0]),
            Obb::from_rect([-1.0, -1.0], [tw + 1.0, 0.0]),
            Obb::from_rect([-1.0, th], [tw + 1.0, th + 1.0]),
        ];
        for e in &edges {
            add_fixed(&mut world, e);
        }

        let mut blocks = Vec::new();
        for b in &scenario.blocks {
            let body = world.insert_body(
                RigidBodyBuilder::dynamic()
                    .translation(Vector::new(b.centre[0] as f32, b.centre[1] as f32))
                    .can_sleep(true),
            );
            let density = b.mass_g / (b.size[0] * b.size[1]);
            let collider = world.insert_collider(
                ColliderBuilder::cuboid((b.size[0] / 2.0) as f32, (b.size[1] / 2.0) as f32)
                    .density(density as f32)
                    .friction(0.3)
                    .restitution(0.0)
                    .collision_groups(InteractionGroups::new(
                        BLOCK_GROUP,
                        WALL_GROUP | BLOCK_GROUP | FINGER_GROUP,
                        InteractionTestMode::And,
                    )),
                Some(body),
            );
            blocks.push(Block {
                name: b.name.clone(),
                body,
                collider,
                half: [b.size[0] / 2.0, b.size[1] / 2.0],
                friction: b.friction,
            });
        }

        let finger_size = scenario.options.finger_size;
        let mut fingers = Vec::new();
        let mut finger_colliders = Vec::new();
        for _ in 0..2 {
            let body = world.insert_body(RigidBodyBuilder::kinematic_position_based());
            let c = world.insert_collider(
                ColliderBuilder::cuboid(
                    (finger_size[0] / 2.0) as f32,
                    (finger_size[1] / 2.0) as f32,
                )
                .friction(0.0)
                // Frictionless fingers: a finger sliding along a block must not drag it (into
                // a wall, say); holding is kinematic, so the grip needs no friction.
                .friction_combine_rule(CoefficientCombineRule::Min)
                .collision_groups(InteractionGroups::new(
                    FINGER_GROUP,
                    BLOCK_GROUP,
                    InteractionTestMode::And,
                )),
                Some(body),
            );
            fingers.push(body);
            finger_colliders.push(c);
        }
        let j = scenario.jaws;
        let cmd = [j.x_pulses, j.y_pulses, j.opening_pulses];
        let layout = sensors::contact_layout(finger_size, scenario.options.corner_sensors);
        let mut table = Table {
            world,
            walls,
            edges,
            blocks,
            fingers: [fingers[0], fingers[1]],
            finger_colliders: [finger_colliders[0], finger_colliders[1]],
            finger_size,
            travel: [
                (tw * PULSES_PER_INCH).round() as i32,
                (th * PULSES_PER_INCH).round() as i32,
                (MAX_OPENING_IN * PULSES_PER_INCH).round() as i32,
            ],
            cmd,
            phys: cmd.map(f64::from),
            grip: None,
            lost: [0; 3],
            contact_counts: vec![0; layout.len()],
            layout,
            contacts: 0,
            filter: PressureFilter::default(),
            raw_pressure: [0.0; PRESSURE_CHANNELS],
            kinematic_poses: [Obb::axis([0.0; 2], [0.0; 2]); 3],
            blocks_moving: false,
            rolled_back: 0,
            time_ns: 0,
            steps: 0,
            physics_steps: 0,
        };
        let poses = table.finger_obbs(table.phys, None);
        for (f, o) in poses.iter().enumerate() {
            table.world.bodies[table.fingers[f]].set_position(o.pose(), false);
        }
        table.kinematic_poses = [poses[0], poses[1], poses[0]];
        table.contacts = table.compute_contacts(&poses);
        Ok(table)
    }

    // ----- geometry of the jaws -----

    /// The fingers' rectangles for carriage/opening `p` (pulses) and an optional grip.
    fn finger_obbs(&self, p: [f64; 3], grip: Option<&Grip>) -> [Obb; 2] {
        let cx = p[0] / PULSES_PER_INCH;
        let cy = p[1] / PULSES_PER_INCH;
        let open = grip.map_or(p[2], |g| g.width) / PULSES_PER_INCH;
        let half = [self.finger_size[0] / 2.0, self.finger_size[1] / 2.0];
        [
            Obb::axis([cx - open / 2.0 - half[0], cy], half),
            Obb::axis([cx + open / 2.0 + half[0], cy], half),
        ]
    }

    fn held_obb(&self, p: [f64; 3], g: &Grip) -> Obb {
        Obb {
            c: [p[0] / PULSES_PER_INCH, p[1] / PULSES_PER_INCH + g.offset_y],
            half: self.blocks[g.block].half,
            angle: g.angle,
        }
    }

    /// Block `b`'s rotation squared to the nearest quarter turn, and its world half extents
    /// at that rotation.
    fn block_squared(&self, b: usize) -> (f64, [f64; 2]) {
        let half = self.blocks[b].half;
        let quarter = (self.block_angle(b) / std::f64::consts::FRAC_PI_2).round();
        let angle = quarter * std::f64::consts::FRAC_PI_2;
        let swapped = (quarter as i64).rem_euclid(2) == 1;
        (angle, if swapped { [half[1], half[0]] } else { half })
    }

    fn block_angle(&self, b: usize) -> f64 {
        f64::from(self.world.bodies[self.blocks[b].body].rotation().angle())
    }

    fn block_obb(&self, b: usize) -> Obb {
        let body = &self.world.bodies[self.blocks[b].body];
        let t = body.translation();
        Obb {
            c: [f64::from(t.x), f64::from(t.y)],
            half: self.blocks[b].half,
            angle: f64::from(body.rotation().angle()),
        }
    }

    // ----- pulses -----

    /// Sends one pulse to a motor. The motor steps unless that would drive something through a
    /// wall, a jammed block, the table edge, past the end of travel, or squeeze harder than the
    /// jaw motor can; then the pulse is lost and counted.
    pub fn pulse(&mut self, motor: Motor, direction: Direction) -> PulseOutcome {
        let axis = match motor {
            Motor::X => 0,
            Motor::Y => 1,
            Motor::Jaw => 2,
        };
        let delta = match direction {
            Direction::Positive => 1,
            Direction::Negative => -1,
        };
        let outcome = self.try_pulse(axis, delta);
        if let PulseOutcome::Lost(_) = outcome {
            self.lost[axis] += 1;
        }
        outcome
    }

    fn try_pulse(&mut self, axis: usize, delta: i32) -> PulseOutcome {
        let mut new_cmd = self.cmd;
        new_cmd[axis] += delta;
        if !(0..=self.travel[axis]).contains(&new_cmd[axis]) {
            return PulseOutcome::Lost(Stall::Limit);
        }
        let mut grip_after = self.grip;
        if axis == 2
            && let Some(g) = self.grip
        {
            if delta < 0 {
                if g.width - f64::from(new_cmd[2]) > MAX_OVERSHOOT_PULSES + 1e-9 {
                    return PulseOutcome::Lost(Stall::Squeeze);
                }
                self.cmd = new_cmd;
                return PulseOutcome::Moved;
            }
            if f64::from(new_cmd[2]) < g.width {
                self.cmd = new_cmd;
                return PulseOutcome::Moved;
            }
            grip_after = None;
        }
        let closing = axis == 2 && delta < 0 && self.grip.is_none();
        match self.plan(self.cmd, new_cmd, grip_after, closing) {
            Plan::Stop(s) => PulseOutcome::Lost(s),
            Plan::Go => {
                if self.grip.is_some() && grip_after.is_none() {
                    self.release();
                }
                self.cmd = new_cmd;
                PulseOutcome::Moved
            }
            Plan::Grasp(b) => match self.grasp(b, new_cmd) {
                Ok(()) => {
                    self.cmd = new_cmd;
                    PulseOutcome::Moved
                }
                Err(s) => PulseOutcome::Lost(s),
            },
        }
    }

    fn movers(&self, old: [i32; 3], new: [i32; 3], grip_after: Option<Grip>) -> Vec<Mover> {
        let o = old.map(f64::from);
        let n = new.map(f64::from);
        let fo = self.finger_obbs(o, self.grip.as_ref());
        let fnew = self.finger_obbs(n, grip_after.as_ref());
        let mut v = Vec::new();
        for f in 0..2 {
            if fo[f] != fnew[f] {
                v.push(Mover {
                    old: fo[f],
                    new: fnew[f],
                    kind: Kind::Finger(f),
                    drive: [fnew[f].c[0] - fo[f].c[0], fnew[f].c[1] - fo[f].c[1]],
                    origin: 1 << f,
                });
            }
        }
        if let (Some(g), Some(_)) = (self.grip, grip_after) {
            let (ho, hn) = (self.held_obb(o, &g), self.held_obb(n, &g));
            if ho != hn {
                v.push(Mover {
                    old: ho,
                    new: hn,
                    kind: Kind::Held(g.block),
                    drive: [hn.c[0] - ho.c[0], hn.c[1] - ho.c[1]],
                    origin: 3,
                });
            }
        }
        v
    }

    /// The stall rule: follow the motion through everything it would push, and refuse it if
    /// any pushed thing would go further into a wall, the table edge, or a jam.
    fn plan(&self, old: [i32; 3], new: [i32; 3], grip_after: Option<Grip>, closing: bool) -> Plan {
        let fingers_new = self.finger_obbs(new.map(f64::from), grip_after.as_ref());
        let held = grip_after.map(|g| g.block);
        let mut movers = self.movers(old, new, grip_after);
        let n = self.blocks.len();
        let actual: Vec<Obb> = (0..n).map(|b| self.block_obb(b)).collect();
        let mut displaced: Vec<Option<Obb>> = vec![None; n];
        let mut touched: Vec<u8> = vec![0; n];
        let mut squeezed: Option<usize> = None;
        let deeper = |m: &Mover, other: &Obb| -> Option<(f64, [f64; 2])> {
            let (dn, normal) = m.new.contact(other)?;
            if dn >= -STALL_TOLERANCE_IN {
                return None;
            }
            let d_old = m.old.signed_distance(other);
            (dn < d_old - 1e-6).then_some((dn, normal))
        };
        let mut i = 0;
        while i < movers.len() {
            let m = movers[i];
            i += 1;
            if self.walls.iter().any(|(_, w)| deeper(&m, w).is_some()) {
                return Plan::Stop(Stall::Wall);
            }
            if !matches!(m.kind, Kind::Finger(_))
                && self.edges.iter().any(|e| deeper(&m, e).is_some())
            {
                return Plan::Stop(Stall::Edge);
            }
            for b in 0..n {
                if Some(b) == held || m.kind == Kind::Pushed(b) {
                    continue;
                }
                let Some((dist, normal)) = deeper(&m, &displaced[b].unwrap_or(actual[b])) else {
                    continue;
                };
                if displaced[b].is_some() {
                    if closing && (touched[b] | m.origin) == 3 {
                        touched[b] = 3;
                        squeezed = Some(b);
                        continue;
                    }
                    return Plan::Stop(Stall::Block);
                }
                let push = [normal[0] * -dist, normal[1] * -dist];
                let moved = actual[b].translated(push);
                displaced[b] = Some(moved);
                touched[b] |= m.origin;
                movers.push(Mover {
                    old: actual[b],
                    new: moved,
                    kind: Kind::Pushed(b),
                    drive: m.drive,
                    origin: m.origin,
                });
            }
            if let Kind::Pushed(b) = m.kind {
                for (f, finger) in fingers_new.iter().enumerate() {
                    if m.origin & (1 << f) != 0 {
                        continue;
                    }
                    if m.new.signed_distance(finger) < -STALL_TOLERANCE_IN {
                        if closing {
                            touched[b] = 3;
                            squeezed = Some(b);
                        } else {
                            return Plan::Stop(Stall::Block);
                        }
                    }
                }
            }
        }
        match squeezed {
            Some(b) => Plan::Grasp(b),
            None => Plan::Go,
        }
    }

    /// Takes hold of block `b`: square it to the fingers, centre it between them, make it
    /// kinematic so it rides with the carriage.
    fn grasp(&mut self, b: usize, new_cmd: [i32; 3]) -> Result<(), Stall> {
        let (angle, half) = self.block_squared(b);
        let width = 2.0 * half[0] * PULSES_PER_INCH;
        // Squared up, the block must fit the opening the fingers had before this pulse: a
        // block caught askew, or across the fingers' ends, jams the jaws instead.
        if width > f64::from(self.cmd[2]) + 1.0 {
            return Err(Stall::Block);
        }
        if width - f64::from(new_cmd[2]) > MAX_OVERSHOOT_PULSES {
            return Err(Stall::Squeeze);
        }
        let cur = self.block_obb(b);
        let cx = f64::from(new_cmd[0]) / PULSES_PER_INCH;
        let placed = Obb {
            c: [cx, cur.c[1]],
            half: self.blocks[b].half,
            angle,
        };
        let jammed = self
            .walls
            .iter()
            .any(|(_, w)| placed.signed_distance(w) < -STALL_TOLERANCE_IN)
            || (0..self.blocks.len()).any(|o| {
                o != b && placed.signed_distance(&self.block_obb(o)) < -STALL_TOLERANCE_IN
            });
        if jammed {
            return Err(Stall::Block);
        }
        let body = &mut self.world.bodies[self.blocks[b].body];
        body.set_body_type(RigidBodyType::KinematicPositionBased, true);
        body.set_linvel(Vector::ZERO, false);
        body.set_angvel(0.0, false);
        body.set_position(placed.pose(), true);
        self.grip = Some(Grip {
            block: b,
            offset_y: cur.c[1] - f64::from(new_cmd[1]) / PULSES_PER_INCH,
            width,
            angle,
        });
        self.phys[2] = width;
        Ok(())
    }

    fn release(&mut self) {
        if let Some(g) = self.grip.take() {
            let body = &mut self.world.bodies[self.blocks[g.block].body];
            body.set_body_type(RigidBodyType::Dynamic, true);
            body.set_linvel(Vector::ZERO, true);
            body.set_angvel(0.0, true);
            self.phys[2] = g.width;
        }
    }

    // ----- time -----

    /// Advances emulated time by `dt_ns`, stepping the physics in fixed 1 ms steps on an
    /// absolute grid (a step ends at every multiple of 1 ms since the start), and only while
    /// something moves: a settled table costs nothing. Returns the offset in nanoseconds from
    /// the start of this call to the end of the first step in which a contact sensor changed.
    pub fn advance(&mut self, dt_ns: u64) -> Option<u64> {
        let start = self.time_ns;
        let end = start + dt_ns;
        let mut first_change = None;
        let mut boundary = (start / STEP_NS + 1) * STEP_NS;
        while boundary <= end {
            if self.is_settled() {
                break;
            }
            let before = self.contacts;
            self.step();
            if first_change.is_none() && self.contacts != before {
                first_change = Some(boundary - start);
            }
            boundary += STEP_NS;
        }
        self.time_ns = end;
        first_change
    }

    /// True when nothing moves and no reading is still changing: advancing costs nothing.
    pub fn is_settled(&self) -> bool {
        let axes_done = self.phys[0] == f64::from(self.cmd[0])
            && self.phys[1] == f64::from(self.cmd[1])
            && (self.grip.is_some() || self.phys[2] == f64::from(self.cmd[2]));
        axes_done
            && !self.blocks_moving
            && self
                .filter
                .is_settled(self.target_pressure(&[0.0; PRESSURE_CHANNELS]))
            && self.raw_pressure == self.target_pressure(&[0.0; PRESSURE_CHANNELS])
    }

    fn step(&mut self) {
        self.steps += 1;
        let phys_before = self.phys;
        for a in 0..3 {
            self.phys[a] = approach(self.phys[a], f64::from(self.cmd[a]), SLEW_PULSES_PER_STEP);
        }
        if let Some(g) = self.grip {
            self.phys[2] = g.width;
        }
        let fingers = self.finger_obbs(self.phys, self.grip.as_ref());
        let held = self.grip.map(|g| (g.block, self.held_obb(self.phys, &g)));
        let moved = fingers[0] != self.kinematic_poses[0]
            || fingers[1] != self.kinematic_poses[1]
            || held.is_some_and(|(_, h)| h != self.kinematic_poses[2]);
        let near = |o: &Obb| {
            (0..self.blocks.len())
                .any(|b| held.map(|h| h.0) != Some(b) && o.near(&self.block_obb(b), NEAR_MARGIN_IN))
        };
        let need_physics = self.blocks_moving
            || (moved
                && (near(&fingers[0]) || near(&fingers[1]) || held.is_some_and(|(_, h)| near(&h))));
        let mut push = [0.0f32; PRESSURE_CHANNELS];
        if need_physics {
            self.physics_steps += 1;
            let saved: Vec<(Pose, Vector, f32)> = self
                .blocks
                .iter()
                .map(|b| {
                    let body = &self.world.bodies[b.body];
                    (*body.position(), body.linvel(), body.angvel())
                })
                .collect();
            let was = [self.kinematic_poses[0], self.kinematic_poses[1]];
            let before = self.overlaps(&was, held.map(|h| h.0));
            // rapier may leave a sleeping block asleep for a few steps while a kinematic finger
            // moves into it; wake every block the jaws are near.
            for bi in 0..self.blocks.len() {
                if held.map(|h| h.0) != Some(bi) {
                    let o = self.block_obb(bi);
                    if fingers
                        .iter()
                        .chain(held.as_ref().map(|h| &h.1))
                        .any(|k| k.near(&o, NEAR_MARGIN_IN))
                    {
                        self.world.bodies[self.blocks[bi].body].wake_up(true);
                    }
                }
            }
            for (f, o) in fingers.iter().enumerate() {
                self.world.bodies[self.fingers[f]].set_next_kinematic_position(o.pose());
            }
            if let Some((b, h)) = held {
                self.world.bodies[self.blocks[b].body].set_next_kinematic_position(h.pose());
            }
            self.apply_table_friction();
            self.world.step();
            if Self::got_worse(&before, &self.overlaps(&fingers, held.map(|h| h.0))) {
                self.roll_back(&saved, phys_before);
                return;
            }
            self.blocks_moving = self.settle_slow_blocks();
            push = self.push_pressure(&fingers);
        } else if moved {
            for (f, o) in fingers.iter().enumerate() {
                self.world.bodies[self.fingers[f]].set_position(o.pose(), false);
            }
            if let Some((b, h)) = held {
                self.world.bodies[self.blocks[b].body].set_position(h.pose(), false);
            }
        }
        self.kinematic_poses = [fingers[0], fingers[1], held.map_or(fingers[0], |h| h.1)];
        let contacts = self.compute_contacts(&fingers);
        for (i, count) in self.contact_counts.iter_mut().enumerate() {
            if contacts & !self.contacts & (1 << i) != 0 {
                *count += 1;
            }
        }
        self.contacts = contacts;
        self.raw_pressure = self.target_pressure(&push);
        self.filter.push(self.raw_pressure);
    }

    /// Every overlap (inches) of a free block with a wall, the table edge, another block or
    /// a finger, keyed by the pair (block, other): walls are 1_000 + k, edges 2_000 + k,
    /// fingers 3_000 + f, blocks their index.
    fn overlaps(&self, fingers: &[Obb; 2], held: Option<usize>) -> Vec<((usize, usize), f64)> {
        let n = self.blocks.len();
        let obbs: Vec<Obb> = (0..n).map(|b| self.block_obb(b)).collect();
        // Only a block that rapier is moving, or that the jaws are near, can change its
        // overlaps in a step; pairs of two resting, far-off blocks are skipped.
        let active: Vec<bool> = (0..n)
            .map(|b| {
                !self.world.bodies[self.blocks[b].body].is_sleeping()
                    || fingers.iter().any(|f| f.near(&obbs[b], NEAR_MARGIN_IN))
            })
            .collect();
        let mut out = Vec::new();
        let mut see = |key: (usize, usize), a: &Obb, o: &Obb| {
            if a.near(o, 0.0) {
                let d = -a.signed_distance(o);
                if d > 0.0 {
                    out.push((key, d));
                }
            }
        };
        for (b, o) in obbs.iter().enumerate() {
            if Some(b) == held {
                continue;
            }
            for (j, other) in obbs.iter().enumerate().skip(b + 1) {
                if Some(j) != held && (active[b] || active[j]) {
                    see((b, j), o, other);
                }
            }
            if !active[b] {
                continue;
            }
            for (k, (_, w)) in self.walls.iter().enumerate() {
                see((b, 1_000 + k), o, w);
            }
            for (k, e) in self.edges.iter().enumerate() {
                see((b, 2_000 + k), o, e);
            }
            for (f, fo) in fingers.iter().enumerate() {
                see((b, 3_000 + f), o, fo);
            }
        }
        out
    }

    /// True if some pair overlaps by more than the limit and more than it did before.
    fn got_worse(before: &[((usize, usize), f64)], after: &[((usize, usize), f64)]) -> bool {
        after.iter().any(|(key, d)| {
            let was = before.iter().find(|(k, _)| k == key).map_or(0.0, |x| x.1);
            *d > OVERLAP_LIMIT_IN && *d > was + 1e-5
        })
    }

    /// The solver let something be driven into something else (a kinematic pusher wedged a
    /// block by rotation, say): undo the step and lose the pulses not yet travelled, as a
    /// stalled stepper would; the mechanism stops at the last whole pulse behind it.
    fn roll_back(&mut self, saved: &[(Pose, Vector, f32)], phys_before: [f64; 3]) {
        for (b, (pose, v, w)) in self.blocks.iter().zip(saved) {
            let body = &mut self.world.bodies[b.body];
            if body.is_dynamic() {
                body.set_position(*pose, false);
                body.set_linvel(*v * 0.0, false);
                body.set_angvel(*w * 0.0, false);
            }
        }
        for (a, &was) in phys_before.iter().enumerate() {
            if was != self.phys[a] {
                let back = if self.phys[a] > was {
                    was.floor()
                } else {
                    was.ceil()
                };
                let lost = (f64::from(self.cmd[a]) - back).abs().round() as u64;
                self.lost[a] += lost;
                self.rolled_back += lost;
                self.cmd[a] = back as i32;
                // Stop at that whole pulse at once: slewing there could be blocked too (a
                // finger wedged both ways) and the carriage would never settle.
                self.phys[a] = back;
            }
        }
        let fingers = self.finger_obbs(self.phys, self.grip.as_ref());
        for (f, o) in fingers.iter().enumerate() {
            self.world.bodies[self.fingers[f]].set_position(o.pose(), false);
        }
        if let Some(g) = self.grip {
            let h = self.held_obb(self.phys, &g);
            self.world.bodies[self.blocks[g.block].body].set_position(h.pose(), false);
            self.kinematic_poses[2] = h;
        }
        self.kinematic_poses[0] = fingers[0];
        self.kinematic_poses[1] = fingers[1];
        self.blocks_moving = false;
    }

    /// Coulomb sliding friction against the table: each step, take away up to μ·g·dt of each
    /// block's speed (and the matching spin), never reversing it.
    fn apply_table_friction(&mut self) {
        for b in &self.blocks {
            let body = &mut self.world.bodies[b.body];
            if !body.is_dynamic() || body.is_sleeping() {
                continue;
            }
            let dv = (b.friction * G_IN_PER_S2 * STEP_S) as f32;
            let v = body.linvel();
            let speed = v.length();
            let nv = if speed <= dv {
                Vector::ZERO
            } else {
                v * (1.0 - dv / speed)
            };
            // A uniformly loaded w × h rectangle spinning about its centre: friction torque
            // μ·m·g·r̄ with r̄ ≈ 0.38·√(w·h) (exact 0.383 for a square), inertia m(w²+h²)/12.
            let (w, h) = (2.0 * b.half[0], 2.0 * b.half[1]);
            let dw = (b.friction * G_IN_PER_S2 * STEP_S * 0.383 * (w * h).sqrt() * 12.0
                / (w * w + h * h)) as f32;
            let av = body.angvel();
            let nav = if av.abs() <= dw {
                0.0
            } else {
                av - av.signum() * dw
            };
            body.set_linvel(nv, false);
            body.set_angvel(nav, false);
        }
    }

    /// Stops blocks that are crawling; returns true if any block still moves.
    fn settle_slow_blocks(&mut self) -> bool {
        let mut any = false;
        for b in &self.blocks {
            let body = &mut self.world.bodies[b.body];
            if !body.is_dynamic() || body.is_sleeping() {
                continue;
            }
            // Static friction: a block the solver leaves slower than one step of sliding
            // friction takes away (μ·g·dt, at its centre or its corners) was only nudged by
            // penetration correction, which real friction would resist: it is at rest.
            let stop = ((b.friction * G_IN_PER_S2 * STEP_S) as f32).max(REST_SPEED);
            let radius = (b.half[0].hypot(b.half[1])) as f32;
            if body.linvel().length() < stop && body.angvel().abs() * radius < stop {
                if body.linvel() != Vector::ZERO || body.angvel() != 0.0 {
                    body.set_linvel(Vector::ZERO, false);
                    body.set_angvel(0.0, false);
                }
                // A block at rest away from the jaws goes to sleep now rather than after
                // rapier's timer, so later steps cost less; the jaws wake it when near.
                let t = body.translation();
                let o = Obb::axis([f64::from(t.x), f64::from(t.y)], b.half);
                let far = self.kinematic_poses[..2]
                    .iter()
                    .all(|k| !k.near(&o, 2.0 * NEAR_MARGIN_IN));
                if far {
                    body.sleep();
                }
            } else {
                any = true;
            }
        }
        any
    }

    /// Force (gf) each inner-face pressure channel feels from blocks the fingers push (not a
    /// held block, whose squeeze comes from the grip spring), from the solver's contact
    /// impulses. The solver pushes in bursts (the finger catches the block up every few steps),
    /// so these raw values only mean something averaged: the filter does that.
    fn push_pressure(&self, fingers: &[Obb; 2]) -> [f32; PRESSURE_CHANNELS] {
        let mut out = [0.0f32; PRESSURE_CHANNELS];
        let west_inner = fingers[0].c[0] + fingers[0].half[0];
        let east_inner = fingers[1].c[0] - fingers[1].half[0];
        for (bi, b) in self.blocks.iter().enumerate() {
            if self.grip.is_some_and(|g| g.block == bi) {
                continue;
            }
            let o = self.block_obb(bi);
            if o.c[0] <= west_inner || o.c[0] >= east_inner {
                continue;
            }
            for f in 0..2 {
                if !fingers[f].near(&o, 0.01) {
                    continue;
                }
                let Some(pair) = self
                    .world
                    .contact_pair(self.finger_colliders[f], b.collider)
                else {
                    continue;
                };
                let gf = f64::from(pair.total_impulse_magnitude()) / STEP_S / G_IN_PER_S2;
                let shares = self.shares(&fingers[f], &o);
                for (k, s) in shares.iter().enumerate() {
                    out[3 * f + k] += (gf * s) as f32;
                }
            }
        }
        out
    }

    /// How a finger's force on block `o` divides among its three pressure sensors: each sensor
    /// takes the fraction of the contact length (the y-overlap of finger and block) it covers.
    fn shares(&self, finger: &Obb, o: &Obb) -> [f64; 3] {
        let h = o.aabb_half();
        let lo = (o.c[1] - h[1]).max(finger.c[1] - finger.half[1]);
        let hi = (o.c[1] + h[1]).min(finger.c[1] + finger.half[1]);
        let len = hi - lo;
        let mut s = [0.0; 3];
        if len <= 1e-9 {
            return s;
        }
        for (k, y) in sensors::pressure_layout(self.finger_size[1])
            .iter()
            .enumerate()
        {
            let c = finger.c[1] + y;
            let a = (c - PRESSURE_SENSOR_LEN_IN / 2.0).max(lo);
            let b = (c + PRESSURE_SENSOR_LEN_IN / 2.0).min(hi);
            s[k] = (b - a).max(0.0) / len;
        }
        s
    }

    /// What the pressure channels should read now: the grip spring plus any pushing force.
    fn target_pressure(&self, push: &[f32; PRESSURE_CHANNELS]) -> [f32; PRESSURE_CHANNELS] {
        let mut out = *push;
        if let Some(g) = self.grip {
            let overshoot = (g.width - f64::from(self.cmd[2])).max(0.0);
            let force = GRIP_GF_PER_PULSE * overshoot;
            if force > 0.0 {
                let fingers = self.finger_obbs(self.phys, Some(&g));
                let held = self.held_obb(self.phys, &g);
                for f in 0..2 {
                    for (k, s) in self.shares(&fingers[f], &held).iter().enumerate() {
                        out[3 * f + k] += (force * s) as f32;
                    }
                }
            }
        }
        out
    }

    fn compute_contacts(&self, fingers: &[Obb; 2]) -> u16 {
        let reach = CONTACT_EPS_IN + 0.01;
        let mut near: Vec<Obb> = Vec::new();
        for f in fingers {
            for (_, w) in &self.walls {
                if f.near(w, reach) {
                    near.push(*w);
                }
            }
            for b in 0..self.blocks.len() {
                let o = self.block_obb(b);
                if f.near(&o, reach) {
                    near.push(o);
                }
            }
        }
        if near.is_empty() {
            return 0;
        }
        let mut bits = 0u16;
        for (i, s) in self.layout.iter().enumerate() {
            let f = &fingers[s.finger.index()];
            let strip = Obb::axis([f.c[0] + s.centre[0], f.c[1] + s.centre[1]], s.half);
            if near
                .iter()
                .any(|o| strip.near(o, reach) && strip.distance(o) <= CONTACT_EPS_IN)
            {
                bits |= 1 << i;
            }
        }
        bits
    }

    // ----- readings -----

    /// Everything the rig can read: contact bits, limit bits, pressures, the potentiometer.
    pub fn sensors(&self) -> Sensors {
        let mut limits = 0;
        let bits = [
            (LIMIT_X_MINUS, LIMIT_X_PLUS),
            (LIMIT_Y_MINUS, LIMIT_Y_PLUS),
            (LIMIT_JAW_SHUT, LIMIT_JAW_WIDE),
        ];
        for (a, (lo, hi)) in bits.iter().enumerate() {
            if self.cmd[a] <= 0 {
                limits |= lo;
            }
            if self.cmd[a] >= self.travel[a] {
                limits |= hi;
            }
        }
        Sensors {
            contacts: self.contacts,
            limits,
            pressure_gf: self.filter.output(),
            opening_in: (self.physical_opening() / PULSES_PER_INCH) as f32,
        }
    }

    fn physical_opening(&self) -> f64 {
        self.grip.map_or(self.phys[2], |g| g.width)
    }

    /// The number of on-off contact sensors in this scenario (10, or 14 with corners).
    pub fn contact_sensor_count(&self) -> usize {
        self.layout.len()
    }

    /// Emulated time since the table was built, nanoseconds.
    pub fn time_ns(&self) -> u64 {
        self.time_ns
    }

    /// The whole truth, for reports and tests (the firmware never sees this).
    pub fn truth(&self) -> Truth {
        let blocks = (0..self.blocks.len())
            .map(|b| {
                let o = self.block_obb(b);
                BlockTruth {
                    name: self.blocks[b].name.clone(),
                    x_in: o.c[0],
                    y_in: o.c[1],
                    angle_deg: o.angle.to_degrees(),
                    size_in: [2.0 * o.half[0], 2.0 * o.half[1]],
                }
            })
            .collect();
        Truth {
            time_ns: self.time_ns,
            jaws: JawsTruth {
                x_pulses: self.cmd[0],
                y_pulses: self.cmd[1],
                opening_pulses: self.cmd[2],
                x_in: f64::from(self.cmd[0]) / PULSES_PER_INCH,
                y_in: f64::from(self.cmd[1]) / PULSES_PER_INCH,
                opening_in: f64::from(self.cmd[2]) / PULSES_PER_INCH,
                actual_x_in: self.phys[0] / PULSES_PER_INCH,
                actual_y_in: self.phys[1] / PULSES_PER_INCH,
                actual_opening_in: self.physical_opening() / PULSES_PER_INCH,
            },
            blocks,
            grasped: self.grip.map(|g| self.blocks[g.block].name.clone()),
            lost_pulses: LostPulses {
                x: self.lost[0],
                y: self.lost[1],
                jaw: self.lost[2],
            },
            contacts: self.contacts,
            contact_counts: self.contact_counts.clone(),
            steps: self.steps,
            physics_steps: self.physics_steps,
            rolled_back_pulses: self.rolled_back,
        }
    }

    /// The walls' names and rectangles (lower-left, upper-right), for drawing and tests.
    pub fn walls(&self) -> Vec<(String, [f64; 2], [f64; 2])> {
        self.walls
            .iter()
            .map(|(n, o)| {
                (
                    n.clone(),
                    [o.c[0] - o.half[0], o.c[1] - o.half[1]],
                    [o.c[0] + o.half[0], o.c[1] + o.half[1]],
                )
            })
            .collect()
    }

    /// The fingers' actual rectangles now (west, east): centre and half extents, inches.
    pub fn finger_rects(&self) -> [([f64; 2], [f64; 2]); 2] {
        let f = self.finger_obbs(self.phys, self.grip.as_ref());
        [(f[0].c, f[0].half), (f[1].c, f[1].half)]
    }
}
