//! Frames of the console drawn on ratatui's test backend, checked cell by cell.

use pdp8::time::{Nanos, SECOND};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use rig::{RigOptions, RigSystem};
use table::{Scenario, Table};

use super::app::{App, Speed};
use super::draw;

/// The planner booted at 5000 on the `film` table, switches 0000, as `manip8 run` does.
fn film() -> (RigSystem<Table>, App) {
    let scenario = Scenario::builtin("film").expect("film");
    let table = Table::new(&scenario).expect("table");
    let mut rs = RigSystem::new(table, RigOptions::default());
    rs.machine_mut().load_image(crate::run_cmd::PLANNER_IMAGE);
    let m = rs.machine_mut();
    m.load_address(crate::run_cmd::PLANNER_START);
    m.set_switches(0);
    m.start();
    let app = App::new(scenario.table_size, Speed::Times(1.0));
    (rs, app)
}

/// Draws a frame of `w` × `h`.
fn frame(app: &App, rs: &RigSystem<Table>, w: u16, h: u16) -> Buffer {
    let mut t = Terminal::new(TestBackend::new(w, h)).expect("test backend");
    t.draw(|f| draw::draw(f, app, rs)).expect("draw");
    t.backend().buffer().clone()
}

/// Row `y` of the buffer as a string.
fn row(b: &Buffer, y: u16) -> String {
    (0..b.area.width)
        .map(|x| b[(x, y)].symbol().to_string())
        .collect()
}

fn screen(b: &Buffer) -> String {
    (0..b.area.height)
        .map(|y| row(b, y))
        .collect::<Vec<_>>()
        .join("\n")
}

fn key(code: KeyCode) -> KeyEvent {
    KeyEvent::new(code, KeyModifiers::NONE)
}

const S: Nanos = SECOND;

#[test]
fn boot_shows_ready_on_the_paper_and_the_panel() {
    let (mut rs, mut app) = film();
    app.run_to(&mut rs, 2 * S);
    assert_eq!(app.paper.text(), "\nREADY\n");
    let b = frame(&app, &rs, 80, 24);
    // 80 × 24: the panel is the bottom 5 rows, the table 34 columns wide (32 inside: 2 for
    // the y axis's numbers and 30 for 15 in at two columns an inch; 17 rows: 15, an inch a
    // row, and 2 for the x axis's numbers), the paper the 46 columns right of it.
    assert!(row(&b, 19).starts_with("┌ PDP-8/I "), "{}", screen(&b));
    assert!(row(&b, 0).starts_with("┌ table"), "{}", screen(&b));
    assert_eq!(&row(&b, 0)[..].chars().nth(34).unwrap().to_string(), "┌");
    // Paper: a blank line, then READY, at the paper's inner left edge (column 35).
    let line2: String = row(&b, 2).chars().skip(35).take(5).collect();
    assert_eq!(line2, "READY", "{}", screen(&b));
    // The panel: SR 0000, RUN lit, emulated time 2.000 s.
    let lights = row(&b, 20);
    assert!(
        lights.contains("AC ") && lights.contains("MQ 0000"),
        "{lights}"
    );
    // PC is in the planner's idle loop (page 0 or 1: the keyboard wait), shown in octal.
    let pc = rs.machine().lights().pc;
    assert!(lights.contains(&format!("PC {pc:04o}")), "{lights}");
    assert!(lights.contains("RUN HALT ION"), "{lights}");
    assert!(
        row(&b, 21).contains("SR ▽▽▽ ▽▽▽ ▽▽▽ ▽▽▽ 0000"),
        "{}",
        row(&b, 21)
    );
    assert!(
        row(&b, 22).contains("speed real time  t 2.000 s"),
        "{}",
        row(&b, 22)
    );
    // The RUN lamp is lit (bold), HALT is not.
    let run_at = lights
        .find("RUN")
        .map(|i| lights[..i].chars().count())
        .unwrap() as u16;
    assert_eq!(b[(run_at, 20)].fg, ratatui::style::Color::LightRed);
    assert_eq!(b[(run_at + 4, 20)].fg, ratatui::style::Color::DarkGray);
}

#[test]
fn switch_keys_and_speed_key_act_on_the_panel() {
    let (mut rs, mut app) = film();
    app.key(key(KeyCode::F(1)), &mut rs);
    app.key(key(KeyCode::F(12)), &mut rs);
    assert_eq!(rs.machine().cpu().sr, 0o4001);
    app.key(
        KeyEvent::new(KeyCode::Char('r'), KeyModifiers::CONTROL),
        &mut rs,
    );
    let b = frame(&app, &rs, 80, 24);
    assert!(
        row(&b, 21).contains("SR ▲▽▽ ▽▽▽ ▽▽▽ ▽▽▲ 4001"),
        "{}",
        row(&b, 21)
    );
    assert!(row(&b, 22).contains("speed 10×"), "{}", row(&b, 22));
    // STOP, then CONT.
    app.key(
        KeyEvent::new(KeyCode::Char('s'), KeyModifiers::CONTROL),
        &mut rs,
    );
    assert!(!rs.machine().is_running());
    app.key(
        KeyEvent::new(KeyCode::Char('s'), KeyModifiers::CONTROL),
        &mut rs,
    );
    assert!(rs.machine().is_running());
}

#[test]
fn typed_keys_reach_the_teletype_in_upper_case() {
    let (mut rs, mut app) = film();
    app.run_to(&mut rs, 2 * S);
    for c in ['i', 's'] {
        app.key(key(KeyCode::Char(c)), &mut rs);
    }
    app.key(key(KeyCode::Enter), &mut rs);
    app.run_to(&mut rs, 5 * S);
    assert!(
        app.paper.text().starts_with("\nREADY\nIS\nINIT STATE=("),
        "{}",
        app.paper.text()
    );
}

