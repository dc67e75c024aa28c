//! Keyboard abuse at Chapter V's prompts (docs/chapter5.md): random bytes typed into TK's, DW's
//! and SW's dialogues, or after AS and FO, never hang or crash the planner; a bad character
//! (X) always brings it back to READY, and it then answers a command. As `firmware_abuse.rs`
//! does for the planner's own prompts, on the image with Chapter V.

mod chapter5_common;

use pdp8::time::{Nanos, SECOND};
use proptest::prelude::*;
use rig::SessionStop;
use table::Scenario;

const S: Nanos = SECOND;

/// Lines that lead to each of Chapter V's prompts, with the block at (7, 7) named A1 and the
/// jaws registered at (3, 3): TK's NAME=, CARRY TO and FINAL STATE; DW's B= and L=; SW's B=,
/// X= and Y=; the command loop after AS (A* from then on) and after FO.
const PREFIXES: &[&[&str]] = &[
    &["TK"],
    &["NM", "07,07", "A1", "IS", "03,03", "TK", "A1"],
    &["NM", "07,07", "A1", "IS", "03,03", "TK", "A1", "10,03"],
    &[
        "NM", "07,07", "A1", "IS", "03,03", "DW", "A1", "11,13", "13,12",
    ],
    &[
        "NM", "07,07", "A1", "NM", "09,09", "B1", "IS", "03,03", "DW", "A1", "11,13", "13,12", "B1",
    ],
    &[
        "NM", "07,07", "A1", "NM", "09,09", "B1", "IS", "03,03", "SW", "A1",
    ],
    &[
        "NM", "07,07", "A1", "NM", "09,09", "B1", "IS", "03,03", "SW", "A1", "B1",
    ],
    &[
        "NM", "07,07", "A1", "NM", "09,09", "B1", "IS", "03,03", "SW", "A1", "B1", "05,12",
    ],
    &["AS", "IS", "03,03"],
    &["AS", "FO"],
];

fn line() -> impl Strategy<Value = String> {
    // Any 7-bit code, with the letters of names and commands and the digits made likely.
    let byte = prop_oneof![
        3 => (0u8..128).prop_map(char::from),
        2 => proptest::sample::select(
            "TKDWSAFOB1ISX0123456789, ".chars().collect::<Vec<_>>()
        ),
    ];
    proptest::collection::vec(byte, 0..14).prop_map(|v| v.into_iter().collect())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn random_bytes_at_chapter5s_prompts_come_back_to_ready(
        prefix in 0..PREFIXES.len(),
        lines in proptest::collection::vec(line(), 1..4),
    ) {
        let scenario = Scenario::from_toml(
            "[jaws]\ngrid = [3, 3]\nopening = 0.5\n[[block]]\nname = \"A\"\ngrid = [7, 7]\n\
             [[block]]\nname = \"B\"\ngrid = [9, 9]\n",
            "abuse",
        )
        .expect("scenario");
        let mut s = chapter5_common::session_on(&scenario);
        let stop = s.dialogue(PREFIXES[prefix].iter().copied(), 300 * S);
        prop_assert_eq!(stop, SessionStop::ScriptDone);
        let stop = s.dialogue(lines.iter().cloned(), 600 * S);
        prop_assert_eq!(stop, SessionStop::ScriptDone, "{}", s.text());
        // Whatever prompt it is at (a command may be planning or executing: give it time),
        // an X is bad input there.
        s.back_to_ready_then_pc(600 * S, 6).map_err(TestCaseError::fail)?;
    }
}
