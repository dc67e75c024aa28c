//! Chapter V on the host: the blocked doorway solved formally (one search over the whole state
//! space) and by the thesis's recursive function G(M, F) (eq. 9, boundary condition 10), on the
//! planner's own 15 × 15 grid and rules, so that both can be set against the firmware's `DW`.
//!
//! The rules are the planner's (docs/firmware.md): grid points k = 15(y − 1) + (x − 1); the
//! eight moves N, NE, … NW with the planner's costs (2 orthogonal, 3 diagonal by default); empty
//! jaws enter no wall or object point and take no diagonal that cuts the corner of one; full
//! jaws the same on the obstacles grown by their east and west neighbours, the open jaws' axis
//! (docs/firmware.md, full jaws; the object in the jaws is
//! not an obstacle); a grasp is a move N or S onto the object's point (PK's grasp axis), a
//! release a move N or S onto the destination followed by the move back (CY's withdrawal).
//! OPEN and CLOSE cost nothing (the planner does not plan them).
//!
//! The state of the formal search is (jaws, the point of every object, which object is held):
//! the thesis's "2(N + 2)"-dimensional graph. It is searched with A* (a consistent heuristic:
//! the larger of the octile distances of A to X and of the jaws to their final place), exact,
//! states generated as they are reached.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use crate::scenario::Scenario;

/// The grid's side.
pub const SIDE: i32 = 15;
/// Points on the grid.
pub const POINTS: usize = 225;
/// The planner's default costs of N, NE, E, SE, S, SW, W, NW.
pub const DEFAULT_COSTS: [u32; 8] = [2, 3, 2, 3, 2, 3, 2, 3];
const DIRS: [(i32, i32); 8] = [
    (0, 1),
    (1, 1),
    (1, 0),
    (1, -1),
    (0, -1),
    (-1, -1),
    (-1, 0),
    (-1, 1),
];
/// "Not reachable".
const INF: u32 = u32::MAX;

/// A grid point, 1-based (x, y).
pub type Point = (i32, i32);

/// The point's index 15(y − 1) + (x − 1).
pub fn index((x, y): Point) -> usize {
    (15 * (y - 1) + (x - 1)) as usize
}

/// The point of an index.
pub fn point(k: usize) -> Point {
    ((k % 15) as i32 + 1, (k / 15) as i32 + 1)
}

fn on_grid((x, y): Point) -> bool {
    (1..=SIDE).contains(&x) && (1..=SIDE).contains(&y)
}

/// Why a problem cannot be posed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FormalError {
    /// A point off the 15 × 15 grid.
    #[error("{what}: ({0}, {1}) is off the 15 x 15 grid", .at.0, .at.1)]
    OffGrid {
        /// Which point.
        what: String,
        /// The point.
        at: Point,
    },
    /// A point held by a wall or another object.
    #[error("{what}: ({0}, {1}) is a wall or an object's point", .at.0, .at.1)]
    Occupied {
        /// Which point.
        what: String,
        /// The point.
        at: Point,
    },
    /// No block of that name in the scenario.
    #[error("no block named {0:?} in the scenario")]
    NoSuchObject(String),
    /// An object named twice among A and the blockers.
    #[error("{0:?} is named twice among A and the blockers")]
    NamedTwice(String),
    /// Too many objects for the state encoding (at most 6).
    #[error("{0} objects: the formal search handles at most 6")]
    TooManyObjects(usize),
}

/// The fixed part of the world: walls and costs.
#[derive(Debug, Clone)]
pub struct World {
    /// Wall points.
    pub wall: [bool; POINTS],
    /// Costs of the eight moves.
    pub costs: [u32; 8],
}

impl World {
    /// The walls of a scenario: every grid point whose centre lies inside a wall rectangle.
    pub fn from_scenario(s: &Scenario) -> World {
        let mut wall = [false; POINTS];
        for (k, w) in wall.iter_mut().enumerate() {
            let (x, y) = point(k);
            let (cx, cy) = (f64::from(x) - 0.5, f64::from(y) - 0.5);
            *w = s
                .walls
                .iter()
                .any(|r| r.min[0] < cx && cx < r.max[0] && r.min[1] < cy && cy < r.max[1]);
        }
        World {
            wall,
            costs: DEFAULT_COSTS,
        }
    }

