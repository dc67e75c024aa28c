//! palbart compatibility harness.
//!
//! Set `PAL_CORPUS_DIR` to a corpus laid out as `src/NAME.ext` (PAL sources), `ref/NAME.bin`
//! (palbart 2.13's BIN output) and `MANIFEST.tsv` (name, file, origin, lines, palbart exit
//! status, ...). Every source is assembled with pal8 in palbart mode; its memory image is
//! compared with the image decoded (by `pdp8::tape`) from palbart's tape, and so are the record
//! order and the tape bytes. A summary table is printed; the test fails if any source that
//! palbart assembles cleanly gives a different memory image.
//!
//! Run with `PAL_CORPUS_DIR=/tmp/pal-corpus cargo test --release -p pal8 --test palbart_compat
//! -- --ignored --nocapture`.

#![allow(clippy::print_stdout, clippy::print_stderr)]

use std::collections::HashMap;
use std::path::Path;

use pdp8::tape::{Image, bin};

struct Row {
    name: String,
    palbart_clean: bool,
    pal8_errors: usize,
    image_diffs: usize,
    /// Image differences when assembled in pal8's default (DEC PAL8) mode.
    pal8_mode_diffs: usize,
    records_same: bool,
    bytes_same: bool,
    first: String,
}

fn manifest(dir: &Path) -> HashMap<String, (String, bool)> {
    let text = std::fs::read_to_string(dir.join("MANIFEST.tsv")).unwrap_or_default();
    text.lines()
        .skip(1)
        .filter_map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            (f.len() >= 5).then(|| (f[0].to_string(), (f[1].to_string(), f[4] == "0")))
        })
        .collect()
}

#[test]
#[ignore = "needs PAL_CORPUS_DIR (a palbart reference corpus); run with --ignored"]
fn palbart_memory_images_match() {
    let Ok(dir) = std::env::var("PAL_CORPUS_DIR") else {
        eprintln!("PAL_CORPUS_DIR is not set: skipping the palbart comparison (nothing checked)");
        return;
    };
    let dir = Path::new(&dir);
    let entries = manifest(dir);
    assert!(
        !entries.is_empty(),
        "no MANIFEST.tsv entries in {}",
        dir.display()
    );
    let mut names: Vec<&String> = entries.keys().collect();
    names.sort();
    let options = pal8::Options {
        palbart: true,
        ..pal8::Options::default()
    };
    let mut rows = Vec::new();
    for name in names {
        let (file, clean) = &entries[name];
        let Ok(bytes) = std::fs::read(dir.join("src").join(file)) else {
            continue;
        };
        let Ok(reference) = std::fs::read(dir.join("ref").join(format!("{name}.bin"))) else {
            continue;
        };
        let text: String = bytes.iter().map(|&b| char::from(b & 0x7f)).collect();
        let asm = pal8::assemble(&[pal8::Source::new(file.clone(), text.clone())], &options);
        let ours = Image::from_records(&asm.records);
        let self_diff = ours.diff(&asm.image);
        assert!(
            self_diff.is_empty(),
            "{name}: Assembly::image disagrees with its own records: {:?}",
            &self_diff[..self_diff.len().min(5)]
        );
        let (theirs, their_records) = match bin::decode_unchecked(&reference) {
            Ok(t) => (t.image_all(), t.records().to_vec()),
            Err(e) => {
                eprintln!("{name}: cannot decode palbart's tape: {e}");
                continue;
            }
        };
        let diffs = ours.diff(&theirs);
        let pal8_mode = pal8::assemble(
            &[pal8::Source::new(file.clone(), text.clone())],
            &pal8::Options::default(),
        );
        let pal8_diffs = pal8_mode.image.diff(&theirs).len();
        rows.push(Row {
            name: name.clone(),
            palbart_clean: *clean,
            pal8_errors: asm.error_count(),
            image_diffs: diffs.len(),
            pal8_mode_diffs: pal8_diffs,
            records_same: asm.records == their_records,
            bytes_same: asm.bin() == reference,
            first: diffs
                .iter()
                .take(3)
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", "),
        });
    }
    println!(
        "{:<28} {:>6} {:>6} {:>6} {:>5} {:>5} {:>6}  first differences",
        "source", "clean", "errors", "diffs", "recs", "bytes", "PAL8md"
    );
    for r in &rows {
        println!(
            "{:<28} {:>6} {:>6} {:>6} {:>5} {:>5} {:>6}  {}",
            r.name,
            if r.palbart_clean { "yes" } else { "no" },
            r.pal8_errors,
            r.image_diffs,
            if r.records_same { "same" } else { "diff" },
            if r.bytes_same { "same" } else { "diff" },
            r.pal8_mode_diffs,
            r.first
        );
    }
    let clean: Vec<&Row> = rows.iter().filter(|r| r.palbart_clean).collect();
    let matching = clean.iter().filter(|r| r.image_diffs == 0).count();
    let bytes = clean.iter().filter(|r| r.bytes_same).count();
    let no_errors = clean.iter().filter(|r| r.pal8_errors == 0).count();
    let pal8_mode = clean.iter().filter(|r| r.pal8_mode_diffs == 0).count();
    println!(
        "\n{} sources ({} clean under palbart): {matching} same image, {bytes} same tape bytes, \
         {no_errors} without pal8 errors; default (PAL8) mode: {pal8_mode} same image",
        rows.len(),
        clean.len()
    );
    println!(
        "all {} sources (clean or not under palbart): {} same image, {} same tape bytes",
        rows.len(),
        rows.iter().filter(|r| r.image_diffs == 0).count(),
        rows.iter().filter(|r| r.bytes_same).count()
    );
    let bad: Vec<&str> = clean
        .iter()
        .filter(|r| r.image_diffs != 0)
        .map(|r| r.name.as_str())
        .collect();
    assert!(bad.is_empty(), "memory images differ from palbart: {bad:?}");
}
