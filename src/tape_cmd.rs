//! `manip8 tape`: load paper tapes into core and run them on the console.

use std::path::Path;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use pdp8::machine::MachineOptions;
use pdp8::system::System;
use pdp8::tape::{self, Format, Image};
use pdp8::time::format_seconds;

use crate::cli::{RunArgs, TapeArgs};
use crate::input::expand_escapes;
use crate::monitor::{self, Monitor, Symbols};
use crate::session::{self, Ended, Keyboard, Outcome, SessionOptions};

/// Exit status when a limit stopped the run.
const EXIT_LIMIT: u8 = 3;

/// Runs `manip8 tape`.
pub fn run(args: &TapeArgs) -> Result<ExitCode> {
    let mut system = System::new(MachineOptions {
        model: args.model.into(),
        eae: args.eae,
    });
    let mut monitor = Monitor::new(Symbols::new());
    prepare(&mut system, &mut monitor, args)?;
    if let Some(script) = &args.do_file {
        return monitor::run_script_file(&mut system, &mut monitor, args, script);
    }
    system.machine.load_address(args.start);
    system.machine.set_switches(args.sr);
    // `manip8 tape --tui` without a tape is an 8/I at power-on: stopped, for the front panel.
    if !(args.tui && args.files.is_empty()) {
        system.machine.start();
    }
    if args.tui {
        let limits = crate::tui::tape_console::Limits {
            time: args.run.limit_time,
            instructions: args.run.limit_instructions,
        };
        let ended = crate::tui::tape_console::run(&mut system, &mut monitor, limits)?;
        monitor.detach_all(&mut system)?;
        report(&system, ended);
        return Ok(exit_code(ended.outcome));
    }
    let options = session_options(&args.run, args.cont)?;
    let terminal = matches!(options.keyboard, Keyboard::Terminal(_));
    let ended = session::run(
        &mut system,
        options,
        &mut std::io::stdout().lock(),
        &mut std::io::stderr().lock(),
    )?;
    if ended.outcome == Outcome::Interrupted && terminal {
        // Ctrl-E at the terminal: the monitor's prompt, SIMH's way.
        monitor.stopped(&mut system, ended, &mut std::io::stdout())?;
        monitor::interactive(&mut system, &mut monitor, args, &mut None)?;
        monitor.detach_all(&mut system)?;
        report(&system, ended);
        return Ok(ExitCode::SUCCESS);
    }
    monitor.detach_all(&mut system)?;
    report(&system, ended);
    Ok(exit_code(ended.outcome))
}

/// Loads or boots the tapes, reads the symbols and attaches the readers and punch, as the
/// options say.
#[allow(clippy::print_stderr)] // what the bootstrap did is for the user
pub fn prepare(system: &mut System, monitor: &mut Monitor, args: &TapeArgs) -> Result<()> {
    if let Some(file) = &args.symbols {
        monitor.symbols = Symbols::read(file)?;
    }
    if let Some(loader) = &args.boot {
        monitor.bin_loader = Some(loader.clone());
        if !args.files.is_empty() {
            let log = monitor::boot_files(system, args.reader.into(), loader, &args.files)?;
            say!("manip8: {log}");
        }
    } else {
        for file in &args.files {
            load_tape_sections(system, file, args.all_sections)?;
        }
    }
    monitor.attach_options(system, args.ptr.as_deref(), args.ptp.as_deref())
}

/// Runs a session with the host's standard output as the teleprinter and standard error for
/// the trace, reports how it ended, and gives the exit status.
pub fn run_on_console(system: &mut System, options: SessionOptions) -> Result<ExitCode> {
    let ended = session::run(
        system,
        options,
        &mut std::io::stdout().lock(),
        &mut std::io::stderr().lock(),
    )?;
    report(system, ended);
    Ok(exit_code(ended.outcome))
}

/// Reads one tape and deposits its words in core, as a loader would (DEC's BIN loader reads a
/// BIN tape's first section and halts).
pub fn load_tape(system: &mut System, file: &Path) -> Result<()> {
    load_tape_sections(system, file, false)
}

