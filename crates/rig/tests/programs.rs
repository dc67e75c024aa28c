//! PAL-8 programs on the whole machine with the kinematic fake plant: motion counted by the
//! plant's truth and by the limit switches, contact during a collision, the pulse clock's tick
//! times, interrupt-driven motion, the A/D path, the scripted operator and determinism.
//!
//! Every expected value is worked out from the documented rules: 8/I times (1.5 µs per memory
//! cycle, 4.25 µs per IOT, IOP pulses 1.5 µs into the IOT), the rig's timing (ticks N × 100 µs
//! after the load pulse, physics steps at every multiple of 1 ms while the plant moves, 20 µs
//! conversions), and the fake's
//! geometry. The programs' common prologue `CLA CLL; TAD; 6316; CLA; TAD; 6304` puts the
//! interval-load pulses at 1.5 + 3 + 4.25 + 1.5 + 3 + 1.5 = 14.75 µs.

use pdp8::machine::StopReason;
use pdp8::time::{MILLISECOND, Nanos};
use rig::codes::RIG_CODES;
use rig::plant::{LIMIT_JAW_SHUT, LIMIT_X_MINUS};
use rig::{
    FakeConfig, KinematicPlant, Motor, OperatorPacing, PulseCount, Rect, RigEventKind, RigOptions,
    RigSystem, SessionStop, TranscriptEntry,
};

const MS: Nanos = MILLISECOND;
/// The interval-load pulse of the common prologue.
const LOAD: Nanos = 14_750;
/// The programs' tick period: 50 × 100 µs.
const T: Nanos = 5 * MS;

const DEFS: &str = include_str!("programs/rigdefs.pa");

struct Program {
    asm: pal8::Assembly,
}

impl Program {
    fn assemble(name: &str, text: &str) -> Program {
        let sources = [
            pal8::Source::new("rigdefs.pa", DEFS),
            pal8::Source::new(name, text),
        ];
        let asm = pal8::assemble(&sources, &pal8::Options::default());
        let errors: Vec<String> = asm.diagnostics.iter().map(|d| d.render()).collect();
        assert!(!asm.has_errors(), "{name}: {errors:?}");
        Program { asm }
    }

    fn symbol(&self, name: &str) -> u16 {
        self.asm
            .symbol(name)
            .unwrap_or_else(|| panic!("no symbol {name}"))
            .value
    }
}

fn plant_at(x: i32, y: i32, opening: i32) -> KinematicPlant {
    KinematicPlant::new(FakeConfig {
        x,
        y,
        opening,
        ..FakeConfig::default()
    })
}

fn recording() -> RigOptions {
    RigOptions {
        record_events: true,
        ..RigOptions::default()
    }
}

/// Builds the system, loads `program`, starts it at 0200 and runs until it halts (or `limit`).
fn run(
    program: &Program,
    plant: KinematicPlant,
    options: RigOptions,
    limit: Nanos,
) -> RigSystem<KinematicPlant> {
    let mut sys = RigSystem::new(plant, options);
    sys.load_image(&program.asm.image);
    sys.start(0o200);
    assert_eq!(
        sys.run_until(limit),
        StopReason::Halted,
        "the program halts"
    );
    sys
}

fn word(sys: &RigSystem<KinematicPlant>, program: &Program, name: &str) -> u16 {
    sys.machine().read(program.symbol(name))
}

fn tick_times(sys: &RigSystem<KinematicPlant>) -> Vec<Nanos> {
    sys.rig()
        .log()
        .iter()
        .filter(|e| e.kind == RigEventKind::Tick)
        .map(|e| e.at)
        .collect()
}

#[test]
fn the_rig_answers_its_codes_on_the_standard_system() {
    let sys = RigSystem::new(KinematicPlant::default(), RigOptions::default());
    for code in RIG_CODES {
        assert_eq!(sys.machine().device_on_code(code), Some(sys.rig.id()));
    }
}