#[test]
fn a_planned_path_is_drawn_on_the_table() {
    let (mut rs, mut app) = film();
    rs.script_lines(["IS", "02,02", "FS", "05,03"]);
    app.run_to(&mut rs, 30 * S);
    assert!(
        app.paper.text().ends_with("FINAL STATE=(05,03)\nREADY\n"),
        "{}",
        app.paper.text()
    );
    let b = frame(&app, &rs, 80, 24);
    // The table's inside starts at (3, 1), after the border and the y axis's two columns:
    // an inch is a row and two columns. Grid point (x, y) is at (x − 0.5, y − 0.5) in:
    // column ⌊(x − 0.5)·2⌋ = 2x − 1, row ⌊15 − y + 0.5⌋ = 15 − y, so cell (2x + 2, 16 − y).
    // From (2,2) to (5,3) the path is E E NE (the forward sweep finds NE before E among
    // equal costs, so the path ends with the diagonal): (2,2), the start, between the
    // fingers, is (6, 14); (3,2) is (8, 14), (4,2) (10, 14) and (5,3) (12, 13).
    for (x, y) in [(6, 14), (8, 14), (10, 14), (12, 13)] {
        assert_eq!(b[(x, y)].symbol(), "·", "({x},{y})\n{}", screen(&b));
        assert_eq!(b[(x, y)].fg, ratatui::style::Color::Cyan);
    }
    // The east finger (2.0–2.25 in: column 4, cell 7) is between (2,2) and (3,2).
    assert_eq!(b[(7, 14)].symbol(), draw::glyph::FINGER.to_string());
    // Nothing else is on the path: (4,3) is cell (10, 13), bare.
    assert_eq!(b[(10, 13)].symbol(), " ");
}

#[test]
fn walls_blocks_and_jaws_are_drawn_where_they_are() {
    let (rs, app) = film();
    let b = frame(&app, &rs, 80, 24);
    // The table's inside starts at (3, 1); an inch is two columns and a row (inch x at
    // column 3 + ⌊2x⌋, y at row 1 + ⌊15 − y⌋). The extended wall is the cells x = 12,
    // y = 4…13: 11–12 in east, 3–13 in north. Its middle, (11.5, 8) in: cell (26, 8).
    assert_eq!(b[(26, 8)].symbol(), draw::glyph::WALL.to_string());
    // Block A at grid (4,10), centre (3.5, 9.5) in: cell (10, 6).
    assert_eq!(b[(10, 6)].symbol(), "A", "{}", screen(&b));
    // The jaws at grid (2,2), (1.5, 1.5) in, open 1 in: the east finger's inner face at 2.0
    // in, 0.25 in thick: 2.0–2.25 in -> column 4 (⌊4.0⌋ to ⌈4.5⌉ = 5 exclusive), cell 7;
    // rows ⌊15 − 1.875⌋ = 13 to 14 exclusive: cell (7, 14) is a finger.
    assert_eq!(
        b[(7, 14)].symbol(),
        draw::glyph::FINGER.to_string(),
        "{}",
        screen(&b)
    );
}

#[test]
fn help_is_one_key_away() {
    let (mut rs, mut app) = film();
    app.key(
        KeyEvent::new(KeyCode::Char('k'), KeyModifiers::CONTROL),
        &mut rs,
    );
    let b = frame(&app, &rs, 80, 24);
    assert!(
        screen(&b).contains("F1–F12      switch register"),
        "{}",
        screen(&b)
    );
    app.key(key(KeyCode::Esc), &mut rs);
    assert!(!screen(&frame(&app, &rs, 80, 24)).contains("switch register"));
}

#[test]
fn a_larger_terminal_gets_a_larger_table() {
    let (rs, app) = film();
    let b = frame(&app, &rs, 120, 40);
    // 40 rows: the top is 35, 33 inside, 31 for the table (2 for the x axis's numbers): 62
    // columns + 2 for the y axis's + 2 borders = 66, under 60% of 120 (72).
    assert_eq!(row(&b, 0).chars().nth(66).unwrap(), '┌', "{}", screen(&b));
}

#[test]
fn a_collision_with_the_unknown_wall_is_marked() {
    let (mut rs, mut app) = film();
    // (2,2) to (14,5): E along y = 2, then NE at the end (the path ends with its
    // diagonals), under the extended wall (cells x = 12, y = 4…13: 11–12 in east, 3–13 in
    // north), which the planner does not know: the fingers' tops (0.75 in tall, so 0.375 in
    // above the carriage) come within the sensors' 0.012 in of its south face, y = 3 in, and
    // a contact sensor sets the rig's contact flag (before the y motor loses a pulse), which
    // the console marks as a collision.
    // That is the path with first-direction ties (TIES, 0045, at 0): the thesis's tie rule
    // (the default since issue 17) takes another path of the same cost.
    rs.machine_mut().write(0o45, 0);
    rs.script_lines(["IS", "02,02", "FS", "14,05", "GO"]);
    app.run_to(&mut rs, 60 * S);
    let flag = rs.rig().state().contact_flag_at;
    assert!(flag.is_some(), "{}", app.paper.text());
    let b = frame(&app, &rs, 80, 24);
    let first = app.collisions[0];
    // Touching the wall's south face from below, west of its east face at 12 in: y within a
    // pulse or two of 3 - 0.375 = 2.625 in.
    assert!((first[1] - 2.625).abs() < 0.02, "{first:?}");
    assert!(first[0] > 10.5 && first[0] < 12.5, "{first:?}");
    let marks: Vec<(u16, u16)> = (0..b.area.height)
        .flat_map(|y| (0..34).map(move |x| (x, y)))
        .filter(|&p| b[p].symbol() == "X" && b[p].fg == ratatui::style::Color::Red)
        .collect();
    // y = 2.625 in: row ⌊15 − 2.625⌋ = 12, buffer row 13.
    assert!(!marks.is_empty(), "{}", screen(&b));
    assert!(
        marks.iter().all(|&(_, y)| y == 13),
        "{marks:?}\n{}",
        screen(&b)
    );
}

