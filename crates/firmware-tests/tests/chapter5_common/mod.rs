//! What the Chapter V tests share (docs/chapter5.md): the image with Chapter V's sources, the
//! scripted dialogues, breakpoint timing.

#![allow(dead_code, clippy::print_stdout)]

use firmware_tests::{SOURCES, Session, addr};
use pdp8::time::{MILLISECOND, Nanos, SECOND};
use rig::{RigOptions, RigSystem, SessionStop};
use table::{Scenario, Table};

/// One second of emulated time.
pub const S: Nanos = SECOND;

/// Chapter V's sources (docs/chapter5.md, "Where Chapter V lives"), assembled after the
/// planner's and before `end.pa`, each on its own page of 5200-6777.
pub const CH5: &[(&str, &str)] = &[
    (
        "ch5dw.pa",
        include_str!("../../../../firmware/planner/ch5dw.pa"),
    ),
    (
        "ch5tree.pa",
        include_str!("../../../../firmware/planner/ch5tree.pa"),
    ),
    (
        "ch5stack.pa",
        include_str!("../../../../firmware/planner/ch5stack.pa"),
    ),
    (
        "ch5take.pa",
        include_str!("../../../../firmware/planner/ch5take.pa"),
    ),
    (
        "ch5astar.pa",
        include_str!("../../../../firmware/planner/ch5astar.pa"),
    ),
    (
        "ch5res.pa",
        include_str!("../../../../firmware/planner/ch5res.pa"),
    ),
    (
        "ch5cmd.pa",
        include_str!("../../../../firmware/planner/ch5cmd.pa"),
    ),
    (
        "ch5sw.pa",
        include_str!("../../../../firmware/planner/ch5sw.pa"),
    ),
];

/// The execution of TK, SW and DW (PK, CY and plain paths from the units of a plan): only in
/// an image with part 2 (PLAN, SENSE, PDONE), so not in the test image of today's planner.
pub const CH5_EXEC: (&str, &str) = (
    "ch5exec.pa",
    include_str!("../../../../firmware/planner/ch5exec.pa"),
);

/// The planner's sources that still sit in 5200-7577 (issue 11 has moved all of part 2 into the
/// thesis's map but EST, page 26, and PLAN, page 27), and where the test image puts them: above
/// Chapter V, in 7400-7777 (pages 36 and 37; nothing of the test image uses the loaders' page).
const PART2_OUTSIDE: &[(&str, (&str, &str))] = &[
    ("est.pa", ("\n*5400", "\n*7400")),
    ("pkcy.pa", ("\n*5600", "\n*7600")),
];

/// What the test image has of `ch5exec.pa` (no execution in it): the words SW's answer names,
/// ULPUT keeping nothing. It goes after EST on page 36.
const EXEC_LEFT_OUT: &str = "ULPUT,  0\n        CLA\n        JMP I ULPUT\n";

/// Whether Chapter V is in the built-in planner: its sources in `order.txt` (so in
/// [`SOURCES`]), between the planner's and `end.pa`. Then every image here is that one.
pub fn built_in() -> bool {
    SOURCES.iter().any(|(name, _)| name.starts_with("ch5"))
}

/// Whether the planner's own sources still use 5200-7577 (issue 11 not finished).
pub fn part2_outside() -> bool {
    SOURCES
        .iter()
        .any(|(name, text)| *name == "est.pa" && text.contains("\n*5400"))
}

/// The labels a source defines (`NAME,` or `NAME=` at a line's start).
fn labels(text: &str) -> Vec<String> {
    text.lines()
        .filter_map(|l| {
            let end = l.find([',', '='])?;
            let name = &l[..end];
            (!name.is_empty()
                && name.starts_with(|c: char| c.is_ascii_uppercase())
                && name
                    .chars()
                    .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit()))
            .then(|| name.to_string())
        })
        .collect()
}

/// The planner with Chapter V. While part of the planner is still outside the thesis's map
/// this is the **test image** of docs/chapter5.md: EST and PLAN moved above Chapter V
/// ([`PART2_OUTSIDE`]) and no execution. Once the planner is inside the map, it is the
/// built-in image's sources as they are, with the execution.
pub fn assemble() -> pal8::Assembly {
    assemble_with(&[])
}

