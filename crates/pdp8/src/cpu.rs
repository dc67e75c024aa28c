//! The processor: registers, memory, and the PDP-8/I instruction set.
//!
//! Two engines run the same instruction set:
//! - `Cpu::execute`, one whole instruction at a time, used by the machine's hot loop;
//! - `Cpu::cycle`, one memory cycle (major state) at a time, used by the front panel's
//!   SING STEP key. It follows the FETCH → DEFER → EXECUTE sequence of the hardware and must
//!   end every instruction in the same state and at the same time as `Cpu::execute` (a
//!   proptest checks this).
//!
//! Both are crate-internal: the machine calls them. IOTs are not handled here: both engines
//! hand the instruction back and the machine dispatches it to device 00 (the interrupt
//! system) or to a device.

mod eae;

use crate::model::{MajorState, Model, Timing};
use crate::time::Nanos;

/// The 12-bit word mask.
pub const WORD_MASK: u16 = 0o7777;
/// Words in one memory field. Only field 0 is fitted; a memory extension would add fields of
/// this size and put the field number above the 12 address bits.
pub const FIELD_WORDS: usize = 4096;

/// Entries in the array behind [`Memory`]: one for every `u16`, although only the first
/// [`FIELD_WORDS`] are memory (the rest stay as made, [`WRAP`] and then 0; nothing writes
/// there).
///
/// Why: the hot loop indexes memory with PC, an effective address or a pointer read from
/// memory, each within 12 bits by the machine's invariants, but the compiler cannot prove it
/// of a value carried round the loop, so with a 4096-word array every access needed a mask (or
/// a bounds check). A mask on the fetch address is one more cycle on the path from a jump's
/// instruction word to the next fetch, the path that bounds a loop's speed. With an entry for
/// every `u16` any such index is in bounds as it stands. The 120 KB beyond the field are never
/// touched, so they cost address space, not cache.
pub(crate) const CORE_SLOTS: usize = 1 << 16;

/// The array the engines run on: memory and its unused tail (see [`CORE_SLOTS`]).
pub(crate) type Core = [u16; CORE_SLOTS];

/// The word the core array holds just past the field, at [`FIELD_WORDS`]: not a PDP-8 word
/// (bit 12 is set), and one that [`Regs::step`] decodes as "PC has run off the end of
/// memory" (as an IOT of device 00, the rare arm it shares).
///
/// Why: the hot loop steps PC by a plain `+ 1`, without the mask to 12 bits that the wrap from
/// 7777 to 0000 needs; that mask was one host instruction on the path of every instruction.
/// Only an instruction at 7777 that does not jump or skip leaves PC at 10000, where the fetch
/// then finds this word, and the step sets PC to 0000 and asks for the fetch again
/// ([`Flow::Wrap`]), which takes no time and counts no instruction. Everything that keeps PC
/// outside the hot loop masks it (see [`Regs`]).
pub(crate) const WRAP: u16 = 0o16000;

/// A cleared core array, made on the heap (as an array value it would pass through the stack),
/// with [`WRAP`] just past the field.
pub(crate) fn new_core() -> Box<Core> {
    let mut words: Box<[u16]> = vec![0; CORE_SLOTS].into_boxed_slice();
    words[FIELD_WORDS] = WRAP;
    words
        .try_into()
        .expect("a boxed slice of CORE_SLOTS words is a Core")
}

/// Core memory: one 4K field.
///
/// Addresses are always masked to 12 bits, so no access can fall outside the field.
#[derive(Clone)]
pub struct Memory {
    words: Box<Core>,
}

impl PartialEq for Memory {
    fn eq(&self, other: &Self) -> bool {
        self.words() == other.words()
    }
}

impl Eq for Memory {}

impl std::fmt::Debug for Memory {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let used = self.words().iter().filter(|&&w| w != 0).count();
        write!(f, "Memory {{ 4K words, {used} non-zero }}")
    }
}

impl Default for Memory {
    fn default() -> Self {
        Self::new()
    }
}

impl Memory {
    /// Cleared memory (real core keeps its contents over power-off; a fresh emulator starts at 0).
    pub fn new() -> Self {
        Self { words: new_core() }
    }

    /// The word at `address` (masked to 12 bits).
    #[inline]
    pub fn read(&self, address: u16) -> u16 {
        self.words[usize::from(address & WORD_MASK)]
    }

    /// Stores `word` (masked to 12 bits) at `address` (masked to 12 bits).
    #[inline]
    pub fn write(&mut self, address: u16, word: u16) {
        self.words[usize::from(address & WORD_MASK)] = word & WORD_MASK;
    }

    /// All 4096 words of field 0.
    pub fn words(&self) -> &[u16; FIELD_WORDS] {
        self.words
            .first_chunk()
            .expect("the core array holds the field")
    }

    /// The whole core array, writable, for the engines. Callers must keep every word within
    /// 12 bits and write nothing past the field (every index they use is masked to 12 bits or
    /// built from such values).
    pub(crate) fn words_mut(&mut self) -> &mut Core {
        &mut self.words
    }
}

