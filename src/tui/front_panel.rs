//! The PDP-8/I's front panel as a terminal widget: the lamps (PC, MA, MB, AC, L, MQ, the
//! instruction register's eight opcode lamps, the major states, ION, PAUSE, RUN) drawn lit `●`
//! and unlit `○` -- distinct glyphs, not colour alone -- the twelve switch-register switches
//! (`▲` up, `▽` down, in threes as on the 8/I) and the keys START, LOAD ADD, DEP, EXAM, CONT,
//! STOP and the SING STEP and SING INST switches, worked from the keyboard and the mouse.
//!
//! The keys act through the machine's panel API (`pdp8::panel`): the panel adds no behaviour of
//! its own beyond the 8/I's rule that LOAD ADD, DEP and EXAM do nothing while the machine runs,
//! and that with SING STEP (SING INST) up, START and CONT run one memory cycle (instruction).
//! The lamps are sampled from `Machine::lights` when the frame is drawn: a running machine's
//! lamps show wherever each frame catches it, and so flicker as the real ones did; a stopped one
//! shows the state it stopped in.

use std::cell::RefCell;

use pdp8::machine::Machine;
use pdp8::model::MajorState;
use pdp8::panel::Lights;
use ratatui::Frame;
use ratatui::crossterm::event::{
    KeyCode, KeyEvent, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Paragraph};

/// A lit lamp.
pub const LIT: &str = "●";
/// An unlit lamp.
pub const UNLIT: &str = "○";
/// A switch up (1).
pub const UP: &str = "▲";
/// A switch down (0).
pub const DOWN: &str = "▽";

/// Rows the panel takes, borders included.
pub const HEIGHT: u16 = 10;

/// A key or key-like switch on the panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PanelKey {
    /// START: clear AC, L, the interrupt system and the I/O bus, and run from PC.
    Start,
    /// LOAD ADD: PC := SR.
    LoadAdd,
    /// DEP: memory\[PC\] := SR, PC += 1.
    Dep,
    /// EXAM: MB := memory\[PC\], PC += 1.
    Exam,
    /// CONT: run on from PC, nothing cleared.
    Cont,
    /// STOP: stop at the end of the instruction.
    Stop,
    /// SING STEP (a switch): START and CONT run one memory cycle.
    SingStep,
    /// SING INST (a switch): START and CONT run one instruction.
    SingInst,
}

impl PanelKey {
    /// All of them, left to right as drawn.
    pub const ALL: [PanelKey; 8] = [
        PanelKey::Start,
        PanelKey::LoadAdd,
        PanelKey::Dep,
        PanelKey::Exam,
        PanelKey::Cont,
        PanelKey::Stop,
        PanelKey::SingStep,
        PanelKey::SingInst,
    ];

    /// The label engraved on it.
    pub fn label(self) -> &'static str {
        match self {
            PanelKey::Start => "START",
            PanelKey::LoadAdd => "LOAD ADD",
            PanelKey::Dep => "DEP",
            PanelKey::Exam => "EXAM",
            PanelKey::Cont => "CONT",
            PanelKey::Stop => "STOP",
            PanelKey::SingStep => "SING STEP",
            PanelKey::SingInst => "SING INST",
        }
    }

    /// The keyboard key for it while the panel has the focus.
    pub fn hotkey(self) -> char {
        match self {
            PanelKey::Start => 's',
            PanelKey::LoadAdd => 'l',
            PanelKey::Dep => 'd',
            PanelKey::Exam => 'e',
            PanelKey::Cont => 'c',
            PanelKey::Stop => 'h',
            PanelKey::SingStep => 't',
            PanelKey::SingInst => 'i',
        }
    }
}

/// Where something clickable was drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Hit {
    /// Switch-register switch 0 (leftmost, 4000) to 11.
    Switch(u8),
    /// A key.
    Key(PanelKey),
}

