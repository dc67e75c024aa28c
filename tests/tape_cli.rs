//! `manip8 tape` end to end: the binary, real files, exact emulated times.

use std::path::PathBuf;
use std::process::{Command, Output};

/// A scratch directory for this test binary's files.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("manip8-tape-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir.join(name)
}

/// Assembles `source` with pal8 and writes the BIN tape.
fn bin_tape(name: &str, source: &str) -> PathBuf {
    let asm = pal8::assemble(
        &[pal8::Source::new(name, source)],
        &pal8::Options::default(),
    );
    assert!(!asm.has_errors(), "{:?}", asm.diagnostics);
    let path = scratch(name);
    std::fs::write(&path, asm.bin()).expect("write tape");
    path
}

/// Runs the binary with no standard input. Unless the test sets a limit itself, a generous
/// emulated-time limit keeps a wrong program from hanging the test suite.
fn manip8(args: &[&str]) -> Output {
    let mut all: Vec<&str> = args.to_vec();
    if !args.iter().any(|a| a.starts_with("--limit")) {
        all.extend(["--limit-time", "600"]);
    }
    Command::new(env!("CARGO_BIN_EXE_manip8"))
        .args(&all)
        .stdin(std::process::Stdio::null())
        .output()
        .expect("run manip8")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Prints "A" and halts. Worked out by hand from the 8/I table: CLA 1.5 µs, TAD 3.0 µs, TLS
/// 4.25 µs with its pulses 1.5 µs in, so the printer flag rises at 4.5 + 1.5 + 100 000 =
/// 100 006.0 µs. The TSF/JMP loop (5.75 µs a turn) starts at 8.75 µs; the first TSF starting at
/// or after the flag is turn k = 17 391 (at 100 007.0 µs), which skips; HLT then ends at
/// 100 007.0 + 4.25 + 1.5 = 100 012.75 µs. Instructions: 3 + 17 392 TSF + 17 391 JMP + HLT.
const PRINT_A: &str = "*200\nCLA\nTAD (301)\nTLS\nTSF\nJMP .-1\nHLT\n$\n";

#[test]
fn a_tape_runs_to_its_halt_with_exact_time_and_count() {
    let tape = bin_tape("print-a.bin", PRINT_A);
    let out = manip8(&["tape", tape.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(String::from_utf8_lossy(&out.stdout), "A");
    assert_eq!(
        stderr(&out).trim(),
        "halted at PC=0206 AC=0301 L=0 MQ=0000 after 34787 instructions, 0.100012750 s emulated"
    );
}

#[test]
fn the_switch_register_and_start_address_are_octal() {
    // At 0300: LAS; HLT — AC shows the switches.
    let tape = bin_tape("las.bin", "*300\nLAS\nHLT\n$\n");
    let out = manip8(&[
        "tape",
        tape.to_str().unwrap(),
        "--start",
        "0300",
        "--sr",
        "5252",
    ]);
    assert_eq!(out.status.code(), Some(0));
    assert!(
        stderr(&out).contains("halted at PC=0302 AC=5252"),
        "{}",
        stderr(&out)
    );
    let bad = manip8(&["tape", tape.to_str().unwrap(), "--sr", "9"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(
        stderr(&bad).contains("not an octal digit"),
        "{}",
        stderr(&bad)
    );
}

#[test]
fn cont_presses_continue_after_a_halt() {
    // Three halts in a row; --cont 2 gets through two of them.
    let tape = bin_tape("halts.bin", "*200\nHLT\nHLT\nHLT\nJMP .\n$\n");
    let out = manip8(&["tape", tape.to_str().unwrap(), "--cont", "2"]);
    assert!(
        stderr(&out).contains("halted at PC=0203"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn limits_stop_with_status_3() {
    let tape = bin_tape("loop.bin", "*200\nJMP .\n$\n");
    let out = manip8(&[
        "tape",
        tape.to_str().unwrap(),
        "--limit-instructions",
        "1000",
    ]);
    assert_eq!(out.status.code(), Some(3));
    assert_eq!(
        stderr(&out).trim(),
        "instruction limit reached at PC=0200 AC=0000 L=0 MQ=0000 after 1000 instructions, \
         0.001500000 s emulated"
    );
    let out = manip8(&["tape", tape.to_str().unwrap(), "--limit-time", "0.0015"]);
    assert_eq!(out.status.code(), Some(3));
    assert!(
        stderr(&out).contains("after 1000 instructions, 0.001500000 s"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn input_is_typed_and_until_stops_on_text() {
    // Echo one line: read keys, print them, stop when the program prints "!".
    let echo = "*200\nKSF\nJMP .-1\nKRB\nTLS\nTSF\nJMP .-1\nCLA\nJMP 200\n$\n";
    let tape = bin_tape("echo.bin", echo);
    let out = manip8(&[
        "tape",
        tape.to_str().unwrap(),
        "--input",
        "hi!\\rmore",
        "--until",
        "!",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(String::from_utf8_lossy(&out.stdout), "HI!");
    assert!(
        stderr(&out).contains("stopped on the --until text"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn a_script_that_runs_out_ends_the_run() {
    let echo = "*200\nKSF\nJMP .-1\nKRB\nTLS\nTSF\nJMP .-1\nCLA\nJMP 200\n$\n";
    let tape = bin_tape("echo2.bin", echo);
    let out = manip8(&["tape", tape.to_str().unwrap(), "--input", "OK"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(String::from_utf8_lossy(&out.stdout), "OK");
    assert!(
        stderr(&out).contains("the script is used up"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn trace_prints_each_instruction_disassembled() {
    let tape = bin_tape("trace.bin", "*200\nCLA CLL\nTAD 10\nHLT\n$\n");
    let out = manip8(&["tape", tape.to_str().unwrap(), "--trace"]);
    let err = stderr(&out);
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 4, "{err}");
    assert!(
        lines[0].contains("0200") && lines[0].contains("CLA CLL"),
        "{err}"
    );
    assert!(
        lines[1].contains("TAD 0010") && lines[1].contains("EA=0010"),
        "{err}"
    );
    assert!(lines[1].trim_start().starts_with("1500 ns"), "{err}");
    assert!(lines[2].contains("HLT"), "{err}");
}

#[test]
fn bad_tapes_are_reported_with_the_file_and_the_reason() {
    let missing = manip8(&["tape", "/nonexistent/tape.bin"]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(
        stderr(&missing).contains("/nonexistent/tape.bin"),
        "{}",
        stderr(&missing)
    );

    // A good tape with one data frame changed: the checksum no longer matches.
    let good = bin_tape("good.bin", "*200\nCLA\nHLT\n$\n");
    let mut bytes = std::fs::read(&good).unwrap();
    let first_data = bytes.iter().position(|&b| b != 0o200).unwrap() + 2;
    bytes[first_data] ^= 0o1;
    let bad = scratch("bad-checksum.bin");
    std::fs::write(&bad, &bytes).unwrap();
    let out = manip8(&["tape", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("bad-checksum.bin") && err.contains("checksum"),
        "{err}"
    );

    let junk = scratch("junk.bin");
    std::fs::write(&junk, b"this is not a paper tape").unwrap();
    let out = manip8(&["tape", junk.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
}

#[test]
fn the_8e_model_has_bsw_and_the_8i_does_not() {
    // 7002 alone: BSW on the 8/E, nothing on the 8/I.
    let tape = bin_tape("bsw.bin", "*200\nCLA\nTAD (0077)\n7002\nHLT\n$\n");
    let i = manip8(&["tape", tape.to_str().unwrap()]);
    assert!(stderr(&i).contains("AC=0077"), "{}", stderr(&i));
    let e = manip8(&["tape", tape.to_str().unwrap(), "--model", "pdp8e"]);
    assert!(stderr(&e).contains("AC=7700"), "{}", stderr(&e));
}
