//! The assembled planner against the memory map of Appendix III's Table I.

use firmware_tests::{
    MAZE, OPTION_PAGE, ORDER, SOURCES, Session, addr, assemble_planner, assemble_thesis_map,
    jms_i_calls, maze_cells, walls_option,
};
use pdp8::time::SECOND;
use rig::SessionStop;
use table::Scenario;

/// Ceilings on what issue 11 has won (docs/firmware.md, words per page): the planner proper's
/// program and constants with the option of ours assembled in (the built-in planner, Chapter V
/// aside: the hooks cost it two words) and without it (the thesis-map build).
const PROGRAM_CEILING: usize = 1913;
/// The thesis-map build's program and constants at most.
const THESIS_MAP_CEILING: usize = 1911;
/// The option's words at most (all on 7400-7577; issue 11 allows one page, 128).
const OPTION_CEILING: usize = 119;

/// Inside the thesis's map (Appendix III): 0000-1777 and 3000-5177, but not the path
/// (3300-3377), which the program fills at run time; nor the graph (2000-2777).
fn inside_map(address: u16) -> bool {
    (address <= 0o1777 || (0o3000..=0o5177).contains(&address))
        && !(0o3300..=0o3377).contains(&address)
}

/// Where the built-in planner, Chapter V aside ([`assemble_planner`]), may load a word: inside
/// the map, or on the option's page.
fn allowed(address: u16) -> bool {
    inside_map(address) || OPTION_PAGE.contains(&address)
}

/// The words of program and constants: everything loaded but the zeroed tables (OBTABL and
/// WALTBL, 3600 up to WALEND, 3762: two messages fill the rest of page 17) and the
/// rings (KBUF, 16 words; PBUF, 32).
fn program_words(asm: &pal8::Assembly) -> usize {
    let at = |name: &str| asm.symbol(name).map(|s| s.value).expect(name);
    let (obtabl, walend, kbuf, pbuf) = (at("OBTABL"), at("WALEND"), at("KBUF"), at("PBUF"));
    let tables = [obtabl..walend, kbuf..kbuf + 0o20, pbuf..pbuf + 0o40];
    asm.image
        .iter()
        .filter(|(l, _)| {
            !tables.iter().any(|r| r.contains(&l.address)) && !OPTION_PAGE.contains(&l.address)
        })
        .count()
}

/// The words the option of ours loads (all on its page, [`allowed`]).
fn option_words(asm: &pal8::Assembly) -> usize {
    asm.image
        .iter()
        .filter(|(l, _)| OPTION_PAGE.contains(&l.address))
        .count()
}

#[test]
fn the_sources_are_assembled_in_the_order_of_order_txt() {
    let listed: Vec<&str> = ORDER
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    let ours: Vec<&str> = SOURCES.iter().map(|(n, _)| *n).collect();
    assert_eq!(listed, ours);
}

#[test]
fn the_planner_assembles_cleanly_inside_the_memory_map_and_the_budget() {
    let asm = assemble_planner(&[]);
    let messages: Vec<String> = asm.diagnostics.iter().map(|d| d.render()).collect();
    assert!(messages.is_empty(), "{}", messages.join("\n"));
    let mut words = 0;
    for (location, _) in asm.image.iter() {
        assert_eq!(location.field, 0);
        assert!(
            allowed(location.address),
            "a word at {:04o}",
            location.address
        );
        words += 1;
    }
    // The thesis: about 2000 words of program. These ceilings keep what issue 11 has won
    // (2751 words of program and 1053 outside the map before it, 2527 and 664 at the start
    // of its third round, 2363 and 462 at the start of its fourth, 2099 and 189 of its sixth,
    // 2021 and 185 after it; since its seventh the planner proper is inside the map and only
    // the option of ours, on its own page, is outside).
    let program = program_words(&asm);
    let outside = asm
        .image
        .iter()
        .filter(|(l, _)| !inside_map(l.address))
        .count();
    assert!(program <= PROGRAM_CEILING, "{program} words of program");
    assert_eq!(
        outside,
        option_words(&asm),
        "words outside the map not the option's"
    );
    assert!(
        (1..=OPTION_CEILING).contains(&outside),
        "{outside} words of the option"
    );
    assert!(words >= 1000, "{words} words: the planner is not all there");
    // The rings lie below the path on page 15, the tables on page 17.
    let ring = |name: &str| asm.symbol(name).map(|s| s.value >> 7);
    assert_eq!((ring("KBUF"), ring("PBUF")), (Some(0o15), Some(0o15)));
    assert_eq!(asm.symbol("START").map(|s| s.value), Some(addr::START));
}

