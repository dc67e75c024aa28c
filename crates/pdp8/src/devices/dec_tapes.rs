//! Test-only: DEC's real bootstrap through the readers, with DEC's own tapes.
//!
//! The RIM loader (toggled in, as an operator would) reads DEC's BIN loader tape
//! (DEC-08-LBAA-PM, in RIM format); the BIN loader then reads a MAINDEC tape and halts at 7701
//! with AC = 0 only if its checksum matched, which fails if any frame is lost or read twice.
//!
//! The tapes are DEC's and stay outside the repository: the tests look in `$MAINDEC_DIR`, or in
//! `shared/maindec` beside the project root, and are ignored (reported as such) when the
//! build script found neither.

use std::path::PathBuf;

use super::bench::Bench;
use super::minicpu::{MiniCpu, RIM_HIGH_SPEED, RIM_LOW_SPEED};
use super::papertape::HighSpeedReader;
use super::teletype::Teletype;
use crate::device::Device;
use crate::time::{Nanos, SECOND};

/// Reads one of DEC's tapes from the folder the build script found (`cfg(maindec)`); the tests
/// that call this are ignored when there is no such folder, so a missing tape is a failure.
fn tape(name: &str) -> Option<Vec<u8>> {
    #[cfg(maindec)]
    let dir = PathBuf::from(env!("PDP8_MAINDEC_DIR"));
    #[cfg(not(maindec))]
    let dir: PathBuf = unreachable!("tests that read DEC tapes are ignored without them");
    let path = dir.join(name);
    Some(std::fs::read(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display())))
}

/// Runs `cpu` until it halts or `limit` of emulated time has passed.
fn run<D: Device>(cpu: &mut MiniCpu, bench: &mut Bench<D>, limit: Nanos) {
    let end = bench.now() + limit;
    while !cpu.halted && bench.now() < end {
        cpu.step(bench);
    }
}

/// Runs the RIM loader from 7756 until the tape has run out (the reader's flag stays down for
/// `quiet` while the loader spins on its skip), returning how long loading took.
fn run_rim<D: Device>(
    cpu: &mut MiniCpu,
    bench: &mut Bench<D>,
    frames_left: impl Fn(&D) -> usize,
) -> Nanos {
    let start = bench.now();
    cpu.pc = 0o7756;
    while frames_left(bench.device()) > 0 && !cpu.halted {
        cpu.step(bench);
        assert!(bench.now() - start < 1_000 * SECOND, "RIM loading ran away");
    }
    // Let the loader take the last frame.
    run(cpu, bench, SECOND);
    bench.now() - start
}

#[test]
#[cfg_attr(not(maindec), ignore = "DEC tapes not found: set MAINDEC_DIR")]
fn low_speed_bootstrap_with_dec_tapes() {
    let (Some(bin_loader), Some(program)) =
        (tape("dec-08-lbaa-pm"), tape("maindec-08-d04b-pb.bin"))
    else {
        return;
    };
    let mut b = Bench::new(Teletype::new());
    let mut cpu = MiniCpu::new();
    cpu.load(0o7756, &RIM_LOW_SPEED);
    b.with_bus(|tty, bus| {
        tty.load_reader_tape(bin_loader.clone(), bus);
        tty.set_reader_on(true, bus);
    });
    let took = run_rim(&mut cpu, &mut b, Teletype::reader_remaining);
    assert_eq!(b.device().reader_position(), bin_loader.len());
    // At 10 frames/s the tape takes just over a tenth of a second per frame.
    let frames = bin_loader.len() as Nanos;
    assert!(took >= frames * SECOND / 10, "{took}");
    assert_eq!(cpu.mem[0o7777], 0o5301, "BIN loader entry JMP 7701");
    // STOP, BIN tape in the reader, SR = 7777 (low-speed reader), LOAD ADD 7777, START.
    cpu.halted = false;
    b.initialize();
    b.with_bus(|tty, bus| tty.load_reader_tape(program.clone(), bus));
    cpu.sr = 0o7777;
    cpu.pc = 0o7777;
    cpu.ac = 0;
    cpu.link = false;
    run(&mut cpu, &mut b, 200 * SECOND);
    assert!(cpu.halted, "the BIN loader halts at the end of the tape");
    assert_eq!(
        (cpu.pc, cpu.ac),
        (0o7701, 0),
        "halt at 7700 with a good checksum"
    );
    // It stops at the first trailer frame after the checksum: only trailer is left.
    let rest = &program[b.device().reader_position()..];
    assert!(rest.iter().all(|&f| f == 0o200), "{rest:?}");
}

