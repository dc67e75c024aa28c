//! `manip8 firmware --no-option`: the thesis-map build of the planner (docs/firmware.md, "The
//! option page"), its budget, tape and listing; the tape run with `manip8 run --firmware`.

use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

fn scratch(dir: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("manip8-firmware-cli-{}-{dir}", std::process::id()));
    std::fs::create_dir_all(&d).expect("scratch directory");
    d.join(name)
}

fn manip8(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_manip8"))
        .args(args)
        .stdin(Stdio::null())
        .output()
        .expect("run manip8")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).replace('\r', "")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn the_budget_with_and_without_the_option() {
    let with = manip8(&["firmware", "--budget"]);
    assert_eq!(with.status.code(), Some(0), "{}", stderr(&with));
    let with = stdout(&with);
    assert!(with.contains("| 36 | 7400–7577 |"), "{with}");
    assert!(
        with.contains("words of the option of ours on 7400–7577"),
        "{with}"
    );
    let without = manip8(&["firmware", "--budget", "--no-option"]);
    assert_eq!(without.status.code(), Some(0), "{}", stderr(&without));
    let without = stdout(&without);
    assert!(
        !without.contains("| 36 |") && !without.contains("option"),
        "{without}"
    );
    assert!(without.contains(", 0 outside;"), "{without}");
    // The program proper: at most 2000 words, the thesis's budget.
    let program: usize = without
        .split("outside; ")
        .nth(1)
        .and_then(|t| t.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .expect("the program's words");
    assert!(program <= 2000, "{without}");
}

/// The thesis-map build's tape, run on the film's table: PK grasps A1 and types no width (the
/// option's TYPWID); the built-in planner's tape types it.
#[test]
fn the_thesis_map_tape_runs_the_dialogue_without_the_options_width() {
    let script = scratch("pk", "script.txt");
    std::fs::write(&script, "NM\n04,10\nA1\nIS\n02,02\nPK\nA1\n").expect("script");
    let mut texts = Vec::new();
    for (name, extra) in [("thesis", Some("--no-option")), ("built-in", None)] {
        let bin = scratch("pk", &format!("{name}.bin"));
        let list = scratch("pk", &format!("{name}.lst"));
        let mut args = vec![
            "firmware",
            "--bin",
            bin.to_str().expect("path"),
            "--list",
            list.to_str().expect("path"),
        ];
        args.extend(extra);
        let out = manip8(&args);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        let listing = std::fs::read_to_string(&list).expect("listing");
        // The option's page symbol in the listing's symbol table (a line `OPTPG  7400`).
        let defined = listing.lines().any(|l| {
            let cells: Vec<&str> = l.split_whitespace().collect();
            cells.len() == 2 && cells[0] == "OPTPG"
        });
        assert_eq!(defined, extra.is_none(), "{name}");
        let run = manip8(&[
            "run",
            "--firmware",
            bin.to_str().expect("path"),
            "--start",
            "5000",
            "--script",
            script.to_str().expect("path"),
            "--limit-time",
            "300",
        ]);
        assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
        texts.push(stdout(&run));
    }
    let (thesis, built_in) = (&texts[0], &texts[1]);
    assert!(thesis.contains("PK\nNAME=A1\nREADY\n"), "{thesis}");
    assert!(!thesis.contains("WIDTH="), "{thesis}");
    assert!(
        built_in.contains("PK\nNAME=A1\nWIDTH=0.75 IN\nREADY\n"),
        "{built_in}"
    );
}
