//! Property tests on random valid designs: every reported equilibrium is one (zero gradient,
//! contact condition, Hessian equal to finite differences), none is missed (dense scans), and
//! the limiting cases agree (Rph → ∞, the K = 0 closed form).

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::SVector;
use num_dual::{DualSVec64, gradient};
use proptest::prelude::*;
use stablegrasp::finger::design::Phalanx;
use stablegrasp::finger::energy::{free_derivatives, free_energy, limit_derivatives, limit_energy};
use stablegrasp::finger::equilibrium::{
    curve_domain, curve_point, nearest_branch, torque_residual,
};
use stablegrasp::finger::geometry::contact_residual;
use stablegrasp::{Design, Equilibrium, State, find_equilibria};

/// A random valid design: Table I's ranges widened, curved or straight, with or without limit
/// and spring.
fn any_design() -> impl Strategy<Value = Design> {
    (
        (10.0..80.0f64, 40.0..120.0f64, 30.0..150.0f64),
        (6.0..20.0f64, 2.0..8.0f64, 0.0..15.0f64),
        prop_oneof![3 => (60.0..400.0f64).prop_map(Some), 1 => Just(None)],
        prop_oneof![1 => Just(None), 2 => (-1.0..1.5f64).prop_map(Some)],
        prop_oneof![1 => Just(0.0), 1 => 0.0..200.0f64],
        (-1.0..1.5f64, 5.0..30.0f64, 0.05..0.9f64),
    )
        .prop_filter_map(
            "object must fit in the arc",
            |((l0, l1, l2), (r1, r2, d), rph, ml, k, (t20, fa, obj))| {
                let robj = 5.0 + obj * 60.0;
                let rph_s = rph.map_or("inf".to_string(), |r: f64| r.to_string());
                let ml_s = ml.map_or("none".to_string(), |m: f64| m.to_string());
                let sets = [
                    format!("L0={l0}"),
                    format!("L1={l1}"),
                    format!("L2={l2}"),
                    format!("r1={r1}"),
                    format!("r2={r2}"),
                    format!("d={d}"),
                    format!("Rph={rph_s}"),
                    format!("theta2_ml={ml_s}"),
                    format!("K={k}"),
                    format!("theta2_0={t20}"),
                    format!("Fa={fa}"),
                    format!("Robj={robj}"),
                ];
                Design::from_sources(None, &sets).ok()
            },
        )
}

