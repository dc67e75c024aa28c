//! A sparse memory image: what a tape loads, over 8 fields × 4096 words.

use std::collections::BTreeMap;
use std::fmt;

use super::Record;

/// One word's place in the 15-bit (field + 12-bit address) memory space.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Location {
    /// Memory field, 0–7.
    pub field: u8,
    /// Address within the field, 0000–7777.
    pub address: u16,
}

impl Location {
    /// The location of `address` (masked to 12 bits) in `field` (masked to 3 bits).
    pub fn new(field: u8, address: u16) -> Location {
        Location {
            field: field & 7,
            address: address & 0o7777,
        }
    }

    /// The 15-bit extended address, field in the top three bits.
    pub fn extended(self) -> u16 {
        (u16::from(self.field) << 12) | self.address
    }

    /// The location of a 15-bit extended address (higher bits ignored).
    pub fn from_extended(extended: u16) -> Location {
        Location::new(((extended >> 12) & 7) as u8, extended & 0o7777)
    }
}

impl fmt::Display for Location {
    /// `f:aaaa` in octal, e.g. `1:0200`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{:04o}", self.field, self.address)
    }
}

/// One location where two images differ (`None`: the image does not set that word).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Difference {
    /// Where.
    pub location: Location,
    /// The word in the image `diff` was called on.
    pub left: Option<u16>,
    /// The word in the other image.
    pub right: Option<u16>,
}

impl fmt::Display for Difference {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let show = |w: Option<u16>| w.map_or_else(|| "----".to_string(), |w| format!("{w:04o}"));
        write!(
            f,
            "{}: {} vs {}",
            self.location,
            show(self.left),
            show(self.right)
        )
    }
}

/// A sparse memory image: the words a tape sets, by 15-bit location, in address order.
///
/// Words are 12 bits; [`Image::set`] masks them. Locations not set are absent (not zero), so
/// two images compare equal only if they set the same locations to the same words.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Image {
    words: BTreeMap<Location, u16>,
}

impl Image {
    /// An empty image.
    pub fn new() -> Image {
        Image::default()
    }

    /// The image the records load, as a BIN loader would: the load address starts at field 0,
    /// address 0000; a later word at the same location replaces an earlier one.
    pub fn from_records(records: &[Record]) -> Image {
        let mut image = Image::new();
        let mut field = 0u8;
        let mut address = 0u16;
        for record in records {
            match *record {
                Record::Origin(a) => address = a & 0o7777,
                Record::Field(f) => field = f & 7,
                Record::Data(word) => {
                    image.set(field, address, word);
                    address = (address + 1) & 0o7777;
                }
            }
        }
        image
    }

    /// Records that load exactly this image: an origin at the first word and at every gap, a
    /// field record whenever the field changes (none while the image stays in field 0, so a
    /// field-0 image can also be punched in RIM format).
    pub fn to_records(&self) -> Vec<Record> {
        let mut records = Vec::with_capacity(self.words.len() + 8);
        let mut field = 0u8;
        let mut next: Option<Location> = None;
        for (&location, &word) in &self.words {
            if location.field != field {
                records.push(Record::Field(location.field));
                field = location.field;
            }
            if next != Some(location) {
                records.push(Record::Origin(location.address));
            }
            records.push(Record::Data(word));
            // Within a field the load address wraps at 7777, so 7777 is never followed by the
            // next field's 0000 without a new field record and origin.
            next = (location.address < 0o7777).then(|| Location::new(field, location.address + 1));
        }
        records
    }

    /// The word at `address` (12 bits) in `field`, if the image sets it.
    pub fn get(&self, field: u8, address: u16) -> Option<u16> {
        self.words.get(&Location::new(field, address)).copied()
    }

    /// Set the word at `address` in `field` (all masked to their widths); returns the word it
    /// replaces.
    pub fn set(&mut self, field: u8, address: u16, word: u16) -> Option<u16> {
        self.words
            .insert(Location::new(field, address), word & 0o7777)
    }

    /// Remove a word; returns it.
    pub fn remove(&mut self, field: u8, address: u16) -> Option<u16> {
        self.words.remove(&Location::new(field, address))
    }

    /// How many locations the image sets.
    pub fn len(&self) -> usize {
        self.words.len()
    }

    /// Whether the image sets no location.
    pub fn is_empty(&self) -> bool {
        self.words.is_empty()
    }

