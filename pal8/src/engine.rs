//! The two-pass assembler: statements, labels, origins, pseudo-ops and output.
//!
//! Pass 1 defines labels; pass 2 repeats everything with the full symbol table and keeps the
//! output and the diagnostics. Both passes run the same code so that locations agree.

use std::collections::{BTreeMap, HashMap, HashSet};

use crate::literals::Pool;
use crate::permanent;
use crate::{
    Assembly, Diagnostic, Image, ListedWord, ListingLine, Options, Record, Severity, Source,
    Symbol, SymbolKind,
};

/// At most this many diagnostics per source line and pass (the last says the rest are left out).
const MAX_DIAGS_PER_LINE: usize = 20;

/// A symbol name as read from a line: upper case, at most six ASCII letters and digits, held
/// inline. Every symbol in an expression used to be collected into a fresh `String` (an
/// allocation and a UTF-8 encoding per character), about 13 % of assembling Kermit-12; the
/// symbol table and the assembler's name sets are keyed by it too, so that a look-up neither
/// allocates nor validates text, and a name hashes as one 64-bit word.
#[derive(Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct Name {
    len: u8,
    bytes: [u8; 6],
}

impl Name {
    /// The first six characters of `chars` (ASCII letters and digits), upper-cased. Not
    /// shared with [`Self::new`]: its check for non-ASCII, per character here, was 2 % more
    /// instructions in assembling Kermit-12 (callgrind).
    fn fold(chars: &[char]) -> Self {
        let mut bytes = [0u8; 6];
        let mut len = 0;
        for &c in chars.iter().take(6) {
            // `read_symbol` stops at anything not ASCII alphanumeric, so this is exact.
            bytes[len] = (c as u8).to_ascii_uppercase();
            len += 1;
        }
        Name {
            len: len as u8,
            bytes,
        }
    }

    /// A name from text (the built-in tables' names, a name asked for by
    /// [`crate::Assembly::symbol`]): its six significant characters, upper-cased. Only ASCII
    /// is expected; anything else is replaced by `?`, which no symbol contains.
    pub(crate) fn new(name: &str) -> Self {
        let mut bytes = [0u8; 6];
        let mut len = 0;
        for c in name.chars().take(6) {
            bytes[len] = if c.is_ascii() {
                (c as u8).to_ascii_uppercase()
            } else {
                b'?'
            };
            len += 1;
        }
        Name {
            len: len as u8,
            bytes,
        }
    }

    /// The name's bytes (ASCII), for comparisons that need no `str`.
    pub(crate) fn as_bytes(&self) -> &[u8] {
        &self.bytes[..usize::from(self.len)]
    }

    /// The name as text.
    pub(crate) fn as_str(&self) -> &str {
        // Only ASCII bytes are ever stored, so this never fails.
        std::str::from_utf8(self.as_bytes()).unwrap_or("")
    }
}

impl std::hash::Hash for Name {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        let mut word = [0u8; 8];
        word[..6].copy_from_slice(&self.bytes);
        word[6] = self.len;
        state.write_u64(u64::from_le_bytes(word));
    }
}

impl std::ops::Deref for Name {
    type Target = str;

    fn deref(&self) -> &str {
        self.as_str()
    }
}

impl std::fmt::Display for Name {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::fmt::Debug for Name {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Debug::fmt(self.as_str(), f)
    }
}

impl PartialEq<&str> for Name {
    fn eq(&self, other: &&str) -> bool {
        self.as_bytes() == other.as_bytes()
    }
}

/// FNV-1a, the symbol table's hash: names are at most six characters, for which SipHash's
/// set-up cost dominated (about 5 % of assembling Kermit-12); the table is the assembler's own,
/// filled from source text, so resistance to chosen collisions is not needed.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fnv(u64);

impl Default for Fnv {
    fn default() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
}

impl std::hash::Hasher for Fnv {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
    }
}

/// The symbol table's map type.
pub(crate) type SymbolMap = HashMap<Name, Sym, std::hash::BuildHasherDefault<Fnv>>;
/// A set hashed like the symbol table (names, line numbers).
pub(crate) type FnvSet<T> = HashSet<T, std::hash::BuildHasherDefault<Fnv>>;

/// A symbol table entry during assembly.
#[derive(Debug, Clone)]
pub(crate) struct Sym {
    pub(crate) value: u16,
    pub(crate) kind: SymbolKind,
    pub(crate) field: u8,
    /// Built in, or made permanent by FIXTAB.
    pub(crate) perm: bool,
    /// The pass in which it was last defined (0 for built-ins).
    pub(crate) pass_seen: u8,
}

