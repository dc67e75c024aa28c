//! The host's fault hooks: a grip that works loose (`slacken_grip`) and a held block that
//! slips out (`drop_held`).
//!
//! Expected values from `docs/table.md`: the grip spring gives 100 gf per pulse the jaw count
//! has closed past the block's faces; a centred 0.75-in block between 0.75-in fingers puts a
//! quarter of a finger's force on each 3/16-in pressure sensor (25 gf per pulse); the A/D maps
//! 0..=500 gf to 0..=1023 counts and the potentiometer 0..=1.5 in to 0..=1023.

mod common;

use common::{run, settle, table};
use table::sensors::LIMIT_JAW_SHUT;
use table::{Direction::*, FaultError, Motor, PulseOutcome, Table};

/// Jaws open 1 in straddling a 0.75-in block; 35 closing pulses bring the count to 65,
/// 10 pulses past the block's faces (75).
const STRADDLE: &str =
    "[jaws]\nat = [7.5, 7.5]\nopening = 1.0\n[[block]]\nname = \"b\"\nat = [7.5, 7.5]\n";

fn held_tight() -> Table {
    let mut t = table(STRADDLE);
    assert_eq!(run(&mut t, Motor::Jaw, Negative, 35), (35, 0));
    settle(&mut t, 200);
    assert_eq!(t.truth().grasped.as_deref(), Some("b"));
    assert_eq!(t.truth().jaws.opening_pulses, 65);
    // 10 pulses of squeeze: 1000 gf, 250 gf per sensor, 250 / 500 × 1023 = 511.5 -> 512.
    for ch in 0..6 {
        assert_eq!(t.sensors().pressure_counts(ch), 512);
    }
    t
}

fn assert_pressure(t: &Table, gf: f32, counts: u16) {
    let s = t.sensors();
    for ch in 0..6 {
        assert!((s.pressure_gf[ch] - gf).abs() < 0.01, "{:?}", s.pressure_gf);
        assert_eq!(s.pressure_counts(ch), counts, "channel {ch}");
    }
}

#[test]
fn slackening_by_five_pulses_drops_the_squeeze_by_500_gf_and_keeps_the_block() {
    let mut t = held_tight();
    assert_eq!(t.slacken_grip(5), Ok(5));
    assert_eq!(t.truth().jaws.opening_pulses, 70);
    assert!(!t.is_settled(), "the pressures have to follow");
    let ms = settle(&mut t, 200);
    assert!(ms > 0);
    // 5 pulses of squeeze: 500 gf, 125 gf per sensor, 125 / 500 × 1023 = 255.75 -> 256.
    assert_pressure(&t, 125.0, 256);
    let truth = t.truth();
    assert_eq!(truth.grasped.as_deref(), Some("b"));
    assert_eq!(truth.lost_pulses.jaw, 0);
    // The fingers are still on the faces: the potentiometer reads the width,
    // 0.75 / 1.5 × 1023 = 511.5 -> 512.
    assert!((t.sensors().opening_in - 0.75).abs() < 1e-6);
    assert_eq!(t.sensors().opening_counts(), 512);
    assert!((truth.blocks[0].x_in - 7.5).abs() < 1e-6 && (truth.blocks[0].y_in - 7.5).abs() < 1e-6);
}

#[test]
fn slackening_to_the_faces_leaves_one_pulse_and_closing_tightens_again() {
    let mut t = held_tight();
    // 10 pulses of squeeze; only 9 can go.
    assert_eq!(t.slacken_grip(100), Ok(9));
    assert_eq!(t.truth().jaws.opening_pulses, 74);
    settle(&mut t, 200);
    // 1 pulse: 100 gf, 25 gf per sensor, 25 / 500 × 1023 = 51.15 -> 51.
    assert_pressure(&t, 25.0, 51);
    assert_eq!(t.truth().grasped.as_deref(), Some("b"));
    assert_eq!(t.slacken_grip(1), Ok(0), "no looser without letting go");
    assert!(t.is_settled());
    // The firmware's remedy: close again. Three pulses: 4 past the faces, 100 gf per sensor,
    // 100 / 500 × 1023 = 204.6 -> 205.
    assert_eq!(run(&mut t, Motor::Jaw, Negative, 3), (3, 0));
    settle(&mut t, 200);
    assert_pressure(&t, 100.0, 205);
}

