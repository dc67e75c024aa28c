//! Chapter V on the PDP-8 (docs/chapter5.md, "Execution"): a plan's Pick-Put units run with
//! the planner's own PK, CY and plain paths (`ch5exec.pa`), collisions recovered on the way,
//! checked against the table's truth.

#![allow(clippy::print_stdout)]

mod chapter5_common;

use chapter5_common::{S, session_on};
use firmware_tests::{Session, addr};
use table::Scenario;

fn xy(x: u16, y: u16) -> u16 {
    16 * x + y
}

fn inches(x: f64, y: f64) -> (f64, f64) {
    (x - 0.5, y - 0.5)
}

fn near(a: (f64, f64), b: (f64, f64)) -> bool {
    (a.0 - b.0).abs() <= 0.015 && (a.1 - b.1).abs() <= 0.015
}

/// Writes `units` (the OBTABL entry of the object, its destination, the jaws' place or 0)
/// into UL and starts EXRUN, as DW, SW and TK do once their plan is typed; answers W to every
/// collision's NAME=; returns whether READY came back and how many collisions there were.
fn execute(s: &mut Session, units: &[(u16, u16, u16)]) -> (bool, u32) {
    let ul = s.symbol("UL");
    let m = s.sys.machine_mut();
    // All SR switches down: the plan is executed (as RT goes on at once, Appendix III item 15).
    m.set_switches(0);
    for (i, &(entry, dst, jaws)) in units.iter().enumerate() {
        let at = ul + 3 * i as u16;
        m.write(at, addr::OBTABL + 2 * entry + 1);
        m.write(at + 1, dst);
        m.write(at + 2, jaws);
    }
    // X10 at the last word kept, as DW's and SW's answers leave it for EXRUN.
    m.write(0o10, ul + 3 * units.len() as u16 - 1);
    while s.sys.machine().next_major_state() != pdp8::model::MajorState::Fetch {
        s.sys.run_for(1000);
    }
    let exrun = s.symbol("EXRUN");
    let cpu = s.sys.machine_mut().cpu_mut();
    cpu.pc = exrun;
    cpu.ac = 0;
    // Until the execution is over (EXP 0) and READY is typed; W to every collision's NAME=.
    let exp = s.symbol("EXP");
    let end = s.sys.now() + 1800 * S;
    let mut collisions = 0;
    let mut started = false;
    while s.sys.now() < end {
        s.sys.run_for(10 * pdp8::time::MILLISECOND);
        started |= s.word(exp) != 0;
        if s.text().ends_with("NAME=") && !s.sys.console().printer_busy() {
            collisions += 1;
            s.sys.script_lines(["W"]);
            s.sys.run_for(2 * S);
        }
        if started && s.word(exp) == 0 && s.at_ready() {
            break;
        }
    }
    let done = started && s.word(exp) == 0 && s.at_ready();
    (done, collisions)
}

/// The doorway's eq. 9 plan (PUT B1 IN L1, PUT A1 IN X, the jaws to L0) executed with the
/// walls unknown: the wall is found by touch during the execution (the collisions recovered,
/// each replanned to the same stage's goal), B and A end where the plan puts them, the jaws
/// at L0, no pulse lost.
#[test]
fn the_doorway_plan_is_executed_with_collisions_recovered() {
    let mut s = session_on(&Scenario::builtin("doorway").unwrap());
    let script = [
        "CL", "NM", "07,08", "B1", "NM", "04,04", "A1", "IS", "03,02",
    ];
    assert!(s.converse(&script, &mut |_| "W".to_string(), 300 * S));
    let t0 = s.sys.now();
    let (done, collisions) = execute(&mut s, &[(0, xy(12, 4), 0), (1, xy(12, 13), xy(13, 12))]);
    let text = s.text();
    assert!(done, "{text}");
    println!("{}", &text[text.find("IS\n").unwrap_or(0)..]);
    assert!(
        !text.contains("NO PATH") && !text.contains("OFF ITS POINT"),
        "{text}"
    );
    assert!(
        near(s.block_at("B"), inches(12.0, 4.0)),
        "{:?}",
        s.block_at("B")
    );
    assert!(
        near(s.block_at("A"), inches(12.0, 13.0)),
        "{:?}",
        s.block_at("A")
    );
    assert_eq!(s.word(addr::OBTABL + 1), xy(12, 4));
    assert_eq!(s.word(addr::OBTABL + 3), xy(12, 13));
    assert_eq!(s.var("LASTXY"), xy(13, 12), "the jaws at L0");
    let t = s.sys.plant().truth();
    assert_eq!(t.grasped, None);
    // At most one pulse lost, at the collision with the wall while A is carried (part 2's
    // contact physics: docs/chapter5.md); the jaws end exactly on L0 all the same.
    let lost = (t.lost_pulses.x, t.lost_pulses.y, t.lost_pulses.jaw);
    println!("lost pulses {lost:?}");
    assert!(lost.0 + lost.1 <= 1 && lost.2 == 0, "{lost:?}");
    let (jx, jy) = (t.jaws.x_pulses, t.jaws.y_pulses);
    assert!(
        (jx - 1250).abs() + (jy - 1150).abs() <= 1,
        "the jaws on L0: {jx}, {jy}"
    );
    assert!(collisions >= 1, "the wall met during the execution");
    assert_eq!(s.var("EXP"), 0, "the execution is over");
    println!(
        "doorway executed: {collisions} collision(s) recovered, {:.1} s emulated",
        (s.sys.now() - t0) as f64 / 1e9
    );
}

