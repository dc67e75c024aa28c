//! The reviewer's three defects: circular / phase-inconsistent equates, outputs written over
//! inputs, and the ND note's file and line when the last source is empty.

use std::path::PathBuf;
use std::process::Command;

use pal8::{Options, Severity, Source, assemble};

fn diags(sources: &[Source]) -> Vec<(String, &'static str, String, usize, usize, String)> {
    assemble(sources, &Options::default())
        .diagnostics
        .into_iter()
        .map(|d| {
            let sev = d.severity.as_str().to_string();
            (sev, d.code, d.file, d.line, d.column, d.source_line)
        })
        .collect()
}

#[test]
fn circular_equates_plus_one_are_us_at_each_use() {
    // Pass 1: A=B+1 with B undefined, B=A+1 reads that non-value. Neither ever has a real
    // value, so every read of A or B in pass 2 is US: the B in line 2, the A in line 3, and
    // the two TADs (column 5, after "TAD ").
    for palbart in [false, true] {
        let opts = Options {
            palbart,
            ..Options::default()
        };
        let a = assemble(
            &[Source::new("c.pa", "*200\nA=B+1\nB=A+1\nTAD A\nTAD B\n$\n")],
            &opts,
        );
        let got: Vec<_> = a
            .diagnostics
            .iter()
            .map(|d| (d.code, d.line, d.column, d.severity))
            .collect();
        assert_eq!(
            got,
            vec![
                ("US", 2, 3, Severity::Error),
                ("US", 3, 3, Severity::Error),
                ("US", 4, 5, Severity::Error),
                ("US", 5, 5, Severity::Error),
            ],
            "palbart={palbart}"
        );
    }
}

#[test]
fn circular_plain_equates_are_us() {
    let a = assemble(
        &[Source::new("c.pa", "*200\nA=B\nB=A\nTAD A\nTAD B\n$\n")],
        &Options::default(),
    );
    let lines: Vec<_> = a.diagnostics.iter().map(|d| (d.code, d.line)).collect();
    assert_eq!(lines, vec![("US", 2), ("US", 3), ("US", 4), ("US", 5)]);
}

#[test]
fn equate_chain_longer_than_two_passes_is_us() {
    // A=B, B=C, C=5: after pass 1 B has no value (C came later), so pass 2's A=B reads B's
    // non-value (US at column 3 of line 2). B and C are fine in pass 2: TAD B is 1005.
    let a = assemble(
        &[Source::new("c.pa", "*200\nA=B\nB=C\nC=5\nTAD B\n$\n")],
        &Options::default(),
    );
    let lines: Vec<_> = a
        .diagnostics
        .iter()
        .map(|d| (d.code, d.line, d.column))
        .collect();
    assert_eq!(lines, vec![("US", 2, 3)]);
    assert_eq!(a.image.get(0, 0o200), Some(0o1005));
}

#[test]
fn plain_forward_reference_in_an_equate_stays_clean() {
    // A=B, B=5: B's pass-1 value is 5 and its pass-2 value is 5, so A is 5 and nothing is
    // reported. TAD A = 1000|5.
    let a = assemble(
        &[Source::new("f.pa", "*200\nA=B\nB=5\nTAD A\n$\n")],
        &Options::default(),
    );
    assert!(a.diagnostics.is_empty(), "{:?}", a.diagnostics);
    assert_eq!(a.image.get(0, 0o200), Some(0o1005));
}

#[test]
fn forward_use_with_a_different_pass_one_value_is_ie() {
    // Pass 1 ends with B=2 (its last definition). Pass 2: X=B is a forward use of B with that
    // value 2, but B's first pass-2 definition makes it 1: X is wrong, IE at the B (column 3).
    let a = assemble(
        &[Source::new("p.pa", "*200\nX=B\nB=1\nB=2\nTAD X\n$\n")],
        &Options::default(),
    );
    let got: Vec<_> = a
        .diagnostics
        .iter()
        .map(|d| (d.code, d.line, d.column))
        .collect();
    assert_eq!(got, vec![("IE", 2, 3)]);
}

#[test]
fn nd_names_the_last_file_and_its_last_line() {
    // a.pa then an empty file: the note is on empty.pa line 1, with empty text.
    let d = diags(&[
        Source::new("a.pa", "*200\nCLA\n"),
        Source::new("empty.pa", ""),
    ]);
    assert_eq!(
        d,
        vec![(
            "warning".to_string(),
            "ND",
            "empty.pa".to_string(),
            1,
            1,
            String::new()
        )]
    );
    // A lone empty file: line 1, not 0.
    let d = diags(&[Source::new("empty.pa", "")]);
    assert_eq!(d[0].2, "empty.pa");
    assert_eq!(d[0].3, 1);
    // Two lines, no final newline: line 2 with its own text.
    let d = diags(&[
        Source::new("a.pa", "CLA\n"),
        Source::new("b.pa", "*200\nHLT"),
    ]);
    assert_eq!(d.len(), 1);
    assert_eq!((d[0].2.as_str(), d[0].3), ("b.pa", 2));
    assert_eq!(d[0].5, "HLT");
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pal8-review-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

#[test]
fn outputs_over_inputs_are_refused() {
    let dir = scratch("clobber");
    let text = "*200\nHLT\n$\n";
    let src_bin = dir.join("src.bin");
    let b = dir.join("b.pa");
    std::fs::write(&src_bin, text).expect("write");
    std::fs::write(&b, text).expect("write");
    let cases: Vec<Vec<std::ffi::OsString>> = vec![
        // The default output (first source with .bin) is the source itself.
        vec![src_bin.clone().into()],
        vec![b.clone().into(), "-o".into(), b.clone().into()],
        // The same file by another spelling.
        vec![
            b.clone().into(),
            "-o".into(),
            dir.join(".").join("b.pa").into(),
        ],
        vec![
            b.clone().into(),
            "-o".into(),
            dir.join("b.bin").into(),
            "--list".into(),
            b.clone().into(),
        ],
        vec![
            b.clone().into(),
            "-o".into(),
            dir.join("b.bin").into(),
            "--json".into(),
            b.clone().into(),
        ],
    ];
    for args in cases {
        let out = Command::new(env!("CARGO_BIN_EXE_pal8"))
            .args(&args)
            .output()
            .expect("run pal8");
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("refusing to write"), "{err}");
        assert_eq!(std::fs::read_to_string(&src_bin).expect("read"), text);
        assert_eq!(std::fs::read_to_string(&b).expect("read"), text);
    }
    assert!(!dir.join("b.bin").exists());
}
