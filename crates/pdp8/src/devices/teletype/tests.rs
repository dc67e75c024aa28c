use super::*;
use crate::devices::bench::{Bench, PDP8I_IOT_TIME, PDP8I_MEMORY_CYCLE};
use crate::devices::minicpu::{MiniCpu, RIM_LOW_SPEED};
use proptest::prelude::*;

const MS: Nanos = MILLISECOND;
const PULSE: Nanos = PDP8I_MEMORY_CYCLE;
const JMP: Nanos = 1_500;

fn bench() -> Bench<Teletype> {
    Bench::new(Teletype::new())
}

fn type_at(b: &mut Bench<Teletype>, t: Nanos, text: &str) {
    b.advance_to(t);
    b.with_bus(|tty, bus| tty.type_text(text, bus));
}

// ----- character conversion -----

#[test]
fn the_asr33_sends_upper_case_with_mark_parity() {
    assert_eq!(asr33_code('A'), Some(0o301));
    assert_eq!(asr33_code('a'), Some(0o301));
    assert_eq!(asr33_code('z'), Some(0o332));
    assert_eq!(asr33_code('0'), Some(0o260));
    assert_eq!(asr33_code(' '), Some(0o240));
    assert_eq!(asr33_code('\r'), Some(0o215));
    assert_eq!(asr33_code('{'), Some(0o333)); // folded to '['
    assert_eq!(asr33_code('\u{7f}'), Some(0o377)); // RUB OUT
    assert_eq!(asr33_code('é'), None);
}

#[test]
fn typed_text_turns_line_breaks_into_return() {
    let mut b = bench();
    let n = b.with_bus(|tty, bus| tty.type_text("a\nb\r\nñ", bus));
    assert_eq!(n, 4);
    assert_eq!(
        b.device().queue.iter().copied().collect::<Vec<_>>(),
        vec![0o301, 0o215, 0o302, 0o215]
    );
}

// ----- keyboard IOTs -----

#[test]
fn keyboard_iots_skip_clear_and_read_with_exact_times() {
    let mut b = bench();
    b.with_bus(|tty, bus| tty.queue_key(b'a', bus));
    // The frame started at 0 and arrives exactly one character time later.
    assert_eq!(b.due_time(TOKEN_LINE), Some(100 * MS));
    // KSF at 50 ms: no skip, AC untouched, no interrupt.
    let r = b.iot_op_at(50 * MS, 0o6031, 0o1234);
    assert_eq!(
        r,
        IotResult {
            ac: 0o1234,
            skip: false
        }
    );
    assert!(!b.interrupt_requested());
    b.advance_to(100 * MS - 1);
    assert!(!b.device().keyboard_flag());
    b.advance_to(100 * MS);
    assert!(b.device().keyboard_flag() && b.interrupt_requested());
    assert_eq!(b.device().keyboard_buffer(), 0o301);
    // KSF skips; KRS ORs the buffer in and leaves the flag.
    assert!(b.iot_op(0o6031, 0).skip);
    let r = b.iot_op(0o6034, 0o4000);
    assert_eq!(
        r,
        IotResult {
            ac: 0o4301,
            skip: false
        }
    );
    assert!(b.device().keyboard_flag() && b.interrupt_requested());
    // KCC clears AC and the flag.
    let r = b.iot_op(0o6032, 0o1234);
    assert_eq!(r, IotResult { ac: 0, skip: false });
    assert!(!b.device().keyboard_flag() && !b.interrupt_requested());
    // KRS still reads the (static) buffer.
    assert_eq!(b.iot_op(0o6034, 0).ac, 0o301);
}

#[test]
fn krb_replaces_the_accumulator_and_clears_the_flag() {
    let mut b = bench();
    b.with_bus(|tty, bus| tty.queue_key(b'Q', bus));
    b.advance_to(100 * MS);
    let r = b.iot_op(0o6036, 0o7777);
    assert_eq!(
        r,
        IotResult {
            ac: 0o321,
            skip: false
        }
    );
    assert!(!b.device().keyboard_flag() && !b.interrupt_requested());
}