/// Issue 11's target: the planner without the option of ours (the thesis-map build), every word
/// inside the map, at most 2000 of program and constants.
#[test]
fn the_planner_fits_the_thesiss_memory_map() {
    let asm = assemble_thesis_map(&[]);
    let messages: Vec<String> = asm.diagnostics.iter().map(|d| d.render()).collect();
    assert!(messages.is_empty(), "{}", messages.join("\n"));
    let outside: Vec<String> = asm
        .image
        .iter()
        .filter(|(l, _)| l.field != 0 || !inside_map(l.address))
        .map(|(l, _)| format!("{:o}:{:04o}", l.field, l.address))
        .collect();
    assert!(
        outside.is_empty(),
        "{} words outside: {outside:?}",
        outside.len()
    );
    let program = program_words(&asm);
    assert!(program <= 2000, "{program} words of program");
    assert!(
        program <= THESIS_MAP_CEILING,
        "{program} words of program (the ceiling won: {THESIS_MAP_CEILING})"
    );
    // Nothing of the option is there: its routines are not assembled, the hooks neither.
    for name in ["OPTPG", "ELAT", "TYPWID", "RTBM", "MTCH", "LTAB"] {
        assert!(asm.symbol(name).is_none(), "{name} in the thesis-map build");
    }
    // The routines the thesis names are all there, on Table I's pages where it names one.
    let page = |name: &str| asm.symbol(name).map(|s| s.value >> 7);
    for (name, p) in [
        ("CMD", 0o1),
        ("ALGRTM", 0o2),
        ("GTPATH", 0o6),
        ("IS", 0o3),
        ("GO", 0o4),
        ("ISR", 0o5),
        ("SETGR", 0o14),
        ("MESAGE", 0o16),
        ("PK", 0o21),
        ("CY", 0o21),
        ("PLAN", 0o21),
        ("OP", 0o22),
        ("START", 0o24),
        ("EST", 0o24),
        ("CMDHK", 0o3),
    ] {
        assert_eq!(page(name), Some(p), "{name}");
    }
}

/// With the option of ours (the built-in planner, Chapter V aside) the planner proper is the
/// same size but for the hooks, and the only words beyond the thesis-map build's are the
/// option's, on 7400-7577: as many as docs/firmware.md's budget (`manip8 firmware --budget`)
/// says.
#[test]
fn the_option_is_one_page_and_the_budget_counts_it() {
    let with = assemble_planner(&[]);
    let without = assemble_thesis_map(&[]);
    assert!(!with.has_errors() && !without.has_errors());
    let beyond: Vec<u16> = with
        .image
        .iter()
        .map(|(l, _)| l.address)
        .filter(|&a| !inside_map(a))
        .collect();
    assert!(
        beyond.iter().all(|a| OPTION_PAGE.contains(a)),
        "outside the map and off the option's page: {beyond:?}"
    );
    let option = option_words(&with);
    assert_eq!(beyond.len(), option);
    // One page at most (issue 11's limit, 128), and no more than this round's.
    const { assert!(OPTION_CEILING <= 128) };
    assert!(option <= OPTION_CEILING, "{option} words");
    // The hooks: what the option costs the planner proper inside the map.
    let hooks = program_words(&with) as isize - program_words(&without) as isize;
    assert!((0..=4).contains(&hooks), "{hooks} words of hooks");
    // The budget line of docs/firmware.md (checked against the command by the manip8 crate's
    // own test) says the same: "... N words of the option on 7400–7577".
    let doc = include_str!("../../../docs/firmware.md");
    let said = format!("{option} words of the option of ours on 7400–7577");
    assert!(doc.contains(&said), "docs/firmware.md does not say: {said}");
    // The built-in planner, Chapter V and all, has the same option page: Chapter V (on
    // 5200-7377) adds no word to it.
    let built_in = firmware_tests::assemble(&[]);
    assert!(!built_in.has_errors());
    assert_eq!(option_words(&built_in), option);
    let on_page = |asm: &pal8::Assembly| -> Vec<(u16, u16)> {
        asm.image
            .iter()
            .filter(|(l, _)| OPTION_PAGE.contains(&l.address))
            .map(|(l, w)| (l.address, w))
            .collect()
    };
    assert_eq!(on_page(&built_in), on_page(&with));
}