/// The panel's own state: the two latching switches and where its parts were drawn.
#[derive(Debug, Clone, Default)]
pub struct FrontPanel {
    /// SING STEP is up.
    pub sing_step: bool,
    /// SING INST is up.
    pub sing_inst: bool,
    /// The switch the keyboard's ←/→ and Space work on.
    pub selected: u8,
    /// The last instruction was an IOT to a device (its stretched cycle lights PAUSE).
    pause: bool,
    /// Where the switches and keys were last drawn, for the mouse.
    hits: RefCell<Vec<(Rect, Hit)>>,
}

impl FrontPanel {
    /// A panel with both single-step switches down.
    pub fn new() -> FrontPanel {
        FrontPanel::default()
    }

    /// Flips switch-register switch `bit` (0 is the leftmost, 4000).
    pub fn toggle_switch(&mut self, m: &mut Machine, bit: u8) {
        let mask = 0o4000 >> (bit % 12);
        let sr = m.cpu().sr ^ mask;
        m.set_switches(sr);
    }

    /// Sets the switches to `sr` one switch at a time, as a hand would (a test's helper too).
    pub fn set_switches_by_hand(&mut self, m: &mut Machine, sr: u16) {
        for bit in 0..12 {
            let mask = 0o4000 >> bit;
            if (m.cpu().sr ^ sr) & mask != 0 {
                self.toggle_switch(m, bit);
            }
        }
    }

    /// Presses `key`. Returns true if the machine was set running (the caller's loop runs it).
    pub fn press(&mut self, m: &mut Machine, key: PanelKey) -> bool {
        let running = m.is_running();
        match key {
            PanelKey::Stop => stop(m),
            // The 8/I ignores these while it runs.
            PanelKey::LoadAdd | PanelKey::Dep | PanelKey::Exam | PanelKey::Start if running => {}
            PanelKey::LoadAdd => m.load_address(m.cpu().sr),
            PanelKey::Dep => m.deposit(),
            PanelKey::Exam => {
                m.examine();
            }
            PanelKey::Start | PanelKey::Cont => {
                if key == PanelKey::Start {
                    m.start();
                }
                if self.sing_inst {
                    m.single_instruction();
                } else if self.sing_step {
                    m.single_step();
                } else {
                    m.cont();
                    return true;
                }
            }
            PanelKey::SingStep => self.sing_step = !self.sing_step,
            PanelKey::SingInst => self.sing_inst = !self.sing_inst,
        }
        false
    }

    /// A key while the panel has the focus: the keys' hotkeys, ←/→ and Space for the switches,
    /// octal digits to set SR by shifting in. Returns (handled, set running).
    pub fn key(&mut self, m: &mut Machine, key: KeyEvent) -> (bool, bool) {
        if key.modifiers.contains(KeyModifiers::CONTROL) {
            return (false, false);
        }
        match key.code {
            KeyCode::Left => self.selected = (self.selected + 11) % 12,
            KeyCode::Right => self.selected = (self.selected + 1) % 12,
            KeyCode::Char(' ') => self.toggle_switch(m, self.selected),
            KeyCode::Char(c @ '0'..='7') => {
                let sr = ((m.cpu().sr << 3) | u16::from(c as u8 - b'0')) & 0o7777;
                self.set_switches_by_hand(m, sr);
            }
            KeyCode::Char(c) => {
                let c = c.to_ascii_lowercase();
                match PanelKey::ALL.iter().find(|k| k.hotkey() == c) {
                    Some(k) => return (true, self.press(m, *k)),
                    None => return (false, false),
                }
            }
            _ => return (false, false),
        }
        (true, false)
    }

    /// A mouse event: a left click on a switch flips it, on a key presses it. Returns (handled,
    /// set running).
    pub fn mouse(&mut self, m: &mut Machine, ev: MouseEvent) -> (bool, bool) {
        if ev.kind != MouseEventKind::Down(MouseButton::Left) {
            return (false, false);
        }
        let hits = self.hits.borrow().clone();
        let hit = hits.iter().find(|(r, _)| {
            ev.column >= r.x
                && ev.column < r.x + r.width
                && ev.row >= r.y
                && ev.row < r.y + r.height
        });
        match hit.map(|(_, h)| *h) {
            Some(Hit::Switch(bit)) => {
                self.selected = bit;
                self.toggle_switch(m, bit);
                (true, false)
            }
            Some(Hit::Key(k)) => (true, self.press(m, k)),
            None => (false, false),
        }
    }

