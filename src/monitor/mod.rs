//! The monitor: SIMH's habits for the PDP-8/I on this machine. Ctrl-E (SIMH's WRU) stops a
//! running program and gives a `manip8>` prompt; `manip8 tape --do FILE` runs the same
//! commands from a file. EXAMINE and DEPOSIT (registers too, instructions assembled by pal8,
//! symbols from PAL-8 source or `pal8 --json`), BREAK/NOBREAK, STEP, GO, CONT, SHOW HISTORY and
//! TIME, ATTACH/DETACH of the readers and punches, BOOT, LOAD, SAVE/RESTORE, SEND, HELP, QUIT
//! (docs/console.md#the-monitor).
//!
//! It is one layer over the machine's panel, trace and loader API (`pdp8::panel`,
//! `pdp8::trace`, `pdp8::loaders`) that works on any [`System`]: `manip8 tape`'s and the rig's
//! (`RigSystem::system`). It never runs the machine itself except for STEP and BOOT, which run
//! exact instruction counts and the loaders; GO and CONT hand the machine back to the caller's
//! session loop ([`Flow::Run`]), so a stopped and continued program runs exactly as one never
//! stopped.

mod parse;
pub mod save;
pub mod symbols;

use std::fmt::Write as _;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use pdp8::loaders::{self, Reader};
use pdp8::machine::{RunLimit, StopReason};
use pdp8::system::System;
use pdp8::time::format_seconds;

use crate::cli::TapeArgs;
use crate::input::expand_escapes;
use crate::session::{self, Ended, Keyboard, Outcome, printable};
use parse::{Register, Target};
pub use symbols::Symbols;

/// A paper-tape unit the monitor can attach a file to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// The PR8/I high-speed reader (300 frames/s).
    Ptr,
    /// The PP8/I high-speed punch (50 frames/s).
    Ptp,
    /// The ASR-33's reader, through the KL8/I (10 frames/s).
    TtyReader,
    /// The ASR-33's punch (10 frames/s, what the teletype prints).
    TtyPunch,
}

impl Unit {
    /// The unit called `word` (SIMH's names, any case).
    pub fn named(word: &str) -> Result<Unit> {
        Ok(match word.to_ascii_uppercase().as_str() {
            "PTR" => Unit::Ptr,
            "PTP" => Unit::Ptp,
            "TTYREADER" | "TTR" => Unit::TtyReader,
            "TTYPUNCH" | "TTP" => Unit::TtyPunch,
            _ => bail!("{word:?}: the units are PTR, PTP, TTYREADER and TTYPUNCH"),
        })
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Unit::Ptr => "PTR",
            Unit::Ptp => "PTP",
            Unit::TtyReader => "TTYREADER",
            Unit::TtyPunch => "TTYPUNCH",
        }
    }

    fn index(self) -> usize {
        self as usize
    }

    /// The reader this unit is, for BOOT.
    fn reader(self) -> Option<Reader> {
        match self {
            Unit::Ptr => Some(Reader::HighSpeed),
            Unit::TtyReader => Some(Reader::LowSpeed),
            _ => None,
        }
    }
}

/// What the caller should do after a command.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    /// Read the next command.
    Next,
    /// Run the machine (it has been started or continued) in the session loop, then come back.
    Run,
    /// Leave.
    Quit,
}

/// The monitor's state between commands.
#[derive(Debug, Default)]
pub struct Monitor {
    /// The program's symbols.
    pub symbols: Symbols,
    /// The file attached to each unit.
    attached: [Option<PathBuf>; 4],
    /// Text SEND queued for the keyboard of the next run.
    pending_input: String,
    /// The BIN loader tape BOOT reads (`--boot`, or BOOT's second word).
    pub bin_loader: Option<PathBuf>,
    /// Text EXPECT waits for: the next run stops once the teleprinter has printed it.
    pending_expect: Option<String>,
    /// The prompt's command history, kept from one prompt to the next.
    history: Vec<String>,
}

impl Monitor {
    /// A monitor with these symbols.
    pub fn new(symbols: Symbols) -> Monitor {
        Monitor {
            symbols,
            ..Monitor::default()
        }
    }

    /// Takes the text EXPECT waits for, for the next run.
    pub fn take_expect(&mut self) -> Option<String> {
        self.pending_expect.take()
    }

    /// Takes the keyboard text SEND queued, for the next run.
    pub fn take_input(&mut self) -> Option<String> {
        (!self.pending_input.is_empty()).then(|| std::mem::take(&mut self.pending_input))
    }

