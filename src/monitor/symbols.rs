//! Program symbols for the monitor: labels and equates from PAL-8 source (assembled by pal8)
//! or from a `pal8 --json` file, so that `E ALGRTM` and `BREAK GOPL` work and the disassembly
//! names the addresses it can.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result, bail};

/// The built-in planner's labels and equates (build.rs).
const PLANNER_LABELS: &[(&str, u16, bool)] =
    include!(concat!(env!("OUT_DIR"), "/planner_labels.rs"));
/// The rig demonstration's.
const RIGDEMO_LABELS: &[(&str, u16, bool)] =
    include!(concat!(env!("OUT_DIR"), "/rigdemo_labels.rs"));

/// A program's symbol table: name → value, and for labels value → name.
#[derive(Debug, Clone, Default)]
pub struct Symbols {
    by_name: BTreeMap<String, u16>,
    labels: BTreeMap<u16, String>,
}

impl Symbols {
    /// No symbols.
    pub fn new() -> Symbols {
        Symbols::default()
    }

    /// Adds a symbol; a label also names its address in the disassembly.
    pub fn add(&mut self, name: &str, value: u16, label: bool) {
        let name = name.to_ascii_uppercase();
        if label {
            self.labels
                .entry(value & 0o7777)
                .or_insert_with(|| name.clone());
        }
        self.by_name.insert(name, value & 0o7777);
    }

    /// The value of `name` (any case).
    pub fn value(&self, name: &str) -> Option<u16> {
        self.by_name.get(&name.to_ascii_uppercase()).copied()
    }

    /// The label at `address`, if any.
    pub fn label(&self, address: u16) -> Option<&str> {
        self.labels.get(&(address & 0o7777)).map(String::as_str)
    }

    /// `address` by the nearest label at or below it on the same page: `ALGRTM`, `ALGRTM+1`
    /// (the offset in octal, as PAL-8 writes it), or `None` when no label of its page is below
    /// it.
    pub fn name_of(&self, address: u16) -> Option<String> {
        let address = address & 0o7777;
        let page = address & 0o7600;
        let (&at, name) = self.labels.range(page..=address).next_back()?;
        Some(if at == address {
            name.clone()
        } else {
            format!("{name}+{:o}", address - at)
        })
    }

    /// How many symbols are known.
    pub fn len(&self) -> usize {
        self.by_name.len()
    }

    /// The user's symbols as PAL-8 equates, to assemble an instruction with them.
    pub fn equates(&self) -> String {
        self.by_name
            .iter()
            .filter(|(name, _)| name.chars().next().is_some_and(|c| c.is_ascii_alphabetic()))
            .map(|(name, value)| format!("{name}={value:o}\n"))
            .collect()
    }

    /// The built-in planner's symbols (`E ALGRTM`, `BREAK GOPL` in `manip8 run`).
    pub fn planner() -> Symbols {
        Symbols::from_table(PLANNER_LABELS)
    }

    /// The built-in rig demonstration's symbols.
    pub fn rig_demo() -> Symbols {
        Symbols::from_table(RIGDEMO_LABELS)
    }

    /// Symbols from a table of (name, value, is a label), as build.rs embeds them.
    pub fn from_table(table: &[(&str, u16, bool)]) -> Symbols {
        let mut symbols = Symbols::new();
        for (name, value, label) in table {
            symbols.add(name, *value, *label);
        }
        symbols
    }

    /// Takes the labels and equates of an assembly (not the permanent symbols).
    pub fn from_assembly(asm: &pal8::Assembly) -> Symbols {
        let mut symbols = Symbols::new();
        for s in &asm.symbols {
            if s.undefined || s.field != 0 {
                continue;
            }
            match s.kind {
                pal8::SymbolKind::Label => symbols.add(&s.name, s.value, true),
                pal8::SymbolKind::Equate => symbols.add(&s.name, s.value, false),
                _ => {}
            }
        }
        symbols
    }

