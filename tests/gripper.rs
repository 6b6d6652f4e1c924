//! The two-finger gripper against independent sources: the single-finger model on the line of
//! symmetry, a dense scan of the object's plane built from the energy alone, finite differences of
//! the energy, closed forms, and the paper's Section IV.B claim.

use std::f64::consts::PI;

use nalgebra::DVector;
use num_dual::{Dual64, first_derivative};
use proptest::prelude::*;
use stablegrasp::finger::energy::{free_energy, limit_energy};
use stablegrasp::finger::equilibrium::Facing;
use stablegrasp::finger::geometry::{
    contact_point, contact_residual, theta1_at_limit, theta2_from_contact,
};
use stablegrasp::gripper::energy::{
    FingerMode, Modes, gripper_derivatives, gripper_derivatives_joint, gripper_energy,
};
use stablegrasp::gripper::{Gripper, GripperEquilibrium, Side, find_gripper_equilibria};
use stablegrasp::{Design, State, Violation, find_equilibria};

fn design(sets: &[&str]) -> Design {
    Design::from_sources(None, sets).expect("valid design")
}

fn gripper(both: &[&str], left: &[&str], right: &[&str]) -> Gripper {
    Gripper::from_sources(None, both, left, right).expect("valid gripper")
}

/// The generalized coordinates of an equilibrium.
fn coordinates(e: &GripperEquilibrium) -> Vec<f64> {
    let mut q = Vec::new();
    for f in [&e.left, &e.right] {
        if f.state == State::Free {
            q.push(f.theta1);
        }
    }
    q.extend([e.x, e.y]);
    q
}

/// Every reported equilibrium is one: both contacts hold, θ2 and θ1 are the closed forms' at the
/// object's position, the exact gradient vanishes, the two Hessians (per finger, whole) agree.
fn check_equilibrium(g: &Gripper, e: &GripperEquilibrium) {
    for side in Side::BOTH {
        let f = g.finger(side);
        let at = e.finger(side);
        let x = side.sign() * e.x;
        let r = contact_residual(f, at.theta1, at.theta2, x, e.y);
        assert!(
            r.abs() < 1e-8 * (1.0 + e.y),
            "{side}: contact residual {r}: {e:#?}"
        );
        match at.state {
            State::Free => {
                let t2 = theta2_from_contact(f, at.theta1, x, e.y).expect("contact");
                assert!(
                    (t2 - at.theta2).abs() < 1e-9,
                    "{side}: θ2 {t2} vs {}",
                    at.theta2
                );
            }
            State::Limit => {
                let ml = f.limit().unwrap();
                assert!((at.theta2 - ml).abs() < 1e-15);
                let near = theta1_at_limit(f, ml, x, e.y)
                    .into_iter()
                    .flatten()
                    .map(|t| (t - at.theta1).abs())
                    .fold(f64::INFINITY, f64::min);
                assert!(near < 1e-9, "{side}: limit θ1 off by {near}");
            }
        }
        let cp = contact_point(f, at.theta1, at.theta2, x, e.y);
        assert!((cp.along - at.contact.along).abs() < 1e-7 * (1.0 + cp.along));
    }
    let q = coordinates(e);
    let joint = gripper_derivatives_joint(g, &e.modes, &q).expect("energy");
    let m = g.moment(Side::Left).max(g.moment(Side::Right));
    let l = g.left().l1().min(g.right().l1());
    let n = q.len();
    for i in 0..n {
        let size = if i + 2 >= n { m / l } else { m };
        // Beyond 1e-9 of the terms' size, the gradient is as small as the solver's precision in
        // the coordinates allows, times the Hessian's row: the pairing search stops at 1e-15 in
        // its curve parameter, about 1e-14 (1 + |q|) in the coordinates (seen: a right finger
        // touching 0.03 mm from its distal joint, Rph 60, a Hessian row of 1.7e8 and a gradient
        // of 2e-6, 12 ulps of θ1).
        let ulps: f64 = (0..n)
            .map(|j| joint.hessian[(i, j)].abs() * 1e-14 * (1.0 + q[j].abs()))
            .sum::<f64>();
        // A contact at the distal joint loses the closed form's digits: such an equilibrium is
        // `undetermined` (no verdict), and its gradient is only as small as that allows.
        let undetermined = e.violations().contains(&Violation::Undetermined);
        let tol = if undetermined { 1e-6 } else { 1e-9 };
        assert!(
            joint.gradient[i].abs() <= tol * size + ulps,
            "∂V/∂{} = {} at {e:#?}",
            e.coordinates()[i],
            joint.gradient[i]
        );
    }
    let diff = (&joint.hessian - &e.derivatives.hessian).norm();
    assert!(
        diff <= 1e-11 * joint.hessian.norm(),
        "Hessians differ by {diff}"
    );
    let asym = (&e.derivatives.hessian - e.derivatives.hessian.transpose()).norm();
    assert!(
        asym <= 1e-13 * joint.hessian.norm(),
        "Hessian not symmetric: {asym}"
    );
}

