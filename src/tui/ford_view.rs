//! The console's Ford page (Ctrl-F, docs/console.md "Ford's passes"): the planner's graph as
//! each pass of Ford's algorithm left it — D of every state and the arrow toward the state its
//! D came from, the states the pass improved, the pass number, the sweep order, the tally
//! against CRIT and the switch/keep/equilibrium decision — over the 15 × 15 grid.
//!
//! Everything shown is read from the emulated machine's core at the planner's `PASS` and
//! `ALGRTM` breakpoints by [`crate::ford_frames::FordWatch`], the same record the SVG frames
//! are drawn from: nothing of Ford's algorithm is computed on the host. With
//! `--svg-passes-beside SCENARIO` each planning is also made by a second built-in planner on
//! that scenario's walls ([`crate::ford_frames::plan_beside`]), drawn beside it where the
//! terminal is wide enough for two grids.

use pdp8::time::Nanos;
use ratatui::Frame;
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::Line;
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Widget};
use table::Scenario;

use crate::ford_frames::{FordRun, FordWatch, decision_with, plan_beside};

/// Columns a grid cell takes at 80 columns and wider: the arrow, D in three digits, a space.
const WIDEST_CELL: u16 = 5;
/// Columns a grid cell takes when there is less room: the arrow and D in three digits.
const WIDE_CELL: u16 = 4;
/// The y axis's numbers and a space.
const Y_LABELS: u16 = 3;
/// Lines above the grid: the pass and order, the states improved, the decision.
const HEAD: u16 = 3;
/// Rows the page needs inside its border: the head, the grid, the x axis's numbers, the
/// legend and two lines of the passes so far.
pub const ROWS: u16 = HEAD + 15 + 1 + 1 + 2;
/// The narrowest panel with wide cells, borders included: two grids side by side need twice
/// this.
pub const PANEL_WIDTH: u16 = 2 + Y_LABELS + 15 * WIDE_CELL;

/// The arrow toward the state D came from, for each move direction 0–7 (N, NE, E, SE, S, SW,
/// W, NW) that reached the state: it points back along the move, as the thesis's Figures 3
/// and 4 draw the arrows.
const BACK: [char; 8] = ['↓', '↙', '←', '↖', '↑', '↗', '→', '↘'];

/// The second planner's plannings (`--svg-passes-beside`).
#[derive(Debug)]
pub struct Beside {
    /// Its scenario.
    pub scenario: Scenario,
    /// Its name, for the panel's title.
    pub name: String,
    /// The same plannings on its walls, one for each finished planning of the run.
    pub runs: Vec<FordRun>,
    /// Why a planning beside could not be made (then no more are tried).
    pub error: Option<String>,
}

/// The page's state.
#[derive(Debug, Default)]
pub struct FordView {
    /// Shown (Ctrl-F).
    pub open: bool,
    /// The planning shown (0-based, the one under way last); `None` follows the latest.
    pub planning: Option<usize>,
    /// The pass shown (0-based); `None` follows the latest.
    pub pass: Option<usize>,
    /// The run's own scenario, for the title.
    pub label: String,
    /// Whether the firmware is the built-in planner (the watch needs its labels).
    pub planner: bool,
    /// When the watch was attached (emulated time), for the page before any planning.
    pub since: Option<Nanos>,
    /// The planner beside, if any.
    pub beside: Option<Beside>,
    /// Too narrow for both: Tab shows the planning beside in the run's own one's place.
    pub swapped: bool,
}

/// A planning as the page shows it.
struct Planning {
    run: FordRun,
    /// The order of the pass running, once chosen (a planning under way).
    next_order: Option<bool>,
    under_way: bool,
}

/// The finished plannings and the one under way, in order.
fn plannings(watch: Option<&FordWatch>) -> Vec<Planning> {
    let Some(watch) = watch else {
        return Vec::new();
    };
    let mut list: Vec<Planning> = watch
        .runs
        .iter()
        .map(|run| Planning {
            run: run.clone(),
            next_order: None,
            under_way: false,
        })
        .collect();
    if let Some((run, next_order)) = watch.live() {
        list.push(Planning {
            run,
            next_order,
            under_way: true,
        });
    }
    list
}

