//! Random programs of rig IOTs on the whole machine: nothing panics, the machine's interrupt
//! request line for the rig always equals the OR of the rig's flags, and the fake plant never
//! lets a finger into an obstacle beyond the pads' compliance.

use pdp8::machine::RunLimit;
use pdp8::time::MILLISECOND;
use proptest::prelude::*;
use rig::codes::RIG_CODES;
use rig::{FakeConfig, KinematicPlant, Rect, RigOptions, RigSystem};

/// A word for the random program: a rig IOT, or an instruction that changes AC or interrupts.
fn instruction() -> impl Strategy<Value = u16> {
    prop_oneof![
        6 => (prop::sample::select(RIG_CODES.to_vec()), 0u16..8)
            .prop_map(|(code, pulses)| 0o6000 | (u16::from(code) << 3) | pulses),
        2 => Just(0o7200u16),                   // CLA
        2 => (0u16..0o200).prop_map(|a| 0o1000 | a), // TAD from page zero
        1 => Just(0o6001u16),                   // ION
        1 => Just(0o6002u16),                   // IOF
        1 => Just(0o7001u16),                   // IAC
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn random_rig_programs_keep_the_line_equal_to_the_flags(
        program in prop::collection::vec(instruction(), 1..40),
        data in prop::collection::vec(0u16..0o10000, 0o200),
        slices in prop::collection::vec(1u64..30, 1..6),
        x in 0i32..=1500,
        opening in 0i32..=150,
    ) {
        let config = FakeConfig { x, y: 700, opening, ..FakeConfig::default() };
        let mut plant = KinematicPlant::new(config);
        plant.add_obstacle(Rect::new(x + 110, 650, x + 140, 760));
        plant.add_obstacle(Rect::new(0, 740, 1500, 760));
        let mut sys = RigSystem::new(plant, RigOptions::default());
        // Page zero: the data the TADs read, except 0 and 1 (the interrupt entry: `JMP I 2`
        // back to the program at 0200 with 2 holding 0200).
        sys.load_words(0o3, &data[3..]);
        sys.load_words(0o0, &[0, 0o5402, 0o200]);
        sys.load_words(0o200, &program);
        let end = 0o200 + program.len() as u16;
        sys.load_words(end, &[0o5200]); // JMP 0200: loop for ever
        sys.start(0o200);
        for ms in slices {
            let until = sys.now() + ms * MILLISECOND;
            sys.machine_mut().run(RunLimit::until(until));
            let rig = sys.rig();
            let line = sys.machine().interrupt_requests().is_set(sys.rig.id());
            prop_assert_eq!(line, rig.interrupt_condition());
            let plant = rig.plant();
            let give = plant.config().compliance;
            for o in plant.obstacles() {
                for f in plant.fingers() {
                    prop_assert!(f.depth(o) <= give, "{:?} in {:?}", f, o);
                }
            }
        }
    }
}
