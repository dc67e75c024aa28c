//! The PDP-8/I's standard I/O devices, each a [`crate::device::Device`].
//!
//! - [`teletype`]: the KL8/I console teletype (codes 03 and 04): ASR-33 keyboard, printer,
//!   low-speed paper-tape reader and punch.
//! - [`papertape`]: the PR8/I high-speed reader (code 01) and PP8/I punch (code 02).
//! - [`clock`]: the KW8/I line-frequency clock (code 13).
//! - [`bench`](mod@bench): a test bench that drives one device with the run loop's exact timing rules.
//!
//! All timing is emulated: every character time, frame time and clock tick is an exact number
//! of nanoseconds after the IOT pulse (or mains phase) that caused it, scheduled through the
//! [`crate::device::Bus`]. Devices never look at the host clock.

pub mod bench;
pub mod clock;
pub mod papertape;
pub mod teletype;

#[cfg(test)]
mod minicpu;

pub use bench::Bench;
pub use clock::LineClock;
pub use papertape::{HighSpeedPunch, HighSpeedReader};
pub use teletype::{KeyboardPacing, Kl8Variant, PrintedChar, Teletype};

/// Extracts the 8-bit frame a paper-tape or serial device takes from the accumulator.
pub(crate) fn low_byte(ac: u16) -> u8 {
    (ac & 0o377) as u8
}
