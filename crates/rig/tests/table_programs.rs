//! The same PAL-8 programs on the rapier2d plotting table (`crates/table`) through the
//! `impl Plant for table::Table` adapter.
//!
//! Facts of the table used for the expected values (`crates/table/src/table.rs`, `sensors.rs`):
//! the carriage slews to its motor count at 0.25 pulse per 1 ms step, so a pulse is covered in
//! 4 ms; a contact sensor closes within 0.012 inch of a wall or block (a little over one pulse,
//! so it closes before the stall rule would lose a pulse on what it touches); the limit switches
//! follow the motor counts (they close with the pulse, not a step later as in the fake); while
//! the jaws hold a block the potentiometer reads the block's width; the sensor layout is the
//! fake's.
#![cfg(feature = "table")]

use pdp8::machine::StopReason;
use pdp8::time::{MILLISECOND, Nanos};
use rig::plant::LIMIT_JAW_SHUT;
use rig::{Motor, PulseCount, RigEventKind, RigOptions, RigSystem};
use table::{Scenario, Table};

const MS: Nanos = MILLISECOND;
const LOAD: Nanos = 14_750;
const T: Nanos = 5 * MS;
const DEFS: &str = include_str!("programs/rigdefs.pa");

fn assemble(name: &str, text: &str) -> pal8::Assembly {
    let sources = [
        pal8::Source::new("rigdefs.pa", DEFS),
        pal8::Source::new(name, text),
    ];
    let asm = pal8::assemble(&sources, &pal8::Options::default());
    assert!(!asm.has_errors(), "{name}");
    asm
}

fn table(toml: &str) -> Table {
    Table::new(&Scenario::from_toml(toml, "test").expect("scenario")).expect("table")
}

fn run(asm: &pal8::Assembly, plant: Table, limit: Nanos) -> RigSystem<Table> {
    let options = RigOptions {
        record_events: true,
        ..RigOptions::default()
    };
    let mut sys = RigSystem::new(plant, options);
    sys.load_image(&asm.image);
    sys.start(0o200);
    assert_eq!(sys.run_until(limit), StopReason::Halted);
    sys
}

fn word(sys: &RigSystem<Table>, asm: &pal8::Assembly, name: &str) -> u16 {
    sys.machine().read(asm.symbol(name).expect("symbol").value)
}

/// Jaws at grid (2, 2) = (150, 150) pulses, opening 1 inch, nothing else.
const OPEN: &str = "[jaws]\ngrid = [2, 2]\nopening = 1.0\n";

/// The same jaws and a wall whose west face is at x = 3 inches: the east finger's outer face
/// (1.5 + 0.5 + 0.25 = 2.25 inches) is 75 pulses from it.
const WALL: &str = "[jaws]
grid = [2, 2]
opening = 1.0

[[wall]]
name = \"east wall\"
from = [3.0, 0.0]
to = [3.5, 15.0]
";

/// The jaws open 1 inch straddling the 0.75-inch block A at grid (4, 4).
const GRIP: &str =
    "[jaws]\ngrid = [4, 4]\nopening = 1.0\n\n[[block]]\nname = \"A\"\ngrid = [4, 4]\n";

#[test]
fn steps_on_the_table_move_every_motor_100_pulses_and_physics_stops_when_settled() {
    let asm = assemble("steps.pa", include_str!("programs/steps.pa"));
    let sys = run(&asm, table(OPEN), 2_000 * MS);
    let truth = sys.plant().truth();
    assert_eq!(
        (
            truth.jaws.x_pulses,
            truth.jaws.y_pulses,
            truth.jaws.opening_pulses
        ),
        (250, 250, 0)
    );
    for m in Motor::ALL {
        assert_eq!(
            sys.rig().pulses(m),
            PulseCount {
                issued: 100,
                lost: 0
            }
        );
    }
    assert_eq!(word(&sys, &asm, "LIMS"), u16::from(LIMIT_JAW_SHUT));
    // Ticks exactly every 5 ms from the load pulse.
    let ticks: Vec<Nanos> = sys
        .rig()
        .log()
        .iter()
        .filter(|e| e.kind == RigEventKind::Tick)
        .map(|e| e.at)
        .collect();
    assert_eq!(ticks, (1..=101).map(|k| LOAD + k * T).collect::<Vec<_>>());
    // Every rig step is one table step; each pulse takes 4 ms to cover, so the table moves
    // for 4 of every 5 ms: 400 steps, and none once it has settled.
    assert_eq!(sys.rig().state().steps, truth.steps);
    assert_eq!(truth.steps, 400);
    assert!(!sys.rig().state().stepping);
    assert_eq!(sys.plant().time_ns(), sys.rig().state().plant_time);
}

