//! `manip8 run`: boot a program on the rig (`rig::RigSystem`) with the plotting table of a
//! scenario, let an operator (a script, standard input or the terminal) talk to it through the
//! teletype, and at the end write what really happened.
//!
//! The loop is the rig's own session driver: the scripted operator types a line when the
//! program waits for input and the teletype has been quiet for half a second
//! (`RigSystem::run_script`), every printed and typed character goes into the rig's transcript
//! with its emulated time. It does not reuse `session::run` (the console loop of `manip8 tape`)
//! because that loop types the whole script ahead at once and does not record typed keys; here
//! the terminal's keys go through `RigSystem::type_text`, so they are in the transcript too.
//!
//! The machine runs in slices of emulated time only so that the host can look in: 10 ms when
//! pacing to the wall clock or reading the terminal, 1 s otherwise (output appears as it is
//! printed). Slices never change what the machine does: the rig and the teletype act at exact
//! emulated times, and the operator's decisions are taken at the moments the teletype signals.

use std::io::{IsTerminal, Write};
use std::path::Path;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use pdp8::devices::teletype::CHARACTER_TIME;
use pdp8::machine::StopReason;
use pdp8::time::{MILLISECOND, Nanos, SECOND};
use rig::{OperatorPacing, RigOptions, RigSystem, SessionStop};
use table::{Scenario, Table};

use crate::atomic_file::AtomicFile;
use crate::cli::{Pacing, RunCmdArgs, Switch};
use crate::input::LineSource;
use crate::report::{Report, transcript_json};
use crate::session::{Ended, Outcome, breakpoint_at_slice_end, printable};
use crate::signals::{Signals, Stop};
use crate::svg::Recorder;
use crate::tape_cmd::{check_field_0, exit_code, load_tape, report};
use crate::terminal::{Key, RawTerminal};

/// The planner's memory image (docs/firmware.md), assembled at build time from
/// `firmware/planner/` (address, word).
pub(crate) const PLANNER_IMAGE: &[(u16, u16)] =
    include!(concat!(env!("OUT_DIR"), "/planner_image.rs"));
/// Its start address (5000, as in the thesis).
pub(crate) const PLANNER_START: u16 = include!(concat!(env!("OUT_DIR"), "/planner_start.rs"));
/// The rig demonstration's image.
const RIGDEMO_IMAGE: &[(u16, u16)] = include!(concat!(env!("OUT_DIR"), "/rigdemo_image.rs"));
/// Its start address.
const RIGDEMO_START: u16 = include!(concat!(env!("OUT_DIR"), "/rigdemo_start.rs"));
/// The rig's IOT names, assembled in front of every `.pa` firmware.
const RIGDEFS: &str = include_str!("../firmware/rig-demo/rigdefs.pa");

/// Emulated time per slice when the host must look in often (wall clock, terminal).
const SHORT_SLICE: Nanos = 10 * MILLISECOND;
/// Emulated time per slice otherwise.
const LONG_SLICE: Nanos = SECOND;
/// The control character that stops a terminal session (Ctrl-E, SIMH's WRU).
const STOP_KEY: u8 = 0o005;

/// Where the keyboard's characters come from.
enum Keyboard {
    /// Lines typed by the rig's scripted operator.
    Script,
    /// Lines from standard input (a pipe), typed by the rig's scripted operator as they
    /// arrive: when the operator would type and no line has come, the run waits for one.
    Piped(LineSource),
    /// The host terminal in raw mode.
    Terminal(RawTerminal),
}

/// The firmware once loaded.
struct Firmware {
    /// What to call it in the report.
    label: String,
    /// Where it starts unless `--start` says otherwise.
    start: u16,
}

/// The main job: `manip8 run` with its defaults (the planner on `film`), paced to the wall clock
/// when the operator is at a terminal, so the teletype clatters at ten characters a second.
pub fn run_default() -> Result<ExitCode> {
    let args = RunCmdArgs::defaults();
    let interactive = std::io::stdin().is_terminal();
    // At a terminal the console opens (it explains itself); the bare teletype gets a banner.
    if interactive && !std::io::stdout().is_terminal() {
        #[allow(clippy::print_stderr)]
        {
            say_raw!(
                "manip8: Whitney's planner at 5000 on the film table. Type IS, then FS, then GO \
                 (docs/firmware.md).\r\n"
            );
        }
    }
    run(&RunCmdArgs {
        realtime: interactive,
        ..args
    })
}

