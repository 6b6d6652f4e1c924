//! How good a gripper grasp is, with the object free in X and Y (issue 12, item 3): its 2×2
//! stiffness and its holding force in every direction of the plane (a polar curve).
//!
//! **Stiffness.** With the fingers relaxed (each finger at its equilibrium for the object held
//! at (X, Y)), the force that holds the object is ∇_(X,Y) V (envelope theorem), and its
//! derivative is the Schur complement of the full Hessian of V onto the object's coordinates,
//! K = H_oo - H_of H_ff⁻¹ H_fo (N/mm), with f the θ1's of the free fingers ([`stiffness`]).
//!
//! **Holding force.** A disturbance force P u, u = (cos α, sin α), acts on the object: the
//! potential is V - P u·(X, Y), and an equilibrium satisfies ∇V = P (0, .., 0, u) (the fingers'
//! components zero: relaxed). From the grasp at P = 0, P is increased and the equilibrium
//! followed (natural continuation in P with a tangent predictor and a Newton corrector on the
//! exact gradient and Hessian of [`super::energy::gripper_derivatives`]), each finger free or
//! against its limit as [`super::pullout::relaxed_configurations`] models it: a free finger
//! whose θ2 reaches θ2ML switches to the limit, a finger at the limit whose contact no longer
//! presses it there ([`super::pullout::limit_pressure`] < 0, Eq. 13) switches to free. The
//! branch ends ([`EndReason`]) where the full Hessian stops being positive definite (a fold: K
//! becomes singular), a contact force falls to zero, a contact passes the tip of its phalanx
//! (Eq. 12), a state switch does not continue, or the object leaves the space between the
//! proximal joints. The end is located by halving the step in P to [`END_TOL`]; the reported
//! P(α) is the largest P of the followed branch, the force the grasp withstands
//! quasi-statically in that direction.
//!
//! **Either kind of gripper.** [`holding_along`], [`polar_holding_along`] and
//! [`relaxed_grasp_qualities`] are written once over [`GripperModel`] (the relaxed force
//! ∇V*(X, Y), the 2×2 stiffness, the grasps): the same equilibrium under the load, followed in
//! the object's position alone with the fingers relaxed at every evaluation, for the paper-form
//! gripper and for the gripper of general fingers (whose contacts switch between profiles, end
//! corners and bounds as the relaxation finds them). On the paper form the two continuations
//! agree (tests: forces to 1e-4 N, the same reasons); the q-space one above is the faster.
//!
//! Units: mm, N, rad (angles in the reports in degrees).

use std::f64::consts::{PI, TAU};

use nalgebra::{DMatrix, DVector, Matrix2, SVector};
use num_dual::{DualSVec64, gradient};
use serde::Serialize;

use super::energy::{FingerMode, GripperDerivatives, Modes, finger_energy, gripper_derivatives};
use super::equilibrium::GripperEquilibrium;
use super::model::{GraspAt, GripperModel, HeldAt, LostHow};
use super::pullout::limit_pressure;
use super::{Gripper, Side};
use crate::error::{Error, Result};
use crate::finger::design::{Design, Phalanx};
use crate::finger::energy::free_energy;
use crate::finger::geometry::{beyond_tip, contact_point, theta1_at_limit, theta2_from_contact};

/// The default number of directions of the polar holding force (every 5°).
pub const DEFAULT_DIRECTIONS: usize = 72;

/// The most directions one polar holding force may have.
pub const MAX_DIRECTIONS: usize = 3600;

/// Tolerance of the end of a branch (N): the reported P(α) is the last load at which the
/// followed equilibrium exists and is stable and valid, and the first load tried beyond it that
/// fails is at most this much larger.
pub const END_TOL: f64 = 1e-6;

/// Largest load followed, in units of the force scale Fa r1 / (L1 + L2) (a cap against a branch
/// that never ends, reported as [`EndReason::ForceCap`]).
const P_CAP: f64 = 1e4;

/// Largest number of continuation steps in one direction.
const MAX_STEPS: usize = 200_000;

/// Largest change of X or Y (mm) and of a θ1 (rad) in one continuation step, so that no event
/// (a state switch, the tip, a lost contact) is stepped over.
const MAX_MOVE: (f64, f64) = (0.5, 0.02);

// ---- stiffness ---------------------------------------------------------------------------------

/// The 2×2 stiffness of the object in (X, Y) with the fingers relaxed (N/mm).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stiffness {
    /// K = d(∇_(X,Y) V)/d(X, Y), rows and columns (X, Y), symmetric (N/mm).
    pub matrix: [[f64; 2]; 2],
    /// Its eigenvalues, ascending (N/mm): the weakest and the stiffest principal stiffness.
    pub eigenvalues: [f64; 2],
    /// The principal directions, unit vectors (cos, sin) with the angle in (-90°, 90°], in the
    /// order of the eigenvalues.
    pub directions: [[f64; 2]; 2],
}

