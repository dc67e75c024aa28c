//! The listing text: palbart's columns (line number, field+address, word, marks, source),
//! diagnostics under the line they belong to, then the symbol table and the totals.

use std::collections::HashMap;
use std::fmt::Write;

use crate::engine::{Fnv, FnvSet};
use crate::{Assembly, Diagnostic, ListedWord, SymbolKind};

/// `v` in octal, zero-padded to at least `width` digits (as `{:0width$o}`).
fn push_octal(out: &mut String, v: u32, width: u32) {
    let needed = (32 - v.leading_zeros()).div_ceil(3).max(width);
    for i in (0..needed).rev() {
        out.push(char::from(b'0' + ((v >> (3 * i)) & 7) as u8));
    }
}

/// `n` in decimal, right-aligned in five columns (as `{:5}`).
fn push_line_number(out: &mut String, n: usize) {
    let mut digits = [0u8; 20];
    let mut len = 0;
    let mut v = n;
    loop {
        digits[len] = b'0' + (v % 10) as u8;
        len += 1;
        v /= 10;
        if v == 0 {
            break;
        }
    }
    for _ in len..5 {
        out.push(' ');
    }
    for &d in digits[..len].iter().rev() {
        out.push(char::from(d));
    }
}

/// The word columns, as `{:05o}{reloc} {:04o}{link}`. Written straight into the listing: a
/// `format!` per word was a fifth of the whole command's time on a large program.
fn push_word_cols(out: &mut String, w: &ListedWord, link_mark: char) {
    push_octal(out, u32::from(w.field) << 12 | u32::from(w.address), 5);
    out.push(if w.relocated { '*' } else { ' ' });
    out.push(' ');
    push_octal(out, u32::from(w.word), 4);
    out.push(if w.link { link_mark } else { ' ' });
}

/// A map hashed like the symbol table (small integer keys here).
type FnvMap<K, V> = HashMap<K, V, std::hash::BuildHasherDefault<Fnv>>;

/// Render the listing. `pal8_marks` selects PAL8's `'` link mark instead of palbart's `@`.
pub(crate) fn render(asm: &Assembly, pal8_marks: bool) -> String {
    let link_mark = if pal8_marks { '\'' } else { '@' };
    // Diagnostics are found by (source index, line), the index being the first source of the
    // diagnostic's file name; each listed line is looked up by its own source's first index
    // of that name. Keyed by name and line, with SipHash on the name for every listed line,
    // this was a tenth of rendering Kermit-12's listing; with no diagnostics nothing is looked
    // up at all.
    let first_of: Vec<Option<usize>> = asm
        .sources
        .iter()
        .map(|n| asm.sources.iter().position(|m| m == n))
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
    let mut out = String::with_capacity(text_len + 32 * asm.symbols.len() + 256);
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
                    out.push_str("      ");
                    push_word_cols(&mut out, w, link_mark);
                    out.push('\n');
                }
            }
            Some(s) => {
                let text = asm.line_text(l);
                let words = asm.line_words(l);
                match (words.first(), l.value) {
                    (Some(w), _) => {
                        push_line_number(&mut out, l.line);
                        out.push(' ');
                        push_word_cols(&mut out, w, link_mark);
                        out.push_str("  ");
                        out.push_str(text);
                        out.push('\n');
                        for w in &words[1..] {
                            out.push_str("      ");
                            push_word_cols(&mut out, w, link_mark);
                            out.push('\n');
                        }
                    }
                    (None, Some(v)) => {
                        push_line_number(&mut out, l.line);
                        out.push_str("        ");
                        push_octal(&mut out, u32::from(v), 4);
                        out.push_str("  ");
                        out.push_str(text);
                        out.push('\n');
                    }
                    (None, None) => {
                        push_line_number(&mut out, l.line);
                        out.push_str("              ");
                        out.push_str(text);
                        out.push('\n');
                    }
                }
                if !unlisted.is_empty() {
                    unlisted.remove(&(s, l.line));
                }
                if let Some(ds) = first_of
                    .get(s)
                    .copied()
                    .flatten()
                    .filter(|_| !by_line.is_empty())
                    .and_then(|first| by_line.get(&(first, l.line)))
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
    out.push_str("\n      Symbol Table\n\n");
    for s in &asm.symbols {
        // `      {mark}{name:<6} {:05o}` for a label, `      {mark}{name:<6}  {:04o}` else,
        // written directly (a `format!` per symbol was most of the table's cost).
        out.push_str("      ");
        out.push(if s.undefined { '?' } else { ' ' });
        out.push_str(&s.name);
        for _ in s.name.chars().count()..6 {
            out.push(' ');
        }
        if s.kind == SymbolKind::Label {
            out.push(' ');
            push_octal(&mut out, u32::from(s.field) << 12 | u32::from(s.value), 5);
        } else {
            out.push_str("  ");
            push_octal(&mut out, u32::from(s.value), 4);
        }
        out.push('\n');
    }
    let errors = asm.error_count();
    out.push('\n');
    match errors {
        0 => out.push_str("      No detected errors\n"),
        1 => out.push_str("      1 detected error\n"),
        n => {
            let _ = writeln!(out, "      {n} detected errors");
        }
    }
    match asm.links {
        0 => out.push_str("      No links generated\n"),
        1 => out.push_str("      1 link generated\n"),
        n => {
            let _ = writeln!(out, "      {n} links generated");
        }
    }
    out
}
