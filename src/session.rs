//! Running the machine on the console: printer to the host, keyboard from a script or the
//! terminal, stopping at a HLT, at a text, at a limit, or when a script's input runs out.
//!
//! The loop hands the machine slices of emulated time (only when something on the host side
//! needs a look-in: the terminal, the wall clock, the trace) and otherwise lets it run until a
//! device wakes it: the teletype wakes it on every printed character and when the program starts
//! waiting for a key that no script will supply.

use std::io::{IsTerminal, Read, Write};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use pdp8::devices::teletype::CHARACTER_TIME;
use pdp8::machine::{RunLimit, StopReason};
use pdp8::system::System;
use pdp8::time::{MILLISECOND, Nanos, SECOND};

use crate::terminal::{Key, RawTerminal};

/// Where the console keyboard's characters come from.
pub enum Keyboard {
    /// A fixed text, typed as the program asks for it; the run ends when it is used up and the
    /// program waits for more.
    Script(String),
    /// The host terminal in raw mode (Ctrl-E stops the run, as SIMH's WRU does).
    Terminal(RawTerminal),
}

impl Keyboard {
    /// The host's keyboard: the terminal when standard input is one, else standard input's
    /// text typed ahead, each line break (LF or CR LF) a RETURN.
    pub fn host() -> Result<Keyboard> {
        if std::io::stdin().is_terminal() {
            return Ok(Keyboard::Terminal(RawTerminal::open()?));
        }
        let mut text = String::new();
        std::io::stdin()
            .read_to_string(&mut text)
            .context("reading the keyboard script from standard input (UTF-8 text)")?;
        Ok(Keyboard::Script(
            text.replace("\r\n", "\r").replace('\n', "\r"),
        ))
    }
}

/// What the session should do.
pub struct SessionOptions {
    /// Pace emulated time to the wall clock.
    pub realtime: bool,
    /// Stop once the printer has printed this (7-bit) text.
    pub until: Option<String>,
    /// Stop after this many more instructions.
    pub limit_instructions: Option<u64>,
    /// Stop after this much more emulated time.
    pub limit_time: Option<Nanos>,
    /// Print every instruction to standard error.
    pub trace: bool,
    /// CONT presses left for halts.
    pub cont: u32,
    /// The keyboard.
    pub keyboard: Keyboard,
}

/// Why a session ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// The program halted (after the allowed CONTs).
    Halted,
    /// The printer printed the `until` text.
    Until,
    /// The instruction limit was reached.
    InstructionLimit,
    /// The emulated time limit was reached.
    TimeLimit,
    /// The program wants input and the script has none left.
    InputUsedUp,
    /// The operator pressed Ctrl-E at the terminal.
    Interrupted,
    /// The next instruction is at a breakpoint (the monitor's BREAK).
    Breakpoint,
    /// The operator left the console with this control key (`'Q'` for Ctrl-Q); `halted`: the
    /// processor was halted at the time.
    Quit {
        /// The key's letter.
        key: char,
        /// The processor was halted (Ctrl-S, or a HLT) when the operator left.
        halted: bool,
    },
    /// A signal stopped the run (SIGINT, SIGTERM), or Ctrl-C twice within a second at a
    /// terminal, which stops it as SIGINT does.
    Signal(crate::signals::Stop),
}

impl Outcome {
    /// What stopped the run, for the stop line and the report (`halted`, `stopped by ^E`,
    /// `quit by ^Q`, `stopped by SIGINT`, …).
    pub fn describe(self) -> String {
        match self {
            Outcome::Halted => "halted".into(),
            Outcome::Until => "stopped on the --until text".into(),
            Outcome::InstructionLimit => "instruction limit reached".into(),
            Outcome::TimeLimit => "time limit reached".into(),
            Outcome::InputUsedUp => {
                "stopped: the program wants input and the script is used up".into()
            }
            Outcome::Interrupted => "stopped by ^E".into(),
            Outcome::Quit { key, halted: false } => format!("quit by ^{key} at the console"),
            Outcome::Quit { key, halted: true } => {
                format!("quit by ^{key} at the console, the processor halted")
            }
            Outcome::Signal(stop) => format!("stopped by {}", stop.name()),
            Outcome::Breakpoint => "stopped at a breakpoint".into(),
        }
    }
}

/// How a session ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Ended {
    /// Why.
    pub outcome: Outcome,
    /// The teleprinter's last line was left unfinished (no LINE FEED after it).
    pub mid_line: bool,
}

/// Emulated time per slice when the host must look in regularly (terminal, wall clock).
const SLICE: Nanos = 10 * MILLISECOND;
/// Instructions per slice while tracing (the history holds one slice).
const TRACE_SLICE: u64 = 4096;
/// How long a scripted run waits, once its script is used up and the program has read every
/// character, with the teleprinter silent, before it decides the program is waiting for more
/// (an operator at an ASR-33 waits for the clatter to stop before typing).
const QUIET: Nanos = 2 * SECOND;
/// The control character that stops a terminal session (Ctrl-E, SIMH's WRU).
const STOP_KEY: u8 = 0o005;