    /// Reads symbols from `file`: PAL-8 source (`.pa`, `.pal`: assembled) or a `pal8 --json`
    /// file (`.json`).
    pub fn read(file: &Path) -> Result<Symbols> {
        let text = std::fs::read_to_string(file)
            .with_context(|| format!("cannot read {}", file.display()))?;
        let ext = file
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("json") => Symbols::from_json(&text)
                .with_context(|| format!("{}: not a pal8 --json file", file.display())),
            _ => {
                let name = file.display().to_string();
                let asm =
                    pal8::assemble(&[pal8::Source::new(name, text)], &pal8::Options::default());
                if asm.has_errors() {
                    let first = asm
                        .diagnostics
                        .iter()
                        .find(|d| d.severity == pal8::Severity::Error)
                        .map(pal8::Diagnostic::render)
                        .unwrap_or_default();
                    bail!("{}: does not assemble:\n{first}", file.display());
                }
                Ok(Symbols::from_assembly(&asm))
            }
        }
    }

    /// Parses the `symbols` array of a `pal8 --json` document.
    pub fn from_json(text: &str) -> Result<Symbols> {
        let doc: serde_json::Value = serde_json::from_str(text).context("invalid JSON")?;
        let list = doc
            .get("symbols")
            .and_then(|s| s.as_array())
            .context("no \"symbols\" array")?;
        let mut symbols = Symbols::new();
        for (i, s) in list.iter().enumerate() {
            let name = s.get("name").and_then(|v| v.as_str());
            let value = s.get("value").and_then(|v| v.as_u64());
            let (Some(name), Some(value)) = (name, value) else {
                bail!("symbol {i}: needs a \"name\" and a \"value\"");
            };
            if value > 0o7777 {
                bail!("symbol {i} ({name}): value {value} is more than 12 bits");
            }
            let kind = s.get("kind").and_then(|v| v.as_str()).unwrap_or("label");
            let field = s.get("field").and_then(|v| v.as_u64()).unwrap_or(0);
            let undefined = s
                .get("undefined")
                .and_then(|v| v.as_bool())
                .unwrap_or(false);
            if undefined || field != 0 {
                continue;
            }
            match kind {
                "label" => symbols.add(name, value as u16, true),
                "equate" => symbols.add(name, value as u16, false),
                _ => {}
            }
        }
        Ok(symbols)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_address_is_named_by_its_pages_nearest_label_below() {
        let mut s = Symbols::new();
        s.add("ALGRTM", 0o400, true);
        s.add("PASS", 0o412, true);
        s.add("K7", 0o402, false);
        assert_eq!(s.name_of(0o400).as_deref(), Some("ALGRTM"));
        assert_eq!(s.name_of(0o401).as_deref(), Some("ALGRTM+1"));
        assert_eq!(s.name_of(0o411).as_deref(), Some("ALGRTM+11"));
        assert_eq!(s.name_of(0o577).as_deref(), Some("PASS+165"));
        // Not across a page boundary, and not from an equate.
        assert_eq!(s.name_of(0o377), None);
        assert_eq!(s.name_of(0o600), None);
    }

    #[test]
    fn labels_name_addresses_and_equates_do_not() {
        let asm = pal8::assemble(
            &[pal8::Source::new(
                "t.pa",
                "N=5\n*200\nSTART, CLA\nLOOP, JMP LOOP\n$\n",
            )],
            &pal8::Options::default(),
        );
        let s = Symbols::from_assembly(&asm);
        assert_eq!(s.value("start"), Some(0o200));
        assert_eq!(s.value("LOOP"), Some(0o201));
        assert_eq!(s.value("N"), Some(5));
        assert_eq!(s.label(0o201), Some("LOOP"));
        assert_eq!(s.label(5), None);
    }

    #[test]
    fn the_built_in_planner_s_labels_are_there() {
        let s = Symbols::planner();
        let algrtm = s.value("ALGRTM").expect("ALGRTM");
        assert_eq!(s.label(algrtm), Some("ALGRTM"));
        assert!(s.value("GOPL").is_some());
        assert!(Symbols::rig_demo().value("START").is_some());
    }

    #[test]
    fn json_symbols_are_checked() {
        let s = Symbols::from_json(
            r#"{"symbols":[{"name":"GOPL","value":1234,"field":0,"kind":"label","undefined":false}]}"#,
        )
        .unwrap();
        assert_eq!(s.value("GOPL"), Some(1234));
        assert!(Symbols::from_json(r#"{"symbols":[{"name":"X"}]}"#).is_err());
        assert!(Symbols::from_json(r#"{"symbols":[{"name":"X","value":9999}]}"#).is_err());
        assert!(Symbols::from_json("[").is_err());
    }
}