#[test]
fn what_the_operator_names_is_drawn_as_the_planners_belief() {
    let (mut rs, mut app) = film();
    rs.script_lines(["NM", "06,06", "W", "NM", "10,02", "B1"]);
    app.run_to(&mut rs, 30 * S);
    assert_eq!(rs.pending_script(), 0, "{}", app.paper.text());
    let b = frame(&app, &rs, 80, 24);
    let magenta = ratatui::style::Color::Magenta;
    // Grid point (x, y) is cell (2x + 2, 16 − y). The wall point (6,6): cell (14, 10).
    // Nothing real is there.
    assert_eq!(
        b[(14, 10)].symbol(),
        draw::glyph::BELIEVED_WALL.to_string(),
        "{}",
        screen(&b)
    );
    assert_eq!(b[(14, 10)].fg, magenta);
    // The object B1 at (10,2): cell (22, 14).
    assert_eq!(b[(22, 14)].symbol(), "B", "{}", screen(&b));
    assert_eq!(b[(22, 14)].fg, magenta);
}

#[test]
fn a_grasp_is_named_over_the_table() {
    let (mut rs, mut app) = film();
    // Block A is at grid (4,10); the jaws, open 1 in round a 0.75 in block, go there and shut.
    rs.script_lines(["IS", "02,02", "FS", "04,10", "GO", "CL"]);
    app.run_to(&mut rs, 60 * S);
    let truth = rs.plant().truth();
    assert_eq!(truth.grasped.as_deref(), Some("A"), "{}", app.paper.text());
    let b = frame(&app, &rs, 80, 24);
    // CL shut the jaws on it, but the planner was not told (no PK): the title names the
    // table's block, not a planner's object.
    assert!(row(&b, 0).contains("holding table's A"), "{}", screen(&b));
    // The fingers close on the block's faces, 3.5 ± 0.375 in: the west finger 2.875–3.125
    // in touches columns ⌊5.75⌋ = 5 to 6 (cells 8, 9); the block's centre is column 7
    // (cell 10), row 5 (cell 6): the held block's letter is drawn reversed there.
    assert_eq!(b[(10, 6)].symbol(), "A", "{}", screen(&b));
    assert_eq!(
        b[(9, 6)].symbol(),
        draw::glyph::FINGER.to_string(),
        "{}",
        screen(&b)
    );
}

#[test]
fn a_scripted_operator_plays_the_film_onto_the_paper_and_the_console_says_when_it_is_done() {
    let (mut rs, mut app) = film();
    // As `manip8 demo` runs it: `manip8 run`'s settled pacing, the film's script, and the
    // end of the dialogue judged after 5 s of quiet.
    rs.set_operator_pacing(rig::OperatorPacing::Settled(S / 2));
    rs.script_lines(crate::demo::FILM_SCRIPT.lines());
    app.end_quiet = Some(5 * S);
    app.run_to(&mut rs, 60 * S);
    // A minute in, the lines up to the first carry have been typed and echoed; not done yet.
    assert!(
        app.paper.text().contains("CY\nCARRY TO (08,14)\nREADY\n"),
        "{}",
        app.paper.text()
    );
    assert_eq!(app.script_done, None);
    app.run_to(&mut rs, 200 * S);
    let paper = app.paper.text();
    assert_eq!(rs.pending_script(), 0);
    // Every collision of the film was answered (B1 once, W four times: the wall points the
    // thesis's tie rule's path meets) and the last carry ran.
    assert_eq!(paper.matches("COLLISION\n").count(), 5, "{paper}");
    assert!(
        paper.ends_with("PK\nNAME=B1\nWIDTH=0.75 IN\nREADY\nCY\nCARRY TO (03,03)\nREADY\n"),
        "{paper}"
    );
    // Done 5 s after the last character printed (the jaws were still by then), at the first
    // instruction boundary from then on.
    let last_print = rs
        .transcript()
        .printed()
        .last()
        .map(|(at, _)| at)
        .expect("printed");
    let done = app.script_done.expect("the script is done");
    assert!(
        done >= last_print + 5 * S && done < last_print + 5 * S + 20_000,
        "{done} {last_print}"
    );
    // The notice is in the panel's bottom border; the paper's last lines are on the screen.
    let b = frame(&app, &rs, 80, 24);
    assert!(
        row(&b, 23).contains("the script is done (at "),
        "{}",
        screen(&b)
    );
    let paper_rows: Vec<String> = (1..18)
        .map(|y| row(&b, y).chars().skip(35).collect::<String>())
        .collect();
    assert!(
        paper_rows.iter().any(|r| r.starts_with("CARRY TO (03,03)")),
        "{}",
        screen(&b)
    );
}

fn ctrl(c: char) -> KeyEvent {
    KeyEvent::new(KeyCode::Char(c), KeyModifiers::CONTROL)
}

/// The film's dialogue up to (not including) the line that starts with `stop`, as
/// `manip8 demo` types it.
fn film_lines_before(stop: &str) -> Vec<&'static str> {
    let lines: Vec<&str> = crate::demo::FILM_SCRIPT.lines().collect();
    let end = lines.iter().position(|l| *l == stop).expect("in the film");
    lines[..end].to_vec()
}

/// `lines` typed as the film's operator types them (`manip8 demo`'s pacing).
fn film_operator(rs: &mut RigSystem<Table>, lines: &[&str]) {
    rs.set_operator_pacing(rig::OperatorPacing::Settled(S / 2));
    rs.script_lines(lines.iter().copied());
}