/// Which optional instruction-set features the processor has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Features {
    /// The processor model.
    pub model: Model,
    /// The MQ register with MQA/MQL (8/E always; 8/I only with the KE8/I EAE).
    pub mq: bool,
    /// The EAE arithmetic (SCA, SCL, MUY, DVI, NMI, SHL, ASR, LSR).
    pub eae: bool,
}

impl Features {
    /// The features of `model`, with or without the EAE option.
    pub fn new(model: Model, eae: bool) -> Self {
        Self {
            model,
            mq: eae || model.has_builtin_mq(),
            eae,
        }
    }
}

/// What an instruction (or a cycle) leaves for the machine to do.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Flow {
    /// Nothing: go on with the next instruction (or cycle).
    Next,
    /// An IOT with this instruction word: the machine must dispatch it. Its time has already
    /// been counted.
    Iot(u16),
    /// Only from [`Regs`]: an IOT known to be a device's (code 01-77, not the processor's
    /// device 00), time counted; [`Cpu::finish`] hands it on as [`Flow::Iot`]. Its own variant
    /// because the dispatch already knows it for 6200-7777 (and tests it once for 6000-6177):
    /// the hot loop then calls the device without testing the code again (two host
    /// instructions per IOT).
    DeviceIot(u16),
    /// The instruction was a HLT (the RUN flip-flop is cleared at its end).
    Halt,
    /// A HLT whose group-2 skip held, so PC is two past it (the panel's MA needs the HLT's
    /// address). A variant of its own, not a flag on `Halt`: a payload there cost the hot loop
    /// 1–3.5 host instructions per emulated instruction (cachegrind), on loops with no HLT.
    HaltSkipped,
    /// Only from [`Regs`]: a group-3 (MQ/EAE) instruction with this word, which needs the
    /// whole register set; its time has not been counted. [`Cpu::finish`] runs it.
    Group3(u16),
    /// Only from [`Regs::step`], only when PC was 10000 (an instruction at 7777 ran on past
    /// the end of memory, see [`WRAP`]): PC is now 0000 and nothing ran, no time passed; the
    /// caller takes back the instruction it counted and steps again.
    Wrap,
    /// Only from [`Regs`]: a JMP to its own address or below (the end of a loop iteration,
    /// where the machine's idle fast-forward may probe the loop). Otherwise as `Next`.
    JumpBack,
}

/// The processor registers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Cpu {
    /// Accumulator (12 bits).
    pub ac: u16,
    /// Link.
    pub link: bool,
    /// Program counter (12 bits).
    pub pc: u16,
    /// Multiplier-quotient register (12 bits; only meaningful with an MQ).
    pub mq: u16,
    /// EAE step counter (5 bits).
    pub sc: u8,
    /// The front-panel switch register (12 bits).
    pub sr: u16,
    /// The RUN flip-flop: false after HLT, STOP or at power-on.
    pub run: bool,
    /// The interrupt enable.
    pub ion: bool,
    /// ION was just executed: interrupts wait until the next instruction has run.
    pub ion_delay: bool,
}

/// The progress of an instruction being run one memory cycle at a time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CycleState {
    /// The next major state. [`MajorState::Fetch`] means "at an instruction boundary".
    pub next: MajorState,
    /// The instruction register.
    pub ir: u16,
    /// The memory address register as of the last cycle.
    pub ma: u16,
    /// The memory buffer register as of the last cycle.
    pub mb: u16,
    /// The major-state lamp: the state of the cycle MA and MB show. After a whole instruction
    /// this is its last cycle's (the 8/I stops at TP3 of that cycle, before the major-state
    /// flip-flops change at TP4); after SING STEP it is the next cycle's, as before.
    pub lamp: MajorState,
}

impl Default for CycleState {
    fn default() -> Self {
        Self {
            next: MajorState::Fetch,
            ir: 0,
            ma: 0,
            mb: 0,
            lamp: MajorState::Fetch,
        }
    }
}

impl CycleState {
    /// Whether an instruction is partly done (the next cycle is not a fetch).
    pub fn mid_instruction(&self) -> bool {
        self.next != MajorState::Fetch
    }
}

/// Whether `address` is one of the auto-index registers 0010–0017.
#[inline(always)]
pub fn is_autoindex(address: u16) -> bool {
    address & 0o7770 == 0o0010
}

/// The direct address of memory-reference instruction `ir` fetched from `pc`: page zero, or
/// the page of the instruction's own address when bit 4 (0200) is set.
#[inline(always)]
pub fn direct_address(ir: u16, pc: u16) -> u16 {
    let page = if ir & 0o200 != 0 { pc & 0o7600 } else { 0 };
    page | (ir & 0o177)
}

/// The effective address an instruction would use, without changing anything (for traces):
/// through the pointer for an indirect reference (already incremented if it auto-indexes).
/// `None` for IOT and OPR.
pub fn effective_address(ir: u16, pc: u16, memory: &Memory) -> Option<u16> {
    if ir >> 9 >= 6 {
        return None;
    }
    let direct = direct_address(ir, pc);
    if ir & 0o400 == 0 {
        return Some(direct);
    }
    let pointer = memory.read(direct);
    Some(if is_autoindex(direct) {
        (pointer + 1) & WORD_MASK
    } else {
        pointer
    })
}