/// The single-finger equilibria in the gripper's domain: each finger pushes the object toward
/// the other (the family facing away, always tensile, is not a gripper equilibrium).
fn pinching(eqs: Vec<stablegrasp::Equilibrium>) -> Vec<stablegrasp::Equilibrium> {
    eqs.into_iter()
        .filter(|e| e.facing == Facing::Pinch)
        .collect()
}

#[test]
fn symmetric_equilibria_reproduce_the_single_finger_model() {
    let mut compared = 0;
    for rph in ["80", "90", "140", "200", "inf"] {
        for robj in ["20", "40", "55"] {
            for extra in [
                vec!["theta2_ml=0.7853981633974483"],
                vec!["theta2_ml=0.78", "r1=10"],
                vec!["theta2_ml=none"],
                vec!["theta2_ml=none", "K=70", "theta2_0=0.4"],
            ] {
                let mut sets = vec![format!("Rph={rph}"), format!("Robj={robj}")];
                sets.extend(extra.iter().map(|s| s.to_string()));
                let f = Design::from_sources(None, &sets).unwrap();
                let single = pinching(find_equilibria(&f));
                let g = Gripper::symmetric(f);
                let eqs = find_gripper_equilibria(&g);
                let on_axis: Vec<&GripperEquilibrium> =
                    eqs.iter().filter(|e| e.x.abs() < 1e-9).collect();
                assert_eq!(
                    on_axis.len(),
                    single.len(),
                    "{sets:?}: {single:#?} vs {on_axis:#?}"
                );
                for (s, e) in single.iter().zip(&on_axis) {
                    assert!((s.y - e.y).abs() < 1e-9, "{sets:?}: Y {} vs {}", s.y, e.y);
                    for at in [&e.left, &e.right] {
                        assert_eq!(at.state, s.state);
                        assert!((at.theta1 - s.theta1).abs() < 1e-9);
                        assert!((at.theta2 - s.theta2).abs() < 1e-9);
                        assert_eq!(at.violations, s.violations, "{sets:?}");
                    }
                    compared += 1;
                }
                for e in &eqs {
                    check_equilibrium(&g, e);
                }
                // Identical fingers: the asymmetric equilibria come in mirror pairs.
                for e in eqs.iter().filter(|e| e.x.abs() >= 1e-9) {
                    let twin = eqs.iter().any(|t| {
                        (t.x + e.x).abs() < 1e-7
                            && (t.y - e.y).abs() < 1e-7
                            && t.left.state == e.right.state
                    });
                    assert!(twin, "{sets:?}: no mirror image of {e:#?}");
                }
            }
        }
    }
    assert!(compared > 60, "only {compared} equilibria compared");
}

