//! Steppers, limit switches, contact sensors, pushing, stalls, grasping.

mod common;

use common::{penetration, run, settle, table};
use table::sensors::{LIMIT_JAW_SHUT, LIMIT_JAW_WIDE, LIMIT_X_MINUS, LIMIT_X_PLUS, LIMIT_Y_MINUS};
use table::{Direction::*, Motor, PulseOutcome, Stall};

const EMPTY: &str = "[jaws]\nat = [7.5, 7.5]\nopening = 0.5\n";

#[test]
fn each_motor_moves_exactly_n_hundredths() {
    let mut t = table(EMPTY);
    assert_eq!(run(&mut t, Motor::X, Positive, 123), (123, 0));
    assert_eq!(run(&mut t, Motor::Y, Negative, 77), (77, 0));
    assert_eq!(run(&mut t, Motor::Jaw, Positive, 31), (31, 0));
    settle(&mut t, 100);
    let j = t.truth().jaws;
    assert_eq!(
        (j.x_pulses, j.y_pulses, j.opening_pulses),
        (750 + 123, 750 - 77, 50 + 31)
    );
    // 873 × 0.01 in etc.: the counts are exact and the mechanism has arrived.
    assert_eq!(j.x_in, 8.73);
    assert_eq!(j.actual_x_in, 8.73);
    assert_eq!(j.actual_y_in, 6.73);
    assert_eq!(j.actual_opening_in, 0.81);
    assert!((t.sensors().opening_in - 0.81).abs() < 1e-6);
}

#[test]
fn limit_switches_close_at_the_ends_and_stall_beyond() {
    let mut t = table("[jaws]\nat = [0.02, 0.0]\nopening = 0.01\n");
    let s = t.sensors();
    assert_eq!(s.limits, LIMIT_Y_MINUS, "only y is at its end");
    assert_eq!(run(&mut t, Motor::X, Negative, 2), (2, 0));
    assert_eq!(t.sensors().limits, LIMIT_X_MINUS | LIMIT_Y_MINUS);
    assert_eq!(
        t.pulse(Motor::X, Negative),
        PulseOutcome::Lost(Stall::Limit)
    );
    assert_eq!(t.truth().lost_pulses.x, 1);
    assert_eq!(t.truth().jaws.x_pulses, 0);
    assert_eq!(run(&mut t, Motor::Jaw, Negative, 1), (1, 0));
    assert_eq!(t.sensors().limits & LIMIT_JAW_SHUT, LIMIT_JAW_SHUT);
    assert_eq!(run(&mut t, Motor::Jaw, Negative, 3), (0, 3));
    assert_eq!(run(&mut t, Motor::Jaw, Positive, 151), (150, 1));
    assert_eq!(
        t.sensors().limits & (LIMIT_JAW_WIDE | LIMIT_JAW_SHUT),
        LIMIT_JAW_WIDE
    );
    assert_eq!(t.truth().lost_pulses.jaw, 4);
    let mut t = table("[jaws]\nat = [14.98, 7.5]\n");
    assert_eq!(run(&mut t, Motor::X, Positive, 5), (2, 3));
    assert_eq!(t.sensors().limits, LIMIT_X_PLUS | LIMIT_JAW_SHUT);
}

/// East finger's outer face at 5.0 + 0.25 + 0.25 = 5.5 in; block's west face at 7.0 − 0.375 =
/// 6.625 in: a gap of 1.125 in. The sensors close within 0.012 in, so on pulse
/// ceil((1.125 − 0.012) / 0.01) = 112: it commands a gap of 0.005 in from 0.015 in, and the
/// carriage's 0.0025 in per 1 ms step leaves 0.0125 in after the first step and 0.01 in (closed)
/// after the second.
#[test]
fn driving_into_a_block_closes_the_east_sensors_on_the_expected_pulse() {
    let mut t =
        table("[jaws]\nat = [5.0, 7.5]\nopening = 0.5\n[[block]]\nname = \"b\"\nat = [7.0, 7.5]\n");
    let mut closed_at = None;
    for n in 1..=120 {
        assert_eq!(t.pulse(Motor::X, Positive), PulseOutcome::Moved);
        let change = t.advance(common::PULSE_NS);
        let c = t.sensors().contacts;
        if c != 0 && closed_at.is_none() {
            closed_at = Some(n);
            assert_eq!(c, 0b111 << 5, "the east finger's three outer-face sensors");
            // Reported at the end of the 1 ms step in which they closed, within this pulse.
            let at = change.expect("advance reports the change");
            assert_eq!(at, 2_000_000);
        } else if closed_at.is_none() {
            assert_eq!(change, None);
        }
    }
    let n = closed_at.expect("sensor closed");
    assert_eq!(n, 112, "closed on pulse {n}");
    assert_eq!(t.truth().contact_counts[6], 1);
}

