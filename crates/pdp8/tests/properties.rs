//! Property tests: any memory image runs without panicking and keeps every register in
//! range; the fast loop, the one-instruction path (history on) and single memory-cycle
//! stepping end in the same state at the same emulated time.

mod common;

use common::{TestDevice, run_cycles};
use pdp8::machine::{Machine, MachineOptions, RunLimit, StopReason};
use pdp8::model::Model;
use proptest::prelude::*;

fn model() -> impl Strategy<Value = Model> {
    prop_oneof![Just(Model::Pdp8I), Just(Model::Pdp8E)]
}

#[derive(Debug, Clone)]
struct Setup {
    model: Model,
    eae: bool,
    image: Vec<u16>,
    pc: u16,
    ac: u16,
    link: bool,
    sr: u16,
    ion: bool,
    period: u64,
}

fn setup() -> impl Strategy<Value = Setup> {
    (
        model(),
        any::<bool>(),
        prop::collection::vec(0u16..0o10000, 4096),
        0u16..0o10000,
        any::<u16>(),
        any::<bool>(),
        any::<u16>(),
        any::<bool>(),
        1_000u64..100_000,
    )
        .prop_map(|(model, eae, image, pc, ac, link, sr, ion, period)| Setup {
            model,
            eae,
            image,
            pc,
            ac,
            link,
            sr,
            ion,
            period,
        })
}

/// A machine built from `s` with a clock-like test device ticking every `s.period` ns.
fn build(s: &Setup) -> Machine {
    let mut m = Machine::with_options(MachineOptions {
        model: s.model,
        eae: s.eae,
    });
    let h = m.add_device(TestDevice::default()).unwrap();
    m.load_words(0, &s.image);
    m.load_address(s.pc);
    m.start();
    let c = m.cpu_mut();
    c.ac = s.ac;
    c.link = s.link;
    c.sr = s.sr;
    c.ion = s.ion;
    let period = s.period;
    m.with_device(h, |d, bus| {
        d.period = period;
        d.delay = period / 3;
        bus.schedule_in(period, 2);
    });
    m
}

/// Runs `n` instructions by the fast loop, continuing after HLTs.
fn run_fast(m: &mut Machine, n: u64) {
    while m.instructions() < n {
        let left = n - m.instructions();
        match m.run(RunLimit::instructions(left)) {
            StopReason::Halted => m.cont(),
            StopReason::InstructionLimit => {}
            other => panic!("unexpected stop {other:?}"),
        }
    }
}

fn state(m: &Machine) -> (pdp8::cpu::Cpu, u64, u64) {
    let mut cpu = *m.cpu();
    cpu.run = false;
    (cpu, m.now(), m.instructions())
}

proptest! {
    #[test]
    fn any_image_runs_without_panic(s in setup()) {
        let mut m = build(&s);
        run_fast(&mut m, 3_000);
        let c = m.cpu();
        prop_assert!(c.ac <= 0o7777 && c.pc <= 0o7777 && c.mq <= 0o7777);
        prop_assert!(m.memory().words().iter().all(|&w| w <= 0o7777));
        // Every instruction is at least one fetch and at most FETCH + DEFER + EXECUTE (or an
        // IOT, or with the KE8/I its longest instruction: a shift of 31 places, the fetch,
        // the shift count's cycle and 31 steps, 11.44 µs on the 8/I), plus one interrupt cycle
        // per instruction at most. (Without the EAE term, random images full of long shifts
        // broke the bound.)
        let t = m.timing();
        let n = m.instructions();
        let eae_longest = if s.eae { 11_440 } else { 0 };
        let longest = t.mri(true, true).max(t.iot).max(eae_longest);
        prop_assert!(m.now() >= n * t.fetch);
        prop_assert!(m.now() <= n * (longest + t.interrupt));
    }

    #[test]
    fn fast_loop_slow_path_and_cycle_stepping_agree(s in setup()) {
        let n = 1_500;
        let mut fast = build(&s);
        run_fast(&mut fast, n);
        let mut traced = build(&s);
        traced.enable_history(16);
        run_fast(&mut traced, n);
        let mut stepped = build(&s);
        run_cycles(&mut stepped, n);
        prop_assert_eq!(state(&fast), state(&traced));
        prop_assert_eq!(state(&fast), state(&stepped));
        prop_assert!(fast.memory() == traced.memory());
        prop_assert!(fast.memory() == stepped.memory());
    }
}
