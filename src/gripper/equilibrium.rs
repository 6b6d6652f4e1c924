//! Every equilibrium of the gripper — symmetric (X = 0) and asymmetric — with each finger's
//! state, the full Hessian of V in the generalized coordinates (2×2 up to 4×4), stability and
//! validity.
//!
//! The search (see [`super::curves`] for why it is complete): a left and a right finger's
//! equilibrium curves are paired. On the pair, the left finger's height h above its joint fixes
//! the contact force F2 = Fa r1 / h (the moment balance about the proximal joint, Eqs. 3, 14),
//! hence the right finger's height μ h, μ = (Fa r1)_right / (Fa r1)_left, and each finger's
//! point on its curve. The object is in equilibrium when the two rotated configurations put it at
//! the same point, which is one equation along the pair: with S = a_left + a_right,
//! Δ = h_right - h_left and W = L0_left + L0_right (the distance between the proximal joints),
//!
//! ```text
//! g = S² + Δ² - W² = 0,  S > 0,  and then the line of action is at η = atan2(Δ, S).
//! ```
//!
//! (With equal Fa r1 the line is horizontal, η = 0, and g = 0 says X_left = X_right.) Every root
//! of g on every pair of h-monotone pieces is found by [`crate::numerics::roots::all_roots`] on exact
//! derivatives of g (implicit differentiation of the inverted right piece), along the left
//! piece's own parameter. The symmetric equilibria of identical fingers are the single-finger
//! model's, a = L0.

use std::f64::consts::PI;

use num_dual::Dual2_64;

use super::curves::{CurveKind, CurvePoint, Piece, eval, pieces};
use super::energy::{FingerMode, GripperDerivatives, Modes, gripper_hessian, inertia};
use super::{Gripper, Side};
use crate::finger::design::{Design, Phalanx};
use crate::finger::equilibrium::{JOINT_CONDITIONING, State, Violation};
use crate::finger::geometry::{ContactPoint, beyond_tip, contact_terms, theta1_at_limit};
use crate::finger::stability::{Hessian, Stability};
use crate::numerics::roots::all_roots;

/// One finger at a gripper equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct FingerAt {
    /// Which finger.
    pub side: Side,
    /// Free or against the limit.
    pub state: State,
    /// Proximal phalanx angle θ1 (rad), in the finger's own frame.
    pub theta1: f64,
    /// Distal joint angle θ2 (rad).
    pub theta2: f64,
    /// Where the object touches the distal phalanx.
    pub contact: ContactPoint,
    /// Contact force F2 (N), positive when compressive: Fa r1 / B with B the moment arm about the
    /// proximal joint (Eqs. 3, 14); at an equilibrium both fingers' are equal.
    pub contact_force: f64,
    /// Eq. 13 margin against the limit, F2 (Rph + d) sin Ψ - (r2 Fa + K (θ2ML - θ20)) (N·mm),
    /// negative when the phalanx would flex off. `None` in the free state.
    pub limit_margin: Option<f64>,
    /// Why this finger does not make a valid precision grasp; empty when it does.
    pub violations: Vec<Violation>,
}

/// One equilibrium of the gripper and its object.
#[derive(Debug, Clone, PartialEq)]
pub struct GripperEquilibrium {
    /// Object position Xobj (mm); 0 on the line of symmetry.
    pub x: f64,
    /// Object position Yobj (mm).
    pub y: f64,
    /// Angle η of the common line of action of the contact forces (rad): the left finger pushes
    /// the object along (cos η, sin η). 0 (horizontal) whenever both fingers have the same Fa r1.
    pub line_angle: f64,
    /// The left finger.
    pub left: FingerAt,
    /// The right finger.
    pub right: FingerAt,
    /// How each finger enters V (free, or which root against the limit).
    pub modes: Modes,
    /// V, its gradient and Hessian in the generalized coordinates of `modes`.
    pub derivatives: GripperDerivatives,
    /// The Hessian analysed: eigenvalues, the object's stiffness along Y (all else relaxed), and
    /// definiteness (Eq. 8) decided by [`super::energy::inertia`] with lengths in units of the
    /// finger length.
    pub hessian: Hessian,
}

impl GripperEquilibrium {
    /// One finger.
    pub fn finger(&self, side: Side) -> &FingerAt {
        match side {
            Side::Left => &self.left,
            Side::Right => &self.right,
        }
    }

