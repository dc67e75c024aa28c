//! Chapter V on the PDP-8 (docs/chapter5.md): `DW`, the blocked doorway by eq. 9, on the
//! `figure13` and `doorway` scenarios, against the host's eq. 9 and formal solution
//! (`table::formal`), with its Pick-Put count and its emulated time.

#![allow(clippy::print_stdout)]

mod chapter5_common;

use chapter5_common::{S, naming, refuses_each, say, session};
use firmware_tests::{Session, addr};
use pdp8::time::Nanos;
use rig::SessionStop;
use table::Scenario;
use table::formal::{Doorway, index, take};

/// All SR switches down executes a plan; this one up (not SWMASK's bit 11) only types it.
const PLAN_ONLY: u16 = 0o4000;

/// What one DW typed, and how long its search took in emulated time.
struct Answer {
    /// The printout from the line after the places to READY (exclusive).
    text: String,
    /// Emulated time inside SEARCH (every Take priced).
    search: Nanos,
    /// Of that, inside Ford's algorithm (ALGRTM).
    ford: Nanos,
    /// Ford passes of the whole search (PASSES, what PC types).
    passes: u32,
}

/// Types the DW dialogue `lines` and times SEARCH and ALGRTM with breakpoints.
fn dw(s: &mut Session, lines: &[&str]) -> Answer {
    let before = s.text().len();
    // The shortest-path routine SPATH points to (Ford's ALGRTM, or ASTAR after AS).
    let routine = s.word(s.symbol("SPATH"));
    let marks = [
        s.symbol("SEARCH") + 1,
        s.symbol("DWRES") + 1,
        routine + 1,
        s.symbol("ROUTAL"),
    ];
    for a in marks {
        s.sys.machine_mut().set_breakpoint(a);
    }
    s.sys.script_lines(lines.iter().copied());
    let end = s.sys.now() + 3000 * S;
    let (mut t_search, mut t_ford) = (0, 0);
    let (mut search_in, mut ford_in) = (0, 0);
    loop {
        let stop = s.sys.run_script(end);
        match stop {
            SessionStop::Breakpoint(a) => {
                let now = s.sys.now();
                if a == marks[0] {
                    search_in = now;
                } else if a == marks[1] {
                    t_search += now - search_in;
                } else if a == marks[2] {
                    ford_in = now;
                } else if a == marks[3] {
                    t_ford += now - ford_in;
                }
            }
            SessionStop::ScriptDone => break,
            other => panic!("{other:?}: {}", s.text()),
        }
    }
    while s.sys.now() < end && !s.at_ready() {
        if let pdp8::machine::StopReason::Breakpoint(a) =
            s.sys.run_for(10 * pdp8::time::MILLISECOND)
        {
            let now = s.sys.now();
            if a == marks[0] {
                search_in = now;
            } else if a == marks[1] {
                t_search += now - search_in;
            } else if a == marks[2] {
                ford_in = now;
            } else if a == marks[3] {
                t_ford += now - ford_in;
            }
        }
    }
    for a in marks {
        s.sys.machine_mut().clear_breakpoint(a);
    }
    assert!(s.at_ready(), "{}", s.text());
    let text = s.text()[before..].to_string();
    Answer {
        text,
        search: t_search,
        ford: t_ford,
        passes: u32::from(s.word(addr::PASSES)),
    }
}

/// The lines the firmware must type for the host's eq. 9 answer (`names[i]` the firmware's
/// name of object i).
fn expected(host: &table::formal::Eq9, names: &[&str]) -> String {
    let mut t = String::new();
    match &host.best {
        Some((cost, units)) => {
            for u in units {
                if u.object == 0 {
                    t += &format!("PUT {} IN X\n", names[0]);
                } else {
                    t += &format!("PUT {} IN L{}\n", names[u.object], u.place);
                }
            }
            t += &format!("COST={cost:02}\n");
        }
        None => t += "NO SOLUTION\n",
    }
    t + &format!("{:02} PICK-PUT CALCULATIONS\nREADY\n", host.calculations)
}

fn report(what: &str, a: &Answer, calcs: u32) {
    println!(
        "{what}: search {:.3} s emulated ({:.3} s in Ford, {} passes, {:.1} ms a pass, {:.2} s a Pick-Put calculation)",
        a.search as f64 / 1e9,
        a.ford as f64 / 1e9,
        a.passes,
        a.ford as f64 / 1e6 / f64::from(a.passes.max(1)),
        a.search as f64 / 1e9 / f64::from(calcs.max(1)),
    );
}

