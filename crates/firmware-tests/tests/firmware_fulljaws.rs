//! The full-jaws graph (JAWS at 0043 non-zero, set by `JF`, cleared by `JE`): every point held
//! by an object or a wall and its eight neighbours closed, checked against the independent
//! Dijkstra over `Grid::full_jaws` on the empty table with objects, the maze and random walls,
//! and by hand around a single object.

#![allow(clippy::print_stdout)]

use firmware_tests::{DEFAULT_COSTS, Grid, MAZE, Session, addr, index, maze_cells};
use pdp8::time::{Nanos, SECOND};
use proptest::prelude::*;
use rig::SessionStop;
use table::Scenario;

const S: Nanos = SECOND;

fn scenario_at(x: i32, y: i32) -> Scenario {
    let toml = format!("[jaws]\ngrid = [{x}, {y}]\nopening = 0.0\n");
    Scenario::from_toml(&toml, "empty").expect("scenario")
}

fn coords(x: i32, y: i32) -> String {
    format!("{x:02},{y:02}")
}

/// Types `lines`; the program must come back to READY.
fn say(s: &mut Session, lines: &[String]) {
    let stop = s.dialogue(lines.iter().cloned(), 600 * S);
    assert_eq!(stop, SessionStop::ScriptDone);
    assert!(s.until_ready(60 * S), "{}", s.text());
}

/// IS from `start`; returns the planner's distances.
fn plan(s: &mut Session, start: (i32, i32)) -> Vec<Option<u32>> {
    say(s, &["IS".to_string(), coords(start.0, start.1)]);
    assert!(s.text().ends_with("GR AT EQ. FS?\nREADY\n"), "{}", s.text());
    s.distances()
}

/// FS to `fin`: NO PATH exactly when Dijkstra on `grid` finds none; else every step is an
/// edge of `grid`, ending at `fin` with Dijkstra's cost.
fn check_path(s: &mut Session, grid: &Grid, start: (i32, i32), fin: (i32, i32)) {
    say(s, &["FS".to_string(), coords(fin.0, fin.1)]);
    let text = s.text();
    let Some(best) = grid.dijkstra(start, &DEFAULT_COSTS)[index(fin.0, fin.1)] else {
        assert!(text.ends_with(")\nNO PATH\nREADY\n"), "{text}");
        return;
    };
    assert!(text.ends_with(")\nREADY\n"), "{text}");
    let (mut at, mut cost) = (start, 0);
    for &d in &s.path() {
        let d = usize::from(d);
        at = grid
            .step(at, d)
            .unwrap_or_else(|| panic!("illegal full-jaws move {d} from {at:?}"));
        cost += DEFAULT_COSTS[d];
    }
    assert_eq!((at, cost), (fin, best));
}

/// NM lines naming objects B1, B2, … at `cells`.
fn name_objects(cells: &[(i32, i32)]) -> Vec<String> {
    let mut lines = Vec::new();
    for (k, &(x, y)) in cells.iter().enumerate() {
        lines.push("NM".to_string());
        lines.push(coords(x, y));
        lines.push(format!("B{}", k + 1));
    }
    lines
}