/// A random finger (Table I's ranges widened), as --set arguments without Robj.
fn any_finger() -> impl Strategy<Value = Vec<String>> {
    (
        (10.0..80.0f64, 40.0..120.0f64, 30.0..150.0f64),
        (6.0..20.0f64, 2.0..8.0f64, 0.0..15.0f64),
        prop_oneof![3 => (60.0..400.0f64).prop_map(Some), 1 => Just(None)],
        prop_oneof![1 => Just(None), 2 => (-0.5..1.3f64).prop_map(Some)],
        prop_oneof![2 => Just(0.0), 1 => 0.0..200.0f64],
        (-1.0..1.0f64, 5.0..30.0f64),
    )
        .prop_map(|((l0, l1, l2), (r1, r2, d), rph, ml, k, (t20, fa))| {
            vec![
                format!("L0={l0}"),
                format!("L1={l1}"),
                format!("L2={l2}"),
                format!("r1={r1}"),
                format!("r2={r2}"),
                format!("d={d}"),
                format!(
                    "Rph={}",
                    rph.map_or("inf".to_string(), |r: f64| r.to_string())
                ),
                format!(
                    "theta2_ml={}",
                    ml.map_or("none".to_string(), |m: f64| m.to_string())
                ),
                format!("K={k}"),
                format!("theta2_0={t20}"),
                format!("Fa={fa}"),
            ]
        })
}

fn any_robj() -> impl Strategy<Value = String> {
    (5.0..55.0f64).prop_map(|r| format!("Robj={r}"))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn random_symmetric_grippers_agree_with_one_finger(mut sets in any_finger(), robj in any_robj()) {
        sets.push(robj);
        let Ok(f) = Design::from_sources(None, &sets) else { return Ok(()) };
        let single = pinching(find_equilibria(&f));
        let g = Gripper::symmetric(f);
        let eqs = find_gripper_equilibria(&g);
        let on_axis: Vec<&GripperEquilibrium> = eqs.iter().filter(|e| e.x.abs() < 1e-9).collect();
        // Every single-finger equilibrium is a symmetric gripper equilibrium, to 1e-9 in Y relative to
        // its size (a nearly balanced straight finger can put it 20 m out).
        for s in &single {
            let hit = on_axis.iter().any(|e| e.left.state == s.state && (e.y - s.y).abs() < 1e-9 * (1.0 + s.y.abs()));
            prop_assert!(hit, "{sets:?}: single-finger {s:#?} not among {on_axis:#?}");
        }
        prop_assert_eq!(on_axis.len(), single.len(), "{:?}", sets);
        for e in &eqs {
            check_equilibrium(&g, e);
        }
    }

    #[test]
    fn random_asymmetric_grippers_report_true_equilibria(
        mut left in any_finger(),
        mut right in any_finger(),
        robj in any_robj(),
    ) {
        left.push(robj.clone());
        right.push(robj);
        let (Ok(l), Ok(r)) = (Design::from_sources(None, &left), Design::from_sources(None, &right)) else {
            return Ok(());
        };
        let g = Gripper::try_new(l, r).unwrap();
        for e in &find_gripper_equilibria(&g) {
            check_equilibrium(&g, e);
            prop_assert!(e.y > g.robj());
            prop_assert_eq!(e.valid(), e.violations().is_empty());
        }
    }

    /// The exact Hessian against central differences of the exact gradient, and the gradient
    /// against central differences of V, at random configurations, each within the difference
    /// quotient's own error estimated by halving the step (near the edge of contact V curves
    /// sharply).
    #[test]
    fn hessian_matches_finite_differences(
        mut left in any_finger(),
        mut right in any_finger(),
        robj in any_robj(),
        modes in (0..4usize),
        (x, y, u, v) in (-15.0..15.0f64, 60.0..190.0f64, 0.0..1.0f64, 0.0..1.0f64),
    ) {
        left.push(robj.clone());
        right.push(robj);
        let (Ok(l), Ok(r)) = (Design::from_sources(None, &left), Design::from_sources(None, &right)) else {
            return Ok(());
        };
        let g = Gripper::try_new(l, r).unwrap();
        let pick = |side: Side, limit: bool, u: f64| -> Option<(FingerMode, Option<f64>)> {
            let f = g.finger(side);
            let xo = side.sign() * x;
            if limit {
                let ml = f.limit()?;
                let b = theta1_at_limit(f, ml, xo, y).iter().position(Option::is_some)?;
                Some((FingerMode::Limit { branch: b }, None))
            } else {
                let iv = stablegrasp::gripper::pullout::contact_intervals(f, xo, y);
                let (a, b) = *iv.first()?;
                Some((FingerMode::Free, Some(a + (0.1 + 0.8 * u) * (b - a))))
            }
        };
        let (Some((ml, tl)), Some((mr, tr))) = (pick(Side::Left, modes & 1 == 1, u), pick(Side::Right, modes & 2 == 2, v)) else {
            return Ok(());
        };
        let m = Modes { left: ml, right: mr };
        let mut q: Vec<f64> = [tl, tr].into_iter().flatten().collect();
        q.extend([x, y]);
        let Some(d) = gripper_derivatives(&g, &m, &q) else { return Ok(()) };
        let joint = gripper_derivatives_joint(&g, &m, &q).unwrap();
        prop_assert!((&d.hessian - &joint.hessian).norm() <= 1e-11 * d.hessian.norm().max(1e-300));
        prop_assert!((&d.gradient - &joint.gradient).norm() <= 1e-11 * d.gradient.norm().max(1e-300) + 1e-12);
        prop_assert!((d.hessian.clone() - d.hessian.transpose()).norm() <= 1e-13 * d.hessian.norm());
        let n = q.len();
        let energy = |q: &[f64]| -> Option<f64> {
            let mut k = 0;
            let mut take = |mode: FingerMode| (mode == FingerMode::Free).then(|| { k += 1; q[k - 1] });
            let a = take(ml);
            let b = take(mr);
            gripper_energy(&g, &m, a, b, q[n - 2], q[n - 1])
        };
        // Steps: 1e-6 rad for angles, 1e-6 L1 mm for lengths.
        let step = |i: usize, h: f64| if i + 2 >= n { h * g.left().l1() } else { h };
        let shifted = |i: usize, s: f64| { let mut p = q.clone(); p[i] += s; p };
        let size = d.hessian.norm();
        let scale = g.moment(Side::Left).max(g.moment(Side::Right));
        for i in 0..n {
            let fd_v = |h: f64| Some((energy(&shifted(i, step(i, h)))? - energy(&shifted(i, -step(i, h)))?) / (2.0 * step(i, h)));
            if let (Some(a), Some(b)) = (fd_v(2e-6), fd_v(1e-6)) {
                let tol = 4.0 * (a - b).abs() + 1e-7 * scale + 1e-9 * d.value.abs() / step(i, 1e-6);
                prop_assert!((d.gradient[i] - b).abs() <= tol, "∂V/∂q{i}: {} vs FD {b}", d.gradient[i]);
            }
            for j in 0..n {
                let fd_g = |h: f64| -> Option<f64> {
                    let p = gripper_derivatives(&g, &m, &shifted(j, step(j, h)))?;
                    let mm = gripper_derivatives(&g, &m, &shifted(j, -step(j, h)))?;
                    Some((p.gradient[i] - mm.gradient[i]) / (2.0 * step(j, h)))
                };
                if let (Some(a), Some(b)) = (fd_g(2e-6), fd_g(1e-6)) {
                    let term = if i + 2 >= n { scale / g.left().l1() } else { scale };
                    let tol = 4.0 * (a - b).abs() + 1e-7 * size + 100.0 * f64::EPSILON * term / step(j, 1e-6);
                    prop_assert!((d.hessian[(i, j)] - b).abs() <= tol, "H[{i}{j}] = {} vs FD {b}", d.hessian[(i, j)]);
                }
            }
        }
    }
}

