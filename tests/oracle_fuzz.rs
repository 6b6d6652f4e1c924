//! The library fuzz (issue 14, "How it is checked"): random designs through the solver and the
//! independent oracle of `tests/oracle/`, counting panics, unverified equilibria (substitution
//! fails), missed ones (the oracle finds them, the solver does not) and spurious ones (the
//! solver reports them, the oracle does not find them). All must be 0.
//!
//! The number of designs is `STABLEGRASP_FUZZ_DESIGNS` (default 10^5 in release, 5,000 in an
//! unoptimized build); the full run is
//! `STABLEGRASP_FUZZ_DESIGNS=100000 cargo test --release --test oracle_fuzz`. A failure prints
//! each reproducing design as a `stablegrasp equilibria --set ...` command line.

mod oracle;

use std::panic::{AssertUnwindSafe, catch_unwind};

use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;
use stablegrasp::find_equilibria;

use oracle::check::{Known, compare, show, show_known};
use oracle::designs;

/// Designs per run unless `STABLEGRASP_FUZZ_DESIGNS` says otherwise: 10^5 take about 25 s
/// in release on one core; an unoptimized build is some 20 times slower and runs 5,000.
const DEFAULT_DESIGNS: usize = if cfg!(debug_assertions) {
    5_000
} else {
    100_000
};

#[derive(Default, Debug)]
struct Tally {
    designs: usize,
    equilibria: usize,
    panics: Vec<String>,
    unverified: Vec<String>,
    missed: Vec<String>,
    spurious: Vec<String>,
    known: Vec<(Known, String)>,
    undecided: usize,
}

fn designs_to_run() -> usize {
    match std::env::var("STABLEGRASP_FUZZ_DESIGNS") {
        Ok(s) => s
            .trim()
            .parse()
            .unwrap_or_else(|_| panic!("STABLEGRASP_FUZZ_DESIGNS = {s:?} is not a whole number")),
        Err(_) => DEFAULT_DESIGNS,
    }
}

fn run(n: usize, seed: u64) -> Tally {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut t = Tally::default();
    while t.designs < n {
        let sets = designs::random(&mut rng);
        let Some(f) = designs::build(&sets) else {
            continue;
        };
        t.designs += 1;
        let cmd = designs::command(&sets);
        let solved = catch_unwind(AssertUnwindSafe(|| find_equilibria(&f)));
        let Ok(eqs) = solved else {
            t.panics.push(cmd);
            continue;
        };
        t.equilibria += eqs.len();
        let o = compare(&f, &eqs).tagged(&cmd);
        t.unverified.extend(o.unverified);
        t.missed.extend(o.missed);
        t.spurious.extend(o.spurious);
        t.known.extend(o.known);
        t.undecided += o.undecided;
    }
    t
}

fn report(t: &Tally) -> String {
    let mut s = format!(
        "{} designs, {} equilibria, {} stability comparisons undecided (near-neutral)\n",
        t.designs, t.equilibria, t.undecided
    );
    s += &show("panics", &t.panics);
    s += &show("unverified", &t.unverified);
    s += &show("missed", &t.missed);
    s += &show("spurious", &t.spurious);
    s += &show_known(&t.known);
    s
}

/// The fuzz: nothing panics, is unverified, missed or spurious, and none of issue 14's defects
/// (a)-(d) nor the oracle's findings (see `oracle_defects.rs`, tallied under "known") is left.
#[test]
fn fuzz_solver_against_the_oracle() {
    let start = std::time::Instant::now();
    let t = run(designs_to_run(), 14);
    let text = report(&t);
    eprintln!("{text}in {:.1} s", start.elapsed().as_secs_f64());
    assert!(
        t.panics.is_empty()
            && t.unverified.is_empty()
            && t.missed.is_empty()
            && t.spurious.is_empty()
            && t.known.is_empty(),
        "{text}"
    );
}