    /// Attaches `file` to `unit`: a reader gets the tape (and, the ASR-33's, is switched on);
    /// a punch is switched on and its file created empty.
    pub fn attach(&mut self, system: &mut System, unit: Unit, file: &Path) -> Result<()> {
        self.detach(system, unit)?;
        match unit {
            Unit::Ptr | Unit::TtyReader => {
                let bytes = std::fs::read(file)
                    .with_context(|| format!("cannot read {}", file.display()))?;
                let reader = unit.reader().expect("a reader");
                loaders::mount_tape(system, reader, bytes);
            }
            Unit::Ptp | Unit::TtyPunch => {
                std::fs::write(file, [])
                    .with_context(|| format!("cannot create {}", file.display()))?;
                if unit == Unit::TtyPunch {
                    let tty = system.console;
                    system.machine.device_mut(tty).set_punch_on(true);
                }
            }
        }
        self.attached[unit.index()] = Some(file.to_path_buf());
        Ok(())
    }

    /// Attaches the command line's `--ptr` and `--ptp` files.
    pub fn attach_options(
        &mut self,
        system: &mut System,
        ptr: Option<&Path>,
        ptp: Option<&Path>,
    ) -> Result<()> {
        if let Some(file) = ptr {
            self.attach(system, Unit::Ptr, file)?;
        }
        if let Some(file) = ptp {
            self.attach(system, Unit::Ptp, file)?;
        }
        Ok(())
    }

    /// Writes what the punches have punched since the last flush to their files.
    pub fn flush_punches(&mut self, system: &mut System) -> Result<()> {
        for unit in [Unit::Ptp, Unit::TtyPunch] {
            let Some(path) = &self.attached[unit.index()] else {
                continue;
            };
            let frames = match unit {
                Unit::Ptp => system.machine.device_mut(system.punch).take_punched(),
                _ => system.machine.device_mut(system.console).take_punched(),
            };
            if frames.is_empty() {
                continue;
            }
            let mut f = std::fs::OpenOptions::new()
                .append(true)
                .open(path)
                .with_context(|| format!("cannot open {}", path.display()))?;
            f.write_all(&frames)
                .with_context(|| format!("writing {}", path.display()))?;
        }
        Ok(())
    }

    /// Detaches `unit`: a punch's last frames go to its file; a reader's tape is taken out.
    pub fn detach(&mut self, system: &mut System, unit: Unit) -> Result<()> {
        self.flush_punches(system)?;
        if self.attached[unit.index()].take().is_none() {
            return Ok(());
        }
        match unit {
            Unit::Ptr => loaders::mount_tape(system, Reader::HighSpeed, Vec::new()),
            Unit::TtyReader => {
                let tty = system.console;
                system.machine.with_device(tty, |t, bus| {
                    t.load_reader_tape(Vec::new(), bus);
                    t.set_reader_on(false, bus);
                });
            }
            Unit::TtyPunch => system
                .machine
                .device_mut(system.console)
                .set_punch_on(false),
            Unit::Ptp => {}
        }
        Ok(())
    }

    /// Detaches every unit (at the end of a run, so that the punches' files are complete).
    pub fn detach_all(&mut self, system: &mut System) -> Result<()> {
        for unit in [Unit::Ptr, Unit::Ptp, Unit::TtyReader, Unit::TtyPunch] {
            self.detach(system, unit)?;
        }
        Ok(())
    }

    /// Runs one command line, writing what it says to `out`.
    pub fn execute(
        &mut self,
        system: &mut System,
        line: &str,
        out: &mut dyn Write,
    ) -> Result<Flow> {
        let words = parse::words(line)?;
        let Some((verb, args)) = words.split_first() else {
            return Ok(Flow::Next);
        };
        let mut text = String::new();
        let flow = self.command(system, &verb.to_ascii_uppercase(), args, &mut text)?;
        out.write_all(text.as_bytes())
            .context("writing the monitor's output")?;
        out.flush().context("writing the monitor's output")?;
        Ok(flow)
    }