#[test]
fn a_dropped_block_is_left_behind_and_the_jaws_close_on_nothing() {
    let mut t = held_tight();
    assert_eq!(t.drop_held(), Ok("b".to_string()));
    let truth = t.truth();
    assert_eq!(truth.grasped, None);
    // Width 75 pulses + 2: each finger 0.01 in off a face.
    assert_eq!(truth.jaws.opening_pulses, 77);
    assert!((truth.jaws.actual_opening_in - 0.77).abs() < 1e-12);
    let [west, east] = t.finger_rects();
    assert!((west.0[0] + west.1[0] - 7.115).abs() < 1e-9, "{west:?}");
    assert!((east.0[0] - east.1[0] - 7.885).abs() < 1e-9, "{east:?}");
    assert!(!t.is_settled());
    settle(&mut t, 200);
    let s = t.sensors();
    assert_eq!(s.pressure_gf, [0.0; 6]);
    assert_eq!(s.contacts, 0);
    // 0.77 / 1.5 × 1023 = 525.14 -> 525.
    assert_eq!(s.opening_counts(), 525);
    let b = t.truth().blocks[0].clone();
    assert!(
        (b.x_in - 7.5).abs() < 1e-6 && (b.y_in - 7.5).abs() < 1e-6,
        "{b:?}"
    );

    // 100 pulses north: the fingers (0.75 in long) end 1 in north, clear of the block.
    assert_eq!(run(&mut t, Motor::Y, Positive, 100), (100, 0));
    settle(&mut t, 200);
    let after = t.truth().blocks[0].clone();
    assert!(
        (after.x_in - 7.5).abs() < 0.01 && (after.y_in - 7.5).abs() < 0.01,
        "{after:?}"
    );
    assert_eq!(t.sensors().pressure_gf, [0.0; 6]);
    // Closing to shut: 77 pulses, none lost, nothing grasped.
    assert_eq!(run(&mut t, Motor::Jaw, Negative, 77), (77, 0));
    settle(&mut t, 200);
    let truth = t.truth();
    assert_eq!(truth.grasped, None);
    assert_eq!(truth.jaws.opening_pulses, 0);
    assert_eq!(truth.lost_pulses.jaw, 0);
    assert_eq!(t.sensors().limits & LIMIT_JAW_SHUT, LIMIT_JAW_SHUT);
    assert_eq!(t.sensors().pressure_gf, [0.0; 6]);
    assert_eq!(
        t.pulse(Motor::Jaw, Negative),
        PulseOutcome::Lost(table::Stall::Limit)
    );
}

#[test]
fn the_hooks_refuse_when_nothing_is_held() {
    let mut t = table(STRADDLE);
    assert_eq!(t.slacken_grip(5), Err(FaultError::NothingHeld));
    assert_eq!(t.drop_held(), Err(FaultError::NothingHeld));
    assert_eq!(t.truth().jaws.opening_pulses, 100);
    assert!(t.is_settled(), "a refused hook changes nothing");
    let mut t = held_tight();
    t.drop_held().unwrap();
    assert_eq!(t.drop_held(), Err(FaultError::NothingHeld));
    assert_eq!(t.slacken_grip(1), Err(FaultError::NothingHeld));
    assert_eq!(
        FaultError::NothingHeld.to_string(),
        "no block is held between the fingers"
    );
}

