//! Each IOT of the rig on a [`Bench`], with exact times. IOTs run as 8/I instructions: pulses
//! 1.5 µs after the instruction's start, 4.25 µs per instruction, events only at boundaries.

use super::*;
use crate::codes::*;
use crate::fake::{FakeConfig, KinematicPlant, Rect};
use pdp8::devices::Bench;
use proptest::prelude::*;

const MS: Nanos = 1_000_000;

fn plant_at(x: i32, y: i32, opening: i32) -> KinematicPlant {
    KinematicPlant::new(FakeConfig {
        x,
        y,
        opening,
        ..FakeConfig::default()
    })
}

fn bench(plant: KinematicPlant) -> Bench<Rig<KinematicPlant>> {
    bench_with(plant, RigOptions::default())
}

fn bench_with(plant: KinematicPlant, options: RigOptions) -> Bench<Rig<KinematicPlant>> {
    Bench::new(Rig::new(plant, options))
}

/// A plant 2 pulses west of a wall: east finger spans x 550..575 at x = 500, wall from 577.
/// Its outer face's sensors are 5, 6 and 7 (0o340).
fn plant_near_wall() -> KinematicPlant {
    let mut p = plant_at(500, 50, 100);
    p.add_obstacle(Rect::new(577, 0, 600, 1500));
    p
}

#[test]
fn pulse_clock_ticks_every_interval_from_the_load_pulse() {
    let mut b = bench(KinematicPlant::default());
    // PCLI at 0: pulses at 1.5 µs; 50 × 100 µs = 5 ms.
    assert_eq!(b.iot_op(PCLI, 50), IotResult { ac: 0, skip: false });
    assert_eq!(b.due_time(TOKEN_TICK), Some(5 * MS + 1_500));
    // An IOT whose pulses are exactly at the tick time starts before the tick's boundary: the
    // event comes at the next boundary, so this one does not skip; the next one does.
    b.advance_to(5 * MS);
    assert!(!b.iot_op(PCSF, 0).skip);
    assert!(!b.interrupt_requested());
    assert!(b.iot_op(PCSF, 0).skip);
    assert!(b.interrupt_requested());
    assert_eq!(b.device().state().ticks, 1);
    // PCCF drops the flag and the line.
    assert_eq!(b.iot_op(PCCF, 0o1234), IotResult::unchanged(0o1234));
    assert!(!b.interrupt_requested() && !b.iot_op(PCSF, 0).skip);
    // Ticks at 5, 10, ..., 50 ms (+1.5 µs): ten by 50.0015 ms.
    b.advance_to(50 * MS + 1_500);
    assert_eq!(b.device().state().ticks, 10);
    assert_eq!(b.due_time(TOKEN_TICK), Some(55 * MS + 1_500));
    let ticks: Vec<Nanos> = b.delivered().iter().map(|d| d.at).collect();
    let expected: Vec<Nanos> = (1..=10).map(|k| k * 5 * MS + 1_500).collect();
    assert_eq!(ticks, expected);
    // 6303: skip on the flag, then clear it.
    assert!(b.iot_op(0o6303, 0).skip);
    assert!(!b.device().state().clock_flag);
    // Loading 0 stops the clock.
    b.iot_op(PCLI, 0);
    assert_eq!(b.due_time(TOKEN_TICK), None);
    b.spend(100 * MS);
    assert_eq!(b.device().state().ticks, 10);
}

#[test]
fn reloading_restarts_the_count_and_ac_bits_all_count() {
    let mut b = bench(KinematicPlant::default());
    b.iot_op(PCLI, 10);
    b.advance_to(700_000);
    let p = b.next_pulse_time();
    // 0o7777 = 4095 units = 409.5 ms; the earlier 1 ms tick is forgotten.
    b.iot_op(PCLI, 0o7777);
    assert_eq!(b.due_time(TOKEN_TICK), Some(p + 409_500_000));
    b.spend(409 * MS);
    assert_eq!(b.device().state().ticks, 0);
    // 6306: clear flag, then load 1 (100 µs), AC cleared.
    let p = b.next_pulse_time();
    assert_eq!(b.iot_op(0o6306, 1).ac, 0);
    assert_eq!(b.due_time(TOKEN_TICK), Some(p + 100_000));
}