/// DUBL/FLTG mode: lines that start with a number are constants.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum DataMode {
    Dubl,
    Fltg,
}

/// Where an unclosed conditional began.
#[derive(Debug, Clone)]
pub(crate) struct SkipStart {
    pub(crate) file: usize,
    pub(crate) line: usize,
    pub(crate) col: usize,
    pub(crate) text: String,
}

/// The assembler's whole state.
pub(crate) struct Engine<'a> {
    pub(crate) opts: &'a Options,
    pub(crate) sources: &'a [Source],
    pub(crate) pass: u8,
    pub(crate) syms: SymbolMap,
    pub(crate) undefined_refs: FnvSet<Name>,
    pub(crate) labels_seen: FnvSet<Name>,
    pub(crate) field: u8,
    /// Physical location counter (12 bits).
    pub(crate) loc: u16,
    /// RELOC offset: logical = physical + offset (mod 4096), when relocating.
    pub(crate) reloc: Option<u16>,
    pub(crate) radix: u32,
    pub(crate) pools: Vec<Pool>,
    pub(crate) code_high: [u16; 32],
    pub(crate) punch: bool,
    pub(crate) wrapped: bool,
    pub(crate) records: Vec<Record>,
    pub(crate) listing: Vec<ListingLine>,
    /// The listing's words (each line holds a range of them).
    pub(crate) listed_words: Vec<ListedWord>,
    /// The current line's words, moved to `listed_words` when the line is listed (literal
    /// dumps in the middle of a line are listed before it, with their own words).
    pub(crate) line_words: Vec<ListedWord>,
    pub(crate) diags: Vec<Diagnostic>,
    pub(crate) links: usize,
    pub(crate) uo_lines: FnvSet<(usize, usize)>,
    // The line being assembled.
    pub(crate) file: usize,
    pub(crate) line_no: usize,
    pub(crate) chars: Vec<char>,
    pub(crate) pos: usize,
    pub(crate) cur: Option<ListingLine>,
    // Multi-line state.
    pub(crate) skip_depth: u32,
    pub(crate) skip_start: Option<SkipStart>,
    pub(crate) ended: bool,
    pub(crate) data_mode: Option<DataMode>,
    pub(crate) listing_off: bool,
    /// Set by a true conditional: statements continue after its `<`.
    pub(crate) resume: bool,
    /// The value of the expression evaluated last (for palbart's nested-literal quirk).
    pub(crate) last_expr: i32,
    /// Diagnostics made for the current line in this pass.
    pub(crate) line_diags: usize,
    /// Current nesting of literals being evaluated.
    pub(crate) literal_depth: u32,
    /// Equates whose value depends on a symbol that had no value when it was evaluated
    /// (`A=B` with B never defined, or circular `A=B`, `B=A`). Kept across the passes: a
    /// forward reference in pass 2 sees the pass-1 state.
    pub(crate) unsound: FnvSet<Name>,
    /// Set when the expression being evaluated reads an unsound symbol.
    pub(crate) unsound_hit: bool,
    /// Pass-2 forward references to equates: the pass-1 value they were given, checked when
    /// the equate is defined in pass 2.
    pub(crate) forward_uses: Vec<ForwardUse>,
    /// Lines read and words emitted in pass 1, to size pass 2's listing and records at once
    /// (growing them by doubling copied them and left a third of their pages unused).
    pub(crate) pass1_lines: usize,
    pub(crate) pass1_words: usize,
}

/// A pass-2 use of an equate before its pass-2 definition (so with its pass-1 value).
#[derive(Debug, Clone)]
pub(crate) struct ForwardUse {
    pub(crate) name: Name,
    pub(crate) value: u16,
    pub(crate) file: usize,
    pub(crate) line: usize,
    pub(crate) col: usize,
    pub(crate) text: String,
}

/// Run both passes and collect the result.
pub(crate) fn run(sources: &[Source], opts: &Options) -> Assembly {
    let mut e = Engine::new(sources, opts);
    e.run_pass(1);
    e.run_pass(2);
    e.finish()
}

/// A source's lines as a pass reads them: split at `\n`, a final newline does not start
/// another line, and a `\r` before a newline is dropped.
pub(crate) fn source_lines(text: &str) -> impl Iterator<Item = &str> {
    source_line_spans(text).map(|(_, l)| l)
}

