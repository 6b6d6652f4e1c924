//! Design-space boundaries (Figs. 11, 12) against independent formulas on the equilibrium
//! curve, the paper's qualitative findings, and the equilibrium solver at the ends.

use stablegrasp::analyses::limits::{
    EndReason, LimitsOptions, default_scan, intervals, try_limits,
};
use stablegrasp::finger::equilibrium::curve_point;
use stablegrasp::finger::geometry::tip_angle;
use stablegrasp::numerics::range::GridRange;
use stablegrasp::{Design, Param, Value, find_equilibria};

fn design(sets: &[String]) -> Design {
    Design::from_sources(None, sets).unwrap()
}

/// Bisection to machine precision of a sign change of g on [a, b].
fn bisect(g: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let ga = g(a);
    assert!(ga * g(b) < 0.0, "no sign change on [{a}, {b}]");
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if (g(m) > 0.0) == (ga > 0.0) {
            a = m
        } else {
            b = m
        }
    }
    0.5 * (a + b)
}

/// On the equilibrium curve θ2ML = θ2(Ψ): the tip is at Ψ_tip, and Eq. 13 is an equality where
/// F2 (Rph + d) sin Ψ = r2 Fa + K (θ2 - θ20) with F2 = Fa r1 / ((Rph + d) sin Ψ + L1 sin θ1).
fn reference_ends(f: &Design, rph: f64) -> (f64, f64) {
    let psi_tip = tip_angle(f).unwrap();
    let upper = curve_point(f, rph, psi_tip).unwrap().theta2;
    let margin = |psi: f64| {
        let p = curve_point(f, rph, psi).unwrap();
        let f2 = f.fa() * f.r1() / (p.arm + f.l1() * p.theta1.sin());
        f2 * p.arm - f.distal_torque(p.theta2)
    };
    let psi_low = bisect(margin, 1e-6, psi_tip);
    (curve_point(f, rph, psi_low).unwrap().theta2, upper)
}

#[test]
fn fig11_ends_at_rph_140_are_eq13_equality_and_the_tip() {
    for robj in [20.0, 40.0, 55.0] {
        let f = design(&[format!("Robj={robj}"), "Rph=140".into(), "r1=15.5".into()]);
        let iv = intervals(
            &f,
            Param::Theta2Ml,
            &default_scan(Param::Theta2Ml, &f),
            1e-6,
        );
        assert_eq!(iv.len(), 1, "Robj={robj}: {iv:?}");
        let (lower, upper) = reference_ends(&f, 140.0);
        assert_eq!(iv[0].lower_reason, EndReason::LeavesLimit);
        assert_eq!(iv[0].upper_reason, EndReason::BeyondTip);
        assert!(
            (iv[0].lower - lower).abs() <= 1e-6,
            "{} vs {lower}",
            iv[0].lower
        );
        assert!(
            (iv[0].upper - upper).abs() <= 1e-6,
            "{} vs {upper}",
            iv[0].upper
        );
        // The equilibria command agrees at the ends: just inside a valid stable grasp, just
        // outside the grasp fails for the stated reason.
        let at = |ml: f64| find_equilibria(&f.with(Param::Theta2Ml, Value::Number(ml)).unwrap());
        let grasp = |ml: f64| at(ml).into_iter().any(|e| e.is_stable_grasp());
        assert!(grasp(iv[0].lower + 2e-6) && grasp(iv[0].upper - 2e-6));
        assert!(!grasp(iv[0].lower - 2e-6) && !grasp(iv[0].upper + 2e-6));
        let fails = |ml: f64, v: stablegrasp::Violation| {
            at(ml)
                .iter()
                .any(|e| e.stable() && e.violations.contains(&v))
        };
        assert!(fails(
            iv[0].lower - 2e-6,
            stablegrasp::Violation::LeavesLimit
        ));
        assert!(fails(iv[0].upper + 2e-6, stablegrasp::Violation::BeyondTip));
        // At the lower end the contact sits where Eq. 13 is an equality: the limit margin vanishes.
        let e = at(iv[0].lower + 1e-9)
            .into_iter()
            .find(|e| e.is_stable_grasp())
            .unwrap();
        // (within the end's 1e-6 rad: the margin changes by about 65 N·mm per rad there)
        assert!(e.limit_margin.unwrap().abs() < 1e-3, "{:?}", e.limit_margin);
        let e = at(iv[0].upper - 1e-9)
            .into_iter()
            .find(|e| e.is_stable_grasp())
            .unwrap();
        assert!(
            (e.contact.along - f.l2()).abs() < 1e-4,
            "{}",
            e.contact.along
        );
    }
}

fn fig11_rows(r1: f64, n: usize) -> Vec<stablegrasp::analyses::limits::Row> {
    let f = design(&[format!("r1={r1}")]);
    let opts = LimitsOptions {
        param: Param::Theta2Ml,
        scan: default_scan(Param::Theta2Ml, &f),
        over: Param::Rph,
        over_range: GridRange {
            from: 120.0,
            to: 250.0,
            points: n,
        },
        objects: vec![20.0, 40.0, 55.0],
        tolerance: 1e-6,
    };
    try_limits(&f, &opts, &|| {}).unwrap()
}