#[test]
fn the_documented_addresses_are_where_the_labels_are() {
    let asm = assemble_planner(&[]);
    let at = |name: &str| asm.symbol(name).map(|s| s.value);
    assert_eq!(at("PASSES"), Some(addr::PASSES));
    assert_eq!(at("CRIT"), Some(addr::CRIT));
    assert_eq!(at("COSTS"), Some(addr::COSTS));
    assert_eq!(at("STRTK"), Some(addr::STRTK));
    assert_eq!(at("WALCNT"), Some(addr::WALCNT));
    assert_eq!(at("OBCNT"), Some(addr::OBCNT));
    assert_eq!(at("SWMASK"), Some(addr::SWMASK));
    assert_eq!(at("JAWS"), Some(addr::JAWS));
    assert_eq!(at("HELD"), Some(addr::HELD));
    assert_eq!(at("DTAB"), Some(addr::DTAB));
    assert_eq!(at("MTAB"), Some(addr::MTAB));
    assert_eq!(at("PATH"), Some(addr::PATH));
    assert_eq!(at("OBTABL"), Some(addr::OBTABL));
    assert_eq!(at("WALTBL"), Some(addr::WALTBL));
    // Table I's pages for the routines we kept on them.
    let page = |name: &str| at(name).map(|a| a >> 7);
    assert_eq!(page("ISR"), Some(0o5), "CLOCK: running the motors");
    assert_eq!(page("CMD"), Some(0o1), "CMDINT");
    assert_eq!(page("ALGRTM"), Some(0o2));
    assert_eq!(page("IS"), Some(0o3));
    assert_eq!(page("FS"), Some(0o3));
    assert_eq!(page("GO"), Some(0o4));
    assert_eq!(page("TP"), Some(0o4));
    assert_eq!(page("SETGR"), Some(0o14));
    assert_eq!(page("MESAGE"), Some(0o16));
    assert_eq!(page("OBTABL"), Some(0o17));
    assert_eq!(page("WALTBL"), Some(0o17));
    assert_eq!(page("NM"), Some(0o7), "collision routines: take in a name");
    assert_eq!(page("PK"), Some(0o21), "PK and CY");
    assert_eq!(page("CY"), Some(0o21), "PK and CY");
    assert_eq!(page("OP"), Some(0o22));
    assert_eq!(page("CL"), Some(0o22));
    assert_eq!(page("START"), Some(0o24));
    assert_eq!(page("EST"), Some(0o24), "contact sensor interpretation");
    assert_eq!(page("PLAN"), Some(0o21), "PK and CY's planning");
    // The defaults: criterion 64, orthogonal 2, diagonal 3, 200 pulses/s, 100 per step.
    let word = |a: u16| asm.image.get(0, a);
    assert_eq!(word(addr::CRIT), Some(64));
    let costs: Vec<Option<u16>> = (0..8).map(|d| word(addr::COSTS + d)).collect();
    assert_eq!(costs, [2, 3, 2, 3, 2, 3, 2, 3].map(Some));
    assert_eq!(word(0o41), Some(50));
    assert_eq!(word(0o42), Some(0o10000 - 100));
    // The jaws start empty, holding nothing.
    assert_eq!(word(addr::JAWS), Some(0));
    assert_eq!(word(addr::HELD), Some(0));
}

