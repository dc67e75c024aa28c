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

/// The shortest run of leader frames that can end a punched label (see [`super::bin`]).
pub(crate) const LABEL_LEADER_MIN: usize = 8;

/// Whether a tape may begin with a label: its first frame that is not blank (0000) is neither
/// leader (0200) nor a rubout (0377), i.e. something a loader would act on.
pub(crate) fn may_have_label(bytes: &[u8]) -> bool {
    bytes
        .iter()
        .find(|&&b| b != 0)
        .is_some_and(|&b| b != super::LEADER && b != super::RUBOUT)
}

/// The offset just after the first run of at least [`LABEL_LEADER_MIN`] leader frames.
pub(crate) fn after_first_long_leader(bytes: &[u8]) -> Option<usize> {
    let mut run = 0;
    for (i, &b) in bytes.iter().enumerate() {
        if b == super::LEADER {
            run += 1;
        } else {
            if run >= LABEL_LEADER_MIN {
                return Some(i);
            }
            run = 0;
        }
    }
    None
}