/// Runs `system` from its current state under `options`, printing to `out` and tracing to
/// `trace_out`.
pub fn run(
    system: &mut System,
    mut options: SessionOptions,
    out: &mut dyn Write,
    trace_out: &mut dyn Write,
) -> Result<Ended> {
    let tty = system.console;
    let scripted = matches!(options.keyboard, Keyboard::Script(_));
    {
        let console = system.machine.device_mut(tty);
        console.set_wake_on_output(true);
    }
    if let Keyboard::Script(text) = &options.keyboard {
        let accepted = system.type_text(text);
        let total = text.chars().count();
        if accepted < total {
            // The ASR-33 has no key for them; say so rather than lose them silently.
            writeln!(
                trace_out,
                "manip8: {} of the {total} characters to type are not ASR-33 characters \
                 (7-bit ASCII) and were left out",
                total - accepted
            )
            .context("writing a warning")?;
        }
    }
    if options.trace {
        system.machine.enable_history(TRACE_SLICE as usize);
    }
    let time_end = options
        .limit_time
        .map(|t| system.machine.now().saturating_add(t));
    let count_end = options
        .limit_instructions
        .map(|n| system.machine.instructions().saturating_add(n));
    let wall_start = Instant::now();
    let emulated_start = system.machine.now();
    let mut printed = String::new();
    let mut last_output = system.machine.now();

    let outcome = loop {
        // Once a script is used up the host must look in regularly to see the program idle.
        let script_used_up = scripted && system.console().queued_input() == 0;
        let needs_slices = options.realtime || !scripted || script_used_up;
        let m = &mut system.machine;
        let mut limit = RunLimit::none();
        let slice_end = needs_slices.then(|| m.now() + SLICE);
        limit.until = match (slice_end, time_end) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        let mut remaining = count_end.map(|c| c.saturating_sub(m.instructions()));
        if options.trace {
            remaining = Some(remaining.map_or(TRACE_SLICE, |r| r.min(TRACE_SLICE)));
        }
        limit.max_instructions = remaining;
        let before = m.instructions();
        let mut reason = m.run(limit);
        // A slice's end (not the run's limits) just before a breakpoint is the breakpoint.
        let at_limit = time_end.is_some_and(|t| m.now() >= t)
            || count_end.is_some_and(|c| m.instructions() >= c);
        if let (false, Some(a)) = (at_limit, breakpoint_at_slice_end(m, before)) {
            reason = StopReason::Breakpoint(a);
        }

        if options.trace {
            write_trace(system, trace_out)?;
        }
        let printed_now = print_output(system, out, &mut printed, options.until.as_deref())?;
        if printed_now.until_found {
            break Outcome::Until;
        }
        if printed_now.any || system.console().printer_busy() {
            last_output = system.machine.now();
        }
        if let Keyboard::Terminal(terminal) = &options.keyboard {
            let mut stop = None;
            for key in terminal.poll() {
                match key {
                    Key::Code(STOP_KEY) | Key::Closed => stop = stop.or(Some(Outcome::Interrupted)),
                    Key::CtrlCTwice => {
                        stop = stop.or(Some(Outcome::Signal(crate::signals::Stop::CtrlCTwice)));
                    }
                    Key::Code(code) => {
                        system
                            .machine
                            .with_device(tty, |t, bus| t.queue_key(code, bus));
                    }
                }
            }
            if let Some(outcome) = stop {
                break outcome;
            }
        }
        let m = &mut system.machine;
        match reason {
            StopReason::Breakpoint(_) => break Outcome::Breakpoint,
            StopReason::Halted => {
                if options.cont == 0 {
                    break Outcome::Halted;
                }
                options.cont -= 1;
                m.cont();
            }
            StopReason::TimeLimit if time_end.is_some_and(|t| m.now() >= t) => {
                break Outcome::TimeLimit;
            }
            StopReason::InstructionLimit if count_end.is_some_and(|c| m.instructions() >= c) => {
                break Outcome::InstructionLimit;
            }
            _ if script_used_up
                && m.device(tty).input_wanted()
                && m.now().saturating_sub(last_output) >= QUIET =>
            {
                break Outcome::InputUsedUp;
            }
            _ => {}
        }
        if options.realtime {
            let emulated = Duration::from_nanos(system.machine.now() - emulated_start);
            if let Some(ahead) = emulated.checked_sub(wall_start.elapsed()) {
                std::thread::sleep(ahead);
            }
        }
    };

    // Like the real teleprinter, let the character being printed finish -- unless the monitor
    // is to continue the run (Ctrl-E, a breakpoint): it must find the machine as it stopped.
    let resumable = matches!(outcome, Outcome::Interrupted | Outcome::Breakpoint);
    if outcome != Outcome::Until && !resumable && system.console().printer_busy() {
        let t = system.machine.now() + CHARACTER_TIME;
        system.machine.stop();
        system.machine.run(RunLimit::until(t));
        print_output(system, out, &mut printed, None)?;
    }
    out.flush().context("writing the teleprinter output")?;
    Ok(Ended {
        outcome,
        mid_line: !printed.is_empty() && !printed.ends_with('\n'),
    })
}