#[test]
fn the_boot_screen_at_80_by_24_is_this() {
    let (mut rs, mut app) = film();
    app.run_to(&mut rs, 2 * S);
    let b = frame(&app, &rs, 80, 24);
    // The whole screen, cell by cell (colours are checked elsewhere). The PC is the planner's
    // keyboard wait at two emulated seconds, the same every run; the AC, the PC and the link
    // are the planner's own state there (the layout, not the firmware's registers, is under
    // test: which instruction of the wait loop two seconds fall on moves with the planner's code).
    let lights = rs.machine().lights();
    let (ac, pc, link) = (lights.ac, lights.pc, u8::from(lights.link));
    let expected = [
        "┌ table: truth (^B) ─────────────┐┌ teletype ──────────────────────────────────┐",
        "│15                              ││                                            │",
        "│14                              ││READY                                       │",
        "│13                      ██      ││                                            │",
        "│12                      ██      ││                                            │",
        "│11                      ██      ││                                            │",
        "│10      ▒A      ▒u      ██      ││                                            │",
        "│ 9                      ██      ││                                            │",
        "│ 8                      ██      ││                                            │",
        "│ 7                      ██      ││                                            │",
        "│ 6                      ██      ││                                            │",
        "│ 5                      ██      ││                                            │",
        "│ 4                      ██      ││                                            │",
        "│ 3                              ││                                            │",
        "│ 2 ▌  ▌                         ││                                            │",
        "│ 1                              ││                                            │",
        "│   1 2 3 4 5 6 7 8 9  11  13  15││                                            │",
        "│                    10  12  14  ││                                            │",
        "└ jaws (02,02) x150 y150 jaw100 ─┘└────────────────────────────────────────────┘",
        "┌ PDP-8/I ─────────────────────────────────────────────────── ^K help  ^Q quit ┐",
        &format!(
            "│AC {ac:04o}  L {link}  MQ 0000  PC {pc:04o}  RUN HALT ION                                  │"
        ),
        "│SR ▽▽▽ ▽▽▽ ▽▽▽ ▽▽▽ 0000  F1–F12                                               │",
        "│speed real time  t 2.000 s  host ×—  ^S STOP/CONT ^R speed ^P picture         │",
        "└──────────────────────────────────────────────────────────────────────────────┘",
    ];
    let got: Vec<String> = (0..24).map(|y| row(&b, y)).collect();
    for (y, (g, e)) in got.iter().zip(expected.iter()).enumerate() {
        assert_eq!(g, e, "row {y}\n{}", screen(&b));
    }
}

#[test]
fn at_80_by_24_the_quit_hint_and_every_help_line_fit() {
    let (mut rs, mut app) = film();
    let b = frame(&app, &rs, 80, 24);
    assert!(
        row(&b, 19).contains("^K help  ^Q quit ┐"),
        "{}",
        row(&b, 19)
    );
    // Both help pages, each line whole on its row of the screen (no line wraps or is cut).
    let mut pages = vec![draw::HELP_KEYS, draw::HELP_PLANNER];
    if app.addresses.chapter5 {
        pages.push(draw::HELP_CHAPTER5);
    }
    for page in pages {
        app.key(ctrl('k'), &mut rs);
        let b = frame(&app, &rs, 80, 24);
        let rows: Vec<String> = (0..24).map(|y| row(&b, y)).collect();
        for line in page {
            assert!(
                line.chars().count() <= 74,
                "too long for 80 columns: {line}"
            );
            assert!(
                rows.iter().any(|r| r.contains(&format!("│{line}"))),
                "{line:?} is not whole on the screen:\n{}",
                screen(&b)
            );
        }
    }
    // The planner's page has the Appendix III commands and what they prompt for.
    let planner = draw::HELP_PLANNER.join("\n");
    for command in super::refusal::COMMANDS
        .iter()
        .filter(|c| !["PC", "JF", "JE"].contains(c))
    {
        assert!(planner.contains(command), "{command} is not in the help");
    }
    for prompt in [
        "INIT STATE=(",
        "FINAL STATE=(",
        "CARRY TO (",
        "OBJECT AT (",
        "NAME=",
    ] {
        assert!(planner.contains(prompt), "{prompt}");
    }
    assert!(planner.contains("rest of the line is thrown away"));
    // Chapter V's page, when the planner has it, lists its commands and their prompts.
    let chapter5 = draw::HELP_CHAPTER5.join("\n");
    for word in super::refusal::CHAPTER5_COMMANDS.iter().chain(&[
        "NAME=",
        "CARRY TO (",
        "FINAL STATE=(",
        "B=",
        "L=",
        "X=",
        "Y=",
    ]) {
        assert!(chapter5.contains(word), "{word} is not in Chapter V's help");
    }
    app.key(ctrl('k'), &mut rs);
    assert_eq!(app.help, None, "the last Ctrl-K closes the help");
}

#[test]
fn the_grid_is_numbered_and_the_status_line_gives_the_jaws_point_and_pulses() {
    let (mut rs, mut app) = film();
    rs.script_lines(["IS", "02,02", "FS", "05,03", "GO"]);
    app.run_to(&mut rs, 30 * S);
    let b = frame(&app, &rs, 80, 24);
    // Grid point x's number ends in its column, 2x + 2; y's is right-aligned in columns 1–2
    // of its row, 16 − y.
    for x in 1u16..=15 {
        let label = x.to_string();
        let col = 2 * x + 2;
        let start = col + 1 - label.len() as u16;
        let found = [16u16, 17].iter().any(|&y| {
            (0..label.len() as u16)
                .map(|i| b[(start + i, y)].symbol())
                .collect::<String>()
                == label
        });
        assert!(found, "x = {x}\n{}", screen(&b));
    }
    for y in 1u16..=15 {
        assert_eq!(
            format!("{}{}", b[(1, 16 - y)].symbol(), b[(2, 16 - y)].symbol()),
            format!("{y:>2}"),
            "{}",
            screen(&b)
        );
    }
    // After GO the jaws are at (5,3): 450, 250 pulses (a grid point is (x − 0.5, y − 0.5) in,
    // 100 pulses an inch).
    let truth = rs.plant().truth().jaws;
    assert_eq!((truth.x_pulses, truth.y_pulses), (450, 250));
    assert!(
        row(&b, 18).contains("jaws (05,03) x450 y250 jaw100"),
        "{}",
        row(&b, 18)
    );
    // A larger screen spells the pulses out.
    let b = frame(&app, &rs, 120, 40);
    assert!(
        screen(&b).contains("jaws (05,03)  pulses x 450 y 250 jaw 100"),
        "{}",
        screen(&b)
    );
}