/// [`source_lines`] with each line's byte offset in `text`.
pub(crate) fn source_line_spans(text: &str) -> impl Iterator<Item = (usize, &str)> {
    // A plain byte scan: source lines are short (about 33 bytes in Kermit-12), for which
    // `split_inclusive`'s word-at-a-time `memchr` and its bookkeeping cost more than they save.
    let mut at = 0;
    std::iter::from_fn(move || {
        let rest = text.get(at..).filter(|r| !r.is_empty())?;
        let start = at;
        let line = match rest.bytes().position(|b| b == b'\n') {
            Some(i) => {
                at += i + 1;
                &rest[..i]
            }
            None => {
                at = text.len();
                rest
            }
        };
        Some((start, line.strip_suffix('\r').unwrap_or(line)))
    })
}

/// The number (1-based; 1 for an empty text) and text of a source's last line, as
/// [`source_lines`] splits it.
pub(crate) fn last_line(text: &str) -> (usize, &str) {
    source_lines(text)
        .enumerate()
        .last()
        .map_or((1, ""), |(i, l)| (i + 1, l))
}

/// The code and words for a page whose code and literals collide: ZE on page zero, PE on
/// any other.
fn page_full(page: usize) -> (&'static str, &'static str) {
    if page == 0 {
        ("ZE", "page zero")
    } else {
        ("PE", "current page")
    }
}

pub(crate) fn is_blank(c: char) -> bool {
    matches!(c, ' ' | '\t' | '\x0c' | '\r' | '\0' | '\x0b' | '\x7f')
}

pub(crate) fn is_letter(c: char) -> bool {
    c.is_ascii_alphabetic()
}

impl<'a> Engine<'a> {
    pub(crate) fn new(sources: &'a [Source], opts: &'a Options) -> Self {
        let mut syms = SymbolMap::default();
        for &(name, value, kind) in permanent::PERMANENT {
            if opts.palbart && permanent::NOT_IN_PALBART.contains(&name) {
                continue;
            }
            syms.insert(
                Name::new(name),
                Sym {
                    value,
                    kind,
                    field: 0,
                    perm: true,
                    pass_seen: 0,
                },
            );
        }
        Engine {
            opts,
            sources,
            pass: 1,
            syms,
            undefined_refs: FnvSet::default(),
            labels_seen: FnvSet::default(),
            field: 0,
            loc: 0o200,
            reloc: None,
            radix: 8,
            pools: vec![Pool::default(); 32],
            code_high: [0; 32],
            punch: true,
            wrapped: false,
            records: Vec::new(),
            listing: Vec::new(),
            listed_words: Vec::new(),
            line_words: Vec::new(),
            diags: Vec::new(),
            links: 0,
            uo_lines: FnvSet::default(),
            file: 0,
            line_no: 0,
            chars: Vec::new(),
            pos: 0,
            cur: None,
            skip_depth: 0,
            skip_start: None,
            ended: false,
            data_mode: None,
            listing_off: false,
            resume: false,
            last_expr: 0,
            literal_depth: 0,
            line_diags: 0,
            unsound: FnvSet::default(),
            unsound_hit: false,
            forward_uses: Vec::new(),
            pass1_lines: 0,
            pass1_words: 0,
        }
    }

    // ----- diagnostics -------------------------------------------------------------------

    /// Record a diagnostic whatever the pass (for things only pass 1 can see).
    pub(crate) fn diag_now(
        &mut self,
        severity: Severity,
        code: &'static str,
        col: usize,
        message: impl Into<String>,
    ) {
        // A pathological line (thousands of bad characters) must not make thousands of
        // diagnostics, each holding a copy of the line.
        self.line_diags += 1;
        if self.line_diags > MAX_DIAGS_PER_LINE {
            return;
        }
        let (severity, code, message) = if self.line_diags == MAX_DIAGS_PER_LINE {
            (
                Severity::Error,
                "IC",
                "too many errors on this line; the rest are not reported".to_string(),
            )
        } else {
            (severity, code, message.into())
        };
        let file = self.source_name(self.file);
        self.diags.push(Diagnostic {
            code,
            severity,
            file,
            line: self.line_no,
            column: col + 1,
            message,
            source_line: self.chars.iter().collect(),
        });
    }

    /// The name of source `i`, as diagnostics show it.
    fn source_name(&self, i: usize) -> String {
        self.sources
            .get(i)
            .map(|s| s.name.clone())
            .unwrap_or_default()
    }

    /// An error, reported in pass 2 only.
    pub(crate) fn err(&mut self, code: &'static str, col: usize, message: impl Into<String>) {
        if self.pass == 2 {
            self.diag_now(Severity::Error, code, col, message);
        }
    }

    /// A warning, reported in pass 2 only.
    pub(crate) fn warn(&mut self, code: &'static str, col: usize, message: impl Into<String>) {
        if self.pass == 2 {
            self.diag_now(Severity::Warning, code, col, message);
        }
    }

