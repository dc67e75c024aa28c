//! The rig interface: one PDP-8 device owning the plant and answering codes 30, 31, 32, 33, 53
//! and 54 (see [`crate::codes`] for the bit layouts and `docs/rig.md` for the whole contract).
//!
//! One device, not six: the pulse clock steps the motors, the motors move the plant, the plant
//! moves the sensors, so all six interfaces share one owner of the plant and one interrupt
//! request line, the OR of the three flags (pulse clock, contact, A/D done). The limit switches
//! and the multiplexer have no flag.
//!
//! # IOTs
//! Every code is pulse-decoded, applied in the 8/I's pulse order IOP1, IOP2, IOP4, so the
//! combinations do both things (6303 skips on the clock flag and then clears it).
//!
//! | code | IOP1 | IOP2 | IOP4 |
//! |---|---|---|---|
//! | 30 pulse clock | skip if flag | clear flag | load interval from AC, clear AC |
//! | 31 motor register | — | clear register | OR AC bits 3–11 (mask 0333) into it |
//! | 32 contacts | skip if flag | clear flag | OR sensor bits into AC |
//! | 33 limits | skip if any closed | — | OR limit bits into AC |
//! | 34 corners (option) | skip if any closed | — | OR corner bits into AC bits 8–11 |
//! | 53 A/D | skip if done | start conversion | AC := result, clear done |
//! | 54 multiplexer | select channel AC bits 9–11 | — | — |
//!
//! # Timing
//! Everything happens at the exact emulated time of the IOP pulse (`bus.now()`, the
//! instruction's start + 1.5 µs) or of the device's own event:
//! - loading a non-zero interval `N` at time `t` puts the ticks at `t + k·N·100 µs`, k ≥ 1;
//!   loading restarts the count; loading 0 stops the clock. Each tick sets the flag and gives
//!   every enabled motor one pulse, at the tick's time.
//! - a conversion started at `t` samples the selected channel at `t` and finishes (done set,
//!   result readable) at `t + 20 µs`; starting again during a conversion restarts it.
//!
//! # Co-simulation
//! While the plant is active the device steps it at a fixed emulated interval (1 ms by
//! default) on one absolute grid (steps end at multiples of the interval, as the table's own
//! steps do), with a device event per step; an idle plant gets no steps and costs nothing.
//! Before pulsing an idle plant the device brings the plant's clock up to the tick's time (one
//! free `advance` over the idle gap), so plant time and emulated time stay the same. Each step
//! advances the plant, then samples the contacts: a sensor that closed on that step (and is
//! enabled, with the Touch switch on) sets the contact flag at the step's time. Every IOT and
//! event first runs any step due at or before its own time, so sensor reads and flags never
//! depend on event order.

use pdp8::device::{Bus, Device, IotResult, Pulses};
use pdp8::time::{MILLISECOND, Nanos};

use crate::codes::{
    AD_CODE, CONTACT_CODE, CONVERSION_TIME, CORNER_CODE, JAW_ENABLE, LIMIT_CODE, MOTOR_CODE,
    MOTOR_REGISTER_MASK, MUX_CODE, PULSE_CLOCK_CODE, PULSE_CLOCK_UNIT, RIG_CODES,
    RIG_CODES_WITH_CORNERS, X_ENABLE, Y_ENABLE, enabled_motors,
};
use crate::plant::{CONTACT_MASK, CORNER_MASK, CORNER_SHIFT, Direction, LIMIT_MASK, Motor, Plant};

const TOKEN_TICK: u32 = 0;
const TOKEN_CONVERSION: u32 = 1;
const TOKEN_STEP: u32 = 2;

/// Rig settings (the hardware switches and the co-simulation's step).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RigOptions {
    /// The hardware "Touch" switch: while off, closing contact sensors do not set the flag
    /// (the sensors still read in 6324). On by default.
    pub touch_switch: bool,
    /// Which contact sensors may set the flag (bit `n` = sensor `n`, corners in bits 10–13);
    /// all by default.
    pub contact_enable: u16,
    /// Whether the four corner sensors are fitted: the rig then also answers code 34, and a
    /// closing corner sensor sets the contact flag. Off by default (the apparatus had none).
    pub corner_sensors: bool,
    /// The emulated interval between physics steps while the plant is active.
    pub physics_step: Nanos,
    /// Whether to keep a log of every tick, pulse, step, contact flag and conversion.
    pub record_events: bool,
}