/// An H during the execution stops it: the stage is stopped as GO's H does, and the next
/// READY ends the execution (no later stage starts).
#[test]
fn an_h_stops_the_execution() {
    let mut s = session_on(&Scenario::builtin("doorway").unwrap());
    let script = [
        "CL", "NM", "07,08", "B1", "NM", "04,04", "A1", "IS", "03,02",
    ];
    assert!(s.converse(&script, &mut |_| "W".to_string(), 300 * S));
    let ul = s.symbol("UL");
    let m = s.sys.machine_mut();
    m.set_switches(0);
    m.write(ul, addr::OBTABL + 1);
    m.write(ul + 1, xy(12, 4));
    m.write(ul + 2, 0);
    m.write(0o10, ul + 2);
    let exrun = s.symbol("EXRUN");
    while s.sys.machine().next_major_state() != pdp8::model::MajorState::Fetch {
        s.sys.run_for(1000);
    }
    let cpu = s.sys.machine_mut().cpu_mut();
    cpu.pc = exrun;
    cpu.ac = 0;
    // Into the PK's path: the jaws moving (GOING), then H.
    let end = s.sys.now() + 30 * S;
    while s.sys.now() < end && (s.var("GOING") == 0 || s.var("MOVING") == 0) {
        s.sys.run_for(10 * pdp8::time::MILLISECOND);
    }
    assert_ne!(s.var("EXP"), 0, "executing");
    s.sys.type_text("H");
    s.sys.run_for(2 * S);
    assert!(s.until_ready(60 * S), "{}", s.text());
    assert_eq!(s.var("EXP"), 0, "stopped");
    assert_eq!(s.word(addr::HELD), 0, "B not picked up");
    assert!(s.text().ends_with("H\nREADY\n"), "{}", s.text());
}

/// Figure 13's eq. 9 plan (PUT B2 IN L2, PUT B1 IN L3, PUT A1 IN X, the jaws to L0; the host's
/// and the firmware's DW's answer) executed with the walls named: every object where the plan
/// puts it, the jaws at L0, nothing touched on the way.
#[test]
fn the_figure13_plan_is_executed() {
    let sc = Scenario::builtin("figure13").unwrap();
    let mut s = session_on(&sc);
    let script = chapter5_common::figure13_naming(&sc);
    let script: Vec<&str> = script.iter().map(String::as_str).collect();
    assert!(s.converse(&script, &mut |_| "NX".to_string(), 900 * S));
    let host = chapter5_common::figure13_host().eq9();
    let (_, units) = host.best.expect("figure13 has a solution");
    let places = [(12, 4), (3, 13), (10, 4)];
    let plan: Vec<(u16, u16, u16)> = units
        .iter()
        .map(|u| match u.object {
            0 => (2, xy(11, 13), xy(13, 12)),
            b => {
                let (x, y) = places[u.place - 1];
                (b as u16 - 1, xy(x, y), 0)
            }
        })
        .collect();
    let t0 = s.sys.now();
    let (done, collisions) = execute(&mut s, &plan);
    let text = s.text();
    assert!(done, "{text}");
    assert_eq!(collisions, 0, "{text}");
    for u in &units {
        let (name, to) = match u.object {
            0 => ("A", (11.0, 13.0)),
            1 => (
                "B1",
                (places[u.place - 1].0 as f64, places[u.place - 1].1 as f64),
            ),
            _ => (
                "B2",
                (places[u.place - 1].0 as f64, places[u.place - 1].1 as f64),
            ),
        };
        assert!(
            near(s.block_at(name), inches(to.0, to.1)),
            "{name}: {:?}",
            s.block_at(name)
        );
    }
    assert_eq!(s.var("LASTXY"), xy(13, 12));
    let t = s.sys.plant().truth();
    assert_eq!(
        (t.lost_pulses.x, t.lost_pulses.y, t.lost_pulses.jaw),
        (0, 0, 0)
    );
    assert_eq!((t.jaws.x_pulses, t.jaws.y_pulses), (1250, 1150));
    println!(
        "figure13 executed: {} units, {:.1} s emulated",
        units.len(),
        (s.sys.now() - t0) as f64 / 1e9
    );
}

