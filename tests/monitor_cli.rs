//! The monitor (`manip8 tape --do FILE`), every command driven through the script form.

use std::path::PathBuf;
use std::process::{Command, Output};

fn scratch(test: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("manip8-monitor-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir.join(name)
}

/// Writes `source` as `name.pa` and its BIN tape as `name.bin`; returns both paths.
fn program(test: &str, name: &str, source: &str) -> (PathBuf, PathBuf) {
    let asm = pal8::assemble(
        &[pal8::Source::new(name, source)],
        &pal8::Options::default(),
    );
    assert!(!asm.has_errors(), "{:?}", asm.diagnostics);
    let pa = scratch(test, &format!("{name}.pa"));
    let bin = scratch(test, &format!("{name}.bin"));
    std::fs::write(&pa, source).unwrap();
    std::fs::write(&bin, asm.bin()).unwrap();
    (pa, bin)
}

/// Runs `manip8 tape ARGS --do SCRIPT` with no standard input.
fn monitor(test: &str, args: &[&str], script: &str) -> Output {
    let file = scratch(test, "script.do");
    std::fs::write(&file, script).unwrap();
    Command::new(env!("CARGO_BIN_EXE_manip8"))
        .arg("tape")
        .args(args)
        .args(["--do", file.to_str().unwrap(), "--limit-time", "60"])
        .stdin(std::process::Stdio::null())
        .output()
        .expect("run manip8")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).replace('\r', "")
}

fn ok(o: &Output) -> String {
    assert_eq!(
        o.status.code(),
        Some(0),
        "stdout:\n{}\nstderr:\n{}",
        stdout(o),
        String::from_utf8_lossy(&o.stderr)
    );
    stdout(o)
}

/// Prints "HI" and halts; LOOP is the printing loop.
const HI: &str = "\
*200
START,  CLA CLL
        TAD (310)
        JMS TYPE
        TAD (311)
        JMS TYPE
        HLT
TYPE,   0
        TLS
LOOP,   TSF
        JMP LOOP
        CLA
        JMP I TYPE
$
";

#[test]
fn examine_and_deposit_memory_registers_and_instructions_with_symbols() {
    let (pa, bin) = program("exdep", "hi", HI);
    let out = monitor(
        "exdep",
        &[bin.to_str().unwrap(), "--symbols", pa.to_str().unwrap()],
        "E 200-201\n\
         E -m START-START+2 TYPE+2\n\
         D 300 TAD I 10\n\
         D 301 JMP LOOP\n\
         D 302 KSF\n\
         E -m 300-302\n\
         D SR 7777\n\
         D AC 1234\n\
         D L 1\n\
         D PC START\n\
         E PC AC L MQ SR\n",
    );
    assert_eq!(
        ok(&out),
        "0200: START,\t7300\n\
         0201:\t1377\n\
         0200: START,\t7300\tCLA CLL\n\
         0201:\t1377\tTAD 0377\n\
         0202:\t4206\tJMS TYPE\n\
         0210: LOOP,\t6041\tTSF\n\
         0300:\t1410\tTAD I 0010\n\
         0301:\t5210\tJMP LOOP\n\
         0302:\t6031\tKSF\n\
         PC:\t0200\n\
         AC:\t1234\n\
         L:\t1\n\
         MQ:\t0000\n\
         SR:\t7777\n"
    );
}

#[test]
fn bad_commands_are_errors_naming_the_script_line() {
    let (_, bin) = program("bad", "hi", HI);
    for (script, needle) in [
        ("E 200\nFROB\n", "script.do:2: FROB"),
        ("D 200 TAD (5)\n", "needs more than one word"),
        ("D 200 9999\n", "not an octal number"),
        ("D PC 12345\n", "more than 12 bits"),
        ("D 200 77777\n", "more than 12 bits"),
        ("D L 2\n", "one bit, 0 or 1"),
        ("SET HISTORY 99999999999\n", "up to 1048576"),
        ("E -x 200\n", "the only option is -m"),
        ("E NOSUCH\n", "neither an octal address nor a known symbol"),
        ("D MB 1\n", "cannot be deposited"),
        ("STEP 0\n", "a count of instructions"),
        ("RESTORE /nonexistent/x\n", "cannot read"),
        ("SHOW HISTORY\n", "the history is off"),
        (
            "ATTACH CDR x\n",
            "the units are PTR, PTP, TTYREADER and TTYPUNCH",
        ),
    ] {
        let out = monitor("bad", &[bin.to_str().unwrap()], script);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{script}: {err}");
        assert!(err.contains(needle), "{script}: {err}");
    }
}