    /// Points no jaws may enter with the objects at `objects`, `held` (if any) excepted: the
    /// walls and objects, grown by their east and west neighbours when `full` (the jaws grasp
    /// along y, so held they stick out along x: the planner's `GROW`).
    fn blocked(&self, objects: &[usize], held: Option<usize>, full: bool) -> [bool; POINTS] {
        let mut b = [false; POINTS];
        let mut mark = |k: usize| {
            if full {
                let (x, y) = point(k);
                for dx in -1..=1 {
                    if on_grid((x + dx, y)) {
                        b[index((x + dx, y))] = true;
                    }
                }
            } else {
                b[k] = true;
            }
        };
        for k in 0..POINTS {
            if self.wall[k] {
                mark(k);
            }
        }
        for (i, &o) in objects.iter().enumerate() {
            if Some(i) != held {
                mark(o);
            }
        }
        b
    }

    fn min_costs(&self) -> (u32, u32) {
        let orth = self.costs[0]
            .min(self.costs[2])
            .min(self.costs[4])
            .min(self.costs[6]);
        let diag = self.costs[1]
            .min(self.costs[3])
            .min(self.costs[5])
            .min(self.costs[7]);
        (orth, diag.min(2 * orth))
    }

    /// A lower bound of the cost of moving between two points (octile distance).
    fn octile(&self, a: usize, b: usize) -> u32 {
        let ((ax, ay), (bx, by)) = (point(a), point(b));
        let (dx, dy) = (ax.abs_diff(bx), ay.abs_diff(by));
        let (orth, diag) = self.min_costs();
        diag * dx.min(dy) + orth * (dx.max(dy) - dx.min(dy))
    }
}

/// The move in direction `d` from `k` on a graph with `blocked` points, if it is allowed: onto
/// the grid, not into a blocked point, no diagonal cutting a blocked point's corner.
fn step(blocked: &[bool; POINTS], k: usize, d: usize) -> Option<usize> {
    let (x, y) = point(k);
    let (dx, dy) = DIRS[d];
    let to = (x + dx, y + dy);
    if !on_grid(to) || blocked[index(to)] {
        return None;
    }
    if dx != 0 && dy != 0 && (blocked[index((x + dx, y))] || blocked[index((x, y + dy))]) {
        return None;
    }
    Some(index(to))
}

/// Dijkstra on one plane graph from `from`: the least cost to every point.
fn plane_distances(world: &World, blocked: &[bool; POINTS], from: usize) -> [u32; POINTS] {
    let mut dist = [INF; POINTS];
    let mut heap = std::collections::BinaryHeap::new();
    dist[from] = 0;
    heap.push(std::cmp::Reverse((0u32, from)));
    while let Some(std::cmp::Reverse((d, k))) = heap.pop() {
        if d > dist[k] {
            continue;
        }
        for dir in 0..8 {
            if let Some(n) = step(blocked, k, dir) {
                let nd = d + world.costs[dir];
                if nd < dist[n] {
                    dist[n] = nd;
                    heap.push(std::cmp::Reverse((nd, n)));
                }
            }
        }
    }
    dist
}

/// The objects' places and the jaws (empty) between Pick-Put units.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Situation {
    /// Each object's point index.
    pub objects: Vec<usize>,
    /// The jaws' point index.
    pub jaws: usize,
}

/// One Pick-Put unit priced: Take(object, to, jaws) as PK, CY and (for A) a move of the
/// empty jaws.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Take {
    /// Its cost (the sum of the three plans' D and CY's withdrawal).
    pub cost: u32,
    /// The situation after it.
    pub after: Situation,
}