impl Default for RigOptions {
    fn default() -> Self {
        RigOptions {
            touch_switch: true,
            contact_enable: CONTACT_MASK | CORNER_MASK,
            corner_sensors: false,
            physics_step: MILLISECOND,
            record_events: false,
        }
    }
}

/// One thing the rig did, for traces and tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RigEventKind {
    /// The pulse clock ticked (its flag was set).
    Tick,
    /// A motor was pulsed on a tick; `moved` is false when the pulse was lost (stall).
    Pulse {
        /// Which motor.
        motor: Motor,
        /// Which way.
        direction: Direction,
        /// Whether the plant moved.
        moved: bool,
    },
    /// A physics step ended, with the sensors it left.
    Step {
        /// Contact sensor bits after the step.
        contacts: u16,
        /// Limit switch bits after the step.
        limits: u8,
    },
    /// The contact flag was set by sensors closing on a step.
    ContactFlag {
        /// The enabled sensors that closed on this step.
        closed: u16,
    },
    /// An A/D conversion finished.
    Conversion {
        /// The multiplexer channel sampled.
        channel: u8,
        /// The 10-bit result.
        value: u16,
    },
}

/// A logged rig event with its emulated time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RigEvent {
    /// When it happened.
    pub at: Nanos,
    /// What happened.
    pub kind: RigEventKind,
}

/// Per-motor pulse counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PulseCount {
    /// Pulses the pulse clock gave the motor.
    pub issued: u64,
    /// Pulses the plant refused (the motor stalled).
    pub lost: u64,
}

/// The rig's registers and flags: everything but the plant and the log.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RigState {
    /// Pulse clock interval in 100 µs units (0: stopped).
    pub interval: u16,
    /// Pulse clock flag.
    pub clock_flag: bool,
    /// When the next tick is due, if the clock runs.
    pub next_tick: Option<Nanos>,
    /// Ticks since construction.
    pub ticks: u64,
    /// The motor register (bits of [`MOTOR_REGISTER_MASK`]).
    pub motor_register: u16,
    /// Pulse counts in [`Motor::ALL`] order.
    pub pulses: [PulseCount; 3],
    /// The tick that last pulsed a motor (issued, whether or not it moved), if any has: an
    /// operator waiting for the jaws to come to rest counts from here.
    pub last_pulse_at: Option<Nanos>,
    /// Contact flag.
    pub contact_flag: bool,
    /// When the contact flag was last set.
    pub contact_flag_at: Option<Nanos>,
    /// The contact bits as of the last sample (the last step), corners in bits 10–13 when
    /// fitted.
    pub contacts: u16,
    /// Multiplexer channel (0–7).
    pub channel: u8,
    /// A/D done flag.
    pub ad_done: bool,
    /// When the conversion in progress finishes, if one is.
    pub conversion_due: Option<Nanos>,
    /// The value the conversion in progress sampled.
    pub sample: u16,
    /// The channel the conversion in progress sampled.
    pub sample_channel: u8,
    /// The A/D result register.
    pub ad_result: u16,
    /// Whether the plant is being stepped.
    pub stepping: bool,
    /// When the next physics step is due (meaningful while stepping).
    pub next_step: Nanos,
    /// The emulated time the plant has been advanced to.
    pub plant_time: Nanos,
    /// Physics steps run.
    pub steps: u64,
}

/// The rig's interface devices and the plant they drive.
#[derive(Debug, Clone)]
pub struct Rig<P> {
    plant: P,
    options: RigOptions,
    state: RigState,
    log: Vec<RigEvent>,
    /// The time the step event is scheduled for, as far as the rig knows (the scheduler's
    /// `due_time` is a search; an IOT every few microseconds would pay for it each time).
    /// Cleared when the event is delivered and when initialize cancels every event.
    step_scheduled: Option<Nanos>,
}

