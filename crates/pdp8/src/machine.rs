//! The whole machine: processor, memory, devices, event queue, interrupts and emulated time.
//!
//! [`Machine::run`] is the run loop. Its order at every instruction boundary is fixed:
//! 1. every device event with `at <= now` is delivered, each with `bus.now() == event.at`;
//! 2. limits are checked (time, instruction count, a device's stop request);
//! 3. if the interrupt enable is on (and its one-instruction delay over) and any device
//!    requests, the interrupt cycle runs;
//! 4. one instruction runs.
//!
//! The hot loop keeps the registers in locals, compares the time with one cached "next stop"
//! (the earliest of the next event and the time limit) per instruction, delivers due events
//! itself in the order above, and only returns to `run` for an interrupt, a device's stop
//! request, a HLT, the ION delay or a limit. While the CPU is halted, `run` with a time limit
//! moves time forward from event to event, so devices finish what they were doing (a printer
//! completing a character) as they would on the real machine.

mod idle;
mod io;
mod slot;

use std::any::Any;
use std::marker::PhantomData;

use thiserror::Error;

use crate::cpu::{Cpu, CycleState, FIELD_WORDS, Features, Flow, Memory, Regs, WORD_MASK};
use crate::device::{Bus, Device, DeviceId, InterruptRequests, MAX_DEVICES};
use crate::model::{MajorState, Model, Timing};
use crate::scheduler::Scheduler;
use crate::time::Nanos;
use crate::trace::{History, TraceEntry};
use io::Io;

/// How a machine is built.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct MachineOptions {
    /// The processor model.
    pub model: Model,
    /// Whether the KE8/I extended arithmetic element (with the MQ) is fitted. Off by default.
    pub eae: bool,
}

/// A typed reference to a device added to a machine, for getting it back by its own type.
pub struct DeviceHandle<D> {
    id: DeviceId,
    _type: PhantomData<fn() -> D>,
}

impl<D> DeviceHandle<D> {
    /// The device's index in the machine (its interrupt request bit).
    pub fn id(&self) -> DeviceId {
        self.id
    }
}

impl<D> Clone for DeviceHandle<D> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<D> Copy for DeviceHandle<D> {}

impl<D> std::fmt::Debug for DeviceHandle<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "DeviceHandle({})", self.id.0)
    }
}

/// Why a device could not be added.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum MachineError {
    /// Two devices claim the same device code.
    #[error("device code {code:02o}: claimed by {new} but already used by {existing}")]
    DeviceCodeClash {
        /// The code (octal in the message).
        code: u8,
        /// The device already on the code.
        existing: &'static str,
        /// The device being added.
        new: &'static str,
    },
    /// A device code outside 01–77, or 00 which the processor decodes itself.
    #[error("device code {code:o} of {device}: must be 01-77 (00 is the processor's)")]
    BadDeviceCode {
        /// The code.
        code: u8,
        /// The device being added.
        device: &'static str,
    },
    /// The machine already holds [`MAX_DEVICES`] devices.
    #[error("cannot add {device}: the machine already has {MAX_DEVICES} devices")]
    TooManyDevices {
        /// The device being added.
        device: &'static str,
    },
}

/// When [`Machine::run`] must return even if nothing else stops it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RunLimit {
    /// Return once emulated time has reached this absolute time (at the first instruction
    /// boundary at or after it).
    pub until: Option<Nanos>,
    /// Return after this many more instructions (interrupt entries do not count).
    pub max_instructions: Option<u64>,
}

impl RunLimit {
    /// No limit: run until HLT or a device's stop request.
    pub fn none() -> Self {
        Self::default()
    }

    /// Run until absolute emulated time `t`.
    pub fn until(t: Nanos) -> Self {
        Self {
            until: Some(t),
            max_instructions: None,
        }
    }

    /// Run at most `n` instructions.
    pub fn instructions(n: u64) -> Self {
        Self {
            until: None,
            max_instructions: Some(n),
        }
    }

    /// This limit with a time limit added.
    pub fn and_until(self, t: Nanos) -> Self {
        Self {
            until: Some(t),
            ..self
        }
    }

    /// This limit with an instruction limit added.
    pub fn and_instructions(self, n: u64) -> Self {
        Self {
            max_instructions: Some(n),
            ..self
        }
    }
}

