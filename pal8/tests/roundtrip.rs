//! Disassemble-then-assemble round trip with `pdp8::disasm`: every word that has a mnemonic
//! must assemble back to itself at the address it was disassembled for.

use pdp8::disasm::{self, Options as DisOptions};
use pdp8::tape::Record;

/// Assemble every word's disassembly at `address` in one program (an origin before each), and
/// return (word, text, assembled word) for the words that have mnemonics.
fn round_trip(address: u16, dis: &DisOptions) -> Vec<(u16, String, Option<u16>)> {
    let mut src = String::new();
    for (name, value) in disasm::extra_symbols(dis) {
        src.push_str(&format!("{name}={value:o}\n"));
    }
    let mut cases = Vec::new();
    for word in 0..0o10000u16 {
        let text = disasm::disassemble_with(word, address, dis);
        if text.chars().all(|c| c.is_ascii_digit()) {
            continue; // no mnemonic: shown as octal
        }
        src.push_str(&format!("*{address:o}\n{text}\n"));
        cases.push((word, text));
    }
    src.push_str("$\n");
    let asm = pal8::assemble(
        &[pal8::Source::new("rt.pa", src)],
        &pal8::Options::default(),
    );
    let errors: Vec<String> = asm
        .diagnostics
        .iter()
        .filter(|d| d.severity == pal8::Severity::Error)
        .take(5)
        .map(|d| d.render())
        .collect();
    assert!(errors.is_empty(), "errors:\n{}", errors.join("\n"));
    let data: Vec<u16> = asm
        .records
        .iter()
        .filter_map(|r| match r {
            Record::Data(w) => Some(*w),
            _ => None,
        })
        .collect();
    cases
        .into_iter()
        .enumerate()
        .map(|(i, (w, t))| (w, t, data.get(i).copied()))
        .collect()
}

fn check(address: u16, dis: &DisOptions) {
    let results = round_trip(address, dis);
    assert!(
        results.len() > 2000,
        "only {} words had mnemonics",
        results.len()
    );
    let bad: Vec<String> = results
        .iter()
        .filter(|(w, _, got)| *got != Some(*w))
        .take(10)
        .map(|(w, t, got)| format!("{w:04o} -> `{t}` -> {got:?}"))
        .collect();
    assert!(bad.is_empty(), "at {address:04o}: {bad:?}");
}

#[test]
fn every_named_word_round_trips_on_page_one() {
    check(0o200, &DisOptions::PDP8I);
}

#[test]
fn every_named_word_round_trips_on_page_zero_and_the_top_page() {
    check(0o0, &DisOptions::PDP8I);
    check(0o7600, &DisOptions::PDP8I);
    check(0o4321, &DisOptions::PDP8I);
}

#[test]
fn eae_and_8e_mnemonics_round_trip() {
    check(0o200, &DisOptions::PDP8I_EAE);
    check(0o200, &DisOptions::PDP8E);
    check(0o200, &DisOptions::PDP8E_EAE);
}
