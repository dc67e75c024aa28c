//! The operator's console (`manip8 run --tui`, docs/console.md): the table as it is and as the
//! firmware believes it, the teletype's paper and the front panel, redrawn 30 times a second
//! while the machine runs at the chosen speed.
//!
//! The terminal is put back (raw mode off, the main screen back) when the console ends, by a
//! guard that also runs on an error, and by ratatui's panic hook on a panic.

mod app;
mod belief;
mod draw;
mod paper;

#[cfg(test)]
mod tests;

use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use pdp8::time::Nanos;
use ratatui::crossterm::event::{self, Event, KeyEventKind};
use rig::RigSystem;
use table::Table;

pub use app::Speed;
use app::{Action, App};

use crate::session::{Ended, Outcome};

/// Restores the terminal when dropped (the normal end and an error alike).
struct Guard;

impl Drop for Guard {
    fn drop(&mut self) {
        ratatui::restore();
    }
}

/// Runs the console until the operator quits or `limit` of emulated time has passed; the
/// machine must have been started. Returns how it ended (quit is `Interrupted`).
pub fn run(
    rs: &mut RigSystem<Table>,
    table_size: [f64; 2],
    speed: Speed,
    limit: Option<Nanos>,
) -> Result<Ended> {
    let deadline = limit.map_or(Nanos::MAX, |t| rs.now().saturating_add(t));
    // ratatui::init enters raw mode and the alternate screen and installs a panic hook that
    // restores the terminal before the panic message is printed.
    let mut terminal = ratatui::try_init().context("opening the terminal for the console")?;
    let _guard = Guard;
    let mut app = App::new(table_size, speed);
    let outcome = loop {
        let frame_start = Instant::now();
        app.frame(rs, frame_start, deadline);
        if rs.now() >= deadline {
            break Outcome::TimeLimit;
        }
        terminal
            .draw(|f| draw::draw(f, &app, rs))
            .context("drawing the console")?;
        // Wait for keys until the next frame is due.
        let mut quit = false;
        loop {
            let left = app::FRAME.saturating_sub(frame_start.elapsed());
            if !event::poll(left).context("reading the keyboard")? {
                break;
            }
            match event::read().context("reading the keyboard")? {
                Event::Key(k)
                    if k.kind != KeyEventKind::Release && app.key(k, rs) == Action::Quit =>
                {
                    quit = true;
                    break;
                }
                _ => {}
            }
            if left == Duration::ZERO {
                break;
            }
        }
        if quit {
            break if rs.machine().is_running() {
                Outcome::Interrupted
            } else {
                Outcome::Halted
            };
        }
    };
    Ok(Ended {
        outcome,
        mid_line: app.paper.column > 0,
    })
}
