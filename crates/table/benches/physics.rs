//! Emulated seconds per host second for the table model.
//!
//! Two figures: the jaws moving continuously (x and y pulses at 200 per second, a square
//! circuit) through a scene of 20 blocks, some of which they push; and an idle table. The rig's
//! goals are at least 200× real time moving and 10,000× idle. Run with
//! `cargo bench -p table --bench physics`.
#![allow(clippy::print_stdout)]

use std::time::Instant;

use table::{Direction, Motor, Scenario, Table};

fn scene() -> Scenario {
    let mut text = String::from("[jaws]\ngrid = [1, 1]\nopening = 1.0\n");
    for k in 0..20 {
        let i = 2 + (k % 5) * 3;
        let j = 2 + (k / 5) * 3 + (k % 2);
        text.push_str(&format!("[[block]]\nname = \"b{k}\"\ngrid = [{i}, {j}]\n"));
    }
    Scenario::from_toml(&text, "bench").expect("bench scene")
}

fn main() {
    let mut t = Table::new(&scene()).expect("table");
    let legs = [
        (Motor::X, Direction::Positive),
        (Motor::Y, Direction::Positive),
        (Motor::X, Direction::Negative),
        (Motor::Y, Direction::Negative),
    ];
    let emulated_s = 60.0;
    let pulses = (emulated_s * 200.0) as usize;
    let start = Instant::now();
    for p in 0..pulses {
        let (m, d) = legs[(p / 1300) % 4];
        t.pulse(m, d);
        if p % 3 == 0 {
            t.pulse(Motor::Y, Direction::Positive);
        }
        t.advance(5_000_000);
    }
    let host = start.elapsed().as_secs_f64();
    let truth = t.truth();
    println!(
        "moving: {emulated_s} emulated s in {host:.3} host s = {:.0}x real time ({} steps, {} with rapier, {} lost pulses)",
        emulated_s / host,
        truth.steps,
        truth.physics_steps,
        truth.lost_pulses.x + truth.lost_pulses.y
    );

    let idle_s = 3600.0;
    let start = Instant::now();
    for _ in 0..(idle_s as u64 * 1000) {
        t.advance(1_000_000);
        let _ = t.sensors();
    }
    let host = start.elapsed().as_secs_f64();
    println!(
        "idle: {idle_s} emulated s in 1 ms calls, {host:.3} host s = {:.0}x real time",
        idle_s / host
    );
}
