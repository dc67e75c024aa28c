//! Host-speed benchmark of the run loop: emulated instructions per host second.
//!
//! Run with `cargo bench -p pdp8 --bench throughput`. Programs are hand-assembled octal.
//! Arguments not starting with `-` select workloads by name prefix (`isz`, `mix`, `iot`,
//! `teletype`); a number sets how many rounds to run (3 by default). For example
//! `cargo bench -p pdp8 --bench throughput -- mix 6`.
//!
//! Compare by user CPU (the second figure) on a shared machine: wall time also counts the time
//! the host scheduler gave to other processes.
#![allow(clippy::print_stdout)]

use std::time::Instant;

use pdp8::device::{Bus, Device, IotResult, Pulses};
use pdp8::machine::{Machine, RunLimit, StopReason};
use pdp8::model::Model;
use pdp8::time::SECOND;

/// Triple-nested ISZ/JMP counter loop at 0200, looping forever.
const ISZ_JMP: &[(u16, u16)] = &[
    (0o200, 0o2220), // ISZ 220
    (0o201, 0o5200), // JMP 200
    (0o202, 0o2221), // ISZ 221
    (0o203, 0o5200), // JMP 200
    (0o204, 0o2222), // ISZ 222
    (0o205, 0o5200), // JMP 200
    (0o206, 0o5200), // JMP 200
];

/// CLA CLL; TAD I 10 (auto-index); AND; DCA I; TAD I; TAD; DCA; JMS I to a RAL/JMP I
/// subroutine; ISZ/JMP.
const MIX: &[(u16, u16)] = &[
    (0o010, 0o0377), // auto-index pointer
    (0o020, 0o0500), // pointer for DCA I / TAD I
    (0o021, 0o0017), // mask
    (0o024, 0o0300), // subroutine pointer
    (0o200, 0o7300), // CLA CLL
    (0o201, 0o1410), // TAD I 10
    (0o202, 0o0021), // AND 21
    (0o203, 0o3420), // DCA I 20
    (0o204, 0o1420), // TAD I 20
    (0o205, 0o1022), // TAD 22
    (0o206, 0o3022), // DCA 22
    (0o207, 0o4424), // JMS I 24
    (0o210, 0o2023), // ISZ 23
    (0o211, 0o5200), // JMP 200
    (0o212, 0o5200), // JMP 200
    (0o300, 0o0000), // return address
    (0o301, 0o7004), // RAL
    (0o302, 0o5700), // JMP I 300
];

/// A device on code 50 whose flag comes up 100 µs after 6502 clears it (like a fast
/// printer): 6501 skip on flag, 6502 clear flag and start.
struct Poller {
    flag: bool,
}

impl Device for Poller {
    fn name(&self) -> &'static str {
        "POLLER"
    }
    fn device_codes(&self) -> &[u8] {
        &[0o50]
    }
    fn iot(&mut self, _: u8, p: Pulses, ac: u16, bus: &mut Bus<'_>) -> IotResult {
        let skip = p.iop1() && self.flag;
        if p.iop2() {
            self.flag = false;
            bus.schedule_in(100_000, 0);
        }
        IotResult { ac, skip }
    }
    fn event(&mut self, _: u32, _: &mut Bus<'_>) {
        self.flag = true;
    }
}

/// 6502 (start); 6501 / JMP .-1 (poll) until the flag; ISZ counter; JMP to the start.
const POLL: &[(u16, u16)] = &[
    (0o200, 0o6502), // clear flag, start the 100 µs operation
    (0o201, 0o6501), // skip on flag
    (0o202, 0o5201), // JMP .-1
    (0o203, 0o2220), // ISZ 220
    (0o204, 0o5200), // JMP 200
    (0o205, 0o5200), // JMP 200
];

/// User CPU seconds of this process from /proc (Linux; `None` elsewhere). On a shared box the
/// CPU time is the fairer measure: wall time includes time the scheduler gave to others.
fn user_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the parenthesised command name; utime is field 14 overall.
    let rest = stat.rsplit_once(')')?.1;
    let utime: f64 = rest.split_whitespace().nth(11)?.parse().ok()?;
    Some(utime / 100.0)
}

