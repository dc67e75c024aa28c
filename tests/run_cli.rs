//! `manip8 run` end to end: the binary, real files, exact emulated times, the table's truth.
//!
//! Every run has a `--limit-time`, so a wrong program cannot hang the suite.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

const PROGRAMS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/programs");

/// A scratch directory for this test binary's files (one per test, so tests run in parallel).
fn scratch(test: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("manip8-run-cli-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir.join(name)
}

fn program(name: &str) -> String {
    format!("{PROGRAMS}/{name}")
}

/// Runs `manip8 run ARGS` with no standard input.
fn manip8_run(args: &[&str]) -> Output {
    assert!(
        args.contains(&"--limit-time"),
        "every run in this file needs a --limit-time"
    );
    Command::new(env!("CARGO_BIN_EXE_manip8"))
        .arg("run")
        .args(args)
        .stdin(Stdio::null())
        .output()
        .expect("run manip8")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&read(path)).expect("the report is JSON")
}

/// Asserts a bad-input failure: exit status 2, no panic, and a message containing each of
/// `needles`.
fn assert_bad_input(out: &Output, needles: &[&str]) {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    for needle in needles {
        assert!(err.contains(needle), "{needle:?} not in:\n{err}");
    }
}

/// `tests/programs/twenty.pa` on the film scenario (jaws at grid (2, 2) = 150, 150 pulses,
/// opening 1.0 inch = 100 pulses, nothing within reach), worked out from the 8/I table (OPR
/// 1.5 µs, TAD 3.0 µs, IOT 4.25 µs with its pulses 1.5 µs after its start) and docs/rig.md:
///
/// - CLA CLL, TAD, MRLD, CLA, TAD end at 13.25 µs; PCLI's pulses at 14.75 µs put tick k at
///   14.75 + 5000·k µs. TAD CHARA ends at 20.5; TLS starts there, its pulse at 22.0 µs starts
///   "A", which is printed at 22.0 + 100 000 = 100 022.0 µs.
/// - The TSF/JMP loop (5.75 µs a turn) starts at 24.75 µs. TSF k starts at 24.75 + 5.75·k;
///   the first at or after 100 022.0 is k = ⌈99 997.25 / 5.75⌉ = 17 391, at 100 023.0 µs (turn
///   17 390 started at 100 017.25, before the flag). It skips and ends at 100 027.25.
/// - MRCL's pulse at 100 028.75 µs: the ticks before it are k = 1..=20 (tick 20 at
///   100 014.75, tick 21 at 105 014.75), so every motor got exactly 20 pulses: x 170, y 170,
///   opening 80 pulses; nothing stalls.
/// - MRCL, CLA, PCLI, TAD CHARB end at 100 040.25; TLS's pulse at 100 041.75 µs: "B" printed
///   at 200 041.75 µs. The loop starts at 100 044.5; TSF k = ⌈99 997.25 / 5.75⌉ = 17 391 starts
///   at 200 042.75 and skips; HLT runs from 200 047.0 to 200 048.5 µs.
/// - Instructions: 8 + (17 392 TSF + 17 391 JMP) + 5 + (17 392 + 17 391) + HLT = 69 580.
#[test]
fn twenty_pulses_on_the_film_table_exact_report_and_transcript() {
    let report = scratch("twenty", "report.json");
    let transcript = scratch("twenty", "transcript.jsonl");
    let out = manip8_run(&[
        "--scenario",
        "film",
        "--firmware",
        &program("twenty.pa"),
        "--limit-time",
        "10",
        "--report",
        report.to_str().unwrap(),
        "--transcript",
        transcript.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(String::from_utf8_lossy(&out.stdout), "AB");
    assert_eq!(
        stderr(&out).trim(),
        "halted at PC=0222 AC=0302 L=0 MQ=0000 after 69580 instructions, 0.200048500 s emulated"
    );
    assert_eq!(
        read(&transcript),
        "{\"t_ns\":100022000,\"dir\":\"printed\",\"code\":193,\"char\":\"A\"}\n\
         {\"t_ns\":200041750,\"dir\":\"printed\",\"code\":194,\"char\":\"B\"}\n"
    );
    let r = json(&report);
    assert_eq!(r["scenario"], "film");
    assert_eq!(r["stop"], "halted");
    assert_eq!(r["emulated_ns"], 200_048_500u64);
    assert_eq!(r["instructions"], 69_580);
    assert_eq!(r["cpu"]["pc"], "0222");
    assert_eq!(r["rig"]["ticks"], 20);
    for motor in ["x", "y", "jaw"] {
        assert_eq!(r["rig"][motor]["issued"], 20, "{motor}");
        assert_eq!(r["rig"][motor]["lost"], 0, "{motor}");
    }
    let jaws = &r["table"]["jaws"];
    assert_eq!(jaws["x_pulses"], 170);
    assert_eq!(jaws["y_pulses"], 170);
    assert_eq!(jaws["opening_pulses"], 80);
    // 100 ms after the last pulse the carriage has long caught up (4 ms a pulse).
    assert_eq!(jaws["actual_x_in"], jaws["x_in"]);
    assert_eq!(jaws["actual_y_in"], jaws["y_in"]);
    // The film's blocks, untouched where the scenario puts them: A at grid (4, 10), the
    // unknown object at (8, 10), i.e. (i - 0.5, j - 0.5) inches.
    let blocks = r["table"]["blocks"].as_array().expect("blocks");
    let poses: Vec<(&str, f64, f64)> = blocks
        .iter()
        .map(|b| {
            (
                b["name"].as_str().unwrap(),
                b["x_in"].as_f64().unwrap(),
                b["y_in"].as_f64().unwrap(),
            )
        })
        .collect();
    assert_eq!(poses, vec![("A", 3.5, 9.5), ("unknown", 7.5, 9.5)]);
    assert_eq!(r["table"]["lost_pulses"]["x"], 0);
    assert_eq!(r["rig"]["contacts"], "0000");
}

/// The report's top-level keys come in the documented order.
#[test]
fn the_report_fields_have_a_stable_order() {
    let report = scratch("order", "report.json");
    let out = manip8_run(&[
        "--firmware",
        &program("twenty.pa"),
        "--limit-time",
        "1",
        "--report",
        report.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = read(&report);
    let keys = [
        "\"scenario\"",
        "\"firmware\"",
        "\"stop\"",
        "\"emulated_ns\"",
        "\"instructions\"",
        "\"cpu\"",
        "\"rig\"",
        "\"table\"",
    ];
    let at: Vec<usize> = keys
        .iter()
        .map(|k| text.find(k).unwrap_or_else(|| panic!("{k} missing")))
        .collect();
    assert!(at.windows(2).all(|w| w[0] < w[1]), "{text}");
}

/// A scripted dialogue (tests/programs/dialog.pa: "?" prompt, a digit steps x east 8 pulses a
/// unit) ends when the script is used up: exit 0, x moved (2 + 3) × 8 = 40 pulses, each typed
/// line in the transcript with RETURN.
#[test]
fn a_script_is_typed_line_by_line_and_ends_the_run() {
    let script = scratch("script", "lines.txt");
    std::fs::write(&script, "2\n3\n").expect("script");
    let report = scratch("script", "report.json");
    let transcript = scratch("script", "transcript.jsonl");
    let out = manip8_run(&[
        "--firmware",
        &program("dialog.pa"),
        "--script",
        script.to_str().unwrap(),
        "--limit-time",
        "60",
        "--report",
        report.to_str().unwrap(),
        "--transcript",
        transcript.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(
        String::from_utf8_lossy(&out.stdout),
        "?2\r\nOK\r\n?3\r\nOK\r\n?"
    );
    assert!(
        stderr(&out).starts_with("\nstopped: the program wants input and the script is used up"),
        "{}",
        stderr(&out)
    );
    let r = json(&report);
    assert_eq!(r["stop"], "script done");
    assert_eq!(r["table"]["jaws"]["x_pulses"], 190);
    assert_eq!(r["rig"]["x"]["issued"], 40);
    let typed: Vec<String> = read(&transcript)
        .lines()
        .filter(|l| l.contains("\"typed\""))
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).expect("JSON line");
            v["char"].as_str().unwrap().to_string()
        })
        .collect();
    assert_eq!(typed, ["2", "\r", "3", "\r"]);
    // The run ends once the program has wanted input with the teletype quiet (and the jaws
    // still: the moves end before "OK") for --end-quiet's default 5 s after the last "?",
    // at the first instruction boundary from then on (the KSF loop's turn is 5.75 µs).
    let end = r["emulated_ns"].as_u64().unwrap();
    let quiet_from = last_printed_ns(&transcript) + 5_000_000_000;
    assert!(end >= quiet_from && end < quiet_from + 6_000, "{end}");
}

/// The emulated time of the last printed character in a `--transcript` file.
fn last_printed_ns(transcript: &Path) -> u64 {
    read(transcript)
        .lines()
        .rfind(|l| l.contains("\"printed\""))
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).expect("JSON line");
            v["t_ns"].as_u64().expect("t_ns")
        })
        .expect("something was printed")
}

