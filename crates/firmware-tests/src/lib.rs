//! The planner firmware (`firmware/planner/*.pa`, the thesis's program as PAL-8) assembled by
//! pal8 and run on the rig with the rapier table: what the end-to-end tests share.
//!
//! Also the independent reference the tests check the firmware's paths against: the same
//! 15 × 15 8-connected grid, the same edge rule and costs, and Dijkstra's algorithm over it
//! (the firmware uses Ford's; nothing here is derived from the PAL-8 code's own output).

use std::collections::BinaryHeap;

use pdp8::machine::StopReason;
use pdp8::time::Nanos;
use rig::{OperatorPacing, RigOptions, RigSystem, SessionStop};
use table::{Scenario, Table};

/// The planner's sources in assembly order (`firmware/planner/order.txt`).
pub const SOURCES: &[(&str, &str)] = &[
    ("defs.pa", include_str!("../../../firmware/planner/defs.pa")),
    (
        "optdefs.pa",
        include_str!("../../../firmware/planner/optdefs.pa"),
    ),
    (
        "page0.pa",
        include_str!("../../../firmware/planner/page0.pa"),
    ),
    (
        "cmdint.pa",
        include_str!("../../../firmware/planner/cmdint.pa"),
    ),
    (
        "algrtm.pa",
        include_str!("../../../firmware/planner/algrtm.pa"),
    ),
    ("isfs.pa", include_str!("../../../firmware/planner/isfs.pa")),
    ("gotp.pa", include_str!("../../../firmware/planner/gotp.pa")),
    (
        "clock.pa",
        include_str!("../../../firmware/planner/clock.pa"),
    ),
    (
        "gtpath.pa",
        include_str!("../../../firmware/planner/gtpath.pa"),
    ),
    ("nmcg.pa", include_str!("../../../firmware/planner/nmcg.pa")),
    (
        "setgr.pa",
        include_str!("../../../firmware/planner/setgr.pa"),
    ),
    (
        "mesage.pa",
        include_str!("../../../firmware/planner/mesage.pa"),
    ),
    (
        "tables.pa",
        include_str!("../../../firmware/planner/tables.pa"),
    ),
    (
        "manual.pa",
        include_str!("../../../firmware/planner/manual.pa"),
    ),
    ("diag.pa", include_str!("../../../firmware/planner/diag.pa")),
    ("misc.pa", include_str!("../../../firmware/planner/misc.pa")),
    (
        "start.pa",
        include_str!("../../../firmware/planner/start.pa"),
    ),
    (
        "sensor.pa",
        include_str!("../../../firmware/planner/sensor.pa"),
    ),
    ("est.pa", include_str!("../../../firmware/planner/est.pa")),
    ("pkcy.pa", include_str!("../../../firmware/planner/pkcy.pa")),
    (
        "finish.pa",
        include_str!("../../../firmware/planner/finish.pa"),
    ),
    (
        "pathed.pa",
        include_str!("../../../firmware/planner/pathed.pa"),
    ),
    (
        "option.pa",
        include_str!("../../../firmware/planner/option.pa"),
    ),
    (
        "ch5dw.pa",
        include_str!("../../../firmware/planner/ch5dw.pa"),
    ),
    (
        "ch5tree.pa",
        include_str!("../../../firmware/planner/ch5tree.pa"),
    ),
    (
        "ch5stack.pa",
        include_str!("../../../firmware/planner/ch5stack.pa"),
    ),
    (
        "ch5take.pa",
        include_str!("../../../firmware/planner/ch5take.pa"),
    ),
    (
        "ch5astar.pa",
        include_str!("../../../firmware/planner/ch5astar.pa"),
    ),
    (
        "ch5res.pa",
        include_str!("../../../firmware/planner/ch5res.pa"),
    ),
    (
        "ch5cmd.pa",
        include_str!("../../../firmware/planner/ch5cmd.pa"),
    ),
    (
        "ch5sw.pa",
        include_str!("../../../firmware/planner/ch5sw.pa"),
    ),
    (
        "ch5exec.pa",
        include_str!("../../../firmware/planner/ch5exec.pa"),
    ),
    ("end.pa", include_str!("../../../firmware/planner/end.pa")),
];

