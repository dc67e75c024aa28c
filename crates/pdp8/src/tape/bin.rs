//! BIN format: the tapes DEC's binary loader reads.
//!
//! Frames (8 bits, channel 8 = 0200 … channel 1 = 0001):
//!
//! | frames | meaning |
//! |---|---|
//! | `0200` | leader / trailer |
//! | `01aaaaaa 00aaaaaa` | origin: high six address bits with channel 7, then the low six |
//! | `00dddddd 00dddddd` | data word at the load address, which then steps by one |
//! | `11fff000` (0300 \| f<<3) | field setting for the following words; not in the checksum |
//! | `0377 … 0377` | a comment: everything between two rubouts is skipped |
//!
//! The last word before the trailer is the checksum: the 12-bit sum of every origin and data
//! frame (each frame's whole value, channel 7 included), punched like a data word.

use super::frames::{push_leader, word_frames};
use super::{PunchOptions, Record};

/// Leader and trailer lengths for [`encode`] (default: palbart's 240 and 8).
pub use super::PunchOptions as BinOptions;

/// The 12-bit checksum of the records as [`encode`] punches them: the sum of every origin and
/// data frame, field frames excluded.
pub fn checksum(records: &[Record]) -> u16 {
    let mut sum = 0u16;
    for record in records {
        let frames = match *record {
            Record::Origin(a) => word_frames(a, true),
            Record::Data(w) => word_frames(w, false),
            Record::Field(_) => continue,
        };
        sum = sum.wrapping_add(u16::from(frames[0]) + u16::from(frames[1]));
    }
    sum & 0o7777
}

/// The field frame for `field` (masked to 0–7): `11fff000`.
pub fn field_frame(field: u8) -> u8 {
    0o300 | ((field & 7) << 3)
}

/// Punch `records` as a BIN tape: leader, the records in order, the checksum word, trailer.
///
/// Origins and data are masked to 12 bits and fields to 3 bits.
pub fn encode(records: &[Record], options: &PunchOptions) -> Vec<u8> {
    let mut out = Vec::with_capacity(options.leader + options.trailer + 2 * records.len() + 2);
    push_leader(&mut out, options.leader);
    for record in records {
        match *record {
            Record::Origin(a) => out.extend(word_frames(a, true)),
            Record::Data(w) => out.extend(word_frames(w, false)),
            Record::Field(f) => out.push(field_frame(f)),
        }
    }
    out.extend(word_frames(checksum(records), false));
    push_leader(&mut out, options.trailer);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn encodes_origin_data_field_and_checksum_by_hand() {
        let records = [
            Record::Origin(0o200), // frames 0102 0000
            Record::Data(0o7300),  // frames 0073 0000
            Record::Field(1),      // frame 0310, not summed
            Record::Data(0o1234),  // frames 0012 0034
        ];
        let opts = BinOptions {
            leader: 2,
            trailer: 3,
        };
        // checksum = 0102 + 0 + 073 + 0 + 012 + 034 = 0102+0073 = 0175, +012 = 0207, +034 = 0243
        assert_eq!(checksum(&records), 0o243);
        assert_eq!(
            encode(&records, &opts),
            vec![
                0o200, 0o200, 0o102, 0o000, 0o073, 0o000, 0o310, 0o012, 0o034, 0o002, 0o043, 0o200,
                0o200, 0o200
            ]
        );
    }

    #[test]
    fn default_leader_and_trailer_are_palbarts() {
        let tape = encode(&[], &BinOptions::default());
        assert_eq!(tape.len(), 240 + 2 + 8);
        assert!(tape[..240].iter().all(|&b| b == 0o200));
        assert_eq!(&tape[240..242], &[0, 0], "checksum of nothing is 0000");
        assert!(tape[242..].iter().all(|&b| b == 0o200));
    }

    #[test]
    fn checksum_wraps_at_twelve_bits() {
        // 64 data words of 7777: each contributes 077 + 077 = 0176; 64 * 0176 = 017600 → 7600.
        let records: Vec<Record> = std::iter::repeat_n(Record::Data(0o7777), 64).collect();
        assert_eq!(checksum(&records), 0o7600);
    }

    #[test]
    fn field_frames() {
        assert_eq!(field_frame(0), 0o300);
        assert_eq!(field_frame(7), 0o370);
        assert_eq!(field_frame(9), 0o310);
    }
}