#[test]
fn motor_register_clear_or_and_load() {
    let mut b = bench(KinematicPlant::default());
    assert_eq!(b.iot_op(MRLD, 0o7777), IotResult::unchanged(0o7777));
    assert_eq!(b.device().state().motor_register, 0o0333);
    b.iot_op(MRCL, 0o7777);
    assert_eq!(b.device().state().motor_register, 0);
    b.iot_op(MROR, 0o0001);
    b.iot_op(MROR, 0o0020);
    assert_eq!(b.device().state().motor_register, 0o0021);
    b.iot_op(MRLD, 0o0003);
    assert_eq!(b.device().state().motor_register, 0o0003);
    // 6311 and 6310 do nothing.
    assert_eq!(b.iot_op(0o6311, 0o0100), IotResult::unchanged(0o0100));
    assert_eq!(b.device().state().motor_register, 0o0003);
}

#[test]
fn each_tick_pulses_each_enabled_motor_and_physics_runs_only_while_moving() {
    let mut b = bench(KinematicPlant::default());
    // x east, y south (enabled, direction bit clear), jaw opening but not enabled.
    b.iot_op(MRLD, X_ENABLE | X_PLUS | Y_ENABLE | JAW_OPEN);
    let p = b.next_pulse_time();
    b.iot_op(PCLI, 10);
    b.advance_to(p + 3 * MS);
    let plant = b.device().plant();
    assert_eq!((plant.x(), plant.y(), plant.opening()), (53, 47, 100));
    assert_eq!(
        b.device().pulses(Motor::X),
        PulseCount { issued: 3, lost: 0 }
    );
    assert_eq!(b.device().pulses(Motor::Jaw).issued, 0);
    // p = 5.75 µs (after the 6316): ticks at p + k ms, steps on the absolute 1 ms grid, at
    // 2, 3 and (pending) 4 ms.
    assert_eq!(p, 5_750);
    assert_eq!(b.device().state().steps, 2);
    assert_eq!(b.due_time(TOKEN_STEP), Some(4 * MS));
    // Stop the clock: one more step settles the plant, then nothing is ever scheduled.
    b.iot_op(PCLI, 0);
    b.advance_to(p + 1_000 * MS);
    assert_eq!(b.device().state().steps, 3);
    assert_eq!(b.device().plant().steps(), 3);
    assert_eq!(b.next_event_time(), None);
    assert!(!b.device().state().stepping);
}

#[test]
fn a_clock_with_no_motor_enabled_never_steps_the_plant() {
    let mut b = bench(KinematicPlant::default());
    b.iot_op(PCLI, 1);
    b.spend(100 * MS);
    assert_eq!(b.device().state().ticks, 1_000);
    assert_eq!(b.device().state().steps, 0);
}

/// Drives x east into the wall with 1 ms ticks from pulse time `p`; returns the bench at the
/// time of the IOT after the load.
fn drive_into_wall(options: RigOptions) -> (Bench<Rig<KinematicPlant>>, Nanos) {
    let mut b = bench_with(plant_near_wall(), options);
    b.iot_op(MRLD, X_ENABLE | X_PLUS);
    let p = b.next_pulse_time();
    b.iot_op(PCLI, 10);
    (b, p)
}

#[test]
fn the_contact_flag_rises_at_the_step_after_the_touching_pulse() {
    // Tick 1 (p+1 ms) x=501; tick 2 (p+2 ms) x=502 touches; the step at 3 ms (the 1 ms grid)
    // sees it. An IOT with pulses 1 ns before 3 ms does not skip; one with pulses exactly at
    // 3 ms runs the due step first and skips, although the step's own event has not come yet.
    let (mut early, p) = drive_into_wall(RigOptions::default());
    assert_eq!(p, 5_750);
    early.advance_to(3 * MS - 1_501);
    assert!(!early.iot_op(CSSF, 0).skip);
    let (mut b, _) = drive_into_wall(RigOptions::default());
    b.advance_to(3 * MS - 1_500);
    assert!(!b.delivered().iter().any(|d| d.at == 3 * MS));
    assert!(b.iot_op(CSSF, 0).skip);
    assert!(b.interrupt_requested());
    assert_eq!(b.device().state().contact_flag_at, Some(3 * MS));
    // Sensors 5, 6, 7 (the east finger's outer face) = 0o340, ORed into AC.
    assert_eq!(b.iot_op(CSRD, 0o4001).ac, 0o4341);
    // Tick 3 is lost against the wall, and so is every later one.
    b.advance_to(p + 10 * MS);
    assert_eq!(b.device().plant().x(), 502);
    assert_eq!(
        b.device().pulses(Motor::X),
        PulseCount {
            issued: 10,
            lost: 8
        }
    );
    // CSCF: the sensors stay closed but the flag is edge-set, so it stays clear.
    b.iot_op(CSCF, 0);
    b.iot_op(PCCF, 0);
    assert!(!b.interrupt_requested());
    b.spend(5 * MS);
    assert!(!b.iot_op(CSSF, 0).skip);
    // 6323: skip, then clear.
    assert!(!b.iot_op(0o6323, 0).skip);
}

