//! Pseudo-operations: PAGE, FIELD, RELOC, ZBLOCK, TEXT, DEVICE, FILENAME, the symbol-table
//! ones (EXPUNGE, FIXTAB, FIXMRI), conditionals, punch and listing control, DUBL and FLTG.

use crate::Record;
use crate::SymbolKind;
use crate::engine::{DataMode, Engine, SkipStart, Sym, is_blank, is_letter};
use crate::literals::Pool;
use crate::pack;
use crate::permanent::Pseudo;

impl Engine<'_> {
    pub(crate) fn pseudo_op(&mut self, p: Pseudo, col: usize) {
        match p {
            Pseudo::Decimal => self.radix = 10,
            Pseudo::Octal => self.radix = 8,
            Pseudo::Page => {
                let target = match self.optional_arg() {
                    Some((n, _)) => {
                        if n > 0o37 {
                            self.err("IP", col, format!("PAGE {n:o}: pages are 0 to 37"));
                        }
                        // Like plain PAGE, nothing happens (not even an origin) if already there.
                        let t = (n & 0o37) << 7;
                        (t != self.here()).then_some(t)
                    }
                    None => {
                        let h = self.here();
                        (h & 0o177 != 0).then(|| (h + 0o200) & 0o7600)
                    }
                };
                // PAGE always writes out the pools (palbart), even when it does not move:
                // this matters under NOPUNCH, where the dumped words are then never punched.
                let _ = self.dump_pools(false);
                if let Some(t) = target {
                    self.list_value(t);
                    self.set_location(t);
                }
            }
            Pseudo::Field => {
                let n = match self.optional_arg() {
                    Some((n, _)) if n > 7 => {
                        self.err("IP", col, format!("FIELD {n:o}: fields are 0 to 7"));
                        // PAL8 uses n & 7; palbart stays in the current field.
                        (!self.opts.palbart).then_some((n & 7) as u8)
                    }
                    Some((n, _)) => Some(n as u8),
                    None => Some((self.field + 1) & 7),
                };
                let _ = self.dump_pools(true);
                self.pools = vec![Pool::default(); 32];
                self.code_high = [0; 32];
                if let Some(n) = n {
                    self.record(Record::Field(n));
                    self.field = n;
                }
                let n = self.field;
                self.loc = 0o200;
                self.wrapped = false;
                self.origin_record(0o200);
                self.list_value(u16::from(n));
            }
            Pseudo::Reloc => {
                let arg = self.optional_arg();
                if !self.opts.palbart && self.dump_pools(false) {
                    // PAL8 dumps the literals here, so the code needs its origin again.
                    self.origin_record(self.loc);
                }
                self.reloc = arg.map(|(n, _)| n.wrapping_sub(self.loc) & 0o7777);
            }
            Pseudo::Zblock => {
                let Some((n, _)) = self.optional_arg() else {
                    self.err("IP", col, "ZBLOCK needs a count");
                    return;
                };
                if u32::from(self.loc) + u32::from(n) > 0o10000 {
                    self.err(
                        "OV",
                        col,
                        format!("ZBLOCK {n:o} at {:04o} runs past 7777", self.loc),
                    );
                    return;
                }
                for _ in 0..n {
                    self.emit(0, false, col);
                }
            }
            Pseudo::Text | Pseudo::Ascii => self.text(p == Pseudo::Ascii, col),
            Pseudo::Device | Pseudo::Filename => self.device_name(p == Pseudo::Filename, col),
            Pseudo::Expunge => {
                if self.pass == 1 {
                    self.syms.retain(|n, s| !s.perm || *n == "I" || *n == "Z");
                }
            }
            Pseudo::Fixtab => {
                if self.pass == 1 {
                    for s in self.syms.values_mut() {
                        if !s.perm {
                            s.perm = true;
                            if s.kind != SymbolKind::Mri {
                                s.kind = SymbolKind::Permanent;
                            }
                        }
                    }
                }
            }
            Pseudo::Fixmri => self.fixmri(col),
            Pseudo::Ifdef | Pseudo::Ifndef => {
                self.skip_blanks();
                if !self.peek().is_some_and(is_letter) {
                    self.err("IC", self.pos, "IFDEF/IFNDEF needs a symbol");
                    return;
                }
                let name = self.read_symbol();
                let d = self.defined_now(name);
                self.conditional(if p == Pseudo::Ifdef { d } else { !d }, col);
            }
            Pseudo::Ifzero | Pseudo::Ifnzro => {
                let v = self.eval_list().map(|v| v.raw).unwrap_or(0);
                self.conditional(if p == Pseudo::Ifzero { v == 0 } else { v != 0 }, col);
            }
            Pseudo::Nopunch => self.punch = false,
            Pseudo::Enpunch => self.punch = true,
            Pseudo::Xlist => {
                let arg = self.optional_arg();
                self.listing_off = match arg {
                    Some((v, _)) => v != 0,
                    None => !self.listing_off,
                };
                if self.listing_off || !self.opts.palbart {
                    self.cur = None;
                }
            }
            Pseudo::Eject => self.pos = self.chars.len(),
            // PAL8 documents PAUSE as the end of the current input file, but sources made
            // from concatenated paper tapes (MAINDEC-8I-D01C) put it between the tapes and
            // go on; DEC's own tape of that program has the code after it. So it is ignored,
            // as palbart ignores it.
            Pseudo::Pause => {}
            Pseudo::Dubl | Pseudo::Fltg => {
                let mode = if p == Pseudo::Dubl {
                    DataMode::Dubl
                } else {
                    DataMode::Fltg
                };
                self.data_mode = Some(mode);
                self.data_constants(mode);
            }
            Pseudo::Ignored => self.pos = self.chars.len(),
            Pseudo::Unsupported => {
                let name: String = self.chars[col..self.pos].iter().collect();
                self.err(
                    "IP",
                    col,
                    format!("{} is not supported", name.to_uppercase()),
                );
                self.pos = self.chars.len();
            }
        }
    }

    pub(crate) fn conditional(&mut self, cond: bool, col: usize) {
        self.skip_blanks_only();
        if self.peek() != Some('<') {
            self.err("IC", self.pos, "`<` expected after the condition");
            return;
        }
        self.pos += 1;
        self.resume = true;
        if !cond {
            self.skip_depth = 1;
            self.skip_start = Some(SkipStart {
                file: self.file,
                line: self.line_no,
                col,
                text: self.chars.iter().collect(),
            });
            self.skip_text();
        }
    }

    /// Skip blanks but not `>`.
    pub(crate) fn skip_blanks_only(&mut self) {
        while self.peek().is_some_and(is_blank) {
            self.pos += 1;
        }
    }

    pub(crate) fn text(&mut self, ascii: bool, col: usize) {
        self.skip_blanks_only();
        let Some(delim) = self.peek() else {
            self.err("IC", col, "TEXT needs a delimiter and a string");
            return;
        };
        self.pos += 1;
        let tw = self.opts.tab_width.max(1);
        // Display column of the cursor, kept up to date so tabs cost O(1) each.
        let mut column = self.display_column(self.pos);
        let mut chars = Vec::new();
        let mut closed = false;
        while let Some(c) = self.peek() {
            self.pos += 1;
            if c == delim {
                closed = true;
                break;
            }
            if c == '\t' {
                let n = tw - column % tw;
                column += n;
                if self.opts.palbart {
                    chars.extend(std::iter::repeat_n(' ', n));
                } else {
                    self.err("IC", self.pos - 1, "tab inside TEXT is skipped");
                }
                continue;
            }
            column += 1;
            chars.push(c);
        }
        if !closed {
            if self.opts.palbart {
                self.err("IC", col, format!("TEXT has no closing `{delim}`"));
            } else {
                self.warn(
                    "IC",
                    col,
                    format!("TEXT has no closing `{delim}`; ends at end of line"),
                );
            }
        }
        let words: Vec<u16> = if ascii {
            chars.iter().map(|&c| (c as u16 & 0o177) | 0o200).collect()
        } else {
            pack::text_words(&chars)
        };
        for w in words {
            self.emit(w, false, col);
        }
    }

    /// The 0-based display column of character `i` with tabs expanded.
    pub(crate) fn display_column(&self, i: usize) -> usize {
        let tw = self.opts.tab_width.max(1);
        let mut col = 0;
        for &c in &self.chars[..i.min(self.chars.len())] {
            col = if c == '\t' {
                (col / tw + 1) * tw
            } else {
                col + 1
            };
        }
        col
    }

    pub(crate) fn device_name(&mut self, filename: bool, col: usize) {
        self.skip_blanks_only();
        let name = self.read_alnum();
        let words = if filename {
            let mut w = pack::sixbit_words(&name.chars().take(6).collect::<String>(), 3);
            let ext = if self.peek() == Some('.') {
                self.pos += 1;
                self.read_alnum()
            } else {
                String::new()
            };
            w.extend(pack::sixbit_words(
                &ext.chars().take(2).collect::<String>(),
                1,
            ));
            w
        } else {
            pack::sixbit_words(&name.chars().take(4).collect::<String>(), 2)
        };
        if name.is_empty() {
            self.err("IP", col, "DEVICE/FILENAME needs a name");
        }
        for w in words {
            self.emit(w, false, col);
        }
    }

    pub(crate) fn read_alnum(&mut self) -> String {
        let start = self.pos;
        while self.peek().is_some_and(|c| c.is_ascii_alphanumeric()) {
            self.pos += 1;
        }
        self.chars[start..self.pos]
            .iter()
            .map(|c| c.to_ascii_uppercase())
            .collect()
    }

    pub(crate) fn fixmri(&mut self, col: usize) {
        self.skip_blanks_only();
        if !self.peek().is_some_and(is_letter) {
            self.err("IP", col, "FIXMRI needs NAME=value");
            return;
        }
        let name = self.read_symbol();
        self.skip_blanks_only();
        if self.peek() != Some('=') {
            self.err("IP", col, "FIXMRI needs NAME=value");
            return;
        }
        self.pos += 1;
        let Some(v) = self.eval_list() else {
            self.err("IP", col, "FIXMRI needs NAME=value");
            return;
        };
        self.list_value(v.value);
        self.syms.insert(
            name,
            Sym {
                value: v.value,
                kind: SymbolKind::Mri,
                field: 0,
                perm: false,
                pass_seen: self.pass,
            },
        );
    }

    /// DUBL/FLTG constants on the rest of the line, separated by blanks or `;`.
    pub(crate) fn data_constants(&mut self, mode: DataMode) {
        loop {
            while self.peek().is_some_and(|c| is_blank(c) || c == ';') {
                self.pos += 1;
            }
            if matches!(self.peek(), None | Some('/')) {
                return;
            }
            let start = self.pos;
            while self
                .peek()
                .is_some_and(|c| !is_blank(c) && c != ';' && c != '/')
            {
                self.pos += 1;
            }
            let tok: String = self.chars[start..self.pos].iter().collect();
            let words: Vec<u16> = match mode {
                DataMode::Dubl => match pack::dubl_words(&tok) {
                    Ok(w) => w.to_vec(),
                    Err(e) => {
                        self.const_error(&e, &tok, start);
                        vec![0, 0]
                    }
                },
                DataMode::Fltg => match pack::fltg_words(&tok) {
                    Ok(w) => w.to_vec(),
                    Err(e) => {
                        self.const_error(&e, &tok, start);
                        vec![0, 0, 0]
                    }
                },
            };
            for w in words {
                self.emit(w, false, start);
            }
        }
    }

    pub(crate) fn const_error(&mut self, e: &pack::ConstError, tok: &str, col: usize) {
        let what = match e {
            pack::ConstError::Syntax => "is not a valid constant",
            pack::ConstError::Overflow => "does not fit",
        };
        self.err("IC", col, format!("`{tok}` {what}"));
    }
}