    fn command(
        &mut self,
        system: &mut System,
        verb: &str,
        args: &[String],
        out: &mut String,
    ) -> Result<Flow> {
        let pc = system.machine.cpu().pc;
        match verb {
            "E" | "EX" | "EXAMINE" => {
                let symbolic = args.iter().any(|a| a.eq_ignore_ascii_case("-m"));
                let items: Vec<&String> = args.iter().filter(|a| !a.starts_with('-')).collect();
                if items.is_empty() {
                    bail!("EXAMINE what? (an address, a range a-b, a symbol or a register)");
                }
                for item in items {
                    let target = parse::target(item, &self.symbols, pc)?;
                    self.examine(system, target, symbolic, out);
                }
            }
            "D" | "DEP" | "DEPOSIT" => {
                let [what, value @ ..] = args else {
                    bail!("DEPOSIT what? (DEPOSIT address|register value)");
                };
                if value.is_empty() {
                    bail!("DEPOSIT {what}: no value");
                }
                let value = value.join(" ");
                match parse::target(what, &self.symbols, pc)? {
                    Target::Register(r) => {
                        let v = self.value(system, &value, pc)?;
                        deposit_register(system, r, v)?;
                    }
                    Target::Memory(a, b) => {
                        for addr in a..=b {
                            let v = self.value(system, &value, addr)?;
                            system.machine.write(addr, v);
                        }
                    }
                }
            }
            "B" | "BREAK" => {
                if args.is_empty() {
                    bail!("BREAK where? (an address or a symbol)");
                }
                for a in args {
                    let a = parse::address(a, &self.symbols, pc)?;
                    system.machine.set_breakpoint(a);
                }
            }
            "NOB" | "NOBREAK" => {
                if args.len() == 1 && args[0].eq_ignore_ascii_case("ALL") {
                    for a in 0..=0o7777 {
                        system.machine.clear_breakpoint(a);
                    }
                } else if args.is_empty() {
                    bail!("NOBREAK where? (an address, a symbol or ALL)");
                }
                for a in args.iter().filter(|a| !a.eq_ignore_ascii_case("ALL")) {
                    let a = parse::address(a, &self.symbols, pc)?;
                    system.machine.clear_breakpoint(a);
                }
            }
            "S" | "STEP" => {
                let n =
                    match args {
                        [] => 1,
                        [n] => n.parse::<u64>().ok().filter(|n| *n > 0).with_context(|| {
                            format!("STEP {n}: a count of instructions (decimal)")
                        })?,
                        _ => bail!("STEP [n]"),
                    };
                self.step(system, n, out)?;
            }
            "G" | "GO" | "RUN" => {
                let start = match args {
                    [] => pc,
                    [a] => parse::address(a, &self.symbols, pc)?,
                    _ => bail!("GO [address]"),
                };
                system.machine.load_address(start);
                system.machine.start();
                return Ok(Flow::Run);
            }
            "C" | "CONT" | "CONTINUE" => {
                if !args.is_empty() {
                    bail!("CONT takes no arguments (GO address starts somewhere else)");
                }
                system.machine.cont();
                return Ok(Flow::Run);
            }
            "SH" | "SHOW" => self.show(system, args, out)?,
            "SET" => match args {
                [what, n] if what.eq_ignore_ascii_case("HISTORY") => {
                    let n: usize = n
                        .parse()
                        .with_context(|| format!("SET HISTORY {n}: a count (decimal)"))?;
                    if n == 0 {
                        system.machine.disable_history();
                    } else {
                        system.machine.enable_history(n);
                    }
                }
                _ => bail!("SET HISTORY n (0 turns it off)"),
            },
            "AT" | "ATTACH" => {
                let [unit, file] = args else {
                    bail!("ATTACH unit file (units: PTR, PTP, TTYREADER, TTYPUNCH)");
                };
                self.attach(system, Unit::named(unit)?, Path::new(file))?;
            }
            "DET" | "DETACH" => {
                let [unit] = args else {
                    bail!("DETACH unit|ALL");
                };
                if unit.eq_ignore_ascii_case("ALL") {
                    self.detach_all(system)?;
                } else {
                    self.detach(system, Unit::named(unit)?)?;
                }
            }
            "BOOT" => {
                let (unit, loader) = match args {
                    [unit] => (Unit::named(unit)?, self.bin_loader.clone()),
                    [unit, loader] => (Unit::named(unit)?, Some(PathBuf::from(loader))),
                    _ => bail!("BOOT PTR|TTYREADER [bin-loader-tape]"),
                };
                let reader = unit.reader().context("BOOT reads from PTR or TTYREADER")?;
                let loader = loader
                    .context("BOOT needs DEC's BIN loader tape: BOOT unit FILE, or --boot FILE")?;
                let Some(tape) = self.attached[unit.index()].clone() else {
                    bail!("BOOT {}: attach the tape to boot first", unit.name());
                };
                let log = boot_files(system, reader, &loader, &[tape])?;
                self.attached[unit.index()] = None;
                let _ = writeln!(out, "{log}");
            }
            "LOAD" => {
                let all = args.iter().any(|a| a.eq_ignore_ascii_case("-a"));
                let files: Vec<&String> = args.iter().filter(|a| !a.starts_with('-')).collect();
                if files.is_empty() {
                    bail!("LOAD [-a] file... (-a: every BIN section)");
                }
                for f in files {
                    crate::tape_cmd::load_tape_sections(system, Path::new(f), all)?;
                }
            }
            "SAVE" => {
                let [file] = args else { bail!("SAVE file") };
                let text = save::Saved::of(&system.machine).to_text();
                std::fs::write(file, text).with_context(|| format!("cannot write {file}"))?;
            }
            "RESTORE" => {
                let [file] = args else { bail!("RESTORE file") };
                let text =
                    std::fs::read_to_string(file).with_context(|| format!("cannot read {file}"))?;
                let saved = save::Saved::parse(&text).with_context(|| file.clone())?;
                saved
                    .restore(&mut system.machine)
                    .with_context(|| file.clone())?;
            }
            "SYMBOLS" => {
                let [file] = args else {
                    bail!("SYMBOLS file.pa|file.json")
                };
                self.symbols = Symbols::read(Path::new(file))?;
                let _ = writeln!(out, "{} symbols", self.symbols.len());
            }
            "SEND" => {
                let [text] = args else {
                    bail!("SEND \"text\" (escapes \\r, \\n, \\NNN as --input)")
                };
                let text = expand_escapes(text).map_err(anyhow::Error::msg)?;
                self.pending_input.push_str(&text);
            }
            "EXPECT" => {
                let [text] = args else {
                    bail!("EXPECT \"text\": the next GO or CONT stops once it is printed")
                };
                let text = expand_escapes(text).map_err(anyhow::Error::msg)?;
                if text.is_empty() {
                    bail!("EXPECT needs a text to wait for");
                }
                self.pending_expect = Some(text);
            }
            "ECHO" => {
                let _ = writeln!(out, "{}", args.join(" "));
            }
            "H" | "HELP" | "?" => out.push_str(HELP),
            "Q" | "QUIT" | "EXIT" | "BYE" => return Ok(Flow::Quit),
            _ => bail!("unknown command {verb:?} (HELP lists them)"),
        }
        Ok(Flow::Next)
    }