/// Runs `manip8 run`.
pub fn run(args: &RunCmdArgs) -> Result<ExitCode> {
    let script = match &args.script {
        Some(path) => Some(
            std::fs::read_to_string(path)
                .with_context(|| format!("cannot read the script {}", path.display()))?,
        ),
        None => None,
    };
    run_with(
        args,
        Operator {
            script,
            console_speed: None,
        },
    )
}

/// What a run takes besides its command line (`args.script` is not read: the lines are here).
pub(crate) struct Operator {
    /// The scripted operator's lines, one a line; `None`: the terminal or standard input.
    pub script: Option<String>,
    /// The console's speed at the start; `None`: `--speed`/`--realtime`, else real time.
    pub console_speed: Option<crate::tui::Speed>,
}

/// Runs `manip8 run` with `args`, the operator given by `operator` (`manip8 demo` plays the
/// film's embedded script through here).
pub(crate) fn run_with(args: &RunCmdArgs, operator: Operator) -> Result<ExitCode> {
    let Operator {
        script,
        console_speed,
    } = operator;
    let (mut scenario, scenario_label) = load_scenario(&args.scenario)?;
    if args.corner_sensors {
        scenario.options.corner_sensors = true;
    }
    let table = Table::new(&scenario).map_err(anyhow::Error::new)?;
    let options = RigOptions {
        touch_switch: args.touch == Switch::On,
        corner_sensors: args.corner_sensors,
        ..RigOptions::default()
    };
    let mut rs = RigSystem::new(table, options);
    rs.set_link_delay(args.link_delay);
    let half_second = 500 * MILLISECOND;
    rs.set_operator_pacing(match args.pacing {
        Pacing::Settled => OperatorPacing::Settled(half_second),
        Pacing::Quiet => OperatorPacing::Quiet(half_second),
        Pacing::Immediate => OperatorPacing::Immediate,
    });
    let firmware = load_firmware(&mut rs, args.firmware.as_deref())?;
    // The monitor (Ctrl-E) and the paper tapes attached to the reader and punch.
    let mut monitor = crate::monitor::Monitor::new(firmware_symbols(args.firmware.as_deref()));
    monitor.attach_options(&mut rs.system, args.ptr.as_deref(), args.ptp.as_deref())?;
    // Open the output files before running, so that a bad path is bad input, not a lost run;
    // each is a temporary until the end, so the previous file stays until the new one is whole.
    let report_file = args.report.as_deref().map(AtomicFile::create).transpose()?;
    let transcript_file = args
        .transcript
        .as_deref()
        .map(AtomicFile::create)
        .transpose()?;
    let svg_file = args.svg.as_deref().map(AtomicFile::create).transpose()?;
    // SIGINT and SIGTERM end the run as Ctrl-E does: the files are still written.
    let signals = Signals::install()?;
    let mut beside =
        crate::ford_frames::prepare(args, &firmware.label, rs.machine_mut(), &scenario)?;

    let tui = args.tui
        || (!args.no_tui
            && script.is_none()
            && std::io::stdin().is_terminal()
            && std::io::stdout().is_terminal());
    let table_size = scenario.table_size;
    let scripted = script.is_some();
    let mut keyboard = match script {
        Some(text) => {
            rs.script_lines(text.lines().map(str::to_string));
            Keyboard::Script
        }
        // The console reads the terminal's keys itself.
        None if tui => Keyboard::Script,
        None if std::io::stdin().is_terminal() => Keyboard::Terminal(RawTerminal::open()?),
        None => Keyboard::Piped(LineSource::spawn(std::io::BufReader::new(std::io::stdin()))),
    };

    // LOAD ADD takes the address from the switches, so set the switch register after it.
    let m = rs.machine_mut();
    m.load_address(args.start.unwrap_or(firmware.start));
    m.set_switches(args.sr);
    m.start();
    let mut watch = args
        .svg_passes
        .is_some()
        .then(|| crate::ford_frames::FordWatch::attach(rs.machine_mut()))
        .transpose()?;
    let speed = if args.realtime { Some(1.0) } else { args.speed };
    // The picture's record: always kept in the console (Ctrl-P draws it), else only for --svg.
    let mut recorder = (tui || svg_file.is_some()).then(|| Recorder::new(&rs, table_size));
    let svg_title = format!("manip8 run: {} on {}", firmware.label, scenario_label);
    let ended = if tui {
        // The console starts at real time unless a speed is given; keys change it.
        let speed = console_speed.unwrap_or(crate::tui::Speed::Times(speed.unwrap_or(1.0)));
        let picture = crate::tui::Picture {
            recorder: recorder.as_mut(),
            path: args.svg.clone(),
            title: svg_title.clone(),
            ford: crate::tui::FordSetup {
                planner: firmware.label == "built-in planner",
                watch: watch.take(),
                dir: args.svg_passes.clone(),
                beside: beside.take(),
                label: scenario_label.clone(),
            },
        };
        // With a script the console says when it is done (the same rule as the bare
        // teletype's end), and keeps running for the operator to look or type on.
        let end_quiet = scripted.then_some(args.end_quiet);
        crate::tui::run(
            &mut rs,
            table_size,
            crate::tui::Options {
                speed,
                limit: args.limit_time,
                end_quiet,
                signals: Some(signals.clone()),
            },
            picture,
            &mut monitor,
        )?
    } else {
        let pace = Pace {
            speed,
            limit: args.limit_time,
            end_quiet: args.end_quiet,
        };
        let ended = drive(
            &mut rs,
            &mut keyboard,
            pace,
            recorder.as_mut(),
            &signals,
            watch.as_mut(),
        )?;
        let stopped = matches!(ended.outcome, Outcome::Interrupted | Outcome::Breakpoint);
        if stopped && matches!(keyboard, Keyboard::Terminal(_)) {
            // Ctrl-E: the monitor's prompt (docs/console.md), which needs the terminal back.
            keyboard = Keyboard::Script;
            let mut target = RigResume {
                rs: &mut rs,
                pace,
                recorder: recorder.as_mut(),
                signals: &signals,
                watch: watch.as_mut(),
            };
            crate::monitor::after_interrupt(&mut target, &mut monitor, ended)?
        } else {
            ended
        }
    };
    drop(keyboard);
    monitor.detach_all(&mut rs.system)?;
    if let (Some(dir), Some(watch)) = (&args.svg_passes, &watch) {
        crate::ford_frames::finish(dir, &scenario_label, watch, beside.as_ref(), args.sr)?;
    }

    let stop = match ended.outcome {
        Outcome::Halted => "halted".to_string(),
        Outcome::InputUsedUp => "script done".to_string(),
        Outcome::TimeLimit => "time limit".to_string(),
        other => other.describe(),
    };
    if let Some(file) = transcript_file {
        file.commit(transcript_json(rs.transcript().entries()).as_bytes())?;
    }
    if let (Some(file), Some(recorder)) = (svg_file, &recorder) {
        file.commit(recorder.svg(&rs, &svg_title).as_bytes())?;
    }
    if let Some(file) = report_file {
        let report = Report::of(&rs, scenario_label, firmware.label, stop);
        file.commit(report.to_json().as_bytes())?;
    }
    report(&rs.system, ended);
    Ok(exit_code(ended.outcome))
}