#[test]
fn stepping_each_motor_100_pulses_moves_it_100_pulses_at_exact_tick_times() {
    let p = Program::assemble("steps.pa", include_str!("programs/steps.pa"));
    // Start (50, 50), opening 100: after 100 pulses (150, 150), opening 0 (jaw shut).
    let sys = run(&p, KinematicPlant::default(), recording(), 2_000 * MS);
    let plant = sys.plant();
    assert_eq!((plant.x(), plant.y(), plant.opening()), (150, 150, 0));
    for m in Motor::ALL {
        assert_eq!(
            sys.rig().pulses(m),
            PulseCount {
                issued: 100,
                lost: 0
            }
        );
    }
    assert_eq!(word(&sys, &p, "LIMS"), u16::from(LIMIT_JAW_SHUT));
    // 101 ticks (the last one only waited for), each exactly k × 5 ms after the load pulse.
    let expected: Vec<Nanos> = (1..=101).map(|k| LOAD + k * T).collect();
    assert_eq!(tick_times(&sys), expected);
    // The program halts a few instructions after the 101st tick, and well before a 102nd.
    let halt = sys.now();
    assert!(
        halt > LOAD + 101 * T && halt < LOAD + 101 * T + 50_000,
        "{halt}"
    );
    // One step after each tick with pulses, and none after that.
    assert_eq!(sys.rig().state().steps, 100);
    assert!(!sys.rig().state().stepping);
}

#[test]
fn driving_into_the_end_stop_loses_the_pulse_after_the_limit_closes() {
    let p = Program::assemble("limit.pa", include_str!("programs/limit.pa"));
    // From x = 5: ticks 1-5 reach x = 0; the limit is seen by the step 1 ms after tick 5, too
    // late for the check right after tick 5, so tick 6 pulses into the stop (lost) before the
    // program's check finds the limit closed.
    let sys = run(&p, plant_at(5, 50, 100), RigOptions::default(), 1_000 * MS);
    assert_eq!(sys.plant().x(), 0);
    assert_eq!(word(&sys, &p, "TICKS"), 6);
    assert_eq!(word(&sys, &p, "LIMS"), u16::from(LIMIT_X_MINUS));
    assert_eq!(
        sys.rig().pulses(Motor::X),
        PulseCount { issued: 6, lost: 1 }
    );
    assert_eq!(sys.plant().lost_pulses(), [1, 0, 0]);
}

#[test]
fn a_collision_raises_the_contact_flag_on_the_step_after_the_touching_pulse() {
    let p = Program::assemble("obstacle.pa", include_str!("programs/obstacle.pa"));
    // x = 500: the east finger's outer face is at 575; a wall from 595 is touched after 20
    // pulses (tick 20, at 100.01475 ms); the next step on the 1 ms grid, at 101 ms, closes
    // sensors 5-7 (0o340) and sets the flag.
    let mut plant = plant_at(500, 50, 100);
    plant.add_obstacle(Rect::new(595, 0, 620, 1500));
    let sys = run(&p, plant, recording(), 1_000 * MS);
    let flag_at = 101 * MS;
    assert_eq!(sys.rig().state().contact_flag_at, Some(flag_at));
    assert_eq!(word(&sys, &p, "TICKS"), 20);
    assert_eq!(word(&sys, &p, "SENS"), 0o340);
    assert_eq!(sys.plant().x(), 520);
    assert_eq!(
        sys.rig().pulses(Motor::X),
        PulseCount {
            issued: 20,
            lost: 0
        }
    );
    // The program sees the flag within one tick of it (in fact within its polling loop).
    let halt = sys.now();
    assert!(halt > flag_at && halt < flag_at + T, "{halt}");
    assert!(
        sys.rig()
            .log()
            .iter()
            .any(|e| e.at == flag_at && e.kind == RigEventKind::ContactFlag { closed: 0o340 })
    );
}

#[test]
fn interrupt_driven_motion_takes_one_interrupt_per_tick() {
    let p = Program::assemble("irq.pa", include_str!("programs/irq.pa"));
    let sys = run(&p, KinematicPlant::default(), recording(), 2_000 * MS);
    assert_eq!(word(&sys, &p, "DONE"), 1);
    assert_eq!(word(&sys, &p, "IRQS"), 100);
    assert_eq!(sys.plant().x(), 150);
    assert_eq!(sys.rig().pulses(Motor::X).issued, 100);
    let expected: Vec<Nanos> = (1..=100).map(|k| LOAD + k * T).collect();
    assert_eq!(tick_times(&sys), expected);
    // The 100th interrupt's service (about 45 µs: entry, 16 instructions, five of them IOTs)
    // and the main loop's test of DONE (about 12 µs) come well within 100 µs of the tick.
    let halt = sys.now();
    assert!(
        halt > LOAD + 100 * T + 45_000 && halt < LOAD + 100 * T + 100_000,
        "{halt}"
    );
    assert!(sys.machine().cpu().ion);
}