#[test]
#[cfg_attr(not(maindec), ignore = "DEC tapes not found: set MAINDEC_DIR")]
fn high_speed_bootstrap_with_dec_tapes() {
    let (Some(bin_loader), Some(program)) =
        (tape("dec-08-lbaa-pm"), tape("maindec-8i-d01c-pb.bin"))
    else {
        return;
    };
    let mut b = Bench::new(HighSpeedReader::new());
    let mut cpu = MiniCpu::new();
    cpu.load(0o7756, &RIM_HIGH_SPEED);
    b.with_bus(|r, bus| r.load_tape(bin_loader.clone(), bus));
    run_rim(&mut cpu, &mut b, HighSpeedReader::remaining);
    assert_eq!(cpu.mem[0o7777], 0o5301);
    cpu.halted = false;
    b.initialize();
    b.with_bus(|r, bus| r.load_tape(program.clone(), bus));
    cpu.sr = 0o3777;
    cpu.pc = 0o7777;
    cpu.ac = 0;
    run(&mut cpu, &mut b, 100 * SECOND);
    assert!(cpu.halted);
    assert_eq!(
        (cpu.pc, cpu.ac),
        (0o7701, 0),
        "halt at 7700 with a good checksum"
    );
    let rest = &program[b.device().position()..];
    assert!(rest.iter().all(|&f| f == 0o200), "{rest:?}");
    // 8I-D01C starts at 0144 (its first instructions are in memory now).
    assert_ne!(cpu.mem[0o144], 0);
}

#[test]
#[cfg_attr(not(maindec), ignore = "DEC tapes not found: set MAINDEC_DIR")]
fn both_readers_load_the_same_image() {
    let (Some(bin_loader), Some(program)) =
        (tape("dec-08-lbaa-pm"), tape("maindec-08-d04b-pb.bin"))
    else {
        return;
    };
    let mut low = Bench::new(Teletype::new());
    let mut high = Bench::new(HighSpeedReader::new());
    let mut a = MiniCpu::new();
    let mut h = MiniCpu::new();
    // Put the BIN loader in place with the high-speed RIM loader for both (speed only).
    for (cpu, rim) in [(&mut a, RIM_LOW_SPEED), (&mut h, RIM_HIGH_SPEED)] {
        cpu.load(0o7756, &rim);
    }
    high.with_bus(|r, bus| r.load_tape(bin_loader.clone(), bus));
    run_rim(&mut h, &mut high, HighSpeedReader::remaining);
    a.mem.copy_from_slice(&h.mem);
    a.load(0o7756, &RIM_LOW_SPEED);
    for (cpu, sr) in [(&mut a, 0o7777), (&mut h, 0o3777)] {
        cpu.halted = false;
        cpu.sr = sr;
        cpu.pc = 0o7777;
        cpu.ac = 0;
    }
    low.with_bus(|tty, bus| {
        tty.load_reader_tape(program.clone(), bus);
        tty.set_reader_on(true, bus);
    });
    high.initialize();
    high.with_bus(|r, bus| r.load_tape(program.clone(), bus));
    run(&mut a, &mut low, 200 * SECOND);
    run(&mut h, &mut high, 100 * SECOND);
    assert_eq!((a.pc, a.ac, h.pc, h.ac), (0o7701, 0, 0o7701, 0));
    assert!(
        a.mem[..0o7600] == h.mem[..0o7600],
        "same memory image below the loaders"
    );
    // The low-speed load runs at 10 frames/s; the high-speed one at 300 frames/s.
    let frames = low.device().reader_position() as Nanos;
    assert_eq!(frames, high.device().position() as Nanos);
    assert!(low.now() >= frames * SECOND / 10);
    assert!(high.now() < 10 * SECOND);
}