/// A built-in scenario by name, or a TOML file. A word that names no built-in and does not
/// look like a path is reported as an unknown built-in (the message lists them).
pub(crate) fn load_scenario(arg: &str) -> Result<(Scenario, String)> {
    if table::scenario::BUILTIN_NAMES.contains(&arg) {
        return Ok((Scenario::builtin(arg)?, arg.to_string()));
    }
    let path = Path::new(arg);
    let looks_like_a_file = arg.contains(['/', '.', '\\']) || path.exists();
    if !looks_like_a_file {
        // Scenario::builtin's error names the built-ins.
        return Err(Scenario::builtin(arg).err().map_or_else(
            || anyhow::anyhow!("no scenario {arg:?}"),
            anyhow::Error::new,
        ));
    }
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read the scenario {}", path.display()))?;
    let shown = path.display().to_string();
    let scenario = Scenario::from_toml(&text, &shown)?;
    Ok((scenario, shown))
}

/// Loads the firmware into core: PAL-8 source (assembled with the rig's IOT names in front), a
/// BIN or RIM tape, or the built-in demonstration.
#[allow(clippy::print_stderr)] // the assembler's warnings are for the user
fn load_firmware(rs: &mut RigSystem<Table>, file: Option<&Path>) -> Result<Firmware> {
    // The built-in programs by name (a file of that name, if there is one, wins).
    let file = match file {
        None => Path::new("planner"),
        Some(f) => f,
    };
    let builtin = if file.exists() {
        None
    } else {
        file.to_str()
            .filter(|n| ["planner", "rig-demo"].contains(n))
    };
    match builtin {
        Some("planner") => {
            rs.machine_mut().load_image(PLANNER_IMAGE);
            return Ok(Firmware {
                label: "built-in planner".into(),
                start: PLANNER_START,
            });
        }
        Some(_) => {
            rs.machine_mut().load_image(RIGDEMO_IMAGE);
            return Ok(Firmware {
                label: "built-in rig demonstration".into(),
                start: RIGDEMO_START,
            });
        }
        None => {}
    }
    let label = file.display().to_string();
    let is_source = file
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("pa"));
    if !is_source {
        load_tape(&mut rs.system, file)?;
        return Ok(Firmware {
            label,
            start: 0o200,
        });
    }
    let text =
        std::fs::read_to_string(file).with_context(|| format!("cannot read {}", file.display()))?;
    let sources = [
        pal8::Source::new("rigdefs.pa", RIGDEFS),
        pal8::Source::new(label.clone(), text),
    ];
    let assembly = pal8::assemble(&sources, &pal8::Options::default());
    let messages: Vec<String> = assembly.diagnostics.iter().map(|d| d.render()).collect();
    if assembly.has_errors() {
        bail!(
            "{} does not assemble ({} error{}):\n{}",
            file.display(),
            assembly.error_count(),
            if assembly.error_count() == 1 { "" } else { "s" },
            messages.join("\n")
        );
    }
    for message in &messages {
        say!("{message}");
    }
    check_field_0(file, &assembly.image)?;
    rs.load_image(&assembly.image);
    let start = assembly.symbol("START").map_or(0o200, |s| s.value);
    Ok(Firmware { label, start })
}

