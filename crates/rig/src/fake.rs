//! A kinematic fake of the plotting table, for testing the rig without physics.
//!
//! Everything is in whole motor pulses (0.01 inch): the jaws' centre `(x, y)` and the opening
//! (the gap between the fingers' gripping faces). Obstacles are fixed axis-aligned rectangles
//! (walls or blocks that never move). A pulse moves the commanded position at once unless it
//! would drive a finger into an obstacle, past the end of travel, or close the fingers deeper
//! than the pads' compliance into a gripped block: then it is lost (the stepper stalls). The
//! sensors are recomputed only in [`Plant::advance`], so, as with the real table, a change is
//! seen at the emulated time of the physics step after the pulse that caused it. The fake is
//! active (needs a step) only between a successful pulse and the next step.
//!
//! # Geometry
//! Fingers are `finger_width` along x by `finger_length` along y. The west finger spans
//! `x − opening/2 − finger_width ..= x − opening/2`, the east finger
//! `x + (opening − opening/2) ..= … + finger_width`; both span
//! `y − finger_length/2 ..= y − finger_length/2 + finger_length` (integer halves).
//!
//! # Sensor layout (the table's, `crates/table/src/sensors.rs`)
//! | bit | sensor |
//! |---|---|
//! | 0, 1, 2 | west finger's outer (west) face: north third, middle, south third |
//! | 3, 4 | west finger's north and south ends |
//! | 5, 6, 7 | east finger's outer (east) face: north third, middle, south third |
//! | 8, 9 | east finger's north and south ends |
//!
//! A contact sensor closes when an obstacle overlaps its segment along the face (by more than
//! zero) and lies within `touch_distance` of the face (0: touching); here a sensor covers its
//! whole third or end, where the table's are 1/8-inch strips. Pressure channels 0–2 are the
//! west finger's gripping face in thirds north to south, 3–5 the east finger's; each reads
//! `min(1023, round(penetration × 1023 / compliance))` for an obstacle pressed into that third.
//! Channel 6, the potentiometer, reads `round(opening × 1023 / max_opening)`. (The table reads
//! pressure in grams-force through a filter; only the scale's shape is the same.)

use pdp8::time::Nanos;

use crate::plant::{
    ANALOG_CHANNELS, ANALOG_MAX, Direction, LIMIT_JAW_SHUT, LIMIT_JAW_WIDE, LIMIT_X_MINUS,
    LIMIT_X_PLUS, LIMIT_Y_MINUS, LIMIT_Y_PLUS, Motor, POTENTIOMETER_CHANNEL, Plant,
};

/// An axis-aligned rectangle in pulses, `x0 ..= x1` by `y0 ..= y1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Rect {
    /// West edge.
    pub x0: i32,
    /// South edge.
    pub y0: i32,
    /// East edge.
    pub x1: i32,
    /// North edge.
    pub y1: i32,
}

impl Rect {
    /// The rectangle with corners `(x0, y0)` and `(x1, y1)` (in any order).
    pub fn new(x0: i32, y0: i32, x1: i32, y1: i32) -> Rect {
        Rect {
            x0: x0.min(x1),
            y0: y0.min(y1),
            x1: x0.max(x1),
            y1: y0.max(y1),
        }
    }

    /// How deep two rectangles overlap: the smaller of the overlaps along x and y, 0 if they
    /// only touch or are apart.
    pub fn depth(&self, other: &Rect) -> i32 {
        let ox = overlap(self.x0, self.x1, other.x0, other.x1);
        let oy = overlap(self.y0, self.y1, other.y0, other.y1);
        if ox > 0 && oy > 0 { ox.min(oy) } else { 0 }
    }
}

/// The length two closed intervals share (negative when apart).
fn overlap(a0: i32, a1: i32, b0: i32, b1: i32) -> i32 {
    a1.min(b1) - a0.max(b0)
}

/// `value / full_scale` as a 10-bit reading, rounded to nearest and clamped to 0..=1023.
fn scale(value: i32, full_scale: i32) -> u16 {
    let den = i64::from(full_scale.max(1));
    let v = (i64::from(value.max(0)) * i64::from(ANALOG_MAX) + den / 2) / den;
    v.min(i64::from(ANALOG_MAX)) as u16
}

