//! Pure encoders for the data pseudo-ops: TEXT, DEVICE, FILENAME, DUBL and FLTG.
//!
//! Kept apart from the assembler so each rule can be tested on its own against the worked
//! examples in the language reference.

/// Pack characters two per word as 6-bit codes (ASCII & 077), left half first, and always end
/// with a zero character: an odd count leaves `cc00` last, an even count adds a `0000` word.
pub(crate) fn text_words(chars: &[char]) -> Vec<u16> {
    let codes: Vec<u16> = chars.iter().map(|&c| (c as u32 & 0o77) as u16).collect();
    let mut words = Vec::with_capacity(codes.len() / 2 + 1);
    for pair in codes.chunks(2) {
        let right = pair.get(1).copied().unwrap_or(0);
        words.push((pair[0] << 6) | right);
    }
    if codes.len().is_multiple_of(2) {
        words.push(0);
    }
    words
}

/// Pack `name` into `count` words of 6-bit characters, zero-padded (DEVICE and FILENAME).
pub(crate) fn sixbit_words(name: &str, count: usize) -> Vec<u16> {
    let mut codes: Vec<u16> = name.chars().map(|c| (c as u32 & 0o77) as u16).collect();
    codes.resize(count * 2, 0);
    codes.chunks(2).map(|p| (p[0] << 6) | p[1]).collect()
}

/// Why a DUBL or FLTG constant could not be encoded.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum ConstError {
    /// Not a number in the accepted syntax.
    Syntax,
    /// The value does not fit (24-bit integer, or exponent outside 12 bits).
    Overflow,
}

/// A DUBL constant: a decimal 24-bit integer, high word first. Negative values are two's
/// complement in 24 bits.
pub(crate) fn dubl_words(text: &str) -> Result<[u16; 2], ConstError> {
    let (neg, digits) = split_sign(text);
    if digits.is_empty() || !digits.chars().all(|c| c.is_ascii_digit()) {
        return Err(ConstError::Syntax);
    }
    let mut v: u64 = 0;
    for c in digits.chars() {
        v = v * 10 + u64::from(c as u8 - b'0');
        if v > 0o77777777 {
            return Err(ConstError::Overflow);
        }
    }
    let v = if neg {
        (0o100000000 - v) & 0o77777777
    } else {
        v
    };
    Ok([((v >> 12) & 0o7777) as u16, (v & 0o7777) as u16])
}

fn split_sign(text: &str) -> (bool, &str) {
    if let Some(rest) = text.strip_prefix('-') {
        (true, rest)
    } else if let Some(rest) = text.strip_prefix('+') {
        (false, rest)
    } else {
        (false, text)
    }
}

/// A FLTG constant in the three-word PDP-8 floating-point format: a 12-bit two's-complement
/// exponent, then a 24-bit two's-complement mantissa (binary point after the sign bit),
/// normalised so the mantissa's magnitude is in [0.5, 1). Zero is three zero words.
///
/// Syntax: optional sign, decimal digits with an optional point, optional `E` exponent.
/// The mantissa is rounded to nearest.
pub(crate) fn fltg_words(text: &str) -> Result<[u16; 3], ConstError> {
    let value = parse_decimal_float(text)?;
    if value == 0.0 {
        return Ok([0, 0, 0]);
    }
    let neg = value < 0.0;
    let mut m = value.abs();
    let mut exp: i32 = 0;
    while m >= 1.0 {
        m /= 2.0;
        exp += 1;
        if exp > 4096 {
            return Err(ConstError::Overflow);
        }
    }
    while m < 0.5 {
        m *= 2.0;
        exp -= 1;
        if exp < -4096 {
            return Err(ConstError::Overflow);
        }
    }
    // 23 fraction bits after the sign bit.
    let mut frac = (m * f64::from(1u32 << 23)).round() as i64;
    if frac >= 1 << 23 {
        frac >>= 1;
        exp += 1;
    }
    if !(-2048..=2047).contains(&exp) {
        return Err(ConstError::Overflow);
    }
    let mant = if neg { (1i64 << 24) - frac } else { frac } & 0o77777777;
    Ok([
        (exp & 0o7777) as u16,
        ((mant >> 12) & 0o7777) as u16,
        (mant & 0o7777) as u16,
    ])
}