/// The monitor's symbols for `--firmware`: the built-in programs' (the planner's by default).
fn firmware_symbols(file: Option<&Path>) -> crate::monitor::Symbols {
    use crate::monitor::Symbols;
    match file.and_then(Path::to_str) {
        None | Some("planner") => Symbols::planner(),
        Some("rig-demo") => Symbols::rig_demo(),
        Some(_) => Symbols::new(),
    }
}

/// The rig's session as the monitor resumes it after a Ctrl-E.
struct RigResume<'a> {
    rs: &'a mut RigSystem<Table>,
    pace: Pace,
    recorder: Option<&'a mut Recorder>,
    signals: &'a Signals,
    /// With `--svg-passes`: Ford's passes go on being recorded after a resume.
    watch: Option<&'a mut crate::ford_frames::FordWatch>,
}

impl crate::monitor::Resume for RigResume<'_> {
    fn system(&mut self) -> &mut pdp8::system::System {
        &mut self.rs.system
    }

    fn resume(&mut self) -> Result<Ended> {
        let mut keyboard = Keyboard::Terminal(RawTerminal::open()?);
        drive(
            self.rs,
            &mut keyboard,
            self.pace,
            self.recorder.as_deref_mut(),
            self.signals,
            self.watch.as_deref_mut(),
        )
    }
}

/// Whether a scripted keyboard has no more lines to come (a script always; a pipe at its end).
fn keyboard_ended(keyboard: &Keyboard) -> bool {
    match keyboard {
        Keyboard::Piped(source) => source.ended(),
        _ => true,
    }
}