#[test]
fn go_leaves_the_switch_register_alone() {
    // LAS, HLT: the program reads its switches, which GO must not have set to 0200.
    let (_, bin) = program("las", "las", "*200\n        LAS\n        HLT\n$\n");
    let out = ok(&monitor(
        "las",
        &[bin.to_str().unwrap(), "--sr", "1234"],
        "GO 200\nE AC SR L\nD SR 4321\nGO 200\nE AC\n",
    ));
    assert!(out.contains("HALT instruction, PC: 0202"), "{out}");
    for line in ["AC:\t1234", "SR:\t1234", "L:\t0", "AC:\t4321"] {
        assert!(out.lines().any(|l| l == line), "{line:?} in {out}");
    }
}

#[test]
fn stopping_and_continuing_gives_the_same_cycles_as_not_stopping() {
    let (pa, bin) = program("same", "hi", HI);
    let args = [bin.to_str().unwrap(), "--symbols", pa.to_str().unwrap()];
    let straight = ok(&monitor("same", &args, "GO 200\nSHOW TIME\n"));
    let stopped = ok(&monitor(
        "same",
        &args,
        "BREAK LOOP\nGO START\nSTEP 3\nSTEP\nNOBREAK LOOP\nB 204\nSHOW BREAK\nCONT\nNOBREAK ALL\nCONT\nSHOW TIME\n",
    ));
    let time = |s: &str| s.lines().last().unwrap().to_string();
    assert_eq!(time(&straight), time(&stopped));
    // By hand: CLA CLL, TAD, JMS, TLS end at 11.75 µs, its pulses at 9.0 and the flag 100 ms
    // later; TSF/JMP turns of 5.75 µs, the skipping TSF is turn 17 391 (its pulses at or after
    // the flag), so the first character's loop is 34 783 instructions and ends at 100 014.25;
    // CLA, JMP I, TAD, JMS, TLS (pulses 100 026.25) end at 100 029.0; the second loop ends at
    // 200 031.5; CLA, JMP I, HLT at 200 037.5 µs. 4 + 34 783 + 5 + 34 783 + 3 instructions.
    assert_eq!(
        time(&straight),
        "69578 instructions, 0.200037500 s emulated (200037500 ns)"
    );
    // STEP 3 stops early at the breakpoint it comes back to, as SIMH's does.
    assert_eq!(
        stopped,
        "Breakpoint, PC: 0210 (TSF)  AC=0310 L=0 MQ=0000\n\
         Breakpoint, PC: 0210 (TSF)  AC=0310 L=0 MQ=0000\n\
         PC: 0211 (JMP LOOP)  AC=0310 L=0 MQ=0000\n\
         0204 (START+4)\n\
         H\n\
         Breakpoint, PC: 0204 (JMS TYPE)  AC=0311 L=0 MQ=0000\n\
         I\n\
         HALT instruction, PC: 0206 (AND 0205)  AC=0000 L=0 MQ=0000\n"
            .to_string()
            + &time(&straight)
            + "\n"
    );
}

