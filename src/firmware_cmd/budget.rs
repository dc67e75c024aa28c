//! `manip8 firmware --budget`: the planner's words per page against the thesis's memory map
//! (Appendix III: "registers 0 through 1777 and 3000 through 5177"), counted from the
//! assembled image, so the table in `docs/firmware.md` can be checked against the program.

use std::fmt::Write as _;

/// The run-time regions nothing may be assembled into: the graph and the path.
const GRAPH: std::ops::RangeInclusive<u16> = 0o2000..=0o2777;
/// The path, 3300–3377.
const PATH: std::ops::RangeInclusive<u16> = 0o3300..=0o3377;
/// Where what goes beyond the thesis is assembled after the planner (the spec's place):
/// 5200–7577, below the loaders' page. Chapter V (docs/chapter5.md) has 5200–7377 of it when
/// the option of ours holds [`OPTION`]'s page.
pub const EXTENSION: std::ops::RangeInclusive<u16> = 0o5200..=0o7577;

/// The option of ours (docs/firmware.md, "The option page"): refinements the thesis does not
/// name, assembled on this one page outside the map; the thesis-map build leaves it out.
pub const OPTION: std::ops::RangeInclusive<u16> = 0o7400..=0o7577;

/// Whether `address` lies inside the thesis's map: 0000–1777 or 3000–5177, the path excepted.
pub fn inside_map(address: u16) -> bool {
    (address <= 0o1777 || (0o3000..=0o5177).contains(&address)) && !PATH.contains(&address)
}

/// The words of one page of core the image loads.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PageWords {
    /// The page number (0–37).
    pub page: u16,
    /// Words loaded on it.
    pub words: usize,
}

/// The budget of an image: its pages and the totals the bounds are stated in.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Budget {
    /// Every page with at least one word, in address order.
    pub pages: Vec<PageWords>,
    /// Words loaded in all.
    pub loaded: usize,
    /// Words inside the thesis's map.
    pub inside: usize,
    /// Words loaded into the zeroed tables and rings (not program or constants).
    pub tables: usize,
    /// Words of the extension (Chapter V) in [`EXTENSION`] but not on [`OPTION`]'s page, when
    /// the image has it: not the planner's, so not counted in its totals.
    pub extension: Option<usize>,
    /// Words of the option of ours on [`OPTION`]'s page, when the image has it: the planner's
    /// (loaded, outside the map), but not its program proper.
    pub option: Option<usize>,
}

impl Budget {
    /// Counts `image` ((address, word) pairs); `tables` are the address ranges of the zeroed
    /// tables and rings (OBTABL, WALTBL, the keyboard and printer rings). With `extension`
    /// the image holds Chapter V, and every word in [`EXTENSION`] is its but those on the
    /// option's page when `option`; with `option` the image holds the option of ours, every
    /// word on [`OPTION`]'s page.
    pub fn of(
        image: &[(u16, u16)],
        tables: &[std::ops::Range<u16>],
        extension: bool,
        option: bool,
    ) -> Budget {
        let mut counts = [0usize; 32];
        let mut inside = 0;
        let mut in_tables = 0;
        for &(address, _) in image {
            counts[usize::from(address >> 7)] += 1;
            if inside_map(address) {
                inside += 1;
            }
            if tables.iter().any(|r| r.contains(&address)) {
                in_tables += 1;
            }
        }
        let pages = (0u16..32)
            .filter(|&p| counts[usize::from(p)] > 0)
            .map(|page| PageWords {
                page,
                words: counts[usize::from(page)],
            })
            .collect();
        let on_option = |a: &u16| option && OPTION.contains(a);
        let extension = extension.then(|| {
            image
                .iter()
                .filter(|(a, _)| EXTENSION.contains(a) && !on_option(a))
                .count()
        });
        let option = option.then(|| image.iter().filter(|(a, _)| on_option(a)).count());
        Budget {
            pages,
            loaded: image.len(),
            inside,
            tables: in_tables,
            extension,
            option,
        }
    }