/// `firmware/planner/order.txt`, the same order for other assemblers (the build script).
pub const ORDER: &str = include_str!("../../../firmware/planner/order.txt");

/// The maze option: WALTBL preloaded with the `maze` scenario's 96 wall cells.
pub const MAZE: (&str, &str) = ("maze.pa", include_str!("../../../firmware/planner/maze.pa"));

/// Fixed addresses of the memory map (docs/firmware.md).
pub mod addr {
    /// Ford passes of the last IS.
    pub const PASSES: u16 = 0o20;
    /// The switching criterion (64).
    pub const CRIT: u16 = 0o21;
    /// Costs of the moves N, NE, E, SE, S, SW, W, NW (then OPEN, CLOSE).
    pub const COSTS: u16 = 0o22;
    /// The initial state's index.
    pub const STRTK: u16 = 0o34;
    /// Walls in WALTBL.
    pub const WALCNT: u16 = 0o36;
    /// Objects in OBTABL.
    pub const OBCNT: u16 = 0o37;
    /// The switch-register bit for one sweep order.
    pub const SWMASK: u16 = 0o40;
    /// The jaw status SETGR reads: 0 empty, non-zero full (JF, JE).
    pub const JAWS: u16 = 0o43;
    /// 16x + y of the object in the jaws, 0 none (part 2's hook): SETGR skips it in OBTABL.
    pub const HELD: u16 = 0o44;
    /// D(A, alpha) of the 225 states.
    pub const DTAB: u16 = 0o2000;
    /// Edge masks and arrows of the 225 states.
    pub const MTAB: u16 = 0o2400;
    /// The path, three digits a word.
    pub const PATH: u16 = 0o3300;
    /// OBTABL: (name, 16x+y) pairs.
    pub const OBTABL: u16 = 0o3600;
    /// WALTBL: 16x+y words.
    pub const WALTBL: u16 = 0o3620;
    /// The start address.
    pub const START: u16 = 0o5000;
}

/// D of a state the planner has not reached.
pub const INF: u16 = 0o3777;

/// The compass directions of the path digits 0-7 as (dx, dy): N, NE, E, SE, S, SW, W, NW.
pub const DIRS: [(i32, i32); 8] = [
    (0, 1),
    (1, 1),
    (1, 0),
    (1, -1),
    (0, -1),
    (-1, -1),
    (-1, 0),
    (-1, 1),
];

/// The firmware's default costs of the eight moves (orthogonal 2, diagonal 3).
pub const DEFAULT_COSTS: [u32; 8] = [2, 3, 2, 3, 2, 3, 2, 3];

/// Assembles the built-in planner (the option of ours and Chapter V included: all of
/// [`SOURCES`]), with `options` (such as [`MAZE`]) placed just before `end.pa`.
pub fn assemble(options: &[(&str, &str)]) -> pal8::Assembly {
    assemble_sources(|_| true, options)
}

/// Assembles the [`SOURCES`] that `keep` keeps (by name; `end.pa` always), with `options`
/// placed just before `end.pa`.
fn assemble_sources(keep: impl Fn(&str) -> bool, options: &[(&str, &str)]) -> pal8::Assembly {
    let mut sources: Vec<pal8::Source> = Vec::new();
    for (name, text) in SOURCES.iter().filter(|(n, _)| *n == "end.pa" || keep(n)) {
        if *name == "end.pa" {
            sources.extend(options.iter().map(|(n, t)| pal8::Source::new(*n, *t)));
        }
        sources.push(pal8::Source::new(*name, *text));
    }
    pal8::assemble(&sources, &pal8::Options::default())
}

/// Whether `name` is one of Chapter V's sources (`ch5*.pa`, docs/chapter5.md): what goes
/// beyond the thesis, assembled after the planner in 5200-7377.
pub fn is_chapter5(name: &str) -> bool {
    name.starts_with("ch5")
}

