//! RIM (read-in mode) format: the tapes the hand-toggled RIM loader reads.
//!
//! Every word is punched as its address (two frames, channel 7 on the first) followed by the
//! word itself (two frames). There is no checksum and no field setting; leader and trailer are
//! 0200 frames as on BIN tapes. (DEC's RIM loader needs the address before every word: after
//! storing a word it clears its address pointer.)
//!
//! # How [`decode`] reads a tape
//!
//! * **Leader.** Frames 0000 and frames with channel 8 (0200–0377) are skipped until the first
//!   frame in 0001–0177; RIM tapes have no comments.
//! * **Words** are frame pairs: a first frame with channel 7 makes the word an address, else
//!   it is data. Channel 7 on the second frame is ORed into the word (bit 0100), as DEC's loader
//!   does; a note says so.
//! * **End.** The first frame with channel 8 where a word would start is the trailer; the rest
//!   of the tape is ignored (with a note if it holds anything but leader and blank tape: DEC's
//!   RIM loader, which never stops, would go on reading it).
//! * **Label.** As for BIN tapes: if the tape's first non-blank frame is not leader, it is read
//!   both from the start and from after the first run of at least 8 leader frames; the start
//!   wins if it is [strict](RimTape::is_strict).

use super::frames::{after_first_long_leader, may_have_label, push_leader, word_frames};
use super::{Image, LEADER, Note, PunchOptions, Record, TapeError};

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

/// A decoded RIM tape.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RimTape {
    /// The address and data words in tape order: `Origin` for an address word, `Data` for a
    /// data word.
    pub records: Vec<Record>,
    /// Byte offset of the first word's first frame.
    pub start: usize,
    /// Byte offset of the first trailer frame (the tape's length if there is none).
    pub end: usize,
    /// Labels, junk after the trailer and other oddities.
    pub notes: Vec<Note>,
}

impl RimTape {
    /// Whether every data word comes straight after an address word, as RIM punches them.
    /// (Tapes that are not strict load differently in DEC's loader and SIMH's.)
    pub fn is_strict(&self) -> bool {
        let mut after_address = false;
        let mut any_data = false;
        for record in &self.records {
            match record {
                Record::Origin(_) => after_address = true,
                Record::Data(_) => {
                    if !after_address {
                        return false;
                    }
                    any_data = true;
                    after_address = false;
                }
                Record::Field(_) => return false,
            }
        }
        any_data
    }

    /// The memory DEC's RIM loader fills from this tape: each data word goes to the address
    /// before it. A data word with no address word just before it goes to 0000, because the
    /// loader clears its address pointer (7776) after every store and starts with it clear.
    /// For a [strict](Self::is_strict) tape this equals `Image::from_records(&self.records)`.
    pub fn image(&self) -> Image {
        let mut image = Image::new();
        let mut address = 0u16;
        for record in &self.records {
            match *record {
                Record::Origin(a) => address = a,
                Record::Data(w) => {
                    image.set(0, address, w);
                    address = 0;
                }
                Record::Field(_) => {}
            }
        }
        image
    }
}

/// Decode a RIM tape (see the module notes for the rules).
pub fn decode(bytes: &[u8]) -> Result<RimTape, TapeError> {
    let from_start = decode_from(bytes, 0);
    if may_have_label(bytes) && !from_start.as_ref().is_ok_and(RimTape::is_strict) {
        let after_label = after_first_long_leader(bytes).and_then(|at| {
            decode_from(bytes, at)
                .ok()
                .filter(RimTape::is_strict)
                .map(|t| (at, t))
        });
        if let Some((at, mut tape)) = after_label {
            tape.notes.insert(
                0,
                Note {
                    at: 0,
                    message: format!(
                        "skipped a label or junk before the leader that ends at byte {at}"
                    ),
                },
            );
            return Ok(tape);
        }
    }
    from_start
}

fn decode_from(bytes: &[u8], from: usize) -> Result<RimTape, TapeError> {
    let mut notes = Vec::new();
    let Some(start) = bytes[from.min(bytes.len())..]
        .iter()
        .position(|&b| (1..=0o177).contains(&b))
        .map(|n| from + n)
    else {
        return Err(TapeError::NoData);
    };
    let mut records = Vec::new();
    let mut pos = start;
    let end = loop {
        let Some(&high) = bytes.get(pos) else {
            notes.push(Note {
                at: pos,
                message: "tape ends without a trailer".to_string(),
            });
            break pos;
        };
        if high & LEADER != 0 {
            break pos;
        }
        let address = high & 0o100 != 0;
        let what = if address { "address" } else { "data word" };
        let low = match bytes.get(pos + 1) {
            Some(&low) if low & LEADER == 0 => low,
            _ => return Err(TapeError::Truncated { what, at: pos }),
        };
        if low & 0o100 != 0 {
            notes.push(Note {
                at: pos + 1,
                message: format!(
                    "second frame {low:03o} of a word has channel 7 set: ORed into the word as 0100"
                ),
            });
        }
        let word = ((u16::from(high & 0o77) << 6) | u16::from(low)) & 0o7777;
        records.push(if address {
            Record::Origin(word)
        } else {
            Record::Data(word)
        });
        pos += 2;
    };
    if bytes[end..].iter().any(|&b| b != 0 && b != LEADER) {
        notes.push(Note {
            at: end,
            message: "frames after the trailer ignored (DEC's RIM loader would go on reading them)"
                .to_string(),
        });
    }
    Ok(RimTape {
        records,
        start,
        end,
        notes,
    })
}

