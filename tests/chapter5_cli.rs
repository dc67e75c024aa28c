//! Chapter V in the built-in planner (docs/chapter5.md): `manip8 run` on the `figure13`
//! scenario with `firmware/scripts/figure13-dw.txt` (the walls preloaded, the blocks named, IS,
//! then DW) types the blocked doorway's answer and executes it; the report's truth has
//! every block where the plan puts it and the jaws on L0.

use std::process::{Command, Stdio};

const SCRIPT: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/firmware/scripts/figure13-dw.txt"
);

#[test]
#[ignore = "Chapter V is not in the built-in planner until issue 11 frees 5200-7377 (docs/chapter5.md)"]
fn dw_on_figure13_from_the_command_line_is_planned_and_executed() {
    let dir = std::env::temp_dir().join(format!("manip8-chapter5-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let report = dir.join("report.json");
    let out = Command::new(env!("CARGO_BIN_EXE_manip8"))
        .args(["run", "--scenario", "figure13", "--walls-known", "--no-tui"])
        .args([
            "--script",
            SCRIPT,
            "--end-quiet",
            "60",
            "--limit-time",
            "600",
        ])
        .arg("--report")
        .arg(&report)
        .stdin(Stdio::null())
        .output()
        .expect("run manip8");
    // The teletype's paper, its CR LF as LF.
    let paper = String::from_utf8_lossy(&out.stdout).replace("\r\n", "\n");
    assert!(
        paper.contains(
            "DW\nNAME=A1\nCARRY TO (11,13)\nFINAL STATE=(13,12)\nB=B1 B2\nL=12,04 03,13 10,04\n\
             PUT B2 IN L2\nPUT B1 IN L3\nPUT A1 IN X\nCOST=113\n22 PICK-PUT CALCULATIONS\n"
        ),
        "{paper}"
    );
    assert!(
        !paper.contains("COLLISION") && !paper.contains("NO PATH"),
        "{paper}"
    );
    assert!(
        paper.ends_with(
            "22 PICK-PUT CALCULATIONS\nWIDTH=0.75 IN\nWIDTH=0.75 IN\nWIDTH=0.75 IN\nREADY\n"
        ),
        "{paper}"
    );
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).expect("the report")).expect("JSON");
    let t = &r["table"];
    // B2 to L2 (3,13), B1 to L3 (10,4), A to X (11,13): a block's centre is 0.5 in short of its
    // grid point's coordinates.
    for (name, (x, y)) in [
        ("B1", (10.0, 4.0)),
        ("B2", (3.0, 13.0)),
        ("A", (11.0, 13.0)),
    ] {
        let b = t["blocks"]
            .as_array()
            .expect("blocks")
            .iter()
            .find(|b| b["name"] == name)
            .expect("the block");
        let (bx, by) = (b["x_in"].as_f64().unwrap(), b["y_in"].as_f64().unwrap());
        assert!(
            (bx - (x - 0.5)).abs() <= 0.015 && (by - (y - 0.5)).abs() <= 0.015,
            "{name} at ({bx}, {by})"
        );
    }
    // The jaws on L0 (13,12), nothing held, no pulse lost, no contact.
    assert_eq!(t["jaws"]["x_pulses"], 1250);
    assert_eq!(t["jaws"]["y_pulses"], 1150);
    assert!(t["grasped"].is_null());
    assert_eq!(t["lost_pulses"]["x"], 0);
    assert_eq!(t["lost_pulses"]["y"], 0);
    assert_eq!(t["contacts"], 0);
    let _ = std::fs::remove_dir_all(&dir);
}
