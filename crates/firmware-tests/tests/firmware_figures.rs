//! The thesis's performance figures measured on our machine (Chapter IV: about 100 ms per
//! Ford pass on a 15 x 15 graph; the maze in about 8 passes with two sweep orders, about 27
//! with one). Measurements, reported in docs/firmware.md (run with `--nocapture`); the
//! assertions are the pass counts worked out by hand and wide sanity bounds.
#![allow(clippy::print_stdout)]

use firmware_tests::{MAZE, Session, addr, maze_cells};
use pdp8::machine::StopReason;
use pdp8::time::{MILLISECOND, Nanos, SECOND};
use table::Scenario;

const S: Nanos = SECOND;

/// IS from (x, y); returns the pass count and the emulated time from ALGRTM's first
/// instruction to the instruction after its call in IS.
fn measure_is(s: &mut Session, x: i32, y: i32) -> (u16, Nanos) {
    let entry = s.symbol("ALGRTM") + 1;
    let exit = s.symbol("ISAL");
    s.sys.machine_mut().set_breakpoint(entry);
    s.sys.machine_mut().set_breakpoint(exit);
    s.sys
        .script_lines(["IS".to_string(), format!("{x:02},{y:02}")]);
    let (mut t0, mut t1) = (None, None);
    let deadline = s.sys.now() + 120 * S;
    while t1.is_none() && s.sys.now() < deadline {
        if let StopReason::Breakpoint(a) = s.sys.run_until(s.sys.now() + 100 * MILLISECOND) {
            if a == entry {
                t0 = Some(s.sys.now());
            } else if a == exit {
                t1 = Some(s.sys.now());
            }
        }
    }
    s.sys.machine_mut().clear_breakpoint(entry);
    s.sys.machine_mut().clear_breakpoint(exit);
    assert!(s.until_ready(10 * S), "{}", s.text());
    assert!(s.text().ends_with("GR AT EQ. FS?\nREADY\n"), "{}", s.text());
    let (t0, t1) = (t0.expect("ALGRTM entered"), t1.expect("ALGRTM returned"));
    (s.word(addr::PASSES), t1 - t0)
}

fn empty() -> Scenario {
    Scenario::from_toml("[jaws]\ngrid = [1, 1]\nopening = 0.0\n", "empty").expect("scenario")
}

#[test]
fn pass_counts_on_the_empty_grid_worked_out_by_hand() {
    let mut s = Session::with_scenario(&empty(), &[]);
    // From the lower-left corner the first (lower-left) sweep settles everything.
    assert_eq!(measure_is(&mut s, 1, 1).0, 2);
    // From the upper-right corner: two lower-left passes improve only a few states (tally
    // below 64), the upper-right order then settles everything in one pass and a fourth
    // changes nothing.
    assert_eq!(measure_is(&mut s, 15, 15).0, 4);
    // One order only (SR bit 11 up; 5000 is still in the switches from the start): each lower-left pass carries a value one move down or
    // left, and (1,1) is 14 such moves away: 14 passes, then one without change.
    s.sys.machine_mut().set_switches(0o5001);
    assert_eq!(measure_is(&mut s, 15, 15).0, 15);
}

#[test]
fn the_thesis_table_measured_on_the_maze() {
    let mut s = Session::new("maze", &[MAZE]);
    let walls = maze_cells();
    let starts: Vec<(i32, i32)> = (1..=15)
        .flat_map(|y| (1..=15).map(move |x| (x, y)))
        .filter(|c| !walls.contains(c))
        .collect();
    let mut rows = Vec::new();
    for (label, sr) in [("two sweep orders", 0o5000), ("one sweep order", 0o5001)] {
        s.sys.machine_mut().set_switches(sr);
        let (mut passes, mut time, mut most) = (0u64, 0u64, 0u16);
        for &(x, y) in &starts {
            let (p, t) = measure_is(&mut s, x, y);
            passes += u64::from(p);
            time += t;
            most = most.max(p);
        }
        let n = starts.len() as f64;
        let mean = passes as f64 / n;
        let ms_per_pass = time as f64 / passes as f64 / 1e6;
        println!(
            "maze, {label}: {} starting states, mean {mean:.1} passes (most {most}), \
             {ms_per_pass:.1} ms per pass, mean {:.2} s per IS",
            starts.len(),
            time as f64 / n / 1e9
        );
        rows.push((mean, ms_per_pass));
    }
    // The criterion's effect (two orders): patched at 0021 as an operator would.
    s.sys.machine_mut().set_switches(0o5000);
    for crit in [16u16, 256, 2047] {
        s.sys.machine_mut().write(addr::CRIT, crit);
        let mut passes = 0u64;
        for &(x, y) in &starts {
            passes += u64::from(measure_is(&mut s, x, y).0);
        }
        println!(
            "maze, two sweep orders, criterion {crit}: mean {:.1} passes",
            passes as f64 / starts.len() as f64
        );
    }
    let mut e = Session::with_scenario(&empty(), &[]);
    let (p, t) = measure_is(&mut e, 1, 1);
    let empty_ms = t as f64 / f64::from(p) / 1e6;
    println!("empty grid from (1,1): {p} passes, {empty_ms:.1} ms per pass");
    // Two orders beat one, and a pass costs what a 1968 program's would (the thesis: about
    // 100 ms), not ten times more or less.
    assert!(rows[0].0 < rows[1].0);
    for (_, ms) in &rows {
        assert!((30.0..300.0).contains(ms), "{ms} ms per pass");
    }
    assert!((30.0..300.0).contains(&empty_ms));
}