#[test]
fn a_pushed_block_moves_and_stops_when_the_push_stops() {
    let mut t =
        table("[jaws]\nat = [5.0, 7.5]\nopening = 0.5\n[[block]]\nname = \"b\"\nat = [6.0, 7.5]\n");
    // Contact after 0.125 in (12.5 pulses); 100 pulses push the block about 0.875 in.
    run(&mut t, Motor::X, Positive, 100);
    let at_stop = t.truth().blocks[0].x_in;
    let face = 6.0 + 0.25 + 0.25; // east finger's outer face after the push
    assert!(
        (at_stop - 0.375 - face).abs() < 0.01,
        "block touches the finger: {at_stop}"
    );
    let ms = settle(&mut t, 500);
    let rest = t.truth().blocks[0].x_in;
    // Coulomb friction (μ = 0.3) stops a block moving at the jaws' 2.5 in/s within
    // v²/(2μg) = 6.25/231.7 = 0.027 in and v/(μg) = 22 ms; viscous drag would coast much longer.
    assert!(
        rest - at_stop >= 0.0 && rest - at_stop < 0.03,
        "coasted {}",
        rest - at_stop
    );
    assert!(ms < 60, "settled in {ms} ms");
    t.advance(1_000_000_000);
    assert_eq!(t.truth().blocks[0].x_in, rest, "and stays stopped");
    assert!((5.9..=6.1).contains(&(rest - 0.875)));
}

#[test]
fn pushing_a_block_against_a_wall_stalls_and_counts_lost_pulses() {
    let mut t = table(
        "[jaws]\nat = [5.0, 7.5]\nopening = 0.5\n[[block]]\nname = \"b\"\nat = [6.0, 7.5]\n\
         [[wall]]\nfrom = [7.0, 5.0]\nto = [8.0, 10.0]\n",
    );
    // Block's east face 6.375 reaches the wall at 7.0 after 0.625 in of push: the jaws can
    // travel 0.125 + 0.625 = 0.75 in (75 pulses) and every pulse after that is lost.
    let (moved, lost) = run(&mut t, Motor::X, Positive, 100);
    assert!((74..=76).contains(&moved), "moved {moved}");
    assert_eq!(moved + lost, 100);
    assert_eq!(t.truth().lost_pulses.x as usize, lost);
    settle(&mut t, 500);
    let b = &t.truth().blocks[0];
    assert!(
        b.x_in + 0.375 <= 7.0 + 0.002,
        "block in the wall: {}",
        b.x_in
    );
    let [_, east] = t.finger_rects();
    let finger = (east.0, east.1, 0.0);
    let block = ([b.x_in, b.y_in], [0.375, 0.375], b.angle_deg.to_radians());
    assert!(penetration(finger, block) < 0.003);
}

const STRADDLE: &str =
    "[jaws]\nat = [7.5, 7.5]\nopening = 1.0\n[[block]]\nname = \"b\"\nat = [7.5, 7.5]\n";

#[test]
fn closing_on_a_block_raises_pressure_smoothly_and_reads_its_width() {
    let mut t = table(STRADDLE);
    // 25 pulses bring the opening to 0.75 in: both fingers just touch, no squeeze.
    assert_eq!(run(&mut t, Motor::Jaw, Negative, 25), (25, 0));
    settle(&mut t, 100);
    assert_eq!(t.sensors().pressure_gf, [0.0; 6]);
    assert_eq!(t.truth().grasped, None);
    let mut last = [0.0f32; 6];
    for k in 1..=10 {
        assert_eq!(t.pulse(Motor::Jaw, Negative), PulseOutcome::Moved);
        for _ in 0..5 {
            t.advance(1_000_000);
            let p = t.sensors().pressure_gf;
            for ch in 0..6 {
                assert!(p[ch] >= last[ch], "pressure fell: {p:?} after {last:?}");
                // A jump of no more than one pulse's worth (25 gf) per millisecond.
                assert!(p[ch] - last[ch] <= 25.0);
            }
            last = p;
        }
        assert_eq!(
            t.truth().grasped.as_deref(),
            Some("b"),
            "held from the first squeeze (k = {k})"
        );
    }
    settle(&mut t, 200);
    // 10 pulses past the faces: 1000 gf of squeeze, each 3/16-in sensor covering a quarter of
    // the 0.75-in contact reads 250 gf.
    for p in t.sensors().pressure_gf {
        assert!((p - 250.0).abs() < 0.5, "{p}");
    }
    assert!((t.sensors().opening_in - 0.75).abs() < 1e-6);
    assert_eq!(t.sensors().pressure_counts(0), 512);
    // The jaw motor stalls after 20 pulses of overshoot.
    assert_eq!(run(&mut t, Motor::Jaw, Negative, 15), (10, 5));
}

