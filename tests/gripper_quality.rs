//! The gripper's 2×2 stiffness and polar holding force (issue 12, item 3) against independent
//! sources: central differences of the relaxed force (the pull-out code's `relax`, not the
//! Hessian), the single-finger model (`analyses::quality`, a displacement-controlled walk),
//! mirror symmetry, the linear response K⁻¹ P u, and a descent on the relaxed energy just below
//! and just above each returned end.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{Matrix2, Vector2};
use stablegrasp::Design;
use stablegrasp::analyses::quality as single;
use stablegrasp::gripper::equilibrium::GripperEquilibrium;
use stablegrasp::gripper::pullout::relaxed_force;
use stablegrasp::gripper::quality::{
    DirectionHolding, END_TOL, EndReason, displacement_under, holding_in_direction,
    object_stiffness, polar_holding, stiffness,
};
use stablegrasp::gripper::{Gripper, find_gripper_equilibria};

const NONE: &[&str] = &[];

fn gripper(both: &[&str], left: &[&str], right: &[&str]) -> Gripper {
    Gripper::from_sources(None, both, left, right).unwrap()
}

/// Grippers with stable grasps: the Fig. 5 fingers (both against the limit), Rph = 90, two
/// fingers of different Rph, a spring finger without a limit (Fig. 6: the fingers free, so the
/// Schur complement relaxes their θ1), and fingers of different Fa r1 (a tilted line of action).
fn grippers() -> Vec<(&'static str, Gripper)> {
    vec![
        ("fig5", Gripper::symmetric(Design::default())),
        ("rph90", gripper(&["Rph=90"], NONE, NONE)),
        ("rph90-140", gripper(NONE, &["Rph=90"], NONE)),
        (
            "fig6",
            gripper(&["K=70", "theta2_0=0.4", "theta2_ml=none"], NONE, NONE),
        ),
        ("r1", gripper(NONE, &["r1=14.5"], NONE)),
    ]
}

fn grasps(g: &Gripper) -> Vec<GripperEquilibrium> {
    find_gripper_equilibria(g)
        .into_iter()
        .filter(|e| e.is_stable_grasp())
        .collect()
}

fn hints(e: &GripperEquilibrium) -> [Option<f64>; 2] {
    [Some(e.left.theta1), Some(e.right.theta1)]
}

#[test]
fn every_test_gripper_has_a_stable_grasp_and_free_fingers_occur() {
    let mut free = false;
    for (name, g) in grippers() {
        let gs = grasps(&g);
        assert!(!gs.is_empty(), "{name}");
        free |= gs.iter().any(|e| e.derivatives.hessian.nrows() > 2);
    }
    assert!(
        free,
        "no grasp with a free finger: the Schur complement is not exercised"
    );
}

/// Item 1: K equals central differences of the relaxed force ∇V(X, Y) with the fingers
/// re-relaxed by `relax` at every position (an independent path: the finger minima found by the
/// pull-out code's root search, not the Hessian), and it is symmetric.
#[test]
fn stiffness_equals_central_differences_of_the_relaxed_force() {
    for (name, g) in grippers() {
        for e in grasps(&g) {
            let k = stiffness(&e).matrix();
            let raw = object_stiffness(&e.derivatives.hessian).unwrap();
            let scale = raw.abs().max();
            assert!(
                (raw[(0, 1)] - raw[(1, 0)]).abs() <= 1e-9 * scale,
                "{name}: {raw}"
            );
            let h = 1e-3;
            let force = |x: f64, y: f64| relaxed_force(&g, x, y, hints(&e)).unwrap().force;
            let mut fd = Matrix2::zeros();
            for j in 0..2 {
                let (dx, dy) = if j == 0 { (h, 0.0) } else { (0.0, h) };
                let p = force(e.x + dx, e.y + dy);
                let m = force(e.x - dx, e.y - dy);
                for i in 0..2 {
                    fd[(i, j)] = (p[i] - m[i]) / (2.0 * h);
                }
            }
            let err = (fd - k).abs().max();
            assert!(
                err <= 1e-5 * scale,
                "{name} at ({}, {}): K {k} vs central differences {fd}",
                e.x,
                e.y
            );
            // The differences are symmetric too (a potential force field).
            assert!(
                (fd[(0, 1)] - fd[(1, 0)]).abs() <= 1e-5 * scale,
                "{name}: {fd}"
            );
            // Positive definite at a stable grasp.
            assert!(stiffness(&e).eigenvalues[0] > 0.0, "{name}");
        }
    }
}

