//! The firmware learns of a collision only from the contact flag, so a contact sensor must close
//! before the stall rule loses a pulse on whatever it touches, wherever the obstacle's face lies
//! between whole pulses.
//!
//! The rule being checked: a pulse is lost if it would take a finger more than 0.001 in into a
//! wall (judged on the commanded pose), so the last allowed commanded gap is under one pulse
//! (0.01 in, or 0.005 in for each finger when the jaws open); the mechanism covers a pulse in
//! 4 ms (0.25 pulse per 1 ms step); the sensors close within `CONTACT_EPS_IN` = 0.012 in. So the
//! sensor closes on a step at most 4 ms after the pulse that brings the commanded gap within
//! 0.012 in, which is that pulse or one before the last allowed one, and a firmware that stops
//! pulsing at the next 5 ms tick after the flag never sends a pulse that would be lost.
//! Blocks: the same approach never moves a block before the sensor facing it has closed.

mod common;

use common::{PULSE_NS, table};
use table::sensors::CONTACT_EPS_IN;
use table::{Direction, Motor, PulseOutcome};

/// Jaws at (7.5, 7.5); the obstacle's face starts this far (plus the offset) from the finger.
const START_GAP_IN: f64 = 0.3;
/// Offsets of the obstacle's face from the whole-pulse grid: 0.000 to 0.009 in.
const OFFSETS_THOUSANDTHS: std::ops::Range<u32> = 0..10;

/// What one approach did: pulses are numbered from 1.
#[derive(Debug)]
struct Approach {
    /// The pulse during whose 5 ms the first contact sensor closed, and when (ns after it).
    closed: Option<(usize, u64)>,
    /// The first lost pulse.
    first_lost: Option<usize>,
    /// The first pulse after which a block had moved.
    first_moved_block: Option<usize>,
}

/// Pulses `motor` towards the obstacle at 200 pulses/s, past the first loss (or `max` pulses),
/// ignoring the sensors, and reports when they closed and when pulses began to be lost.
fn approach(toml: &str, motor: Motor, dir: Direction, max: usize) -> Approach {
    let mut t = table(toml);
    assert_eq!(t.sensors().contacts, 0, "open at the start: {toml}");
    let blocks_at_start = t.truth().blocks;
    let mut a = Approach {
        closed: None,
        first_lost: None,
        first_moved_block: None,
    };
    for n in 1..=max {
        if let PulseOutcome::Lost(_) = t.pulse(motor, dir) {
            a.first_lost.get_or_insert(n);
        }
        let change = t.advance(PULSE_NS);
        if a.closed.is_none() && t.sensors().contacts != 0 {
            a.closed = Some((n, change.expect("the change is reported")));
        }
        if a.first_moved_block.is_none() && t.truth().blocks != blocks_at_start {
            a.first_moved_block = Some(n);
        }
        if a.first_lost.is_some_and(|l| n >= l + 2) {
            break;
        }
    }
    a
}

/// The direction a motion goes, as (motor, direction, unit vector).
const MOTIONS: [(Motor, Direction, [f64; 2]); 4] = [
    (Motor::X, Direction::Positive, [1.0, 0.0]),
    (Motor::X, Direction::Negative, [-1.0, 0.0]),
    (Motor::Y, Direction::Positive, [0.0, 1.0]),
    (Motor::Y, Direction::Negative, [0.0, -1.0]),
];

/// The leading face of the fingers (inches) when jaws open `opening` at (7.5, 7.5) move along
/// `u`: the east or west finger's outer face, or both fingers' north or south ends.
fn leading_face(opening: f64, u: [f64; 2]) -> f64 {
    if u[0] != 0.0 {
        7.5 + u[0] * (opening / 2.0 + 0.25)
    } else {
        7.5 + u[1] * 0.375
    }
}

fn jaws(opening: f64) -> String {
    format!("[jaws]\nat = [7.5, 7.5]\nopening = {opening}\n")
}

/// A 1-inch-thick wall across the path whose near face is `gap` inches ahead of `face`.
fn wall_ahead(face: f64, u: [f64; 2], gap: f64) -> String {
    let near = face + (u[0] + u[1]) * gap;
    let far = near + (u[0] + u[1]) * 1.0;
    let (lo, hi) = (near.min(far), near.max(far));
    let (from, to) = if u[0] != 0.0 {
        ([lo, 5.0], [hi, 10.0])
    } else {
        ([5.0, lo], [10.0, hi])
    };
    format!(
        "[[wall]]\nfrom = [{}, {}]\nto = [{}, {}]\n",
        from[0], from[1], to[0], to[1]
    )
}

