//! The tape readers against DEC's own tapes (read from `MAINDEC_DIR`, never copied into the
//! repository). Ignored when the build script finds no tapes.

#[path = "shared/maindec_dir.rs"]
mod maindec_dir;
use maindec_dir::maindec_dir;

use pdp8::tape::{self, Format, Record, bin, rim};

fn read(name: &str) -> Vec<u8> {
    let path = maindec_dir().join(name);
    std::fs::read(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

/// Every BIN tape in the README's tables, with its documented start address.
const BIN_TAPES: &[(&str, u16)] = &[
    ("maindec-8i-d01c-pb.bin", 0o144),
    ("maindec-8i-d02b-pb.bin", 0o201),
    ("maindec-08-d02b-pb.bin", 0o200),
    ("maindec-08-d04b-pb.bin", 0o200),
    ("maindec-08-d05b-pt.bin", 0o200),
    ("maindec-08-d07b-pb.bin", 0o37),
    ("maindec-8i-d0aa-pb.bin", 0o200),
    ("maindec-8e-d0ab-pb.bin", 0o200),
    ("maindec-8e-d0bb-pb.bin", 0o200),
    ("maindec-8e-d0cc-pb.bin", 0o200),
    ("maindec-8e-d0db-pb.bin", 0o200),
    ("maindec-8e-d0eb-pb.bin", 0o200),
    ("maindec-8e-d0fc-pb.bin", 0o200),
    ("maindec-8e-d0gc-pb.bin", 0o200),
];

#[test]
#[cfg_attr(not(maindec), ignore = "DEC tapes not found: set MAINDEC_DIR")]
fn every_maindec_bin_tape_decodes_with_a_good_checksum() {
    let dir = maindec_dir();
    let mut on_disk: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".bin"))
        .collect();
    on_disk.sort();
    let mut listed: Vec<String> = BIN_TAPES.iter().map(|(n, _)| n.to_string()).collect();
    listed.sort();
    assert_eq!(on_disk, listed, "the corpus changed: update BIN_TAPES");

    for &(name, start) in BIN_TAPES {
        let bytes = read(name);
        let tape = bin::decode(&bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(tape.first.checksum_ok(), "{name}");
        assert!(tape.more.is_empty(), "{name}: one section expected");
        assert!(
            matches!(tape.records().first(), Some(Record::Origin(_))),
            "{name}: a DEC tape starts with an origin"
        );
        let image = tape.image();
        assert!(
            image.get(0, start).is_some(),
            "{name}: the documented start address {start:04o} is not loaded"
        );
        assert!(image.len() > 100, "{name}: only {} words", image.len());
        assert_eq!(tape::detect(&bytes), Format::Bin, "{name}");
        assert!(
            rim::decode(&bytes).map_or(true, |t| !t.is_strict()),
            "{name}"
        );
        let loaded = tape::load(&bytes).unwrap();
        assert_eq!(loaded.format, Format::Bin);
        assert_eq!(loaded.image, image);
        // The 8/E tapes carry a punched label in comments after the trailer.
        if name.starts_with("maindec-8e") {
            assert!(
                tape.notes
                    .iter()
                    .any(|n| n.message.contains("after the trailer")),
                "{name}: {:?}",
                tape.notes
            );
        }
        // Re-punching the records reproduces the section's code frames exactly.
        let repunched = bin::encode(
            tape.records(),
            &bin::BinOptions {
                leader: 0,
                trailer: 0,
            },
        );
        assert_eq!(
            repunched[..],
            bytes[tape.first.start..tape.first.end],
            "{name}: re-encoding differs"
        );
    }
}

#[test]
#[cfg_attr(not(maindec), ignore = "DEC tapes not found: set MAINDEC_DIR")]
fn the_bin_loader_tape_is_rim_and_fills_the_last_page() {
    let bytes = read("dec-08-lbaa-pm");
    assert_eq!(tape::detect(&bytes), Format::Rim);
    let tape = rim::decode(&bytes).unwrap();
    assert!(tape.is_strict());
    assert!(tape.notes.is_empty(), "{:?}", tape.notes);
    let image = tape.image();
    assert!(!image.is_empty());
    for (location, _) in image.iter() {
        assert_eq!(location.field, 0);
        assert!(
            (0o7600..=0o7777).contains(&location.address),
            "word outside 7600-7777 at {location}"
        );
    }
    assert_eq!(image.get(0, 0o7777), Some(0o5301), "7777 = JMP 7701");
    let loaded = tape::load(&bytes).unwrap();
    assert_eq!(loaded.format, Format::Rim);
    assert_eq!(loaded.image, image);
    // A BIN reading fails on it (or at least never with a good checksum).
    assert!(bin::decode(&bytes).is_err());
}