/// ", R M instr/s of user CPU (C s)" for `n` instructions in `cpu` user seconds, if known.
fn per_user_cpu(n: u64, cpu: Option<f64>) -> String {
    cpu.filter(|&c| c > 0.0)
        .map(|c| {
            format!(
                ", {:.1} M instr/s of user CPU ({c:.2} s)",
                n as f64 / c / 1e6
            )
        })
        .unwrap_or_default()
}

fn measure(name: &str, image: &[(u16, u16)], emulated_seconds: u64) {
    let mut m = Machine::new(Model::Pdp8I);
    m.add_device(Poller { flag: false })
        .expect("code 50 is free");
    m.load_image(image);
    m.load_address(0o200);
    m.start();
    let t0 = Instant::now();
    let c0 = user_cpu_seconds();
    let r = m.run(RunLimit::until(emulated_seconds * SECOND));
    let host = t0.elapsed().as_secs_f64();
    let cpu = c0.and_then(|c0| Some(user_cpu_seconds()? - c0));
    assert_eq!(r, StopReason::TimeLimit);
    let n = m.instructions();
    let per_cpu = per_user_cpu(n, cpu);
    println!(
        "{name:8}: {n:>11} instructions, {emulated_seconds} s emulated, {host:.3} s wall: {:.1} M instr/s ({:.0}x real time){per_cpu}",
        n as f64 / host / 1e6,
        emulated_seconds as f64 / host
    );
}

/// Prints "A" forever through the real KL8/I: TLS, then TSF / JMP .-1 until the flag.
const PRINT: &[(u16, u16)] = &[
    (0o200, 0o7300), // CLA CLL
    (0o201, 0o1220), // TAD 220 ("A")
    (0o202, 0o6046), // TLS
    (0o203, 0o6041), // TSF
    (0o204, 0o5203), // JMP .-1
    (0o205, 0o7200), // CLA
    (0o206, 0o5201), // JMP 201
    (0o220, 0o0301), // "A"
];

/// Printing through the console teletype of the standard system. The printer is an exact
/// 10-character-per-second ASR-33, so characters per host second = 10 × the speed-up; the
/// instruction rate is that of a program spinning on TSF.
fn measure_teletype(emulated_seconds: u64) {
    let mut system = pdp8::system::System::new(pdp8::machine::MachineOptions::default());
    // The instruction rate of the TSF spin is what is compared with SIMH, so the exact idle
    // fast-forward (which would skip the spin to the printer's completion) is off here.
    system.machine.set_idle_skip(false);
    system.machine.load_image(PRINT);
    system.machine.load_address(0o200);
    system.machine.start();
    let t0 = Instant::now();
    let c0 = user_cpu_seconds();
    let mut chars = 0usize;
    for chunk in 1..=emulated_seconds / 10 {
        let r = system.machine.run(RunLimit::until(chunk * 10 * SECOND));
        assert_eq!(r, StopReason::TimeLimit);
        chars += system
            .machine
            .device_mut(system.console)
            .take_output()
            .len();
    }
    let host = t0.elapsed().as_secs_f64();
    let cpu = c0.and_then(|c0| Some(user_cpu_seconds()? - c0));
    let n = system.machine.instructions();
    let per_cpu = per_user_cpu(n, cpu);
    println!(
        "teletype: {n:>11} instructions, {chars} characters, {emulated_seconds} s emulated, {host:.3} s wall: {:.1} M instr/s, {:.0} characters/s ({:.0}x real time){per_cpu}",
        n as f64 / host / 1e6,
        chars as f64 / host,
        emulated_seconds as f64 / host
    );
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let rounds = args.iter().find_map(|a| a.parse::<u32>().ok()).unwrap_or(3);
    let names: Vec<&str> = args
        .iter()
        .filter(|a| a.parse::<u32>().is_err())
        .map(String::as_str)
        .collect();
    let wanted = |name: &str| names.is_empty() || names.iter().any(|n| name.starts_with(n));
    for _ in 0..rounds {
        if wanted("isz/jmp") {
            measure("isz/jmp", ISZ_JMP, 2_000);
        }
        if wanted("mix") {
            measure("mix", MIX, 2_000);
        }
        if wanted("iot poll") {
            measure("iot poll", POLL, 1_000);
        }
        if wanted("teletype") {
            measure_teletype(2_000);
        }
    }
}
