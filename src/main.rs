//! manip8: run the 1968 PDP-8/I and, in time, Whitney's supervisory-controlled manipulator.
//!
//! The binary is the only part of the project that touches the host: files, the terminal, the
//! wall clock. Everything it runs lives in the library crates (`pdp8`, `pal8`,
//! `rig`, `table`).

/// A line to standard error, like `eprintln!`, but a closed standard error (`2>&1 | head`)
/// loses the line instead of panicking.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr().lock(), $($arg)*);
    }};
}

/// Text to standard error, like `eprint!`, ignoring a closed standard error (as [`say!`]).
macro_rules! say_raw {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stderr().lock(), $($arg)*);
    }};
}

mod atomic_file;
mod cli;
mod demo;
mod experiment;
mod firmware_cmd;
mod ford_frames;
mod formal;
mod input;
mod monitor;
mod numbers;
mod octal;
mod report;
mod run_cmd;
mod session;
mod signals;
mod svg;
mod tape_cmd;
mod terminal;
mod text_file;
mod tui;

use std::process::ExitCode;

use clap::Parser;

use cli::{Cli, Command};

/// Exit status for bad input (unreadable or malformed files, bad arguments).
pub const EXIT_BAD_INPUT: u8 = 2;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Some(Command::Tape(args)) => tape_cmd::run(&args),
        Some(Command::Run(args)) => run_cmd::run(&args),
        Some(Command::Demo(args)) => demo::run(&args),
        Some(Command::Firmware(args)) => firmware_cmd::run(&args),
        Some(Command::Experiment(args)) => experiment::run(&args),
        Some(Command::Formal(args)) => formal::run(&args),
        None => run_cmd::run_default(),
    };
    match result {
        Ok(code) => code,
        // The reader of standard output has gone (`manip8 demo | head`): nothing is wrong, and
        // nobody is left to read about it.
        Err(error) if is_broken_pipe(&error) => ExitCode::SUCCESS,
        Err(error) => {
            report_error(&error);
            ExitCode::from(EXIT_BAD_INPUT)
        }
    }
}

/// Whether `error` comes from writing to a pipe whose reader has closed it.
fn is_broken_pipe(error: &anyhow::Error) -> bool {
    error.chain().any(|cause| {
        cause
            .downcast_ref::<std::io::Error>()
            .is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// Prints an error and its causes the way a command-line user expects: one line per cause.
#[allow(clippy::print_stderr)] // the binary's job is to talk to the user
fn report_error(error: &anyhow::Error) {
    say!("manip8: error: {error}");
    for cause in error.chain().skip(1) {
        say!("  caused by: {cause}");
    }
}
