//! Chapter V on the PDP-8 (docs/chapter5.md, "SW"): `SW`, Switch(A, B) by eq. 6, against the
//! host's eq. 6 (`table::formal::switch`, independent code).

#![allow(clippy::print_stdout)]

mod chapter5_common;

use chapter5_common::{S, refuses_each, say, session_on, timed};
use firmware_tests::addr;
use table::Scenario;
use table::formal::{Situation, World, index, switch};

/// All SR switches down executes a plan; this one up only types it.
const PLAN_ONLY: u16 = 0o4000;

/// Two blocks on the open table and a short wall between them (so that A, carried round,
/// cannot go straight): Switch(A1, B1) with two places for A and two for the jaws.
const SWITCH: &str = r#"
description = "Switch(A, B): two blocks to trade places, a wall between."
[jaws]
grid = [3, 2]
opening = 0.0
[[wall]]
name = "the wall between"
cells = [[8, 3], [8, 6]]
[[block]]
name = "A"
grid = [4, 4]
[[block]]
name = "B"
grid = [12, 4]
"#;

fn scenario() -> Scenario {
    Scenario::from_toml(SWITCH, "switch").unwrap()
}

/// The operator's places for A, {x(i)}, and for the jaws, {y(j)}, in both SW tests.
const XS: [(i32, i32); 3] = [(8, 9), (6, 1), (10, 10)];
const YS: [(i32, i32); 2] = [(1, 1), (13, 12)];

/// Eq. 6 on the host for A1 at (4,4), B1 at (12,4), the jaws at (3,2) and [`XS`], [`YS`].
fn host_switch(w: &World) -> table::formal::Switch {
    switch(
        w,
        &Situation {
            objects: vec![index((4, 4)), index((12, 4))],
            jaws: index((3, 2)),
        },
        0,
        1,
        &XS.map(index),
        &YS.map(index),
    )
}

/// Types the start state (03,02), every wall of `w` (NM … W) and the two blocks' names, as the
/// operator tells the planner what is on the table before SW.
fn tell_the_table(s: &mut firmware_tests::Session, w: &World) {
    let mut lines = vec!["IS".to_string(), "03,02".to_string()];
    lines.extend(chapter5_common::wall_naming(w));
    lines.extend(["NM", "04,04", "A1", "NM", "12,04", "B1"].map(String::from));
    say(s, &lines);
}