/// The fingers' relaxed configurations at object position (x, y) (finger frame), found from the
/// energy alone: every root of ∂V/∂θ1 by a dense sign scan of its exact first derivative, and the
/// configurations against the limit with the contact ahead of the joint. Each comes with a label
/// that persists across the plane: free roots by whether they are minima or maxima of V in θ1.
fn scan_relaxations(f: &Design, x: f64, y: f64) -> Vec<(FingerMode, Option<f64>, usize)> {
    let mut out = Vec::new();
    let dv = |t: f64| -> Option<f64> {
        first_derivative(|t: Dual64| free_energy(f, t, x.into(), y.into()), t).map(|(_, g)| g)
    };
    let n = 480;
    let mut prev: Option<(f64, f64)> = None;
    for i in 0..=n {
        let t = PI * (i as f64 + 0.5) / (n as f64 + 1.0);
        let cur = dv(t).map(|g| (t, g));
        if let (Some((t0, g0)), Some((t1, g1))) = (prev, cur)
            && g0 * g1 < 0.0
        {
            let (mut a, mut b, ga) = (t0, t1, g0);
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                match dv(m) {
                    Some(gm) if gm * ga > 0.0 => a = m,
                    Some(_) => b = m,
                    None => break,
                }
            }
            // A minimum where ∂V/∂θ1 rises through zero.
            out.push((FingerMode::Free, Some(0.5 * (a + b)), usize::from(g0 < 0.0)));
        }
        prev = cur;
    }
    if let Some(ml) = f.limit() {
        for (b, t) in theta1_at_limit(f, ml, x, y).into_iter().enumerate() {
            let Some(t) = t else { continue };
            let cp = contact_point(f, t, ml, x, y);
            let ahead = cp.along > 0.0 && cp.psi.is_none_or(|p| p > 0.0 && p < PI);
            if t > 0.0 && t < PI && ahead && limit_energy(f, ml, b, x, y).is_some() {
                out.push((FingerMode::Limit { branch: b }, None, 2));
            }
        }
    }
    out
}

