//! The listing text: palbart's columns (line number, field+address, word, marks, source),
//! diagnostics under the line they belong to, then the symbol table and the totals.

use std::collections::HashMap;
use std::fmt::Write;

use crate::{Assembly, Diagnostic, ListedWord, SymbolKind};

fn word_cols(w: &ListedWord, link_mark: char) -> String {
    format!(
        "{:05o}{} {:04o}{}",
        u32::from(w.field) << 12 | u32::from(w.address),
        if w.relocated { '*' } else { ' ' },
        w.word,
        if w.link { link_mark } else { ' ' }
    )
}

/// Render the listing. `pal8_marks` selects PAL8's `'` link mark instead of palbart's `@`.
pub(crate) fn render(asm: &Assembly, pal8_marks: bool) -> String {
    let link_mark = if pal8_marks { '\'' } else { '@' };
    let mut by_line: HashMap<(&str, usize), Vec<&Diagnostic>> = HashMap::new();
    for d in &asm.diagnostics {
        by_line
            .entry((d.file.as_str(), d.line))
            .or_default()
            .push(d);
    }
    let mut out = String::new();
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
                for w in &l.words {
                    let _ = writeln!(out, "      {}", word_cols(w, link_mark));
                }
            }
            Some(s) => {
                let text = &l.text;
                match (l.words.first(), l.value) {
                    (Some(w), _) => {
                        let _ = writeln!(out, "{:5} {}  {}", l.line, word_cols(w, link_mark), text);
                        for w in &l.words[1..] {
                            let _ = writeln!(out, "      {}", word_cols(w, link_mark));
                        }
                    }
                    (None, Some(v)) => {
                        let _ = writeln!(out, "{:5}        {:04o}  {}", l.line, v, text);
                    }
                    (None, None) => {
                        let _ = writeln!(out, "{:5}              {}", l.line, text);
                    }
                }
                let name = asm.sources.get(s).map_or("", String::as_str);
                if let Some(ds) = by_line.get(&(name, l.line)) {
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
    let listed: std::collections::HashSet<(usize, usize)> = asm
        .listing
        .iter()
        .filter_map(|l| l.source.map(|s| (s, l.line)))
        .collect();
    for d in &asm.diagnostics {
        let s = asm.sources.iter().position(|n| *n == d.file).unwrap_or(0);
        if !listed.contains(&(s, d.line)) {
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
        let mark = if s.undefined { '?' } else { ' ' };
        if s.kind == SymbolKind::Label {
            let _ = writeln!(
                out,
                "      {}{:<6} {:05o}",
                mark,
                s.name,
                u32::from(s.field) << 12 | u32::from(s.value)
            );
        } else {
            let _ = writeln!(out, "      {}{:<6}  {:04o}", mark, s.name, s.value);
        }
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
