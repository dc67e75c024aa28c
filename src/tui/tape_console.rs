//! `manip8 tape --tui`: a tape program on the console teletype with the full front panel
//! (`front_panel.rs`) under the teletype's paper. The machine runs paced to the wall clock
//! (Ctrl-R: 1×, 10×, as fast as the host allows) while RUN is lit; stopped, it stands still.
//! Ctrl-T gives the keyboard to the panel's keys and back; F1-F12 flip the switches; the mouse
//! works the switches and keys; Ctrl-E opens the monitor's prompt (the console comes back on
//! GO or CONT); Ctrl-Q leaves.

use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use pdp8::machine::{RunLimit, StopReason};
use pdp8::system::System;
use pdp8::time::{MILLISECOND, Nanos, format_seconds};
use ratatui::crossterm::event::{
    self, DisableMouseCapture, EnableMouseCapture, Event, KeyCode, KeyEventKind, KeyModifiers,
};
use ratatui::crossterm::execute;
use ratatui::layout::{Constraint, Layout};
use ratatui::widgets::{Block, Borders, Paragraph};

use super::front_panel::{self, FrontPanel};
use crate::monitor::{self, Flow, Monitor};
use crate::session::{Ended, Outcome, printable};

/// Frames a second: 30.
const FRAME: Duration = Duration::from_millis(33);
/// Host time a frame may spend running the machine.
const BUDGET: Duration = Duration::from_millis(25);
/// Emulated time per run slice.
const SLICE: Nanos = 2 * MILLISECOND;
/// ASR-33 columns.
const COLUMNS: usize = 72;

/// The paper: printed lines, the last being printed on.
#[derive(Debug, Default)]
struct Paper {
    lines: Vec<String>,
    column: usize,
}

impl Paper {
    fn print(&mut self, code: u8) {
        if self.lines.is_empty() {
            self.lines.push(String::new());
        }
        match code {
            0o015 => self.column = 0,
            0o012 => {
                self.lines.push(" ".repeat(self.column));
                if self.lines.len() > 2000 {
                    self.lines.remove(0);
                }
            }
            c if (0o040..0o177).contains(&c) => {
                let line = self.lines.last_mut().expect("a line");
                let col = self.column.min(COLUMNS - 1);
                while line.chars().count() <= col {
                    line.push(' ');
                }
                let mut chars: Vec<char> = line.chars().collect();
                chars[col] = char::from(c);
                *line = chars.into_iter().collect();
                self.column = (self.column + 1).min(COLUMNS - 1);
            }
            _ => {}
        }
    }
}

/// Puts the terminal back (raw mode, alternate screen, mouse) when dropped.
struct Guard;

impl Drop for Guard {
    fn drop(&mut self) {
        let _ = execute!(std::io::stdout(), DisableMouseCapture);
        ratatui::restore();
    }
}

fn open() -> Result<(ratatui::DefaultTerminal, Guard)> {
    let terminal = ratatui::try_init().context("opening the terminal for the console")?;
    let guard = Guard;
    execute!(std::io::stdout(), EnableMouseCapture).context("turning the mouse on")?;
    Ok((terminal, guard))
}

/// `--limit-time` and `--limit-instructions`: the console ends there, as a bare run does.
#[derive(Debug, Clone, Copy, Default)]
pub struct Limits {
    /// Emulated time from the start.
    pub time: Option<Nanos>,
    /// Instructions from the start.
    pub instructions: Option<u64>,
}