/// Prices Take(object `i`, to `dest`, jaws then to `jaws_to`, or left where CY's withdrawal
/// leaves them when `None`) from `s`: None when one of its plans has no path. Where CY's last
/// move could come from the south or the north at equal cost, the south (a move N) is taken.
pub fn take(
    world: &World,
    s: &Situation,
    i: usize,
    dest: usize,
    jaws_to: Option<usize>,
) -> Option<Take> {
    let p = s.objects[i];
    if dest == p {
        return None;
    }
    // PK: the empty jaws to the point below (then N) or above (then S) the object.
    let empty = world.blocked(&s.objects, None, false);
    let d_empty = plane_distances(world, &empty, s.jaws);
    let (x, y) = point(p);
    let mut grasp = INF;
    for (a, dir) in [((x, y - 1), 0usize), ((x, y + 1), 4)] {
        if on_grid(a) && d_empty[index(a)] != INF {
            grasp = grasp.min(d_empty[index(a)] + world.costs[dir]);
        }
    }
    if grasp == INF {
        return None;
    }
    // CY: full jaws from the object's point, the last move N or S onto the destination, back.
    let full = world.blocked(&s.objects, Some(i), true);
    if full[dest] {
        return None;
    }
    let d_full = plane_distances(world, &full, p);
    let (qx, qy) = point(dest);
    let mut carry: Option<(u32, usize)> = None;
    for (w, dir, back) in [((qx, qy - 1), 0usize, 4usize), ((qx, qy + 1), 4, 0)] {
        if on_grid(w) && d_full[index(w)] != INF {
            let c = d_full[index(w)] + world.costs[dir] + world.costs[back];
            if carry.is_none_or(|(best, _)| c < best) {
                carry = Some((c, index(w)));
            }
        }
    }
    let (carry, withdrawn) = carry?;
    let mut objects = s.objects.clone();
    objects[i] = dest;
    let mut cost = grasp + carry;
    let mut jaws = withdrawn;
    if let Some(y) = jaws_to {
        let empty = world.blocked(&objects, None, false);
        let d = plane_distances(world, &empty, withdrawn)[y];
        if d == INF {
            return None;
        }
        cost += d;
        jaws = y;
    }
    Some(Take {
        cost,
        after: Situation { objects, jaws },
    })
}

/// Eq. 6's Switch(A, B) priced (Chapter V): for every x in `xs` (places for A between) and y
/// in `ys` (places for the jaws), Take(A, x, y) + Take(B, Z, y) + Take(A, U, y), Z A's old
/// point and U B's; the cheapest (the first of equals, x before y) and the Takes priced.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Switch {
    /// The least cost and the indices of its x and y in `xs` and `ys`; None when no branch has
    /// all three Takes.
    pub best: Option<(u32, usize, usize)>,
    /// Takes priced (a Take with no path ends its branch: the rest is not priced).
    pub calculations: u32,
}

/// Evaluates eq. 6 for objects `a` and `b` of `s`, as the firmware's `SW` does.
pub fn switch(
    world: &World,
    s: &Situation,
    a: usize,
    b: usize,
    xs: &[usize],
    ys: &[usize],
) -> Switch {
    let (z, u) = (s.objects[a], s.objects[b]);
    let mut best: Option<(u32, usize, usize)> = None;
    let mut calculations = 0;
    for (i, &x) in xs.iter().enumerate() {
        for (j, &y) in ys.iter().enumerate() {
            let mut now = s.clone();
            let mut cost = 0;
            let mut done = true;
            for (object, to) in [(a, x), (b, z), (a, u)] {
                calculations += 1;
                match take(world, &now, object, to, Some(y)) {
                    Some(t) => {
                        cost += t.cost;
                        now = t.after;
                    }
                    None => {
                        done = false;
                        break;
                    }
                }
            }
            if done && best.is_none_or(|(c, _, _)| cost < c) {
                best = Some((cost, i, j));
            }
        }
    }
    Switch { best, calculations }
}

/// The blocked doorway as the operator poses it to eq. 9: A (object 0) to X with the jaws then
/// at L0, blockers B1… (objects 1…), places L1… for them.
#[derive(Debug, Clone)]
pub struct Doorway {
    /// Walls and costs.
    pub world: World,
    /// Where everything starts (object 0 is A).
    pub start: Situation,
    /// The objects' names: A, then the blockers B1…, then the scenario's other blocks (fixed
    /// for eq. 9, which moves only A and B; free for the formal solution, which must consider
    /// them all).
    pub names: Vec<String>,
    /// How many of the objects after A are the blockers B1….
    pub blockers: usize,
    /// A's destination X.
    pub x: usize,
    /// The jaws' final place L0.
    pub l0: usize,
    /// The places L1… out of A's way.
    pub places: Vec<usize>,
}

/// One Pick-Put unit of a solution: "PUT B1 IN L3".
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PickPut {
    /// The object (0 is A).
    pub object: usize,
    /// Its destination: 0 is X, j ≥ 1 the place Lj (for the formal solution, see
    /// [`Formal::moves`], a point index instead).
    pub place: usize,
}

