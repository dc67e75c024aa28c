//! Scenario parsing: the built-ins, errors with positions, and no panics on any text.

mod common;

use proptest::prelude::*;
use table::scenario::BUILTIN_NAMES;
use table::{Direction, Motor, Position, PulseOutcome, Scenario, ScenarioErrorKind, Table};

#[test]
fn the_builtins_parse_validate_and_build() {
    for name in BUILTIN_NAMES {
        let s = Scenario::builtin(name).unwrap_or_else(|e| panic!("{e}"));
        s.validate().unwrap();
        Table::new(&s).unwrap();
        assert!(!s.description.is_empty());
    }
    let film = Scenario::builtin("film").unwrap();
    assert_eq!(
        film.blocks
            .iter()
            .map(|b| b.name.as_str())
            .collect::<Vec<_>>(),
        ["A", "unknown"]
    );
    assert_eq!(film.walls.len(), 1);
    // The extended wall covers grid points (12, 4)..=(12, 13): x 11..12, y 3..13 inches.
    assert_eq!(film.walls[0].min, [11.0, 3.0]);
    assert_eq!(film.walls[0].max, [12.0, 13.0]);
    // The reconstructed Figure 12: three 12-unit walls on rows 4, 8, 12, gaps at alternate
    // ends.
    let thesis = Scenario::builtin("thesis-maze").unwrap();
    let cells = thesis.wall_cells();
    let expected: Vec<(i32, i32)> = [(4, 1..=12), (8, 4..=15), (12, 1..=12)]
        .into_iter()
        .flat_map(|(j, xs)| xs.map(move |i| (i, j)))
        .collect();
    assert_eq!(cells, expected);
    assert!(thesis.description.contains("RECONSTRUCTION"));
    // The film's wall, by grid point.
    assert_eq!(
        film.wall_cells(),
        (4..=13).map(|j| (12, j)).collect::<Vec<_>>()
    );
    let door = Scenario::builtin("doorway").unwrap();
    assert_eq!(door.walls.len(), 2);
    // Wall cells (1, 8)..=(5, 8) and (9, 8)..=(15, 8): x 0..5 and 8..15, y 7..8 inches.
    assert_eq!(
        (door.walls[0].min, door.walls[0].max),
        ([0.0, 7.0], [5.0, 8.0])
    );
    assert_eq!(
        (door.walls[1].min, door.walls[1].max),
        ([8.0, 7.0], [15.0, 8.0]),
        "a 3-inch doorway"
    );
    // B on grid point (7, 8) in the door, A on (4, 4): (i - 0.5, j - 0.5) inches, 0.75 square.
    assert_eq!(
        door.blocks
            .iter()
            .map(|b| (b.name.as_str(), b.centre, b.size))
            .collect::<Vec<_>>(),
        [
            ("B", [6.5, 7.5], [0.75, 0.75]),
            ("A", [3.5, 3.5], [0.75, 0.75])
        ]
    );
    // Jaws shut at grid (3, 2): (250, 150) pulses.
    assert_eq!(
        (
            door.jaws.x_pulses,
            door.jaws.y_pulses,
            door.jaws.opening_pulses
        ),
        (250, 150, 0)
    );
    assert!(door.description.contains("(12, 13)"), "X is named");
    let maze = Scenario::builtin("maze").unwrap();
    assert_eq!(
        (
            maze.jaws.x_pulses,
            maze.jaws.y_pulses,
            maze.jaws.opening_pulses
        ),
        (50, 50, 0)
    );
    assert!(maze.walls.len() > 30);
    assert!(matches!(
        Scenario::builtin("chess").unwrap_err().kind,
        ScenarioErrorKind::UnknownBuiltin(_)
    ));
}

/// The maze is connected from (1, 1) to (15, 15) through grid points no wall covers.
#[test]
fn the_maze_can_be_solved() {
    let maze = Scenario::builtin("maze").unwrap();
    let free = |i: i32, j: i32| {
        let (x, y) = (f64::from(i) - 0.5, f64::from(j) - 0.5);
        !maze
            .walls
            .iter()
            .any(|w| w.min[0] < x && x < w.max[0] && w.min[1] < y && y < w.max[1])
    };
    let mut seen = vec![(1, 1)];
    let mut k = 0;
    while k < seen.len() {
        let (i, j) = seen[k];
        k += 1;
        for (di, dj) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
            let n = (i + di, j + dj);
            if (1..=15).contains(&n.0)
                && (1..=15).contains(&n.1)
                && free(n.0, n.1)
                && !seen.contains(&n)
            {
                seen.push(n);
            }
        }
    }
    assert!(seen.contains(&(15, 15)));
}