#[test]
fn by_hand_a_single_object_at_8_8_closes_its_eight_neighbours_with_full_jaws() {
    let mut s = Session::with_scenario(&scenario_at(1, 1), &[]);
    let mut lines = name_objects(&[(8, 8)]);
    lines.push("JF".to_string());
    say(&mut s, &lines);
    assert_ne!(s.word(addr::JAWS), 0);
    assert!(s.text().ends_with("B1\nREADY\nJF\nREADY\n"), "{}", s.text());
    let d = plan(&mut s, (1, 1));
    let at = |x, y| d[index(x, y)];
    for x in 7..=9 {
        for y in 7..=9 {
            assert_eq!(at(x, y), None, "({x},{y}) is the object or next to it");
        }
    }
    // Five diagonals to (6,6): 15, untouched.
    assert_eq!(at(6, 6), Some(15));
    // (10,10) is nine diagonals away (27) through the block; around it, e.g. five diagonals
    // to (6,6), four east to (10,6), four north: 15 + 8 + 8 = 31 (a path below the block
    // crosses column 10 at some y <= 6; y = 6 is the cheapest, 23 + 8).
    assert_eq!(at(10, 10), Some(31));
    assert_eq!(
        at(6, 10),
        Some(23),
        "five diagonals and four north, beside the block"
    );
    // (15,15): 31 to (10,10)'s way point (10,6), then five diagonals and four north: 23 + 23.
    assert_eq!(at(15, 15), Some(46));
    // Moves out of a closed point stay: from (9,9), next to the object, NE is 3, N is 2; the
    // object and its other neighbours stay closed.
    let d = plan(&mut s, (9, 9));
    assert_eq!(d[index(9, 9)], Some(0));
    assert_eq!(d[index(10, 10)], Some(3));
    assert_eq!(d[index(9, 10)], Some(2));
    assert_eq!(d[index(8, 8)], None);
    assert_eq!(d[index(8, 9)], None);
    // JE: the empty-jaws graph again, where (7,7) is six diagonals from (1,1) and only the
    // object's point is closed.
    say(&mut s, &["JE".to_string()]);
    assert_eq!(s.word(addr::JAWS), 0);
    let d = plan(&mut s, (1, 1));
    assert_eq!(d[index(7, 7)], Some(18));
    // (9,8), beside the object: no diagonal into it from (8,7) or (8,9) (they cut its
    // corner); six diagonals and two east to (9,7), 22, then north: 24.
    assert_eq!(d[index(9, 8)], Some(24));
    assert_eq!(d[index(8, 8)], None);
    assert_eq!(
        d,
        Grid::with_held(&[(8, 8)]).dijkstra((1, 1), &DEFAULT_COSTS)
    );
}

#[test]
fn with_objects_on_the_empty_table_full_jaws_distances_and_paths_are_dijkstras() {
    let objects = [(8, 8), (3, 12), (12, 3), (1, 6), (15, 10)];
    let grid = Grid::with_held(&objects);
    let full = grid.full_jaws();
    for start in [(1, 1), (15, 15), (8, 12)] {
        let mut s = Session::with_scenario(&scenario_at(start.0, start.1), &[]);
        let mut lines = name_objects(&objects);
        lines.push("JF".to_string());
        say(&mut s, &lines);
        assert_eq!(plan(&mut s, start), full.dijkstra(start, &DEFAULT_COSTS));
        for fin in [(15, 15), (1, 15), (10, 10), (1, 1), (2, 5)] {
            check_path(&mut s, &full, start, fin);
        }
        // JE: the empty-jaws results, unchanged.
        say(&mut s, &["JE".to_string()]);
        assert_eq!(plan(&mut s, start), grid.dijkstra(start, &DEFAULT_COSTS));
    }
}

#[test]
fn in_the_maze_full_jaws_distances_and_paths_are_dijkstras() {
    let grid = Grid::with_held(&maze_cells()).full_jaws();
    let mut s = Session::new("maze", &[MAZE]);
    say(&mut s, &["JF".to_string()]);
    // The maze's corridors are one cell wide: every grid point is a wall or next to one, so
    // with full jaws no move enters any point. From any start only the start itself is
    // reached, the first pass changes nothing (one pass), and every other FS is NO PATH.
    for start in [(1, 1), (15, 15), (7, 9), (1, 15), (13, 2)] {
        let d = plan(&mut s, start);
        assert_eq!(d, grid.dijkstra(start, &DEFAULT_COSTS));
        let reached: Vec<usize> = (0..225).filter(|&k| d[k].is_some()).collect();
        assert_eq!(reached, [index(start.0, start.1)]);
        assert_eq!(s.word(addr::PASSES), 1);
        for fin in [(15, 15), (1, 1), (9, 7), (15, 1), (4, 15)] {
            check_path(&mut s, &grid, start, fin);
        }
    }
    // JE: the maze's empty-jaws graph again, (15,15) reachable from (1,1).
    say(&mut s, &["JE".to_string()]);
    let empty = Grid::with_held(&maze_cells());
    assert_eq!(plan(&mut s, (1, 1)), empty.dijkstra((1, 1), &DEFAULT_COSTS));
    assert!(s.distances()[index(15, 15)].is_some());
}