/// The hook XRDY (page 0): CMD calls CMDHK through it before every READY, so an extension
/// assembled after the planner (Chapter V's EXHK) can run first by setting the word.
#[test]
fn cmd_calls_cmdhk_through_the_page_zero_hook_xrdy() {
    let asm = assemble_planner(&[]);
    let at = |name: &str| asm.symbol(name).map(|s| s.value).expect(name);
    let (xrdy, cmd, cmdhk) = (at("XRDY"), at("CMD"), at("CMDHK"));
    assert!(xrdy < 0o200, "XRDY at {xrdy:04o} is not on page 0");
    assert_eq!(asm.image.get(0, xrdy), Some(cmdhk));
    // CMD's JMS I XRDY (4400 + the page-0 address), before READY's MESAGE call.
    let jms = 0o4400 | xrdy;
    let calls: Vec<u16> = (cmd..cmd + 0o10)
        .filter(|&a| asm.image.get(0, a) == Some(jms))
        .collect();
    assert_eq!(calls.len(), 1, "CMD calls XRDY once");
    // No other JMS of the planner reaches CMDHK: the hook is the only way.
    let direct: Vec<String> = jms_i_calls(&asm)
        .into_iter()
        .filter(|&(_, pointer)| pointer != xrdy && asm.image.get(0, pointer) == Some(cmdhk))
        .map(|(a, _)| format!("{a:04o}"))
        .collect();
    assert!(
        direct.is_empty(),
        "JMS I to CMDHK not through XRDY at {direct:?}"
    );
}

#[test]
fn the_maze_option_preloads_walltbl_with_the_scenarios_cells() {
    let asm = assemble_planner(&[MAZE]);
    assert!(!asm.has_errors());
    let cells = maze_cells();
    assert_eq!(cells.len(), 96);
    assert_eq!(asm.image.get(0, addr::WALCNT), Some(96));
    for (k, (x, y)) in cells.iter().enumerate() {
        let word = asm.image.get(0, addr::WALTBL + k as u16);
        assert_eq!(word, Some((16 * x + y) as u16), "wall {k}");
    }
    for (location, _) in asm.image.iter() {
        assert!(
            allowed(location.address),
            "a word at {:04o}",
            location.address
        );
    }
}

/// WALTBL holds 98 walls (3620-3761: the maze's 96 cells and the two more its dialogue test
/// names; 3762-3777 hold two messages since issue 11): with 97 preloaded, NM enters the 98th
/// and refuses the 99th with `?`, the tables and the words past WALTBL unchanged.
#[test]
fn nm_enters_the_98th_wall_and_refuses_the_99th() {
    let cells: Vec<(i32, i32)> = (1..=15)
        .flat_map(|y| (1..=15).map(move |x| (x, y)))
        .filter(|&(x, y)| x % 2 == 0 || y % 2 == 0)
        .take(97)
        .collect();
    assert_eq!(cells.len(), 97);
    let option = walls_option(&cells);
    let scenario =
        Scenario::from_toml("[jaws]\ngrid = [1, 1]\nopening = 0.0\n", "empty").expect("scenario");
    let mut s = Session::with_scenario(&scenario, &[("walls.pa", option.as_str())]);
    let walend = s.symbol("WALEND");
    assert_eq!(walend, addr::WALTBL + 98);
    let past: Vec<u16> = (walend..0o4000).map(|a| s.word(a)).collect();
    let stop = s.dialogue(["NM", "15,15", "W", "NM", "13,15", "W"], 600 * SECOND);
    assert_eq!(stop, SessionStop::ScriptDone, "{}", s.text());
    assert!(
        s.text().ends_with(
            "NM\nOBJECT AT (15,15)\nNAME=W\nREADY\nNM\nOBJECT AT (13,15)\nNAME=W?\nREADY\n"
        ),
        "{}",
        s.text()
    );
    assert_eq!(s.word(addr::WALCNT), 98);
    assert_eq!(s.word(addr::WALTBL + 97), 15 * 16 + 15);
    let after: Vec<u16> = (walend..0o4000).map(|a| s.word(a)).collect();
    assert_eq!(after, past, "NM wrote past WALTBL");
}