#[test]
fn gripping_stops_on_pressure_and_the_potentiometer_reads_the_opening() {
    let p = Program::assemble("grip.pa", include_str!("programs/grip.pa"));
    // A 0.75-inch block (x 463..538) between faces at 462 and 538 (opening 76 at x = 500).
    // The conversion right after tick k sees the step of tick k-1, i.e. the opening 77 - k.
    // The west pad's penetration is 37 - opening/2, pressure 1023/5 = 204.6 per pulse,
    // rounded; the first reading >= 512 is 613.8 -> 614 at opening 69, seen at tick 8, after
    // whose pulse the opening is 68 (east penetration 4, within the 5-pulse compliance).
    let mut plant = plant_at(500, 50, 76);
    plant.add_obstacle(Rect::new(463, 13, 538, 88));
    let sys = run(&p, plant, recording(), 1_000 * MS);
    assert_eq!(word(&sys, &p, "TICKS"), 8);
    assert_eq!(sys.plant().opening(), 68);
    assert_eq!(
        sys.rig().pulses(Motor::Jaw),
        PulseCount { issued: 8, lost: 0 }
    );
    // Potentiometer after the next tick's step: 68 × 1023 / 150 = 463.76 -> 464.
    assert_eq!(word(&sys, &p, "POT"), 464);
    // ADST; POLL: ISZ; ADSF; JMP POLL. ADST ends 2.75 µs after its pulse; the ADSFs start at
    // +5.75, +14.5 and +23.25 µs: only the third starts after the 20 µs conversion.
    assert_eq!(word(&sys, &p, "POLLS"), 3);
    let conversions: Vec<_> = sys
        .rig()
        .log()
        .iter()
        .filter_map(|e| match e.kind {
            RigEventKind::Conversion { channel, value } => Some((channel, value)),
            _ => None,
        })
        .collect();
    let mut expected: Vec<(u8, u16)> = [0, 0, 0, 205, 205, 409, 409, 614]
        .into_iter()
        .map(|v| (1, v))
        .collect();
    expected.push((6, 464));
    assert_eq!(conversions, expected);
}

fn dialog(lines: &[&str]) -> RigSystem<KinematicPlant> {
    let p = Program::assemble("dialog.pa", include_str!("programs/dialog.pa"));
    let mut sys = RigSystem::new(KinematicPlant::default(), recording());
    sys.load_image(&p.asm.image);
    sys.script_lines(lines.iter().copied());
    sys.start(0o200);
    assert_eq!(sys.run_until(5_000 * MS), StopReason::TimeLimit);
    sys
}

#[test]
fn the_scripted_operator_answers_each_prompt() {
    let sys = dialog(&["3", "5"]);
    assert_eq!(sys.pending_script(), 0);
    // 3 × 8 + 5 × 8 pulses east from x = 50.
    assert_eq!(sys.plant().x(), 114);
    assert_eq!(sys.transcript().text(), "?3\nOK\n?5\nOK\n?");
    // TLS pulses at 17.75 µs; the character is printed 100 ms later.
    assert_eq!(
        sys.transcript().entries()[0],
        TranscriptEntry::Printed {
            at: 100 * MS + 17_750,
            code: 0o277
        }
    );
    // The first line is typed once the program has waited for it (from a few µs after the
    // prompt printed) with the teletype quiet for the default 0.5 s.
    match &sys.transcript().entries()[1] {
        TranscriptEntry::Typed { at, text } => {
            assert!(*at > 600 * MS + 17_750 && *at < 601 * MS, "{at}");
            assert_eq!(text, "3\n");
        }
        other => panic!("expected the typed line, got {other:?}"),
    }
    // Every line is typed after the prompt before it: the entries alternate printed text and
    // typed lines only where the program asked.
    let typed: Vec<&str> = sys
        .transcript()
        .entries()
        .iter()
        .filter_map(|e| match e {
            TranscriptEntry::Typed { text, .. } => Some(text.as_str()),
            TranscriptEntry::Printed { .. } => None,
        })
        .collect();
    assert_eq!(typed, ["3\n", "5\n"]);
    let before_second: String = sys
        .transcript()
        .entries()
        .iter()
        .take_while(|e| !matches!(e, TranscriptEntry::Typed { text, .. } if text == "5\n"))
        .filter_map(|e| match e {
            TranscriptEntry::Printed { code, .. } => Some(char::from(code & 0o177)),
            TranscriptEntry::Typed { .. } => None,
        })
        .collect();
    assert_eq!(before_second, "?3\r\nOK\r\n?");
    let printed: Vec<Nanos> = sys.transcript().printed().map(|(at, _)| at).collect();
    assert!(printed.windows(2).all(|w| w[1] - w[0] >= 100 * MS));
}

