//! The console's state and what the operator's keys do to it and to the machine, kept apart
//! from the terminal so tests can drive it.

use std::time::{Duration, Instant};

use pdp8::time::{MILLISECOND, Nanos};
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use rig::{OperatorPacing, RigSystem, SessionStop};
use table::Table;

use super::belief::Addresses;
use super::paper::Paper;
use crate::session::breakpoint_at_slice_end;

/// How fast emulated time runs against the wall clock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Speed {
    /// N times real time (1, 10, 100).
    Times(f64),
    /// As fast as the host allows (each frame runs for its host-time budget).
    Max,
}

impl Speed {
    /// The next speed in the cycle 1×, 10×, 100×, max.
    pub fn next(self) -> Speed {
        match self {
            Speed::Times(n) if n < 10.0 => Speed::Times(10.0),
            Speed::Times(n) if n < 100.0 => Speed::Times(100.0),
            Speed::Times(_) => Speed::Max,
            Speed::Max => Speed::Times(1.0),
        }
    }

    /// For the panel.
    pub fn label(self) -> String {
        match self {
            Speed::Times(1.0) => "real time".to_string(),
            Speed::Times(n) => format!("{n}×"),
            Speed::Max => "max".to_string(),
        }
    }
}

/// The pages of the help (Ctrl-K turns them, Esc closes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HelpPage {
    /// The console's keys and the table's glyphs.
    Keys,
    /// The planner's commands (the thesis's Appendix III).
    Planner,
    /// Chapter V's commands (docs/chapter5.md), when the planner has them.
    Chapter5,
}

/// What the loop should do after a key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// Keep going.
    Continue,
    /// Leave the console, by this control key's letter (Q, C or E).
    Quit(char),
}

/// Host time a frame may spend running the machine (the rest of a 30 fps frame draws).
pub const FRAME_BUDGET: Duration = Duration::from_millis(25);
/// The frame period (30 frames a second).
pub const FRAME: Duration = Duration::from_millis(33);
/// Emulated time run between looks at the host clock.
const CHUNK: Nanos = 2 * MILLISECOND;

/// The console's state.
#[derive(Debug)]
pub struct App {
    /// The chosen speed.
    pub speed: Speed,
    /// The help page shown (Ctrl-K: the console's keys, then the planner's commands), if any.
    pub help: Option<HelpPage>,
    /// The last line the paper finished (a refusal's `?` may come on the line after its
    /// command).
    last_line: String,
    /// The belief layer (Ctrl-B): what the planner believes drawn over the truth, names in
    /// full, so that it shows where it agrees with the table too.
    pub belief_layer: bool,
    /// The teletype's paper.
    pub paper: Paper,
    /// Lines scrolled back from the paper's end.
    pub scroll: usize,
    /// Where the firmware keeps its beliefs.
    pub addresses: Addresses,
    /// The table's size, inches.
    pub table_size: [f64; 2],
    /// Where the jaws were when pulses were lost (collisions), inches.
    pub collisions: Vec<[f64; 2]>,
    /// Lost pulses seen so far (all motors).
    lost: u64,
    /// When the rig's contact flag was last set, as last seen.
    touched: Option<Nanos>,
    /// The wall-clock moment and emulated time the pacing counts from.
    base: Option<(Instant, Nanos)>,
    /// The last measurement window's start, for the host speed ratio.
    window: Option<(Instant, Nanos)>,
    /// Emulated seconds per host second over the last window.
    pub ratio: Option<f64>,
    /// A message for the status line (where Ctrl-P wrote the picture, the script's end).
    pub notice: Option<String>,
    /// With a scripted operator: how long the program must have wanted input with nothing
    /// printed and no motor pulse, once the lines are used up, for the script to be done.
    pub end_quiet: Option<Nanos>,
    /// When the scripted operator's dialogue was found done (emulated time).
    pub script_done: Option<Nanos>,
    /// The full front panel (docs/console.md#the-front-panel), shown while `front_open`.
    pub front: super::front_panel::FrontPanel,
    /// Ctrl-T has opened the full front panel (it has the keyboard and the mouse).
    pub front_open: bool,
    /// Ford's passes recorded as the planner runs: from the start with `--svg-passes`, else
    /// from the first Ctrl-F (the watch's breakpoints keep the machine on its slower path).
    pub ford: Option<crate::ford_frames::FordWatch>,
    /// The Ford page (Ctrl-F).
    pub ford_view: super::ford_view::FordView,
    /// A breakpoint of the monitor's (BREAK) the machine stopped at: the console hands it to
    /// the monitor's prompt, as Ctrl-E does.
    pub breakpoint: Option<u16>,
}

