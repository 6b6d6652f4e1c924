//! Every precision-grasp equilibrium of one finger and its object on the line of symmetry, in
//! the free state and against the mechanical limit, with its stability and validity.
//!
//! At an equilibrium the object feels no force along y, so the contact normal is horizontal
//! (Eq. 9, Ψ = α). With the object on x = 0 this leaves a one-parameter family of finger
//! configurations, the *equilibrium curve*, which for a curved phalanx is parametrized by Ψ:
//!
//! L1 cos θ1 = L0 - Robj - d + 2 (Rph + d) sin²(Ψ/2),  θ2 = Ψ + π/2 - θ1,
//! Y = L1 sin θ1 + (Rph + d) sin Ψ.
//!
//! Free-state equilibria are the points of the curve where the finger's torques balance
//! (Eqs. 10-11, 16): (r2 Fa + K (θ2 - θ20)) ((Rph + d) sin Ψ + L1 sin θ1) = Fa r1 (Rph + d) sin Ψ.
//! Limit equilibria are the points where θ2 = θ2ML: A cos θ1 + B sin θ1 = Rph - Robj + L0, with
//! A = L1 + (Rph + d) sin θ2ML and B = (Rph + d) cos θ2ML. A straight phalanx is vertical at
//! equilibrium (φ = π/2, Eq. 5); it has no isolated equilibrium against the limit.
//!
//! The physical domain: θ1 in (0, π), θ2 in (-π, π), Ψ in (0, π) or p > 0 (the contact ahead of
//! the joint), and Y > Robj (the object above the palm). Every equilibrium in it is reported,
//! valid or not; [`Violation`] says why an invalid one is not a precision grasp.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::Matrix1;
use num_dual::{Dual2_64, DualNum};
use serde::Serialize;

use crate::finger::design::{Design, Phalanx};
use crate::finger::energy::{free_derivatives, limit_derivatives};
use crate::finger::geometry::{ContactPoint, beyond_tip, theta1_at_limit};
use crate::finger::stability::{Hessian, Stability};
use crate::numerics::roots::all_roots;

/// Whether the distal phalanx rests against its mechanical limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum State {
    /// θ2 is free; generalized coordinates (θ1, Y).
    Free,
    /// θ2 = θ2ML; the only coordinate is Y.
    Limit,
}

impl State {
    /// The JSON name.
    pub fn name(self) -> &'static str {
        match self {
            State::Free => "free",
            State::Limit => "limit",
        }
    }
}

/// Why an equilibrium is not a valid precision grasp.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Violation {
    /// The contact lies beyond the tip of the distal phalanx (Eq. 12).
    BeyondTip,
    /// Against the limit, the contact does not press the phalanx onto it: it would flex off
    /// (Eq. 13 fails).
    LeavesLimit,
    /// The contact force is not compressive (F2 <= 0).
    TensileContact,
    /// A free-state equilibrium with θ2 > θ2ML, which the limit makes unreachable.
    ExceedsLimit,
}

impl Violation {
    /// The JSON name.
    pub fn name(self) -> &'static str {
        match self {
            Violation::BeyondTip => "beyond_tip",
            Violation::LeavesLimit => "leaves_limit",
            Violation::TensileContact => "tensile_contact",
            Violation::ExceedsLimit => "exceeds_limit",
        }
    }
}

/// One equilibrium of finger and object.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium {
    /// Free or against the limit.
    pub state: State,
    /// Object position Yobj (mm).
    pub y: f64,
    /// Proximal phalanx angle θ1 (rad).
    pub theta1: f64,
    /// Distal joint angle θ2 (rad).
    pub theta2: f64,
    /// Where the object touches the distal phalanx.
    pub contact: ContactPoint,
    /// Contact force F2 (N), positive when compressive (Eq. 14 against the limit, Eq. 16 free).
    pub contact_force: f64,
    /// Eq. 13 margin against the limit, F2 (Rph + d) sin Ψ - (r2 Fa + K (θ2ML - θ20)) (N·mm):
    /// negative when the phalanx would flex off. `None` in the free state.
    pub limit_margin: Option<f64>,
    /// The Hessian of V in the state's generalized coordinates, and what it says.
    pub hessian: Hessian,
    /// Why it is not a valid precision grasp; empty when it is one.
    pub violations: Vec<Violation>,
}

impl Equilibrium {
    /// A valid precision grasp: no violation.
    pub fn valid(&self) -> bool {
        self.violations.is_empty()
    }

    /// A stable equilibrium (positive definite Hessian, Eq. 8).
    pub fn stable(&self) -> bool {
        self.hessian.stability == Stability::Stable
    }

