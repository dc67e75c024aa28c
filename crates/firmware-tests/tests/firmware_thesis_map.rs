//! The thesis-map build (docs/firmware.md, "The option page"): the planner without the option
//! of ours, every word inside the thesis's map, works fully: the film's dialogue end to end
//! (naming, motion, PK and CY by command perturbation, the collision procedure with an unknown
//! object and with a wall found point by point), with only the option's refinements missing:
//! no width typed after a grip, no `TOUCHED WITH SENSORS OFF`, a blocked retreat ending at
//! READY without `RETREAT BLOCKED`, and EST's estimate without the lateral refinement.

use firmware_tests::{Session, addr, assemble_thesis_map};
use pdp8::time::{MILLISECOND, Nanos, SECOND};
use rig::OperatorPacing;
use table::Scenario;

const S: Nanos = SECOND;
const FILM: &str = include_str!("../../../firmware/scripts/film.txt");
const TRANSCRIPT: &str = include_str!("../../../docs/film-transcript.txt");

/// 16x + y of grid point (x, y).
fn xy(x: u16, y: u16) -> u16 {
    16 * x + y
}

fn name(a: char, b: char) -> u16 {
    ((a as u16 & 0o77) << 6) | (b as u16 & 0o77)
}

fn lost(s: &Session) -> (u64, u64, u64) {
    let l = s.sys.plant().truth().lost_pulses;
    (l.x, l.y, l.jaw)
}

/// The block's centre, in inches.
fn on_point(s: &Session, block: &str, (x, y): (f64, f64)) -> bool {
    let (bx, by) = s.block_at(block);
    (bx - (x - 0.5)).abs() <= 0.01 && (by - (y - 0.5)).abs() <= 0.01
}

/// `toml` as a scenario, the thesis-map build on it, paced as the touch tests are.
fn thesis_map(toml: &str) -> Session {
    let scenario = Scenario::from_toml(toml, "thesis map").expect("scenario");
    let mut s = Session::thesis_map(&scenario, &[]);
    s.sys
        .set_operator_pacing(OperatorPacing::Settled(500 * MILLISECOND));
    s
}

#[test]
fn the_thesis_map_build_is_the_one_session_runs() {
    // The session's image is the thesis-map build's: nothing on the option's page, no option
    // routine among its symbols.
    let scenario = Scenario::builtin("film").expect("film");
    let s = Session::thesis_map(&scenario, &[]);
    assert!(s.asm.symbol("OPTPG").is_none() && s.asm.symbol("ELAT").is_none());
    let alone = assemble_thesis_map(&[]);
    assert_eq!(s.asm.image.iter().count(), alone.image.iter().count());
    assert!(s.asm.image.iter().all(|(l, _)| l.address < 0o5200));
}

/// The film's dialogue on the thesis-map build: the same transcript but the widths typed after
/// the two grasps (the option's TYPWID), every object and wall where the built-in planner
/// leaves them.
#[test]
fn the_film_end_to_end_without_the_option() {
    let scenario = Scenario::builtin("film").expect("film");
    let mut s = Session::thesis_map(&scenario, &[]);
    s.sys
        .set_operator_pacing(OperatorPacing::Settled(500 * MILLISECOND));
    let run = s.play(FILM.lines(), 2400 * S);
    assert!(run.finished, "{}", s.text());
    let text = s.text();
    // The film's transcript less its WIDTH= lines (two: the PKs of A1 and B1).
    let widths = TRANSCRIPT
        .lines()
        .filter(|l| l.starts_with("WIDTH="))
        .count();
    assert_eq!(widths, 2, "the film's transcript has two widths");
    let expected: String = TRANSCRIPT
        .lines()
        .filter(|l| !l.starts_with("WIDTH="))
        .map(|l| format!("{l}\n"))
        .collect();
    assert_eq!(text, expected);
    assert!(!text.contains("WIDTH=") && !text.contains(" IN\n"));
    // The collision procedure: the unknown object named where it stood, the wall's points
    // found one collision at a time.
    assert!(
        text.contains("COLLISION\nOBJECT AT (08,10)\nNAME=B1\n"),
        "{text}"
    );
    assert_eq!(text.matches("COLLISION").count(), 5);
    let walls = s.word(addr::WALCNT);
    let mut wall: Vec<u16> = (0..walls).map(|k| s.word(addr::WALTBL + k)).collect();
    wall.sort_unstable();
    assert_eq!(wall, (10..=13).map(|y| xy(12, y)).collect::<Vec<_>>());
    // PK and CY: both objects carried where CY said, nothing held after, no pulse lost.
    assert!(on_point(&s, "A", (8.0, 14.0)), "A at {:?}", s.block_at("A"));
    assert!(
        on_point(&s, "unknown", (3.0, 3.0)),
        "B1 at {:?}",
        s.block_at("unknown")
    );
    let truth = s.sys.plant().truth();
    assert_eq!(truth.grasped, None);
    assert_eq!(truth.rolled_back_pulses, 0);
    assert_eq!(lost(&s), (0, 0, 0));
    let obtabl: Vec<u16> = (0..4).map(|k| s.word(addr::OBTABL + k)).collect();
    assert_eq!(
        obtabl,
        [name('A', '1'), xy(8, 14), name('B', '1'), xy(3, 3)]
    );
}