/// The fake's dimensions and starting state.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FakeConfig {
    /// x travel: the carriage moves over `0 ..= travel_x`.
    pub travel_x: i32,
    /// y travel: `0 ..= travel_y`.
    pub travel_y: i32,
    /// The widest opening.
    pub max_opening: i32,
    /// Finger size along x.
    pub finger_width: i32,
    /// Finger size along y.
    pub finger_length: i32,
    /// How far a gripped block may press into the finger pads before the jaw motor stalls.
    pub compliance: i32,
    /// How close an obstacle must be to a contact sensor's face to close it.
    pub touch_distance: i32,
    /// Starting jaw centre x.
    pub x: i32,
    /// Starting jaw centre y.
    pub y: i32,
    /// Starting opening.
    pub opening: i32,
}

impl Default for FakeConfig {
    /// The spec's sizes: 15-inch travel, 1.5-inch opening, 0.25 × 0.75-inch fingers, starting
    /// at grid point (1, 1) = (0.5, 0.5) inch with the jaws half open.
    fn default() -> Self {
        FakeConfig {
            travel_x: 1500,
            travel_y: 1500,
            max_opening: 150,
            finger_width: 25,
            finger_length: 75,
            compliance: 5,
            touch_distance: 0,
            x: 50,
            y: 50,
            opening: 100,
        }
    }
}

/// What the fake's sensors read after a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
struct Readings {
    contacts: u16,
    limits: u8,
    analog: [u16; ANALOG_CHANNELS as usize],
}

/// The kinematic fake table.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct KinematicPlant {
    config: FakeConfig,
    x: i32,
    y: i32,
    opening: i32,
    obstacles: Vec<Rect>,
    moved_since_step: bool,
    readings: Readings,
    steps: u64,
    elapsed: Nanos,
    lost: [u64; 3],
}

impl Default for KinematicPlant {
    fn default() -> Self {
        Self::new(FakeConfig::default())
    }
}

impl KinematicPlant {
    /// A fake with `config`'s dimensions and start, no obstacles, sensors read at the start.
    pub fn new(config: FakeConfig) -> Self {
        let mut plant = KinematicPlant {
            x: config.x,
            y: config.y,
            opening: config.opening,
            config,
            obstacles: Vec::new(),
            moved_since_step: false,
            readings: Readings::default(),
            steps: 0,
            elapsed: 0,
            lost: [0; 3],
        };
        plant.readings = plant.measure();
        plant
    }

    /// Adds a fixed obstacle and re-reads the sensors (a host placing a block between runs).
    pub fn add_obstacle(&mut self, rect: Rect) {
        self.obstacles.push(rect);
        self.readings = self.measure();
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Rect] {
        &self.obstacles
    }

    /// The configuration.
    pub fn config(&self) -> &FakeConfig {
        &self.config
    }

    /// The jaws' centre x in pulses (the truth, not the program's count).
    pub fn x(&self) -> i32 {
        self.x
    }

    /// The jaws' centre y in pulses.
    pub fn y(&self) -> i32 {
        self.y
    }

    /// The opening in pulses.
    pub fn opening(&self) -> i32 {
        self.opening
    }

    /// How many physics steps the fake has been given while active (an idle plant's clock
    /// catching up is not a step).
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The emulated time the fake has been advanced through.
    pub fn elapsed(&self) -> Nanos {
        self.elapsed
    }

    /// Pulses lost (stalled) per motor, in [`Motor::ALL`] order.
    pub fn lost_pulses(&self) -> [u64; 3] {
        self.lost
    }

    /// The fingers' rectangles (west, east) for a jaw at `(x, y)` with `opening`.
    pub fn fingers_at(&self, x: i32, y: i32, opening: i32) -> [Rect; 2] {
        let c = &self.config;
        let west_face = x - opening / 2;
        let east_face = x + (opening - opening / 2);
        let y0 = y - c.finger_length / 2;
        let y1 = y0 + c.finger_length;
        [
            Rect::new(west_face - c.finger_width, y0, west_face, y1),
            Rect::new(east_face, y0, east_face + c.finger_width, y1),
        ]
    }

    /// The fingers' rectangles now.
    pub fn fingers(&self) -> [Rect; 2] {
        self.fingers_at(self.x, self.y, self.opening)
    }