/// Eq. 9's answer.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Eq9 {
    /// The least cost and the Pick-Put units that achieve it (None: no solution with this L).
    pub best: Option<(u32, Vec<PickPut>)>,
    /// Pick-Put calculations made: one per Take priced (an arc of the thesis's Figure 14 tree).
    pub calculations: u32,
}

impl Doorway {
    /// The problem on a scenario: A and the blockers by their block names, X, L0 and L1… as
    /// points.
    pub fn from_scenario(
        s: &Scenario,
        a: &str,
        blockers: &[&str],
        x: Point,
        l0: Point,
        places: &[Point],
    ) -> Result<Doorway, FormalError> {
        let world = World::from_scenario(s);
        let mut names = vec![a.to_string()];
        names.extend(blockers.iter().map(|b| b.to_string()));
        for n in names.iter().skip(1) {
            if n == a || names.iter().filter(|m| *m == n).count() > 1 {
                return Err(FormalError::NamedTwice(n.clone()));
            }
        }
        for b in &s.blocks {
            if !names.contains(&b.name) {
                names.push(b.name.clone());
            }
        }
        if names.len() > 6 {
            return Err(FormalError::TooManyObjects(names.len()));
        }
        let mut objects = Vec::new();
        for n in &names {
            let b = s
                .blocks
                .iter()
                .find(|b| &b.name == n)
                .ok_or_else(|| FormalError::NoSuchObject(n.clone()))?;
            let p = (
                (b.centre[0] + 0.5).round() as i32,
                (b.centre[1] + 0.5).round() as i32,
            );
            objects.push(check(&world, &[], p, n)?);
        }
        let jaws = (
            (f64::from(s.jaws.x_pulses) / 100.0 + 0.5).round() as i32,
            (f64::from(s.jaws.y_pulses) / 100.0 + 0.5).round() as i32,
        );
        let jaws = check(&world, &objects, jaws, "the jaws")?;
        let x = check(&world, &objects, x, "X")?;
        let l0 = check(&world, &objects, l0, "L0")?;
        let places = places
            .iter()
            .enumerate()
            .map(|(j, &p)| check(&world, &objects, p, &format!("L{}", j + 1)))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Doorway {
            world,
            start: Situation { objects, jaws },
            names,
            blockers: blockers.len(),
            x,
            l0,
            places,
        })
    }

    /// Eq. 9 with boundary condition (10): every order of blockers and places tried, a branch
    /// ended as soon as A has moved.
    pub fn eq9(&self) -> Eq9 {
        let mut calculations = 0;
        let mut seq = Vec::new();
        let best = self.g(
            &self.start,
            &mut vec![false; self.names.len()],
            &mut vec![false; self.places.len()],
            &mut seq,
            &mut calculations,
        );
        Eq9 { best, calculations }
    }

    fn g(
        &self,
        s: &Situation,
        moved: &mut Vec<bool>,
        filled: &mut Vec<bool>,
        seq: &mut Vec<PickPut>,
        calculations: &mut u32,
    ) -> Option<(u32, Vec<PickPut>)> {
        let mut best: Option<(u32, Vec<PickPut>)> = None;
        *calculations += 1;
        if let Some(t) = take(&self.world, s, 0, self.x, Some(self.l0)) {
            let mut done = seq.clone();
            done.push(PickPut {
                object: 0,
                place: 0,
            });
            best = Some((t.cost, done));
        }
        for i in 1..=self.blockers {
            if moved[i] {
                continue;
            }
            for j in 0..self.places.len() {
                if filled[j] {
                    continue;
                }
                *calculations += 1;
                let Some(t) = take(&self.world, s, i, self.places[j], None) else {
                    continue;
                };
                moved[i] = true;
                filled[j] = true;
                seq.push(PickPut {
                    object: i,
                    place: j + 1,
                });
                if let Some((c, path)) = self.g(&t.after, moved, filled, seq, calculations) {
                    let total = c + t.cost;
                    if best.as_ref().is_none_or(|(b, _)| total < *b) {
                        best = Some((total, path));
                    }
                }
                seq.pop();
                moved[i] = false;
                filled[j] = false;
            }
        }
        best
    }

    /// The formal solution: A* over (jaws, every object's point, the grasp state).
    pub fn formal(&self) -> Formal {
        formal_search(self)
    }
}