impl Cpu {
    /// Masks every register to its width. The fields are public, so a host may have stored
    /// anything; the engines call this before running so that no value can overflow.
    #[inline]
    pub fn normalize(&mut self) {
        self.ac &= WORD_MASK;
        self.pc &= WORD_MASK;
        self.mq &= WORD_MASK;
        self.sr &= WORD_MASK;
        self.sc &= 0o37;
    }

    /// Runs the instruction at PC to its end: fetch, decode, address, execute, and adds its
    /// time to `now`. Interrupts and events are the machine's business.
    #[inline(always)]
    pub(crate) fn execute(
        &mut self,
        mem: &mut Core,
        t: &Timing,
        f: Features,
        now: &mut Nanos,
    ) -> Flow {
        let mut regs = Regs::of(self);
        let flow = regs.step(mem, t, f.model, self.sr, now);
        // `Regs::of` masks PC, so the fetch is from the field and never finds [`WRAP`] (a
        // second, inlined `step` for it was a copy of the whole decode that never ran).
        debug_assert_ne!(flow, Flow::Wrap);
        regs.store(self);
        self.finish(flow, mem, t, f, now)
    }

    /// Completes what [`Regs::step`] or [`Regs::operate`] hands back: a group-3 instruction
    /// runs here on the whole register set, and a HLT clears RUN.
    #[inline(always)]
    pub(crate) fn finish(
        &mut self,
        flow: Flow,
        mem: &mut Core,
        t: &Timing,
        f: Features,
        now: &mut Nanos,
    ) -> Flow {
        match flow {
            Flow::Group3(ir) => {
                self.group3(ir, mem, t, f, now);
                Flow::Next
            }
            Flow::Halt | Flow::HaltSkipped => {
                self.run = false;
                flow
            }
            Flow::JumpBack | Flow::Wrap => Flow::Next,
            Flow::DeviceIot(ir) => Flow::Iot(ir),
            other => other,
        }
    }

    /// An operate instruction (7xxx), one fetch cycle (group 3 with the EAE may take longer).
    /// `pc` is the address the instruction was fetched from.
    #[inline(always)]
    fn operate(
        &mut self,
        ir: u16,
        pc: u16,
        mem: &mut Core,
        t: &Timing,
        f: Features,
        now: &mut Nanos,
    ) -> Flow {
        let mut regs = Regs::of(self);
        let flow = regs.operate(ir, pc, t, f.model, self.sr, now);
        regs.store(self);
        self.finish(flow, mem, t, f, now)
    }

    /// Group 3 (MQ and EAE). Without an MQ only CLA acts (not checked against the gate-level
    /// model, which always has its KE8/I: we take the other bits as the option's absent logic).
    ///
    /// Order: CLA; then MQA/MQL/SCA together (MQA ORs the MQ as it was before this
    /// instruction, so MQA MQL swaps AC and MQ); then the EAE operation in bits 8–10.
    ///
    /// Out of line: it is rare, and the hot loop must not inline code that takes the
    /// registers' addresses (see [`Regs`]).
    #[inline(never)]
    pub(crate) fn group3(
        &mut self,
        ir: u16,
        mem: &mut Core,
        t: &Timing,
        f: Features,
        now: &mut Nanos,
    ) {
        *now += t.group3;
        if ir & 0o200 != 0 {
            self.ac = 0;
        }
        if !f.mq {
            return;
        }
        let old_mq = self.mq;
        if ir & 0o020 != 0 {
            self.mq = self.ac;
            self.ac = 0;
        }
        if ir & 0o100 != 0 {
            self.ac |= old_mq;
        }
        if f.eae {
            if ir & 0o040 != 0 {
                self.ac |= u16::from(self.sc);
            }
            eae::operate(self, ir, mem, t, now);
        }
    }

    /// Runs one memory cycle of the instruction in progress (or fetches a new one), following
    /// the hardware's major states. Returns what the machine must do and adds the cycle's time
    /// to `now`. Interrupt cycles are started by the machine (see [`Cpu::interrupt_cycle`]).
    pub(crate) fn cycle(
        &mut self,
        state: &mut CycleState,
        mem: &mut Core,
        t: &Timing,
        f: Features,
        now: &mut Nanos,
    ) -> Flow {
        match state.next {
            MajorState::Fetch | MajorState::Interrupt => {
                let pc = self.pc & WORD_MASK;
                let ir = mem[pc as usize];
                state.ma = pc;
                state.mb = ir;
                state.ir = ir;
                self.pc = (pc + 1) & WORD_MASK;
                let op = ir >> 9;
                if op >= 6 {
                    state.next = MajorState::Fetch;
                    if op == 6 {
                        *now += t.iot_time(ir);
                        return Flow::Iot(ir);
                    }
                    return self.operate(ir, pc, mem, t, f, now);
                }
                *now += t.fetch;
                let direct = direct_address(ir, pc);
                state.ma = direct;
                if ir & 0o400 != 0 {
                    state.next = MajorState::Defer;
                } else if op == 5 {
                    self.pc = direct;
                    state.next = MajorState::Fetch;
                } else {
                    state.next = MajorState::Execute;
                }
                Flow::Next
            }
            MajorState::Defer => {
                let auto = is_autoindex(state.ma);
                let mut pointer = mem[state.ma as usize];
                if auto {
                    pointer = (pointer + 1) & WORD_MASK;
                    mem[state.ma as usize] = pointer;
                }
                state.mb = pointer;
                *now += t.defer_time(true, auto);
                if state.ir >> 9 == 5 {
                    self.pc = pointer;
                    state.next = MajorState::Fetch;
                } else {
                    state.ma = pointer;
                    state.next = MajorState::Execute;
                }
                Flow::Next
            }
            MajorState::Execute => {
                *now += t.execute;
                let mut regs = Regs::of(self);
                regs.memory_execute(state.ir >> 9, usize::from(state.ma & WORD_MASK), mem);
                regs.store(self);
                state.mb = mem[state.ma as usize];
                state.next = MajorState::Fetch;
                Flow::Next
            }
        }
    }