    fn measure(&self) -> Readings {
        let c = &self.config;
        let [w, e] = self.fingers();
        let t = c.touch_distance;
        let mut contacts = 0u16;
        // Three equal thirds of a face from y1 (north) down to y0.
        let thirds = |f: &Rect| {
            let len = f.y1 - f.y0;
            let a = f.y1 - len / 3;
            let b = f.y1 - 2 * len / 3;
            [(a, f.y1), (b, a), (f.y0, b)]
        };
        for o in &self.obstacles {
            // North and south ends: bits 3, 4 (west finger) and 8, 9 (east finger).
            for (bit, f) in [(3, &w), (8, &e)] {
                if o.y1 > f.y1 && o.y0 - f.y1 <= t && overlap(f.x0, f.x1, o.x0, o.x1) > 0 {
                    contacts |= 1 << bit;
                }
                if o.y0 < f.y0 && f.y0 - o.y1 <= t && overlap(f.x0, f.x1, o.x0, o.x1) > 0 {
                    contacts |= 1 << (bit + 1);
                }
            }
            // Outer faces: bits 0-2 (west finger), 5-7 (east finger).
            for (i, (s0, s1)) in thirds(&w).into_iter().enumerate() {
                if o.x0 < w.x0 && w.x0 - o.x1 <= t && overlap(s0, s1, o.y0, o.y1) > 0 {
                    contacts |= 1 << i;
                }
            }
            for (i, (s0, s1)) in thirds(&e).into_iter().enumerate() {
                if o.x1 > e.x1 && o.x0 - e.x1 <= t && overlap(s0, s1, o.y0, o.y1) > 0 {
                    contacts |= 1 << (5 + i);
                }
            }
        }
        let mut analog = [0u16; ANALOG_CHANNELS as usize];
        let pressure = |pen: i32| scale(pen, c.compliance);
        for o in &self.obstacles {
            // Gripping faces: the west finger's east face, the east finger's west face.
            for (i, (s0, s1)) in thirds(&w).into_iter().enumerate() {
                if o.x1 > w.x1 && o.x0 <= w.x1 && overlap(s0, s1, o.y0, o.y1) > 0 {
                    let p = pressure(w.x1 - o.x0);
                    analog[i] = analog[i].max(p);
                }
            }
            for (i, (s0, s1)) in thirds(&e).into_iter().enumerate() {
                if o.x0 < e.x0 && o.x1 >= e.x0 && overlap(s0, s1, o.y0, o.y1) > 0 {
                    let p = pressure(o.x1 - e.x0);
                    analog[3 + i] = analog[3 + i].max(p);
                }
            }
        }
        analog[usize::from(POTENTIOMETER_CHANNEL)] = scale(self.opening, c.max_opening);
        let mut limits = 0;
        if self.x <= 0 {
            limits |= LIMIT_X_MINUS;
        }
        if self.x >= c.travel_x {
            limits |= LIMIT_X_PLUS;
        }
        if self.y <= 0 {
            limits |= LIMIT_Y_MINUS;
        }
        if self.y >= c.travel_y {
            limits |= LIMIT_Y_PLUS;
        }
        if self.opening <= 0 {
            limits |= LIMIT_JAW_SHUT;
        }
        if self.opening >= c.max_opening {
            limits |= LIMIT_JAW_WIDE;
        }
        Readings {
            contacts,
            limits,
            analog,
        }
    }

    /// Whether moving to `(x, y, opening)` is allowed: within travel, and no finger pressed
    /// deeper into an obstacle than before, except that closing may press up to the compliance.
    fn allowed(&self, x: i32, y: i32, opening: i32, closing: bool) -> bool {
        let c = &self.config;
        if !(0..=c.travel_x).contains(&x)
            || !(0..=c.travel_y).contains(&y)
            || !(0..=c.max_opening).contains(&opening)
        {
            return false;
        }
        let before = self.fingers();
        let after = self.fingers_at(x, y, opening);
        let give = if closing { c.compliance } else { 0 };
        self.obstacles.iter().all(|o| {
            before.iter().zip(after.iter()).all(|(b, a)| {
                let (d0, d1) = (b.depth(o), a.depth(o));
                d1 <= d0 || d1 <= give
            })
        })
    }
}

