//! The operator's console (`manip8 run --tui`, docs/console.md): the table as it is and as the
//! firmware believes it, the teletype's paper and the front panel, redrawn 30 times a second
//! while the machine runs at the chosen speed.
//!
//! The terminal is put back (raw mode off, the main screen back) when the console ends, by a
//! guard that also runs on an error, and by ratatui's panic hook on a panic.

mod app;
pub(crate) mod belief;
mod draw;
pub(crate) mod ford_view;
pub(crate) mod front_panel;
mod link_view;
mod paper;
mod refusal;
pub(crate) mod tape_console;

#[cfg(test)]
mod tests;

use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use pdp8::time::Nanos;
use ratatui::crossterm::event::{
    self, DisableMouseCapture, EnableMouseCapture, Event, KeyCode, KeyEventKind, KeyModifiers,
};
use ratatui::crossterm::execute;
use rig::RigSystem;
use table::Table;

pub use app::Speed;
use app::{Action, App};

use crate::session::{Ended, Outcome};
use crate::svg::Recorder;

/// The run's picture as the console keeps it: Ctrl-P writes it (docs/console.md).
pub struct Picture<'a> {
    /// The record, sampled every frame.
    pub recorder: Option<&'a mut Recorder>,
    /// Where Ctrl-P writes (`--svg`), else `manip8-<emulated ns>.svg` here.
    pub path: Option<std::path::PathBuf>,
    /// The picture's title.
    pub title: String,
    /// Ford's passes: the page (Ctrl-F) and where Ctrl-P writes their frames from it.
    pub ford: FordSetup,
}

/// What the console's Ford page (Ctrl-F, docs/console.md) starts with.
#[derive(Debug, Default)]
pub struct FordSetup {
    /// Whether the firmware is the built-in planner (the page reads its graph).
    pub planner: bool,
    /// With `--svg-passes DIR`: the watch, attached before the run (else Ctrl-F attaches it).
    pub watch: Option<crate::ford_frames::FordWatch>,
    /// `--svg-passes DIR`: where Ctrl-P on the page writes the frames (else
    /// `manip8-ford-<emulated ns>` here).
    pub dir: Option<std::path::PathBuf>,
    /// `--svg-passes-beside`: the second planner's scenario and its name.
    pub beside: Option<(table::Scenario, String)>,
    /// The run's scenario, for the page's title.
    pub label: String,
}

impl Picture<'_> {
    /// Writes the picture now; says where (or why not) for the status line.
    fn write(&self, rs: &RigSystem<Table>) -> String {
        let Some(recorder) = self.recorder.as_deref() else {
            return "no picture is being recorded".into();
        };
        let path = self
            .path
            .clone()
            .unwrap_or_else(|| format!("manip8-{}.svg", rs.now()).into());
        match std::fs::write(&path, recorder.svg(rs, &self.title)) {
            Ok(()) => format!("picture written to {}", path.display()),
            Err(e) => format!("cannot write {}: {e}", path.display()),
        }
    }
}

/// How the console runs.
#[derive(Debug, Clone)]
pub struct Options {
    /// The speed at the start (Ctrl-R changes it).
    pub speed: Speed,
    /// Stop after this much emulated time.
    pub limit: Option<Nanos>,
    /// With a scripted operator: once its lines are used up, the console says the script is
    /// done when the program has wanted input with nothing printed and no motor pulse for this
    /// long (`--end-quiet`); the machine keeps running for the operator.
    pub end_quiet: Option<Nanos>,
    /// SIGINT and SIGTERM, when caught: they end the console as Ctrl-Q does, and the run's
    /// files are written.
    pub signals: Option<crate::signals::Signals>,
}

/// Ctrl-P on the Ford page: the frames of the finished plannings (with the plannings beside,
/// if any) into `dir`, else `manip8-ford-<emulated ns>` here; says where for the status line.
fn write_ford_frames(app: &App, dir: Option<&std::path::Path>, now: Nanos) -> String {
    let Some(watch) = &app.ford else {
        return "no planning recorded yet".into();
    };
    let dir = dir.map_or_else(|| format!("manip8-ford-{now}").into(), |d| d.to_path_buf());
    match crate::ford_frames::write_frames(
        &dir,
        &app.ford_view.label,
        &watch.runs,
        app.ford_view.beside_runs(),
    ) {
        Ok(files) => format!(
            "{} frames of Ford's passes written to {}",
            files.len(),
            dir.display()
        ),
        Err(e) => format!("{e:#}"),
    }
}

/// Restores the terminal when dropped (the normal end and an error alike).
struct Guard;

impl Drop for Guard {
    fn drop(&mut self) {
        let _ = execute!(std::io::stdout(), DisableMouseCapture);
        ratatui::restore();
    }
}

