use super::*;
use crate::devices::bench::{Bench, PDP8I_MEMORY_CYCLE};
use crate::devices::minicpu::{MiniCpu, RIM_HIGH_SPEED};
use proptest::prelude::*;

const PULSE: Nanos = PDP8I_MEMORY_CYCLE;

fn reader_with(tape: Vec<u8>) -> Bench<HighSpeedReader> {
    let mut b = Bench::new(HighSpeedReader::new());
    b.with_bus(|r, bus| r.load_tape(tape, bus));
    b
}

// ----- reader -----

#[test]
fn frame_times_add_up_to_exactly_one_second_per_300_frames() {
    // 10^9 / 300 = 3 333 333.33…: floor differences give 3 333 333, 3 333 333, 3 333 334.
    let first: Vec<_> = (0..6).map(HighSpeedReader::frame_time).collect();
    assert_eq!(
        first,
        [
            3_333_333, 3_333_333, 3_333_334, 3_333_333, 3_333_333, 3_333_334
        ]
    );
    let total: Nanos = (0..300).map(HighSpeedReader::frame_time).sum();
    assert_eq!(total, SECOND);
    let later: Nanos = (300_000..300_300).map(HighSpeedReader::frame_time).sum();
    assert_eq!(later, SECOND);
}

#[test]
fn rfc_fetches_rsf_skips_rrb_reads_and_clears() {
    let mut b = reader_with(vec![0o123, 0o377]);
    // RFC at 0: pulse at 1.5 µs, frame 0 arrives 3 333 333 ns later.
    assert_eq!(b.iot_op(0o6014, 0o7000), IotResult::unchanged(0o7000));
    assert!(!b.iot_op(0o6011, 0).skip);
    assert_eq!(b.due_time(TOKEN_FRAME), Some(PULSE + 3_333_333));
    b.advance_to(PULSE + 3_333_332);
    assert!(!b.device().flag() && !b.interrupt_requested());
    b.advance_to(PULSE + 3_333_333);
    assert!(b.device().flag() && b.interrupt_requested());
    assert_eq!(b.device().position(), 1);
    assert!(b.iot_op(0o6011, 0).skip);
    // RRB ORs the buffer into AC and clears the flag.
    assert_eq!(
        b.iot_op(0o6012, 0o7000),
        IotResult {
            ac: 0o7123,
            skip: false
        }
    );
    assert!(!b.device().flag() && !b.interrupt_requested());
    // RRB again: the buffer is still there.
    assert_eq!(b.iot_op(0o6012, 0).ac, 0o123);
    // 6016: read, then fetch the next frame.
    let pulse = b.next_pulse_time();
    assert_eq!(b.iot_op(0o6016, 0).ac, 0o123);
    b.advance_to(pulse + 3_333_333);
    assert_eq!(b.device().buffer(), 0o377);
    // 6013: skip, then read and clear. 6015: skip and fetch (nothing left: waits for tape).
    assert_eq!(
        b.iot_op(0o6013, 0),
        IotResult {
            ac: 0o377,
            skip: true
        }
    );
    assert!(!b.iot_op(0o6015, 0).skip);
    assert!(b.device().fetch_pending());
    // End of tape: the flag never rises again.
    b.advance_to(SECOND);
    assert!(!b.device().flag());
    assert_eq!(b.next_event_time(), None);
    // A new tape serves the waiting fetch one frame time after it is loaded.
    b.with_bus(|r, bus| r.load_tape(vec![0o44], bus));
    b.advance_to(SECOND + 3_333_333);
    assert_eq!((b.device().flag(), b.device().buffer()), (true, 0o44));
}

#[test]
fn code_6017_skips_reads_and_fetches() {
    let mut b = reader_with(vec![0o11, 0o22]);
    b.iot_op(0o6014, 0);
    b.advance_to(PULSE + 3_333_333);
    let pulse = b.next_pulse_time();
    assert_eq!(
        b.iot_op(0o6017, 0o100),
        IotResult {
            ac: 0o111,
            skip: true
        }
    );
    assert!(!b.device().flag() && !b.interrupt_requested());
    assert_eq!(b.due_time(TOKEN_FRAME), Some(pulse + 3_333_333));
    // With the flag clear, 6017 does not skip but still reads and fetches.
    b.advance_to(pulse + 3_333_333);
    b.iot_op(0o6012, 0);
    assert_eq!(
        b.iot_op(0o6017, 0),
        IotResult {
            ac: 0o22,
            skip: false
        }
    );
    assert!(b.device().fetch_pending());
}