/// Assembles the planner alone, the option of ours included: [`SOURCES`] without Chapter V's,
/// with `options` placed just before `end.pa`. What the memory map and the hooks are about: an
/// extension assembled after the planner (Chapter V, a test's) sets the hooks itself.
pub fn assemble_planner(options: &[(&str, &str)]) -> pal8::Assembly {
    assemble_sources(|n| !is_chapter5(n), options)
}

/// The option of ours (docs/firmware.md, "The option page"): its switch, assembled first, and
/// its page, 7400-7577, assembled last. The built-in planner has both; the thesis-map build
/// neither.
pub const OPTION_FILES: [&str; 2] = ["optdefs.pa", "option.pa"];

/// The option's page: 7400-7577 (page 36), outside the thesis's map.
pub const OPTION_PAGE: std::ops::RangeInclusive<u16> = 0o7400..=0o7577;

/// Whether `name` is one of the option's two files ([`OPTION_FILES`]).
pub fn is_option(name: &str) -> bool {
    OPTION_FILES.contains(&name)
}

/// Assembles the thesis-map build: the planner alone ([`assemble_planner`]) without the option
/// of ours, with `options` (such as [`MAZE`]) placed just before `end.pa`. Everything it loads
/// lies inside the thesis's map (tests/firmware_map.rs).
pub fn assemble_thesis_map(options: &[(&str, &str)]) -> pal8::Assembly {
    assemble_sources(|n| !is_chapter5(n) && !is_option(n), options)
}

/// Every `JMS I` in `asm`'s image, as (its address, the address of the pointer it calls
/// through: page 0's or its own page's word). What the hooks tests walk to prove that a routine
/// is reached only through its hook.
pub fn jms_i_calls(asm: &pal8::Assembly) -> Vec<(u16, u16)> {
    asm.image
        .iter()
        .filter(|(_, w)| w >> 9 == 4 && w & 0o400 != 0)
        .map(|(location, w)| {
            let a = location.address;
            let page = if w & 0o200 == 0 { 0 } else { a & 0o7600 };
            (a, page | (w & 0o177))
        })
        .collect()
}

/// The state index the firmware uses for grid point (x, y), 1-based: 15(y-1) + (x-1).
pub fn index(x: i32, y: i32) -> usize {
    usize::try_from(15 * (y - 1) + (x - 1)).unwrap_or(usize::MAX)
}

/// The grid of the planner's graph: which of the 15 × 15 points are held (walls, objects).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Grid {
    held: [[bool; 15]; 15],
}

impl Grid {
    /// A grid with `cells` (1-based (x, y)) held.
    pub fn with_held(cells: &[(i32, i32)]) -> Self {
        let mut g = Grid::default();
        for &(x, y) in cells {
            if Self::on_grid(x, y) {
                g.held[(x - 1) as usize][(y - 1) as usize] = true;
            }
        }
        g
    }

    fn on_grid(x: i32, y: i32) -> bool {
        (1..=15).contains(&x) && (1..=15).contains(&y)
    }

    /// The grid the full-jaws graph is built on: every held point and its west and east
    /// neighbours held (the fingers close along x and never rotate, so the object in the jaws
    /// makes them bigger along x only: Chapter V's "making the objects bigger in the
    /// directions in which the jaws are extended when open"), so that the full-jaws graph is
    /// this grid's graph under the same edge rule as [`Grid::step`].
    pub fn full_jaws(&self) -> Self {
        self.grown(&[(-1, 0), (0, 0), (1, 0)])
    }

    /// The full-jaws grid of the rule before (issue 17): every held point and all eight
    /// neighbours held, the jaws with an object a cell bigger all round. Kept to measure what
    /// the directional rule opens up.
    pub fn full_jaws_all_round(&self) -> Self {
        let all: Vec<(i32, i32)> = (-1..=1)
            .flat_map(|dx| (-1..=1).map(move |dy| (dx, dy)))
            .collect();
        self.grown(&all)
    }