/// The single-finger model is one finger of the symmetric gripper: the paper models only the
/// left finger with the object on the line of symmetry (Section II.B: "only the left finger of
/// the gripper is considered"), and its force Fobj,y = ∂V/∂Y is that finger's alone (the
/// experiment's setup had one finger, Section III). Two identical fingers double V at X = 0,
/// hence K_yy = 2 · dF/dY of the single finger, K_xy = 0 by the mirror symmetry, and the
/// holding force along ±y is twice the single finger's.
const FINGERS_PER_MODEL: f64 = 2.0;

fn single_grasp(f: &Design, y: f64) -> stablegrasp::Equilibrium {
    stablegrasp::find_equilibria(f)
        .into_iter()
        .find(|s| s.is_stable_grasp() && (s.y - y).abs() < 1e-6)
        .expect("the single finger's grasp")
}

fn symmetric_designs() -> Vec<Design> {
    vec![
        Design::default(),
        Design::from_sources(None, &["Rph=90"]).unwrap(),
        Design::from_sources(None, &["Rph=80", "Robj=40"]).unwrap(),
        Design::from_sources(None, &["K=70", "theta2_0=0.4", "theta2_ml=none"]).unwrap(),
    ]
}

#[test]
fn identical_fingers_have_twice_the_single_finger_stiffness() {
    for f in symmetric_designs() {
        let g = Gripper::symmetric(f.clone());
        for e in grasps(&g).into_iter().filter(|e| e.x.abs() < 1e-9) {
            let s = single_grasp(&f, e.y);
            let k = stiffness(&e);
            let ky = single::stiffness(&f, &s);
            assert!(
                (k.matrix[1][1] - FINGERS_PER_MODEL * ky).abs() <= 1e-8 * ky.abs(),
                "{}: {k:?} vs single {ky}",
                f.summary()
            );
            assert!(k.matrix[0][1].abs() <= 1e-9 * k.matrix[1][1].abs());
        }
    }
}

/// Along ±y the force-controlled continuation of the gripper and the displacement-controlled
/// walk of the single finger (whose maximum is the holding force) must agree, with the factor
/// above, wherever the single finger's branch ends as the gripper's can (on the profile: the
/// gripper's model has no corner contact, so its branch ends at the tip where the single
/// finger's peak is there).
#[test]
fn holding_along_y_is_twice_the_single_finger_holding_force() {
    let mut compared = 0;
    for f in symmetric_designs() {
        let g = Gripper::symmetric(f.clone());
        for e in grasps(&g).into_iter().filter(|e| e.x.abs() < 1e-9) {
            let s = single_grasp(&f, e.y);
            let h = single::holding_force(&f, &s);
            let out = holding_in_direction(&g, &e, FRAC_PI_2);
            let inward = holding_in_direction(&g, &e, -FRAC_PI_2);
            for (d, peak) in [(&out, &h.out), (&inward, &h.inward)] {
                let want = FINGERS_PER_MODEL * peak.force;
                assert!(
                    (d.force - want).abs() <= 1e-4 * want + 2.0 * END_TOL,
                    "{} along {:.0}°: gripper {d:?}, single {peak:?}",
                    f.summary(),
                    d.angle.to_degrees()
                );
                // Where it peaks: the object's Y at the end of the gripper's branch. At a fold
                // the force is flat there, so its position is known only to about the square
                // root of the force's tolerance.
                let tol = if d.reason == EndReason::Fold {
                    0.1
                } else {
                    1e-2
                };
                assert!((d.y - peak.y).abs() < tol, "{d:?} vs {peak:?}");
                assert!(d.x.abs() < 1e-9);
                compared += 1;
            }
        }
    }
    assert!(compared >= 6);
}

/// Identical fingers: the gripper is symmetric about x = 0, so P(α) = P(180° - α), and the end
/// positions are mirror images.
#[test]
fn identical_fingers_hold_mirror_directions_alike() {
    for f in symmetric_designs() {
        let g = Gripper::symmetric(f);
        for e in grasps(&g).into_iter().filter(|e| e.x.abs() < 1e-9) {
            let polar = polar_holding(&g, &e, 36).unwrap();
            for a in &polar.directions {
                let b = holding_in_direction(&g, &e, PI - a.angle);
                assert!(
                    (a.force - b.force).abs() <= 1e-6 * a.force + 2.0 * END_TOL,
                    "{a:?} vs {b:?}"
                );
                assert_eq!(a.reason, b.reason);
                assert!((a.x + b.x).abs() < 1e-3 && (a.y - b.y).abs() < 1e-3);
            }
        }
    }
}

