//! The planner's distances and paths against an independent Dijkstra over the same grid,
//! edge rule and costs (`firmware_tests::Grid`), on the empty table, the maze and random
//! walls; and GO through the maze on the table.

use firmware_tests::{DEFAULT_COSTS, DIRS, Grid, MAZE, Session, index, maze_cells};
use pdp8::time::{Nanos, SECOND};
use proptest::prelude::*;
use rig::{Motor, SessionStop};
use table::Scenario;

const S: Nanos = SECOND;

fn scenario_at(x: i32, y: i32) -> Scenario {
    let toml = format!("[jaws]\ngrid = [{x}, {y}]\nopening = 0.0\n");
    Scenario::from_toml(&toml, "empty").expect("scenario")
}

fn coords(x: i32, y: i32) -> String {
    format!("{x:02},{y:02}")
}

/// IS from `start`; the planner's distances must be Dijkstra's.
fn plan_and_check(s: &mut Session, grid: &Grid, start: (i32, i32)) {
    let stop = s.dialogue(["IS".to_string(), coords(start.0, start.1)], 600 * S);
    assert_eq!(stop, SessionStop::ScriptDone);
    assert!(s.until_ready(60 * S), "{}", s.text());
    assert!(s.text().ends_with("GR AT EQ. FS?\nREADY\n"), "{}", s.text());
    assert_eq!(
        s.distances(),
        grid.dijkstra(start, &DEFAULT_COSTS),
        "from {start:?}"
    );
}

/// FS to `fin`: NO PATH exactly when Dijkstra finds none; else every step legal, ending at
/// `fin`, with Dijkstra's cost.
fn check_path(s: &mut Session, grid: &Grid, start: (i32, i32), fin: (i32, i32)) {
    let stop = s.dialogue(["FS".to_string(), coords(fin.0, fin.1)], 600 * S);
    assert_eq!(stop, SessionStop::ScriptDone);
    assert!(s.until_ready(60 * S), "{}", s.text());
    let best = grid.dijkstra(start, &DEFAULT_COSTS)[index(fin.0, fin.1)];
    let text = s.text();
    let Some(best) = best else {
        assert!(text.ends_with(")\nNO PATH\nREADY\n"), "{text}");
        return;
    };
    assert!(text.ends_with(")\nREADY\n"), "{text}");
    let mut at = start;
    let mut cost = 0;
    let path = s.path();
    for &d in &path {
        let d = usize::from(d);
        assert!(d < 8, "digit {d}");
        at = grid
            .step(at, d)
            .unwrap_or_else(|| panic!("illegal move {d} from {at:?}"));
        cost += DEFAULT_COSTS[d];
    }
    assert_eq!(at, fin, "{path:?}");
    assert_eq!(cost, best, "{path:?}");
}

#[test]
fn on_the_empty_table_distances_and_paths_are_dijkstras() {
    let grid = Grid::default();
    for start in [(1, 1), (8, 8), (15, 15), (15, 1), (3, 12)] {
        let mut s = Session::with_scenario(&scenario_at(start.0, start.1), &[]);
        plan_and_check(&mut s, &grid, start);
        for fin in [(15, 15), (1, 15), (2, 9), (1, 1), start] {
            check_path(&mut s, &grid, start, fin);
        }
    }
}

#[test]
fn in_the_maze_distances_and_paths_are_dijkstras() {
    let grid = Grid::with_held(&maze_cells());
    let mut s = Session::new("maze", &[MAZE]);
    for start in [(1, 1), (15, 15), (7, 9), (1, 15), (13, 2)] {
        plan_and_check(&mut s, &grid, start);
        for fin in [(15, 15), (1, 1), (9, 7), (15, 1), (4, 15)] {
            check_path(&mut s, &grid, start, fin);
        }
    }
}