/// Reads one tape and deposits its words in core: a BIN tape's first section, or with `all`
/// every section in turn (DEC's BIN loader with CONT pressed at each halt). A tape with more
/// sections than are loaded gets a note saying so.
#[allow(clippy::print_stderr)] // notes about the tape are for the user
pub fn load_tape_sections(system: &mut System, file: &Path, all: bool) -> Result<()> {
    let bytes = std::fs::read(file).with_context(|| format!("cannot read {}", file.display()))?;
    if crate::text_file::is_text(&bytes) {
        bail!("{}: not a paper tape: the file is text", file.display());
    }
    let (loaded, sections) = if all {
        tape::load_all_sections(&bytes)
    } else {
        tape::load(&bytes).map(|t| (t, 1))
    }
    .with_context(|| format!("{}: not a loadable tape", file.display()))?;
    if loaded.format == Format::Unknown {
        bail!("{}: neither a BIN nor a RIM tape", file.display());
    }
    check_field_0(file, &loaded.image)?;
    for note in &loaded.notes {
        say!("manip8: {}: note: {note}", file.display());
    }
    let on_tape = if all {
        sections
    } else {
        tape::section_count(&bytes)
    };
    if on_tape > sections {
        say!(
            "manip8: {}: note: the tape has {on_tape} BIN sections; only the first was loaded \
             (--all-sections loads them all, --boot reads them through DEC's BIN loader)",
            file.display()
        );
    }
    let words: Vec<(u16, u16)> = pdp8::loaders::image_words(&loaded.image).collect();
    system.machine.load_image(&words);
    Ok(())
}

/// Refuses an image from `file` with words outside field 0: this machine has 4K words.
pub fn check_field_0(file: &Path, image: &Image) -> Result<()> {
    if let Some(field) = image.fields().into_iter().find(|f| *f != 0) {
        bail!(
            "{}: has words for memory field {field}, but this machine has 4K words (field 0 only)",
            file.display()
        );
    }
    Ok(())
}

/// Builds the session's options; the keyboard is `--input`, else the host's ([`Keyboard::host`]).
pub fn session_options(run: &RunArgs, cont: u32) -> Result<SessionOptions> {
    session_options_with(run, cont, |run| match &run.input {
        Some(text) => Ok(Keyboard::Script(
            expand_escapes(text)
                .map_err(anyhow::Error::msg)
                .context("--input")?,
        )),
        None => Keyboard::host(),
    })
}

/// Builds the session's options with the keyboard `keyboard` chooses.
pub fn session_options_with(
    run: &RunArgs,
    cont: u32,
    keyboard: impl FnOnce(&RunArgs) -> Result<Keyboard>,
) -> Result<SessionOptions> {
    let keyboard = keyboard(run)?;
    let until = run
        .until
        .as_deref()
        .map(expand_escapes)
        .transpose()
        .map_err(anyhow::Error::msg)
        .context("--until")?;
    Ok(SessionOptions {
        realtime: run.realtime,
        until,
        limit_instructions: run.limit_instructions,
        limit_time: run.limit_time,
        trace: run.trace,
        cont,
        keyboard,
    })
}

/// The one line on standard error that says how the run ended.
#[allow(clippy::print_stderr)]
pub fn report(system: &System, ended: Ended) {
    let m = &system.machine;
    let cpu = m.cpu();
    let why = ended.outcome.describe();
    // Start on a line of its own if the program left the teleprinter mid-line.
    let fresh_line = if ended.mid_line { "\n" } else { "" };
    say!(
        "{fresh_line}{why} at PC={:04o} AC={:04o} L={} MQ={:04o} after {} instructions, {} s emulated",
        cpu.pc,
        cpu.ac,
        u8::from(cpu.link),
        cpu.mq,
        m.instructions(),
        format_seconds(m.now())
    );
}

/// 0 for a halt, the `--until` text, or a script that ran to its end; 3 for a limit.
pub fn exit_code(outcome: Outcome) -> ExitCode {
    match outcome {
        Outcome::Halted
        | Outcome::Until
        | Outcome::InputUsedUp
        | Outcome::Interrupted
        | Outcome::Breakpoint
        | Outcome::Quit { .. } => ExitCode::SUCCESS,
        // As a shell reports a process a signal ended: 128 + the signal's number.
        Outcome::Signal(stop) => ExitCode::from(stop.exit_status()),
        Outcome::InstructionLimit | Outcome::TimeLimit => ExitCode::from(EXIT_LIMIT),
    }
}
