//! Chapter V's blocked doorway on the host: eq. 9 (the recursive function G(M, F)) against the
//! formal solution (A* over the whole state space), on the `doorway` and `figure13` scenarios.

#![allow(clippy::print_stdout)]

use table::Scenario;
use table::formal::{Doorway, PickPut, index};

fn figure13() -> Doorway {
    let s = Scenario::builtin("figure13").unwrap();
    Doorway::from_scenario(
        &s,
        "A",
        &["B1", "B2"],
        (11, 13),
        (13, 12),
        &[(12, 4), (3, 13), (10, 4)],
    )
    .unwrap()
}

fn doorway() -> Doorway {
    let s = Scenario::builtin("doorway").unwrap();
    Doorway::from_scenario(&s, "A", &["B"], (12, 13), (13, 12), &[(12, 4), (3, 12)]).unwrap()
}

#[test]
fn figure13_eq9_and_formal() {
    let d = figure13();
    let e = d.eq9();
    let (cost, seq) = e.best.clone().expect("a solution");
    let t = std::time::Instant::now();
    let f = d.formal();
    println!(
        "figure13: eq9 cost {cost} seq {seq:?} calcs {}; formal {:?} moves {:?} expanded {} reached {} space {} in {:?}",
        e.calculations,
        f.cost,
        f.moves,
        f.expanded,
        f.reached,
        f.space,
        t.elapsed()
    );
    let formal = f.cost.expect("the formal solution");
    // The formal optimum is a lower bound of every Pick-Put plan; here eq. 9's restriction to
    // the operator's L (far places) costs more than moving the blockers just aside.
    assert!(formal < cost, "formal {formal} vs eq. 9 {cost}");
    // Both blockers must go (A's first Take has no path), A last.
    assert_eq!(seq.len(), 3);
    assert_eq!(
        seq.last(),
        Some(&PickPut {
            object: 0,
            place: 0
        })
    );
    // The tree is the thesis's (7 + 6 x 3 + 12 = 37 arcs) less the subtrees of arcs with no path.
    assert!(e.calculations <= 37);
    // The formal search visits a small part of its space.
    assert!(f.reached < f.space / 100);
    assert!(f.moves.iter().filter(|m| m.0 == 0).count() >= 1);
    assert_eq!(f.moves.last().map(|m| m.1), Some(index((11, 13))));
}

#[test]
fn doorway_eq9_and_formal() {
    let d = doorway();
    let e = d.eq9();
    let (cost, seq) = e.best.clone().expect("a solution");
    let t = std::time::Instant::now();
    let f = d.formal();
    println!(
        "doorway: eq9 cost {cost} seq {seq:?} calcs {}; formal {:?} moves {:?} expanded {} reached {} space {} in {:?}",
        e.calculations,
        f.cost,
        f.moves,
        f.expanded,
        f.reached,
        f.space,
        t.elapsed()
    );
    let formal = f.cost.expect("the formal solution");
    assert!(formal < cost, "formal {formal} vs eq. 9 {cost}");
    // B first, then A: two Pick-Put units; the tree: Take(A) plus B to each of 2 places, then A.
    assert_eq!(
        seq,
        vec![
            PickPut {
                object: 1,
                place: 1
            },
            PickPut {
                object: 0,
                place: 0
            }
        ]
    );
    assert_eq!(e.calculations, 5);
}

/// Without blockers the tree is one branch; with the door's blockers left out of B, no
/// solution: "if L is exhausted before the doorway is cleared, the problem is insoluble".
#[test]
fn no_solution_when_the_door_stays_blocked() {
    let s = Scenario::builtin("figure13").unwrap();
    let d = Doorway::from_scenario(&s, "A", &["B1"], (11, 13), (13, 12), &[(12, 4)]).unwrap();
    let e = d.eq9();
    assert_eq!(e.best, None);
    // Take(A), then B1 to L1 and Take(A) again.
    assert_eq!(e.calculations, 3);
    // Bad input is an error, not a panic.
    assert!(Doorway::from_scenario(&s, "A", &["B9"], (11, 13), (13, 12), &[]).is_err());
    assert!(Doorway::from_scenario(&s, "A", &["B1"], (3, 9), (13, 12), &[]).is_err());
    assert!(Doorway::from_scenario(&s, "A", &["B1"], (16, 1), (13, 12), &[]).is_err());
}

/// Eq. 6 on an open table: A at (4,4) and B at (10,4) trade places. Every branch has its three
/// Takes; the cheapest is the sum of its Takes, each priced from where the last left things,
/// and no branch is cheaper.
#[test]
fn switch_is_the_cheapest_sum_of_three_takes() {
    use table::formal::{Situation, World, switch, take};
    let w = World::from_scenario(&Scenario::from_toml("[jaws]\ngrid = [1, 1]\n", "open").unwrap());
    let s = Situation {
        objects: vec![index((4, 4)), index((10, 4))],
        jaws: index((1, 1)),
    };
    let xs = [index((7, 9)), index((7, 1)), index((2, 12))];
    let ys = [index((1, 1)), index((12, 12))];
    let sw = switch(&w, &s, 0, 1, &xs, &ys);
    assert_eq!(sw.calculations, 18);
    let branch = |i: usize, j: usize| {
        let t1 = take(&w, &s, 0, xs[i], Some(ys[j])).unwrap();
        let t2 = take(&w, &t1.after, 1, s.objects[0], Some(ys[j])).unwrap();
        let t3 = take(&w, &t2.after, 0, s.objects[1], Some(ys[j])).unwrap();
        assert_eq!(
            t3.after.objects,
            vec![s.objects[1], s.objects[0]],
            "A and B traded"
        );
        t1.cost + t2.cost + t3.cost
    };
    let (cost, i, j) = sw.best.unwrap();
    assert_eq!(cost, branch(i, j));
    for a in 0..xs.len() {
        for b in 0..ys.len() {
            assert!(branch(a, b) >= cost);
        }
    }
    // An x on B's own point: that branch has no first Take (the place is held).
    let sw = switch(&w, &s, 0, 1, &[s.objects[1]], &ys);
    assert_eq!((sw.best, sw.calculations), (None, 2));
}