/// The thesis's film, scripted: firmware/scripts/film.txt.
const FILM_SCRIPT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/firmware/scripts/film.txt");

/// The blocks' names and centres (inches) in a report.
fn block_poses(r: &serde_json::Value) -> Vec<(String, f64, f64)> {
    r["table"]["blocks"]
        .as_array()
        .expect("blocks")
        .iter()
        .map(|b| {
            (
                b["name"].as_str().unwrap().to_string(),
                b["x_in"].as_f64().unwrap(),
                b["y_in"].as_f64().unwrap(),
            )
        })
        .collect()
}

/// The film's last line ("03,03" of CY) starts a carry that plans silently for a while before
/// it moves; the run goes on until the planner has carried B1 to (3, 3), released it and
/// typed READY, and ends 5 s (--end-quiet) after that READY.
#[test]
fn the_film_script_runs_to_the_end_of_its_last_carry() {
    let report = scratch("film", "report.json");
    let transcript = scratch("film", "transcript.jsonl");
    let out = manip8_run(&[
        "--scenario",
        "film",
        "--script",
        FILM_SCRIPT,
        "--limit-time",
        "400",
        "--report",
        report.to_str().unwrap(),
        "--transcript",
        transcript.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout).replace('\r', "");
    assert!(
        text.ends_with("READY\nPK\nNAME=B1\nWIDTH=0.75 IN\nREADY\nCY\nCARRY TO (03,03)\nREADY\n"),
        "{text}"
    );
    let r = json(&report);
    assert_eq!(r["stop"], "script done");
    // Grid point (i, j) is at (i - 0.5, j - 0.5) inches: A (which the operator named A1) was
    // carried to (8, 14), the unknown block (named B1 after the collision) to (3, 3).
    assert_eq!(
        block_poses(&r),
        vec![
            ("A".to_string(), 7.5, 13.5),
            ("unknown".to_string(), 2.5, 2.5)
        ]
    );
    assert!(r["table"]["grasped"].is_null(), "{}", r["table"]);
    for motor in ["x", "y", "jaw"] {
        assert_eq!(r["table"]["lost_pulses"][motor], 0, "{motor}");
        assert_eq!(r["rig"][motor]["lost"], 0, "{motor}");
    }
    // The end: 5 s of quiet after the last READY (the jaws were still by then), at the first
    // instruction boundary from then on.
    let end = r["emulated_ns"].as_u64().unwrap();
    let quiet_from = last_printed_ns(&transcript) + 5_000_000_000;
    assert!(end >= quiet_from && end < quiet_from + 20_000, "{end}");
}

/// `--end-quiet 0` ends the run as soon as the operator would type a line and has none (the
/// Settled pacing's half second of quiet). In the film that is half a second after its last
/// READY: the last carry's planning (0.69 s since the thesis's tie rule left four wall points
/// known instead of ten) ends before that half second after the carry's
/// prompt, so the jaws are moving by then (before issue 17 the run ended while it planned).
#[test]
fn end_quiet_zero_stops_when_the_operator_would_type() {
    let report = scratch("film-0", "report.json");
    let transcript = scratch("film-0", "transcript.jsonl");
    let out = manip8_run(&[
        "--script",
        FILM_SCRIPT,
        "--end-quiet",
        "0",
        "--limit-time",
        "400",
        "--report",
        report.to_str().unwrap(),
        "--transcript",
        transcript.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout).replace('\r', "");
    assert!(text.ends_with("CY\nCARRY TO (03,03)\nREADY\n"), "{text}");
    let r = json(&report);
    assert_eq!(r["stop"], "script done");
    assert!(r["table"]["grasped"].is_null(), "{}", r["table"]);
    // Half a second of quiet after the last character, not --end-quiet's default 5 s.
    let end = r["emulated_ns"].as_u64().unwrap();
    let quiet_from = last_printed_ns(&transcript) + 500_000_000;
    assert!(end >= quiet_from && end < quiet_from + 20_000, "{end}");
}

/// Standard input that is not a terminal is the operator's lines, like --script.
#[test]
fn piped_standard_input_is_the_script() {
    let report = scratch("stdin", "report.json");
    let mut child = Command::new(env!("CARGO_BIN_EXE_manip8"))
        .args([
            "run",
            "--firmware",
            &program("dialog.pa"),
            "--limit-time",
            "60",
            "--report",
            report.to_str().unwrap(),
        ])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn manip8");
    std::io::Write::write_all(&mut child.stdin.take().expect("stdin"), b"4\n").expect("write");
    let out = child.wait_with_output().expect("manip8 ends");
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(json(&report)["table"]["jaws"]["x_pulses"], 150 + 32);
}

/// Same inputs, same bytes: the built-in demonstration (the jaws touch block A on the film
/// table, rapier in the loop) and a scripted dialogue, each run twice.
#[test]
fn two_runs_write_byte_identical_reports_and_transcripts() {
    let script = scratch("determinism", "lines.txt");
    std::fs::write(&script, "5\n1\n").expect("script");
    let runs: [&[&str]; 2] = [
        &["--scenario", "film"],
        &[
            "--scenario",
            "maze",
            "--firmware",
            &program("dialog.pa"),
            "--script",
            script.to_str().unwrap(),
        ],
    ];
    for (i, extra) in runs.iter().enumerate() {
        let mut files = Vec::new();
        for attempt in 0..2 {
            let report = scratch("determinism", &format!("report-{i}-{attempt}.json"));
            let transcript = scratch("determinism", &format!("transcript-{i}-{attempt}.jsonl"));
            let mut args: Vec<&str> = extra.to_vec();
            args.extend([
                "--limit-time",
                "60",
                "--report",
                report.to_str().unwrap(),
                "--transcript",
                transcript.to_str().unwrap(),
            ]);
            let out = manip8_run(&args);
            assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
            files.push((read(&report), read(&transcript), out.stdout));
        }
        assert!(!files[0].1.is_empty());
        assert_eq!(files[0], files[1], "run {i} differs");
    }
}

/// The built-in demonstration on the film table: the north leg ends on a touch of the east
/// finger's north-end sensor (0400) against block A.
#[test]
fn the_builtin_demonstration_touches_block_a() {
    let report = scratch("demo", "report.json");
    let out = manip8_run(&[
        "--firmware",
        "rig-demo",
        "--limit-time",
        "60",
        "--report",
        report.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("\r\nNT 0400 00\r\n"), "{text}");
    let r = json(&report);
    assert_eq!(r["firmware"], "built-in rig demonstration");
    // Sensor 8 (east finger, north end) closed once.
    assert_eq!(r["table"]["contact_counts"][8], 1);
}

/// The default program is the planner: it boots at 5000 and types READY; a script of the
/// Appendix III dialogue moves the jaws to the final state.
#[test]
fn the_default_firmware_is_the_planner_and_the_dialogue_moves_the_jaws() {
    let script = scratch("planner", "script.txt");
    // The film table's jaws start at grid point (2,2); nothing stands between there and (5,3).
    std::fs::write(&script, "IS\n02,02\nFS\n05,03\nGO\n").unwrap();
    let report = scratch("planner", "report.json");
    let out = manip8_run(&[
        "--script",
        script.to_str().unwrap(),
        "--limit-time",
        "120",
        "--report",
        report.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout).replace('\r', "");
    assert!(
        text.contains("INIT STATE=(02,02)\nGR AT EQ. FS?\nREADY\n"),
        "{text}"
    );
    assert!(
        text.contains("FINAL STATE=(05,03)\nREADY\nGO\nREADY\n"),
        "{text}"
    );
    let r = json(&report);
    assert_eq!(r["firmware"], "built-in planner");
    // Grid point (i, j) is at (100 i - 50, 100 j - 50) pulses.
    assert_eq!(r["table"]["jaws"]["x_pulses"], 450);
    assert_eq!(r["table"]["jaws"]["y_pulses"], 250);
    assert_eq!(r["rig"]["x"]["lost"], 0);
}

/// With the Touch switch off nothing sets the contact flag, so the north leg runs its full
/// 800 pulses (pushing block A) instead of stopping on the touch.
#[test]
fn touch_off_lets_the_jaws_push_on() {
    let report = scratch("touch", "report.json");
    let out = manip8_run(&[
        "--firmware",
        "rig-demo",
        "--touch",
        "off",
        "--limit-time",
        "60",
        "--report",
        report.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("\r\nN "), "{text}");
    let r = json(&report);
    assert_eq!(r["rig"]["contact_flag"], false);
    // East 100, north 800, south 100, west 100 from (150, 150).
    assert_eq!(r["table"]["jaws"]["x_pulses"], 150);
    assert_eq!(r["table"]["jaws"]["y_pulses"], 150 + 800 - 100);
}

#[test]
fn a_time_limit_stops_the_run_with_status_3() {
    // Forever: JMP . (the limit falls on an instruction boundary: 1.5 µs each).
    let firmware = scratch("limit", "loop.pa");
    std::fs::write(&firmware, "*200\nSTART,  JMP .\n$\n").expect("write");
    let report = scratch("limit", "report.json");
    let out = manip8_run(&[
        "--firmware",
        firmware.to_str().unwrap(),
        "--limit-time",
        "0.003",
        "--report",
        report.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    assert!(stderr(&out).contains("time limit reached"));
    let r = json(&report);
    assert_eq!(r["stop"], "time limit");
    assert_eq!(r["emulated_ns"], 3_000_000);
    assert_eq!(r["instructions"], 2_000);
}

#[test]
fn the_switch_register_start_address_and_a_bin_tape() {
    // At 0300: LAS; HLT — AC shows the switches. Loaded from a BIN tape.
    let asm = pal8::assemble(
        &[pal8::Source::new("las.pa", "*300\nLAS\nHLT\n$\n")],
        &pal8::Options::default(),
    );
    assert!(!asm.has_errors());
    let tape = scratch("tape", "las.bin");
    std::fs::write(&tape, asm.bin()).expect("tape");
    let out = manip8_run(&[
        "--firmware",
        tape.to_str().unwrap(),
        "--start",
        "0300",
        "--sr",
        "4321",
        "--limit-time",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("halted at PC=0302 AC=4321"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn an_unknown_scenario_name_lists_the_builtins() {
    let out = manip8_run(&["--scenario", "kitchen", "--limit-time", "1"]);
    assert_bad_input(&out, &["kitchen", "film, maze, doorway"]);
}

#[test]
fn a_scenario_with_an_unknown_key_names_file_line_and_column() {
    let file = scratch("unknown-key", "colour.toml");
    std::fs::write(&file, "[jaws]\ngrid = [2, 2]\ncolour = 1\n").expect("write");
    let out = manip8_run(&["--scenario", file.to_str().unwrap(), "--limit-time", "1"]);
    // The key is on line 3, column 1.
    let at = format!("{}:3:1:", file.display());
    assert_bad_input(&out, &[&at, "colour"]);
}

#[test]
fn a_scenario_with_overlapping_blocks_names_the_second_block() {
    let file = scratch("overlap", "overlap.toml");
    // A at grid (5, 5) covers 4.125..4.875 in both axes; B at (4.7, 4.6) overlaps it. B's
    // record starts on line 8.
    std::fs::write(
        &file,
        "[jaws]\ngrid = [2, 2]\n\n[[block]]\nname = \"A\"\ngrid = [5, 5]\n\n\
         [[block]]\nname = \"B\"\nat = [4.7, 4.6]\n",
    )
    .expect("write");
    let out = manip8_run(&["--scenario", file.to_str().unwrap(), "--limit-time", "1"]);
    let at = format!("{}:8:1:", file.display());
    assert_bad_input(&out, &[&at, "B overlaps A"]);
}

#[test]
fn firmware_that_does_not_assemble_names_file_line_and_column() {
    let file = scratch("bad-firmware", "bad.pa");
    std::fs::write(&file, "*200\nSTART,  CLA\n        JMP NOWHERE\n$\n").expect("write");
    let out = manip8_run(&["--firmware", file.to_str().unwrap(), "--limit-time", "1"]);
    // NOWHERE starts in column 13 of line 3; the caret sits under it.
    let at = format!("{}:3:13:", file.display());
    assert_bad_input(&out, &[&at, "undefined symbol", "\n                ^"]);
}

#[test]
fn missing_files_are_bad_input() {
    let missing = scratch("missing", "not-there");
    let m = missing.to_str().unwrap();
    for (option, path) in [
        ("--firmware", format!("{m}.bin")),
        ("--firmware", format!("{m}.pa")),
        ("--scenario", format!("{m}.toml")),
        ("--script", format!("{m}.txt")),
    ] {
        let out = manip8_run(&[option, &path, "--limit-time", "1"]);
        assert_bad_input(&out, &["cannot read", &path]);
    }
}

#[test]
fn bad_option_values_are_bad_input() {
    for args in [
        &["--start", "0800", "--limit-time", "1"][..],
        &["--speed", "0", "--limit-time", "1"],
        &["--touch", "maybe", "--limit-time", "1"],
        &["--realtime", "--speed", "2", "--limit-time", "1"],
        &["--end-quiet", "-1", "--limit-time", "1"],
    ] {
        let out = manip8_run(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
    }
}

/// `--corner-sensors` fits the four corner sensors: the table then has 14 contact sensors
/// (their closing counts are in the report) instead of 10. The program's CCSK does not skip
/// either way (nothing is near the jaws; without the option code 34 is absent), so both runs
/// halt at the first HLT.
#[test]
fn corner_sensors_are_fitted_on_request() {
    let firmware = scratch("corners", "corners.pa");
    std::fs::write(
        &firmware,
        "*200\nSTART,  CCSK\n        HLT\n        HLT\n$\n",
    )
    .expect("write");
    for (option, sensors) in [(None, 10), (Some("--corner-sensors"), 14)] {
        let report = scratch("corners", "report.json");
        let mut args = vec![
            "--firmware",
            firmware.to_str().unwrap(),
            "--limit-time",
            "1",
            "--report",
            report.to_str().unwrap(),
        ];
        args.extend(option);
        let out = manip8_run(&args);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        assert!(
            stderr(&out).contains("halted at PC=0202"),
            "{}",
            stderr(&out)
        );
        let r = json(&report);
        let counts = r["table"]["contact_counts"].as_array().expect("counts");
        assert_eq!(counts.len(), sensors, "{option:?}");
    }
}

/// `manip8 firmware --bin` writes the planner's tape: it loads with `manip8 tape`, starts at 5000
/// and types READY.
#[test]
fn the_planner_tape_written_out_loads_and_boots() {
    let bin = scratch("fwtape", "planner.bin");
    let list = scratch("fwtape", "planner.lst");
    let out = Command::new(env!("CARGO_BIN_EXE_manip8"))
        .args([
            "firmware",
            "--bin",
            bin.to_str().unwrap(),
            "--list",
            list.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(std::fs::read_to_string(&list).unwrap().contains("5000"));
    let run = Command::new(env!("CARGO_BIN_EXE_manip8"))
        .args([
            "tape",
            bin.to_str().unwrap(),
            "--start",
            "5000",
            "--until",
            "READY",
        ])
        .args(["--limit-time", "30"])
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
    assert!(String::from_utf8_lossy(&run.stdout).contains("READY"));
}
