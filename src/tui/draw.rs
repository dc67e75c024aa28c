//! Drawing one frame: the table (truth and belief), the teletype's paper, the front panel and
//! the help. Fits 80 × 24; a larger terminal gets a larger table and more paper.

use ratatui::Frame;
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Widget};
use rig::RigSystem;
use table::Table;

use std::collections::HashSet;

use super::app::{App, HelpPage};
use super::belief::Belief;

/// Height of the front panel, borders included.
const PANEL_HEIGHT: u16 = 5;
/// Columns left of the table for the y axis's grid numbers.
const Y_LABELS: u16 = 2;
/// Rows under the table for the x axis's grid numbers (two, staggered, where they crowd).
const X_LABELS: u16 = 2;
/// The planner's grid: points 1…15 on both axes.
const GRID: u8 = 15;

/// The glyphs and styles of the table view (docs/console.md lists them).
pub mod glyph {
    /// A wall, as it really is.
    pub const WALL: char = '█';
    /// A block, as it really is (its name's first letter at its centre).
    pub const BLOCK: char = '▒';
    /// A finger of the jaws, as it really is.
    pub const FINGER: char = '▌';
    /// A wall point the firmware believes in (WALTBL).
    pub const BELIEVED_WALL: char = 'w';
    /// A point of the planned path.
    pub const PATH: char = '·';
    /// Where the jaws lost pulses (a collision).
    pub const COLLISION: char = 'X';
    /// A wall point the planner believes in, in the belief layer (Ctrl-B).
    pub const BELIEF_LAYER_WALL: char = '▫';
}

/// Draws the whole console.
pub fn draw(frame: &mut Frame<'_>, app: &App, rs: &RigSystem<Table>) {
    let area = frame.area();
    let [top, panel] =
        Layout::vertical([Constraint::Min(8), Constraint::Length(PANEL_HEIGHT)]).areas(area);
    let above_panel = top;
    // Ctrl-T: the full front panel above the compact one.
    let top = if app.front_open {
        let [top, front] = Layout::vertical([
            Constraint::Min(4),
            Constraint::Length(super::front_panel::HEIGHT),
        ])
        .areas(top);
        app.front.draw(frame, front, rs.machine(), true);
        top
    } else {
        top
    };
    let table_width = table_width(top, app.table_size);
    let [table_area, paper_area] =
        Layout::horizontal([Constraint::Length(table_width), Constraint::Min(20)]).areas(top);
    let belief = Belief::read(rs.machine(), &app.addresses);
    draw_table(frame.buffer_mut(), table_area, app, rs, &belief);
    if rs.link().is_delayed() {
        // A delayed link: the machine's paper above, the operator's end below.
        let [machine, operator] =
            Layout::vertical([Constraint::Percentage(50), Constraint::Percentage(50)])
                .areas(paper_area);
        draw_paper(frame, machine, app);
        super::link_view::draw(frame, operator, rs);
    } else {
        draw_paper(frame, paper_area, app);
    }
    draw_panel(frame, panel, app, rs);
    if app.ford_view.open {
        // Over the table and the paper, the compact panel left showing where the height
        // allows; at 80 × 24 the whole screen.
        let page = if above_panel.height >= super::ford_view::ROWS + 2 {
            above_panel
        } else {
            area
        };
        super::ford_view::draw(frame, page, &app.ford_view, app.ford.as_ref());
    }
    if let Some(page) = app.help {
        draw_help(frame, area, page, app.addresses.chapter5);
    }
}

/// The table view's width for the height it has: two columns an inch per row an inch (a
/// character cell is about twice as tall as it is wide), with the borders and the grid
/// numbers round it, at most 60% of the screen.
fn table_width(top: Rect, size: [f64; 2]) -> u16 {
    let rows = f64::from(top.height.saturating_sub(2 + X_LABELS)).max(1.0);
    let per_row = rows / size[1];
    // (Less a hair before rounding up: 31/15 × 30 is 62 and a rounding error, not 63.)
    let wanted = (2.0 * size[0] * per_row - 1e-9).ceil() as u16 + 2 + Y_LABELS;
    wanted.min(top.width * 3 / 5)
}

/// Maps table inches to the cells of an area.
struct Scale {
    inner: Rect,
    /// Cells per inch across and down.
    cx: f64,
    cy: f64,
    height_in: f64,
}

