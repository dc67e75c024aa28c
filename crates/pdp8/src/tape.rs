//! Paper-tape formats: DEC's BIN (binary loader) and RIM (read-in mode) tapes.
//!
//! A tape is a sequence of 8-bit frames. Its logical content is a list of [`Record`]s (origins,
//! data words and field settings, in tape order); [`Image`] is the memory those records describe.
//! [`bin`] and [`rim`] write and read the two formats; [`detect`] tells them apart and [`load`]
//! decodes whichever it finds.
//!
//! Everything here is a pure data transformation: nothing reads files or touches a machine.

pub mod bin;
mod error;
mod frames;
mod image;
pub mod rim;

pub use error::{Note, TapeError};
pub use image::{Difference, Image, Location};

/// The leader/trailer frame: only channel 8 punched.
pub const LEADER: u8 = 0o200;
/// The rubout frame: all eight channels punched. On a BIN tape, frames between two rubouts are
/// a comment.
pub const RUBOUT: u8 = 0o377;

/// One logical item of a tape, in tape order.
///
/// Values are masked to their hardware width when punched (12 bits for origins and data, 3 bits
/// for fields), so an out-of-range value never makes a writer fail.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Record {
    /// Set the load address (12 bits) within the current field.
    Origin(u16),
    /// A 12-bit word stored at the load address, which then steps by one (wrapping within the
    /// field, 7777 → 0000).
    Data(u16),
    /// Select the memory field (0–7) for the following data words (BIN only).
    Field(u8),
}

/// Leader and trailer lengths for the tape writers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PunchOptions {
    /// Frames of 0200 before the first word.
    pub leader: usize,
    /// Frames of 0200 after the last word (the checksum on a BIN tape).
    pub trailer: usize,
}

impl Default for PunchOptions {
    /// 240 frames of leader and 8 of trailer, as palbart punches them (so that byte-for-byte
    /// comparisons with palbart output need no options).
    fn default() -> Self {
        PunchOptions {
            leader: 240,
            trailer: 8,
        }
    }
}