impl Stiffness {
    /// Analyse a symmetric 2×2 stiffness matrix (N/mm).
    pub fn from_matrix(k: Matrix2<f64>) -> Stiffness {
        let k = 0.5 * (k + k.transpose());
        let eig = k.symmetric_eigen();
        let mut order = [0, 1];
        order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
        let direction = |i: usize| {
            let (mut c, mut s) = (eig.eigenvectors[(0, i)], eig.eigenvectors[(1, i)]);
            let norm = c.hypot(s);
            (c, s) = (c / norm, s / norm);
            if c < 0.0 || (c.abs() <= f64::EPSILON && s < 0.0) {
                (c, s) = (-c, -s);
            }
            [c, s]
        };
        Stiffness {
            matrix: [[k[(0, 0)], k[(0, 1)]], [k[(1, 0)], k[(1, 1)]]],
            eigenvalues: order.map(|i| eig.eigenvalues[i]),
            directions: order.map(direction),
        }
    }

    /// The matrix.
    pub fn matrix(&self) -> Matrix2<f64> {
        Matrix2::new(
            self.matrix[0][0],
            self.matrix[0][1],
            self.matrix[1][0],
            self.matrix[1][1],
        )
    }
}

/// The Schur complement of a Hessian in (θ1's of the free fingers, X, Y) onto its last two
/// coordinates (X, Y): H_oo - H_of H_ff⁻¹ H_fo, the object's stiffness with the fingers relaxed
/// (N/mm). `None` where the fingers' block is singular.
pub fn object_stiffness(h: &DMatrix<f64>) -> Option<Matrix2<f64>> {
    let n = h.nrows();
    let m = n.checked_sub(2)?;
    let hoo = Matrix2::new(h[(m, m)], h[(m, m + 1)], h[(m + 1, m)], h[(m + 1, m + 1)]);
    if m == 0 {
        return Some(hoo);
    }
    let hff = h.view((0, 0), (m, m)).clone_owned();
    let hfo = h.view((0, m), (m, 2)).clone_owned();
    let sol = hff.lu().solve(&hfo)?;
    let corr = hfo.transpose() * sol;
    Some(hoo - Matrix2::new(corr[(0, 0)], corr[(0, 1)], corr[(1, 0)], corr[(1, 1)]))
}

/// The 2×2 stiffness of a gripper equilibrium with the fingers relaxed (item 1 of the task): the
/// Schur complement of its full Hessian onto (X, Y). NaN entries where the fingers' block is
/// singular.
pub fn stiffness(e: &GripperEquilibrium) -> Stiffness {
    let k = object_stiffness(&e.derivatives.hessian).unwrap_or(Matrix2::from_element(f64::NAN));
    Stiffness::from_matrix(k)
}

// ---- holding force ------------------------------------------------------------------------------

/// Why the equilibrium under a growing disturbance ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EndReason {
    /// The equilibrium stops being stable: the full Hessian (the 2×2 stiffness K) becomes
    /// singular, at a fold of the branch (it disappears) or where it loses stability.
    Fold,
    /// A finger's contact force falls to zero (or the contact leaves the phalanx).
    LostContact,
    /// A finger's contact reaches the tip of its distal phalanx (Eq. 12).
    OverTip,
    /// A finger reaches or leaves its mechanical limit, and the other state does not continue
    /// the branch (it is not consistent with Eq. 13 or not stable).
    StateSwitch,
    /// The object reaches a proximal joint's abscissa or the palm.
    OutOfReach,
    /// The branch was followed up to the cap on the load without ending.
    ForceCap,
}

impl EndReason {
    /// The JSON name.
    pub fn name(self) -> &'static str {
        match self {
            EndReason::Fold => "fold",
            EndReason::LostContact => "lost_contact",
            EndReason::OverTip => "over_tip",
            EndReason::StateSwitch => "state_switch",
            EndReason::OutOfReach => "out_of_reach",
            EndReason::ForceCap => "force_cap",
        }
    }

    /// Every reason, in the order of the vocabulary.
    pub const ALL: [EndReason; 6] = [
        EndReason::Fold,
        EndReason::LostContact,
        EndReason::OverTip,
        EndReason::StateSwitch,
        EndReason::OutOfReach,
        EndReason::ForceCap,
    ];
}

