//! DEC's MAINDEC diagnostics run on the emulated processor.
//!
//! The tapes are DEC's and stay outside the repository: set `PDP8_MAINDEC_DIR` to the folder
//! holding them (by default `../shared/maindec` from the project root is tried). When the
//! folder is absent each test says so on stderr and does nothing.
//!
//! The BIN reader and the console stub here are minimal test fixtures (the project's own tape
//! reader and KL8/I live elsewhere); they only need to load DEC's tapes and catch output.
#![allow(clippy::print_stderr)]

use std::path::PathBuf;

use pdp8::device::{Bus, Device, IotResult, Pulses};
use pdp8::machine::{DeviceHandle, Machine, MachineOptions, RunLimit, StopReason};
use pdp8::model::Model;
use pdp8::time::{MICROSECOND, Nanos};

fn tape(name: &str) -> Option<Vec<u8>> {
    let dir = std::env::var_os("PDP8_MAINDEC_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/maindec")
        });
    let path = dir.join(name);
    match std::fs::read(&path) {
        Ok(bytes) => Some(bytes),
        Err(e) => {
            eprintln!(
                "SKIPPED: {} not readable ({e}); set PDP8_MAINDEC_DIR to the MAINDEC folder",
                path.display()
            );
            None
        }
    }
}

/// Loads a BIN tape (first section): leader, origins, data, checksum before the trailer.
fn load_bin(m: &mut Machine, bytes: &[u8]) {
    let mut i = bytes
        .iter()
        .position(|&b| b != 0o200)
        .expect("tape has data");
    let mut origin = 0u16;
    let mut sum = 0u16;
    let mut words: Vec<(bool, u16, u16)> = Vec::new();
    loop {
        let b = bytes[i];
        if b == 0o200 {
            break;
        }
        if b == 0o377 {
            i += 1;
            while bytes[i] != 0o377 {
                i += 1;
            }
            i += 1;
            continue;
        }
        if b & 0o300 == 0o300 {
            i += 1; // field setting: field 0 only here
            continue;
        }
        let b2 = bytes[i + 1];
        let word = (u16::from(b & 0o77) << 6) | u16::from(b2 & 0o77);
        words.push((b & 0o100 != 0, word, u16::from(b) + u16::from(b2)));
        i += 2;
    }
    let (_, checksum, _) = words.pop().expect("a checksum word");
    for (is_origin, word, frames) in words {
        sum = sum.wrapping_add(frames);
        if is_origin {
            origin = word;
        } else {
            m.write(origin, word);
            origin = (origin + 1) & 0o7777;
        }
    }
    assert_eq!(sum & 0o7777, checksum, "BIN checksum");
}

/// A console teletype stub on 03/04: keyboard never ready; the printer takes `PRINT_TIME`
/// per character. IOP1 skips on the flag, IOP2 clears it, IOP4 prints AC. 6040 (8/E TFL)
/// sets the flag. With `kl8e`, 6035 (KIE) takes the interrupt enable from AC bit 11, as the
/// 8/E's KL8E does (the 8/I console has no enable: its flags always request).
#[derive(Default)]
struct Console {
    out: Vec<u8>,
    flag: bool,
    kl8e: bool,
    interrupts_disabled: bool,
}

const PRINT_TIME: Nanos = 100 * MICROSECOND;

