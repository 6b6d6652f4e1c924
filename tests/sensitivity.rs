//! Exact sensitivities of a stable grasp (issue 12, item 5) against central finite differences
//! of the *solved* model: the equilibrium re-solved by `find_equilibria` and the holding force
//! re-walked by `holding_force` at p ± h (`Design::with`), on Table III's designs and on seeded
//! random designs.
//!
//! Tolerances. The solver finds Y to about 1e-12 of its scale, so the difference quotient's
//! rounding is about 1e-12 Y / h; its truncation is Y''' h² / 6. With h = 1e-5 of the
//! parameter's scale (1e-3 mm on 100 mm, 1e-5 rad) both are below 1e-6 of |dY/dp| + 1: the
//! bound used. The holding force comes from a relaxation to 1e-11 Fa r1 and a golden-section
//! peak to 1e-5 mm. At a smooth peak the force's error is second order in the peak's position
//! (~1e-10 N); at a kink (the contact reaching the tip against the limit) it is first order,
//! F_Y 1e-5 mm, at most [`PEAK_NOISE`] for slopes up to 0.1 N/mm. The difference quotient,
//! with h = 3e-4 of the scale (the switch moves fast with L2, ~4 mm/mm: its truncation was
//! measured below 1e-4 there), is then allowed
//! 1e-4 (1 + |dF/dp|) + 2 PEAK_NOISE / h.

mod oracle;

use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;
use stablegrasp::analyses::quality::holding_force;
use stablegrasp::analyses::sensitivity::{ForceSensitivity, PARAMS, sensitivity};
use stablegrasp::{Design, Equilibrium, Param, Value, find_equilibria};

/// The error of a holding force at a kink of the force curve (N): see the module's text.
const PEAK_NOISE: f64 = 1e-6;

fn value(f: &Design, p: Param) -> f64 {
    match f.value(p) {
        Value::Number(x) => x,
        Value::None => f64::NAN,
    }
}

/// The step of a difference quotient in parameter `p`: `rel` of the parameter's scale (its
/// value, at least 0.1: θ20 and K may be 0).
fn step(f: &Design, p: Param, rel: f64) -> f64 {
    rel * value(f, p).abs().max(0.1)
}

/// The stable grasp of the perturbed design nearest `e`, in the same state.
fn resolved(f: &Design, e: &Equilibrium, p: Param, x: f64) -> Option<(Design, Equilibrium)> {
    let g = f.with(p, Value::Number(x)).ok()?;
    let q = find_equilibria(&g)
        .into_iter()
        .filter(|q| q.state == e.state && q.is_stable_grasp())
        .min_by(|a, b| (a.y - e.y).abs().total_cmp(&(b.y - e.y).abs()))?;
    Some((g, q))
}

/// A difference quotient of `of` in parameter `p`: central where both sides are valid
/// designs, else the one-sided second-order form (K = 0 cannot go below 0).
fn quotient(
    f: &Design,
    e: &Equilibrium,
    p: Param,
    h: f64,
    of: &dyn Fn(&Design, &Equilibrium) -> f64,
) -> Option<f64> {
    let x = value(f, p);
    let at = |x: f64| resolved(f, e, p, x).map(|(g, q)| of(&g, &q));
    match (at(x + h), at(x - h)) {
        (Some(a), Some(b)) => Some((a - b) / (2.0 * h)),
        (Some(a), None) => Some((-3.0 * of(f, e) + 4.0 * a - at(x + 2.0 * h)?) / (2.0 * h)),
        _ => None,
    }
}

/// Check every sensitivity of every stable grasp of `f`; returns how many derivatives were
/// compared (position, holding force).
fn check(f: &Design, holding: bool) -> (usize, usize) {
    let mut n = (0, 0);
    for e in find_equilibria(f)
        .into_iter()
        .filter(|e| e.is_stable_grasp())
    {
        let s = sensitivity(f, &e, holding);
        for &(p, exact) in &s.y {
            let Some(fd) = quotient(f, &e, p, step(f, p, 1e-5), &|_, q| q.y) else {
                continue;
            };
            assert!(
                (exact - fd).abs() <= 1e-6 * (1.0 + exact.abs()),
                "dY/d{p}: exact {exact}, finite difference {fd}, {f:?} at Y = {}",
                e.y
            );
            n.0 += 1;
        }
        let Some(h) = &s.holding_force else { continue };
        for (sens, out) in [(&h.out, true), (&h.inward, false)] {
            let ForceSensitivity::Exact(values) = sens else {
                continue;
            };
            let force = |g: &Design, q: &Equilibrium| {
                let hf = holding_force(g, q);
                if out { hf.out.force } else { hf.inward.force }
            };
            for &(p, exact) in values {
                let h = step(f, p, 3e-4);
                let Some(fd) = quotient(f, &e, p, h, &force) else {
                    continue;
                };
                assert!(
                    (exact - fd).abs() <= 1e-4 * (1.0 + exact.abs()) + 2.0 * PEAK_NOISE / h,
                    "d(holding force {})/d{p}: exact {exact}, finite difference {fd}, {f:?} at Y = {}",
                    if out { "out" } else { "in" },
                    e.y
                );
                n.1 += 1;
            }
        }
    }
    n
}