#[test]
fn two_runs_are_bit_identical() {
    let a = dialog(&["7", "2", "0"]);
    let b = dialog(&["7", "2", "0"]);
    assert_eq!(a.transcript(), b.transcript());
    assert_eq!(a.now(), b.now());
    assert_eq!(a.machine().instructions(), b.machine().instructions());
    assert_eq!(a.machine().cpu(), b.machine().cpu());
    assert_eq!(a.machine().memory().words(), b.machine().memory().words());
    assert_eq!(a.rig().state(), b.rig().state());
    assert_eq!(a.rig().log(), b.rig().log());
    assert_eq!(a.plant(), b.plant());
    assert_eq!(a.plant().x(), 50 + 72);
}

#[test]
fn run_script_returns_when_the_script_is_used_up() {
    // (Default pacing: the operator looks 0.5 s after the teletype fell silent.)
    let p = Program::assemble("dialog.pa", include_str!("programs/dialog.pa"));
    let mut sys = RigSystem::new(KinematicPlant::default(), RigOptions::default());
    sys.load_image(&p.asm.image);
    sys.script_lines(["1"]);
    sys.start(0o200);
    assert_eq!(sys.run_script(10_000 * MS), SessionStop::ScriptDone);
    // The answer and the next prompt are printed, then the program waits: "?1", "OK", "?".
    assert_eq!(sys.transcript().text(), "?1\nOK\n?");
    assert_eq!(sys.plant().x(), 58);
    let last_print = sys.transcript().printed().last().map(|(at, _)| at);
    assert!(last_print.is_some_and(|t| t <= sys.now()));
    // Without a script the program waits at once for its first line, after the first prompt.
    let mut idle = RigSystem::new(KinematicPlant::default(), RigOptions::default());
    idle.load_image(&p.asm.image);
    idle.start(0o200);
    assert_eq!(idle.run_script(10_000 * MS), SessionStop::ScriptDone);
    assert_eq!(idle.transcript().text(), "?");
    // A deadline before the prompt is printed comes first.
    let mut early = RigSystem::new(KinematicPlant::default(), RigOptions::default());
    early.load_image(&p.asm.image);
    early.start(0o200);
    assert_eq!(early.run_script(50 * MS), SessionStop::Deadline);
}

#[test]
fn an_immediate_operator_types_ahead_as_soon_as_the_line_is_taken() {
    let p = Program::assemble("dialog.pa", include_str!("programs/dialog.pa"));
    let mut sys = RigSystem::new(KinematicPlant::default(), RigOptions::default());
    sys.set_operator_pacing(OperatorPacing::Immediate);
    sys.load_image(&p.asm.image);
    sys.script_lines(["2", "4"]);
    sys.start(0o200);
    assert_eq!(sys.run_script(10_000 * MS), SessionStop::ScriptDone);
    // The second line goes in as soon as the program has taken the first line's RETURN, before
    // it answers "OK"; the program reads it afterwards and nothing is lost.
    let entries = sys.transcript().entries();
    let second = entries
        .iter()
        .position(|e| matches!(e, TranscriptEntry::Typed { text, .. } if text == "4\n"))
        .expect("typed");
    let printed_before: String = entries[..second]
        .iter()
        .filter_map(|e| match e {
            TranscriptEntry::Printed { code, .. } => Some(char::from(code & 0o177)),
            TranscriptEntry::Typed { .. } => None,
        })
        .collect();
    assert_eq!(printed_before, "?2");
    // With immediate pacing the dialogue is over once the last line is taken: the second
    // move is still to come.
    assert_eq!(sys.plant().x(), 50 + 16);
    assert_eq!(sys.run_for(2_000 * MS), StopReason::TimeLimit);
    assert_eq!(sys.plant().x(), 50 + 16 + 32);
    assert_eq!(sys.transcript().text(), "?2\nOK\n?4\nOK\n?");
}