#[test]
fn combined_keyboard_codes_do_skip_then_clear_then_read() {
    let mut b = bench();
    b.with_bus(|tty, bus| tty.type_text("ABC", bus));
    // 6033: skip (flag was set at IOP1), then clear AC and flag.
    b.advance_to(100 * MS);
    assert_eq!(b.iot_op(0o6033, 0o55), IotResult { ac: 0, skip: true });
    assert!(!b.device().keyboard_flag());
    // 6033 with the flag clear: no skip, AC still cleared.
    assert_eq!(b.iot_op(0o6033, 0o55), IotResult { ac: 0, skip: false });
    // 'B' started at the first 6033's pulse (100 ms + 1.5 µs) and arrives 100 ms later.
    b.advance_to(200 * MS + PULSE);
    // 6035 on the 8/I: skip and OR the buffer (no KIE on the KL8/I).
    assert_eq!(
        b.iot_op(0o6035, 0o4000),
        IotResult {
            ac: 0o4302,
            skip: true
        }
    );
    assert!(b.device().keyboard_flag());
    // 6037: skip, clear, read.
    assert_eq!(
        b.iot_op(0o6037, 0o4000),
        IotResult {
            ac: 0o302,
            skip: true
        }
    );
    assert!(!b.device().keyboard_flag() && !b.interrupt_requested());
    // 6030 issues no pulse: nothing happens.
    b.advance_to(400 * MS);
    assert!(b.device().keyboard_flag());
    assert_eq!(b.iot_op(0o6030, 0o1234), IotResult::unchanged(0o1234));
    assert!(b.device().keyboard_flag());
}

// ----- keyboard pacing -----

#[test]
fn polite_typist_waits_for_each_read() {
    let mut b = bench();
    type_at(&mut b, 0, "abc");
    // 'A' arrives at 100 ms; the program reads it at 150 ms.
    b.advance_to(100 * MS);
    assert_eq!(b.device().keyboard_buffer(), 0o301);
    b.advance_to(150 * MS);
    assert_eq!(b.iot_op(0o6036, 0).ac, 0o301);
    // 'B' starts at the KRB's pulse: 150 ms + 1.5 µs, and arrives 100 ms after that.
    b.advance_to(250 * MS + PULSE - 1);
    assert!(!b.device().keyboard_flag());
    b.advance_to(250 * MS + PULSE);
    assert!(b.device().keyboard_flag());
    assert_eq!(b.device().keyboard_buffer(), 0o302);
    // Unread, 'C' waits however long the program takes.
    b.advance_to(400 * MS);
    assert_eq!(b.device().keyboard_buffer(), 0o302);
    assert_eq!(b.due_time(TOKEN_LINE), None);
    assert_eq!(b.iot_op(0o6036, 0).ac, 0o302);
    b.advance_to(500 * MS + PULSE);
    assert_eq!(b.device().keyboard_buffer(), 0o303);
    assert_eq!(b.device().keyboard_overruns(), 0);
    let arrivals: Vec<_> = b.delivered().iter().map(|d| d.at).collect();
    assert_eq!(arrivals, vec![100 * MS, 250 * MS + PULSE, 500 * MS + PULSE]);
}

#[test]
fn overrun_pacing_sends_ten_per_second_and_counts_lost_characters() {
    let mut b = bench();
    b.with_bus(|tty, bus| tty.set_pacing(KeyboardPacing::Overrun, bus));
    type_at(&mut b, 0, "abc");
    b.advance_to(150 * MS);
    // The program reads 'A' at 150 ms; 'B' is already on the line and keeps its time.
    assert_eq!(b.iot_op(0o6036, 0).ac, 0o301);
    b.advance_to(1_000 * MS);
    let arrivals: Vec<_> = b.delivered().iter().map(|d| d.at).collect();
    assert_eq!(arrivals, vec![100 * MS, 200 * MS, 300 * MS]);
    // 'B' was never read before 'C' overwrote it.
    assert_eq!(b.device().keyboard_buffer(), 0o303);
    assert_eq!(b.device().keyboard_overruns(), 1);
}