    /// Every point from which one of `offsets` lands on a held point, held.
    fn grown(&self, offsets: &[(i32, i32)]) -> Self {
        let mut g = Grid::default();
        for x in 1..=15 {
            for y in 1..=15 {
                let near = offsets.iter().any(|&(dx, dy)| self.held(x + dx, y + dy));
                g.held[(x - 1) as usize][(y - 1) as usize] = near;
            }
        }
        g
    }

    /// Whether (x, y) is on the grid and held.
    pub fn held(&self, x: i32, y: i32) -> bool {
        Self::on_grid(x, y) && self.held[(x - 1) as usize][(y - 1) as usize]
    }

    /// Where the move in direction `dir` from (x, y) leads, if it is an edge of the graph: the
    /// target is on the grid and not held, and a diagonal does not cut the corner of a held
    /// point (both points beside it free). The move's origin may be held (the jaws may start
    /// on an object's point).
    pub fn step(&self, (x, y): (i32, i32), dir: usize) -> Option<(i32, i32)> {
        let (dx, dy) = *DIRS.get(dir)?;
        let (tx, ty) = (x + dx, y + dy);
        if !Self::on_grid(tx, ty) || self.held(tx, ty) {
            return None;
        }
        if dx != 0 && dy != 0 && (self.held(x + dx, y) || self.held(x, y + dy)) {
            return None;
        }
        Some((tx, ty))
    }

    /// Dijkstra from `start` with `costs` per direction: the shortest cost to every state,
    /// by [`index`].
    pub fn dijkstra(&self, start: (i32, i32), costs: &[u32; 8]) -> Vec<Option<u32>> {
        let mut dist: Vec<Option<u32>> = vec![None; 225];
        let mut heap = BinaryHeap::new();
        dist[index(start.0, start.1)] = Some(0);
        heap.push(std::cmp::Reverse((0u32, start)));
        while let Some(std::cmp::Reverse((d, p))) = heap.pop() {
            if dist[index(p.0, p.1)].is_some_and(|best| best < d) {
                continue;
            }
            for (dir, cost) in costs.iter().enumerate() {
                if let Some(q) = self.step(p, dir) {
                    let nd = d + cost;
                    let slot = &mut dist[index(q.0, q.1)];
                    if slot.is_none_or(|old| nd < old) {
                        *slot = Some(nd);
                        heap.push(std::cmp::Reverse((nd, q)));
                    }
                }
            }
        }
        dist
    }
}

/// The thesis's sweep rule (Chapter IV), as a reference for the pass counts the firmware
/// reports: passes of Ford's algorithm in one of two orders (lower-left first: index 0 to 224;
/// upper-right first: 224 to 0), each order for two whole passes while a tally adds up the
/// states improved, the other order taken when the tally is below `crit` (never with
/// `one_order`); a pass that improves nothing ends it and is counted. Written from the
/// thesis's sentence, not from the PAL-8 code.
impl Grid {
    /// The number of passes Ford's algorithm takes from `start` under the sweep rule.
    pub fn ford_passes(
        &self,
        start: (i32, i32),
        costs: &[u32; 8],
        crit: u32,
        one_order: bool,
    ) -> u32 {
        let mut d: Vec<Option<u32>> = vec![None; 225];
        d[index(start.0, start.1)] = Some(0);
        let point = |k: usize| ((k % 15) as i32 + 1, (k / 15) as i32 + 1);
        let mut passes = 0;
        let mut upper_right = false;
        loop {
            let mut tally = 0;
            for _ in 0..2 {
                passes += 1;
                let mut improved = 0;
                for n in 0..225 {
                    let k = if upper_right { 224 - n } else { n };
                    let alpha = point(k);
                    let mut best = d[k];
                    let mut better = false;
                    for (dir, &(dx, dy)) in DIRS.iter().enumerate() {
                        let beta = (alpha.0 - dx, alpha.1 - dy);
                        if !Self::on_grid(beta.0, beta.1) || self.step(beta, dir) != Some(alpha) {
                            continue;
                        }
                        if let Some(db) = d[index(beta.0, beta.1)] {
                            let c = db + costs[dir];
                            if best.is_none_or(|b| c < b) {
                                best = Some(c);
                                better = true;
                            }
                        }
                    }
                    if better {
                        d[k] = best;
                        improved += 1;
                    }
                }
                if improved == 0 {
                    return passes;
                }
                tally += improved;
            }
            if !one_order && tally < crit {
                upper_right = !upper_right;
            }
        }
    }
}