impl Device for Console {
    fn name(&self) -> &'static str {
        "console stub"
    }
    fn device_codes(&self) -> &[u8] {
        &[0o03, 0o04]
    }
    fn iot(&mut self, code: u8, p: Pulses, ac: u16, bus: &mut Bus<'_>) -> IotResult {
        let mut r = IotResult::unchanged(ac);
        if code == 0o03 {
            if self.kl8e && p.0 == 5 {
                self.interrupts_disabled = ac & 1 == 0;
                bus.set_interrupt_request(self.flag && !self.interrupts_disabled);
                return r;
            }
            if p.iop2() {
                r.ac = 0;
            }
            return r;
        }
        if p.0 == 0 {
            self.flag = true;
        }
        if p.iop1() && self.flag {
            r.skip = true;
        }
        if p.iop2() {
            self.flag = false;
        }
        if p.iop4() {
            self.out.push((ac & 0o177) as u8);
            bus.schedule_in(PRINT_TIME, 0);
        }
        bus.set_interrupt_request(self.flag && !self.interrupts_disabled);
        r
    }
    fn event(&mut self, _: u32, bus: &mut Bus<'_>) {
        self.flag = true;
        bus.set_interrupt_request(!self.interrupts_disabled);
    }
    fn initialize(&mut self, _: &mut Bus<'_>) {
        self.flag = false;
        self.interrupts_disabled = false;
    }
}

fn machine(model: Model, eae: bool, bytes: &[u8]) -> (Machine, DeviceHandle<Console>) {
    let mut m = Machine::with_options(MachineOptions { model, eae });
    let h = m
        .add_device(Console {
            kl8e: model == Model::Pdp8E,
            ..Console::default()
        })
        .unwrap();
    load_bin(&mut m, bytes);
    (m, h)
}

/// Runs until the console output contains `pattern`, failing on any halt or after
/// `max` instructions.
fn run_until_output(m: &mut Machine, h: DeviceHandle<Console>, pattern: &[u8], max: u64) {
    let start = m.instructions();
    loop {
        let out = &m.device(h).out;
        if out.windows(pattern.len()).any(|w| w == pattern) {
            return;
        }
        let r = m.run(RunLimit::instructions(100_000));
        let pc = m.cpu().pc;
        assert_ne!(
            r,
            StopReason::Halted,
            "halted at PC {pc:04o}, AC {:04o}, output {:?}",
            m.cpu().ac,
            String::from_utf8_lossy(&m.device(h).out)
        );
        assert!(
            m.instructions() - start < max,
            "no {pattern:?} after {max} instructions; output {:?}",
            String::from_utf8_lossy(&m.device(h).out)
        );
    }
}

#[test]
fn d01c_instruction_test_1() {
    let Some(t) = tape("maindec-8i-d01c-pb.bin") else {
        return;
    };
    let (mut m, h) = machine(Model::Pdp8I, false, &t);
    m.load_address(0o144);
    m.set_switches(0o7777);
    m.start();
    assert_eq!(m.run(RunLimit::instructions(1_000)), StopReason::Halted);
    assert_eq!((m.cpu().pc, m.cpu().ac, m.instructions()), (0o147, 0, 3));
    m.cont();
    run_until_output(&mut m, h, &[0o007], 5_000_000);
}

#[test]
fn d02b_instruction_test_2() {
    let Some(t) = tape("maindec-8i-d02b-pb.bin") else {
        return;
    };
    let (mut m, h) = machine(Model::Pdp8I, false, &t);
    m.load_address(0o201);
    m.set_switches(0o7777);
    m.start();
    run_until_output(&mut m, h, &[0o007], 5_000_000);
}

#[test]
fn d02b_random_tad_and_rotates() {
    let Some(t) = tape("maindec-08-d02b-pb.bin") else {
        return;
    };
    let (mut m, h) = machine(Model::Pdp8I, false, &t);
    m.load_address(0o200);
    m.set_switches(0o5400);
    m.start();
    run_until_output(&mut m, h, b"2B", 50_000_000);
    let out = String::from_utf8_lossy(&m.device(h).out).into_owned();
    assert!(out.contains("ADD OK") && out.contains("ROT"), "{out:?}");
}

#[test]
fn d04b_random_jmp() {
    let Some(t) = tape("maindec-08-d04b-pb.bin") else {
        return;
    };
    let (mut m, h) = machine(Model::Pdp8I, false, &t);
    m.load_address(0o200);
    m.set_switches(0o4000);
    m.start();
    run_until_output(&mut m, h, b"04", 50_000_000);
}