/// The holding force in one direction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DirectionHolding {
    /// The direction α of the disturbance (rad, from +x counter-clockwise): the object is pushed
    /// along u = (cos α, sin α); α = 90° pulls it out of the gripper, -90° pushes it to the palm.
    pub angle: f64,
    /// The largest disturbance P (N) the grasp withstands in this direction.
    pub force: f64,
    /// Why the branch ends there.
    pub reason: EndReason,
    /// The finger whose contact, tip or state switch ends it (`None`: the object's fold or reach).
    pub finger: Option<Side>,
    /// The object's position at the end (mm).
    pub x: f64,
    /// The object's position at the end (mm).
    pub y: f64,
    /// The object's displacement from the grasp at the end (mm).
    pub displacement: [f64; 2],
    /// Each finger's state at the end (left, right): `free` or `limit` for the paper form;
    /// `profile`, `corner` or `power` for general fingers.
    pub states: [&'static str; 2],
}

/// The holding force of one grasp direction by direction.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PolarHolding {
    /// One entry per direction, α = 2π k / n for k = 0 .. n - 1.
    pub directions: Vec<DirectionHolding>,
}

impl PolarHolding {
    /// The direction with the smallest holding force.
    pub fn weakest(&self) -> Option<&DirectionHolding> {
        self.directions
            .iter()
            .min_by(|a, b| a.force.total_cmp(&b.force))
    }
}

/// A point of the continuation: the modes, the generalized coordinates, the load and V's
/// derivatives there.
#[derive(Debug, Clone)]
struct Point {
    modes: Modes,
    q: Vec<f64>,
    p: f64,
    d: GripperDerivatives,
}

impl Point {
    fn xy(&self) -> (f64, f64) {
        let n = self.q.len();
        (self.q[n - 2], self.q[n - 1])
    }
}

/// What a converged point says.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Check {
    Ok,
    /// This finger's state is inconsistent (free beyond its limit, or at the limit without
    /// pressing on it): it switches.
    Switch(Side),
    End(EndReason, Option<Side>),
}

/// The force scale Fa r1 / (L1 + L2) of the weaker finger (N).
fn force_scale(g: &Gripper) -> f64 {
    Side::BOTH
        .iter()
        .map(|&s| g.moment(s) / (g.finger(s).l1() + g.finger(s).l2()))
        .fold(f64::INFINITY, f64::min)
}

/// The generalized coordinates of `modes` from both fingers' θ1 and the object's position.
fn coordinates(modes: &Modes, theta1: [f64; 2], x: f64, y: f64) -> Vec<f64> {
    let mut q = Vec::with_capacity(4);
    for (side, t) in Side::BOTH.into_iter().zip(theta1) {
        if modes.of(side) == FingerMode::Free {
            q.push(t);
        }
    }
    q.extend([x, y]);
    q
}

/// One finger's (θ1, θ2) at generalized coordinates `q` (its own frame), `None` where it cannot
/// touch the object.
fn finger_angles(g: &Gripper, modes: &Modes, q: &[f64], side: Side) -> Option<(f64, f64)> {
    let n = q.len();
    let (x, y) = (side.sign() * q[n - 2], q[n - 1]);
    let f = g.finger(side);
    match modes.of(side) {
        FingerMode::Free => {
            let k = if side == Side::Right && modes.left == FingerMode::Free {
                1
            } else {
                0
            };
            let t1 = q[k];
            Some((t1, theta2_from_contact(f, t1, x, y)?))
        }
        FingerMode::Limit { branch } => {
            let ml = f.limit()?;
            let t1 = theta1_at_limit(f, ml, x, y).into_iter().nth(branch)??;
            Some((t1, ml))
        }
    }
}

/// The contact force F2 (N) of one finger, positive when compressive: the force on the object,
/// -∂V_finger/∂(x, y) at the finger's configuration (the envelope theorem: the finger is in
/// equilibrium), along the unit normal from the contact into the object (toward the arc's
/// centre C = J + (Rph + d) n for a curved phalanx, along n for a straight one).
fn contact_force(f: &Design, mode: FingerMode, theta1: f64, theta2: f64, x: f64, y: f64) -> f64 {
    let v = SVector::from([x, y]);
    let grad = match mode {
        FingerMode::Free => gradient(
            |w: SVector<DualSVec64<2>, 2>| {
                free_energy(f, DualSVec64::<2>::from(theta1), w[0], w[1])
            },
            &v,
        ),
        FingerMode::Limit { .. } => gradient(
            |w: SVector<DualSVec64<2>, 2>| finger_energy(f, mode, None, w[0], w[1]),
            &v,
        ),
    };
    let Some((_, grad)) = grad else {
        return f64::NAN;
    };
    let phi = theta1 + theta2;
    let (nx, ny) = (phi.sin(), -phi.cos());
    let normal = match f.phalanx() {
        Phalanx::Straight => (nx, ny),
        Phalanx::Curved { radius } => {
            let (jx, jy) = (-f.l0() + f.l1() * theta1.cos(), f.l1() * theta1.sin());
            let (cx, cy) = (
                jx + (radius + f.d()) * nx - x,
                jy + (radius + f.d()) * ny - y,
            );
            let r = cx.hypot(cy);
            (cx / r, cy / r)
        }
    };
    -(grad[0] * normal.0 + grad[1] * normal.1)
}