    /// Both fingers' violations, without repetition, in the order of the vocabulary.
    pub fn violations(&self) -> Vec<Violation> {
        let all = [
            Violation::BeyondTip,
            Violation::LeavesLimit,
            Violation::TensileContact,
            Violation::ExceedsLimit,
            Violation::Undetermined,
        ];
        all.into_iter()
            .filter(|v| self.left.violations.contains(v) || self.right.violations.contains(v))
            .collect()
    }

    /// A valid precision grasp: no violation at either finger.
    pub fn valid(&self) -> bool {
        self.left.violations.is_empty() && self.right.violations.is_empty()
    }

    /// Positive definite Hessian (Eq. 8): stable in every coordinate, X included.
    pub fn stable(&self) -> bool {
        self.hessian.stability == Stability::Stable
    }

    /// A valid and stable precision grasp.
    pub fn is_stable_grasp(&self) -> bool {
        self.valid() && self.stable()
    }

    /// The common contact force F2 (N).
    pub fn contact_force(&self) -> f64 {
        self.left.contact_force
    }

    /// The generalized coordinates' names, in the Hessian's order.
    pub fn coordinates(&self) -> Vec<&'static str> {
        self.modes.coordinate_names()
    }
}

/// Sampling cells of g(h) on each pair of pieces, for the complete root search. The dense-scan
/// tests check that this resolution misses no equilibrium.
const PAIR_CELLS: usize = 32;

/// How far inside the ends of an overlap (in the smoothing map's parameter t) the search stays:
/// equilibria within about 2.5·10⁻¹⁰ of the overlap's width from a fold are not resolved.
const T_PAD: f64 = 1e-5;

/// Every equilibrium of the gripper in the physical domain (each finger: θ1 in (0, π), θ2 in
/// (-π, π), the contact ahead of its joint; the object above the palm, Y > Robj), by increasing
/// Y, then X. Against-the-limit configurations of two straight phalanges with equal Fa r1 form a
/// continuum, not isolated equilibria, and are not reported (as for one finger).
pub fn find_gripper_equilibria(g: &Gripper) -> Vec<GripperEquilibrium> {
    let (ml, mr) = (g.moment(Side::Left), g.moment(Side::Right));
    let mu = mr / ml;
    let tilting = (mu - 1.0).abs() > 1e-12;
    let (fl, fr) = (g.left(), g.right());
    let pl = pieces(fl, tilting);
    let pr = pieces(fr, tilting);
    let w = fl.l0() + fr.l0();
    let scale = w + fl.l1() + fl.l2() + fr.l1() + fr.l2();
    let mut out: Vec<GripperEquilibrium> = Vec::new();
    for a in &pl {
        for b in &pr {
            if !tilting && a.kind == CurveKind::LimitStraight && b.kind == CurveKind::LimitStraight
            {
                continue; // g is constant: no equilibrium, or a continuum
            }
            let (l0, l1) = a.h_range();
            let (r0, r1) = b.h_range();
            let (lo, hi) = (l0.max(r0 / mu), l1.min(r1 / mu));
            if !(hi > lo) {
                continue;
            }
            // The pair is parametrized by the left piece's own parameter s over the overlap
            // (uniform resolution even where h grows without bound), through
            // s = s0 + (s1 - s0) (1 - cos πt) / 2: at an end of the overlap that is a fold of the
            // right piece, s_R(h) and g have a square-root singularity, which this map makes
            // smooth in t.
            let (Some(s0), Some(s1)) = (a.invert(fl, lo), a.invert(fl, hi)) else {
                continue;
            };
            let span = s1 - s0;
            let s_of = |t: f64| s0 + 0.5 * span * (1.0 - (PI * t).cos());
            let residual = |t: f64| {
                let (d1, d2) = (
                    0.5 * span * PI * (PI * t).sin(),
                    0.5 * span * PI * PI * (PI * t).cos(),
                );
                let [v, g1, g2] = pair_residual(fl, fr, a, b, mu, w, s_of(t));
                [v, g1 * d1, g2 * d1 * d1 + g1 * d2]
            };
            let roots = all_roots(
                residual,
                T_PAD,
                1.0 - T_PAD,
                PAIR_CELLS,
                1e-15,
                1e-12 * w * w,
            );
            for root in roots {
                let Some(e) = build(g, a, b, mu, s_of(root.x)) else {
                    continue;
                };
                let duplicate = out.iter().any(|o| {
                    o.left.state == e.left.state
                        && o.right.state == e.right.state
                        && (o.x - e.x).abs() <= 1e-8 * scale
                        && (o.y - e.y).abs() <= 1e-8 * scale
                });
                if !duplicate {
                    out.push(e);
                }
            }
        }
    }
    out.sort_by(|p, q| p.y.total_cmp(&q.y).then(p.x.total_cmp(&q.x)));
    out
}