impl App {
    /// A console on a table of `table_size` inches, at `speed`.
    pub fn new(table_size: [f64; 2], speed: Speed) -> App {
        App {
            speed,
            help: None,
            belief_layer: false,
            last_line: String::new(),
            paper: Paper::default(),
            scroll: 0,
            addresses: Addresses::planner(),
            table_size,
            collisions: Vec::new(),
            lost: 0,
            touched: None,
            base: None,
            window: None,
            ratio: None,
            notice: None,
            end_quiet: None,
            script_done: None,
            front: super::front_panel::FrontPanel::new(),
            front_open: false,
            ford: None,
            ford_view: super::ford_view::FordView::default(),
            breakpoint: None,
        }
    }

    /// Handles one key: console keys (docs/console.md) act on the console and the panel,
    /// anything else an ASR-33 has goes to the teletype, upper case.
    pub fn key(&mut self, key: KeyEvent, rs: &mut RigSystem<Table>) -> Action {
        let ctrl = key.modifiers.contains(KeyModifiers::CONTROL);
        let m = rs.machine_mut();
        if super::front_panel::console_key(&mut self.front, &mut self.front_open, key, m) {
            return Action::Continue;
        }
        match key.code {
            KeyCode::Char(c @ ('q' | 'Q' | 'c' | 'C' | 'e' | 'E')) if ctrl => {
                return Action::Quit(c.to_ascii_uppercase());
            }
            KeyCode::Char('k' | 'K') if ctrl => {
                self.help = match self.help {
                    None => Some(HelpPage::Keys),
                    Some(HelpPage::Keys) => Some(HelpPage::Planner),
                    Some(HelpPage::Planner) if self.addresses.chapter5 => Some(HelpPage::Chapter5),
                    Some(HelpPage::Planner | HelpPage::Chapter5) => None,
                }
            }
            KeyCode::Char('b' | 'B') if ctrl => self.belief_layer = !self.belief_layer,
            KeyCode::Char('f' | 'F') if ctrl => self.ford_key(rs),
            code if self.ford_view.open && self.ford_view.key(code, self.ford.as_ref()) => {}
            KeyCode::Char('s' | 'S') if ctrl => {
                let m = rs.machine_mut();
                if m.is_running() {
                    super::front_panel::stop(m);
                } else {
                    m.cont();
                }
            }
            KeyCode::Char('r' | 'R') if ctrl => {
                self.speed = self.speed.next();
                self.base = None;
            }
            KeyCode::F(n @ 1..=12) => {
                // F1 is switch 0, the leftmost (most significant).
                let sr = rs.machine().cpu().sr ^ (0o4000 >> (n - 1));
                rs.machine_mut().set_switches(sr);
            }
            KeyCode::PageUp => self.scroll = self.scroll.saturating_add(5),
            KeyCode::PageDown => self.scroll = self.scroll.saturating_sub(5),
            KeyCode::Esc if self.help.is_some() => self.help = None,
            code => {
                if let Some(c) = teletype_code(code, key.modifiers) {
                    rs.type_text(&char::from(c).to_string());
                    self.scroll = 0;
                }
            }
        }
        Action::Continue
    }

    /// Back from the monitor's prompt: the pacing starts again from now (the time at the
    /// prompt is not to be caught up).
    pub fn resumed(&mut self) {
        self.base = None;
        self.window = None;
    }

    /// Ctrl-F: the Ford page open or closed. The first time, with the built-in planner, the
    /// watch is attached: the plannings from then on are recorded.
    fn ford_key(&mut self, rs: &mut RigSystem<Table>) {
        self.ford_view.open = !self.ford_view.open;
        if self.ford_view.open && self.ford.is_none() && self.ford_view.planner {
            match crate::ford_frames::FordWatch::attach(rs.machine_mut()) {
                Ok(watch) => {
                    self.ford = Some(watch);
                    self.ford_view.since = Some(rs.now());
                }
                Err(e) => self.notice = Some(format!("{e:#}")),
            }
        }
    }