/// Runs the console until the operator quits or `options.limit` of emulated time has passed;
/// the machine must have been started. Ctrl-E opens `monitor`'s prompt (QUIT there ends the
/// run as `Interrupted`, as in the bare teletype); Ctrl-Q and Ctrl-C are `Quit`.
pub fn run(
    rs: &mut RigSystem<Table>,
    table_size: [f64; 2],
    options: Options,
    mut picture: Picture<'_>,
    monitor: &mut crate::monitor::Monitor,
) -> Result<Ended> {
    let deadline = options
        .limit
        .map_or(Nanos::MAX, |t| rs.now().saturating_add(t));
    // ratatui::init enters raw mode and the alternate screen and installs a panic hook that
    // restores the terminal before the panic message is printed.
    let mut terminal = ratatui::try_init().context("opening the terminal for the console")?;
    let _guard = Guard;
    let mut app = App::new(table_size, options.speed);
    app.end_quiet = options.end_quiet;
    let mut mouse = false;
    let ford = std::mem::take(&mut picture.ford);
    if ford.watch.is_some() {
        app.ford_view.since = Some(rs.now());
    }
    app.ford = ford.watch;
    app.ford_view.planner = ford.planner;
    app.ford_view.label = ford.label;
    app.ford_view.beside = ford.beside.map(|(scenario, name)| ford_view::Beside {
        scenario,
        name,
        runs: Vec::new(),
        error: None,
    });
    let ford_dir = ford.dir;
    let outcome = loop {
        let frame_start = Instant::now();
        app.frame(rs, frame_start, deadline);
        if let Some(r) = picture.recorder.as_deref_mut() {
            r.sample(rs);
        }
        if rs.now() >= deadline {
            break Outcome::TimeLimit;
        }
        if let Some(stop) = options.signals.as_ref().and_then(|s| s.caught()) {
            break Outcome::Signal(stop);
        }
        if let Some(at) = app.breakpoint.take() {
            // A breakpoint of the monitor's: its prompt, as after Ctrl-E.
            let _ = execute!(std::io::stdout(), DisableMouseCapture);
            mouse = false;
            ratatui::restore();
            let stopped = Ended {
                outcome: Outcome::Breakpoint,
                mid_line: app.paper.column > 0,
            };
            debug_assert_eq!(rs.machine().cpu().pc & 0o7777, at);
            monitor.stopped(&mut rs.system, stopped, &mut std::io::stdout())?;
            let flow = crate::monitor::prompt(&mut rs.system, monitor)?;
            terminal = ratatui::try_init().context("opening the terminal again")?;
            if flow != crate::monitor::Flow::Run {
                break Outcome::Breakpoint;
            }
            app.resumed();
        }
        terminal
            .draw(|f| draw::draw(f, &app, rs))
            .context("drawing the console")?;
        // Wait for keys until the next frame is due.
        let mut quit = None;
        loop {
            let left = app::FRAME.saturating_sub(frame_start.elapsed());
            if !event::poll(left).context("reading the keyboard")? {
                break;
            }
            match event::read().context("reading the keyboard")? {
                Event::Key(k)
                    if k.kind != KeyEventKind::Release
                        && k.modifiers.contains(KeyModifiers::CONTROL)
                        && matches!(k.code, KeyCode::Char('p' | 'P')) =>
                {
                    // On the Ford page, its frames; else the run's picture.
                    app.notice = Some(if app.ford_view.open {
                        write_ford_frames(&app, ford_dir.as_deref(), rs.now())
                    } else {
                        picture.write(rs)
                    });
                }
                Event::Key(k)
                    if k.kind != KeyEventKind::Release
                        && k.modifiers.contains(KeyModifiers::CONTROL)
                        && matches!(k.code, KeyCode::Char('e' | 'E')) =>
                {
                    // Ctrl-E: the monitor's prompt on the main screen (docs/console.md); GO or
                    // CONT brings the console back, QUIT ends the run.
                    let _ = execute!(std::io::stdout(), DisableMouseCapture);
                    mouse = false;
                    ratatui::restore();
                    let stopped = Ended {
                        outcome: Outcome::Interrupted,
                        mid_line: app.paper.column > 0,
                    };
                    monitor.stopped(&mut rs.system, stopped, &mut std::io::stdout())?;
                    let flow = crate::monitor::prompt(&mut rs.system, monitor)?;
                    terminal = ratatui::try_init().context("opening the terminal again")?;
                    if flow != crate::monitor::Flow::Run {
                        quit = Some('E');
                        break;
                    }
                    app.resumed();
                }
                Event::Key(k) if k.kind != KeyEventKind::Release => {
                    if let Action::Quit(key) = app.key(k, rs) {
                        quit = Some(key);
                        break;
                    }
                }
                Event::Mouse(m) if app.front_open => {
                    app.front.mouse(rs.machine_mut(), m);
                }
                _ => {}
            }
            // The mouse is the panel's only while the full panel is open.
            if app.front_open != mouse {
                mouse = app.front_open;
                let _ = if mouse {
                    execute!(std::io::stdout(), EnableMouseCapture)
                } else {
                    execute!(std::io::stdout(), DisableMouseCapture)
                };
            }
            if left == Duration::ZERO {
                break;
            }
        }
        if let Some(key) = quit {
            // Say what stopped it: Ctrl-E is the stop key of the bare teletype, Ctrl-Q and
            // Ctrl-C the console's own.
            break if key == 'E' {
                Outcome::Interrupted
            } else {
                Outcome::Quit {
                    key,
                    halted: !rs.machine().is_running(),
                }
            };
        }
    };
    Ok(Ended {
        outcome,
        mid_line: app.paper.column > 0,
    })
}
