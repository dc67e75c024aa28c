//! The interactive parts of the command, driven as a person drives them: the real binary on a
//! pseudo-terminal (portable-pty: a controlling terminal of its own and a window size, which
//! a TUI needs and a safe hand-made pty cannot give), keys typed into it, what it printed read
//! back. The monitor's `manip8>` prompt (rustyline: line editing, history) after Ctrl-E, and
//! `manip8 tape --tui`'s event loop: the front panel worked from the keyboard and the mouse,
//! its screen read back through a terminal emulator (vt100).
//!
//! Where the system has no pseudo-terminals the tests say so on standard error and do
//! nothing else (every Linux CI runner has them). Every child is killed if a test takes too
//! long, so a wrong program fails the test instead of hanging the suite.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, channel};
use std::time::{Duration, Instant};

use portable_pty::{Child, CommandBuilder, MasterPty, PtySize, native_pty_system};

const LONG: Duration = Duration::from_secs(60);

/// A scratch directory for one test.
fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("manip8-pty-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

/// `source` assembled by pal8 into a BIN tape in `dir`.
fn tape(dir: &Path, name: &str, source: &str) -> PathBuf {
    let asm = pal8::assemble(
        &[pal8::Source::new(name, source)],
        &pal8::Options::default(),
    );
    assert!(!asm.has_errors());
    let path = dir.join(format!("{name}.bin"));
    std::fs::write(&path, asm.bin()).expect("tape");
    path
}

/// Text with the terminal's control sequences taken out (CSI, OSC, other escapes).
fn plain(text: &str) -> String {
    let mut out = String::new();
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if c != '\x1b' {
            out.push(c);
            continue;
        }
        match chars.next() {
            Some('[') => {
                for c in chars.by_ref() {
                    if ('\x40'..='\x7e').contains(&c) {
                        break;
                    }
                }
            }
            Some(']') => {
                for c in chars.by_ref() {
                    if c == '\x07' {
                        break;
                    }
                }
            }
            _ => {}
        }
    }
    out
}

/// manip8 running on a pseudo-terminal of `cols` × `rows`, and what it has written there.
struct Terminal {
    child: Box<dyn Child + Send + Sync>,
    keys: Box<dyn Write + Send>,
    output: Receiver<Vec<u8>>,
    /// Everything written so far, control sequences and all.
    raw: String,
    /// How much of `plain(raw)` the tests have read past.
    read_to: usize,
    /// The screen as a terminal would show it (vt100: the TUI's diffs applied).
    screen: vt100::Parser,
    _master: Box<dyn MasterPty + Send>,
}

impl Terminal {
    /// Starts `manip8 args…` in `dir`; `None` (said on standard error) where the system has no
    /// pseudo-terminals.
    #[allow(clippy::print_stderr)] // why a test did nothing is for whoever runs it
    fn start(dir: &Path, args: &[&str], cols: u16, rows: u16) -> Option<Terminal> {
        let size = PtySize {
            rows,
            cols,
            pixel_width: 0,
            pixel_height: 0,
        };
        let pair = match native_pty_system().openpty(size) {
            Ok(pair) => pair,
            Err(e) => {
                eprintln!("skipped: this system gives no pseudo-terminal ({e:#})");
                return None;
            }
        };
        let mut cmd = CommandBuilder::new(env!("CARGO_BIN_EXE_manip8"));
        cmd.args(args);
        cmd.cwd(dir);
        cmd.env("TERM", "xterm-256color");
        let child = pair.slave.spawn_command(cmd).expect("start manip8");
        drop(pair.slave);
        let mut reader = pair.master.try_clone_reader().expect("the pty's output");
        let keys = pair.master.take_writer().expect("the pty's input");
        let (tx, output) = channel();
        std::thread::spawn(move || {
            let mut buf = [0u8; 4096];
            while let Ok(n @ 1..) = reader.read(&mut buf) {
                if tx.send(buf[..n].to_vec()).is_err() {
                    break;
                }
            }
        });
        Some(Terminal {
            child,
            keys,
            output,
            raw: String::new(),
            read_to: 0,
            screen: vt100::Parser::new(
                rows.try_into().expect("rows"),
                cols.try_into().expect("columns"),
                0,
            ),
            _master: pair.master,
        })
    }