#[test]
fn a_wall_on_the_table_closes_the_east_sensors_during_the_74th_pulse() {
    let asm = assemble("obstacle.pa", include_str!("programs/obstacle.pa"));
    let sys = run(&asm, table(WALL), 2_000 * MS);
    // After pulse 73 the carriage stands 2 pulses (0.02 inch) from the wall. Pulse 74 (tick at
    // LOAD + 370 ms) commands 0.01 inch; the carriage slews 0.25 pulse = 0.0025 inch per 1 ms
    // step, so the steps at 371, 372, 373, 374 ms leave it 0.0175, 0.015, 0.0125, 0.01 inch
    // from the wall, and the sensors (0.012 inch) close on the step at 374 ms. The program
    // sees the flag before tick 75 and sends no 75th pulse.
    assert_eq!(word(&sys, &asm, "TICKS"), 74);
    assert_eq!(word(&sys, &asm, "SENS"), 0o340);
    let flag = sys.rig().state().contact_flag_at.expect("contact");
    assert_eq!(flag, 374 * MS);
    assert!(flag > LOAD + 74 * T && flag < LOAD + 75 * T);
    assert_eq!(sys.plant().truth().jaws.x_pulses, 224);
    assert_eq!(
        sys.rig().pulses(Motor::X),
        PulseCount {
            issued: 74,
            lost: 0
        }
    );
}

#[test]
fn gripping_a_block_on_the_table_stops_on_pressure_and_reads_its_width() {
    let asm = assemble("grip.pa", include_str!("programs/grip.pa"));
    let sys = run(&asm, table(GRIP), 2_000 * MS);
    let truth = sys.plant().truth();
    assert_eq!(truth.grasped.as_deref(), Some("A"));
    // 25 pulses close the 1-inch opening onto the 0.75-inch block; the squeeze then builds at
    // 100 gf per pulse, a quarter of it on each of the three 3/16-inch sensors' share of the
    // 0.75-inch contact, and 512 counts is 250 gf: about 10 pulses past the faces plus the
    // filter's lag of a few 1 ms steps.
    let ticks = word(&sys, &asm, "TICKS");
    assert!((34..=40).contains(&ticks), "{ticks}");
    assert_eq!(sys.rig().pulses(Motor::Jaw).lost, 0);
    // Gripping: the potentiometer reads the block's width, 0.75 / 1.5 × 1023 = 511.5 -> 512.
    assert_eq!(word(&sys, &asm, "POT"), 512);
    let readings: Vec<u16> = sys
        .rig()
        .log()
        .iter()
        .filter_map(|e| match e.kind {
            RigEventKind::Conversion { channel: 1, value } => Some(value),
            _ => None,
        })
        .collect();
    assert_eq!(readings.len(), usize::from(ticks));
    assert!(readings.windows(2).all(|w| w[0] <= w[1]), "{readings:?}");
    assert!(readings[readings.len() - 2] < 512 && readings[readings.len() - 1] >= 512);
    // The reading after tick k sees the first k - 1 pulses: nothing while the fingers close
    // (24 pulses), at most a trace at the faces themselves (pulse 25: the table counts contact
    // within its tolerance of a thousandth of an inch, a few gram-force), then about a quarter
    // of 100 gf = 51 counts per pulse, filtered.
    assert_eq!(readings[..25], [0; 25]);
    assert!(readings[25] <= 5, "{readings:?}");
    assert!(
        readings[26] > readings[25] && readings[26] <= 51,
        "{readings:?}"
    );
}

#[test]
fn two_runs_on_the_table_are_bit_identical() {
    let asm = assemble("obstacle.pa", include_str!("programs/obstacle.pa"));
    let a = run(&asm, table(WALL), 2_000 * MS);
    let b = run(&asm, table(WALL), 2_000 * MS);
    assert_eq!(a.now(), b.now());
    assert_eq!(a.machine().cpu(), b.machine().cpu());
    assert_eq!(a.machine().memory().words(), b.machine().memory().words());
    assert_eq!(a.rig().state(), b.rig().state());
    assert_eq!(a.rig().log(), b.rig().log());
    assert_eq!(a.plant().truth(), b.plant().truth());
}

