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
//!
//! # How [`decode`] reads a tape
//!
//! * **Leader.** Frames 0000 (blank tape) and 0200 are skipped, as are comments; a field frame
//!   there still selects the field. The first frame in 0001–0177 starts the code. Inside the
//!   code a 0000 frame is data, not blank tape.
//! * **Label.** If the tape's first non-blank frame is neither 0200 nor 0377, it may start with
//!   a punched label (letters drawn in holes, which look like arbitrary frames). The decoder
//!   then reads the tape both from its start and from after its first run of at least 8 leader
//!   frames. The start wins if it gives a good checksum (a tape punched without leader);
//!   otherwise the code after that leader is used if it holds a word, and the skipped label is
//!   reported in a [`Note`].
//! * **End.** After each word the decoder looks at the next frame (skipping comments and field
//!   frames): if it is 0200 the word just read was the checksum. A tape that simply ends is
//!   treated the same way, with a note saying the trailer is missing.
//! * **Sections.** After a trailer the decoder looks for another leader → trailer segment.
//!   Segments that decode become further [`BinSection`]s (loaders load only the first unless
//!   told otherwise); anything else after the trailer is ignored and reported in a note, as a
//!   loader stops at the trailer.
//! * **Field frames** are frames 0201–0376 (SIMH's rule): the field is bits 3–5. A frame not of
//!   the form `11fff000` is accepted the same way, with a note.

use super::frames::{after_first_long_leader, may_have_label, push_leader, word_frames};
use super::{Image, LEADER, Note, PunchOptions, RUBOUT, Record, TapeError};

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
///
/// Readers (DEC's, SIMH's and [`decode`]) skip 0000 frames in the leader, so the records should
/// start with an origin (or field settings and then an origin), as assemblers punch them: a
/// tape whose first word is data 0000 loses its first frames to the leader, and a tape with
/// no word at all (checksum 0000 alone) reads back as blank tape.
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

/// One leader → trailer segment of a BIN tape.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BinSection {
    /// The origins, data words and field settings, in tape order (the checksum word is not
    /// among them).
    pub records: Vec<Record>,
    /// The 12-bit sum of the origin and data frames read.
    pub computed_checksum: u16,
    /// The checksum word punched before the trailer.
    pub stored_checksum: u16,
    /// Byte offset of the first frame of the first word.
    pub start: usize,
    /// Byte offset of the checksum word's first frame.
    pub checksum_at: usize,
    /// Byte offset of the first trailer frame (the tape's length if it has no trailer); the
    /// search for a further section starts here.
    pub end: usize,
}

impl BinSection {
    /// Whether the stored checksum matches the computed one.
    pub fn checksum_ok(&self) -> bool {
        self.computed_checksum == self.stored_checksum
    }

    /// The memory this section loads (starting in field 0 at address 0000).
    pub fn image(&self) -> Image {
        Image::from_records(&self.records)
    }

    /// The checksum error for this section, if its checksum is bad.
    pub fn checksum_error(&self) -> Option<TapeError> {
        (!self.checksum_ok()).then_some(TapeError::Checksum {
            computed: self.computed_checksum,
            stored: self.stored_checksum,
            at: self.checksum_at,
        })
    }
}

/// A decoded BIN tape: its first section, any further sections, and what the decoder noticed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BinTape {
    /// The first leader → trailer segment: what DEC's loader loads from this tape.
    pub first: BinSection,
    /// Further segments after the first trailer, in tape order.
    pub more: Vec<BinSection>,
    /// Labels, junk after the trailer, a missing trailer and other oddities worked around.
    pub notes: Vec<Note>,
}

impl BinTape {
    /// The first section's records.
    pub fn records(&self) -> &[Record] {
        &self.first.records
    }

    /// Every section, first one first.
    pub fn sections(&self) -> impl Iterator<Item = &BinSection> {
        std::iter::once(&self.first).chain(&self.more)
    }

    /// The memory the first section loads.
    pub fn image(&self) -> Image {
        self.first.image()
    }

