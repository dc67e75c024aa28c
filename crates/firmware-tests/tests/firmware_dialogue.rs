//! The Appendix III dialogue on the table, transcript-compared: READY, IS, FS, GO, TP, H and
//! CN, NM, CG, PC, the manual commands, and bad input (always a "?" and READY again).

use firmware_tests::{Session, addr};
use pdp8::time::{Nanos, SECOND};
use rig::{Motor, PulseCount, RigEventKind, RigOptions, SessionStop};
use table::Scenario;

const S: Nanos = SECOND;

fn empty_at(x: i32, y: i32) -> Scenario {
    let toml = format!("[jaws]\ngrid = [{x}, {y}]\nopening = 0.0\n");
    Scenario::from_toml(&toml, "empty").expect("scenario")
}

/// Runs the lines and then lets the machine finish what it is doing (motion) for `after`.
fn run(s: &mut Session, lines: &[&str], after: Nanos) {
    let stop = s.dialogue(lines.iter().copied(), 600 * S);
    assert_eq!(stop, SessionStop::ScriptDone, "{}", s.text());
    s.sys.run_for(after);
}

#[test]
fn is_fs_tp_go_on_an_empty_table_end_at_the_final_state() {
    let mut s = Session::with_scenario(&empty_at(1, 1), &[]);
    run(&mut s, &["IS", "01,01", "FS", "05,03", "TP", "GO"], 10 * S);
    // By hand: (1,1) to (5,3) costs 2 diagonals + 2 orthogonals = 10; at every state the
    // forward sweep finds NE before E among equal costs, so the path ends NE, NE: E E NE NE.
    assert_eq!(
        s.text(),
        "\nREADY\nIS\nINIT STATE=(01,01)\nGR AT EQ. FS?\nREADY\nFS\nFINAL STATE=(05,03)\nREADY\n\
         TP\n2211\nREADY\nGO\nREADY\n"
    );
    // Grid point (5,3) is (450, 250) pulses.
    assert_eq!(s.jaws(), (450, 250));
    assert_eq!(
        s.sys.rig().pulses(Motor::X),
        PulseCount {
            issued: 400,
            lost: 0
        }
    );
    assert_eq!(
        s.sys.rig().pulses(Motor::Y),
        PulseCount {
            issued: 200,
            lost: 0
        }
    );
    assert_eq!(s.word(addr::STRTK), 0);
    // From the lower-left corner the first sweep finds everything; the second changes nothing.
    assert_eq!(s.word(addr::PASSES), 2);
    run(&mut s, &["PC"], 0);
    assert!(s.text().ends_with("PC\nPASSES=02\nREADY\n"), "{}", s.text());
}

#[test]
fn steps_are_100_pulses_at_200_per_second() {
    let options = RigOptions {
        record_events: true,
        ..RigOptions::default()
    };
    let mut s = Session::with_rig_options(&empty_at(1, 1), &[], options);
    run(&mut s, &["IS", "01,01", "FS", "02,01", "GO"], 2 * S);
    assert_eq!(s.jaws(), (150, 50));
    let ticks: Vec<Nanos> = s
        .sys
        .rig()
        .log()
        .iter()
        .filter(|e| e.kind == RigEventKind::Tick)
        .map(|e| e.at)
        .collect();
    assert_eq!(ticks.len(), 100);
    // Every tick 5 ms after the one before.
    for w in ticks.windows(2) {
        assert_eq!(w[1] - w[0], 5_000_000);
    }
}

#[test]
fn bad_input_gets_a_question_mark_and_ready_again() {
    let mut s = Session::with_scenario(&empty_at(1, 1), &[]);
    run(
        &mut s,
        &[
            "XX",      // not a command
            "I\u{7f}", // rubout
            "FS",      // no IS yet
            "GO",      // no path yet
            "CN",      // nothing stopped
            "TP",      // no path
            "H",       // one key, nothing moving
            "IS", "16,01", // out of range
            "IS", "00,05", // out of range
            "IS", "0A,01", // not a digit
            "IS", "01;01", // not a comma
            "IS", "02,02", "NM", "03,03", "A", // a one-letter name other than W
            "NM", "03,03", "@@", // the name 0000 (it would read as a wall)
        ],
        0,
    );
    assert_eq!(
        s.text(),
        "\nREADY\nXX?\nREADY\nI?\nREADY\nFS\n?\nREADY\nGO\n?\nREADY\nCN\n?\nREADY\nTP\n?\nREADY\n\
         H\nREADY\nIS\nINIT STATE=(16?\nREADY\nIS\nINIT STATE=(00?\nREADY\nIS\nINIT STATE=(0A?\n\
         READY\nIS\nINIT STATE=(01;?\nREADY\nIS\nINIT STATE=(02,02)\nGR AT EQ. FS?\n\
         READY\nNM\nOBJECT AT (03,03)\nNAME=A?\nREADY\nNM\nOBJECT AT (03,03)\nNAME=@@?\nREADY\n"
    );
}

