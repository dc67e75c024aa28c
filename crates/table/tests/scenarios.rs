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
    assert_eq!(e.position.map(|p| p.line), Some(2));
}

#[test]
fn bad_numbers_are_rejected_with_a_reason() {
    for (text, line) in [
        ("[[block]]\nname = \"a\"\ngrid = [3, 3]\nmass = -5.0\n", 1),
        (
            "[[block]]\nname = \"a\"\ngrid = [3, 3]\nfriction = nan\n",
            1,
        ),
        ("[options]\nfriction = inf\n", 1),
        ("\n[jaws]\ngrid = [3, 3]\nopening = 2.0\n", 2),
        ("[table]\nwidth = 0.0\n", 1),
    ] {
        let e = err(text);
        assert!(
            matches!(e.kind, ScenarioErrorKind::BadNumber { .. }),
            "{text}: {e}"
        );
        assert_eq!(e.position.map(|p| p.line), Some(line), "{e}");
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