/// The planner's full-jaws rule on the doorway: a grid point is forbidden when any point of its
/// 8-neighbourhood (itself included) has its centre inside a wall or an object. Of the wall's
/// row only the door's centre column (7, 8) is allowed, and only once B has left it; then the
/// grid joins the jaws' start (3, 2) to X (12, 13), and before that it does not.
#[test]
fn the_doorway_is_passable_on_the_grid_only_through_its_centre_once_b_has_gone() {
    let door = &Scenario::builtin("doorway").unwrap();
    let allowed = |with_b: bool| {
        let occupied = move |i: i32, j: i32| {
            let (x, y) = (f64::from(i) - 0.5, f64::from(j) - 0.5);
            let inside =
                |min: [f64; 2], max: [f64; 2]| min[0] < x && x < max[0] && min[1] < y && y < max[1];
            door.walls.iter().any(|w| inside(w.min, w.max))
                || door
                    .blocks
                    .iter()
                    .filter(|b| with_b || b.name != "B")
                    .any(|b| {
                        let h = [b.size[0] / 2.0, b.size[1] / 2.0];
                        inside(
                            [b.centre[0] - h[0], b.centre[1] - h[1]],
                            [b.centre[0] + h[0], b.centre[1] + h[1]],
                        )
                    })
        };
        move |i: i32, j: i32| {
            (1..=15).contains(&i)
                && (1..=15).contains(&j)
                && (-1..=1).all(|di| {
                    (-1..=1).all(|dj| {
                        let (a, b) = (i + di, j + dj);
                        !((1..=15).contains(&a) && (1..=15).contains(&b) && occupied(a, b))
                    })
                })
        }
    };
    let reaches = |ok: &dyn Fn(i32, i32) -> bool, from: (i32, i32), to: (i32, i32)| {
        let mut seen = vec![from];
        let mut k = 0;
        while k < seen.len() {
            let (i, j) = seen[k];
            k += 1;
            for (di, dj) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                let n = (i + di, j + dj);
                if ok(n.0, n.1) && !seen.contains(&n) {
                    seen.push(n);
                }
            }
        }
        seen.contains(&to)
    };
    let with_b = allowed(true);
    let without_b = allowed(false);
    assert!(with_b(3, 2) && with_b(12, 13), "start and X are allowed");
    assert_eq!((1..=15).filter(|&i| with_b(i, 8)).count(), 0);
    assert_eq!(
        (1..=15).filter(|&i| without_b(i, 8)).collect::<Vec<_>>(),
        [7]
    );
    assert!(!reaches(&with_b, (3, 2), (12, 13)), "B blocks the door");
    assert!(reaches(&without_b, (3, 2), (12, 13)));
}

/// `n` pulses at 200 per second; returns (moved, lost, every contact bit seen closed).
fn drive(t: &mut Table, motor: Motor, dir: Direction, n: usize) -> (usize, usize, u16) {
    let mut seen = 0;
    let mut moved = 0;
    for _ in 0..n {
        if t.pulse(motor, dir) == PulseOutcome::Moved {
            moved += 1;
        }
        t.advance(common::PULSE_NS);
        seen |= t.sensors().contacts;
    }
    (moved, n - moved, seen)
}

