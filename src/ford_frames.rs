//! `manip8 run --svg-passes DIR`: Ford's algorithm made visible (Chapter IV's argument in
//! pictures). Every time the planner runs Ford's algorithm (IS, PK, CY, a replanning), the
//! machine is stopped at the start of each pass and at ALGRTM's return (breakpoints at the
//! assembler's labels `PASS` and `ALGRTM`, exported by the build script), and D and the arrows
//! are read out of the planner's graph (2000–2777) as the sweep left them, with the sweep order
//! (`ORDER`), the states the pass improved (`CHG`) and the criterion (0021). Nothing of Ford's
//! algorithm is computed here: the pictures show what the PDP-8 did.
//!
//! One SVG frame a pass: the 15 × 15 grid with the walls and objects the planner knows, D of
//! every reached state (colour and number), the arrow toward the state it was reached from, the
//! states improved by this pass outlined, and above it the pass number, the sweep order, the
//! change count, the tally of the order's two passes and the switch decision taken after them.
//! With `--svg-passes-beside SCENARIO` each frame also shows, beside it, the same planning (the
//! same initial state, switches and criterion) done by a second planner that knows the other
//! scenario's walls: `thesis-maze` beside `maze` shows why sweeps suit an open maze and not a
//! corridor one.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use pdp8::machine::Machine;
use pdp8::machine::StopReason;
use pdp8::time::{MILLISECOND, SECOND};
use rig::{RigOptions, RigSystem, SessionStop};
use table::{Scenario, Table};

/// The planner's symbols as the build script exported them.
const PLANNER_SYMBOLS: &[(&str, u16)] = include!(concat!(env!("OUT_DIR"), "/planner_symbols.rs"));

/// D of a state not reached.
const INF: u16 = 0o3777;
/// D(A, α) of the 225 states.
const DTAB: u16 = 0o2000;
/// Edge masks and arrows.
const MTAB: u16 = 0o2400;
/// Passes of the last planning.
const PASSES: u16 = 0o20;
/// The switching criterion.
const CRIT: u16 = 0o21;
/// WALCNT.
const WALCNT: u16 = 0o36;
/// OBCNT.
const OBCNT: u16 = 0o37;
/// The switch-register bit for one order.
const SWMASK: u16 = 0o40;
/// WALTBL holds this many walls (3620-3761; issue 11 gave 3762-3777 to two messages).
const WALTBL_WORDS: usize = 98;
/// The move of each path digit 0–7 as (dx, dy): N, NE, E, SE, S, SW, W, NW.
const DIRS: [(i32, i32); 8] = [
    (0, 1),
    (1, 1),
    (1, 0),
    (1, -1),
    (0, -1),
    (-1, -1),
    (-1, 0),
    (-1, 1),
];

/// The built-in planner's label `name` (the build script's export).
pub(crate) fn symbol(name: &str) -> Result<u16> {
    PLANNER_SYMBOLS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|&(_, v)| v)
        .with_context(|| format!("the built-in planner has no label {name}"))
}

/// The planner's addresses the watch needs.
#[derive(Debug, Clone, Copy)]
struct Labels {
    algrtm: u16,
    pass: u16,
    order: u16,
    chg: u16,
    strtk: u16,
    waltbl: u16,
    obtabl: u16,
}

impl Labels {
    fn planner() -> Result<Labels> {
        Ok(Labels {
            algrtm: symbol("ALGRTM")?,
            pass: symbol("PASS")?,
            order: symbol("ORDER")?,
            chg: symbol("CHG")?,
            strtk: symbol("STRTK")?,
            waltbl: symbol("WALTBL")?,
            obtabl: symbol("OBTABL")?,
        })
    }
}

/// The graph as one pass left it.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The pass number (PASSES after it).
    pub pass: u16,
    /// Whether it swept from the upper right (224 … 0).
    pub upper_right: bool,
    /// States the pass improved (CHG).
    pub changed: u16,
    /// D of the 225 states (`None`: not reached).
    pub d: Vec<Option<u16>>,
    /// The arrow of each state: the direction of the move that reached it.
    pub arrow: Vec<u8>,
}