    #[cfg(test)] // the console runs by frames; tests run to exact times
    /// Runs the machine to emulated time `t` (scripted lines typed as the program asks for
    /// them), then brings the paper and the collision marks up to date.
    pub fn run_to(&mut self, rs: &mut RigSystem<Table>, t: Nanos) {
        while rs.now() < t && self.breakpoint.is_none() {
            let next = t.min(rs.now() + CHUNK);
            self.run_chunk(rs, next);
        }
        self.catch_up(rs);
    }

    /// Runs to `t`: the scripted operator's lines as the program asks for them (the rig's
    /// pacing, as `manip8 run --script` types them), then, once they are used up and the
    /// program has been idle for [`App::end_quiet`], a notice that the script is done.
    fn run_chunk(&mut self, rs: &mut RigSystem<Table>, t: Nanos) {
        if self.ford.is_some() {
            return self.run_chunk_watched(rs, t);
        }
        let before = rs.machine().instructions();
        if rs.pending_script() > 0 {
            if let SessionStop::Breakpoint(a) = rs.run_script(t) {
                self.breakpoint = Some(a);
            }
        } else if let (Some(quiet), None) = (self.end_quiet, self.script_done) {
            // No line is left, so the pacing now only decides when the dialogue is over: the
            // same moment `manip8 run` ends a scripted run.
            rs.set_operator_pacing(OperatorPacing::Settled(quiet));
            match rs.run_script(t) {
                SessionStop::ScriptDone => {
                    self.script_done = Some(rs.now());
                    self.notice = Some(format!(
                        "the script is done (at {:.1} s): type on, or Ctrl-Q leaves",
                        rs.now() as f64 / 1e9
                    ));
                }
                SessionStop::Breakpoint(a) => self.breakpoint = Some(a),
                _ => {}
            }
        }
        // A breakpoint where a run ended (see `breakpoint_at_slice_end`) stops the console too.
        self.breakpoint = self
            .breakpoint
            .or_else(|| breakpoint_at_slice_end(rs.machine(), before));
        if rs.now() < t && self.breakpoint.is_none() {
            let before = rs.machine().instructions();
            if let pdp8::machine::StopReason::Breakpoint(a) = rs.run_until(t) {
                self.breakpoint = Some(a);
            }
            self.breakpoint = self
                .breakpoint
                .or_else(|| breakpoint_at_slice_end(rs.machine(), before));
        }
        self.note_collisions(rs);
        self.catch_up(rs);
    }

    /// [`App::run_chunk`] with Ford's passes recorded: the machine stops at the watch's
    /// breakpoints (the start of each pass, ALGRTM's return) and runs on after each.
    fn run_chunk_watched(&mut self, rs: &mut RigSystem<Table>, t: Nanos) {
        let Some(mut watch) = self.ford.take() else {
            return;
        };
        while rs.now() < t {
            let at = rs.now();
            let before = rs.machine().instructions();
            let stop = if rs.pending_script() > 0 {
                match rs.run_script(t) {
                    SessionStop::Breakpoint(a) => Some(a),
                    _ => None,
                }
            } else {
                match rs.run_until(t) {
                    pdp8::machine::StopReason::Breakpoint(a) => Some(a),
                    _ => None,
                }
            };
            let stop = stop.or_else(|| breakpoint_at_slice_end(rs.machine(), before));
            match stop {
                Some(a) if watch.claims(a) => watch.on_breakpoint(rs.machine_mut(), a),
                Some(a) => {
                    // The monitor's: stop here for its prompt.
                    self.breakpoint = Some(a);
                    break;
                }
                None if rs.now() == at => break,
                None => {}
            }
        }
        self.ford = Some(watch);
        self.note_collisions(rs);
    }