/// Whether the full Hessian is positive definite, decided as for the gripper's equilibria
/// ([`super::energy::inertia`], lengths in units of the mean finger length).
fn positive_definite(g: &Gripper, h: &DMatrix<f64>) -> bool {
    let length = 0.5 * (g.left().l1() + g.left().l2() + g.right().l1() + g.right().l2());
    matches!(super::energy::inertia(h, length), (0, 0, _))
}

/// Whether the point is a stable, valid, consistent equilibrium, and if not why.
fn assess(g: &Gripper, pt: &Point) -> Check {
    if !positive_definite(g, &pt.d.hessian) {
        return Check::End(EndReason::Fold, None);
    }
    let (x, y) = pt.xy();
    if !(x > -g.left().l0() && x < g.right().l0() && y > g.robj()) {
        return Check::End(EndReason::OutOfReach, None);
    }
    let mut switch = None;
    for side in Side::BOTH {
        let f = g.finger(side);
        let mode = pt.modes.of(side);
        let xf = side.sign() * x;
        let Some((t1, t2)) = finger_angles(g, &pt.modes, &pt.q, side) else {
            return Check::End(EndReason::LostContact, Some(side));
        };
        if !(t1 > 0.0 && t1 < PI) {
            return Check::End(EndReason::OutOfReach, Some(side));
        }
        let cp = contact_point(f, t1, t2, xf, y);
        if beyond_tip(f, &cp) {
            return Check::End(EndReason::OverTip, Some(side));
        }
        if !(cp.along > 0.0) || !(contact_force(f, mode, t1, t2, xf, y) > 0.0) {
            return Check::End(EndReason::LostContact, Some(side));
        }
        // The rules of `relaxed_configurations`, exactly: free with θ2 <= θ2ML, against the
        // limit where the contact presses the phalanx onto it.
        let consistent = match mode {
            FingerMode::Free => f.limit().is_none_or(|ml| t2 <= ml),
            FingerMode::Limit { .. } => match limit_pressure(f, t1, xf, y) {
                Some(p) => p >= 0.0,
                None => return Check::End(EndReason::LostContact, Some(side)),
            },
        };
        if !consistent && switch.is_none() {
            switch = Some(side);
        }
    }
    match switch {
        Some(side) => Check::Switch(side),
        None => Check::Ok,
    }
}

/// Newton's method on ∇V = (0, .., 0, load) from `q0` in fixed modes, the step limited to
/// [`MAX_MOVE`]. `None` when it does not converge in 40 iterations.
fn solve(
    g: &Gripper,
    modes: &Modes,
    q0: &[f64],
    load: [f64; 2],
) -> Option<(Vec<f64>, GripperDerivatives)> {
    let n = q0.len();
    let scale = force_scale(g);
    let length = 0.5 * (g.left().l1() + g.left().l2() + g.right().l1() + g.right().l2());
    let mut q = q0.to_vec();
    for _ in 0..40 {
        let d = gripper_derivatives(g, modes, &q)?;
        let mut r = d.gradient.clone();
        r[n - 2] -= load[0];
        r[n - 1] -= load[1];
        // Residuals in N (forces) and N·mm (torques, divided by the length to compare).
        let size = (0..n)
            .map(|i| if i + 2 >= n { r[i] } else { r[i] / length })
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        if !size.is_finite() {
            return None;
        }
        if size <= 1e-11 * scale {
            return Some((q, d));
        }
        let dq: DVector<f64> = d.hessian.clone().lu().solve(&(-r))?;
        let over = (0..n)
            .map(|i| {
                let cap = if i + 2 >= n { MAX_MOVE.0 } else { MAX_MOVE.1 };
                dq[i].abs() / cap
            })
            .fold(1.0_f64, f64::max);
        for i in 0..n {
            q[i] += dq[i] / over;
        }
    }
    None
}

/// Whether `b` lies within [`MAX_MOVE`] of `a` (same modes).
fn near(a: &[f64], b: &[f64]) -> bool {
    let n = a.len();
    (0..n).all(|i| {
        let cap = if i + 2 >= n { MAX_MOVE.0 } else { MAX_MOVE.1 };
        (a[i] - b[i]).abs() <= cap
    })
}