/// One run of Ford's algorithm, pass by pass.
#[derive(Debug, Clone)]
pub struct FordRun {
    /// The initial state's index.
    pub start: u16,
    /// The criterion it ran with.
    pub crit: u16,
    /// Whether only the lower-left order was used (the SR bit SWMASK up).
    pub one_order: bool,
    /// The points the graph was built without (walls and objects the planner knew).
    pub held: Vec<(i32, i32)>,
    /// The passes.
    pub sweeps: Vec<Sweep>,
}

/// Watches a machine running the built-in planner and records every run of Ford's algorithm.
#[derive(Debug)]
pub struct FordWatch {
    labels: Labels,
    /// Where ALGRTM returns to, while it runs.
    returns_to: Option<u16>,
    current: Option<FordRun>,
    /// The finished runs.
    pub runs: Vec<FordRun>,
}

impl FordWatch {
    /// Sets the breakpoints on `machine` (which runs the built-in planner). A planning already
    /// under way when it is attached is not recorded; the next one is.
    pub fn attach(machine: &mut Machine) -> Result<FordWatch> {
        let labels = Labels::planner()?;
        machine.set_breakpoint(labels.algrtm.wrapping_add(1));
        machine.set_breakpoint(labels.pass.wrapping_add(1));
        Ok(FordWatch {
            labels,
            returns_to: None,
            current: None,
            runs: Vec::new(),
        })
    }

    /// Whether the breakpoint at `address` is one of the watch's (the others are the
    /// monitor's, and stop the run).
    pub fn claims(&self, address: u16) -> bool {
        let l = self.labels;
        address == l.algrtm.wrapping_add(1)
            || address == l.pass.wrapping_add(1)
            || Some(address) == self.returns_to
    }

    /// Called when the machine stopped at `address` (a breakpoint): records what it shows.
    /// Other breakpoints are ignored. The machine goes on at the next run call.
    pub fn on_breakpoint(&mut self, machine: &mut Machine, address: u16) {
        let l = self.labels;
        if address == l.algrtm.wrapping_add(1) {
            // JMS stored the return address in ALGRTM.
            let back = machine.read(l.algrtm);
            machine.set_breakpoint(back);
            self.returns_to = Some(back);
            self.current = Some(FordRun {
                start: machine.read(l.strtk),
                crit: machine.read(CRIT),
                // The switches as the planner reads them now (the console's F-keys flip
                // them while it runs).
                one_order: machine.cpu().sr & machine.read(SWMASK) != 0,
                held: held_points(machine, &l),
                sweeps: Vec::new(),
            });
        } else if address == l.pass.wrapping_add(1) {
            // A pass begins: the previous one (if any) has ended.
            if let Some(run) = &mut self.current
                && machine.read(PASSES) > 0
            {
                run.sweeps.push(sweep_of(machine, &l));
            }
            if let Some(run) = &mut self.current {
                // The order this pass will use, remembered until it ends.
                run.sweeps.push(Sweep {
                    pass: 0,
                    upper_right: machine.read(l.order) != 0,
                    changed: 0,
                    d: Vec::new(),
                    arrow: Vec::new(),
                });
            }
        } else if Some(address) == self.returns_to {
            machine.clear_breakpoint(address);
            self.returns_to = None;
            if let Some(mut run) = self.current.take() {
                run.sweeps.push(sweep_of(machine, &l));
                run.sweeps = folded(&run.sweeps).0;
                self.runs.push(run);
            }
        }
    }

    /// The run of Ford's algorithm under way, as far as it has gone: the passes that have
    /// ended (the one running is not shown until it ends, as the planner leaves D mid-sweep),
    /// and in `next_order` the order of the pass running, once the planner has chosen it.
    pub fn live(&self) -> Option<(FordRun, Option<bool>)> {
        let run = self.current.as_ref()?;
        let (sweeps, next_order) = folded(&run.sweeps);
        Some((
            FordRun {
                sweeps,
                ..run.clone()
            },
            next_order,
        ))
    }
}

