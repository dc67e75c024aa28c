//! Errors and notes reported by the tape readers and writers.

use thiserror::Error;

/// Why a tape could not be read or written. Byte offsets count from 0 at the first frame.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum TapeError {
    /// The tape holds no origin or data word at all (only leader, blank tape or comments).
    #[error("no data on tape")]
    NoData,
    /// The checksum recomputed from the tape differs from the one punched on it.
    #[error("checksum {computed:04o}, tape says {stored:04o} (checksum word at byte {at})")]
    Checksum {
        /// The 12-bit sum of the origin and data frames.
        computed: u16,
        /// The checksum word punched before the trailer.
        stored: u16,
        /// Byte offset of the checksum word's first frame.
        at: usize,
    },
    /// A two-frame word is cut short: the tape ends, or the trailer starts, after its first
    /// frame.
    #[error("truncated {what} at byte {at}")]
    Truncated {
        /// "origin", "data word" or "address".
        what: &'static str,
        /// Byte offset of the word's first frame.
        at: usize,
    },
    /// The tape ends while a 0377 … 0377 comment is open.
    #[error("tape ends inside a comment started at byte {start}")]
    UnterminatedComment {
        /// Byte offset of the opening rubout.
        start: usize,
    },
    /// The word just before the trailer, which must be the checksum, is an origin.
    #[error("the word before the trailer at byte {at} is an origin ({origin:04o}), not a checksum")]
    OriginAsChecksum {
        /// The origin's 12-bit value.
        origin: u16,
        /// Byte offset of its first frame.
        at: usize,
    },
    /// A RIM tape cannot select a field.
    #[error("RIM tapes cannot set a field (record {index}: field {field})")]
    FieldInRim {
        /// Position of the field record in the record list.
        index: usize,
        /// The field it asked for.
        field: u8,
    },
}

/// Something a reader noticed and worked around: not an error, but worth telling the user
/// (a label before the leader, junk after the trailer, a missing trailer …).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Note {
    /// Byte offset the note is about.
    pub at: usize,
    /// What was seen and what the reader did about it.
    pub message: String,
}

impl std::fmt::Display for Note {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "byte {}: {}", self.at, self.message)
    }
}