/// An assembly-time table option like [`MAZE`] for any walls: WALTBL preloaded with `cells`
/// (1-based (x, y), one word 16x + y each) and WALCNT set, as PAL-8 text to pass to
/// [`assemble`] (with a file name) — what an operator would enter with `NM … W` one by one.
pub fn walls_option(cells: &[(i32, i32)]) -> String {
    let mut text = format!("*36\n        {:04o}\n*WALTBL\n", cells.len());
    for &(x, y) in cells {
        text.push_str(&format!("        {:04o}\n", 16 * x + y));
    }
    text
}

/// The maze scenario's wall cells as 1-based (x, y), read from the scenario itself (not from
/// maze.pa).
pub fn maze_cells() -> Vec<(i32, i32)> {
    let text = Scenario::builtin_text("maze").unwrap_or_default();
    let mut cells = Vec::new();
    for line in text.lines() {
        let Some(rest) = line.trim().strip_prefix("cells = [[") else {
            continue;
        };
        let nums: Vec<i32> = rest
            .split(|c: char| !c.is_ascii_digit())
            .filter(|s| !s.is_empty())
            .filter_map(|s| s.parse().ok())
            .collect();
        if let [x0, y0, x1, y1] = nums[..] {
            for y in y0..=y1 {
                for x in x0..=x1 {
                    cells.push((x, y));
                }
            }
        }
    }
    cells
}

/// One session: the planner loaded and started at 5000 on the rig with a table.
#[derive(Debug)]
pub struct Session {
    /// The machine, rig and table.
    pub sys: RigSystem<Table>,
    /// The assembled planner (for its symbols).
    pub asm: pal8::Assembly,
}

impl Session {
    /// The planner (with `options`) on the built-in scenario `scenario`, started at 5000.
    pub fn new(scenario: &str, options: &[(&str, &str)]) -> Self {
        let scenario = Scenario::builtin(scenario).expect("a built-in scenario");
        Self::with_scenario(&scenario, options)
    }

    /// The planner (with `options`) on `scenario`, started at 5000.
    pub fn with_scenario(scenario: &Scenario, options: &[(&str, &str)]) -> Self {
        Self::with_rig_options(scenario, options, RigOptions::default())
    }

    /// Like [`Session::with_scenario`] with the rig built with `rig_options`.
    pub fn with_rig_options(
        scenario: &Scenario,
        options: &[(&str, &str)],
        rig_options: RigOptions,
    ) -> Self {
        Self::with_assembly(scenario, assemble(options), rig_options)
    }

    /// The planner alone ([`assemble_planner`], with `options`) on `scenario`, started at 5000.
    pub fn planner_alone(scenario: &Scenario, options: &[(&str, &str)]) -> Self {
        Self::with_assembly(scenario, assemble_planner(options), RigOptions::default())
    }

    /// The thesis-map build ([`assemble_thesis_map`], with `options`) on `scenario`, started
    /// at 5000: the planner without the option of ours.
    pub fn thesis_map(scenario: &Scenario, options: &[(&str, &str)]) -> Self {
        Self::with_assembly(
            scenario,
            assemble_thesis_map(options),
            RigOptions::default(),
        )
    }

    /// The image `asm` (which must have assembled cleanly) on `scenario`, started at 5000.
    fn with_assembly(scenario: &Scenario, asm: pal8::Assembly, rig_options: RigOptions) -> Self {
        assert!(!asm.has_errors(), "the planner assembles");
        let table = Table::new(scenario).expect("the scenario builds");
        let mut sys = RigSystem::new(table, rig_options);
        sys.load_image(&asm.image);
        sys.start(addr::START);
        Session { sys, asm }
    }