#[test]
fn initialize_keeps_queued_input_and_the_100_ms_spacing() {
    let mut b = bench();
    type_at(&mut b, 0, "ab");
    b.advance_to(50 * MS);
    b.initialize();
    // 'A' was on the line: dropped from the line, kept in the queue, resent no sooner than
    // 100 ms after its first start: 100 ms to 200 ms.
    assert_eq!(b.device().queued_input(), 2);
    assert_eq!(b.due_time(TOKEN_LINE), Some(200 * MS));
    b.advance_to(200 * MS);
    assert_eq!(b.device().keyboard_buffer(), 0o301);
    assert_eq!(b.device().queued_input(), 1);
}

#[test]
fn input_wanted_and_waking_the_host() {
    let mut b = bench();
    b.device_mut().set_wake_on_input(true);
    // Nothing queued, but the program has not asked for anything yet.
    assert!(!b.device().input_wanted());
    // A KSF finding nothing wakes the host once, not on every pass of the loop.
    assert!(!b.iot_op(0o6031, 0).skip);
    assert!(b.device().input_wanted());
    assert!(b.take_stop());
    b.iot_op(0o6031, 0);
    assert!(!b.take_stop());
    b.with_bus(|tty, bus| tty.queue_key(b'X', bus));
    assert!(!b.device().input_wanted());
    let arrival = b.due_time(TOKEN_LINE).expect("on the line");
    b.advance_to(arrival);
    assert!(!b.device().input_wanted());
    // The KRB that takes the last character wakes the host again.
    b.iot_op(0o6036, 0);
    assert!(b.device().input_wanted());
    assert!(b.take_stop());
    b.iot_op(0o6031, 0);
    assert!(!b.take_stop());
}

// ----- printer -----

#[test]
fn tls_prints_and_raises_the_flag_exactly_100_ms_after_its_pulse() {
    let mut b = bench();
    let r = b.iot_op(0o6046, 0o7301);
    assert_eq!(
        r,
        IotResult {
            ac: 0o7301,
            skip: false
        }
    );
    assert!(b.device().printer_busy() && !b.device().printer_flag());
    b.advance_to(100 * MS + PULSE - 1);
    assert!(!b.device().printer_flag() && !b.interrupt_requested());
    b.advance_to(100 * MS + PULSE);
    assert!(b.device().printer_flag() && b.interrupt_requested());
    assert_eq!(
        b.device_mut().take_printed(),
        vec![PrintedChar {
            at: 100 * MS + PULSE,
            code: 0o301
        }]
    );
    // TSF skips; TCF clears the flag and the interrupt.
    assert!(b.iot_op(0o6041, 0).skip);
    assert_eq!(b.iot_op(0o6042, 0o17), IotResult::unchanged(0o17));
    assert!(!b.device().printer_flag() && !b.interrupt_requested());
    assert!(!b.iot_op(0o6041, 0).skip);
}

#[test]
fn tpc_leaves_the_flag_set_and_combined_printer_codes() {
    let mut b = bench();
    b.iot_op(0o6046, 0o215);
    b.advance_to(200 * MS);
    // TPC: the flag stays set while the next character prints.
    b.iot_op(0o6044, 0o212);
    assert!(b.device().printer_flag() && b.interrupt_requested());
    // 6045 on the 8/I: skip (flag set) and print (flag still set).
    b.advance_to(400 * MS);
    assert!(b.iot_op(0o6045, 0o240).skip);
    assert!(b.device().printer_flag());
    // 6043: skip, then clear.
    b.advance_to(600 * MS);
    assert_eq!(b.iot_op(0o6043, 5), IotResult { ac: 5, skip: true });
    assert!(!b.device().printer_flag());
    // 6047: no skip (flag clear), clear, print.
    assert!(!b.iot_op(0o6047, 0o301).skip);
    // 6040 on the 8/I issues no pulse: no flag.
    b.iot_op(0o6040, 0);
    assert!(!b.device().printer_flag());
    b.advance_to(1_000 * MS);
    assert_eq!(
        b.device_mut().take_output(),
        vec![0o215, 0o212, 0o240, 0o301]
    );
    assert_eq!(b.device().printer_overruns(), 0);
}