#[test]
fn the_touch_switch_and_the_enable_mask_gate_the_flag_not_the_sensors() {
    for options in [
        RigOptions {
            touch_switch: false,
            ..RigOptions::default()
        },
        RigOptions {
            contact_enable: 0o1437,
            ..RigOptions::default()
        },
    ] {
        let (mut b, p) = drive_into_wall(options);
        b.advance_to(p + 5 * MS);
        assert!(!b.iot_op(CSSF, 0).skip);
        assert_eq!(b.iot_op(CSRD, 0).ac, 0o340);
        assert_eq!(b.device().state().contact_flag_at, None);
    }
}

#[test]
fn limit_switches_skip_and_or_their_bits() {
    let mut b = bench(plant_at(0, 1500, 150));
    assert!(b.iot_op(LSSK, 0).skip);
    // x- (01), y+ (10), jaw wide (40).
    assert_eq!(
        b.iot_op(LSRD, 0o4000),
        IotResult {
            ac: 0o4051,
            skip: false
        }
    );
    assert_eq!(b.iot_op(0o6335, 0).ac, 0o0051);
    assert!(!b.interrupt_requested(), "limit switches have no flag");
    let mut b = bench(plant_at(700, 700, 50));
    assert_eq!(b.iot_op(0o6335, 0o0100), IotResult::unchanged(0o0100));
}

#[test]
fn a_conversion_takes_20_us_and_reads_the_selected_channel() {
    // Opening 100 of 150: the potentiometer reads 100 × 1023 / 150 = 682.
    let mut b = bench(KinematicPlant::default());
    assert_eq!(b.iot_op(ADSC, 0o7776), IotResult::unchanged(0o7776));
    assert_eq!(b.device().state().channel, 6);
    let p = b.next_pulse_time();
    assert_eq!(b.iot_op(ADST, 0o55), IotResult::unchanged(0o55));
    assert_eq!(b.due_time(TOKEN_CONVERSION), Some(p + 20_000));
    // The plant changes after the start: the conversion keeps its sample.
    b.device_mut()
        .plant_mut()
        .pulse(Motor::Jaw, Direction::Plus);
    b.device_mut().plant_mut().advance(1);
    b.advance_to(p + 20_000 - 1);
    assert!(!b.iot_op(ADSF, 0).skip);
    assert!(!b.interrupt_requested());
    b.advance_to(p + 20_000);
    assert!(b.interrupt_requested());
    assert!(b.iot_op(ADSF, 0).skip);
    assert_eq!(
        b.iot_op(ADRB, 0o7777),
        IotResult {
            ac: 682,
            skip: false
        }
    );
    assert!(!b.interrupt_requested() && !b.device().state().ad_done);
    // Channel 7 is not wired; channel 3 (east pressure) reads 0 with nothing gripped; the
    // potentiometer now reads the opening of 101: 101 × 1023 / 150 = 688.8, rounded.
    for (channel, value) in [(7, 0), (3, 0), (6, 689)] {
        b.iot_op(ADSC, channel);
        b.iot_op(ADST, 0);
        b.spend(20_000);
        // 6535: skip on done, then read.
        assert_eq!(
            b.iot_op(0o6535, 0o1111),
            IotResult {
                ac: value,
                skip: true
            }
        );
    }
}

#[test]
fn starting_again_restarts_the_conversion() {
    let mut b = bench(KinematicPlant::default());
    b.iot_op(ADST, 0);
    b.spend(10_000);
    let p = b.next_pulse_time();
    b.iot_op(ADST, 0);
    assert_eq!(b.due_time(TOKEN_CONVERSION), Some(p + 20_000));
    b.advance_to(p + 19_999);
    assert!(!b.device().state().ad_done);
}

