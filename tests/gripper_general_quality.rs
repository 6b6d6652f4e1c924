//! The pull-out curve and grasp quality of the gripper of general fingers (issues 9 and 12,
//! item 3), written once over `GripperModel`, against independent sources: the paper-form
//! gripper's own pull-out and its q-space holding-force continuation (exact Hessian, modes
//! switched by Eq. 13), for paper fingers written in the general form; central differences of
//! the relaxed force (the stiffness); and a displacement-controlled pull-out along each direction
//! with the object settled across it (the holding force is the largest force on that walk).

use std::path::Path;

use nalgebra::Vector2;
use stablegrasp::general::GeneralDesign;
use stablegrasp::gripper::general::GeneralGripper;
use stablegrasp::gripper::model::{GripperModel, HeldAt};
use stablegrasp::gripper::pullout::{PulloutSpec, pullout};
use stablegrasp::gripper::quality::{
    EndReason, PolarHolding, Stiffness, grasp_qualities, holding_along, relaxed_grasp_qualities,
};
use stablegrasp::gripper::{Gripper, Side};

fn example(name: &str) -> GeneralDesign {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name);
    GeneralDesign::from_sources(&path, &[] as &[&str]).expect("valid example")
}

fn paper(both: &[&str], left: &[&str], right: &[&str]) -> Gripper {
    Gripper::from_sources(None, both, left, right).expect("valid gripper")
}

/// A three-phalanx finger (the shipped example with its middle joint held at θ2 >= 0.1, so that
/// it grasps the object free of the palm) and the shipped four-bar finger: a power grasp (the
/// middle and distal phalanges of the left finger) beside the right's precision grasp.
fn mixed_pair() -> GeneralGripper {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/three-phalanx.toml");
    let three = GeneralDesign::from_sources(&path, &["phalanx.2.min=0.1"]).unwrap();
    GeneralGripper::try_new(
        three,
        example("fourbar.toml"),
        stablegrasp::error::Origin::Program,
    )
    .unwrap()
}

/// Paper fingers in the general form: the general gripper's pull-out (each finger relaxed by the
/// general active-set relaxation) equals the paper-form gripper's (closed-form relaxation) at
/// every sample where the general fingers touch by the distal profile alone: X and Fobj,y to
/// 1e-6 (mm, N), the stiffnesses to 1e-5 relative, at 75% of the paper form's samples at least
/// (the general fingers may also hold the object where the paper's model has no contact).
#[test]
fn paper_fingers_pull_out_as_the_paper_form_gripper() {
    // (The Fig. 6 spring fingers without a limit are left out: through the general model they
    // hold the object on their proximal phalanges all along, a contact the paper's model does
    // not have.)
    let grippers = [
        paper(&[], &[], &[]),
        paper(&[], &["r1=14.5"], &[]),
        paper(&["Rph=90"], &[], &["r1=14"]),
    ];
    for p in &grippers {
        let g = GeneralGripper::from_paper(p);
        let spec = PulloutSpec::try_new(60.0, 170.0, 221).unwrap();
        let a = pullout(p, &spec);
        let b = pullout(&g, &spec);
        assert!(a.samples.len() > 50, "{}", a.samples.len());
        let mut compared = 0;
        for s in &a.samples {
            let Some(t) = b.samples.iter().find(|t| (t.y - s.y).abs() < 1e-9) else {
                continue;
            };
            let profile = [&t.left, &t.right]
                .iter()
                .all(|r| stablegrasp::gripper::model::general_state_name(r) == "profile");
            if !profile {
                continue;
            }
            assert!((s.x - t.x).abs() < 1e-6, "{s:?}\n{t:?}");
            assert!(
                (s.force_y - t.force_y).abs() < 1e-6 * (1.0 + s.force_y.abs()),
                "{s:?}\n{t:?}"
            );
            for (u, v) in [
                (s.stiffness_x, t.stiffness_x),
                (s.stiffness_y, t.stiffness_y),
            ] {
                assert!((u - v).abs() < 1e-5 * (1.0 + u.abs()), "{s:?}\n{t:?}");
            }
            assert!((s.left.theta1 - t.left.angles[0]).abs() < 1e-6);
            assert!((s.right.theta2 - t.right.angles[1]).abs() < 1e-6);
            compared += 1;
        }
        // The rest: samples where the general fingers touch elsewhere too (the end corner past
        // the tip, another phalanx), which the paper's model has no contact for.
        eprintln!("{compared} of {} samples compared", a.samples.len());
        assert!(
            compared * 4 >= a.samples.len() * 3,
            "{compared} of {}",
            a.samples.len()
        );
    }
}

