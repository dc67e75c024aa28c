//! Why the planner refused a command. It answers every refusal the same way, as in 1968: `?`,
//! the rest of the line thrown away, `READY` (docs/firmware.md, "Bad input"). Where its state
//! in core tells why (no IS since the graph was set up, no path, empty jaws, …), the console
//! says so on the panel; the planner itself is left as it was.

use pdp8::machine::Machine;

use super::belief::Addresses;

/// The planner's two-letter commands (docs/firmware.md, "The dialogue").
pub const COMMANDS: &[&str] = &[
    "IS", "FS", "GO", "TP", "CN", "NR", "SO", "ES", "WS", "OP", "CL", "PK", "CY", "RT", "TF", "TN",
    "NM", "CG", "PC", "JF", "JE",
];

/// Chapter V's commands (docs/chapter5.md), in the planner when it has their table.
pub const CHAPTER5_COMMANDS: &[&str] = &["TK", "DW", "SW", "AS", "FO"];

/// Chapter V's prompts for a list: names (`B=`) or grid points (`L=`, `X=`, `Y=`).
const LIST_PROMPTS: &[(&str, &str)] = &[
    (
        "B=",
        "1-3 known objects' names, spaces between (DW; SW: one)",
    ),
    ("L=", "1-4 places xx,yy, spaces between"),
    ("X=", "1-4 places xx,yy for A, spaces between"),
    ("Y=", "1-4 places xx,yy for the jaws, spaces between"),
];

/// The prompts for a grid point.
const POINT_PROMPTS: &[&str] = &["INIT STATE=(", "FINAL STATE=(", "CARRY TO (", "OBJECT AT ("];

/// Whether `machine`'s word at `address` (when the planner has the symbol) is zero.
fn clear(machine: &Machine, address: Option<u16>) -> Option<bool> {
    address.map(|a| machine.read(a) == 0)
}

