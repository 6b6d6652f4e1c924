//! Property tests on random valid designs, judged by the independent oracle of
//! `tests/oracle/` (its own geometry, energy and derivatives, written from MODEL.md): every
//! reported equilibrium is one (substitution), none is missed and none is spurious (the
//! oracle's own search), and the limiting cases agree (Rph → ∞, the K = 0 closed form).

mod oracle;

use std::f64::consts::{FRAC_PI_2, PI};

use proptest::prelude::*;
use stablegrasp::{Design, Equilibrium, State, find_equilibria};

use oracle::check::{Known, compare, substitute};
use oracle::{OState, Params};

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

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn every_reported_equilibrium_is_one(f in any_design()) {
        let eqs = find_equilibria(&f);
        for w in eqs.windows(2) {
            prop_assert!(w[0].y <= w[1].y);
        }
        let p = Params::of(&f);
        let (mut known, mut undecided) = (Vec::new(), 0);
        for e in &eqs {
            // The oracle's gradient vanishes, its contact force, margin, violations, Hessian
            // and stability agree.
            let o = substitute(&p, e, &mut known, &mut undecided);
            prop_assert!(o.is_ok(), "{}", o.unwrap_err());
            prop_assert_eq!(e.valid(), e.violations.is_empty());
        }
        prop_assert!(known.is_empty(), "{known:?}");
    }

    #[test]
    fn the_oracle_finds_no_equilibrium_the_solver_missed(f in any_design()) {
        let o = compare(&f, &find_equilibria(&f));
        prop_assert!(o.clean(), "{o:#?}");
        // Issue 14's (b) and (c) are reported apart (tests/oracle_defects.rs); nothing else.
        prop_assert!(
            o.known.iter().all(|(k, _)| matches!(k, Known::Theta2Wrap | Known::FarCentre)),
            "{o:#?}"
        );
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

/// The limit equilibria of the closed form coincide with those of the oracle's dense scan of
/// dV/dY along Y (sign changes on 20,000 cells, bisected).
#[test]
fn limit_equilibria_lie_on_the_curve() {
    for rph in [80.0, 140.0, 250.0] {
        for ml in [-0.2, 0.3, 0.78, 1.2] {
            let f = Design::from_sources(None, &[format!("Rph={rph}"), format!("theta2_ml={ml}")])
                .unwrap();
            let p = Params::of(&f);
            let top = p.l1 + 2.0 * rph + p.d;
            let mut scanned: Vec<_> = p
                .scan_limit_y(ml, 20_000, top)
                .into_iter()
                .filter(|o| o.family == 1)
                .collect();
            scanned.sort_by(|a, b| a.y.total_cmp(&b.y));
            let eqs = find_equilibria(&f);
            let got: Vec<&Equilibrium> = eqs.iter().filter(|e| e.state == State::Limit).collect();
            assert_eq!(
                got.len(),
                scanned.len(),
                "Rph={rph} θ2ML={ml}: {got:#?} vs {scanned:?}"
            );
            for (e, o) in got.iter().zip(&scanned) {
                assert_eq!(o.state, OState::Limit);
                assert!((e.y - o.y).abs() < 1e-8 * o.y && (e.theta1 - o.theta1).abs() < 1e-9);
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
        let g = stablegrasp::general::GeneralDesign::from_paper(&f);
        for c in &p.crossings {
            let near = p
                .samples
                .iter()
                .min_by(|a, b| (a.y - c.y).abs().total_cmp(&(b.y - c.y).abs()))
                .unwrap();
            // The two samples the crossing lies between.
            let bracket: Vec<_> = p
                .samples
                .windows(2)
                .filter(|w| (w[0].y - c.y) * (w[1].y - c.y) <= 0.0)
                .flatten()
                .collect();
            let corner = stablegrasp::analyses::pullout::PathState::Corner;
            if near.state != corner && bracket.iter().any(|s| s.state == corner) {
                continue; // the crossing lies at the switch from the profile to the corner
            }
            if near.state == corner {
                // At the end corner the force follows from the geometry: the contact pushes the
                // object along O - corner, so F = ∂V/∂Y has the sign of (corner height - Y),
                // and a crossing of F is one of that height difference (GENERAL.md).
                use stablegrasp::analyses::pullout::PathState;
                let k = p.samples.iter().position(|s| std::ptr::eq(s, near)).unwrap();
                let other = if (p.samples[k].y - c.y) * (if reverse { -1.0 } else { 1.0 }) > 0.0 { k.saturating_sub(1) } else { (k + 1).min(p.samples.len() - 1) };
                let pair = [&p.samples[k], &p.samples[other]];
                if pair.iter().any(|s| s.state != PathState::Corner) {
                    continue; // the crossing lies at the switch from the profile to the corner
                }
                // Against the limit the contact force follows from the proximal balance instead;
                // those corner equilibria are checked against the general model on the paper's
                // designs (tests/pullout.rs).
                let at_limit = |s: &&stablegrasp::analyses::pullout::Sample| {
                    f.limit().is_some_and(|ml| (s.theta2.unwrap() - ml).abs() < 1e-9)
                };
                if pair.iter().any(at_limit) {
                    continue;
                }
                let lift = |s: &stablegrasp::analyses::pullout::Sample| {
                    let theta = [s.theta1.unwrap(), s.theta2.unwrap()];
                    let (joints, phis) = stablegrasp::general::model::chain(&g, &theta);
                    stablegrasp::general::model::corner_point(&g.phalanges[1], &joints[1], &phis[1])[1] - s.y
                };
                // The contact force is proportional to the distal joint's closing torque
                // Fa r2 + K (θ2 - θ20) (Eqs. 9-11, 16): F = press · lift up to a positive factor.
                let press = |s: &stablegrasp::analyses::pullout::Sample| {
                    f.fa() * f.r2() + f.k() * (s.theta2.unwrap() - f.theta2_0())
                };
                let (la, lb) = (lift(pair[0]) * press(pair[0]), lift(pair[1]) * press(pair[1]));
                prop_assert!(la * lb <= 0.0 || la.abs().min(lb.abs()) < 1e-6,
                    "corner crossing {c:?}: press x height above Y {la}, {lb}");
                continue;
            }
            let hit = eqs.iter().any(|e| (e.y - c.y).abs() <= 0.5 && e.stable() == c.stable);
            prop_assert!(hit, "crossing {c:?} is no equilibrium of {eqs:#?}");
        }
    }
}