    // ----- small cursor helpers -----------------------------------------------------------

    pub(crate) fn peek(&self) -> Option<char> {
        self.chars.get(self.pos).copied()
    }

    pub(crate) fn peek_at(&self, i: usize) -> Option<char> {
        self.chars.get(i).copied()
    }

    /// Skip blanks; `>` counts as a blank while assembling.
    pub(crate) fn skip_blanks(&mut self) {
        while let Some(c) = self.peek() {
            if is_blank(c) || c == '>' {
                self.pos += 1;
            } else {
                break;
            }
        }
    }

    pub(crate) fn at_blank(&self) -> bool {
        self.peek().is_some_and(is_blank)
    }

    /// Read a symbol at the cursor (which must be on a letter); returns the folded name.
    pub(crate) fn read_symbol(&mut self) -> Name {
        let rest = self.chars.get(self.pos..).unwrap_or_default();
        let len = rest
            .iter()
            .position(|c| !c.is_ascii_alphanumeric())
            .unwrap_or(rest.len());
        // Folded straight from the line: six characters, upper case (as `Name::new` folds).
        let name = Name::fold(&rest[..len]);
        self.pos += len;
        name
    }

    /// True at end of statement: end of line, comment or `;`.
    pub(crate) fn at_statement_end(&self) -> bool {
        matches!(self.peek(), None | Some('/') | Some(';'))
    }

    /// The logical location counter (what `.` and labels see).
    pub(crate) fn here(&self) -> u16 {
        (self.loc + self.reloc.unwrap_or(0)) & 0o7777
    }

    /// Is `name` defined at this point of the current pass (IFDEF's view)?
    pub(crate) fn defined_now(&self, name: Name) -> bool {
        self.syms
            .get(&name)
            .is_some_and(|s| s.perm || s.pass_seen == self.pass)
    }

    /// Note a reference to an undefined symbol.
    pub(crate) fn note_undefined(&mut self, name: Name) {
        if self.pass == 2 {
            self.undefined_refs.insert(name);
        }
    }

    // ----- passes ------------------------------------------------------------------------

    pub(crate) fn run_pass(&mut self, pass: u8) {
        self.pass = pass;
        self.field = 0;
        self.loc = 0o200;
        self.reloc = None;
        self.radix = 8;
        self.pools = vec![Pool::default(); 32];
        self.code_high = [0; 32];
        self.punch = true;
        self.wrapped = false;
        self.skip_depth = 0;
        self.skip_start = None;
        self.ended = false;
        self.data_mode = None;
        self.listing_off = false;
        self.labels_seen.clear();
        if pass == 2 {
            // Pass 2 reads what pass 1 read; a literal dump adds a line per page at most.
            self.listing.reserve(self.pass1_lines + 64);
            self.records
                .reserve(self.pass1_words + self.pass1_words / 8 + 64);
            self.listed_words.reserve(self.pass1_words + 64);
        }
        self.record(Record::Origin(0o200));
        let sources = self.sources;
        for (fi, src) in sources.iter().enumerate() {
            self.file = fi;
            for (li, (start, raw)) in source_line_spans(&src.text).enumerate() {
                self.line_no = li + 1;
                if pass == 1 {
                    self.pass1_lines += 1;
                }
                // One buffer for every line: a fresh Vec per line was a tenth of the time. An
                // ASCII line (nearly all) is widened byte by byte, with an exact length, rather
                // than decoded as UTF-8 one character at a time.
                self.chars.clear();
                if raw.is_ascii() {
                    self.chars.extend(raw.bytes().map(char::from));
                } else {
                    self.chars.extend(raw.chars());
                }
                self.pos = 0;
                self.line_diags = 0;
                if self.pass == 2 {
                    self.line_words.clear();
                    self.cur = Some(ListingLine {
                        source: Some(fi),
                        line: li + 1,
                        span: start..start + raw.len(),
                        value: None,
                        words: 0..0,
                    });
                }
                let listed_before = !self.listing_off;
                self.process_line();
                if let Some(mut l) = self.cur.take()
                    && (listed_before || !self.listing_off)
                {
                    let first = self.listed_words.len();
                    self.listed_words.append(&mut self.line_words);
                    l.words = first..self.listed_words.len();
                    self.listing.push(l);
                }
                if self.ended {
                    break;
                }
            }
            if self.ended {
                break;
            }
        }
        if !self.ended {
            self.line_diags = 0;
            if let Some(s) = self.skip_start.clone() {
                self.file = s.file;
                self.line_no = s.line;
                self.chars = s.text.chars().collect();
                self.err("PH", s.col, "conditional `<` is never closed by `>`");
            }
            // The note belongs to the last source's last line (line 1 of an empty file), with
            // that file's own text, whatever the loop or the PH report above left behind.
            if let Some(last) = sources.len().checked_sub(1) {
                let (line, text) = last_line(&sources[last].text);
                self.file = last;
                self.line_no = line;
                self.chars = text.chars().collect();
            }
            // palbart makes this an error unless `-$`; the end of the input is a clear enough
            // end (PAL8 ends the pass there too), so it is only a warning.
            self.warn("ND", 0, "no `$` at the end of the program");
            let _ = self.dump_pools(true);
        }
    }

