//! Completeness of the power-grasp search (issue 9, item 2): on the paper's finger with both
//! phalanges touching the object, a dense scan of an independent formulation — the paper's own
//! closed-form geometry (`finger::geometry::theta2_from_contact`) along Y, θ1 from the proximal
//! line's contact — finds exactly the equilibria the general solver reports for that active set.

use std::f64::consts::PI;

use num_dual::{Dual64, DualNum, first_derivative};
use proptest::prelude::*;
use stablegrasp::Design;
use stablegrasp::finger::energy::potential;
use stablegrasp::finger::geometry::{contact_point, theta2_from_contact};
use stablegrasp::general::model::Candidate;
use stablegrasp::general::{GeneralDesign, find_general_equilibria};

/// θ1 with the proximal phalanx's line (thickness 0) touching the object at (0, y):
/// L0 sin θ1 - y cos θ1 = Robj, both roots.
fn theta1_roots<D: DualNum<Primitive = f64>>(d: &Design, y: D) -> [Option<D>; 2] {
    let r = (y.clone() * y.clone() + d.l0() * d.l0()).sqrt();
    let ratio = r.recip() * d.robj();
    if ratio.re().abs() > 1.0 {
        return [None, None];
    }
    // L0 sin θ - y cos θ = r sin(θ - δ), δ = atan(y / L0).
    let delta = (y / d.l0()).atan();
    let a = ratio.asin();
    [Some(delta.clone() + a.clone()), Some(delta + PI - a)]
}

/// V along the two-contact curve on root `k` of θ1, with its derivative in Y.
fn energy_along(d: &Design, k: usize, y: f64) -> Option<(f64, f64, f64, f64)> {
    let (_, dv) = first_derivative(
        |y: Dual64| {
            let t1 = theta1_roots(d, y)[k]?;
            let t2 = theta2_from_contact(d, t1, Dual64::from(0.0), y)?;
            Some(potential(d, t1, t2))
        },
        y,
    )?;
    let t1 = theta1_roots(d, y)[k]?;
    let t2 = theta2_from_contact(d, t1, 0.0, y)?;
    // The physical domain: θ1 in (0, π), both contacts ahead of their joints.
    let s1 = d.l0() * t1.cos() + y * t1.sin();
    let cp = contact_point(d, t1, t2, 0.0, y);
    let ahead = cp.psi.map_or(cp.along > 0.0, |p| p > 0.0 && p < PI);
    (t1 > 0.0 && t1 < PI && s1 > 0.0 && ahead).then_some((dv, t1, t2, y))
}

/// Above this height (mm) no point of either finite phalanx can touch the object: contacts
/// there lie on the extension of a profile past its tip, which the solver does not search.
fn top(d: &Design) -> f64 {
    d.l1() + d.l2() + d.d() + 2.0 * d.robj()
}

