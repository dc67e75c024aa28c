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

/// The thesis-map build's BIN tape: the planner without the option of ours.
const THESIS_BIN: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/planner_thesis.bin"));
/// The thesis-map build's listing.
const THESIS_LIST: &str = include_str!(concat!(env!("OUT_DIR"), "/planner_thesis.lst"));
/// The thesis-map build's memory image.
const THESIS_IMAGE: &[(u16, u16)] = include!(concat!(env!("OUT_DIR"), "/planner_thesis_image.rs"));

/// One of the two built-in builds of the planner: its tape, listing and image.
#[derive(Debug, Clone, Copy)]
struct Build {
    bin: &'static [u8],
    list: &'static str,
    image: &'static [(u16, u16)],
}

/// The built-in planner (with the option of ours), or the thesis-map build (`no_option`).
fn build(no_option: bool) -> Build {
    if no_option {
        Build {
            bin: THESIS_BIN,
            list: THESIS_LIST,
            image: THESIS_IMAGE,
        }
    } else {
        Build {
            bin: PLANNER_BIN,
            list: PLANNER_LIST,
            image: PLANNER_IMAGE,
        }
    }
}

/// The zeroed tables and rings of the planner, from its listing's symbols: OBTABL and WALTBL
/// (from OBTABL up to WALEND, the first word past WALTBL's 98), the keyboard ring (16 from
/// KBUF), the printer ring (32 from PBUF).
fn planner_tables(list: &str) -> Result<Vec<std::ops::Range<u16>>> {
    let at = |name: &str| {
        listed_symbol(list, name)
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

/// The planner's budget table (docs/firmware.md, "Words per page"): the built-in planner's, or
/// the thesis-map build's (`no_option`).
pub fn planner_budget(no_option: bool) -> Result<String> {
    let b = build(no_option);
    // Chapter V is in an image whose listing has its table C5TAB, the option of ours in one
    // that has its page symbol OPTPG.
    let chapter5 = listed_symbol(b.list, "C5TAB").is_some();
    let option = listed_symbol(b.list, "OPTPG").is_some();
    Ok(Budget::of(b.image, &planner_tables(b.list)?, chapter5, option).render())
}

/// Writes the files asked for, or prints the budget.
#[allow(clippy::print_stderr, clippy::print_stdout)] // telling the user what was written
pub fn run(args: &FirmwareArgs) -> Result<ExitCode> {
    if args.bin.is_none() && args.list.is_none() && !args.budget {
        bail!("say what to write: --bin FILE.bin and/or --list FILE.lst, or --budget");
    }
    let b = build(args.no_option);
    if args.budget {
        print!("{}", planner_budget(args.no_option)?);
    }
    if let Some(path) = &args.bin {
        std::fs::write(path, b.bin).with_context(|| format!("cannot write {}", path.display()))?;
        say!(
            "manip8: wrote {} ({} frames; load it with a BIN loader, start at 5000)",
            path.display(),
            b.bin.len()
        );
    }
    if let Some(path) = &args.list {
        std::fs::write(path, b.list).with_context(|| format!("cannot write {}", path.display()))?;
        say!("manip8: wrote {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rows of a budget table of docs/firmware.md (the `nth` section headed "Words per
    /// page") begin with the command's rows, cell for cell, and there are as many; the totals
    /// line is there too: the document cannot go stale.
    fn check_table(doc: &str, nth: usize, ours: &str) {
        let section = doc
            .split("### Words per page")
            .nth(nth)
            .expect("docs/firmware.md has the budget section");
        let numbered =
            |l: &&str| l.starts_with("| ") && l.as_bytes().get(2).is_some_and(u8::is_ascii_digit);
        let doc_rows: Vec<&str> = section
            .lines()
            .skip_while(|l| !l.starts_with("| page"))
            .take_while(|l| l.starts_with('|'))
            .filter(numbered)
            .collect();
        let our_rows: Vec<&str> = ours.lines().filter(numbered).collect();
        assert_eq!(doc_rows.len(), our_rows.len(), "{ours}");
        for (doc_row, our_row) in doc_rows.iter().zip(&our_rows) {
            assert!(
                doc_row.starts_with(our_row),
                "doc: {doc_row}\nours: {our_row}"
            );
        }
        let totals = ours.lines().rev().find(|l| !l.is_empty()).expect("totals");
        assert!(section.contains(totals), "docs/firmware.md lacks: {totals}");
    }

    /// The built-in planner's table and the thesis-map build's are the document's.
    #[test]
    fn the_documents_budget_tables_are_the_commands() {
        let doc = include_str!("../docs/firmware.md");
        check_table(doc, 1, &planner_budget(false).expect("the budget"));
        check_table(
            doc,
            2,
            &planner_budget(true).expect("the thesis-map budget"),
        );
    }

    /// The thesis-map build has nothing outside the map, no option and no Chapter V; the
    /// built-in one has the option's page and Chapter V's pages (5200–7377) outside, and
    /// nothing else.
    #[test]
    fn the_two_builds_differ_by_the_option() {
        let with = planner_budget(false).expect("the budget");
        let without = planner_budget(true).expect("the thesis-map budget");
        assert!(with.contains("(the option of ours)"), "{with}");
        assert!(!without.contains("option"), "{without}");
        assert!(without.contains(", 0 outside;"), "{without}");
        assert!(THESIS_IMAGE.iter().all(|&(a, _)| budget::inside_map(a)));
        assert!(PLANNER_IMAGE.iter().all(|&(a, _)| budget::inside_map(a)
            || budget::OPTION.contains(&a)
            || budget::EXTENSION.contains(&a)));
        assert!(planner_has_chapter5());
        assert!(listed_symbol(THESIS_LIST, "C5TAB").is_none());
        assert!(THESIS_BIN.len() < PLANNER_BIN.len());
    }
}
