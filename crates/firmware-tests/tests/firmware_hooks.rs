//! The two page-0 hooks an extension assembled outside the map uses (docs/firmware.md, "Hooks
//! for extensions"): SPATH, through which every planning calls the shortest-path routine, and
//! XCMD, where a command not in CMDTAB goes. On the planner alone: Chapter V, built in after
//! it, is such an extension and sets them itself (docs/chapter5.md).

use firmware_tests::{Session, assemble_planner, jms_i_calls};
use pdp8::time::{Nanos, SECOND};
use rig::SessionStop;
use table::Scenario;

const S: Nanos = SECOND;

/// An extension at 7000 (outside the map, as Chapter V's are): SPATH goes through a wrapper
/// that counts the plannings and then runs Ford's algorithm; XCMD knows one command of its
/// own, `ZZ`, and hands anything else to ERROR.
const EXTENSION: &str = "\
*7000
WRAP,   0
        ISZ NPLAN
        JMS I (ALGRTM)
        JMP I WRAP
NPLAN,  0
ZZ,     TAD CODE
        TAD (-3232)
        SZA CLA
        JMP I (ERROR)
        JMS I (CRLF)
        JMS I (MESAGE)
        MZZ
        JMP I (CMD)
MZZ,    TEXT /ZZ DONE#/
*SPATH
        WRAP
*XCMD
        ZZ
";

fn one_block() -> Session {
    let toml = "[jaws]\ngrid = [5, 2]\nopening = 0.0\n[[block]]\nname = \"A\"\ngrid = [5, 5]\n";
    let scenario = Scenario::from_toml(toml, "one block").expect("scenario");
    Session::planner_alone(&scenario, &[("hooks.pa", EXTENSION)])
}

fn say(s: &mut Session, lines: &[&str]) {
    let stop = s.dialogue(lines.iter().copied(), 600 * S);
    assert_eq!(stop, SessionStop::ScriptDone, "{}", s.text());
    assert!(s.until_ready(120 * S), "{}", s.text());
}

#[test]
fn the_hooks_hold_ford_and_the_error_path_by_default() {
    let asm = assemble_planner(&[]);
    let at = |name: &str| asm.symbol(name).map(|s| s.value).expect(name);
    let word = |a: u16| asm.image.get(0, a).expect("loaded");
    assert!(at("SPATH") < 0o200 && at("XCMD") < 0o200, "both on page 0");
    assert_eq!(word(at("SPATH")), at("ALGRTM"));
    assert_eq!(word(at("XCMD")), at("ERROR"));
    // XRDY, CMD's hook before READY, holds CMDHK (firmware_map.rs checks CMD's call of it).
    assert_eq!(word(at("XRDY")), at("CMDHK"));
    assert!(at("XRDY") < 0o200, "XRDY on page 0");
    // No JMS I of the planner reaches ALGRTM but through SPATH: any other pointer to it
    // would bypass an extension's shortest-path routine.
    let algrtm = at("ALGRTM");
    for (a, pointer) in jms_i_calls(&asm) {
        if asm.image.get(0, pointer) == Some(algrtm) {
            assert_eq!(
                pointer,
                at("SPATH"),
                "JMS I at {a:04o} calls ALGRTM directly"
            );
        }
    }
}

#[test]
fn every_planning_goes_through_spath_and_an_unknown_command_through_xcmd() {
    let mut s = one_block();
    assert_eq!(s.var("NPLAN"), 0);
    say(&mut s, &["NM", "05,05", "A1", "IS", "05,02"]);
    assert_eq!(s.var("NPLAN"), 1, "IS");
    say(&mut s, &["PK", "A1"]);
    assert_eq!(s.var("NPLAN"), 2, "PK's PLAN");
    assert!(
        s.text().contains("NAME=A1\nWIDTH=0.75 IN\nREADY\n"),
        "{}",
        s.text()
    );
    say(&mut s, &["CY", "05,09"]);
    assert_eq!(s.var("NPLAN"), 3, "CY's PLAN");
    // The extension's command, and one neither knows: the "?" as without the extension.
    say(&mut s, &["ZZ", "QQ"]);
    assert!(
        s.text().ends_with("ZZ\nZZ DONE\nREADY\nQQ?\nREADY\n"),
        "{}",
        s.text()
    );
}