/// Why [`Machine::run`] returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StopReason {
    /// The processor halted (HLT, or it was not running and there was no time limit).
    Halted,
    /// The time limit was reached.
    TimeLimit,
    /// The instruction limit was reached.
    InstructionLimit,
    /// A device asked the run loop to return (output ready, input wanted).
    DeviceRequest(DeviceId),
    /// The next instruction is at a breakpoint address (it has not run).
    Breakpoint(u16),
}

/// The machine: processor, memory, devices, time.
///
/// `repr(C)` with the I/O side first, so that the machine's address is also its `Io`'s and
/// the `Io`'s extension table's (see `Io`): the hot loop then holds one base address for the
/// machine, its devices and their table rather than two or three (with more live values than
/// the host keeps in call-preserved registers, each one more was reloaded from the stack
/// after every device call).
#[repr(C)]
pub struct Machine {
    pub(crate) io: Io,
    pub(crate) cpu: Cpu,
    pub(crate) memory: Memory,
    pub(crate) features: Features,
    pub(crate) timing: Timing,
    pub(crate) now: Nanos,
    pub(crate) instructions: u64,
    /// Single-cycle stepping state; also the MA/MB/major-state lights.
    pub(crate) cycle: CycleState,
    history: Option<History>,
    /// One bit per address.
    breakpoints: Box<[u64; FIELD_WORDS / 64]>,
    breakpoint_count: usize,
    /// Whether the hot loop fast-forwards provably idle wait loops (see [`Machine::set_idle_skip`]).
    idle_skip: bool,
    /// Instructions the fast-forward accounted without running them.
    skipped: u64,
    /// The idle probe's last refusal and its back-off, kept from one run to the next (see
    /// `idle::Refusal`).
    refusal: idle::Refusal,
}

impl std::fmt::Debug for Machine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Machine")
            .field("model", &self.features.model)
            .field("cpu", &self.cpu)
            .field("now", &self.now)
            .field("instructions", &self.instructions)
            .field("devices", &self.io.devices.len())
            .finish_non_exhaustive()
    }
}

/// Marks the path it is called on as rarely taken, for the compiler's block layout: the end of
/// the hot loop's run. Without it the loop's test of the stop time was laid out as a jump back
/// to the dispatch after every instruction (three taken jumps per instruction instead of
/// two). Empty and out of line: a call the compiler cannot remove, made once per run.
#[cold]
#[inline(never)]
fn rarely() {}

/// The earliest of an optional event time and an optional limit.
#[inline]
pub(crate) fn next_stop(due: Option<Nanos>, until: Option<Nanos>) -> Nanos {
    due.unwrap_or(Nanos::MAX).min(until.unwrap_or(Nanos::MAX))
}

impl Machine {
    /// A machine of `model` without options, halted at time 0 with memory cleared.
    pub fn new(model: Model) -> Machine {
        Self::with_options(MachineOptions { model, eae: false })
    }

    /// A machine built with `options`.
    pub fn with_options(options: MachineOptions) -> Machine {
        Machine {
            cpu: Cpu::default(),
            memory: Memory::new(),
            features: Features::new(options.model, options.eae),
            timing: options.model.timing(),
            io: Io::new(),
            now: 0,
            instructions: 0,
            cycle: CycleState::default(),
            history: None,
            breakpoints: Box::new([0; FIELD_WORDS / 64]),
            breakpoint_count: 0,
            idle_skip: true,
            skipped: 0,
            refusal: idle::Refusal::NONE,
        }
    }

    /// The processor model.
    pub fn model(&self) -> Model {
        self.features.model
    }

    /// The features (model, MQ, EAE).
    pub fn features(&self) -> Features {
        self.features
    }

    /// The timing table in use.
    pub fn timing(&self) -> &Timing {
        &self.timing
    }

    // --- devices --------------------------------------------------------------------------------

    /// Adds a device on the codes it declares. Fails if a code is 00 or above 77, is already
    /// taken, or the machine is full.
    pub fn add_device<D: Device>(&mut self, device: D) -> Result<DeviceHandle<D>, MachineError> {
        let name = device.name();
        if self.io.devices.len() >= MAX_DEVICES {
            return Err(MachineError::TooManyDevices { device: name });
        }
        for &code in device.device_codes() {
            if code == 0 || code > 0o77 {
                return Err(MachineError::BadDeviceCode { code, device: name });
            }
            if let Some(other) = self.io.device_for_code(code) {
                return Err(MachineError::DeviceCodeClash {
                    code,
                    existing: self.io.device(other).map_or("?", |d| d.name()),
                    new: name,
                });
            }
        }
        let codes = device.device_codes().to_vec();
        let (slot, ext) = slot::Slot::new(device);
        let kinds: Vec<_> = codes.iter().map(|&code| slot.flag_kind(code)).collect();
        let id = self.io.add((slot, ext));
        for (code, kind) in codes.into_iter().zip(kinds) {
            self.io.claim(code, id, kind);
        }
        Ok(DeviceHandle {
            id,
            _type: PhantomData,
        })
    }