impl Scale {
    fn new(inner: Rect, size: [f64; 2]) -> Scale {
        // Keep the 2:1 cell aspect: the smaller of the two fits.
        let cy = (f64::from(inner.height) / size[1]).min(f64::from(inner.width) / (2.0 * size[0]));
        Scale {
            inner,
            cx: 2.0 * cy,
            cy,
            height_in: size[1],
        }
    }

    /// The cells a rectangle (lower-left, upper-right, inches) touches.
    fn cells(&self, min: [f64; 2], max: [f64; 2]) -> impl Iterator<Item = (u16, u16)> + use<> {
        let c0 = (min[0] * self.cx).floor().max(0.0) as u16;
        let c1 = ((max[0] * self.cx).ceil() as u16).min(self.cols());
        let r0 = ((self.height_in - max[1]) * self.cy).floor().max(0.0) as u16;
        let r1 = (((self.height_in - min[1]) * self.cy).ceil() as u16).min(self.rows());
        let (x, y) = (self.inner.x, self.inner.y);
        (r0..r1).flat_map(move |r| (c0..c1).map(move |c| (x + c, y + r)))
    }

    /// The cell a point is in.
    fn cell(&self, p: [f64; 2]) -> Option<(u16, u16)> {
        let c = (p[0] * self.cx).floor();
        let r = ((self.height_in - p[1]) * self.cy).floor();
        (c >= 0.0 && r >= 0.0 && c < f64::from(self.cols()) && r < f64::from(self.rows()))
            .then(|| (self.inner.x + c as u16, self.inner.y + r as u16))
    }

    /// The cell of `p`, or, when a wall is drawn there, the nearest of its eight neighbours no
    /// wall is drawn in (by the distance from `p` to the cell's centre).
    fn free_cell(&self, p: [f64; 2], walls: &HashSet<(u16, u16)>) -> Option<(u16, u16)> {
        let c = self.cell(p)?;
        if !walls.contains(&c) {
            return Some(c);
        }
        let centre = |(x, y): (u16, u16)| {
            let col = f64::from(x - self.inner.x) + 0.5;
            let row = f64::from(y - self.inner.y) + 0.5;
            (col / self.cx, self.height_in - row / self.cy)
        };
        let (x0, y0) = (i32::from(c.0), i32::from(c.1));
        let inside = |x: i32, y: i32| {
            x >= i32::from(self.inner.x)
                && y >= i32::from(self.inner.y)
                && x < i32::from(self.inner.x + self.cols())
                && y < i32::from(self.inner.y + self.rows())
        };
        (-1..=1)
            .flat_map(|dy| (-1..=1).map(move |dx| (x0 + dx, y0 + dy)))
            .filter(|&(x, y)| inside(x, y))
            .map(|(x, y)| (x as u16, y as u16))
            .filter(|n| !walls.contains(n))
            .min_by(|a, b| {
                let d = |n| {
                    let (cx, cy) = centre(n);
                    (cx - p[0]).powi(2) + (cy - p[1]).powi(2)
                };
                d(*a).total_cmp(&d(*b))
            })
    }

    fn cols(&self) -> u16 {
        self.inner.width
    }

    fn rows(&self) -> u16 {
        self.inner.height
    }
}

/// The table's title: what is shown, and the block between the fingers by the planner's name
/// for it (HELD in OBTABL) and the scenario's, which are different things: the planner's B1 is
/// the film's "unknown".
pub(super) fn table_title(app: &App, grasped: Option<&str>, belief: &Belief) -> String {
    let layer = if app.belief_layer {
        "truth + belief"
    } else {
        "truth"
    };
    match (grasped, &belief.held) {
        (Some(table), Some(planner)) => format!(" {layer}, holding {planner} (table: {table}) "),
        (Some(table), None) => format!(" {layer}, holding table's {table} "),
        (None, Some(planner)) => format!(" {layer}, planner holds {planner} "),
        (None, None) => format!(" table: {layer} (^B) "),
    }
}