    /// Notes what the lamps between frames cannot show: whether the last instruction was a
    /// device IOT (PAUSE).
    pub fn sample(&mut self, m: &Machine) {
        let ir = m.ir();
        self.pause = m.is_running() && ir >> 9 == 6 && ir & 0o770 != 0;
    }

    /// The screen position of switch `bit` (where a mouse click flips it).
    #[cfg_attr(not(test), allow(dead_code))]
    pub fn switch_at(&self, bit: u8) -> Option<(u16, u16)> {
        self.hits
            .borrow()
            .iter()
            .find_map(|(r, h)| (*h == Hit::Switch(bit)).then_some((r.x, r.y)))
    }

    /// The screen position of `key`'s label (where a click presses it).
    #[cfg_attr(not(test), allow(dead_code))]
    pub fn key_at(&self, key: PanelKey) -> Option<(u16, u16)> {
        self.hits
            .borrow()
            .iter()
            .find_map(|(r, h)| (*h == Hit::Key(key)).then_some((r.x, r.y)))
    }

    /// Draws the panel in `area` (at least [`HEIGHT`] rows) from `m`'s lights.
    pub fn draw(&self, f: &mut Frame, area: Rect, m: &Machine, focused: bool) {
        let lights = m.lights();
        let sr = m.cpu().sr;
        let title = if focused {
            " PDP-8/I front panel: the keyboard works its keys (^T: back) "
        } else {
            " PDP-8/I front panel (^T: its keys; F1-F12 switches; mouse) "
        };
        let block = Block::default().borders(Borders::ALL).title(title);
        let inner = block.inner(area);
        f.render_widget(block, area);
        let lines = self.lines(&lights, sr, inner);
        f.render_widget(Paragraph::new(lines), inner);
    }

    fn lines(&self, l: &Lights, sr: u16, inner: Rect) -> Vec<Line<'static>> {
        let mut hits = self.hits.borrow_mut();
        hits.clear();
        let register = |name: &'static str, value: u16| -> Vec<Span<'static>> {
            let mut spans = vec![Span::raw(format!(" {name:<3}"))];
            spans.extend(lamps(value, 12));
            spans.push(Span::raw(format!(" {value:04o}")));
            spans
        };
        let opcode = l.ir >> 9;
        let mut row0 = register("PC", l.pc);
        row0.push(Span::raw("   IR "));
        for (i, name) in ["AND", "TAD", "ISZ", "DCA", "JMS", "JMP", "IOT", "OPR"]
            .iter()
            .enumerate()
        {
            row0.push(Span::raw(name.to_string()));
            row0.push(lamp(opcode == i as u16));
            row0.push(Span::raw(" "));
        }
        let mut row1 = register("MA", l.ma);
        row1.push(Span::raw("   "));
        let states = [
            ("FETCH", l.state == MajorState::Fetch && l.run),
            ("DEFER", l.state == MajorState::Defer),
            (
                "EXECUTE",
                matches!(l.state, MajorState::Execute | MajorState::Interrupt),
            ),
            // No data-break device is fitted: these never light.
            ("WORD CT", false),
            ("CUR AD", false),
            ("BREAK", false),
        ];
        for (name, on) in states {
            row1.push(Span::raw(name));
            row1.push(lamp(on));
            row1.push(Span::raw(" "));
        }
        let mut row2 = register("MB", l.mb);
        row2.push(Span::raw("   ION"));
        row2.push(lamp(l.ion));
        row2.push(Span::raw(" PAUSE"));
        row2.push(lamp(self.pause && l.run));
        row2.push(Span::raw(" RUN"));
        row2.push(lamp(l.run));
        let mut row3 = register("AC", l.ac);
        row3.push(Span::raw("   L"));
        row3.push(lamp(l.link));
        let row4 = register("MQ", l.mq);
        // The switches, each a hit box.
        let mut row5 = vec![Span::raw(" SR ")];
        let mut x = inner.x + 4;
        for bit in 0..12u8 {
            if bit > 0 && bit % 3 == 0 {
                row5.push(Span::raw(" "));
                x += 1;
            }
            let up = sr & (0o4000 >> bit) != 0;
            let style = if bit == self.selected {
                Style::default().add_modifier(Modifier::UNDERLINED | Modifier::BOLD)
            } else {
                Style::default().add_modifier(Modifier::BOLD)
            };
            row5.push(Span::styled(if up { UP } else { DOWN }, style));
            hits.push((Rect::new(x, inner.y + 5, 1, 1), Hit::Switch(bit)));
            x += 1;
        }
        row5.push(Span::raw(format!(" {sr:04o}")));
        // The keys.
        let mut row7 = vec![Span::raw(" ")];
        let mut x = inner.x + 1;
        for key in PanelKey::ALL {
            let on = match key {
                PanelKey::SingStep => Some(self.sing_step),
                PanelKey::SingInst => Some(self.sing_inst),
                _ => None,
            };
            let text = match on {
                Some(up) => format!("[{} {}]", key.label(), if up { UP } else { DOWN }),
                None => format!("[{}]", key.label()),
            };
            let width = text.chars().count() as u16;
            hits.push((Rect::new(x, inner.y + 7, width, 1), Hit::Key(key)));
            row7.push(Span::styled(
                text,
                Style::default().add_modifier(Modifier::BOLD),
            ));
            row7.push(Span::raw(" "));
            x += width + 1;
        }
        let legend = Line::styled(
            " s START l LOAD ADD d DEP e EXAM c CONT h STOP t SING STEP i SING INST  ←→ space 0-7",
            Style::default().fg(Color::DarkGray),
        );
        vec![
            Line::from(row0),
            Line::from(row1),
            Line::from(row2),
            Line::from(row3),
            Line::from(row4),
            Line::from(row5),
            legend,
            Line::from(row7),
        ]
    }
}

