//! Units and fixed constants of the model: inches, seconds, grams, grams-force.

/// Motor pulses per inch of travel: one pulse is 1/200 revolution = 0.01 inch (thesis, Ch. VI).
pub const PULSES_PER_INCH: f64 = 100.0;
/// Inches per motor pulse.
pub const INCHES_PER_PULSE: f64 = 0.01;
/// Standard gravity in inches per second squared: turns grams into grams-force and sets the
/// table's Coulomb friction (the table is seen from above, so rapier's gravity is zero).
pub const G_IN_PER_S2: f64 = 386.088;
/// The physics step, nanoseconds of emulated time (1 ms).
pub const STEP_NS: u64 = 1_000_000;
/// The physics step, seconds.
pub const STEP_S: f64 = STEP_NS as f64 * 1e-9;
/// Planner grid points per axis.
pub const GRID_POINTS: i32 = 15;
/// Motor pulses per grid unit (one inch).
pub const PULSES_PER_GRID: i32 = 100;

/// The centre of grid point (i, j), inches: (i − 0.5, j − 0.5).
pub fn grid_point(i: i32, j: i32) -> [f64; 2] {
    [f64::from(i) - 0.5, f64::from(j) - 0.5]
}

/// The carriage position in pulses of grid point (i, j): (100·i − 50, 100·j − 50).
pub fn grid_pulses(i: i32, j: i32) -> [i32; 2] {
    [PULSES_PER_GRID * i - 50, PULSES_PER_GRID * j - 50]
}