    /// Takes what has come within `wait`; false if nothing did.
    fn receive(&mut self, wait: Duration) -> bool {
        match self.output.recv_timeout(wait) {
            Ok(chunk) => {
                self.screen.process(&chunk);
                self.raw.push_str(&String::from_utf8_lossy(&chunk));
                true
            }
            Err(_) => false,
        }
    }

    /// Types `keys` (bytes as a terminal sends them).
    fn type_keys(&mut self, keys: &str) {
        self.keys.write_all(keys.as_bytes()).expect("type");
        self.keys.flush().expect("type");
    }

    /// Waits until the text (control sequences taken out) shows `needle` after what was read
    /// so far; reads past it and returns the text from the old place to the needle's end.
    /// Panics with what came after [`LONG`].
    fn expect(&mut self, needle: &str) -> String {
        let end = Instant::now() + LONG;
        loop {
            let text = plain(&self.raw);
            if let Some(i) = text.get(self.read_to..).and_then(|t| t.find(needle)) {
                let upto = self.read_to + i + needle.len();
                let seen = text[self.read_to..upto].to_string();
                self.read_to = upto;
                return seen;
            }
            let left = end.saturating_duration_since(Instant::now());
            if !self.receive(left) {
                let _ = self.child.kill();
                panic!(
                    "no {needle:?} within {LONG:?}; the text after the last match:\n{}",
                    text.get(self.read_to..).unwrap_or("")
                );
            }
        }
    }

    /// Waits until the screen (as a terminal shows it) has a line containing each of
    /// `needles`, and returns the screen's text.
    fn expect_screen(&mut self, needles: &[&str]) -> String {
        let end = Instant::now() + LONG;
        loop {
            let text = self.screen.screen().contents();
            if needles.iter().all(|n| text.lines().any(|l| l.contains(n))) {
                return text;
            }
            let left = end.saturating_duration_since(Instant::now());
            if !self.receive(left) {
                let _ = self.child.kill();
                panic!("{needles:?} not on the screen within {LONG:?}:\n{text}");
            }
        }
    }

    /// The text of the screen's row `y` (0 is the top).
    fn row(&self, y: u16) -> String {
        let screen = self.screen.screen();
        let (_, cols) = screen.size();
        screen.contents_between(y, 0, y, cols.get())
    }

    /// Waits for the program to exit (killing it after [`LONG`]); its exit status and the
    /// text it wrote after what was read.
    fn finish(mut self) -> (u32, String) {
        let end = Instant::now() + LONG;
        let status = loop {
            if let Some(status) = self.child.try_wait().expect("wait") {
                break status;
            }
            if Instant::now() > end {
                let _ = self.child.kill();
                panic!("manip8 did not exit within {LONG:?}:\n{}", plain(&self.raw));
            }
            while self.receive(Duration::from_millis(20)) {}
        };
        // What was written before the end is in the pty already.
        while self.receive(Duration::from_millis(300)) {}
        let text = plain(&self.raw);
        (
            status.exit_code(),
            text.get(self.read_to..).unwrap_or("").to_string(),
        )
    }
}

/// Keys as a terminal sends them.
const CTRL_A: &str = "\x01";
const CTRL_E: &str = "\x05";
const CTRL_Q: &str = "\x11";
const CTRL_T: &str = "\x14";
const RUBOUT: &str = "\x7f";
const UP: &str = "\x1b[A";
const LEFT: &str = "\x1b[D";