/// A very small disturbance moves the object by K⁻¹ P u (the linear response: K of item 1).
#[test]
fn small_disturbances_move_the_object_by_the_inverse_stiffness() {
    for (name, g) in grippers() {
        for e in grasps(&g) {
            let k = stiffness(&e).matrix();
            for deg in [0.0_f64, 30.0, 90.0, 135.0, 250.0] {
                let a = deg.to_radians();
                let p = 1e-3 * holding_in_direction(&g, &e, a).force;
                let u = Vector2::new(a.cos(), a.sin());
                let want = k.try_inverse().unwrap() * u * p;
                let got = displacement_under(&g, &e, a, p).expect("reached");
                let got = Vector2::new(got[0], got[1]);
                assert!(
                    (got - want).norm() <= 2e-2 * want.norm() + 1e-9,
                    "{name} {deg}°: {got} vs {want}"
                );
            }
        }
    }
}

/// Where a descent ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Descent {
    /// It settled within the disc.
    Settled,
    /// It left the disc, or the fingers could no longer hold the object.
    Left,
    /// Neither within the step budget.
    Undecided,
}

/// Descend the relaxed energy W = V - P u·(X, Y) from the end position, the fingers re-relaxed by
/// `relax` at every step (the pull-out code, not the continuation): gradient steps with
/// backtracking (Armijo) on W, within a disc of 2 mm.
fn descend(
    g: &Gripper,
    p: f64,
    a: f64,
    start: &DirectionHolding,
    h0: [Option<f64>; 2],
    eta0: f64,
) -> Descent {
    let radius = 2.0;
    let w = |r: &stablegrasp::gripper::pullout::RelaxedForce, x: f64, y: f64| {
        r.energy - p * (a.cos() * x + a.sin() * y)
    };
    let (mut x, mut y) = (start.x, start.y);
    let Some(mut cur) = relaxed_force(g, x, y, h0) else {
        return Descent::Left;
    };
    for _ in 0..20_000 {
        let (gx, gy) = (cur.force[0] - p * a.cos(), cur.force[1] - p * a.sin());
        let norm2 = gx * gx + gy * gy;
        // Settled: the residual force is far below the load changes tested (1e-3 P ~ 1e-4 N)
        // and near the smallest W can resolve (V ~ 10³ N·mm rounds at 10⁻¹³ of it: the Armijo
        // test cannot see decreases from gradients much below 1e-6 N).
        if norm2.sqrt() < 1e-5 {
            return Descent::Settled;
        }
        let hints = [Some(cur.fingers[0].theta1), Some(cur.fingers[1].theta1)];
        let w0 = w(&cur, x, y);
        // Steps of at most 0.02 mm, so that a descent does not jump across an equilibrium.
        let mut eta = eta0.min(0.02 / norm2.sqrt());
        loop {
            let (nx, ny) = (x - eta * gx, y - eta * gy);
            let next = relaxed_force(g, nx, ny, hints);
            match next {
                Some(n) if w(&n, nx, ny) <= w0 - 1e-4 * eta * norm2 => {
                    (x, y, cur) = (nx, ny, n);
                    break;
                }
                // Past where the fingers hold the object: that is where the descent goes.
                None if eta <= 1e-3 * eta0 => return Descent::Left,
                _ if eta <= 1e-9 * eta0 => return Descent::Undecided,
                _ => eta *= 0.5,
            }
        }
        if (x - start.x).hypot(y - start.y) > radius {
            return Descent::Left;
        }
    }
    Descent::Undecided
}

/// At the returned end the branch really ends: just below P(α) a descent on the relaxed energy
/// from the end position settles there, just above it the object leaves (or the fingers can no
/// longer hold it).
#[test]
fn just_past_the_end_there_is_no_nearby_equilibrium() {
    let mut reasons = std::collections::BTreeSet::new();
    for (name, g) in grippers() {
        for e in grasps(&g) {
            for d in &polar_holding(&g, &e, 12).unwrap().directions {
                // The fingers' θ1 at the end, from the relaxed configuration there.
                let Some(r) = relaxed_force(&g, d.x, d.y, hints(&e)) else {
                    panic!("{name}: the end {d:?} is not held");
                };
                let h = [Some(r.fingers[0].theta1), Some(r.fingers[1].theta1)];
                // Gradient steps of 1/4 of the inverse of the grasp's largest stiffness (mm/N).
                let eta = 0.25 / stiffness(&e).eigenvalues[1];
                let below = descend(&g, d.force * (1.0 - 1e-3), d.angle, d, h, eta);
                let above = descend(&g, d.force * (1.0 + 1e-3), d.angle, d, h, eta);
                assert!(
                    below == Descent::Settled && above == Descent::Left,
                    "{name}: {d:?}: below {below:?}, above {above:?}"
                );
                reasons.insert(d.reason);
            }
        }
    }
    println!("{reasons:?}");
    assert!(reasons.len() >= 3, "{reasons:?}");
    assert!(!reasons.contains(&EndReason::ForceCap));
}