/// The status line under the table: the jaws' grid point (`~` when between points) and the
/// motors' counts in pulses.
fn jaws_status(rs: &RigSystem<Table>, width: u16) -> String {
    let j = rs.plant().truth().jaws;
    // Grid point (x, y) is the table's point (x − 0.5, y − 0.5) in.
    let (gx, gy) = (j.x_in + 0.5, j.y_in + 0.5);
    let on_point = (gx - gx.round()).abs() < 0.005 && (gy - gy.round()).abs() < 0.005;
    let point = format!(
        "{}({:02},{:02})",
        if on_point { "" } else { "~" },
        gx.round() as i64,
        gy.round() as i64
    );
    let long = format!(
        " jaws {point}  pulses x {} y {} jaw {} ",
        j.x_pulses, j.y_pulses, j.opening_pulses
    );
    if long.chars().count() + 2 <= usize::from(width) {
        long
    } else {
        format!(
            " jaws {point} x{} y{} jaw{} ",
            j.x_pulses, j.y_pulses, j.opening_pulses
        )
    }
}

fn draw_table(buf: &mut Buffer, area: Rect, app: &App, rs: &RigSystem<Table>, belief: &Belief) {
    let truth = rs.plant().truth();
    let title = table_title(app, truth.grasped.as_deref(), belief);
    let block = Block::default()
        .borders(Borders::ALL)
        .title(title)
        .title_bottom(jaws_status(rs, area.width));
    let inner = block.inner(area);
    block.render(area, buf);
    // The grid numbers take the inside's left columns and bottom rows.
    let inner = Rect::new(
        inner.x + Y_LABELS.min(inner.width),
        inner.y,
        inner.width.saturating_sub(Y_LABELS),
        inner.height.saturating_sub(X_LABELS),
    );
    let [w, h] = app.table_size;
    let scale = Scale::new(inner, app.table_size);
    // Only the table's own extent, not the whole inner area.
    let table_cols = (w * scale.cx).ceil() as u16;
    let table_rows = (h * scale.cy).ceil() as u16;
    let scale = Scale {
        inner: Rect::new(
            inner.x,
            inner.y,
            table_cols.min(inner.width),
            table_rows.min(inner.height),
        ),
        ..scale
    };
    let put = |buf: &mut Buffer, (x, y): (u16, u16), ch: char, style: Style| {
        if let Some(cell) = buf.cell_mut((x, y)) {
            cell.set_char(ch).set_style(style);
        }
    };
    // The table's surface, dotted at the grid points' cells faintly.
    let surface = Style::default().fg(Color::DarkGray);
    for (x, y) in scale.cells([0.0, 0.0], [w, h]) {
        put(buf, (x, y), ' ', surface);
    }
    // Belief first (below the truth): believed walls and objects on their grid points.
    let believed = Style::default()
        .fg(Color::Magenta)
        .add_modifier(Modifier::BOLD);
    for &(px, py) in &belief.walls {
        if let Some(c) = scale.cell(grid_in(px, py)) {
            put(buf, c, glyph::BELIEVED_WALL, believed);
        }
    }
    for (name, (px, py)) in &belief.objects {
        if let Some(c) = scale.cell(grid_in(*px, *py)) {
            put(buf, c, name.chars().next().unwrap_or('?'), believed);
        }
    }
    let path = Style::default()
        .fg(Color::Cyan)
        .add_modifier(Modifier::BOLD);
    for &(px, py) in &belief.path {
        if let Some(c) = scale.cell(grid_in(px, py)) {
            put(buf, c, glyph::PATH, path);
        }
    }
    // The truth over it: walls, blocks, fingers.
    let wall = Style::default().fg(Color::Gray);
    let mut wall_cells = HashSet::new();
    for (_, min, max) in rs.plant().walls() {
        for c in scale.cells(min, max) {
            put(buf, c, glyph::WALL, wall);
            wall_cells.insert(c);
        }
    }
    let block_style = Style::default().fg(Color::Green);
    for b in &truth.blocks {
        let (s, co) = b.angle_deg.to_radians().sin_cos();
        let hx = 0.5 * (b.size_in[0] * co.abs() + b.size_in[1] * s.abs());
        let hy = 0.5 * (b.size_in[0] * s.abs() + b.size_in[1] * co.abs());
        for c in scale.cells([b.x_in - hx, b.y_in - hy], [b.x_in + hx, b.y_in + hy]) {
            put(buf, c, glyph::BLOCK, block_style);
        }
        if let Some(c) = scale.cell([b.x_in, b.y_in]) {
            let name = b.name.chars().next().unwrap_or('?');
            put(buf, c, name, block_style.add_modifier(Modifier::BOLD));
        }
    }
    // A collision mark is where the carriage was, which is never inside a wall; at this scale
    // its cell may be one a wall touches, so it goes to the nearest free cell beside it
    // rather than over the wall.
    let collision = Style::default().fg(Color::Red).add_modifier(Modifier::BOLD);
    for &p in &app.collisions {
        if let Some(c) = scale.free_cell(p, &wall_cells) {
            put(buf, c, glyph::COLLISION, collision);
        }
    }
    let finger = Style::default()
        .fg(Color::Yellow)
        .add_modifier(Modifier::BOLD);
    for (c, half) in rs.plant().finger_rects() {
        let min = [c[0] - half[0], c[1] - half[1]];
        let max = [c[0] + half[0], c[1] + half[1]];
        for cell in scale.cells(min, max) {
            put(buf, cell, glyph::FINGER, finger);
        }
    }
    // A held block is hidden by the fingers at this scale: its letter goes back on top.
    if let Some(held) = truth
        .blocks
        .iter()
        .find(|b| truth.grasped.as_ref() == Some(&b.name))
        && let Some(c) = scale.cell([held.x_in, held.y_in])
    {
        let name = held.name.chars().next().unwrap_or('?');
        let style = block_style.add_modifier(Modifier::BOLD | Modifier::REVERSED);
        put(buf, c, name, style);
    }
    // The belief layer, over everything: the planner's objects by their full names and its
    // wall points, reversed magenta, where they agree with the table as where they do not.
    if app.belief_layer {
        let layer = believed.add_modifier(Modifier::REVERSED);
        for &(px, py) in &belief.walls {
            if let Some(c) = scale.cell(grid_in(px, py)) {
                put(buf, c, glyph::BELIEF_LAYER_WALL, layer);
            }
        }
        for (name, (px, py)) in &belief.objects {
            if let Some((x, y)) = scale.cell(grid_in(*px, *py)) {
                for (i, ch) in name.chars().enumerate() {
                    let x = x + i as u16;
                    if x < scale.inner.x + scale.inner.width {
                        put(buf, (x, y), ch, layer);
                    }
                }
            }
        }
    }
    draw_grid_numbers(buf, &scale);
}