impl FordView {
    /// Makes the plannings beside for the planner's newly finished ones (`sr`: the switches
    /// they ran with). A planning beside is a whole IS on a second emulated PDP-8, a few tens
    /// of milliseconds of host time.
    pub fn update(&mut self, watch: Option<&FordWatch>, sr: u16) {
        let (Some(beside), Some(watch)) = (self.beside.as_mut(), watch) else {
            return;
        };
        while beside.error.is_none() && beside.runs.len() < watch.runs.len() {
            match plan_beside(&beside.scenario, &watch.runs[beside.runs.len()], sr) {
                Ok(run) => beside.runs.push(run),
                Err(e) => beside.error = Some(format!("{e:#}")),
            }
        }
    }

    /// ←/→ a pass back and on, ↑/↓ a planning back and on, End the latest again, Tab the
    /// planning beside in the run's own one's place (where the terminal is too narrow for
    /// both). Returns whether `code` was one of them.
    pub fn key(
        &mut self,
        code: ratatui::crossterm::event::KeyCode,
        watch: Option<&FordWatch>,
    ) -> bool {
        use ratatui::crossterm::event::KeyCode;
        if code == KeyCode::Tab {
            self.swapped = !self.swapped;
            return true;
        }
        let list = plannings(watch);
        let Some(last_planning) = list.len().checked_sub(1) else {
            return matches!(
                code,
                KeyCode::Left | KeyCode::Right | KeyCode::Up | KeyCode::Down | KeyCode::End
            );
        };
        let r = self.planning.unwrap_or(last_planning).min(last_planning);
        let passes = self.passes(&list[r], r);
        let p = self.pass.unwrap_or(passes.saturating_sub(1));
        match code {
            KeyCode::Left => {
                self.planning = Some(r);
                self.pass = Some(p.saturating_sub(1));
            }
            KeyCode::Right => {
                self.planning = Some(r);
                self.pass = Some((p + 1).min(passes.saturating_sub(1)));
            }
            KeyCode::Up => {
                self.planning = Some(r.saturating_sub(1));
                self.pass = None;
            }
            KeyCode::Down => {
                self.planning = (r < last_planning).then_some(r + 1);
                self.pass = None;
            }
            KeyCode::End => {
                self.planning = None;
                self.pass = None;
            }
            _ => return false,
        }
        true
    }

    /// The passes the page steps through for planning `r`: the longer of its own and the
    /// planning beside it.
    fn passes(&self, planning: &Planning, r: usize) -> usize {
        let beside = match (&self.beside, planning.under_way) {
            (Some(b), false) => b.runs.get(r).map_or(0, |run| run.sweeps.len()),
            _ => 0,
        };
        planning.run.sweeps.len().max(beside)
    }

    /// The finished plannings and, beside, the same plannings on the other scenario (for the
    /// SVG frames Ctrl-P writes from the page).
    pub fn beside_runs(&self) -> Option<(&str, &[FordRun])> {
        self.beside
            .as_ref()
            .map(|b| (b.name.as_str(), b.runs.as_slice()))
    }
}