#[test]
fn a_second_rfc_during_a_fetch_is_absorbed() {
    let mut b = reader_with(vec![1, 2, 3]);
    b.iot_op(0o6014, 0);
    b.iot_op(0o6014, 0);
    b.advance_to(SECOND);
    assert_eq!(b.device().position(), 1);
    assert_eq!(b.delivered().len(), 1);
}

#[test]
fn a_fast_program_reads_300_frames_in_one_second_plus_its_own_time() {
    // Each 6016 begins at the instruction boundary where the frame arrived.
    let tape: Vec<u8> = (0..300).map(|i| (i % 256) as u8).collect();
    let mut b = reader_with(tape.clone());
    let first_pulse = b.next_pulse_time();
    b.iot_op(0o6014, 0);
    let mut read = Vec::new();
    while let Some(at) = b.due_time(TOKEN_FRAME) {
        b.advance_to(at);
        read.push(b.iot_op(0o6016, 0).ac as u8);
    }
    assert_eq!(read, tape);
    let last = b.delivered().last().expect("frames").at;
    assert_eq!(last - first_pulse, SECOND + 299 * PULSE);
}

#[test]
fn high_speed_rim_loader_reads_every_frame_once() {
    let tape = vec![
        0o200, 0o200, 0o140, 0o00, 0o43, 0o21, 0o140, 0o01, 0o00, 0o07, 0o200,
    ];
    let mut b = reader_with(tape.clone());
    let mut cpu = MiniCpu::new();
    cpu.load(0o7756, &RIM_HIGH_SPEED);
    cpu.pc = 0o7756;
    let mut reads = Vec::new();
    let mut fetches = Vec::new();
    while b.now() < 100 * MILLISECOND {
        let op = cpu.mem[usize::from(cpu.pc)];
        let pulse = b.next_pulse_time();
        let had = b.device().position();
        cpu.step(&mut b);
        if op == 0o6014 || op == 0o6016 {
            fetches.push((pulse, had));
        }
        if op == 0o6016 {
            reads.push(b.device().buffer());
        }
    }
    assert_eq!(reads, tape);
    // 4000 = 4321 and 4001 = 0007.
    assert_eq!(cpu.mem[0o4000], 0o4321);
    assert_eq!(cpu.mem[0o4001], 0o0007);
    let arrivals: Vec<_> = b.delivered().iter().map(|d| d.at).collect();
    assert_eq!(arrivals.len(), tape.len());
    for (k, at) in arrivals.iter().enumerate() {
        let (pulse, position) = fetches[k];
        assert_eq!(position, k);
        assert_eq!(*at, pulse + HighSpeedReader::frame_time(k), "frame {k}");
    }
}

#[test]
fn reader_initialize_abandons_the_fetch_and_keeps_the_position() {
    let mut b = reader_with(vec![5, 6]);
    b.iot_op(0o6014, 0);
    b.advance_to(4 * MILLISECOND);
    assert!(b.device().flag());
    b.iot_op(0o6016, 0);
    b.initialize();
    assert!(!b.device().flag() && !b.device().fetch_pending());
    assert!(!b.interrupt_requested());
    b.advance_to(SECOND);
    assert_eq!(b.device().position(), 1);
    b.iot_op(0o6014, 0);
    b.advance_to(SECOND + 4 * MILLISECOND);
    assert_eq!(b.device().buffer(), 6);
}

// ----- punch -----

