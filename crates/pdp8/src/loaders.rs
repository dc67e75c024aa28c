//! The bootstrap: the RIM loader toggled in from the front panel, and helpers for loading a
//! decoded tape straight into memory.
//!
//! Cold start on an 8/I with only a Teletype: deposit the 17 words of [`rim_loader`] at
//! 7756–7776, start at 7756 with the BIN loader's RIM tape in the reader; when it has run
//! through, set the switches to [`bin_loader_switches`], start at [`BIN_LOADER_START`] with a
//! BIN tape in the reader; the BIN loader halts with the PC at [`BIN_LOADER_HALT_PC`] and AC =
//! 0000 when the checksum was good.
//!
//! # The RIM loader, word by word
//!
//! A RIM word is four frames: two address frames (channel 7 set on the first) and two data
//! frames. The loader assembles each frame pair in AC: the first frame is shifted left six
//! places (four rotates, a leader test, two more rotates) so that its channel 7 lands in the
//! link and its low six bits in AC bits 0–5; the second frame is ORed into bits 6–11. The link
//! then says whether the word is an address (kept in 7776) or data (stored through 7776).
//! Frames with channel 8 (leader, trailer) fail the SPA test after the first four rotates,
//! which put channel 8 in the sign bit, and are skipped.
//!
//! The two versions differ in how they read a frame: the ASR-33 reader through the KL8/I
//! keyboard IOTs (KRB clears AC itself; KCC restarts the reader), the PR8/I through RSF and
//! `RRB RFC` (which ORs into AC without clearing it, so the leader path goes through
//! `DCA 7776` to clear AC, and the loop re-enters at the skip, since `RFC` has already asked
//! for the next frame).

use crate::tape::Image;

/// Which paper-tape reader a loader reads from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reader {
    /// The ASR-33's reader, through the KL8/I console interface (device 03).
    LowSpeed,
    /// The PR8/I high-speed reader (device 01).
    HighSpeed,
}

/// Where the RIM loader starts (and its first word).
pub const RIM_LOADER_START: u16 = 0o7756;
/// How many words the RIM loader occupies (7756–7776; 7776 is its address scratch word).
pub const RIM_LOADER_LEN: usize = 17;
/// Where DEC's BIN loader is started (7777 holds `JMP 7701`).
pub const BIN_LOADER_START: u16 = 0o7777;
/// The PC after DEC's BIN loader halts at the end of a tape (its HLT is at 7700).
pub const BIN_LOADER_HALT_PC: u16 = 0o7701;

/// The switch register for starting DEC's BIN loader: switch 0 (the leftmost, 4000) up selects
/// the Teletype reader, down the high-speed reader. 7777 and 3777 are the settings DEC's
/// instructions give.
pub fn bin_loader_switches(reader: Reader) -> u16 {
    match reader {
        Reader::LowSpeed => 0o7777,
        Reader::HighSpeed => 0o3777,
    }
}

/// One word of a loader with its source text and what it does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LoaderWord {
    /// Address, 7756–7776.
    pub address: u16,
    /// The octal word to deposit.
    pub word: u16,
    /// PAL-8 source for the word.
    pub source: &'static str,
    /// Why it is there.
    pub comment: &'static str,
}

const fn w(address: u16, word: u16, source: &'static str, comment: &'static str) -> LoaderWord {
    LoaderWord {
        address,
        word,
        source,
        comment,
    }
}

