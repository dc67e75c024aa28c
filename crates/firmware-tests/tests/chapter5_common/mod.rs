//! What the Chapter V tests share (docs/chapter5.md): the built-in planner, Chapter V's
//! sources included, the scripted dialogues, breakpoint timing.

#![allow(dead_code, clippy::print_stdout)]

use firmware_tests::{SOURCES, Session, addr};
use pdp8::time::{MILLISECOND, Nanos, SECOND};
use rig::{RigOptions, RigSystem, SessionStop};
use table::{Scenario, Table};

/// One second of emulated time.
pub const S: Nanos = SECOND;

/// The built-in planner, Chapter V included (its `ch5*.pa` are in `order.txt`, so in
/// [`SOURCES`], between the planner's and `end.pa`: docs/chapter5.md, "Where Chapter V
/// lives"). Every Chapter V test runs on this image.
pub fn assemble() -> pal8::Assembly {
    assemble_with(&[])
}

/// [`assemble`] with assembly-time options (`maze.pa`, a walls option) before `end.pa`.
pub fn assemble_with(options: &[(&str, &str)]) -> pal8::Assembly {
    assert!(
        SOURCES.iter().any(|(name, _)| name.starts_with("ch5")),
        "Chapter V is in order.txt"
    );
    firmware_tests::assemble(options)
}

/// A session of the planner with Chapter V on a built-in scenario, started at 5000.
pub fn session(scenario: &str) -> Session {
    session_on(&Scenario::builtin(scenario).unwrap())
}

/// A session of the image `asm` (which must have assembled without errors: `what` names it in
/// the failure) on `scenario`, started at 5000.
fn started(what: &str, asm: pal8::Assembly, scenario: &Scenario) -> Session {
    assert!(
        !asm.has_errors(),
        "{what} assembles: {:?}",
        asm.diagnostics
            .iter()
            .filter(|d| d.severity == pal8::Severity::Error)
            .take(5)
            .map(|d| d.render())
            .collect::<Vec<_>>()
    );
    let table = Table::new(scenario).unwrap();
    let mut sys = RigSystem::new(table, RigOptions::default());
    sys.load_image(&asm.image);
    sys.start(addr::START);
    Session { sys, asm }
}

/// A session of the planner with Chapter V on `scenario`, started at 5000.
pub fn session_on(scenario: &Scenario) -> Session {
    session_with(scenario, &[])
}

/// [`session_on`] with assembly-time options.
pub fn session_with(scenario: &Scenario, options: &[(&str, &str)]) -> Session {
    started(
        "the planner with chapter V",
        assemble_with(options),
        scenario,
    )
}

/// The empty table, the jaws at (1,1).
pub fn empty() -> Scenario {
    Scenario::from_toml("[jaws]\ngrid = [1, 1]\nopening = 0.0\n", "empty").unwrap()
}

/// The NM dialogue naming every wall cell of a scenario as W, then the objects.
pub fn naming(scenario: &str, objects: &[(&str, (i32, i32))]) -> Vec<String> {
    let w = table::formal::World::from_scenario(&Scenario::builtin(scenario).unwrap());
    let mut lines = Vec::new();
    for (k, &wall) in w.wall.iter().enumerate() {
        if wall {
            let (x, y) = table::formal::point(k);
            lines.extend(["NM".to_string(), format!("{x:02},{y:02}"), "W".to_string()]);
        }
    }
    for (name, (x, y)) in objects {
        lines.extend(["NM".to_string(), format!("{x:02},{y:02}"), name.to_string()]);
    }
    lines
}

/// Types `lines` and waits for READY.
pub fn say<T: AsRef<str>>(s: &mut Session, lines: &[T]) {
    let stop = s.dialogue(lines.iter().map(|l| l.as_ref().to_string()), 3000 * S);
    assert_eq!(stop, SessionStop::ScriptDone, "{}", s.text());
    assert!(s.until_ready(600 * S), "{}", s.text());
}

/// Emulated time between pairs of breakpoints (entry, exit), summed, while `lines` are typed
/// and the program comes back to READY.
pub struct Timed {
    /// The printout from the first line typed to READY.
    pub text: String,
    /// The time inside each (entry, exit) pair.
    pub inside: Vec<Nanos>,
}

/// Types `lines` and times the intervals between each pair of `marks` (entry, exit).
pub fn timed(s: &mut Session, lines: &[&str], marks: &[(u16, u16)]) -> Timed {
    let before = s.text().len();
    for &(a, b) in marks {
        s.sys.machine_mut().set_breakpoint(a);
        s.sys.machine_mut().set_breakpoint(b);
    }
    let mut inside = vec![0; marks.len()];
    let mut since = vec![0; marks.len()];
    let mut hit = |s: &mut Session, a: u16| {
        let now = s.sys.now();
        for (i, &(entry, exit)) in marks.iter().enumerate() {
            if a == entry {
                since[i] = now;
            }
            if a == exit {
                inside[i] += now - since[i];
            }
        }
    };
    s.sys.script_lines(lines.iter().copied());
    let end = s.sys.now() + 3000 * S;
    loop {
        match s.sys.run_script(end) {
            SessionStop::Breakpoint(a) => hit(s, a),
            SessionStop::ScriptDone => break,
            other => panic!("{other:?}: {}", s.text()),
        }
    }
    while s.sys.now() < end && !s.at_ready() {
        if let pdp8::machine::StopReason::Breakpoint(a) = s.sys.run_for(10 * MILLISECOND) {
            hit(s, a);
        }
    }
    for &(a, b) in marks {
        s.sys.machine_mut().clear_breakpoint(a);
        s.sys.machine_mut().clear_breakpoint(b);
    }
    assert!(s.at_ready(), "{}", s.text());
    Timed {
        text: s.text()[before..].to_string(),
        inside,
    }
}

