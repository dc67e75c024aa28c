//! Frame-level helpers shared by the BIN and RIM formats.

/// Channel 7: marks the first frame of an origin (BIN) or address (RIM) word.
pub(crate) const CHANNEL_7: u8 = 0o100;

/// The two frames of a 12-bit word, high six bits first; `origin` sets channel 7 on the first.
pub(crate) fn word_frames(word: u16, origin: bool) -> [u8; 2] {
    let high = ((word >> 6) & 0o77) as u8;
    let low = (word & 0o77) as u8;
    [if origin { high | CHANNEL_7 } else { high }, low]
}

/// Append `n` leader/trailer frames.
pub(crate) fn push_leader(out: &mut Vec<u8>, n: usize) {
    out.extend(std::iter::repeat_n(super::LEADER, n));
}