// Encodings, worked out from the instruction formats:
// * IOT 6ddp: device dd, pulses p (1 = skip, 2 = clear, 4 = read/fetch by DEC's convention).
// * JMP to this page: 5000 | 0200 (current page) | offset in page. Page 7600, so 7757 → 5357.
// * DCA 7776: 3000 | 0200 | 0176 = 3376; with I (0400): 3776.
// * CLL RTL: 7000 | 0100 (CLL) | 0006 (RAL 0004 + twice 0002) = 7106; RTL alone 7006.
// * SPA: group 2 7400 | 0100 (SMA) | 0010 (reverse sense) = 7510. SNL: 7400 | 0020 = 7420.
const LOW_SPEED: [LoaderWord; RIM_LOADER_LEN] = [
    w(
        0o7756,
        0o6032,
        "BEG, KCC",
        "clear AC and the keyboard flag; advance the reader",
    ),
    w(0o7757, 0o6031, "KSF", "frame read?"),
    w(0o7760, 0o5357, "JMP .-1", "no: wait"),
    w(
        0o7761,
        0o6036,
        "KRB",
        "AC = frame; clear flag, advance reader",
    ),
    w(0o7762, 0o7106, "CLL RTL", "shift left 2 ..."),
    w(0o7763, 0o7006, "RTL", "... 4: channel 8 now in AC bit 0"),
    w(
        0o7764,
        0o7510,
        "SPA",
        "channel 8 clear (not leader)? then skip",
    ),
    w(0o7765, 0o5357, "JMP BEG+1", "leader or trailer: next frame"),
    w(
        0o7766,
        0o7006,
        "RTL",
        "shift 6 in all: channel 7 in L, bits in AC 0-5",
    ),
    w(0o7767, 0o6031, "KSF", "second frame read?"),
    w(0o7770, 0o5367, "JMP .-1", "no: wait"),
    w(
        0o7771,
        0o6034,
        "KRS",
        "OR it into AC bits 4-11 (its 6 bits in 6-11)",
    ),
    w(0o7772, 0o7420, "SNL", "link set: an address word, skip"),
    w(
        0o7773,
        0o3776,
        "DCA I TEMP",
        "data: store it at the address; AC = 0",
    ),
    w(
        0o7774,
        0o3376,
        "DCA TEMP",
        "keep the address (after data: clears it)",
    ),
    w(0o7775, 0o5356, "JMP BEG", "next word"),
    w(0o7776, 0o0000, "TEMP, 0", "the current address"),
];

const HIGH_SPEED: [LoaderWord; RIM_LOADER_LEN] = [
    w(0o7756, 0o6014, "BEG, RFC", "ask the reader for a frame"),
    w(0o7757, 0o6011, "RSF", "frame read?"),
    w(0o7760, 0o5357, "JMP .-1", "no: wait"),
    w(
        0o7761,
        0o6016,
        "RRB RFC",
        "OR the frame into AC, clear flag; fetch the next",
    ),
    w(0o7762, 0o7106, "CLL RTL", "shift left 2 ..."),
    w(0o7763, 0o7006, "RTL", "... 4: channel 8 now in AC bit 0"),
    w(
        0o7764,
        0o7510,
        "SPA",
        "channel 8 clear (not leader)? then skip",
    ),
    w(
        0o7765,
        0o5374,
        "JMP TEMP-2",
        "leader: through DCA TEMP to clear AC",
    ),
    w(
        0o7766,
        0o7006,
        "RTL",
        "shift 6 in all: channel 7 in L, bits in AC 0-5",
    ),
    w(0o7767, 0o6011, "RSF", "second frame read?"),
    w(0o7770, 0o5367, "JMP .-1", "no: wait"),
    w(
        0o7771,
        0o6016,
        "RRB RFC",
        "OR it into AC; fetch the next frame",
    ),
    w(0o7772, 0o7420, "SNL", "link set: an address word, skip"),
    w(
        0o7773,
        0o3776,
        "DCA I TEMP",
        "data: store it at the address; AC = 0",
    ),
    w(
        0o7774,
        0o3376,
        "DCA TEMP",
        "keep the address (after data: clears it)",
    ),
    w(
        0o7775,
        0o5357,
        "JMP BEG+1",
        "next word (a frame is already on its way)",
    ),
    w(0o7776, 0o0000, "TEMP, 0", "the current address"),
];

/// The RIM loader for `reader`, word by word with its source and comments.
pub fn rim_loader_listing(reader: Reader) -> &'static [LoaderWord; RIM_LOADER_LEN] {
    match reader {
        Reader::LowSpeed => &LOW_SPEED,
        Reader::HighSpeed => &HIGH_SPEED,
    }
}