/// Table III's designs (θ2ML = 0.78, r1 15.5 or 10.0, Rph 80..200, Robj 20, 40, 55).
fn table3() -> Vec<Design> {
    let mut out = Vec::new();
    for r1 in ["15.5", "10.0"] {
        for rph in ["80", "90", "140", "200"] {
            for robj in ["20", "40", "55"] {
                let sets = [
                    format!("r1={r1}"),
                    format!("Rph={rph}"),
                    format!("Robj={robj}"),
                    "theta2_ml=0.78".to_string(),
                ];
                out.push(Design::from_sources(None, &sets).unwrap());
            }
        }
    }
    out
}

#[test]
fn position_and_holding_force_sensitivities_match_finite_differences_on_table_iii() {
    let mut n = (0, 0);
    for f in table3() {
        let m = check(&f, true);
        n = (n.0 + m.0, n.1 + m.1);
    }
    // Table III has 10 grasps, each with 12 applicable parameters. Pulled out, their holding
    // forces peak where the contact reaches the tip (a kink, differentiated exactly); pushed
    // in, where the finger snaps off the limit (not differentiated).
    assert!(n.0 >= 100, "only {} position derivatives compared", n.0);
    assert!(n.1 >= 60, "only {} holding-force derivatives compared", n.1);
}

#[test]
fn sensitivities_match_finite_differences_on_random_designs() {
    let mut rng = ChaCha8Rng::seed_from_u64(125);
    let (mut n, mut designs, mut free) = ((0, 0), 0, 0);
    while designs < 40 {
        let sets = oracle::designs::paperlike(&mut rng);
        let Some(f) = oracle::designs::build(&sets) else {
            continue;
        };
        let grasps: Vec<_> = find_equilibria(&f)
            .into_iter()
            .filter(|e| e.is_stable_grasp())
            .collect();
        if grasps.is_empty() {
            continue;
        }
        free += grasps
            .iter()
            .filter(|e| e.state == stablegrasp::State::Free)
            .count();
        designs += 1;
        let m = check(&f, true);
        n = (n.0 + m.0, n.1 + m.1);
    }
    eprintln!("compared {n:?} on {designs} designs, {free} free grasps");
    assert!(n.0 >= 300, "only {} position derivatives compared", n.0);
    assert!(
        n.1 >= 200,
        "only {} holding-force derivatives compared",
        n.1
    );
    assert!(free >= 1, "no free-state grasp among the random designs");
}

#[test]
fn a_spring_grasp_in_the_free_state_has_exact_sensitivities() {
    // Fig. 6: K 70, θ20 0.40, no limit: the stable grasp at 153.6 mm is free (z = (θ1, Y)).
    let f = Design::from_sources(None, &["theta2_ml=none", "K=70", "theta2_0=0.4"]).unwrap();
    let (n, _) = check(&f, true);
    assert!(n >= 11, "{n}");
    let e = find_equilibria(&f)
        .into_iter()
        .find(|e| e.is_stable_grasp())
        .unwrap();
    let s = sensitivity(&f, &e, false);
    assert_eq!(s.skipped.len(), 1);
    assert_eq!(s.skipped[0].0, Param::Theta2Ml);
    // The grasp is free: the limit is absent, and L2 (the phalanx's length) does not move it.
    assert!(s.dy(Param::L2).unwrap().abs() < 1e-12);
}

#[test]
fn every_parameter_is_reported_or_skipped_with_a_reason() {
    let f = Design::default();
    let e = find_equilibria(&f)
        .into_iter()
        .find(|e| e.is_stable_grasp())
        .unwrap();
    let s = sensitivity(&f, &e, true);
    assert_eq!(s.y.len() + s.skipped.len(), PARAMS.len());
    let j = s.to_json();
    for p in PARAMS {
        assert!(j["Y"][p.symbol()].is_number(), "{p}: {j}");
    }
    // r2/r1 keeps r2 and moves r1 = r2 / ratio: dY/dratio = dY/dr1 · (-r1² / r2).
    let chain = s.dy(Param::R1).unwrap() * -(f.r1() * f.r1()) / f.r2();
    assert!((s.dy(Param::Ratio).unwrap() - chain).abs() <= 1e-9 * chain.abs());
    let hf = &j["holding_force"];
    for dir in ["out", "in"] {
        assert!(
            hf[dir].is_object() || hf["not_differentiable"][dir].is_string(),
            "{dir}: {hf}"
        );
    }
}