/// Where the tests' driver goes: the top of the loaders' page (nothing is loaded there in the
/// emulator): `JMS I` the routine, then a jump to itself (the breakpoint).
const DRIVER: u16 = 0o7770;

/// One call of a shortest-path routine: its emulated time and the passes (states expanded
/// for A*) it left in PASSES.
#[derive(Debug, Clone, Copy)]
pub struct Call {
    /// Emulated nanoseconds from the routine's first instruction to its return.
    pub time: Nanos,
    /// PASSES afterwards.
    pub passes: u16,
}

/// Calls `routine` (ALGRTM or ASTAR) from STRTK = `from` (to FINK = `to`) as PLAN would, with
/// the program idle at READY: a driver in the loaders' page, the CPU's registers restored
/// afterwards, so the dialogue goes on as before.
pub fn call_path(s: &mut Session, routine: u16, from: (i32, i32), to: (i32, i32)) -> Call {
    assert!(s.at_ready(), "{}", s.text());
    while s.sys.machine().next_major_state() != pdp8::model::MajorState::Fetch {
        s.sys.run_for(1000);
    }
    let cpu = s.sys.machine().cpu();
    let saved = (cpu.pc, cpu.ac, cpu.link);
    let m = s.sys.machine_mut();
    m.write(0o34, firmware_tests::index(from.0, from.1) as u16);
    m.write(0o35, firmware_tests::index(to.0, to.1) as u16);
    m.load_words(DRIVER, &[0o4772, 0o5371, routine]);
    m.cpu_mut().pc = DRIVER;
    m.cpu_mut().ac = 0;
    m.set_breakpoint(routine + 1);
    m.set_breakpoint(DRIVER + 1);
    let mut start = None;
    let end = s.sys.now() + 60 * S;
    let time = loop {
        match s.sys.run_until(end) {
            pdp8::machine::StopReason::Breakpoint(a) if a == routine + 1 => {
                start = Some(s.sys.now());
            }
            pdp8::machine::StopReason::Breakpoint(a) if a == DRIVER + 1 => {
                break s.sys.now() - start.expect("the routine entered");
            }
            other => panic!("{other:?} while the routine ran"),
        }
    };
    let m = s.sys.machine_mut();
    m.clear_breakpoint(routine + 1);
    m.clear_breakpoint(DRIVER + 1);
    let cpu = m.cpu_mut();
    (cpu.pc, cpu.ac, cpu.link) = saved;
    Call {
        time,
        passes: m.read(addr::PASSES),
    }
}

/// Types Chapter V's command `command` (TK, DW, SW) in `s` at READY.
pub fn enter(s: &mut Session, command: &str) {
    assert!(s.at_ready(), "{}", s.text());
    s.sys.script_lines([command]);
}

/// The thesis's Figure 13 as the host's eq. 9 sees it (`figure13` scenario): A to (11,13), the
/// jaws ending on (13,12), blockers B1 and B2, the places L1–L3.
#[allow(dead_code)] // Each test binary uses its own part of this module.
pub fn figure13_host() -> table::formal::Doorway {
    table::formal::Doorway::from_scenario(
        &Scenario::builtin("figure13").unwrap(),
        "A",
        &["B1", "B2"],
        (11, 13),
        (13, 12),
        &[(12, 4), (3, 13), (10, 4)],
    )
    .unwrap()
}

/// NM, the point and W for every wall point of `w`, in index order: the lines by which an
/// operator tells the planner the walls before a Chapter V command.
#[allow(dead_code)] // Each test binary uses its own part of this module.
pub fn wall_naming(w: &table::formal::World) -> Vec<String> {
    (0..225)
        .filter(|&k| w.wall[k])
        .flat_map(|k| {
            let (x, y) = table::formal::point(k);
            ["NM".to_string(), format!("{x:02},{y:02}"), "W".to_string()]
        })
        .collect()
}

/// The lines that tell the planner where `sc`'s walls and Figure 13's blocks are (CL, then NM
/// for every wall point, B1, B2 and A1, then IS at (3,2)), as an operator would type them.
#[allow(dead_code)] // Each test binary uses its own part of this module.
pub fn figure13_naming(sc: &Scenario) -> Vec<String> {
    let w = table::formal::World::from_scenario(sc);
    let mut script = vec!["CL".to_string()];
    script.extend(wall_naming(&w));
    script.extend(
        [
            "NM", "07,08", "B1", "NM", "07,10", "B2", "NM", "04,04", "A1", "IS", "03,02",
        ]
        .map(String::from),
    );
    script
}

/// Types each of `bad` (a command's lines) and checks that the planner refused it: a `?` and
/// READY at the end.
#[allow(dead_code)] // Each test binary uses its own part of this module.
pub fn refuses_each(s: &mut Session, bad: &[Vec<&str>]) {
    for lines in bad {
        let before = s.text().len();
        say(s, lines);
        let typed = &s.text()[before..];
        assert!(
            typed.contains('?') && typed.ends_with("READY\n"),
            "{lines:?}: {typed}"
        );
    }
}