#[test]
fn a_grasped_block_travels_with_the_jaws_and_stays_when_released() {
    let mut t = table(STRADDLE);
    run(&mut t, Motor::Jaw, Negative, 30);
    assert_eq!(t.truth().grasped.as_deref(), Some("b"));
    assert_eq!(run(&mut t, Motor::Y, Positive, 200), (200, 0));
    assert_eq!(run(&mut t, Motor::X, Negative, 150), (150, 0));
    settle(&mut t, 100);
    let b = t.truth().blocks[0].clone();
    assert!(
        (b.x_in - 6.0).abs() < 1e-5 && (b.y_in - 9.5).abs() < 1e-5,
        "{b:?}"
    );
    // Open: released at 0.75 in, the fingers part, and moving away leaves the block behind.
    run(&mut t, Motor::Jaw, Positive, 20);
    assert_eq!(t.truth().grasped, None);
    assert_eq!(t.sensors().pressure_gf, [0.0; 6]);
    run(&mut t, Motor::Y, Negative, 200);
    settle(&mut t, 200);
    let after = t.truth().blocks[0].clone();
    assert!(
        (after.x_in - 6.0).abs() < 0.01 && (after.y_in - 9.5).abs() < 0.01,
        "{after:?}"
    );
}

/// The block's south-west corner sits 0.05 in beyond the east finger's north-east corner, so a
/// diagonal approach meets corner to corner, between the sensors.
const DIAGONAL: &str =
    "[jaws]\nat = [5.0, 5.0]\nopening = 0.5\n[[block]]\nname = \"b\"\nat = [5.925, 5.8]\n";

fn diagonal_contacts(text: &str) -> (u16, f64) {
    let mut t = table(text);
    let mut seen = 0u16;
    for _ in 0..12 {
        t.pulse(Motor::X, Positive);
        t.pulse(Motor::Y, Positive);
        t.advance(common::PULSE_NS);
        seen |= t.sensors().contacts;
    }
    let b = &t.truth().blocks[0];
    (
        seen,
        ((b.x_in - 5.925).powi(2) + (b.y_in - 5.8).powi(2)).sqrt(),
    )
}

#[test]
fn a_diagonal_approach_can_miss_every_sensor_unless_corners_are_fitted() {
    let (seen, pushed) = diagonal_contacts(DIAGONAL);
    assert!(pushed > 0.03, "the block was pushed aside ({pushed} in)");
    assert_eq!(seen, 0, "no sensor saw it");
    let with = format!("[options]\ncorner_sensors = true\n{DIAGONAL}");
    let (seen, _) = diagonal_contacts(&with);
    assert_eq!(
        seen & (1 << 12),
        1 << 12,
        "the north-east corner sensor did: {seen:b}"
    );
}

/// Open jaws around a block, moved east: the west finger's inner face pushes it. The push
/// force is the block's sliding friction, μ·m = 0.3 × 50 g = 15 gf, and each of the west
/// finger's three sensors covers a quarter of the 0.75-in contact: 3.75 gf each, with the
/// impact spike filtered out.
#[test]
fn pushing_with_the_inner_face_reads_the_sliding_friction() {
    let mut t =
        table("[jaws]\nat = [7.5, 7.5]\nopening = 1.0\n[[block]]\nname = \"b\"\nat = [7.5, 7.5]\n");
    let mut peak = 0.0f32;
    let mut during = Vec::new();
    for n in 0..100 {
        t.pulse(Motor::X, Positive);
        for _ in 0..5 {
            t.advance(1_000_000);
            let p = t.sensors().pressure_gf;
            peak = peak.max(p[0]).max(p[1]).max(p[2]);
            assert_eq!(&p[3..], &[0.0; 3], "the east finger touches nothing");
            if n >= 40 {
                during.push(p[1]);
            }
        }
    }
    let mean = during.iter().sum::<f32>() / during.len() as f32;
    assert!((mean - 3.75).abs() < 0.75, "mean push reading {mean} gf");
    assert!(peak < 4.0 * 3.75, "impact spike filtered: peak {peak} gf");
    settle(&mut t, 200);
    assert_eq!(t.sensors().pressure_gf, [0.0; 6], "no push, no pressure");
}

/// A held block carried east towards a wall at x = 9: the east finger's outer face starts at
/// 7.5 + 0.375 + 0.25 = 8.125 in (fingers on the block's faces), so 87 pulses bring it to
/// 0.005 in from the wall and the 88th would enter it by 0.005 in: lost.
#[test]
fn carrying_a_held_block_into_a_wall_stalls() {
    let mut t = table(&format!(
        "{STRADDLE}[[wall]]\nfrom = [9.0, 6.0]\nto = [10.0, 9.0]\n"
    ));
    run(&mut t, Motor::Jaw, Negative, 27);
    assert_eq!(t.truth().grasped.as_deref(), Some("b"));
    let (moved, lost) = run(&mut t, Motor::X, Positive, 100);
    assert_eq!((moved, lost), (87, 13));
    assert_eq!(t.pulse(Motor::X, Positive), PulseOutcome::Lost(Stall::Wall));
    settle(&mut t, 100);
    let [_, east] = t.finger_rects();
    assert!((east.0[0] + east.1[0] - 8.995).abs() < 1e-6);
    assert!((t.truth().blocks[0].x_in - 8.37).abs() < 1e-5);
}
