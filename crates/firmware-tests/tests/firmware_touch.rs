//! Finding what is there by touch: the maze negotiated with its walls unknown (Chapter IV's
//! maze, "not shown in the film"), the doorway scenario solved with PK and CY, and the fault
//! cases of part 2 — each ends in a consistent state with a clear message, never a hang.
#![allow(clippy::print_stdout)]

use firmware_tests::{Session, addr, maze_cells};
use pdp8::time::{MILLISECOND, Nanos, SECOND};
use rig::OperatorPacing;

const S: Nanos = SECOND;

fn lost(s: &Session) -> (u64, u64, u64) {
    let t = s.sys.plant().truth();
    (t.lost_pulses.x, t.lost_pulses.y, t.lost_pulses.jaw)
}

#[test]
fn the_maze_is_negotiated_with_its_walls_found_by_touch() {
    let mut s = Session::new("maze", &[]);
    assert_eq!(s.word(addr::WALCNT), 0, "the walls are not known");
    let mut asked = 0;
    let done = s.converse(
        &["IS", "01,01", "FS", "15,15", "GO"],
        &mut |_| {
            asked += 1;
            "W".to_string()
        },
        3600 * S,
    );
    assert!(done, "{}", s.text());
    let text = s.text();
    assert!(
        !text.contains("NO PATH") && !text.contains("OFF ITS POINT"),
        "{text}"
    );
    assert_eq!(s.jaws(), (1450, 1450), "the jaws at (15, 15)");
    assert_eq!(lost(&s), (0, 0, 0));
    // Every point entered is a wall of the maze, and entered once.
    let cells = maze_cells();
    let n = s.word(addr::WALCNT);
    let mut seen = Vec::new();
    for k in 0..n {
        let w = s.word(addr::WALTBL + k);
        let (x, y) = (i32::from(w >> 4), i32::from(w & 0o17));
        assert!(
            cells.contains(&(x, y)),
            "({x}, {y}) is no wall of the maze\n{text}"
        );
        assert!(!seen.contains(&w), "({x}, {y}) twice");
        seen.push(w);
    }
    assert_eq!(usize::from(n), asked);
    println!(
        "maze by touch: {n} of {} wall points found, {:.1} s emulated",
        cells.len(),
        s.sys.now() as f64 / 1e9
    );
}

#[test]
fn the_doorway_blocker_is_moved_and_a_is_carried_through() {
    let mut s = Session::new("doorway", &[]);
    let script = [
        "CL", "NM", "07,08", "B1", "NM", "04,04", "A1", "IS", "03,02", "PK", "B1", "CY", "10,03",
        "PK", "A1", "CY", "12,13",
    ];
    let mut walls = 0;
    let done = s.converse(
        &script,
        &mut |_| {
            walls += 1;
            "W".to_string()
        },
        1800 * S,
    );
    let text = s.text();
    assert!(done, "{text}");
    assert!(
        !text.contains("NO PATH") && !text.contains("OFF ITS POINT"),
        "{text}"
    );
    // B out of the door at (10, 3); A through it at X (12, 13); both where OBTABL says.
    assert!(
        near(s.block_at("B"), inches(10.0, 3.0)),
        "{:?}",
        s.block_at("B")
    );
    assert!(
        near(s.block_at("A"), inches(12.0, 13.0)),
        "{:?}",
        s.block_at("A")
    );
    let obtabl: Vec<u16> = (0..4).map(|k| s.word(addr::OBTABL + k)).collect();
    assert_eq!((obtabl[1], obtabl[3]), (16 * 10 + 3, 16 * 12 + 13));
    assert_eq!(s.sys.plant().truth().grasped, None);
    assert_eq!(lost(&s), (0, 0, 0));
    // The wall was found by touch on the way through, each point a real wall cell.
    assert!(walls >= 1);
    for k in 0..s.word(addr::WALCNT) {
        let w = s.word(addr::WALTBL + k);
        let (x, y) = (w >> 4, w & 0o17);
        assert!(y == 8 && !(6..=8).contains(&x), "({x}, {y}) is no wall");
    }
    println!(
        "doorway: {walls} wall point(s) found, {:.1} s emulated",
        s.sys.now() as f64 / 1e9
    );
}