fn check_equilibrium(f: &Design, e: &Equilibrium) -> Result<(), TestCaseError> {
    let scale = f.fa() * f.r1();
    prop_assert!(contact_residual(f, e.theta1, e.theta2, 0.0, e.y).abs() < 1e-8 * (1.0 + e.y));
    match e.state {
        State::Free => {
            let d = free_derivatives(f, e.theta1, 0.0, e.y).expect("contact at equilibrium");
            // ∂V/∂θ1 is made of terms of size Fa r1, ∂V/∂Y of terms of size Fa r1 / L1; beyond
            // that, the gradient can only be as small as the rounding of the coordinates
            // allows (a few ulps times the Hessian's rows).
            let ulps = |i: usize| {
                4.0 * f64::EPSILON
                    * (d.hessian[(i, 0)].abs() * e.theta1.abs() + d.hessian[(i, 1)].abs() * e.y)
            };
            prop_assert!(
                d.gradient[0].abs() <= 1e-9 * scale + ulps(0),
                "{:?}",
                d.gradient
            );
            prop_assert!(
                d.gradient[1].abs() <= 1e-9 * scale / f.l1() + ulps(1),
                "{:?}",
                d.gradient
            );
            prop_assert!((d.hessian[(0, 1)] - d.hessian[(1, 0)]).abs() <= 1e-12 * d.hessian.norm());
            // The gradient against central differences of V, the Hessian against central
            // differences of the exact gradient, each within the difference quotient's own error
            // (estimated from halving the step: near the edge of contact V curves sharply).
            let grad = |t: f64, y: f64| {
                let (_, g) = gradient(
                    |q: SVector<DualSVec64<2>, 2>| {
                        free_energy(f, q[0], DualSVec64::from(0.0), q[1])
                    },
                    &SVector::from([t, y]),
                )?;
                Some(g)
            };
            let (t, y) = (e.theta1, e.y);
            let v = |t: f64, y: f64| free_energy(f, t, 0.0, y);
            let dv = |i: usize, h: f64| -> Option<f64> {
                let (ht, hy) = if i == 0 { (h, 0.0) } else { (0.0, h * f.l1()) };
                Some((v(t + ht, y + hy)? - v(t - ht, y - hy)?) / (2.0 * (ht + hy)))
            };
            let dg = |i: usize, j: usize, h: f64| -> Option<f64> {
                let (ht, hy) = if j == 0 { (h, 0.0) } else { (0.0, h * f.l1()) };
                Some((grad(t + ht, y + hy)?[i] - grad(t - ht, y - hy)?[i]) / (2.0 * (ht + hy)))
            };
            let size = d.hessian.norm();
            for i in 0..2 {
                if let (Some(a), Some(b)) = (dv(i, 2e-6), dv(i, 1e-6)) {
                    let tol =
                        4.0 * (a - b).abs() + 1e-8 * scale + 1e-9 * v(t, y).unwrap().abs() / 1e-6;
                    prop_assert!(
                        (d.gradient[i] - b).abs() <= tol,
                        "∇V {:?} vs FD {b}",
                        d.gradient
                    );
                }
                for j in 0..2 {
                    if let (Some(a), Some(b)) = (dg(i, j, 2e-6), dg(i, j, 1e-6)) {
                        // Round-off of the gradient's terms (size Fa r1, or Fa r1 / L1 along Y)
                        // over the step (1e-6 rad, or 1e-6 L1 mm).
                        let term = if i == 0 { scale } else { scale / f.l1() };
                        let step = if j == 0 { 1e-6 } else { 1e-6 * f.l1() };
                        let tol =
                            4.0 * (a - b).abs() + 1e-7 * size + 100.0 * f64::EPSILON * term / step;
                        prop_assert!(
                            (d.hessian[(i, j)] - b).abs() <= tol,
                            "H[{i}{j}] = {} vs FD {b} (step-halving gap {})",
                            d.hessian[(i, j)],
                            (a - b).abs()
                        );
                    }
                }
            }
        }
        State::Limit => {
            let ml = f.limit().expect("limit state needs a limit");
            let branch = nearest_branch(f, ml, e.y, e.theta1).expect("branch");
            let (_, dv, d2v) = limit_derivatives(f, ml, branch, 0.0, e.y).expect("limit energy");
            prop_assert!(dv.abs() <= 1e-9 * scale / f.l1(), "dV/dY = {dv}");
            let v = |y: f64| limit_energy(f, ml, branch, 0.0, y);
            let h = 1e-3;
            if let (Some(a), Some(b), Some(c)) = (v(e.y - h), v(e.y), v(e.y + h)) {
                let fd = (a - 2.0 * b + c) / (h * h);
                prop_assert!(
                    (fd - d2v).abs() <= 1e-4 * d2v.abs() + 1e-6,
                    "AD {d2v} vs FD {fd}"
                );
            }
            prop_assert!((e.hessian.eigenvalues[0] - d2v).abs() <= 1e-12 * d2v.abs());
        }
    }
    Ok(())
}

