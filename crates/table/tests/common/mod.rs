//! Helpers shared by the integration tests.
#![allow(dead_code)]

use table::{Direction, Motor, PulseOutcome, Scenario, Table};

/// 200 pulses per second: one pulse every 5 ms.
pub const PULSE_NS: u64 = 5_000_000;

pub fn table(text: &str) -> Table {
    Table::new(&Scenario::from_toml(text, "test").expect("scenario")).expect("table")
}

/// Sends `n` pulses at 200 per second; returns (moved, lost).
pub fn run(t: &mut Table, motor: Motor, dir: Direction, n: usize) -> (usize, usize) {
    let mut moved = 0;
    let mut lost = 0;
    for _ in 0..n {
        match t.pulse(motor, dir) {
            PulseOutcome::Moved => moved += 1,
            PulseOutcome::Lost(_) => lost += 1,
        }
        t.advance(PULSE_NS);
    }
    (moved, lost)
}

/// Advances until settled (at most `max_ms` milliseconds); returns the milliseconds taken.
pub fn settle(t: &mut Table, max_ms: u64) -> u64 {
    for ms in 0..max_ms {
        if t.is_settled() {
            return ms;
        }
        t.advance(1_000_000);
    }
    panic!("table did not settle in {max_ms} ms");
}

/// Penetration depth of two oriented rectangles (0 if apart), by separating axes.
pub fn penetration(a: ([f64; 2], [f64; 2], f64), b: ([f64; 2], [f64; 2], f64)) -> f64 {
    let axes = |ang: f64| {
        let (s, c) = ang.sin_cos();
        [[c, s], [-s, c]]
    };
    let corners = |(c, h, ang): ([f64; 2], [f64; 2], f64)| {
        let [u, v] = axes(ang);
        let mut out = Vec::new();
        for sx in [-1.0, 1.0] {
            for sy in [-1.0, 1.0] {
                out.push([
                    c[0] + sx * h[0] * u[0] + sy * h[1] * v[0],
                    c[1] + sx * h[0] * u[1] + sy * h[1] * v[1],
                ]);
            }
        }
        out
    };
    let (ca, cb) = (corners(a), corners(b));
    let mut depth = f64::INFINITY;
    for axis in axes(a.2).into_iter().chain(axes(b.2)) {
        let proj = |pts: &Vec<[f64; 2]>| {
            let d: Vec<f64> = pts
                .iter()
                .map(|p| p[0] * axis[0] + p[1] * axis[1])
                .collect();
            (
                d.iter().cloned().fold(f64::INFINITY, f64::min),
                d.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
            )
        };
        let (a0, a1) = proj(&ca);
        let (b0, b1) = proj(&cb);
        let overlap = a1.min(b1) - a0.max(b0);
        if overlap <= 0.0 {
            return 0.0;
        }
        depth = depth.min(overlap);
    }
    depth
}
