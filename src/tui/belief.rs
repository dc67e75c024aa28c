//! What the planner believes, read from PDP-8 memory: its object and wall tables and the
//! planned path (docs/firmware.md, "Data layouts").
//!
//! The addresses come from the embedded planner's symbol table (written by build.rs); a name
//! the assembly lacks falls back to the address docs/firmware.md fixes for it, so a console
//! pointed at another build of the planner still finds its tables where the documentation
//! says they are.

use pdp8::machine::Machine;

/// The embedded planner's symbols the console needs (name, value), from build.rs.
const PLANNER_SYMBOLS: &[(&str, u16)] = include!(concat!(env!("OUT_DIR"), "/planner_symbols.rs"));

/// Where the planner keeps what the console shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Addresses {
    /// The path, three 4-bit digits a word (3300).
    pub path: u16,
    /// OBTABL: 8 entries of (name, location) (3600).
    pub obtabl: u16,
    /// WALTBL: one location a word (3620).
    pub waltbl: u16,
    /// OBCNT: objects in OBTABL (0037).
    pub obcnt: u16,
    /// WALCNT: walls in WALTBL (0036).
    pub walcnt: u16,
    /// STRTK: the initial state's index (0034).
    pub strtk: u16,
    /// PATHOK: non-zero when FS found a path (assembled, not fixed: no documented default).
    pub pathok: Option<u16>,
    /// EQOK: non-zero once IS has brought the graph to equilibrium (FS needs it).
    pub eqok: Option<u16>,
    /// HASPTH: non-zero when 3300–3377 hold a path (TP needs it).
    pub haspth: Option<u16>,
    /// STOPPD: non-zero when H stopped a GO (CN needs it).
    pub stoppd: Option<u16>,
    /// JAWS: 0 empty, else full (0043).
    pub jaws: u16,
    /// HELD: 16x + y of the object held, 0 for none (0044).
    pub held: u16,
    /// LASTXY: 16x + y of the state the jaws last occupied, 0 when none is known.
    pub lastxy: Option<u16>,
    /// Whether the planner has Chapter V's commands (its table C5TAB: docs/chapter5.md).
    pub chapter5: bool,
}

impl Addresses {
    /// The embedded planner's addresses (its symbol table, else docs/firmware.md).
    pub fn planner() -> Addresses {
        let look = |name: &str| {
            PLANNER_SYMBOLS
                .iter()
                .find(|(n, _)| *n == name)
                .map(|&(_, v)| v)
        };
        Addresses {
            path: look("PATH").unwrap_or(0o3300),
            obtabl: look("OBTABL").unwrap_or(0o3600),
            waltbl: look("WALTBL").unwrap_or(0o3620),
            obcnt: look("OBCNT").unwrap_or(0o0037),
            walcnt: look("WALCNT").unwrap_or(0o0036),
            strtk: look("STRTK").unwrap_or(0o0034),
            pathok: look("PATHOK"),
            eqok: look("EQOK"),
            haspth: look("HASPTH"),
            stoppd: look("STOPPD"),
            jaws: look("JAWS").unwrap_or(0o0043),
            held: look("HELD").unwrap_or(0o0044),
            lastxy: look("LASTXY"),
            chapter5: look("C5TAB").is_some(),
        }
    }
}

/// Most objects OBTABL holds.
const OBJECTS: u16 = 8;
/// Most walls WALTBL holds (98 since issue 11).
const WALLS: u16 = 98;
/// Most moves a path holds (64 words of three digits, less the end digit).
const MOVES: usize = 191;
/// The digit that ends a path.
const END: u16 = 0o17;

/// A grid point (x, y), 1…15 each; the table's point (x − 0.5, y − 0.5) in.
pub type Point = (u8, u8);

/// The firmware's beliefs at one moment.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Belief {
    /// Objects: the two-character name and the location.
    pub objects: Vec<(String, Point)>,
    /// Wall points.
    pub walls: Vec<Point>,
    /// The planned path's points, the initial state first (empty when there is none).
    pub path: Vec<Point>,
    /// The object the planner holds (HELD, found in OBTABL by its location): its name.
    pub held: Option<String>,
}

/// A location word 16x + y as a point, if both are on the 15 × 15 grid.
fn point(word: u16) -> Option<Point> {
    let (x, y) = (word >> 4, word & 0o17);
    ((1..=15).contains(&x) && (1..=15).contains(&y)).then_some((x as u8, y as u8))
}

/// A 6-bit character as ASCII (0–37 are @A–Z[\]^_, 40–77 are space to ?).
fn sixbit(c: u16) -> char {
    let c = (c & 0o77) as u8;
    char::from(if c < 0o40 { c + 0o100 } else { c })
}