/// The RIM loader for `reader` as `(address, word)` pairs, 7756 to 7776, in deposit order.
pub fn rim_loader(reader: Reader) -> [(u16, u16); RIM_LOADER_LEN] {
    rim_loader_listing(reader).map(|l| (l.address, l.word))
}

/// The RIM loader as a field-0 memory image.
pub fn rim_loader_image(reader: Reader) -> Image {
    let mut image = Image::new();
    for (address, word) in rim_loader(reader) {
        image.set(0, address, word);
    }
    image
}

/// The field-0 words of an image as `(address, word)`, in address order: what a direct load
/// into a 4K machine deposits. Words in other fields are left out (see [`Image::fields`] to
/// notice them).
pub fn image_words(image: &Image) -> impl Iterator<Item = (u16, u16)> + '_ {
    image.field_words(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::disasm::disassemble;

    #[test]
    fn loaders_occupy_7756_to_7776() {
        for reader in [Reader::LowSpeed, Reader::HighSpeed] {
            let words = rim_loader(reader);
            for (i, &(address, _)) in words.iter().enumerate() {
                assert_eq!(address, 0o7756 + i as u16);
            }
            assert_eq!(words[16], (0o7776, 0));
            assert_eq!(rim_loader_image(reader).len(), 17);
        }
    }

    #[test]
    fn words_match_their_source_text() {
        // The disassembler, applied to each word, must give the listed instruction (with
        // labels and `.`-relative addresses written out as the absolute address).
        let expect_low = [
            "KCC",
            "KSF",
            "JMP 7757",
            "KRB",
            "CLL RTL",
            "RTL",
            "SPA",
            "JMP 7757",
            "RTL",
            "KSF",
            "JMP 7767",
            "KRS",
            "SNL",
            "DCA I 7776",
            "DCA 7776",
            "JMP 7756",
            "AND 0000",
        ];
        let expect_high = [
            "RFC",
            "RSF",
            "JMP 7757",
            "RRB RFC",
            "CLL RTL",
            "RTL",
            "SPA",
            "JMP 7774",
            "RTL",
            "RSF",
            "JMP 7767",
            "RRB RFC",
            "SNL",
            "DCA I 7776",
            "DCA 7776",
            "JMP 7757",
            "AND 0000",
        ];
        for (reader, expect) in [
            (Reader::LowSpeed, expect_low),
            (Reader::HighSpeed, expect_high),
        ] {
            for (l, e) in rim_loader_listing(reader).iter().zip(expect) {
                assert_eq!(disassemble(l.word, l.address), e, "{:04o}", l.address);
            }
        }
    }

    #[test]
    fn front_panel_card_values() {
        // The low-speed loader as printed on the 8/I panel (pdp8-hardware.md §8.1).
        let card = [
            0o6032, 0o6031, 0o5357, 0o6036, 0o7106, 0o7006, 0o7510, 0o5357, 0o7006, 0o6031, 0o5367,
            0o6034, 0o7420, 0o3776, 0o3376, 0o5356, 0o0000,
        ];
        assert_eq!(rim_loader(Reader::LowSpeed).map(|(_, w)| w), card);
        assert_eq!(rim_loader(Reader::HighSpeed)[7], (0o7765, 0o5374));
    }

    #[test]
    fn switches_and_entry_points() {
        assert_eq!(bin_loader_switches(Reader::LowSpeed) & 0o4000, 0o4000);
        assert_eq!(bin_loader_switches(Reader::HighSpeed) & 0o4000, 0);
        assert_eq!(BIN_LOADER_HALT_PC, 0o7701);
    }

    #[test]
    fn image_words_is_field_zero_in_order() {
        let mut image = Image::new();
        image.set(0, 0o300, 3);
        image.set(1, 0o100, 9);
        image.set(0, 0o200, 2);
        let words: Vec<_> = image_words(&image).collect();
        assert_eq!(words, vec![(0o200, 2), (0o300, 3)]);
    }
}