#[test]
fn go_through_the_maze_on_the_table_ends_at_the_corner_without_a_lost_pulse() {
    let grid = Grid::with_held(&maze_cells());
    let mut s = Session::new("maze", &[MAZE]);
    plan_and_check(&mut s, &grid, (1, 1));
    check_path(&mut s, &grid, (1, 1), (15, 15));
    let steps = s.path().len() as u64;
    let stop = s.dialogue(["GO"], 600 * S);
    assert_eq!(stop, SessionStop::ScriptDone);
    s.sys.run_for(steps * S);
    assert!(s.text().ends_with("GO\nREADY\n"), "{}", s.text());
    assert_eq!(s.jaws(), (1450, 1450));
    let x = s.sys.rig().pulses(Motor::X);
    let y = s.sys.rig().pulses(Motor::Y);
    assert_eq!((x.lost, y.lost), (0, 0));
    // Every step is 100 pulses on one or two motors.
    let moves: u64 = s
        .path()
        .iter()
        .map(|&d| {
            let (dx, dy) = DIRS[usize::from(d)];
            u64::from(dx != 0) + u64::from(dy != 0)
        })
        .sum();
    assert_eq!(x.issued + y.issued, 100 * moves);
    let lost = s.sys.plant().truth().lost_pulses;
    assert_eq!((lost.x, lost.y), (0, 0));
}

/// WALTBL preloaded with `cells`, as the maze option does.
fn walls_option(cells: &[(i32, i32)]) -> String {
    let mut text = format!("*36\n        {:04o}\n*3620\n", cells.len());
    for (x, y) in cells {
        text.push_str(&format!("        {:04o}\n", 16 * x + y));
    }
    text
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn with_random_walls_distances_and_paths_are_dijkstras(
        cells in proptest::collection::btree_set((1i32..=15, 1i32..=15), 0..60),
        start in (1i32..=15, 1i32..=15),
        fin in (1i32..=15, 1i32..=15),
    ) {
        let cells: Vec<(i32, i32)> = cells.into_iter().collect();
        let option = walls_option(&cells);
        let grid = Grid::with_held(&cells);
        let mut s = Session::with_scenario(&scenario_at(start.0, start.1), &[("walls.pa", option.as_str())]);
        plan_and_check(&mut s, &grid, start);
        check_path(&mut s, &grid, start, fin);
    }
}

#[test]
fn the_maze_dialogue_go_ends_at_the_goal_and_no_path_when_walled_off() {
    let grid = Grid::with_held(&maze_cells());
    let mut s = Session::new("maze", &[MAZE]);
    let stop = s.dialogue(["IS", "01,01", "FS", "15,15", "TP", "GO"], 600 * S);
    assert_eq!(stop, SessionStop::ScriptDone);
    let steps = s.path().len() as u64;
    s.sys.run_for(steps * S);
    assert!(s.until_ready(10 * S));
    let digits: String = s.path().iter().map(|d| char::from(b'0' + d)).collect();
    assert_eq!(
        s.text(),
        format!(
            "\nREADY\nIS\nINIT STATE=(01,01)\nGR AT EQ. FS?\nREADY\nFS\nFINAL STATE=(15,15)\n\
             READY\nTP\n{digits}\nREADY\nGO\nREADY\n"
        )
    );
    assert_eq!(s.jaws(), (1450, 1450));
    let best = grid.dijkstra((1, 1), &DEFAULT_COSTS)[index(15, 15)].expect("reachable");
    let cost: u32 = s
        .path()
        .iter()
        .map(|&d| DEFAULT_COSTS[usize::from(d)])
        .sum();
    assert_eq!(cost, best);
    // (14,14) is a maze wall; walls at (14,15) and (15,14) close the corner off.
    let stop = s.dialogue(
        [
            "NM", "14,15", "W", "NM", "15,14", "W", "IS", "01,01", "FS", "15,15",
        ],
        600 * S,
    );
    assert_eq!(stop, SessionStop::ScriptDone);
    assert!(s.until_ready(10 * S));
    assert!(
        s.text()
            .ends_with("FS\nFINAL STATE=(15,15)\nNO PATH\nREADY\n"),
        "{}",
        s.text()
    );
    assert_eq!(s.word(firmware_tests::addr::WALCNT), 98);
}
