//! Keyboard abuse: random bytes typed at every prompt never hang or crash the planner; a
//! bad character (X) always brings it back to READY, and it then answers a command.

use firmware_tests::Session;
use pdp8::time::{Nanos, SECOND};
use proptest::prelude::*;
use rig::SessionStop;
use table::Scenario;

const S: Nanos = SECOND;

/// Lines that lead to each prompt: the command loop, the coordinates of IS, FS and NM, the
/// name of NM, after a plan (so GO, TP, CN have something to do), the name asked after the
/// collision with the block at (7, 7) on the way to (9, 9), PK's name, CY's coordinates with
/// the block held, and after TF and RT.
const PREFIXES: &[&[&str]] = &[
    &[],
    &["IS"],
    &["IS", "03,03", "FS"],
    &["NM"],
    &["NM", "07,07"],
    &["IS", "03,03", "FS", "04,05"],
    &["IS", "03,03", "FS", "09,09", "GO"],
    &["NM", "07,07", "A1", "IS", "03,03", "PK"],
    &["NM", "07,07", "A1", "IS", "03,03", "PK", "A1", "CY"],
    &["TF", "IS", "03,03", "RT"],
];

fn line() -> impl Strategy<Value = String> {
    // Any 7-bit code, with the command letters and digits made likely.
    let byte = prop_oneof![
        3 => (0u8..128).prop_map(char::from),
        2 => proptest::sample::select(
            "ISFGOTPHCNMRWELKYAX0123456789,W ".chars().collect::<Vec<_>>()
        ),
    ];
    proptest::collection::vec(byte, 0..12).prop_map(|v| v.into_iter().collect())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn random_bytes_at_every_prompt_come_back_to_ready(
        prefix in 0..PREFIXES.len(),
        lines in proptest::collection::vec(line(), 1..4),
    ) {
        let scenario = Scenario::from_toml(
            "[jaws]\ngrid = [3, 3]\nopening = 0.5\n[[block]]\nname = \"A\"\ngrid = [7, 7]\n",
            "abuse",
        )
            .expect("scenario");
        let mut s = Session::with_scenario(&scenario, &[]);
        let stop = s.dialogue(PREFIXES[prefix].iter().copied(), 300 * S);
        prop_assert_eq!(stop, SessionStop::ScriptDone);
        let stop = s.dialogue(lines.iter().cloned(), 300 * S);
        prop_assert_eq!(stop, SessionStop::ScriptDone, "{}", s.text());
        // Whatever prompt it is at, an X is bad input there.
        let passes = s.back_to_ready_then_pc(60 * S, 4).map_err(TestCaseError::fail)?;
        prop_assert_eq!(passes.len(), 9, "{}", passes);
    }
}
