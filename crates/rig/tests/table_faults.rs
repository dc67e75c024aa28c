//! The table's fault hooks (`Table::slacken_grip`, `Table::drop_held`) applied from the host
//! between runs, through `RigSystem::with_rig`, `Rig::plant_mut` and `Rig::resync`: the rig
//! steps the changed table and a program reads the new pressures and opening through the A/D.
//!
//! Expected values from `docs/table.md`: 100 gf of squeeze per pulse the jaw count has closed
//! past a held block's faces, a quarter of it on each pressure sensor for a centred 0.75-in
//! block (25 gf per pulse); the A/D maps 0..=500 gf and 0..=1.5 in to 0..=1023 counts.
#![cfg(feature = "table")]

use pdp8::machine::StopReason;
use pdp8::time::{MILLISECOND, Nanos};
use rig::plant::Plant;
use rig::{RigOptions, RigSystem};
use table::{FaultError, Scenario, Table};

const MS: Nanos = MILLISECOND;
const DEFS: &str = include_str!("programs/rigdefs.pa");

/// Reads pressure channel 1 (west finger, middle) into P1 and the potentiometer into POT.
const READ: &str = "*400
READ,   CLA IAC
        ADSC
        CLA
        ADST
        ADSF
        JMP .-1
        ADRB
        DCA P1
        TAD K6
        ADSC
        CLA
        ADST
        ADSF
        JMP .-1
        ADRB
        DCA POT
        HLT
K6,     6
P1,     0
POT,    0
$
";

/// The jaws open 1 inch straddling the 0.75-inch block A at grid (4, 4).
const GRIP: &str =
    "[jaws]\ngrid = [4, 4]\nopening = 1.0\n\n[[block]]\nname = \"A\"\ngrid = [4, 4]\n";

fn assemble(name: &str, text: &str) -> pal8::Assembly {
    let sources = [
        pal8::Source::new("rigdefs.pa", DEFS),
        pal8::Source::new(name, text),
    ];
    let asm = pal8::assemble(&sources, &pal8::Options::default());
    assert!(!asm.has_errors(), "{name}");
    asm
}

/// A/D counts for `gf` grams-force (0..=500 gf on 0..=1023, rounded).
fn counts(gf: f64) -> u16 {
    (gf / 500.0 * 1023.0).round() as u16
}

/// (P1, POT) read by the reader program, run now.
fn read(sys: &mut RigSystem<Table>, reader: &pal8::Assembly) -> (u16, u16) {
    sys.start(0o400);
    assert_eq!(sys.run_for(10 * MS), StopReason::Halted);
    let word = |name: &str| {
        sys.machine()
            .read(reader.symbol(name).expect("symbol").value)
    };
    (word("P1"), word("POT"))
}

struct Readings {
    squeeze: i32,
    tight: (u16, u16),
    slack: (u16, u16),
    dropped: (u16, u16),
    sys: RigSystem<Table>,
}

fn grip_then_faults() -> Readings {
    let grip = assemble("grip.pa", include_str!("programs/grip.pa"));
    let reader = assemble("read.pa", READ);
    let scenario = Scenario::from_toml(GRIP, "grip").expect("scenario");
    let mut sys = RigSystem::new(Table::new(&scenario).expect("table"), RigOptions::default());
    sys.load_image(&grip.image);
    sys.load_image(&reader.image);
    sys.start(0o200);
    assert_eq!(sys.run_until(2_000 * MS), StopReason::Halted);
    // The program halts as soon as it has read the potentiometer; a halted machine lets time
    // pass, and the pressure filter settles.
    sys.run_for(200 * MS);
    assert!(!sys.rig().state().stepping);
    assert_eq!(sys.plant().truth().grasped.as_deref(), Some("A"));
    // The block's faces are at a count of 75.
    let squeeze = 75 - sys.plant().truth().jaws.opening_pulses;
    let tight = read(&mut sys, &reader);

    let (slackened, stepping, at_once) = sys.with_rig(|rig, bus| {
        let n = rig.plant_mut().slacken_grip(5);
        rig.resync(bus);
        (n, rig.state().stepping, rig.plant().analog(1))
    });
    assert_eq!(slackened, Ok(5));
    // The table is stepped from now on: the pressure falls over the next steps, not over the
    // idle time before the change.
    assert!(
        stepping,
        "the rig steps the table while the pressures follow"
    );
    assert_eq!(at_once, tight.0);
    sys.run_for(200 * MS);
    assert!(!sys.rig().state().stepping, "settled again");
    assert_eq!(sys.plant().time_ns(), sys.rig().state().plant_time);
    assert_eq!(sys.plant().truth().grasped.as_deref(), Some("A"));
    let slack = read(&mut sys, &reader);

    let (dropped, stepping) = sys.with_rig(|rig, bus| {
        let d = rig.plant_mut().drop_held();
        rig.resync(bus);
        (d, rig.state().stepping)
    });
    assert_eq!(dropped, Ok("A".to_string()));
    assert!(stepping);
    sys.run_for(200 * MS);
    assert!(!sys.rig().state().stepping);
    let dropped = read(&mut sys, &reader);
    Readings {
        squeeze,
        tight,
        slack,
        dropped,
        sys,
    }
}

#[test]
fn a_slackened_grip_and_a_dropped_block_read_through_the_rig() {
    let r = grip_then_faults();
    // grip.pa stops closing once channel 1 reads 512 (250 gf, 10 pulses) and the filter lags
    // a few pulses behind.
    assert!((10..=16).contains(&r.squeeze), "{}", r.squeeze);
    let s = f64::from(r.squeeze);
    // Tight: 25 gf per pulse of squeeze; the potentiometer reads the block's 0.75 in,
    // 511.5 -> 512.
    assert_eq!(r.tight, (counts(25.0 * s), 512));
    // Five pulses looser: 125 gf less on the sensor, still held, still 0.75 in.
    assert_eq!(r.slack, (counts(25.0 * (s - 5.0)), 512));
    assert!(r.tight.0 - r.slack.0 >= 255, "{:?} {:?}", r.tight, r.slack);
    // Dropped: no pressure; the fingers 0.01 in off each face, 0.77 in: 525.14 -> 525.
    assert_eq!(r.dropped, (0, 525));
    let table = r.sys.plant();
    for ch in 0..6 {
        assert_eq!(table.analog(ch), 0, "channel {ch}");
    }
    let truth = table.truth();
    assert_eq!(truth.grasped, None);
    assert_eq!(truth.jaws.opening_pulses, 77);
    let a = &truth.blocks[0];
    assert!(
        (a.x_in - 3.5).abs() < 1e-5 && (a.y_in - 3.5).abs() < 1e-5,
        "{a:?}"
    );
}

#[test]
fn the_hooks_through_the_rig_refuse_when_nothing_is_held_and_runs_repeat_exactly() {
    let mut r = grip_then_faults();
    let again = grip_then_faults();
    assert_eq!(r.sys.plant().truth(), again.sys.plant().truth());
    assert_eq!(r.sys.rig().state(), again.sys.rig().state());
    assert_eq!(
        r.sys.machine().memory().words(),
        again.sys.machine().memory().words()
    );
    let refused = r.sys.with_rig(|rig, bus| {
        let out = (rig.plant_mut().slacken_grip(1), rig.plant_mut().drop_held());
        rig.resync(bus);
        (out, rig.state().stepping)
    });
    assert_eq!(
        refused,
        (
            (Err(FaultError::NothingHeld), Err(FaultError::NothingHeld)),
            false
        )
    );
}