#[test]
fn ten_characters_back_to_back_take_one_second_plus_the_programs_time() {
    // Ideal program: each TLS begins at the instruction boundary where the flag rose, so the
    // only program time is the 1.5 µs from each TLS's start to its pulses.
    let mut b = bench();
    let first_pulse = b.next_pulse_time();
    for k in 0..10u8 {
        b.iot_op(0o6046, u16::from(0o260 + k));
        let flag_at = b.due_time(TOKEN_PRINT).expect("printing");
        b.advance_to(flag_at);
    }
    let printed = b.device_mut().take_printed();
    let times: Vec<_> = printed.iter().map(|p| p.at).collect();
    let expected: Vec<_> = (1..=10).map(|k| k * (100 * MS + PULSE)).collect();
    assert_eq!(times, expected);
    assert_eq!(times[9] - first_pulse, 1_000 * MS + 9 * PULSE);
    assert_eq!(
        printed.iter().map(|p| p.code).collect::<Vec<_>>(),
        (0o260..0o272).collect::<Vec<u8>>()
    );
}

#[test]
fn ten_characters_with_a_tsf_loop_take_exactly_the_computed_time() {
    // TLS; TSF; JMP .-1; TLS ... The TSF/JMP loop has a 5.75 µs period starting 4.25 µs after
    // the TLS; the flag (TLS start + 100.0015 ms) is seen by the first TSF starting at or after
    // it: 4.25 µs + 17 391 × 5.75 µs = 100.0025 ms, and the next TLS begins 4.25 µs later, so
    // each character costs exactly 100.006 75 ms.
    let mut b = bench();
    let mut tls_starts = Vec::new();
    for k in 0..10u8 {
        tls_starts.push(b.now());
        b.iot_op(0o6046, u16::from(0o301 + k));
        let seen = b
            .wait_for_skip(0o6041, 0, JMP, 2 * 1_000 * MS)
            .expect("flag");
        assert_eq!(seen - tls_starts[usize::from(k)], 100_002_500);
    }
    let expected: Vec<_> = (0..10).map(|k| k * 100_006_750).collect();
    assert_eq!(tls_starts, expected);
    let last = b
        .device()
        .pending_output()
        .last()
        .copied()
        .expect("printed");
    assert_eq!(last.at, 9 * 100_006_750 + PULSE + 100 * MS);
    assert_eq!(last.at, 1_000_062_250);
}

#[test]
fn a_tpc_during_printing_restarts_the_character() {
    let mut b = bench();
    b.iot_op(0o6046, 0o301);
    b.advance_to(50 * MS);
    b.iot_op(0o6044, 0o302);
    b.advance_to(1_000 * MS);
    assert_eq!(
        b.device_mut().take_printed(),
        vec![PrintedChar {
            at: 150 * MS + PULSE,
            code: 0o302
        }]
    );
    assert_eq!(b.device().printer_overruns(), 1);
}

#[test]
fn wake_on_output_and_the_punch() {
    let mut b = bench();
    b.iot_op(0o6046, 0o301);
    b.advance_to(200 * MS);
    assert!(!b.take_stop());
    b.device_mut().set_wake_on_output(true);
    b.device_mut().set_punch_on(true);
    b.iot_op(0o6046, 0o7215);
    b.advance_to(300 * MS + 2 * PULSE);
    assert!(b.take_stop());
    assert_eq!(b.device_mut().take_punched(), vec![0o215]);
    assert_eq!(b.device_mut().take_output(), vec![0o301, 0o215]);
}

#[test]
fn keyboard_and_printer_share_one_interrupt_request() {
    let mut b = bench();
    b.with_bus(|tty, bus| tty.queue_key(b'A', bus));
    b.iot_op(0o6046, 0o301);
    b.advance_to(200 * MS);
    assert!(b.device().keyboard_flag() && b.device().printer_flag());
    b.iot_op(0o6042, 0);
    assert!(b.interrupt_requested());
    b.iot_op(0o6032, 0);
    assert!(!b.interrupt_requested());
}