fn check(world: &World, objects: &[usize], p: Point, what: &str) -> Result<usize, FormalError> {
    if !on_grid(p) {
        return Err(FormalError::OffGrid {
            what: what.to_string(),
            at: p,
        });
    }
    let k = index(p);
    if world.wall[k] || objects.contains(&k) {
        return Err(FormalError::Occupied {
            what: what.to_string(),
            at: p,
        });
    }
    Ok(k)
}

/// The formal solution's answer and the size of its search.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Formal {
    /// The optimal cost (None: A cannot reach X at all).
    pub cost: Option<u32>,
    /// The optimal solution's Pick-Put units: (object, destination point index), in order.
    pub moves: Vec<(usize, usize)>,
    /// States taken off the open list (expanded).
    pub expanded: u64,
    /// States reached (given a cost).
    pub reached: u64,
    /// All states of the space: empty jaws and every arrangement of the objects, plus each
    /// object held.
    pub space: u64,
}

/// A fast hasher for the packed states (the default SipHash costs more than the search).
#[derive(Default)]
struct StateHasher(u64);

impl Hasher for StateHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0 ^ v)
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .rotate_left(29);
    }
}

type States<V> = HashMap<u64, V, BuildHasherDefault<StateHasher>>;

/// A packed state: bits 0–7 the jaws, 8–10 the held object + 1 (0 none), then 8 bits a point
/// per object (a held object's point is the jaws').
fn pack(jaws: usize, held: Option<usize>, objects: &[usize]) -> u64 {
    let mut v = jaws as u64 | ((held.map_or(0, |h| h + 1) as u64) << 8);
    for (i, &o) in objects.iter().enumerate() {
        let o = if Some(i) == held { jaws } else { o };
        v |= (o as u64) << (11 + 8 * i);
    }
    v
}

fn unpack(v: u64, n: usize) -> (usize, Option<usize>, Vec<usize>) {
    let jaws = (v & 0xff) as usize;
    let h = ((v >> 8) & 7) as usize;
    let objects = (0..n)
        .map(|i| ((v >> (11 + 8 * i)) & 0xff) as usize)
        .collect();
    (jaws, h.checked_sub(1), objects)
}