/// The holding force through the relaxed force (`holding_along`, over `GripperModel`) against
/// the paper-form gripper's q-space continuation (`grasp_qualities`: Newton on the full exact
/// Hessian, free/limit switches by Eq. 13): the same grasps, stiffness matrices to 1e-6
/// relative, and in every direction the same force to 1e-4 N (both locate their end to
/// 1e-6 N) and the same reason, for the paper-form gripper itself and, where its branch ends by
/// a fold or a lost contact (the general model continues past the tip on the end corner), for
/// the same fingers written in the general form.
#[test]
fn relaxed_holding_force_equals_the_paper_form_continuation() {
    let grippers = [
        paper(&[], &[], &[]),
        paper(&["Rph=90"], &[], &[]),
        paper(&["K=70", "theta2_0=0.4", "theta2_ml=none"], &[], &[]),
        paper(&[], &["r1=14.5"], &[]),
    ];
    let n = 12;
    let (mut same_kind, mut general) = (0, 0);
    for p in &grippers {
        let reference = grasp_qualities(p, n).unwrap();
        assert!(!reference.is_empty());
        let g = GeneralGripper::from_paper(p);
        type Row = (f64, f64, Stiffness, PolarHolding);
        let rows = |q: Vec<_>| -> Vec<Row> { q };
        let paper_rows: Vec<Row> = relaxed_grasp_qualities(p, n)
            .unwrap()
            .into_iter()
            .map(|q| (q.grasp.held.x, q.grasp.held.y, q.stiffness, q.holding))
            .collect();
        let general_rows: Vec<Row> = relaxed_grasp_qualities(&g, n)
            .unwrap()
            .into_iter()
            .map(|q| (q.grasp.held.x, q.grasp.held.y, q.stiffness, q.holding))
            .collect();
        for (kind, relaxed) in [("paper", rows(paper_rows)), ("general", rows(general_rows))] {
            for r in &reference {
                let e = &r.equilibrium;
                let Some((_, _, stiffness, holding)) = relaxed
                    .iter()
                    .find(|q| (q.0 - e.x).abs() < 1e-6 && (q.1 - e.y).abs() < 1e-6)
                else {
                    panic!("{kind}: grasp at ({}, {}) not found", e.x, e.y);
                };
                let k = r.stiffness.matrix;
                let big = k[0][0].abs().max(k[1][1].abs());
                for i in 0..2 {
                    for j in 0..2 {
                        assert!(
                            (stiffness.matrix[i][j] - k[i][j]).abs() < 1e-6 * big,
                            "{kind}: {:?} vs {k:?}",
                            stiffness.matrix
                        );
                    }
                }
                for (a, b) in r.holding.directions.iter().zip(&holding.directions) {
                    assert!((a.angle - b.angle).abs() < 1e-12);
                    let comparable = kind == "paper"
                        || matches!(a.reason, EndReason::Fold | EndReason::LostContact);
                    if !comparable {
                        continue;
                    }
                    assert!(
                        (a.force - b.force).abs() < 1e-4 * (1.0 + a.force),
                        "{kind}: {a:?}\n{b:?}"
                    );
                    if kind == "paper" {
                        assert_eq!(a.reason, b.reason, "{a:?}\n{b:?}");
                        same_kind += 1;
                    } else {
                        general += 1;
                    }
                }
            }
        }
    }
    assert!(same_kind >= 40 && general >= 3, "{same_kind} {general}");
}

/// The grasps of the three-phalanx/four-bar pair with the object free.
fn mixed_grasps(g: &GeneralGripper) -> Vec<HeldAt<stablegrasp::general::pullout::Relaxed>> {
    let grasps: Vec<_> = g.grasps().into_iter().map(|q| q.held).collect();
    assert!(!grasps.is_empty(), "no stable grasp");
    grasps
}

