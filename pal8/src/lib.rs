//! pal8: a PAL-8 assembler for the PDP-8.
//!
//! It reads DEC PAL8 sources (the OS/8 assembler's language) and produces the memory image DEC's
//! PAL8 does (checked against binaries DEC's PAL8 made) or, with [`Options::palbart`], exactly
//! palbart 2.13's, together with the tape records (origins, data and field settings in
//! palbart's order), a symbol table, a listing and diagnostics. Several sources assemble as one
//! program, as PAL8 does with `PAL8 BIN<PARAM,PROG`.
//!
//! ```
//! let src = pal8::Source::new("hello.pa", "*200\nCLA CLL\nTAD (5)\nHLT\n$\n");
//! let asm = pal8::assemble(&[src], &pal8::Options::default());
//! assert!(!asm.has_errors());
//! assert_eq!(asm.image.get(0, 0o200), Some(0o7300));
//! assert_eq!(asm.image.get(0, 0o201), Some(0o1377)); // TAD via the literal at 0377
//! assert_eq!(asm.image.get(0, 0o377), Some(0o0005));
//! ```
//!
//! Module map: [`permanent`](crate) symbols, `pack` (TEXT/DEVICE/FILENAME/DUBL/FLTG words),
//! `literals` (page pools), `engine` (the two passes and statements), `pseudo` (pseudo-ops), `expr`
//! (expressions; `chain` is PAL8's left-to-right chain), `listing` (listing text). Tape records, images and the BIN/RIM writers are
//! [`pdp8::tape`]'s.
//!
//! The library never prints and never reads files; the `pal8` binary does that.

mod chain;
mod engine;
mod expr;
mod listing;
mod literals;
mod pack;
mod permanent;
mod pseudo;

pub use pdp8::tape::{Image, Location, Record};

/// One input file, already read into memory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Source {
    /// The name used in diagnostics and the listing (normally the file path).
    pub name: String,
    /// The whole text of the file.
    pub text: String,
}

impl Source {
    /// A source from a name and its text.
    pub fn new(name: impl Into<String>, text: impl Into<String>) -> Self {
        Source {
            name: name.into(),
            text: text.into(),
        }
    }
}

/// Assembly options.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Options {
    /// Copy palbart 2.13 where it differs from DEC PAL8 (see docs/pal8.md): blank-separated
    /// expressions ORed together instead of PAL8's one chain with blank as an OR operator
    /// (`CDF 40-50` is 7771, not 6171), `*` taking one blank-free expression (the rest of the
    /// line is a word at the new location), 16-bit signed arithmetic, its nested-literal quirk, no literal dump at RELOC, TEXT needs its closing
    /// delimiter and tabs become blanks first, no `IZ`/`RD` checks, ASCII/RIMPUN/BINPUN/SEGMNT
    /// are pseudo-ops, and pal8's extra permanent symbols (CAM, the EAE names) are absent.
    pub palbart: bool,
    /// Generate links for off-page references (default). When false, each is error `LG`.
    pub links: bool,
    /// Tab stops for palbart's tab expansion in TEXT (default 8).
    pub tab_width: usize,
    /// What to do with an illegal operate combination (pal8's own check `OC`, which neither
    /// PAL8 nor palbart makes): an error by default. DEC's own sources have a few genuine
    /// ones that PAL8 assembled silently (CREF's `SZL CLL`), so they build with
    /// [`OperateCheck::Warn`] or [`OperateCheck::Off`]. The word is the same in every case.
    pub operate_check: OperateCheck,
}

/// How the illegal-operate-combination check (`OC`) reports what it finds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum OperateCheck {
    /// Error OC (the default): the assembly has errors.
    #[default]
    Error,
    /// Warning OC: reported, but the assembly is clean.
    Warn,
    /// No check at all (as PAL8 and palbart): not even the `TAD CLA` warning.
    Off,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            palbart: false,
            links: true,
            tab_width: 8,
            operate_check: OperateCheck::Error,
        }
    }
}

/// How serious a diagnostic is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Severity {
    /// Informational only (not produced at present; kept for callers' matching).
    Note,
    /// The output is produced and probably what was meant, but look.
    Warning,
    /// The output is wrong or incomplete.
    Error,
}

impl Severity {
    /// "note", "warning" or "error".
    pub fn as_str(self) -> &'static str {
        match self {
            Severity::Note => "note",
            Severity::Warning => "warning",
            Severity::Error => "error",
        }
    }
}

/// One problem found in the source.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Diagnostic {
    /// PAL8's two-letter code (US, IC, ...) or one of pal8's own (OC, OV, ...); see docs/pal8.md.
    pub code: &'static str,
    /// How serious it is.
    pub severity: Severity,
    /// The source's name.
    pub file: String,
    /// 1-based line number within that source.
    pub line: usize,
    /// 1-based character column (a tab counts as one character).
    pub column: usize,
    /// What is wrong, in words.
    pub message: String,
    /// The whole source line, for showing a caret.
    pub source_line: String,
}

impl Diagnostic {
    /// `file:line:col: error[US]: message`, then the line, then a caret under the column.
    pub fn render(&self) -> String {
        let mut caret: String = self
            .source_line
            .chars()
            .take(self.column.saturating_sub(1))
            .map(|c| if c == '\t' { '\t' } else { ' ' })
            .collect();
        caret.push('^');
        format!(
            "{}:{}:{}: {}[{}]: {}\n    {}\n    {}",
            self.file,
            self.line,
            self.column,
            self.severity.as_str(),
            self.code,
            self.message,
            self.source_line,
            caret
        )
    }
}