    /// The interrupt cycle: the execute cycle of a `JMS 0`. PC goes to 0000, PC := 0001,
    /// interrupts off.
    pub(crate) fn interrupt_cycle(&mut self, mem: &mut Core, t: &Timing, now: &mut Nanos) {
        mem[0] = self.pc & WORD_MASK;
        self.pc = 1;
        self.ion = false;
        self.ion_delay = false;
        *now += t.interrupt;
    }
}

/// The top five bits of an instruction (opcode, indirect bit, page bit), as an enum of 32
/// values: a `match` on it is exhaustive without a default arm, so the compiler's jump table
/// needs no range test (on the masked integer it kept one, for a default it could not see
/// was dead). [`decode`] maps the bits to it; the two are the same number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
enum Decode {
    /// Instruction bits 0-4 = 00 (octal).
    D00,
    /// Instruction bits 0-4 = 01 (octal).
    D01,
    /// Instruction bits 0-4 = 02 (octal).
    D02,
    /// Instruction bits 0-4 = 03 (octal).
    D03,
    /// Instruction bits 0-4 = 04 (octal).
    D04,
    /// Instruction bits 0-4 = 05 (octal).
    D05,
    /// Instruction bits 0-4 = 06 (octal).
    D06,
    /// Instruction bits 0-4 = 07 (octal).
    D07,
    /// Instruction bits 0-4 = 10 (octal).
    D10,
    /// Instruction bits 0-4 = 11 (octal).
    D11,
    /// Instruction bits 0-4 = 12 (octal).
    D12,
    /// Instruction bits 0-4 = 13 (octal).
    D13,
    /// Instruction bits 0-4 = 14 (octal).
    D14,
    /// Instruction bits 0-4 = 15 (octal).
    D15,
    /// Instruction bits 0-4 = 16 (octal).
    D16,
    /// Instruction bits 0-4 = 17 (octal).
    D17,
    /// Instruction bits 0-4 = 20 (octal).
    D20,
    /// Instruction bits 0-4 = 21 (octal).
    D21,
    /// Instruction bits 0-4 = 22 (octal).
    D22,
    /// Instruction bits 0-4 = 23 (octal).
    D23,
    /// Instruction bits 0-4 = 24 (octal).
    D24,
    /// Instruction bits 0-4 = 25 (octal).
    D25,
    /// Instruction bits 0-4 = 26 (octal).
    D26,
    /// Instruction bits 0-4 = 27 (octal).
    D27,
    /// Instruction bits 0-4 = 30 (octal).
    D30,
    /// Instruction bits 0-4 = 31 (octal).
    D31,
    /// Instruction bits 0-4 = 32 (octal).
    D32,
    /// Instruction bits 0-4 = 33 (octal).
    D33,
    /// Instruction bits 0-4 = 34 (octal).
    D34,
    /// Instruction bits 0-4 = 35 (octal).
    D35,
    /// Instruction bits 0-4 = 36 (octal).
    D36,
    /// Instruction bits 0-4 = 37 (octal).
    D37,
}

/// The [`Decode`] of instruction `ir`. A `match` of the number onto the variant of the same
/// number, which the compiler reduces to the number itself (a table of the variants cost a
/// load on the way to every dispatch).
#[inline(always)]
fn decode(ir: u16) -> Decode {
    match (ir >> 7) & 0o37 {
        0 => Decode::D00,
        1 => Decode::D01,
        2 => Decode::D02,
        3 => Decode::D03,
        4 => Decode::D04,
        5 => Decode::D05,
        6 => Decode::D06,
        7 => Decode::D07,
        8 => Decode::D10,
        9 => Decode::D11,
        10 => Decode::D12,
        11 => Decode::D13,
        12 => Decode::D14,
        13 => Decode::D15,
        14 => Decode::D16,
        15 => Decode::D17,
        16 => Decode::D20,
        17 => Decode::D21,
        18 => Decode::D22,
        19 => Decode::D23,
        20 => Decode::D24,
        21 => Decode::D25,
        22 => Decode::D26,
        23 => Decode::D27,
        24 => Decode::D30,
        25 => Decode::D31,
        26 => Decode::D32,
        27 => Decode::D33,
        28 => Decode::D34,
        29 => Decode::D35,
        30 => Decode::D36,
        _ => Decode::D37,
    }
}

