//! The PDP-8/I front panel: the keys START, LOAD ADD, DEP, EXAM, CONT, STOP, SING STEP and
//! SING INST, and the lights a panel UI shows.
//!
//! Behaviour follows the 8/L console logic written from DEC schematics and the PiDP-8/I
//! (`pdp8-hardware.md` §7): LOAD ADD sets PC from the switches; DEP stores the switches at PC
//! and advances PC; EXAM shows the word at PC in MB and advances PC; START clears AC, L and
//! the interrupt system, initializes the I/O bus and runs; CONT runs with nothing cleared.
//! The keys are methods on [`Machine`]; a host that "holds down" CONT calls [`Machine::run`].

use crate::cpu::{Memory, WORD_MASK, direct_address};
use crate::machine::Machine;
use crate::model::MajorState;

/// What the panel lights show.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Lights {
    /// Program counter.
    pub pc: u16,
    /// Memory address.
    pub ma: u16,
    /// Memory buffer.
    pub mb: u16,
    /// Accumulator.
    pub ac: u16,
    /// Link.
    pub link: bool,
    /// Multiplier-quotient.
    pub mq: u16,
    /// Instruction register: the opcode (top 3 bits) of the last instruction.
    pub ir: u16,
    /// The major-state lamp (FETCH, DEFER, EXECUTE): after a whole instruction, its last
    /// cycle's state, as the 8/I shows when it stops; after SING STEP, the next cycle's.
    pub state: MajorState,
    /// Interrupt enable.
    pub ion: bool,
    /// RUN.
    pub run: bool,
}

impl Machine {
    /// LOAD ADD: sets the switch register to `sr` and loads it into PC (and MA).
    pub fn load_address(&mut self, sr: u16) {
        self.set_switches(sr);
        self.cpu.pc = sr & WORD_MASK;
        self.cycle.ma = self.cpu.pc;
    }

    /// DEP: memory\[PC\] := SR (through MB), then PC := PC + 1.
    pub fn deposit(&mut self) {
        let pc = self.cpu.pc & WORD_MASK;
        let sr = self.cpu.sr & WORD_MASK;
        self.memory.write(pc, sr);
        self.cycle.ma = pc;
        self.cycle.mb = sr;
        self.cpu.pc = (pc + 1) & WORD_MASK;
    }

    /// EXAM: MB := memory\[PC\], then PC := PC + 1; returns the word shown.
    pub fn examine(&mut self) -> u16 {
        let pc = self.cpu.pc & WORD_MASK;
        let word = self.memory.read(pc);
        self.cycle.ma = pc;
        self.cycle.mb = word;
        self.cpu.pc = (pc + 1) & WORD_MASK;
        word
    }

    /// START: clears AC, L, the interrupt enable and its delay, issues the I/O bus initialize
    /// pulse (drops requests, cancels device events, initializes each device), abandons a
    /// half-stepped instruction, and sets RUN. The caller then calls [`Machine::run`].
    pub fn start(&mut self) {
        self.cpu.ac = 0;
        self.cpu.link = false;
        self.cpu.ion = false;
        self.cpu.ion_delay = false;
        self.cycle.next = MajorState::Fetch;
        self.cycle.lamp = MajorState::Fetch;
        self.initialize_io();
        self.cpu.run = true;
    }

    /// CONT: sets RUN with nothing cleared (after a HLT the PC already points past it).
    pub fn cont(&mut self) {
        self.cpu.run = true;
    }

    /// STOP: clears RUN. [`Machine::run`] always returns at an instruction boundary, so the
    /// machine stops there.
    pub fn stop(&mut self) {
        self.cpu.run = false;
    }

    /// SING INST + CONT: runs exactly one instruction (after delivering due events and taking
    /// a pending interrupt, which then counts as the step), whatever RUN says, and leaves RUN
    /// clear. Finishes a half-stepped instruction instead, if there is one.
    pub fn single_instruction(&mut self) {
        if self.cycle.mid_instruction() {
            while self.cycle.mid_instruction() {
                self.step_cycle();
            }
        } else {
            self.io.deliver_due(self.now);
            if self.interrupt_takeable() {
                self.step_cycle();
            } else {
                self.step_instruction();
            }
        }
        self.cpu.run = false;
    }

    /// SING STEP + CONT: runs one memory cycle (FETCH, DEFER, EXECUTE or the interrupt
    /// cycle), whatever RUN says, and leaves RUN clear.
    pub fn single_step(&mut self) {
        self.step_cycle();
        self.cpu.run = false;
    }

    /// The panel lights.
    pub fn lights(&self) -> Lights {
        Lights {
            pc: self.cpu.pc,
            ma: self.cycle.ma,
            mb: self.cycle.mb,
            ac: self.cpu.ac,
            link: self.cpu.link,
            mq: self.cpu.mq,
            ir: self.cycle.ir & 0o7000,
            state: self.cycle.lamp,
            ion: self.cpu.ion,
            run: self.cpu.run,
        }
    }
}

/// MA, MB and the major-state lamp once the instruction `ir`, fetched from `pc`, has run to its
/// end (STOP, SING INST, a monitor `STEP`): the last memory cycle's, as the gate-level 8/I shows
/// them when it stops at TP3 of that cycle (docs/machine.md, "The lamps after a stop"). `ea` is
/// the effective address computed before the instruction ran (auto-index included).
pub(crate) fn lamps_after(
    ir: u16,
    pc: u16,
    ea: Option<u16>,
    memory: &Memory,
) -> (u16, u16, MajorState) {
    match (ir >> 9, ea) {
        // AND, TAD, ISZ, DCA, JMS end in EXECUTE: the operand's address and the word there as
        // the cycle left it (ISZ's incremented word, DCA's AC, JMS's return address).
        (0..=4, Some(ea)) => (ea, memory.read(ea), MajorState::Execute),
        // JMP I ends in DEFER: the pointer's address and the pointer (after auto-indexing).
        (5, Some(_)) if ir & 0o400 != 0 => {
            let pointer = direct_address(ir, pc);
            (pointer, memory.read(pointer), MajorState::Defer)
        }
        // A direct JMP, an IOT and an operate instruction are one fetch cycle.
        _ => (pc & WORD_MASK, ir, MajorState::Fetch),
    }
}