/// Dense scan of the equilibrium curve: sign changes of the torque balance (free state) and of
/// θ2 - θ2ML (limit state) on 20,000 cells, each in the physical domain.
fn scan(f: &Design, radius: f64) -> (Vec<f64>, Vec<f64>) {
    let (mut free, mut limit) = (Vec::new(), Vec::new());
    let Some((lo, hi)) = curve_domain(f, radius) else {
        return (free, limit);
    };
    let n = 20_000;
    let at = |i: usize| lo + (hi - lo) * (i as f64 + 0.5) / n as f64;
    let sample = |psi: f64| {
        let p = curve_point(f, radius, psi)?;
        let physical = p.y > f.robj() && p.theta2.abs() < PI;
        Some((torque_residual(f, &p), p.theta2, physical))
    };
    let mut prev = sample(at(0));
    for i in 1..n {
        let psi = at(i);
        let cur = sample(psi);
        // θ2 is wrapped into (-π, π]: across a fold (a jump of θ2 by 2π) the residual jumps too.
        if let (Some((r0, t0, ok0)), Some((r1, t1, ok1))) = (prev, cur)
            && ok0
            && ok1
            && (t1 - t0).abs() < PI
        {
            if r0 * r1 < 0.0 {
                free.push(psi);
            }
            if let Some(ml) = f.limit()
                && (t0 - ml) * (t1 - ml) < 0.0
            {
                limit.push(psi);
            }
        }
        prev = cur;
    }
    (free, limit)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn every_reported_equilibrium_is_one(f in any_design()) {
        let eqs = find_equilibria(&f);
        for w in eqs.windows(2) {
            prop_assert!(w[0].y <= w[1].y);
        }
        for e in &eqs {
            check_equilibrium(&f, e)?;
            prop_assert_eq!(e.valid(), e.violations.is_empty());
        }
    }

    #[test]
    fn a_dense_scan_finds_no_equilibrium_the_solver_missed(f in any_design()) {
        let Phalanx::Curved { radius } = f.phalanx() else { return Ok(()) };
        let eqs = find_equilibria(&f);
        let (free, limit) = scan(&f, radius);
        let Some((lo, hi)) = curve_domain(&f, radius) else { return Ok(()) };
        let cell = (hi - lo) / 20_000.0;
        for (found, state) in [(free, State::Free), (limit, State::Limit)] {
            for psi in found {
                let hit = eqs.iter().any(|e| {
                    e.state == state && (e.contact.psi.unwrap() - psi).abs() <= 2.0 * cell
                });
                prop_assert!(hit, "{state:?} equilibrium near Ψ = {psi} missed: {eqs:#?}");
            }
        }
    }

    #[test]
    fn very_large_radius_gives_the_straight_phalanx(f in any_design()) {
        let straight = f.with(stablegrasp::Param::Rph, stablegrasp::Value::Number(f64::INFINITY)).unwrap();
        let big = f.with(stablegrasp::Param::Rph, stablegrasp::Value::Number(1e7)).unwrap();
        let a = find_equilibria(&straight);
        let b = find_equilibria(&big);
        // Every equilibrium with the contact on the phalanx has its twin in the other model.
        // A near-neutral one (object stiffness below 1e-3 N/mm) moves far for the O(1/Rph)
        // change of shape, so only the well-conditioned ones are compared, and only those clear
        // of the domain's edge Y = Robj, which the change of shape may move them across.
        for (from, to) in [(&a, &b), (&b, &a)] {
            let compared = |e: &&Equilibrium| {
                e.contact.along <= f.l2() && e.hessian.stiffness.abs() > 1e-3 && e.y > f.robj() + 0.01
            };
            for e in from.iter().filter(compared) {
                let twin = to
                    .iter()
                    .filter(|t| t.state == e.state)
                    .min_by(|p, q| (p.y - e.y).abs().total_cmp(&(q.y - e.y).abs()));
                prop_assert!(twin.is_some(), "no twin for {e:#?} in {to:#?}");
                let t = twin.unwrap();
                prop_assert!((t.y - e.y).abs() < 1e-4 * (1.0 + e.y), "{} vs {}", t.y, e.y);
                prop_assert!((t.theta1 - e.theta1).abs() < 1e-4, "{} vs {}", t.theta1, e.theta1);
                prop_assert!((t.contact.along - e.contact.along).abs() < 1e-4 * (1.0 + e.y));
                prop_assert_eq!(t.stable(), e.stable());
            }
        }
    }
}