    /// A valid and stable precision grasp.
    pub fn is_stable_grasp(&self) -> bool {
        self.valid() && self.stable()
    }
}

/// Sampling cells of the equilibrium curve for the complete root search. The dense-scan tests
/// check that this resolution misses no equilibrium on random designs.
const CURVE_CELLS: usize = 48;

/// Every equilibrium of the design in the physical domain, by increasing Y.
pub fn find_equilibria(f: &Design) -> Vec<Equilibrium> {
    let mut out = free_equilibria(f);
    out.extend(limit_equilibria(f));
    out.sort_by(|a, b| a.y.total_cmp(&b.y));
    out
}

/// The free-state equilibria alone (unsorted). They do not depend on θ2ML except through the
/// `exceeds_limit` violation, which [`with_limit`] re-evaluates for another limit.
pub fn free_equilibria(f: &Design) -> Vec<Equilibrium> {
    match f.phalanx() {
        Phalanx::Curved { radius } => free_curved(f, radius),
        Phalanx::Straight => free_straight(f).into_iter().collect(),
    }
}

/// The equilibria against the mechanical limit alone (none without a limit, none for a
/// straight phalanx).
pub fn limit_equilibria(f: &Design) -> Vec<Equilibrium> {
    match (f.phalanx(), f.limit()) {
        (Phalanx::Curved { radius }, Some(ml)) => limit_curved(f, radius, ml),
        _ => Vec::new(),
    }
}

/// The equilibria against a mechanical limit at θ2 = `ml` (rad), whatever the design's own
/// limit: what [`limit_equilibria`] finds for the design with θ2ML = `ml` (the limit enters
/// the model only there and in `exceeds_limit`). `ml` must lie in (-π, π).
pub fn limit_equilibria_at(f: &Design, ml: f64) -> Vec<Equilibrium> {
    match f.phalanx() {
        Phalanx::Curved { radius } if ml.abs() < PI => limit_curved(f, radius, ml),
        _ => Vec::new(),
    }
}

/// Free-state equilibria found for one limit, re-classified for another (`None`: no limit).
pub fn with_limit(free: &[Equilibrium], limit: Option<f64>) -> Vec<Equilibrium> {
    free.iter()
        .map(|e| {
            let mut e = e.clone();
            e.violations.retain(|v| *v != Violation::ExceedsLimit);
            if limit.is_some_and(|ml| e.theta2 > ml) {
                e.violations.push(Violation::ExceedsLimit);
            }
            e
        })
        .collect()
}

/// A point of the equilibrium curve (curved phalanx) at contact angle Ψ.
#[derive(Debug, Clone)]
pub struct CurvePoint<D> {
    /// θ1 (rad).
    pub theta1: D,
    /// θ2 (rad).
    pub theta2: D,
    /// Yobj (mm).
    pub y: D,
    /// (Rph + d) sin Ψ (mm): the lever arm of the contact force about the distal joint.
    pub arm: D,
}

/// The point of the equilibrium curve at Ψ, `None` where cos θ1 leaves (-1, 1).
pub fn curve_point<D: DualNum<Primitive = f64>>(
    f: &Design,
    radius: f64,
    psi: D,
) -> Option<CurvePoint<D>> {
    let half = (psi.clone() * 0.5).sin();
    let cos_t1 =
        (half.clone() * half * (2.0 * (radius + f.d())) + (f.l0() - f.robj() - f.d())) / f.l1();
    if !(cos_t1.re().abs() < 1.0) {
        return None;
    }
    let theta1 = cos_t1.acos();
    let theta2 = psi.clone() - theta1.clone() + FRAC_PI_2;
    let arm = psi.sin() * (radius + f.d());
    let y = theta1.sin() * f.l1() + arm.clone();
    Some(CurvePoint {
        theta1,
        theta2,
        y,
        arm,
    })
}

/// The finger's torque balance on the equilibrium curve, divided by Fa r1 (mm): zero at a
/// free-state equilibrium (Eqs. 10, 11 and 16 combined).
pub fn torque_residual<D: DualNum<Primitive = f64>>(f: &Design, p: &CurvePoint<D>) -> D {
    let tau2 = (p.theta2.clone() - f.theta2_0()) * f.k() + f.r2() * f.fa();
    let lever = p.arm.clone() + p.theta1.clone().sin() * f.l1();
    (tau2 * lever) / (f.fa() * f.r1()) - p.arm.clone()
}