    /// Types `lines` as the scripted operator and runs until the script is used up (the
    /// program waits for the next line), or `limit` more nanoseconds have passed.
    pub fn dialogue<S: Into<String>>(
        &mut self,
        lines: impl IntoIterator<Item = S>,
        limit: Nanos,
    ) -> SessionStop {
        self.sys.script_lines(lines);
        let deadline = self.sys.now() + limit;
        self.sys.run_script(deadline)
    }

    /// Runs until the printout ends with `READY` (the command loop is back) or `limit` more
    /// nanoseconds have passed; returns whether it got there. The scripted operator's
    /// [`Session::dialogue`] may end while the program still works (planning, motion): the
    /// operator would type the next line as type-ahead.
    pub fn until_ready(&mut self, limit: Nanos) -> bool {
        let deadline = self.sys.now() + limit;
        while self.sys.now() < deadline {
            if self.at_ready() {
                return true;
            }
            self.sys.run_for(10 * pdp8::time::MILLISECOND);
        }
        false
    }

    /// After bad input of any kind: types `X` (bad input at every prompt) until the command
    /// loop is back at `READY` and waiting, at least once and at most `tries` times, giving the
    /// program `wait` each time to finish what it may be doing (planning, motion); then `PC`,
    /// and checks that it answered `PASSES=` and `READY`. Returns the `PASSES=` line, or what
    /// went wrong with the printout.
    pub fn back_to_ready_then_pc(&mut self, wait: Nanos, tries: u32) -> Result<String, String> {
        let mut typed = 0;
        while !(self.until_ready(wait) && self.sys.console().input_wanted()) || typed == 0 {
            if typed == tries {
                return Err(format!("never back to READY:\n{}", self.text()));
            }
            if self.dialogue(["X"], 300 * pdp8::time::SECOND) != SessionStop::ScriptDone {
                return Err(format!("X was not taken:\n{}", self.text()));
            }
            typed += 1;
        }
        if self.dialogue(["PC"], 300 * pdp8::time::SECOND) != SessionStop::ScriptDone
            || !self.until_ready(10 * pdp8::time::SECOND)
        {
            return Err(format!("PC was not answered:\n{}", self.text()));
        }
        let text = self.text();
        let tail: Vec<&str> = text.lines().rev().take(4).collect();
        match tail[..] {
            ["READY", passes, "PC", "READY"] if passes.starts_with("PASSES=") => {
                Ok(passes.to_string())
            }
            _ => Err(format!("not READY, PC, PASSES=, READY at the end:\n{text}")),
        }
    }

    /// Whether the printout ends with `READY` and the printer has finished it: the command
    /// loop is back, waiting for a command.
    pub fn at_ready(&self) -> bool {
        self.text().ends_with("READY\n") && !self.sys.console().printer_busy()
    }

    /// The word at a label of the planner (a variable of page 0 or a page's own).
    pub fn var(&self, name: &str) -> u16 {
        self.word(self.symbol(name))
    }

    /// Where the table's block `name` is, its centre in inches (the truth).
    pub fn block_at(&self, name: &str) -> (f64, f64) {
        let t = self.sys.plant().truth();
        let b = t.blocks.iter().find(|b| b.name == name).expect("the block");
        (b.x_in, b.y_in)
    }

    /// The printout so far.
    pub fn text(&self) -> String {
        self.sys.transcript().text()
    }

    /// The value of a label of the planner.
    pub fn symbol(&self, name: &str) -> u16 {
        self.asm
            .symbol(name)
            .map(|s| s.value)
            .expect("a planner label")
    }

    /// A memory word.
    pub fn word(&self, address: u16) -> u16 {
        self.sys.machine().read(address)
    }

    /// The path in 3300-3377 as digits, up to the end mark (at most 192).
    pub fn path(&self) -> Vec<u8> {
        let mut digits = Vec::new();
        for w in 0..64u16 {
            let word = self.word(addr::PATH + w);
            for shift in [8, 4, 0] {
                let d = ((word >> shift) & 0o17) as u8;
                if d == 0o17 {
                    return digits;
                }
                digits.push(d);
            }
        }
        digits
    }

