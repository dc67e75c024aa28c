//! The assembled planner against the memory map of Appendix III's Table I.

use firmware_tests::{MAZE, ORDER, SOURCES, addr, assemble, maze_cells};

fn allowed(address: u16) -> bool {
    // Program and tables: 0000-1777 and 3000-5177 (Table I), and part 2's overflow in
    // 5200-7577 (docs/firmware.md: what did not fit the thesis's pages once written in our
    // style); nothing assembled into the graph (2000-2777) or the path (3300-3377), which the
    // program fills at run time, nor into 7600-7777 (the loaders).
    let program = address <= 0o1777 || (0o3000..=0o7577).contains(&address);
    program && !(0o3300..=0o3377).contains(&address)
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
    let asm = assemble(&[]);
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
    // The thesis: about 2000 words of program. Ours counts the tables and rings too (176
    // words) and is larger (docs/firmware.md reports it page by page); the bound keeps it
    // inside the map with room to spare.
    assert!(words <= 3000, "{words} words");
    assert!(words >= 1000, "{words} words: the planner is not all there");
    assert_eq!(asm.symbol("START").map(|s| s.value), Some(addr::START));
}

#[test]
fn the_documented_addresses_are_where_the_labels_are() {
    let asm = assemble(&[]);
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
    assert_eq!(page("OP"), Some(0o22));
    assert_eq!(page("START"), Some(0o24));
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

#[test]
fn the_maze_option_preloads_walltbl_with_the_scenarios_cells() {
    let asm = assemble(&[MAZE]);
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