    /// A value to deposit: octal, or an instruction assembled by pal8 at `address` with the
    /// program's symbols.
    fn value(&self, system: &System, text: &str, address: u16) -> Result<u16> {
        if let Ok(v) = parse::octal(text) {
            return Ok(v);
        }
        let options = disasm_options(&system.machine);
        let mut source = String::new();
        for (name, value) in pdp8::disasm::extra_symbols(&options) {
            let _ = writeln!(source, "{name}={value:o}");
        }
        source.push_str(&self.symbols.equates());
        let _ = write!(source, "*{address:o}\n{text}\n$\n");
        let asm = pal8::assemble(
            &[pal8::Source::new("deposit", source)],
            &pal8::Options::default(),
        );
        if let Some(d) = asm
            .diagnostics
            .iter()
            .find(|d| d.severity == pal8::Severity::Error)
        {
            bail!("{text:?} does not assemble: {}", d.message);
        }
        let words: Vec<_> = asm.image.field_words(0).collect();
        match words.as_slice() {
            [(a, w)] if *a == address => Ok(*w),
            [] => bail!("{text:?} assembles to no word"),
            _ => bail!("{text:?} needs more than one word (a literal or a link): deposit octal"),
        }
    }

    fn examine(&self, system: &System, target: Target, symbolic: bool, out: &mut String) {
        let m = &system.machine;
        match target {
            Target::Register(r) => {
                let cpu = m.cpu();
                let v = match r {
                    Register::Pc => cpu.pc,
                    Register::Ac => cpu.ac,
                    Register::L => u16::from(cpu.link),
                    Register::Mq => cpu.mq,
                    Register::Sr => cpu.sr,
                    Register::Ion => u16::from(cpu.ion),
                    Register::Ma => m.ma(),
                    Register::Mb => m.mb(),
                    // The 8/I's IR holds the opcode only (bits 0-2; MB has the rest).
                    Register::Ir => m.ir() & 0o7000,
                };
                let _ = writeln!(out, "{}:\t{v:04o}", r.name());
            }
            Target::Memory(a, b) => {
                for addr in a..=b {
                    let w = m.read(addr);
                    let label = self
                        .symbols
                        .label(addr)
                        .map_or(String::new(), |l| format!(" {l},"));
                    if symbolic {
                        let text = self.disassemble(m, w, addr);
                        let _ = writeln!(out, "{addr:04o}:{label}\t{w:04o}\t{text}");
                    } else {
                        let _ = writeln!(out, "{addr:04o}:{label}\t{w:04o}");
                    }
                }
            }
        }
    }

    /// The disassembly of `word` at `address`, its operand named by the program's label.
    pub fn disassemble(&self, m: &pdp8::machine::Machine, word: u16, address: u16) -> String {
        let text = pdp8::disasm::disassemble_with(word, address, &disasm_options(m));
        if word >> 9 >= 6 {
            return text;
        }
        let operand = if word & 0o200 != 0 {
            (address & 0o7600) | (word & 0o177)
        } else {
            word & 0o177
        };
        match (self.symbols.label(operand), text.rsplit_once(' ')) {
            (Some(label), Some((head, tail))) if parse::octal(tail).ok() == Some(operand) => {
                format!("{head} {label}")
            }
            _ => text,
        }
    }