/// Punch a field-0 image as a RIM tape. An image with words in another field is an error
/// ([`TapeError::FieldInRim`]).
pub fn encode_image(image: &Image, options: &PunchOptions) -> Result<Vec<u8>, TapeError> {
    encode(&image.to_records(), options)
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
    fn images_outside_field_0_cannot_be_punched() {
        let mut image = Image::new();
        image.set(0, 0o200, 1);
        assert_eq!(
            encode_image(
                &image,
                &RimOptions {
                    leader: 0,
                    trailer: 0
                }
            )
            .unwrap(),
            vec![0o102, 0o000, 0o000, 0o001]
        );
        image.set(1, 0o200, 1);
        assert_eq!(
            encode_image(&image, &RimOptions::default()).unwrap_err(),
            TapeError::FieldInRim { index: 2, field: 1 } // Origin, Data, Field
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

    // ---- decoding ----

    #[test]
    fn decodes_a_hand_made_tape() {
        let t = [
            0o200, 0o200, //
            0o177, 0o056, 0o060, 0o032, // 7756: 6032
            0o177, 0o057, 0o060, 0o031, // 7757: 6031
            0o200, 0o200,
        ];
        let tape = decode(&t).unwrap();
        assert_eq!(
            tape.records,
            vec![
                Record::Origin(0o7756),
                Record::Data(0o6032),
                Record::Origin(0o7757),
                Record::Data(0o6031)
            ]
        );
        assert!(tape.is_strict());
        assert_eq!((tape.start, tape.end), (2, 10));
        assert!(tape.notes.is_empty());
        let image = tape.image();
        assert_eq!(image.len(), 2);
        assert_eq!(image.get(0, 0o7756), Some(0o6032));
        assert_eq!(image.get(0, 0o7757), Some(0o6031));
    }

    #[test]
    fn unaddressed_words_go_to_zero_as_in_decs_loader() {
        // address 0200, data 1, data 2 (no address), address 0300, data 3
        let t = [0o102, 0, 0, 1, 0, 2, 0o103, 0, 0, 3];
        let tape = decode(&t).unwrap();
        assert!(!tape.is_strict());
        let image = tape.image();
        assert_eq!(image.get(0, 0o200), Some(1));
        assert_eq!(
            image.get(0, 0),
            Some(2),
            "the loader cleared its pointer after 0200"
        );
        assert_eq!(image.get(0, 0o201), None);
        assert_eq!(image.get(0, 0o300), Some(3));
        assert_eq!(tape.notes[0].message, "tape ends without a trailer");
    }

    #[test]
    fn channel_7_on_a_second_frame_is_ored_into_the_word() {
        // data frames 0012 0134: (12 << 6) | 0134 = 1200 | 0134 = 1334
        let t = [0o100, 0o001, 0o012, 0o134, 0o200];
        let tape = decode(&t).unwrap();
        assert_eq!(tape.records, vec![Record::Origin(1), Record::Data(0o1334)]);
        assert_eq!(tape.notes.len(), 1);
        assert_eq!(tape.notes[0].at, 3);
    }

    #[test]
    fn truncated_words() {
        let err = decode(&[0o200, 0o177, 0o200]).unwrap_err();
        assert_eq!(
            err,
            TapeError::Truncated {
                what: "address",
                at: 1
            }
        );
        assert_eq!(err.to_string(), "truncated address at byte 1");
        let err = decode(&[0o177, 0o056, 0o060]).unwrap_err();
        assert_eq!(err.to_string(), "truncated data word at byte 2");
    }

    #[test]
    fn no_data() {
        for t in [&[][..], &[0o200; 9][..], &[0, 0, 0o377, 0o300][..]] {
            assert_eq!(decode(t).unwrap_err(), TapeError::NoData);
        }
    }

    #[test]
    fn junk_after_the_trailer_is_noted() {
        let t = [0o177, 0o056, 0o060, 0o032, 0o200, 0, 0o044, 0o030];
        let tape = decode(&t).unwrap();
        assert_eq!(tape.records.len(), 2);
        assert_eq!(tape.end, 4);
        assert_eq!(tape.notes.len(), 1);
        assert!(
            tape.notes[0]
                .to_string()
                .starts_with("byte 4: frames after the trailer ignored")
        );
    }

    #[test]
    fn label_before_the_leader_is_skipped() {
        let mut t = vec![0o201, 0o102, 0o044, 0o030, 0o044, 0o102, 0o201];
        t.extend([0o200; 8]);
        t.extend([0o177, 0o056, 0o060, 0o032, 0o200]);
        let tape = decode(&t).unwrap();
        assert_eq!(
            tape.records,
            vec![Record::Origin(0o7756), Record::Data(0o6032)]
        );
        assert_eq!(tape.start, 15);
        assert!(tape.notes[0].message.contains("label"));
    }
}