/// Figure 13: the firmware's DW types exactly eq. 9's answer as the host computes it: the
/// Pick-Put units, the cost, the calculations (the thesis: 37 on its tree; ours prunes the arcs
/// with no path), with Ford's algorithm and with A*; the row of docs/chapter5.md's table.
fn dw_on_figure13(astar: bool) -> String {
    let mut s = session("figure13");
    s.sys.machine_mut().set_switches(PLAN_ONLY);
    let mut lines = vec!["IS".to_string(), "03,02".to_string()];
    lines.extend(naming(
        "figure13",
        &[("B1", (7, 8)), ("B2", (7, 10)), ("A1", (4, 4))],
    ));
    if astar {
        lines.push("AS".to_string());
    }
    say(&mut s, &lines);
    let a = dw(
        &mut s,
        &["DW", "A1", "11,13", "13,12", "B1 B2", "12,04 03,13 10,04"],
    );
    let host = chapter5_common::figure13_host().eq9();
    println!("{}", a.text);
    let answer = a.text.split_once("10,04\n").map(|(_, t)| t).unwrap_or("");
    assert_eq!(answer, expected(&host, &["A1", "B1", "B2"]));
    // Both blockers moved, A last; the tree at most the thesis's 37 arcs.
    assert!(answer.starts_with("PUT B"), "{answer}");
    assert!(host.calculations <= 37);
    report("figure13", &a, host.calculations);
    if !astar {
        assert!(
            a.passes > 2 * host.calculations,
            "at least the Fords of every Take"
        );
    }
    assert!(a.search > a.ford && a.ford > 0);
    // The tables are as they were: the objects where NM put them, the jaws' state known.
    assert_eq!(s.word(0o3601), 0o170);
    assert_eq!(s.word(0o3603), 0o172);
    assert_eq!(s.word(0o3605), 0o104);
    assert_eq!(s.word(addr::JAWS), 0);
    row("figure13", astar, &a, host.calculations)
}

/// A row of docs/chapter5.md's DW table.
fn row(what: &str, astar: bool, a: &Answer, calcs: u32) -> String {
    format!(
        "| {what} | {} | {calcs} | {:.1} s | {:.1} s | {} | {:.2} s |",
        if astar { "A*" } else { "Ford" },
        a.search as f64 / 1e9,
        a.ford as f64 / 1e9,
        a.passes,
        a.search as f64 / 1e9 / f64::from(calcs.max(1)),
    )
}

/// DW's figures in docs/chapter5.md are the ones measured here, with either algorithm.
#[test]
fn dw_figures_are_the_documents() {
    let rows = [
        dw_on_figure13(false),
        dw_on_figure13(true),
        dw_on_doorway(false),
        dw_on_doorway(true),
    ];
    let doc = include_str!("../../../docs/chapter5.md");
    for r in &rows {
        println!("{r}");
    }
    for r in &rows {
        assert!(
            doc.contains(r.as_str()),
            "docs/chapter5.md lacks the row\n{r}"
        );
    }
}

/// The `doorway` scenario: one blocker; the firmware's answer is the host's eq. 9, which
/// costs more than the formal optimum (the restriction to L: B could go just aside).
fn dw_on_doorway(astar: bool) -> String {
    let mut s = session("doorway");
    s.sys.machine_mut().set_switches(PLAN_ONLY);
    let mut lines = vec!["IS".to_string(), "03,02".to_string()];
    lines.extend(naming("doorway", &[("B1", (7, 8)), ("A1", (4, 4))]));
    if astar {
        lines.push("AS".to_string());
    }
    say(&mut s, &lines);
    let a = dw(&mut s, &["DW", "A1", "12,13", "13,12", "B1", "12,04 03,12"]);
    let d = Doorway::from_scenario(
        &Scenario::builtin("doorway").unwrap(),
        "A",
        &["B"],
        (12, 13),
        (13, 12),
        &[(12, 4), (3, 12)],
    )
    .unwrap();
    let host = d.eq9();
    println!("{}", a.text);
    let answer = a.text.split_once("03,12\n").map(|(_, t)| t).unwrap_or("");
    assert_eq!(answer, expected(&host, &["A1", "B1"]));
    report("doorway", &a, host.calculations);
    let formal = d.formal();
    let (dw_cost, _) = host.best.unwrap();
    println!(
        "doorway: formal optimum {:?} ({} states reached of {}), DW {dw_cost}",
        formal.cost, formal.reached, formal.space
    );
    assert!(formal.cost.unwrap() < dw_cost);
    row("doorway", astar, &a, host.calculations)
}