/// With K = 0 the torque balance (r1 - r2)(Rph + d) sin Ψ = r2 L1 sin θ1 and the curve
/// L1 cos θ1 = L0 - Robj + Rph - (Rph + d) cos Ψ square into a quadratic in c = cos θ1:
/// (r1 - r2)² (Rph + d)² - (r1 - r2)² (R - L1 c)² = r2² L1² (1 - c²), R = Rph - Robj + L0.
/// Its roots (checked by substitution) are an independent source for the free equilibria.
#[test]
fn free_equilibria_match_the_k0_quadratic() {
    let mut checked = 0;
    for rph in [80.0, 90.0, 140.0, 200.0, 300.0] {
        for robj in [10.0, 20.0, 40.0, 55.0] {
            for r1 in [6.0, 10.0, 15.5, 20.0] {
                let f = Design::from_sources(
                    None,
                    &[
                        format!("Rph={rph}"),
                        format!("Robj={robj}"),
                        format!("r1={r1}"),
                        "theta2_ml=none".to_string(),
                    ],
                )
                .unwrap();
                let (l1, r2, d) = (f.l1(), f.r2(), f.d());
                let (a, big_r) = ((r1 - r2) * (rph + d), rph - robj + f.l0());
                let b = (r1 - r2).powi(2);
                // b (R - L1 c)² - a² + r2² L1² (1 - c²) = 0, expanded in c.
                let q2 = b * l1 * l1 - r2 * r2 * l1 * l1;
                let q1 = -2.0 * b * big_r * l1;
                let q0 = b * big_r * big_r - a * a + r2 * r2 * l1 * l1;
                let disc = q1 * q1 - 4.0 * q2 * q0;
                let mut expected: Vec<f64> = Vec::new();
                if disc >= 0.0 {
                    for c in [
                        (-q1 - disc.sqrt()) / (2.0 * q2),
                        (-q1 + disc.sqrt()) / (2.0 * q2),
                    ] {
                        if c.abs() >= 1.0 {
                            continue;
                        }
                        let theta1 = c.acos();
                        let cos_psi = (big_r - l1 * c) / (rph + d);
                        if cos_psi.abs() >= 1.0 {
                            continue;
                        }
                        let psi = cos_psi.acos(); // Ψ in (0, π): sin Ψ > 0
                        // Reject the roots squaring introduced: the unsquared balance must hold.
                        let lhs = (r1 - r2) * (rph + d) * psi.sin();
                        let rhs = r2 * l1 * theta1.sin();
                        let y = l1 * theta1.sin() + (rph + d) * psi.sin();
                        let theta2 = psi + FRAC_PI_2 - theta1;
                        if (lhs - rhs).abs() < 1e-9 * rhs.abs() && y > robj && theta2.abs() < PI {
                            expected.push(y);
                        }
                    }
                }
                expected.sort_by(f64::total_cmp);
                let got: Vec<f64> = find_equilibria(&f).iter().map(|e| e.y).collect();
                assert_eq!(
                    got.len(),
                    expected.len(),
                    "Rph={rph} Robj={robj} r1={r1}: {got:?} vs {expected:?}"
                );
                for (g, e) in got.iter().zip(&expected) {
                    assert!((g - e).abs() < 1e-8, "{g} vs {e}");
                }
                checked += got.len();
            }
        }
    }
    assert!(
        checked > 20,
        "the sweep should hold many equilibria, held {checked}"
    );
}

/// The limit equilibria of the closed form coincide with the points of the equilibrium curve
/// where θ2 = θ2ML, found by bisection on a fine grid.
#[test]
fn limit_equilibria_lie_on_the_curve() {
    for rph in [80.0, 140.0, 250.0] {
        for ml in [-0.2, 0.3, 0.78, 1.2] {
            let f = Design::from_sources(None, &[format!("Rph={rph}"), format!("theta2_ml={ml}")])
                .unwrap();
            let (_, limit) = scan(&f, rph);
            let eqs = find_equilibria(&f);
            let mut got: Vec<&Equilibrium> =
                eqs.iter().filter(|e| e.state == State::Limit).collect();
            got.sort_by(|a, b| a.contact.psi.unwrap().total_cmp(&b.contact.psi.unwrap()));
            assert_eq!(got.len(), limit.len(), "Rph={rph} θ2ML={ml}");
            for (e, psi) in got.iter().zip(limit) {
                assert!((e.contact.psi.unwrap() - psi).abs() < 1e-3);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(150))]

    /// The pull-out run on random designs: it never fails, its forces are finite, and every
    /// crossing it reports is an equilibrium of the solver (within the step) with the same
    /// stability.
    #[test]
    fn pullout_crossings_are_solver_equilibria(f in any_design(), reverse in any::<bool>()) {
        use stablegrasp::analyses::pullout::{PulloutOptions, try_pullout};
        let opts = PulloutOptions { from: f.robj() + 1.0, to: f.robj() + 250.0, step: 0.25, reverse };
        let p = try_pullout(&f, &opts).unwrap();
        prop_assert!(p.samples.iter().all(|s| s.force.is_finite()), "{:?}", p.samples.iter().find(|s| !s.force.is_finite()));
        let eqs = find_equilibria(&f);
        for c in &p.crossings {
            let hit = eqs.iter().any(|e| (e.y - c.y).abs() <= 0.5 && e.stable() == c.stable);
            prop_assert!(hit, "crossing {c:?} is no equilibrium of {eqs:#?}");
        }
    }
}