#[test]
fn the_belief_layer_shows_what_the_planner_believes_where_it_agrees_with_the_table() {
    let (mut rs, mut app) = film();
    // A1 where block A really is (4,10); a wall point where the extended wall really is
    // (12,8); B1 where nothing is (6,6).
    rs.script_lines(["NM", "04,10", "A1", "NM", "12,08", "W", "NM", "06,06", "B1"]);
    app.run_to(&mut rs, 40 * S);
    assert_eq!(rs.pending_script(), 0, "{}", app.paper.text());
    let magenta = ratatui::style::Color::Magenta;
    // Grid point (x, y) is cell (2x + 2, 16 − y).
    let (a1, wall, b1) = ((10u16, 6u16), (26u16, 8u16), (14u16, 10u16));
    // Without the layer the truth hides the belief where they agree.
    let b = frame(&app, &rs, 80, 24);
    assert_eq!(b[a1].symbol(), "A");
    assert_eq!(b[a1].fg, ratatui::style::Color::Green, "the table's block");
    assert_eq!(b[wall].symbol(), draw::glyph::WALL.to_string());
    assert_eq!(b[b1].fg, magenta);
    // With it (Ctrl-B), the planner's names in full and its wall points, reversed magenta,
    // over the truth.
    app.key(ctrl('b'), &mut rs);
    let b = frame(&app, &rs, 80, 24);
    assert!(row(&b, 0).contains("truth + belief"), "{}", row(&b, 0));
    let reversed = |c: (u16, u16)| {
        b[c].fg == magenta && b[c].modifier.contains(ratatui::style::Modifier::REVERSED)
    };
    assert_eq!(
        format!("{}{}", b[a1].symbol(), b[(a1.0 + 1, a1.1)].symbol()),
        "A1",
        "{}",
        screen(&b)
    );
    assert!(reversed(a1) && reversed((a1.0 + 1, a1.1)));
    assert_eq!(b[wall].symbol(), draw::glyph::BELIEF_LAYER_WALL.to_string());
    assert!(reversed(wall));
    assert_eq!(
        format!("{}{}", b[b1].symbol(), b[(b1.0 + 1, b1.1)].symbol()),
        "B1"
    );
    app.key(ctrl('b'), &mut rs);
    assert!(!app.belief_layer);
}

#[test]
fn the_title_names_a_held_block_by_the_planners_name_and_the_tables() {
    let (mut rs, mut app) = film();
    // The film to its first PK: A1 named at (4,10), picked up.
    film_operator(&mut rs, &film_lines_before("CY"));
    app.run_to(&mut rs, 60 * S);
    assert!(
        app.paper
            .text()
            .ends_with("PK\nNAME=A1\nWIDTH=0.75 IN\nREADY\n"),
        "{}",
        app.paper.text()
    );
    let b = frame(&app, &rs, 80, 24);
    assert!(
        row(&b, 0).contains("holding A1 (table: A)"),
        "{}",
        row(&b, 0)
    );
}

#[test]
fn a_refused_command_is_explained_on_the_panel() {
    let (mut rs, mut app) = film();
    // FS at the start: no IS yet.
    rs.script_lines(["FS"]);
    app.run_to(&mut rs, 5 * S);
    assert!(
        app.paper.text().ends_with("FS\n?\nREADY\n"),
        "{}",
        app.paper.text()
    );
    let why = app.notice.clone().expect("a reason");
    assert!(why.starts_with("FS refused: IS first"), "{why}");
    let b = frame(&app, &rs, 80, 24);
    assert!(
        row(&b, 23).contains("FS refused: IS first"),
        "{}",
        row(&b, 23)
    );
    // An unknown command.
    rs.script_lines(["XY"]);
    app.run_to(&mut rs, 10 * S);
    assert_eq!(
        app.notice.as_deref(),
        Some("XY is not a command (Ctrl-K lists them)")
    );
}

#[test]
fn fs_after_a_carry_is_refused_until_is_and_the_console_says_why() {
    let (mut rs, mut app) = film();
    // The film to its first carry (CY 08,14), then FS: CY set the graph up again (the
    // object is entered at its new place), so FS needs IS first.
    let mut lines = film_lines_before_nth("IS", 2);
    lines.push("FS");
    film_operator(&mut rs, &lines);
    app.run_to(&mut rs, 120 * S);
    let paper = app.paper.text();
    assert!(
        paper.contains("CARRY TO (08,14)\nREADY\nFS\n?\nREADY\n"),
        "{paper}"
    );
    let why = app.notice.clone().unwrap_or_default();
    assert!(why.starts_with("FS refused: IS first"), "{why}\n{paper}");
}

/// The film's lines before the `n`th (1-based) line `stop`.
fn film_lines_before_nth(stop: &str, n: usize) -> Vec<&'static str> {
    let lines: Vec<&str> = crate::demo::FILM_SCRIPT.lines().collect();
    let end = lines
        .iter()
        .enumerate()
        .filter(|(_, l)| **l == stop)
        .nth(n - 1)
        .map(|(i, _)| i)
        .expect("in the film");
    lines[..end].to_vec()
}