impl<P: Plant> Rig<P> {
    /// The rig at power-up around `plant`: clock stopped, motors off, flags clear, channel 0.
    pub fn new(plant: P, options: RigOptions) -> Self {
        let contacts = plant.contacts() & Self::wired(&options);
        Rig {
            plant,
            options,
            state: RigState {
                contacts,
                ..RigState::default()
            },
            log: Vec::new(),
            step_scheduled: None,
        }
    }

    /// The plant.
    pub fn plant(&self) -> &P {
        &self.plant
    }

    /// The plant, writable. Call [`Rig::resync`] with a bus both before changing it from the
    /// host (so an idle plant is first advanced to the bus's time: otherwise the change would
    /// be stepped over the idle gap, in the past) and after (so that the rig samples the new
    /// state and steps the plant if it became active). [`crate::RigSystem::with_rig`] does the
    /// first.
    pub fn plant_mut(&mut self) -> &mut P {
        &mut self.plant
    }

    /// The settings.
    pub fn options(&self) -> &RigOptions {
        &self.options
    }

    /// Sets the Touch switch (takes effect from the next step).
    pub fn set_touch_switch(&mut self, on: bool) {
        self.options.touch_switch = on;
    }

    /// The registers and flags.
    pub fn state(&self) -> &RigState {
        &self.state
    }

    /// The event log (empty unless [`RigOptions::record_events`]).
    pub fn log(&self) -> &[RigEvent] {
        &self.log
    }

    /// Drains the event log.
    pub fn take_log(&mut self) -> Vec<RigEvent> {
        std::mem::take(&mut self.log)
    }

    /// Whether the rig is requesting an interrupt: any of its three flags.
    pub fn interrupt_condition(&self) -> bool {
        self.state.clock_flag || self.state.contact_flag || self.state.ad_done
    }

    /// Pulse counts for `motor`.
    pub fn pulses(&self, motor: Motor) -> PulseCount {
        self.state.pulses[motor.index()]
    }

    /// Brings the rig and the plant up to `bus.now()` around a host change to the plant: runs
    /// due steps, advances an idle plant to now, samples the sensors at `bus.now()` (a closing
    /// sensor sets the flag as on a step) and starts stepping if the plant is active. Call it
    /// before the change as well as after (see [`Rig::plant_mut`]).
    pub fn resync(&mut self, bus: &mut Bus<'_>) {
        let now = bus.now();
        self.sync(now);
        self.catch_up(now);
        self.sample(now);
        self.wake(now);
        self.finish(bus);
    }

    fn record(&mut self, at: Nanos, kind: RigEventKind) {
        if self.options.record_events {
            self.log.push(RigEvent { at, kind });
        }
    }

    /// Runs every physics step due at or before `now`.
    fn sync(&mut self, now: Nanos) {
        while self.state.stepping && self.state.next_step <= now {
            let at = self.state.next_step;
            self.plant.advance(at - self.state.plant_time);
            self.state.steps += 1;
            self.state.plant_time = at;
            self.sample(at);
            if self.options.record_events {
                let (contacts, limits) = (self.state.contacts, self.plant.limits() & LIMIT_MASK);
                self.record(at, RigEventKind::Step { contacts, limits });
            }
            if self.plant.is_active() {
                self.state.next_step = at + self.step();
            } else {
                self.state.stepping = false;
            }
        }
    }

    /// Samples the contacts at `at`; enabled sensors that closed set the flag (Touch on).
    fn sample(&mut self, at: Nanos) {
        let contacts = self.plant.contacts() & Self::wired(&self.options);
        let closed = contacts & !self.state.contacts & self.options.contact_enable;
        self.state.contacts = contacts;
        if closed != 0 && self.options.touch_switch {
            self.state.contact_flag = true;
            self.state.contact_flag_at = Some(at);
            self.record(at, RigEventKind::ContactFlag { closed });
        }
    }

    /// The contact bits wired to the interface.
    fn wired(options: &RigOptions) -> u16 {
        if options.corner_sensors {
            CONTACT_MASK | CORNER_MASK
        } else {
            CONTACT_MASK
        }
    }