#[test]
fn initialize_clears_flags_and_stops_the_printer() {
    let mut b = bench();
    b.with_bus(|tty, bus| tty.queue_key(b'A', bus));
    b.advance_to(100 * MS);
    b.iot_op(0o6046, 0o301);
    b.advance_to(150 * MS);
    b.initialize();
    assert!(!b.device().keyboard_flag() && !b.device().printer_flag());
    assert!(!b.device().printer_busy() && !b.interrupt_requested());
    b.advance_to(1_000 * MS);
    assert!(b.device().pending_output().is_empty());
    assert!(!b.device().printer_flag());
}

// ----- KL8-E variant -----

#[test]
fn the_kl8e_adds_kcf_kie_tfl_and_tsk() {
    let mut b = Bench::new(Teletype::with_variant(Kl8Variant::Kl8E));
    // TFL 6040 sets the printer flag; TSK 6045 skips on an interrupt request.
    b.iot_op(0o6040, 0);
    assert!(b.device().printer_flag() && b.interrupt_requested());
    assert_eq!(
        b.iot_op(0o6045, 0o12),
        IotResult {
            ac: 0o12,
            skip: true
        }
    );
    // KIE 6035 with AC bit 11 clear: the flag stays but requests nothing.
    assert_eq!(b.iot_op(0o6035, 0o7776), IotResult::unchanged(0o7776));
    assert!(b.device().printer_flag() && !b.interrupt_requested());
    assert!(!b.iot_op(0o6045, 0).skip);
    b.iot_op(0o6035, 1);
    assert!(b.interrupt_requested());
    // KCF 6030 clears the keyboard flag and leaves AC alone.
    b.with_bus(|tty, bus| tty.queue_key(b'A', bus));
    let arrival = b.due_time(TOKEN_LINE).expect("on the line");
    b.advance_to(arrival);
    assert!(b.device().keyboard_flag());
    assert_eq!(b.iot_op(0o6030, 0o1234), IotResult::unchanged(0o1234));
    assert!(!b.device().keyboard_flag());
    // Initialize turns the enable back on.
    b.iot_op(0o6035, 0);
    b.initialize();
    assert!(b.device().interrupt_enable());
}

// ----- the low-speed reader -----

/// A small RIM tape: leader, 0100 = 1234, 0101 = 7777, 0177 = 0001, trailer.
fn rim_tape() -> Vec<u8> {
    vec![
        0o200, 0o200, 0o200, // leader
        0o101, 0o00, 0o12, 0o34, // 0100: 1234
        0o101, 0o01, 0o77, 0o77, // 0101: 7777
        0o101, 0o77, 0o00, 0o01, // 0177: 0001
        0o200, 0o200, // trailer
    ]
}

struct LoaderRun {
    cpu: MiniCpu,
    /// The buffer contents each KRB/KRS read, in order.
    reads: Vec<u8>,
    /// The pulse time of every KCC/KRB (each asks the reader for the next frame).
    requests: Vec<Nanos>,
    /// When each frame arrived.
    arrivals: Vec<Nanos>,
}

/// Runs the RIM loader from 7756 at `start` until `until`.
fn run_rim(b: &mut Bench<Teletype>, start: Nanos, until: Nanos) -> LoaderRun {
    let mut cpu = MiniCpu::new();
    cpu.load(0o7756, &RIM_LOW_SPEED);
    cpu.pc = 0o7756;
    b.advance_to(start);
    let mut reads = Vec::new();
    let mut requests = Vec::new();
    while b.now() < until && !cpu.halted {
        let op = cpu.mem[usize::from(cpu.pc)];
        let pulse = b.next_pulse_time();
        cpu.step(b);
        if op == 0o6032 || op == 0o6036 {
            requests.push(pulse);
        }
        if op == 0o6034 || op == 0o6036 {
            reads.push(b.device().keyboard_buffer());
        }
    }
    let arrivals = b.delivered().iter().map(|d| d.at).collect();
    LoaderRun {
        cpu,
        reads,
        requests,
        arrivals,
    }
}