/// The registers that all but the rare instructions use: AC, L and PC.
///
/// The hot loop holds these three in locals and leaves the rest of [`Cpu`] in memory. Keeping
/// the loop's state this small lets the compiler give each one a host register for the whole
/// loop; with all nine registers live it ran out and spilled PC and the clock to the stack,
/// which put a store and a reload on the path from one instruction to the next. For the same
/// reason nothing inlined into the loop may take the address of these locals or of the clock:
/// IOT, group 3 and HLT hand the instruction back ([`Flow`]) and are finished on the whole
/// [`Cpu`] by the caller.
///
/// The link and the accumulator are one 13-bit number, L'AC, as in the hardware's adder (the
/// link is the 13th bit, above AC's twelve): a TAD is then an add and a mask (the carry out
/// of AC lands in the link and complements it, which is exactly TAD's rule), a rotate works
/// on it as it stands, and the loop has one value fewer to keep in a host register. As two
/// values (a `u16` and a `bool`) the link needed a compare, a set and an exclusive-or at every
/// TAD, and the register allocator spilled it to the stack.
///
/// Invariant: L'AC within 13 bits, PC within 12 bits or exactly 10000 (after an instruction at
/// 7777 that neither jumped nor skipped: the fetch steps PC without a mask, see [`WRAP`]; a
/// skip, a JMS and [`Regs::store`] mask it), and every word of memory within 12 bits
/// (`Memory::write` masks, and so does every store below).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Regs {
    /// The link (bit 12, [`LINK`]) and the accumulator (bits 0-11).
    pub(crate) lac: u16,
    /// Program counter (12 bits).
    pub(crate) pc: u16,
}

/// The link's bit in [`Regs::lac`].
pub(crate) const LINK: u16 = 0o10000;
/// L'AC's 13 bits.
const LAC_MASK: u16 = 0o17777;

impl Regs {
    /// AC, L and PC of `cpu`.
    #[inline(always)]
    pub(crate) fn of(cpu: &Cpu) -> Self {
        Self {
            lac: (u16::from(cpu.link) << 12) | (cpu.ac & WORD_MASK),
            pc: cpu.pc & WORD_MASK,
        }
    }

    /// Puts AC, L and PC back into `cpu` (PC masked: see the invariant above).
    #[inline(always)]
    pub(crate) fn store(self, cpu: &mut Cpu) {
        cpu.ac = self.ac();
        cpu.link = self.lac & LINK != 0;
        cpu.pc = self.pc & WORD_MASK;
    }

    /// The accumulator.
    #[inline(always)]
    pub(crate) fn ac(self) -> u16 {
        self.lac & WORD_MASK
    }

    /// Sets the accumulator (12 bits), keeping the link.
    #[inline(always)]
    pub(crate) fn set_ac(&mut self, ac: u16) {
        self.lac = (self.lac & LINK) | (ac & WORD_MASK);
    }