/// Whether both sides are the same finger on the same piece (a symmetric gripper's symmetric
/// equilibria): then the right finger sits at the left's parameter.
fn same_finger(fl: &Design, fr: &Design, a: &Piece, b: &Piece) -> bool {
    a == b && fl == fr
}

/// a and its first two derivatives with respect to h along a piece, at h(s) = target.
fn a_of_h(f: &Design, piece: &Piece, target: f64) -> Option<[f64; 3]> {
    let s = piece.invert(f, target)?;
    let p = eval(f, piece.kind, Dual2_64::from_re(s).derivative())?;
    let (a1, a2, h1, h2) = (p.a.v1, p.a.v2, p.h.v1, p.h.v2);
    Some([p.a.re, a1 / h1, (a2 * h1 - a1 * h2) / (h1 * h1 * h1)])
}

/// g = S² + Δ² - W² and its first two derivatives with respect to the left piece's parameter s
/// (mm², mm²/s, mm²/s²), the right finger at height μ h_left(s).
fn pair_residual(
    fl: &Design,
    fr: &Design,
    a: &Piece,
    b: &Piece,
    mu: f64,
    w: f64,
    s: f64,
) -> [f64; 3] {
    let Some(l) = eval(fl, a.kind, Dual2_64::from_re(s).derivative()) else {
        return [f64::NAN; 3];
    };
    let (h, h1, h2) = (l.h.re, l.h.v1, l.h.v2);
    // S(s) = a_left(s) + a_right(μ h(s)), Δ(s) = (μ - 1) h(s). The same finger on the same
    // piece on both sides sits at the same parameter: S = 2 a(s), without inverting h (which
    // loses precision where h is nearly flat).
    let sv = if same_finger(fl, fr, a, b) {
        [2.0 * l.a.re, 2.0 * l.a.v1, 2.0 * l.a.v2]
    } else {
        let Some(r) = a_of_h(fr, b, mu * h) else {
            return [f64::NAN; 3];
        };
        [
            l.a.re + r[0],
            l.a.v1 + mu * h1 * r[1],
            l.a.v2 + mu * h2 * r[1] + mu * mu * h1 * h1 * r[2],
        ]
    };
    let d = [(mu - 1.0) * h, (mu - 1.0) * h1, (mu - 1.0) * h2];
    [
        sv[0] * sv[0] + d[0] * d[0] - w * w,
        2.0 * (sv[0] * sv[1] + d[0] * d[1]),
        2.0 * (sv[1] * sv[1] + sv[0] * sv[2] + d[1] * d[1] + d[0] * d[2]),
    ]
}

