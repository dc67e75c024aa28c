//! What the rig's devices need from the physical world: the [`Plant`] trait.
//!
//! The interface devices do not know whether they drive a kinematic fake ([`crate::fake`]) or
//! the rapier2d plotting table: both implement this small trait. The contract is the
//! co-simulation's (see `docs/rig.md`):
//! - [`Plant::pulse`] is one stepper pulse at the moment the pulse clock ticks: it moves the
//!   motor's kinematic target by one step (0.01 inch of travel) or is lost because the motor is
//!   blocked. It does not advance time.
//! - [`Plant::advance`] moves the world forward by a fixed emulated interval; sensors change only
//!   here, so the devices see a change at the emulated time of the step on which it happened.
//! - [`Plant::is_active`] says whether the world still needs steps (something moves, slides or
//!   touches). An idle plant is never stepped.
//! - The sensor reads are the state as of the last step (or the initial state).

use pdp8::time::Nanos;

/// One of the three Slo-Syn stepping motors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Motor {
    /// The x carriage (east-west).
    X,
    /// The y carriage (north-south).
    Y,
    /// The jaw motor (opens and closes the fingers along x).
    Jaw,
}

impl Motor {
    /// All motors, in the order the rig steps them on a tick (x, y, jaw).
    pub const ALL: [Motor; 3] = [Motor::X, Motor::Y, Motor::Jaw];

    /// The motor's index in [`Motor::ALL`].
    pub fn index(self) -> usize {
        match self {
            Motor::X => 0,
            Motor::Y => 1,
            Motor::Jaw => 2,
        }
    }
}

/// Which way a pulse turns a motor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Direction {
    /// Towards larger coordinates: east for x, north for y, wider for the jaws.
    Plus,
    /// Towards smaller coordinates: west for x, south for y, shut for the jaws.
    Minus,
}

/// The number of on-off contact sensors on the outsides of the jaws.
pub const CONTACT_SENSORS: u32 = 10;
/// The mask of the contact sensor bits (sensor `n` is `1 << n`).
pub const CONTACT_MASK: u16 = (1 << CONTACT_SENSORS) - 1;
/// The optional corner sensors, bits 10–13 of [`Plant::contacts`]: the west finger's
/// north-west and south-west outer corners, then the east finger's north-east and south-east
/// (the table's layout; the thesis says corner sensors "facing diagonally would help").
pub const CORNER_MASK: u16 = 0o36000;
/// How far the corner bits are shifted in [`Plant::contacts`] (to bits 8–11 of AC in 6344).
pub const CORNER_SHIFT: u32 = 10;

/// Limit switch bit: x carriage at its west end.
pub const LIMIT_X_MINUS: u8 = 0o01;
/// Limit switch bit: x carriage at its east end.
pub const LIMIT_X_PLUS: u8 = 0o02;
/// Limit switch bit: y carriage at its south end.
pub const LIMIT_Y_MINUS: u8 = 0o04;
/// Limit switch bit: y carriage at its north end.
pub const LIMIT_Y_PLUS: u8 = 0o10;
/// Limit switch bit: jaws shut.
pub const LIMIT_JAW_SHUT: u8 = 0o20;
/// Limit switch bit: jaws wide open.
pub const LIMIT_JAW_WIDE: u8 = 0o40;
/// The mask of all six limit bits.
pub const LIMIT_MASK: u8 = 0o77;

/// The analog channels behind the A/D multiplexer: 0–2 the west finger's pressure sensors
/// (north to south), 3–5 the east finger's, 6 the jaw potentiometer. Channel 7 is not wired.
pub const ANALOG_CHANNELS: u8 = 7;
/// The potentiometer's multiplexer channel.
pub const POTENTIOMETER_CHANNEL: u8 = 6;
/// The largest A/D reading (10 bits).
pub const ANALOG_MAX: u16 = 1023;

/// The physical world the rig's devices drive and sense.
///
/// Implementations must be deterministic: the same calls in the same order give the same
/// readings.
pub trait Plant {
    /// One stepper pulse on `motor` towards `direction`, at the current emulated time. Returns
    /// whether the motor moved; `false` means the pulse was lost (the motor is blocked by a
    /// wall, a block, an end stop or a grip that is already tight) and the program's pulse
    /// count is now wrong, as on the apparatus.
    fn pulse(&mut self, motor: Motor, direction: Direction) -> bool;

    /// Moves the world forward by `dt` nanoseconds of emulated time (one physics step).
    fn advance(&mut self, dt: Nanos);

    /// The contact sensors as of the last step: sensor `n` closed is bit `1 << n`; bits 0–9
    /// the ten standard sensors, bits 10–13 the optional corner sensors ([`CORNER_MASK`]; 0
    /// when not fitted).
    fn contacts(&self) -> u16;

    /// The six limit switches as of the last step ([`LIMIT_X_MINUS`] … [`LIMIT_JAW_WIDE`]).
    fn limits(&self) -> u8;

    /// The analog input on multiplexer `channel` as of the last step, 0–[`ANALOG_MAX`].
    /// Channels without a sensor read 0.
    fn analog(&self, channel: u8) -> u16;

    /// Whether the world needs physics steps: something moves, slides or touches.
    fn is_active(&self) -> bool;
}

impl<P: Plant + ?Sized> Plant for Box<P> {
    fn pulse(&mut self, motor: Motor, direction: Direction) -> bool {
        (**self).pulse(motor, direction)
    }
    fn advance(&mut self, dt: Nanos) {
        (**self).advance(dt);
    }
    fn contacts(&self) -> u16 {
        (**self).contacts()
    }
    fn limits(&self) -> u8 {
        (**self).limits()
    }
    fn analog(&self, channel: u8) -> u16 {
        (**self).analog(channel)
    }
    fn is_active(&self) -> bool {
        (**self).is_active()
    }
}