    /// The device behind `handle`.
    pub fn device<D: Device>(&self, handle: DeviceHandle<D>) -> &D {
        self.io
            .device_any(handle.id)
            .and_then(|any| any.downcast_ref::<D>())
            .expect("a DeviceHandle always names a device of its own type")
    }

    /// The device behind `handle`, writable.
    pub fn device_mut<D: Device>(&mut self, handle: DeviceHandle<D>) -> &mut D {
        self.io
            .device_any_mut(handle.id)
            .and_then(|any| any.downcast_mut::<D>())
            .expect("a DeviceHandle always names a device of its own type")
    }

    /// Calls `f` with the device and a bus at the current time, for host operations that must
    /// schedule events or change the interrupt request (queueing a typed character, loading a
    /// tape). A stop request made inside `f` is kept and ends the next [`Machine::run`] at once.
    pub fn with_device<D: Device, R>(
        &mut self,
        handle: DeviceHandle<D>,
        f: impl FnOnce(&mut D, &mut Bus<'_>) -> R,
    ) -> R {
        let now = self.now;
        self.io.with_bus(handle.id, now, |d, bus| {
            let d = d
                .and_then(|d| {
                    let any: &mut dyn Any = d;
                    any.downcast_mut::<D>()
                })
                .expect("a DeviceHandle always names a device of its own type");
            f(d, bus)
        })
    }

    /// How many devices are attached.
    pub fn device_count(&self) -> usize {
        self.io.devices.len()
    }

    /// The name of device `id`, if there is one.
    pub fn device_name(&self, id: DeviceId) -> Option<&'static str> {
        self.io.device(id).map(|d| d.name())
    }

    /// The device answering 6-bit `code`, if any.
    pub fn device_on_code(&self, code: u8) -> Option<DeviceId> {
        self.io.device_for_code(code)
    }

    /// The pending device events.
    pub fn scheduler(&self) -> &Scheduler {
        &self.io.bus.lines.scheduler
    }

    /// The interrupt request lines.
    pub fn interrupt_requests(&self) -> InterruptRequests {
        self.io.bus.lines.requests
    }

    // --- state ----------------------------------------------------------------------------------

    /// Emulated time since power-on.
    pub fn now(&self) -> Nanos {
        self.now
    }

    /// Instructions executed since power-on.
    pub fn instructions(&self) -> u64 {
        self.instructions
    }

    /// The processor registers.
    pub fn cpu(&self) -> &Cpu {
        &self.cpu
    }

    /// The processor registers, writable (for tests and debuggers; values are masked when used).
    pub fn cpu_mut(&mut self) -> &mut Cpu {
        &mut self.cpu
    }

    /// Memory.
    pub fn memory(&self) -> &Memory {
        &self.memory
    }

    /// Memory, writable.
    pub fn memory_mut(&mut self) -> &mut Memory {
        &mut self.memory
    }

    /// The word at `address`.
    pub fn read(&self, address: u16) -> u16 {
        self.memory.read(address)
    }

    /// Stores `word` at `address`.
    pub fn write(&mut self, address: u16, word: u16) {
        self.memory.write(address, word);
    }

    /// Sets the front-panel switch register.
    pub fn set_switches(&mut self, sr: u16) {
        self.cpu.sr = sr & WORD_MASK;
    }

    /// Stores `(address, word)` pairs.
    pub fn load_image(&mut self, image: &[(u16, u16)]) {
        for &(address, word) in image {
            self.memory.write(address, word);
        }
    }

    /// Stores `words` at consecutive addresses from `origin` (wrapping at 7777).
    pub fn load_words(&mut self, origin: u16, words: &[u16]) {
        for (i, &w) in words.iter().enumerate() {
            self.memory.write(origin.wrapping_add(i as u16), w);
        }
    }

    /// Whether the processor is running (its RUN flip-flop).
    pub fn is_running(&self) -> bool {
        self.cpu.run
    }

