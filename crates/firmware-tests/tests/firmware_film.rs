//! The thesis's film record (Chapter VI) in one scripted operator dialogue on the `film`
//! scenario (`firmware/scripts/film.txt`): naming an object, moving the jaws, grasping the
//! named object and carrying it, a collision with an unknown object (named, remembered), an
//! extended wall found point by point by repeated collisions, then the discovered object
//! grasped and carried with the wall avoided. Checked against the table's truth; the
//! transcript is kept in `docs/film-transcript.txt`. Run with `--nocapture` for the phases.
#![allow(clippy::print_stdout)]

use firmware_tests::{Activity, Session, addr};
use pdp8::time::{MILLISECOND, Nanos, SECOND};
use rig::{OperatorPacing, TranscriptEntry};

const S: Nanos = SECOND;
const FILM: &str = include_str!("../../../firmware/scripts/film.txt");
const TRANSCRIPT: &str = include_str!("../../../docs/film-transcript.txt");

/// 16x + y of grid point (x, y).
fn xy(x: u16, y: u16) -> u16 {
    16 * x + y
}

fn name(a: char, b: char) -> u16 {
    ((a as u16 & 0o77) << 6) | (b as u16 & 0o77)
}

/// Asserts a block's centre is on grid point (x, y) (within 0.01 in) and square to the table.
fn on_point(s: &Session, block: &str, (x, y): (f64, f64)) {
    let t = s.sys.plant().truth();
    let b = t
        .blocks
        .iter()
        .find(|b| b.name == block)
        .expect("the block");
    let (bx, by) = (b.x_in, b.y_in);
    assert!(
        (bx - (x - 0.5)).abs() <= 0.01 && (by - (y - 0.5)).abs() <= 0.01,
        "{block} at ({bx}, {by}), not on ({x}, {y})"
    );
    assert!(b.angle_deg.abs() < 0.5, "{block} turned {}", b.angle_deg);
}

#[test]
fn the_film_end_to_end() {
    let mut s = Session::new("film", &[]);
    s.sys
        .set_operator_pacing(OperatorPacing::Settled(500 * MILLISECOND));
    let lines: Vec<&str> = FILM.lines().collect();
    // Everything up to the last wall point named, then the rest, so that the contacts made
    // after the wall is known can be counted.
    let last_w = lines.iter().rposition(|l| *l == "W").expect("wall names");
    let first = s.play(lines[..=last_w].iter().copied(), 1200 * S);
    assert!(first.finished, "{}", s.text());
    let contacts_after_wall = s.sys.plant().truth().contact_counts;
    let second = s.play(lines[last_w + 1..].iter().copied(), 1200 * S);
    assert!(second.finished, "{}", s.text());
    let text = s.text();
    assert_eq!(
        text, TRANSCRIPT,
        "docs/film-transcript.txt is the film's transcript"
    );

    let truth = s.sys.plant().truth();
    // The named object ends where CY put it, the discovered one where its CY put it.
    on_point(&s, "A", (8.0, 14.0));
    on_point(&s, "unknown", (3.0, 3.0));
    assert_eq!(truth.grasped, None);
    // No pulse was lost or rolled back on the whole film.
    assert_eq!(
        (
            truth.lost_pulses.x,
            truth.lost_pulses.y,
            truth.lost_pulses.jaw
        ),
        (0, 0, 0)
    );
    assert_eq!(truth.rolled_back_pulses, 0);
    // OBTABL: A1 and B1, where they are now.
    assert_eq!(s.word(addr::OBCNT), 2);
    let obtabl: Vec<u16> = (0..4).map(|k| s.word(addr::OBTABL + k)).collect();
    assert_eq!(
        obtabl,
        [name('A', '1'), xy(8, 14), name('B', '1'), xy(3, 3)]
    );
    // The unknown object was entered at its true starting point (the scenario's grid (8, 10)).
    assert!(
        text.contains("COLLISION\nOBJECT AT (08,10)\nNAME=B1\n"),
        "{text}"
    );
    // WALTBL: the points of the extended wall (grid x = 12, y = 4..13) the jaws met, each
    // once: with the thesis's tie rule the path from (10,3) to (14,14) runs north up x = 10
    // and then north-east, so it meets the wall at y = 10 and goes round its north end after
    // four collisions (with north-first ties it went north-east first and met all ten).
    let walls = s.word(addr::WALCNT);
    let mut wall: Vec<u16> = (0..walls).map(|k| s.word(addr::WALTBL + k)).collect();
    wall.sort_unstable();
    assert_eq!(wall, (10..=13).map(|y| xy(12, y)).collect::<Vec<_>>());
    // Each was found by a collision, one at a time.
    assert_eq!(text.matches("COLLISION").count(), 5);
    // Once the wall is known no later motion touches anything with the outside sensors.
    assert_eq!(truth.contact_counts, contacts_after_wall);

    // The phases, for docs/firmware.md.
    // One row per command (its coordinates, names and the names asked for after its
    // collisions belong to it), from the RETURN that ended the command to the next command.
    const COMMANDS: [&str; 7] = ["CL", "NM", "IS", "FS", "GO", "PK", "CY"];
    let typed: Vec<(Nanos, String)> = s
        .sys
        .transcript()
        .entries()
        .iter()
        .filter_map(|e| match e {
            TranscriptEntry::Typed { at, text } if COMMANDS.contains(&text.trim_end()) => {
                Some((*at, text.trim_end().to_string()))
            }
            _ => None,
        })
        .collect();
    let end = second.span.1;
    let (mut plan, mut motion) = (0, 0);
    println!("| from (s) | command | planning (s) | motion (s) | until the next command (s) |");
    for (k, (at, line)) in typed.iter().enumerate() {
        let next = typed.get(k + 1).map_or(end, |(t, _)| *t);
        let p = first.time_in(Activity::Planning, *at, next)
            + second.time_in(Activity::Planning, *at, next);
        let m = first.time_in(Activity::Motion, *at, next)
            + second.time_in(Activity::Motion, *at, next);
        plan += p;
        motion += m;
        println!(
            "| {:.3} | {line} | {:.3} | {:.3} | {:.3} |",
            *at as f64 / 1e9,
            p as f64 / 1e9,
            m as f64 / 1e9,
            (next - at) as f64 / 1e9
        );
    }
    let total = end - first.span.0;
    println!(
        "total {:.3} s: planning {:.3} s, motion {:.3} s, dialogue and the rest {:.3} s",
        total as f64 / 1e9,
        plan as f64 / 1e9,
        motion as f64 / 1e9,
        (total - plan - motion) as f64 / 1e9
    );
    assert!(plan > 0 && motion > 0 && plan + motion < total);
}