    /// The memory all sections load, one after the other (each starting in field 0), whatever
    /// their checksums: a later section overwrites what an earlier one loaded.
    pub fn image_all(&self) -> Image {
        let mut image = Image::new();
        for section in self.sections() {
            for (l, w) in section.image().iter() {
                image.set(l.field, l.address, w);
            }
        }
        image
    }
}

/// Decode a BIN tape and check the first section's checksum (see the module notes for the
/// rules). Later sections are returned whatever their checksums; see
/// [`BinSection::checksum_ok`].
pub fn decode(bytes: &[u8]) -> Result<BinTape, TapeError> {
    let tape = decode_unchecked(bytes)?;
    match tape.first.checksum_error() {
        Some(e) => Err(e),
        None => Ok(tape),
    }
}

/// Decode a BIN tape like [`decode`], but return it even if the first section's checksum is
/// wrong (to look at a damaged tape). Structural errors are still errors.
pub fn decode_unchecked(bytes: &[u8]) -> Result<BinTape, TapeError> {
    let mut notes = Vec::new();
    let from_start = decode_from(bytes, 0);
    let first = if may_have_label(bytes) && !from_start.as_ref().is_ok_and(|s| s.0.checksum_ok()) {
        let after_label = after_first_long_leader(bytes)
            .map(|at| (at, decode_from(bytes, at)))
            .and_then(|(at, r)| r.ok().map(|s| (at, s)));
        match after_label {
            Some((at, section)) => {
                notes.push(Note {
                    at: 0,
                    message: format!(
                        "skipped a label or junk before the leader that ends at byte {at}"
                    ),
                });
                section
            }
            None => from_start?,
        }
    } else {
        from_start?
    };
    let (first, first_notes) = first;
    notes.extend(first_notes);
    let mut more = Vec::new();
    let mut at = first.end;
    loop {
        match decode_section(bytes, at) {
            Ok(Some((section, section_notes))) => {
                at = section.end;
                more.push(section);
                notes.extend(section_notes);
            }
            Ok(None) => {
                if bytes[at..].iter().any(|&b| b != 0 && b != LEADER) {
                    notes.push(Note {
                        at,
                        message: "frames after the trailer hold no data (ignored)".to_string(),
                    });
                }
                break;
            }
            Err(e) => {
                notes.push(Note {
                    at,
                    message: format!("junk after the trailer ignored ({e})"),
                });
                break;
            }
        }
    }
    Ok(BinTape { first, more, notes })
}

/// The first section at or after `at`, or `NoData`.
fn decode_from(bytes: &[u8], at: usize) -> Result<(BinSection, Vec<Note>), TapeError> {
    decode_section(bytes, at)?.ok_or(TapeError::NoData)
}

/// What the frame reader hands the word reader.
enum Frame {
    /// A frame in 0000–0177 at this offset.
    Code(u8, usize),
    /// A 0200 frame at this offset.
    Leader(usize),
    /// A field frame (0201–0376), with the field it selects.
    Field(u8),
    /// The end of the tape.
    End,
}

/// Reads frames, skipping comments.
struct Frames<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl Frames<'_> {
    fn next(&mut self, notes: &mut Vec<Note>) -> Result<Frame, TapeError> {
        loop {
            let Some(&b) = self.bytes.get(self.pos) else {
                return Ok(Frame::End);
            };
            let at = self.pos;
            self.pos += 1;
            return Ok(match b {
                RUBOUT => {
                    match self.bytes[self.pos..].iter().position(|&c| c == RUBOUT) {
                        Some(n) => self.pos += n + 1,
                        None => return Err(TapeError::UnterminatedComment { start: at }),
                    }
                    continue;
                }
                LEADER => Frame::Leader(at),
                0..=0o177 => Frame::Code(b, at),
                _ => {
                    if b & 0o307 != 0o300 {
                        notes.push(Note {
                            at,
                            message: format!(
                                "frame {b:03o} read as a field setting (field {})",
                                (b >> 3) & 7
                            ),
                        });
                    }
                    Frame::Field((b >> 3) & 7)
                }
            });
        }
    }
}

/// A word read from the tape, not yet known to be data or the checksum.
struct Word {
    origin: bool,
    value: u16,
    /// Sum of its two frames, for the checksum.
    frame_sum: u16,
    at: usize,
}