/// The equilibrium at parameter `s` of the left piece of the pair (a, b), if it lies in the
/// physical domain.
fn build(g: &Gripper, a: &Piece, b: &Piece, mu: f64, s: f64) -> Option<GripperEquilibrium> {
    let (fl, fr) = (g.left(), g.right());
    let cl = eval(fl, a.kind, s)?;
    let sr = if same_finger(fl, fr, a, b) {
        s
    } else {
        b.invert(fr, mu * cl.h)?
    };
    let cr = eval(fr, b.kind, sr)?;
    let sum = cl.a + cr.a;
    let delta = cr.h - cl.h;
    if !(sum > 0.0) {
        return None;
    }
    let eta = delta.atan2(sum);
    let (sn, cs) = eta.sin_cos();
    let x = -fl.l0() + cl.a * cs - cl.h * sn;
    let y = cl.a * sn + cl.h * cs;
    if !(y > g.robj()) {
        return None;
    }
    let mut left = finger_at(fl, Side::Left, a.kind, &cl, eta, g.moment(Side::Left))?;
    let mut right = finger_at(fr, Side::Right, b.kind, &cr, -eta, g.moment(Side::Right))?;
    // A free finger's contact at its distal joint, where the contact's closed form loses its
    // digits (as for the single finger, JOINT_CONDITIONING): no verdict.
    let mut near_joint = false;
    for (f, at, xo) in [(fl, &mut left, x), (fr, &mut right, -x)] {
        if at.state == State::Free
            && contact_terms(f, at.theta1, xo, y).rounding > JOINT_CONDITIONING
        {
            at.violations.push(Violation::Undetermined);
            near_joint = true;
        }
    }
    let mode = |f: &Design, at: &FingerAt, xo: f64| -> Option<FingerMode> {
        match at.state {
            State::Free => Some(FingerMode::Free),
            State::Limit => {
                let ml = f.limit()?;
                let branch = theta1_at_limit(f, ml, xo, y)
                    .into_iter()
                    .enumerate()
                    .filter_map(|(i, t)| Some((i, (t? - at.theta1).abs())))
                    .min_by(|p, q| p.1.total_cmp(&q.1))?
                    .0;
                Some(FingerMode::Limit { branch })
            }
        }
    };
    let modes = Modes {
        left: mode(fl, &left, x)?,
        right: mode(fr, &right, -x)?,
    };
    let mut q = Vec::with_capacity(4);
    if modes.left == FingerMode::Free {
        q.push(left.theta1);
    }
    if modes.right == FingerMode::Free {
        q.push(right.theta1);
    }
    q.extend([x, y]);
    let (derivatives, mut hessian) = gripper_hessian(g, &modes, &q)?;
    if near_joint {
        hessian = Hessian::undetermined(hessian.matrix);
    }
    // Definiteness with lengths in units of the finger length (see `inertia`): robust where a
    // diagonal entry vanishes, as ∂²V/∂Y² does for straight phalanges.
    let length = 0.5 * (fl.l1() + fl.l2() + fr.l1() + fr.l2());
    if hessian.determined() {
        hessian.stability = match inertia(&derivatives.hessian, length) {
            (0, 0, _) => Stability::Stable,
            (0, _, _) => Stability::Neutral,
            _ => Stability::Unstable,
        };
    }
    Some(GripperEquilibrium {
        x,
        y,
        line_angle: eta,
        left,
        right,
        modes,
        derivatives,
        hessian,
    })
}

/// One finger's configuration at the equilibrium: its curve point rotated by `rot` (the line's
/// angle, mirrored for the right finger), checked against the physical domain and classified.
fn finger_at(
    f: &Design,
    side: Side,
    kind: CurveKind,
    c: &CurvePoint<f64>,
    rot: f64,
    moment: f64,
) -> Option<FingerAt> {
    let theta1 = c.theta1 + rot;
    let theta2 = c.theta2;
    if !(theta1 > 0.0 && theta1 < PI && theta2 > -PI && theta2 < PI) {
        return None;
    }
    let contact = match (c.psi, f.phalanx()) {
        (Some(psi), Phalanx::Curved { radius }) => {
            if !(psi > 0.0 && psi < PI) {
                return None;
            }
            ContactPoint {
                psi: Some(psi),
                along: radius * psi.sin(),
            }
        }
        _ => {
            if !(c.arm > 0.0) {
                return None;
            }
            ContactPoint {
                psi: None,
                along: c.arm,
            }
        }
    };
    let state = kind.state();
    let contact_force = moment / c.h;
    let mut violations = Vec::new();
    if beyond_tip(f, &contact) {
        violations.push(Violation::BeyondTip);
    }
    let limit_margin = match state {
        State::Limit => {
            let margin = contact_force * c.arm - f.distal_torque(theta2); // Eq. 13
            if margin < 0.0 {
                violations.push(Violation::LeavesLimit);
            }
            Some(margin)
        }
        State::Free => None,
    };
    if !(contact_force > 0.0) {
        violations.push(Violation::TensileContact);
    }
    if state == State::Free && f.limit().is_some_and(|ml| theta2 > ml) {
        violations.push(Violation::ExceedsLimit);
    }
    Some(FingerAt {
        side,
        state,
        theta1,
        theta2,
        contact,
        contact_force,
        limit_margin,
        violations,
    })
}
