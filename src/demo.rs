//! `manip8 demo`: boot the console-teletype demonstration program, at the real machine's speed.
//!
//! The program is PAL-8 source in `firmware/demo/`, assembled by pal8 when manip8 is built
//! and embedded in the binary: a banner at ten characters a second, then an echo of what is
//! typed, all in emulated 1968 time.

use std::io::IsTerminal;
use std::process::ExitCode;

use anyhow::{Context, Result};
use pdp8::machine::MachineOptions;
use pdp8::system::System;

use crate::cli::DemoArgs;
use crate::session::{Keyboard, SessionOptions};
use crate::tape_cmd::run_on_console;
use crate::terminal::RawTerminal;

/// The demonstration's memory image, assembled at build time (address, word).
const DEMO_IMAGE: &[(u16, u16)] = include!(concat!(env!("OUT_DIR"), "/demo_image.rs"));
/// Its start address.
const DEMO_START: u16 = include!(concat!(env!("OUT_DIR"), "/demo_start.rs"));

/// Runs the demonstration.
#[allow(clippy::print_stderr)]
pub fn run(args: &DemoArgs) -> Result<ExitCode> {
    let mut system = System::new(MachineOptions::default());
    system.machine.load_image(DEMO_IMAGE);
    system.machine.load_address(DEMO_START);
    system.machine.start();
    let interactive = std::io::stdin().is_terminal();
    let keyboard = if interactive {
        eprint!("manip8: PDP-8/I demonstration at {DEMO_START:04o}. Type to it; ^E stops.\r\n");
        Keyboard::Terminal(RawTerminal::open()?)
    } else {
        let mut text = String::new();
        std::io::Read::read_to_string(&mut std::io::stdin(), &mut text)
            .context("reading the keyboard script from standard input (UTF-8 text)")?;
        Keyboard::Script(text.replace("\r\n", "\r").replace('\n', "\r"))
    };
    let options = SessionOptions {
        realtime: interactive && !args.fast,
        until: None,
        limit_instructions: None,
        limit_time: None,
        trace: false,
        cont: 0,
        keyboard,
    };
    run_on_console(&mut system, options)
}