/// Grid point (x, y) as the table's inches.
fn inches(x: f64, y: f64) -> (f64, f64) {
    (x - 0.5, y - 0.5)
}

fn near(a: (f64, f64), b: (f64, f64)) -> bool {
    (a.0 - b.0).abs() <= 0.01 && (a.1 - b.1).abs() <= 0.01
}

/// A at (5, 5) on an empty table, the jaws shut at (5, 2); A named, the jaws' state given.
fn one_block() -> Session {
    one_block_from((5, 2), true)
}

/// A at (5, 5) on an empty table, the jaws shut at `jaws` (given with IS); A named if `named`.
fn one_block_from(jaws: (i32, i32), named: bool) -> Session {
    let toml = format!(
        "[jaws]\ngrid = [{}, {}]\nopening = 0.0\n[[block]]\nname = \"A\"\ngrid = [5, 5]\n",
        jaws.0, jaws.1
    );
    let scenario = table::Scenario::from_toml(&toml, "one block").expect("scenario");
    let mut s = Session::with_scenario(&scenario, &[]);
    s.sys
        .set_operator_pacing(OperatorPacing::Settled(500 * MILLISECOND));
    let is = format!("{:02},{:02}", jaws.0, jaws.1);
    let mut lines = vec!["IS", is.as_str()];
    if named {
        lines.splice(0..0, ["NM", "05,05", "A1"]);
    }
    assert!(s.converse(&lines, &mut |_| unreachable!(), 60 * S));
    s
}

/// Starts `lines` and runs `t` of emulated time (the program still at work).
fn start(s: &mut Session, lines: &[&str], t: Nanos) {
    s.sys.script_lines(lines.iter().copied());
    let until = s.sys.now() + t;
    while s.sys.now() < until {
        s.sys.run_script(until);
    }
}

/// The squeeze of the grip on the held block: pulses of the jaw count past its faces.
fn held_squeeze(s: &Session) -> u32 {
    let jaws = s.sys.plant().truth().jaws;
    let faces = (jaws.actual_opening_in * table::units::PULSES_PER_INCH).round() as i32;
    u32::try_from(faces - jaws.opening_pulses).expect("the jaws closed past the faces")
}

#[test]
fn a_grip_gone_loose_while_carrying_is_tightened_again() {
    let mut s = one_block();
    assert!(s.converse(&["PK", "A1"], &mut |_| unreachable!(), 60 * S));
    assert_eq!(s.sys.plant().truth().grasped.as_deref(), Some("A"));
    // The grip the PK achieved, read from the rig: how far the jaw count closed past the
    // block's faces. GRIP stops closing when its filtered pressure reads tight, so this is a
    // pulse more or less as the few microseconds before the PK shift (docs/firmware.md).
    let squeeze = held_squeeze(&s);
    assert!(squeeze >= 2, "the PK's grip squeezes {squeeze} pulses");
    // Two steps into the carry the jaw drive slips to the loosest grip that still holds the
    // block (one pulse of squeeze, about half ARRIVE's loose threshold), whatever the PK got.
    start(&mut s, &["CY", "05,10"], 3 * S);
    let moved = s
        .sys
        .with_rig(|rig, _| rig.plant_mut().slacken_grip(squeeze - 1))
        .expect("held");
    assert_eq!(moved, squeeze - 1);
    assert!(s.until_ready(120 * S), "{}", s.text());
    let text = s.text();
    assert!(
        text.contains("CARRY TO (05,10)\nGRIP RETIGHTENED\n"),
        "{text}"
    );
    assert!(
        near(s.block_at("A"), inches(5.0, 10.0)),
        "{:?}",
        s.block_at("A")
    );
    assert_eq!(s.word(addr::OBTABL + 1), 16 * 5 + 10);
    assert_eq!((s.var("HELD"), s.word(addr::JAWS)), (0, 0));
    assert_eq!(lost(&s).0 + lost(&s).1, 0);
}