/// What kind of symbol a table entry is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SymbolKind {
    /// Defined by `TAG,`.
    Label,
    /// Defined by `NAME=expr`.
    Equate,
    /// A permanent (built-in or FIXTAB'ed) symbol.
    Permanent,
    /// A memory-reference instruction (built-in or FIXMRI).
    Mri,
}

/// One entry of the final symbol table.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Symbol {
    /// Upper-case name, at most six characters.
    pub name: String,
    /// 12-bit value.
    pub value: u16,
    /// The field a label was defined in (0 for everything else).
    pub field: u8,
    /// How it was defined.
    pub kind: SymbolKind,
    /// True if it was referenced but never defined.
    pub undefined: bool,
}

/// A word shown on a listing line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ListedWord {
    /// Field of the word.
    pub field: u8,
    /// Address as the program sees it (relocated under RELOC).
    pub address: u16,
    /// Physical address where the word is loaded.
    pub physical: u16,
    /// The word.
    pub word: u16,
    /// True when assembled under RELOC.
    pub relocated: bool,
    /// True when the instruction goes through a generated link.
    pub link: bool,
}

/// One line of the listing. Its text and words are ranges into the assembly's
/// [`Assembly::source_texts`] and [`Assembly::listed_words`] (read them with
/// [`Assembly::line_text`] and [`Assembly::line_words`]): a string and a vector of its own
/// per line were two allocations per source line and most of the memory the command touched.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ListingLine {
    /// Index into the sources (`None` for generated lines such as literal dumps).
    pub source: Option<usize>,
    /// 1-based line number in that source (0 for generated lines).
    pub line: usize,
    /// Byte range of the line's text in its source's text (empty for generated lines).
    pub span: std::ops::Range<usize>,
    /// A value printed without an address (for `=`, `*`, PAGE, ...).
    pub value: Option<u16>,
    /// Range of the words this line assembled in [`Assembly::listed_words`].
    pub words: std::ops::Range<usize>,
}

/// Everything one assembly produces.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Assembly {
    /// The source names, in the order given.
    pub sources: Vec<String>,
    /// The memory image the tape loads.
    pub image: Image,
    /// Tape records in palbart's order.
    pub records: Vec<Record>,
    /// The program's own symbols sorted by name (FIXTAB'ed ones included, as
    /// [`SymbolKind::Permanent`] or [`SymbolKind::Mri`]), then names used but never defined
    /// (with `undefined` set). Built-in permanent symbols are not listed.
    pub symbols: Vec<Symbol>,
    /// The listing, line by line, including literal dumps.
    pub listing: Vec<ListingLine>,
    /// The sources' texts, in the order given (what the listing lines' spans index).
    pub source_texts: Vec<String>,
    /// Every listed word, in listing order (what the listing lines' word ranges index).
    pub listed_words: Vec<ListedWord>,
    /// Every problem found, in source order.
    pub diagnostics: Vec<Diagnostic>,
    /// Number of links generated for off-page references.
    pub links: usize,
}

impl Assembly {
    /// True if any diagnostic is an error.
    pub fn has_errors(&self) -> bool {
        self.diagnostics
            .iter()
            .any(|d| d.severity == Severity::Error)
    }

    /// Number of error diagnostics.
    pub fn error_count(&self) -> usize {
        self.diagnostics
            .iter()
            .filter(|d| d.severity == Severity::Error)
            .count()
    }

    /// A symbol's entry by name (case-insensitive, six significant characters).
    pub fn symbol(&self, name: &str) -> Option<&Symbol> {
        let key = engine::Name::new(name);
        self.symbols.iter().find(|s| key == s.name.as_str())
    }

    /// The source text of listing line `l` (empty for generated lines).
    pub fn line_text(&self, l: &ListingLine) -> &str {
        l.source
            .and_then(|s| self.source_texts.get(s))
            .and_then(|t| t.get(l.span.clone()))
            .unwrap_or("")
    }

    /// The words listing line `l` assembled.
    pub fn line_words(&self, l: &ListingLine) -> &[ListedWord] {
        self.listed_words.get(l.words.clone()).unwrap_or_default()
    }

    /// The listing as text (palbart's column layout, with errors inline and the symbol table at
    /// the end). `pal8_marks` uses PAL8's `'` for links instead of palbart's `@`.
    pub fn listing_text(&self, pal8_marks: bool) -> String {
        listing::render(self, pal8_marks)
    }

    /// Source map: (field, physical address, source index, line) for every assembled word.
    pub fn source_map(&self) -> Vec<(u8, u16, usize, usize)> {
        self.listing
            .iter()
            .filter_map(|l| l.source.map(|s| (s, l)))
            .flat_map(|(s, l)| {
                self.line_words(l)
                    .iter()
                    .map(move |w| (w.field, w.physical, s, l.line))
            })
            .collect()
    }

    /// The BIN tape: palbart's 240-frame leader, the records, checksum, 8-frame trailer.
    pub fn bin(&self) -> Vec<u8> {
        pdp8::tape::bin::encode(&self.records, &pdp8::tape::bin::BinOptions::default())
    }

    /// The RIM tape (palbart's leader and trailer). Fails if the program sets a field, which
    /// RIM cannot express.
    pub fn rim(&self) -> Result<Vec<u8>, pdp8::tape::TapeError> {
        pdp8::tape::rim::encode(&self.records, &pdp8::tape::rim::RimOptions::default())
    }
}

/// Assemble `sources` as one program (two passes).
///
/// Never panics; every problem is a [`Diagnostic`] in the result.
pub fn assemble(sources: &[Source], options: &Options) -> Assembly {
    engine::run(sources, options)
}