/// Dense scan of the object's plane: at every node of a grid, every combination of the fingers'
/// relaxed configurations and its force on the object (∂V/∂X, ∂V/∂Y); in every cell where both
/// components change sign with the same combination at all four corners, Newton on the whole
/// gradient of V from the cell's centre. Returns the equilibria found (states, X, Y).
fn dense_scan(
    g: &Gripper,
    xs: (f64, f64),
    ys: (f64, f64),
    h: f64,
) -> Vec<(State, State, f64, f64)> {
    // Nodes off the line of symmetry (where ∂V/∂X vanishes identically for identical fingers)
    // and off round numbers.
    let xs = (xs.0 + 0.1234 * h, xs.1);
    let ys = (ys.0 + 0.0567 * h, ys.1);
    let nx = ((xs.1 - xs.0) / h).round() as usize;
    let ny = ((ys.1 - ys.0) / h).round() as usize;
    type Node = Vec<((FingerMode, FingerMode, usize, usize), [f64; 2], Vec<f64>)>;
    let node = |i: usize, j: usize| -> Node {
        let (x, y) = (xs.0 + h * i as f64, ys.0 + h * j as f64);
        let l = scan_relaxations(g.left(), x, y);
        let r = scan_relaxations(g.right(), -x, y);
        let mut out = Vec::new();
        // Label: the kind (free maximum, free minimum, limit) and the rank among its kind.
        let rank = |v: &[(FingerMode, Option<f64>, usize)], k: usize| {
            10 * v[k].2
                + v[..k]
                    .iter()
                    .filter(|c| c.0 == v[k].0 && c.2 == v[k].2)
                    .count()
        };
        for (a, ca) in l.iter().enumerate() {
            for (b, cb) in r.iter().enumerate() {
                let modes = Modes {
                    left: ca.0,
                    right: cb.0,
                };
                let mut q: Vec<f64> = [ca.1, cb.1].into_iter().flatten().collect();
                q.extend([x, y]);
                if let Some(d) = gripper_derivatives(g, &modes, &q) {
                    let n = q.len();
                    let key = (ca.0, cb.0, rank(&l, a), rank(&r, b));
                    out.push((key, [d.gradient[n - 2], d.gradient[n - 1]], q));
                }
            }
        }
        out
    };
    use rayon::prelude::*;
    let grid: Vec<Vec<Node>> = (0..=nx)
        .into_par_iter()
        .map(|i| (0..=ny).map(|j| node(i, j)).collect())
        .collect();
    let mut found = Vec::new();
    for i in 0..nx {
        for j in 0..ny {
            for (key, _, q0) in &grid[i][j] {
                let corners: Option<Vec<[f64; 2]>> =
                    [(i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1)]
                        .iter()
                        .map(|&(a, b)| grid[a][b].iter().find(|c| c.0 == *key).map(|c| c.1))
                        .collect();
                let Some(c) = corners else { continue };
                let changes =
                    |k: usize| c.iter().any(|v| v[k] > 0.0) && c.iter().any(|v| v[k] < 0.0);
                if !(changes(0) && changes(1)) {
                    continue;
                }
                // Newton on ∇V = 0 in all coordinates, from the cell's centre.
                let modes = Modes {
                    left: key.0,
                    right: key.1,
                };
                let n = q0.len();
                let mut q = DVector::from_column_slice(q0);
                q[n - 2] += 0.5 * h;
                q[n - 1] += 0.5 * h;
                let mut ok = false;
                for _ in 0..40 {
                    let Some(d) = gripper_derivatives_joint(g, &modes, q.as_slice()) else {
                        break;
                    };
                    let Some(step) = d.hessian.clone().lu().solve(&d.gradient) else {
                        break;
                    };
                    q -= &step;
                    if step.norm() < 1e-11 {
                        ok = true;
                        break;
                    }
                }
                if ok
                    && (q[n - 2] - (xs.0 + h * (i as f64 + 0.5))).abs() < 2.0 * h
                    && (q[n - 1] - (ys.0 + h * (j as f64 + 0.5))).abs() < 2.0 * h
                {
                    found.push((key.0.state(), key.1.state(), q[n - 2], q[n - 1]));
                }
            }
        }
    }
    found
}