/// Runs `drift.pa` (the jaws move on after the prompt; the last pulse on tick 50 at 6.0 µs +
/// 500 ms) with one scripted line under `pacing`, handing `run_script` slices of `slice`.
fn drift(pacing: OperatorPacing, slice: Nanos) -> RigSystem<KinematicPlant> {
    let p = Program::assemble("drift.pa", include_str!("programs/drift.pa"));
    let mut sys = RigSystem::new(KinematicPlant::default(), recording());
    sys.set_operator_pacing(pacing);
    sys.load_image(&p.asm.image);
    sys.script_lines(["A"]);
    sys.start(0o200);
    let mut end = 0;
    loop {
        end += slice;
        match sys.run_script(end) {
            SessionStop::Deadline => assert!(end < 5_000 * MS, "drift.pa does not halt"),
            stop => {
                assert_eq!(stop, SessionStop::Halted);
                return sys;
            }
        }
    }
}

/// When the line of `drift` was typed.
fn typed_at(sys: &RigSystem<KinematicPlant>) -> Nanos {
    sys.transcript()
        .entries()
        .iter()
        .find_map(|e| match e {
            TranscriptEntry::Typed { at, .. } => Some(*at),
            TranscriptEntry::Printed { .. } => None,
        })
        .expect("the line was typed")
}

#[test]
fn a_settled_operator_waits_for_the_last_pulse_however_the_host_slices_the_run() {
    let last_pulse = 6_000 + 50 * 10 * MS;
    let settled = drift(OperatorPacing::Settled(500 * MS), 10 * MS);
    assert_eq!(settled.plant().x(), 50 + 50);
    assert_eq!(settled.rig().state().last_pulse_at, Some(last_pulse));
    assert_eq!(settled.transcript().text(), "?A");
    // The "?" finished printing about 100 ms in; the jaws stopped at 500.006 ms; the operator
    // types 0.5 s after that, at the first look (instruction boundary) from then on: the
    // WAIT loop's turn is under 20 µs.
    let at = typed_at(&settled);
    assert!(
        at >= last_pulse + 500 * MS && at < last_pulse + 500 * MS + 20_000,
        "{at}"
    );
    // The same run in slices of 1 ms, 7 ms and 1 s: the same moment, the same transcript.
    for slice in [MS, 7 * MS, 1_000 * MS] {
        let other = drift(OperatorPacing::Settled(500 * MS), slice);
        assert_eq!(other.transcript(), settled.transcript(), "slice {slice}");
        assert_eq!(other.now(), settled.now(), "slice {slice}");
    }
    // A quiet operator only waits for the teletype: 0.5 s after the "?", while the jaws move.
    let quiet = typed_at(&drift(OperatorPacing::Quiet(500 * MS), 10 * MS));
    assert!(quiet > 600 * MS && quiet < 601 * MS, "{quiet}");
}

#[test]
fn collision_recovery_undoes_exactly_the_pulses_issued() {
    let p = Program::assemble("collide.pa", include_str!("programs/collide.pa"));
    // The wall of the obstacle test: contact on the step at 101 ms after 20 pulses east.
    let mut plant = plant_at(500, 50, 100);
    plant.add_obstacle(Rect::new(595, 0, 620, 1500));
    let sys = run(&p, plant, RigOptions::default(), 2_000 * MS);
    assert_eq!(word(&sys, &p, "FOUND"), 20);
    assert_eq!(sys.rig().state().contact_flag_at, Some(101 * MS));
    assert_eq!(sys.plant().x(), 500);
    assert_eq!(
        sys.rig().pulses(Motor::X),
        PulseCount {
            issued: 40,
            lost: 0
        }
    );
    // The undo runs on ticks 21..40 (the service stopped the motor before tick 21).
    let halt = sys.now();
    assert!(halt > LOAD + 40 * T && halt < LOAD + 41 * T, "{halt}");
}