/// TK: Take(A, X, L0) alone (eq. 5's unit, DW with no blockers): its cost is the host's Take.
/// Through the blocked door there is none.
#[test]
fn tk_is_one_take() {
    let mut s = session("doorway");
    s.sys.machine_mut().set_switches(PLAN_ONLY);
    let mut lines = vec!["IS".to_string(), "03,02".to_string()];
    lines.extend(naming("doorway", &[("B1", (7, 8)), ("A1", (4, 4))]));
    say(&mut s, &lines);
    let a = dw(&mut s, &["TK", "A1", "10,03", "01,01"]);
    println!("{}", a.text);
    let d = Doorway::from_scenario(
        &Scenario::builtin("doorway").unwrap(),
        "A",
        &["B"],
        (10, 3),
        (1, 1),
        &[],
    )
    .unwrap();
    let t = take(&d.world, &d.start, 0, index((10, 3)), Some(index((1, 1)))).unwrap();
    assert!(
        a.text.ends_with(&format!(
            "PUT A1 IN X\nCOST={:02}\n01 PICK-PUT CALCULATIONS\nREADY\n",
            t.cost
        )),
        "{}",
        a.text
    );
    let a = dw(&mut s, &["TK", "A1", "12,13", "13,12"]);
    assert!(
        a.text
            .ends_with("NO SOLUTION\n01 PICK-PUT CALCULATIONS\nREADY\n"),
        "{}",
        a.text
    );
}

/// Bad input: a clear refusal (`?`) and READY, the tables untouched.
#[test]
fn dw_refuses_bad_input() {
    let mut s = session("doorway");
    s.sys.machine_mut().set_switches(PLAN_ONLY);
    // Before IS the jaws' state is not known.
    say(&mut s, &["DW"]);
    assert!(s.text().ends_with("DW\n?\nREADY\n"), "{}", s.text());
    say(
        &mut s,
        &["IS", "03,02", "NM", "07,08", "B1", "NM", "04,04", "A1"],
    );
    refuses_each(
        &mut s,
        &[
            vec!["DW", "ZZ"],                                  // no such object
            vec!["DW", "A1", "16,13"],                         // off the grid
            vec!["DW", "A1", "12,13 X"],                       // not a line's end
            vec!["DW", "A1", "12,13", "13,12", "B1 ZZ"],       // no such blocker
            vec!["DW", "A1", "12,13", "13,12", "B1 B1 B1 B1"], // more than 3
            vec![
                "DW",
                "A1",
                "12,13",
                "13,12",
                "B1",
                "01,01 02,02 03,03 04,04 05,05",
            ], // more than 4
            vec!["DW", "A1", "12,13", "13,12", "B1", "01,01,"], // not a separator
        ],
    );
    assert_eq!(s.word(0o3601), 0o170);
    assert_eq!(s.word(0o3603), 0o104);
    // And it still answers.
    let a = dw(&mut s, &["TK", "A1", "10,03", "01,01"]);
    assert!(
        a.text.ends_with("01 PICK-PUT CALCULATIONS\nREADY\n"),
        "{}",
        a.text
    );
}

/// Ford's time per point pair (one edge looked at), which the thesis takes as 90 µs: IS on
/// the empty table and on `figure13` with its walls named, emulated time inside ALGRTM divided
/// by the passes times the edges of the graph (the edge bits of the masks).
#[test]
fn ford_time_per_point_pair_is_the_thesis_order() {
    for (scenario, from) in [(None, "01,01"), (Some("figure13"), "03,02")] {
        let mut s = match scenario {
            Some(name) => {
                let mut s = Session::new(name, &[]);
                say(&mut s, &naming(name, &[]));
                s
            }
            None => {
                let t =
                    Scenario::from_toml("[jaws]\ngrid = [1, 1]\nopening = 0.0\n", "empty").unwrap();
                Session::with_scenario(&t, &[])
            }
        };
        let (inp, out) = (s.symbol("ALGRTM") + 1, s.symbol("ISAL"));
        s.sys.machine_mut().set_breakpoint(inp);
        s.sys.machine_mut().set_breakpoint(out);
        s.sys.script_lines(["IS", from]);
        let end = s.sys.now() + 60 * S;
        let (mut t_in, mut t) = (0, 0);
        while s.sys.now() < end && !(s.at_ready() && t > 0) {
            if let pdp8::machine::StopReason::Breakpoint(a) =
                s.sys.run_for(10 * pdp8::time::MILLISECOND)
            {
                if a == inp {
                    t_in = s.sys.now();
                } else {
                    t = s.sys.now() - t_in;
                }
            }
        }
        let passes = u64::from(s.word(addr::PASSES));
        let edges: u64 = (0..225u16)
            .map(|k| u64::from((s.word(addr::MTAB + k) & 0o377).count_ones()))
            .sum();
        let per_pair = t as f64 / 1e3 / (passes * edges) as f64;
        println!(
            "{}: {passes} passes, {edges} edges, {:.1} ms a pass, {per_pair:.1} us a point pair",
            scenario.unwrap_or("empty table"),
            t as f64 / 1e6 / passes as f64
        );
        assert!(t > 0 && passes > 0);
        // The thesis's order of magnitude: within a factor of 2 of its 90 µs.
        assert!((45.0..=180.0).contains(&per_pair), "{per_pair} us");
        if scenario.is_none() {
            assert_eq!(edges, 840 + 784);
        }
    }
}

