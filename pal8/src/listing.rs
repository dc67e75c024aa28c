//! The listing text: palbart's columns (line number, field+address, word, marks, source),
//! diagnostics under the line they belong to, then the symbol table and the totals.

use std::collections::HashMap;
use std::io::Write;

use crate::engine::{Fnv, FnvSet};
use crate::{Assembly, Diagnostic, ListedWord, SymbolKind};

/// `v` in octal, zero-padded to at least `width` digits (as `{:0width$o}`).
fn push_octal(out: &mut Vec<u8>, v: u32, width: u32) {
    let needed = (32 - v.leading_zeros()).div_ceil(3).max(width);
    for i in (0..needed).rev() {
        out.push(b'0' + ((v >> (3 * i)) & 7) as u8);
    }
}

/// `n` in decimal, right-aligned in five columns (as `{:5}`): formed in a small buffer from
/// the right and copied once (a push per character was most of the listing's cost).
fn push_line_number(out: &mut Vec<u8>, n: usize) {
    let mut buf = [b' '; 20];
    let mut at = buf.len();
    let mut v = n;
    loop {
        at -= 1;
        buf[at] = b'0' + (v % 10) as u8;
        v /= 10;
        if v == 0 {
            break;
        }
    }
    out.extend_from_slice(&buf[at.min(buf.len() - 5)..]);
}

/// The word columns, as `{:05o}{reloc} {:04o}{link}`. Written straight into the listing: a
/// `format!` per word was a fifth of the whole command's time on a large program. The usual
/// case (a 15-bit field and address, a 12-bit word) is formed in a fixed buffer.
fn push_word_cols(out: &mut Vec<u8>, w: &ListedWord, link_mark: u8) {
    let at = u32::from(w.field) << 12 | u32::from(w.address);
    let word = u32::from(w.word);
    let reloc = if w.relocated { b'*' } else { b' ' };
    let link = if w.link { link_mark } else { b' ' };
    if at <= 0o77777 && word <= 0o7777 {
        let mut buf = [0u8; 12];
        for (i, d) in buf[..5].iter_mut().enumerate() {
            *d = b'0' + ((at >> (3 * (4 - i))) & 7) as u8;
        }
        buf[5] = reloc;
        buf[6] = b' ';
        for (i, d) in buf[7..11].iter_mut().enumerate() {
            *d = b'0' + ((word >> (3 * (3 - i))) & 7) as u8;
        }
        buf[11] = link;
        out.extend_from_slice(&buf);
    } else {
        push_octal(out, at, 5);
        out.push(reloc);
        out.push(b' ');
        push_octal(out, word, 4);
        out.push(link);
    }
}

/// A map hashed like the symbol table (small integer keys here).
type FnvMap<K, V> = HashMap<K, V, std::hash::BuildHasherDefault<Fnv>>;