fn parse_decimal_float(text: &str) -> Result<f64, ConstError> {
    let (neg, body) = split_sign(text);
    let upper = body.to_ascii_uppercase();
    let (mant, exp) = match upper.split_once('E') {
        Some((m, e)) => (m.to_string(), Some(e.to_string())),
        None => (upper.clone(), None),
    };
    let valid_mant = !mant.is_empty()
        && mant.chars().all(|c| c.is_ascii_digit() || c == '.')
        && mant.chars().filter(|&c| c == '.').count() <= 1
        && mant.chars().any(|c| c.is_ascii_digit());
    if !valid_mant {
        return Err(ConstError::Syntax);
    }
    let mut v: f64 = mant.parse().map_err(|_| ConstError::Syntax)?;
    if let Some(e) = exp {
        let (eneg, edigits) = split_sign(&e);
        if edigits.is_empty() || edigits.len() > 4 || !edigits.chars().all(|c| c.is_ascii_digit()) {
            return Err(ConstError::Syntax);
        }
        let e: i32 = edigits.parse().map_err(|_| ConstError::Syntax)?;
        v *= 10f64.powi(if eneg { -e } else { e });
    }
    if !v.is_finite() {
        return Err(ConstError::Overflow);
    }
    Ok(if neg { -v } else { v })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chars(s: &str) -> Vec<char> {
        s.chars().collect()
    }

    #[test]
    fn text_even_and_odd_lengths() {
        // A=01 B=02 C=03; even length gets an extra zero word.
        assert_eq!(text_words(&chars("AB")), vec![0o0102, 0o0000]);
        assert_eq!(text_words(&chars("ABC")), vec![0o0102, 0o0300]);
        assert_eq!(text_words(&chars("")), vec![0o0000]);
        // Space is 40, lower-case a folds onto 41.
        assert_eq!(text_words(&chars(" a")), vec![0o4041, 0]);
    }

    #[test]
    fn device_and_filename() {
        assert_eq!(sixbit_words("DSK", 2), vec![0o0423, 0o1300]);
        assert_eq!(sixbit_words("PIP", 3), vec![0o2011, 0o2000, 0o0000]);
        assert_eq!(sixbit_words("SV", 1), vec![0o2326]);
    }

    #[test]
    fn dubl_values() {
        assert_eq!(dubl_words("1"), Ok([0, 1]));
        assert_eq!(dubl_words("4096"), Ok([1, 0]));
        assert_eq!(dubl_words("-1"), Ok([0o7777, 0o7777]));
        assert_eq!(dubl_words("16777216"), Err(ConstError::Overflow));
        assert_eq!(dubl_words("1X"), Err(ConstError::Syntax));
    }

    #[test]
    fn fltg_reference_examples() {
        assert_eq!(fltg_words("1.0"), Ok([0o0001, 0o2000, 0o0000]));
        assert_eq!(fltg_words("0.1"), Ok([0o7775, 0o3146, 0o3146]));
        // -2.5 = -0.625 * 2^2; -0.625 in 24-bit two's complement is 5400 0000.
        assert_eq!(fltg_words("-2.5"), Ok([0o0002, 0o5400, 0o0000]));
        assert_eq!(fltg_words("0.0"), Ok([0, 0, 0]));
        // 1E3 = 1000 = 0.9765625 * 2^10; 0.9765625 * 2^23 = 8192000 = 0o37200000.
        assert_eq!(fltg_words("1E3"), Ok([0o0012, 0o3720, 0o0000]));
        assert_eq!(fltg_words("1.0E3"), fltg_words("1000"));
        assert_eq!(fltg_words("."), Err(ConstError::Syntax));
        assert_eq!(fltg_words("1E99999"), Err(ConstError::Syntax));
    }
}