/// The words each Chapter V page holds in the built-in planner, as docs/chapter5.md's table
/// says, and the free words the text under it gives.
#[test]
fn chapter5_pages_are_the_documents() {
    let per_page = |asm: &pal8::Assembly, page: u16| {
        asm.image
            .iter()
            .filter(|(l, _)| l.field == 0 && l.address >> 7 == page)
            .map(|(l, _)| l.address)
            .collect::<std::collections::BTreeSet<u16>>()
            .len()
    };
    let plan = chapter5_common::assemble();
    assert!(!plan.has_errors());
    let files = [
        "ch5dw.pa",
        "ch5tree.pa",
        "ch5stack.pa",
        "ch5take.pa",
        "ch5astar.pa",
        "ch5res.pa",
        "ch5cmd.pa",
        "ch5sw.pa",
        "ch5exec.pa",
    ];
    let doc = include_str!("../../../docs/chapter5.md");
    let pages = [0o25, 0o26, 0o27, 0o30, 0o31, 0o32, 0o33, 0o34, 0o35];
    let words: Vec<usize> = pages.iter().map(|&p| per_page(&plan, p)).collect();
    for (file, words) in files.iter().zip(&words) {
        println!("{file}: {words}");
    }
    for (file, words) in files.iter().zip(&words) {
        let line = doc
            .lines()
            .find(|l| l.starts_with("| ") && l.contains(&format!("`{file}`")))
            .unwrap_or_else(|| panic!("docs/chapter5.md has no row for {file}"));
        assert!(
            line.ends_with(&format!("| {words} |")),
            "docs/chapter5.md's row for {file} is not {words}:\n{line}"
        );
    }
    // The free words, page by page, as the text under the table gives them.
    let free: Vec<String> = pages
        .iter()
        .zip(&words)
        .map(|(p, w)| format!("{} on {p:o}", 128 - w))
        .collect();
    let free = format!(
        "{} free ({})",
        128 * pages.len() - words.iter().sum::<usize>(),
        free.join(", ")
    );
    println!("{free}");
    assert!(
        doc.split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
            .contains(&free),
        "docs/chapter5.md does not say {free}"
    );
}

/// Chapter V beside the planner (docs/chapter5.md, "Where Chapter V lives"): every word it adds
/// lies in 5200-7377 (pages 25-35: page 36, 7400-7577, is left to the planner's option page,
/// issue 11), and of the planner's words it changes only the hooks it sets at assembly time,
/// XCMD and XRDY; SPATH stays Ford's until AS. Checked on the built-in planner against the
/// same sources without `ch5*.pa`.
#[test]
fn chapter5_adds_words_only_in_5200_7377_and_sets_only_its_hooks() {
    let planner = firmware_tests::assemble_planner(&[]);
    let with = chapter5_common::assemble();
    assert!(!planner.has_errors() && !with.has_errors());
    let at = |name: &str| with.symbol(name).map(|s| s.value).expect(name);
    let hooks = [at("XCMD"), at("XRDY")];
    let mut ours = 0;
    for (l, w) in with.image.iter() {
        let a = l.address;
        match planner.image.get(0, a) {
            Some(p) if p == w => {}
            Some(_) if hooks.contains(&a) => {}
            Some(p) => panic!("the planner's word at {a:04o} changed: {p:04o} to {w:04o}"),
            None => {
                assert!(
                    (0o5200..=0o7377).contains(&a),
                    "Chapter V's word at {a:04o} is outside 5200-7377"
                );
                ours += 1;
            }
        }
    }
    for (l, _) in planner.image.iter() {
        assert!(
            with.image.get(0, l.address).is_some(),
            "{:04o} lost",
            l.address
        );
    }
    assert_eq!(with.image.get(0, at("XRDY")), Some(at("EXHK")));
    assert_eq!(with.image.get(0, at("XCMD")), Some(at("CH5CMD")));
    assert_eq!(with.image.get(0, at("SPATH")), Some(at("ALGRTM")));
    let total = format!("{} {:03} words in all", ours / 1000, ours % 1000);
    assert!(
        include_str!("../../../docs/chapter5.md").contains(&total),
        "docs/chapter5.md does not say {total}"
    );
    println!("{ours} words of Chapter V");
}
