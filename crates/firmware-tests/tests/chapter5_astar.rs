//! Chapter V on the PDP-8 (docs/chapter5.md, "A* in the firmware"): the planner's A*
//! (`ch5astar.pa`, selected by `AS`) against Dijkstra (`firmware_tests::Grid`, independent
//! code) on the empty table, the corridor maze, the doorway and `figure13`, and measured
//! against Ford's algorithm in emulated time.

#![allow(clippy::print_stdout)]

mod chapter5_common;

use chapter5_common::{Call, call_path, empty, say, session_with, timed};
use firmware_tests::{DEFAULT_COSTS, DIRS, Grid, INF, MAZE, Session, addr, index, maze_cells};
use table::Scenario;

/// The heuristic as the firmware computes it (AHEUR): 2 max(dx, dy) + min(dx, dy).
fn h((x, y): (i32, i32), (tx, ty): (i32, i32)) -> u32 {
    let (dx, dy) = ((x - tx).unsigned_abs(), (y - ty).unsigned_abs());
    2 * dx.max(dy) + dx.min(dy)
}

/// Whether `h` is consistent for move costs `costs` on the 15 × 15 grid: h(t, t) = 0 and
/// h(p) <= cost(d) + h(p + d) for every point, target and move.
fn consistent(costs: &[u32; 8]) -> bool {
    let points: Vec<(i32, i32)> = (1..=15)
        .flat_map(|x| (1..=15).map(move |y| (x, y)))
        .collect();
    points.iter().all(|&t| {
        h(t, t) == 0
            && points.iter().all(|&p| {
                DIRS.iter().zip(costs).all(|(&(dx, dy), &c)| {
                    let q = (p.0 + dx, p.1 + dy);
                    !(1..=15).contains(&q.0) || !(1..=15).contains(&q.1) || h(p, t) <= c + h(q, t)
                })
            })
    })
}

/// The heuristic is consistent (so admissible) with our costs, 2 along an axis and 3
/// diagonally, and with any larger ones; with cheaper moves it is not, which is why ASTAR
/// hands such costs to Ford.
#[test]
fn the_heuristic_is_consistent_with_our_costs() {
    assert!(consistent(&DEFAULT_COSTS));
    assert!(consistent(&[3, 4, 3, 4, 3, 4, 3, 4]));
    assert!(!consistent(&[1, 3, 1, 3, 1, 3, 1, 3]));
    assert!(!consistent(&[2, 2, 2, 2, 2, 2, 2, 2]));
    // Admissible: never above the true cost on the empty grid.
    let g = Grid::default();
    for s in [(1, 1), (8, 8), (15, 3)] {
        let d = g.dijkstra(s, &DEFAULT_COSTS);
        for x in 1..=15 {
            for y in 1..=15 {
                assert!(h(s, (x, y)) <= d[index(x, y)].unwrap());
            }
        }
    }
}

/// A grid of the tests: its name, its held cells, the assembly-time option naming them.
struct TestGrid {
    name: &'static str,
    cells: Vec<(i32, i32)>,
}

impl TestGrid {
    fn all() -> Vec<TestGrid> {
        let scenario_cells = |name: &str| {
            let sc = Scenario::builtin(name).unwrap();
            let w = table::formal::World::from_scenario(&sc);
            let mut cells: Vec<(i32, i32)> = (0..225)
                .filter(|&k| w.wall[k])
                .map(table::formal::point)
                .collect();
            // The blocks, held points too (the grid point whose cell holds the centre).
            cells.extend(sc.blocks.iter().map(|b| {
                (
                    (b.centre[0] + 0.5).round() as i32,
                    (b.centre[1] + 0.5).round() as i32,
                )
            }));
            cells
        };
        vec![
            TestGrid {
                name: "empty table",
                cells: vec![],
            },
            TestGrid {
                name: "maze",
                cells: maze_cells(),
            },
            TestGrid {
                name: "doorway",
                cells: scenario_cells("doorway"),
            },
            TestGrid {
                name: "figure13",
                cells: scenario_cells("figure13"),
            },
            // A ring of wall round (8,8): its inside unreachable from outside and back.
            TestGrid {
                name: "ring",
                cells: (6..=10)
                    .flat_map(|x| (6..=10).map(move |y| (x, y)))
                    .filter(|&(x, y)| x == 6 || x == 10 || y == 6 || y == 10)
                    .collect(),
            },
        ]
    }

