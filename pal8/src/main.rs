//! The `pal8` command: assemble PAL-8 sources to BIN or RIM tape, with listing, symbols and a
//! JSON description for the emulator's debugger.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Parser;
use serde_json::json;

/// Assemble PAL-8 sources (several files assemble as one program, as PAL8 does).
#[derive(Parser, Debug)]
#[command(name = "pal8", version, about)]
struct Cli {
    /// Source files, assembled in order as one program.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Output tape (default: the first source with .bin, or .rim with --rim).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Punch RIM format instead of BIN.
    #[arg(long)]
    rim: bool,
    /// Write a listing.
    #[arg(long, value_name = "OUT.lst")]
    list: Option<PathBuf>,
    /// Print the symbol table on standard output.
    #[arg(long)]
    symbols: bool,
    /// Write image, symbols and source map as JSON.
    #[arg(long, value_name = "OUT.json")]
    json: Option<PathBuf>,
    /// Make off-page references errors instead of generating links.
    #[arg(long)]
    no_links: bool,
    /// List every generated link (warning LG), as DEC PAL8 does with /E. Without it only their
    /// number is reported, at the end.
    #[arg(long, conflicts_with = "no_links")]
    warn_links: bool,
    /// Copy palbart 2.13's behaviour where it differs from DEC PAL8.
    #[arg(long)]
    palbart: bool,
    /// Illegal operate combinations (OC, pal8's own check): an error (default), a warning,
    /// or not checked (to build DEC sources with genuine ones, such as CREF's `SZL CLL`).
    #[arg(
        long,
        value_enum,
        value_name = "error|warn|off",
        default_value = "error"
    )]
    oc: OcArg,
}

/// The `--oc` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
enum OcArg {
    /// OC is an error.
    Error,
    /// OC is a warning.
    Warn,
    /// No OC check.
    Off,
}

fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        // The reader of standard output went away (`pal8 x.pa --symbols | head -1`): nothing
        // is wrong, and nobody is left to tell.
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            say(format_args!("pal8: {e:#}"));
            ExitCode::from(2)
        }
    }
}