    fn step(&self) -> Nanos {
        self.options.physics_step.max(1)
    }

    /// Brings an idle plant's clock up to `now` (free: an idle plant has nothing to compute),
    /// so that what happens next happens at `now` in the plant's own time too.
    fn catch_up(&mut self, now: Nanos) {
        if !self.state.stepping && now > self.state.plant_time {
            self.plant.advance(now - self.state.plant_time);
            self.state.plant_time = now;
        }
    }

    /// Starts stepping if the plant became active: the next step ends at the next multiple of
    /// the step interval after `now` (steps lie on one absolute grid, as the table's do).
    fn wake(&mut self, now: Nanos) {
        if !self.state.stepping && self.plant.is_active() {
            self.state.stepping = true;
            self.state.next_step = (now / self.step() + 1) * self.step();
        }
    }

    /// Brings the step event and the interrupt line up to date.
    fn finish(&mut self, bus: &mut Bus<'_>) {
        if self.state.stepping {
            if self.step_scheduled != Some(self.state.next_step) {
                bus.schedule_at(self.state.next_step, TOKEN_STEP);
                self.step_scheduled = Some(self.state.next_step);
            }
        } else if self.step_scheduled.take().is_some() {
            bus.cancel(TOKEN_STEP);
        }
        debug_assert_eq!(bus.due_time(TOKEN_STEP), self.step_scheduled);
        bus.set_interrupt_request(self.interrupt_condition());
    }

    fn tick(&mut self, at: Nanos, bus: &mut Bus<'_>) {
        self.state.clock_flag = true;
        self.state.ticks += 1;
        self.record(at, RigEventKind::Tick);
        if self.state.motor_register & (X_ENABLE | Y_ENABLE | JAW_ENABLE) != 0 {
            self.catch_up(at);
        }
        for (motor, direction) in enabled_motors(self.state.motor_register) {
            self.state.last_pulse_at = Some(at);
            let moved = self.plant.pulse(motor, direction);
            let count = &mut self.state.pulses[motor.index()];
            count.issued += 1;
            if !moved {
                count.lost += 1;
            }
            self.record(
                at,
                RigEventKind::Pulse {
                    motor,
                    direction,
                    moved,
                },
            );
        }
        self.wake(at);
        let next = at + PULSE_CLOCK_UNIT * Nanos::from(self.state.interval);
        self.state.next_tick = Some(next);
        bus.schedule_at(next, TOKEN_TICK);
    }

    fn load_interval(&mut self, ac: u16, bus: &mut Bus<'_>) {
        self.state.interval = ac & 0o7777;
        if self.state.interval == 0 {
            self.state.next_tick = None;
            bus.cancel(TOKEN_TICK);
        } else {
            let next = bus.now() + PULSE_CLOCK_UNIT * Nanos::from(self.state.interval);
            self.state.next_tick = Some(next);
            bus.schedule_at(next, TOKEN_TICK);
        }
    }

    fn start_conversion(&mut self, bus: &mut Bus<'_>) {
        self.state.ad_done = false;
        self.state.sample_channel = self.state.channel;
        self.state.sample = self.plant.analog(self.state.channel) & 0o1777;
        let due = bus.now() + CONVERSION_TIME;
        self.state.conversion_due = Some(due);
        bus.schedule_at(due, TOKEN_CONVERSION);
    }

    fn conversion_done(&mut self, at: Nanos) {
        if self.state.conversion_due.take().is_none() {
            return;
        }
        self.state.ad_result = self.state.sample;
        self.state.ad_done = true;
        let (channel, value) = (self.state.sample_channel, self.state.sample);
        self.record(at, RigEventKind::Conversion { channel, value });
    }
}