impl Plant for KinematicPlant {
    fn pulse(&mut self, motor: Motor, direction: Direction) -> bool {
        let d = match direction {
            Direction::Plus => 1,
            Direction::Minus => -1,
        };
        let (mut x, mut y, mut opening) = (self.x, self.y, self.opening);
        match motor {
            Motor::X => x += d,
            Motor::Y => y += d,
            Motor::Jaw => opening += d,
        }
        let closing = motor == Motor::Jaw && direction == Direction::Minus;
        if !self.allowed(x, y, opening, closing) {
            self.lost[motor.index()] += 1;
            return false;
        }
        (self.x, self.y, self.opening) = (x, y, opening);
        self.moved_since_step = true;
        true
    }

    fn advance(&mut self, dt: Nanos) {
        if self.moved_since_step {
            self.steps += 1;
        }
        self.elapsed += dt;
        self.moved_since_step = false;
        self.readings = self.measure();
    }

    fn contacts(&self) -> u16 {
        self.readings.contacts
    }

    fn limits(&self) -> u8 {
        self.readings.limits
    }

    fn analog(&self, channel: u8) -> u16 {
        self.readings
            .analog
            .get(usize::from(channel))
            .copied()
            .unwrap_or(0)
    }

    fn is_active(&self) -> bool {
        self.moved_since_step
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::{CONTACT_MASK, LIMIT_MASK};

    fn plant_at(x: i32, y: i32, opening: i32) -> KinematicPlant {
        KinematicPlant::new(FakeConfig {
            x,
            y,
            opening,
            ..FakeConfig::default()
        })
    }

    #[test]
    fn sensors_change_only_on_a_step() {
        let mut p = plant_at(1, 50, 100);
        assert_eq!(p.limits(), 0);
        assert!(p.pulse(Motor::X, Direction::Minus));
        assert!(p.is_active());
        assert_eq!(p.limits(), 0, "not seen before the step");
        p.advance(1_000_000);
        assert_eq!(p.limits(), LIMIT_X_MINUS);
        assert!(!p.is_active());
        assert!(!p.pulse(Motor::X, Direction::Minus), "end of travel stalls");
        assert_eq!(p.x(), 0);
        assert_eq!(p.lost_pulses(), [1, 0, 0]);
    }

    #[test]
    fn the_east_wall_closes_the_east_outer_sensors_and_stalls_the_carriage() {
        // Jaw at x = 500, opening 100: the east finger spans x 550..575, y 13..88.
        let mut p = plant_at(500, 50, 100);
        p.add_obstacle(Rect::new(577, 0, 600, 1500));
        assert!(p.pulse(Motor::X, Direction::Plus));
        p.advance(1);
        assert_eq!(p.contacts(), 0, "1 pulse away");
        assert!(p.pulse(Motor::X, Direction::Plus));
        p.advance(1);
        assert_eq!(p.contacts(), 0o340, "sensors 5, 6, 7");
        assert!(!p.pulse(Motor::X, Direction::Plus));
        assert_eq!(p.x(), 502);
        assert!(
            p.pulse(Motor::Y, Direction::Plus),
            "sliding along the wall is free"
        );
    }

    #[test]
    fn closing_on_a_block_raises_pressure_then_stalls() {
        // A 75-wide block centred on the jaws (x 463..538); opening 76: faces at 462 and 538.
        let mut p = plant_at(500, 50, 76);
        p.add_obstacle(Rect::new(463, 13, 538, 88));
        p.advance(1);
        assert_eq!(p.analog(0), 0);
        let mut moved = 0;
        while p.pulse(Motor::Jaw, Direction::Minus) {
            moved += 1;
        }
        p.advance(1);
        // The faces press in alternately (the opening is split with the odd pulse east):
        // west penetration w.x1 - 463 = 37 - opening/2, east 538 - e.x0 = 38 - opening + opening/2.
        // Opening 64 would press the east pad 6 > 5 deep: the jaw stalls at 65 (5 and 5).
        let [w, e] = p.fingers();
        assert_eq!(w.x1 - 463, 5, "west pad pressed to the compliance");
        assert!(538 - e.x0 <= 5);
        assert_eq!(moved, 76 - p.opening());
        assert_eq!(p.analog(1), 1023);
        assert_eq!(
            p.analog(POTENTIOMETER_CHANNEL),
            (p.opening() * 1023 / 150) as u16
        );
        assert_eq!(p.analog(7), 0);
        assert_eq!(p.contacts() & !CONTACT_MASK, 0);
        assert_eq!(p.limits() & !LIMIT_MASK, 0);
    }
}
