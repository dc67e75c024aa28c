use super::*;
use crate::devices::bench::{Bench, PDP8I_MEMORY_CYCLE};
use crate::time::MILLISECOND;
use proptest::prelude::*;

const MS: Nanos = MILLISECOND;

fn ticks_delivered(b: &Bench<LineClock>) -> Vec<Nanos> {
    b.delivered().iter().map(|d| d.at).collect()
}

#[test]
fn ticks_are_at_exact_sixtieths_of_a_second_from_mains_phase_zero() {
    let mut b = Bench::new(LineClock::new());
    b.iot_op(0o6137, 0);
    b.advance_to(SECOND);
    let ticks = ticks_delivered(&b);
    // floor(n * 10^9 / 60) for n = 1..: 16 666 666.67 → 16 666 666, 33 333 333.3 → 33 333 333...
    assert_eq!(
        ticks[..6],
        [
            16_666_666,
            33_333_333,
            50_000_000,
            66_666_666,
            83_333_333,
            100_000_000
        ]
    );
    // Sixty ticks take exactly one second: tick 60 is at 1 s.
    assert_eq!(ticks.len(), 60);
    assert_eq!(ticks[59], SECOND);
    assert_eq!(b.device().ticks(), 60);
}

#[test]
fn no_drift_over_a_day() {
    let c = LineClock::new();
    assert_eq!(c.tick_time(60 * 86_400), 86_400 * SECOND);
    assert_eq!(c.tick_time(60 * 86_400 + 1), 86_400 * SECOND + 16_666_666);
    let mut fifty = LineClock::with_frequency(50);
    assert_eq!(fifty.tick_time(1), 20 * MS);
    fifty.set_phase(7);
    assert_eq!(fifty.tick_time(50), SECOND + 7);
}

#[test]
fn fifty_hertz_ticks_every_20_ms() {
    let mut b = Bench::new(LineClock::with_frequency(50));
    assert_eq!(b.device().frequency(), 50);
    b.iot_op(0o6137, 0);
    b.advance_to(SECOND);
    let ticks = ticks_delivered(&b);
    assert_eq!(ticks.len(), 50);
    assert!(
        ticks
            .iter()
            .enumerate()
            .all(|(i, t)| *t == (i as u64 + 1) * 20 * MS)
    );
}

#[test]
fn enabling_locks_to_the_mains_not_to_the_instruction() {
    let mut b = Bench::new(LineClock::new());
    b.device_mut().set_phase(5 * MS);
    // CECI at 20 ms (pulse 20.0015 ms): mains ticks are at 5 ms + n * 16.67 ms, so the first
    // one after the pulse is n = 1, at 5 + 16.666 666 = 21.666 666 ms.
    b.iot_op_at(20 * MS, 0o6137, 0);
    assert_eq!(b.next_event_time(), Some(5 * MS + 16_666_666));
    // Enabling again does not move it.
    b.iot_op(0o6137, 0);
    assert_eq!(b.next_event_time(), Some(5 * MS + 16_666_666));
}

#[test]
fn a_tick_exactly_at_the_enabling_pulse_is_not_counted() {
    let mut b = Bench::new(LineClock::new());
    // Pulse at exactly tick 3 (50 ms): the first tick is tick 4.
    b.iot_op_at(50 * MS - PDP8I_MEMORY_CYCLE, 0o6137, 0);
    assert_eq!(b.next_event_time(), Some(66_666_666));
}

