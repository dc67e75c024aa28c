//! RIM (read-in mode) format: the tapes the hand-toggled RIM loader reads.
//!
//! Every word is punched as its address (two frames, channel 7 on the first) followed by the
//! word itself (two frames). There is no checksum and no field setting; leader and trailer are
//! 0200 frames as on BIN tapes. (DEC's RIM loader needs the address before every word: after
//! storing a word it clears its address pointer.)

use super::frames::{push_leader, word_frames};
use super::{PunchOptions, Record, TapeError};

/// Leader and trailer lengths for [`encode`] (default: palbart's 240 and 8).
pub use super::PunchOptions as RimOptions;

/// Punch `records` as a RIM tape: leader, an address + data pair for every data record,
/// trailer. Origins only move the load address (which steps by one per word, wrapping at
/// 7777); a field record is an error, since RIM cannot set a field.
pub fn encode(records: &[Record], options: &PunchOptions) -> Result<Vec<u8>, TapeError> {
    let mut out = Vec::with_capacity(options.leader + options.trailer + 4 * records.len());
    push_leader(&mut out, options.leader);
    let mut address = 0u16;
    for (index, record) in records.iter().enumerate() {
        match *record {
            Record::Origin(a) => address = a & 0o7777,
            Record::Data(w) => {
                out.extend(word_frames(address, true));
                out.extend(word_frames(w, false));
                address = (address + 1) & 0o7777;
            }
            Record::Field(field) => return Err(TapeError::FieldInRim { index, field }),
        }
    }
    push_leader(&mut out, options.trailer);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_word_carries_its_address() {
        let records = [
            Record::Origin(0o7756),
            Record::Data(0o6032),
            Record::Data(0o6031),
            Record::Origin(0o7777),
            Record::Data(0o5301),
            Record::Data(0o0001), // address wraps to 0000
        ];
        let opts = RimOptions {
            leader: 1,
            trailer: 1,
        };
        assert_eq!(
            encode(&records, &opts).unwrap(),
            vec![
                0o200, //
                0o177, 0o056, 0o060, 0o032, // 7756: 6032
                0o177, 0o057, 0o060, 0o031, // 7757: 6031
                0o177, 0o077, 0o053, 0o001, // 7777: 5301
                0o100, 0o000, 0o000, 0o001, // 0000: 0001
                0o200,
            ]
        );
    }

    #[test]
    fn fields_are_an_error() {
        let err = encode(
            &[Record::Origin(0), Record::Field(1), Record::Data(1)],
            &RimOptions::default(),
        )
        .unwrap_err();
        assert_eq!(err, TapeError::FieldInRim { index: 1, field: 1 });
        assert_eq!(
            err.to_string(),
            "RIM tapes cannot set a field (record 1: field 1)"
        );
    }

    #[test]
    fn origins_alone_punch_nothing() {
        let opts = RimOptions {
            leader: 0,
            trailer: 0,
        };
        assert_eq!(
            encode(&[Record::Origin(0o200)], &opts).unwrap(),
            Vec::<u8>::new()
        );
    }
}