/// The firmware's SW types eq. 6's answer as the host computes it: the cheapest x(i) and y(j),
/// the cost, every Take priced; the tables as they were.
#[test]
fn sw_is_eq6() {
    let sc = scenario();
    let mut s = session_on(&sc);
    s.sys.machine_mut().set_switches(PLAN_ONLY);
    let w = World::from_scenario(&sc);
    tell_the_table(&mut s, &w);
    let list = |p: &[(i32, i32)]| {
        p.iter()
            .map(|(x, y)| format!("{x:02},{y:02}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let (xl, yl) = (list(&XS), list(&YS));
    let marks = [(s.symbol("SWS"), s.symbol("SWRES"))];
    let t = timed(&mut s, &["SW", "A1", "B1", &xl, &yl], &marks);
    println!("{}", t.text);
    let host = host_switch(&w);
    let (cost, i, j) = host.best.expect("a switch on this table");
    let want = format!(
        "PUT A1 IN X{}\nPUT B1 IN Z\nPUT A1 IN U\nJAWS IN Y{}\nCOST={cost:02}\n{:02} PICK-PUT CALCULATIONS\nREADY\n",
        i + 1,
        j + 1,
        host.calculations
    );
    let answer = t
        .text
        .split_once(&format!("{yl}\n"))
        .map(|(_, a)| a)
        .unwrap_or("");
    assert_eq!(answer, want);
    assert_eq!(
        host.calculations, 18,
        "three Takes on each of the six branches"
    );
    println!(
        "SW: {} Pick-Put calculations, {:.3} s emulated, {} passes",
        host.calculations,
        t.inside[0] as f64 / 1e9,
        s.word(addr::PASSES)
    );
    // The tables as they were.
    assert_eq!(s.word(0o3601), 0o104);
    assert_eq!(s.word(0o3603), 0o304);
    // The same with A*: the same answer, in less time.
    say(&mut s, &["AS"]);
    let marks = [(s.symbol("SWS"), s.symbol("SWRES"))];
    let a = timed(&mut s, &["SW", "A1", "B1", &xl, &yl], &marks);
    let answer = a
        .text
        .split_once(&format!("{yl}\n"))
        .map(|(_, a)| a)
        .unwrap_or("");
    assert_eq!(answer, want);
    println!(
        "SW with A*: {:.3} s emulated, {} states expanded",
        a.inside[0] as f64 / 1e9,
        s.word(addr::PASSES)
    );
    assert!(a.inside[0] < t.inside[0]);
    let row = format!(
        "| SW, `switch` | 18 | {cost} | {:.1} s | {:.1} s |",
        t.inside[0] as f64 / 1e9,
        a.inside[0] as f64 / 1e9
    );
    println!("{row}");
    let doc = include_str!("../../../docs/chapter5.md");
    assert!(doc.contains(&row), "docs/chapter5.md lacks the row\n{row}");
    let _ = S;
}

/// Bad input: `?` and READY.
#[test]
fn sw_refuses_bad_input() {
    let mut s = session_on(&scenario());
    s.sys.machine_mut().set_switches(PLAN_ONLY);
    say(&mut s, &["SW"]);
    assert!(s.text().ends_with("SW\n?\nREADY\n"), "{}", s.text());
    say(
        &mut s,
        &["IS", "03,02", "NM", "04,04", "A1", "NM", "12,04", "B1"],
    );
    refuses_each(
        &mut s,
        &[
            vec!["SW", "ZZ"],
            vec!["SW", "A1", "A1"],
            vec!["SW", "A1", "B1 A1"],
            vec!["SW", "A1", "B1", "16,01"],
            vec!["SW", "A1", "B1", "01,01 02,02 03,03 04,04 05,05"],
            vec!["SW", "A1", "B1", "01,01", "01,02,"],
        ],
    );
    assert_eq!(s.word(0o3601), 0o104);
    assert_eq!(s.word(0o3603), 0o304);
}

/// SW typed with all SR switches down (the built-in planner: SW, the execution and part 2 in
/// one image): eq. 6's answer typed, then executed stage by stage as the operator would type
/// it (PK, CY, the jaws to the branch's y(j), three times): A1 and B1 trade places, the jaws
/// end on y(j), nothing held, no collision, no pulse lost.
#[test]
fn sw_typed_is_planned_and_executed() {
    let sc = scenario();
    let mut s = session_on(&sc);
    s.sys.machine_mut().set_switches(0);
    let w = World::from_scenario(&sc);
    tell_the_table(&mut s, &w);
    let host = host_switch(&w);
    let (cost, i, j) = host.best.expect("a switch on this table");
    let t0 = s.sys.now();
    let before = s.text().len();
    say(
        &mut s,
        &["SW", "A1", "B1", "08,09 06,01 10,10", "01,01 13,12"],
    );
    let text = s.text()[before..].to_string();
    println!("{text}");
    assert!(
        text.contains(&format!(
            "PUT A1 IN X{}\nPUT B1 IN Z\nPUT A1 IN U\nJAWS IN Y{}\nCOST={cost:02}\n",
            i + 1,
            j + 1
        )),
        "{text}"
    );
    assert!(
        !text.contains("NO PATH") && !text.contains("COLLISION") && !text.contains('?'),
        "{text}"
    );
    assert_eq!(s.var("EXP"), 0, "the execution is over");
    let t = s.sys.plant().truth();
    let at = |name: &str| {
        let b = t.blocks.iter().find(|b| b.name == name).expect("the block");
        (b.x_in, b.y_in)
    };
    for (name, (x, y)) in [("A", (12.0, 4.0)), ("B", (4.0, 4.0))] {
        let (bx, by) = at(name);
        assert!(
            (bx - (x - 0.5)).abs() <= 0.015 && (by - (y - 0.5)).abs() <= 0.015,
            "{name} at ({bx}, {by})"
        );
    }
    let (jx, jy) = YS[j];
    assert_eq!(
        (t.jaws.x_pulses, t.jaws.y_pulses),
        (100 * jx - 50, 100 * jy - 50),
        "the jaws on y(j)"
    );
    assert!(t.grasped.is_none());
    assert_eq!(
        (t.lost_pulses.x, t.lost_pulses.y, t.lost_pulses.jaw),
        (0, 0, 0)
    );
    // The tables say so: A1 at (12,4), B1 at (4,4).
    assert_eq!(s.word(0o3601), 0o304);
    assert_eq!(s.word(0o3603), 0o104);
    println!(
        "SW typed, planned and executed: {:.1} s emulated from the command to READY",
        (s.sys.now() - t0) as f64 / 1e9
    );
}