#[test]
fn contact_marks_are_never_drawn_over_walls() {
    let (mut rs, mut app) = film();
    // The whole film: four touches along the unknown wall (the thesis's tie rule takes the
    // film's route round its north end), one at B1.
    film_operator(
        &mut rs,
        &crate::demo::FILM_SCRIPT.lines().collect::<Vec<_>>(),
    );
    app.run_to(&mut rs, 200 * S);
    assert!(app.collisions.len() >= 5, "{:?}", app.collisions);
    let wall = draw::glyph::WALL.to_string();
    // At 80 × 24 an inch is two columns and a row, so a cell is never shared by a wall and
    // the carriage beside it; at other sizes cells straddle a wall's face, so these too.
    for (w, h) in [(80, 24), (100, 30), (90, 27), (120, 40), (132, 43)] {
        let cells = |b: &Buffer, glyph: &str| -> Vec<(u16, u16)> {
            (0..h)
                .flat_map(|y| (0..w * 3 / 5).map(move |x| (x, y)))
                .filter(|&p| b[p].symbol() == glyph)
                .collect()
        };
        let with_marks = frame(&app, &rs, w, h);
        assert!(
            cells(&with_marks, "X").len() >= 5,
            "{}",
            screen(&with_marks)
        );
        let collisions = std::mem::take(&mut app.collisions);
        let without = frame(&app, &rs, w, h);
        app.collisions = collisions;
        // Every wall cell drawn without the marks is drawn with them too.
        assert_eq!(
            cells(&with_marks, &wall),
            cells(&without, &wall),
            "{w} × {h}\n{}",
            screen(&with_marks)
        );
    }
}

#[test]
fn ctrl_q_quits_and_says_so() {
    let (mut rs, mut app) = film();
    assert_eq!(app.key(ctrl('q'), &mut rs), super::app::Action::Quit('Q'));
    assert_eq!(app.key(ctrl('c'), &mut rs), super::app::Action::Quit('C'));
    let said = crate::session::Outcome::Quit {
        key: 'Q',
        halted: false,
    }
    .describe();
    assert_eq!(said, "quit by ^Q at the console");
    assert!(!said.contains("^E"));
}

#[test]
fn the_title_never_calls_the_planners_b1_by_the_scenarios_name() {
    let (_, mut app) = film();
    let believes = |held: Option<&str>| super::belief::Belief {
        held: held.map(str::to_string),
        ..Default::default()
    };
    // The film's second grasp: the table's block "unknown", which the planner named B1.
    let title = draw::table_title(&app, Some("unknown"), &believes(Some("B1")));
    assert_eq!(title, " truth, holding B1 (table: unknown) ");
    // Jaws shut on a block the planner was not told of, and the planner holding nothing.
    assert_eq!(
        draw::table_title(&app, Some("unknown"), &believes(None)),
        " truth, holding table's unknown "
    );
    assert_eq!(
        draw::table_title(&app, None, &believes(None)),
        " table: truth (^B) "
    );
    app.belief_layer = true;
    assert_eq!(
        draw::table_title(&app, None, &believes(Some("B1"))),
        " truth + belief, planner holds B1 "
    );
}

#[test]
fn with_svg_passes_the_console_records_fords_passes() {
    let (mut rs, mut app) = film();
    app.ford = Some(crate::ford_frames::FordWatch::attach(rs.machine_mut()).expect("labels"));
    rs.script_lines(["IS", "02,02"]);
    app.run_to(&mut rs, 20 * S);
    assert!(
        app.paper.text().ends_with("GR AT EQ. FS?\nREADY\n"),
        "{}",
        app.paper.text()
    );
    let watch = app.ford.as_ref().expect("still watching");
    assert_eq!(watch.runs.len(), 1);
    // One recorded pass for each pass the planner counted (PASSES, 0020).
    assert_eq!(
        watch.runs[0].sweeps.len(),
        usize::from(rs.machine().read(0o20))
    );
}

/// The planner on `thesis-maze` with its walls told (as `--walls-known`), the console's Ford
/// page set up as `manip8 run` sets it up, beside `maze` when asked.
fn thesis_maze(beside: bool) -> (RigSystem<Table>, App) {
    let scenario = Scenario::builtin("thesis-maze").expect("thesis-maze");
    let mut rs = RigSystem::new(Table::new(&scenario).expect("table"), RigOptions::default());
    rs.machine_mut().load_image(crate::run_cmd::PLANNER_IMAGE);
    crate::ford_frames::tell_walls(rs.machine_mut(), &scenario).expect("walls");
    let m = rs.machine_mut();
    m.load_address(crate::run_cmd::PLANNER_START);
    m.set_switches(0);
    m.start();
    let mut app = App::new(scenario.table_size, Speed::Times(1.0));
    app.ford_view.planner = true;
    app.ford_view.label = "thesis-maze".into();
    if beside {
        app.ford_view.beside = Some(super::ford_view::Beside {
            scenario: Scenario::builtin("maze").expect("maze"),
            name: "maze".into(),
            runs: Vec::new(),
            error: None,
        });
    }
    (rs, app)
}