/// Folds each pass's order (noted at its start as a sweep without D) into its end state;
/// returns the passes and the order of a pass begun and not yet ended, if any.
fn folded(recorded: &[Sweep]) -> (Vec<Sweep>, Option<bool>) {
    let mut sweeps = Vec::new();
    let mut order = None;
    for s in recorded {
        if s.d.is_empty() {
            order = Some(s.upper_right);
        } else {
            sweeps.push(Sweep {
                upper_right: order.take().unwrap_or(false),
                ..s.clone()
            });
        }
    }
    (sweeps, order)
}

/// The graph as the pass that just ended left it (its order is filled in later).
fn sweep_of(machine: &Machine, l: &Labels) -> Sweep {
    let d = (0..225u16)
        .map(|k| {
            let v = machine.read(DTAB + k);
            (v != INF).then_some(v)
        })
        .collect();
    let arrow = (0..225u16)
        .map(|k| ((machine.read(MTAB + k) >> 8) & 0o17) as u8)
        .collect();
    Sweep {
        pass: machine.read(PASSES),
        upper_right: false,
        changed: machine.read(l.chg),
        d,
        arrow,
    }
}

/// The walls and the objects in the planner's tables (16x + y words; 0 is an unknown place).
fn held_points(machine: &Machine, l: &Labels) -> Vec<(i32, i32)> {
    let walls = usize::from(machine.read(WALCNT)).min(WALTBL_WORDS);
    let objects = usize::from(machine.read(OBCNT)).min(8);
    let words = (0..walls as u16)
        .map(|i| machine.read(l.waltbl + i))
        .chain((0..objects as u16).map(|i| machine.read(l.obtabl + 2 * i + 1)));
    words
        .filter(|&w| w != 0)
        .map(|w| (i32::from(w >> 4), i32::from(w & 0o17)))
        .collect()
}

/// Preloads WALTBL and WALCNT with `scenario`'s wall cells, as `NM … W` would enter them one
/// by one: for a machine loaded with the built-in planner and not yet started (START's graph
/// set-up reads the tables).
pub fn tell_walls(machine: &mut Machine, scenario: &Scenario) -> Result<()> {
    let cells = scenario.wall_cells();
    if cells.len() > WALTBL_WORDS {
        bail!(
            "{}: {} wall points, more than WALTBL's {WALTBL_WORDS}",
            scenario.name,
            cells.len()
        );
    }
    let waltbl = symbol("WALTBL")?;
    for (i, &(x, y)) in cells.iter().enumerate() {
        machine.write(waltbl + i as u16, (16 * x + y) as u16);
    }
    machine.write(WALCNT, cells.len() as u16);
    Ok(())
}