/// The grid step of direction d (0 N, 1 NE, … 7 NW).
fn step(d: u16) -> Option<(i8, i8)> {
    Some(match d {
        0 => (0, 1),
        1 => (1, 1),
        2 => (1, 0),
        3 => (1, -1),
        4 => (0, -1),
        5 => (-1, -1),
        6 => (-1, 0),
        7 => (-1, 1),
        _ => return None,
    })
}

impl Belief {
    /// Reads the tables and the path from `machine`'s memory. Counts beyond a table's size
    /// are clipped; a path is shown only when PATHOK says FS found one (when the symbol is
    /// known), and only as far as its digits stay on the grid.
    pub fn read(machine: &Machine, at: &Addresses) -> Belief {
        let objects: Vec<(String, Point)> = (0..machine.read(at.obcnt).min(OBJECTS))
            .filter_map(|i| {
                let name = machine.read(at.obtabl + 2 * i);
                let place = point(machine.read(at.obtabl + 2 * i + 1))?;
                Some((format!("{}{}", sixbit(name >> 6), sixbit(name)), place))
            })
            .collect();
        let walls = (0..machine.read(at.walcnt).min(WALLS))
            .filter_map(|i| point(machine.read(at.waltbl + i)))
            .collect();
        let planned = at.pathok.is_none_or(|a| machine.read(a) != 0);
        let path = if planned {
            Self::read_path(machine, at)
        } else {
            Vec::new()
        };
        let held = point(machine.read(at.held)).and_then(|place| {
            objects
                .iter()
                .find(|(_, p)| *p == place)
                .map(|(name, _)| name.clone())
        });
        Belief {
            objects,
            walls,
            path,
            held,
        }
    }

    /// Reads the path alone, whatever PATHOK says (the picture's recorder checks PATHOK itself
    /// and needs no tables); empty when it has no end digit or leaves the grid.
    pub fn read_path(machine: &Machine, at: &Addresses) -> Vec<Point> {
        let k = machine.read(at.strtk);
        if k >= 225 {
            return Vec::new();
        }
        let (mut x, mut y) = ((k % 15 + 1) as i8, (k / 15 + 1) as i8);
        let mut points = vec![(x as u8, y as u8)];
        for i in 0..MOVES {
            let word = machine.read(at.path + (i / 3) as u16);
            // The first digit in bits 0–3 (DEC numbering: the high four).
            let digit = (word >> (8 - 4 * (i % 3))) & 0o17;
            if digit == END {
                return points;
            }
            // OPEN and CLOSE (8, 9) do not move the carriage.
            let Some((dx, dy)) = step(digit) else {
                continue;
            };
            (x, y) = (x + dx, y + dy);
            if !(1..=15).contains(&x) || !(1..=15).contains(&y) {
                break;
            }
            points.push((x as u8, y as u8));
        }
        // No end digit, or off the grid: not a path the firmware would execute.
        Vec::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pdp8::model::Model;

    #[test]
    fn the_planner_symbols_are_where_the_documentation_puts_them() {
        let a = Addresses::planner();
        assert_eq!(
            (a.path, a.obtabl, a.waltbl, a.obcnt, a.walcnt, a.strtk),
            (0o3300, 0o3600, 0o3620, 0o0037, 0o0036, 0o0034)
        );
        assert!(a.pathok.is_some() && a.eqok.is_some() && a.haspth.is_some());
        assert!(a.stoppd.is_some());
        assert_eq!((a.jaws, a.held), (0o0043, 0o0044));
    }

    #[test]
    fn tables_and_path_decode_by_the_documented_layout() {
        let a = Addresses::planner();
        let mut m = Machine::new(Model::Pdp8I);
        // B1 at (5,3): name 0261, location 0123; a wall at (2,2) = 0042.
        m.write(a.obcnt, 1);
        m.write(a.obtabl, 0o0261);
        m.write(a.obtabl + 1, 0o0123);
        m.write(a.walcnt, 1);
        m.write(a.waltbl, 0o0042);
        // From (1,1) (k = 0): E, NE, end = digits 2, 1, 17, high nibble first: 0010 0001 1111.
        m.write(a.strtk, 0);
        m.write(a.path, 0o1037);
        m.write(a.pathok.unwrap(), 1);
        let b = Belief::read(&m, &a);
        assert_eq!(b.objects, vec![("B1".to_string(), (5, 3))]);
        assert_eq!(b.walls, vec![(2, 2)]);
        assert_eq!(b.path, vec![(1, 1), (2, 1), (3, 2)]);
        assert_eq!(b.held, None);
        m.write(a.held, 0o0123);
        assert_eq!(Belief::read(&m, &a).held.as_deref(), Some("B1"));
        m.write(a.pathok.unwrap(), 0);
        assert!(Belief::read(&m, &a).path.is_empty());
    }
}