    pub(crate) fn finish(mut self) -> Assembly {
        let mut symbols: Vec<Symbol> = self
            .syms
            .iter()
            // Built-ins are left out; symbols the program made (FIXTAB'ed or not) stay in.
            .filter(|(_, s)| !s.perm || s.pass_seen > 0)
            .map(|(n, s)| Symbol {
                name: n.to_string(),
                value: s.value,
                field: s.field,
                kind: s.kind,
                undefined: false,
            })
            .collect();
        for n in &self.undefined_refs {
            if !self.syms.contains_key(n) {
                symbols.push(Symbol {
                    name: n.to_string(),
                    value: 0,
                    field: 0,
                    kind: SymbolKind::Equate,
                    undefined: true,
                });
            }
        }
        // Names are unique (table keys, then names not in the table), so an unstable sort
        // gives the same order as a stable one, without the merge buffer.
        symbols.sort_unstable_by(|a, b| a.name.cmp(&b.name));
        let order: BTreeMap<&str, usize> = self
            .sources
            .iter()
            .enumerate()
            .map(|(i, s)| (s.name.as_str(), i))
            .collect();
        self.diags.sort_by_key(|d| {
            (
                order.get(d.file.as_str()).copied().unwrap_or(usize::MAX),
                d.line,
                d.column,
            )
        });
        Assembly {
            sources: self.sources.iter().map(|s| s.name.clone()).collect(),
            // The image is what the tape loads, so it can never disagree with the records.
            image: Image::from_records(&self.records),
            records: self.records,
            symbols,
            listing: self.listing,
            source_texts: self.sources.iter().map(|s| s.text.clone()).collect(),
            listed_words: self.listed_words,
            diagnostics: self.diags,
            links: self.links,
        }
    }

    // ----- output ------------------------------------------------------------------------

    /// Put a record on the tape: only in pass 2 and not under NOPUNCH. Every record goes
    /// through here, so that rule lives in one place.
    pub(crate) fn record(&mut self, r: Record) {
        if self.pass == 2 && self.punch {
            self.records.push(r);
        }
    }

    /// Write an origin record.
    pub(crate) fn origin_record(&mut self, addr: u16) {
        self.record(Record::Origin(addr));
    }

    /// Put a word at the current location and advance it.
    pub(crate) fn emit(&mut self, word: u16, link: bool, col: usize) {
        let word = word & 0o7777;
        if self.wrapped {
            self.err(
                "OV",
                col,
                "location counter passed 7777 and wrapped to 0000",
            );
            self.wrapped = false;
        }
        let phys = self.loc;
        let page = usize::from(phys >> 7);
        let off = phys & 0o177;
        if self.pools[page].low() <= off {
            let (code, what) = page_full(page);
            self.err(
                code,
                col,
                format!(
                    "{what} exceeded: code at {phys:04o} runs into the literals at {:04o}",
                    (phys & 0o7600) | self.pools[page].low()
                ),
            );
        }
        self.code_high[page] = self.code_high[page].max(off + 1);
        if self.pass == 1 {
            self.pass1_words += 1;
        }
        if self.pass == 2 {
            // No origin is added here even if the loader's address differs: `NOPUNCH`,
            // `*6600`, `ENPUNCH` is the idiom for code assembled for one place and punched
            // (loaded) at another, to be moved there at run time.
            self.record(Record::Data(word));
            let address = self.here();
            if self.cur.is_some() {
                self.line_words.push(ListedWord {
                    field: self.field,
                    address,
                    physical: phys,
                    word,
                    relocated: self.reloc.is_some(),
                    link,
                });
            }
        }
        if phys == 0o7777 {
            self.wrapped = true;
        }
        self.loc = (phys + 1) & 0o7777;
    }

    /// Show a value (for `=`, `*`, PAGE...) on the listing line.
    pub(crate) fn list_value(&mut self, v: u16) {
        if let Some(cur) = self.cur.as_mut() {
            cur.value = Some(v & 0o7777);
        }
    }