/// A held block carried east until the east finger's outer face is 0.005 in from a wall at
/// x = 9 (87 pulses: see `motion.rs`). Two pulses of clearance would push that finger 0.005 in
/// into the wall, so the drop opens one pulse only: the finger's outer face on the wall, each
/// inner face 0.005 in off the block.
#[test]
fn a_block_dropped_beside_a_wall_opens_only_as_far_as_the_wall_allows() {
    let mut t = table(&format!(
        "{STRADDLE}[[wall]]\nfrom = [9.0, 6.0]\nto = [10.0, 9.0]\n"
    ));
    run(&mut t, Motor::Jaw, Negative, 27);
    assert_eq!(run(&mut t, Motor::X, Positive, 87), (87, 0));
    settle(&mut t, 200);
    t.drop_held().unwrap();
    assert_eq!(t.truth().jaws.opening_pulses, 76);
    let [west, east] = t.finger_rects();
    assert!((east.0[0] + east.1[0] - 9.0).abs() < 1e-9, "{east:?}");
    assert!((east.0[0] - east.1[0] - 8.75).abs() < 1e-9, "{east:?}");
    assert!((west.0[0] + west.1[0] - 7.99).abs() < 1e-9, "{west:?}");
    settle(&mut t, 200);
    let b = t.truth().blocks[0].clone();
    assert!(
        (b.x_in - 8.37).abs() < 1e-5 && (b.y_in - 7.5).abs() < 1e-5,
        "{b:?}"
    );
    assert_eq!(t.sensors().pressure_gf, [0.0; 6]);
    assert_eq!(t.truth().grasped, None);
    // Backing away south leaves the block where it is.
    assert_eq!(run(&mut t, Motor::Y, Negative, 100), (100, 0));
    settle(&mut t, 200);
    let after = t.truth().blocks[0].clone();
    assert!((after.x_in - 8.37).abs() < 0.01 && (after.y_in - 7.5).abs() < 0.01);
}

fn fault_script() -> (String, table::Sensors) {
    let mut t = held_tight();
    t.slacken_grip(4).unwrap();
    run(&mut t, Motor::X, Positive, 30);
    t.drop_held().unwrap();
    run(&mut t, Motor::Y, Positive, 100);
    run(&mut t, Motor::Jaw, Negative, 77);
    settle(&mut t, 500);
    (serde_json::to_string(&t.truth()).unwrap(), t.sensors())
}

#[test]
fn two_runs_with_faults_give_bit_identical_truth() {
    let a = fault_script();
    let b = fault_script();
    assert_eq!(a, b);
    // The script did what it says: the block was carried 30 pulses east and left there.
    let truth: serde_json::Value = serde_json::from_str(&a.0).unwrap();
    assert_eq!(truth["grasped"], serde_json::Value::Null);
    let x = truth["blocks"][0]["x_in"].as_f64().unwrap();
    assert!((x - 7.8).abs() < 0.01, "{x}");
}

#[test]
fn a_block_can_be_put_down_elsewhere_but_not_into_anything() {
    let two = "[jaws]\ngrid = [2, 2]\nopening = 0.0\n[[block]]\nname = \"a\"\ngrid = [8, 8]\n\
               [[block]]\nname = \"b\"\ngrid = [10, 8]\n[[wall]]\nname = \"w\"\ncells = [[12, 1], [12, 15]]\n";
    let mut t = table(two);
    t.place_block("a", [5.25, 6.5]).expect("free space");
    settle(&mut t, 50);
    let a = t.truth().blocks[0].clone();
    assert!(
        (a.x_in - 5.25).abs() < 1e-4 && (a.y_in - 6.5).abs() < 1e-4,
        "{a:?}"
    );
    // Into the other block, the wall, the jaws (at 1.5, 1.5), off the table: refused, unmoved.
    for at in [[9.6, 7.5], [11.3, 7.5], [1.5, 1.9], [14.8, 7.5], [0.2, 7.5]] {
        assert_eq!(t.place_block("a", at), Err(FaultError::Overlap), "{at:?}");
    }
    assert_eq!(t.place_block("c", [5.0, 5.0]), Err(FaultError::NoSuchBlock));
    let again = t.truth().blocks[0].clone();
    assert_eq!((again.x_in, again.y_in), (a.x_in, a.y_in));
    // A held block is the jaws' business.
    let mut held = held_tight();
    assert_eq!(
        held.place_block("b", [3.0, 3.0]),
        Err(FaultError::BlockHeld)
    );
}