#[test]
fn history_shows_the_last_instructions_with_their_times() {
    let (pa, bin) = program("hist", "hi", HI);
    let out = ok(&monitor(
        "hist",
        &[bin.to_str().unwrap(), "--symbols", pa.to_str().unwrap()],
        "SET HISTORY 3\nD PC 200\nSTEP 4\nSHOW HISTORY\nSHOW HISTORY 1\n",
    ));
    assert_eq!(
        out,
        "PC: 0210 (TSF)  AC=0310 L=0 MQ=0000\n\
         \x20      time (ns)   PC   L  AC   MQ   IR   instruction\n\
         \x20           1500  0201 0 0000 0000 1377 TAD 0377  EA=0377\n\
         \x20           4500  0202 0 0310 0000 4206 JMS TYPE  EA=0206\n\
         \x20           7500  0207 0 0310 0000 6046 TLS\n\
         \x20      time (ns)   PC   L  AC   MQ   IR   instruction\n\
         \x20           7500  0207 0 0310 0000 6046 TLS\n"
    );
}

/// Copies 20 frames from the PR8/I to the PP8/I, then halts.
const COPY_HIGH_SPEED: &str = "\
*200
        CLA CLL
        TAD (-24)
        DCA COUNT
        RFC             / FETCH THE FIRST FRAME
NEXT,   RSF
        JMP .-1
        CLA
        RRB RFC         / TAKE IT, FETCH THE NEXT
        PLS
        PSF
        JMP .-1
        ISZ COUNT
        JMP NEXT
        HLT
COUNT,  0
$
";

/// Copies 5 frames from the ASR-33's reader to its printer (and so its punch), then halts.
const COPY_LOW_SPEED: &str = "\
*200
        CLA CLL
        TAD (-5)
        DCA COUNT
        KCC             / START THE READER
NEXT,   KSF
        JMP .-1
        KRB             / TAKE THE FRAME, ASK FOR THE NEXT
        TLS
        TSF
        JMP .-1
        ISZ COUNT
        JMP NEXT
        HLT
COUNT,  0
$
";

#[test]
fn attached_readers_and_punches_move_tape_at_their_real_speeds() {
    let input = scratch("attach", "in.tape");
    let frames: Vec<u8> = (0o101..0o101 + 20).collect();
    std::fs::write(&input, &frames).unwrap();
    let (_, high) = program("attach", "high", COPY_HIGH_SPEED);
    let punched = scratch("attach", "out-ptp.tape");
    let out = ok(&monitor(
        "attach",
        &[high.to_str().unwrap()],
        &format!(
            "ATTACH PTR {}\nATTACH PTP {}\nSHOW ATTACH\nGO 200\nSHOW TIME\nDETACH ALL\n",
            input.display(),
            punched.display()
        ),
    ));
    assert_eq!(std::fs::read(&punched).unwrap(), frames);
    // The punch is the slower: 20 frames at 50 a second, a little under 0.4 s.
    let t: f64 = out
        .lines()
        .last()
        .and_then(|l| l.split(", ").nth(1))
        .and_then(|l| l.split(' ').next())
        .and_then(|t| t.parse().ok())
        .expect("SHOW TIME");
    assert!((0.39..0.41).contains(&t), "{out}");
    assert!(out.contains("PTR        "), "{out}");

    // The same through the command line's --ptr and --ptp.
    let punched2 = scratch("attach", "out-cli.tape");
    ok(&monitor(
        "attach",
        &[
            high.to_str().unwrap(),
            "--ptr",
            input.to_str().unwrap(),
            "--ptp",
            punched2.to_str().unwrap(),
        ],
        "GO 200\n",
    ));
    assert_eq!(std::fs::read(&punched2).unwrap(), frames);

    // The ASR-33: 5 frames read at 10 a second and printed at 10 a second, so punched too.
    let (_, low) = program("attach", "low", COPY_LOW_SPEED);
    let punched3 = scratch("attach", "out-tty.tape");
    let out = ok(&monitor(
        "attach",
        &[low.to_str().unwrap()],
        &format!(
            "ATTACH TTYREADER {}\nATTACH TTYPUNCH {}\nGO 200\nSHOW TIME\nDETACH TTYPUNCH\n",
            input.display(),
            punched3.display()
        ),
    ));
    assert!(out.starts_with("ABCDE"), "{out}");
    assert_eq!(std::fs::read(&punched3).unwrap(), &frames[..5]);
    let t: f64 = out
        .lines()
        .last()
        .and_then(|l| l.split(", ").nth(1))
        .and_then(|l| l.split(' ').next())
        .and_then(|t| t.parse().ok())
        .expect("SHOW TIME");
    // Each frame: 0.1 s to read, then 0.1 s to print while the next is read: about 0.6 s.
    assert!((0.5..0.7).contains(&t), "{out}");
}