    fn step(&self, system: &mut System, n: u64, out: &mut String) -> Result<()> {
        let m = &mut system.machine;
        // The machine's slow path (the one history recording takes) keeps the IR up to date,
        // the fast loop does not: with a one-entry history for the STEP, `E IR` and the front
        // panel's IR lamps show the last instruction stepped. The same instructions run in the
        // same time either way.
        let borrowed_history = m.history().is_none();
        if borrowed_history {
            m.enable_history(1);
        }
        m.cont();
        let mut left = n;
        let reason = loop {
            let before = m.instructions();
            let r = m.run(RunLimit::instructions(left));
            left = left.saturating_sub(m.instructions() - before);
            match r {
                StopReason::DeviceRequest(_) if left > 0 => {}
                r => break r,
            }
        };
        m.stop();
        if borrowed_history {
            m.disable_history();
        }
        let printed = take_printed(system);
        out.push_str(&printed);
        if !printed.is_empty() && !printed.ends_with('\n') {
            out.push('\n');
        }
        let why = match reason {
            StopReason::Halted => "HALT instruction, ",
            StopReason::Breakpoint(_) => "Breakpoint, ",
            _ => "",
        };
        let _ = writeln!(out, "{why}{}", self.where_now(system));
        Ok(())
    }

    /// `PC: 0201 (JMP 0200)  AC=0000 L=0 MQ=0000`: where the machine is, SIMH's way.
    pub fn where_now(&self, system: &System) -> String {
        let m = &system.machine;
        let cpu = m.cpu();
        let next = self.disassemble(m, m.read(cpu.pc), cpu.pc);
        format!(
            "PC: {:04o} ({next})  AC={:04o} L={} MQ={:04o}",
            cpu.pc,
            cpu.ac,
            u8::from(cpu.link),
            cpu.mq
        )
    }

    fn show(&self, system: &System, args: &[String], out: &mut String) -> Result<()> {
        let m = &system.machine;
        let Some(what) = args.first() else {
            bail!("SHOW HISTORY [n] | TIME | BREAK | ATTACH | REGISTERS");
        };
        match what.to_ascii_uppercase().as_str() {
            "HIST" | "HISTORY" => {
                let n = match args.get(1) {
                    Some(n) => n
                        .parse::<usize>()
                        .with_context(|| format!("SHOW HISTORY {n}: a count (decimal)"))?,
                    None => usize::MAX,
                };
                let Some(history) = m.history() else {
                    bail!("the history is off: SET HISTORY n first");
                };
                let skip = history.len().saturating_sub(n);
                let _ = writeln!(out, "       time (ns)   PC   L  AC   MQ   IR   instruction");
                for e in history.entries().skip(skip) {
                    let text = self.disassemble(m, e.ir, e.pc);
                    let ea = e.ea.map_or(String::new(), |a| format!("  EA={a:04o}"));
                    let _ = writeln!(
                        out,
                        "{:>16}  {:04o} {} {:04o} {:04o} {:04o} {text}{ea}",
                        e.time,
                        e.pc,
                        u8::from(e.link),
                        e.ac,
                        e.mq,
                        e.ir
                    );
                }
            }
            "TIME" => {
                let _ = writeln!(
                    out,
                    "{} instructions, {} s emulated ({} ns)",
                    m.instructions(),
                    format_seconds(m.now()),
                    m.now()
                );
            }
            "BREAK" | "BREAKS" => {
                let list: Vec<String> = (0..=0o7777u16)
                    .filter(|a| m.is_breakpoint(*a))
                    .map(|a| match self.symbols.label(a) {
                        Some(l) => format!("{a:04o} ({l})"),
                        None => format!("{a:04o}"),
                    })
                    .collect();
                if list.is_empty() {
                    out.push_str("no breakpoints\n");
                } else {
                    let _ = writeln!(out, "{}", list.join(" "));
                }
            }
            "ATTACH" | "UNITS" => {
                for unit in [Unit::Ptr, Unit::Ptp, Unit::TtyReader, Unit::TtyPunch] {
                    let file = self.attached[unit.index()]
                        .as_ref()
                        .map_or("not attached".to_string(), |p| p.display().to_string());
                    let _ = writeln!(out, "{:<10} {file}", unit.name());
                }
            }
            "REG" | "REGISTERS" | "CPU" => {
                let _ = writeln!(out, "{}", self.where_now(system));
            }
            _ => bail!("SHOW HISTORY [n] | TIME | BREAK | ATTACH | REGISTERS"),
        }
        Ok(())
    }