fn check_rim_run(run: &LoaderRun, tape: &[u8]) {
    assert_eq!(run.reads, tape, "every frame read exactly once, in order");
    assert_eq!(run.arrivals.len(), tape.len());
    assert_eq!(run.cpu.mem[0o100], 0o1234);
    assert_eq!(run.cpu.mem[0o101], 0o7777);
    assert_eq!(run.cpu.mem[0o177], 0o0001);
}

#[test]
fn rim_loader_reads_every_frame_once_when_the_reader_is_already_running() {
    let tape = rim_tape();
    let mut b = bench();
    b.with_bus(|tty, bus| {
        tty.load_reader_tape(tape.clone(), bus);
        tty.set_reader_on(true, bus);
    });
    // Nothing is sent until the program asks (no KCC yet).
    assert_eq!(b.due_time(TOKEN_LINE), None);
    let run = run_rim(&mut b, 10 * MS, 3_000 * MS);
    check_rim_run(&run, &tape);
    // Each frame arrives exactly 100 ms after the KCC/KRB that asked for it.
    for (k, arrival) in run.arrivals.iter().enumerate() {
        assert_eq!(*arrival, run.requests[k] + 100 * MS, "frame {k}");
    }
    // The first request is the KCC at 7756: 10 ms + 1.5 µs.
    assert_eq!(run.arrivals[0], 110 * MS + PULSE);
    // The end of the tape: the flag never rises again.
    assert_eq!(b.device().reader_remaining(), 0);
    assert!(!b.device().keyboard_flag());
    assert_eq!(b.next_event_time(), None);
}

#[test]
fn rim_loader_reads_every_frame_once_when_the_reader_is_started_late() {
    let tape = rim_tape();
    let mut b = bench();
    b.with_bus(|tty, bus| tty.load_reader_tape(tape.clone(), bus));
    // The program starts at 0 and spins on KSF; the operator starts the reader at 250 ms.
    let mut cpu_run = run_rim(&mut b, 0, 250 * MS);
    assert!(cpu_run.reads.is_empty() && b.device().reader_run_requested());
    let on_at = b.now();
    b.with_bus(|tty, bus| tty.set_reader_on(true, bus));
    let more = {
        // Continue the same processor from where it stopped.
        let mut reads = Vec::new();
        let mut requests = Vec::new();
        while b.now() < 3_000 * MS {
            let op = cpu_run.cpu.mem[usize::from(cpu_run.cpu.pc)];
            let pulse = b.next_pulse_time();
            cpu_run.cpu.step(&mut b);
            if op == 0o6032 || op == 0o6036 {
                requests.push(pulse);
            }
            if op == 0o6034 || op == 0o6036 {
                reads.push(b.device().keyboard_buffer());
            }
        }
        (reads, requests)
    };
    cpu_run.reads = more.0;
    cpu_run.arrivals = b.delivered().iter().map(|d| d.at).collect();
    check_rim_run(&cpu_run, &tape);
    // First frame: 100 ms after the reader was started.
    assert_eq!(cpu_run.arrivals[0], on_at + 100 * MS);
    // Later frames: 100 ms after each KRB/KCC.
    for (k, arrival) in cpu_run.arrivals.iter().enumerate().skip(1) {
        assert_eq!(*arrival, more.1[k - 1] + 100 * MS, "frame {k}");
    }
}

