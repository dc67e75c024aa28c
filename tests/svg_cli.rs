//! `manip8 run --svg FILE`: the picture of a run, parsed back.

use std::process::{Command, Stdio};

/// The element start tags of `text` (name, attributes), checking that every element that is
/// opened is closed in order (a small well-formedness check: no comments or CDATA are used).
fn tags(text: &str) -> Vec<(String, Vec<(String, String)>)> {
    let mut out = Vec::new();
    let mut open: Vec<String> = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find('<') {
        let j = rest[i..].find('>').expect("a tag ends") + i;
        let tag = &rest[i + 1..j];
        rest = &rest[j + 1..];
        if tag.starts_with('?') {
            continue;
        }
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(open.pop().as_deref(), Some(name.trim()), "close tag order");
            continue;
        }
        let self_closing = tag.ends_with('/');
        let tag = tag.trim_end_matches('/');
        let (name, mut attrs) = match tag.find(' ') {
            Some(k) => (&tag[..k], &tag[k..]),
            None => (tag, ""),
        };
        let mut list = Vec::new();
        loop {
            attrs = attrs.trim_start();
            let Some(eq) = attrs.find("=\"") else { break };
            let key = attrs[..eq].to_string();
            let end = attrs[eq + 2..].find('"').expect("a quoted value ends") + eq + 2;
            list.push((key, attrs[eq + 2..end].to_string()));
            attrs = &attrs[end + 1..];
        }
        assert!(attrs.trim().is_empty(), "junk in tag {tag:?}");
        if !self_closing {
            open.push(name.to_string());
        }
        out.push((name.to_string(), list));
    }
    assert!(open.is_empty(), "unclosed {open:?}");
    out
}

fn attr<'a>(tag: &'a (String, Vec<(String, String)>), key: &str) -> Option<&'a str> {
    tag.1
        .iter()
        .find(|(k, _)| k == key)
        .map(|(_, v)| v.as_str())
}

/// The planner on `film` with the Appendix III dialogue: one wall rectangle per scenario wall,
/// a dashed start and a solid end rectangle per block with its name, a trajectory that ends at
/// the jaws' final position (grid (5,3) = 4.5, 2.5 in), and the planned path from (2,2).
#[test]
fn the_picture_of_a_planner_run_has_every_wall_block_trajectory_and_path() {
    let dir = std::env::temp_dir().join(format!("manip8-svg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let script = dir.join("script.txt");
    std::fs::write(&script, "IS\n02,02\nFS\n05,03\nGO\n").unwrap();
    let svg = dir.join("run.svg");
    let report = dir.join("report.json");
    let out = Command::new(env!("CARGO_BIN_EXE_manip8"))
        .args([
            "run",
            "--script",
            script.to_str().unwrap(),
            "--limit-time",
            "120",
        ])
        .args([
            "--svg",
            svg.to_str().unwrap(),
            "--report",
            report.to_str().unwrap(),
        ])
        .stdin(Stdio::null())
        .output()
        .expect("run manip8");
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    let tags = tags(&text);
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();

    let class = |c: &str| {
        tags.iter()
            .filter(|t| attr(t, "class") == Some(c))
            .collect::<Vec<_>>()
    };
    let scenario = table::Scenario::builtin("film").unwrap();
    assert_eq!(class("wall").len(), scenario.walls.len());
    assert!(!scenario.walls.is_empty());
    let names: Vec<&str> = scenario.blocks.iter().map(|b| b.name.as_str()).collect();
    for c in ["start", "block"] {
        let shown: Vec<&str> = class(c)
            .iter()
            .map(|t| attr(t, "data-name").unwrap())
            .collect();
        assert_eq!(shown, names, "{c}");
    }
    let trajectory = class("trajectory");
    assert_eq!(trajectory.len(), 1);
    let points: Vec<(f64, f64)> = attr(trajectory[0], "points")
        .unwrap()
        .split(' ')
        .map(|p| {
            let (x, y) = p.split_once(',').unwrap();
            (x.parse().unwrap(), y.parse().unwrap())
        })
        .collect();
    // At least one sample per 10 ms while the jaws crossed 3 in at 2.5 in/s.
    assert!(points.len() > 100, "{}", points.len());
    // 40 px per inch, a 40 px margin, y up on the 15 in table.
    let (px, py) = *points.last().unwrap();
    let (x, y) = ((px - 40.0) / 40.0, 15.0 - (py - 40.0) / 40.0);
    let jaws = &r["table"]["jaws"];
    assert!(
        (x - jaws["actual_x_in"].as_f64().unwrap()).abs() < 0.005,
        "{x}"
    );
    assert!(
        (y - jaws["actual_y_in"].as_f64().unwrap()).abs() < 0.005,
        "{y}"
    );
    assert!(
        (x - 4.5).abs() < 0.005 && (y - 2.5).abs() < 0.005,
        "{x},{y}"
    );
    let paths = class("path");
    assert!(!paths.is_empty(), "no planned path in the picture");
    // The path starts at the initial state, grid (2,2) = (1.5, 1.5) in = (100, 580) px.
    assert!(
        attr(paths[0], "points")
            .unwrap()
            .starts_with("100.0,580.0 "),
        "{:?}",
        attr(paths[0], "points")
    );
}

/// The rig demonstration on `film`: its north leg ends on a touch of block A (README), so the
/// picture has a collision mark, and no planner ran, so there is no path.
#[test]
fn the_rig_demonstration_touch_is_marked_as_a_collision() {
    let dir = std::env::temp_dir().join(format!("manip8-svg-demo-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("demo.svg");
    let out = Command::new(env!("CARGO_BIN_EXE_manip8"))
        .args(["run", "--firmware", "rig-demo", "--limit-time", "60"])
        .args(["--svg", svg.to_str().unwrap()])
        .stdin(Stdio::null())
        .output()
        .expect("run manip8");
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let tags = tags(&std::fs::read_to_string(&svg).unwrap());
    let count = |c: &str| tags.iter().filter(|t| attr(t, "class") == Some(c)).count();
    assert!(count("collision") >= 1);
    assert_eq!(count("path"), 0);
    assert_eq!(count("trajectory"), 1);
}
