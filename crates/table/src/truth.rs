//! The whole truth about the table, for reports and tests: the firmware never sees it.

use serde::Serialize;

/// The jaws: commanded positions (exact pulse counts) and where the mechanism actually is.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JawsTruth {
    /// Carriage x, pulses (the x motor's count).
    pub x_pulses: i32,
    /// Carriage y, pulses (the y motor's count).
    pub y_pulses: i32,
    /// Jaw motor count: commanded opening, pulses.
    pub opening_pulses: i32,
    /// `x_pulses` in inches.
    pub x_in: f64,
    /// `y_pulses` in inches.
    pub y_in: f64,
    /// `opening_pulses` in inches.
    pub opening_in: f64,
    /// Where the carriage actually is (it slews to the count at 2.5 in/s), inches.
    pub actual_x_in: f64,
    /// Where the carriage actually is, inches.
    pub actual_y_in: f64,
    /// The fingers' actual opening (a held block's width while gripping), inches.
    pub actual_opening_in: f64,
}

/// One block's pose.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BlockTruth {
    /// The scenario's name for it.
    pub name: String,
    /// Centre x, inches.
    pub x_in: f64,
    /// Centre y, inches.
    pub y_in: f64,
    /// Rotation, degrees anticlockwise.
    pub angle_deg: f64,
    /// Size along its own x and y, inches.
    pub size_in: [f64; 2],
}

/// Pulses lost to stalls, per motor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct LostPulses {
    /// x motor.
    pub x: u64,
    /// y motor.
    pub y: u64,
    /// Jaw motor.
    pub jaw: u64,
}

/// A snapshot of the whole model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Truth {
    /// Emulated time since the table was built, nanoseconds.
    pub time_ns: u64,
    /// The jaws.
    pub jaws: JawsTruth,
    /// Every block, in scenario order.
    pub blocks: Vec<BlockTruth>,
    /// The name of the block held between the fingers, if any.
    pub grasped: Option<String>,
    /// Lost pulses per motor.
    pub lost_pulses: LostPulses,
    /// The contact-sensor bits now.
    pub contacts: u16,
    /// How many times each contact sensor has closed.
    pub contact_counts: Vec<u64>,
    /// 1 ms steps taken while something was moving.
    pub steps: u64,
    /// Of those, steps that needed rapier (something near a block, or a block moving).
    pub physics_steps: u64,
    /// Pulses that were accepted but then lost because the solver, not the stall rule,
    /// found the motion blocked (also counted in `lost_pulses`).
    pub rolled_back_pulses: u64,
}