/// The equilibrium at load `p` along `u`, continued from `cur`: tangent predictor
/// dq/dP = H⁻¹ (0, .., 0, u), then Newton. `None` when it fails or lands far away.
fn advance(g: &Gripper, cur: &Point, p: f64, u: [f64; 2]) -> Option<Point> {
    let n = cur.q.len();
    let mut b = DVector::zeros(n);
    b[n - 2] = u[0];
    b[n - 1] = u[1];
    let dp = p - cur.p;
    let mut start = cur.q.clone();
    if let Some(t) = cur.d.hessian.clone().lu().solve(&b) {
        let pred: Vec<f64> = (0..n).map(|i| cur.q[i] + dp * t[i]).collect();
        if near(&cur.q, &pred) {
            start = pred;
        }
    }
    let (q, d) = solve(g, &cur.modes, &start, [p * u[0], p * u[1]])?;
    if !near(&cur.q, &q) {
        return None;
    }
    Some(Point {
        modes: cur.modes,
        q,
        p,
        d,
    })
}

/// Switch one finger's state at `cur`'s configuration and solve again at load `p`.
fn switch(g: &Gripper, cur: &Point, side: Side, p: f64, u: [f64; 2]) -> Option<Point> {
    let (x, y) = cur.xy();
    let mut theta1 = [0.0; 2];
    for (k, s) in Side::BOTH.into_iter().enumerate() {
        theta1[k] = finger_angles(g, &cur.modes, &cur.q, s)?.0;
    }
    let k = if side == Side::Left { 0 } else { 1 };
    let f = g.finger(side);
    let mode = match cur.modes.of(side) {
        FingerMode::Free => {
            let ml = f.limit()?;
            let branch = theta1_at_limit(f, ml, side.sign() * x, y)
                .into_iter()
                .enumerate()
                .filter_map(|(i, t)| Some((i, (t? - theta1[k]).abs())))
                .min_by(|a, b| a.1.total_cmp(&b.1))?
                .0;
            FingerMode::Limit { branch }
        }
        FingerMode::Limit { .. } => FingerMode::Free,
    };
    let mut modes = cur.modes;
    match side {
        Side::Left => modes.left = mode,
        Side::Right => modes.right = mode,
    }
    let q0 = coordinates(&modes, theta1, x, y);
    let (q, d) = solve(g, &modes, &q0, [p * u[0], p * u[1]])?;
    Some(Point { modes, q, p, d })
}

/// The holding force of the grasp `e` in the direction `angle` (rad): the largest disturbance P
/// along (cos α, sin α) that the grasp withstands quasi-statically (see the module
/// documentation). For an equilibrium that is not a stable valid grasp, P = 0 with the reason
/// it fails.
pub fn holding_in_direction(g: &Gripper, e: &GripperEquilibrium, angle: f64) -> DirectionHolding {
    follow(g, e, angle, None)
}

/// The object's displacement from the grasp `e` (mm) under the disturbance P = `load` (N) along
/// (cos α, sin α), α = `angle` (rad), on the followed branch: `None` when the branch ends at a
/// smaller load (P exceeds the holding force in that direction).
pub fn displacement_under(
    g: &Gripper,
    e: &GripperEquilibrium,
    angle: f64,
    load: f64,
) -> Option<[f64; 2]> {
    let d = follow(g, e, angle, Some(load));
    ((d.force - load).abs() <= 1e-12 * load.abs().max(1.0)).then_some(d.displacement)
}