    /// The planner's words: everything loaded but the extension's (the option's included).
    pub fn planner(&self) -> usize {
        self.loaded - self.extension.unwrap_or(0)
    }

    /// The planner proper's program and constants: its words but the zeroed tables and rings
    /// and the option's.
    pub fn program(&self) -> usize {
        self.planner() - self.tables - self.option.unwrap_or(0)
    }

    /// The table as Markdown (page, addresses, words, free), then the totals.
    pub fn render(&self) -> String {
        let mut out = String::from("| page | addresses | words | free |\n|---|---|---|---|\n");
        for p in &self.pages {
            let first = p.page << 7;
            // Free: the page's addresses inside the map (all 128 for a page outside it) not
            // loaded; page 15 has 64, the path taking the rest.
            let usable = (first..first + 0o200).filter(|&a| inside_map(a)).count();
            let usable = if usable == 0 { 128 } else { usable };
            let free = usable.saturating_sub(p.words);
            let place = if (first..first + 0o200).all(inside_map) {
                ""
            } else if self.option.is_some() && OPTION.contains(&first) {
                " (the option of ours)"
            } else if self.extension.is_some() && EXTENSION.contains(&first) {
                " (Chapter V)"
            } else if (first..first + 0o200).any(inside_map) {
                " (path above 3300)"
            } else {
                " (outside the map)"
            };
            writeln!(
                out,
                "| {:o} | {:04o}–{:04o} | {} | {}{} |",
                p.page,
                first,
                first + 0o177,
                p.words,
                free,
                place
            )
            .expect("string write");
        }
        let graph = self.pages.iter().any(|p| GRAPH.contains(&(p.page << 7)));
        // With the option of ours on its page, Chapter V has the pages below it.
        let chapter5_end = if self.option.is_some() {
            OPTION.start() - 1
        } else {
            *EXTENSION.end()
        };
        let (whose, extension) = match self.extension {
            Some(n) => (
                " of the planner",
                format!(
                    " Chapter V (docs/chapter5.md): {n} more in {:04o}–{chapter5_end:04o}.",
                    EXTENSION.start()
                ),
            ),
            None => ("", String::new()),
        };
        let (proper, option) = match self.option {
            Some(n) => (
                " of the planner proper",
                format!(
                    "; {n} words of the option of ours on {:04o}–{:04o}",
                    OPTION.start(),
                    OPTION.end()
                ),
            ),
            None => ("", String::new()),
        };
        writeln!(
            out,
            "\n{} words{whose} loaded, {} inside the map (0000–1777, 3000–5177 but 3300–3377), {} outside{option}; \
             {} of program and constants{proper} ({} in the zeroed tables and rings){}.{extension}",
            self.planner(),
            self.inside,
            self.planner() - self.inside,
            self.program(),
            self.tables,
            if graph { "; WORDS IN THE GRAPH 2000–2777" } else { "" }
        )
        .expect("string write");
        out
    }
}