fn scan(d: &Design) -> Vec<(f64, f64, f64)> {
    let (lo, hi) = (d.robj() + 1e-6, top(d));
    let n = 20000;
    let mut out = Vec::new();
    for k in 0..2 {
        let ys: Vec<f64> = (0..=n)
            .map(|i| lo + (hi - lo) * i as f64 / n as f64)
            .collect();
        let vals: Vec<Option<f64>> = ys
            .iter()
            .map(|&y| energy_along(d, k, y).map(|v| v.0))
            .collect();
        for i in 0..n {
            let (Some(a), Some(b)) = (vals[i], vals[i + 1]) else {
                continue;
            };
            if a * b > 0.0 {
                continue;
            }
            let (mut p, mut q, mut fp) = (ys[i], ys[i + 1], a);
            for _ in 0..80 {
                let mid = 0.5 * (p + q);
                let Some((fm, ..)) = energy_along(d, k, mid) else {
                    break;
                };
                if fm * fp > 0.0 {
                    p = mid;
                    fp = fm;
                } else {
                    q = mid;
                }
            }
            if let Some((_, t1, t2, y)) = energy_along(d, k, 0.5 * (p + q)) {
                out.push((y, t1, t2));
            }
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 60, ..ProptestConfig::default() })]
    /// Every two-contact equilibrium of a dense scan is found, and nothing else. A regression:
    /// L0 = 20, L1 = 50, L2 = 50, r1 = 5, r2 = 2, d = 4.77e-5, Rph = inf, K = 0, no limit,
    /// Robj = 10 has one at Y = 46.98 with θ2 = 0.0007, next to a hole in the manifold about
    /// 1e-5 mm wide (the distal tangent from J2 exists only where |J2 - O| >= Robj + d) that a
    /// sampled definedness scan stepped over.
    #[test]
    fn two_contact_equilibria_match_a_dense_scan(
        l0 in 20.0..60.0f64, l1 in 50.0..110.0f64, l2 in 50.0..110.0f64,
        r1 in 5.0..20.0f64, r2 in 2.0..10.0f64, dd in 0.0..10.0f64,
        rph in prop_oneof![Just(f64::INFINITY), 60.0..300.0f64],
        k in prop_oneof![Just(0.0), 0.0..120.0f64], t20 in -0.6..0.6f64, robj in 10.0..50.0f64,
    ) {
        prop_assume!(robj < rph);
        let sets = [
            format!("L0={l0}"), format!("L1={l1}"), format!("L2={l2}"), format!("r1={r1}"),
            format!("r2={r2}"), format!("d={dd}"), format!("Rph={rph}"), "theta2_ml=none".to_string(),
            format!("K={k}"), format!("theta2_0={t20}"), format!("Robj={robj}"),
        ];
        let d = Design::from_sources(None, &sets).unwrap();
        let g = GeneralDesign::from_paper(&d);
        let solver: Vec<_> = find_general_equilibria(&g)
            .into_iter()
            .filter(|e| e.limits.is_empty()
                && e.contacts.iter().map(|c| c.candidate).collect::<Vec<_>>() == [Candidate::Profile(0), Candidate::Profile(1)]
                && e.y > g.robj && e.y < top(&d))
            .collect();
        let found = scan(&d);
        for (y, t1, t2) in &found {
            prop_assert!(
                solver.iter().any(|e| (e.y - y).abs() < 1e-6 && (e.angles[0] - t1).abs() < 1e-6 && (e.angles[1] - t2).abs() < 1e-6),
                "scan found Y = {y}, θ = ({t1}, {t2}) which the solver missed: {solver:#?}"
            );
        }
        // Nothing invented: at every solver equilibrium the independent formulation is
        // stationary (dV/dY = 0 along the curve, on the root of θ1 the solver's angle is on).
        for e in &solver {
            let on_curve = (0..2).any(|k| {
                energy_along(&d, k, e.y).is_some_and(|(dv, t1, t2, _)| {
                    (t1 - e.angles[0]).abs() < 1e-9
                        && (t2 - e.angles[1]).abs() < 1e-9
                        && dv.abs() < 1e-7 * d.fa() * (d.r1() + d.r2())
                })
            });
            prop_assert!(on_curve || found.iter().any(|(y, ..)| (e.y - y).abs() < 1e-6),
                "the solver's {e:?} is not an equilibrium of the scan's formulation {found:?}");
        }
    }
}

/// A regression: on this design the manifold has a hole in Y (V undefined for Y in about
/// (54, 57.5) on one branch) that fell between two samples of the definedness scan, and the
/// two-contact equilibrium just past it (Y = 58.286 mm, θ = (1.15523, 0.05528)) was missed.
#[test]
fn two_contacts_next_to_a_gap_in_the_manifold() {
    let sets = [
        "L0=36.650359506799916",
        "L1=66.10520353557645",
        "L2=89.35890939597942",
        "r1=5",
        "r2=2",
        "d=0.07748723355210055",
        "Rph=67.23113157233914",
        "K=0",
        "theta2_ml=none",
        "Robj=10",
    ];
    let d = Design::from_sources(None, &sets).unwrap();
    let g = GeneralDesign::from_paper(&d);
    let found = scan(&d);
    assert!(
        found
            .iter()
            .any(|(y, ..)| (y - 58.286366484182054).abs() < 1e-6)
    );
    let solver = find_general_equilibria(&g);
    assert!(
        solver
            .iter()
            .any(|e| (e.y - 58.286366484182054).abs() < 1e-6 && e.contacts.len() == 2),
        "missed"
    );
}