/// [`assemble`] with assembly-time options (`maze.pa`, a walls option) before Chapter V's
/// sources.
pub fn assemble_with(options: &[(&str, &str)]) -> pal8::Assembly {
    if built_in() {
        return firmware_tests::assemble(options);
    }
    let mut sources = Vec::new();
    let outside = part2_outside();
    for (name, text) in SOURCES {
        let mut text = text.to_string();
        if outside && let Some((_, (from, to))) = PART2_OUTSIDE.iter().find(|(n, _)| n == name) {
            text = text.replacen(from, to, 1);
            if *name == "est.pa" {
                text.push_str(EXEC_LEFT_OUT);
            }
        }
        if *name == "end.pa" {
            if outside {
                // No execution in this image: a plan is only typed.
                sources.push(pal8::Source::new(
                    "exec-left-out.pa",
                    "EXGO=NEWGR\nEXRUN=NEWGR\nUL=2741\nEDST=MPTR\nEJW=BPTR\n",
                ));
            }
            for (n, t) in options {
                sources.push(pal8::Source::new(*n, *t));
            }
            for (n, t) in CH5 {
                sources.push(pal8::Source::new(*n, *t));
            }
            if !outside {
                sources.push(pal8::Source::new(CH5_EXEC.0, CH5_EXEC.1));
            }
        }
        sources.push(pal8::Source::new(*name, text));
    }
    pal8::assemble(&sources, &pal8::Options::default())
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

/// The execution's test image on today's planner (docs/chapter5.md): the whole planner, part
/// 2 where it is, and `ch5exec.pa` alone on the page
/// 7000 (Chapter V's planning pages are where part 2 still is; the words it names are defined
/// as in `ch5dw.pa` and `ch5sw.pa`, SW's on-page ones as 7777). The tests write a plan's units
/// into UL and start EXRUN, as DW, SW and TK do after typing the plan.
pub fn assemble_exec() -> pal8::Assembly {
    if built_in() {
        return firmware_tests::assemble(&[]);
    }
    let mut sources = Vec::new();
    let equates = |text: &str| -> String {
        text.lines()
            .take_while(|l| !l.starts_with('*'))
            .filter(|l| {
                l.split_once('=')
                    .is_some_and(|(n, _)| !n.is_empty() && !n.contains([' ', '/', '"']))
            })
            .map(|l| format!("{l}\n"))
            .collect()
    };
    for (name, text) in SOURCES {
        let text = text.to_string();
        if *name == "end.pa" {
            let mut defs = equates(CH5[0].1);
            defs.push_str(&equates(
                CH5.iter().find(|(n, _)| *n == "ch5sw.pa").unwrap().1,
            ));
            defs.push_str("SA=7777\nSB=7777\n");
            sources.push(pal8::Source::new("ch5-words.pa", defs));
            let exec = CH5_EXEC.1.replacen("\n*7400", "\n*7000", 1);
            sources.push(pal8::Source::new(CH5_EXEC.0, exec));
        }
        sources.push(pal8::Source::new(*name, text));
    }
    pal8::assemble(&sources, &pal8::Options::default())
}

/// A session of the execution's test image on `scenario`.
pub fn exec_session(scenario: &Scenario) -> Session {
    started("the execution's test image", assemble_exec(), scenario)
}

/// The typed commands' execution test image on today's planner: the whole planner but EST
/// (page 26: a collision is not estimated in it, so its tests meet none — every wall named),
/// and the pages of TK and DW with the execution, moved by text to the pages left free (26,
/// 31, 33–36); A*, SW and Chapter V's command table left out (their labels 7777: the tests
/// enter TK or DW as CMDINT would, AC clear, the next line read by the command).
pub fn assemble_typed_exec() -> pal8::Assembly {
    if built_in() {
        return firmware_tests::assemble(&[]);
    }
    // Pages 31 and 33 are free since issue 11 (part 2 keeps 25, 26, 27, 30, 32); EST's page
    // 26 is given up (a collision is not estimated in this image).
    let moved: &[(&str, &str, &str)] = &[
        ("ch5dw.pa", "\n*5200", "\n*6200"),
        ("ch5tree.pa", "\n*5400", "\n*5400"),
        ("ch5stack.pa", "\n*5600", "\n*6600"),
        ("ch5take.pa", "\n*6000", "\n*7000"),
        ("ch5res.pa", "\n*6400", "\n*7200"),
        ("ch5exec.pa", "\n*7400", "\n*7400"),
    ];
    let left_out: Vec<String> = SOURCES
        .iter()
        .filter(|(n, _)| *n == "est.pa")
        .chain(
            CH5.iter()
                .filter(|(n, _)| *n == "ch5astar.pa" || *n == "ch5cmd.pa" || *n == "ch5sw.pa"),
        )
        .flat_map(|(_, t)| labels(t))
        .collect();
    let mut kept = Vec::new();
    let mut sources = Vec::new();
    for (name, text) in SOURCES {
        if *name == "est.pa" {
            continue;
        }
        let text = text.to_string();
        if *name == "end.pa" {
            let mut ours = Vec::new();
            for (file, from, to) in moved {
                let t = CH5
                    .iter()
                    .chain(std::iter::once(&CH5_EXEC))
                    .find(|(n, _)| n == file)
                    .expect("a Chapter V source")
                    .1
                    .replacen(from, to, 1);
                kept.extend(labels(&t));
                ours.push(pal8::Source::new(*file, t));
            }
            let dummies: String = left_out
                .iter()
                .filter(|l| !kept.contains(*l))
                .map(|l| format!("{l}=7777\n"))
                .collect();
            sources.push(pal8::Source::new("left-out.pa", dummies));
            sources.extend(ours);
        } else {
            kept.extend(labels(&text));
        }
        sources.push(pal8::Source::new(*name, text));
    }
    pal8::assemble(&sources, &pal8::Options::default())
}

/// Starts Chapter V's command `command` (TK, DW, SW) in `s` at READY: typed, when the image
/// has Chapter V's command table (C5TAB loaded); in the typed execution's test image, which has none,
/// entered as CMDINT enters a command (the line typed, a new line, AC clear: the PC at the
/// command's routine).
pub fn enter(s: &mut Session, command: &str) {
    assert!(s.at_ready(), "{}", s.text());
    let table = s.asm.symbol("C5TAB").map(|t| t.value);
    if table.is_some_and(|t| s.asm.image.get(0, t).is_some()) {
        s.sys.script_lines([command]);
        return;
    }
    while s.sys.machine().next_major_state() != pdp8::model::MajorState::Fetch {
        s.sys.run_for(1000);
    }
    let at = s.symbol(command);
    let cpu = s.sys.machine_mut().cpu_mut();
    cpu.pc = at;
    cpu.ac = 0;
}

/// A session of [`assemble_typed_exec`] on `scenario`.
pub fn typed_exec_session(scenario: &Scenario) -> Session {
    started(
        "the typed execution's test image",
        assemble_typed_exec(),
        scenario,
    )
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