    /// Write out literal pools that have new entries: pages 31 down to 1, then page 0 when
    /// `with_zero` (palbart's order).
    pub(crate) fn dump_pools(&mut self, with_zero: bool) -> bool {
        let lowest = if with_zero { 0 } else { 1 };
        let mut dumped = false;
        for p in (lowest..32).rev() {
            let Some((off, words)) = self.pools[p].take_undumped() else {
                continue;
            };
            let base = ((p as u16) << 7) | off;
            dumped = true;
            if self.pass != 2 {
                continue;
            }
            self.record(Record::Origin(base));
            for &w in &words {
                self.record(Record::Data(w));
            }
            if !self.listing_off {
                let first = self.listed_words.len();
                let field = self.field;
                self.listed_words
                    .extend(words.iter().enumerate().map(|(i, &w)| ListedWord {
                        field,
                        address: base + i as u16,
                        physical: base + i as u16,
                        word: w,
                        relocated: false,
                        link: false,
                    }));
                self.listing.push(ListingLine {
                    source: None,
                    line: 0,
                    span: 0..0,
                    value: None,
                    words: first..self.listed_words.len(),
                });
            }
        }
        dumped
    }

    /// Add a literal to the current page's pool (or page 0's) and return its logical address.
    pub(crate) fn insert_literal(&mut self, page_zero: bool, value: u16, col: usize) -> u16 {
        let page = if page_zero {
            0
        } else {
            usize::from(self.loc >> 7)
        };
        let logical_page = if page_zero { 0 } else { self.here() & 0o7600 };
        let (code, what) = page_full(page);
        match self.pools[page].insert(value & 0o7777) {
            Some(off) => {
                if off < self.code_high[page] {
                    self.err(
                        code,
                        col,
                        format!(
                            "{what} exceeded: literal at {:04o} overlaps code",
                            ((page as u16) << 7) | off
                        ),
                    );
                }
                logical_page | off
            }
            None => {
                self.err(
                    code,
                    col,
                    format!("{what} exceeded: the literal pool is full"),
                );
                logical_page
            }
        }
    }

    /// Move to a new logical location (for `*` and PAGE): dump literals if the page changes,
    /// then write an origin.
    pub(crate) fn set_location(&mut self, logical: u16) {
        let phys = (logical.wrapping_sub(self.reloc.unwrap_or(0))) & 0o7777;
        if phys >> 7 != self.loc >> 7 {
            let _ = self.dump_pools(false);
        }
        self.loc = phys;
        self.wrapped = false;
        self.origin_record(phys);
    }

    // ----- lines and statements ----------------------------------------------------------

    pub(crate) fn process_line(&mut self) {
        if let Some(mode) = self.data_mode.filter(|_| self.skip_depth == 0) {
            let mut i = 0;
            while self.peek_at(i).is_some_and(is_blank) {
                i += 1;
            }
            match self.peek_at(i) {
                Some(c) if c.is_ascii_digit() || matches!(c, '-' | '+' | '.') => {
                    self.pos = i;
                    self.data_constants(mode);
                    return;
                }
                _ => self.data_mode = None,
            }
        }
        loop {
            if self.skip_depth > 0 {
                self.skip_text();
                if self.skip_depth > 0 {
                    return;
                }
            }
            self.skip_blanks();
            match self.peek() {
                None | Some('/') => return,
                Some(';') => {
                    self.pos += 1;
                    continue;
                }
                Some('$') => {
                    self.end_program();
                    return;
                }
                Some('*') => {
                    self.pos += 1;
                    self.origin_statement();
                }
                Some(c) if is_letter(c) => {
                    if self.symbol_statement() {
                        continue;
                    }
                    if self.ended {
                        return;
                    }
                }
                Some(_) => self.data_statement(),
            }
            if self.ended {
                return;
            }
            if self.skip_depth > 0 || std::mem::take(&mut self.resume) {
                continue;
            }
            self.end_statement();
        }
    }

    /// After a statement: only blanks, a comment, `;` or end of line may follow.
    pub(crate) fn end_statement(&mut self) {
        self.skip_blanks();
        if self.at_statement_end() {
            return;
        }
        let col = self.pos;
        let c = self.peek().unwrap_or(' ');
        let msg = match c {
            ')' | ']' => format!("`{c}` without a matching opening bracket"),
            '=' => "illegal `=`".to_string(),
            ',' => "illegal `,` (labels must be symbols)".to_string(),
            _ => format!("unexpected `{c}`"),
        };
        self.err(if c == '=' { "IE" } else { "IC" }, col, msg);
        while !self.at_statement_end() {
            self.pos += 1;
        }
    }