#[test]
fn ctrl_e_gives_the_monitor_prompt_with_line_editing_and_history() {
    let dir = scratch("prompt");
    // A program that runs for ever: ISZ 300; JMP 200; JMP 200 (where the ISZ skips to).
    let prog = tape(
        &dir,
        "loop",
        "*200\nLOOP,\tISZ 300\n\tJMP LOOP\n\tJMP LOOP\n$\n",
    );
    let prog = prog.to_str().expect("a path");
    let Some(mut t) = Terminal::start(&dir, &["tape", prog, "--realtime"], 80, 24) else {
        return;
    };
    t.expect("Ctrl-E stops");
    t.type_keys(CTRL_E);
    let stopped = t.expect("manip8> ");
    assert!(stopped.contains("Simulation stopped, PC: 020"), "{stopped}");
    // Editing: a digit too many, rubbed out: E 200, not E 2001.
    t.type_keys(&format!("E 2001{RUBOUT}\r"));
    t.expect("0200:\t2300");
    t.expect("manip8> ");
    // History: ↑ brings the last line back.
    t.type_keys(&format!("{UP}\r"));
    t.expect("0200:\t2300");
    t.expect("manip8> ");
    // The cursor: 201, then to the line's start (Ctrl-A) and "E " in front of it.
    t.type_keys(&format!("201{CTRL_A}E \r"));
    t.expect("0201:\t5200");
    t.expect("manip8> ");
    // An instruction deposited through pal8, examined symbolically.
    t.type_keys("D 210 TAD I 10\r");
    t.expect("manip8> ");
    // ← into the middle of a line: "E -m 20", ←, "1" is E -m 210.
    t.type_keys(&format!("E -m 20{LEFT}1\r"));
    t.expect("0210:\t1410\tTAD I 0010");
    // CONT runs the program on; Ctrl-E stops it again, at the same prompt.
    t.type_keys("CONT\r");
    std::thread::sleep(Duration::from_millis(300));
    t.type_keys(CTRL_E);
    t.expect("Simulation stopped, PC: 020");
    t.expect("manip8> ");
    // The history outlives the run: E 200 (once: a line repeated is kept once), E 201, D,
    // E -m, CONT; five ↑ are E 200.
    t.type_keys(&format!("{UP}{UP}{UP}{UP}{UP}\r"));
    t.expect("0200:\t2300");
    t.expect("manip8> ");
    t.type_keys("QUIT\r");
    let (status, rest) = t.finish();
    assert_eq!(status, 0, "{rest}");
    assert!(rest.contains("stopped by ^E at PC=020"), "{rest}");
}

