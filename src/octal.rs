//! Parsing the octal numbers and decimal durations the command line takes.

use pdp8::time::{Nanos, SECOND};

/// Parses a 12-bit octal word or address (`0200`, `7777`), as the machine speaks octal.
pub fn parse_word(text: &str) -> Result<u16, String> {
    let digits = text.trim();
    if digits.is_empty() {
        return Err("expected an octal number such as 0200".into());
    }
    if let Some(bad) = digits.chars().find(|c| !('0'..='7').contains(c)) {
        return Err(format!("'{bad}' is not an octal digit (0-7)"));
    }
    let value = u32::from_str_radix(digits, 8).map_err(|e| e.to_string())?;
    if value > 0o7777 {
        return Err(format!(
            "{digits} is more than 12 bits (the largest word is 7777)"
        ));
    }
    Ok(value as u16)
}

/// Parses a number of seconds (`2`, `0.5`, `12.000004`) into exact nanoseconds, without going
/// through floating point so that `--limit-time 0.0000015` means exactly one memory cycle.
pub fn parse_seconds(text: &str) -> Result<Nanos, String> {
    let t = text.trim();
    let (whole, fraction) = t.split_once('.').unwrap_or((t, ""));
    let all_digits = |s: &str| s.chars().all(|c| c.is_ascii_digit());
    if (whole.is_empty() && fraction.is_empty()) || !all_digits(whole) || !all_digits(fraction) {
        return Err(format!("'{t}' is not a number of seconds such as 2 or 0.5"));
    }
    if fraction.len() > 9 {
        return Err(format!("'{t}' is finer than a nanosecond"));
    }
    let whole: Nanos = if whole.is_empty() {
        0
    } else {
        whole.parse().map_err(|_| format!("'{t}' is too large"))?
    };
    let fraction_ns: Nanos = format!("{fraction:0<9}").parse().unwrap_or(0);
    whole
        .checked_mul(SECOND)
        .and_then(|w| w.checked_add(fraction_ns))
        .ok_or_else(|| format!("'{t}' seconds is too long"))
}

/// Parses a pacing factor (`1`, `0.5`, `50`): a finite decimal number above zero.
pub fn parse_speed(text: &str) -> Result<f64, String> {
    let t = text.trim();
    let value: f64 = t
        .parse()
        .map_err(|_| format!("'{t}' is not a number such as 1, 0.5 or 50"))?;
    // A thousandth of real time is an emulated millisecond a second, slow enough to watch single
    // cycles; a million times is far beyond what the host can run, so "as fast as possible".
    if !value.is_finite() || !(0.001..=1_000_000.0).contains(&value) {
        return Err(format!(
            "'{t}': the speed must be from 0.001 to 1000000 times real time"
        ));
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_are_octal_and_twelve_bits() {
        assert_eq!(parse_word("0200"), Ok(0o200));
        assert_eq!(parse_word("7777"), Ok(0o7777));
        assert!(parse_word("0208").unwrap_err().contains("'8'"));
        assert!(parse_word("10000").unwrap_err().contains("12 bits"));
        assert!(parse_word("").is_err());
    }

    #[test]
    fn speeds_are_bounded() {
        assert_eq!(parse_speed("10"), Ok(10.0));
        assert_eq!(parse_speed("0.5"), Ok(0.5));
        for bad in ["0", "-1", "1e-300", "1e300", "inf", "NaN", "fast"] {
            assert!(parse_speed(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn seconds_are_exact() {
        assert_eq!(parse_seconds("2"), Ok(2 * SECOND));
        assert_eq!(parse_seconds("0.0000015"), Ok(1_500));
        assert_eq!(parse_seconds(".5"), Ok(500_000_000));
        assert!(parse_seconds("1e3").is_err());
        assert!(parse_seconds("0.0000000001").is_err());
        assert!(parse_seconds("99999999999999999999").is_err());
    }

    #[test]
    fn speeds_are_positive_and_finite() {
        assert_eq!(parse_speed("50"), Ok(50.0));
        assert_eq!(parse_speed("0.5"), Ok(0.5));
        assert!(parse_speed("0").is_err());
        assert!(parse_speed("-2").is_err());
        assert!(parse_speed("inf").is_err());
        assert!(parse_speed("NaN").is_err());
        assert!(parse_speed("fast").is_err());
    }

    proptest::proptest! {
        #[test]
        fn no_text_makes_the_parsers_panic(s in "\\PC{0,24}") {
            let _ = parse_word(&s);
            let _ = parse_seconds(&s);
            let _ = parse_speed(&s);
        }
    }
}