#[test]
fn ceci_interrupts_and_cscf_skips_and_clears() {
    let mut b = Bench::new(LineClock::new());
    assert_eq!(b.iot_op(0o6137, 0o1234), IotResult::unchanged(0o1234));
    assert!(b.device().clock_enabled() && b.device().interrupt_enabled());
    assert!(!b.interrupt_requested());
    // CSCF with the flag clear: no skip.
    assert!(!b.iot_op(0o6133, 0).skip);
    b.advance_to(16_666_666);
    assert!(b.device().flag() && b.interrupt_requested());
    // CSCF: skip, flag and request cleared, AC untouched.
    assert_eq!(
        b.iot_op(0o6133, 0o77),
        IotResult {
            ac: 0o77,
            skip: true
        }
    );
    assert!(!b.device().flag() && !b.interrupt_requested());
    assert!(!b.iot_op(0o6133, 0).skip);
    // CECI clears a set flag.
    b.advance_to(33_333_333);
    assert!(b.interrupt_requested());
    b.iot_op(0o6137, 0);
    assert!(!b.device().flag() && !b.interrupt_requested());
}

#[test]
fn with_the_interrupt_disabled_the_flag_still_sets_but_requests_nothing() {
    let mut b = Bench::new(LineClock::new());
    // 6136: clock only.
    b.iot_op(0o6136, 0);
    assert!(b.device().clock_enabled() && !b.device().interrupt_enabled());
    b.advance_to(20 * MS);
    assert!(b.device().flag() && !b.interrupt_requested());
    assert!(!b.device().interrupt_condition());
    // The polling program sees it with CSCF.
    assert!(b.iot_op(0o6133, 0).skip);
    b.advance_to(40 * MS);
    assert!(b.device().flag());
    // 6131 enables the interrupt: the set flag requests at once.
    b.iot_op(0o6131, 0);
    assert!(b.interrupt_requested());
}

#[test]
fn ccff_clears_and_stops_the_clock() {
    let mut b = Bench::new(LineClock::new());
    b.iot_op(0o6137, 0);
    b.advance_to(20 * MS);
    assert!(b.interrupt_requested());
    b.iot_op(0o6132, 0o5);
    assert!(!b.device().flag() && !b.device().clock_enabled());
    assert!(!b.device().interrupt_enabled() && !b.interrupt_requested());
    assert_eq!(b.next_event_time(), None);
    b.advance_to(SECOND);
    assert!(!b.device().flag());
    assert_eq!(b.device().ticks(), 1);
}

#[test]
fn undefined_codes_do_nothing() {
    let mut b = Bench::new(LineClock::new());
    for op in [0o6130, 0o6134, 0o6135] {
        assert_eq!(b.iot_op(op, 0o4321), IotResult::unchanged(0o4321));
        assert!(!b.device().clock_enabled() && !b.device().interrupt_enabled());
    }
}

#[test]
fn missed_ticks_are_counted_and_initialize_stops_everything() {
    let mut b = Bench::new(LineClock::new());
    b.iot_op(0o6137, 0);
    b.advance_to(100 * MS);
    // Six ticks, the program cleared none of them: five were missed.
    assert_eq!((b.device().ticks(), b.device().missed_ticks()), (6, 5));
    b.initialize();
    assert!(!b.device().flag() && !b.device().clock_enabled());
    assert!(!b.device().interrupt_enabled() && !b.interrupt_requested());
    assert_eq!(b.next_event_time(), None);
}

proptest! {
    #[test]
    fn random_iots_keep_the_flag_and_line_consistent(
        hz in prop_oneof![Just(50u32), Just(60u32)],
        ops in proptest::collection::vec((0u8..8, 0u64..40 * MS, any::<bool>()), 0..80),
    ) {
        let mut b = Bench::new(LineClock::with_frequency(hz));
        for (pulses, wait, init) in ops {
            if init {
                b.initialize();
            } else {
                b.iot(0o13, pulses, 0o1111);
            }
            b.spend(wait);
            let c = b.device();
            prop_assert_eq!(b.interrupt_requested(), c.flag() && c.interrupt_enabled());
            prop_assert_eq!(b.next_event_time().is_some(), c.clock_enabled());
            if let Some(t) = b.next_event_time() {
                prop_assert!(t > b.now());
                prop_assert!(t - b.now() <= SECOND / u64::from(hz) + 1);
            }
        }
    }
}