/// Follow the branch from `e` along `angle` until it ends, or until the load `target` is
/// reached (then the result's force is `target`, its reason [`EndReason::ForceCap`]).
fn follow(
    g: &Gripper,
    e: &GripperEquilibrium,
    angle: f64,
    target: Option<f64>,
) -> DirectionHolding {
    let u = [angle.cos(), angle.sin()];
    let scale = force_scale(g);
    let q0 = coordinates(&e.modes, [e.left.theta1, e.right.theta1], e.x, e.y);
    let (x0, y0) = (e.x, e.y);
    let end = |pt: &Point, reason: EndReason, finger: Option<Side>| {
        let (x, y) = pt.xy();
        DirectionHolding {
            angle,
            force: pt.p,
            reason,
            finger,
            x,
            y,
            displacement: [x - x0, y - y0],
            states: [pt.modes.left.state().name(), pt.modes.right.state().name()],
        }
    };
    let start = match solve(g, &e.modes, &q0, [0.0, 0.0]) {
        Some((q, d)) => Point {
            modes: e.modes,
            q,
            p: 0.0,
            d,
        },
        None => Point {
            modes: e.modes,
            q: q0,
            p: 0.0,
            d: e.derivatives.clone(),
        },
    };
    match assess(g, &start) {
        Check::Ok => {}
        Check::Switch(side) => return end(&start, EndReason::StateSwitch, Some(side)),
        Check::End(r, s) => return end(&start, r, s),
    }
    let mut cur = start;
    let max_step = 0.25 * scale;
    let mut step = 0.02 * scale;
    let mut failed = false;
    // The load and finger of the last state switch: a failure right after it means the switch
    // does not continue the branch.
    let mut switched: Option<(f64, Side)> = None;
    let tol = END_TOL.min(1e-6 * scale);
    for _ in 0..MAX_STEPS {
        if cur.p >= P_CAP * scale {
            return end(&cur, EndReason::ForceCap, None);
        }
        if let Some(t) = target {
            if cur.p >= t * (1.0 - 1e-14) {
                return end(&cur, EndReason::ForceCap, None);
            }
            step = step.min(t - cur.p);
        }
        let p = cur.p + step;
        let trial = advance(g, &cur, p, u);
        let check = trial.as_ref().map(|t| assess(g, t));
        if let (Some(t), Some(Check::Ok)) = (&trial, check) {
            cur = t.clone();
            if !failed {
                step = (1.5 * step).min(max_step);
            }
            failed = false;
            continue;
        }
        if step > tol {
            step *= 0.5;
            failed = true;
            continue;
        }
        // The event lies within `tol` of the current load.
        let just_switched = switched.is_some_and(|(ps, _)| cur.p - ps <= 4.0 * tol);
        match check {
            Some(Check::Switch(side)) => {
                if switched.is_some_and(|(_, s)| s == side) && just_switched {
                    return end(&cur, EndReason::StateSwitch, Some(side));
                }
                match switch(g, &cur, side, p, u) {
                    Some(next) if assess(g, &next) == Check::Ok => {
                        cur = next;
                        switched = Some((cur.p, side));
                        step = 1e-3 * scale;
                        failed = false;
                    }
                    _ => return end(&cur, EndReason::StateSwitch, Some(side)),
                }
            }
            Some(Check::End(r, s)) if !just_switched || r != EndReason::Fold => {
                return end(&cur, r, s);
            }
            _ if just_switched => {
                let side = switched.map(|(_, s)| s);
                return end(&cur, EndReason::StateSwitch, side);
            }
            _ => return end(&cur, EndReason::Fold, None),
        }
    }
    end(&cur, EndReason::ForceCap, None)
}

/// Check a number of directions: 1 to [`MAX_DIRECTIONS`].
pub fn check_directions(n: usize) -> Result<()> {
    if !(1..=MAX_DIRECTIONS).contains(&n) {
        return Err(Error::InvalidOption {
            option: "--directions".to_string(),
            value: n.to_string(),
            reason: format!("must be between 1 and {MAX_DIRECTIONS}"),
        });
    }
    Ok(())
}

/// The polar holding force of the grasp `e`: [`holding_in_direction`] for the `n` directions
/// α = 360° k / n, k = 0 .. n - 1, computed in parallel. Fails for n outside 1 ..
/// [`MAX_DIRECTIONS`].
pub fn polar_holding(g: &Gripper, e: &GripperEquilibrium, n: usize) -> Result<PolarHolding> {
    use rayon::prelude::*;
    check_directions(n)?;
    let directions = (0..n)
        .into_par_iter()
        .map(|k| holding_in_direction(g, e, TAU * k as f64 / n as f64))
        .collect();
    Ok(PolarHolding { directions })
}

/// The quality of one stable gripper grasp.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspQuality {
    /// The index of the grasp among [`super::find_gripper_equilibria`]'s equilibria (0-based).
    pub index: usize,
    /// The grasp.
    pub equilibrium: GripperEquilibrium,
    /// Its 2×2 stiffness.
    pub stiffness: Stiffness,
    /// Its holding force direction by direction.
    pub holding: PolarHolding,
}

/// The stiffness and polar holding force (`n` directions) of every stable valid grasp of the
/// gripper, in the order of [`super::find_gripper_equilibria`].
pub fn grasp_qualities(g: &Gripper, n: usize) -> Result<Vec<GraspQuality>> {
    check_directions(n)?;
    let eqs = super::find_gripper_equilibria(g);
    eqs.into_iter()
        .enumerate()
        .filter(|(_, e)| e.is_stable_grasp())
        .map(|(index, e)| {
            Ok(GraspQuality {
                index,
                stiffness: stiffness(&e),
                holding: polar_holding(g, &e, n)?,
                equilibrium: e,
            })
        })
        .collect()
}

// ---- either kind of gripper, through the relaxed force -----------------------------------------