/// The same planning as `run` on `scenario`'s walls by a second planner (the built-in one,
/// started afresh): IS from `run`'s initial state, with the same switches and criterion.
pub fn plan_beside(scenario: &Scenario, run: &FordRun, sr: u16) -> Result<FordRun> {
    let (x, y) = (i32::from(run.start % 15) + 1, i32::from(run.start / 15) + 1);
    let table = Table::new(scenario).map_err(anyhow::Error::new)?;
    let mut rs = RigSystem::new(table, RigOptions::default());
    rs.machine_mut().load_image(crate::run_cmd::PLANNER_IMAGE);
    tell_walls(rs.machine_mut(), scenario)?;
    rs.machine_mut().write(CRIT, run.crit);
    rs.machine_mut().load_address(crate::run_cmd::PLANNER_START);
    rs.machine_mut().set_switches(sr);
    rs.machine_mut().start();
    let mut watch = FordWatch::attach(rs.machine_mut())?;
    rs.script_lines(["IS".to_string(), format!("{x:02},{y:02}")]);
    let deadline = rs.now() + 120 * SECOND;
    while watch.runs.is_empty() && rs.now() < deadline {
        // Where a run ended just before one of the watch's breakpoints, it counts too (see
        // `session::breakpoint_at_slice_end`).
        let at_end = |rs: &RigSystem<Table>, before| {
            crate::session::breakpoint_at_slice_end(rs.machine(), before)
        };
        let before = rs.machine().instructions();
        let mut stop = match rs.run_script(deadline) {
            SessionStop::Breakpoint(a) => Some(a),
            _ => at_end(&rs, before),
        };
        if stop.is_none() {
            // The lines are typed (the operator has nothing more to say): run on while the
            // planner plans.
            let t = (rs.now() + 10 * MILLISECOND).min(deadline);
            let before = rs.machine().instructions();
            stop = match rs.run_until(t) {
                StopReason::Breakpoint(a) => Some(a),
                _ => at_end(&rs, before),
            };
        }
        if let Some(a) = stop {
            watch.on_breakpoint(rs.machine_mut(), a);
        }
    }
    let mut runs = watch.runs;
    if runs.is_empty() {
        bail!(
            "the planner on {} did not finish IS {x:02},{y:02}",
            scenario.name
        );
    }
    Ok(runs.remove(0))
}

/// A panel: a label and a run.
pub struct Panel<'a> {
    /// What it shows (the scenario).
    pub label: &'a str,
    /// The run.
    pub run: &'a FordRun,
}

/// Makes sure `dir` is a directory the frames can go into (creating it and its parents).
fn frames_directory(dir: &Path) -> Result<()> {
    if dir.exists() && !dir.is_dir() {
        bail!(
            "--svg-passes {}: this is a file, not a directory",
            dir.display()
        );
    }
    std::fs::create_dir_all(dir).with_context(|| {
        format!(
            "--svg-passes {}: cannot create the directory",
            dir.display()
        )
    })
}

/// Writes the frames of every run into `dir` (created if need be): `ford-RR-pass-PP.svg`,
/// each run's panel with its `beside` panel (if any) to its right, a frame for every pass of
/// the longer of the two (the shorter one stays on its last pass). Returns the files written.
pub fn write_frames(
    dir: &Path,
    label: &str,
    runs: &[FordRun],
    beside: Option<(&str, &[FordRun])>,
) -> Result<Vec<PathBuf>> {
    frames_directory(dir)?;
    let mut written = Vec::new();
    for (r, run) in runs.iter().enumerate() {
        let mut panels = vec![Panel { label, run }];
        if let Some((other, others)) = beside
            && let Some(o) = others.get(r)
        {
            panels.push(Panel {
                label: other,
                run: o,
            });
        }
        let frames = panels.iter().map(|p| p.run.sweeps.len()).max().unwrap_or(0);
        for f in 0..frames {
            let path = dir.join(format!("ford-{:02}-pass-{:02}.svg", r + 1, f + 1));
            std::fs::write(&path, frame_svg(&panels, f))
                .with_context(|| format!("cannot write {}", path.display()))?;
            written.push(path);
        }
    }
    Ok(written)
}

/// Pixels per grid cell.
const CELL: f64 = 30.0;
/// Room above a panel's grid for its text.
const HEAD: f64 = 100.0;
/// Margin round a panel.
const PAD: f64 = 20.0;