/// The range of Ψ over which the equilibrium curve exists (θ1 in (0, π), Ψ in (0, π)).
pub fn curve_domain(f: &Design, radius: f64) -> Option<(f64, f64)> {
    // 1 - cos Ψ = v must give cos θ1 = (e + (Rph + d) v) / L1 in (-1, 1), e = L0 - Robj - d.
    let e = f.l0() - f.robj() - f.d();
    let v_lo = ((-f.l1() - e) / (radius + f.d())).max(0.0);
    let v_hi = ((f.l1() - e) / (radius + f.d())).min(2.0);
    if !(v_lo < v_hi) {
        return None;
    }
    // Ψ = acos(1 - v) = 2 asin(sqrt(v / 2)), exact for small v.
    let psi = |v: f64| 2.0 * (0.5 * v).sqrt().min(1.0).asin();
    Some((psi(v_lo), psi(v_hi)))
}

fn in_domain(f: &Design, theta1: f64, theta2: f64, y: f64) -> bool {
    theta1 > 0.0 && theta1 < PI && theta2 > -PI && theta2 < PI && y > f.robj()
}

fn free_curved(f: &Design, radius: f64) -> Vec<Equilibrium> {
    let Some((lo, hi)) = curve_domain(f, radius) else {
        return Vec::new();
    };
    // Stay a hair inside the open interval, where the curve's derivatives are finite.
    let pad = 1e-10 * (hi - lo);
    let (lo, hi) = (lo + pad, hi - pad);
    let residual = |psi: f64| -> [f64; 3] {
        let x = Dual2_64::from_re(psi).derivative();
        match curve_point(f, radius, x) {
            Some(p) => {
                let r = torque_residual(f, &p);
                [r.re, r.v1, r.v2]
            }
            None => [f64::NAN; 3],
        }
    };
    let scale = f.l1() + f.l2();
    all_roots(residual, lo, hi, CURVE_CELLS, 1e-14, 1e-12 * scale)
        .into_iter()
        .filter_map(|root| {
            let p = curve_point(f, radius, root.x)?;
            let cp = ContactPoint {
                psi: Some(root.x),
                along: radius * root.x.sin(),
            };
            classify_free(f, p.theta1, p.theta2, p.y, cp, p.arm)
        })
        .collect()
}

fn free_straight(f: &Design) -> Option<Equilibrium> {
    // Eq. 5 generalized: the phalanx vertical, x-contact fixes θ1, the torque balance fixes p.
    let cos_t1 = (f.l0() - f.d() - f.robj()) / f.l1();
    if !(cos_t1.abs() < 1.0) {
        return None;
    }
    let theta1 = cos_t1.acos();
    let theta2 = FRAC_PI_2 - theta1;
    let tau2 = f.distal_torque(theta2);
    let p = tau2 * f.l1() * theta1.sin() / (f.fa() * f.r1() - tau2);
    if !(p > 0.0 && p.is_finite()) {
        return None;
    }
    let y = f.l1() * theta1.sin() + p;
    let cp = ContactPoint {
        psi: None,
        along: p,
    };
    classify_free(f, theta1, theta2, y, cp, p)
}

fn classify_free(
    f: &Design,
    theta1: f64,
    theta2: f64,
    y: f64,
    contact: ContactPoint,
    arm: f64,
) -> Option<Equilibrium> {
    if !in_domain(f, theta1, theta2, y) {
        return None;
    }
    let d = free_derivatives(f, theta1, 0.0, y)?;
    let contact_force = f.distal_torque(theta2) / arm; // Eq. 16
    let mut violations = Vec::new();
    if beyond_tip(f, &contact) {
        violations.push(Violation::BeyondTip);
    }
    if !(contact_force > 0.0) {
        violations.push(Violation::TensileContact);
    }
    if f.limit().is_some_and(|ml| theta2 > ml) {
        violations.push(Violation::ExceedsLimit);
    }
    Some(Equilibrium {
        state: State::Free,
        y,
        theta1,
        theta2,
        contact,
        contact_force,
        limit_margin: None,
        hessian: Hessian::from_matrix(d.hessian),
        violations,
    })
}

