//! The idle fast-forward: recognising a loop that provably changes nothing from one iteration
//! to the next, and moving time and the instruction count over the iterations it would run
//! before the next device event, time limit or instruction limit.
//!
//! The rule (see `docs/machine.md`, "The idle fast-forward"): a loop whose every instruction
//! stores nothing (no DCA, ISZ, JMS, auto-index reference, group 3, HLT, device-00 IOT), whose
//! device IOTs are pure polls ([`crate::device::Device::is_pure_poll`]), and whose AC, L and PC
//! at the loop head come back to what they were after one pass or a few (the link may
//! alternate), repeats that period exactly, at the same cost, until something outside the
//! processor changes: an event (after which the hot loop probes afresh) or an IOT (none of its
//! own have any effect). Memory is only changed by the processor (no device reaches it), so the
//! words the loop reads stay as they are.
//!
//! The hot loop calls [`probe`] when an instruction leaves PC at or below its own address (a
//! backward or self jump: the end of a loop iteration), unless a probe was refused a short while
//! ago ([`FIRST_BACKOFF`]); the probe runs one iteration itself, for real, checking each
//! instruction before it runs it. The back-off is waited out in emulated time, folded into the
//! hot loop's stop time, so that no instruction tests it: a per-address table of refused heads
//! cost a memory look-up at every backward jump (10-20 % of a counting loop's speed), and a
//! test of an instruction count at every backward jump a compare and two taken jumps.

use crate::cpu::{Core, Features, Flow, Regs, WORD_MASK, direct_address, is_autoindex};
use crate::model::Timing;
use crate::time::Nanos;

use super::io::Io;
use super::next_stop;

/// The most instructions a probe follows before it gives up: enough for a wait loop of a dozen
/// instructions to come round to the same registers twice (the link often alternates: `CIA`
/// of 0 and `TAD` of a negative constant each complement it, so the planner's keyboard and
/// printer waits repeat every second pass); a longer loop is almost never idle, and the bound
/// keeps a refused probe cheap.
pub(crate) const MAX_PROBE: u64 = 48;

/// How many instructions after a refused probe the next one may start, at first and at
/// most. A refusal doubles the wait (a busy program costs one probe per few thousand
/// instructions); a probe that skips starts it again from the first. After an event any loop
/// but the one refused last may be probed at once (see [`Refusal`]).
pub(crate) const FIRST_BACKOFF: u64 = 16;
/// See [`FIRST_BACKOFF`].
pub(crate) const MAX_BACKOFF: u64 = 4096;

/// The last loop a probe refused, and until when (an emulated time) it is not probed again.
///
/// Kept by the machine across events (and from one run to the next). A loop that polls a
/// device which never declares its poll pure (an extension device's flag, say) meets an event
/// every few dozen instructions: starting the back-off afresh at each event had it probed, run
/// and refused twice per event (about an eighth of such a loop's host time). Only the refused
/// loop waits out its back-off across the event; any other loop reached after it is probed at
/// once, as a wait entered because of the event must be. (Measured on the film, the maze and
/// the doorway: 0.2 % fewer of their instructions fast-forwarded, the refused loops that
/// became idle after an event found a few thousand instructions later.) The back-off doubles
/// with each refusal (of any loop) and starts again from [`FIRST_BACKOFF`] when a probe skips.
/// When the probe runs changes nothing the machine does, only how much host time it spends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Refusal {
    /// The head (PC) of the loop refused last; `u16::MAX`, no address, when there is none.
    pub(crate) head: u16,
    /// The time before which that loop is not probed again.
    pub(crate) until: Nanos,
    /// The back-off the next refusal will impose, in instructions.
    pub(crate) backoff: u64,
}

impl Refusal {
    /// No refusal, and the back-off at its start.
    pub(crate) const NONE: Refusal = Refusal {
        head: u16::MAX,
        until: 0,
        backoff: FIRST_BACKOFF,
    };

    /// Notes that the loop at `head` was refused at time `now`: no probe (of any loop until
    /// the next event, of this one after it) for the back-off, which then doubles. The back-off
    /// is counted in instructions and waited out in time, at `fetch` (the shortest instruction)
    /// each, so that the hot loop can fold it into its stop time.
    pub(crate) fn refused(&mut self, head: u16, now: Nanos, fetch: Nanos) {
        self.head = head;
        self.until = now + self.backoff * fetch;
        self.backoff = (self.backoff * 2).min(MAX_BACKOFF);
    }
}

/// What a probe found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Probe {
    /// The loop is not idle (or not yet known to be); the hot loop carries on from where the
    /// probe stopped (an instruction boundary; the instruction that refused has not run).
    Refused,
    /// An idle iteration ran and the whole iterations after it that end by the stop were
    /// skipped; the hot loop carries on (it makes the last approach itself).
    Skipped,
    /// The probe reached the stop time or the count limit, or an IOT needs the slow path: the
    /// hot loop handles that as it would have (it delivers an event itself, and returns to
    /// `run` for the rest).
    Stop,
}

