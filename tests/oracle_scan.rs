//! Completeness and no spurious roots (issue 14, item 5): the oracle of `tests/oracle/` finds
//! the equilibria on its own by a dense 2-D scan of the free-state gradient over (θ1, Y) and a
//! dense scan of the limit state's dV/dY along Y, and every one must be in the solver's list
//! (missed = 0) and every solver equilibrium in the scanned region in the oracle's
//! (spurious = 0). The same scans check the oracle's fast 1-D search used by the fuzz.

mod oracle;

use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;
use stablegrasp::{Equilibrium, State, find_equilibria};

use oracle::check::{Known, compare_with, show, show_known};
use oracle::{Params, designs};

/// The scanned region's upper end in Y: the object's centre is at most |J - C| + |C - O| =
/// (Rph + d) + (Rph - Robj) from the distal joint, which is at most L1 above the palm; a
/// straight phalanx is scanned up to p = 3 L2.
fn y_max(p: &Params) -> f64 {
    match p.rph {
        Some(r) => p.l1 + (r + p.d) + (r - p.robj),
        None => p.l1 + 3.0 * p.l2,
    }
}

struct ScanTally {
    designs: usize,
    scanned: usize,
    missed: Vec<String>,
    spurious: Vec<String>,
    unverified: Vec<String>,
    fast_missed: Vec<String>,
    scan_missed: Vec<String>,
    known: Vec<(Known, String)>,
}

fn run(n: usize, seed: u64) -> ScanTally {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut t = ScanTally {
        designs: 0,
        scanned: 0,
        missed: vec![],
        spurious: vec![],
        unverified: vec![],
        fast_missed: vec![],
        scan_missed: vec![],
        known: vec![],
    };
    while t.designs < n {
        // Half the paper's neighbourhood (where most equilibria lie), half the fuzz's ranges.
        let sets = if t.designs.is_multiple_of(2) {
            designs::paperlike(&mut rng)
        } else {
            designs::random(&mut rng)
        };
        let Some(f) = designs::build(&sets) else {
            continue;
        };
        let p = Params::of(&f);
        // The grid resolves arcs up to 400 mm and objects that leave a gap of 5 % of the arc;
        // the thinner cases are the fuzz's (its 1-D search has no grid in Y).
        if p.rph.is_some_and(|r| r > 400.0 || r - p.robj < 0.05 * r) {
            continue;
        }
        t.designs += 1;
        let cmd = designs::command(&sets);
        let top = y_max(&p);
        let mut scanned = p.scan_free_2d(300, 300, top);
        if let (Some(ml), Some(_)) = (p.ml, p.rph) {
            scanned.extend(p.scan_limit_y(ml, 20_000, top));
        }
        t.scanned += scanned.len();
        // The scan and the fast search agree: every scanned equilibrium is one the fuzz's
        // search finds too.
        let fast = p.equilibria();
        for o in &scanned {
            let hit = fast.iter().any(|q| {
                q.state == o.state
                    && (q.theta1 - o.theta1).abs() < 1e-6
                    && (q.y - o.y).abs() < 1e-6 * (p.l1 + p.l2)
            });
            if !hit && !o.at_edge {
                t.fast_missed.push(format!("{o:?}\n    {cmd}"));
            }
        }
        // And the other way: every well-conditioned equilibrium of the fast search inside
        // the region is one the scan finds (the search reports no spurious root).
        for q in fast
            .iter()
            .filter(|q| q.y < top && q.stable.is_some() && !q.at_edge)
        {
            let hit = scanned.iter().any(|o| {
                o.state == q.state
                    && (q.theta1 - o.theta1).abs() < 1e-6
                    && (q.y - o.y).abs() < 1e-6 * (p.l1 + p.l2)
            });
            if !hit {
                t.scan_missed.push(format!("{q:?}\n    {cmd}"));
            }
        }
        let solver = find_equilibria(&f);
        let in_region = |e: &Equilibrium| {
            e.y < top
                && match e.state {
                    // The 2-D grid cannot resolve an equilibrium about to merge with another.
                    State::Free => p
                        .classify_free(e.theta1, e.y, 0)
                        .is_some_and(|o| o.stable.is_some()),
                    State::Limit => true,
                }
        };
        let o = compare_with(&f, &solver, &scanned, in_region).tagged(&cmd);
        t.missed.extend(o.missed);
        t.spurious.extend(o.spurious);
        t.unverified.extend(o.unverified);
        t.known.extend(o.known);
    }
    t
}

#[test]
fn a_dense_scan_finds_what_the_solver_finds_and_nothing_else() {
    let t = run(80, 2014);
    let mut text = format!("{} designs, {} equilibria scanned\n", t.designs, t.scanned);
    text += &show("missed by the solver", &t.missed);
    text += &show("spurious in the solver", &t.spurious);
    text += &show("unverified", &t.unverified);
    text += &show(
        "scanned but not found by the fuzz's 1-D search",
        &t.fast_missed,
    );
    text += &show_known(&t.known);
    eprintln!("{text}");
    assert!(t.scanned > 60, "{text}");
    assert!(
        t.missed.is_empty()
            && t.spurious.is_empty()
            && t.unverified.is_empty()
            && t.fast_missed.is_empty()
            && t.scan_missed.is_empty(),
        "{text}"
    );
}
