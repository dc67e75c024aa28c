//! Finding what is there by touch: the maze negotiated with its walls unknown (Chapter IV's
//! maze, "not shown in the film"), the doorway scenario solved with PK and CY, and the fault
//! cases of part 2 — each ends in a consistent state with a clear message, never a hang.
#![allow(clippy::print_stdout)]

use firmware_tests::{Session, addr, maze_cells};
use pdp8::time::{MILLISECOND, Nanos, SECOND};
use rig::{OperatorPacing, SessionStop};

const S: Nanos = SECOND;

/// Runs the dialogue: `lines` as the scripted operator; whenever the program asks for the
/// name of something it hit, `answer` gives it. Returns when the program is back at READY
/// with nothing left to type (or after `limit`); returns whether it got there.
fn converse(
    s: &mut Session,
    lines: &[&str],
    answer: &mut dyn FnMut(&str) -> String,
    limit: Nanos,
) -> bool {
    s.sys
        .set_operator_pacing(OperatorPacing::Settled(500 * MILLISECOND));
    s.sys.script_lines(lines.iter().copied());
    let deadline = s.sys.now() + limit;
    while s.sys.now() < deadline {
        match s.sys.run_script(deadline) {
            SessionStop::ScriptDone => {
                let text = s.text();
                if text.ends_with("NAME=") {
                    if std::env::var_os("TOUCH_DEBUG").is_some() {
                        let w = |n: &str| s.word(s.symbol(n));
                        println!(
                            "{} CSENS {:04o} LASTXY {:04o} MOTOR {:04o} PART {} EX {} EY {}",
                            text.lines().rev().nth(1).unwrap_or(""),
                            w("CSENS"),
                            w("LASTXY"),
                            w("MOTOR"),
                            w("PART"),
                            w("EX"),
                            w("EY")
                        );
                    }
                    let reply = answer(&text);
                    s.sys.script_lines([reply]);
                } else if text.ends_with("READY\n") && !s.sys.console().printer_busy() {
                    return true;
                } else {
                    s.sys.run_for(100 * MILLISECOND);
                }
            }
            SessionStop::Breakpoint(_) => {}
            SessionStop::Halted | SessionStop::Deadline => return false,
        }
    }
    false
}

fn lost(s: &Session) -> (u64, u64, u64) {
    let t = s.sys.plant().truth();
    (t.lost_pulses.x, t.lost_pulses.y, t.lost_pulses.jaw)
}

#[test]
fn the_maze_is_negotiated_with_its_walls_found_by_touch() {
    let mut s = Session::new("maze", &[]);
    assert_eq!(s.word(addr::WALCNT), 0, "the walls are not known");
    let mut asked = 0;
    let done = converse(
        &mut s,
        &["IS", "01,01", "FS", "15,15", "GO"],
        &mut |_| {
            asked += 1;
            "W".to_string()
        },
        3600 * S,
    );
    assert!(done, "{}", s.text());
    let text = s.text();
    assert!(
        !text.contains("NO PATH") && !text.contains("OFF ITS POINT"),
        "{text}"
    );
    assert_eq!(s.jaws(), (1450, 1450), "the jaws at (15, 15)");
    assert_eq!(lost(&s), (0, 0, 0));
    // Every point entered is a wall of the maze, and entered once.
    let cells = maze_cells();
    let n = s.word(addr::WALCNT);
    let mut seen = Vec::new();
    for k in 0..n {
        let w = s.word(addr::WALTBL + k);
        let (x, y) = (i32::from(w >> 4), i32::from(w & 0o17));
        assert!(
            cells.contains(&(x, y)),
            "({x}, {y}) is no wall of the maze\n{text}"
        );
        assert!(!seen.contains(&w), "({x}, {y}) twice");
        seen.push(w);
    }
    assert_eq!(usize::from(n), asked);
    println!(
        "maze by touch: {n} of {} wall points found, {:.1} s emulated",
        cells.len(),
        s.sys.now() as f64 / 1e9
    );
}