    /// Says why a run stopped, SIMH's way, and flushes the punches.
    pub fn stopped(
        &mut self,
        system: &mut System,
        ended: Ended,
        out: &mut dyn Write,
    ) -> Result<()> {
        self.flush_punches(system)?;
        let why = match ended.outcome {
            Outcome::Halted => "HALT instruction",
            Outcome::Breakpoint => "Breakpoint",
            Outcome::Interrupted => "Simulation stopped",
            Outcome::Until => "Expected text printed",
            Outcome::InstructionLimit => "Instruction limit",
            Outcome::TimeLimit => "Time limit",
            Outcome::InputUsedUp => "Waiting for input (none left to type)",
            Outcome::Quit { .. } => "Quit at the console",
            Outcome::Signal(_) => "Stopped by a signal",
        };
        let fresh = if ended.mid_line { "\n" } else { "" };
        writeln!(out, "{fresh}{why}, {}", self.where_now(system))
            .context("writing the monitor's output")?;
        Ok(())
    }
}

/// Takes what the teleprinter has printed, as text.
fn take_printed(system: &mut System) -> String {
    let codes = system.machine.device_mut(system.console).take_output();
    codes
        .into_iter()
        .filter_map(printable)
        .map(char::from)
        .collect()
}

fn deposit_register(system: &mut System, r: Register, v: u16) -> Result<()> {
    let cpu = system.machine.cpu_mut();
    match r {
        Register::Pc => cpu.pc = v,
        Register::Ac => cpu.ac = v,
        Register::L => cpu.link = v & 1 != 0,
        Register::Mq => cpu.mq = v,
        Register::Sr => cpu.sr = v,
        Register::Ion => cpu.ion = v & 1 != 0,
        Register::Ma | Register::Mb | Register::Ir => {
            bail!(
                "{} shows what the machine did; it cannot be deposited",
                r.name()
            )
        }
    }
    Ok(())
}

fn disasm_options(m: &pdp8::machine::Machine) -> pdp8::disasm::Options {
    pdp8::disasm::Options::for_features(m.features())
}

/// What a bootstrap did, for the user.
pub struct BootSummary {
    log: loaders::BootLog,
    reader: Reader,
    loader: PathBuf,
    tapes: Vec<PathBuf>,
}

impl std::fmt::Display for BootSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let reader = match self.reader {
            Reader::LowSpeed => "the ASR-33 reader",
            Reader::HighSpeed => "the PR8/I",
        };
        write!(
            f,
            "booted: RIM loader toggled in at 7756, {} read through {reader}",
            self.loader.display()
        )?;
        for (tape, n) in self.tapes.iter().zip(&self.log.sections) {
            let s = if *n == 1 { "" } else { "s" };
            write!(f, ", {} ({n} section{s})", tape.display())?;
        }
        write!(
            f,
            "; the BIN loader halted with AC=0000 after each; {} s emulated",
            format_seconds(self.log.took)
        )
    }
}

/// Boots from files: the RIM loader toggled in, `loader` read through `reader`, then each of
/// `tapes` read by it (CONT at each halt with a good checksum).
pub fn boot_files(
    system: &mut System,
    reader: Reader,
    loader: &Path,
    tapes: &[PathBuf],
) -> Result<BootSummary> {
    let read = |p: &Path| std::fs::read(p).with_context(|| format!("cannot read {}", p.display()));
    let loader_bytes = read(loader)?;
    let tape_bytes = tapes.iter().map(|t| read(t)).collect::<Result<Vec<_>>>()?;
    let log = loaders::boot(system, reader, loader_bytes, tape_bytes)
        .with_context(|| format!("booting with {}", loader.display()))?;
    Ok(BootSummary {
        log,
        reader,
        loader: loader.to_path_buf(),
        tapes: tapes.to_vec(),
    })
}

/// The HELP text.
const HELP: &str = "\
EXAMINE|E [-m] what...   octal address, a-b range, symbol[+n], . (PC), or a register
                         PC AC L MQ SR ION MA MB IR; -m disassembles (with labels)
DEPOSIT|D what value     octal, or an instruction (D 200 TAD I 10), or a register (D SR 7777)
BREAK|B addr...          stop before the instruction at addr runs; NOBREAK addr...|ALL
STEP|S [n]               run n instructions (1), then show PC
GO|G [addr]              LOAD ADD addr (or PC) and START; CONT|C continues
SHOW HISTORY [n]         the last n instructions with registers and emulated times
                         (SET HISTORY n records the last n; 0 turns it off)
SHOW TIME|BREAK|ATTACH|REGISTERS
ATTACH unit file         PTR (PR8/I), PTP (PP8/I), TTYREADER, TTYPUNCH (ASR-33); DETACH unit|ALL
BOOT PTR|TTYREADER [bin] toggle in the RIM loader, read DEC's BIN loader tape (or --boot's),
                         then the tape attached to the unit; halts at 7701
