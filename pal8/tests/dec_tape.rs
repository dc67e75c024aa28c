//! DEC's source, DEC's tape: MAINDEC-8I-D01C-D (instruction test 1) assembled by pal8 must load
//! exactly the memory DEC's own punched tape loads, in both modes.
//!
//! Needs `PAL_CORPUS_DIR` (the source, `src/lisp-MAINDEC-8I-D01C-D.pal`) and `MAINDEC_DIR`
//! (DEC's tape, `maindec-8i-d01c-pb.bin`); skipped with a message when either is unset.

#![allow(clippy::print_stderr)]

use std::path::Path;

#[test]
#[ignore = "needs PAL_CORPUS_DIR and MAINDEC_DIR; run with --ignored"]
fn maindec_8i_d01c_matches_decs_tape() {
    let (Ok(corpus), Ok(maindec)) = (
        std::env::var("PAL_CORPUS_DIR"),
        std::env::var("MAINDEC_DIR"),
    ) else {
        eprintln!("PAL_CORPUS_DIR or MAINDEC_DIR not set: skipping (nothing checked)");
        return;
    };
    let src = std::fs::read(Path::new(&corpus).join("src/lisp-MAINDEC-8I-D01C-D.pal"))
        .expect("MAINDEC-8I-D01C source");
    let tape = std::fs::read(Path::new(&maindec).join("maindec-8i-d01c-pb.bin")).expect("DEC tape");
    let dec = pdp8::tape::bin::decode(&tape)
        .expect("DEC's tape decodes")
        .image();
    let text: String = src.iter().map(|&b| char::from(b & 0x7f)).collect();
    for palbart in [false, true] {
        let options = pal8::Options {
            palbart,
            ..pal8::Options::default()
        };
        let asm = pal8::assemble(&[pal8::Source::new("d01c.pal", text.clone())], &options);
        assert!(!asm.has_errors(), "palbart={palbart}: errors");
        let diffs = asm.image.diff(&dec);
        assert!(
            diffs.is_empty(),
            "palbart={palbart}: {} differences, first {:?}",
            diffs.len(),
            &diffs[..diffs.len().min(5)]
        );
        assert_eq!(asm.image.len(), 2278);
    }
}