    /// D(A, alpha) of every state as the planner left it.
    pub fn distances(&self) -> Vec<Option<u32>> {
        (0..225u16)
            .map(|k| {
                let d = self.word(addr::DTAB + k);
                (d != INF).then_some(u32::from(d))
            })
            .collect()
    }

    /// The jaws' commanded position in pulses (x, y).
    pub fn jaws(&self) -> (i32, i32) {
        let t = self.sys.plant().truth();
        (t.jaws.x_pulses, t.jaws.y_pulses)
    }
}

/// What the planner was doing during an interval of emulated time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Activity {
    /// Inside Ford's algorithm (ALGRTM), called from IS or from PLAN (PK, CY, replanning).
    Planning,
    /// Inside SETMOT (DOSTEP): a step, a jaw motion, or the rest before a retreat.
    Motion,
}

/// The emulated intervals of a played dialogue, by activity.
#[derive(Debug, Clone, Default)]
pub struct Play {
    /// Whether the program came back to `READY` with the script used up before the limit.
    pub finished: bool,
    /// When the dialogue started and ended.
    pub span: (Nanos, Nanos),
    /// The intervals spent planning or moving, in order.
    pub intervals: Vec<(Nanos, Nanos, Activity)>,
}

impl Play {
    /// The emulated time spent in `activity` between `from` and `to`.
    pub fn time_in(&self, activity: Activity, from: Nanos, to: Nanos) -> Nanos {
        self.intervals
            .iter()
            .filter(|(_, _, a)| *a == activity)
            .map(|(a, b, _)| (*b).min(to).saturating_sub((*a).max(from)))
            .sum()
    }
}

impl Session {
    /// Types `lines` as the scripted operator (with the session's pacing) and runs until the
    /// script is used up and the program is back at `READY` with the printer idle, or `limit`
    /// more nanoseconds have passed. Breakpoints at ALGRTM's entry and its two return points
    /// (ISAL in IS, PLAL in PLAN) and at SETMOT's entry and exits (DOSTEP, SSTOP, SEND) time
    /// the planning and the motion; they are cleared again at the end.
    pub fn play<S: Into<String>>(
        &mut self,
        lines: impl IntoIterator<Item = S>,
        limit: Nanos,
    ) -> Play {
        let plan_in = self.symbol("ALGRTM") + 1;
        let plan_out = [self.symbol("ISAL"), self.symbol("PLAL")];
        let move_in = self.symbol("DOSTEP") + 1;
        let move_out = [self.symbol("SSTOP"), self.symbol("SEND")];
        let all = [
            plan_in,
            plan_out[0],
            plan_out[1],
            move_in,
            move_out[0],
            move_out[1],
        ];
        for a in all {
            self.sys.machine_mut().set_breakpoint(a);
        }
        let start = self.sys.now();
        let deadline = start + limit;
        let mut play = Play::default();
        let (mut plan_t0, mut move_t0) = (None, None);
        let mut record = |a: u16, now: Nanos, play: &mut Play| {
            let (started, activity) = if a == plan_in || plan_out.contains(&a) {
                (&mut plan_t0, Activity::Planning)
            } else {
                (&mut move_t0, Activity::Motion)
            };
            if a == plan_in || a == move_in {
                *started = Some(now);
            } else if let Some(t0) = started.take() {
                play.intervals.push((t0, now, activity));
            }
        };
        self.sys.script_lines(lines);
        loop {
            match self.sys.run_script(deadline) {
                SessionStop::Breakpoint(a) => record(a, self.sys.now(), &mut play),
                SessionStop::ScriptDone => break,
                SessionStop::Halted | SessionStop::Deadline => {
                    play.span = (start, self.sys.now());
                    return self.clear_play(all, play);
                }
            }
        }
        let (kin, kout) = (self.symbol("KIN"), self.symbol("KOUT"));
        while self.sys.now() < deadline {
            let typed_all_read =
                self.word(kin) == self.word(kout) && self.sys.pending_script() == 0;
            if typed_all_read && self.at_ready() {
                play.finished = true;
                break;
            }
            if let StopReason::Breakpoint(a) = self.sys.run_for(10 * pdp8::time::MILLISECOND) {
                record(a, self.sys.now(), &mut play);
            }
        }
        play.span = (start, self.sys.now());
        self.clear_play(all, play)
    }

