//! The thesis's performance figures measured on our machine (Chapter IV: about 100 ms per
//! Ford pass on a 15 x 15 graph; the maze in about 8 passes with two sweep orders, about 27
//! with one). Measurements, reported in docs/firmware.md (run with `--nocapture`); the
//! assertions are the pass counts worked out by hand and wide sanity bounds.
#![allow(clippy::print_stdout)]

use firmware_tests::{DEFAULT_COSTS, Grid, MAZE, Session, addr, maze_cells, walls_option};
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
        let stop = s.sys.run_until(s.sys.now() + 100 * MILLISECOND);
        // A slice that ends just before a breakpoint's instruction leaves the machine there, and
        // the next run does not stop at the instruction it starts from: take it as reached.
        let at = match stop {
            StopReason::Breakpoint(a) => Some(a),
            _ => Some(s.sys.machine().cpu().pc).filter(|&pc| pc == entry || pc == exit),
        };
        if at == Some(entry) {
            t0 = Some(s.sys.now());
        } else if at == Some(exit) {
            t1 = Some(s.sys.now());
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

/// What one maze's rows of the table hold.
struct Figures {
    /// Mean passes with two orders, with one.
    mean: [f64; 2],
    /// Mean ms per pass with two orders, with one.
    ms_per_pass: [f64; 2],
}

/// The most sweep-direction runs along any shortest path the planner's arrows give from the
/// last IS's initial state: a run is a stretch of moves all with the lower-left order (N, NE,
/// E, NW: the index grows) or all against it (SE, S, SW, W). A lower-left pass carries D along
/// a whole run with the order in one go, but only one move of a run against it, so every
/// change between the two kinds along a path is work for the other order.
fn most_runs(s: &Session) -> u32 {
    let delta: [i32; 8] = [15, 16, 1, -14, -15, -16, -1, 14];
    let mut most = 0;
    for k in 0..225i32 {
        if s.word(addr::DTAB + k as u16) == firmware_tests::INF {
            continue;
        }
        let (mut at, mut runs, mut last) = (k, 0, None);
        while i32::from(s.word(addr::STRTK)) != at {
            let arrow = (s.word(addr::MTAB + at as u16) >> 8) & 0o17;
            let d = delta[usize::from(arrow)];
            let with = d > 0;
            if last != Some(with) {
                runs += 1;
                last = Some(with);
            }
            at -= d;
        }
        most = most.max(runs);
    }
    most
}

/// The thesis's table on one maze: every free starting state, two orders and one, each IS's
/// pass count checked against the rule as the thesis states it ([`Grid::ford_passes`]).
fn table_for(name: &str, s: &mut Session, walls: &[(i32, i32)]) -> Figures {
    let grid = Grid::with_held(walls);
    let starts: Vec<(i32, i32)> = (1..=15)
        .flat_map(|y| (1..=15).map(move |x| (x, y)))
        .filter(|c| !walls.contains(c))
        .collect();
    let n = starts.len() as f64;
    let mut figures = Figures {
        mean: [0.0; 2],
        ms_per_pass: [0.0; 2],
    };
    let mut per_start = vec![[0u16; 2]; starts.len()];
    for (row, (label, sr)) in [("two sweep orders", 0o5000), ("one sweep order", 0o5001)]
        .into_iter()
        .enumerate()
    {
        s.sys.machine_mut().set_switches(sr);
        let (mut passes, mut time, mut most, mut runs) = (0u64, 0u64, 0u16, 0u64);
        for (i, &(x, y)) in starts.iter().enumerate() {
            let (p, t) = measure_is(s, x, y);
            let expected = grid.ford_passes((x, y), &DEFAULT_COSTS, 64, row == 1);
            assert_eq!(u32::from(p), expected, "{name} from ({x},{y}), {label}");
            per_start[i][row] = p;
            passes += u64::from(p);
            time += t;
            most = most.max(p);
            runs += u64::from(most_runs(s));
        }
        let mean = passes as f64 / n;
        let ms_per_pass = time as f64 / passes as f64 / 1e6;
        println!(
            "{name}, {label}: {} starting states, mean {mean:.1} passes (most {most}), \
             {ms_per_pass:.1} ms per pass, mean {:.2} s per IS; the most sweep-direction runs \
             along a shortest path, mean over the starts {:.1}",
            starts.len(),
            time as f64 / n / 1e9,
            runs as f64 / n
        );
        figures.mean[row] = mean;
        figures.ms_per_pass[row] = ms_per_pass;
    }
    let (ratio, at) = per_start
        .iter()
        .zip(&starts)
        .map(|(p, c)| (f64::from(p[1]) / f64::from(p[0]), *c))
        .fold((0.0, (0, 0)), |a, b| if b.0 > a.0 { b } else { a });
    println!("{name}: two orders save at most a factor {ratio:.2} (from {at:?})");
    // The criterion's effect (two orders): patched at 0021 as an operator would.
    s.sys.machine_mut().set_switches(0o5000);
    for crit in [16u16, 256] {
        s.sys.machine_mut().write(addr::CRIT, crit);
        let mut passes = 0u64;
        for &(x, y) in &starts {
            let p = measure_is(s, x, y).0;
            assert_eq!(
                u32::from(p),
                grid.ford_passes((x, y), &DEFAULT_COSTS, u32::from(crit), false)
            );
            passes += u64::from(p);
        }
        println!(
            "{name}, two sweep orders, criterion {crit}: mean {:.1} passes",
            passes as f64 / n
        );
    }
    s.sys.machine_mut().write(addr::CRIT, 64);
    figures
}

#[test]
fn the_thesis_table_measured_on_the_maze() {
    let mut s = Session::new("maze", &[MAZE]);
    let rows = table_for("maze", &mut s, &maze_cells());
    let mut e = Session::with_scenario(&empty(), &[]);
    let (p, t) = measure_is(&mut e, 1, 1);
    let empty_ms = t as f64 / f64::from(p) / 1e6;
    println!("empty grid from (1,1): {p} passes, {empty_ms:.1} ms per pass");
    // Two orders beat one, and a pass costs what a 1968 program's would (the thesis: about
    // 100 ms), not ten times more or less.
    assert!(rows.mean[0] < rows.mean[1]);
    for ms in &rows.ms_per_pass {
        assert!((30.0..300.0).contains(ms), "{ms} ms per pass");
    }
    assert!((30.0..300.0).contains(&empty_ms));
}

#[test]
fn the_thesis_table_measured_on_the_thesis_maze() {
    let scenario = Scenario::builtin("thesis-maze").expect("built in");
    let walls = scenario.wall_cells();
    let option = walls_option(&walls);
    let mut s = Session::with_scenario(&scenario, &[("thesis-maze walls", &option)]);
    assert_eq!(s.word(addr::WALCNT), 36);
    let rows = table_for("thesis-maze", &mut s, &walls);
    // On the open maze the two orders save more than on the corridors.
    assert!(rows.mean[0] * 2.0 < rows.mean[1], "{:?}", rows.mean);
    for ms in &rows.ms_per_pass {
        assert!((30.0..300.0).contains(ms), "{ms} ms per pass");
    }
}

/// Wall points, 1-based (x, y).
type Walls = Vec<(i32, i32)>;

/// Corners (changes of direction) along the planner's path from the initial state to every
/// state it reached, read off its arrows as GTPATH reads them: (paths, corners).
fn corners(s: &Session) -> (u64, u64) {
    let delta: [i32; 8] = [15, 16, 1, -14, -15, -16, -1, 14];
    let start = i32::from(s.word(addr::STRTK));
    let (mut paths, mut turns) = (0, 0);
    for k in 0..225i32 {
        if k == start || s.word(addr::DTAB + k as u16) == firmware_tests::INF {
            continue;
        }
        let (mut at, mut last) = (k, None);
        while at != start {
            let arrow = (s.word(addr::MTAB + at as u16) >> 8) & 0o17;
            if last.is_some_and(|l| l != arrow) {
                turns += 1;
            }
            last = Some(arrow);
            at -= delta[usize::from(arrow)];
        }
        paths += 1;
    }
    (paths, turns)
}

/// The tie rule (TIES at 0045): 0, the first direction in N, NE … NW always wins a tie (the
/// thesis's Figure 7a policy); 1, the thesis's rule for jaw motion, "the commands in the
/// opposite order at each node" (Figure 8a), at states of odd index. Corners per path over
/// the paths from every third free starting state to every state reached, on the figures'
/// grids; the costs (D) must be the same either way.
#[test]
fn corners_per_path_under_either_tie_rule() {
    let thesis = Scenario::builtin("thesis-maze").expect("built in");
    let thesis_walls = thesis.wall_cells();
    let thesis_option = walls_option(&thesis_walls);
    let grids: [(&str, Session, Walls); 3] = [
        (
            "empty grid",
            Session::with_scenario(&empty(), &[]),
            Vec::new(),
        ),
        ("maze", Session::new("maze", &[MAZE]), maze_cells()),
        (
            "thesis-maze",
            Session::with_scenario(&thesis, &[("thesis-maze walls", &thesis_option)]),
            thesis_walls,
        ),
    ];
    for (name, mut s, walls) in grids {
        assert_eq!(s.word(0o45), 1, "the thesis's rule is the default");
        let starts: Vec<(i32, i32)> = (1..=15)
            .flat_map(|y| (1..=15).map(move |x| (x, y)))
            .filter(|c| !walls.contains(c))
            .step_by(3)
            .collect();
        let mut per_rule = Vec::new();
        for ties in [0u16, 1] {
            s.sys.machine_mut().write(0o45, ties);
            let (mut paths, mut turns, mut ds) = (0, 0, Vec::new());
            for &(x, y) in &starts {
                measure_is(&mut s, x, y);
                let (p, t) = corners(&s);
                paths += p;
                turns += t;
                ds.push(s.distances());
            }
            per_rule.push((turns as f64 / paths as f64, ds));
        }
        assert_eq!(
            per_rule[0].1, per_rule[1].1,
            "{name}: the tie rule changes no cost"
        );
        println!(
            "{name}: corners per path, {} starting states: first direction wins {:.2}, \
             the thesis's opposite order at odd states {:.2}",
            starts.len(),
            per_rule[0].0,
            per_rule[1].0
        );
    }
}
