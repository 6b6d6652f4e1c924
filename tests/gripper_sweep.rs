//! The Section II.A sweep: the paper's claim computed (not assumed), feasibility against the
//! paper's conditions written out independently, the class against an independent reading of the
//! Hessian, and results independent of the thread count.

use nalgebra::Matrix2;
use stablegrasp::gripper::energy::{free_free_hessian, symmetric_free_hessian};
use stablegrasp::gripper::sweep::{
    Class, Infeasible, Range, SweepParam, SweepSpec, classify, reference_design, run_sweep,
    symmetric_equilibrium,
};

#[test]
fn paper_grid_reproduces_the_claim() {
    let r = run_sweep(&SweepSpec::paper(8, 9, 7));
    let c = r.counts;
    assert_eq!(r.designs.len(), 504);
    assert_eq!(c.infeasible + c.feasible(), 504);
    assert!(c.feasible() > 100, "{c:?}");
    // "For all combinations of these values, one or even two eigenvalues of the Hessian matrix
    // were negative."
    assert_eq!(c.negative[0], 0, "a stable design: {c:?}");
    assert_eq!(c.negative[3] + c.negative[4], 0, "{c:?}");
    assert!(c.negative[1] > 0 && c.negative[2] > 0, "{c:?}");
    assert!(c.paper_claim_holds());
}

/// Eqs. 3-5 and their conditions, written out here: θ1 from L0 - Robj = L1 cos θ1, p2 from
/// Eq. 5, feasible when 0 < p2 <= L2 = 160 - L1 and the object clears the palm.
fn feasible_by_hand(l0: f64, l1: f64, ratio: f64) -> Result<(f64, f64), &'static str> {
    let c = (l0 - 20.0) / l1;
    if c.abs() >= 1.0 {
        return Err("unreachable");
    }
    let s = (1.0 - c * c).sqrt();
    let p2 = ratio / (1.0 - ratio) * l1 * s;
    if p2 <= 0.0 {
        return Err("no_balance");
    }
    if p2 > 160.0 - l1 {
        return Err("beyond_tip");
    }
    if l1 * s + p2 <= 20.0 {
        return Err("object_in_palm");
    }
    Ok((c.acos(), l1 * s + p2))
}

#[test]
fn feasibility_follows_eqs_3_to_5() {
    let r = run_sweep(&SweepSpec::paper(15, 17, 13));
    for d in &r.designs {
        match (feasible_by_hand(d.l0, d.l1, d.ratio), d.class) {
            (Ok((t1, y)), Class::Negative(_)) => {
                let e = d.equilibrium.unwrap();
                assert!(
                    (e.theta1 - t1).abs() < 1e-12 && (e.y - y).abs() < 1e-10,
                    "{d:?}"
                );
            }
            (Err(why), Class::Infeasible(reason)) => assert_eq!(reason.name(), why, "{d:?}"),
            (hand, class) => panic!("{d:?}: by hand {hand:?}, sweep {class:?}"),
        }
    }
}

