//! Emulated seconds per host second for the table model.
//!
//! Two figures: the jaws moving continuously (x and y pulses at 200 per second, a square
//! circuit) through a scene of 20 blocks, some of which they push; and an idle table. The rig's
//! goals are at least 200× real time moving and 10,000× idle. Run with
//! `cargo bench -p table --bench physics`.
#![allow(clippy::print_stdout)]

use std::time::Instant;

use table::{Direction, Motor, Scenario, Table};

/// 20 blocks on a 3-unit lattice; the jaws start at `jaws` (grid point) with `opening`.
fn scene(jaws: [i32; 2], opening: f64) -> Scenario {
    let mut text = format!(
        "[jaws]\ngrid = [{}, {}]\nopening = {opening}\n",
        jaws[0], jaws[1]
    );
    for k in 0..20 {
        let i = 2 + (k % 5) * 3;
        let j = 2 + (k / 5) * 3;
        text.push_str(&format!("[[block]]\nname = \"b{k}\"\ngrid = [{i}, {j}]\n"));
    }
    Scenario::from_toml(&text, "bench").expect("bench scene")
}

/// Runs `seconds` of emulated time at 200 pulses per second along `legs` (motor, direction,
/// pulses), repeating; prints the ratio of emulated to host time.
fn moving(label: &str, mut t: Table, legs: &[(Motor, Direction, usize)], seconds: f64) {
    let pulses = (seconds * 200.0) as usize;
    let start = Instant::now();
    let (mut leg, mut left) = (0, legs[0].2);
    for _ in 0..pulses {
        if left == 0 {
            leg = (leg + 1) % legs.len();
            left = legs[leg].2;
        }
        left -= 1;
        t.pulse(legs[leg].0, legs[leg].1);
        t.advance(5_000_000);
    }
    let host = start.elapsed().as_secs_f64();
    let truth = t.truth();
    println!(
        "moving, {label}: {seconds} emulated s in {host:.3} host s = {:.0}x real time \
         ({} steps, {} with rapier, {} lost pulses)",
        seconds / host,
        truth.steps,
        truth.physics_steps,
        truth.lost_pulses.x + truth.lost_pulses.y
    );
}

fn main() {
    use Direction::{Negative, Positive};
    // Shut jaws circling the corridors between the blocks: no contact.
    let t = Table::new(&scene([4, 4], 0.0)).expect("table");
    let circuit = [
        (Motor::X, Positive, 600),
        (Motor::Y, Positive, 600),
        (Motor::X, Negative, 600),
        (Motor::Y, Negative, 600),
    ];
    moving("through the gaps", t, &circuit, 60.0);
    // Open jaws sweeping rows of blocks: pushing, stalling and straddling much of the time.
    let t = Table::new(&scene([1, 1], 1.0)).expect("table");
    let sweep = [
        (Motor::Y, Positive, 100),
        (Motor::X, Positive, 1300),
        (Motor::Y, Positive, 200),
        (Motor::X, Negative, 1300),
        (Motor::Y, Negative, 300),
    ];
    moving("pushing blocks", t, &sweep, 60.0);

    let mut t = Table::new(&scene([4, 4], 0.0)).expect("table");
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