/// The holding force in direction `angle` (rad) of a grasp of either kind of gripper
/// ([`GripperModel`]: the paper form or general fingers), followed through the relaxed force:
/// the equilibrium under the disturbance P u is where ∇V*(O) = P u (each finger relaxed with
/// the object held at O, [`GripperModel::hold`]); P is increased from 0 and O continued (a
/// tangent predictor dO/dP = K⁻¹ u and Newton's method on O with the 2×2 stiffness K), the
/// fingers relaxed from where they were at every evaluation, so that their contacts switch
/// (profiles, end corners, bounds; free and limit) as the relaxation finds them. The branch
/// ends where K stops being positive definite (a fold), a finger no longer holds the object
/// (`lost_contact`, or `over_tip` in the paper's model), a finger jumps to another
/// configuration (`state_switch`), or the object leaves the space between the proximal joints
/// (`out_of_reach`); the end is located by halving the step in P to [`END_TOL`].
pub fn holding_along<G: GripperModel>(
    g: &G,
    grasp: &HeldAt<G::Finger>,
    angle: f64,
) -> DirectionHolding {
    let u = [angle.cos(), angle.sin()];
    let scale = g.force_scale();
    let (x0, y0) = (grasp.x, grasp.y);
    let end = |h: &HeldAt<G::Finger>, p: f64, (reason, finger): (EndReason, Option<Side>)| {
        DirectionHolding {
            angle,
            force: p,
            reason,
            finger,
            x: h.x,
            y: h.y,
            displacement: [h.x - x0, h.y - y0],
            states: [
                g.state_name(Side::Left, &h.fingers[0]),
                g.state_name(Side::Right, &h.fingers[1]),
            ],
        }
    };
    if let Err(why) = admissible(g, grasp) {
        return end(grasp, 0.0, why);
    }
    let (mut cur, mut p) = (grasp.clone(), 0.0);
    let max_step = 0.25 * scale;
    let mut step = 0.02 * scale;
    let mut failed = false;
    let tol = END_TOL.min(1e-6 * scale);
    for _ in 0..MAX_STEPS {
        if p >= P_CAP * scale {
            return end(&cur, p, (EndReason::ForceCap, None));
        }
        match advance_relaxed(g, &cur, p, p + step, u) {
            Ok(next) => {
                cur = next;
                p += step;
                if !failed {
                    step = (1.5 * step).min(max_step);
                }
                failed = false;
            }
            Err(why) => {
                if step > tol {
                    step *= 0.5;
                    failed = true;
                    continue;
                }
                return end(&cur, p, why);
            }
        }
    }
    end(&cur, p, (EndReason::ForceCap, None))
}

/// Whether the relaxed point is a stable grasp the continuation may pass: K positive definite,
/// the object between the proximal joints and above the palm.
fn admissible<G: GripperModel>(
    g: &G,
    h: &HeldAt<G::Finger>,
) -> std::result::Result<(), (EndReason, Option<Side>)> {
    let (lo, hi) = g.span();
    if !(h.x > lo && h.x < hi && h.y > g.robj()) {
        return Err((EndReason::OutOfReach, None));
    }
    let k = h.stiffness;
    let tol = crate::finger::stability::NEUTRAL_TOLERANCE * k.norm();
    let e = k.symmetric_eigenvalues();
    if !(e.min() > tol) {
        return Err((EndReason::Fold, None));
    }
    Ok(())
}

/// The relaxed equilibrium at load `p` along `u` continued from `cur` (at load `p0`).
fn advance_relaxed<G: GripperModel>(
    g: &G,
    cur: &HeldAt<G::Finger>,
    p0: f64,
    p: f64,
    u: [f64; 2],
) -> std::result::Result<HeldAt<G::Finger>, (EndReason, Option<Side>)> {
    let fold = (EndReason::Fold, None);
    let scale = g.force_scale();
    let kinv = cur.stiffness.try_inverse().ok_or(fold)?;
    let load = nalgebra::Vector2::new(p * u[0], p * u[1]);
    let pred = kinv * nalgebra::Vector2::new(u[0], u[1]) * (p - p0);
    if !(pred.amax() <= MAX_MOVE.0) {
        return Err(fold);
    }
    let (mut x, mut y) = (cur.x + pred[0], cur.y + pred[1]);
    let mut from = cur.fingers.clone();
    let mut best = f64::INFINITY;
    for _ in 0..40 {
        let (lo, hi) = g.span();
        if !(x > lo && x < hi && y > g.robj()) {
            return Err((EndReason::OutOfReach, None));
        }
        let Some(h) = g.hold(x, y, Some(&from)) else {
            return Err(match g.lost(x, y, &from) {
                LostHow::OverTip(s) => (EndReason::OverTip, Some(s)),
                LostHow::LostContact(s) => (EndReason::LostContact, Some(s)),
                LostHow::Jump(s) => (EndReason::StateSwitch, Some(s)),
            });
        };
        if let Err(s) = g.continues(&cur.fingers, &h.fingers) {
            return Err((EndReason::StateSwitch, Some(s)));
        }
        let r = nalgebra::Vector2::new(h.force[0], h.force[1]) - load;
        let size = r.amax();
        if !size.is_finite() {
            return Err(fold);
        }
        // Converged, or stalled at the relaxation's own accuracy.
        if size <= 1e-10 * scale || (size <= 1e-7 * scale && size >= 0.5 * best) {
            if (h.x - cur.x).abs() > MAX_MOVE.0 || (h.y - cur.y).abs() > MAX_MOVE.0 {
                return Err(fold);
            }
            admissible(g, &h)?;
            return Ok(h);
        }
        best = best.min(size);
        let kinv = h.stiffness.try_inverse().ok_or(fold)?;
        let mut d = -(kinv * r);
        let over = d.amax() / MAX_MOVE.0;
        if over > 1.0 {
            d /= over;
        }
        x = h.x + d[0];
        y = h.y + d[1];
        from = h.fingers;
    }
    Err(fold)
}