/// One frame: `panels` side by side at pass `f` (0-based; a run with fewer passes shows its
/// last).
pub fn frame_svg(panels: &[Panel<'_>], f: usize) -> String {
    let width = panels.len() as f64 * (15.0 * CELL + 2.0 * PAD);
    let height = HEAD + 15.0 * CELL + 2.0 * PAD;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="monospace">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    for (i, p) in panels.iter().enumerate() {
        let x0 = i as f64 * (15.0 * CELL + 2.0 * PAD) + PAD;
        panel(&mut s, p, f, x0);
    }
    s.push_str("</svg>\n");
    s
}

/// The switch decision taken after pass `i` (0-based) of `run`, in words.
pub fn decision(run: &FordRun, i: usize) -> String {
    decision_with(run, i, None)
}

/// [`decision`], for a run under way: `next_order` is the order of the pass after the last
/// one recorded, when the planner has begun it (see [`FordWatch::live`]).
pub fn decision_with(run: &FordRun, i: usize, next_order: Option<bool>) -> String {
    let sweep = &run.sweeps[i];
    let order = |ur: bool| if ur { "upper-right" } else { "lower-left" };
    if sweep.changed == 0 {
        return "no state improved: equilibrium, the end (pass counted)".into();
    }
    if i.is_multiple_of(2) {
        return format!(
            "first of two {} passes: tally {} so far",
            order(sweep.upper_right),
            sweep.changed
        );
    }
    let tally = u32::from(run.sweeps[i - 1].changed) + u32::from(sweep.changed);
    if run.one_order {
        return format!("tally {tally}; one order only (SR bit up): lower-left again");
    }
    let crit = run.crit;
    let next = run
        .sweeps
        .get(i + 1)
        .map(|s| s.upper_right)
        .or(next_order.filter(|_| i + 1 == run.sweeps.len()));
    match next {
        Some(next) if next != sweep.upper_right => format!(
            "tally {tally} < criterion {crit}: switch to {}",
            order(next)
        ),
        Some(next) => format!("tally {tally} >= criterion {crit}: keep {}", order(next)),
        None => format!("tally {tally} against criterion {crit}"),
    }
}

fn panel(s: &mut String, p: &Panel<'_>, f: usize, x0: f64) {
    let run = p.run;
    let Some(last) = run.sweeps.len().checked_sub(1) else {
        return;
    };
    let i = f.min(last);
    let sweep = &run.sweeps[i];
    let before = i.checked_sub(1).map(|j| &run.sweeps[j]);
    let (sx, sy) = (run.start % 15 + 1, run.start / 15 + 1);
    let order = if sweep.upper_right {
        "upper-right first (k = 224 ... 0)"
    } else {
        "lower-left first (k = 0 ... 224)"
    };
    let done = if f > last { " (settled)" } else { "" };
    let lines = [
        format!("{}: Ford from ({sx},{sy})", escape(p.label)),
        format!("pass {} of {}{done}: {order}", sweep.pass, run.sweeps.len()),
        format!(
            "{} state{} improved",
            sweep.changed,
            if sweep.changed == 1 { "" } else { "s" }
        ),
        decision(run, i),
    ];
    for (n, line) in lines.iter().enumerate() {
        let _ = writeln!(
            s,
            r#"<text x="{x0}" y="{}" font-size="{}">{}</text>"#,
            PAD + 18.0 + 20.0 * n as f64,
            if n == 0 { 15 } else { 13 },
            escape(line)
        );
    }
    let top = PAD + HEAD;
    let max_d = run
        .sweeps
        .last()
        .map(|w| w.d.iter().flatten().copied().max().unwrap_or(1))
        .unwrap_or(1)
        .max(1);
    let cell_xy = |k: usize| {
        let (x, y) = ((k % 15) as f64, (k / 15) as f64);
        (x0 + x * CELL, top + (14.0 - y) * CELL)
    };
    for k in 0..225 {
        let (cx, cy) = cell_xy(k);
        let point = ((k % 15) as i32 + 1, (k / 15) as i32 + 1);
        let fill = if run.held.contains(&point) {
            "#333333".to_string()
        } else if let Some(d) = sweep.d[k] {
            // Light blue near the start to light red far away.
            let t = f64::from(d) / f64::from(max_d);
            let (r, g, b) = (200.0 + 55.0 * t, 230.0 - 60.0 * t, 255.0 - 115.0 * t);
            format!("rgb({r:.0},{g:.0},{b:.0})")
        } else {
            "white".to_string()
        };
        let improved = sweep.d[k].is_some() && before.is_none_or(|b| b.d[k] != sweep.d[k]);
        let (stroke, sw) = if improved {
            ("#e07000", 2.0)
        } else {
            ("#bbbbbb", 0.5)
        };
        let _ = writeln!(
            s,
            r#"<rect x="{cx}" y="{cy}" width="{CELL}" height="{CELL}" fill="{fill}" stroke="{stroke}" stroke-width="{sw}"/>"#
        );
        if let Some(d) = sweep.d[k] {
            let _ = writeln!(
                s,
                r##"<text x="{}" y="{}" font-size="8" fill="#444">{d}</text>"##,
                cx + 2.0,
                cy + 9.0
            );
            if k != usize::from(run.start) {
                // The arrow points back to the state the best D came from (the thesis's
                // Figures 3 and 4).
                let (dx, dy) = DIRS[usize::from(sweep.arrow[k] & 7)];
                let (mx, my) = (cx + CELL / 2.0, cy + CELL / 2.0);
                let (ex, ey) = (
                    mx - f64::from(dx) * CELL * 0.45,
                    my + f64::from(dy) * CELL * 0.45,
                );
                let _ = writeln!(
                    s,
                    r##"<line x1="{mx:.1}" y1="{my:.1}" x2="{ex:.1}" y2="{ey:.1}" stroke="#1f3a93" stroke-width="1.2"/><circle cx="{ex:.1}" cy="{ey:.1}" r="1.6" fill="#1f3a93"/>"##
                );
            }
        }
    }
    let (cx, cy) = cell_xy(usize::from(run.start));
    let _ = writeln!(
        s,
        r#"<rect x="{cx}" y="{cy}" width="{CELL}" height="{CELL}" fill="none" stroke="green" stroke-width="3"/>"#
    );
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// What `manip8 run` needs before it starts the machine: with `--walls-known`, the scenario's
/// walls told to the planner; with `--svg-passes-beside`, the other scenario (loaded now, so a
/// bad name is bad input before the run). Both need the built-in planner.
pub fn prepare(
    args: &crate::cli::RunCmdArgs,
    firmware_label: &str,
    machine: &mut Machine,
    scenario: &Scenario,
) -> Result<Option<(Scenario, String)>> {
    let planner = firmware_label == "built-in planner";
    if (args.walls_known || args.svg_passes.is_some()) && !planner {
        bail!("--walls-known and --svg-passes work with the built-in planner only");
    }
    if let Some(dir) = &args.svg_passes {
        // Refused now rather than after a whole run: the frames are written at its end.
        frames_directory(dir)?;
    }
    if args.walls_known {
        tell_walls(machine, scenario)?;
    }
    args.svg_passes_beside
        .as_deref()
        .map(crate::run_cmd::load_scenario)
        .transpose()
}

/// At the end of the run: the frames of every planning the run did, with the same plannings
/// on the `beside` scenario next to them, into `dir`; says on standard error how many.
#[allow(clippy::print_stderr)] // where the frames went is for the user
pub fn finish(
    dir: &Path,
    label: &str,
    watch: &FordWatch,
    beside: Option<&(Scenario, String)>,
    sr: u16,
) -> Result<()> {
    let others = match beside {
        Some((scenario, _)) => watch
            .runs
            .iter()
            .map(|run| plan_beside(scenario, run, sr))
            .collect::<Result<Vec<_>>>()?,
        None => Vec::new(),
    };
    let files = write_frames(
        dir,
        label,
        &watch.runs,
        beside.map(|(_, name)| (name.as_str(), others.as_slice())),
    )?;
    eprintln!(
        "manip8: {} frame{} of {} planning{} written to {}",
        files.len(),
        if files.len() == 1 { "" } else { "s" },
        watch.runs.len(),
        if watch.runs.len() == 1 { "" } else { "s" },
        dir.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The built-in planner on `scenario` with its walls told, IS from (x, y), watched.
    fn watched(scenario: &str, x: i32, y: i32, sr: u16) -> FordRun {
        let scenario = Scenario::builtin(scenario).expect("built in");
        let run = FordRun {
            start: (15 * (y - 1) + (x - 1)) as u16,
            crit: 64,
            one_order: false,
            held: Vec::new(),
            sweeps: Vec::new(),
        };
        plan_beside(&scenario, &run, sr).expect("planned")
    }

    #[test]
    fn every_pass_is_recorded_as_the_planner_left_it() {
        for (name, x, y) in [
            ("thesis-maze", 5, 10),
            ("maze", 15, 12),
            ("thesis-maze", 1, 1),
        ] {
            let run = watched(name, x, y, 0);
            let n = run.sweeps.len();
            assert!(n >= 2, "{name}");
            assert_eq!(
                run.held.len(),
                Scenario::builtin(name).unwrap().wall_cells().len()
            );
            assert!(!run.sweeps[0].upper_right, "the lower-left order first");
            for (i, s) in run.sweeps.iter().enumerate() {
                assert_eq!(usize::from(s.pass), i + 1);
                // CHG, read from the planner, is the number of states whose D the pass
                // lowered, as the snapshots show it.
                let before: Vec<Option<u16>> = match i {
                    0 => (0..225)
                        .map(|k| (k == usize::from(run.start)).then_some(0))
                        .collect(),
                    _ => run.sweeps[i - 1].d.clone(),
                };
                let lowered = (0..225)
                    .filter(|&k| match (before[k], s.d[k]) {
                        (None, Some(_)) => true,
                        (Some(a), Some(b)) => b < a,
                        _ => false,
                    })
                    .count();
                assert_eq!(lowered, usize::from(s.changed), "{name} pass {}", i + 1);
                // D never rises.
                assert!((0..225).all(|k| before[k].is_none() || s.d[k] <= before[k]));
                // The rule: an order for two passes, then the other when the tally is below 64.
                if i % 2 == 1 && i + 1 < n {
                    let tally = run.sweeps[i - 1].changed + s.changed;
                    let switched = run.sweeps[i + 1].upper_right != s.upper_right;
                    assert_eq!(switched, tally < 64, "{name} after pass {}", i + 1);
                }
                if i % 2 == 1 {
                    assert_eq!(s.upper_right, run.sweeps[i - 1].upper_right);
                }
            }
            assert_eq!(
                run.sweeps[n - 1].changed,
                0,
                "the last pass changes nothing"
            );
            assert!(run.sweeps[..n - 1].iter().all(|s| s.changed > 0));
        }
    }

    #[test]
    fn one_order_with_the_switch_up() {
        let run = watched("thesis-maze", 5, 10, 0o0001);
        assert!(run.one_order);
        assert!(run.sweeps.iter().all(|s| !s.upper_right));
        assert!(decision(&run, 1).contains("one order only"));
    }

    #[test]
    fn a_frame_shows_both_panels_the_pass_the_order_and_the_decision() {
        let a = watched("thesis-maze", 5, 10, 0);
        let b = watched("maze", 5, 10, 0);
        let panels = [
            Panel {
                label: "thesis-maze",
                run: &a,
            },
            Panel {
                label: "maze",
                run: &b,
            },
        ];
        let svg = frame_svg(&panels, 1);
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
        assert!(svg.contains("thesis-maze: Ford from (5,10)"));
        assert!(svg.contains("maze: Ford from (5,10)"));
        assert!(svg.contains(&format!("pass 2 of {}: lower-left first", a.sweeps.len())));
        assert!(svg.contains(&escape(&decision(&a, 1))));
        assert!(svg.contains(&escape(&decision(&b, 1))));
        // Past its last pass a panel stays on it.
        let late = frame_svg(&panels, b.sweeps.len() - 1);
        assert!(late.contains("(settled)"));
        // One wall cell drawn per wall point of each maze, one start mark each.
        assert_eq!(
            svg.matches(r##"fill="#333333""##).count(),
            a.held.len() + b.held.len()
        );
        assert_eq!(svg.matches(r#"stroke="green""#).count(), 2);
    }
}