/// The STOP key, as the 8/I's: it "halts at the end of the current instruction". Between two
/// runs of the machine the instruction in progress is the one whose fetch begins now (at PC),
/// so it runs to its end by the slow path (`Machine::single_instruction`, exactly as the run
/// would have run it: no emulated time is lost or gained) and RUN clears; the IR lamps then
/// show the instruction the machine stopped at, as on the 8/I, and PC points past it. (The
/// fast loop does not keep the IR up to date, so a bare `Machine::stop` after a run slice
/// would leave the lamps on the word about to be fetched.) At a breakpoint, where a watcher
/// (the Ford view's) wants the machine stopped before the instruction, it just stops.
pub fn stop(m: &mut Machine) {
    if m.is_running() && !m.is_breakpoint(m.cpu().pc) {
        m.single_instruction();
    } else {
        m.stop();
    }
}

/// The console of `manip8 run`: Ctrl-T opens the full panel (it then has the keyboard: its
/// keys, ←/→, Space, octal digits) and closes it again. Returns true if `key` was the panel's.
pub fn console_key(
    panel: &mut FrontPanel,
    open: &mut bool,
    key: KeyEvent,
    m: &mut Machine,
) -> bool {
    let ctrl = key.modifiers.contains(KeyModifiers::CONTROL);
    if ctrl && matches!(key.code, KeyCode::Char('t' | 'T')) {
        *open = !*open;
        return true;
    }
    *open && panel.key(m, key).0
}

/// One lamp: `●` lit (bold yellow) or `○` unlit (dark grey).
fn lamp(on: bool) -> Span<'static> {
    if on {
        Span::styled(
            LIT,
            Style::default()
                .fg(Color::Yellow)
                .add_modifier(Modifier::BOLD),
        )
    } else {
        Span::styled(UNLIT, Style::default().fg(Color::DarkGray))
    }
}

/// `bits` lamps for `value`, most significant first, in groups of three.
fn lamps(value: u16, bits: u16) -> Vec<Span<'static>> {
    let mut spans = Vec::new();
    for i in 0..bits {
        if i > 0 && i % 3 == 0 {
            spans.push(Span::raw(" "));
        }
        spans.push(lamp(value & (1 << (bits - 1 - i)) != 0));
    }
    spans
}

