//! Emulated time.
//!
//! All time inside the machine is *emulated* time, counted in whole nanoseconds from power-on.
//! The PDP-8/I's memory cycle is 1.5 µs and its IOT 4.25 µs, so every instruction time of the
//! machine is an exact number of nanoseconds and no rounding ever happens. A `u64` of
//! nanoseconds lasts about 584 years of emulated time.

/// A point in emulated time, or a duration, in nanoseconds.
pub type Nanos = u64;

/// One microsecond in [`Nanos`].
pub const MICROSECOND: Nanos = 1_000;
/// One millisecond in [`Nanos`].
pub const MILLISECOND: Nanos = 1_000_000;
/// One second in [`Nanos`].
pub const SECOND: Nanos = 1_000_000_000;

/// Formats an emulated time as seconds with nine decimals (exact, no floating point).
pub fn format_seconds(t: Nanos) -> String {
    format!("{}.{:09}", t / SECOND, t % SECOND)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seconds_are_formatted_exactly() {
        assert_eq!(format_seconds(0), "0.000000000");
        assert_eq!(format_seconds(1_500), "0.000001500");
        assert_eq!(format_seconds(12 * SECOND + 4_250), "12.000004250");
    }
}
