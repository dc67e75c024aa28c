//! [`RigSystem`]: the standard PDP-8/I ([`pdp8::system::System`]) with the rig attached, a
//! scripted operator at the teletype, and the transcript of the session.
//!
//! The scripted operator types its next line (followed by RETURN, code 0215) whenever the
//! program is waiting for keyboard input that is not coming ([`Teletype::input_wanted`]); the
//! console's wake-on-input makes the run loop return at that moment, so the line is typed at
//! the exact emulated time the program started to wait. Every printed character is kept with
//! the emulated time it finished printing. Nothing here looks at the host clock: pacing a run
//! to real time is the host's business.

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

/// The PDP-8/I with its standard peripherals and the rig on codes 30–33, 53, 54.
#[derive(Debug)]
pub struct RigSystem<P: Plant + 'static> {
    /// The standard configuration (machine, console, reader, punch, line clock).
    pub system: System,
    /// The rig device.
    pub rig: DeviceHandle<Rig<P>>,
    script: VecDeque<String>,
    transcript: Transcript,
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
    /// [`Rig::resync`], or flip the Touch switch).
    pub fn with_rig<R>(&mut self, f: impl FnOnce(&mut Rig<P>, &mut Bus<'_>) -> R) -> R {
        self.system.machine.with_device(self.rig, f)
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

    /// Runs until emulated time `t`, a HLT or a breakpoint, typing script lines as the program
    /// asks for them. Returns [`StopReason::TimeLimit`], [`StopReason::Halted`] or
    /// [`StopReason::Breakpoint`]. A halted processor lets time pass to `t` (devices and
    /// the plant keep going), as [`Machine::run`] does.
    pub fn run_until(&mut self, t: Nanos) -> StopReason {
        loop {
            self.feed_script();
            let reason = self.system.machine.run(RunLimit::until(t));
            self.drain_output();
            match reason {
                StopReason::DeviceRequest(_) => continue,
                other => return other,
            }
        }
    }

    /// Runs for `duration` more nanoseconds; see [`RigSystem::run_until`].
    pub fn run_for(&mut self, duration: Nanos) -> StopReason {
        self.run_until(self.now().saturating_add(duration))
    }

    fn feed_script(&mut self) {
        if self.console().input_wanted()
            && let Some(line) = self.script.pop_front()
        {
            self.type_text(&format!("{line}\n"));
        }
    }

    fn drain_output(&mut self) {
        let console = self.system.console;
        let printed = self.system.machine.device_mut(console).take_printed();
        for p in printed {
            self.transcript.push(TranscriptEntry::Printed {
                at: p.at,
                code: p.code,
            });
        }
    }
}