impl Word {
    fn record(&self) -> Record {
        if self.origin {
            Record::Origin(self.value)
        } else {
            Record::Data(self.value)
        }
    }
}

/// Decode one section starting at `start`: `None` if the tape holds no word from there on.
fn decode_section(
    bytes: &[u8],
    start: usize,
) -> Result<Option<(BinSection, Vec<Note>)>, TapeError> {
    let mut notes = Vec::new();
    let mut frames = Frames { bytes, pos: start };
    let mut records = Vec::new();
    // Leader: skip blank and leader frames; field frames still count.
    let first = loop {
        match frames.next(&mut notes)? {
            Frame::End => return Ok(None),
            Frame::Leader(_) | Frame::Code(0, _) => {}
            Frame::Field(f) => records.push(Record::Field(f)),
            Frame::Code(c, at) => break (c, at),
        }
    };
    let section_start = first.1;
    let mut sum = 0u16;
    let mut pending: Option<Word> = None;
    // Field frames read after `pending`: they follow it in the records.
    let mut pending_fields: Vec<Record> = Vec::new();
    let mut seen_origin = false;
    let mut next_first = Some(first);
    let end = loop {
        let (high, at) = match next_first.take() {
            Some(f) => f,
            None => {
                match frames.next(&mut notes)? {
                    Frame::Code(c, at) => (c, at),
                    Frame::Field(f) => {
                        pending_fields.push(Record::Field(f));
                        continue;
                    }
                    Frame::Leader(trailer) => break trailer,
                    Frame::End => {
                        notes.push(Note {
                        at: bytes.len(),
                        message: "tape ends without a trailer; its last word is taken as the checksum".to_string(),
                    });
                        break bytes.len();
                    }
                }
            }
        };
        let origin = high & 0o100 != 0;
        let what = if origin { "origin" } else { "data word" };
        let low = loop {
            match frames.next(&mut notes)? {
                Frame::Code(c, _) => break c,
                // A field frame between the two halves of a word still selects the field.
                Frame::Field(f) => pending_fields.push(Record::Field(f)),
                Frame::Leader(_) | Frame::End => return Err(TapeError::Truncated { what, at }),
            }
        };
        if low & 0o100 != 0 {
            notes.push(Note {
                at: at + 1,
                message: format!("second frame {low:03o} of a word has channel 7 set (ignored)"),
            });
        }
        let word = Word {
            origin,
            value: (u16::from(high & 0o77) << 6) | u16::from(low & 0o77),
            frame_sum: u16::from(high) + u16::from(low),
            at,
        };
        if let Some(prev) = pending.replace(word) {
            commit(&prev, &mut records, &mut sum, &mut seen_origin, &mut notes);
        }
        // Field frames read since the previous word act after it (just committed) and before
        // this one.
        records.append(&mut pending_fields);
    };
    // `pending` holds at least the first word: it is the checksum.
    let Some(check) = pending else {
        return Ok(None);
    };
    if check.origin {
        // OS/8 PAL8 before its March 1975 patch ("fixed 7th level checksum bit") punched the
        // checksum's high frame with channel 7 set. A loader knows the checksum only by the
        // trailer after it, so DEC's BIN loader takes it all the same: accept it when the value
        // matches, and say so. A mismatch is reported as the origin it looks like.
        if check.value != sum & 0o7777 {
            return Err(TapeError::OriginAsChecksum {
                origin: check.value,
                at: check.at,
            });
        }
        notes.push(Note {
            at: check.at,
            message: "the checksum's first frame has channel 7 set (as OS/8 PAL8 punched it \
                      before March 1975); taken as the checksum"
                .into(),
        });
    }
    records.append(&mut pending_fields);
    Ok(Some((
        BinSection {
            records,
            computed_checksum: sum & 0o7777,
            stored_checksum: check.value,
            start: section_start,
            checksum_at: check.at,
            end,
        },
        notes,
    )))
}