/// Render the listing. `pal8_marks` selects PAL8's `'` link mark instead of palbart's `@`.
pub(crate) fn render(asm: &Assembly, pal8_marks: bool) -> String {
    let link_mark = if pal8_marks { b'\'' } else { b'@' };
    // Diagnostics are found by (source index, line), the index being the first source of the
    // diagnostic's file name; each listed line is looked up by its own source's first index
    // of that name. Keyed by name and line, with SipHash on the name for every listed line,
    // this was a tenth of rendering Kermit-12's listing; with no diagnostics nothing is looked
    // up at all.
    let first_of: Vec<usize> = asm
        .sources
        .iter()
        .enumerate()
        .map(|(i, n)| asm.sources.iter().position(|m| m == n).unwrap_or(i))
        .collect();
    let diag_source: Vec<Option<usize>> = asm
        .diagnostics
        .iter()
        .map(|d| asm.sources.iter().position(|n| *n == d.file))
        .collect();
    let mut by_line: FnvMap<(usize, usize), Vec<&Diagnostic>> = FnvMap::default();
    for (d, s) in asm.diagnostics.iter().zip(&diag_source) {
        if let Some(s) = *s {
            by_line.entry((s, d.line)).or_default().push(d);
        }
    }
    // The lines diagnostics belong to (an unknown file counts as the first source's), to learn
    // which of them the listing shows; the others are printed after it.
    let mut unlisted: FnvSet<(usize, usize)> = asm
        .diagnostics
        .iter()
        .zip(&diag_source)
        .map(|(d, s)| (s.unwrap_or(0), d.line))
        .collect();
    let text_len: usize = asm.listing.iter().map(|l| l.span.len() + 24).sum();
    // Bytes, made a String once at the end: every piece is ASCII or a name or message that
    // is already a string, so the conversion cannot fail.
    let mut out: Vec<u8> = Vec::with_capacity(text_len + 32 * asm.symbols.len() + 256);
    let mut current: Option<usize> = None;
    for l in &asm.listing {
        // With several sources, say where each one starts (line numbers restart).
        if asm.sources.len() > 1
            && let Some(s) = l.source
            && current != Some(s)
        {
            current = Some(s);
            let _ = writeln!(out, "\n      {}\n", asm.sources[s]);
        }
        match l.source {
            None => {
                for w in asm.line_words(l) {
                    out.extend_from_slice(b"      ");
                    push_word_cols(&mut out, w, link_mark);
                    out.push(b'\n');
                }
            }
            Some(s) => {
                let text = asm.line_text(l);
                let words = asm.line_words(l);
                match (words.first(), l.value) {
                    (Some(w), _) => {
                        push_line_number(&mut out, l.line);
                        out.push(b' ');
                        push_word_cols(&mut out, w, link_mark);
                        out.extend_from_slice(b"  ");
                        out.extend_from_slice(text.as_bytes());
                        out.push(b'\n');
                        for w in &words[1..] {
                            out.extend_from_slice(b"      ");
                            push_word_cols(&mut out, w, link_mark);
                            out.push(b'\n');
                        }
                    }
                    (None, Some(v)) => {
                        push_line_number(&mut out, l.line);
                        out.extend_from_slice(b"        ");
                        push_octal(&mut out, u32::from(v), 4);
                        out.extend_from_slice(b"  ");
                        out.extend_from_slice(text.as_bytes());
                        out.push(b'\n');
                    }
                    (None, None) => {
                        push_line_number(&mut out, l.line);
                        out.extend_from_slice(b"              ");
                        out.extend_from_slice(text.as_bytes());
                        out.push(b'\n');
                    }
                }
                if !unlisted.is_empty() {
                    unlisted.remove(&(s, l.line));
                }
                if let Some(ds) = first_of
                    .get(s)
                    .filter(|_| !by_line.is_empty())
                    .and_then(|&first| by_line.get(&(first, l.line)))
                {
                    for d in ds {
                        let _ = writeln!(
                            out,
                            "      *** {}[{}] column {}: {}",
                            d.severity.as_str(),
                            d.code,
                            d.column,
                            d.message
                        );
                    }
                }
            }
        }
    }
    // Diagnostics on lines that were not listed (after `$`, XLIST, end of input).
    for (d, s) in asm.diagnostics.iter().zip(&diag_source) {
        if unlisted.contains(&(s.unwrap_or(0), d.line)) {
            let _ = writeln!(
                out,
                "      *** {}[{}] {}:{}:{}: {}",
                d.severity.as_str(),
                d.code,
                d.file,
                d.line,
                d.column,
                d.message
            );
        }
    }
    out.extend_from_slice(b"\n      Symbol Table\n\n");
    for s in &asm.symbols {
        // `      {mark}{name:<6} {:05o}` for a label, `      {mark}{name:<6}  {:04o}` else,
        // written directly (a `format!` per symbol was most of the table's cost).
        out.extend_from_slice(b"      ");
        out.push(if s.undefined { b'?' } else { b' ' });
        out.extend_from_slice(s.name.as_bytes());
        out.extend(std::iter::repeat_n(
            b' ',
            6usize.saturating_sub(s.name.chars().count()),
        ));
        if s.kind == SymbolKind::Label {
            out.push(b' ');
            push_octal(&mut out, u32::from(s.field) << 12 | u32::from(s.value), 5);
        } else {
            out.extend_from_slice(b"  ");
            push_octal(&mut out, u32::from(s.value), 4);
        }
        out.push(b'\n');
    }
    let errors = asm.error_count();
    out.push(b'\n');
    match errors {
        0 => out.extend_from_slice(b"      No detected errors\n"),
        1 => out.extend_from_slice(b"      1 detected error\n"),
        n => {
            let _ = writeln!(out, "      {n} detected errors");
        }
    }
    match asm.links {
        0 => out.extend_from_slice(b"      No links generated\n"),
        1 => out.extend_from_slice(b"      1 link generated\n"),
        n => {
            let _ = writeln!(out, "      {n} links generated");
        }
    }
    String::from_utf8(out).unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_are_the_formatted_ones() {
        for n in [0, 7, 12_345, 99_999, 100_000, 1_234_567] {
            let mut out = Vec::new();
            push_line_number(&mut out, n);
            assert_eq!(out, format!("{n:5}").into_bytes());
        }
        for (field, address, word) in [(0, 0, 0), (7, 0o7777, 0o7777), (3, 0o200, 0o1377)] {
            for (relocated, link) in [(false, false), (true, true)] {
                let w = ListedWord {
                    field,
                    address,
                    physical: address,
                    word,
                    relocated,
                    link,
                };
                let mut out = Vec::new();
                push_word_cols(&mut out, &w, b'@');
                let expected = format!(
                    "{:05o}{} {:04o}{}",
                    u32::from(field) << 12 | u32::from(address),
                    if relocated { '*' } else { ' ' },
                    word,
                    if link { '@' } else { ' ' }
                );
                assert_eq!(String::from_utf8(out).unwrap(), expected);
            }
        }
        // Out of the usual range (a field past 7 cannot be made, but the columns still widen).
        let w = ListedWord {
            field: 9,
            address: 1,
            physical: 1,
            word: 0o17777,
            relocated: false,
            link: false,
        };
        let mut out = Vec::new();
        push_word_cols(&mut out, &w, b'@');
        assert_eq!(out, b"110001  17777 ".to_vec());
    }
}