#[test]
fn bin_loader_iot_sequence_reads_every_frame_once_at_ten_per_second() {
    // BIN format: leader, origin 0200, words 0001 and 0002, checksum, trailer.
    let tape: Vec<u8> = vec![
        0o200, 0o200, 0o102, 0o00, 0o00, 0o01, 0o00, 0o02, 0o01, 0o05, 0o200, 0o200,
    ];
    let mut b = bench();
    b.with_bus(|tty, bus| {
        tty.load_reader_tape(tape.clone(), bus);
        tty.set_reader_on(true, bus);
    });
    b.advance_to(5 * MS);
    // BEGIN: KCC; RFC (the high-speed reader, absent here: a no-op); some set-up (9 instr.).
    let kcc_pulse = b.next_pulse_time();
    b.iot_op(0o6032, 0);
    b.iot_op(0o6014, 0);
    b.spend(9 * 1_500);
    let mut reads = Vec::new();
    let mut krb_pulses = Vec::new();
    // READ: KSF; JMP .-1; KRB; DCA CHAR; TAD CHAR; JMP I READ, then ~20 µs of processing.
    while b.wait_for_skip(0o6031, 0, JMP, 3_000 * MS).is_some() {
        krb_pulses.push(b.next_pulse_time());
        reads.push(b.iot_op(0o6036, 0).ac as u8);
        b.spend(3_000 + 3_000 + 3_000 + 20_000);
    }
    assert_eq!(reads, tape);
    let arrivals: Vec<_> = b.delivered().iter().map(|d| d.at).collect();
    assert_eq!(arrivals.len(), tape.len());
    assert_eq!(arrivals[0], kcc_pulse + 100 * MS);
    for k in 1..tape.len() {
        assert_eq!(arrivals[k], krb_pulses[k - 1] + 100 * MS, "frame {k}");
    }
    // The reader paces the loader at (just under) 10 frames/s.
    let total = arrivals[tape.len() - 1] - arrivals[0];
    assert!((1_100 * MS..1_101 * MS).contains(&total), "{total}");
}

#[test]
fn initialize_abandons_a_frame_in_flight_but_keeps_the_tape_position() {
    let mut b = bench();
    b.with_bus(|tty, bus| {
        tty.load_reader_tape(vec![1, 2, 3], bus);
        tty.set_reader_on(true, bus);
    });
    b.iot_op(0o6032, 0);
    b.advance_to(100 * MS + PULSE);
    assert_eq!(b.device().keyboard_buffer(), 1);
    b.iot_op(0o6036, 0); // asks for frame 2
    b.advance_to(150 * MS);
    b.initialize();
    assert_eq!(b.device().reader_position(), 1);
    assert!(!b.device().reader_run_requested());
    b.advance_to(400 * MS);
    assert_eq!(b.next_event_time(), None);
    assert!(!b.device().keyboard_flag());
    // The next KCC reads frame 2 again from the start.
    b.iot_op(0o6032, 0);
    b.advance_to(500 * MS + PULSE - 1);
    assert!(!b.device().keyboard_flag());
    b.advance_to(500 * MS + PULSE);
    assert_eq!(b.device().keyboard_buffer(), 2);
}

#[test]
fn turning_the_reader_off_stops_after_the_frame_on_the_line() {
    let mut b = bench();
    b.with_bus(|tty, bus| {
        tty.load_reader_tape(vec![7, 8], bus);
        tty.set_reader_on(true, bus);
    });
    b.iot_op(0o6032, 0);
    b.advance_to(50 * MS);
    b.with_bus(|tty, bus| tty.set_reader_on(false, bus));
    b.advance_to(100 * MS + PULSE);
    assert_eq!(b.device().keyboard_buffer(), 7);
    b.iot_op(0o6036, 0);
    b.advance_to(1_000 * MS);
    assert_eq!(b.device().reader_position(), 1);
    // On again: the outstanding KRB request is served 100 ms later.
    b.with_bus(|tty, bus| tty.set_reader_on(true, bus));
    b.advance_to(1_100 * MS);
    assert_eq!(b.device().keyboard_buffer(), 8);
}