/// The 2×2 stiffness of a three-phalanx/four-bar pair's grasps (the Schur complement of the
/// KKT matrix) equals central differences of the relaxed force ∇V*(O) (each finger relaxed at
/// O ± h by the active-set relaxation), to 1e-4 of the largest entry.
#[test]
fn general_stiffness_equals_central_differences_of_the_relaxed_force() {
    let g = mixed_pair();
    for e in mixed_grasps(&g) {
        let h = 1e-4;
        let force = |x: f64, y: f64| g.hold(x, y, Some(&e.fingers)).expect("held").force;
        let k = e.stiffness;
        let big = k.amax();
        for (j, (dx, dy)) in [(h, 0.0), (0.0, h)].into_iter().enumerate() {
            let p = force(e.x + dx, e.y + dy);
            let m = force(e.x - dx, e.y - dy);
            for i in 0..2 {
                let fd = (p[i] - m[i]) / (2.0 * h);
                assert!(
                    (fd - k[(i, j)]).abs() < 1e-4 * big,
                    "K[{i}][{j}] = {} vs FD {fd} at ({}, {})",
                    k[(i, j)],
                    e.x,
                    e.y
                );
            }
        }
        assert!(k.symmetric_eigenvalues().min() > 0.0);
    }
}

/// A displacement-controlled pull-out along u from the grasp: the object is moved to
/// O0 + s u in steps of `ds` while it settles across u (the secant method on w·∇V* = 0 along
/// w ⊥ u), the fingers relaxed from the previous step; the force needed along u is u·∇V*. The
/// walk stops where the fingers no longer hold the object, a finger jumps, or the object
/// slips across (no balance within 5 mm), and once the force has fallen by 5% from its peak.
/// Returns the largest force and the object's position there.
fn walk<G: GripperModel>(
    g: &G,
    e: &HeldAt<G::Finger>,
    angle: f64,
    ds: f64,
    max_s: f64,
) -> (f64, [f64; 2]) {
    let u = Vector2::new(angle.cos(), angle.sin());
    let w = Vector2::new(-angle.sin(), angle.cos());
    let o0 = Vector2::new(e.x, e.y);
    let mut prev = e.clone();
    let mut t = 0.0;
    let mut best = (0.0, [e.x, e.y]);
    let mut s = 0.0;
    while s < max_s {
        s += ds;
        let at = |t: f64, from: &HeldAt<G::Finger>| {
            let o = o0 + u * s + w * t;
            let h = g.hold(o[0], o[1], Some(&from.fingers))?;
            g.continues(&from.fingers, &h.fingers).ok()?;
            Some(h)
        };
        let across = |h: &HeldAt<G::Finger>| w.dot(&Vector2::new(h.force[0], h.force[1]));
        // Secant iterations on the force across u.
        let (mut t0, mut t1) = (t, t + 1e-3);
        let (Some(mut h0), Some(mut h1)) = (at(t0, &prev), at(t1, &prev)) else {
            break;
        };
        let mut ok = false;
        for _ in 0..60 {
            let (f0, f1) = (across(&h0), across(&h1));
            if f1.abs() < 1e-9 {
                ok = true;
                break;
            }
            if (f1 - f0).abs() < 1e-300 {
                break;
            }
            let t2 = t1 - f1 * (t1 - t0) / (f1 - f0);
            if (t2 - t1).abs() < 1e-11 {
                // Settled to the relaxation's accuracy.
                ok = f1.abs() < 1e-6;
                break;
            }
            if t2.is_nan() || (t2 - t).abs() >= 5.0 {
                break;
            }
            let Some(h2) = at(t2, &h1) else { break };
            (t0, h0, t1, h1) = (t1, h1, t2, h2);
        }
        if !ok {
            break;
        }
        t = t1;
        let f = u.dot(&Vector2::new(h1.force[0], h1.force[1]));
        if f > best.0 {
            best = (f, [h1.x, h1.y]);
        }
        prev = h1;
        if f < 0.95 * best.0 {
            break;
        }
    }
    best
}