/// The state the probe works on: the hot loop's locals, by value (handed in and back, so that
/// the hot loop never takes their addresses and keeps them in host registers).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Run {
    pub(crate) regs: Regs,
    pub(crate) now: Nanos,
    pub(crate) count: u64,
    /// Instructions fast-forwarded so far (for [`crate::machine::Machine::skipped_instructions`]).
    pub(crate) skipped: u64,
    pub(crate) stop_at: Nanos,
    pub(crate) until: Option<Nanos>,
    pub(crate) count_limit: u64,
    pub(crate) counted: bool,
    pub(crate) sr: u16,
    /// Whether an interrupt is possible after an IOT (ION on): the hot loop's break test.
    pub(crate) ion: bool,
}

/// Whether instruction `ir` at `pc` (not an IOT) can be repeated without changing anything but
/// AC, L and PC: no store, no auto-index, no group 3 (MQ, SC), no HLT, no device-00 IOT.
#[inline]
fn stores_nothing(ir: u16, pc: u16) -> bool {
    match ir >> 9 {
        0 | 1 | 5 => ir & 0o400 == 0 || !is_autoindex(direct_address(ir, pc)),
        2..=4 => false,
        // A device IOT is checked once issued; device 00 (ION, IOF, ...) never repeats idly.
        6 => ir & 0o770 != 0,
        // Group 1 always; group 2 without HLT; group 3 never.
        _ => ir & 0o400 == 0 || ir & 0o003 == 0,
    }
}

/// Runs the loop whose head `regs.pc` has just been reached by a backward or self jump,
/// instruction by instruction (each checked before it runs), until it is back at the head with
/// the same AC and L (one period: a pass, or two when the link alternates), and if that period
/// was idle skips the whole periods that end by the stop.
#[cold]
#[inline(never)]
pub(crate) fn probe(
    mut run: Run,
    mem: &mut Core,
    io: &mut Io,
    t: &Timing,
    f: Features,
) -> (Probe, Run) {
    let probe = probe_loop(&mut run, mem, io, t, f);
    (probe, run)
}

fn probe_loop(run: &mut Run, mem: &mut Core, io: &mut Io, t: &Timing, f: Features) -> Probe {
    let at_head = run.regs;
    let (t0, c0) = (run.now, run.count);
    for _ in 0..MAX_PROBE {
        if run.now >= run.stop_at || (run.counted && run.count >= run.count_limit) {
            return Probe::Stop;
        }
        let pc = run.regs.pc;
        let ir = mem[usize::from(pc & WORD_MASK)];
        if !stores_nothing(ir, pc) {
            return Probe::Refused;
        }
        let start = run.now;
        let flow = run.regs.step(mem, t, f.model, run.sr, &mut run.now);
        // The fetch steps PC without its mask (see `cpu::WRAP`); the probe compares and
        // fetches with PC as the machine has it.
        run.regs.pc &= WORD_MASK;
        run.count += 1;
        if let Flow::DeviceIot(ir) = flow {
            // A device IOT (`stores_nothing` refused device 00), exactly as the hot loop
            // issues it.
            let ac = run.regs.ac();
            let result = match io.loop_iot(io.route(ir), ir, ac, start + t.fetch) {
                super::io::LoopIot::Answered(skip) => crate::device::IotResult { ac, skip },
                super::io::LoopIot::Ran(result) => result,
            };
            run.regs.set_ac(result.ac);
            if result.skip {
                run.regs.pc = (run.regs.pc + 1) & WORD_MASK;
            }
            if io.bus.lines.changed {
                io.bus.lines.changed = false;
                if io.bus.lines.stop_requested || (run.ion && io.bus.lines.requests.any()) {
                    return Probe::Stop;
                }
                run.stop_at = next_stop(io.bus.lines.scheduler.next_due(), run.until);
            }
            // Issued once now: from here on, would issuing it again with the same AC change
            // nothing (and answer the same)?
            if !io.is_pure_poll(ir, ac) {
                return Probe::Refused;
            }
        }
        // Back at the head with the registers it started with: one period (of one or more
        // passes) has run. With other registers, go round again.
        if run.regs == at_head {
            skip(run, t0, c0);
            return Probe::Skipped;
        }
    }
    Probe::Refused
}

/// After one idle period that started at `t0` with count `c0` and has just ended at the loop
/// head: period j (j = 0, 1, ...) from here would start at now + j·length with count
/// count + j·n and run to its end, every instruction of it starting before the stop, exactly
/// when it ends by the stop (and within the count limit). Skip those.
fn skip(run: &mut Run, t0: Nanos, c0: u64) {
    let period = run.now - t0;
    let n = run.count - c0;
    // A stop at "never" (no event, no limit) is a hang; skipping towards half the range of
    // Nanos (292 years) keeps every later addition from overflowing.
    let horizon = run.stop_at.min(Nanos::MAX / 2);
    if period == 0 || horizon <= run.now {
        return;
    }
    let mut k = (horizon - run.now) / period;
    if run.counted {
        k = k.min((run.count_limit - run.count) / n);
    }
    run.now += k * period;
    run.count += k * n;
    run.skipped += k * n;
}