#[cfg(test)]
mod tests {
    use super::*;
    use pdp8::loaders::{self, Reader};
    use pdp8::machine::{MachineOptions, RunLimit};
    use pdp8::system::System;
    use pdp8::time::SECOND;
    use ratatui::Terminal;
    use ratatui::backend::TestBackend;

    fn draw(panel: &FrontPanel, m: &Machine) -> String {
        let mut t = Terminal::new(TestBackend::new(100, HEIGHT)).unwrap();
        t.draw(|f| panel.draw(f, f.area(), m, false)).unwrap();
        let buf = t.backend().buffer().clone();
        (0..buf.area.height)
            .map(|y| {
                (0..buf.area.width)
                    .map(|x| buf[(x, y)].symbol().to_string())
                    .collect::<String>()
                    + "\n"
            })
            .collect()
    }

    fn click(panel: &mut FrontPanel, m: &mut Machine, (column, row): (u16, u16)) -> bool {
        panel
            .mouse(
                m,
                MouseEvent {
                    kind: MouseEventKind::Down(MouseButton::Left),
                    column,
                    row,
                    modifiers: KeyModifiers::NONE,
                },
            )
            .1
    }

    #[test]
    fn lamps_are_drawn_lit_and_unlit_with_distinct_glyphs() {
        let mut s = System::new(MachineOptions::default());
        s.machine.load_image(&[(0o200, 0o7001)]);
        s.machine.load_address(0o200);
        s.machine.cpu_mut().ac = 0o5252;
        let mut panel = FrontPanel::new();
        let text = draw(&panel, &s.machine);
        assert!(text.contains(" PC ○○○ ○●○ ○○○ ○○○ 0200"), "{text}");
        assert!(text.contains(" AC ●○● ○●○ ●○● ○●○ 5252"), "{text}");
        assert!(text.contains("RUN○"), "{text}");
        assert!(text.contains("[SING INST ▽]"), "{text}");
        // One instruction by SING INST and CONT: PC moves on, IR shows OPR, AC = 5253.
        panel.press(&mut s.machine, PanelKey::SingInst);
        assert!(!panel.press(&mut s.machine, PanelKey::Cont));
        let text = draw(&panel, &s.machine);
        assert!(text.contains(" PC ○○○ ○●○ ○○○ ○○● 0201"), "{text}");
        assert!(text.contains("OPR●"), "{text}");
        assert!(text.contains("AND○"), "{text}");
        assert!(text.contains(" AC ●○● ○●○ ●○● ○●● 5253"), "{text}");
        assert!(text.contains("[SING INST ▲]"), "{text}");
    }

    /// Prints "HI" and halts, as a RIM tape for the RIM loader.
    const HI: &str =
        "*200\nCLA CLL\nTAD (310)\nTLS\nTSF\nJMP .-1\nCLA\nTAD (311)\nTLS\nTSF\nJMP .-1\nHLT\n$\n";