/// For two identical fingers at X = 0, V(θL, θR, X, Y) = v(θL, X, Y) + v(θR, -X, Y), so the 4×4
/// Hessian splits into a symmetric block (θL = θR, Y) and an antisymmetric one (θL = -θR, X),
/// [[a, √2 b_y], [√2 b_y, 2 c_yy]] and [[a, √2 b_x], [√2 b_x, 2 c_xx]] (a, b, c one finger's
/// second derivatives; 2 c is the 4×4 matrix's diagonal entry), whose 2×2 determinants and
/// traces give the signs of the eigenvalues without an eigen-solver. The sweep's class must be
/// the count of negative ones, and every feasible design must be an equilibrium (zero gradient).
#[test]
fn class_agrees_with_the_symmetric_block_decomposition() {
    let r = run_sweep(&SweepSpec::paper(8, 9, 7));
    let mut checked = 0;
    for d in &r.designs {
        let Class::Negative(n) = d.class else {
            continue;
        };
        let e = d.equilibrium.unwrap();
        let f = reference_design(d.l0, d.l1, d.ratio).unwrap();
        let (grad, h) = free_free_hessian(&f, &f, [e.theta1, e.theta1, 0.0, e.y]).unwrap();
        // The sweep's mirror shortcut (one finger evaluated) is the same matrix.
        let fast = symmetric_free_hessian(&f, e.theta1, e.y).unwrap();
        assert!((fast - h).norm() <= 1e-13 * h.norm(), "{fast} vs {h}");
        assert!(
            grad[0].abs() < 1e-9 * 1000.0 && grad[1].abs() < 1e-9 * 1000.0,
            "{grad}"
        );
        assert!(
            grad[2].abs() < 1e-9 * 10.0 && grad[3].abs() < 1e-9 * 10.0,
            "{grad}"
        );
        // Mirror structure of the assembled matrix.
        assert!((h[(0, 0)] - h[(1, 1)]).abs() <= 1e-12 * h[(0, 0)].abs());
        assert!((h[(0, 2)] + h[(1, 2)]).abs() <= 1e-12 * h[(0, 2)].abs().max(1e-9));
        assert!(h[(0, 1)].abs() <= 1e-12 && h[(2, 3)].abs() <= 1e-9);
        let r2 = std::f64::consts::SQRT_2;
        let blocks = [
            Matrix2::new(h[(0, 0)], r2 * h[(0, 3)], r2 * h[(0, 3)], h[(3, 3)]),
            Matrix2::new(h[(0, 0)], r2 * h[(0, 2)], r2 * h[(0, 2)], h[(2, 2)]),
        ];
        let mut negative = 0;
        for b in blocks {
            // In units of the finger length for Y, X (as the sweep's scale-free rule).
            let l = 160.0;
            let b = Matrix2::new(b[(0, 0)], b[(0, 1)] * l, b[(1, 0)] * l, b[(1, 1)] * l * l);
            let (det, tr) = (b.determinant(), b.trace());
            let size = b.norm();
            if det < -1e-9 * size * size {
                negative += 1; // one negative, one positive
            } else if det > 1e-9 * size * size && tr < 0.0 {
                negative += 2;
            }
        }
        assert_eq!(usize::from(n), negative, "{d:?}");
        // The neutral designs: L0 = Robj puts the proximal phalanges upright, and the
        // antisymmetric (X) block is then singular.
        let upright = (d.l0 - 20.0).abs() < 1e-12;
        assert_eq!(d.zero_eigenvalues > 0, upright, "{d:?}");
        checked += 1;
    }
    assert_eq!(checked, r.counts.feasible());
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let spec = SweepSpec::paper(8, 9, 7);
    let run = |n: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| run_sweep(&spec))
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.counts, two.counts);
    assert_eq!(one.counts.feasible(), two.counts.feasible());
    // Deliberately exact: every design is computed on its own, in the same way.
    assert_eq!(one.designs, two.designs);
    let bigger = SweepSpec::paper(30, 31, 29);
    let a = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| run_sweep(&bigger));
    let b = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap()
        .install(|| run_sweep(&bigger));
    assert_eq!(a.counts.feasible(), b.counts.feasible());
    assert_eq!(a.designs, b.designs);
}

#[test]
fn classify_one_design_like_the_sweep() {
    let r = run_sweep(&SweepSpec::paper(8, 9, 7));
    for d in r.designs.iter().step_by(17) {
        assert_eq!(classify(d.l0, d.l1, d.ratio), *d);
    }
    // The reference gripper used by the classification: Fa r1 = 1000 N·mm, d = 0, straight.
    let f = reference_design(30.0, 70.0, 0.5).unwrap();
    assert!((f.fa() * f.r1() - 1000.0).abs() < 1e-12);
    assert_eq!(f.d(), 0.0);
    assert!((f.l2() - 90.0).abs() < 1e-12);
    assert!((f.r2() / f.r1() - 0.5).abs() < 1e-15);
    let (e, why) = symmetric_equilibrium(30.0, 70.0, 0.5);
    assert!(why.is_none());
    let t1 = (10.0_f64 / 70.0).acos();
    assert!((e.unwrap().p2 - 70.0 * t1.sin()).abs() < 1e-12); // Eq. 5 with r2/r1 = 1/2
}