/// The grid points' numbers: 1…15 up the left side and along the bottom, each at its point's
/// column or row. Along the bottom a number that would touch the one before goes to a
/// second row (at two columns an inch, 10, 12 and 14 do).
fn draw_grid_numbers(buf: &mut Buffer, scale: &Scale) {
    let style = Style::default().fg(Color::DarkGray);
    let area = scale.inner;
    let mut last_end = [None::<u16>; X_LABELS as usize];
    for x in 1..=GRID {
        let Some((col, _)) = scale.cell(grid_in(x, 1)) else {
            continue;
        };
        let label = x.to_string();
        let start = (col + 1).saturating_sub(label.len() as u16);
        let Some(row) =
            (0..X_LABELS).find(|&r| last_end[usize::from(r)].is_none_or(|end| start > end + 1))
        else {
            continue;
        };
        let y = area.y + area.height + row;
        buf.set_string(start, y, &label, style);
        last_end[usize::from(row)] = Some(col);
    }
    for y in 1..=GRID {
        let Some((_, row)) = scale.cell(grid_in(1, y)) else {
            continue;
        };
        buf.set_string(area.x - Y_LABELS, row, format!("{y:>2}"), style);
    }
}

/// A grid point's position on the table, inches.
fn grid_in(x: u8, y: u8) -> [f64; 2] {
    [f64::from(x) - 0.5, f64::from(y) - 0.5]
}