/// Driven by hand on the table model: the jaws open wide (1.5 in) at the start, go east to
/// grid x = 7 and north to (7, 7) and then onto B at (7, 8). Their fingers, at x 5.5..5.75 and
/// 7.25..7.5 in (carriage 6.5 +- 0.75 +- 0.25), pass between the door posts (x 5 and 8) and
/// either side of B (x 6.125..6.875) touching nothing; closing grasps B, and B is carried
/// north through the door.
#[test]
fn wide_open_jaws_straddle_b_in_the_doorway_without_touching_the_posts() {
    let mut t = Table::new(&Scenario::builtin("doorway").unwrap()).unwrap();
    use Direction::Positive as P;
    assert_eq!(drive(&mut t, Motor::Jaw, P, 150), (150, 0, 0));
    assert_eq!(drive(&mut t, Motor::X, P, 400), (400, 0, 0));
    assert_eq!(drive(&mut t, Motor::Y, P, 500), (500, 0, 0));
    let truth = t.truth();
    assert_eq!((truth.jaws.x_pulses, truth.jaws.y_pulses), (650, 650));
    assert_eq!(drive(&mut t, Motor::Y, P, 100), (100, 0, 0));
    common::settle(&mut t, 100);
    let [west, east] = t.finger_rects();
    let span = |f: ([f64; 2], [f64; 2])| {
        [
            f.0[0] - f.1[0],
            f.0[0] + f.1[0],
            f.0[1] - f.1[1],
            f.0[1] + f.1[1],
        ]
    };
    let close = |a: [f64; 4], b: [f64; 4]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9);
    assert!(close(span(west), [5.5, 5.75, 7.125, 7.875]), "{west:?}");
    assert!(close(span(east), [7.25, 7.5, 7.125, 7.875]), "{east:?}");
    let truth = t.truth();
    assert_eq!(truth.lost_pulses.x + truth.lost_pulses.y, 0);
    assert_eq!(
        truth.contact_counts.iter().sum::<u64>(),
        0,
        "no sensor closed"
    );
    let b = &truth.blocks[0];
    assert_eq!(
        (b.name.as_str(), b.x_in, b.y_in),
        ("B", 6.5, 7.5),
        "B untouched"
    );
    // Close onto B: 75 pulses to its faces, one more to grasp it.
    assert_eq!(drive(&mut t, Motor::Jaw, Direction::Negative, 76).0, 76);
    assert_eq!(t.truth().grasped.as_deref(), Some("B"));
    // Carry it north through the door to (7, 10): the held jaws span 5.875..7.125 in.
    assert_eq!(drive(&mut t, Motor::Y, P, 200), (200, 0, 0));
    common::settle(&mut t, 100);
    let b = &t.truth().blocks[0];
    assert!(
        (b.x_in - 6.5).abs() < 1e-5 && (b.y_in - 9.5).abs() < 1e-5,
        "{b:?}"
    );
}

fn err(text: &str) -> table::ScenarioError {
    Scenario::from_toml(text, "t.toml").unwrap_err()
}

#[test]
fn unknown_keys_are_reported_with_their_line_and_column() {
    let e = err("[jaws]\ngrid = [1, 1]\nopenning = 0.5\n");
    assert!(matches!(e.kind, ScenarioErrorKind::Syntax(_)), "{e}");
    assert_eq!(e.position, Some(Position { line: 3, column: 1 }));
    assert!(e.to_string().starts_with("t.toml:3:1: "), "{e}");
    assert!(e.to_string().contains("openning"), "{e}");
    let e = err("colour = \"red\"\n");
    assert_eq!(e.position.map(|p| p.line), Some(1));
}

#[test]
fn overlapping_bodies_name_both_and_the_second_record() {
    let text =
        "[[block]]\nname = \"a\"\ngrid = [3, 3]\n\n[[block]]\nname = \"b\"\nat = [2.9, 2.6]\n";
    let e = err(text);
    assert_eq!(
        e.kind,
        ScenarioErrorKind::Overlap {
            a: "b".into(),
            b: "a".into()
        }
    );
    assert_eq!(e.position.map(|p| p.line), Some(5), "{e}");
    let e = err(
        "[[wall]]\nname = \"w\"\ncells = [[2, 2], [4, 2]]\n[[block]]\nname = \"a\"\ngrid = [3, 2]\n",
    );
    assert_eq!(
        e.kind,
        ScenarioErrorKind::Overlap {
            a: "a".into(),
            b: "w".into()
        }
    );
    assert_eq!(e.position.map(|p| p.line), Some(4));
    // Touching is allowed: 0.75-inch blocks 0.75 apart.
    Scenario::from_toml(
        "[[block]]\nname = \"a\"\nat = [3.0, 3.0]\n[[block]]\nname = \"b\"\nat = [3.75, 3.0]\n",
        "t",
    )
    .unwrap();
    let e =
        err("[jaws]\nat = [2.5, 2.5]\nopening = 0.5\n[[block]]\nname = \"a\"\nat = [2.0, 2.5]\n");
    assert!(
        matches!(e.kind, ScenarioErrorKind::Overlap { .. }),
        "the west finger is on it: {e}"
    );
}