/// Whether `error` comes from writing to a pipe whose reader has closed it.
fn is_broken_pipe(error: &anyhow::Error) -> bool {
    error.chain().any(|cause| {
        cause
            .downcast_ref::<std::io::Error>()
            .is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// One line to standard error. A closed standard error is not worth a panic (as `eprintln!`
/// would): the message is dropped.
fn say(text: std::fmt::Arguments<'_>) {
    let _ = writeln!(std::io::stderr().lock(), "{text}");
}

/// Whether PAL-8 source text can hold byte `b`: source is 7-bit text (the parity bit some
/// tapes carry is ignored), printing characters and the layout controls HT, LF, VT, FF, CR,
/// with the paper tape's NUL leader, RUBOUT fill and OS/8's Ctrl-Z end of file. A BIN or RIM
/// tape is mostly 6-bit frames, control codes as text.
fn is_text_byte(b: u8) -> bool {
    let c = b & 0x7f;
    // Non-short-circuit `|`: byte comparisons only, without a branch, so that
    // [`is_all_text`]'s loop can be vectorised.
    (c >= 0x20) | (c == 0) | (c.wrapping_sub(b'\t') <= 0x0d - b'\t') | (c == 0x1a)
}

/// The first byte of `bytes` that is not text ([`is_text_byte`]), with its offset.
fn first_non_text(bytes: &[u8]) -> Option<(usize, u8)> {
    bytes
        .iter()
        .copied()
        .enumerate()
        .find(|&(_, b)| !is_text_byte(b))
}

/// Whether every byte is text, in one branch-free pass the compiler can vectorise: the search
/// with its early exit was 3 % of assembling Kermit-12.
fn is_all_text(bytes: &[u8]) -> bool {
    bytes.iter().fold(true, |ok, &b| ok & is_text_byte(b))
}

/// Refuses a file that is not text, once, naming the first byte that is not (searched for
/// only in a file that fails the fast test).
fn check_text(file: &Path, bytes: &[u8]) -> Result<()> {
    if is_all_text(bytes) {
        return Ok(());
    }
    if let Some((offset, byte)) = first_non_text(bytes) {
        anyhow::bail!(
            "{}: not PAL-8 source text: byte {offset} (0x{offset:x}) is {byte:#04x}, which no \
             source holds (a binary file, perhaps a BIN or RIM tape?)",
            file.display()
        );
    }
    Ok(())
}

/// Fail (exit 2) if an output would be written over one of the sources: `pal8 src.bin` (a
/// source named .bin) would otherwise punch its tape over its own text. Paths are compared
/// canonicalized, so `./a.pa`, `dir/../a.pa` and links are caught; an output that does not exist
/// yet cannot be an input.
fn refuse_overwriting_inputs<'a>(
    inputs: &[PathBuf],
    outputs: impl IntoIterator<Item = Option<&'a PathBuf>>,
) -> Result<()> {
    let inputs: Vec<PathBuf> = inputs
        .iter()
        .map(|p| std::fs::canonicalize(p).unwrap_or_else(|_| p.clone()))
        .collect();
    for out in outputs.into_iter().flatten() {
        let Ok(canon) = std::fs::canonicalize(out) else {
            continue;
        };
        if inputs.contains(&canon) {
            anyhow::bail!(
                "refusing to write {} over one of the source files (choose another output with -o, --list or --json)",
                out.display()
            );
        }
    }
    Ok(())
}

fn run() -> Result<bool> {
    let cli = Cli::parse();
    let out = cli
        .output
        .clone()
        .unwrap_or_else(|| cli.files[0].with_extension(if cli.rim { "rim" } else { "bin" }));
    refuse_overwriting_inputs(
        &cli.files,
        [Some(&out), cli.list.as_ref(), cli.json.as_ref()],
    )?;
    let mut sources = Vec::new();
    for f in &cli.files {
        let mut bytes = std::fs::read(f).with_context(|| format!("cannot read {}", f.display()))?;
        check_text(f, &bytes)?;
        // PAL sources are 7-bit; strip the parity bit some tapes carry. Masked in place: the
        // masked bytes are ASCII, so they are the text as they are (collecting them as chars
        // into a new String was 6 % of assembling Kermit-12).
        for b in &mut bytes {
            *b &= 0x7f;
        }
        let text = String::from_utf8(bytes)
            .with_context(|| format!("{}: not ASCII after masking", f.display()))?;
        sources.push(pal8::Source::new(f.display().to_string(), text));
    }
    let options = pal8::Options {
        palbart: cli.palbart,
        links: !cli.no_links,
        operate_check: match cli.oc {
            OcArg::Error => pal8::OperateCheck::Error,
            OcArg::Warn => pal8::OperateCheck::Warn,
            OcArg::Off => pal8::OperateCheck::Off,
        },
        ..pal8::Options::default()
    };
    let asm = pal8::assemble(&sources, &options);
    // DEC PAL8 lists a generated link only with /E: so here, with --warn-links; else a count.
    let is_link = |d: &pal8::Diagnostic| d.code == "LG" && d.severity == pal8::Severity::Warning;
    let mut links = 0;
    for d in &asm.diagnostics {
        if is_link(d) && !cli.warn_links {
            links += 1;
        } else {
            say(format_args!("{}", d.render()));
        }
    }
    if links > 0 {
        say(format_args!(
            "pal8: {links} link{} generated for off-page references (warning LG; --warn-links \
             lists them)",
            if links == 1 { "" } else { "s" }
        ));
    }
    let tape = if cli.rim {
        asm.rim().context("cannot punch RIM")?
    } else {
        asm.bin()
    };
    std::fs::write(&out, tape).with_context(|| format!("cannot write {}", out.display()))?;
    if let Some(l) = &cli.list {
        std::fs::write(l, asm.listing_text(!cli.palbart))
            .with_context(|| format!("cannot write {}", l.display()))?;
    }
    if cli.symbols {
        let mut stdout = std::io::stdout().lock();
        for s in &asm.symbols {
            let v = if s.kind == pal8::SymbolKind::Label {
                format!("{:05o}", u32::from(s.field) << 12 | u32::from(s.value))
            } else {
                format!(" {:04o}", s.value)
            };
            writeln!(
                stdout,
                "{:<6} {v}{}",
                s.name,
                if s.undefined { " undefined" } else { "" }
            )
            .context("writing the symbol table")?;
        }
        stdout.flush().context("writing the symbol table")?;
    }
    if let Some(j) = &cli.json {
        let image: Vec<_> = asm
            .image
            .iter()
            .map(|(l, w)| json!({"field": l.field, "address": l.address, "word": w}))
            .collect();
        let symbols: Vec<_> = asm
            .symbols
            .iter()
            .map(|s| {
                json!({"name": s.name, "value": s.value, "field": s.field,
                       "kind": format!("{:?}", s.kind).to_lowercase(), "undefined": s.undefined})
            })
            .collect();
        let map: Vec<_> = asm
            .source_map()
            .into_iter()
            .map(
                |(f, a, s, l)| json!({"field": f, "address": a, "file": asm.sources[s], "line": l}),
            )
            .collect();
        let diags: Vec<_> = asm
            .diagnostics
            .iter()
            .map(|d| {
                json!({"code": d.code, "severity": d.severity.as_str(), "file": d.file,
                       "line": d.line, "column": d.column, "message": d.message})
            })
            .collect();
        let doc = json!({"sources": asm.sources, "image": image, "symbols": symbols,
                         "source_map": map, "diagnostics": diags, "links": asm.links});
        std::fs::write(j, serde_json::to_string_pretty(&doc)?)
            .with_context(|| format!("cannot write {}", j.display()))?;
    }
    let errors = asm.error_count();
    if errors > 0 {
        say(format_args!("pal8: {errors} error(s)"));
    }
    // The process ends here: freeing the assembly piece by piece (a string per symbol among
    // its allocations) is 1.5 % of the whole command on Kermit-12 (callgrind), for memory the
    // system takes back at exit anyway.
    std::mem::forget(asm);
    Ok(errors == 0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_text_and_a_tape_is_not() {
        // A source with a form feed, a tab, parity-marked characters and the tape's leader.
        let mut source = b"*200\n\tCLA\x0c\r\n".to_vec();
        source.extend([0o200, 0o200, b'$' | 0o200, 0o377, 0x1a]);
        assert_eq!(first_non_text(&source), None);
        assert!(is_all_text(&source));
        // The fast test and the search agree on every byte value.
        for b in 0..=255u8 {
            assert_eq!(
                is_all_text(&[b' ', b]),
                first_non_text(&[b' ', b]).is_none(),
                "{b:#x}"
            );
        }
        // A BIN tape: leader, origin 0200 (0102 0000), a word 0001 0002: 0001 is at offset 4.
        assert_eq!(
            first_non_text(&[0o200, 0o200, 0o102, 0, 0o001, 0o002]),
            Some((4, 0o001))
        );
    }
}