    /// Runs the instruction at PC to its end and adds its time to `now`, except IOT (returned
    /// as [`Flow::Iot`], time counted), group 3 ([`Flow::Group3`], time not counted) and HLT
    /// ([`Flow::Halt`]: RUN is the caller's to clear). `sr` is the switch register, for OSR.
    ///
    /// The dispatch is one `match` on the top five bits of the instruction (the opcode, the
    /// indirect bit and the page bit), as the hardware's decoder sees them, so the compiler
    /// makes it one jump table of 32 arms and each memory-reference arm is specialised for its
    /// addressing mode ([`Regs::memory_reference`]). An earlier version dispatched on the
    /// opcode alone and tested the indirect and page bits inside a shared arm: those tests then
    /// took their outcome from every instruction of that opcode in the program (`TAD I 10`,
    /// `TAD I p`, `TAD x` all ran through one indirect-bit branch), the host's branch predictor
    /// missed them in mixed code, and an indirect reference cost about twice a direct one.
    #[inline(always)]
    pub(crate) fn step(
        &mut self,
        mem: &mut Core,
        t: &Timing,
        model: Model,
        sr: u16,
        now: &mut Nanos,
    ) -> Flow {
        // PC is within 12 bits (the invariant above), so it indexes the core array unmasked
        // (see [`CORE_SLOTS`]).
        let pc = self.pc;
        let ir = mem[usize::from(pc)];
        // No mask: PC 7777 steps to 10000, where the fetch finds [`WRAP`].
        self.pc = pc + 1;
        // Masked although every word is within 12 bits, and IOT and OPR split by their own
        // bits as the memory-reference instructions are (IOT by whether device 00 is among
        // its codes, OPR by group and CLA): so the compiler sees 32 cases with almost as many
        // different arms and makes one jump table, entered straight. With IOT and OPR as two
        // ranges it tested the range first and laid out IOT and OPR as the straight-line
        // path, a taken branch before every memory-reference instruction; and each OPR then
        // tested bit 3 for its group in one shared branch, the mispredicted kind described
        // above.
        match decode(ir) {
            Decode::D00 => self.memory_reference::<0, false, false>(ir, pc, mem, t, now),
            Decode::D01 => self.memory_reference::<0, false, true>(ir, pc, mem, t, now),
            Decode::D02 => self.memory_reference::<0, true, false>(ir, pc, mem, t, now),
            Decode::D03 => self.memory_reference::<0, true, true>(ir, pc, mem, t, now),
            Decode::D04 => self.memory_reference::<1, false, false>(ir, pc, mem, t, now),
            Decode::D05 => self.memory_reference::<1, false, true>(ir, pc, mem, t, now),
            Decode::D06 => self.memory_reference::<1, true, false>(ir, pc, mem, t, now),
            Decode::D07 => self.memory_reference::<1, true, true>(ir, pc, mem, t, now),
            Decode::D10 => self.memory_reference::<2, false, false>(ir, pc, mem, t, now),
            Decode::D11 => self.memory_reference::<2, false, true>(ir, pc, mem, t, now),
            Decode::D12 => self.memory_reference::<2, true, false>(ir, pc, mem, t, now),
            Decode::D13 => self.memory_reference::<2, true, true>(ir, pc, mem, t, now),
            Decode::D14 => self.memory_reference::<3, false, false>(ir, pc, mem, t, now),
            Decode::D15 => self.memory_reference::<3, false, true>(ir, pc, mem, t, now),
            Decode::D16 => self.memory_reference::<3, true, false>(ir, pc, mem, t, now),
            Decode::D17 => self.memory_reference::<3, true, true>(ir, pc, mem, t, now),
            Decode::D20 => self.memory_reference::<4, false, false>(ir, pc, mem, t, now),
            Decode::D21 => self.memory_reference::<4, false, true>(ir, pc, mem, t, now),
            Decode::D22 => self.memory_reference::<4, true, false>(ir, pc, mem, t, now),
            Decode::D23 => self.memory_reference::<4, true, true>(ir, pc, mem, t, now),
            Decode::D24 => self.memory_reference::<5, false, false>(ir, pc, mem, t, now),
            Decode::D25 => self.memory_reference::<5, false, true>(ir, pc, mem, t, now),
            Decode::D26 => self.memory_reference::<5, true, false>(ir, pc, mem, t, now),
            Decode::D27 => self.memory_reference::<5, true, true>(ir, pc, mem, t, now),
            // 6000-6177: devices 00-17, so possibly the processor's own IOTs (device 00).
            // And [`WRAP`], whose device bits are 00.
            Decode::D30 => {
                if ir & 0o770 != 0 {
                    *now += t.iot;
                    Flow::DeviceIot(ir)
                } else if ir > WORD_MASK {
                    self.pc = 0;
                    Flow::Wrap
                } else {
                    *now += t.iot_processor;
                    Flow::Iot(ir)
                }
            }
            // 6200-7777: devices 20-77.
            Decode::D31 | Decode::D32 | Decode::D33 => {
                *now += t.iot;
                Flow::DeviceIot(ir)
            }
            // Group 1 without and with CLA.
            Decode::D34 => {
                *now += t.fetch;
                self.group1_cla::<false>(ir, pc, model);
                Flow::Next
            }
            Decode::D35 => {
                *now += t.fetch;
                self.group1_cla::<true>(ir, pc, model);
                Flow::Next
            }
            // Group 2 (and group 3, bit 11) without and with CLA.
            Decode::D36 => self.group2_or_3::<false>(ir, t, sr, now),
            Decode::D37 => self.group2_or_3::<true>(ir, t, sr, now),
        }
    }

    /// One memory-reference instruction `ir` (opcode `OP`, 0–5) fetched from `pc`, with its
    /// addressing mode fixed at compile time: `INDIRECT` (bit 3) and `CURRENT_PAGE` (bit 4).
    /// Operand address (auto-indexing through 0010–0017), FETCH, DEFER and EXECUTE time, and the
    /// operation itself, as [`Cpu::cycle`] does them one cycle at a time.
    #[inline(always)]
    fn memory_reference<const OP: u16, const INDIRECT: bool, const CURRENT_PAGE: bool>(
        &mut self,
        ir: u16,
        pc: u16,
        mem: &mut Core,
        t: &Timing,
        now: &mut Nanos,
    ) -> Flow {
        let page = if CURRENT_PAGE { pc & 0o7600 } else { 0 };
        let direct = usize::from(page | (ir & 0o177));
        let (ea, time) = if INDIRECT {
            let slot = &mut mem[direct];
            // Only page 0 holds the auto-index registers; a current-page reference reaches
            // them only from an instruction in page 0.
            if is_autoindex(direct as u16) {
                *slot = (*slot + 1) & WORD_MASK;
                (usize::from(*slot), t.fetch + t.defer_autoindex)
            } else {
                // A word of memory: within 12 bits, so in the field.
                (usize::from(*slot), t.fetch + t.defer)
            }
        } else {
            (direct, t.fetch)
        };
        if OP == 5 {
            *now += time;
            self.pc = ea as u16;
            return if self.pc <= pc {
                Flow::JumpBack
            } else {
                Flow::Next
            };
        }
        *now += time + t.execute;
        self.memory_execute(OP, ea, mem);
        Flow::Next
    }

    /// The EXECUTE cycle of AND (0), TAD (1), ISZ (2), DCA (3) or JMS (4) on address `ea`
    /// (below 4096: every caller's is built from 12-bit values, so it is not masked again).
    #[inline(always)]
    pub(crate) fn memory_execute(&mut self, op: u16, ea: usize, mem: &mut Core) {
        match op {
            // The link is kept: AND with a word whose bit 12 is set.
            0 => self.lac &= mem[ea] | LINK,
            1 => self.tad(mem[ea]),
            2 => self.isz(&mut mem[ea]),
            3 => {
                mem[ea] = self.lac & WORD_MASK;
                self.lac &= LINK;
            }
            _ => self.jms(ea, mem),
        }
    }

