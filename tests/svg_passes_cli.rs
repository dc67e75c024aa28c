//! `manip8 run --svg-passes DIR` end to end (docs/firmware.md, "Ford made visible"): the frames
//! of an IS on `thesis-maze` with `maze` beside it, and its bad input.

use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("manip8-svg-passes-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

fn manip8_run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_manip8"))
        .arg("run")
        .args(args)
        .args(["--limit-time", "60", "--no-tui"])
        .stdin(Stdio::null())
        .output()
        .expect("run manip8")
}

#[test]
fn an_is_on_thesis_maze_beside_maze_gives_a_frame_a_pass() {
    let dir = scratch("frames");
    let script = dir.join("is.txt");
    std::fs::write(&script, "IS\n05,10\n").expect("script");
    let frames = dir.join("frames");
    let out = manip8_run(&[
        "--scenario",
        "thesis-maze",
        "--walls-known",
        "--script",
        script.to_str().unwrap(),
        "--svg-passes",
        frames.to_str().unwrap(),
        "--svg-passes-beside",
        "maze",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    let text = String::from_utf8_lossy(&out.stdout).replace('\r', "");
    assert!(text.contains("GR AT EQ. FS?\nREADY\n"), "{text}");
    let mut names: Vec<String> = std::fs::read_dir(&frames)
        .expect("the frames")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    // As many frames as the longer planning has passes; the note on standard error agrees.
    let n = names.len();
    assert!(n >= 6, "{names:?}");
    assert_eq!(names[0], "ford-01-pass-01.svg");
    assert_eq!(names[n - 1], format!("ford-01-pass-{n:02}.svg"));
    assert!(
        err.contains(&format!("{n} frames of 1 planning written")),
        "{err}"
    );
    let first = std::fs::read_to_string(frames.join(&names[0])).unwrap();
    assert!(first.contains("thesis-maze: Ford from (5,10)"));
    assert!(first.contains("maze: Ford from (5,10)"));
    assert!(first.contains("pass 1 of "));
    assert!(first.contains("lower-left first"));
    // The last frame: both plannings at equilibrium.
    let last = std::fs::read_to_string(frames.join(&names[n - 1])).unwrap();
    assert_eq!(last.matches("no state improved: equilibrium").count(), 2);
}

#[test]
fn bad_input_to_the_frames_is_refused_plainly() {
    let dir = scratch("bad");
    let frames = dir.join("frames");
    // Not the built-in planner.
    let out = manip8_run(&[
        "--firmware",
        "rig-demo",
        "--svg-passes",
        frames.to_str().unwrap(),
    ]);
    assert_ne!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stderr).contains("built-in planner only"));
    // An unknown scenario beside.
    let out = manip8_run(&[
        "--svg-passes",
        frames.to_str().unwrap(),
        "--svg-passes-beside",
        "kitchen",
    ]);
    assert_ne!(out.status.code(), Some(0));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("kitchen") && err.contains("thesis-maze"),
        "{err}"
    );
    // --svg-passes-beside alone.
    let out = manip8_run(&["--svg-passes-beside", "maze"]);
    assert_eq!(out.status.code(), Some(2), "clap's usage error");
    // A file where the directory should be, and a directory that cannot be made: refused
    // before the run (with --limit-time 60 a run would take its minute of emulated time and
    // print the planner's READY first).
    let file = dir.join("a-file");
    std::fs::write(&file, "x").expect("a file");
    for (target, needle) in [
        (file.clone(), "this is a file, not a directory"),
        (file.join("below"), "cannot create the directory"),
    ] {
        let out = manip8_run(&["--svg-passes", target.to_str().unwrap()]);
        assert_ne!(out.status.code(), Some(0));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{target:?}: {err}");
        assert!(
            !String::from_utf8_lossy(&out.stdout).contains("READY"),
            "refused before the run"
        );
    }
}
