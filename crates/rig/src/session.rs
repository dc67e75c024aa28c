//! [`RigSystem`]: the standard PDP-8/I ([`pdp8::system::System`]) with the rig attached, a
//! scripted operator at the teletype, and the transcript of the session.
//!
//! The scripted operator types its next line (followed by RETURN, code 0215) when the program
//! is waiting for keyboard input that is not coming ([`Teletype::input_wanted`]; the console's
//! wake-on-input makes the run loop return at that moment) and, by default
//! ([`OperatorPacing::Quiet`]), the teletype has then been silent for half a second, as an
//! operator who reads the answer before typing; [`OperatorPacing::Immediate`] types at once.
//! Every printed character is kept with the emulated time it finished printing, every typed
//! line with the time it was typed. Nothing here looks at the host clock: pacing a run to real
//! time is the host's business.

use std::collections::VecDeque;

use pdp8::device::Bus;
use pdp8::devices::Teletype;
use pdp8::loaders::image_words;
use pdp8::machine::{DeviceHandle, Machine, MachineOptions, RunLimit, StopReason};
use pdp8::system::System;
use pdp8::tape::Image;
use pdp8::time::Nanos;

use crate::plant::Plant;
use crate::rig::{Rig, RigOptions};

/// One line of the session's transcript.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum TranscriptEntry {
    /// The printer finished a character at `at` (the full 8-bit code the program sent).
    Printed {
        /// When the character finished printing.
        at: Nanos,
        /// The code, parity bit included.
        code: u8,
    },
    /// The operator typed `text` (queued on the keyboard) at `at`.
    Typed {
        /// When the text was queued.
        at: Nanos,
        /// What was typed, as given (a line from the script ends with `'\n'`, sent as RETURN).
        text: String,
    },
}

/// Everything printed and typed in a session, in the order it happened.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Transcript {
    entries: Vec<TranscriptEntry>,
}

impl Transcript {
    /// All entries in order.
    pub fn entries(&self) -> &[TranscriptEntry] {
        &self.entries
    }

    /// The printed characters with their times.
    pub fn printed(&self) -> impl Iterator<Item = (Nanos, u8)> + '_ {
        self.entries.iter().filter_map(|e| match e {
            TranscriptEntry::Printed { at, code } => Some((*at, *code)),
            TranscriptEntry::Typed { .. } => None,
        })
    }

    /// The printed text as a string: codes taken as 7-bit ASCII, line feed as `'\n'`, carriage
    /// return, NUL and RUBOUT (paper-tape leader and fill) left out.
    pub fn text(&self) -> String {
        self.printed()
            .filter_map(|(_, code)| match code & 0o177 {
                0 | 0o15 | 0o177 => None,
                c => Some(char::from(c)),
            })
            .collect()
    }

    fn push(&mut self, entry: TranscriptEntry) {
        self.entries.push(entry);
    }
}

/// Why [`RigSystem::run_script`] returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SessionStop {
    /// The program waits for keyboard input and the script is used up.
    ScriptDone,
    /// The processor halted.
    Halted,
    /// The deadline was reached first.
    Deadline,
    /// The next instruction is at a breakpoint.
    Breakpoint(u16),
}

/// The PDP-8/I with its standard peripherals and the rig on codes 30–33, 53, 54.
#[derive(Debug)]
pub struct RigSystem<P: Plant + 'static> {
    /// The standard configuration (machine, console, reader, punch, line clock).
    pub system: System,
    /// The rig device.
    pub rig: DeviceHandle<Rig<P>>,
    script: VecDeque<String>,
    transcript: Transcript,
    pacing: OperatorPacing,
    /// Since when the program has been waiting for input, as the operator saw it.
    wanted_since: Option<Nanos>,
    /// When the last character finished printing.
    last_print: Option<Nanos>,
}

/// When the scripted operator types its next line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OperatorPacing {
    /// As soon as the program waits for input ([`Teletype::input_wanted`]): the program has
    /// polled the keyboard and found nothing, or has just taken the last queued character (so
    /// a program that reads a line and then answers gets the next line as type-ahead).
    Immediate,
    /// Once the program has been waiting for input and the teletype has printed nothing for
    /// this long, as an operator who reads the answer before typing (and may type `H` while
    /// the jaws move). The default is 0.5 s.
    Quiet(Nanos),
    /// As [`OperatorPacing::Quiet`], and the jaws have not moved for that long either: an
    /// operator who watches the motion finish before typing the next command.
    Settled(Nanos),
}

