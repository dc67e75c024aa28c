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

/// Which format a tape is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// A BIN tape (binary loader format).
    Bin,
    /// A RIM tape (read-in mode format).
    Rim,
    /// Neither: no data, or a BIN tape too damaged to read.
    Unknown,
}

/// Tell BIN from RIM.
///
/// A tape that decodes as BIN with a good checksum is BIN, whatever else it looks like (so a
/// BIN tape is never taken for RIM). Otherwise a tape on which every data word follows its own
/// address word ([`rim::RimTape::is_strict`]) is RIM. Otherwise a tape that decodes as BIN at
/// all (with a bad checksum) is BIN, so that loading it reports the checksum. Anything else is
/// [`Format::Unknown`].
///
/// (A RIM tape passes the BIN checksum test only by chance, about once in 4096 tapes; a BIN
/// tape looks like strict RIM only if an origin directly precedes every data word and the
/// checksum, which no assembler punches.)
pub fn detect(bytes: &[u8]) -> Format {
    if bin::decode(bytes).is_ok() {
        Format::Bin
    } else if rim::decode(bytes).is_ok_and(|t| t.is_strict()) {
        Format::Rim
    } else if bin::decode_unchecked(bytes).is_ok() {
        Format::Bin
    } else {
        Format::Unknown
    }
}

/// A tape decoded for a direct load into memory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LoadedTape {
    /// The format it was read as.
    pub format: Format,
    /// Its records (for a BIN tape, those of the first section).
    pub records: Vec<Record>,
    /// The memory a loader fills from it: DEC's BIN loader for BIN (first section only),
    /// DEC's RIM loader for RIM.
    pub image: Image,
    /// What the decoder noticed and worked around.
    pub notes: Vec<Note>,
}

/// Detect the format and decode the tape for loading. A BIN tape must have a good checksum.
/// If the tape is neither format, the error is what the BIN reader says about it.
pub fn load(bytes: &[u8]) -> Result<LoadedTape, TapeError> {
    match detect(bytes) {
        Format::Rim => {
            let tape = rim::decode(bytes)?;
            Ok(LoadedTape {
                format: Format::Rim,
                image: tape.image(),
                records: tape.records,
                notes: tape.notes,
            })
        }
        Format::Bin | Format::Unknown => {
            let tape = bin::decode(bytes)?;
            Ok(LoadedTape {
                format: Format::Bin,
                image: tape.image(),
                records: tape.first.records,
                notes: tape.notes,
            })
        }
    }
}