#[test]
fn pls_punches_and_raises_the_flag_20_ms_after_its_pulse() {
    let mut b = Bench::new(HighSpeedPunch::new());
    assert_eq!(b.iot_op(0o6026, 0o7301), IotResult::unchanged(0o7301));
    assert!(b.device().busy());
    b.advance_to(20 * MILLISECOND + PULSE - 1);
    assert!(!b.device().flag() && b.device().punched().is_empty());
    b.advance_to(20 * MILLISECOND + PULSE);
    assert!(b.device().flag() && b.interrupt_requested());
    assert_eq!(b.device().punched(), &[0o301]);
    assert!(b.iot_op(0o6021, 0).skip);
    // PPC leaves the flag set.
    b.iot_op(0o6024, 0o12);
    assert!(b.device().flag());
    // PCF clears it.
    b.iot_op(0o6022, 0);
    assert!(!b.device().flag() && !b.interrupt_requested());
    assert!(!b.iot_op(0o6021, 0).skip);
    b.advance_to(SECOND);
    // 6023: skip, then clear; 6027: skip, clear, punch.
    assert!(b.iot_op(0o6023, 0).skip);
    assert!(!b.device().flag());
    assert!(!b.iot_op(0o6027, 0o377).skip);
    b.advance_to(2 * SECOND);
    // 6025: skip (flag set) and punch, flag left set.
    assert!(b.iot_op(0o6025, 0o52).skip);
    assert!(b.device().flag() && b.interrupt_requested());
    b.advance_to(3 * SECOND);
    assert_eq!(
        b.device_mut().take_punched(),
        vec![0o301, 0o12, 0o377, 0o52]
    );
    assert_eq!(b.device().overruns(), 0);
}

#[test]
fn fifty_frames_take_one_second() {
    let mut b = Bench::new(HighSpeedPunch::new());
    let first_pulse = b.next_pulse_time();
    for k in 0..50u16 {
        b.iot_op(0o6026, k);
        let at = b.due_time(TOKEN_PUNCHED).expect("punching");
        b.advance_to(at);
    }
    assert_eq!(b.device().punched().len(), 50);
    let last = b.delivered().last().expect("frames").at;
    assert_eq!(last - first_pulse, SECOND + 49 * PULSE);
}

#[test]
fn punch_overrun_and_initialize() {
    let mut b = Bench::new(HighSpeedPunch::new());
    b.iot_op(0o6026, 1);
    b.iot_op(0o6026, 2);
    b.advance_to(SECOND);
    assert_eq!(b.device().punched(), &[2]);
    assert_eq!(b.device().overruns(), 1);
    b.iot_op(0o6026, 3);
    b.initialize();
    assert!(!b.device().flag() && !b.device().busy() && !b.interrupt_requested());
    b.advance_to(2 * SECOND);
    assert_eq!(b.device().punched(), &[2]);
}

proptest! {
    #[test]
    fn random_reader_iots_keep_flag_and_line_consistent(
        ops in proptest::collection::vec((0u8..8, 0u64..10 * MILLISECOND, 0u8..10), 0..80),
    ) {
        let mut b = reader_with(vec![1, 2, 3, 4, 5]);
        for (pulses, wait, extra) in ops {
            match extra {
                0 => b.initialize(),
                1 => b.with_bus(|r, bus| r.load_tape(vec![9; 3], bus)),
                _ => {
                    b.iot(0o01, pulses, 0o7000);
                }
            }
            b.spend(wait);
            let r = b.device();
            prop_assert_eq!(b.interrupt_requested(), r.flag());
            prop_assert!(r.position() <= 5);
        }
    }

    #[test]
    fn random_punch_iots_keep_flag_and_line_consistent(
        ops in proptest::collection::vec((0u8..8, 0u64..30 * MILLISECOND, any::<bool>()), 0..80),
    ) {
        let mut b = Bench::new(HighSpeedPunch::new());
        for (pulses, wait, init) in ops {
            if init {
                b.initialize();
            } else {
                b.iot(0o02, pulses, 0o7777);
            }
            b.spend(wait);
            prop_assert_eq!(b.interrupt_requested(), b.device().flag());
            prop_assert_eq!(b.next_event_time().is_some(), b.device().busy());
            prop_assert!(b.device().punched().iter().all(|&f| f == 0o377));
        }
    }
}