/// Draws the page over `area`.
pub fn draw(frame: &mut Frame<'_>, area: Rect, view: &FordView, watch: Option<&FordWatch>) {
    frame.render_widget(Clear, area);
    let footer = if view.beside.is_some() {
        " ←→ pass  ↑↓ planning  End latest  Tab beside  ^P frames  ^F close "
    } else {
        " ←→ pass  ↑↓ planning  End latest  ^P frames  ^F close "
    };
    let message = |frame: &mut Frame<'_>, text: Vec<String>| {
        let lines: Vec<Line<'_>> = text.into_iter().map(Line::raw).collect();
        frame.render_widget(
            Paragraph::new(lines).block(
                Block::default()
                    .borders(Borders::ALL)
                    .title(" Ford's passes ")
                    .title_bottom(footer),
            ),
            area,
        );
    };
    if !view.planner {
        message(
            frame,
            vec!["Ford's passes are the built-in planner's: this firmware has none.".into()],
        );
        return;
    }
    let list = plannings(watch);
    let Some(last) = list.len().checked_sub(1) else {
        let since = view.since.map_or(String::new(), |t| {
            format!(" (since {:.3} s)", t as f64 / 1e9)
        });
        message(
            frame,
            vec![
                format!("No planning recorded yet{since}."),
                "Ford's algorithm runs at IS, PK, CY and a replanning: each pass".into(),
                "is drawn here as the PDP-8 leaves its graph (D, arrows, tally).".into(),
            ],
        );
        return;
    };
    let r = view.planning.unwrap_or(last).min(last);
    let shown = &list[r];
    let Some(last_pass) = view.passes(shown, r).checked_sub(1) else {
        message(
            frame,
            vec![format!(
                "Planning {} is under way: its first pass has not ended yet.",
                r + 1
            )],
        );
        return;
    };
    let pass = view.pass.unwrap_or(last_pass).min(last_pass);
    let title = |label: &str, run: &FordRun| {
        let (sx, sy) = (run.start % 15 + 1, run.start / 15 + 1);
        format!(
            " Ford: {label} from ({sx:02},{sy:02}), planning {} of {}{} ",
            r + 1,
            list.len(),
            if shown.under_way { ", under way" } else { "" }
        )
    };
    let beside = view.beside.as_ref().and_then(|b| {
        b.runs
            .get(r)
            .filter(|_| !shown.under_way)
            .map(|run| (b, run))
    });
    let two = beside.is_some() && area.width >= 2 * PANEL_WIDTH;
    let areas: Vec<Rect> = if two {
        Layout::horizontal([Constraint::Percentage(50), Constraint::Percentage(50)])
            .split(area)
            .to_vec()
    } else {
        vec![area]
    };
    let note = match (&view.beside, two) {
        (Some(b), false) => Some(match &b.error {
            Some(e) => format!("beside: {e}"),
            None if view.swapped => format!("Tab: {} again", view.label),
            None => format!(
                "Tab: {} beside, in its place (both from {} columns)",
                b.name,
                2 * PANEL_WIDTH
            ),
        }),
        _ => None,
    };
    let main = match beside {
        // Narrow and swapped: the planning beside, where the run's own would be.
        Some((b, run)) if view.swapped && !two => PanelData {
            title: title(&b.name, run),
            run,
            pass,
            next_order: None,
            under_way: false,
            footer: Some(footer),
            note,
        },
        _ => PanelData {
            title: title(&view.label, &shown.run),
            run: &shown.run,
            pass,
            next_order: shown.next_order,
            under_way: shown.under_way,
            footer: Some(footer),
            note,
        },
    };
    draw_panel(frame.buffer_mut(), areas[0], &main);
    if let (true, Some((b, run))) = (two, beside) {
        let data = PanelData {
            title: title(&b.name, run),
            run,
            pass,
            next_order: None,
            under_way: false,
            footer: None,
            note: None,
        };
        draw_panel(frame.buffer_mut(), areas[1], &data);
    }
}

/// What one panel shows.
struct PanelData<'a> {
    title: String,
    run: &'a FordRun,
    /// The pass asked for (a run with fewer stays on its last: settled).
    pass: usize,
    next_order: Option<bool>,
    under_way: bool,
    footer: Option<&'a str>,
    /// A line for the legend's place (why the planning beside is not shown).
    note: Option<String>,
}