#[test]
fn bodies_off_the_table_are_rejected() {
    let e = err("[[block]]\nname = \"a\"\nat = [14.8, 3.0]\n");
    assert_eq!(e.kind, ScenarioErrorKind::OffTable { what: "a".into() });
    assert_eq!(e.position.map(|p| p.line), Some(1));
    let e = err("[[wall]]\nfrom = [-1.0, 0.0]\nto = [1.0, 1.0]\n");
    assert_eq!(
        e.kind,
        ScenarioErrorKind::OffTable {
            what: "wall 1".into()
        }
    );
    let e = err("\n[[block]]\nname = \"a\"\ngrid = [16, 3]\n");
    assert!(
        matches!(e.kind, ScenarioErrorKind::OffGrid { i: 16, j: 3, .. }),
        "{e}"
    );
    // At the `[16, 3]` value: "grid = " is 7 characters.
    assert_eq!(e.position, Some(Position { line: 4, column: 8 }), "{e}");
}

#[test]
fn bad_numbers_are_rejected_with_a_reason() {
    // Each error sits at the offending value: `key = ` is len("key = ") characters, so the
    // value starts one column after that.
    for (text, line, column) in [
        (
            "[[block]]\nname = \"a\"\ngrid = [3, 3]\nmass = -5.0\n",
            4,
            8,
        ),
        (
            "[[block]]\nname = \"a\"\ngrid = [3, 3]\nfriction = nan\n",
            4,
            12,
        ),
        ("[options]\nfriction = inf\n", 2, 12),
        ("\n[jaws]\ngrid = [3, 3]\nopening = 2.0\n", 4, 11),
        ("[table]\nwidth = 0.0\n", 2, 9),
    ] {
        let e = err(text);
        assert!(
            matches!(e.kind, ScenarioErrorKind::BadNumber { .. }),
            "{text}: {e}"
        );
        assert_eq!(e.position, Some(Position { line, column }), "{e}");
    }
    let e = err("[jaws]\nat = [3.005, 3.0]\n");
    assert!(
        matches!(e.kind, ScenarioErrorKind::NotWholePulses { .. }),
        "{e}"
    );
    let e = err("[[block]]\nname = \"a\"\nmass = \"heavy\"\ngrid = [1, 1]\n");
    assert!(matches!(e.kind, ScenarioErrorKind::Syntax(_)));
    assert_eq!(e.position.map(|p| p.line), Some(3), "{e}");
    let e = err("[[block]]\nname = \"a\"\ngrid = [1, 1]\nat = [0.5, 0.5]\n");
    assert!(matches!(e.kind, ScenarioErrorKind::Ambiguous { .. }));
    let e = err("[[block]]\nname = \"a\"\ngrid = [1, 1]\n[[block]]\nname = \"a\"\ngrid = [3, 1]\n");
    assert_eq!(e.kind, ScenarioErrorKind::DuplicateName("a".into()));
}

#[test]
fn positions_count_characters_from_one() {
    assert_eq!(
        Position::of_offset("ab\ncd", 4),
        Position { line: 2, column: 2 }
    );
    assert_eq!(
        Position::of_offset("é\nx", 3),
        Position { line: 2, column: 1 }
    );
    assert_eq!(
        Position::of_offset("ab", 99),
        Position { line: 1, column: 3 }
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,200}") {
        let _ = Scenario::from_toml(&text, "p");
    }

    #[test]
    fn mangled_builtins_never_panic(which in 0usize..3, cut in 0usize..2000, junk in "[\\[\\]=\", a-z0-9.\\n-]{0,12}") {
        let base = Scenario::builtin_text(BUILTIN_NAMES[which]).unwrap();
        let mut cut = cut.min(base.len());
        while !base.is_char_boundary(cut) { cut -= 1; }
        let text = format!("{}{}{}", &base[..cut], junk, &base[cut..]);
        if let Ok(s) = Scenario::from_toml(&text, "p") {
            prop_assert!(Table::new(&s).is_ok());
        }
    }
}