#[test]
fn initialize_clears_the_interface_but_not_the_physics() {
    let mut b = bench(KinematicPlant::default());
    b.iot_op(MRLD, X_ENABLE);
    b.iot_op(ADSC, 5);
    let p = b.next_pulse_time();
    b.iot_op(PCLI, 10);
    b.iot_op(ADST, 0);
    // Just after tick 1 (x moved west) the step for it is pending, at 2 ms.
    assert_eq!(p, 10_000);
    b.advance_to(p + MS + 10);
    assert!(b.interrupt_requested());
    b.initialize();
    let s = *b.device().state();
    assert!(!s.clock_flag && !s.contact_flag && !s.ad_done);
    assert_eq!((s.interval, s.motor_register, s.channel), (0, 0, 0));
    assert_eq!(s.conversion_due, None);
    assert!(!b.interrupt_requested());
    assert_eq!(b.next_event_time(), Some(2 * MS), "the step survives");
    b.spend(10 * MS);
    assert_eq!(b.device().plant().x(), 49);
    assert_eq!(b.device().state().steps, 1);
    assert_eq!(b.next_event_time(), None);
}

#[test]
fn the_log_records_ticks_pulses_steps_flags_and_conversions_in_time_order() {
    let options = RigOptions {
        record_events: true,
        ..RigOptions::default()
    };
    let (mut b, p) = drive_into_wall(options);
    b.advance_to(p + 3 * MS);
    b.iot_op(PCLI, 0);
    b.spend(2 * MS);
    let log = b.device().log();
    let pulse = |moved| RigEventKind::Pulse {
        motor: Motor::X,
        direction: Direction::Plus,
        moved,
    };
    let step = |contacts| RigEventKind::Step {
        contacts,
        limits: 0,
    };
    assert_eq!(
        log.iter().map(|e| (e.at, e.kind)).collect::<Vec<_>>(),
        vec![
            (p + MS, RigEventKind::Tick),
            (p + MS, pulse(true)),
            (2 * MS, step(0)),
            (p + 2 * MS, RigEventKind::Tick),
            (p + 2 * MS, pulse(true)),
            (3 * MS, RigEventKind::ContactFlag { closed: 0o340 }),
            (3 * MS, step(0o340)),
            (p + 3 * MS, RigEventKind::Tick),
            (p + 3 * MS, pulse(false)),
        ]
    );
}

#[test]
fn resync_samples_a_host_change() {
    let mut b = bench(plant_at(500, 50, 100));
    // The host drops a block against the east finger (550..575): no step is needed for the flag.
    b.advance_to(7_000);
    b.with_bus(|rig, bus| {
        rig.plant_mut().add_obstacle(Rect::new(575, 0, 600, 100));
        rig.resync(bus);
    });
    assert!(b.interrupt_requested());
    assert_eq!(b.device().state().contact_flag_at, Some(7_000));
    assert_eq!(b.iot_op(CSRD, 0).ac, 0o340);
}

/// One random action on the bench.
#[derive(Debug, Clone)]
enum Action {
    Iot { op: u16, ac: u16 },
    Spend(Nanos),
    Initialize,
}

