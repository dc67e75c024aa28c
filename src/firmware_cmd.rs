//! `manip8 firmware`: the embedded planner as a paper tape and a listing, for use elsewhere.

use std::process::ExitCode;

use anyhow::{Context, Result, bail};

use crate::cli::FirmwareArgs;

mod budget;

use budget::{Budget, listed_symbol};

/// The planner's BIN tape, punched by pal8 at build time.
const PLANNER_BIN: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/planner.bin"));
/// The planner's listing.
const PLANNER_LIST: &str = include_str!(concat!(env!("OUT_DIR"), "/planner.lst"));

/// The planner's memory image.
const PLANNER_IMAGE: &[(u16, u16)] = include!(concat!(env!("OUT_DIR"), "/planner_image.rs"));

/// The zeroed tables and rings of the planner, from its listing's symbols: OBTABL and WALTBL
/// (from OBTABL up to WALEND, the first word past WALTBL's 98), the keyboard ring (16 from
/// KBUF), the printer ring (32 from PBUF).
fn planner_tables() -> Result<Vec<std::ops::Range<u16>>> {
    let at = |name: &str| {
        listed_symbol(PLANNER_LIST, name)
            .with_context(|| format!("the planner's listing has no symbol {name}"))
    };
    let (obtabl, walend) = (at("OBTABL")?, at("WALEND")?);
    let (kbuf, pbuf) = (at("KBUF")?, at("PBUF")?);
    Ok(vec![obtabl..walend, kbuf..kbuf + 0o20, pbuf..pbuf + 0o40])
}

/// Whether the built-in planner has Chapter V (docs/chapter5.md): its command table, C5TAB, in
/// the listing (`ch5*.pa` in `order.txt`).
pub fn planner_has_chapter5() -> bool {
    listed_symbol(PLANNER_LIST, "C5TAB").is_some()
}

/// The planner's budget table (docs/firmware.md, "Words per page").
pub fn planner_budget() -> Result<String> {
    // Chapter V built in: 5200–7577 is its.
    let chapter5 = planner_has_chapter5();
    Ok(Budget::of(PLANNER_IMAGE, &planner_tables()?, chapter5).render())
}

/// Writes the files asked for, or prints the budget.
#[allow(clippy::print_stderr, clippy::print_stdout)] // telling the user what was written
pub fn run(args: &FirmwareArgs) -> Result<ExitCode> {
    if args.bin.is_none() && args.list.is_none() && !args.budget {
        bail!("say what to write: --bin FILE.bin and/or --list FILE.lst, or --budget");
    }
    if args.budget {
        print!("{}", planner_budget()?);
    }
    if let Some(path) = &args.bin {
        std::fs::write(path, PLANNER_BIN)
            .with_context(|| format!("cannot write {}", path.display()))?;
        say!(
            "manip8: wrote {} ({} frames; load it with a BIN loader, start at 5000)",
            path.display(),
            PLANNER_BIN.len()
        );
    }
    if let Some(path) = &args.list {
        std::fs::write(path, PLANNER_LIST)
            .with_context(|| format!("cannot write {}", path.display()))?;
        say!("manip8: wrote {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rows of the budget table in docs/firmware.md begin with the command's rows, cell
    /// for cell, and there are as many: the document cannot go stale.
    #[test]
    fn the_documents_budget_table_is_the_commands() {
        let doc = include_str!("../docs/firmware.md");
        let ours = planner_budget().expect("the budget");
        let section = doc
            .split("### Words per page")
            .nth(1)
            .expect("docs/firmware.md has the budget section");
        let doc_rows: Vec<&str> = section
            .lines()
            .skip_while(|l| !l.starts_with("| page"))
            .take_while(|l| l.starts_with('|'))
            .filter(|l| l.starts_with("| ") && l.as_bytes().get(2).is_some_and(u8::is_ascii_digit))
            .collect();
        let our_rows: Vec<&str> = ours
            .lines()
            .filter(|l| l.starts_with("| ") && l.as_bytes().get(2).is_some_and(u8::is_ascii_digit))
            .collect();
        assert_eq!(doc_rows.len(), our_rows.len(), "{ours}");
        for (doc_row, our_row) in doc_rows.iter().zip(&our_rows) {
            assert!(
                doc_row.starts_with(our_row),
                "doc: {doc_row}\nours: {our_row}"
            );
        }
        let totals = ours.lines().rev().find(|l| !l.is_empty()).expect("totals");
        assert!(doc.contains(totals), "docs/firmware.md lacks: {totals}");
    }
}