    /// Skip conditional text up to the matching `>`.
    pub(crate) fn skip_text(&mut self) {
        while let Some(c) = self.peek() {
            self.pos += 1;
            match c {
                '<' => self.skip_depth += 1,
                '>' => {
                    self.skip_depth -= 1;
                    if self.skip_depth == 0 {
                        self.skip_start = None;
                        return;
                    }
                }
                '$' if self.opts.palbart => {
                    self.pos -= 1;
                    self.skip_depth = 0;
                    self.skip_start = None;
                    return;
                }
                _ => {}
            }
        }
    }

    pub(crate) fn end_program(&mut self) {
        if self.skip_depth > 0 {
            self.skip_depth = 0;
        }
        let _ = self.dump_pools(true);
        self.ended = true;
    }

    /// A statement that starts with a symbol. Returns true if it was a label (so another
    /// statement may follow directly).
    pub(crate) fn symbol_statement(&mut self) -> bool {
        let start = self.pos;
        let name = self.read_symbol();
        let after = self.pos;
        self.skip_blanks();
        match self.peek() {
            Some(',') => {
                self.pos += 1;
                self.define_label(name, start);
                true
            }
            Some('=') => {
                self.pos += 1;
                self.assignment(name, start);
                false
            }
            _ => {
                // A label or equate of the same name shadows a pseudo-op, as in palbart's
                // symbol table (FUTIL's `ASCII,` label is then used as a word).
                let shadowed = self.syms.get(&name).is_some_and(|s| s.pass_seen > 0);
                if let Some(p) = permanent::pseudo(name.as_bytes(), self.opts.palbart)
                    && !shadowed
                {
                    self.pos = after;
                    self.pseudo_op(p, start);
                } else {
                    self.pos = start;
                    self.data_statement();
                }
                false
            }
        }
    }

    pub(crate) fn define_label(&mut self, name: Name, col: usize) {
        let value = self.here();
        let field = self.field;
        if self.labels_seen.contains(&name) {
            if let Some(s) = self.syms.get(&name)
                && s.value != value
            {
                let old = s.value;
                self.err(
                    "ID",
                    col,
                    format!("label {name} is already defined as {old:04o} (here {value:04o})"),
                );
                // palbart redefines it anyway (the last definition wins); PAL8 keeps the first.
                if self.opts.palbart
                    && let Some(s) = self.syms.get_mut(&name)
                {
                    s.value = value;
                    s.field = field;
                }
            }
            return;
        }
        if let Some(s) = self.syms.get(&name).cloned() {
            if !s.perm && s.pass_seen == self.pass && s.value != value {
                self.err(
                    "ID",
                    col,
                    format!(
                        "{name} is already defined as {:04o}; a label cannot redefine it to {value:04o}",
                        s.value
                    ),
                );
                return;
            }
            if self.pass == 2 && !s.perm && s.kind == SymbolKind::Label && s.value != value {
                self.err(
                    "PH",
                    col,
                    format!(
                        "phase error: label {name} was {:04o} in pass 1 and is {value:04o} in pass 2",
                        s.value
                    ),
                );
            }
        }
        self.labels_seen.insert(name);
        self.unsound.remove(&name);
        self.syms.insert(
            name,
            Sym {
                value,
                kind: SymbolKind::Label,
                field,
                perm: false,
                pass_seen: self.pass,
            },
        );
    }

    pub(crate) fn assignment(&mut self, name: Name, col: usize) {
        self.unsound_hit = false;
        let v = self.eval_list();
        let unsound =
            std::mem::take(&mut self.unsound_hit) || v.as_ref().is_some_and(|v| !v.defined);
        let Some(v) = v else {
            self.err("IE", col, format!("nothing after `{name}=`"));
            return;
        };
        self.list_value(v.value);
        // A right-hand side with a forward reference still defines the symbol (as 0, or what
        // the defined parts give) in pass 1, as palbart does, so that IFDEF and the literal
        // pools see the same thing in both passes; pass 2 then gives it its real value. (PAL8
        // leaves it undefined in pass 1 and flags IE, which makes IFDEF disagree between its
        // passes.) The undefined part itself is reported as US where it is used, in pass 2.
        if let Some(s) = self.syms.get(&name).cloned() {
            if s.kind == SymbolKind::Label && !s.perm && s.value != v.value {
                self.err(
                    "ID",
                    col,
                    format!(
                        "label {name} ({:04o}) cannot be given a new value with `=`",
                        s.value
                    ),
                );
                return;
            }
            let dec_permanent = s.pass_seen > 0 || permanent::PAL8_V13.contains(&name.as_str());
            if s.perm && dec_permanent && s.value != v.value && !self.opts.palbart && self.pass == 1
            {
                self.diag_now(
                    Severity::Warning,
                    "RD",
                    col,
                    format!(
                        "permanent symbol {name} redefined from {:04o} to {:04o}",
                        s.value, v.value
                    ),
                );
            }
        }
        if self.pass == 2
            && self
                .syms
                .get(&name)
                .is_some_and(|s| !s.perm && s.pass_seen == 1)
        {
            self.check_forward_uses(name, v.value);
        }
        if unsound {
            self.unsound.insert(name);
        } else {
            self.unsound.remove(&name);
        }
        self.syms.insert(
            name,
            Sym {
                value: v.value,
                kind: SymbolKind::Equate,
                field: 0,
                perm: false,
                pass_seen: self.pass,
            },
        );
    }