#[test]
fn the_tape_console_runs_a_program_toggled_in_on_its_front_panel() {
    let dir = scratch("panel");
    // No tape: core is empty and the machine stopped, as an 8/I at power-on.
    let Some(mut t) = Terminal::start(&dir, &["tape", "--tui"], 100, 30) else {
        return;
    };
    t.expect_screen(&["PDP-8/I front panel", "RUN○"]);
    // Ctrl-T gives the keyboard to the panel: octal digits set the switches, l LOAD ADD,
    // d DEP, s START. At 0300: IAC, IAC, HLT.
    t.type_keys(CTRL_T);
    t.expect_screen(&["the keyboard works its keys"]);
    t.type_keys("0300l7001d7001d7402d0300l");
    t.expect_screen(&[" PC ○○○ ○●● ○○○ ○○○ 0300", " SR ▽▽▽ ▽▲▲ ▽▽▽ ▽▽▽ 0300"]);
    t.type_keys("s");
    // It halts at once (4.5 µs): PC 0303, AC 2, RUN out, the IR's OPR lamp lit by the HLT.
    let screen = t.expect_screen(&[" PC ○○○ ○●● ○○○ ○●● 0303", " AC ○○○ ○○○ ○○○ ○●○ 0002"]);
    assert!(
        screen.contains("RUN○") && screen.contains("OPR●"),
        "{screen}"
    );
    // Flip switch 0 (the leftmost, 4000) with the mouse: a click where the panel drew it
    // (SGR mouse reports count from 1).
    let (row, col) = (0..30u16)
        .find_map(|y| {
            t.row(y)
                .find(" SR ")
                .map(|x| (y, t.row(y)[..x].chars().count() as u16 + 4))
        })
        .expect("the switches' row");
    t.type_keys(&format!(
        "\x1b[<0;{};{}M\x1b[<0;{};{}m",
        col + 1,
        row + 1,
        col + 1,
        row + 1
    ));
    t.expect_screen(&[" SR ▲▽▽ ▽▲▲ ▽▽▽ ▽▽▽ 4300"]);
    // The monitor, to see what the machine did.
    t.type_keys(CTRL_E);
    t.expect("manip8> ");
    t.type_keys("E 300-302\r");
    let words = t.expect("manip8> ");
    for (address, word) in [("0300", "7001"), ("0301", "7001"), ("0302", "7402")] {
        assert!(words.contains(&format!("{address}:\t{word}")), "{words:?}");
    }
    t.type_keys("E PC AC SR IR\r");
    let registers = t.expect("manip8> ");
    for (name, value) in [
        ("PC", "0303"),
        ("AC", "0002"),
        ("SR", "4300"),
        ("IR", "7000"),
    ] {
        assert!(
            registers.contains(&format!("{name}:\t{value}")),
            "{name}: {registers:?}"
        );
    }
    t.type_keys("SHOW TIME\r");
    let time = t.expect("manip8> ");
    assert!(
        time.contains("3 instructions") && time.contains("0.000004500"),
        "{time:?}"
    );
    // A breakpoint at 0301: GO 300 brings the console back and runs it again, which stops at
    // the breakpoint with the prompt (one IAC run), CONT runs it to its HLT in the console;
    // then Ctrl-Q leaves with the stop line.
    t.type_keys("BREAK 301\r");
    t.expect("manip8> ");
    t.type_keys("GO 300\r");
    t.expect("Breakpoint, PC: 0301 (IAC)  AC=0001");
    t.expect("manip8> ");
    t.type_keys("CONT\r");
    t.expect_screen(&["PDP-8/I front panel", " AC ○○○ ○○○ ○○○ ○●○ 0002", "RUN○"]);
    t.type_keys(CTRL_Q);
    let (status, rest) = t.finish();
    assert_eq!(status, 0, "{rest}");
    assert!(
        rest.contains(
            "quit by ^Q at the console, the processor halted at PC=0303 AC=0002 L=0 MQ=0000 \
             after 6 instructions, 0.000009000 s emulated"
        ),
        "{rest}"
    );
}

#[test]
fn the_rig_console_shows_fords_passes_and_writes_their_frames() {
    let dir = scratch("ford");
    std::fs::write(dir.join("is.txt"), "IS\n05,09\n").expect("script");
    let args = [
        "run",
        "--tui",
        "--scenario",
        "thesis-maze",
        "--walls-known",
        "--script",
        "is.txt",
        "--speed",
        "100",
        "--svg-passes",
        "frames",
        "--svg-passes-beside",
        "maze",
    ];
    let Some(mut t) = Terminal::start(&dir, &args, 160, 30) else {
        return;
    };
    t.expect_screen(&["GR AT EQ. FS?"]);
    // Ctrl-F: the page, the planning on thesis-maze and the same IS on maze beside it.
    t.type_keys("\x06");
    let screen = t.expect_screen(&[
        "Ford: thesis-maze from (05,09), planning 1 of 1",
        "Ford: maze from (05,09), planning 1 of 1",
    ]);
    assert!(screen.contains("pass 22 of 22"), "{screen}");
    assert!(screen.contains("pass 6 of 6 (settled)"), "{screen}");
    // ← steps both back a pass; the compact panel is still under the page at 30 rows.
    t.type_keys(LEFT);
    let screen = t.expect_screen(&["pass 21 of 22", "┌ PDP-8/I"]);
    assert!(
        screen.contains("no state improved: equilibrium"),
        "{screen}"
    );
    // Ctrl-P on the page: the frames, 22 of them (the longer planning's passes).
    t.type_keys("\x10");
    t.expect_screen(&["22 frames of Ford's passes written to frames"]);
    // Ctrl-E in the console: the monitor's prompt on the main screen, with the planner's
    // labels; CONT brings the console back, Ford page and all.
    t.type_keys(CTRL_E);
    t.expect("manip8> ");
    t.type_keys("E -m ALGRTM\r");
    t.expect(" ALGRTM,\t");
    t.type_keys("CONT\r");
    t.expect_screen(&["Ford: thesis-maze from (05,09)", "┌ PDP-8/I"]);
    t.type_keys(CTRL_Q);
    let (status, rest) = t.finish();
    assert_eq!(status, 0, "{rest}");
    let frames = std::fs::read_dir(dir.join("frames"))
        .expect("frames")
        .count();
    assert_eq!(frames, 22);
    let first = std::fs::read_to_string(dir.join("frames/ford-01-pass-01.svg")).expect("svg");
    assert!(
        first.contains("thesis-maze: Ford from (5,9)") && first.contains("maze: Ford from (5,9)")
    );
}