LOAD [-a] file...        BIN (first section; -a every section) or RIM, straight into core
SAVE file / RESTORE file core and registers (docs/console.md: manip8-save 1)
SYMBOLS file             labels from PAL-8 source (.pa) or pal8 --json output
SEND \"text\"              type text on the keyboard during the next GO or CONT
EXPECT \"text\"            the next GO or CONT stops once the teleprinter has printed text
ECHO text, HELP, QUIT    ; starts a comment. Ctrl-E stops a running program.
";

/// Runs `manip8 tape --do FILE`: the commands of the file in order, each GO or CONT running
/// the machine in the console session until it stops; at the end of the file, the prompt when
/// standard input is a terminal, else the end.
pub fn run_script_file(
    system: &mut System,
    monitor: &mut Monitor,
    args: &TapeArgs,
    script: &Path,
) -> Result<ExitCode> {
    let text = std::fs::read_to_string(script)
        .with_context(|| format!("cannot read {}", script.display()))?;
    let mut first_input = args.run.input.clone();
    let mut out = std::io::stdout();
    for (i, line) in text.lines().enumerate() {
        let flow = monitor
            .execute(system, line, &mut out)
            .with_context(|| format!("{}:{}: {}", script.display(), i + 1, line.trim()))?;
        match flow {
            Flow::Next => {}
            Flow::Quit => return finish(system, monitor),
            Flow::Run => {
                if run_session(system, monitor, args, &mut first_input)? == Flow::Quit {
                    return finish(system, monitor);
                }
            }
        }
    }
    if std::io::stdin().is_terminal() {
        interactive(system, monitor, args, &mut first_input)?;
    }
    finish(system, monitor)
}

fn finish(system: &mut System, monitor: &mut Monitor) -> Result<ExitCode> {
    monitor.detach_all(system)?;
    Ok(ExitCode::SUCCESS)
}

/// Runs the machine in the console session after GO or CONT; a Ctrl-E at the terminal opens
/// the prompt.
fn run_session(
    system: &mut System,
    monitor: &mut Monitor,
    args: &TapeArgs,
    first_input: &mut Option<String>,
) -> Result<Flow> {
    loop {
        let mut options = crate::tape_cmd::session_options_with(&args.run, 0, |_| {
            if let Some(text) = first_input.take() {
                return Ok(Keyboard::Script(
                    expand_escapes(&text)
                        .map_err(anyhow::Error::msg)
                        .context("--input")?,
                ));
            }
            if let Some(text) = monitor.take_input() {
                return Ok(Keyboard::Script(text));
            }
            if std::io::stdin().is_terminal() {
                Keyboard::host()
            } else {
                Ok(Keyboard::Script(String::new()))
            }
        })?;
        options.cont = 0;
        if let Some(text) = monitor.take_expect() {
            options.until = Some(text);
        }
        let ended = session::run(
            system,
            options,
            &mut std::io::stdout().lock(),
            &mut std::io::stderr().lock(),
        )?;
        monitor.stopped(system, ended, &mut std::io::stdout())?;
        if ended.outcome != Outcome::Interrupted || !std::io::stdin().is_terminal() {
            return Ok(Flow::Next);
        }
        if prompt(system, monitor)? == Flow::Quit {
            return Ok(Flow::Quit);
        }
    }
}

/// The prompt and the runs it starts, until QUIT or the end of input.
pub fn interactive(
    system: &mut System,
    monitor: &mut Monitor,
    args: &TapeArgs,
    first_input: &mut Option<String>,
) -> Result<()> {
    while prompt(system, monitor)? == Flow::Run {
        if run_session(system, monitor, args, first_input)? == Flow::Quit {
            break;
        }
    }
    Ok(())
}

/// The `manip8>` prompt at the terminal (rustyline: line editing and history) until a command
/// runs the machine ([`Flow::Run`]: the caller's session loop runs it) or QUIT or the end of
/// input ([`Flow::Quit`]).
pub fn prompt(system: &mut System, monitor: &mut Monitor) -> Result<Flow> {
    let mut editor =
        rustyline::DefaultEditor::new().context("opening the terminal for the prompt")?;
    for line in &monitor.history {
        let _ = editor.add_history_entry(line.as_str());
    }
    let mut out = std::io::stdout();
    loop {
        let line = match editor.readline("manip8> ") {
            Ok(line) => line,
            Err(rustyline::error::ReadlineError::Interrupted) => continue,
            Err(rustyline::error::ReadlineError::Eof) => return Ok(Flow::Quit),
            Err(e) => return Err(e).context("reading a command"),
        };
        if !line.trim().is_empty() {
            let _ = editor.add_history_entry(line.as_str());
            monitor.history.push(line.clone());
        }
        match monitor.execute(system, &line, &mut out) {
            Ok(Flow::Next) => {}
            Ok(flow) => return Ok(flow),
            Err(e) => {
                let _ = writeln!(out, "?{e:#}");
            }
        }
    }
}