/// Every value error is reported at the value's own line and column, not its table's header,
/// and range errors state the range with its unit. Columns are worked out by counting the
/// characters before the value (`key = [` and any earlier elements).
#[test]
fn value_errors_point_at_the_value_and_state_the_range() {
    // A block's size element on line 7: "size = [0.75, " is 14 characters.
    let e = err(
        "description = \"x\"\n\n\n[[block]]\nname = \"a\"\ngrid = [3, 3]\nsize = [0.75, 0.05]\n",
    );
    assert_eq!(
        e.position,
        Some(Position {
            line: 7,
            column: 15
        }),
        "{e}"
    );
    assert_eq!(
        e.to_string(),
        "t.toml:7:15: bad number for a size[1]: 0.05 (0.1 to 10 inches)"
    );
    let e = err("[[block]]\nname = \"a\"\ngrid = [3, 3]\nsize = [0.0, 0.75]\n");
    assert_eq!(e.position, Some(Position { line: 4, column: 9 }), "{e}");

    // [table] width on line 2: "width = " is 8 characters.
    let e = err("[table]\nwidth = 0.5\n");
    assert_eq!(
        e.to_string(),
        "t.toml:2:9: bad number for table.width: 0.5 (1 to 100 inches)"
    );
    let e = err("[table]\nwidth = 15.0\nheight = 200.0\n");
    assert_eq!(
        e.position,
        Some(Position {
            line: 3,
            column: 10
        }),
        "{e}"
    );

    // Mass on line 5: "mass = " is 7 characters.
    let e = err("[[block]]\nname = \"a\"\ngrid = [3, 3]\nsize = [1.0, 1.0]\nmass = 0.5\n");
    assert_eq!(
        e.to_string(),
        "t.toml:5:8: bad number for a mass: 0.5 (1 to 10000 grams)"
    );

    // Jaws opening on line 3: "opening = " is 10 characters; the message gives the range.
    let e = err("[jaws]\ngrid = [3, 3]\nopening = 99.0\n");
    assert_eq!(
        e.to_string(),
        "t.toml:3:11: bad number for jaws opening: 99 (0 to 1.5 inches)"
    );
    let e = err("[jaws]\nopening = 0.555\n");
    assert!(
        matches!(e.kind, ScenarioErrorKind::NotWholePulses { .. }),
        "{e}"
    );
    assert_eq!(
        e.position,
        Some(Position {
            line: 2,
            column: 11
        }),
        "{e}"
    );

    // Jaws position: off the 15-inch table at the x element ("at = [" is 6 characters) ...
    let e = err("[jaws]\nat = [150.5, 150.0]\n");
    assert_eq!(
        e.to_string(),
        "t.toml:2:7: bad number for jaws at[0]: 150.5 (0 to 15 inches (the table's width))"
    );
    // ... the y element, after "at = [3.0, " (11 characters) ...
    let e = err("[jaws]\nat = [3.0, 15.5]\n");
    assert_eq!(
        e.position,
        Some(Position {
            line: 2,
            column: 12
        }),
        "{e}"
    );
    assert!(
        e.to_string()
            .contains("(0 to 15 inches (the table's height))"),
        "{e}"
    );
    // ... off whole pulses ...
    let e = err("[jaws]\nat = [3.0, 3.005]\n");
    assert_eq!(
        e.to_string(),
        "t.toml:2:12: jaws at[1] = 3.005 in is not a whole number of 0.01-inch pulses"
    );
    // ... and a block's position element ("at = [1.0, " is 11 characters).
    let e = err("[[block]]\nname = \"a\"\nat = [1.0, nan]\n");
    assert_eq!(
        e.position,
        Some(Position {
            line: 3,
            column: 12
        }),
        "{e}"
    );
    // A wall's `to` element on line 3 ("to = [" is 6 characters).
    let e = err("[[wall]]\nfrom = [1.0, 1.0]\nto = [inf, 2.0]\n");
    assert_eq!(e.position, Some(Position { line: 3, column: 7 }), "{e}");
    // A wall's second grid cell ("cells = [[2, 2], " is 17 characters).
    let e = err("[[wall]]\ncells = [[2, 2], [2, 40]]\n");
    assert!(matches!(e.kind, ScenarioErrorKind::OffGrid { .. }), "{e}");
    assert_eq!(
        e.position,
        Some(Position {
            line: 2,
            column: 18
        }),
        "{e}"
    );
    // Options: finger size's first element ("finger_size = [" is 15 characters).
    let e = err("[options]\nfinger_size = [3.0, 0.75]\n");
    assert_eq!(
        e.to_string(),
        "t.toml:2:16: bad number for options.finger_size[0]: 3 (0.05 to 2 inches)"
    );
}