    /// Bookkeeping for reading symbol `name` (entry `s`) in an expression: an unsound value is
    /// error US in pass 2 (it has no real value, PAL8 would have it undefined), and a pass-2
    /// forward reference to an equate is remembered for [`Self::check_forward_uses`].
    pub(crate) fn symbol_soundness(&mut self, name: Name, s: &Sym, col: usize) {
        if s.perm {
            return;
        }
        if self.unsound.contains(&name) {
            self.unsound_hit = true;
            self.err(
                "US",
                col,
                format!(
                    "symbol {name} has no value: its definition depends on an undefined symbol \
                     or on itself"
                ),
            );
        } else if self.pass == 2 && s.kind == SymbolKind::Equate && s.pass_seen == 1 {
            self.forward_uses.push(ForwardUse {
                name,
                value: s.value & 0o7777,
                file: self.file,
                line: self.line_no,
                col,
                text: self.chars.iter().collect(),
            });
        }
    }

    /// `name` gets its first pass-2 value: every earlier pass-2 use of it had its pass-1
    /// value, which must be this one, or what was assembled there is wrong (`A=B+1`,
    /// `B=A+1`: A used B's pass-1 value). PAL8 has no phase-error code for an equate; it
    /// flags an equate it cannot evaluate IE, so that is the code used.
    fn check_forward_uses(&mut self, name: Name, value: u16) {
        let (mine, rest): (Vec<ForwardUse>, Vec<ForwardUse>) =
            std::mem::take(&mut self.forward_uses)
                .into_iter()
                .partition(|u| u.name == name);
        self.forward_uses = rest;
        for u in mine.into_iter().filter(|u| u.value != value) {
            let file = self.source_name(u.file);
            self.diags.push(Diagnostic {
                code: "IE",
                severity: Severity::Error,
                file,
                line: u.line,
                column: u.col + 1,
                message: format!(
                    "{name} is used before its definition with its pass-1 value {:04o}, but it is \
                     {value:04o} (circular or phase-dependent equate)",
                    u.value
                ),
                source_line: u.text,
            });
        }
    }

    pub(crate) fn origin_statement(&mut self) {
        let col = self.pos;
        // PAL8's STAR evaluates the whole expression, as a data word would be (so `*TAD
        // FENT&177` is 1007); palbart takes one blank-free expression and assembles the rest
        // of the line as another statement.
        let v = if self.opts.palbart {
            self.eval_single()
        } else {
            self.eval_list()
        };
        let Some(v) = v else {
            self.err("UO", col, "`*` needs an address");
            return;
        };
        if self.opts.palbart {
            self.resume = true;
        }
        if !v.defined {
            self.uo_lines.insert((self.file, self.line_no));
            self.err("UO", col, "undefined symbol in origin");
        } else if self.pass == 2 && self.uo_lines.contains(&(self.file, self.line_no)) {
            self.err(
                "UO",
                col,
                "origin uses a symbol defined later in the program (it was undefined in pass 1)",
            );
        }
        self.list_value(v.value);
        self.set_location(v.value);
    }

    pub(crate) fn data_statement(&mut self) {
        let col = self.pos;
        match self.eval_list() {
            Some(v) => self.emit(v.value, v.link, col),
            None => {
                let c = self.peek().unwrap_or(' ');
                if !self.at_statement_end() {
                    self.err(
                        if c == '=' { "IE" } else { "IC" },
                        col,
                        format!("unexpected `{c}`"),
                    );
                    self.pos += 1;
                }
            }
        }
    }

    /// An optional argument: `None` if the statement ends here.
    pub(crate) fn optional_arg(&mut self) -> Option<(u16, bool)> {
        self.skip_blanks();
        if self.at_statement_end() {
            return None;
        }
        self.eval_list().map(|v| (v.value, v.defined))
    }
}