#[test]
fn d05b_random_jmp_jms() {
    let Some(t) = tape("maindec-08-d05b-pt.bin") else {
        return;
    };
    let (mut m, h) = machine(Model::Pdp8I, false, &t);
    m.load_address(0o200);
    m.set_switches(0o4000);
    m.start();
    run_until_output(&mut m, h, b"05", 50_000_000);
}

#[test]
fn d07b_random_isz() {
    let Some(t) = tape("maindec-08-d07b-pb.bin") else {
        return;
    };
    let (mut m, h) = machine(Model::Pdp8I, false, &t);
    m.load_address(0o037);
    m.set_switches(0o4000);
    m.start();
    run_until_output(&mut m, h, b"07", 50_000_000);
}

#[test]
fn d0aa_instruction_test_3a_needs_the_eae() {
    let Some(t) = tape("maindec-8i-d0aa-pb.bin") else {
        return;
    };
    // Without the EAE it halts at once at 5410.
    let (mut m, _) = machine(Model::Pdp8I, false, &t);
    m.load_address(0o200);
    m.set_switches(0o5000);
    m.start();
    assert_eq!(m.run(RunLimit::instructions(100_000)), StopReason::Halted);
    assert_eq!(m.cpu().pc, 0o5411);
    // With it, a pass types CR LF 3A.
    let (mut m, h) = machine(Model::Pdp8I, true, &t);
    m.load_address(0o200);
    m.set_switches(0o5000);
    m.start();
    run_until_output(&mut m, h, b"3A", 100_000_000);
    // SIMH (an 8/E in mode A) needs 12,739,302 instructions to the first pass marker; we
    // check the instruction stream is the same length within the 100,000-instruction polling
    // granularity.
    let first = m.instructions();
    assert!((12_700_000..12_900_000).contains(&first), "{first}");
}

/// The 8/E tapes: SIMH's pass criterion (a HLT patched in, then the halt address).
fn run_8e(name: &str, sr: u16, patch: Option<u16>, first_halt: Option<u16>, halt_pc: u16) {
    let Some(t) = tape(name) else { return };
    let (mut m, _) = machine(Model::Pdp8E, false, &t);
    if let Some(p) = patch {
        m.write(p, 0o7402);
    }
    m.load_address(0o200);
    m.set_switches(sr);
    m.start();
    if let Some(pc) = first_halt {
        assert_eq!(m.run(RunLimit::instructions(1_000_000)), StopReason::Halted);
        assert_eq!((m.cpu().pc, m.cpu().ac), (pc, 0));
        m.cont();
    }
    let r = m.run(RunLimit::instructions(2_000_000_000));
    assert_eq!(r, StopReason::Halted);
    assert_eq!(m.cpu().pc, halt_pc, "halt PC {:04o}", m.cpu().pc);
}

#[test]
fn pdp8e_d0ab_instruction_test_1() {
    run_8e(
        "maindec-8e-d0ab-pb.bin",
        0o7777,
        Some(0o5276),
        Some(0o147),
        0o5277,
    );
}

#[test]
fn pdp8e_d0bb_instruction_test_2() {
    run_8e("maindec-8e-d0bb-pb.bin", 0, Some(0o3740), None, 0o3741);
}

#[test]
fn pdp8e_d0db_random_and() {
    run_8e("maindec-8e-d0db-pb.bin", 0o2400, None, None, 0o355);
}

#[test]
fn pdp8e_d0eb_random_tad() {
    run_8e("maindec-8e-d0eb-pb.bin", 0o400, Some(0o6743), None, 0o6744);
}

#[test]
fn pdp8e_d0gc_random_dca() {
    run_8e("maindec-8e-d0gc-pb.bin", 0, Some(0o404), None, 0o405);
}

// D0CC (the adder test) is not run: it checks memory fields 1-7 with CDF (62n1) and halts
// at 4662 on a 4K machine without the memory extension.