#[test]
fn in_a_maze_with_wider_corridors_full_jaws_still_get_through() {
    // Walls along x = 5 (y 1-11) and x = 10 (y 5-15): full jaws close x 4-6 up to y 12 and
    // x 9-11 from y 4; open are x 1-3, 7-8 and 12-15, joined at y 13-15 and y 1-3. No
    // diagonal may cut a closed point's corner, so the gaps are entered and left straight.
    // By hand, (1,1) to (15,15): to (3,13) 2 diagonals + 10 north, 26; east to (7,13), 8;
    // to (8,3) 1 diagonal + 9 south, 21; east to (12,3), 8; to (15,15) 3 diagonals + 9
    // north, 27: 90.
    let mut cells: Vec<(i32, i32)> = (1..=11).map(|y| (5, y)).collect();
    cells.extend((5..=15).map(|y| (10, y)));
    let option = walls_option(&cells);
    let grid = Grid::with_held(&cells).full_jaws();
    let mut s = Session::with_scenario(&scenario_at(1, 1), &[("walls.pa", option.as_str())]);
    say(&mut s, &["JF".to_string()]);
    assert_eq!(plan(&mut s, (1, 1)), grid.dijkstra((1, 1), &DEFAULT_COSTS));
    assert_eq!(s.distances()[index(15, 15)], Some(90));
    assert_eq!(s.distances()[index(4, 1)], None);
    check_path(&mut s, &grid, (1, 1), (15, 15));
    println!(
        "corridors, full jaws, from (1,1): {} passes, D(15,15) = {:?}",
        s.word(addr::PASSES),
        s.distances()[index(15, 15)]
    );
}

#[test]
fn the_held_object_is_no_obstacle() {
    // HELD (0044) = (8,8): part 2's hook. SETGR skips that object, full jaws or empty.
    let mut s = Session::with_scenario(&scenario_at(1, 1), &[]);
    let mut lines = name_objects(&[(8, 8), (3, 3)]);
    lines.push("JE".to_string());
    say(&mut s, &lines);
    s.sys.machine_mut().write(addr::HELD, 0o210);
    say(&mut s, &["JF".to_string()]);
    let d = plan(&mut s, (1, 1));
    // (3,3) closes 2-4 x 2-4: four east to (5,1) (8), then three diagonals and four north
    // to (8,8) (17): 25, not the 21 of the open diagonal. (8,8) itself is open.
    assert_eq!(d[index(8, 8)], Some(25));
    assert_eq!(d[index(3, 3)], None);
    assert_eq!(d[index(4, 4)], None);
    assert_eq!(
        d,
        Grid::with_held(&[(3, 3)])
            .full_jaws()
            .dijkstra((1, 1), &DEFAULT_COSTS)
    );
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
    #![proptest_config(ProptestConfig::with_cases(12))]
    #[test]
    fn with_random_walls_full_jaws_distances_and_paths_are_dijkstras(
        cells in proptest::collection::btree_set((1i32..=15, 1i32..=15), 0..25),
        start in (1i32..=15, 1i32..=15),
        fin in (1i32..=15, 1i32..=15),
    ) {
        let cells: Vec<(i32, i32)> = cells.into_iter().collect();
        let option = walls_option(&cells);
        let grid = Grid::with_held(&cells).full_jaws();
        let mut s = Session::with_scenario(&scenario_at(start.0, start.1), &[("walls.pa", option.as_str())]);
        say(&mut s, &["JF".to_string()]);
        prop_assert_eq!(plan(&mut s, start), grid.dijkstra(start, &DEFAULT_COSTS));
        check_path(&mut s, &grid, start, fin);
    }
}