#[test]
fn the_tables_limit_switch_closes_with_the_pulse_that_reaches_the_end() {
    // The carriage 5 pulses from its west end. The table's switches follow the motor count, so
    // the check right after tick 5 already finds x- closed and no pulse is lost (the fake's
    // switch closes a step later, costing one lost pulse: see tests/programs.rs).
    let asm = assemble("limit.pa", include_str!("programs/limit.pa"));
    let sys = run(
        &asm,
        table("[jaws]\nat = [0.05, 2.0]\nopening = 1.0\n"),
        1_000 * MS,
    );
    assert_eq!(word(&sys, &asm, "TICKS"), 5);
    assert_eq!(
        word(&sys, &asm, "LIMS"),
        u16::from(rig::plant::LIMIT_X_MINUS)
    );
    assert_eq!(sys.plant().truth().jaws.x_pulses, 0);
    assert_eq!(
        sys.rig().pulses(Motor::X),
        PulseCount { issued: 5, lost: 0 }
    );
}

#[test]
fn collision_recovery_on_the_table_returns_to_the_start() {
    // The thesis's recovery: undo exactly the pulses issued before the collision. The wall is
    // sensed during pulse 74, 0.01 inch short of it (contact at 374 ms: see the obstacle test
    // above); the undo brings the count back to 150.
    let asm = assemble("collide.pa", include_str!("programs/collide.pa"));
    let sys = run(&asm, table(WALL), 2_000 * MS);
    assert_eq!(word(&sys, &asm, "FOUND"), 74);
    assert_eq!(sys.rig().state().contact_flag_at, Some(374 * MS));
    let truth = sys.plant().truth();
    assert_eq!(truth.jaws.x_pulses, 150);
    assert_eq!(truth.lost_pulses.x, 0);
    assert_eq!(
        sys.rig().pulses(Motor::X),
        PulseCount {
            issued: 148,
            lost: 0
        }
    );
}

/// The thesis's Figure 5b: the jaws move diagonally onto a block's corner. The east finger
/// (x 2.0..2.25, y 1.125..1.875 at grid (2, 2), opening 1 inch) has its north-east corner
/// 0.2 inch south-west of the block's south-west corner (block centre (2.825, 2.45)), exactly
/// on the diagonal: no standard sensor faces it.
const DIAGONAL: &str = "[options]
corner_sensors = true

[jaws]
grid = [2, 2]
opening = 1.0

[[block]]
name = \"corner\"
at = [2.825, 2.45]
";

#[test]
fn only_a_corner_sensor_sees_a_diagonal_collision() {
    let asm = assemble("corner.pa", include_str!("programs/corner.pa"));
    let options = RigOptions {
        corner_sensors: true,
        record_events: true,
        ..RigOptions::default()
    };
    let mut sys = RigSystem::new(table(DIAGONAL), options);
    sys.load_image(&asm.image);
    sys.start(0o200);
    assert_eq!(sys.run_until(2_000 * MS), StopReason::Halted);
    // 20 diagonal pulses close the 0.2-inch gap; the corner sensor (north-east, AC 0004) closes
    // while the carriage covers the 20th, before the 21st tick.
    assert_eq!(word(&sys, &asm, "TICKS"), 20);
    assert_eq!(word(&sys, &asm, "SENS"), 0, "no standard sensor");
    assert_eq!(word(&sys, &asm, "CORN"), 0o0004);
    let flag = sys.rig().state().contact_flag_at.expect("contact");
    assert!(flag > LOAD + 20 * T && flag < LOAD + 21 * T, "{flag}");
    // After pulse 19 the corners stand (0.01, 0.01) inch apart, 0.0141 inch on the diagonal,
    // beyond the 0.012-inch tolerance. Tick 20 is at 100.01475 ms; the carriage covers 0.25
    // pulse per step on both axes, so the step at 101 ms leaves them (0.0075, 0.0075) inch
    // apart, 0.0106 inch on the diagonal: that step closes it.
    assert_eq!(flag, 101 * MS);
}