/// Compare the gripper's equilibria with a dense scan inside a window: every equilibrium the scan
/// finds is reported, and every reported one inside the window (away from its edges) is found.
fn compare_with_scan(
    g: &Gripper,
    xs: (f64, f64),
    ys: (f64, f64),
    h: f64,
) -> Vec<GripperEquilibrium> {
    let eqs = find_gripper_equilibria(g);
    let scan = dense_scan(g, xs, ys, h);
    for &(sl, sr, x, y) in &scan {
        // The scan also sees configurations the domain excludes (θ2 outside (-π, π) is
        // impossible here; the object in the palm is outside the window).
        let hit = eqs.iter().any(|e| {
            e.left.state == sl
                && e.right.state == sr
                && (e.x - x).abs() < 1e-6
                && (e.y - y).abs() < 1e-6
        });
        assert!(
            hit,
            "scan equilibrium ({sl:?}, {sr:?}) at ({x}, {y}) missed: {eqs:#?}"
        );
    }
    for e in &eqs {
        let inside = e.x > xs.0 + 1.0 && e.x < xs.1 - 1.0 && e.y > ys.0 + 1.0 && e.y < ys.1 - 1.0;
        if inside {
            let hit = scan
                .iter()
                .any(|&(_, _, x, y)| (e.x - x).abs() < 1e-6 && (e.y - y).abs() < 1e-6);
            assert!(
                hit,
                "reported equilibrium not found by the scan: {e:#?}\nscan: {scan:?}"
            );
        }
    }
    eqs
}

#[test]
fn asymmetric_curvatures_match_a_dense_scan() {
    // Left Rph = 140, right Rph = 90: no equilibrium on the line of symmetry.
    let g = gripper(&[], &[], &["Rph=90"]);
    let eqs = compare_with_scan(&g, (-15.0, 25.0), (105.0, 135.0), 0.25);
    assert!(eqs.iter().all(|e| e.x.abs() > 0.5), "{eqs:#?}");
    let grasp: Vec<_> = eqs.iter().filter(|e| e.is_stable_grasp()).collect();
    assert_eq!(grasp.len(), 1, "{eqs:#?}");
    assert!(grasp[0].x.abs() > 1.0 && grasp[0].left.state == State::Limit);
}

#[test]
fn unequal_actuation_tilts_the_line_of_action_and_matches_a_dense_scan() {
    // Left r1 = 12 mm against the right's 15.5 mm: the contact forces' line tilts.
    let g = gripper(&[], &["r1=12"], &[]);
    let eqs = compare_with_scan(&g, (-56.0, 30.0), (95.0, 140.0), 0.5);
    assert!(!eqs.is_empty());
    for e in &eqs {
        assert!(e.line_angle.abs() > 0.05, "{e:#?}");
        // The line of action passes through both contacts: sin η = (h_R - h_L) / (L0_L + L0_R)
        // with h = Fa r1 / F2 each finger's moment arm (Eqs. 3, 14).
        let (hl, hr) = (
            g.moment(Side::Left) / e.contact_force(),
            g.moment(Side::Right) / e.contact_force(),
        );
        let w = g.left().l0() + g.right().l0();
        assert!((e.line_angle.sin() - (hr - hl) / w).abs() < 1e-9);
    }
}