#[test]
fn a_range_without_feasible_designs_is_reported_not_an_error() {
    let spec = SweepSpec::try_from_ranges(&[Range::parse("L0=150:160:3").unwrap()]).unwrap();
    let r = run_sweep(&spec);
    assert_eq!(r.counts.infeasible, r.designs.len());
    assert_eq!(r.counts.feasible(), 0);
    assert!(!r.counts.paper_claim_holds());
    assert!(
        r.designs
            .iter()
            .all(|d| d.class == Class::Infeasible(Infeasible::Unreachable))
    );
    // Pulley ratios of 1 and above: Eq. 5 has no positive contact position.
    let spec = SweepSpec::try_from_ranges(&[Range::parse("ratio=1:2:3").unwrap()]).unwrap();
    let r = run_sweep(&spec);
    assert_eq!(r.counts.feasible(), 0);
    assert!(r.counts.reasons[1] > 0, "{:?}", r.counts);
}

#[test]
fn ranges_parse_and_reject_bad_input() {
    let r = Range::parse("L0=10:80:8").unwrap();
    assert_eq!((r.param, r.lo, r.hi, r.n), (SweepParam::L0, 10.0, 80.0, 8));
    assert_eq!(r.values().len(), 8);
    assert_eq!(r.value(7), 80.0);
    assert!((r.value(1) - 20.0).abs() < 1e-12);
    let r = Range::parse("ratio=0.2:0.8:7").unwrap();
    assert_eq!(r.param, SweepParam::Ratio);
    for (bad, fragment) in [
        ("L0=10:80:1", "at least 2"),
        ("L0=10:80:0", "at least 2"),
        ("L0=80:10:5", "smaller than"),
        ("L0=10:10:5", "smaller than"),
        ("L3=10:80:5", "unknown parameter `L3`"),
        ("L0=ten:80:5", "`ten` is not a finite number"),
        ("L0=10:inf:5", "not a finite number"),
        ("L0=10:NaN:5", "not a finite number"),
        ("L0=10:80:5.5", "not a whole number"),
        ("L0=10:80", "a:b:N"),
        ("L0", "NAME=a:b:N"),
        ("L1=40:170:5", "L2 = 160 - L1"),
        ("L0=-5:10:3", "positive"),
        ("ratio=0:0.5:3", "positive"),
    ] {
        let err = Range::parse(bad).unwrap_err().to_string();
        assert!(err.contains(fragment) && err.contains(bad), "{bad}: {err}");
    }
    let twice = [
        Range::parse("L0=10:20:2").unwrap(),
        Range::parse("L0=30:40:2").unwrap(),
    ];
    assert!(
        SweepSpec::try_from_ranges(&twice)
            .unwrap_err()
            .to_string()
            .contains("twice")
    );
    let huge = [
        Range::parse("L0=10:80:1000").unwrap(),
        Range::parse("L1=40:120:1000").unwrap(),
    ];
    assert!(SweepSpec::try_from_ranges(&huge).is_err());
}

/// What the classes mean: with straight phalanges ∂²V/∂Y² = 0 at the symmetric equilibrium (the
/// object slides along the vertical distal phalanges), so every feasible design is unstable in
/// y; the second negative eigenvalue is the sideways mode, present exactly when the proximal
/// phalanges lean outward (L0 > Robj, θ1 < π/2), and neutral when they are upright (L0 = Robj).
#[test]
fn the_second_negative_eigenvalue_is_sideways_and_follows_l0_against_robj() {
    let r = run_sweep(&SweepSpec::paper(36, 17, 13));
    let mut seen = [0usize; 3];
    for d in &r.designs {
        let Class::Negative(n) = d.class else {
            continue;
        };
        let e = d.equilibrium.unwrap();
        let f = reference_design(d.l0, d.l1, d.ratio).unwrap();
        let (_, h) = free_free_hessian(&f, &f, [e.theta1, e.theta1, 0.0, e.y]).unwrap();
        assert!(
            h[(3, 3)].abs() <= 1e-12 * h.norm(),
            "∂²V/∂Y² = {}",
            h[(3, 3)]
        );
        let expected = if d.l0 > 20.0 + 1e-9 { 2 } else { 1 };
        assert_eq!(n, expected, "{d:?}");
        seen[usize::from(n)] += 1;
        if (d.l0 - 20.0).abs() < 1e-9 {
            seen[0] += 1;
            assert_eq!(d.zero_eigenvalues, 1);
        }
    }
    assert!(seen.iter().all(|&k| k > 0), "{seen:?}");
}