fn draw_panel(buf: &mut Buffer, area: Rect, p: &PanelData<'_>) {
    let mut block = Block::default()
        .borders(Borders::ALL)
        .title(p.title.clone());
    if let Some(f) = p.footer {
        block = block.title_bottom(f);
    }
    let inner = block.inner(area);
    block.render(area, buf);
    let run = p.run;
    let last = run.sweeps.len() - 1;
    let i = p.pass.min(last);
    let sweep = &run.sweeps[i];
    let order = if sweep.upper_right {
        "upper-right first (k = 224 … 0)"
    } else {
        "lower-left first (k = 0 … 224)"
    };
    let of = if p.under_way {
        format!("pass {} (under way)", sweep.pass)
    } else if p.pass > last {
        format!("pass {} of {} (settled)", sweep.pass, run.sweeps.len())
    } else {
        format!("pass {} of {}", sweep.pass, run.sweeps.len())
    };
    let head = [
        format!("{of}: {order}"),
        format!(
            "{} state{} improved (reversed)   CRIT {}{}",
            sweep.changed,
            if sweep.changed == 1 { "" } else { "s" },
            run.crit,
            if run.one_order {
                "   one order (SR)"
            } else {
                ""
            }
        ),
        decision_with(run, i, p.next_order),
    ];
    let bold = Style::default().add_modifier(Modifier::BOLD);
    for (n, line) in head.iter().enumerate() {
        if (n as u16) < inner.height {
            buf.set_stringn(
                inner.x,
                inner.y + n as u16,
                line,
                usize::from(inner.width),
                if n == 2 { bold } else { Style::default() },
            );
        }
    }
    let cw = [WIDEST_CELL, WIDE_CELL, 3]
        .into_iter()
        .find(|&w| inner.width >= Y_LABELS + 15 * w)
        .unwrap_or(3);
    let before = i.checked_sub(1).map(|j| &run.sweeps[j]);
    let max_d = run.sweeps[last]
        .d
        .iter()
        .flatten()
        .copied()
        .max()
        .unwrap_or(1)
        .max(1);
    let wall = Style::default().fg(Color::Gray);
    let faint = Style::default().fg(Color::DarkGray);
    let top = inner.y + HEAD;
    let x0 = inner.x + Y_LABELS;
    let fits = |x: u16, y: u16| x + cw <= inner.x + inner.width && y < inner.y + inner.height;
    for gy in 0..15u16 {
        let y = top + (14 - gy);
        if y >= inner.y + inner.height {
            continue;
        }
        buf.set_string(inner.x, y, format!("{:>2}", gy + 1), faint);
        for gx in 0..15u16 {
            let x = x0 + gx * cw;
            if !fits(x, y) {
                continue;
            }
            let k = usize::from(gy * 15 + gx);
            let point = (i32::from(gx) + 1, i32::from(gy) + 1);
            let (text, style) = if run.held.contains(&point) {
                ("█".repeat(usize::from(cw)), wall)
            } else if let Some(d) = sweep.d[k] {
                let digits = usize::from(cw.min(WIDE_CELL) - 1);
                let number = if d < 10u16.pow(digits as u32) {
                    format!("{d:>digits$}")
                } else {
                    "+".repeat(digits)
                };
                let head = if k == usize::from(run.start) {
                    'S'
                } else {
                    BACK[usize::from(sweep.arrow[k] & 7)]
                };
                let improved = before.is_none_or(|b| b.d[k] != sweep.d[k]);
                let mut style = Style::default().fg(shade(d, max_d));
                if improved {
                    style = style.add_modifier(Modifier::REVERSED | Modifier::BOLD);
                }
                (format!("{head}{number}"), style)
            } else {
                (
                    format!("{:>w$}", "·", w = usize::from(cw.min(WIDE_CELL))),
                    faint,
                )
            };
            buf.set_string(x, y, text, style);
        }
    }
    // The x axis's numbers under their columns, then the legend (or the note).
    let y = top + 15;
    if y < inner.y + inner.height {
        for gx in 0..15u16 {
            let x = x0 + gx * cw;
            if fits(x, y) {
                let w = usize::from(cw.min(WIDE_CELL));
                buf.set_string(x, y, format!("{:>w$}", gx + 1), faint);
            }
        }
    }
    let y = top + 16;
    if y < inner.y + inner.height {
        let legend = p.note.clone().unwrap_or_else(|| {
            "arrow: to the state D came from  █ known wall/object  · not reached  S start"
                .to_string()
        });
        buf.set_stringn(inner.x, y, legend, usize::from(inner.width), faint);
    }
    // The passes so far, in the planner's pairs: each pass's order (L lower-left first, U
    // upper-right first) and the states it improved, the pass shown in brackets.
    let mut words = vec!["passes:".to_string()];
    for (n, s) in run.sweeps.iter().enumerate() {
        let order = if s.upper_right { 'U' } else { 'L' };
        let word = format!("{order}{}", s.changed);
        words.push(if n == i { format!("[{word}]") } else { word });
        if n % 2 == 1 && n + 1 < run.sweeps.len() {
            words.push("|".into());
        }
    }
    let width = usize::from(inner.width);
    let mut lines = vec![String::new()];
    for w in words {
        let line = lines.last_mut().expect("a line");
        if !line.is_empty() && line.chars().count() + 1 + w.chars().count() > width {
            lines.push(w);
        } else {
            if !line.is_empty() {
                line.push(' ');
            }
            line.push_str(&w);
        }
    }
    for (n, line) in lines.iter().take(2).enumerate() {
        let y = top + 17 + n as u16;
        if y < inner.y + inner.height {
            buf.set_stringn(inner.x, y, line, width, Style::default());
        }
    }
}

/// D's colour, from near the start (blue) to far (red); the number is always there too.
fn shade(d: u16, max_d: u16) -> Color {
    const SHADES: [Color; 6] = [
        Color::Blue,
        Color::Cyan,
        Color::Green,
        Color::Yellow,
        Color::LightRed,
        Color::Red,
    ];
    let t = usize::from(d) * (SHADES.len() - 1) / usize::from(max_d).max(1);
    SHADES[t.min(SHADES.len() - 1)]
}