/// The roots θ1 of A cos θ1 + B sin θ1 = Rph - Robj + L0 (the x-projection of Eq. 6 with
/// θ2 = θ2ML and Ψ = α), polished by Newton steps on the cancellation-free form
/// L1 cos θ1 - 2 (Rph + d) sin²(Ψ/2) = L0 - Robj - d.
pub fn limit_roots(f: &Design, radius: f64, ml: f64) -> Vec<f64> {
    let rd = radius + f.d();
    let (a, b) = (f.l1() + rd * ml.sin(), rd * ml.cos());
    let m = a.hypot(b);
    let ratio = (radius - f.robj() + f.l0()) / m;
    if !(ratio.abs() <= 1.0) {
        return Vec::new();
    }
    let gamma = b.atan2(a);
    let delta = ratio.acos();
    let e = f.l0() - f.robj() - f.d();
    let h = |t: f64| {
        let half = 0.5 * (t + ml - FRAC_PI_2);
        let s = half.sin();
        let value = f.l1() * t.cos() - 2.0 * rd * s * s - e;
        let slope = -f.l1() * t.sin() - 2.0 * rd * s * half.cos();
        (value, slope)
    };
    let mut roots = Vec::with_capacity(2);
    for start in [gamma - delta, gamma + delta] {
        let mut t = start;
        for _ in 0..3 {
            let (v, s) = h(t);
            let step = if s != 0.0 { v / s } else { 0.0 };
            t -= step;
            if step.abs() <= 1e-15 * (1.0 + t.abs()) {
                break;
            }
        }
        roots.push(crate::finger::geometry::wrap(t));
    }
    if delta.abs() < 1e-15 {
        roots.pop(); // a tangency: one root, not two
    }
    roots
}

/// A root of the limit equilibrium condition in the physical domain, with what decides its
/// validity (the cheap part: no derivatives yet).
struct LimitPoint {
    theta1: f64,
    y: f64,
    contact: ContactPoint,
    contact_force: f64,
    margin: f64,
    violations: Vec<Violation>,
}

fn limit_points(f: &Design, radius: f64, ml: f64) -> impl Iterator<Item = LimitPoint> + '_ {
    let rd = radius + f.d();
    limit_roots(f, radius, ml)
        .into_iter()
        .filter_map(move |theta1| {
            let psi = theta1 + ml - FRAC_PI_2;
            if !(psi > 0.0 && psi < PI) {
                return None;
            }
            let arm = rd * psi.sin();
            let y = f.l1() * theta1.sin() + arm;
            if !in_domain(f, theta1, ml, y) {
                return None;
            }
            let contact = ContactPoint {
                psi: Some(psi),
                along: radius * psi.sin(),
            };
            // Eq. 14: F2 from the moment balance about the proximal joint; cos(Ψ - θ2) = sin θ1.
            let contact_force = f.r1() * f.fa() / (arm + f.l1() * theta1.sin());
            let margin = contact_force * arm - f.distal_torque(ml); // Eq. 13
            let mut violations = Vec::new();
            if beyond_tip(f, &contact) {
                violations.push(Violation::BeyondTip);
            }
            if margin < 0.0 {
                violations.push(Violation::LeavesLimit);
            }
            if !(contact_force > 0.0) {
                violations.push(Violation::TensileContact);
            }
            Some(LimitPoint {
                theta1,
                y,
                contact,
                contact_force,
                margin,
                violations,
            })
        })
}

/// d²V/dY² (N/mm) against the limit at the point, on the root of the contact condition that is
/// its θ1.
fn limit_stiffness(f: &Design, ml: f64, p: &LimitPoint) -> Option<f64> {
    let branch = nearest_branch(f, ml, p.y, p.theta1)?;
    let (_, _, d2v) = limit_derivatives(f, ml, branch, 0.0, p.y)?;
    Some(d2v)
}

fn limit_curved(f: &Design, radius: f64, ml: f64) -> Vec<Equilibrium> {
    limit_points(f, radius, ml)
        .filter_map(|p| {
            let d2v = limit_stiffness(f, ml, &p)?;
            Some(Equilibrium {
                state: State::Limit,
                y: p.y,
                theta1: p.theta1,
                theta2: ml,
                contact: p.contact,
                contact_force: p.contact_force,
                limit_margin: Some(p.margin),
                hessian: Hessian::from_matrix(Matrix1::new(d2v)),
                violations: p.violations,
            })
        })
        .collect()
}

/// Whether the design with its limit at θ2 = `ml` has a valid stable equilibrium against it:
/// [`limit_equilibria_at`] reduced to a yes or no, without building the equilibria.
pub fn has_limit_grasp(f: &Design, ml: f64) -> bool {
    match f.phalanx() {
        Phalanx::Curved { radius } if ml.abs() < PI => limit_points(f, radius, ml).any(|p| {
            p.violations.is_empty() && limit_stiffness(f, ml, &p).is_some_and(|k| k > 0.0)
        }),
        _ => false,
    }
}

/// Which root of [`theta1_at_limit`] at (0, y) is θ1.
pub fn nearest_branch(f: &Design, ml: f64, y: f64, theta1: f64) -> Option<usize> {
    theta1_at_limit(f, ml, 0.0, y)
        .into_iter()
        .enumerate()
        .filter_map(|(i, t)| Some((i, (t? - theta1).abs())))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}