#[test]
fn an_object_dropped_while_carrying_is_reported_and_forgotten() {
    let mut s = one_block();
    assert!(s.converse(&["PK", "A1"], &mut |_| unreachable!(), 60 * S));
    start(&mut s, &["CY", "05,12"], 3 * S);
    let dropped = s
        .sys
        .with_rig(|rig, _| rig.plant_mut().drop_held())
        .expect("held");
    assert_eq!(dropped, "A");
    assert!(s.until_ready(120 * S), "{}", s.text());
    let text = s.text();
    assert!(
        text.ends_with("CARRY TO (05,12)\nOBJECT DROPPED\nREADY\n"),
        "{text}"
    );
    // The tables: nothing held, empty jaws, A's place not known (0); the jaws stopped at the
    // step where the loose grip was found, not at the destination.
    assert_eq!((s.var("HELD"), s.word(addr::JAWS)), (0, 0));
    assert_eq!(s.word(addr::OBTABL + 1), 0);
    assert_ne!(s.jaws(), (450, 1150));
    let a = s.block_at("A");
    assert!(a.1 < 11.0, "A was left behind: {a:?}");
    // PK of an object whose place is not known is refused; NM can name it again where it
    // lies (the operator looks), and PK then picks it up.
    assert!(s.converse(&["PK", "A1"], &mut |_| unreachable!(), 30 * S));
    assert!(s.text().ends_with("PK\nNAME=A1?\nREADY\n"), "{}", s.text());
    let here = ((a.0 + 0.5).round() as u16, (a.1 + 0.5).round() as u16);
    let point = format!("{:02},{:02}", here.0, here.1);
    let lastxy = s.var("LASTXY");
    let is = format!("{:02},{:02}", lastxy >> 4, lastxy & 0o17);
    assert!(s.converse(
        &["NM", &point, "A1", "IS", &is, "PK", "A1"],
        &mut |_| unreachable!(),
        120 * S
    ));
    assert_eq!(s.word(addr::OBCNT), 1);
    assert_eq!(
        s.sys.plant().truth().grasped.as_deref(),
        Some("A"),
        "{}",
        s.text()
    );
}

#[test]
fn a_grasp_that_closes_on_nothing_says_so() {
    let mut s = one_block();
    // The operator names a phantom at (8, 5).
    assert!(s.converse(
        &["NM", "08,05", "P1", "PK", "P1"],
        &mut |_| unreachable!(),
        120 * S
    ));
    let text = s.text();
    assert!(
        text.ends_with("PK\nNAME=P1\nJAWS SHUT\nNOTHING GRASPED\nREADY\n"),
        "{text}"
    );
    assert_eq!(s.word(addr::OBTABL + 3), 0, "P1's place is not known");
    assert_eq!((s.var("HELD"), s.word(addr::JAWS)), (0, 0));
    assert_eq!(s.sys.plant().truth().grasped, None);
}

/// [`one_block`], then east along row 2 to (9, 2), stopped by H 30 pulses into the second step.
fn stopped_in_the_second_step() -> Session {
    let mut s = one_block();
    assert!(s.converse(&["FS", "09,02"], &mut |_| unreachable!(), 30 * S));
    start(&mut s, &["GO"], 0);
    let t0 = s.sys.now();
    while s.jaws().0 < 450 + 130 && s.sys.now() < t0 + 10 * S {
        s.sys.run_for(MILLISECOND);
    }
    s.sys.type_text("H");
    assert!(s.until_ready(10 * S), "{}", s.text());
    s
}

#[test]
fn a_retreat_blocked_by_something_put_in_the_way_stops_and_can_be_finished() {
    let mut s = stopped_in_the_second_step();
    // Someone puts A down just behind the jaws' west finger: RETREAT BLOCKED.
    s.retreat_blocked_then_finished("RT\nRETREAT BLOCKED\nREADY\n");
}

