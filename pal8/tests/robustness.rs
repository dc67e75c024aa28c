//! The assembler never panics and always finishes, on any input.

use pal8::{Options, Source, assemble};
use proptest::prelude::*;

fn both_modes(text: &str) {
    for palbart in [false, true] {
        let options = Options {
            palbart,
            ..Options::default()
        };
        let a = assemble(&[Source::new("p.pa", text)], &options);
        // Deterministic: the same input gives the same everything.
        assert_eq!(a, assemble(&[Source::new("p.pa", text)], &options));
        // Whatever happened, the image is what the records load.
        assert_eq!(a.image, pdp8::tape::Image::from_records(&a.records));
        for d in &a.diagnostics {
            let _ = d.render();
        }
        let _ = a.listing_text(!palbart);
        let _ = a.bin();
    }
}

/// Characters that mean something to PAL, plus a few that do not.
fn pal_char() -> impl Strategy<Value = char> {
    prop_oneof![
        6 => prop::sample::select(vec![
            'A', 'B', 'I', 'Z', 'T', 'X', '0', '1', '7', '8', '9', ' ', '\t', ',', '=', '*', '.',
            '+', '-', '!', '&', '^', '%', '"', '(', ')', '[', ']', '<', '>', ';', '/', '$', '\n',
        ]),
        1 => any::<char>(),
    ]
}

/// Fragments of real statements, joined at random.
fn fragment() -> impl Strategy<Value = &'static str> {
    prop::sample::select(vec![
        "TAD ",
        "JMP I ",
        "DCA ",
        "CLA CLL ",
        "SZA ",
        "RAL ",
        "(",
        "[",
        ")",
        "]",
        "TEXT /AB",
        "TEXT ",
        "ZBLOCK 7777",
        "ZBLOCK ",
        "*7777\n",
        "*",
        "PAGE ",
        "FIELD ",
        "FIELD 7\n",
        "RELOC 4000\n",
        "RELOC\n",
        "IFZERO 0 <",
        "IFNZRO 1 <",
        "IFDEF A <",
        "<",
        ">",
        "\n",
        ";",
        "A,",
        "A=",
        "B=A+1\n",
        "X%0\n",
        "FLTG\n",
        "DUBL\n",
        "1.0E3\n",
        "-2.5\n",
        "0.0\n",
        "1E99999\n",
        "EXPUNGE\n",
        "FIXTAB\n",
        "FIXMRI Q=1000\n",
        "Q ",
        "NOPUNCH\n",
        "ENPUNCH\n",
        "XLIST\n",
        "DEVICE ",
        "FILENAME X.Y\n",
        "DECIMAL\n",
        "99999999999\n",
        "OCTAL\n",
        "\"",
        ".",
        "$",
        "/ comment\n",
        "EJECT\n",
        "PAUSE\n",
        "ASCII /Q/\n",
        "I ",
        "Z ",
        "7777 ",
        "-",
    ])
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn random_pal_characters(text in prop::collection::vec(pal_char(), 0..400)) {
        both_modes(&text.into_iter().collect::<String>());
    }

    #[test]
    fn random_statement_fragments(parts in prop::collection::vec(fragment(), 0..80)) {
        both_modes(&parts.concat());
    }

    #[test]
    fn arbitrary_strings(text in ".{0,300}") {
        both_modes(&text);
    }
}

#[test]
fn a_line_of_garbage_gives_a_bounded_number_of_diagnostics() {
    let line = format!("\t{}\n$\n", "@".repeat(100_000));
    let a = assemble(&[Source::new("p.pa", line)], &Options::default());
    assert_eq!(a.diagnostics.len(), 20);
    assert!(a.diagnostics[19].message.contains("too many errors"));
}

#[test]
fn a_text_of_many_tabs_is_linear() {
    let line = format!("\tTEXT /{}/\n$\n", "\t".repeat(100_000));
    let p = Options {
        palbart: true,
        ..Options::default()
    };
    let a = assemble(&[Source::new("p.pa", line)], &p);
    // The first tab fills to column 16, every other one is 8 blanks: about 800,000 characters,
    // 400,000 words; they do not fit in 4K, which is reported (OV), not a hang.
    assert!(a.has_errors());
}

#[test]
fn known_nasty_inputs() {
    let deep = "(".repeat(5000);
    let many_lt = "IFZERO 1 <".repeat(3000);
    let cases = [
        "*200\n\t5%0\n\t0%0\n$\n",
        "\tFLTG 1.0 -2.5\n0.0\n1E3\n1.0E3\n.\n-\n\n$\n",
        "\tIFZERO 1 <\n\tHLT\n",
        "\tZBLOCK 7777\n\tZBLOCK 7777\n$\n",
        "*7777\n\tHLT\n\tHLT\n\tHLT\n$\n",
        "*7777\n\tTAD (1)\n$\n",
        deep.as_str(),
        many_lt.as_str(),
        "\tTEXT",
        "\tTEXT /unclosed\n$\n",
        "\"",
        "A=A+1\nA=A+1\nB,B,B,\n$",
        "*0\n\tZBLOCK 200\n\tTAD [1\n$\n",
        "\tFIELD 77\n\tPAGE 77\n\tRELOC 7777\n\tJMP .\n$\n",
    ];
    for c in cases {
        both_modes(c);
    }
    // A pool that fills a whole page is reported, not a crash.
    let mut s = String::from("*200\n");
    for i in 0..200 {
        s.push_str(&format!("\tTAD ({i:o}\n"));
    }
    s.push_str("$\n");
    let a = assemble(&[Source::new("p.pa", s)], &Options::default());
    assert!(a.diagnostics.iter().any(|d| d.code == "PE"));
}
