//! The authentic bootstrap on the emulated machine, as an operator did it in 1968:
//! toggle the RIM loader in at 7756 through the front panel, read DEC's BIN loader
//! (DEC-08-LBAA-PM, a RIM tape) through a reader, then load a BIN tape with it. The BIN loader
//! must halt at 7700 (PC = 7701) with AC = 0 (good checksum), and core must then hold the same
//! program as a direct load of the tape.
//!
//! DEC's tapes stay outside the repository; these tests are ignored when the build script finds
//! none (see build_support.rs).

#[path = "shared/maindec_dir.rs"]
mod maindec_dir;
use maindec_dir::maindec_dir;

use pdp8::loaders::{self, Reader};
use pdp8::machine::{MachineOptions, RunLimit, StopReason};
use pdp8::system::System;
use pdp8::tape;
use pdp8::time::SECOND;

fn tape_bytes(name: &str) -> Vec<u8> {
    let dir = maindec_dir();
    std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Puts `bytes` in the chosen reader and turns it on.
fn mount(system: &mut System, reader: Reader, bytes: Vec<u8>) {
    match reader {
        Reader::LowSpeed => {
            let tty = system.console;
            system.machine.with_device(tty, |t, bus| {
                t.load_reader_tape(bytes, bus);
                t.set_reader_on(true, bus);
            });
        }
        Reader::HighSpeed => {
            let r = system.reader;
            system
                .machine
                .with_device(r, |d, bus| d.load_tape(bytes, bus));
        }
    }
}

fn frames_left(system: &System, reader: Reader) -> usize {
    match reader {
        Reader::LowSpeed => system.console().reader_remaining(),
        Reader::HighSpeed => system.machine.device(system.reader).remaining(),
    }
}

/// Runs the whole bootstrap and checks it against a direct load of `program`.
fn bootstrap(reader: Reader, program: &str) {
    let mut s = System::new(MachineOptions::default());
    let m = &mut s.machine;

    // 1. Toggle in the RIM loader: LOAD ADD 7756, then DEP each word.
    m.load_address(loaders::RIM_LOADER_START);
    for (address, word) in loaders::rim_loader(reader) {
        assert_eq!(m.cpu().pc, address, "DEP advances PC");
        m.set_switches(word);
        m.deposit();
    }
    m.load_address(loaders::RIM_LOADER_START);
    for (address, word) in loaders::rim_loader(reader) {
        assert_eq!(m.examine(), word, "EXAM at {address:04o}");
    }

    // 2. The BIN loader tape through the reader, RIM loader started at 7756; STOP when the tape
    //    has run out (the RIM loader never halts by itself).
    mount(&mut s, reader, tape_bytes("dec-08-lbaa-pm"));
    s.machine.load_address(loaders::RIM_LOADER_START);
    s.machine.start();
    let deadline = s.machine.now() + 120 * SECOND;
    while frames_left(&s, reader) > 0 {
        assert!(s.machine.now() < deadline, "RIM loading did not finish");
        assert_eq!(
            s.machine.run(RunLimit::until(s.machine.now() + SECOND)),
            StopReason::TimeLimit
        );
    }
    s.machine.run(RunLimit::until(s.machine.now() + SECOND));
    s.machine.stop();
    assert_eq!(
        s.machine.read(0o7777),
        0o5301,
        "the BIN loader's entry JMP 7701"
    );

    // 3. The program's BIN tape, BIN loader started at 7777 with the reader chosen in SR.
    let program_bytes = tape_bytes(program);
    mount(&mut s, reader, program_bytes.clone());
    s.machine.load_address(loaders::BIN_LOADER_START);
    s.machine.set_switches(loaders::bin_loader_switches(reader));
    s.machine.start();
    let reason = s
        .machine
        .run(RunLimit::until(s.machine.now() + 300 * SECOND));
    assert_eq!(
        reason,
        StopReason::Halted,
        "the BIN loader halts at the end of the tape"
    );
    assert_eq!(s.machine.cpu().pc, loaders::BIN_LOADER_HALT_PC);
    assert_eq!(s.machine.cpu().ac, 0, "AC = 0: the checksum matched");

    // 4. Same program in core as a direct load.
    let direct = tape::load(&program_bytes).expect("a good tape");
    let mut compared = 0;
    for (address, word) in loaders::image_words(&direct.image) {
        assert_eq!(
            s.machine.read(address),
            word,
            "{program}: word at {address:04o}"
        );
        compared += 1;
    }
    assert!(compared > 100, "{program}: only {compared} words");
}

#[test]
#[cfg_attr(not(maindec), ignore = "DEC tapes not found: set MAINDEC_DIR")]
fn low_speed_bootstrap_loads_d04b() {
    bootstrap(Reader::LowSpeed, "maindec-08-d04b-pb.bin");
}

#[test]
#[cfg_attr(not(maindec), ignore = "DEC tapes not found: set MAINDEC_DIR")]
fn high_speed_bootstrap_loads_d01c() {
    bootstrap(Reader::HighSpeed, "maindec-8i-d01c-pb.bin");
}