/// The value of `name` in a pal8 listing's symbol table (the lines `NAME  value` at its end).
pub fn listed_symbol(listing: &str, name: &str) -> Option<u16> {
    listing.lines().rev().find_map(|line| {
        let mut cells = line.split_whitespace();
        let (symbol, value) = (cells.next()?, cells.next()?);
        if symbol != name || cells.next().is_some() {
            return None;
        }
        u16::from_str_radix(value, 8).ok().map(|v| v & 0o7777)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_map_is_the_thesiss() {
        assert!(inside_map(0) && inside_map(0o1777) && inside_map(0o3000));
        assert!(inside_map(0o3277) && !inside_map(0o3300) && !inside_map(0o3377));
        assert!(inside_map(0o5177) && !inside_map(0o5200) && !inside_map(0o2000));
    }

    #[test]
    fn pages_and_totals_are_counted() {
        let image = [(0o0, 1), (0o1, 2), (0o200, 3), (0o3600, 0), (0o5200, 4)];
        let tables = [0o3600..0o4000, 0o3200..0o3200];
        let b = Budget::of(&image, &tables, false, false);
        assert_eq!(b.loaded, 5);
        assert_eq!(b.inside, 4);
        assert_eq!(b.tables, 1);
        assert_eq!(b.program(), 4);
        let pages: Vec<(u16, usize)> = b.pages.iter().map(|p| (p.page, p.words)).collect();
        assert_eq!(pages, [(0, 2), (1, 1), (0o17, 1), (0o25, 1)]);
        let text = b.render();
        assert!(text.contains("| 0 | 0000–0177 | 2 | 126 |"), "{text}");
        assert!(
            text.contains("| 25 | 5200–5377 | 1 | 127 (outside the map) |"),
            "{text}"
        );
    }

    #[test]
    fn an_extensions_words_are_counted_apart_from_the_planners() {
        let image = [(0o0, 1), (0o200, 3), (0o5000, 2), (0o5200, 4), (0o7577, 5)];
        let b = Budget::of(&image, &[], true, false);
        assert_eq!((b.loaded, b.inside, b.extension), (5, 3, Some(2)));
        assert_eq!((b.planner(), b.program()), (3, 3));
        let text = b.render();
        assert!(
            text.contains("| 25 | 5200–5377 | 1 | 127 (Chapter V) |"),
            "{text}"
        );
        assert!(
            text.contains("| 36 | 7400–7577 | 1 | 127 (Chapter V) |"),
            "{text}"
        );
        assert!(
            text.contains("3 words of the planner loaded, 3 inside the map")
                && text.contains(", 0 outside; 3 of program")
                && text.ends_with("Chapter V (docs/chapter5.md): 2 more in 5200–7577.\n"),
            "{text}"
        );
        // Without it, the same words are the planner's, outside the map.
        let text = Budget::of(&image, &[], false, false).render();
        assert!(
            text.contains("| 25 | 5200–5377 | 1 | 127 (outside the map) |"),
            "{text}"
        );
        assert!(text.contains("5 words loaded, 3 inside the map"), "{text}");
    }

    #[test]
    fn the_options_words_are_counted_apart_from_the_planner_propers() {
        let image = [(0o0, 1), (0o200, 3), (0o5000, 2), (0o7400, 4), (0o7577, 5)];
        let b = Budget::of(&image, &[], false, true);
        assert_eq!((b.loaded, b.inside, b.option), (5, 3, Some(2)));
        assert_eq!((b.planner(), b.program()), (5, 3));
        let text = b.render();
        assert!(
            text.contains("| 36 | 7400–7577 | 2 | 126 (the option of ours) |"),
            "{text}"
        );
        assert!(
            text.contains("5 words loaded, 3 inside the map")
                && text.contains(", 2 outside; 2 words of the option of ours on 7400–7577; 3 of program and constants of the planner proper"),
            "{text}"
        );
        // With Chapter V too, the option's page is not Chapter V's.
        let image = [(0o0, 1), (0o5200, 3), (0o7400, 4)];
        let b = Budget::of(&image, &[], true, true);
        assert_eq!((b.extension, b.option), (Some(1), Some(1)));
        assert_eq!((b.planner(), b.program()), (2, 1));
        // And Chapter V's pages end below it.
        let text = b.render();
        assert!(
            text.ends_with("Chapter V (docs/chapter5.md): 1 more in 5200–7377.\n"),
            "{text}"
        );
    }

    #[test]
    fn a_symbol_is_read_from_the_listing() {
        let listing = "   1 00200  7200   CLA\n\n       KBUF    4000\n       X10    00010\n";
        assert_eq!(listed_symbol(listing, "KBUF"), Some(0o4000));
        assert_eq!(listed_symbol(listing, "X10"), Some(0o10));
        assert_eq!(listed_symbol(listing, "NONE"), None);
    }
}
