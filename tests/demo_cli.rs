//! `manip8 demo` end to end: the film (the planner playing firmware/scripts/film.txt on the
//! `film` table) with standard output piped, and the echo demonstration (`--echo`).

use std::io::Write;
use std::process::{Command, Output, Stdio};

const FILM_SCRIPT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/firmware/scripts/film.txt");

/// Runs `manip8 ARGS` with `input` on standard input and both outputs captured (so standard
/// output is not a terminal: the bare teletype, never the console).
fn manip8(args: &[&str], input: &[u8]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_manip8"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn manip8");
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(input)
        .expect("write standard input");
    child.wait_with_output().expect("manip8 ends")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The last line of standard error (the stop line).
fn stop_line(o: &Output) -> String {
    stderr(o).lines().last().unwrap_or_default().to_string()
}

/// `manip8 demo --fast` prints exactly the teletype text of `manip8 run --scenario film
/// --script firmware/scripts/film.txt`, to the end of the last carry, and stops the same way at
/// the same emulated moment; exit 0.
#[test]
fn the_demo_prints_the_films_transcript_as_manip8_run_does() {
    let demo = manip8(&["demo", "--fast"], b"");
    assert_eq!(demo.status.code(), Some(0), "{}", stderr(&demo));
    let run = manip8(
        &[
            "run",
            "--scenario",
            "film",
            "--script",
            FILM_SCRIPT,
            "--limit-time",
            "400",
        ],
        b"",
    );
    assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
    let text = String::from_utf8_lossy(&demo.stdout).replace('\r', "");
    // The whole film: A named and carried, B1 met and named, the unknown wall felt four times
    // (the points the thesis's tie rule's path meets, docs/firmware.md), B1 carried to (3, 3).
    assert!(
        text.starts_with("\nREADY\nCL\nJAWS SHUT\nREADY\nNM\n"),
        "{text}"
    );
    assert_eq!(text.matches("NAME=W\n").count(), 4, "{text}");
    assert!(text.ends_with("CY\nCARRY TO (03,03)\nREADY\n"), "{text}");
    assert_eq!(
        String::from_utf8_lossy(&demo.stdout),
        String::from_utf8_lossy(&run.stdout)
    );
    assert_eq!(stop_line(&demo), stop_line(&run));
    assert!(
        stop_line(&demo).starts_with("stopped: the program wants input and the script is used up"),
        "{}",
        stderr(&demo)
    );
    // The demo says what it is showing first.
    assert!(
        stderr(&demo).starts_with("manip8 demo: Whitney's planner on the film table"),
        "{}",
        stderr(&demo)
    );
}

/// `manip8 demo --doorway --fast` is `manip8 run --scenario figure13 --walls-known --script
/// firmware/scripts/figure13-dw.txt --end-quiet 60`: DW's answer typed (docs/chapter5.md),
/// then executed (three grasps), READY at the end, the same text and the same stop.
#[test]
fn the_doorway_demo_is_dw_on_figure13() {
    let demo = manip8(&["demo", "--doorway", "--fast"], b"");
    assert_eq!(demo.status.code(), Some(0), "{}", stderr(&demo));
    let script = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/firmware/scripts/figure13-dw.txt"
    );
    let run = manip8(
        &[
            "run",
            "--scenario",
            "figure13",
            "--walls-known",
            "--script",
            script,
            "--end-quiet",
            "60",
            "--limit-time",
            "600",
        ],
        b"",
    );
    assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
    let text = String::from_utf8_lossy(&demo.stdout).replace('\r', "");
    assert!(
        text.contains("PUT B2 IN L2\nPUT B1 IN L3\nPUT A1 IN X\nCOST=113\n"),
        "{text}"
    );
    assert!(
        text.ends_with("WIDTH=0.75 IN\nWIDTH=0.75 IN\nWIDTH=0.75 IN\nREADY\n"),
        "{text}"
    );
    assert_eq!(demo.stdout, run.stdout);
    assert_eq!(stop_line(&demo), stop_line(&run));
    assert!(
        stderr(&demo).starts_with("manip8 demo: Whitney's planner with Chapter V"),
        "{}",
        stderr(&demo)
    );
}

/// `--doorway` needs Chapter V in the built-in planner (`manip8 firmware --budget` lists its
/// pages then): without it, bad input (exit 2) saying so, no run.
#[test]
fn the_doorway_demo_needs_chapter5_in_the_planner() {
    let budget = manip8(&["firmware", "--budget"], b"");
    let built_in = String::from_utf8_lossy(&budget.stdout).contains("(Chapter V)");
    let demo = manip8(&["demo", "--doorway", "--fast", "--no-tui"], b"");
    if built_in {
        assert_eq!(demo.status.code(), Some(0), "{}", stderr(&demo));
    } else {
        assert_eq!(demo.status.code(), Some(2), "{}", stderr(&demo));
        assert!(stderr(&demo).contains("no Chapter V"), "{}", stderr(&demo));
        assert!(demo.stdout.is_empty());
    }
}

/// Pacing to the wall clock changes only when the host looks in, never what the machine does:
/// at a million times real time (10 ms slices instead of 1 s ones) the same text, the same end.
#[test]
fn a_paced_demo_is_the_same_film() {
    let fast = manip8(&["demo", "--fast"], b"");
    let paced = manip8(&["demo", "--speed", "1000000"], b"");
    assert_eq!(paced.status.code(), Some(0), "{}", stderr(&paced));
    assert_eq!(fast.stdout, paced.stdout);
    assert_eq!(stop_line(&fast), stop_line(&paced));
    assert!(
        stderr(&paced).contains("at 1000000× real time"),
        "{}",
        stderr(&paced)
    );
}

/// `--echo` is the console-teletype demonstration: the banner, then the piped line echoed
/// (RETURN, then the program's LINE FEED), ending when the line is used up.
#[test]
fn echo_is_the_teletype_demonstration() {
    let out = manip8(&["demo", "--echo"], b"HELLO\n");
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(
        String::from_utf8_lossy(&out.stdout),
        "\r\nMANIP8 - A PDP-8/I, 4K OF CORE, 1.5 US CYCLE, ASR-33 CONSOLE.\r\n\
         TYPE TO IT: IT ECHOES WHAT IT READS.\r\nHELLO\r\n"
    );
    assert!(
        stop_line(&out).starts_with("stopped: the program wants input and the script is used up"),
        "{}",
        stderr(&out)
    );
}

/// Contradictory or bad speeds are bad input (exit 2), not a run.
#[test]
fn bad_demo_options_are_bad_input() {
    for args in [
        &["demo", "--fast", "--realtime"][..],
        &["demo", "--speed", "0"],
        &["demo", "--speed", "2", "--fast"],
        &["demo", "--echo", "--speed", "3"],
    ] {
        let out = manip8(args, b"");
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(out.stdout.is_empty(), "{args:?}");
    }
}
