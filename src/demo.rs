//! `manip8 demo`: show a new user the thesis's film, or (`--echo`) the console-teletype
//! demonstration.
//!
//! The film is `manip8 run` on the `film` scenario with the built-in planner and the film's
//! dialogue (`firmware/scripts/film.txt`, embedded) typed by the scripted operator: name block A
//! and pick it up, carry it to (8, 14), go for (10, 3) and meet the unknown block (named B1),
//! go for (14, 14) and feel along the unknown wall (four `W`s), pick B1 up and carry it to
//! (3, 3). It goes through `run_cmd::run_with`, so what it prints is exactly what
//! `manip8 run --scenario film --script firmware/scripts/film.txt` prints, and at a terminal it
//! is the same operator's console as `manip8 run --tui`.
//!
//! `--doorway` is Chapter V's blocked doorway the same way: `manip8 run --scenario figure13
//! --walls-known --script firmware/scripts/figure13-dw.txt --end-quiet 60` (the blocks named, IS,
//! DW with Figure 13's places: the answer typed, then executed; docs/chapter5.md).
//!
//! The echo demonstration is PAL-8 source in `firmware/demo/`, assembled by pal8 when manip8 is
//! built and embedded in the binary: a banner at ten characters a second, then an echo of what
//! is typed, all in emulated 1968 time.

use std::io::IsTerminal;
use std::process::ExitCode;

use anyhow::{Result, bail};
use pdp8::machine::MachineOptions;
use pdp8::system::System;

use crate::cli::{DemoArgs, RunCmdArgs};
use crate::run_cmd::{Operator, run_with};
use crate::session::{Keyboard, SessionOptions};
use crate::tape_cmd::run_on_console;
use crate::tui::Speed;

/// The echo demonstration's memory image, assembled at build time (address, word).
const DEMO_IMAGE: &[(u16, u16)] = include!(concat!(env!("OUT_DIR"), "/demo_image.rs"));
/// Its start address.
const DEMO_START: u16 = include!(concat!(env!("OUT_DIR"), "/demo_start.rs"));
/// The film's dialogue: the operator's lines, one a line.
pub(crate) const FILM_SCRIPT: &str = include_str!("../firmware/scripts/film.txt");
/// Chapter V's blocked doorway on `figure13`: the operator's lines.
const DOORWAY_SCRIPT: &str = include_str!("../firmware/scripts/figure13-dw.txt");
/// How long the doorway's run waits, quiet, before it ends: DW's search is about 39 s of PDP-8
/// time with nothing typed (docs/chapter5.md), so the default 5 s would end it mid-search.
const DOORWAY_END_QUIET: pdp8::time::Nanos = 60 * pdp8::time::SECOND;

/// Runs `manip8 demo`.
pub fn run(args: &DemoArgs) -> Result<ExitCode> {
    if args.echo { echo(args) } else { film(args) }
}

/// The film: `manip8 run` with its defaults (the planner on `film`), the embedded script, at
/// the chosen speed, in the console when standard output is a terminal; with `--doorway` the
/// same for Chapter V's blocked doorway on `figure13`.
#[allow(clippy::print_stderr)]
fn film(args: &DemoArgs) -> Result<ExitCode> {
    let mut run = RunCmdArgs::defaults();
    let (script, what) = if args.doorway {
        if !crate::firmware_cmd::planner_has_chapter5() {
            bail!(
                "--doorway: this build's planner has no Chapter V (its sources are not in \
                 firmware/planner/order.txt; docs/chapter5.md)"
            );
        }
        run.scenario = "figure13".to_string();
        run.walls_known = true;
        run.end_quiet = DOORWAY_END_QUIET;
        (
            DOORWAY_SCRIPT,
            "Whitney's planner with Chapter V on the figure13 table types and executes the \
             blocked doorway (firmware/scripts/figure13-dw.txt)",
        )
    } else {
        (
            FILM_SCRIPT,
            "Whitney's planner on the film table plays the film's dialogue \
             (firmware/scripts/film.txt)",
        )
    };
    let speed = if args.fast {
        None
    } else if args.realtime {
        Some(1.0)
    } else {
        Some(args.speed)
    };
    let tui = !args.no_tui && std::io::stdout().is_terminal();
    run.speed = speed;
    run.tui = tui;
    run.no_tui = !tui;
    if !tui {
        let pace = speed.map_or("as fast as the host allows".to_string(), |n| {
            if n == 1.0 {
                "in real time".to_string()
            } else {
                format!("at {n}× real time")
            }
        });
        say!("manip8 demo: {what} {pace}.");
    }
    run_with(
        &run,
        Operator {
            script: Some(script.to_string()),
            console_speed: Some(speed.map_or(Speed::Max, Speed::Times)),
        },
    )
}

/// The console-teletype echo demonstration, at the real machine's speed (or `--fast`).
#[allow(clippy::print_stderr)]
fn echo(args: &DemoArgs) -> Result<ExitCode> {
    let mut system = System::new(MachineOptions::default());
    system.machine.load_image(DEMO_IMAGE);
    system.machine.load_address(DEMO_START);
    system.machine.start();
    let interactive = std::io::stdin().is_terminal();
    if interactive {
        say_raw!("manip8: PDP-8/I demonstration at {DEMO_START:04o}. Type to it; ^E stops.\r\n");
    }
    let keyboard = Keyboard::host()?;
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
