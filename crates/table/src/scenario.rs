//! Scenarios: what is on the table when the run starts, read from TOML text.
//!
//! A scenario names the table's size, its fixed walls, its free blocks, where the jaws start and
//! a few options. It is parsed from a `&str` (this crate never reads files) into raw,
//! span-carrying records, then checked: every error names the scenario and, where the text has
//! one, a line and column: a bad value's own (the number, or the array element, at fault), or
//! the record's header for errors about a whole record (overlaps, off the table, ambiguity).

use serde::Deserialize;
use thiserror::Error;
use toml::Spanned;

use crate::units::{PULSES_PER_INCH, grid_point};

/// The default block: a 0.75-inch square (the thesis's square objects).
pub const DEFAULT_BLOCK_SIZE: [f64; 2] = [0.75, 0.75];
/// The default block mass in grams (a small wooden block).
pub const DEFAULT_BLOCK_MASS_G: f64 = 50.0;
/// The default block-on-table sliding friction coefficient.
pub const DEFAULT_FRICTION: f64 = 0.3;
/// The default finger: 0.25 inch along x by 0.75 inch along y.
pub const DEFAULT_FINGER_SIZE: [f64; 2] = [0.25, 0.75];
/// The widest jaw opening, in inches (the jaw motor's travel).
pub const MAX_OPENING_IN: f64 = 1.5;

/// The scenarios built into the crate.
pub const BUILTIN_NAMES: [&str; 6] = [
    "film",
    "maze",
    "doorway",
    "delay",
    "figure13",
    "thesis-maze",
];

const FILM: &str = include_str!("../scenarios/film.toml");
const MAZE: &str = include_str!("../scenarios/maze.toml");
const DOORWAY: &str = include_str!("../scenarios/doorway.toml");
const DELAY: &str = include_str!("../scenarios/delay.toml");
const FIGURE13: &str = include_str!("../scenarios/figure13.toml");
const THESIS_MAZE: &str = include_str!("../scenarios/thesis-maze.toml");

/// A 1-based line and column in a scenario's text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Position {
    /// Line, counting from 1.
    pub line: usize,
    /// Column in characters, counting from 1.
    pub column: usize,
}

impl Position {
    /// The line and column of byte `offset` in `text` (clamped to the text's end).
    pub fn of_offset(text: &str, offset: usize) -> Position {
        let mut offset = offset.min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = &text[..offset];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = text[line_start..offset].chars().count() + 1;
        Position { line, column }
    }
}

/// Why a scenario was rejected.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ScenarioErrorKind {
    /// The text is not TOML, or a key or value does not fit the schema (unknown keys, wrong
    /// types): toml's own message.
    #[error("{0}")]
    Syntax(String),
    /// A number is not finite, or outside its allowed range.
    #[error("bad number for {what}: {value} ({why})")]
    BadNumber {
        /// Which quantity.
        what: String,
        /// The value given.
        value: f64,
        /// The allowed range, with its unit, or rule.
        why: String,
    },
    /// A record names its position twice, or not at all.
    #[error("{what} needs exactly one of {choices}")]
    Ambiguous {
        /// Which record.
        what: String,
        /// The alternatives.
        choices: &'static str,
    },
    /// A grid coordinate outside the grid.
    #[error("{what}: grid point ({i}, {j}) is outside 1..={n}")]
    OffGrid {
        /// Which record.
        what: String,
        /// Column.
        i: i64,
        /// Row.
        j: i64,
        /// The grid's size.
        n: i64,
    },
    /// A body reaches outside the table.
    #[error("{what} is not wholly on the table")]
    OffTable {
        /// Which body.
        what: String,
    },
    /// Two bodies overlap.
    #[error("{a} overlaps {b}")]
    Overlap {
        /// One body.
        a: String,
        /// The other.
        b: String,
    },
    /// Two blocks share a name.
    #[error("two blocks are named {0:?}")]
    DuplicateName(String),
    /// The jaws' start is not a whole number of motor pulses.
    #[error("{what} = {value} in is not a whole number of 0.01-inch pulses")]
    NotWholePulses {
        /// Which coordinate.
        what: &'static str,
        /// The value in inches.
        value: f64,
    },
    /// `Scenario::builtin` was asked for a name it does not have.
    #[error(
        "no built-in scenario {0:?} (there are: film, maze, doorway, delay, figure13, thesis-maze)"
    )]
    UnknownBuiltin(String),
}