fn action() -> impl Strategy<Value = Action> {
    prop_oneof![
        6 => (prop::sample::select(RIG_CODES.to_vec()), 0u16..8, 0u16..0o10000)
            .prop_map(|(code, pulses, ac)| Action::Iot {
                op: 0o6000 | (u16::from(code) << 3) | pulses,
                ac,
            }),
        3 => (0u64..20 * MS).prop_map(Action::Spend),
        1 => Just(Action::Initialize),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn random_iots_never_panic_and_the_line_is_the_or_of_the_flags(
        actions in prop::collection::vec(action(), 1..60),
        x in 0i32..=1500,
        y in 0i32..=1500,
        opening in 0i32..=150,
    ) {
        let mut plant = plant_at(x, y, opening);
        plant.add_obstacle(Rect::new(600, 600, 675, 675));
        plant.add_obstacle(Rect::new(0, 900, 1500, 920));
        let mut b = bench(plant);
        let mut last_time = 0;
        let mut seen = 0;
        for a in actions {
            match a {
                Action::Iot { op, ac } => {
                    let r = b.iot_op(op, ac);
                    prop_assert!(r.ac <= 0o7777);
                }
                Action::Spend(d) => b.spend(d),
                Action::Initialize => b.initialize(),
            }
            let rig = b.device();
            let s = rig.state();
            prop_assert_eq!(b.interrupt_requested(), rig.interrupt_condition());
            prop_assert_eq!(
                rig.interrupt_condition(),
                s.clock_flag || s.contact_flag || s.ad_done
            );
            prop_assert!(s.motor_register & !MOTOR_REGISTER_MASK == 0);
            prop_assert!(s.contacts & !CONTACT_MASK == 0);
            prop_assert!(s.ad_result <= 1023 && s.channel < 8);
            prop_assert_eq!(s.stepping, b.due_time(TOKEN_STEP).is_some());
            prop_assert_eq!(s.next_tick, b.due_time(TOKEN_TICK));
            prop_assert_eq!(s.conversion_due, b.due_time(TOKEN_CONVERSION));
            for d in &b.delivered()[seen..] {
                prop_assert!(d.at >= last_time);
                last_time = d.at;
            }
            seen = b.delivered().len();
            let c = rig.plant().config();
            prop_assert!((0..=c.travel_x).contains(&rig.plant().x()));
            prop_assert!((0..=c.max_opening).contains(&rig.plant().opening()));
        }
    }
}

#[test]
fn combined_and_empty_pulses_do_what_the_table_says() {
    let mut b = bench(KinematicPlant::default());
    // 6536: start (clears done), then read: the previous result (0 at power-up), AC replaced.
    b.iot_op(ADSC, 6);
    b.iot_op(ADST, 0);
    b.spend(20_000);
    assert!(b.device().state().ad_done);
    let p = b.next_pulse_time();
    assert_eq!(b.iot_op(0o6536, 0o7777), IotResult::unchanged(682));
    assert!(!b.device().state().ad_done);
    assert_eq!(b.due_time(TOKEN_CONVERSION), Some(p + 20_000));
    // 6537 after the conversion: skip on done, start again, read the new result.
    b.spend(20_000);
    assert_eq!(
        b.iot_op(0o6537, 0),
        IotResult {
            ac: 682,
            skip: true
        }
    );
    // 6307: skip on the flag (clear), clear it, load 3 (300 µs) and clear AC.
    let p = b.next_pulse_time();
    assert_eq!(b.iot_op(0o6307, 3), IotResult { ac: 0, skip: false });
    assert_eq!(b.due_time(TOKEN_TICK), Some(p + 300_000));
    // Pulses with no meaning change nothing (once 6537's conversion is over).
    b.spend(20_000);
    let before = *b.device().state();
    for op in [
        0o6300, 0o6310, 0o6332, 0o6330, 0o6542, 0o6544, 0o6540, 0o6320, 0o6530,
    ] {
        assert_eq!(b.iot_op(op, 0o1234), IotResult::unchanged(0o1234), "{op:o}");
    }
    assert_eq!(*b.device().state(), before);
}

/// A plant whose sensors the test sets directly; a pulse makes it active for one step.
#[derive(Debug, Default)]
struct Scripted {
    contacts: u16,
    next_contacts: u16,
    active: bool,
}

impl Plant for Scripted {
    fn pulse(&mut self, _: Motor, _: Direction) -> bool {
        self.active = true;
        true
    }
    fn advance(&mut self, _: Nanos) {
        if self.active {
            self.contacts = self.next_contacts;
        }
        self.active = false;
    }
    fn contacts(&self) -> u16 {
        self.contacts
    }
    fn limits(&self) -> u8 {
        0
    }
    fn analog(&self, _: u8) -> u16 {
        0
    }
    fn is_active(&self) -> bool {
        self.active
    }
}

#[test]
fn corner_sensors_answer_code_34_only_when_fitted() {
    let corners = RigOptions {
        corner_sensors: true,
        ..RigOptions::default()
    };
    assert_eq!(
        Rig::new(Scripted::default(), RigOptions::default()).device_codes(),
        &RIG_CODES
    );
    assert_eq!(
        Rig::new(Scripted::default(), corners).device_codes(),
        &RIG_CODES_WITH_CORNERS
    );
    for (options, flag, read) in [(corners, true, 0o0004), (RigOptions::default(), false, 0)] {
        // The NE corner (bit 12) closes on the step after the first pulse; nothing else does.
        let plant = Scripted {
            next_contacts: 1 << 12,
            ..Scripted::default()
        };
        let mut b = Bench::new(Rig::new(plant, options));
        b.iot_op(MRLD, X_ENABLE | X_PLUS | Y_ENABLE | Y_PLUS);
        b.iot_op(PCLI, 10);
        b.spend(3 * MS);
        assert_eq!(b.device().state().contact_flag, flag);
        assert_eq!(b.device().state().contact_flag_at, flag.then_some(2 * MS));
        // 6324 never shows the corners; 6344 shows them in AC bits 8-11 (0004 = north-east).
        assert_eq!(b.iot_op(CSRD, 0).ac, 0);
        let r = b.iot_op(0o6345, 0o4000);
        assert_eq!(r.ac, 0o4000 | read, "{options:?}");
        assert_eq!(r.skip, flag);
    }
}
