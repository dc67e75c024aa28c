//! The `pal8` command: assemble PAL-8 sources to BIN or RIM tape, with listing, symbols and a
//! JSON description for the emulator's debugger.

use std::path::PathBuf;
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

#[allow(clippy::print_stdout, clippy::print_stderr)]
fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("pal8: {e:#}");
            ExitCode::from(2)
        }
    }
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

#[allow(clippy::print_stdout, clippy::print_stderr)]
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
        let bytes = std::fs::read(f).with_context(|| format!("cannot read {}", f.display()))?;
        // PAL sources are 7-bit; strip the parity bit some tapes carry.
        let text: String = bytes.iter().map(|&b| char::from(b & 0x7f)).collect();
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
    for d in &asm.diagnostics {
        eprintln!("{}", d.render());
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
        for s in &asm.symbols {
            let v = if s.kind == pal8::SymbolKind::Label {
                format!("{:05o}", u32::from(s.field) << 12 | u32::from(s.value))
            } else {
                format!(" {:04o}", s.value)
            };
            println!(
                "{:<6} {v}{}",
                s.name,
                if s.undefined { " undefined" } else { "" }
            );
        }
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
        eprintln!("pal8: {errors} error(s)");
    }
    Ok(errors == 0)
}