#[test]
fn fig11_curves_order_as_the_paper_says() {
    let a = fig11_rows(15.5, 8);
    let b = fig11_rows(10.0, 8);
    let lower = |rows: &[stablegrasp::analyses::limits::Row], robj: f64, i: usize| {
        rows.iter()
            .filter(|r| r.robj == robj)
            .nth(i)
            .unwrap()
            .intervals[0]
            .lower
    };
    let upper = |rows: &[stablegrasp::analyses::limits::Row], robj: f64, i: usize| {
        rows.iter()
            .filter(|r| r.robj == robj)
            .nth(i)
            .unwrap()
            .intervals[0]
            .upper
    };
    for i in 0..8 {
        // Lower limits shift down for larger objects ...
        assert!(lower(&a, 20.0, i) > lower(&a, 40.0, i) && lower(&a, 40.0, i) > lower(&a, 55.0, i));
        for robj in [20.0, 40.0, 55.0] {
            // ... and up for a larger r2/r1; the upper limits do not move with r2/r1.
            assert!(lower(&b, robj, i) > lower(&a, robj, i));
            assert!((upper(&b, robj, i) - upper(&a, robj, i)).abs() <= 2e-6);
        }
    }
}

#[test]
fn fig12_lower_end_is_neutral_upper_end_is_the_tip() {
    for robj in [20.0, 40.0, 55.0] {
        let f = design(&[
            format!("Robj={robj}"),
            "Rph=140".into(),
            "theta2_ml=none".into(),
            "K=120".into(),
        ]);
        let iv = intervals(&f, Param::Theta20, &default_scan(Param::Theta20, &f), 1e-6);
        assert_eq!(iv.len(), 1, "{iv:?}");
        assert_eq!(iv[0].lower_reason, EndReason::NeutralStability);
        assert_eq!(iv[0].upper_reason, EndReason::BeyondTip);
        // Just above the lower end the stable and unstable equilibria are about to merge: the
        // grasp's stiffness vanishes and its unstable partner is close.
        let eqs = find_equilibria(
            &f.with(Param::Theta20, Value::Number(iv[0].lower + 1e-7))
                .unwrap(),
        );
        let g = eqs.iter().find(|e| e.is_stable_grasp()).unwrap();
        let partner = eqs
            .iter()
            .filter(|e| !e.stable())
            .map(|e| (e.y - g.y).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(partner < 0.5, "partner {partner} mm away");
        let far = find_equilibria(
            &f.with(Param::Theta20, Value::Number(iv[0].lower + 0.05))
                .unwrap(),
        );
        let g_far = far.iter().find(|e| e.is_stable_grasp()).unwrap();
        assert!(
            g.hessian.stiffness < 0.2 * g_far.hessian.stiffness,
            "{} vs {}",
            g.hessian.stiffness,
            g_far.hessian.stiffness
        );
        // At the upper end the contact reaches the tip.
        let eqs = find_equilibria(
            &f.with(Param::Theta20, Value::Number(iv[0].upper - 1e-9))
                .unwrap(),
        );
        let g = eqs.iter().find(|e| e.is_stable_grasp()).unwrap();
        assert!(
            (g.contact.along - f.l2()).abs() < 1e-3,
            "{}",
            g.contact.along
        );
    }
}

#[test]
fn a_minimum_stiffness_is_needed() {
    // Fig. 12: below some K no θ20 gives a stable grasp of the 20 mm object.
    let f = design(&["Rph=140".into(), "theta2_ml=none".into()]);
    let at_k = |k: f64| {
        intervals(
            &f.with(Param::K, Value::Number(k)).unwrap(),
            Param::Theta20,
            &default_scan(Param::Theta20, &f),
            1e-6,
        )
    };
    assert!(at_k(20.0).is_empty());
    assert!(!at_k(120.0).is_empty());
}

#[test]
fn partly_invalid_sweeps_go_on() {
    // Rph from 10 to 100 mm: below Robj = 20 the design is invalid; those rows have no interval.
    let f = Design::default();
    let opts = LimitsOptions {
        param: Param::Theta2Ml,
        scan: default_scan(Param::Theta2Ml, &f),
        over: Param::Rph,
        over_range: GridRange {
            from: 10.0,
            to: 100.0,
            points: 10,
        },
        objects: vec![20.0],
        tolerance: 1e-6,
    };
    let rows = try_limits(&f, &opts, &|| {}).unwrap();
    assert_eq!(rows.len(), 10);
    assert!(rows[0].intervals.is_empty() && rows[1].intervals.is_empty());
    assert!(!rows[9].intervals.is_empty());
    let same = LimitsOptions {
        over: Param::Theta2Ml,
        ..opts.clone()
    };
    assert!(try_limits(&f, &same, &|| {}).is_err());
    let robj = LimitsOptions {
        param: Param::Robj,
        ..opts
    };
    assert!(try_limits(&f, &robj, &|| {}).is_err());
}