    /// Turns the idle fast-forward on (the default) or off.
    ///
    /// When on, the hot loop recognizes any wait loop that provably changes nothing from one
    /// iteration to the next: one that stores nothing (no DCA, ISZ, JMS, auto-index reference,
    /// group 3, HLT or device-00 IOT), whose device IOTs are pure polls
    /// ([`Device::is_pure_poll`]), and whose AC, L and PC at the loop head repeat after one
    /// iteration: `JMP .`, `KSF; JMP .-1`, a `TAD flag; SZA CLA; JMP .-2` wait on a word that
    /// only the interrupt service changes, a wait on a word and a flag together. A backward or
    /// self jump ends an iteration and starts a probe of the loop it closes; after one real
    /// iteration (so an IOT's first issue has its effects, and the period is measured) time and
    /// the instruction count move over every whole iteration that ends by the next event, time
    /// limit or instruction limit, and the ordinary loop runs the rest (less than one
    /// iteration). A loop found not idle is not probed again for a while (a back-off in
    /// instructions that doubles with each refusal, kept across events for that loop). CPU state,
    /// memory, devices, time and count come out identical to running every instruction; only
    /// the host time differs. Off is for checking exactly that.
    pub fn set_idle_skip(&mut self, on: bool) {
        self.idle_skip = on;
    }

    /// How many of [`Machine::instructions`] the idle fast-forward accounted without running
    /// them one by one (for reports of how a run spent its host time).
    pub fn skipped_instructions(&self) -> u64 {
        self.skipped
    }

    /// Whether the idle fast-forward is on (see [`Machine::set_idle_skip`]).
    pub fn idle_skip(&self) -> bool {
        self.idle_skip
    }

    // --- history and breakpoints ------------------------------------------------------------------

    /// Starts recording the last `capacity` instructions (replacing any history).
    pub fn enable_history(&mut self, capacity: usize) {
        self.history = Some(History::new(capacity));
    }

    /// Stops recording and drops the history.
    pub fn disable_history(&mut self) {
        self.history = None;
    }

    /// The instruction history, if recording.
    pub fn history(&self) -> Option<&History> {
        self.history.as_ref()
    }

    /// Stops `run` before the instruction at `address` runs.
    pub fn set_breakpoint(&mut self, address: u16) {
        let a = usize::from(address & WORD_MASK);
        if self.breakpoints[a / 64] & (1 << (a % 64)) == 0 {
            self.breakpoints[a / 64] |= 1 << (a % 64);
            self.breakpoint_count += 1;
        }
    }

    /// Removes the breakpoint at `address`.
    pub fn clear_breakpoint(&mut self, address: u16) {
        let a = usize::from(address & WORD_MASK);
        if self.breakpoints[a / 64] & (1 << (a % 64)) != 0 {
            self.breakpoints[a / 64] &= !(1 << (a % 64));
            self.breakpoint_count -= 1;
        }
    }

    /// Whether there is a breakpoint at `address`.
    pub fn is_breakpoint(&self, address: u16) -> bool {
        let a = usize::from(address & WORD_MASK);
        self.breakpoints[a / 64] & (1 << (a % 64)) != 0
    }

    // --- running --------------------------------------------------------------------------------

    /// Whether an interrupt would be taken at this boundary.
    #[inline]
    pub(crate) fn interrupt_takeable(&self) -> bool {
        self.cpu.ion && !self.cpu.ion_delay && self.io.bus.lines.requests.any()
    }

    /// The interrupt cycle (the machine's part: also the lights).
    fn take_interrupt(&mut self) {
        self.cycle.ma = 0;
        self.cycle.mb = self.cpu.pc;
        self.cycle.ir = 0o4000;
        self.cpu
            .interrupt_cycle(self.memory.words_mut(), &self.timing, &mut self.now);
    }

    /// One whole instruction by the slow path (history, breakpoints, ION delay, SING INST).
    /// Events and interrupts are the caller's business.
    pub(crate) fn step_instruction(&mut self) -> Flow {
        self.cpu.normalize();
        let pc = self.cpu.pc & WORD_MASK;
        let ir = self.memory.read(pc);
        // Before the instruction runs (an auto-index pointer is incremented by it): the history
        // records it, and the lamps after it show the operand's cycle.
        let ea = crate::cpu::effective_address(ir, pc, &self.memory);
        if let Some(h) = self.history.as_mut() {
            h.push(TraceEntry {
                time: self.now,
                pc,
                ir,
                ac: self.cpu.ac,
                link: self.cpu.link,
                mq: self.cpu.mq,
                ea,
            });
        }
        // The delay after ION ends with the fetch of the next instruction.
        self.cpu.ion_delay = false;
        let start = self.now;
        let flow = self.cpu.execute(
            self.memory.words_mut(),
            &self.timing,
            self.features,
            &mut self.now,
        );
        self.instructions += 1;
        if let Flow::Iot(ir) = flow {
            self.io
                .iot(&mut self.cpu, ir, start + self.timing.fetch, self.features);
        }
        (self.cycle.ma, self.cycle.mb, self.cycle.lamp) =
            crate::panel::lamps_after(ir, pc, ea, &self.memory);
        self.cycle.ir = ir;
        flow
    }