    #[test]
    fn the_rim_loader_toggled_in_from_the_panel_alone_then_a_tape() {
        let mut s = System::new(MachineOptions::default());
        let mut panel = FrontPanel::new();
        // Draw once so that the mouse knows where the switches and keys are.
        draw(&panel, &s.machine);
        let load_add = panel.key_at(PanelKey::LoadAdd).unwrap();
        let dep = panel.key_at(PanelKey::Dep).unwrap();
        // LOAD ADD 7756, by mouse: the switches clicked one by one.
        for bit in 0..12 {
            if loaders::RIM_LOADER_START & (0o4000 >> bit) != 0 {
                let at = panel.switch_at(bit).unwrap();
                click(&mut panel, &mut s.machine, at);
            }
        }
        assert_eq!(s.machine.cpu().sr, 0o7756);
        click(&mut panel, &mut s.machine, load_add);
        // Each word: the switches by keyboard (←/→ and space), then DEP.
        for (_, word) in loaders::rim_loader(Reader::LowSpeed) {
            for bit in 0..12u8 {
                let want = word & (0o4000 >> bit) != 0;
                let have = s.machine.cpu().sr & (0o4000 >> bit) != 0;
                if want != have {
                    while panel.selected != bit {
                        panel.key(&mut s.machine, KeyEvent::from(KeyCode::Right));
                    }
                    panel.key(&mut s.machine, KeyEvent::from(KeyCode::Char(' ')));
                }
            }
            assert_eq!(s.machine.cpu().sr, word);
            click(&mut panel, &mut s.machine, dep);
        }
        // EXAM them back.
        panel.set_switches_by_hand(&mut s.machine, loaders::RIM_LOADER_START);
        panel.press(&mut s.machine, PanelKey::LoadAdd);
        for (address, word) in loaders::rim_loader(Reader::LowSpeed) {
            panel.key(&mut s.machine, KeyEvent::from(KeyCode::Char('e')));
            assert_eq!(s.machine.mb(), word, "EXAM {address:04o}");
        }
        // A RIM tape in the ASR-33's reader; LOAD ADD 7756, START; STOP when it has run out.
        let asm = pal8::assemble(&[pal8::Source::new("hi.pa", HI)], &pal8::Options::default());
        let tape =
            pdp8::tape::rim::encode(&asm.records, &pdp8::tape::PunchOptions::default()).unwrap();
        let frames = tape.len();
        loaders::mount_tape(&mut s, Reader::LowSpeed, tape);
        panel.set_switches_by_hand(&mut s.machine, 0o7756);
        panel.press(&mut s.machine, PanelKey::LoadAdd);
        assert!(panel.press(&mut s.machine, PanelKey::Start));
        let deadline = s.machine.now() + frames as u64 * SECOND / 10 + 2 * SECOND;
        while loaders::frames_left(&s, Reader::LowSpeed) > 0 && s.machine.now() < deadline {
            s.machine.run(RunLimit::until(s.machine.now() + SECOND));
        }
        s.machine.run(RunLimit::until(s.machine.now() + SECOND));
        let stop = panel.key_at(PanelKey::Stop).unwrap();
        click(&mut panel, &mut s.machine, stop);
        assert!(!s.machine.is_running());
        // LOAD ADD 0200 from the octal keys, START: it prints HI and halts.
        for d in "0200".chars() {
            panel.key(&mut s.machine, KeyEvent::from(KeyCode::Char(d)));
        }
        panel.press(&mut s.machine, PanelKey::LoadAdd);
        assert_eq!(s.machine.cpu().pc, 0o200);
        assert!(panel.press(&mut s.machine, PanelKey::Start));
        s.machine.run(RunLimit::until(s.machine.now() + SECOND));
        let printed: Vec<u8> = s.machine.device_mut(s.console).take_output();
        assert_eq!(printed, vec![0o310, 0o311]);
        assert!(!s.machine.is_running(), "halted");
        let text = draw(&panel, &s.machine);
        assert!(text.contains("RUN○"), "{text}");
    }

    #[cfg(focal)]
    fn bin_loader_tape() -> Vec<u8> {
        std::fs::read(env!("MANIP8_BIN_LOADER")).expect("DEC's BIN loader tape")
    }
    #[cfg(not(focal))]
    fn bin_loader_tape() -> Vec<u8> {
        unreachable!("the test is ignored without the tapes")
    }

    /// Runs the machine until the reader has run out, then one second more.
    fn read_through(s: &mut System, reader: Reader) {
        let deadline = s.machine.now() + 1_000 * SECOND;
        while loaders::frames_left(s, reader) > 0 && s.machine.now() < deadline {
            s.machine.run(RunLimit::until(s.machine.now() + SECOND));
        }
        s.machine.run(RunLimit::until(s.machine.now() + SECOND));
    }