    /// TAD: a carry out of bit 0 complements the link (it does not set it): in L'AC, the
    /// carry out of AC is a carry into the link's bit, and the one out of the link is dropped.
    #[inline(always)]
    fn tad(&mut self, operand: u16) {
        self.lac = (self.lac + operand) & LAC_MASK;
    }

    /// ISZ: increment the word, skip if it became 0.
    #[inline(always)]
    fn isz(&mut self, word: &mut u16) {
        let v = (*word + 1) & WORD_MASK;
        *word = v;
        if v == 0 {
            self.pc = skip(self.pc);
        }
    }

    /// JMS: the return address into `ea`, continue after it.
    #[inline(always)]
    fn jms(&mut self, ea: usize, mem: &mut Core) {
        // PC may be 10000 here (a JMS at 7777 returns to 0000), and may become 10000 (a
        // subroutine at 7777 goes on at 0000): left to the marker word, see [`WRAP`].
        mem[ea] = self.pc & WORD_MASK;
        self.pc = ea as u16 + 1;
    }

    /// An operate instruction (7xxx). Groups 1 and 2 take one fetch cycle, counted here;
    /// group 3 is handed back. `pc` is the address the instruction was fetched from.
    #[inline(always)]
    pub(crate) fn operate(
        &mut self,
        ir: u16,
        pc: u16,
        t: &Timing,
        model: Model,
        sr: u16,
        now: &mut Nanos,
    ) -> Flow {
        if ir & 0o400 == 0 {
            *now += t.fetch;
            self.group1(ir, pc, model);
            Flow::Next
        } else if ir & 1 == 0 {
            *now += t.fetch;
            self.group2(ir, sr)
        } else {
            Flow::Group3(ir)
        }
    }

    /// Group 1, in the order of its event times: CLA/CLL; CMA/CML; IAC; rotate.
    #[inline(always)]
    pub(crate) fn group1(&mut self, ir: u16, pc: u16, model: Model) {
        if ir & 0o200 != 0 {
            self.group1_cla::<true>(ir, pc, model);
        } else {
            self.group1_cla::<false>(ir, pc, model);
        }
    }

    /// [`Regs::group1`] with its CLA bit (`ir & 0o200`) known to be `CLA`.
    #[inline(always)]
    fn group1_cla<const CLA: bool>(&mut self, ir: u16, pc: u16, model: Model) {
        debug_assert_eq!(ir & 0o200 != 0, CLA);
        // CLA/CLL, then CMA/CML, as one AND and one exclusive-or (see [`GROUP1`]); then IAC,
        // as TAD of 1 (a carry out of AC complements the link).
        let masks = GROUP1[usize::from(ir & 0o377)];
        self.lac = (((self.lac & masks.keep) ^ masks.flip) + (ir & 0o001)) & LAC_MASK;
        if ir & 0o016 != 0 {
            self.rotate(ir, pc, model);
        }
    }

    /// The rotate field (bits 8–10) of group 1.
    ///
    /// The defined codes rotate L'AC: RAL 0004, RTL 0006, RAR 0010, RTR 0012. The other codes:
    ///
    /// - `0002` alone (the "twice" bit with no direction): BSW on the 8/E; on the 8/I the bit
    ///   only doubles a rotate, so alone it does nothing.
    /// - `0014` (RAL+RAR) and `0016` (RTL+RTR) on the **8/I**: no DEC document found here
    ///   settles them. The one data point is a classiccmp test table reporting that on the
    ///   8/I and 8/L `7354` (CLA CLL CMA RAL RAR) leaves AC = 3776. Of the simple models only
    ///   "both shift paths gated onto the bus at once", which on the 8/I's negative-logic data
    ///   paths ANDs them, gives that: RAL of 0'7777 is 1'7776, RAR is 1'3777, and their AND is
    ///   1'3776. We therefore compute the AND of the left and right rotations of L'AC (for
    ///   0016, of the double rotations), link included. AC = 3776 for 7354 matches the report,
    ///   and all 256 group-1 codes agree with the gate-level model in AC and L
    ///   (`tests/gate.rs`).
    /// - `0014`/`0016` on the **8/E**: the data-path side effects that SIMH reproduces:
    ///   0014 ANDs AC with the instruction word, 0016 loads AC with the instruction's page
    ///   bits and its low 7 bits; L is kept.
    #[inline(always)]
    fn rotate(&mut self, ir: u16, pc: u16, model: Model) {
        let lac = self.lac;
        let ac = lac & WORD_MASK;
        self.lac = match ir & 0o016 {
            0o002 => match model {
                Model::Pdp8I => lac,
                Model::Pdp8E => (lac & LINK) | ((ac >> 6) & 0o77) | ((ac & 0o77) << 6),
            },
            0o004 => rotl(lac, 1),
            0o006 => rotl(lac, 2),
            0o010 => rotr(lac, 1),
            0o012 => rotr(lac, 2),
            0o014 => match model {
                Model::Pdp8I => rotl(lac, 1) & rotr(lac, 1),
                Model::Pdp8E => (lac & LINK) | (ac & ir),
            },
            _ => match model {
                Model::Pdp8I => rotl(lac, 2) & rotr(lac, 2),
                Model::Pdp8E => (lac & LINK) | (pc & 0o7600) | (ir & 0o177),
            },
        };
    }