/// How [`drive`] paces a run and when it ends it.
#[derive(Debug, Clone, Copy)]
struct Pace {
    /// Emulated time per wall-clock second (1.0 is real time); `None` as fast as possible.
    speed: Option<f64>,
    /// Stop after this much emulated time.
    limit: Option<Nanos>,
    /// Once the script is used up, end the run when the program has wanted input with the
    /// teletype quiet and the jaws still for this long (`--end-quiet`); 0 ends it at once.
    end_quiet: Nanos,
}

/// Runs the session to its end and says how it ended.
///
/// The end of a script is not the end of the work: the operator's last line may start a
/// command that plans silently and then moves the jaws (`CY` runs Ford's algorithm for a
/// while before the carry). So when the scripted operator would type a line and has none left,
/// the run goes on as an operator who has said everything would watch it: it ends once the
/// program wants input and nothing has been printed and no motor pulse issued for
/// `pace.end_quiet` (the scripted operator's pacing becomes [`OperatorPacing::Settled`] with
/// that time, so the rig decides it at exact emulated times, as it decides every line).
fn drive(
    rs: &mut RigSystem<Table>,
    keyboard: &mut Keyboard,
    pace: Pace,
    mut recorder: Option<&mut Recorder>,
    signals: &Signals,
    mut watch: Option<&mut crate::ford_frames::FordWatch>,
) -> Result<Ended> {
    let Pace {
        speed,
        limit,
        end_quiet,
    } = pace;
    let mut settling = end_quiet == 0;
    let deadline = limit.map_or(Nanos::MAX, |t| rs.now().saturating_add(t));
    // A picture samples the jaws every 10 ms, so it needs the short slices.
    let slice =
        if speed.is_some() || matches!(keyboard, Keyboard::Terminal(_)) || recorder.is_some() {
            SHORT_SLICE
        } else {
            LONG_SLICE
        };
    let wall_start = Instant::now();
    let emulated_start = rs.now();
    // After the monitor's CONT, what the operator has seen is on the screen already.
    let mut shown = rs.seen_entries();
    let mut printer = Printer::default();
    let mut out = std::io::stdout().lock();

    let outcome = loop {
        // Slices end on an absolute grid of emulated time.
        let slice_end = (rs.now() / slice + 1).saturating_mul(slice).min(deadline);
        // Piped lines typed as they arrive; once the input has ended it is a script used up.
        let mut wants_line = false;
        if let Keyboard::Piped(source) = keyboard {
            rs.script_lines(source.ready().map_err(anyhow::Error::msg)?);
        }
        let before = rs.machine().instructions();
        let mut breakpoint = None;
        let mut stopped = match keyboard {
            Keyboard::Script | Keyboard::Piped(_) => match rs.run_script(slice_end) {
                SessionStop::Halted => Some(Outcome::Halted),
                SessionStop::ScriptDone if !keyboard_ended(keyboard) => {
                    // The operator would type, and the next line has not arrived: wait for
                    // it (at a pace, emulated time goes on meanwhile, as it would in 1968).
                    wants_line = true;
                    if speed.is_some() {
                        rs.run_until(slice_end);
                    }
                    None
                }
                SessionStop::ScriptDone if settling => Some(Outcome::InputUsedUp),
                SessionStop::ScriptDone => {
                    // Now wait, as the operator would, for the program to have finished.
                    settling = true;
                    rs.set_operator_pacing(OperatorPacing::Settled(end_quiet));
                    None
                }
                SessionStop::Breakpoint(a) => {
                    breakpoint = Some(a);
                    None
                }
                SessionStop::Deadline => None,
            },
            Keyboard::Terminal(_) => match rs.run_until(slice_end) {
                StopReason::Halted => Some(Outcome::Halted),
                StopReason::Breakpoint(a) => {
                    breakpoint = Some(a);
                    None
                }
                _ => None,
            },
        };
        // A breakpoint the run stopped at, or one where the slice ended (see
        // `breakpoint_at_slice_end`): the watch's are recorded, the monitor's stop the run.
        let slice_end_breakpoint = || {
            (rs.now() < deadline)
                .then(|| breakpoint_at_slice_end(rs.machine(), before))
                .flatten()
        };
        if let Some(a) = breakpoint.or_else(slice_end_breakpoint) {
            match watch.as_deref_mut() {
                Some(w) if w.claims(a) => w.on_breakpoint(rs.machine_mut(), a),
                _ => stopped = stopped.or(Some(Outcome::Breakpoint)),
            }
        }
        shown = printer.show(rs, shown, rs.seen_entries(), &mut out)?;
        if let Some(r) = recorder.as_deref_mut() {
            r.sample(rs);
        }
        if let Some(outcome) = stopped {
            break outcome;
        }
        if rs.now() >= deadline {
            break Outcome::TimeLimit;
        }
        if let Some(stop) = signals.caught() {
            break Outcome::Signal(stop);
        }
        if let Keyboard::Terminal(terminal) = keyboard {
            let mut stop = None;
            for key in terminal.poll() {
                match key {
                    Key::Code(STOP_KEY) | Key::Closed => stop = stop.or(Some(Outcome::Interrupted)),
                    Key::CtrlCTwice => stop = stop.or(Some(Outcome::Signal(Stop::CtrlCTwice))),
                    Key::Code(code) => {
                        rs.type_text(&char::from(code).to_string());
                    }
                }
            }
            if let Some(outcome) = stop {
                break outcome;
            }
        }
        if let (Keyboard::Piped(source), true, None) = (&mut *keyboard, wants_line, speed) {
            // As fast as possible: emulated time stands still until the line comes, so the
            // run is the same however long the other end takes to answer.
            out.flush().context("writing the teleprinter output")?;
            let line = loop {
                if signals.caught().is_some() {
                    break None;
                }
                match source.wait(Duration::from_millis(50)) {
                    Ok(Some(line)) => break Some(line),
                    Ok(None) if source.ended() => break None,
                    Ok(None) => {}
                    Err(e) => bail!(e),
                }
            };
            rs.script_lines(line);
        }
        if let Some(speed) = speed {
            let emulated = (rs.now() - emulated_start) as f64 / 1e9 / speed;
            let ahead = emulated - wall_start.elapsed().as_secs_f64();
            // Bounded: a slice never asks for more than a second of sleep, whatever the speed.
            if ahead > 0.0 {
                std::thread::sleep(Duration::from_secs_f64(ahead.min(1.0)));
            }
        }
    };

    // Like the real teleprinter, let the character being printed finish (the processor stays
    // stopped; the table keeps moving).
    if rs.console().printer_busy() {
        let t = rs.now() + CHARACTER_TIME;
        rs.machine_mut().stop();
        rs.run_until(t);
        let all = rs.transcript().entries().len();
        shown = printer.show(rs, shown, all, &mut out)?;
        if let Some(r) = recorder {
            r.sample(rs);
        }
    }
    // Whatever is still on the link's way down is shown at the end.
    let all = rs.transcript().entries().len();
    printer.show(rs, shown, all, &mut out)?;
    out.flush().context("writing the teleprinter output")?;
    Ok(Ended {
        outcome,
        mid_line: printer.mid_line,
    })
}

/// The host's view of the teleprinter.
#[derive(Default)]
struct Printer {
    /// The last character shown was not a line feed.
    mid_line: bool,
}

impl Printer {
    /// Writes the transcript's printed characters from entry `from` up to entry `to` (what the
    /// operator has seen, over a delayed link) to `out` (parity stripped; NUL and RUBOUT, which
    /// the ASR-33 does not print, dropped); returns the number of entries now shown.
    fn show(
        &mut self,
        rs: &RigSystem<Table>,
        from: usize,
        to: usize,
        out: &mut dyn Write,
    ) -> Result<usize> {
        let entries = &rs.transcript().entries()[..to.max(from)];
        let mut bytes = Vec::new();
        for entry in &entries[from..] {
            if let rig::TranscriptEntry::Printed { code, .. } = entry
                && let Some(c) = printable(*code)
            {
                bytes.push(c);
                self.mid_line = c != b'\n';
            }
        }
        if !bytes.is_empty() {
            out.write_all(&bytes)
                .and_then(|()| out.flush())
                .context("writing the teleprinter output")?;
        }
        Ok(entries.len())
    }
}
