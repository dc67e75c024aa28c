//! Host-speed benchmark of the co-simulation: emulated seconds per host second of the PDP-8/I
//! with the rig and the rapier2d table.
//!
//! Run with `cargo bench -p rig --bench cosim`. Workloads, all on a 20-block table built here:
//! - `moving`: the jaws sweep the table in a serpentine under the pulse clock at 200 pulses/s
//!   (the program polls the clock flag), pushing the blocks along rows and into each other and
//!   the table's edge (stalls, lost pulses);
//! - `open`: the same program with no blocks (physics without rapier: the table skips rapier
//!   when nothing is near the jaws), to separate the machine-plus-stepping cost from rapier's;
//! - `clock idle`: the jaws still, the pulse clock ticking at 5 ms and the program polling it
//!   (a planner waiting between moves);
//! - `ksf idle`: the jaws still, the clock stopped, the program in a KSF/JMP .-1 loop waiting
//!   for the keyboard.
#![allow(clippy::print_stdout)]

use std::fmt::Write as _;
use std::time::Instant;

use pdp8::time::SECOND;
use rig::{RigOptions, RigSystem};
use table::{Scenario, Table};

const RIGDEFS: &str = include_str!("../tests/programs/rigdefs.pa");

/// The serpentine: east 1100 pulses, north 300, west 1100, north 300, east, north, west,
/// south 900, for ever, one pulse per 5 ms tick.
const SWEEP: &str = "
*200
START,  CLA CLL
        TAD INTVL
        PCLI            / 200 PULSES PER SECOND
AGAIN,  TAD (LEGS-1
        DCA 10
NEXT,   TAD I 10        / MOTOR REGISTER; 0 ENDS THE TABLE
        SNA
        JMP AGAIN
        MRLD
        CLA
        TAD I 10        / MINUS THE LEG'S PULSES
        DCA COUNT
        PCCF
STEP,   PCSF
        JMP STEP
        PCCF
        CSCF            / THE TOUCHES ARE IGNORED: THE JAWS PUSH ON
        ISZ COUNT
        JMP STEP
        JMP NEXT
INTVL,  0062
COUNT,  0
LEGS,   0003;5664;0030;7324;0001;5664;0030;7324
        0003;5664;0030;7324;0001;5664;0010;6174;0
$
";

/// The jaws still, the clock ticking every 5 ms, the program polling it.
const CLOCK_IDLE: &str = "
*200
START,  CLA CLL
        TAD (62
        PCLI
WAIT,   PCSF
        JMP WAIT
        PCCF
        JMP WAIT
$
";

/// The jaws still, the clock stopped, the program waiting for a key.
const KSF_IDLE: &str = "
*200
START,  KSF
        JMP START
$
";

/// A 15 x 15 in table with the jaws at grid (2, 3) and, unless `empty`, 20 blocks at grid
/// columns 4, 6, 8, 10, 12 and rows 3, 6, 9, 12 (the rows the sweep runs along).
fn scenario(empty: bool) -> Scenario {
    let mut toml = String::from("[jaws]\ngrid = [2, 3]\nopening = 1.0\n");
    if !empty {
        for j in [3, 6, 9, 12] {
            for i in [4, 6, 8, 10, 12] {
                write!(
                    toml,
                    "\n[[block]]\nname = \"b{i}_{j}\"\ngrid = [{i}, {j}]\n"
                )
                .expect("string write");
            }
        }
    }
    Scenario::from_toml(&toml, "bench").expect("the bench scenario is valid")
}

/// User CPU seconds of this process from /proc (Linux; `None` elsewhere). On a shared box the
/// CPU time is the fairer measure: wall time includes time the scheduler gave to others.
fn user_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = stat.rsplit_once(')')?.1;
    let utime: f64 = rest.split_whitespace().nth(11)?.parse().ok()?;
    Some(utime / 100.0)
}

fn measure(name: &str, program: &str, empty: bool, emulated_seconds: u64) {
    let sources = [
        pal8::Source::new("rigdefs.pa", RIGDEFS),
        pal8::Source::new(name, program),
    ];
    let asm = pal8::assemble(&sources, &pal8::Options::default());
    assert!(!asm.has_errors(), "{name}: {:?}", asm.diagnostics);
    let table = Table::new(&scenario(empty)).expect("table");
    let mut sys = RigSystem::new(table, RigOptions::default());
    sys.load_image(&asm.image);
    sys.start(0o200);

    let t0 = Instant::now();
    let c0 = user_cpu_seconds();
    sys.run_until(emulated_seconds * SECOND);
    let host = t0.elapsed().as_secs_f64();
    let cpu = c0.and_then(|c0| Some(user_cpu_seconds()? - c0));

    let truth = sys.plant().truth();
    let moved: Vec<&table::truth::BlockTruth> = truth
        .blocks
        .iter()
        .zip(scenario(empty).blocks.iter())
        .filter(|(b, spec)| (b.x_in, b.y_in) != (spec.centre[0], spec.centre[1]))
        .map(|(b, _)| b)
        .collect();
    let lost = truth.lost_pulses;
    let per_cpu = cpu
        .filter(|&c| c > 0.0)
        .map(|c| format!(" ({:.0}x per user-CPU second)", emulated_seconds as f64 / c))
        .unwrap_or_default();
    println!(
        "{name:10}: {emulated_seconds:>5} s emulated in {host:.3} s: {:.0}x real time{per_cpu}; \
         {} instructions, {} table steps ({} with rapier), {} blocks moved, lost pulses x {} y {}",
        emulated_seconds as f64 / host,
        sys.machine().instructions(),
        truth.steps,
        truth.physics_steps,
        moved.len(),
        lost.x,
        lost.y,
    );
}

/// `cargo bench -p rig --bench cosim [-- [--quick] [WORKLOAD...]]`: `--quick` runs a quarter
/// of the emulated time; naming workloads (`moving`, `open`, `clock`, `ksf`) runs only those.
fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let quick = args.iter().any(|a| a == "--quick");
    let chosen: Vec<&String> = args.iter().filter(|a| !a.starts_with("--")).collect();
    let wanted =
        |name: &str| chosen.is_empty() || chosen.iter().any(|c| name.starts_with(c.as_str()));
    let scale = if quick { 1 } else { 4 };
    let workloads: [(&str, &str, bool, u64); 4] = [
        ("moving", SWEEP, false, 30),
        ("open", SWEEP, true, 30),
        ("clock idle", CLOCK_IDLE, false, 60),
        ("ksf idle", KSF_IDLE, false, 60),
    ];
    for (name, program, empty, seconds) in workloads {
        if wanted(name) {
            measure(name, program, empty, seconds * scale);
        }
    }
}