    fn grid(&self) -> Grid {
        Grid::with_held(&self.cells)
    }

    /// The planner with these cells preloaded as walls (WALTBL), A* selected.
    fn session(&self) -> Session {
        let option = firmware_tests::walls_option(&self.cells);
        let mut s = if self.name == "maze" {
            session_with(&empty(), &[MAZE])
        } else {
            session_with(&empty(), &[("walls.pa", option.as_str())])
        };
        say(&mut s, &["AS"]);
        assert_eq!(
            s.word(s.symbol("SPATH")),
            s.symbol("ASTAR"),
            "AS selects A*"
        );
        s
    }

    /// The free points of a coarse lattice: the pairs the tests plan between.
    fn points(&self) -> Vec<(i32, i32)> {
        let g = self.grid();
        let mut p: Vec<(i32, i32)> = [1, 5, 8, 11, 15]
            .iter()
            .flat_map(|&x| [1, 5, 8, 11, 15].iter().map(move |&y| (x, y)))
            .filter(|&(x, y)| !g.held(x, y))
            .collect();
        if p.len() < 4 {
            // The maze's lattice points are walls: its corridors' ends instead.
            p = (1..=15)
                .flat_map(|x| (1..=15).map(move |y| (x, y)))
                .filter(|&(x, y)| !g.held(x, y) && (x + 2 * y) % 7 == 0)
                .collect();
        }
        p
    }
}

/// Follows the arrows the planner left from `to` back to `from`: every move an edge of the
/// grid, their costs adding up to D(to).
fn check_arrows(s: &Session, g: &Grid, from: (i32, i32), to: (i32, i32), d: u32) {
    let mut at = to;
    let mut sum = 0;
    for _ in 0..225 {
        if at == from {
            assert_eq!(sum, d, "the arrows' costs from {from:?} to {to:?}");
            return;
        }
        let arrow = usize::from((s.word(addr::MTAB + index(at.0, at.1) as u16) >> 8) & 0o17);
        assert!(arrow < 8, "an arrow at {at:?}");
        let (dx, dy) = DIRS[arrow];
        let prev = (at.0 - dx, at.1 - dy);
        assert_eq!(g.step(prev, arrow), Some(at), "an edge into {at:?}");
        sum += DEFAULT_COSTS[arrow];
        at = prev;
    }
    panic!("no way back from {to:?} to {from:?}");
}

/// A* with a target gives Dijkstra's cost to it, along arrows that are edges of the graph,
/// on every test grid and between every pair of the lattice (unreachable targets too); with
/// no target (IS), Dijkstra's costs everywhere.
#[test]
fn astar_is_dijkstra_on_every_grid() {
    for tg in TestGrid::all() {
        let g = tg.grid();
        let mut s = tg.session();
        let astar = s.symbol("ASTAR");
        // The open list never overflows (AOVF would hand the planning to Ford): a breakpoint
        // there stops call_path with a panic.
        let aovf = s.symbol("AOVF");
        s.sys.machine_mut().set_breakpoint(aovf);
        let points = tg.points();
        let mut unreachable = 0;
        if tg.name == "ring" {
            assert!(
                points.contains(&(8, 8)),
                "the ring's inside is planned to and from"
            );
        }
        for &from in &points {
            let truth = g.dijkstra(from, &DEFAULT_COSTS);
            for &to in &points {
                let c = call_path(&mut s, astar, from, to);
                let d = s.word(addr::DTAB + index(to.0, to.1) as u16);
                match truth[index(to.0, to.1)] {
                    Some(t) => {
                        assert_eq!(u32::from(d), t, "{}: {from:?} to {to:?}", tg.name);
                        check_arrows(&s, &g, from, to, t);
                        assert!(c.passes >= 1 && c.passes <= 225);
                    }
                    None => {
                        assert_eq!(d, INF, "{}: {from:?} to {to:?}", tg.name);
                        unreachable += 1;
                    }
                }
            }
        }
        // IS with A*: every state settled, no target.
        let from = points[0];
        say(&mut s, &["IS", &format!("{:02},{:02}", from.0, from.1)]);
        assert_eq!(
            s.distances(),
            g.dijkstra(from, &DEFAULT_COSTS),
            "{}",
            tg.name
        );
        println!(
            "{}: {} pairs checked, {unreachable} unreachable",
            tg.name,
            points.len() * points.len()
        );
    }
}