fn draw_paper(frame: &mut Frame<'_>, area: Rect, app: &App) {
    let block = Block::default().borders(Borders::ALL).title(" teletype ");
    let inner = block.inner(area);
    let lines = &app.paper.lines;
    let rows = usize::from(inner.height);
    let end = lines
        .len()
        .saturating_sub(app.scroll.min(lines.len().saturating_sub(1)));
    let start = end.saturating_sub(rows);
    let width = usize::from(inner.width);
    let shown: Vec<Line<'_>> = lines[start..end]
        .iter()
        .map(|l| {
            // Long lines show their right-hand end, where the carriage is.
            let skip = l.chars().count().saturating_sub(width);
            Line::raw(l.chars().skip(skip).collect::<String>())
        })
        .collect();
    frame.render_widget(Paragraph::new(shown).block(block), area);
    // The carriage, on the last line when not scrolled back.
    if app.scroll == 0 && end > start {
        let row = inner.y + (end - start - 1) as u16;
        let col = inner.x + (app.paper.column.min(width.saturating_sub(1))) as u16;
        if let Some(cell) = frame.buffer_mut().cell_mut((col, row)) {
            cell.set_style(Style::default().add_modifier(Modifier::REVERSED));
        }
    }
}

fn draw_panel(frame: &mut Frame<'_>, area: Rect, app: &App, rs: &RigSystem<Table>) {
    let m = rs.machine();
    let l = m.lights();
    let on = Style::default()
        .fg(Color::LightRed)
        .add_modifier(Modifier::BOLD);
    let off = Style::default().fg(Color::DarkGray);
    let lamp = |lit: bool, name: &'static str| Span::styled(name, if lit { on } else { off });
    let sr = m.cpu().sr;
    let mut switches = vec![Span::raw("SR ")];
    for i in 0..12 {
        let up = sr & (0o4000 >> i) != 0;
        switches.push(Span::styled(
            if up { "▲" } else { "▽" },
            if up { on } else { off },
        ));
        if i % 3 == 2 {
            switches.push(Span::raw(" "));
        }
    }
    switches.push(Span::raw(format!("{sr:04o}  F1–F12")));
    let t = rs.now() as f64 / 1e9;
    let ratio = app
        .ratio
        .map_or_else(|| "—".to_string(), |r| format!("{r:.2}"));
    let lines = vec![
        Line::from(vec![
            Span::raw(format!(
                "AC {:04o}  L {}  MQ {:04o}  PC {:04o}  ",
                l.ac,
                u8::from(l.link),
                l.mq,
                l.pc
            )),
            lamp(l.run, "RUN"),
            Span::raw(" "),
            lamp(!l.run, "HALT"),
            Span::raw(" "),
            lamp(l.ion, "ION"),
        ]),
        Line::from(switches),
        Line::raw(format!(
            "speed {}  t {t:.3} s  host ×{ratio}  ^S STOP/CONT ^R speed ^P picture",
            app.speed.label()
        )),
    ];
    // The panel has room for three lines, so a notice (where Ctrl-P wrote the picture, the
    // script's end, why a command was refused) goes in its bottom border, and the ways to
    // help and out in its top border, where no line's length can push them off an 80-column
    // screen.
    let mut block = Block::default()
        .borders(Borders::ALL)
        .title(" PDP-8/I ")
        .title(Line::from(" ^K help  ^Q quit ").right_aligned());
    if let Some(notice) = &app.notice {
        block = block.title_bottom(Line::styled(
            format!(" {notice} "),
            Style::default().add_modifier(Modifier::BOLD),
        ));
    }
    frame.render_widget(Paragraph::new(lines).block(block), area);
}

/// The help's first page: the console's keys and the table (docs/console.md says the same).
/// Every line fits the help's 74 columns inside an 80-column screen.
pub const HELP_KEYS: &[&str] = &[
    "Keys",
    "  letters, digits, , ( ) RETURN  the teletype (upper case, 10 chars/s)",
    "  F1–F12      switch register switches 0–11 (F1 is bit 0, the leftmost)",
    "  Ctrl-S      STOP (running) / CONT (halted)",
    "  Ctrl-R      speed: real time, 10×, 100×, max",
    "  Ctrl-T      the full front panel (lamps, switches, keys; mouse)",
    "  Ctrl-P      the run's picture, SVG (to --svg FILE, else manip8-<ns>.svg)",
    "  Ctrl-B      the belief layer: the planner's objects and walls on top",
    "  Ctrl-F      Ford's passes: D, arrows, tally, decision (←→↑↓; ^P frames)",
    "  PgUp/PgDn   scroll the paper",
    "  Ctrl-K      this help, then the planner's commands (Esc closes)",
    "  Ctrl-Q, Ctrl-C quit; Ctrl-E the monitor's prompt (CONT comes back)",
    "Table (grid points numbered 1–15; the jaws' point and pulses below it)",
    "  █ wall  ▒ block (letter at its centre)  ▌ jaws' fingers",
    "  magenta: the planner's belief (w WALTBL, letter OBTABL); ^B: on top,",
    "    ▫ a wall point, names in full",
    "  cyan · planned path (3300–3377)  red X collision (touch, lost pulses)",
    "Start: IS and the jaws' grid point (film: 02,02), FS and the goal, GO.",
];