/// A rejected scenario: which one, where in its text (when known), and why.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{}{}: {kind}", scenario, position.map(|p| format!(":{}:{}", p.line, p.column)).unwrap_or_default())]
pub struct ScenarioError {
    /// The name given for error messages (usually the file name).
    pub scenario: String,
    /// Line and column in the text, when the error has one.
    pub position: Option<Position>,
    /// What is wrong.
    pub kind: ScenarioErrorKind,
}

/// A fixed wall: an axis-aligned rectangle, in inches.
#[derive(Debug, Clone, PartialEq)]
pub struct WallSpec {
    /// A name for people (never seen by the firmware).
    pub name: String,
    /// Lower-left corner, inches.
    pub min: [f64; 2],
    /// Upper-right corner, inches.
    pub max: [f64; 2],
}

/// A free block: a rectangle that slides when pushed.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockSpec {
    /// A name for people (never seen by the firmware).
    pub name: String,
    /// Centre, inches.
    pub centre: [f64; 2],
    /// Size along x and y, inches.
    pub size: [f64; 2],
    /// Mass, grams.
    pub mass_g: f64,
    /// Sliding friction coefficient against the table.
    pub friction: f64,
}

/// Where the jaws start, in exact motor pulses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct JawsStart {
    /// Carriage centre x, pulses from the table's west edge.
    pub x_pulses: i32,
    /// Carriage centre y, pulses from the table's south edge.
    pub y_pulses: i32,
    /// Opening between the fingers' inner faces, pulses (0..=150).
    pub opening_pulses: i32,
}

/// Scenario-wide options.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Add the four diagonal corner contact sensors (indices 10–13), as the thesis suggests.
    pub corner_sensors: bool,
    /// Default sliding friction coefficient for blocks that do not give their own.
    pub friction: f64,
    /// Finger size along x and y, inches.
    pub finger_size: [f64; 2],
}