#[test]
fn with_the_sensors_off_the_jaws_push_and_the_program_says_so() {
    let mut s = one_block_from((5, 2), false);
    // North along column 5 through A with the sensors off: A is pushed ahead.
    assert!(s.converse(
        &["TF", "FS", "05,08", "GO"],
        &mut |_| unreachable!(),
        60 * S
    ));
    let text = s.text();
    assert!(
        text.ends_with("GO\nTOUCHED WITH SENSORS OFF\nREADY\n"),
        "{text}"
    );
    assert!(!near(s.block_at("A"), inches(5.0, 5.0)), "A was pushed");
    assert_eq!(s.word(addr::OBCNT), 0, "the tables are as they were");
    // TN: the same run north again meets A and asks for its name.
    assert!(s.converse(
        &["TN", "IS", "05,08", "FS", "05,14", "GO"],
        &mut |_| "NX".to_string(),
        120 * S
    ));
    assert!(
        s.text().contains("COLLISION\nOBJECT AT (05,"),
        "{}",
        s.text()
    );
}

#[test]
fn an_object_off_its_point_is_reported_plainly() {
    let mut s = one_block_from((9, 5), true);
    // A is shoved 0.4 in east by hand; the planner still has it at (5, 5).
    s.sys
        .with_rig(|rig, _| rig.plant_mut().place_block("A", [4.9, 4.5]))
        .expect("room");
    // West along row 5 to A's neighbour (6, 5): the west face meets A before the point.
    assert!(s.converse(&["FS", "06,05", "GO"], &mut |_| unreachable!(), 60 * S));
    let text = s.text();
    assert!(
        text.contains("COLLISION\nOBJECT AT (05,05)\nOBJECT OFF ITS POINT\nREADY\n"),
        "{text}"
    );
    assert_eq!(s.word(addr::OBCNT), 1);
    assert_eq!(lost(&s), (0, 0, 0));
}

#[test]
fn a_manual_step_from_part_of_the_way_forgets_the_state_until_is() {
    let mut s = stopped_in_the_second_step();
    assert_ne!(s.var("PART"), 0);
    // A manual step from there: the jaws are off the grid, so no state is known.
    assert!(s.converse(&["NR"], &mut |_| unreachable!(), 30 * S));
    assert_eq!((s.var("LASTXY"), s.var("PART")), (0, 0));
    assert!(s.converse(&["RT", "PK", "A1"], &mut |_| unreachable!(), 30 * S));
    assert!(
        s.text()
            .ends_with("RT\n?\nREADY\nPK\n?\nREADY\nA1?\nREADY\n"),
        "{}",
        s.text()
    );
    // IS registers them again.
    assert!(s.converse(&["IS", "06,03"], &mut |_| unreachable!(), 30 * S));
    assert_eq!(s.var("LASTXY"), 16 * 6 + 3);
}

#[test]
fn tp_types_the_perturbed_paths_of_pk_and_cy() {
    let mut s = one_block();
    // PK from (5, 2) to A at (5, 5): north twice, OPEN, north onto A, CLOSE.
    assert!(s.converse(&["PK", "A1", "TP"], &mut |_| unreachable!(), 60 * S));
    assert!(s.text().ends_with("TP\n00809\nREADY\n"), "{}", s.text());
    // CY to (5, 8): north three times into it, OPEN, back south, CLOSE.
    assert!(s.converse(&["CY", "05,08", "TP"], &mut |_| unreachable!(), 60 * S));
    assert!(s.text().ends_with("TP\n000849\nREADY\n"), "{}", s.text());
    assert!(near(s.block_at("A"), inches(5.0, 8.0)));
    assert_eq!(s.jaws(), (450, 650), "back at (5, 7), shut");
}

#[test]
fn with_the_sensors_off_a_brush_while_opening_is_not_reported() {
    // A block just east of the jaws: opening wide, the east finger's outer face meets it.
    let toml = "[jaws]\ngrid = [5, 5]\nopening = 0.0\n[[block]]\nname = \"B\"\nat = [5.5, 4.5]\n";
    let scenario = table::Scenario::from_toml(toml, "brush").expect("scenario");
    let mut s = Session::with_scenario(&scenario, &[]);
    assert!(s.converse(&["TF", "OP"], &mut |_| unreachable!(), 30 * S));
    assert!(
        s.sys.plant().truth().contact_counts.iter().any(|&c| c > 0),
        "it was touched"
    );
    assert!(s.text().ends_with("OP\nREADY\n"), "{}", s.text());
}