#[test]
fn load_save_and_restore_core_and_registers() {
    let (_, bin) = program("save", "hi", HI);
    let saved = scratch("save", "core.save");
    let out = ok(&monitor(
        "save",
        &[],
        &format!(
            "LOAD {bin}\nD AC 4321\nD SR 1357\nSAVE {s}\nD 200 0\nD AC 0\nD SR 0\nE 200 AC SR\nRESTORE {s}\nE 200 AC SR\n",
            bin = bin.display(),
            s = saved.display()
        ),
    ));
    assert_eq!(
        out,
        "0200:\t0000\nAC:\t0000\nSR:\t0000\n0200:\t7300\nAC:\t4321\nSR:\t1357\n"
    );
    let text = std::fs::read_to_string(&saved).unwrap();
    assert!(
        text.starts_with("manip8-save 1\nmodel pdp8i\neae no\npc 0000\nac 4321\n"),
        "{text}"
    );
    assert!(
        text.contains("\n0200: 7300 1377 4206 1376 4206 7402 0000 6046\n"),
        "{text}"
    );
    // A damaged file is an error naming its line.
    std::fs::write(&saved, text.replace("ac 4321", "ac 9")).unwrap();
    let out = monitor("save", &[], &format!("RESTORE {}\n", saved.display()));
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("line 5 (ac)"));
}

/// Prints "?", reads a character and echoes it, forever.
const ECHO: &str = "\
*200
START,  CLA CLL
        TAD (277)
        TLS
        TSF
        JMP .-1
        KSF
        JMP .-1
        KRB
        TLS
        TSF
        JMP .-1
        JMP START
$
";

#[test]
fn send_types_and_expect_waits_for_the_printer() {
    let (_, bin) = program("send", "echo", ECHO);
    let out = ok(&monitor(
        "send",
        &[bin.to_str().unwrap()],
        "ECHO the echo program\nEXPECT \"?\"\nGO 200\nSEND \"AB\"\nEXPECT \"B?\"\nCONT\nSHOW TIME\nQUIT\nECHO never\n",
    ));
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "the echo program");
    assert_eq!(lines[1], "?");
    assert!(
        lines[2].starts_with("Expected text printed, PC: 0203 (TSF)"),
        "{out}"
    );
    assert_eq!(lines[3], "A?B?");
    assert!(!out.contains("never"));
}

#[test]
fn help_lists_every_command() {
    let out = ok(&monitor("help", &[], "HELP\n"));
    for command in [
        "EXAMINE",
        "DEPOSIT",
        "BREAK",
        "NOBREAK",
        "STEP",
        "GO",
        "CONT",
        "SHOW HISTORY",
        "SHOW TIME",
        "ATTACH",
        "DETACH",
        "BOOT",
        "LOAD",
        "SAVE",
        "RESTORE",
        "SEND",
        "EXPECT",
        "SYMBOLS",
        "HELP",
        "QUIT",
    ] {
        assert!(out.contains(command), "{command} missing from HELP");
    }
}

