//! BIN and RIM paper-tape frames from tape records (palbart's leader and trailer lengths).

use crate::Record;

const LEADER: u8 = 0o200;
const LEADER_LEN: usize = 240;
const TRAILER_LEN: usize = 8;

/// BIN-loader tape: leader, the records as frames, a 12-bit checksum of the origin and data
/// frames (field frames excluded), and trailer.
pub fn bin_frames(records: &[Record]) -> Vec<u8> {
    let mut out = vec![LEADER; LEADER_LEN];
    let mut sum: u32 = 0;
    for r in records {
        let frames: [u8; 2] = match *r {
            Record::Origin(a) => [0o100 | ((a >> 6) & 0o77) as u8, (a & 0o77) as u8],
            Record::Data(w) => [((w >> 6) & 0o77) as u8, (w & 0o77) as u8],
            Record::Field(f) => {
                out.push(0o300 | ((f & 7) << 3));
                continue;
            }
        };
        sum += u32::from(frames[0]) + u32::from(frames[1]);
        out.extend_from_slice(&frames);
    }
    let sum = sum & 0o7777;
    out.push(((sum >> 6) & 0o77) as u8);
    out.push((sum & 0o77) as u8);
    out.extend(std::iter::repeat_n(LEADER, TRAILER_LEN));
    out
}

/// RIM-loader tape: every word as an origin pair then a data pair. Field records cannot be
/// expressed in RIM and are left out.
pub fn rim_frames(records: &[Record]) -> Vec<u8> {
    let mut out = vec![LEADER; LEADER_LEN];
    let mut addr: u16 = 0;
    for r in records {
        match *r {
            Record::Origin(a) => addr = a & 0o7777,
            Record::Data(w) => {
                out.push(0o100 | ((addr >> 6) & 0o77) as u8);
                out.push((addr & 0o77) as u8);
                out.push(((w >> 6) & 0o77) as u8);
                out.push((w & 0o77) as u8);
                addr = (addr + 1) & 0o7777;
            }
            Record::Field(_) => {}
        }
    }
    out.extend(std::iter::repeat_n(LEADER, TRAILER_LEN));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bin_frames_and_checksum() {
        let t = bin_frames(&[
            Record::Origin(0o200),
            Record::Data(0o7300),
            Record::Field(1),
            Record::Data(0o1234),
        ]);
        assert_eq!(t.len(), 240 + 2 + 2 + 1 + 2 + 2 + 8);
        let body = &t[240..t.len() - 8];
        assert_eq!(
            body,
            &[
                0o102, 0o000, 0o073, 0o000, 0o310, 0o012, 0o034, 0o002, 0o043
            ]
        );
        // Checksum: 0102+0+073+0+012+034 = 0243 -> frames 02, 43.
    }

    #[test]
    fn rim_pairs() {
        let t = rim_frames(&[
            Record::Origin(0o7756),
            Record::Data(0o6032),
            Record::Data(1),
        ]);
        let body = &t[240..t.len() - 8];
        assert_eq!(
            body,
            &[0o177, 0o056, 0o060, 0o032, 0o177, 0o057, 0o000, 0o001]
        );
    }
}