/// A checked scenario, ready for [`crate::Table::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// The name used in error messages and reports.
    pub name: String,
    /// Free text from the scenario's `description` key.
    pub description: String,
    /// Table size along x and y, inches (default 15 × 15).
    pub table_size: [f64; 2],
    /// Fixed walls.
    pub walls: Vec<WallSpec>,
    /// Free blocks.
    pub blocks: Vec<BlockSpec>,
    /// The jaws' start.
    pub jaws: JawsStart,
    /// Options.
    pub options: Options,
    /// Text positions of each wall and block record, for later errors (parallel to the vectors).
    wall_positions: Vec<Option<Position>>,
    block_positions: Vec<Option<Position>>,
    jaws_position: Option<Position>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    description: Option<String>,
    table: Option<Spanned<RawTable>>,
    options: Option<Spanned<RawOptions>>,
    jaws: Option<Spanned<RawJaws>>,
    #[serde(default)]
    wall: Vec<Spanned<RawWall>>,
    #[serde(default)]
    block: Vec<Spanned<RawBlock>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTable {
    width: Option<Spanned<f64>>,
    height: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOptions {
    corner_sensors: Option<bool>,
    friction: Option<Spanned<f64>>,
    finger_size: Option<[Spanned<f64>; 2]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJaws {
    grid: Option<Spanned<[i64; 2]>>,
    at: Option<[Spanned<f64>; 2]>,
    opening: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWall {
    name: Option<String>,
    /// Grid points covered, inclusive: `[[i0, j0], [i1, j1]]`.
    cells: Option<[Spanned<[i64; 2]>; 2]>,
    from: Option<[Spanned<f64>; 2]>,
    to: Option<[Spanned<f64>; 2]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBlock {
    name: String,
    grid: Option<Spanned<[i64; 2]>>,
    at: Option<[Spanned<f64>; 2]>,
    size: Option<[Spanned<f64>; 2]>,
    mass: Option<Spanned<f64>>,
    friction: Option<Spanned<f64>>,
}

/// Errors are built against one text and one name.
struct Ctx<'a> {
    text: &'a str,
    name: &'a str,
}

impl Ctx<'_> {
    fn err(
        &self,
        span: Option<&core::ops::Range<usize>>,
        kind: ScenarioErrorKind,
    ) -> ScenarioError {
        ScenarioError {
            scenario: self.name.to_string(),
            position: span.map(|s| Position::of_offset(self.text, s.start)),
            kind,
        }
    }

    /// A finite number passing `ok`, or an error at the number's own line and column.
    fn number(
        &self,
        value: &Spanned<f64>,
        what: &str,
        ok: impl Fn(f64) -> bool,
        why: &str,
    ) -> Result<f64, ScenarioError> {
        let v = *value.get_ref();
        if v.is_finite() && ok(v) {
            Ok(v)
        } else {
            Err(self.err(
                Some(&value.span()),
                ScenarioErrorKind::BadNumber {
                    what: what.to_string(),
                    value: v,
                    why: why.to_string(),
                },
            ))
        }
    }

    /// A grid point's centre, or an error at the `[i, j]` value's line and column.
    fn grid(
        &self,
        point: &Spanned<[i64; 2]>,
        what: &str,
        n: [i64; 2],
    ) -> Result<[f64; 2], ScenarioError> {
        let span = point.span();
        let [i, j] = *point.get_ref();
        if !(1..=n[0]).contains(&i) || !(1..=n[1]).contains(&j) {
            return Err(self.err(
                Some(&span),
                ScenarioErrorKind::OffGrid {
                    what: what.to_string(),
                    i,
                    j,
                    n: n[0].max(n[1]),
                },
            ));
        }
        Ok(grid_point(i as i32, j as i32))
    }
}

impl Scenario {
    /// One of the built-in scenarios: `film`, `maze`, `doorway`, `delay`, `figure13` or
    /// `thesis-maze` (see
    /// [`BUILTIN_NAMES`]).
    pub fn builtin(name: &str) -> Result<Scenario, ScenarioError> {
        let text = Scenario::builtin_text(name).ok_or_else(|| ScenarioError {
            scenario: name.to_string(),
            position: None,
            kind: ScenarioErrorKind::UnknownBuiltin(name.to_string()),
        })?;
        Scenario::from_toml(text, name)
    }

    /// The TOML text of a built-in scenario, for people who want a starting point.
    pub fn builtin_text(name: &str) -> Option<&'static str> {
        match name {
            "film" => Some(FILM),
            "maze" => Some(MAZE),
            "doorway" => Some(DOORWAY),
            "delay" => Some(DELAY),
            "figure13" => Some(FIGURE13),
            "thesis-maze" => Some(THESIS_MAZE),
            _ => None,
        }
    }

    /// Parses and checks a scenario. `name_for_errors` labels every error (a file name, say).
    pub fn from_toml(text: &str, name_for_errors: &str) -> Result<Scenario, ScenarioError> {
        let cx = Ctx {
            text,
            name: name_for_errors,
        };
        let raw: RawScenario = toml::from_str(text).map_err(|e| {
            cx.err(
                e.span().as_ref(),
                ScenarioErrorKind::Syntax(e.message().trim().to_string()),
            )
        })?;

        let mut table_size = [15.0, 15.0];
        if let Some(t) = &raw.table {
            let t = t.get_ref();
            let ok = |v: f64| (1.0..=100.0).contains(&v);
            if let Some(w) = &t.width {
                table_size[0] = cx.number(w, "table.width", ok, "1 to 100 inches")?;
            }
            if let Some(h) = &t.height {
                table_size[1] = cx.number(h, "table.height", ok, "1 to 100 inches")?;
            }
        }
        let grid_n = [table_size[0].floor() as i64, table_size[1].floor() as i64];

        let mut options = Options {
            corner_sensors: false,
            friction: DEFAULT_FRICTION,
            finger_size: DEFAULT_FINGER_SIZE,
        };
        if let Some(o) = &raw.options {
            let o = o.get_ref();
            options.corner_sensors = o.corner_sensors.unwrap_or(false);
            if let Some(f) = &o.friction {
                options.friction = cx.number(
                    f,
                    "options.friction",
                    |v| (0.0..=2.0).contains(&v),
                    "0 to 2 (a coefficient, no unit)",
                )?;
            }
            if let Some([fx, fy]) = &o.finger_size {
                let ok = |v: f64| (0.05..=2.0).contains(&v);
                options.finger_size = [
                    cx.number(fx, "options.finger_size[0]", ok, "0.05 to 2 inches")?,
                    cx.number(fy, "options.finger_size[1]", ok, "0.05 to 2 inches")?,
                ];
            }
        }

        let mut walls = Vec::new();
        let mut wall_positions = Vec::new();
        for (k, w) in raw.wall.iter().enumerate() {
            let span = w.span();
            let w = w.get_ref();
            let name = w.name.clone().unwrap_or_else(|| format!("wall {}", k + 1));
            let (min, max) = match (&w.cells, &w.from, &w.to) {
                (Some([a, b]), None, None) => {
                    let p = cx.grid(a, &name, grid_n)?;
                    let q = cx.grid(b, &name, grid_n)?;
                    (
                        [p[0].min(q[0]) - 0.5, p[1].min(q[1]) - 0.5],
                        [p[0].max(q[0]) + 0.5, p[1].max(q[1]) + 0.5],
                    )
                }
                (None, Some(a), Some(b)) => {
                    let any = |v: f64| v.is_finite();
                    let mut c = [0.0; 4];
                    for (slot, (v, what)) in c.iter_mut().zip([
                        (&a[0], "from[0]"),
                        (&a[1], "from[1]"),
                        (&b[0], "to[0]"),
                        (&b[1], "to[1]"),
                    ]) {
                        *slot = cx.number(v, &format!("{name} {what}"), any, "finite inches")?;
                    }
                    (
                        [c[0].min(c[2]), c[1].min(c[3])],
                        [c[0].max(c[2]), c[1].max(c[3])],
                    )
                }
                _ => {
                    return Err(cx.err(
                        Some(&span),
                        ScenarioErrorKind::Ambiguous {
                            what: name,
                            choices: "`cells` or both `from` and `to`",
                        },
                    ));
                }
            };
            if max[0] - min[0] < 0.01 || max[1] - min[1] < 0.01 {
                return Err(cx.err(
                    Some(&span),
                    ScenarioErrorKind::BadNumber {
                        what: format!("{name} thickness"),
                        value: (max[0] - min[0]).min(max[1] - min[1]),
                        why: "at least 0.01 inch".to_string(),
                    },
                ));
            }
            walls.push(WallSpec { name, min, max });
            wall_positions.push(Some(Position::of_offset(text, span.start)));
        }

        let mut blocks = Vec::new();
        let mut block_positions = Vec::new();
        for b in &raw.block {
            let span = b.span();
            let b = b.get_ref();
            let name = b.name.clone();
            let centre = match (&b.grid, &b.at) {
                (Some(g), None) => cx.grid(g, &name, grid_n)?,
                (None, Some(a)) => {
                    let any = |v: f64| v.is_finite();
                    [
                        cx.number(&a[0], &format!("{name} at[0]"), any, "finite inches")?,
                        cx.number(&a[1], &format!("{name} at[1]"), any, "finite inches")?,
                    ]
                }
                _ => {
                    return Err(cx.err(
                        Some(&span),
                        ScenarioErrorKind::Ambiguous {
                            what: name,
                            choices: "`grid` or `at`",
                        },
                    ));
                }
            };
            // Absent values take defaults that are already in range, so only given values are
            // checked, each at its own position.
            let size_ok = |v: f64| (0.1..=10.0).contains(&v);
            let size = match &b.size {
                Some([sx, sy]) => [
                    cx.number(sx, &format!("{name} size[0]"), size_ok, "0.1 to 10 inches")?,
                    cx.number(sy, &format!("{name} size[1]"), size_ok, "0.1 to 10 inches")?,
                ],
                None => DEFAULT_BLOCK_SIZE,
            };
            let mass_g = match &b.mass {
                Some(m) => cx.number(
                    m,
                    &format!("{name} mass"),
                    |v| (1.0..=10_000.0).contains(&v),
                    "1 to 10000 grams",
                )?,
                None => DEFAULT_BLOCK_MASS_G,
            };
            let friction = match &b.friction {
                Some(f) => cx.number(
                    f,
                    &format!("{name} friction"),
                    |v| (0.0..=2.0).contains(&v),
                    "0 to 2 (a coefficient, no unit)",
                )?,
                None => options.friction,
            };
            if blocks.iter().any(|o: &BlockSpec| o.name == name) {
                return Err(cx.err(Some(&span), ScenarioErrorKind::DuplicateName(name)));
            }
            blocks.push(BlockSpec {
                name,
                centre,
                size,
                mass_g,
                friction,
            });
            block_positions.push(Some(Position::of_offset(text, span.start)));
        }

        let mut jaws = JawsStart {
            x_pulses: 50,
            y_pulses: 50,
            opening_pulses: 0,
        };
        let mut jaws_position = None;
        if let Some(j) = &raw.jaws {
            let span = j.span();
            jaws_position = Some(Position::of_offset(text, span.start));
            let j = j.get_ref();
            // Grid points are whole inches, so always whole pulses and on the table.
            let at = match (&j.grid, &j.at) {
                (Some(g), None) => {
                    let [x, y] = cx.grid(g, "jaws", grid_n)?;
                    Some([Spanned::new(g.span(), x), Spanned::new(g.span(), y)])
                }
                (None, Some([x, y])) => Some([x.clone(), y.clone()]),
                (None, None) => None,
                _ => {
                    return Err(cx.err(
                        Some(&span),
                        ScenarioErrorKind::Ambiguous {
                            what: "jaws".to_string(),
                            choices: "`grid` or `at`",
                        },
                    ));
                }
            };
            if let Some([x, y]) = at {
                let w = table_size[0];
                let h = table_size[1];
                let wr = format!("0 to {w} inches (the table's width)");
                let hr = format!("0 to {h} inches (the table's height)");
                jaws.x_pulses = cx.pulses(&x, "jaws at[0]", w, &wr)?;
                jaws.y_pulses = cx.pulses(&y, "jaws at[1]", h, &hr)?;
            }
            if let Some(o) = &j.opening {
                let why = format!("0 to {MAX_OPENING_IN} inches");
                jaws.opening_pulses = cx.pulses(o, "jaws opening", MAX_OPENING_IN, &why)?;
            }
        }

        let scenario = Scenario {
            name: name_for_errors.to_string(),
            description: raw.description.unwrap_or_default(),
            table_size,
            walls,
            blocks,
            jaws,
            options,
            wall_positions,
            block_positions,
            jaws_position,
        };
        scenario.validate()?;
        Ok(scenario)
    }

    /// The grid points (i, j), 1-based, whose centres (i − 0.5, j − 0.5) in lie inside a
    /// wall, in order of j then i: what an operator would enter with `NM … W` to tell the
    /// planner of the walls (the planner's graph knows grid points, not inches).
    pub fn wall_cells(&self) -> Vec<(i32, i32)> {
        let n = |size: f64| (size.floor() as i32).max(0);
        let inside = |c: [f64; 2]| {
            self.walls.iter().any(|w| {
                (w.min[0]..=w.max[0]).contains(&c[0]) && (w.min[1]..=w.max[1]).contains(&c[1])
            })
        };
        (1..=n(self.table_size[1]))
            .flat_map(|j| (1..=n(self.table_size[0])).map(move |i| (i, j)))
            .filter(|&(i, j)| inside(grid_point(i, j)))
            .collect()
    }

    /// Checks that every body is on the table and that no two overlap (walls may touch or
    /// overlap each other; blocks may touch but not overlap anything). The jaws' fingers at
    /// their start must not overlap a wall or a block.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let err = |position: Option<Position>, kind| ScenarioError {
            scenario: self.name.clone(),
            position,
            kind,
        };
        const EPS: f64 = 1e-9;
        let on_table = |min: [f64; 2], max: [f64; 2]| {
            min[0] >= -EPS
                && min[1] >= -EPS
                && max[0] <= self.table_size[0] + EPS
                && max[1] <= self.table_size[1] + EPS
        };
        let overlap = |a: ([f64; 2], [f64; 2]), b: ([f64; 2], [f64; 2])| {
            a.0[0] < b.1[0] - EPS
                && b.0[0] < a.1[0] - EPS
                && a.0[1] < b.1[1] - EPS
                && b.0[1] < a.1[1] - EPS
        };
        for (k, w) in self.walls.iter().enumerate() {
            let pos = self.wall_positions.get(k).copied().flatten();
            if !on_table(w.min, w.max) {
                return Err(err(
                    pos,
                    ScenarioErrorKind::OffTable {
                        what: w.name.clone(),
                    },
                ));
            }
        }
        let rects: Vec<_> = self.blocks.iter().map(BlockSpec::rect).collect();
        for (k, b) in self.blocks.iter().enumerate() {
            let pos = self.block_positions.get(k).copied().flatten();
            let r = rects[k];
            if !on_table(r.0, r.1) {
                return Err(err(
                    pos,
                    ScenarioErrorKind::OffTable {
                        what: b.name.clone(),
                    },
                ));
            }
            for w in &self.walls {
                if overlap(r, (w.min, w.max)) {
                    return Err(err(
                        pos,
                        ScenarioErrorKind::Overlap {
                            a: b.name.clone(),
                            b: w.name.clone(),
                        },
                    ));
                }
            }
            for (o, other) in self.blocks.iter().enumerate().take(k) {
                if overlap(r, rects[o]) {
                    return Err(err(
                        pos,
                        ScenarioErrorKind::Overlap {
                            a: b.name.clone(),
                            b: other.name.clone(),
                        },
                    ));
                }
            }
        }
        let j = self.jaws;
        let max = [
            (self.table_size[0] * PULSES_PER_INCH).round() as i32,
            (self.table_size[1] * PULSES_PER_INCH).round() as i32,
        ];
        if !(0..=max[0]).contains(&j.x_pulses) || !(0..=max[1]).contains(&j.y_pulses) {
            return Err(err(
                self.jaws_position,
                ScenarioErrorKind::OffTable {
                    what: "jaws".into(),
                },
            ));
        }
        let max_open = (MAX_OPENING_IN * PULSES_PER_INCH).round() as i32;
        if !(0..=max_open).contains(&j.opening_pulses) {
            return Err(err(
                self.jaws_position,
                ScenarioErrorKind::BadNumber {
                    what: "jaws opening".into(),
                    value: f64::from(j.opening_pulses) / PULSES_PER_INCH,
                    why: format!("0 to {MAX_OPENING_IN} inches"),
                },
            ));
        }
        for (f, finger) in self.finger_rects().into_iter().enumerate() {
            let fname = if f == 0 { "west finger" } else { "east finger" };
            for w in &self.walls {
                if overlap(finger, (w.min, w.max)) {
                    return Err(err(
                        self.jaws_position,
                        ScenarioErrorKind::Overlap {
                            a: fname.into(),
                            b: w.name.clone(),
                        },
                    ));
                }
            }
            for (b, r) in self.blocks.iter().zip(&rects) {
                if overlap(finger, *r) {
                    return Err(err(
                        self.jaws_position,
                        ScenarioErrorKind::Overlap {
                            a: fname.into(),
                            b: b.name.clone(),
                        },
                    ));
                }
            }
        }
        Ok(())
    }

    /// The two fingers' rectangles (west, east) at the jaws' start, inches.
    fn finger_rects(&self) -> [([f64; 2], [f64; 2]); 2] {
        let cx = f64::from(self.jaws.x_pulses) / PULSES_PER_INCH;
        let cy = f64::from(self.jaws.y_pulses) / PULSES_PER_INCH;
        let half_open = f64::from(self.jaws.opening_pulses) / PULSES_PER_INCH / 2.0;
        let [fw, fh] = self.options.finger_size;
        [
            (
                [cx - half_open - fw, cy - fh / 2.0],
                [cx - half_open, cy + fh / 2.0],
            ),
            (
                [cx + half_open, cy - fh / 2.0],
                [cx + half_open + fw, cy + fh / 2.0],
            ),
        ]
    }
}

impl BlockSpec {
    /// Lower-left and upper-right corners, inches.
    pub fn rect(&self) -> ([f64; 2], [f64; 2]) {
        let h = [self.size[0] / 2.0, self.size[1] / 2.0];
        (
            [self.centre[0] - h[0], self.centre[1] - h[1]],
            [self.centre[0] + h[0], self.centre[1] + h[1]],
        )
    }
}

impl Ctx<'_> {
    /// Inches to a whole number of pulses in `0..=limit` inches; `why` states that range.
    fn pulses(
        &self,
        inches: &Spanned<f64>,
        what: &'static str,
        limit: f64,
        why: &str,
    ) -> Result<i32, ScenarioError> {
        let v = self.number(inches, what, |v| (0.0..=limit + 1e-9).contains(&v), why)?;
        let p = v * PULSES_PER_INCH;
        if (p - p.round()).abs() > 1e-6 {
            return Err(self.err(
                Some(&inches.span()),
                ScenarioErrorKind::NotWholePulses { what, value: v },
            ));
        }
        Ok(p.round() as i32)
    }
}
