//! Turning the operator's `--input` text into keystrokes.
//!
//! Scripts need characters a shell argument cannot carry easily (RETURN, ALT MODE, control
//! characters), so `--input` understands a few backslash escapes. Bad escapes are errors with
//! their position, never silently dropped.

/// Expands the escapes in `text`: `\r` RETURN, `\n` LINE FEED, `\t` TAB, `\e` ESCAPE (ALT MODE),
/// `\a` BELL, `\\` a backslash, `\NNN` an octal character code (1 to 3 digits, at most 177).
pub fn expand_escapes(text: &str) -> Result<String, String> {
    let mut out = String::with_capacity(text.len());
    let mut chars = text.char_indices().peekable();
    while let Some((i, c)) = chars.next() {
        if c != '\\' {
            out.push(c);
            continue;
        }
        let Some((_, e)) = chars.next() else {
            return Err(format!(
                "a lone backslash at character {} (write \\\\ for one)",
                i + 1
            ));
        };
        match e {
            'r' => out.push('\r'),
            'n' => out.push('\n'),
            't' => out.push('\t'),
            'e' => out.push('\u{1b}'),
            'a' => out.push('\u{7}'),
            '\\' => out.push('\\'),
            '0'..='7' => {
                let mut value = e.to_digit(8).unwrap_or(0);
                for _ in 0..2 {
                    match chars.peek() {
                        Some((_, d @ '0'..='7')) => {
                            value = value * 8 + d.to_digit(8).unwrap_or(0);
                            chars.next();
                        }
                        _ => break,
                    }
                }
                if value > 0o177 {
                    return Err(format!(
                        "\\{value:o} at character {} is not a 7-bit code (at most \\177)",
                        i + 1
                    ));
                }
                out.push(char::from(value as u8));
            }
            other => {
                return Err(format!(
                    "unknown escape \\{other} at character {} (known: \\r \\n \\t \\e \\a \\\\ \\NNN)",
                    i + 1
                ));
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_expand() {
        assert_eq!(expand_escapes(r"IS\r01,08\r").unwrap(), "IS\r01,08\r");
        assert_eq!(expand_escapes(r"\007\\\e").unwrap(), "\u{7}\\\u{1b}");
        assert_eq!(expand_escapes(r"\1234").unwrap(), "S4");
    }

    #[test]
    fn bad_escapes_say_where() {
        assert!(expand_escapes(r"AB\q").unwrap_err().contains("character 3"));
        assert!(
            expand_escapes("X\\")
                .unwrap_err()
                .contains("lone backslash")
        );
        assert!(expand_escapes(r"\377").unwrap_err().contains("7-bit"));
    }

    proptest::proptest! {
        #[test]
        fn any_text_expands_or_errs_without_panic(s in "\\PC{0,40}") {
            let _ = expand_escapes(&s);
        }

        #[test]
        fn text_without_backslashes_is_unchanged(s in "[^\\\\]{0,40}") {
            proptest::prop_assert_eq!(expand_escapes(&s).unwrap(), s);
        }
    }
}