/// A at (5, 5), the jaws shut at (5, 2), A named and the jaws' state given.
fn one_block() -> Session {
    let mut s = thesis_map(
        "[jaws]\ngrid = [5, 2]\nopening = 0.0\n[[block]]\nname = \"A\"\ngrid = [5, 5]\n",
    );
    assert!(s.converse(
        &["NM", "05,05", "A1", "IS", "05,02"],
        &mut |_| unreachable!(),
        60 * S
    ));
    s
}

/// PK grasps A and CY carries it with nothing typed about the grip; CL on nothing still says
/// JAWS SHUT, and a PK of a phantom NOTHING GRASPED (the thesis's grip and its faults).
#[test]
fn pk_and_cy_grasp_and_carry_with_no_width_typed() {
    let mut s = one_block();
    assert!(s.converse(
        &["PK", "A1", "CY", "09,09"],
        &mut |_| unreachable!(),
        240 * S
    ));
    let text = s.text();
    assert!(
        text.ends_with("PK\nNAME=A1\nREADY\nCY\nCARRY TO (09,09)\nREADY\n"),
        "{text}"
    );
    assert!(on_point(&s, "A", (9.0, 9.0)), "A at {:?}", s.block_at("A"));
    assert_eq!(s.word(addr::OBTABL + 1), xy(9, 9));
    assert_eq!((s.var("HELD"), s.word(addr::JAWS)), (0, 0));
    // A phantom named at (12, 12): the grasp closes on nothing.
    assert!(s.converse(
        &["NM", "12,12", "P1", "PK", "P1"],
        &mut |_| unreachable!(),
        240 * S
    ));
    let text = s.text();
    assert!(
        text.ends_with("PK\nNAME=P1\nJAWS SHUT\nNOTHING GRASPED\nREADY\n"),
        "{text}"
    );
    assert_eq!(s.word(addr::OBTABL + 3), 0, "P1's place is not known");
    assert_eq!(lost(&s), (0, 0, 0));
}

/// TF: the jaws push A with the sensors off; without the option nothing is said about it, and
/// TN turns the sensors on again (the collision procedure asks for a name).
#[test]
fn with_the_sensors_off_the_jaws_push_and_nothing_is_said() {
    let mut s = thesis_map(
        "[jaws]\ngrid = [5, 2]\nopening = 0.0\n[[block]]\nname = \"A\"\ngrid = [5, 5]\n",
    );
    assert!(s.converse(
        &["IS", "05,02", "TF", "FS", "05,08", "GO"],
        &mut |_| unreachable!(),
        60 * S
    ));
    let text = s.text();
    assert!(
        text.ends_with("FS\nFINAL STATE=(05,08)\nREADY\nGO\nREADY\n"),
        "{text}"
    );
    assert!(!text.contains("TOUCHED"));
    assert!(!on_point(&s, "A", (5.0, 5.0)), "A was pushed");
    assert!(s.var("TOUCHD") >= 1, "the contact was noted, not reported");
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

/// A retreat blocked by something put in the way stops at READY with no message (the option's
/// RETREAT BLOCKED), PART what is left; RT finishes it once the way is clear.
#[test]
fn a_blocked_retreat_ends_at_ready_and_rt_finishes_it() {
    let mut s = one_block();
    assert!(s.converse(&["FS", "09,02"], &mut |_| unreachable!(), 30 * S));
    s.sys.script_lines(["GO"]);
    let t0 = s.sys.now();
    while s.jaws().0 < 450 + 130 && s.sys.now() < t0 + 10 * S {
        s.sys.run_for(MILLISECOND);
    }
    s.sys.type_text("H");
    assert!(s.until_ready(10 * S), "{}", s.text());
    // A put down behind the west finger: the retreat stops, nothing said.
    s.retreat_blocked_then_finished("H\nREADY\nRT\nREADY\n");
}

/// Wide-open jaws at (8, 8) going north one step, an unknown block on (9, 9): only the east
/// finger's north end meets it. The built-in planner's lateral estimate (the option's ELAT:
/// one finger's end alone, H + 40 toward that finger) names the block's point (9, 9)
/// (`firmware_review.rs`); without it EST takes the centre in line with the jaws, (8, 9). The
/// collision procedure is the same: undone exactly, the name asked for and entered there, the
/// goal (8, 9) now held: NO PATH.
#[test]
fn without_the_lateral_estimate_a_finger_ends_contact_is_taken_in_line() {
    let mut s = thesis_map(
        "[jaws]\ngrid = [8, 8]\nopening = 1.50\n[[block]]\nname = \"B\"\nat = [8.500, 8.500]\n",
    );
    assert!(s.converse(
        &["IS", "08,08", "FS", "08,09", "GO"],
        &mut |_| "B1".to_string(),
        120 * S
    ));
    let text = s.text();
    assert!(
        text.ends_with("GO\nCOLLISION\nOBJECT AT (08,09)\nNAME=B1\nNO PATH\nREADY\n"),
        "{text}"
    );
    assert_eq!(s.word(addr::OBTABL + 1), xy(8, 9));
    assert_eq!((s.var("LASTXY"), s.var("PART")), (xy(8, 8), 0));
    assert_eq!(s.jaws(), (750, 750));
    assert_eq!(lost(&s), (0, 0, 0));
}