/// [`holding_along`] for `n` directions α = 360° k / n, k = 0 .. n - 1, in parallel. Fails for
/// n outside 1 .. [`MAX_DIRECTIONS`].
pub fn polar_holding_along<G: GripperModel>(
    g: &G,
    grasp: &HeldAt<G::Finger>,
    n: usize,
) -> Result<PolarHolding> {
    use rayon::prelude::*;
    check_directions(n)?;
    let directions = (0..n)
        .into_par_iter()
        .map(|k| holding_along(g, grasp, TAU * k as f64 / n as f64))
        .collect();
    Ok(PolarHolding { directions })
}

/// The quality of one stable grasp of either kind of gripper.
#[derive(Debug, Clone, PartialEq)]
pub struct RelaxedGraspQuality<F> {
    /// The grasp (its index among the gripper's equilibria, the relaxed fingers there).
    pub grasp: GraspAt<F>,
    /// Its 2×2 stiffness d²V*/dO².
    pub stiffness: Stiffness,
    /// Its holding force direction by direction ([`holding_along`]).
    pub holding: PolarHolding,
}

/// The stiffness and polar holding force (`n` directions) of every stable valid grasp with the
/// object free ([`GripperModel::grasps`]), through the relaxed force.
pub fn relaxed_grasp_qualities<G: GripperModel>(
    g: &G,
    n: usize,
) -> Result<Vec<RelaxedGraspQuality<G::Finger>>> {
    check_directions(n)?;
    g.grasps()
        .into_iter()
        .map(|grasp| {
            Ok(RelaxedGraspQuality {
                stiffness: Stiffness::from_matrix(grasp.held.stiffness),
                holding: polar_holding_along(g, &grasp.held, n)?,
                grasp,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gripper::find_gripper_equilibria;

    fn grippers() -> Vec<Gripper> {
        let none: &[&str] = &[];
        vec![
            Gripper::symmetric(Design::default()),
            Gripper::from_sources(None, none, &["r1=12"], &["Rph=90"]).unwrap(),
            Gripper::from_sources(None, &["Rph=90", "Robj=40"], none, none).unwrap(),
            Gripper::from_sources(
                None,
                &["K=70", "theta2_0=0.4", "theta2_ml=none"],
                none,
                none,
            )
            .unwrap(),
        ]
    }

    /// The contact force from the envelope gradient along the normal equals the equilibrium
    /// solver's F2 = Fa r1 / B (the moment balance about the proximal joint, Eqs. 3, 14), and the
    /// limit rule's sign is Eq. 13's, at every equilibrium (valid or not) of several grippers.
    #[test]
    fn contact_force_and_limit_rule_agree_with_the_equilibrium_solver() {
        let mut limits = 0;
        for g in grippers() {
            for e in find_gripper_equilibria(&g) {
                let q = coordinates(&e.modes, [e.left.theta1, e.right.theta1], e.x, e.y);
                for side in Side::BOTH {
                    let at = e.finger(side);
                    let f = g.finger(side);
                    let (t1, t2) = finger_angles(&g, &e.modes, &q, side).unwrap();
                    assert!((t1 - at.theta1).abs() < 1e-9 && (t2 - at.theta2).abs() < 1e-9);
                    let xf = side.sign() * e.x;
                    let f2 = contact_force(f, e.modes.of(side), t1, t2, xf, e.y);
                    assert!(
                        (f2 - at.contact_force).abs() <= 1e-7 * at.contact_force.abs(),
                        "{side}: {f2} vs {}",
                        at.contact_force
                    );
                    if let Some(margin) = at.limit_margin
                        && margin.abs() > 1e-6
                    {
                        let p = limit_pressure(f, t1, xf, e.y).unwrap();
                        assert_eq!(p >= 0.0, margin >= 0.0, "{side}: {p} vs Eq. 13 {margin}");
                        limits += 1;
                    }
                }
            }
        }
        assert!(limits >= 4);
    }
}