#[test]
fn symbols_from_a_pal8_json_file() {
    let (pa, bin) = program("json", "hi", HI);
    let json = scratch("json", "hi.json");
    // pal8's --json document has the symbols array the monitor reads.
    let asm = pal8::assemble(
        &[pal8::Source::new(
            "hi",
            std::fs::read_to_string(&pa).unwrap(),
        )],
        &pal8::Options::default(),
    );
    let symbols: Vec<String> = asm
        .symbols
        .iter()
        .map(|s| {
            format!(
                r#"{{"name":"{}","value":{},"field":{},"kind":"{}","undefined":{}}}"#,
                s.name,
                s.value,
                s.field,
                format!("{:?}", s.kind).to_lowercase(),
                s.undefined
            )
        })
        .collect();
    std::fs::write(&json, format!(r#"{{"symbols":[{}]}}"#, symbols.join(","))).unwrap();
    let out = ok(&monitor(
        "json",
        &[bin.to_str().unwrap(), "--symbols", json.to_str().unwrap()],
        "E -m LOOP+1\nB TYPE\nSHOW BREAK\n",
    ));
    assert_eq!(out, "0211:\t5210\tJMP LOOP\n0206 (TYPE)\n");
}

#[cfg(focal)]
const BIN_LOADER: &str = env!("MANIP8_BIN_LOADER");
#[cfg(not(focal))]
const BIN_LOADER: &str = "";

#[test]
#[cfg_attr(not(focal), ignore = "DEC's BIN loader tape is not here")]
fn boot_reads_the_attached_tape_through_dec_s_bin_loader() {
    let (_, bin) = program("boot", "hi", HI);
    let out = ok(&monitor(
        "boot",
        &[],
        &format!(
            "ATTACH PTR {}\nBOOT PTR {BIN_LOADER}\nE PC AC 7777\nGO 200\n",
            bin.display()
        ),
    ));
    let lines: Vec<&str> = out.lines().collect();
    assert!(
        lines[0].starts_with("booted: RIM loader toggled in at 7756"),
        "{out}"
    );
    assert!(
        lines[0].contains("(1 section); the BIN loader halted with AC=0000"),
        "{out}"
    );
    assert_eq!(&lines[1..4], ["PC:\t7701", "AC:\t0000", "7777:\t5301"]);
    assert_eq!(lines[4], "HI");
}

#[test]
fn symbols_command_and_show_registers() {
    let (pa, bin) = program("symcmd", "hi", HI);
    let out = ok(&monitor(
        "symcmd",
        &[bin.to_str().unwrap()],
        &format!(
            "E -m 202\nSYMBOLS {}\nE -m 202\nD PC LOOP\nD AC 7\nSHOW REGISTERS\n",
            pa.display()
        ),
    ));
    assert_eq!(
        out,
        "0202:\t4206\tJMS 0206\n\
         3 symbols\n\
         0202:\t4206\tJMS TYPE\n\
         PC: 0210 (TSF)  AC=0007 L=0 MQ=0000\n"
    );
}

#[test]
fn manip8_run_attaches_the_same_reader_and_punch() {
    let input = scratch("run-attach", "in.tape");
    let frames: Vec<u8> = (0o141..0o141 + 20).collect();
    std::fs::write(&input, &frames).unwrap();
    let (pa, _) = program("run-attach", "copy", COPY_HIGH_SPEED);
    let punched = scratch("run-attach", "out.tape");
    let out = Command::new(env!("CARGO_BIN_EXE_manip8"))
        .args([
            "run",
            "--firmware",
            pa.to_str().unwrap(),
            "--limit-time",
            "10",
        ])
        .args([
            "--ptr",
            input.to_str().unwrap(),
            "--ptp",
            punched.to_str().unwrap(),
        ])
        .stdin(std::process::Stdio::null())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(err.starts_with("halted at PC="), "{err}");
    assert_eq!(std::fs::read(&punched).unwrap(), frames);
}

#[test]
#[cfg_attr(not(focal), ignore = "DEC's BIN loader tape is not here")]
fn a_bad_checksum_stops_the_bootstrap_with_dec_s_loader_s_own_verdict() {
    let (_, bin) = program("badsum", "hi", HI);
    let mut tape = std::fs::read(&bin).unwrap();
    // The checksum's low frame is the last frame before the 8 trailer frames.
    let at = tape.len() - 9;
    tape[at] ^= 1;
    let bad = scratch("badsum", "bad.bin");
    std::fs::write(&bad, &tape).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_manip8"))
        .args(["tape", "--boot", BIN_LOADER, "--reader", "ptr"])
        .arg(&bad)
        .stdin(std::process::Stdio::null())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("tape 1: the BIN loader halted at 7701 with AC="),
        "{err}"
    );
    assert!(!err.contains("AC=0000"), "{err}");
}