#[test]
fn a_sensor_closes_before_any_pulse_into_a_wall_is_lost() {
    assert_eq!(CONTACT_EPS_IN, 0.012);
    let mut cases = 0;
    for opening in [0.0, 0.5] {
        for (motor, dir, u) in MOTIONS {
            for f in OFFSETS_THOUSANDTHS {
                let gap = START_GAP_IN + f64::from(f) / 1000.0;
                let toml = jaws(opening) + &wall_ahead(leading_face(opening, u), u, gap);
                let a = approach(&toml, motor, dir, 100);
                let (closed, at) = a.closed.unwrap_or_else(|| panic!("never closed: {toml}"));
                let lost = a
                    .first_lost
                    .unwrap_or_else(|| panic!("never stalled: {toml}"));
                // Closed within 4 ms of its pulse: before the next tick at 5 ms.
                assert!(
                    at <= 4_000_000,
                    "closed {at} ns after pulse {closed}: {toml}"
                );
                // The firmware's last pulse is `closed`; the first lost one comes later, but
                // not much later: one or two pulses (the sensor reaches a little over one).
                assert!(
                    lost == closed + 1 || lost == closed + 2,
                    "closed on {closed}, lost from {lost}: {toml}"
                );
                // The gap is 0.3 in (30 pulses) plus the offset: pulse 31 leaves the commanded
                // gap at offset − 0.01 in, under −0.001 in (lost) for offsets up to 0.008 in;
                // at 0.009 in it is −0.001 in exactly, which rounding may put on either side.
                if f < 9 {
                    assert_eq!(lost, 31, "{toml}");
                } else {
                    assert!(lost == 31 || lost == 32, "{toml}");
                }
                cases += 1;
            }
        }
    }
    assert_eq!(cases, 80);
}

#[test]
fn a_sensor_closes_before_opening_jaws_lose_a_pulse_on_a_wall() {
    // Opening moves each finger 0.005 in per pulse: walls at the same gap east and west.
    for f in OFFSETS_THOUSANDTHS {
        let gap = START_GAP_IN / 2.0 + f64::from(f) / 1000.0;
        let toml = jaws(0.5)
            + &wall_ahead(leading_face(0.5, [1.0, 0.0]), [1.0, 0.0], gap)
            + &wall_ahead(leading_face(0.5, [-1.0, 0.0]), [-1.0, 0.0], gap);
        let a = approach(&toml, Motor::Jaw, Direction::Positive, 100);
        let (closed, at) = a.closed.unwrap_or_else(|| panic!("never closed: {toml}"));
        let lost = a
            .first_lost
            .unwrap_or_else(|| panic!("never stalled: {toml}"));
        assert!(
            at <= 4_000_000,
            "closed {at} ns after pulse {closed}: {toml}"
        );
        assert!(
            lost > closed,
            "closed on {closed}, lost from {lost}: {toml}"
        );
    }
}

#[test]
fn a_block_ahead_is_sensed_before_it_is_pushed() {
    for opening in [0.0, 0.5] {
        for (motor, dir, u) in MOTIONS {
            for f in OFFSETS_THOUSANDTHS {
                let gap = START_GAP_IN + f64::from(f) / 1000.0;
                // The block's centre: its near face `gap` ahead of the fingers' leading face.
                let ahead = leading_face(opening, u) + (u[0] + u[1]) * (gap + 0.375);
                let centre = if u[0] != 0.0 {
                    [ahead, 7.5]
                } else {
                    [7.5, ahead]
                };
                let toml = jaws(opening)
                    + &format!(
                        "[[block]]\nname = \"b\"\nat = [{}, {}]\n",
                        centre[0], centre[1]
                    );
                let a = approach(&toml, motor, dir, 40);
                let (closed, at) = a.closed.unwrap_or_else(|| panic!("never closed: {toml}"));
                let moved = a
                    .first_moved_block
                    .unwrap_or_else(|| panic!("never pushed: {toml}"));
                assert!(
                    at <= 4_000_000,
                    "closed {at} ns after pulse {closed}: {toml}"
                );
                assert!(
                    moved > closed,
                    "closed on {closed}, pushed on {moved}: {toml}"
                );
                assert_eq!(a.first_lost, None, "{toml}");
            }
        }
    }
}