/// On the three-phalanx/four-bar pair the holding force in each direction (load-controlled,
/// through the relaxed force) equals the largest force of a fine displacement-controlled
/// pull-out along that direction (0.005 mm steps, the object settled across it), to 1e-3 of the force and
/// 1e-3 N; a fold's end is where that walk peaks (to 0.05 mm).
#[test]
fn general_holding_force_is_the_peak_of_a_pull_out_along_the_direction() {
    let g = mixed_pair();
    let mut compared = 0;
    for e in mixed_grasps(&g) {
        for k in 0..8 {
            let angle = std::f64::consts::TAU * k as f64 / 8.0 + 0.1;
            let d = holding_along(&g, &e, angle);
            assert!(d.force > 0.0, "{d:?}");
            let reach = d.displacement[0].hypot(d.displacement[1]);
            let (peak, at) = walk(&g, &e, angle, 0.005, reach + 2.0);
            assert!(
                (peak - d.force).abs() < 1e-3 * d.force + 1e-3,
                "α = {angle}: walk {peak} at {at:?} vs holding {d:?}"
            );
            if d.reason == EndReason::Fold {
                assert!(
                    (at[0] - d.x).hypot(at[1] - d.y) < 0.05,
                    "α = {angle}: walk peaks at {at:?}, {d:?}"
                );
            }
            compared += 1;
        }
    }
    assert!(compared >= 8);
}

/// The relaxed force of the general gripper is ∇V* by central differences of the relaxed
/// energy (the envelope theorem), and the grasp's holding force in a direction is independent
/// of which finger is called left: the mirrored pair holds the mirrored direction alike.
#[test]
fn general_force_is_the_gradient_of_the_relaxed_energy_and_mirrors() {
    let g = mixed_pair();
    for e in mixed_grasps(&g) {
        let h = 1e-4;
        let v = |x: f64, y: f64| g.hold(x, y, Some(&e.fingers)).unwrap().energy;
        let fx = (v(e.x + h, e.y) - v(e.x - h, e.y)) / (2.0 * h);
        let fy = (v(e.x, e.y + h) - v(e.x, e.y - h)) / (2.0 * h);
        // At the grasp the force is zero; check a displaced point too.
        assert!(fx.abs() < 1e-5 && fy.abs() < 1e-5, "{fx} {fy}");
        let (x, y) = (e.x + 0.3, e.y - 0.2);
        let at = g.hold(x, y, Some(&e.fingers)).unwrap();
        let v = |a: f64, b: f64| g.hold(a, b, Some(&at.fingers)).unwrap().energy;
        let fx = (v(x + h, y) - v(x - h, y)) / (2.0 * h);
        let fy = (v(x, y + h) - v(x, y - h)) / (2.0 * h);
        assert!(
            (fx - at.force[0]).abs() < 1e-5 * (1.0 + fx.abs()),
            "{fx} {:?}",
            at.force
        );
        assert!(
            (fy - at.force[1]).abs() < 1e-5 * (1.0 + fy.abs()),
            "{fy} {:?}",
            at.force
        );
    }
    let mirrored = GeneralGripper::try_new(
        g.finger(Side::Right).clone(),
        g.finger(Side::Left).clone(),
        stablegrasp::error::Origin::Program,
    )
    .unwrap();
    let a = mixed_grasps(&g);
    let b = mixed_grasps(&mirrored);
    for e in &a {
        let m = b
            .iter()
            .find(|m| (m.x + e.x).abs() < 1e-6 && (m.y - e.y).abs() < 1e-6)
            .expect("the mirror image of every grasp");
        for angle in [0.3, 1.2, 2.0, 4.0] {
            let p = holding_along(&g, e, angle);
            let q = holding_along(&mirrored, m, std::f64::consts::PI - angle);
            assert!(
                (p.force - q.force).abs() < 1e-6 * (1.0 + p.force),
                "{p:?}\n{q:?}"
            );
            assert_eq!(p.reason, q.reason);
            let flip = |s: Option<Side>| {
                s.map(|s| {
                    if s == Side::Left {
                        Side::Right
                    } else {
                        Side::Left
                    }
                })
            };
            assert_eq!(p.finger, flip(q.finger));
        }
    }
}