    #[test]
    #[cfg_attr(not(focal), ignore = "DEC's BIN loader tape is not here")]
    fn the_1968_bootstrap_from_the_panel_alone_with_dec_s_bin_loader() {
        let loader = bin_loader_tape();
        let mut s = System::new(MachineOptions::default());
        let mut panel = FrontPanel::new();
        // The RIM loader, switch by switch: LOAD ADD 7756, DEP seventeen times.
        panel.set_switches_by_hand(&mut s.machine, loaders::RIM_LOADER_START);
        panel.press(&mut s.machine, PanelKey::LoadAdd);
        for (_, word) in loaders::rim_loader(Reader::LowSpeed) {
            panel.set_switches_by_hand(&mut s.machine, word);
            panel.press(&mut s.machine, PanelKey::Dep);
        }
        // DEC's BIN loader through the ASR-33 reader: LOAD ADD 7756, START, STOP at its end.
        loaders::mount_tape(&mut s, Reader::LowSpeed, loader);
        panel.set_switches_by_hand(&mut s.machine, loaders::RIM_LOADER_START);
        panel.press(&mut s.machine, PanelKey::LoadAdd);
        assert!(panel.press(&mut s.machine, PanelKey::Start));
        read_through(&mut s, Reader::LowSpeed);
        panel.press(&mut s.machine, PanelKey::Stop);
        // The program's BIN tape: SR 7777 (the ASR-33 reader), LOAD ADD 7777, START.
        let asm = pal8::assemble(&[pal8::Source::new("hi.pa", HI)], &pal8::Options::default());
        loaders::mount_tape(&mut s, Reader::LowSpeed, asm.bin());
        panel.set_switches_by_hand(&mut s.machine, 0o7777);
        panel.press(&mut s.machine, PanelKey::LoadAdd);
        assert!(panel.press(&mut s.machine, PanelKey::Start));
        read_through(&mut s, Reader::LowSpeed);
        // It halts at 7700 with AC = 0: the checksum matched.
        assert!(!s.machine.is_running());
        assert_eq!((s.machine.cpu().pc, s.machine.cpu().ac), (0o7701, 0));
        panel.set_switches_by_hand(&mut s.machine, 0o200);
        panel.press(&mut s.machine, PanelKey::LoadAdd);
        assert!(panel.press(&mut s.machine, PanelKey::Start));
        s.machine.run(RunLimit::until(s.machine.now() + SECOND));
        assert_eq!(
            s.machine.device_mut(s.console).take_output(),
            vec![0o310, 0o311]
        );
    }

    /// After a run slice ended by a time limit (the consoles run the machine in 2 ms slices),
    /// STOP leaves the IR lamps on the instruction the machine stopped at, as the 8/I's do
    /// (STOP "halts at the end of the current instruction", /work/shared/research's panel
    /// notes), not on the next word; the instruction runs exactly as the run would have run it.
    #[test]
    fn stop_after_a_time_slice_shows_the_instruction_it_stopped_at() {
        // TAD 210 (3 µs); JMP 200 (1.5 µs): TAD starts at 0, 4.5, 9 µs, JMP at 3, 7.5, 12 µs.
        let program = [(0o200, 0o1210), (0o201, 0o5200), (0o210, 1)];
        let fresh = || {
            let mut s = System::new(MachineOptions::default());
            s.machine.load_image(&program);
            s.machine.load_address(0o200);
            s.machine
        };
        for (until, pc_after, opcode) in [(9_000u64, 0o201, "TAD"), (12_000, 0o200, "JMP")] {
            let mut m = fresh();
            let mut panel = FrontPanel::new();
            assert!(panel.press(&mut m, PanelKey::Start));
            m.run(RunLimit::until(until));
            let (pc, count) = (m.cpu().pc, m.instructions());
            panel.press(&mut m, PanelKey::Stop);
            assert!(!m.is_running());
            assert_eq!(
                m.instructions(),
                count + 1,
                "the instruction in progress ran"
            );
            assert_eq!(m.cpu().pc, pc_after, "PC past it (it was at {pc:04o})");
            let text = draw(&panel, &m);
            assert!(text.contains(&format!("{opcode}●")), "{text}");
            let others = ["TAD", "JMP"].into_iter().filter(|o| *o != opcode);
            for other in others {
                assert!(text.contains(&format!("{other}○")), "{text}");
            }
            // The same as not stopping: a run straight to the same instruction count is at the
            // same time with the same AC.
            let mut straight = fresh();
            straight.start();
            straight.run(RunLimit::instructions(count + 1));
            assert_eq!((straight.now(), straight.cpu().ac), (m.now(), m.cpu().ac));
        }
    }