/// Why the planner refused, from a finished line of the paper that ends in its `?` (and the
/// line before it: a command followed by RETURN is echoed with its RETURN, so the `?` comes
/// alone on the next line) and the planner's state now; `None` when it is not a refusal.
pub fn explain(previous: &str, line: &str, machine: &Machine, at: &Addresses) -> Option<String> {
    let text = line.trim_start_matches(' ');
    let before = text.strip_suffix('?')?;
    let before = if before.trim().is_empty() {
        previous.trim()
    } else {
        before
    };
    if let Some(prompt) = POINT_PROMPTS.iter().find(|p| before.starts_with(**p)) {
        return Some(format!(
            "refused at {prompt}: a grid point is xx,yy, each from 01 to 15"
        ));
    }
    if at.chapter5
        && let Some((prompt, what)) = LIST_PROMPTS.iter().find(|(p, _)| before.starts_with(*p))
    {
        return Some(format!("refused at {prompt}: {what}"));
    }
    if let Some(name) = before.strip_prefix("NAME=") {
        // `?` is a character a name may hold: A? is a name, not a refusal.
        if name.chars().count() == 1 {
            return None;
        }
        return Some(
            "refused at NAME=: W, NX, or two characters not in use (PK: a known object)".into(),
        );
    }
    let command: String = before.chars().take(2).collect();
    if before.chars().count() != 2 || !command.chars().all(|c| c.is_ascii_uppercase()) {
        return None;
    }
    let chapter5 = CHAPTER5_COMMANDS.contains(&command.as_str());
    if chapter5 && !at.chapter5 {
        return Some(format!(
            "{command} is Chapter V's, not in this planner (docs/chapter5.md)"
        ));
    }
    if !chapter5 && !COMMANDS.contains(&command.as_str()) {
        return Some(format!("{command} is not a command (Ctrl-K lists them)"));
    }
    let jaws_full = machine.read(at.jaws) != 0;
    let why = match command.as_str() {
        "FS" if clear(machine, at.eqok)? => {
            "IS first (the graph was set up again since the last IS)"
        }
        "GO" if clear(machine, at.pathok)? => {
            "no path to run: FS, PK or CY first (a path run to its end is spent)"
        }
        "TP" if clear(machine, at.haspth)? => "no path has been found yet (FS, PK or CY)",
        "CN" if clear(machine, at.stoppd)? => "nothing was stopped by H",
        "PK" if jaws_full => "the jaws are full (CY to put it down, or OP)",
        "CY" if !jaws_full => "the jaws are empty (PK first)",
        "TK" | "DW" | "SW" if jaws_full => {
            "the jaws are full: a Take begins with empty jaws (CY or OP first)"
        }
        "TK" | "DW" | "SW" if clear(machine, at.lastxy)? => "no state of the jaws known: IS first",
        "TK" | "DW" | "SW" => {
            "a name not known or not on the grid, a point off the grid or a list too long"
        }
        _ => "the planner's state does not say why (docs/firmware.md, Bad input)",
    };
    Some(format!("{command} refused: {why}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use pdp8::model::Model;

    #[test]
    fn refusals_are_explained_from_the_planners_state() {
        let at = Addresses::planner();
        let mut m = Machine::new(Model::Pdp8I);
        let fs = explain("READY", "FS?", &m, &at).unwrap();
        // FS and RETURN: the ? on a line of its own.
        assert_eq!(explain("FS", "?", &m, &at), Some(fs.clone()));
        assert!(fs.starts_with("FS refused: IS first"), "{fs}");
        m.write(at.eqok.unwrap(), 1);
        assert!(
            explain("READY", "FS?", &m, &at)
                .unwrap()
                .contains("does not say why")
        );
        assert!(
            explain("READY", "CY?", &m, &at)
                .unwrap()
                .contains("jaws are empty")
        );
        m.write(at.jaws, 1);
        assert!(
            explain("PK", "?", &m, &at)
                .unwrap()
                .contains("jaws are full")
        );
        assert_eq!(
            explain("", "XY?", &m, &at).as_deref(),
            Some("XY is not a command (Ctrl-K lists them)")
        );
        assert!(
            explain("IS", "INIT STATE=(0A?", &m, &at)
                .unwrap()
                .contains("01 to 15")
        );
        // Not refusals: lines without the planner's ?, a name with a ? in it.
        assert_eq!(explain("?", "READY", &m, &at), None);
        assert_eq!(explain("PK", "NAME=A?", &m, &at), None);
        assert_eq!(
            explain("INIT STATE=(01,01)", "GR AT EQ. FS?", &m, &at),
            None
        );
    }

    #[test]
    fn chapter5s_commands_are_explained_as_the_planner_has_them_or_not() {
        let mut at = Addresses::planner();
        let mut m = Machine::new(Model::Pdp8I);
        at.chapter5 = false;
        assert_eq!(
            explain("READY", "TK?", &m, &at).as_deref(),
            Some("TK is Chapter V's, not in this planner (docs/chapter5.md)")
        );
        // Without Chapter V, L= is no prompt of the planner's.
        assert_eq!(explain("B=B1", "L=12,0A?", &m, &at), None);
        at.chapter5 = true;
        let lastxy = at.lastxy.expect("the planner has LASTXY");
        assert!(
            explain("READY", "DW?", &m, &at)
                .unwrap()
                .ends_with("no state of the jaws known: IS first")
        );
        m.write(lastxy, 0o0101);
        assert!(
            explain("SW", "?", &m, &at)
                .unwrap()
                .contains("a name not known")
        );
        m.write(at.jaws, 1);
        assert!(
            explain("READY", "TK?", &m, &at)
                .unwrap()
                .contains("a Take begins with empty jaws")
        );
        assert_eq!(
            explain("B=B1 B2", "L=12,0A?", &m, &at).as_deref(),
            Some("refused at L=: 1-4 places xx,yy, spaces between")
        );
        assert!(
            explain("SW", "B=?", &m, &at)
                .unwrap()
                .starts_with("refused at B=")
        );
        // AS and FO are never refused; if they were, the console would not guess why.
        assert!(
            explain("READY", "AS?", &m, &at)
                .unwrap()
                .contains("does not say why")
        );
    }
}
