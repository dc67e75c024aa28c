//! The front-panel lamps after a stop, against the gate-level PDP-8/I.
//!
//! `tests/gate/stop.json` holds short programs that the gate-level model of the 8/I (DEC's
//! schematics in Verilog, driven by `tools/gate/driver.cpp`) ran until a HLT or until the STOP
//! key, with what its lamps showed then: PC, L, AC, MA, MB, the instruction-register lamp and
//! the major-state lamp. The 8/I stops at TP3 of an instruction's last memory cycle, so MA and
//! MB show that cycle (an ISZ's operand address and incremented word, a JMP I's pointer), not
//! the next fetch.
//!
//! Each STOP case is replayed the way the console stops a running program: the fast loop runs
//! up to the instruction in progress when the key went down, and STOP finishes that one by the
//! slow path (`Machine::single_instruction`). The instruction in progress is found by counting
//! memory cycles: the model reports how many it started, and the stop lands at the end of the
//! instruction during which the last of them ran.

use pdp8::machine::{Machine, RunLimit, StopReason};
use pdp8::model::{MajorState, Model};
use serde::Deserialize;

/// The recording file.
#[derive(Debug, Deserialize)]
struct Recording {
    cases: Vec<Case>,
}

/// One program and what the gate model's lamps showed when it stopped.
#[derive(Debug, Deserialize)]
struct Case {
    id: String,
    start: String,
    sr: String,
    /// Ticks after START at which STOP was pressed; none: the program ends by a HLT.
    stop_tick: Option<u64>,
    /// Runs of words: the address, then the words from there.
    image: Vec<Vec<String>>,
    gate: Lamps,
}

/// The lamps.
#[derive(Debug, Deserialize)]
struct Lamps {
    pc: String,
    l: u8,
    ac: String,
    ma: String,
    mb: String,
    /// Memory cycles started, the last one included.
    cycles: u64,
    ir_lamp: String,
    state_lamp: String,
}

fn octal(s: &str) -> u16 {
    u16::from_str_radix(s, 8).unwrap_or_else(|_| panic!("not octal: {s}"))
}

fn load(case: &Case) -> Machine {
    let mut m = Machine::new(Model::Pdp8I);
    for run in &case.image {
        let at = octal(&run[0]);
        for (i, w) in run[1..].iter().enumerate() {
            m.write(at + i as u16, octal(w));
        }
    }
    m.load_address(octal(&case.start));
    m.set_switches(octal(&case.sr));
    m.start();
    m
}

/// Memory cycles the instruction `ir` takes: one for an operate, an IOT or a direct JMP, one
/// more for each of a defer and an execute cycle.
fn cycles_of(ir: u16) -> u64 {
    let op = ir >> 9;
    let indirect = u64::from(ir & 0o400 != 0);
    match op {
        6 | 7 => 1,
        5 => 1 + indirect,
        _ => 2 + indirect,
    }
}

const IR_NAMES: [&str; 8] = ["AND", "TAD", "ISZ", "DCA", "JMS", "JMP", "IOT", "OPR"];

fn state_letter(s: MajorState) -> &'static str {
    match s {
        MajorState::Fetch => "F",
        MajorState::Defer => "D",
        MajorState::Execute => "E",
        MajorState::Interrupt => "I",
    }
}

/// Whether the group-2 HLT `ir` skips on the AC and link as they stand at the halt (none of
/// the recorded HLTs changes AC or L before its skip test).
fn group2_skip_holds(ir: u16, ac: u16, link: bool) -> bool {
    let sma = ir & 0o100 != 0 && ac & 0o4000 != 0;
    let sza = ir & 0o040 != 0 && ac == 0;
    let snl = ir & 0o020 != 0 && link;
    let any = sma || sza || snl;
    if ir & 0o010 != 0 { !any } else { any }
}

#[test]
fn the_lamps_after_a_stop_match_the_gate_model() {
    let text = include_str!("gate/stop.json");
    let recording: Recording = serde_json::from_str(text).expect("tests/gate/stop.json parses");
    assert!(recording.cases.len() >= 15);
    let mut checked_stops = 0;
    for case in &recording.cases {
        let g = &case.gate;
        let mut m = load(case);
        if case.stop_tick.is_some() {
            // Count the instructions up to the one in progress at the model's last cycle.
            let mut probe = load(case);
            let (mut cycles, mut n) = (0, 0u64);
            while cycles < g.cycles {
                let pc = probe.cpu().pc;
                cycles += cycles_of(probe.read(pc));
                probe.single_instruction();
                n += 1;
            }
            assert_eq!(
                cycles, g.cycles,
                "{}: the stop is not at an instruction's end",
                case.id
            );
            assert_eq!(
                m.run(RunLimit::instructions(n - 1)),
                StopReason::InstructionLimit,
                "{}",
                case.id
            );
            m.single_instruction();
            checked_stops += 1;
        } else {
            assert_eq!(m.run(RunLimit::none()), StopReason::Halted, "{}", case.id);
        }
        let l = m.lights();
        let mut expected_pc = octal(&g.pc);
        let hlt = m.read(octal(&g.ma));
        if case.stop_tick.is_none() && group2_skip_holds(hlt, l.ac, l.link) {
            // docs/machine.md, gate-model table row 7: our PC is past the skipped word.
            expected_pc += 1;
        }
        assert_eq!(
            (l.pc, l.link, l.ac, l.ma, l.mb),
            (
                expected_pc,
                g.l == 1,
                octal(&g.ac),
                octal(&g.ma),
                octal(&g.mb)
            ),
            "{}: PC L AC MA MB",
            case.id
        );
        assert_eq!(
            (IR_NAMES[usize::from(l.ir >> 9)], state_letter(l.state)),
            (g.ir_lamp.as_str(), g.state_lamp.as_str()),
            "{}: IR and major-state lamps",
            case.id
        );
        assert!(!l.run, "{}", case.id);
    }
    assert!(checked_stops >= 12);
}