/// What the ASR-33 prints for `code`: the 7-bit character, parity stripped, or `None` for NUL
/// and RUBOUT (paper-tape leader and fill), which it does not print.
pub fn printable(code: u8) -> Option<u8> {
    match code & 0o177 {
        0 | 0o177 => None,
        c => Some(c),
    }
}

/// What one look at the printer found.
struct Printed {
    /// Something was printed.
    any: bool,
    /// The `until` text has appeared.
    until_found: bool,
}

/// Sends what the printer has finished to `out` (parity stripped; NUL and RUBOUT, which the
/// ASR-33 does not print, dropped; BEL kept) and reports whether `until` has appeared.
fn print_output(
    system: &mut System,
    out: &mut dyn Write,
    printed: &mut String,
    until: Option<&str>,
) -> Result<Printed> {
    let codes = system.machine.device_mut(system.console).take_output();
    if codes.is_empty() {
        return Ok(Printed {
            any: false,
            until_found: false,
        });
    }
    let mut bytes = Vec::with_capacity(codes.len());
    let mut found = false;
    for c in codes.into_iter().filter_map(printable) {
        bytes.push(c);
        printed.push(char::from(c));
        if let Some(text) = until {
            if !found && printed.ends_with(text) {
                found = true;
            }
            // Keep only as much as a match can need.
            if printed.len() > 4 * text.len().max(64) {
                let keep = printed.len() - text.len();
                printed.drain(..keep);
            }
        } else if printed.len() > 256 {
            printed.clear();
        }
    }
    out.write_all(&bytes)
        .context("writing the teleprinter output")?;
    out.flush().context("writing the teleprinter output")?;
    Ok(Printed {
        any: true,
        until_found: found,
    })
}

/// Prints the instructions recorded since the last call, one line each, and empties the history.
fn write_trace(system: &mut System, trace_out: &mut dyn Write) -> Result<()> {
    let m = &mut system.machine;
    let options = disasm_options(m);
    if let Some(history) = m.history() {
        for e in history.entries() {
            let text = pdp8::disasm::disassemble_with(e.ir, e.pc, &options);
            let ea = e.ea.map_or(String::new(), |a| format!("  EA={a:04o}"));
            writeln!(
                trace_out,
                "{:>16} ns  {:04o}  L={} AC={:04o} MQ={:04o}  {:04o}  {text}{ea}",
                e.time,
                e.pc,
                u8::from(e.link),
                e.ac,
                e.mq,
                e.ir
            )
            .context("writing the trace")?;
        }
        let capacity = history.capacity();
        m.enable_history(capacity);
    }
    Ok(())
}

fn disasm_options(m: &pdp8::machine::Machine) -> pdp8::disasm::Options {
    pdp8::disasm::Options::for_features(m.features())
}

/// The breakpoint a slice of a run stopped just before, if any. `Machine::run` stops at a
/// breakpoint it reaches, but runs the instruction at one it *starts* on (so that CONT goes on
/// from a breakpoint): a run cut into slices of emulated time would therefore pass a
/// breakpoint that lay exactly where a slice ended. Every loop that runs the machine in slices
/// asks this after each slice; `before` is the instruction count when the slice began (a slice
/// that ran nothing, as the one that resumes from the breakpoint may, has not reached it).
pub fn breakpoint_at_slice_end(m: &pdp8::machine::Machine, before: u64) -> Option<u16> {
    let pc = m.cpu().pc & 0o7777;
    (m.is_running() && m.instructions() > before && m.is_breakpoint(pc)).then_some(pc)
}

#[cfg(test)]
mod tests {
    use super::*;
    use pdp8::machine::{Machine, RunLimit, StopReason};
    use pdp8::model::Model;

    #[test]
    fn a_breakpoint_where_a_slice_ends_is_not_passed() {
        // TAD 210 (3 µs); JMP 200 (1.5 µs); a breakpoint on the JMP.
        let mut m = Machine::new(Model::Pdp8I);
        m.load_words(0o200, &[0o1210, 0o5200]);
        m.load_address(0o200);
        m.start();
        m.set_breakpoint(0o201);
        // The first slice ends at 3 µs, just before the JMP: the run itself says TimeLimit.
        let before = m.instructions();
        assert_eq!(m.run(RunLimit::until(3_000)), StopReason::TimeLimit);
        assert_eq!(breakpoint_at_slice_end(&m, before), Some(0o201));
        // The next slice, as after CONT, runs the JMP (a run starting on a breakpoint runs it)
        // and nothing is reported for a slice that ran nothing.
        let before = m.instructions();
        assert_eq!(breakpoint_at_slice_end(&m, before), None);
        assert_eq!(m.run(RunLimit::until(9_000)), StopReason::Breakpoint(0o201));
        assert_eq!(m.instructions(), 3);
        // A stopped machine is at no breakpoint.
        m.stop();
        assert_eq!(breakpoint_at_slice_end(&m, 0), None);
    }
}