    /// An OPR with bit 3 set, its CLA bit known to be `CLA`: group 2 (one fetch cycle,
    /// counted here), or group 3 handed back.
    #[inline(always)]
    fn group2_or_3<const CLA: bool>(
        &mut self,
        ir: u16,
        t: &Timing,
        sr: u16,
        now: &mut Nanos,
    ) -> Flow {
        debug_assert_eq!(ir & 0o200 != 0, CLA);
        if ir & 1 == 0 {
            *now += t.fetch;
            self.group2_cla::<CLA>(ir, sr)
        } else {
            Flow::Group3(ir)
        }
    }

    /// Group 2: the skip test on AC and L as they were, then CLA, then OSR (`sr` is the
    /// switch register), then HLT (returned as [`Flow::Halt`] or [`Flow::HaltSkipped`]; the caller clears RUN).
    #[inline(always)]
    pub(crate) fn group2(&mut self, ir: u16, sr: u16) -> Flow {
        if ir & 0o200 != 0 {
            self.group2_cla::<true>(ir, sr)
        } else {
            self.group2_cla::<false>(ir, sr)
        }
    }

    /// [`Regs::group2`] with its CLA bit (`ir & 0o200`) known to be `CLA`.
    #[inline(always)]
    fn group2_cla<const CLA: bool>(&mut self, ir: u16, sr: u16) -> Flow {
        let any = (ir & 0o100 != 0 && self.lac & 0o4000 != 0)
            || (ir & 0o040 != 0 && self.lac & WORD_MASK == 0)
            || (ir & 0o020 != 0 && self.lac & LINK != 0);
        // Bit 8 reverses the sense: SPA/SNA/SZL skip when all hold, which is "none of
        // SMA/SZA/SNL holds"; with no condition selected that is SKP.
        let skipped = any != (ir & 0o010 != 0);
        if skipped {
            self.pc = (self.pc + 1) & WORD_MASK;
        }
        if CLA {
            self.lac &= LINK;
        }
        if ir & 0o004 != 0 {
            self.lac |= sr & WORD_MASK;
        }
        if ir & 0o002 != 0 {
            if skipped {
                Flow::HaltSkipped
            } else {
                Flow::Halt
            }
        } else {
            Flow::Next
        }
    }
}

/// What group 1's first two event times do to L'AC, for each value of an OPR's low eight
/// bits: `(lac & keep) ^ flip` is CLA and CLL (bits 0200, 0100: clear AC, clear L) followed
/// by CMA and CML (0040, 0020: complement AC, complement L).
///
/// Why a table: as four tests of the instruction's bits the compiler made four conditional
/// moves, one after the other on L'AC, so every OPR waited for all of them (and paid about a
/// dozen host instructions); from the table it is a load that depends only on the
/// instruction word, then an AND and an exclusive-or.
#[derive(Debug, Clone, Copy)]
struct Group1Masks {
    keep: u16,
    flip: u16,
}

/// See [`Group1Masks`]; indexed by `ir & 0o377`.
static GROUP1: [Group1Masks; 256] = {
    let mut table = [Group1Masks { keep: 0, flip: 0 }; 256];
    let mut bits = 0;
    while bits < 256 {
        let mut keep = LAC_MASK;
        if bits & 0o200 != 0 {
            keep &= LINK;
        }
        if bits & 0o100 != 0 {
            keep &= WORD_MASK;
        }
        let mut flip = 0;
        if bits & 0o040 != 0 {
            flip |= WORD_MASK;
        }
        if bits & 0o020 != 0 {
            flip |= LINK;
        }
        table[bits as usize] = Group1Masks { keep, flip };
        bits += 1;
    }
    table
};

/// PC after a skip (ISZ's, a device's): the next word but one.
///
/// Through this, a skip is a branch of the host's, not a conditional move: the empty
/// `black_box` is a side effect the compiler may not execute on both paths, so it cannot turn
/// `if skip { pc += 1 }` into arithmetic on the condition. As arithmetic, the address of the
/// next instruction's fetch waited for the condition (a device's answer, the incremented word),
/// and so did everything after it; as a branch the host predicts it and fetches on. Measured on
/// the throughput bench's poll loop: about a quarter faster. Group 2's skips are left to the
/// compiler (as branches they measured the same).
#[inline(always)]
pub(crate) fn skip(pc: u16) -> u16 {
    std::hint::black_box(());
    (pc + 1) & WORD_MASK
}

/// Rotates the 13-bit L'AC left by `n` (1 or 2).
#[inline(always)]
fn rotl(lac: u16, n: u32) -> u16 {
    ((lac << n) | (lac >> (13 - n))) & 0o17777
}

/// Rotates the 13-bit L'AC right by `n` (1 or 2).
#[inline(always)]
fn rotr(lac: u16, n: u32) -> u16 {
    ((lac >> n) | (lac << (13 - n))) & 0o17777
}