/// The help's second page: the planner's commands, after the thesis's Appendix III, with what
/// each prompts for (docs/firmware.md, "The dialogue").
pub const HELP_PLANNER: &[&str] = &[
    "The planner's commands (Appendix III); RETURN after one is optional",
    "  IS  INIT STATE=(xx,yy  the jaws' grid point; plans: GR AT EQ. FS?",
    "  FS  FINAL STATE=(xx,yy the goal (after IS): a path, or NO PATH",
    "  GO  runs the path; on a collision OBJECT AT (..) NAME= asks what it is:",
    "      W a wall, NX ignore it, two characters name an object",
    "  TP  types the path: 0–7 compass (0 N, 1 NE, … 7 NW), 8 OPEN, 9 CLOSE",
    "  PK  NAME= a known object: goes to it, grasps it (WIDTH=…)",
    "  CY  CARRY TO (xx,yy    with an object held: carries it there",
    "  NM  OBJECT AT (xx,yy, NAME=  names a wall (W) or an object; IS again",
    "  H   stops the jaws    CN  goes on after H    RT  back to the last state",
    "  NR SO ES WS  one grid step N, S, E, W    OP CL  open / close the jaws",
    "  TF TN  contact sensors off / on    CG  the graph without the tables",
    "A refused command types ? and the rest of the line is thrown away, as",
    "in 1968: type it again. Where the planner's state tells why (FS before",
    "IS, GO without a path, CY with empty jaws, …), the panel's border says.",
];

/// The help's third page, when the planner has them: Chapter V's commands (docs/chapter5.md),
/// what each prompts for and what it answers.
pub const HELP_CHAPTER5: &[&str] = &[
    "Chapter V's commands (beyond 1968: docs/chapter5.md)",
    "  TK  NAME= A, CARRY TO (X, FINAL STATE=(L0   Take: A to X, the jaws to L0",
    "  DW  as TK, then B= 1-3 blockers, L= 1-4 places xx,yy (spaces between):",
    "      A to X through a blocked doorway: PUT B2 IN L2 ... PUT A1 IN X",
    "  SW  NAME= A, B= B, X= 1-4 places for A, Y= 1-4 for the jaws:",
    "      A and B trade places by the cheapest branch of eq. 6",
    "  AS FO  plan by A* / by Ford's algorithm (the default) from now on",
    "Each types its plan, COST= and its Pick-Put calculations (PC: the",
    "passes). With every switch-register switch down the plan is then",
    "executed by PK, CY and GO (collisions recovered); else only typed.",
];

fn draw_help(frame: &mut Frame<'_>, area: Rect, page: HelpPage, chapter5: bool) {
    let (lines, footer) = match page {
        HelpPage::Keys => (HELP_KEYS, " ^K: the planner's commands  Esc: close "),
        HelpPage::Planner if chapter5 => (HELP_PLANNER, " ^K: Chapter V's  Esc: close "),
        HelpPage::Planner => (HELP_PLANNER, " ^K or Esc: close "),
        HelpPage::Chapter5 => (HELP_CHAPTER5, " ^K or Esc: close "),
    };
    let w = area.width.min(76);
    let h = area.height.min(lines.len() as u16 + 2);
    let r = Rect::new(
        area.x + (area.width - w) / 2,
        area.y + (area.height - h) / 2,
        w,
        h,
    );
    frame.render_widget(Clear, r);
    let text: Vec<Line<'_>> = lines.iter().map(|l| Line::raw(*l)).collect();
    frame.render_widget(
        Paragraph::new(text).block(
            Block::default()
                .borders(Borders::ALL)
                .title(" help ")
                .title_bottom(footer),
        ),
        r,
    );
}