/// DW typed on `figure13` (every wall named, all SR switches down): the plan typed as the
/// planning tests check it, then executed: every block where the plan puts it, the jaws on L0.
#[test]
fn dw_typed_is_planned_and_executed() {
    let sc = Scenario::builtin("figure13").unwrap();
    let mut s = session_on(&sc);
    let script = chapter5_common::figure13_naming(&sc);
    let script: Vec<&str> = script.iter().map(String::as_str).collect();
    assert!(s.converse(&script, &mut |_| "NX".to_string(), 900 * S));
    s.sys.machine_mut().set_switches(0);
    let t0 = s.sys.now();
    let before = s.text().len();
    chapter5_common::enter(&mut s, "DW");
    let lines = ["A1", "11,13", "13,12", "B1 B2", "12,04 03,13 10,04"];
    assert!(s.converse(&lines, &mut |_| "NX".to_string(), 1800 * S));
    // (READY comes back once, when the execution is over: converse waits for it.)
    let exp = s.symbol("EXP");
    let text = s.text()[before..].to_string();
    println!("{text}");
    assert!(
        text.contains(
            "PUT B2 IN L2\nPUT B1 IN L3\nPUT A1 IN X\nCOST=113\n22 PICK-PUT CALCULATIONS\n"
        ),
        "{text}"
    );
    assert!(
        !text.contains("NO PATH") && !text.contains("COLLISION"),
        "{text}"
    );
    assert!(s.at_ready() && s.word(exp) == 0, "{text}");
    for (name, (x, y)) in [
        ("B2", (3.0, 13.0)),
        ("B1", (10.0, 4.0)),
        ("A", (11.0, 13.0)),
    ] {
        assert!(
            near(s.block_at(name), inches(x, y)),
            "{name}: {:?}",
            s.block_at(name)
        );
    }
    let t = s.sys.plant().truth();
    assert_eq!(
        (t.jaws.x_pulses, t.jaws.y_pulses),
        (1250, 1150),
        "the jaws on L0"
    );
    assert_eq!(
        (t.lost_pulses.x, t.lost_pulses.y, t.lost_pulses.jaw),
        (0, 0, 0)
    );
    println!(
        "figure13 DW typed, planned and executed: {:.1} s emulated from the command to READY",
        (s.sys.now() - t0) as f64 / 1e9
    );
}

/// TK typed on `doorway` (its walls named, all SR switches down): Take(A1, (10,3), (1,1)) typed,
/// then executed: A at (10,3), the jaws on (1,1).
#[test]
fn tk_typed_is_planned_and_executed() {
    let sc = Scenario::builtin("doorway").unwrap();
    let mut s = session_on(&sc);
    let w = table::formal::World::from_scenario(&sc);
    let mut script = vec!["CL".to_string()];
    script.extend(chapter5_common::wall_naming(&w));
    script.extend(["NM", "07,08", "B1", "NM", "04,04", "A1", "IS", "03,02"].map(String::from));
    let script: Vec<&str> = script.iter().map(String::as_str).collect();
    assert!(s.converse(&script, &mut |_| "NX".to_string(), 900 * S));
    s.sys.machine_mut().set_switches(0);
    let before = s.text().len();
    chapter5_common::enter(&mut s, "TK");
    let ok = s.converse(
        &["A1", "10,03", "01,01"],
        &mut |_| "NX".to_string(),
        900 * S,
    );
    assert!(ok, "{}", &s.text()[before..]);
    let text = s.text()[before..].to_string();
    println!("{text}");
    assert!(
        text.contains("PUT A1 IN X\nCOST=42\n01 PICK-PUT CALCULATIONS\n"),
        "{text}"
    );
    assert_eq!(s.var("EXP"), 0);
    assert!(
        near(s.block_at("A"), inches(10.0, 3.0)),
        "{:?}",
        s.block_at("A")
    );
    let t = s.sys.plant().truth();
    assert_eq!(
        (t.jaws.x_pulses, t.jaws.y_pulses),
        (50, 50),
        "the jaws on (1,1)"
    );
    assert_eq!(
        (t.lost_pulses.x, t.lost_pulses.y, t.lost_pulses.jaw),
        (0, 0, 0)
    );
}