#[test]
fn symmetric_default_gripper_matches_a_dense_scan() {
    let g = Gripper::symmetric(Design::default());
    let eqs = compare_with_scan(&g, (-25.0, 25.0), (105.0, 145.0), 0.25);
    // Fig. 5's two, on the axis, and a mirror pair with one finger against its limit.
    assert_eq!(eqs.len(), 4, "{eqs:#?}");
    assert!(eqs.iter().filter(|e| e.x.abs() > 1.0).count() == 2);
}

/// Section IV.B: two fingers of Table I with curved phalanges and the limit at π/4, r2/r1 = 0.30:
/// wherever the single-finger model has a stable equilibrium against the limit, the gripper has it
/// too, on the line of symmetry, and it is stable in x. The stiffness in x is also checked by
/// central differences of the closed-form limit energy, independent of the AD Hessian.
#[test]
fn section_iv_b_limit_grasps_are_stable_in_x() {
    let mut grasps = 0;
    for rph in [80.0, 90.0, 140.0, 200.0] {
        for robj in [20.0, 40.0, 55.0] {
            let f = design(&[&format!("Rph={rph}"), &format!("Robj={robj}")]);
            let single: Vec<_> = find_equilibria(&f)
                .into_iter()
                .filter(|e| e.state == State::Limit && e.stable())
                .collect();
            assert_eq!(single.len(), 1, "Rph={rph} Robj={robj}");
            let s = &single[0];
            let g = Gripper::symmetric(f.clone());
            let eqs = find_gripper_equilibria(&g);
            let e = eqs
                .iter()
                .find(|e| {
                    e.left.state == State::Limit
                        && e.right.state == State::Limit
                        && e.x.abs() < 1e-9
                })
                .expect("the limit equilibrium on the axis");
            assert!((e.y - s.y).abs() < 1e-9);
            assert_eq!(e.valid(), s.valid());
            assert_eq!(e.hessian.eigenvalues.len(), 2);
            assert!(e.stable(), "Rph={rph} Robj={robj}: {e:#?}");
            // V(X) = Fa r1 (θ1(X, Y) + θ1(-X, Y)) + const against both limits.
            let ml = f.limit().unwrap();
            let Some(b) = (0..2).find(|&b| {
                theta1_at_limit(&f, ml, 0.0, s.y)[b].is_some_and(|t| (t - s.theta1).abs() < 1e-9)
            }) else {
                panic!("branch");
            };
            let v = |x: f64| {
                limit_energy(&f, ml, b, x, s.y).unwrap() + limit_energy(&f, ml, b, -x, s.y).unwrap()
            };
            let fd = |h: f64| (v(h) - 2.0 * v(0.0) + v(-h)) / (h * h);
            // Steps large enough that rounding (V ~ 10³ N·mm) stays far below the curvature.
            let (a, c) = (fd(0.2), fd(0.1));
            let kxx = e.derivatives.hessian[(0, 0)];
            assert!(
                (kxx - c).abs() <= 4.0 * (a - c).abs() + 1e-6 * kxx.abs(),
                "AD {kxx} vs FD {c}"
            );
            assert!(c > 0.0);
            if e.is_stable_grasp() {
                grasps += 1;
            }
        }
    }
    // Table III's pattern at θ2ML = π/4: the grasps of Rph = 80 and 90 for every object, of 140
    // for Robj = 20 and 40, of 200 for Robj = 20; the others lie beyond the tip.
    assert_eq!(grasps, 9);
}

#[test]
fn the_paper_ii_a_symmetric_equilibrium_is_found_by_the_general_solver() {
    use stablegrasp::gripper::sweep::{reference_design, symmetric_equilibrium};
    for (l0, l1, ratio) in [
        (30.0, 70.0, 0.4),
        (10.0, 40.0, 0.2),
        (60.0, 110.0, 0.3),
        (45.0, 90.0, 0.3),
    ] {
        let (e, why) = symmetric_equilibrium(l0, l1, ratio);
        let e = e.unwrap();
        assert!(why.is_none());
        let g = Gripper::symmetric(reference_design(l0, l1, ratio).unwrap());
        let eqs = find_gripper_equilibria(&g);
        let on_axis: Vec<_> = eqs.iter().filter(|q| q.x.abs() < 1e-9).collect();
        assert_eq!(on_axis.len(), 1, "{eqs:#?}");
        assert!((on_axis[0].y - e.y).abs() < 1e-9);
        assert!((on_axis[0].left.theta1 - e.theta1).abs() < 1e-12);
        assert!((on_axis[0].left.contact.along - e.p2).abs() < 1e-9);
        assert_eq!(on_axis[0].hessian.eigenvalues.len(), 4);
        assert!(!on_axis[0].stable());
        for q in &eqs {
            check_equilibrium(&g, q);
        }
    }
}