    /// One memory cycle (SING STEP): at an instruction boundary this delivers due events and
    /// starts the interrupt cycle or a fetch; otherwise it runs the next DEFER or EXECUTE.
    pub(crate) fn step_cycle(&mut self) -> Flow {
        self.cpu.normalize();
        if !self.cycle.mid_instruction() {
            self.io.deliver_due(self.now);
            if self.interrupt_takeable() {
                self.take_interrupt();
                self.cycle.next = MajorState::Fetch;
                self.cycle.lamp = MajorState::Fetch;
                return Flow::Next;
            }
            self.cpu.ion_delay = false;
            self.instructions += 1;
        }
        let start = self.now;
        let flow = self.cpu.cycle(
            &mut self.cycle,
            self.memory.words_mut(),
            &self.timing,
            self.features,
            &mut self.now,
        );
        if let Flow::Iot(ir) = flow {
            self.io
                .iot(&mut self.cpu, ir, start + self.timing.fetch, self.features);
        }
        // SING STEP's lamps are not checked against the gate model: they keep the next cycle.
        self.cycle.lamp = self.cycle.next;
        flow
    }

    /// The major state the next cycle will be in (the panel's FETCH/DEFER/EXECUTE lights).
    pub fn next_major_state(&self) -> MajorState {
        self.cycle.next
    }

    /// The memory address register as of the last panel operation or cycle.
    pub fn ma(&self) -> u16 {
        self.cycle.ma
    }

    /// The memory buffer register as of the last panel operation or cycle.
    pub fn mb(&self) -> u16 {
        self.cycle.mb
    }

    /// The instruction register as of the last instruction run by the slow paths.
    pub fn ir(&self) -> u16 {
        self.cycle.ir
    }

    /// Runs for `duration` of emulated time from now (see [`Machine::run`]).
    pub fn run_for(&mut self, duration: Nanos) -> StopReason {
        self.run(RunLimit::until(self.now.saturating_add(duration)))
    }

    /// Runs the processor until `limit`, a HLT, a breakpoint or a device's stop request.
    ///
    /// If the processor is not running, a time limit still lets time pass: events are delivered
    /// until the limit (devices keep working while the processor is halted), and the result is
    /// [`StopReason::TimeLimit`] (or a device's stop request). Without a time limit a halted
    /// machine returns [`StopReason::Halted`] at once.
    pub fn run(&mut self, limit: RunLimit) -> StopReason {
        self.cpu.normalize();
        let until = limit.until;
        let count_limit = limit
            .max_instructions
            .map(|n| self.instructions.saturating_add(n));
        // Finish an instruction left half-done by single-cycle stepping (only when running:
        // a stopped machine stays in the middle of its instruction while time passes).
        while self.cpu.run && self.cycle.mid_instruction() {
            self.step_cycle();
        }
        if let Some(id) = self.io.take_stop() {
            return StopReason::DeviceRequest(id);
        }
        let mut first = true;
        loop {
            self.io.deliver_due(self.now);
            if let Some(id) = self.io.take_stop() {
                return StopReason::DeviceRequest(id);
            }
            if !self.cpu.run {
                let Some(u) = until else {
                    return StopReason::Halted;
                };
                if self.now >= u {
                    return StopReason::TimeLimit;
                }
                match self.io.bus.lines.scheduler.next_due() {
                    Some(t) if t < u => self.now = self.now.max(t),
                    _ => {
                        self.now = u;
                        return StopReason::TimeLimit;
                    }
                }
                continue;
            }
            if count_limit.is_some_and(|c| self.instructions >= c) {
                return StopReason::InstructionLimit;
            }
            if until.is_some_and(|u| self.now >= u) {
                return StopReason::TimeLimit;
            }
            if self.interrupt_takeable() {
                self.take_interrupt();
                first = false;
                continue;
            }
            if self.breakpoint_count > 0 && !first && self.is_breakpoint(self.cpu.pc) {
                return StopReason::Breakpoint(self.cpu.pc & WORD_MASK);
            }
            first = false;
            if self.history.is_some() || self.breakpoint_count > 0 || self.cpu.ion_delay {
                let flow = self.step_instruction();
                if let Some(id) = self.io.take_stop() {
                    return StopReason::DeviceRequest(id);
                }
                if matches!(flow, Flow::Halt | Flow::HaltSkipped) {
                    return StopReason::Halted;
                }
                continue;
            }
            let stop_at = next_stop(self.io.bus.lines.scheduler.next_due(), until);
            match (count_limit, self.idle_skip) {
                (Some(c), true) => self.fast_for_model::<true, true>(stop_at, until, c),
                (Some(c), false) => self.fast_for_model::<true, false>(stop_at, until, c),
                (None, true) => self.fast_for_model::<false, true>(stop_at, until, u64::MAX),
                (None, false) => self.fast_for_model::<false, false>(stop_at, until, u64::MAX),
            }
            if let Some(id) = self.io.take_stop() {
                return StopReason::DeviceRequest(id);
            }
            if !self.cpu.run {
                return StopReason::Halted;
            }
        }
    }