/// Patched costs A* cannot take (cheaper than 2 and 3) go to Ford: the same D as Ford's.
#[test]
fn astar_hands_cheap_costs_to_ford() {
    let tg = &TestGrid::all()[2];
    let mut s = tg.session();
    let m = s.sys.machine_mut();
    for d in 0..8 {
        m.write(addr::COSTS + d, 1);
    }
    let astar = s.symbol("ASTAR");
    let c = call_path(&mut s, astar, (3, 2), (12, 13));
    let costs = [1; 8];
    let truth = tg.grid().dijkstra((3, 2), &costs);
    assert_eq!(s.distances(), truth);
    assert!(c.passes > 1 && c.passes < 40, "Ford's passes, {}", c.passes);
}

/// A* against Ford in emulated time: the table of docs/chapter5.md, generated here and
/// compared with the document.
#[test]
fn astar_against_ford_in_emulated_time() {
    let mut rows = Vec::new();
    for tg in TestGrid::all().into_iter().take(3) {
        let g = tg.grid();
        let mut s = tg.session();
        let (astar, ford) = (s.symbol("ASTAR"), s.symbol("ALGRTM"));
        let points = tg.points();
        let (mut a_time, mut a_exp, mut f_time, mut f_passes, mut n, mut starts) =
            (0u64, 0u64, 0u64, 0u64, 0u64, 0u64);
        let mut faster = 0;
        for &from in &points {
            let f: Call = call_path(&mut s, ford, from, from);
            let truth = g.dijkstra(from, &DEFAULT_COSTS);
            f_time += f.time;
            f_passes += u64::from(f.passes);
            starts += 1;
            for &to in &points {
                if to == from || truth[index(to.0, to.1)].is_none() {
                    continue;
                }
                let a = call_path(&mut s, astar, from, to);
                a_time += a.time;
                a_exp += u64::from(a.passes);
                n += 1;
                if a.time < f.time {
                    faster += 1;
                }
            }
        }
        // IS under A*: no target, every state settled (Dijkstra with the open list).
        let (is_in, is_out) = (s.symbol("ASTAR") + 1, s.symbol("ISAL"));
        let (mut d_time, mut d_exp) = (0u64, 0u64);
        for &from in &points {
            let t = timed(
                &mut s,
                &["IS", &format!("{:02},{:02}", from.0, from.1)],
                &[(is_in, is_out)],
            );
            d_time += t.inside[0];
            d_exp += u64::from(s.word(addr::PASSES));
        }
        let row = format!(
            "| {} | {} | {:.1} ms, {:.1} passes | {:.1} ms, {:.1} states expanded | {:.1} | {faster} of {n} | {:.1} ms, {:.1} states |",
            tg.name,
            n,
            f_time as f64 / starts as f64 / 1e6,
            f_passes as f64 / starts as f64,
            a_time as f64 / n as f64 / 1e6,
            a_exp as f64 / n as f64,
            (f_time as f64 / starts as f64) / (a_time as f64 / n as f64),
            d_time as f64 / starts as f64 / 1e6,
            d_exp as f64 / starts as f64,
        );
        println!("{row}");
        rows.push(row);
    }
    let doc = include_str!("../../../docs/chapter5.md");
    for row in &rows {
        assert!(
            doc.contains(row.as_str()),
            "docs/chapter5.md lacks the row\n{row}"
        );
    }
}

/// AS and FO switch the planner's shortest-path routine; a command neither CMDINT's table nor
/// Chapter V's knows is still `?`.
#[test]
fn as_and_fo_select_the_routine_and_unknown_commands_are_refused() {
    let mut s = session_with(&empty(), &[]);
    let (spath, astar, ford) = (s.symbol("SPATH"), s.symbol("ASTAR"), s.symbol("ALGRTM"));
    assert_eq!(s.word(spath), ford, "Ford by default");
    say(&mut s, &["AS"]);
    assert_eq!(s.word(spath), astar);
    // (PASSES read from memory, the word PC would type.)
    say(&mut s, &["IS", "01,01"]);
    assert_eq!(s.word(addr::PASSES), 225, "A*: every state expanded");
    say(&mut s, &["FO", "IS", "01,01"]);
    assert_eq!(s.word(spath), ford);
    assert_eq!(s.word(addr::PASSES), 2, "Ford: two passes");
    say(&mut s, &["QQ"]);
    assert!(s.text().ends_with("QQ?\nREADY\n"), "{}", s.text());
}
