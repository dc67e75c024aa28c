//! Scenario parsing: the built-ins, errors with positions, and no panics on any text.

use proptest::prelude::*;
use table::scenario::BUILTIN_NAMES;
use table::{Position, Scenario, ScenarioErrorKind, Table};

#[test]
fn the_three_builtins_parse_validate_and_build() {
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
    let door = Scenario::builtin("doorway").unwrap();
    assert_eq!(door.walls.len(), 2);
    assert_eq!(
        (door.walls[0].max[0], door.walls[1].min[0]),
        (6.0, 8.0),
        "a 2-inch doorway"
    );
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