/// Runs the console until Ctrl-Q (or QUIT at the monitor's prompt) or a limit; the machine may
/// be running or not. Returns how it ended.
pub fn run(system: &mut System, monitor: &mut Monitor, limits: Limits) -> Result<Ended> {
    let time_end = limits
        .time
        .map_or(Nanos::MAX, |t| system.machine.now().saturating_add(t));
    let count_end = limits
        .instructions
        .map(|n| system.machine.instructions().saturating_add(n));
    let (mut terminal, mut guard) = open()?;
    let mut panel = FrontPanel::new();
    let mut paper = Paper::default();
    let mut panel_focus = false;
    let mut speed: Option<f64> = Some(1.0);
    let mut pace: Option<(Instant, Nanos)> = None;
    // A breakpoint of the monitor's the machine stopped at.
    let mut breakpoint = None;
    let mut limit_hit = None;
    loop {
        let frame_start = Instant::now();
        if system.machine.is_running() {
            let (wall0, emu0) = *pace.get_or_insert((frame_start, system.machine.now()));
            let target = match speed {
                Some(x) => emu0 + (wall0.elapsed().as_secs_f64() * x * 1e9) as Nanos,
                None => Nanos::MAX,
            }
            .min(time_end);
            while system.machine.is_running()
                && system.machine.now() < target
                && frame_start.elapsed() < BUDGET
                && breakpoint.is_none()
            {
                let until = (system.machine.now() + SLICE).min(target);
                let before = system.machine.instructions();
                let mut limit = RunLimit::until(until);
                if let Some(c) = count_end {
                    limit = limit.and_instructions(c.saturating_sub(before));
                }
                match system.machine.run(limit) {
                    StopReason::Breakpoint(a) => breakpoint = Some(a),
                    StopReason::InstructionLimit
                        if count_end.is_some_and(|c| system.machine.instructions() >= c) =>
                    {
                        limit_hit = Some(Outcome::InstructionLimit);
                        break;
                    }
                    _ => {}
                }
                if system.machine.now() < time_end {
                    breakpoint = breakpoint.or_else(|| {
                        crate::session::breakpoint_at_slice_end(&system.machine, before)
                    });
                }
            }
            if frame_start.elapsed() >= BUDGET && speed.is_some() {
                // The host cannot keep up: pace from the present.
                pace = Some((Instant::now(), system.machine.now()));
            }
        } else {
            pace = None;
        }
        for code in system.machine.device_mut(system.console).take_output() {
            if let Some(c) = printable(code) {
                paper.print(c);
            }
        }
        panel.sample(&system.machine);
        if system.machine.now() >= time_end {
            limit_hit = limit_hit.or(Some(Outcome::TimeLimit));
        }
        if let Some(outcome) = limit_hit {
            return Ok(Ended {
                outcome,
                mid_line: paper.column > 0,
            });
        }
        if breakpoint.take().is_some() {
            // A breakpoint of the monitor's (BREAK): its prompt, as after Ctrl-E.
            drop(guard);
            let stop = Ended {
                outcome: Outcome::Breakpoint,
                mid_line: paper.column > 0,
            };
            if !at_the_prompt(system, monitor, stop)? {
                return Ok(stop);
            }
            (terminal, guard) = open()?;
            pace = None;
        }
        let speed_label = match speed {
            Some(x) => format!("{x}×"),
            None => "max".into(),
        };
        terminal
            .draw(|f| {
                let [top, bottom] =
                    Layout::vertical([Constraint::Min(3), Constraint::Length(front_panel::HEIGHT)])
                        .areas(f.area());
                let rows = top.height.saturating_sub(2) as usize;
                let start = paper.lines.len().saturating_sub(rows);
                let text = paper.lines[start..].join("\n");
                let title = format!(
                    " teletype  t {} s  speed {speed_label}  ^R speed  ^E monitor  ^Q quit ",
                    format_seconds(system.machine.now())
                );
                f.render_widget(
                    Paragraph::new(text).block(Block::default().borders(Borders::ALL).title(title)),
                    top,
                );
                panel.draw(f, bottom, &system.machine, panel_focus);
            })
            .context("drawing the console")?;
        loop {
            let left = FRAME.saturating_sub(frame_start.elapsed());
            if !event::poll(left).context("reading the keyboard")? {
                break;
            }
            let ev = event::read().context("reading the keyboard")?;
            match ev {
                Event::Mouse(m) => {
                    panel.mouse(&mut system.machine, m);
                }
                Event::Key(k) if k.kind != KeyEventKind::Release => {
                    let ctrl = k.modifiers.contains(KeyModifiers::CONTROL);
                    match k.code {
                        KeyCode::Char('q' | 'Q') if ctrl => {
                            let halted = !system.machine.is_running();
                            return Ok(Ended {
                                outcome: Outcome::Quit { key: 'Q', halted },
                                mid_line: paper.column > 0,
                            });
                        }
                        KeyCode::Char('t' | 'T') if ctrl => panel_focus = !panel_focus,
                        KeyCode::Char('r' | 'R') if ctrl => {
                            speed = match speed {
                                Some(x) if x < 2.0 => Some(10.0),
                                Some(_) => None,
                                None => Some(1.0),
                            };
                            pace = None;
                        }
                        KeyCode::Char('e' | 'E') if ctrl => {
                            drop(guard);
                            system.machine.stop();
                            let stop = ended(system, &paper, Outcome::Interrupted);
                            if !at_the_prompt(system, monitor, stop)? {
                                return Ok(stop);
                            }
                            (terminal, guard) = open()?;
                            pace = None;
                        }
                        KeyCode::F(n @ 1..=12) => {
                            panel.toggle_switch(&mut system.machine, n - 1);
                        }
                        _ if panel_focus => {
                            panel.key(&mut system.machine, k);
                        }
                        _ => {
                            if let Some(code) = crate::terminal::translate(k.code, k.modifiers) {
                                let tty = system.console;
                                system
                                    .machine
                                    .with_device(tty, |t, bus| t.queue_key(code, bus));
                            }
                        }
                    }
                }
                _ => {}
            }
            if left == Duration::ZERO {
                break;
            }
        }
    }
}

/// The monitor's prompt after `stop` (the console's screen already given up): says why the
/// machine stopped, then reads commands; true if one ran the machine again (GO, CONT).
fn at_the_prompt(system: &mut System, monitor: &mut Monitor, stop: Ended) -> Result<bool> {
    monitor.stopped(system, stop, &mut std::io::stdout())?;
    Ok(matches!(monitor::prompt(system, monitor)?, Flow::Run))
}

fn ended(system: &System, paper: &Paper, running: Outcome) -> Ended {
    Ended {
        outcome: if system.machine.is_running() {
            running
        } else {
            Outcome::Halted
        },
        mid_line: paper.column > 0,
    }
}