    /// Every word, in ascending location order (field 0 first).
    pub fn iter(&self) -> impl Iterator<Item = (Location, u16)> + '_ {
        self.words.iter().map(|(&l, &w)| (l, w))
    }

    /// The words of one field, in address order, as `(address, word)`.
    pub fn field_words(&self, field: u8) -> impl Iterator<Item = (u16, u16)> + '_ {
        let field = field & 7;
        self.words
            .range(Location::new(field, 0)..=Location::new(field, 0o7777))
            .map(|(l, &w)| (l.address, w))
    }

    /// The fields that hold at least one word, ascending.
    pub fn fields(&self) -> Vec<u8> {
        let mut fields: Vec<u8> = self.words.keys().map(|l| l.field).collect();
        fields.dedup();
        fields
    }

    /// Every location where `self` and `other` differ, in location order: set in one and not
    /// the other, or set to different words.
    pub fn diff(&self, other: &Image) -> Vec<Difference> {
        let mut out = Vec::new();
        let mut a = self.words.iter().peekable();
        let mut b = other.words.iter().peekable();
        loop {
            let d = match (a.peek(), b.peek()) {
                (None, None) => break,
                (Some(&(&la, &wa)), None) => {
                    a.next();
                    Difference {
                        location: la,
                        left: Some(wa),
                        right: None,
                    }
                }
                (None, Some(&(&lb, &wb))) => {
                    b.next();
                    Difference {
                        location: lb,
                        left: None,
                        right: Some(wb),
                    }
                }
                (Some(&(&la, &wa)), Some(&(&lb, &wb))) => {
                    if la < lb {
                        a.next();
                        Difference {
                            location: la,
                            left: Some(wa),
                            right: None,
                        }
                    } else if lb < la {
                        b.next();
                        Difference {
                            location: lb,
                            left: None,
                            right: Some(wb),
                        }
                    } else {
                        a.next();
                        b.next();
                        if wa == wb {
                            continue;
                        }
                        Difference {
                            location: la,
                            left: Some(wa),
                            right: Some(wb),
                        }
                    }
                }
            };
            out.push(d);
        }
        out
    }
}

impl FromIterator<(Location, u16)> for Image {
    fn from_iter<I: IntoIterator<Item = (Location, u16)>>(iter: I) -> Image {
        let mut image = Image::new();
        for (l, w) in iter {
            image.set(l.field, l.address, w);
        }
        image
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_follow_origin_and_step_with_wrap() {
        let image = Image::from_records(&[
            Record::Origin(0o7776),
            Record::Data(1),
            Record::Data(2),
            Record::Data(3),
            Record::Field(2),
            Record::Origin(0o200),
            Record::Data(0o17777), // masked to 7777
        ]);
        assert_eq!(image.len(), 4);
        assert_eq!(image.get(0, 0o7776), Some(1));
        assert_eq!(image.get(0, 0o7777), Some(2));
        assert_eq!(image.get(0, 0), Some(3), "address wraps within the field");
        assert_eq!(image.get(2, 0o200), Some(0o7777));
        assert_eq!(image.get(1, 0o200), None);
        assert_eq!(image.fields(), vec![0, 2]);
    }

    #[test]
    fn later_words_replace_earlier() {
        let image = Image::from_records(&[
            Record::Origin(0o10),
            Record::Data(5),
            Record::Origin(0o10),
            Record::Data(6),
        ]);
        assert_eq!(image.len(), 1);
        assert_eq!(image.get(0, 0o10), Some(6));
    }

    #[test]
    fn to_records_puts_origins_at_gaps_and_fields_at_changes() {
        let mut image = Image::new();
        image.set(0, 0o200, 0o7300);
        image.set(0, 0o201, 0o1234);
        image.set(0, 0o300, 0o5200);
        image.set(0, 0o7777, 1);
        image.set(1, 0o0, 2);
        let records = image.to_records();
        assert_eq!(
            records,
            vec![
                Record::Origin(0o200),
                Record::Data(0o7300),
                Record::Data(0o1234),
                Record::Origin(0o300),
                Record::Data(0o5200),
                Record::Origin(0o7777),
                Record::Data(1),
                Record::Field(1),
                Record::Origin(0),
                Record::Data(2),
            ]
        );
        assert_eq!(Image::from_records(&records), image);
    }

    #[test]
    fn diff_lists_every_disagreement_in_order() {
        let mut a = Image::new();
        let mut b = Image::new();
        a.set(0, 1, 0o1111);
        b.set(0, 1, 0o1111);
        a.set(0, 2, 0o2222);
        b.set(0, 2, 0o2223);
        a.set(1, 5, 7);
        b.set(0, 3, 4);
        let d = a.diff(&b);
        assert_eq!(
            d,
            vec![
                Difference {
                    location: Location::new(0, 2),
                    left: Some(0o2222),
                    right: Some(0o2223)
                },
                Difference {
                    location: Location::new(0, 3),
                    left: None,
                    right: Some(4)
                },
                Difference {
                    location: Location::new(1, 5),
                    left: Some(7),
                    right: None
                },
            ]
        );
        assert_eq!(d[0].to_string(), "0:0002: 2222 vs 2223");
        assert_eq!(d[1].to_string(), "0:0003: ---- vs 0004");
        assert!(a.diff(&a).is_empty());
    }

    #[test]
    fn location_extended_round_trip() {
        let l = Location::new(5, 0o1234);
        assert_eq!(l.extended(), 0o51234);
        assert_eq!(Location::from_extended(0o51234), l);
        assert_eq!(l.to_string(), "5:1234");
    }
}
