//! The full-jaws graph (JAWS at 0043 non-zero, set by `JF`, cleared by `JE`): every point held
//! by an object or a wall and its west and east neighbours closed (the open jaws' axis), checked against the independent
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
fn by_hand_a_single_object_at_8_8_closes_it_and_its_east_and_west_neighbours_with_full_jaws() {
    let mut s = Session::with_scenario(&scenario_at(1, 1), &[]);
    let mut lines = name_objects(&[(8, 8)]);
    lines.push("JF".to_string());
    say(&mut s, &lines);
    assert_ne!(s.word(addr::JAWS), 0);
    assert!(s.text().ends_with("B1\nREADY\nJF\nREADY\n"), "{}", s.text());
    let d = plan(&mut s, (1, 1));
    let at = |x, y| d[index(x, y)];
    // The fingers close along x: the object in them sticks out west and east, so (7,8),
    // (8,8) and (9,8) are closed and the points north, south and diagonal of it stay open.
    for x in 7..=9 {
        assert_eq!(at(x, 8), None, "({x},8) is the object or beside it along x");
    }
    // Five diagonals to (6,6): 15, untouched; six to (7,7), 18, and east to (8,7), right
    // under the object: 20.
    assert_eq!(at(6, 6), Some(15));
    assert_eq!(at(7, 7), Some(18));
    assert_eq!(at(8, 7), Some(20));
    // (8,9), right over it, is on the far side of the closed row: a path crosses row 8 at
    // x <= 6 or x >= 10, and cannot leave (6,8) diagonally (NE from it cuts (7,8)'s corner):
    // five diagonals to (6,6), three north to (6,9), two east: 15 + 6 + 4 = 25.
    assert_eq!(at(8, 9), Some(25));
    // (10,10): six diagonals to (7,7), three east to (10,7), three north: 18 + 6 + 6 = 30
    // (not nine diagonals, 27, through the object).
    assert_eq!(at(10, 10), Some(30));
    assert_eq!(
        d,
        Grid::with_held(&[(8, 8)])
            .full_jaws()
            .dijkstra((1, 1), &DEFAULT_COSTS)
    );
    // Moves out of a closed point stay: from (9,8), beside the object, NE is 3, N is 2; the
    // object and its other neighbour stay closed.
    let d = plan(&mut s, (9, 8));
    assert_eq!(d[index(9, 8)], Some(0));
    assert_eq!(d[index(10, 9)], Some(3));
    assert_eq!(d[index(9, 9)], Some(2));
    assert_eq!(d[index(8, 8)], None);
    assert_eq!(d[index(7, 8)], None);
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
    // The maze's corridors are one cell wide. Grown along x, every vertical corridor is
    // closed (a wall cell on each side), the horizontal ones stay open where no wall cell
    // ends beside them: from (15,15) the top row east of the wall at (4,15) (x 6-15: (5,15)
    // is beside it), and nothing else (row 14 is wall from x 6 to 14, closed from 5 to 15).
    let d = plan(&mut s, (15, 15));
    let reached: Vec<usize> = (0..225).filter(|&k| d[k].is_some()).collect();
    assert_eq!(reached, (6..=15).map(|x| index(x, 15)).collect::<Vec<_>>());
    for start in [(1, 1), (15, 15), (7, 9), (1, 15), (13, 2)] {
        let d = plan(&mut s, start);
        assert_eq!(d, grid.dijkstra(start, &DEFAULT_COSTS));
        for fin in [(15, 15), (1, 1), (9, 7), (15, 1), (4, 15), (6, 15)] {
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
    // Walls along x = 5 (y 1-11) and x = 10 (y 5-15): full jaws close x 4-6 up to y 11 and
    // x 9-11 from y 5; open are x 1-3, 7-8 and 12-15, joined at y 12-15 and y 1-4. No
    // diagonal may cut a closed point's corner. By hand, (1,1) to (15,15): to (3,3), 6;
    // north to (3,12), 18; east to (7,12), 8; SE to (8,11), 3; south to (8,4), 14; east to
    // (12,4), 8 (NE from (11,4) would cut (11,5)'s corner); three diagonals to (15,7), 9;
    // eight north, 16: 82.
    let mut cells: Vec<(i32, i32)> = (1..=11).map(|y| (5, y)).collect();
    cells.extend((5..=15).map(|y| (10, y)));
    let option = walls_option(&cells);
    let grid = Grid::with_held(&cells).full_jaws();
    let mut s = Session::with_scenario(&scenario_at(1, 1), &[("walls.pa", option.as_str())]);
    say(&mut s, &["JF".to_string()]);
    assert_eq!(plan(&mut s, (1, 1)), grid.dijkstra((1, 1), &DEFAULT_COSTS));
    assert_eq!(s.distances()[index(15, 15)], Some(82));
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
    // (3,3) closes (2,3), (3,3), (4,3): two east to (3,1) (4), NE to (4,2) (3), east to
    // (5,2) (2; NE from (4,2) would cut (4,3)'s corner), three diagonals and three north to
    // (8,8) (15): 24, not the 21 of the open diagonal. (8,8) itself is open, and so is (4,4)
    // diagonally beside the object.
    assert_eq!(d[index(8, 8)], Some(24));
    assert_eq!(d[index(3, 3)], None);
    assert_eq!(d[index(4, 3)], None);
    assert_eq!(d[index(4, 4)], Some(12));
    assert_eq!(
        d,
        Grid::with_held(&[(3, 3)])
            .full_jaws()
            .dijkstra((1, 1), &DEFAULT_COSTS)
    );
}

#[test]
fn an_object_whose_place_is_not_known_is_no_obstacle_with_full_jaws_either() {
    // A at (8,8) whose place became unknown (OBTABL's place 0, as after a grasp that closed on
    // nothing), B at (3,3) in the jaws (HELD): nothing is an obstacle, so the full-jaws graph
    // is the blank grid with its edges, as CG builds it, and SETGR writes nothing outside the
    // 225 masks. (Before issue 11 SETGR handed GROW the point 0: BLOCK then wrote into the
    // graph pages' spare words between DTAB and MTAB, Chapter V's run-time storage.)
    let mut s = Session::with_scenario(&scenario_at(1, 1), &[]);
    let mut lines = name_objects(&[(8, 8), (3, 3)]);
    lines.push("JE".to_string());
    say(&mut s, &lines);
    let spare = addr::DTAB + 225..addr::MTAB;
    for a in spare.clone() {
        s.sys.machine_mut().write(a, 0o5252);
    }
    s.sys.machine_mut().write(addr::OBTABL + 1, 0);
    s.sys.machine_mut().write(addr::HELD, 0o63);
    say(&mut s, &["JF".to_string()]);
    for a in spare {
        assert_eq!(s.word(a), 0o5252, "{a:04o} written");
    }
    let masks =
        |s: &Session| -> Vec<u16> { (0..225).map(|k| s.word(addr::MTAB + k) & 0o377).collect() };
    let full = masks(&s);
    say(&mut s, &["CG".to_string()]);
    assert_eq!(full, masks(&s));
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

/// What the directional rule opens up, on the built-in scenarios with their walls and blocks
/// known (walls in WALTBL, blocks named with NM): the points the full jaws may stand on and the
/// points reachable from the scenario's start, before (grown all round) and after (along x),
/// the firmware's full-jaws D checked against the reference for the rule now.
#[test]
fn what_the_directional_rule_opens_up_on_maze_film_and_doorway() {
    for name in ["maze", "film", "doorway", "thesis-maze"] {
        let scenario = Scenario::builtin(name).expect("built in");
        let walls = scenario.wall_cells();
        let blocks: Vec<(i32, i32)> = scenario
            .blocks
            .iter()
            .map(|b| ((b.centre[0] + 0.5) as i32, (b.centre[1] + 0.5) as i32))
            .collect();
        let start = (
            (scenario.jaws.x_pulses + 50) / 100,
            (scenario.jaws.y_pulses + 50) / 100,
        );
        let mut held = walls.clone();
        held.extend(&blocks);
        let grid = Grid::with_held(&held);
        let option = walls_option(&walls);
        let mut s = Session::with_scenario(&scenario, &[("walls.pa", option.as_str())]);
        let mut lines = name_objects(&blocks);
        lines.push("JF".to_string());
        say(&mut s, &lines);
        let d = plan(&mut s, start);
        assert_eq!(
            d,
            grid.full_jaws().dijkstra(start, &DEFAULT_COSTS),
            "{name}"
        );
        let count = |g: &Grid| {
            let free = (1..=15)
                .flat_map(|y| (1..=15).map(move |x| (x, y)))
                .filter(|&(x, y)| !g.held(x, y))
                .count();
            let reached = g
                .dijkstra(start, &DEFAULT_COSTS)
                .iter()
                .filter(|d| d.is_some())
                .count();
            (free, reached)
        };
        let (free0, reached0) = count(&grid.full_jaws_all_round());
        let (free1, reached1) = count(&grid.full_jaws());
        println!(
            "{name}: full-jaws points free {free0} -> {free1}, reachable from {start:?} \
             {reached0} -> {reached1} (grown all round -> along x)"
        );
        assert!(free1 >= free0 && reached1 >= reached0);
    }
}

/// The directional rule on the table: A held, carried by the planner's own full-jaws paths
/// (IS, FS, GO) round a wall cell and round a block, through every neighbour position the
/// rule leaves open (north, south and the four diagonals) and past the closed ones (west and
/// east): no pulse lost or rolled back, no contact sensor closed, A held all the way, B and
/// the wall untouched.
#[test]
fn carrying_past_a_wall_and_a_block_at_every_open_neighbour_loses_no_pulse() {
    let toml = "[jaws]\ngrid = [5, 2]\nopening = 0.0\n\
                [[wall]]\nname = \"W\"\ncells = [[10, 11], [10, 11]]\n\
                [[block]]\nname = \"A\"\ngrid = [5, 5]\n\
                [[block]]\nname = \"B\"\ngrid = [10, 6]\n";
    let scenario = Scenario::from_toml(toml, "carry past").expect("scenario");
    let option = walls_option(&[(10, 11)]);
    let mut s = Session::with_scenario(&scenario, &[("walls.pa", option.as_str())]);
    let lines: Vec<String> = [
        "NM", "05,05", "A1", "NM", "10,06", "B1", "IS", "05,02", "PK", "A1",
    ]
    .map(String::from)
    .to_vec();
    say(&mut s, &lines);
    assert!(s.text().ends_with("WIDTH=0.75 IN\nREADY\n"), "{}", s.text());
    assert_eq!(s.sys.plant().truth().grasped.as_deref(), Some("A"));
    let b0 = s.block_at("B");
    let contacts0 = s.sys.plant().truth().contact_counts.clone();
    // Round B at (10,6), then round the wall at (10,11), each neighbour left open in turn.
    let tour = [
        (9, 7),
        (10, 7),
        (11, 7),
        (11, 5),
        (10, 5),
        (9, 5),
        (9, 7),
        (9, 10),
        (10, 10),
        (11, 10),
        (11, 12),
        (10, 12),
        (9, 12),
        (9, 10),
    ];
    let mut at = (5, 5);
    for &to in &tour {
        say(
            &mut s,
            &[
                "IS".to_string(),
                coords(at.0, at.1),
                "FS".to_string(),
                coords(to.0, to.1),
                "GO".to_string(),
            ],
        );
        assert!(s.text().ends_with("GO\nREADY\n"), "to {to:?}: {}", s.text());
        assert_eq!(s.jaws(), (100 * to.0 - 50, 100 * to.1 - 50), "to {to:?}");
        at = to;
    }
    let t = s.sys.plant().truth();
    assert_eq!(
        (
            t.lost_pulses.x,
            t.lost_pulses.y,
            t.lost_pulses.jaw,
            t.rolled_back_pulses
        ),
        (0, 0, 0, 0)
    );
    assert_eq!(t.contact_counts, contacts0, "no contact sensor closed");
    assert_eq!(t.grasped.as_deref(), Some("A"));
    assert!(!s.text().contains("COLLISION"));
    assert!(!s.text().contains("GRIP") && !s.text().contains("DROPPED"));
    let b1 = s.block_at("B");
    assert!(
        (b1.0 - b0.0).abs() < 1e-6 && (b1.1 - b0.1).abs() < 1e-6,
        "B moved"
    );
}