    /// [`Machine::fast`] compiled for this machine's model (`E8`: the 8/E), so that its timing
    /// table is a constant: the times become immediates in the instruction arms rather than
    /// values the loop keeps in registers (it has more live values than the host has
    /// registers, and each one freed is one fewer spilled), and the model's rotate variants
    /// are decided at compile time.
    #[inline(always)]
    fn fast_for_model<const COUNTED: bool, const IDLE: bool>(
        &mut self,
        stop_at: Nanos,
        until: Option<Nanos>,
        count_limit: u64,
    ) {
        match self.features.model {
            Model::Pdp8I => self.fast::<COUNTED, IDLE, false>(stop_at, until, count_limit),
            Model::Pdp8E => self.fast::<COUNTED, IDLE, true>(stop_at, until, count_limit),
        }
    }

    /// The hot loop: instructions until the time limit `until`, the count limit (when
    /// `COUNTED`), a HLT, or an IOT or event after which an interrupt, a stop request or the
    /// ION delay needs the slow path. Entered only when no interrupt is takeable and the ION
    /// delay is over. `stop_at` is the earlier of the next event and `until`; at an event the
    /// loop delivers it itself and goes on (see `Io::deliver_in_loop`).
    ///
    /// Only AC, L, PC ([`Regs`]), the clock and the count live in locals; the other registers
    /// stay in `self.cpu`, and the rare instructions that need them (device-00 IOTs, group 3,
    /// HLT) put the three back there first. A device IOT passes AC by value. No local's address
    /// is ever passed to out-of-line code, so all of them stay in host registers (see [`Regs`]
    /// for what that is worth).
    ///
    /// With `IDLE` it also fast-forwards the idle loops described at [`Machine::set_idle_skip`]
    /// (the probe and the skip are in `idle.rs`). Exactness rests on three facts: nothing but
    /// an event or an IOT changes an interrupt request or a device, and only the processor
    /// changes memory, so up to `stop_at` (the next event or time limit) each iteration of such
    /// a loop repeats the last one exactly, taking the same time; the skipped iterations are
    /// only ones the ordinary loop would certainly run to the end (each ends by `stop_at`, so
    /// every instruction and IOT pulse of it comes before the next event, and within the count
    /// limit); and the ordinary loop then carries on from the iteration boundary reached, so it
    /// makes the final approach to the stop itself.
    #[inline(never)]
    fn fast<const COUNTED: bool, const IDLE: bool, const E8: bool>(
        &mut self,
        mut stop_at: Nanos,
        until: Option<Nanos>,
        count_limit: u64,
    ) {
        // The model's constants (see `fast_for_model`); `self.timing` is always the model's.
        let (t, model) = if E8 {
            (Timing::PDP8E, Model::Pdp8E)
        } else {
            (Timing::PDP8I, Model::Pdp8I)
        };
        debug_assert!(self.timing == t && self.features.model == model);
        let f = self.features;
        // When the IOT that has just run (its time counted, so the clock is at its end)
        // started its pulses: after its fetch. Worked out from the clock rather than kept
        // from before the instruction, which was one more value live in the loop.
        let iot_pulses = |now: Nanos, ir: u16| now - t.iot_time(ir) + t.fetch;
        // The same for a device IOT ([`Flow::DeviceIot`]), whose time is always `t.iot`:
        // without the test of the code that `iot_time` makes.
        let device_delay = t.iot - t.fetch;
        let mut regs = Regs::of(&self.cpu);
        let mut now = self.now;
        let mut count = self.instructions;
        let mem = self.memory.words_mut();
        let cpu = &mut self.cpu;
        let io = &mut self.io;
        // The switches do not change during a run (only the host sets them).
        let sr = cpu.sr;
        // When to probe for an idle loop (see `idle`). At a run's start and after every event
        // any loop may have become idle, so the loop is "seeking": its first backward jump
        // probes, unless it closes the loop refused last (`idle::Refusal`). After a refusal it
        // is not: no backward jump is looked at until `probe_time`, which is folded into the
        // inner loop's stop time, so that no instruction tests it (a test of a back-off at
        // every backward jump was a compare and two taken jumps per JMP). `real_stop` is the
        // next event or the time limit; `stop_at` is what the inner loop compares with.
        let mut seeking = IDLE;
        let mut probe_time = Nanos::MAX;
        let mut real_stop = stop_at;
        // `self.refusal` is used in place (a copy in and out cost two dozen instructions per
        // run).
        let refusal = &mut self.refusal;
        let mut skipped = self.skipped;
        // The IR lamps at the end: the instruction that ended the loop where one did (an IOT
        // that must leave it, a HLT); `None` when a limit ended it between instructions.
        // Nothing is tracked per instruction: one more value live in the loop cost 10-20 %
        // on the throughput bench.
        let mut ended_by = None;
        // The inner loop runs every instruction that needs nothing but the registers, the
        // clock and the count, and leaves at anything else. Its own few live values are what
        // the compiler keeps in host registers; the rare work below, with its many values, is
        // placed outside it (one loop with everything in it had the register allocator
        // shuffle the memory base and the count at every instruction). It is written twice:
        // seeking, it leaves at a backward jump for the probe; otherwise it runs through it
        // as through any jump.
        macro_rules! inner_loop {
            ($seeking:expr) => {
                loop {
                    if now >= stop_at || (COUNTED && count >= count_limit) {
                        rarely();
                        break Flow::Next;
                    }
                    let flow = regs.step(mem, &t, model, sr, &mut now);
                    count += 1;
                    match flow {
                        Flow::Next => {}
                        // A JMP to itself or below: the end of a loop iteration, where the
                        // loop may be probed when seeking.
                        Flow::JumpBack if !$seeking => {}
                        // A device IOT: a flag test (TSF, RSF, ...) answered inline, any other
                        // with AC in, AC and skip out, by value (see `Io::loop_iot`). Only one
                        // that changed the event queue, a request line or the stop request
                        // leaves the inner loop, for the checks below.
                        Flow::DeviceIot(ir) => {
                            match io.loop_iot(io.route(ir), ir, regs.ac(), now - device_delay) {
                                io::LoopIot::Answered(skip) => {
                                    if skip {
                                        regs.pc = crate::cpu::skip(regs.pc);
                                    }
                                }
                                io::LoopIot::Ran(result) => {
                                    regs.set_ac(result.ac);
                                    if result.skip {
                                        regs.pc = crate::cpu::skip(regs.pc);
                                    }
                                    if io.bus.lines.changed {
                                        break flow;
                                    }
                                }
                            }
                        }
                        other => break other,
                    }
                }
            };
        }
        loop {
            let flow = if IDLE && seeking {
                inner_loop!(true)
            } else {
                inner_loop!(false)
            };
            match flow {
                // The stop time, the probe time or the count limit.
                Flow::Next => {
                    if COUNTED && count >= count_limit {
                        break;
                    }
                    if now < real_stop {
                        // The probe time: the next backward jump probes.
                        seeking = true;
                        stop_at = real_stop;
                        continue;
                    }
                    match io.deliver_in_loop(now, until, cpu.ion) {
                        Some(next) => real_stop = next,
                        None => break,
                    }
                    // After an event any loop may have become idle (see `refusal`).
                    seeking = IDLE;
                    stop_at = real_stop;
                }
                // PC ran past 7777 (see `cpu::WRAP`): it is now 0000, and nothing ran.
                Flow::Wrap => count -= 1,
                // Only while seeking.
                Flow::JumpBack => {
                    if IDLE {
                        let head = regs.pc;
                        if head == refusal.head && now < refusal.until {
                            seeking = false;
                            probe_time = refusal.until;
                            stop_at = real_stop.min(probe_time);
                            continue;
                        }
                        let run = idle::Run {
                            regs,
                            now,
                            count,
                            skipped,
                            stop_at: real_stop,
                            until,
                            count_limit,
                            counted: COUNTED,
                            sr,
                            ion: cpu.ion,
                        };
                        let (probe, run) = idle::probe(run, mem, io, &t, f);
                        (regs, now, count, skipped, real_stop) =
                            (run.regs, run.now, run.count, run.skipped, run.stop_at);
                        stop_at = real_stop;
                        match probe {
                            // The stop time or the count limit, or an IOT that needs the slow
                            // path (then it still does: `deliver_in_loop` says so).
                            idle::Probe::Stop => {
                                if COUNTED && count >= count_limit {
                                    break;
                                }
                                match io.deliver_in_loop(now, until, cpu.ion) {
                                    Some(next) => real_stop = next,
                                    None => break,
                                }
                                stop_at = real_stop;
                            }
                            idle::Probe::Refused => {
                                refusal.refused(head, now, t.fetch);
                                seeking = false;
                                probe_time = refusal.until;
                                stop_at = real_stop.min(probe_time);
                            }
                            idle::Probe::Skipped => *refusal = idle::Refusal::NONE,
                        }
                    }
                }
                Flow::Iot(ir) | Flow::DeviceIot(ir) => {
                    if let Flow::Iot(ir) = flow {
                        // Device 00, the interrupt system: on the whole register set.
                        regs.store(cpu);
                        io.iot(cpu, ir, iot_pulses(now, ir), f);
                        regs = Regs::of(cpu);
                    }
                    // A device IOT (run above) that changed something, or device 00.
                    io.bus.lines.changed = false;
                    if io.bus.lines.stop_requested
                        || cpu.ion_delay
                        || (cpu.ion && io.bus.lines.requests.any())
                    {
                        ended_by = Some(ir);
                        break;
                    }
                    real_stop = next_stop(io.bus.lines.scheduler.next_due(), until);
                    stop_at = if seeking {
                        real_stop
                    } else {
                        real_stop.min(probe_time)
                    };
                }
                other => {
                    // Group 3 or HLT. The clock goes through a copy: see above.
                    regs.store(cpu);
                    let mut clock = now;
                    let flow = cpu.finish(other, mem, &t, f, &mut clock);
                    now = clock;
                    regs = Regs::of(cpu);
                    if matches!(flow, Flow::Halt | Flow::HaltSkipped) {
                        let skipped = flow == Flow::HaltSkipped;
                        // PC is past the HLT (two past when its skip held, see `group2`):
                        // the OPR, with bit 11 saying whether it skipped (not a second value
                        // kept alive across the loop: see `ended_by`).
                        ended_by = Some(0o7000 | u16::from(skipped));
                        break;
                    }
                }
            }
        }
        // PC may be 10000 (see `cpu::WRAP`): masked once, for the store and the lamps below.
        regs.pc &= WORD_MASK;
        regs.store(cpu);
        self.now = now;
        self.instructions = count;
        self.skipped = skipped;
        // The lights as they would stand at the next fetch. The IR lamps hold the instruction
        // that ended the run where one did (a HLT shows OPR, as on the 8/I); after a time or
        // instruction limit they show the word about to be fetched, a sample of a running
        // machine's flickering lamps rather than a stale word from the run's start.
        self.cycle.ma = regs.pc;
        self.cycle.mb = mem[usize::from(regs.pc)];
        self.cycle.ir = ended_by.unwrap_or(self.cycle.mb);
        self.cycle.lamp = MajorState::Fetch;
        if let Some(hlt) = ended_by.filter(|w| w >> 9 == 7) {
            // A HLT: the 8/I stops at TP3 of its fetch, MA and MB on the HLT itself.
            let at = regs.pc.wrapping_sub(1 + (hlt & 1)) & WORD_MASK;
            (self.cycle.ma, self.cycle.mb) = (at, mem[usize::from(at)]);
            self.cycle.ir = 0o7000;
        }
    }

    /// The I/O bus initialize pulse (START key, 8/E CAF): drops every interrupt request,
    /// cancels every device event and calls each device's `initialize`.
    pub fn initialize_io(&mut self) {
        self.io.initialize(self.now);
    }
}