impl<P: Plant + 'static> Device for Rig<P> {
    fn name(&self) -> &'static str {
        "rig"
    }

    fn device_codes(&self) -> &[u8] {
        if self.options.corner_sensors {
            &RIG_CODES_WITH_CORNERS
        } else {
            &RIG_CODES
        }
    }

    fn iot(&mut self, code: u8, pulses: Pulses, ac: u16, bus: &mut Bus<'_>) -> IotResult {
        let now = bus.now();
        self.sync(now);
        let mut r = IotResult::unchanged(ac);
        match code {
            PULSE_CLOCK_CODE => {
                if pulses.iop1() {
                    r.skip = self.state.clock_flag;
                }
                if pulses.iop2() {
                    self.state.clock_flag = false;
                }
                if pulses.iop4() {
                    self.load_interval(r.ac, bus);
                    r.ac = 0;
                }
            }
            MOTOR_CODE => {
                if pulses.iop2() {
                    self.state.motor_register = 0;
                }
                if pulses.iop4() {
                    self.state.motor_register |= r.ac & MOTOR_REGISTER_MASK;
                }
            }
            CONTACT_CODE => {
                if pulses.iop1() {
                    r.skip = self.state.contact_flag;
                }
                if pulses.iop2() {
                    self.state.contact_flag = false;
                }
                if pulses.iop4() {
                    r.ac |= self.state.contacts & CONTACT_MASK;
                }
            }
            LIMIT_CODE => {
                let limits = u16::from(self.plant.limits() & LIMIT_MASK);
                if pulses.iop1() {
                    r.skip = limits != 0;
                }
                if pulses.iop4() {
                    r.ac |= limits;
                }
            }
            CORNER_CODE if self.options.corner_sensors => {
                let corners = (self.state.contacts & CORNER_MASK) >> CORNER_SHIFT;
                if pulses.iop1() {
                    r.skip = corners != 0;
                }
                if pulses.iop4() {
                    r.ac |= corners;
                }
            }
            AD_CODE => {
                if pulses.iop1() {
                    r.skip = self.state.ad_done;
                }
                if pulses.iop2() {
                    self.start_conversion(bus);
                }
                if pulses.iop4() {
                    r.ac = self.state.ad_result;
                    self.state.ad_done = false;
                }
            }
            MUX_CODE if pulses.iop1() => self.state.channel = (r.ac & 7) as u8,
            _ => {}
        }
        self.finish(bus);
        r
    }

    /// PCSF (6301) with the clock flag clear. Its only time-dependent work is `sync`, which
    /// runs the physics steps due at or before the IOT; after the first issue none is, and
    /// every pending step has its event scheduled (checked here: `finish` keeps
    /// `step_scheduled` equal to `next_step`), and the machine never fast-forwards an IOT to
    /// or past the next event. So a repeated PCSF runs no step, schedules nothing new and sets
    /// the interrupt line to what it already is.
    fn is_pure_poll(&self, code: u8, pulses: Pulses, _ac: u16) -> bool {
        code == PULSE_CLOCK_CODE
            && pulses.0 == 1
            && !self.state.clock_flag
            && (!self.state.stepping || self.step_scheduled == Some(self.state.next_step))
    }

    fn event(&mut self, token: u32, bus: &mut Bus<'_>) {
        if token == TOKEN_STEP {
            // Delivered, so no longer pending.
            self.step_scheduled = None;
        }
        let at = bus.now();
        self.sync(at);
        match token {
            TOKEN_TICK if self.state.interval != 0 => self.tick(at, bus),
            TOKEN_CONVERSION => self.conversion_done(at),
            _ => {}
        }
        self.finish(bus);
    }

    fn initialize(&mut self, bus: &mut Bus<'_>) {
        // The interface's flip-flops clear; the table does not stop moving, so the physics
        // keeps its own schedule (the machine has just cancelled our events).
        let now = bus.now();
        self.sync(now);
        let s = &mut self.state;
        s.interval = 0;
        s.clock_flag = false;
        s.next_tick = None;
        s.motor_register = 0;
        s.contact_flag = false;
        s.channel = 0;
        s.ad_done = false;
        s.conversion_due = None;
        bus.cancel(TOKEN_TICK);
        bus.cancel(TOKEN_CONVERSION);
        // The machine has cancelled every event of ours; `finish` schedules the next step
        // again if the plant is still moving.
        self.step_scheduled = None;
        self.finish(bus);
    }
}

#[cfg(test)]
mod tests;