    #[test]
    fn load_add_dep_exam_do_nothing_while_running() {
        let mut s = System::new(MachineOptions::default());
        let mut panel = FrontPanel::new();
        s.machine.load_image(&[(0o200, 0o5200)]);
        panel.set_switches_by_hand(&mut s.machine, 0o200);
        panel.press(&mut s.machine, PanelKey::LoadAdd);
        panel.press(&mut s.machine, PanelKey::Start);
        panel.set_switches_by_hand(&mut s.machine, 0o1234);
        panel.press(&mut s.machine, PanelKey::Dep);
        panel.press(&mut s.machine, PanelKey::LoadAdd);
        assert_eq!((s.machine.read(0o200), s.machine.cpu().pc), (0o5200, 0o200));
        panel.press(&mut s.machine, PanelKey::Stop);
        panel.press(&mut s.machine, PanelKey::LoadAdd);
        assert_eq!(s.machine.cpu().pc, 0o1234);
    }
}

#[cfg(test)]
mod console_tests {
    //! The panel in `manip8 run`'s console: Ctrl-T opens it, its keys and the mouse work it.
    use super::*;
    use crate::tui::app::{Action, App, Speed};
    use ratatui::Terminal;
    use ratatui::backend::TestBackend;
    use rig::{RigOptions, RigSystem};
    use table::{Scenario, Table};

    #[test]
    fn ctrl_t_opens_the_full_panel_in_the_rig_console_and_its_keys_work() {
        let scenario = Scenario::builtin("film").expect("film");
        let mut rs = RigSystem::new(Table::new(&scenario).unwrap(), RigOptions::default());
        rs.machine_mut().load_image(crate::run_cmd::PLANNER_IMAGE);
        rs.machine_mut().load_address(crate::run_cmd::PLANNER_START);
        let mut app = App::new(scenario.table_size, Speed::Times(1.0));
        let screen = |app: &App, rs: &RigSystem<Table>| {
            let mut t = Terminal::new(TestBackend::new(100, 40)).unwrap();
            t.draw(|f| crate::tui::draw::draw(f, app, rs)).unwrap();
            let b = t.backend().buffer().clone();
            (0..b.area.height)
                .map(|y| {
                    (0..b.area.width)
                        .map(|x| b[(x, y)].symbol())
                        .collect::<String>()
                })
                .collect::<Vec<_>>()
                .join("\n")
        };
        assert!(!screen(&app, &rs).contains("[LOAD ADD]"));
        let ctrl_t = KeyEvent::new(KeyCode::Char('t'), KeyModifiers::CONTROL);
        assert_eq!(app.key(ctrl_t, &mut rs), Action::Continue);
        assert!(app.front_open);
        let text = screen(&app, &rs);
        assert!(text.contains("[LOAD ADD]"), "{text}");
        assert!(text.contains(" PC ●○● ○○○ ○○○ ○○○ 5000"), "{text}");
        // The panel has the keyboard: 0 2 0 0 into the switches, l is LOAD ADD, e EXAM.
        for c in "0200le".chars() {
            app.key(KeyEvent::from(KeyCode::Char(c)), &mut rs);
        }
        assert_eq!(rs.machine().cpu().pc, 0o201);
        assert!(screen(&app, &rs).contains(" SR ▽▽▽ ▽▲▽ ▽▽▽ ▽▽▽ 0200"));
        // The mouse: a click on switch 0 (drawn in the last frame) flips it.
        let (column, row) = app.front.switch_at(0).unwrap();
        app.front.mouse(
            rs.machine_mut(),
            MouseEvent {
                kind: MouseEventKind::Down(MouseButton::Left),
                column,
                row,
                modifiers: KeyModifiers::NONE,
            },
        );
        assert_eq!(rs.machine().cpu().sr, 0o4200);
        // Ctrl-T again: the teletype has the keyboard back and the panel is closed.
        app.key(ctrl_t, &mut rs);
        assert!(!app.front_open);
        assert!(!screen(&app, &rs).contains("[LOAD ADD]"));
    }
}
