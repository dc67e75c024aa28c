//! DEC-binary harness: pal8's default (DEC PAL8) mode against binaries made by DEC's own PAL8.
//!
//! Set `PAL_DEC_CORPUS_DIR` to a corpus in the same layout as the palbart one
//! (`src/NAME.ext`, `ref/NAME.bin`, `MANIFEST.tsv` with name and file in its first two
//! columns), where `ref/` holds binaries made by DEC's PAL8 or DEC's punched tapes: OS/8 V3D
//! handlers from DEC's distribution DECtapes, PAL8-built U/W FOCAL overlays, MAINDEC tapes.
//! Every source is assembled in the default mode and its memory image compared with the one
//! `pdp8::tape` decodes from DEC's tape. Only images are compared: DEC's frame order, leader
//! and padding differ from palbart's. A summary table is printed; the test fails if any image
//! differs or if pal8 reports an error (DEC's PAL8 assembled all of them cleanly).
//!
//! Run with `PAL_DEC_CORPUS_DIR=/tmp/pal-corpus-dec cargo test --release -p pal8 --test
//! dec_binaries -- --ignored --nocapture`.

#![allow(clippy::print_stdout, clippy::print_stderr)]

use std::path::Path;

use pdp8::tape::bin;

fn manifest(dir: &Path) -> Vec<(String, String)> {
    let text = std::fs::read_to_string(dir.join("MANIFEST.tsv")).unwrap_or_default();
    let mut rows: Vec<(String, String)> = text
        .lines()
        .skip(1)
        .filter_map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            (f.len() >= 2).then(|| (f[0].to_string(), f[1].to_string()))
        })
        .collect();
    rows.sort();
    rows
}

/// OS/8 PAL8 before its "7TH LEVEL CHECKSUM BIT" patch (PAL8.PA's change list, March 1975)
/// punched the checksum's high frame with the 0100 bit set, so it looks like an origin (the
/// U/W FOCAL overlays end `141 001` for a checksum of 4101). DEC's BIN loader takes the last
/// word before the trailer as the checksum whatever its frame type; `pdp8::tape::bin` refuses
/// it, so clear that bit here: skip the padding after the trailer (^Z and zeros), then the
/// trailer, and the high frame of the word before it.
fn repair_checksum_frame(tape: &[u8]) -> Option<Vec<u8>> {
    let mut end = tape.len();
    while end > 0 && tape[end - 1] != 0o200 {
        end -= 1;
    }
    while end > 0 && tape[end - 1] == 0o200 {
        end -= 1;
    }
    let high = end.checked_sub(2)?;
    (tape[high] & 0o300 == 0o100).then(|| {
        let mut t = tape.to_vec();
        t[high] &= 0o077;
        t
    })
}

#[test]
#[ignore = "needs PAL_DEC_CORPUS_DIR (sources with binaries made by DEC's PAL8); run with --ignored"]
fn dec_memory_images_match() {
    let Ok(dir) = std::env::var("PAL_DEC_CORPUS_DIR") else {
        eprintln!(
            "PAL_DEC_CORPUS_DIR is not set: skipping the DEC-binary comparison (nothing checked)"
        );
        return;
    };
    let dir = Path::new(&dir);
    let entries = manifest(dir);
    assert!(
        !entries.is_empty(),
        "no MANIFEST.tsv entries in {}",
        dir.display()
    );
    let mut bad = Vec::new();
    let mut same = 0;
    // For comparison only (not asserted): palbart mode's differences from DEC's binaries.
    let palbart = pal8::Options {
        palbart: true,
        ..pal8::Options::default()
    };
    let mut palbart_same = 0;
    println!(
        "{:<24} {:>6} {:>6} {:>6} {:>7}  first differences",
        "source", "words", "errors", "diffs", "palbart"
    );
    for (name, file) in &entries {
        let src = std::fs::read(dir.join("src").join(file));
        let reference = std::fs::read(dir.join("ref").join(format!("{name}.bin")));
        let (Ok(src), Ok(reference)) = (src, reference) else {
            bad.push(format!("{name}: source or reference missing"));
            continue;
        };
        let decoded = bin::decode_unchecked(&reference).or_else(|e| {
            repair_checksum_frame(&reference)
                .ok_or(e)
                .and_then(|t| bin::decode_unchecked(&t))
        });
        let theirs = match decoded {
            Ok(t) => t.image_all(),
            Err(e) => {
                bad.push(format!("{name}: cannot decode DEC's tape: {e}"));
                continue;
            }
        };
        let text: String = src.iter().map(|&b| char::from(b & 0x7f)).collect();
        let asm = pal8::assemble(
            &[pal8::Source::new(file.clone(), text.clone())],
            &pal8::Options::default(),
        );
        let diffs = asm.image.diff(&theirs);
        let palbart_diffs = pal8::assemble(&[pal8::Source::new(file.clone(), text)], &palbart)
            .image
            .diff(&theirs)
            .len();
        if palbart_diffs == 0 {
            palbart_same += 1;
        }
        println!(
            "{:<24} {:>6} {:>6} {:>6} {:>7}  {}",
            name,
            theirs.len(),
            asm.error_count(),
            diffs.len(),
            palbart_diffs,
            diffs
                .iter()
                .take(3)
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
        if !diffs.is_empty() {
            bad.push(format!("{name}: {} words differ", diffs.len()));
        } else if asm.has_errors() {
            let first = asm
                .diagnostics
                .iter()
                .find(|d| d.severity == pal8::Severity::Error)
                .map(|d| d.render())
                .unwrap_or_default();
            bad.push(format!("{name}: errors: {first}"));
        } else {
            same += 1;
        }
    }
    println!(
        "\n{} sources: {same} with DEC's memory image and no errors (palbart mode, not \
         checked: {palbart_same} same image)",
        entries.len()
    );
    assert!(bad.is_empty(), "differences from DEC's binaries: {bad:#?}");
}