/// A stopped session the monitor can hand back to its own loop: `manip8 run`'s rig.
pub trait Resume {
    /// The machine and its standard devices.
    fn system(&mut self) -> &mut System;
    /// Runs the session on from where it stopped (the terminal in raw mode again).
    fn resume(&mut self) -> Result<Ended>;
}

/// The monitor after a Ctrl-E in `manip8 run` without the console: the prompt, and each GO or
/// CONT resumes the rig's own session loop, until a run ends some other way or QUIT. Returns
/// how the last run ended.
pub fn after_interrupt(
    target: &mut dyn Resume,
    monitor: &mut Monitor,
    mut ended: Ended,
) -> Result<Ended> {
    loop {
        monitor.stopped(target.system(), ended, &mut std::io::stdout())?;
        if prompt(target.system(), monitor)? != Flow::Run {
            return Ok(ended);
        }
        ended = target.resume()?;
        if !matches!(ended.outcome, Outcome::Interrupted | Outcome::Breakpoint) {
            return Ok(ended);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pdp8::machine::MachineOptions;
    use proptest::prelude::*;

    fn system() -> System {
        let mut s = System::new(MachineOptions::default());
        s.machine.load_image(&[(0o200, 0o7001), (0o201, 0o5200)]);
        s
    }

    #[test]
    fn step_runs_exact_instruction_counts_without_changing_time_rules() {
        let mut s = system();
        let mut m = Monitor::default();
        let mut out = Vec::new();
        m.execute(&mut s, "D PC 200", &mut out).unwrap();
        m.execute(&mut s, "STEP 5", &mut out).unwrap();
        assert_eq!(s.machine.instructions(), 5);
        // IAC 1.5 µs, JMP 1.5 µs: five instructions, 7.5 µs.
        assert_eq!(s.machine.now(), 7_500);
        assert_eq!(s.machine.cpu().ac, 3);
        assert!(!s.machine.is_running());
        // The IR (E IR, the panel's lamps) holds the last instruction stepped, the IAC, not
        // the JMP about to be fetched; the history borrowed for it is given back.
        assert_eq!(s.machine.ir(), 0o7001);
        assert!(s.machine.history().is_none());
        assert_eq!(
            String::from_utf8(out).unwrap(),
            "PC: 0201 (JMP 0200)  AC=0003 L=0 MQ=0000\n"
        );
    }

    #[test]
    fn go_and_cont_hand_the_machine_back_running() {
        let mut s = system();
        let mut m = Monitor::default();
        let mut out = Vec::new();
        assert_eq!(m.execute(&mut s, "GO 200", &mut out).unwrap(), Flow::Run);
        assert!(s.machine.is_running());
        s.machine.stop();
        assert_eq!(m.execute(&mut s, "c", &mut out).unwrap(), Flow::Run);
        assert_eq!(m.execute(&mut s, "quit", &mut out).unwrap(), Flow::Quit);
        assert_eq!(
            m.execute(&mut s, "  ; nothing", &mut out).unwrap(),
            Flow::Next
        );
    }

    const WORDS: &[&str] = &[
        "E", "D", "B", "NOB", "S", "SHOW", "SET", "HISTORY", "TIME", "BREAK", "ALL", "-m", "PC",
        "AC", "L", "MQ", "SR", "MA", "ION", "0", "7", "200", "7777", "10000", "200-210", "210-200",
        ".", ".+3", "TAD", "I", "JMP", "(5)", "\"x\"", "SEND", "EXPECT", "ECHO", "HELP", "ATTACH",
        "PTR", "DETACH", "LOAD", "-a", "SAVE", "RESTORE", "BOOT", "1", "99", "CLA", "CLL", "KSF",
        "x+", "+", "-", ",",
    ];

    proptest! {
        #[test]
        fn any_command_line_is_done_or_refused_without_a_panic(
            line in proptest::collection::vec(proptest::sample::select(WORDS), 0..5)
        ) {
            let line = line.join(" ");
            // Commands that touch files or run the machine at length are left out.
            prop_assume!(!["ATTACH", "LOAD", "SAVE", "RESTORE", "BOOT", "DETACH"]
                .iter()
                .any(|w| line.contains(w)));
            let mut s = system();
            let mut m = Monitor::default();
            let mut out = Vec::new();
            let _ = m.execute(&mut s, &line, &mut out);
        }
    }
}