fn formal_search(p: &Doorway) -> Formal {
    let w = &p.world;
    let n = p.start.objects.len();
    let free = (0..POINTS).filter(|&k| !w.wall[k]).count() as u64;
    // Empty: the jaws and n objects on distinct free points; held: n − 1 objects and the jaws
    // with the held one, n choices of which.
    let arrangements = |m: u64| (0..m).map(|i| free - i).product::<u64>();
    let space = arrangements(n as u64 + 1) + n as u64 * arrangements(n as u64);
    let h = |jaws: usize, objects: &[usize], held: Option<usize>| {
        let a = if held == Some(0) { jaws } else { objects[0] };
        w.octile(a, p.x).max(w.octile(jaws, p.l0))
    };
    let start = pack(p.start.jaws, None, &p.start.objects);
    let mut best: States<(u32, u64)> = States::default();
    best.insert(start, (0, u64::MAX));
    let mut buckets: Vec<Vec<u64>> = Vec::new();
    let push = |buckets: &mut Vec<Vec<u64>>, f: u32, v: u64| {
        let f = f as usize;
        if buckets.len() <= f {
            buckets.resize_with(f + 1, Vec::new);
        }
        buckets[f].push(v);
    };
    push(&mut buckets, h(p.start.jaws, &p.start.objects, None), start);
    let mut expanded = 0u64;
    let mut f = 0usize;
    let mut found = None;
    'search: while f < buckets.len() {
        while let Some(v) = buckets[f].pop() {
            let (jaws, held, objects) = unpack(v, n);
            let g = best[&v].0;
            if g as usize + h(jaws, &objects, held) as usize != f {
                continue; // a stale entry
            }
            expanded += 1;
            if held.is_none() && objects[0] == p.x && jaws == p.l0 {
                found = Some(v);
                break 'search;
            }
            let mut next: Vec<(u64, u32)> = Vec::with_capacity(12);
            match held {
                None => {
                    let blocked = w.blocked(&objects, None, false);
                    for d in 0..8 {
                        if let Some(k) = step(&blocked, jaws, d) {
                            next.push((pack(k, None, &objects), w.costs[d]));
                        }
                    }
                    let (x, y) = point(jaws);
                    for (i, &o) in objects.iter().enumerate() {
                        for (d, dy) in [(0usize, 1), (4, -1)] {
                            if on_grid((x, y + dy)) && index((x, y + dy)) == o {
                                next.push((pack(o, Some(i), &objects), w.costs[d]));
                            }
                        }
                    }
                }
                Some(i) => {
                    let blocked = w.blocked(&objects, Some(i), true);
                    for d in 0..8 {
                        if let Some(k) = step(&blocked, jaws, d) {
                            next.push((pack(k, Some(i), &objects), w.costs[d]));
                        }
                    }
                    for (d, back) in [(0usize, 4usize), (4, 0)] {
                        if let Some(q) = step(&blocked, jaws, d) {
                            let mut put = objects.clone();
                            put[i] = q;
                            next.push((pack(jaws, None, &put), w.costs[d] + w.costs[back]));
                        }
                    }
                }
            }
            for (u, c) in next {
                let ng = g + c;
                if best.get(&u).is_none_or(|&(old, _)| ng < old) {
                    best.insert(u, (ng, v));
                    let (uj, uh, uo) = unpack(u, n);
                    push(&mut buckets, ng + h(uj, &uo, uh), u);
                }
            }
        }
        f += 1;
    }
    let reached = best.len() as u64;
    let Some(goal) = found else {
        return Formal {
            cost: None,
            moves: Vec::new(),
            expanded,
            reached,
            space,
        };
    };
    // The Pick-Put units: every release along the chain back from the goal.
    let mut moves = Vec::new();
    let mut v = goal;
    while best[&v].1 != u64::MAX {
        let parent = best[&v].1;
        let (_, ph, _) = unpack(parent, n);
        let (_, vh, vo) = unpack(v, n);
        if let (Some(i), None) = (ph, vh) {
            moves.push((i, vo[i]));
        }
        v = parent;
    }
    moves.reverse();
    Formal {
        cost: Some(best[&goal].0),
        moves,
        expanded,
        reached,
        space,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn open(objects: &[Point], jaws: Point) -> (World, Situation) {
        let world = World {
            wall: [false; POINTS],
            costs: DEFAULT_COSTS,
        };
        let s = Situation {
            objects: objects.iter().map(|&p| index(p)).collect(),
            jaws: index(jaws),
        };
        (world, s)
    }

    #[test]
    fn take_on_the_open_table_by_hand() {
        // Jaws at (5,2), A at (5,5): 2 moves N to (5,4), the grasp N: 6. Carry to (5,8): N to
        // (5,7) 4, onto (5,8) 2, back 2: 8. Then from (5,7) to (1,7): 8. Total 22.
        let (w, s) = open(&[(5, 5)], (5, 2));
        let t = take(&w, &s, 0, index((5, 8)), Some(index((1, 7)))).unwrap();
        assert_eq!(t.cost, 6 + 8 + 8);
        assert_eq!(t.after.objects, vec![index((5, 8))]);
        // Left at the withdrawal point.
        let t = take(&w, &s, 0, index((5, 8)), None).unwrap();
        assert_eq!(t.after.jaws, index((5, 7)));
    }

    #[test]
    fn full_jaws_keep_clear_of_other_objects() {
        // B at (5,8), grown along x to (4,8)..(6,8) for full jaws: (6,8), beside B, cannot be
        // a destination, while (5,9), straight north of it, can (reached from the north).
        let (w, s) = open(&[(5, 5), (5, 8)], (5, 2));
        assert!(take(&w, &s, 0, index((6, 8)), None).is_none());
        assert!(take(&w, &s, 0, index((5, 9)), None).is_some());
    }

    #[test]
    fn formal_equals_a_single_take_when_nothing_blocks() {
        let (w, s) = open(&[(5, 5)], (5, 2));
        let d = Doorway {
            world: w.clone(),
            start: s.clone(),
            names: vec!["A".into()],
            blockers: 0,
            x: index((5, 8)),
            l0: index((1, 7)),
            places: vec![],
        };
        let f = d.formal();
        let t = take(&w, &s, 0, d.x, Some(d.l0)).unwrap();
        assert_eq!(f.cost, Some(t.cost));
        assert_eq!(f.moves, vec![(0, d.x)]);
        let e = d.eq9();
        assert_eq!(e.calculations, 1);
        assert_eq!(e.best.unwrap().0, t.cost);
    }

    #[test]
    fn pack_round_trips() {
        let v = pack(17, Some(1), &[3, 200, 224]);
        assert_eq!(unpack(v, 3), (17, Some(1), vec![3, 17, 224]));
    }
}
