//! PC running past 7777 into 0000: the hot loop steps PC without its 12-bit mask and finds a
//! marker word just past memory (`cpu::WRAP`), so every way an instruction at 7777 can leave
//! PC is checked here against the one-instruction path (history on) and single memory-cycle
//! stepping, which keep PC masked throughout: the same registers, memory, time and count.

mod common;

use common::{TestDevice, run_cycles};
use pdp8::machine::{Machine, MachineOptions, RunLimit, StopReason};
use pdp8::model::Model;

/// Programs with their instruction at 7777, each looping back to it through `JMP I 3`
/// (0003 holds 7777).
const PROGRAMS: &[(&str, &[(u16, u16)])] = &[
    // Falls through: IAC at 7777 and at 0000.
    (
        "IAC",
        &[
            (0o7777, 0o7001),
            (0o0000, 0o7001),
            (0o0001, 0o5403),
            (0o0003, 0o7777),
        ],
    ),
    // ISZ at 7777: no skip (to 0000) until the counter wraps, then a skip to 0001.
    (
        "ISZ",
        &[
            (0o7777, 0o2020),
            (0o0000, 0o5403),
            (0o0001, 0o7001),
            (0o0002, 0o5403),
            (0o0003, 0o7777),
            (0o0020, 0o7770),
        ],
    ),
    // JMS at 7777: the return address stored is 0000.
    (
        "JMS",
        &[
            (0o7777, 0o4004),
            (0o0000, 0o7001),
            (0o0001, 0o5403),
            (0o0003, 0o7777),
            (0o0005, 0o5404),
        ],
    ),
    // JMS to 7777: the subroutine's first instruction is at 0000 (PC 7777 + 1).
    (
        "JMS to 7777",
        &[(0o0000, 0o7001), (0o0001, 0o4403), (0o0003, 0o7777)],
    ),
    // A device's skip at 7777 (the test device's flag, raised by its clock): to 0000 while
    // the flag is down, to 0001 (clear the flag) when it is up.
    (
        "skip IOT",
        &[
            (0o7777, 0o6501),
            (0o0000, 0o5403),
            (0o0001, 0o6502),
            (0o0002, 0o5403),
            (0o0003, 0o7777),
        ],
    ),
    // Group 2 skips at 7777: SZA skips when AC is 0 (CLA at 0001), not when it is not (IAC
    // at 0000).
    (
        "SZA",
        &[
            (0o7777, 0o7440),
            (0o0000, 0o7001),
            (0o0001, 0o7200),
            (0o0002, 0o5403),
            (0o0003, 0o7777),
        ],
    ),
    // The processor's own IOTs at 7777 (ION) and 0000 (IOF).
    (
        "ION",
        &[
            (0o7777, 0o6001),
            (0o0000, 0o6002),
            (0o0001, 0o5403),
            (0o0003, 0o7777),
        ],
    ),
    // Group 3 at 7777 (MQL; on the 8/E, and as CLA on the 8/I without the EAE).
    (
        "MQL",
        &[
            (0o7777, 0o7421),
            (0o0000, 0o7001),
            (0o0001, 0o5403),
            (0o0003, 0o7777),
        ],
    ),
];

fn build(model: Model, image: &[(u16, u16)]) -> Machine {
    let mut m = Machine::with_options(MachineOptions { model, eae: false });
    let h = m.add_device(TestDevice::default()).unwrap();
    m.load_image(image);
    m.load_address(0o7777);
    m.start();
    m.with_device(h, |d, bus| {
        d.period = 7_000;
        bus.schedule_in(7_000, 2);
    });
    m
}

/// Registers (RUN aside: single-cycle stepping is a panel operation that leaves it off), time,
/// count, and a digest of memory (so that a failure does not print 4096 words).
fn state(m: &Machine) -> (pdp8::cpu::Cpu, u64, u64, u64) {
    let mut cpu = *m.cpu();
    cpu.run = false;
    let digest = m
        .memory()
        .words()
        .iter()
        .fold(0u64, |h, &w| h.wrapping_mul(0x100_0000_01b3) ^ u64::from(w));
    (cpu, m.now(), m.instructions(), digest)
}

/// `n` instructions by `run` in chunks of `chunk` (the hot loop stops and starts again).
fn run_fast(m: &mut Machine, n: u64, chunk: u64) {
    while m.instructions() < n {
        let left = (n - m.instructions()).min(chunk);
        assert_eq!(
            m.run(RunLimit::instructions(left)),
            StopReason::InstructionLimit
        );
    }
}

#[test]
fn running_past_7777_is_the_same_on_every_path() {
    for model in [Model::Pdp8I, Model::Pdp8E] {
        for &(name, image) in PROGRAMS {
            for n in [1, 2, 3, 5, 8, 999, 1000] {
                let mut stepped = build(model, image);
                run_cycles(&mut stepped, n);
                let mut traced = build(model, image);
                traced.enable_history(4);
                run_fast(&mut traced, n, u64::MAX);
                assert_eq!(state(&traced), state(&stepped), "{model:?} {name} {n}");
                for chunk in [1, 2, 7, u64::MAX] {
                    for idle in [true, false] {
                        let mut fast = build(model, image);
                        fast.set_idle_skip(idle);
                        run_fast(&mut fast, n, chunk);
                        assert_eq!(
                            state(&fast),
                            state(&stepped),
                            "{model:?} {name} {n} instructions in runs of {chunk}, idle {idle}"
                        );
                        assert!(fast.cpu().pc <= 0o7777 && fast.ma() <= 0o7777);
                    }
                }
            }
        }
    }
}

#[test]
fn a_hlt_at_7777_stops_with_pc_at_0000_and_the_lamps_on_the_hlt() {
    let image = [(0o7776, 0o7001), (0o7777, 0o7402)];
    for model in [Model::Pdp8I, Model::Pdp8E] {
        let mut m = build(model, &image);
        m.load_address(0o7776);
        m.start();
        assert_eq!(m.run(RunLimit::instructions(10)), StopReason::Halted);
        assert_eq!(m.cpu().pc, 0o0000);
        assert_eq!(m.cpu().ac, 1);
        assert_eq!((m.ma(), m.mb(), m.ir()), (0o7777, 0o7402, 0o7000));
        assert_eq!(m.instructions(), 2);
    }
}