/// The Ford page at 80 × 24 after IS 05,09 on `thesis-maze`, stepped back to pass 4 (the
/// planner's switch to the upper-right order), cell by cell. D and the arrows are the
/// planner's (read from 2000–2777 at the PASS breakpoint): 0 at the start S, 2 a step N, E, S
/// or W of it, 3 a diagonal step, each arrow pointing back to the state its D came from; the
/// walls are the three long walls the planner was told of; the lower rows are not reached yet
/// (the lower-left sweep cannot carry D down past the wall at y = 8 in the order it runs).
const FORD_PAGE_80_BY_24: [&str; 24] = [
    "┌ Ford: thesis-maze from (05,09), planning 1 of 1 ─────────────────────────────┐",
    "│pass 4 of 6: lower-left first (k = 0 … 224)                                   │",
    "│29 states improved (reversed)   CRIT 64                                       │",
    "│tally 44 < criterion 64: switch to upper-right                                │",
    "│15    ·    ·    ·    · ↘ 46 ↘ 42 → 38 ↘ 34 → 32 ↘ 30 ↘ 28 ↘ 27 ↓ 26 ↙ 27 ↓ 28 │",
    "│14    ·    ·    ·    ·    · ↗ 43 ↘ 39 ↗ 35 ↘ 31 → 29 ↘ 27 ↘ 25 ↓ 24 ↓ 25 ↙ 26 │",
    "│13    ·    ·    ·    ·    ·    · ↗ 40 → 36 ↗ 32 → 28 → 26 → 24 ↓ 22 ↙ 23 ↙ 24 │",
    "│12 ████████████████████████████████████████████████████████████↓ 20 ↙ 21 ← 23 │",
    "│11 → 10 ↘  8 ↘  6 ↘  5 ↓  4 ↙  5 ↙  6 ←  8 ↙ 10 ← 12 ↙ 14 ← 16 ↙ 18 ← 20 ↙ 22 │",
    "│10 ↘  9 →  7 ↘  5 ↘  3 ↓  2 ↙  3 ←  5 ↙  7 ←  9 ↙ 11 ← 13 ↙ 15 ← 17 ↙ 19 ← 21 │",
    "│ 9 →  8 →  6 →  4 →  2 S  0 ←  2 ←  4 ←  6 ←  8 ← 10 ← 12 ← 14 ← 16 ← 18 ← 20 │",
    "│ 8 →  9 ↗  7 ↑  6 ████████████████████████████████████████████████████████████│",
    "│ 7 ↗ 10 ↗  9 ↑  8 ← 10 ← 12 ← 14 ← 16 ← 18 ← 20 ← 22 ← 24 ← 26 ← 28 ← 30 ← 32 │",
    "│ 6    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    · │",
    "│ 5    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    · │",
    "│ 4 ████████████████████████████████████████████████████████████   ·    ·    · │",
    "│ 3    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    · │",
    "│ 2    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    · │",
    "│ 1    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    ·    · │",
    "│      1    2    3    4    5    6    7    8    9   10   11   12   13   14   15 │",
    "│arrow: to the state D came from  █ known wall/object  · not reached  S start  │",
    "│passes: L53 L11 | L15 [L29] | U102 U0                                         │",
    "│                                                                              │",
    "└ ←→ pass  ↑↓ planning  End latest  ^P frames  ^F close ───────────────────────┘",
];

#[test]
fn the_ford_page_at_80_by_24_is_this() {
    let (mut rs, mut app) = thesis_maze(false);
    app.key(ctrl('f'), &mut rs);
    assert!(
        app.ford_view.open && app.ford.is_some(),
        "Ctrl-F attaches the watch"
    );
    rs.script_lines(["IS", "05,09"]);
    app.run_to(&mut rs, 20 * S);
    let runs = &app.ford.as_ref().expect("watching").runs;
    assert_eq!(runs.len(), 1);
    assert_eq!(runs[0].sweeps.len(), 6);
    // The latest pass first, then ← twice: pass 4.
    let b = frame(&app, &rs, 80, 24);
    assert!(row(&b, 1).contains("pass 6 of 6"), "{}", screen(&b));
    assert!(row(&b, 3).contains("equilibrium"), "{}", screen(&b));
    app.key(key(KeyCode::Left), &mut rs);
    app.key(key(KeyCode::Left), &mut rs);
    let b = frame(&app, &rs, 80, 24);
    let got: Vec<String> = (0..24).map(|y| row(&b, y)).collect();
    assert_eq!(got, FORD_PAGE_80_BY_24, "{}", screen(&b));
    // The decision line is the one the SVG frames print, from the planner's tallies.
    let run = &app.ford.as_ref().expect("watching").runs[0];
    assert!(row(&b, 3).contains(&crate::ford_frames::decision(run, 3)));
    // The states pass 4 improved are drawn reversed, and only those.
    let (before, now) = (&run.sweeps[2], &run.sweeps[3]);
    let improved = (0..225).filter(|&k| now.d[k] != before.d[k]).count();
    assert_eq!(improved, usize::from(now.changed));
    let reversed = (0..15u16)
        .flat_map(|gy| (0..15u16).map(move |gx| (gx, gy)))
        .filter(|&(gx, gy)| {
            let (x, y) = (1 + 3 + gx * 5, 4 + (14 - gy));
            b[(x, y)]
                .modifier
                .contains(ratatui::style::Modifier::REVERSED)
        })
        .count();
    assert_eq!(reversed, improved);
    // Ctrl-F again: the table and the paper are back.
    app.key(ctrl('f'), &mut rs);
    let b = frame(&app, &rs, 80, 24);
    assert!(row(&b, 0).starts_with("┌ table"), "{}", screen(&b));
}