    /// One frame's worth of running at the chosen speed, within [`FRAME_BUDGET`] of host time:
    /// to the emulated time the wall clock allows, or (max) as far as the budget goes. When the
    /// host cannot keep up, the pacing starts again from now rather than racing to catch up
    /// later, so the UI keeps its frame rate. Never runs past `deadline`.
    pub fn frame(&mut self, rs: &mut RigSystem<Table>, now: Instant, deadline: Nanos) {
        let (wall0, emu0) = *self.base.get_or_insert((now, rs.now()));
        let target = match self.speed {
            Speed::Times(n) => emu0 + (now.duration_since(wall0).as_secs_f64() * n * 1e9) as Nanos,
            Speed::Max => Nanos::MAX,
        }
        .min(deadline);
        let mut behind = false;
        while rs.now() < target && self.breakpoint.is_none() {
            if now.elapsed() >= FRAME_BUDGET {
                behind = true;
                break;
            }
            let next = target.min(rs.now() + CHUNK);
            self.run_chunk(rs, next);
        }
        if behind && self.speed != Speed::Max {
            self.base = Some((Instant::now(), rs.now()));
        }
        self.catch_up(rs);
        self.ford_view
            .update(self.ford.as_ref(), rs.machine().cpu().sr);
        let (w, e) = *self.window.get_or_insert((now, rs.now()));
        let dt = now.duration_since(w).as_secs_f64();
        if dt >= 0.5 {
            self.ratio = Some((rs.now() - e) as f64 / 1e9 / dt);
            self.window = Some((now, rs.now()));
        }
    }

    /// Lays out what was printed; a line the planner ended with its `?` gets the reason on the
    /// panel, where the planner's state tells it (read now, 2 ms of emulated time at most
    /// after the line ended: the planner is back at READY, its state as the refusal left it).
    fn catch_up(&mut self, rs: &RigSystem<Table>) {
        for line in self.paper.update(rs.transcript().entries()) {
            let why =
                super::refusal::explain(&self.last_line, &line, rs.machine(), &self.addresses);
            if let Some(why) = why {
                self.notice = Some(why);
            }
            self.last_line = line;
        }
    }

    /// Marks where the jaws were when a motor lost pulses (they were blocked) or the contact
    /// flag was newly set (a sensor closed, usually before any pulse is lost): a collision.
    fn note_collisions(&mut self, rs: &RigSystem<Table>) {
        let truth = rs.plant().truth();
        let l = truth.lost_pulses;
        let lost = l.x + l.y;
        let touched = rs.rig().state().contact_flag_at;
        if lost > self.lost || touched != self.touched {
            let at = [truth.jaws.actual_x_in, truth.jaws.actual_y_in];
            let fresh = self
                .collisions
                .last()
                .is_none_or(|p| (p[0] - at[0]).abs() + (p[1] - at[1]).abs() > 0.25);
            if fresh && self.collisions.len() < 64 {
                self.collisions.push(at);
            }
        }
        self.lost = lost;
        self.touched = touched;
    }
}

/// The code an ASR-33 key sends: RETURN for Enter, RUBOUT for Backspace, ALT MODE for Esc,
/// control characters with Ctrl, letters upper case (the ASR-33 has no lower case).
pub fn teletype_code(code: KeyCode, modifiers: KeyModifiers) -> Option<u8> {
    // The terminal's key map, shown upper case as the ASR-33 would print it (control codes are
    // below 0o40, which upper-casing leaves alone).
    crate::terminal::translate(code, modifiers).map(|b| b.to_ascii_uppercase())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speeds_cycle_through_the_four() {
        let s = Speed::Times(1.0);
        assert_eq!(s.next(), Speed::Times(10.0));
        assert_eq!(s.next().next(), Speed::Times(100.0));
        assert_eq!(s.next().next().next(), Speed::Max);
        assert_eq!(Speed::Max.next(), s);
    }

    #[test]
    fn keys_become_upper_case_teletype_codes() {
        assert_eq!(
            teletype_code(KeyCode::Char('i'), KeyModifiers::NONE),
            Some(b'I')
        );
        assert_eq!(
            teletype_code(KeyCode::Char(','), KeyModifiers::NONE),
            Some(b',')
        );
        assert_eq!(
            teletype_code(KeyCode::Enter, KeyModifiers::NONE),
            Some(0o015)
        );
        assert_eq!(
            teletype_code(KeyCode::Char('g'), KeyModifiers::CONTROL),
            Some(0o007)
        );
        assert_eq!(teletype_code(KeyCode::F(3), KeyModifiers::NONE), None);
    }
}