    /// Runs a dialogue: `lines` typed by the scripted operator (Settled pacing, 0.5 s);
    /// whenever the program asks `NAME=` for something it hit, `answer` (given the printout)
    /// gives the reply. Returns whether the program came back to READY with nothing left to
    /// type before `limit` more nanoseconds had passed.
    pub fn converse(
        &mut self,
        lines: &[&str],
        answer: &mut dyn FnMut(&str) -> String,
        limit: Nanos,
    ) -> bool {
        self.sys
            .set_operator_pacing(OperatorPacing::Settled(500 * pdp8::time::MILLISECOND));
        self.sys.script_lines(lines.iter().copied());
        let deadline = self.sys.now() + limit;
        while self.sys.now() < deadline {
            match self.sys.run_script(deadline) {
                SessionStop::ScriptDone => {
                    let text = self.text();
                    if text.ends_with("NAME=") {
                        let reply = answer(&text);
                        self.sys.script_lines([reply]);
                    } else if self.at_ready() {
                        return true;
                    } else {
                        self.sys.run_for(100 * pdp8::time::MILLISECOND);
                    }
                }
                SessionStop::Breakpoint(_) => {}
                SessionStop::Halted | SessionStop::Deadline => return false,
            }
        }
        false
    }

    fn clear_play(&mut self, all: [u16; 6], play: Play) -> Play {
        for a in all {
            self.sys.machine_mut().clear_breakpoint(a);
        }
        play
    }

    /// The blocked retreat (docs/firmware.md, RT), from jaws stopped by H part of the way into
    /// the second step of a plan east along row 2 from (6, 2) to (9, 2): block A is put down
    /// just behind the west finger (its outer face 25 pulses behind the jaws' centre), RT
    /// must then end the paper with `blocked_tail` and leave PART what is left to undo, the
    /// last state (6, 2); with A taken away and every switch down, a second RT finishes the
    /// retreat exactly, plans again and goes on to (9, 2), no pulse lost.
    pub fn retreat_blocked_then_finished(&mut self, blocked_tail: &str) {
        use pdp8::time::SECOND;
        let (x, _) = self.jaws();
        assert!(
            (551..650).contains(&x),
            "stopped part of the way into the second step: {x}"
        );
        let face = f64::from(x - 25) / 100.0;
        self.sys
            .with_rig(|rig, _| rig.plant_mut().place_block("A", [face - 0.1 - 0.375, 1.5]))
            .expect("room for A");
        assert!(self.converse(&["RT"], &mut |_| unreachable!(), 30 * SECOND));
        let text = self.text();
        assert!(text.ends_with(blocked_tail), "{text}");
        let part = self.var("PART");
        let (bx, _) = self.jaws();
        assert!(part > 0);
        assert_eq!(i32::from(part), bx - 550, "PART is what is left to undo");
        assert_eq!(self.var("LASTXY"), 16 * 6 + 2);
        // After LOAD ADD 5000 the switches are not all down, and RT would only plan.
        self.sys.machine_mut().set_switches(0);
        self.sys
            .with_rig(|rig, _| rig.plant_mut().place_block("A", [4.5, 10.5]))
            .expect("room for A");
        assert!(self.converse(&["RT"], &mut |_| unreachable!(), 60 * SECOND));
        assert!(self.text().ends_with("RT\nREADY\n"), "{}", self.text());
        assert_eq!(
            self.jaws(),
            (850, 150),
            "at (9, 2) after the retreat and the new path"
        );
        let lost = self.sys.plant().truth().lost_pulses;
        assert_eq!((lost.x, lost.y, lost.jaw), (0, 0, 0));
    }
}