#[test]
fn a_new_tape_or_cleared_input_does_not_lose_the_next_frame() {
    let mut b = bench();
    b.with_bus(|tty, bus| {
        tty.load_reader_tape(vec![1, 2], bus);
        tty.set_reader_on(true, bus);
    });
    b.iot_op(0o6032, 0);
    b.advance_to(50 * MS);
    // Frame 1 of the old tape is on the line; the new tape starts at its own frame 0.
    b.with_bus(|tty, bus| tty.load_reader_tape(vec![7, 8], bus));
    b.advance_to(100 * MS + PULSE);
    assert_eq!(b.device().keyboard_buffer(), 1);
    assert_eq!(b.device().reader_position(), 0);
    b.iot_op(0o6036, 0);
    b.advance_to(300 * MS);
    assert_eq!(b.device().keyboard_buffer(), 7);
    // The same for typed input.
    b.with_bus(|tty, bus| {
        tty.set_reader_on(false, bus);
        tty.type_text("AB", bus);
    });
    b.iot_op(0o6032, 0);
    b.device_mut().clear_queued_input();
    b.with_bus(|tty, bus| tty.type_text("C", bus));
    b.advance_to(400 * MS + 2 * PULSE + 4_250);
    assert_eq!(b.device().keyboard_buffer(), 0o301);
    assert_eq!(b.device().queued_input(), 1);
    // The polite typist waits for the read of 'A' before sending 'C'.
    assert_eq!(b.due_time(TOKEN_LINE), None);
    b.iot_op(0o6036, 0);
    b.advance_to(600 * MS);
    assert_eq!(b.device().keyboard_buffer(), 0o303);
}

// ----- properties -----

#[derive(Debug, Clone)]
enum Op {
    Iot(u8, u8, u16),
    Wait(Nanos),
    Key(u8),
    Reader(bool),
    Tape(Vec<u8>),
    Pacing(bool),
    Initialize,
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        4 => (prop_oneof![Just(3u8), Just(4u8)], 0u8..8, 0u16..0o10000)
            .prop_map(|(c, p, a)| Op::Iot(c, p, a)),
        3 => (0u64..300 * MS).prop_map(Op::Wait),
        1 => any::<u8>().prop_map(Op::Key),
        1 => any::<bool>().prop_map(Op::Reader),
        1 => proptest::collection::vec(any::<u8>(), 0..5).prop_map(Op::Tape),
        1 => any::<bool>().prop_map(Op::Pacing),
        1 => Just(Op::Initialize),
    ]
}

proptest! {
    #[test]
    fn random_iots_keep_flags_and_the_interrupt_line_consistent(
        kl8e in any::<bool>(),
        ops in proptest::collection::vec(op(), 0..60),
    ) {
        let variant = if kl8e { Kl8Variant::Kl8E } else { Kl8Variant::Kl8I };
        let mut b = Bench::new(Teletype::with_variant(variant));
        for op in ops {
            match op {
                Op::Iot(code, pulses, ac) => {
                    let r = b.iot(code, pulses, ac);
                    prop_assert!(r.ac <= 0o7777);
                }
                Op::Wait(d) => b.spend(d),
                Op::Key(k) => b.with_bus(|t, bus| t.queue_key(k, bus)),
                Op::Reader(on) => b.with_bus(|t, bus| t.set_reader_on(on, bus)),
                Op::Tape(tape) => b.with_bus(|t, bus| t.load_reader_tape(tape, bus)),
                Op::Pacing(p) => b.with_bus(|t, bus| t.set_pacing(
                    if p { KeyboardPacing::Overrun } else { KeyboardPacing::Polite }, bus)),
                Op::Initialize => b.initialize(),
            }
            let t = b.device();
            let want = (t.keyboard_flag() || t.printer_flag()) && t.interrupt_enable();
            prop_assert_eq!(b.interrupt_requested(), want);
            prop_assert_eq!(t.interrupt_condition(), want);
            if variant == Kl8Variant::Kl8I {
                prop_assert!(t.interrupt_enable());
            }
            // A line event is pending exactly when a frame is on the line.
            prop_assert_eq!(b.due_time(TOKEN_LINE).is_some(), t.line.is_some());
            prop_assert_eq!(b.due_time(TOKEN_PRINT).is_some(), t.printing);
            let printed = t.pending_output();
            prop_assert!(printed.windows(2).all(|w| w[0].at <= w[1].at));
            prop_assert!(printed.iter().all(|p| p.at <= b.now()));
        }
    }
}

#[test]
fn iot_timing_constants_are_the_8i_ones() {
    assert_eq!((PDP8I_MEMORY_CYCLE, PDP8I_IOT_TIME), (1_500, 4_250));
}