#[test]
fn the_ford_page_follows_the_planning_under_way_and_steps_through_the_passes() {
    let (mut rs, mut app) = thesis_maze(false);
    app.run_to(&mut rs, 2 * S);
    // Before any planning: the page says so (and Ctrl-K's help lists the key).
    app.key(ctrl('f'), &mut rs);
    let b = frame(&app, &rs, 80, 24);
    assert!(
        screen(&b).contains("No planning recorded yet (since 2.000 s)."),
        "{}",
        screen(&b)
    );
    assert!(
        draw::HELP_KEYS
            .iter()
            .any(|l| l.contains("Ctrl-F      Ford's passes"))
    );
    // IS: run in small steps until two passes have ended and the planning is still under way.
    rs.script_lines(["IS", "05,09"]);
    let watch = |app: &App| {
        app.ford
            .as_ref()
            .expect("watching")
            .live()
            .map(|(r, _)| r.sweeps.len())
    };
    let mut t = 2 * S;
    while watch(&app).is_none_or(|n| n < 2) {
        t += 100_000;
        app.run_to(&mut rs, t);
        assert!(
            t < 30 * S && app.ford.as_ref().unwrap().runs.is_empty(),
            "missed it"
        );
    }
    let b = frame(&app, &rs, 80, 24);
    let text = screen(&b);
    assert!(row(&b, 0).contains("planning 1 of 1, under way"), "{text}");
    assert!(
        row(&b, 1).contains("pass 2 (under way): lower-left first"),
        "{text}"
    );
    // The planner's tally of the first pair: 53 + 11 = 64, not below CRIT: keep the order
    // (known once the third pass has begun).
    assert!(row(&b, 3).starts_with("│tally 64"), "{text}");
    // Run it out: six passes; ← and → step, ↑ and ↓ change planning, End follows again.
    app.run_to(&mut rs, 30 * S);
    assert_eq!(app.ford.as_ref().unwrap().runs.len(), 1);
    for (code, pass) in [
        (KeyCode::Left, "pass 5 of 6"),
        (KeyCode::Left, "pass 4 of 6"),
        (KeyCode::Right, "pass 5 of 6"),
        (KeyCode::Up, "pass 6 of 6"),
        (KeyCode::Left, "pass 5 of 6"),
        (KeyCode::End, "pass 6 of 6"),
    ] {
        app.key(key(code), &mut rs);
        let b = frame(&app, &rs, 80, 24);
        assert!(row(&b, 1).contains(pass), "{code:?}: {}", screen(&b));
    }
    // The arrow keys are the page's: nothing went to the teletype.
    assert!(
        app.paper.text().ends_with("READY\n"),
        "{}",
        app.paper.text()
    );
    // Taller, the compact panel stays under the page.
    let b = frame(&app, &rs, 80, 31);
    assert!(row(&b, 26).starts_with("┌ PDP-8/I"), "{}", screen(&b));
    assert!(
        row(&b, 0).starts_with("┌ Ford: thesis-maze"),
        "{}",
        screen(&b)
    );
}

#[test]
fn a_wide_ford_page_shows_the_planning_beside_it() {
    let (mut rs, mut app) = thesis_maze(true);
    app.key(ctrl('f'), &mut rs);
    rs.script_lines(["IS", "05,09"]);
    app.run_to(&mut rs, 20 * S);
    app.ford_view.update(app.ford.as_ref(), 0);
    let beside = app.ford_view.beside.as_ref().expect("beside");
    assert_eq!(beside.runs.len(), 1);
    let maze = beside.runs[0].clone();
    assert_eq!(
        maze.sweeps.len(),
        22,
        "docs/firmware.md: 22 passes on maze from (5,9)"
    );
    // 80 columns: one grid, and a line saying why.
    let b = frame(&app, &rs, 80, 24);
    assert!(
        screen(&b).contains("Tab: maze beside, in its place (both from 130 columns)"),
        "{}",
        screen(&b)
    );
    // Tab: maze in thesis-maze's place, at the same pass; Tab again: back.
    app.key(key(KeyCode::Tab), &mut rs);
    let b = frame(&app, &rs, 80, 24);
    assert!(
        row(&b, 0).starts_with("┌ Ford: maze from (05,09)"),
        "{}",
        screen(&b)
    );
    assert!(row(&b, 1).contains("pass 22 of 22"), "{}", screen(&b));
    assert!(
        screen(&b).contains("Tab: thesis-maze again"),
        "{}",
        screen(&b)
    );
    app.key(key(KeyCode::Tab), &mut rs);
    assert!(row(&frame(&app, &rs, 80, 24), 0).starts_with("┌ Ford: thesis-maze"));
    // 140 columns: both, at the same pass, each with its own tally and decision.
    app.key(key(KeyCode::End), &mut rs);
    for _ in 0..17 {
        app.key(key(KeyCode::Left), &mut rs);
    }
    let b = frame(&app, &rs, 140, 30);
    let top = row(&b, 0);
    assert!(
        top.starts_with("┌ Ford: thesis-maze from (05,09)"),
        "{}",
        screen(&b)
    );
    assert!(top.contains("┌ Ford: maze from (05,09)"), "{}", screen(&b));
    let head = row(&b, 1);
    assert!(
        head.contains("pass 5 of 6") && head.contains("pass 5 of 22"),
        "{head}"
    );
    let decision = row(&b, 3);
    let runs = &app.ford.as_ref().unwrap().runs;
    assert!(
        decision.contains(&crate::ford_frames::decision(&runs[0], 4)),
        "{decision}"
    );
    assert!(
        decision.contains(&crate::ford_frames::decision(&maze, 4)),
        "{decision}"
    );
    // The page steps through the longer of the two: past thesis-maze's sixth pass it stays
    // settled there while maze goes on.
    for _ in 0..3 {
        app.key(key(KeyCode::Right), &mut rs);
    }
    let head = row(&frame(&app, &rs, 140, 30), 1);
    assert!(
        head.contains("pass 6 of 6 (settled)") && head.contains("pass 8 of 22"),
        "{head}"
    );
}

#[test]
fn a_breakpoint_of_the_monitors_stops_the_console_for_its_prompt() {
    let (mut rs, mut app) = film();
    let at = crate::ford_frames::symbol("ALGRTM").expect("ALGRTM") + 1;
    rs.machine_mut().set_breakpoint(at);
    rs.script_lines(["IS", "02,02"]);
    app.run_to(&mut rs, 20 * S);
    assert_eq!(app.breakpoint, Some(at));
    assert_eq!(rs.machine().cpu().pc, at);
    assert!(rs.now() < 20 * S, "the run stopped there");
    // With the Ford page's watch on, its own breakpoints do not stop the console, the
    // monitor's still do.
    let (mut rs, mut app) = thesis_maze(false);
    app.key(ctrl('f'), &mut rs);
    let at = crate::monitor::Symbols::planner()
        .value("GOPL")
        .expect("GOPL");
    rs.machine_mut().set_breakpoint(at);
    rs.script_lines(["IS", "05,09", "FS", "06,09", "GO"]);
    app.run_to(&mut rs, 60 * S);
    assert_eq!(app.breakpoint, Some(at), "{}", app.paper.text());
    assert_eq!(
        app.ford.as_ref().unwrap().runs.len(),
        1,
        "IS's planning, recorded"
    );
}