#[test]
fn ctrl_e_in_manip8_run_knows_the_planners_labels_and_stops_at_its_breakpoints() {
    let dir = scratch("run");
    let Some(mut t) = Terminal::start(&dir, &["run", "--no-tui", "--speed", "10"], 80, 24) else {
        return;
    };
    t.expect("Ctrl-E stops");
    t.expect("READY");
    t.type_keys(CTRL_E);
    t.expect("manip8> ");
    // The planner's labels, embedded at build time: in the disassembly and as an address.
    t.type_keys("E -m ALGRTM\r");
    t.expect(" ALGRTM,\t");
    t.type_keys("BREAK ALGRTM+1\r");
    t.type_keys("SHOW BREAK\r");
    t.expect("ALGRTM+1");
    t.type_keys("CONT\r");
    t.expect("Ctrl-E stops");
    // Back at the teletype (keys typed before its raw mode is on would go to the line
    // editor's read-ahead): IS 02,02 makes the planner run Ford's algorithm, which stops it at
    // the breakpoint, before the instruction after ALGRTM's entry word.
    std::thread::sleep(Duration::from_millis(300));
    t.type_keys("IS");
    let paper = t.expect("INIT STATE=(");
    // The paper goes on where it was: what was printed before Ctrl-E is not printed again.
    assert!(!paper.contains("READY"), "{paper:?}");
    t.type_keys("02,02");
    let stop = t.expect("manip8> ");
    assert!(stop.contains("Breakpoint, PC: "), "{stop:?}");
    t.type_keys("E PC\r");
    let pc = t.expect("manip8> ");
    t.type_keys("E -m ALGRTM+1\r");
    let at = t.expect("manip8> ");
    let address = at
        .lines()
        .find_map(|l| l.split(':').next().filter(|a| a.len() == 4))
        .expect("an address");
    assert!(pc.contains(&format!("PC:\t{address}")), "{pc:?} vs {at:?}");
    t.type_keys("QUIT\r");
    let (status, rest) = t.finish();
    assert_eq!(status, 0, "{rest}");
    // QUIT ends the run; the stop line says how the last run ended.
    assert!(rest.contains("stopped at a breakpoint at PC="), "{rest}");
}

#[test]
fn the_tape_console_ends_at_a_limit_as_a_bare_run_does() {
    let dir = scratch("limit");
    let prog = tape(&dir, "loop", "*200\nLOOP,\tJMP LOOP\n$\n");
    let prog = prog.to_str().expect("a path");
    let args = ["tape", prog, "--tui", "--limit-time", "0.25"];
    let Some(mut t) = Terminal::start(&dir, &args, 100, 30) else {
        return;
    };
    t.expect_screen(&["PDP-8/I front panel"]);
    let (status, rest) = t.finish();
    assert_eq!(status, 3, "{rest}");
    assert!(
        rest.contains("time limit reached at PC=0200") && rest.contains(" 0.250000500 s emulated"),
        "{rest}"
    );
    // The console's keyboard is the operator's: a script's options are refused plainly.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_manip8"))
        .args(["tape", prog, "--tui", "--input", "X"])
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--input") && err.contains("--tui"), "{err}");
}