#[test]
fn walls_named_with_nm_close_a_corner_no_path_then_cg_opens_it() {
    let mut s = Session::with_scenario(&empty_at(1, 1), &[]);
    run(
        &mut s,
        &[
            "NM", "14,15", "W", "NM", "15,14", "W", "NM", "14,14", "W", "NM", "08,08", "B1", "NM",
            "09,09", "B1", // the name is taken
            "NM", "09,09", "NX", // ignored
            "IS", "01,01", "FS", "15,15", "FS", "08,08", "FS", "09,09", "CG", "IS", "01,01", "FS",
            "15,15",
        ],
        0,
    );
    let text = s.text();
    assert!(
        text.contains("NM\nOBJECT AT (14,15)\nNAME=W\nREADY\n"),
        "{text}"
    );
    assert!(
        text.contains("NM\nOBJECT AT (08,08)\nNAME=B1\nREADY\n"),
        "{text}"
    );
    assert!(
        text.contains("NM\nOBJECT AT (09,09)\nNAME=B1?\nREADY\n"),
        "{text}"
    );
    assert!(
        text.contains("NM\nOBJECT AT (09,09)\nNAME=NX\nREADY\n"),
        "{text}"
    );
    assert!(
        text.contains("FS\nFINAL STATE=(15,15)\nNO PATH\nREADY\nFS\nFINAL STATE=(08,08)\nNO PATH\nREADY\nFS\nFINAL STATE=(09,09)\nREADY\n"),
        "{text}"
    );
    assert!(
        text.ends_with("CG\nREADY\nIS\nINIT STATE=(01,01)\nGR AT EQ. FS?\nREADY\nFS\nFINAL STATE=(15,15)\nREADY\n"),
        "{text}"
    );
    // The tables: three walls, one object named B1 at (8,8).
    assert_eq!(s.word(addr::WALCNT), 3);
    let walls: Vec<u16> = (0..3).map(|k| s.word(addr::WALTBL + k)).collect();
    assert_eq!(walls, [14 * 16 + 15, 15 * 16 + 14, 14 * 16 + 14]);
    assert_eq!(s.word(addr::OBCNT), 1);
    assert_eq!(s.word(addr::OBTABL), 0o0261); // "B" = 02, "1" = 61
    assert_eq!(s.word(addr::OBTABL + 1), 8 * 16 + 8);
}

#[test]
fn h_stops_the_jaws_at_once_and_cn_finishes_the_path() {
    let mut s = Session::with_scenario(&empty_at(1, 1), &[]);
    run(&mut s, &["IS", "01,01", "FS", "15,01", "GO", "H"], S);
    let text = s.text();
    assert!(text.ends_with("GO\nH\nREADY\n"), "{text}");
    let (x, y) = s.jaws();
    assert!(x > 50 && x < 1450, "{x}");
    assert_eq!(y, 50);
    // Nothing moves while it is stopped.
    s.sys.run_for(2 * S);
    assert_eq!(s.jaws(), (x, y));
    run(&mut s, &["CN"], 10 * S);
    assert!(
        s.text().ends_with("GO\nH\nREADY\nCN\nREADY\n"),
        "{}",
        s.text()
    );
    // Exactly the path's pulses: 14 steps of 100, none twice, none lost.
    assert_eq!(s.jaws(), (1450, 50));
    assert_eq!(
        s.sys.rig().pulses(Motor::X),
        PulseCount {
            issued: 1400,
            lost: 0
        }
    );
}

#[test]
fn manual_commands_move_one_grid_unit_and_the_jaws_open_and_close() {
    let mut s = Session::with_scenario(&empty_at(5, 5), &[]);
    run(&mut s, &["NR", "NR", "ES", "SO", "WS", "WS", "OP"], 3 * S);
    assert_eq!(s.jaws(), (350, 550));
    assert_eq!(s.sys.plant().truth().jaws.opening_pulses, 150);
    run(&mut s, &["CL"], 3 * S);
    assert_eq!(s.sys.plant().truth().jaws.opening_pulses, 0);
    assert_eq!(
        s.text(),
        "\nREADY\nNR\nREADY\nNR\nREADY\nES\nREADY\nSO\nREADY\nWS\nREADY\nWS\nREADY\nOP\nREADY\n\
         CL\nJAWS SHUT\nREADY\n"
    );
}