#[test]
fn opening_on_the_held_object_part_of_the_way_into_a_step_loses_its_place() {
    let mut s = one_block();
    assert!(s.converse(&["PK", "A1"], &mut |_| unreachable!(), 60 * S));
    start(&mut s, &["CY", "05,10"], 0);
    let t0 = s.sys.now();
    while s.jaws().1 < 450 + 30 && s.sys.now() < t0 + 20 * S {
        s.sys.run_for(MILLISECOND);
    }
    s.sys.type_text("H");
    assert!(s.until_ready(10 * S), "{}", s.text());
    assert_ne!(s.var("PART"), 0);
    assert!(s.converse(&["OP"], &mut |_| unreachable!(), 30 * S));
    assert_eq!(
        s.word(addr::OBTABL + 1),
        0,
        "not on a point: its place is not known"
    );
    assert_eq!((s.var("HELD"), s.word(addr::JAWS)), (0, 0));
    assert_eq!(s.sys.plant().truth().grasped, None);
}

/// A named at (5, 5), an unknown C at `c`, the jaws shut at (5, 2): PK A1, then CY to `to`
/// (C answered `C1` if it is met). Returns the session and its printout.
fn carry_with_c_in_the_way(c: (i32, i32), to: &str) -> (Session, String) {
    let toml = format!(
        "[jaws]\ngrid = [5, 2]\nopening = 0.0\n[[block]]\nname = \"A\"\ngrid = [5, 5]\n\
         [[block]]\nname = \"C\"\ngrid = [{}, {}]\n",
        c.0, c.1
    );
    let scenario = table::Scenario::from_toml(&toml, "carry").expect("scenario");
    let mut s = Session::with_scenario(&scenario, &[]);
    let script = ["NM", "05,05", "A1", "IS", "05,02", "PK", "A1", "CY", to];
    let done = s.converse(&script, &mut |_| "C1".to_string(), 300 * S);
    let text = s.text();
    assert!(done, "{text}");
    (s, text)
}

#[test]
fn a_collision_while_carrying_is_recovered_with_the_full_jaws_graph() {
    // A at (5, 5) named; C at (9, 5) unknown, in the way of a carry east along row 5.
    let (s, text) = carry_with_c_in_the_way((9, 5), "12,06");
    // The east finger's outer face meets C; C is entered at its point and the carry goes on
    // round it (the full-jaws graph keeps a cell clear all round C) to the destination.
    assert!(
        text.contains("CARRY TO (12,06)\nCOLLISION\nOBJECT AT (09,05)\nNAME=C1\nREADY\n"),
        "{text}"
    );
    assert!(
        near(s.block_at("A"), inches(12.0, 6.0)),
        "{:?}",
        s.block_at("A")
    );
    assert!(near(s.block_at("C"), inches(9.0, 5.0)), "C was not pushed");
    assert_eq!(lost(&s), (0, 0, 0));
    let obtabl: Vec<u16> = (0..4).map(|k| s.word(addr::OBTABL + k)).collect();
    assert_eq!((obtabl[1], obtabl[3]), (16 * 12 + 6, 16 * 9 + 5));
    assert_eq!((s.var("HELD"), s.word(addr::JAWS)), (0, 0));
}

#[test]
fn carrying_along_y_an_object_straight_ahead_is_not_felt() {
    // A limitation of the sensor layout, documented, not a feature: a held 0.75-in block's
    // north face is flush with the fingers' ends, whose sensors sit at the fingers' centres,
    // 0.5 in either side of the carriage; a block straight ahead (0.375 in either side) meets
    // the held block between them, and no contact sensor closes: it is pushed.
    let (s, text) = carry_with_c_in_the_way((5, 9), "05,12");
    assert!(!text.contains("COLLISION"), "{text}");
    let c = s.block_at("C");
    assert!(c.1 > 8.5 + 0.5, "C pushed north: {c:?}");
}