impl Default for OperatorPacing {
    fn default() -> Self {
        OperatorPacing::Quiet(500 * pdp8::time::MILLISECOND)
    }
}

/// What the operator does at a look at the teletype.
enum Operator {
    /// Nothing is wanted.
    Wait,
    /// Type (or, with no script left, the dialogue is over).
    Ready,
    /// Look again at this time.
    LookAt(Nanos),
}

/// How one turn of the session loop ended.
enum Slice {
    Continue,
    ScriptDone,
    Stopped(StopReason),
}

impl<P: Plant + 'static> RigSystem<P> {
    /// A PDP-8/I (no EAE) with the rig around `plant`.
    pub fn new(plant: P, options: RigOptions) -> Self {
        Self::with_machine(plant, options, MachineOptions::default())
    }

    /// Like [`RigSystem::new`] on a machine built with `machine`.
    pub fn with_machine(plant: P, options: RigOptions, machine: MachineOptions) -> Self {
        let mut system = System::new(machine);
        // The standard system leaves codes 30-33, 53 and 54 free, so this cannot clash.
        let rig = system
            .machine
            .add_device(Rig::new(plant, options))
            .expect("the rig's codes are free on the standard system");
        let console = system.console;
        system.machine.device_mut(console).set_wake_on_input(true);
        RigSystem {
            system,
            rig,
            script: VecDeque::new(),
            transcript: Transcript::default(),
            pacing: OperatorPacing::default(),
            wanted_since: None,
            last_print: None,
        }
    }

    /// The machine.
    pub fn machine(&self) -> &Machine {
        &self.system.machine
    }

    /// The machine, writable (switches, panel keys, memory).
    pub fn machine_mut(&mut self) -> &mut Machine {
        &mut self.system.machine
    }

    /// Emulated time.
    pub fn now(&self) -> Nanos {
        self.system.machine.now()
    }

    /// The rig device.
    pub fn rig(&self) -> &Rig<P> {
        self.system.machine.device(self.rig)
    }

    /// The plant.
    pub fn plant(&self) -> &P {
        self.rig().plant()
    }

    /// Calls `f` with the rig and a bus at the current time (to change the plant and then
    /// [`Rig::resync`], or flip the Touch switch). The rig is brought up to the current time
    /// first ([`Rig::resync`] before `f`): an idle plant is advanced over the idle gap before
    /// `f` changes it, so a change that makes it move (a fault injected into the table, say)
    /// is stepped from now on, not over the gap in the past.
    pub fn with_rig<R>(&mut self, f: impl FnOnce(&mut Rig<P>, &mut Bus<'_>) -> R) -> R {
        self.system.machine.with_device(self.rig, |rig, bus| {
            rig.resync(bus);
            f(rig, bus)
        })
    }

    /// The console teletype.
    pub fn console(&self) -> &Teletype {
        self.system.console()
    }

    /// Deposits the field-0 words of `image` (a 4K machine has only field 0).
    pub fn load_image(&mut self, image: &Image) {
        let words: Vec<(u16, u16)> = image_words(image).collect();
        self.system.machine.load_image(&words);
    }

    /// Deposits `words` from `origin`.
    pub fn load_words(&mut self, origin: u16, words: &[u16]) {
        self.system.machine.load_words(origin, words);
    }

    /// LOAD ADD `address`, START: clears AC, L and the interrupt system, initializes the I/O
    /// bus (every device, the rig included) and sets RUN.
    pub fn start(&mut self, address: u16) {
        let m = &mut self.system.machine;
        m.load_address(address);
        m.start();
    }

    /// Appends lines for the scripted operator; each is typed, followed by RETURN, the next
    /// time the program waits for input.
    pub fn script_lines<I, S>(&mut self, lines: I)
    where
        I: IntoIterator<Item = S>,
        S: Into<String>,
    {
        self.script.extend(lines.into_iter().map(Into::into));
    }

    /// How many script lines are still to be typed.
    pub fn pending_script(&self) -> usize {
        self.script.len()
    }

    /// Types `text` on the console keyboard now (recorded in the transcript); returns how many
    /// key presses were queued.
    pub fn type_text(&mut self, text: &str) -> usize {
        let at = self.now();
        self.transcript.push(TranscriptEntry::Typed {
            at,
            text: text.to_string(),
        });
        self.system.type_text(text)
    }

    /// The transcript so far.
    pub fn transcript(&self) -> &Transcript {
        &self.transcript
    }

    /// How the scripted operator paces its lines.
    pub fn set_operator_pacing(&mut self, pacing: OperatorPacing) {
        self.pacing = pacing;
    }

    /// The scripted operator's pacing.
    pub fn operator_pacing(&self) -> OperatorPacing {
        self.pacing
    }

    /// Runs until emulated time `t`, a HLT or a breakpoint, typing script lines as the program
    /// asks for them. Returns [`StopReason::TimeLimit`], [`StopReason::Halted`] or
    /// [`StopReason::Breakpoint`]. A halted processor lets time pass to `t` (devices and
    /// the plant keep going), as [`Machine::run`] does.
    pub fn run_until(&mut self, t: Nanos) -> StopReason {
        loop {
            match self.run_slice(t, false) {
                Slice::Continue | Slice::ScriptDone => continue,
                Slice::Stopped(reason) => return reason,
            }
        }
    }

    /// Runs for `duration` more nanoseconds; see [`RigSystem::run_until`].
    pub fn run_for(&mut self, duration: Nanos) -> StopReason {
        self.run_until(self.now().saturating_add(duration))
    }

    /// Runs the scripted dialogue to its end: like [`RigSystem::run_until`] with `deadline`,
    /// but also returns [`SessionStop::ScriptDone`] when the script has no line left and the
    /// operator would type the next one (the program waits for input and, with
    /// [`OperatorPacing::Quiet`], the teletype has been quiet for that long; with
    /// [`OperatorPacing::Immediate`], as soon as the program has taken the last line). The
    /// program and the plant may still have work to do.
    pub fn run_script(&mut self, deadline: Nanos) -> SessionStop {
        loop {
            match self.run_slice(deadline, true) {
                Slice::Continue => continue,
                Slice::ScriptDone => return SessionStop::ScriptDone,
                Slice::Stopped(StopReason::Halted) => return SessionStop::Halted,
                Slice::Stopped(StopReason::Breakpoint(a)) => return SessionStop::Breakpoint(a),
                Slice::Stopped(_) => return SessionStop::Deadline,
            }
        }
    }

    /// One turn of the session loop: let the operator act, then run the machine until `t` or
    /// the operator's next look at the teletype.
    fn run_slice(&mut self, t: Nanos, stop_when_done: bool) -> Slice {
        let mut look_again = None;
        match self.operator() {
            Operator::Ready => {
                if let Some(line) = self.script.pop_front() {
                    self.type_text(&format!("{line}\n"));
                    self.wanted_since = None;
                } else if stop_when_done {
                    return Slice::ScriptDone;
                }
            }
            Operator::LookAt(at) if !self.script.is_empty() || stop_when_done => {
                look_again = Some(at);
            }
            _ => {}
        }
        let until = look_again.map_or(t, |at| at.min(t));
        let reason = self.system.machine.run(RunLimit::until(until));
        self.drain_output();
        match reason {
            StopReason::DeviceRequest(_) => Slice::Continue,
            StopReason::TimeLimit if self.now() < t => Slice::Continue,
            other => Slice::Stopped(other),
        }
    }

    /// What the operator does now.
    fn operator(&mut self) -> Operator {
        let now = self.now();
        if !self.console().input_wanted() {
            self.wanted_since = None;
            return Operator::Wait;
        }
        let since = *self.wanted_since.get_or_insert(now);
        let (quiet, settled) = match self.pacing {
            OperatorPacing::Immediate => return Operator::Ready,
            OperatorPacing::Quiet(q) => (q, false),
            OperatorPacing::Settled(q) => (q, true),
        };
        let quiet = quiet.max(1);
        if self.console().printer_busy() {
            return Operator::LookAt(now + quiet);
        }
        // An operator waits for the jaws to come to rest, not only for the teletype to fall
        // silent: the rig knows the tick of the last pulse exactly, so the decision does not
        // depend on how often the host looks in.
        let last_motion = if settled {
            self.rig().state().last_pulse_at.unwrap_or(0)
        } else {
            0
        };
        let ready_at = since.max(self.last_print.unwrap_or(0)).max(last_motion) + quiet;
        if now >= ready_at {
            Operator::Ready
        } else {
            Operator::LookAt(ready_at)
        }
    }

    fn drain_output(&mut self) {
        let console = self.system.console;
        let printed = self.system.machine.device_mut(console).take_printed();
        for p in printed {
            self.last_print = Some(p.at);
            self.transcript.push(TranscriptEntry::Printed {
                at: p.at,
                code: p.code,
            });
        }
    }
}