#[test]
fn different_objects_are_rejected() {
    let err = Gripper::from_sources(None, &[] as &[&str], &["Robj=30"], &[]).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("Robj") && msg.contains("30") && msg.contains("--left-set Robj=30"),
        "{msg}"
    );
    let err = Gripper::from_sources(None, &[] as &[&str], &["Rph"], &[]).unwrap_err();
    assert!(err.to_string().contains("--left-set"), "{err}");
    let err = Gripper::from_sources(None, &[] as &[&str], &[], &["Rph=-3"]).unwrap_err();
    assert!(err.to_string().contains("--right-set Rph=-3"), "{err}");
}

/// The pull-out curve: at every held sample the object and the free fingers are relaxed (zero
/// gradient in X and θ1), the force is ∂V/∂Y, its zero crossing with positive slope is the stable
/// grasp the equilibrium search finds, and it is the derivative of the relaxed energy along the
/// path (the envelope theorem), checked by differences of V between samples.
#[test]
fn pullout_relaxes_and_crosses_zero_at_the_grasp() {
    use stablegrasp::gripper::pullout::{PulloutSpec, pullout};
    let g = Gripper::symmetric(Design::default());
    let spec = PulloutSpec::try_new(100.0, 160.0, 241).unwrap();
    let p = pullout(&g, &spec);
    assert!(p.samples.len() > 200, "{}", p.samples.len());
    let mut energies = Vec::new();
    for s in &p.samples {
        let modes = Modes {
            left: s.left.mode,
            right: s.right.mode,
        };
        let mut q: Vec<f64> = [s.left, s.right]
            .iter()
            .filter(|r| r.mode == FingerMode::Free)
            .map(|r| r.theta1)
            .collect();
        q.extend([s.x, s.y]);
        let d = gripper_derivatives_joint(&g, &modes, &q).unwrap();
        let n = q.len();
        for i in 0..n - 1 {
            assert!(
                d.gradient[i].abs() < 1e-7,
                "sample {s:?}: ∂V/∂q{i} = {}",
                d.gradient[i]
            );
        }
        assert!((d.gradient[n - 1] - s.force_y).abs() < 1e-12);
        assert!(s.stiffness_x > 0.0);
        energies.push((s.y, d.value, s.force_y, modes));
    }
    for w in energies.windows(3) {
        let (same_l, same_r) = (
            w[0].3.left.state() == w[2].3.left.state(),
            w[0].3.right.state() == w[2].3.right.state(),
        );
        if same_l && same_r && (w[2].0 - w[0].0 - 0.5).abs() < 1e-9 {
            let fd = (w[2].1 - w[0].1) / (w[2].0 - w[0].0);
            // The central difference's error, h² F''/6, estimated from the force's own second
            // difference.
            let tol = (w[0].2 - 2.0 * w[1].2 + w[2].2).abs() + 1e-6;
            assert!(
                (fd - w[1].2).abs() < tol,
                "Y = {}: dV/dY {fd} vs {}",
                w[1].0,
                w[1].2
            );
        }
    }
    let grasp = find_gripper_equilibria(&g)
        .into_iter()
        .find(|e| e.is_stable_grasp())
        .unwrap();
    let crossing = p
        .samples
        .windows(2)
        .find(|w| w[0].force_y < 0.0 && w[1].force_y >= 0.0 && w[0].y > 130.0)
        .expect("a zero crossing with positive slope");
    assert!(
        crossing[0].y <= grasp.y && grasp.y <= crossing[1].y,
        "{crossing:?} vs {}",
        grasp.y
    );
}