fn commit(
    word: &Word,
    records: &mut Vec<Record>,
    sum: &mut u16,
    seen_origin: &mut bool,
    notes: &mut Vec<Note>,
) {
    if word.origin {
        *seen_origin = true;
    } else if !*seen_origin {
        *seen_origin = true;
        notes.push(Note {
            at: word.at,
            message: "data before any origin: loaded from 0000".to_string(),
        });
    }
    *sum = sum.wrapping_add(word.frame_sum);
    records.push(word.record());
}

/// Punch an image as a BIN tape ([`Image::to_records`], then [`encode`]).
pub fn encode_image(image: &Image, options: &PunchOptions) -> Vec<u8> {
    encode(&image.to_records(), options)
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

    // ---- decoding ----

    /// `n` leader frames.
    fn leader(n: usize) -> Vec<u8> {
        vec![0o200; n]
    }

    /// A small tape: origin 0200, data 7300 1234; checksum 0102+0073+0012+0034 = 0243.
    fn small_tape() -> Vec<u8> {
        let mut t = leader(4);
        t.extend([0o102, 0o000, 0o073, 0o000, 0o012, 0o034, 0o002, 0o043]);
        t.extend(leader(4));
        t
    }

    #[test]
    fn decodes_a_hand_made_tape() {
        let tape = decode(&small_tape()).unwrap();
        assert_eq!(
            tape.records(),
            &[
                Record::Origin(0o200),
                Record::Data(0o7300),
                Record::Data(0o1234)
            ]
        );
        assert_eq!(tape.first.computed_checksum, 0o243);
        assert_eq!(tape.first.stored_checksum, 0o243);
        assert_eq!(tape.first.start, 4);
        assert_eq!(tape.first.checksum_at, 10);
        assert_eq!(tape.first.end, 12);
        assert!(tape.more.is_empty());
        assert!(tape.notes.is_empty(), "{:?}", tape.notes);
        let image = tape.image();
        assert_eq!(image.get(0, 0o200), Some(0o7300));
        assert_eq!(image.get(0, 0o201), Some(0o1234));
        assert_eq!(image.len(), 2);
    }

    #[test]
    fn bad_checksum_is_reported_with_both_values_and_where() {
        let mut t = small_tape();
        t[11] = 0o044; // stored checksum 0244
        let err = decode(&t).unwrap_err();
        assert_eq!(
            err,
            TapeError::Checksum {
                computed: 0o243,
                stored: 0o244,
                at: 10
            }
        );
        assert_eq!(
            err.to_string(),
            "checksum 0243, tape says 0244 (checksum word at byte 10)"
        );
        // The unchecked reader still hands back the records.
        let tape = decode_unchecked(&t).unwrap();
        assert!(!tape.first.checksum_ok());
        assert_eq!(tape.records().len(), 3);
    }

    #[test]
    fn field_frames_select_fields_and_stay_out_of_the_checksum() {
        let mut t = leader(2);
        // field 2 in the leader, origin 0010, data 0001, field 3 between the halves of the
        // next word, data 0002; checksum 0100+0010+0000+0001+0000+0002 = 0113.
        t.extend([
            0o320, 0o100, 0o010, 0o000, 0o001, 0o000, 0o330, 0o002, 0o001, 0o013,
        ]);
        t.extend(leader(2));
        let tape = decode(&t).unwrap();
        assert_eq!(
            tape.records(),
            &[
                Record::Field(2),
                Record::Origin(0o10),
                Record::Data(1),
                Record::Field(3),
                Record::Data(2)
            ]
        );
        let image = tape.image();
        assert_eq!(image.get(2, 0o10), Some(1));
        assert_eq!(image.get(3, 0o11), Some(2));
        assert!(tape.notes.is_empty());
    }

    #[test]
    fn comments_are_skipped_anywhere() {
        let mut t = vec![0o377, 0o102, 0o044, 0o377]; // a comment before the leader
        t.extend(leader(3));
        t.extend([0o102, 0o377, 0o001, 0o200, 0o377, 0o000]); // comment inside a word
        t.extend([0o005, 0o005, 0o377, 0o377, 0o001, 0o014]); // an empty comment
        t.extend(leader(1));
        // checksum 0102 + 0000 + 0005 + 0005 = 0114
        let tape = decode(&t).unwrap();
        assert_eq!(
            tape.records(),
            &[Record::Origin(0o200), Record::Data(0o505)]
        );
        assert_eq!(tape.first.stored_checksum, 0o114);
    }

    #[test]
    fn zero_frames_are_blank_in_the_leader_but_data_in_the_code() {
        let mut t = vec![0, 0, 0];
        t.extend(leader(2));
        t.extend([0, 0]);
        // origin 0000, data 0000, data 0000; checksum 0100
        t.extend([0o100, 0, 0, 0, 0, 0, 0o001, 0o000]);
        t.extend(leader(2));
        let tape = decode(&t).unwrap();
        assert_eq!(
            tape.records(),
            &[Record::Origin(0), Record::Data(0), Record::Data(0)]
        );
        assert_eq!(tape.first.start, 7);
    }

    #[test]
    fn truncated_origin_before_the_trailer() {
        let mut t = leader(3);
        t.push(0o102);
        t.extend(leader(3));
        let err = decode(&t).unwrap_err();
        assert_eq!(
            err,
            TapeError::Truncated {
                what: "origin",
                at: 3
            }
        );
        assert_eq!(err.to_string(), "truncated origin at byte 3");
    }

    #[test]
    fn truncated_data_word_at_the_end_of_the_tape() {
        let mut t = leader(1);
        t.extend([0o102, 0o000, 0o012]);
        assert_eq!(
            decode(&t).unwrap_err().to_string(),
            "truncated data word at byte 3"
        );
    }

    #[test]
    fn unterminated_comment() {
        let mut t = small_tape();
        t.truncate(8);
        t.extend([0o377, 0o001, 0o002]);
        let err = decode(&t).unwrap_err();
        assert_eq!(err, TapeError::UnterminatedComment { start: 8 });
        assert_eq!(
            err.to_string(),
            "tape ends inside a comment started at byte 8"
        );
    }

    #[test]
    fn no_data() {
        for t in [
            vec![],
            leader(20),
            vec![0; 5],
            vec![0o200, 0o377, 0o001, 0o377, 0o200],
            vec![0o300],
        ] {
            assert_eq!(decode(&t).unwrap_err(), TapeError::NoData, "{t:?}");
        }
        assert_eq!(TapeError::NoData.to_string(), "no data on tape");
    }

    #[test]
    fn origin_where_the_checksum_should_be() {
        let mut t = leader(1);
        t.extend([0o102, 0o000, 0o001, 0o001, 0o103, 0o000]);
        t.extend(leader(1));
        let err = decode(&t).unwrap_err();
        assert_eq!(
            err,
            TapeError::OriginAsChecksum {
                origin: 0o300,
                at: 5
            }
        );
    }

    #[test]
    fn a_checksum_punched_with_channel_7_is_accepted_when_it_matches() {
        // Origin 0200, data 0101: the sum of the frames is 0102 + 0000 + 0001 + 0001 = 0104,
        // punched as 0101 0004 (channel 7 on the high frame) the way old PAL8 did.
        let mut t = leader(4);
        t.extend([0o102, 0o000, 0o001, 0o001, 0o101, 0o004]);
        t.extend(leader(4));
        let tape = decode(&t).expect("accepted");
        assert_eq!(tape.first.stored_checksum, 0o104);
        assert!(tape.notes.iter().any(|n| n.message.contains("channel 7")));
        assert_eq!(tape.image().get(0, 0o200), Some(0o101));
    }

    #[test]
    fn missing_trailer_is_a_note() {
        let mut t = small_tape();
        t.truncate(12);
        let tape = decode(&t).unwrap();
        assert_eq!(tape.records().len(), 3);
        assert_eq!(tape.notes.len(), 1);
        assert_eq!(tape.notes[0].at, 12);
        assert!(tape.notes[0].message.contains("without a trailer"));
    }

    #[test]
    fn label_before_the_leader_is_skipped_with_a_note() {
        // An "X" punched as a label, blank tape, then the real tape.
        let mut t = vec![0o201, 0o102, 0o044, 0o030, 0o044, 0o102, 0o201, 0, 0];
        t.extend(small_tape().iter().skip(4)); // drop its 4-frame leader...
        let mut t2 = t[..9].to_vec();
        t2.extend(leader(10)); // ...and give it a long one
        t2.extend(&t[9..]);
        let tape = decode(&t2).unwrap();
        assert_eq!(
            tape.records(),
            &[
                Record::Origin(0o200),
                Record::Data(0o7300),
                Record::Data(0o1234)
            ]
        );
        assert_eq!(tape.first.start, 19);
        assert!(tape.notes[0].message.contains("label"), "{:?}", tape.notes);
        assert_eq!(
            tape.notes[0].to_string(),
            "byte 0: skipped a label or junk before the leader that ends at byte 19"
        );
    }

    #[test]
    fn leaderless_tape_with_good_checksum_is_read_from_its_start() {
        let t = small_tape()[4..].to_vec();
        let tape = decode(&t).unwrap();
        assert_eq!(tape.first.start, 0);
        assert!(tape.notes.is_empty());
    }

    #[test]
    fn junk_after_the_trailer_is_ignored_and_noted() {
        let mut t = small_tape();
        t.extend([0, 0, 0o377, 0o201, 0o102, 0o044]); // an open comment
        let tape = decode(&t).unwrap();
        assert!(tape.more.is_empty());
        assert_eq!(tape.notes.len(), 1);
        assert_eq!(tape.notes[0].at, 12);
        assert!(
            tape.notes[0].message.contains("comment started at byte 18"),
            "{}",
            tape.notes[0]
        );

        let mut t = small_tape();
        t.extend([0o377, 0o001, 0o377, 0o261]); // a closed comment and a field frame
        let tape = decode(&t).unwrap();
        assert_eq!(tape.notes.len(), 1, "{:?}", tape.notes);
        assert_eq!(
            tape.notes[0].to_string(),
            "byte 12: frames after the trailer hold no data (ignored)"
        );
    }

    #[test]
    fn several_sections() {
        let mut t = small_tape();
        // second section: field 1, origin 0400, data 0007; checksum 0104 + 0007 = 0113
        t.extend([0o310, 0o104, 0o000, 0o000, 0o007, 0o001, 0o013]);
        t.extend(leader(3));
        // third section with a bad checksum
        t.extend([0o104, 0o001, 0o000, 0o001, 0o000, 0o000]);
        let tape = decode(&t).unwrap();
        assert_eq!(tape.more.len(), 2);
        assert_eq!(
            tape.more[0].records,
            vec![Record::Field(1), Record::Origin(0o400), Record::Data(7)]
        );
        assert!(tape.more[0].checksum_ok());
        assert!(!tape.more[1].checksum_ok());
        assert_eq!(tape.more[1].stored_checksum, 0);
        assert_eq!(tape.more[1].computed_checksum, 0o106); // 0104 + 0001 + 0000 + 0001
        assert_eq!(tape.image().len(), 2, "only the first section by default");
        let all = tape.image_all();
        assert_eq!(all.get(1, 0o400), Some(7));
        assert_eq!(all.get(0, 0o401), Some(1), "each section starts in field 0");
        assert_eq!(tape.sections().count(), 3);
    }

    #[test]
    fn odd_frames_are_noted() {
        let mut t = leader(1);
        // data before any origin; odd field frame 0201 (field 0); second frame with channel 7
        t.extend([0o001, 0o002, 0o201, 0o102, 0o100, 0o002, 0o005]);
        t.extend(leader(1));
        let tape = decode(&t).unwrap();
        assert_eq!(
            tape.records(),
            &[Record::Data(0o102), Record::Field(0), Record::Origin(0o200)]
        );
        let messages: Vec<String> = tape.notes.iter().map(|n| n.to_string()).collect();
        assert_eq!(messages.len(), 3, "{messages:?}");
        assert!(messages.iter().any(|m| m.starts_with("byte 3: frame 201")));
        assert!(
            messages
                .iter()
                .any(|m| m.starts_with("byte 5: second frame 100"))
        );
        assert!(
            messages
                .iter()
                .any(|m| m.starts_with("byte 1: data before any origin"))
        );
    }
}
