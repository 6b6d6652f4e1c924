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
//! The horizontal contact normal can point either way ([`Facing`]): toward the line of symmetry,
//! the arc's centre beyond the object (the paper's case, a pinch), or away from it, the arc's
//! centre between the finger and the object (the finger curled past the object, pulling it
//! away from the other finger: always a tensile contact). Both families are searched.
//!
//! The physical domain: θ1 in (0, π), θ2 wrapped into (-π, π], Ψ in (0, π) or p > 0 (the contact
//! ahead of the joint), and Y > Robj (the object above the palm). Every equilibrium in it is
//! reported, valid or not; [`Violation`] says why an invalid one is not a precision grasp. An
//! equilibrium whose Hessian or contact force cannot be computed is reported too, with the
//! violation `undetermined` and no stability verdict.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::Matrix1;
use num_dual::{Dual2_64, DualNum};
use serde::Serialize;

use crate::finger::design::{Design, Phalanx};
use crate::finger::energy::{free_derivatives, limit_derivatives};
use crate::finger::geometry::{
    ContactPoint, beyond_tip, contact_conditioning, theta1_at_limit, wrap,
};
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
    /// The Hessian or the contact force could not be computed (NaN or infinite): the model
    /// degenerates here, and the equilibrium earns no verdict.
    Undetermined,
}

impl Violation {
    /// The JSON name.
    pub fn name(self) -> &'static str {
        match self {
            Violation::BeyondTip => "beyond_tip",
            Violation::LeavesLimit => "leaves_limit",
            Violation::TensileContact => "tensile_contact",
            Violation::ExceedsLimit => "exceeds_limit",
            Violation::Undetermined => "undetermined",
        }
    }
}

/// One equilibrium of finger and object.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium {
    /// Free or against the limit.
    pub state: State,
    /// Which way the contact normal points: a pinch toward the line of symmetry, or away.
    pub facing: Facing,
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

/// Which way the horizontal contact normal points at an equilibrium: the direction of the force
/// the left finger exerts on the object.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Facing {
    /// Toward the line of symmetry (+x): the arc's centre lies beyond the object and the finger
    /// pinches it against the other finger (Ψ = α, the paper's equilibria).
    Pinch,
    /// Away from the line of symmetry (-x): the arc's centre lies between the finger and the
    /// object (Ψ = α ± π); the contact is tensile wherever the proximal torque balances.
    Away,
}

impl Facing {
    /// Both families.
    pub const ALL: [Facing; 2] = [Facing::Pinch, Facing::Away];

    /// +1 for a pinch, -1 away: the sign of the contact normal's x component.
    pub fn sign(self) -> f64 {
        match self {
            Facing::Pinch => 1.0,
            Facing::Away => -1.0,
        }
    }

    /// α - Ψ (rad): 0 for a pinch, π away.
    fn offset(self) -> f64 {
        match self {
            Facing::Pinch => 0.0,
            Facing::Away => PI,
        }
    }
}

/// Free-state equilibria whose contact's closed form loses more than this (the relative rounding
/// of the margin of contact, [`contact_conditioning`]) are `undetermined`: near the distal joint the
/// contact's two mirror-image branches meet and the (θ1, Y) Hessian loses its digits (a
/// gradient error of about 1e-2 of it was measured: 3e-6 at 2.5e-4, Ψ = 4e-6 on Rph 30 mm).
/// It is about Ψ < 3e-5 on the paper's finger; a very flat arc (Rph 1e7 mm) passes it
/// everywhere near the joint.
pub const JOINT_CONDITIONING: f64 = 1e-6;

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
    // Facing away, the proximal balance τ2 Y = Fa r1 σ arm (Y > 0, σ arm < 0) needs a negative
    // distal torque τ2 = r2 Fa + K (θ2 - θ20), impossible when even θ2 = -π leaves it positive.
    let away_possible = f.distal_torque(-PI) < 0.0;
    Facing::ALL
        .into_iter()
        .filter(|facing| *facing == Facing::Pinch || away_possible)
        .flat_map(|facing| match f.phalanx() {
            Phalanx::Curved { radius } => free_curved(f, radius, facing),
            Phalanx::Straight => free_straight(f, facing).into_iter().collect(),
        })
        .collect()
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
    /// The contact's height above the distal joint, ±(Rph + d) sin Ψ (mm), positive for a
    /// pinch: the signed lever arm of the horizontal contact force about the distal joint.
    pub arm: D,
}

/// The point of the pinch family's equilibrium curve at Ψ (see [`curve_point_facing`]).
pub fn curve_point<D: DualNum<Primitive = f64>>(
    f: &Design,
    radius: f64,
    psi: D,
) -> Option<CurvePoint<D>> {
    curve_point_facing(f, radius, Facing::Pinch, psi)
}

/// The point of the equilibrium curve of one [`Facing`] at Ψ, `None` where cos θ1 leaves
/// (-1, 1). With σ = ±1 the sign of the facing, the arc's centre at x = σ (Rph - Robj) gives
/// L1 cos θ1 = L0 - σ (Robj + d) + 2 σ (Rph + d) sin²(Ψ/2), and θ2 = Ψ - (α - Ψ) + π/2 - θ1
/// wrapped into (-π, π], Y = L1 sin θ1 + σ (Rph + d) sin Ψ.
pub fn curve_point_facing<D: DualNum<Primitive = f64>>(
    f: &Design,
    radius: f64,
    facing: Facing,
    psi: D,
) -> Option<CurvePoint<D>> {
    let sigma = facing.sign();
    let half = (psi.clone() * 0.5).sin();
    let cos_t1 = (half.clone() * half * (2.0 * sigma * (radius + f.d()))
        + (f.l0() - sigma * (f.robj() + f.d())))
        / f.l1();
    if !(cos_t1.re().abs() < 1.0) {
        return None;
    }
    let theta1 = cos_t1.acos();
    let theta2 = wrap(psi.clone() - theta1.clone() + (FRAC_PI_2 - facing.offset()));
    let arm = psi.sin() * (sigma * (radius + f.d()));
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

/// The range of Ψ over which the pinch family's equilibrium curve exists (θ1 in (0, π),
/// Ψ in (0, π)); see [`curve_domain_facing`].
pub fn curve_domain(f: &Design, radius: f64) -> Option<(f64, f64)> {
    curve_domain_facing(f, radius, Facing::Pinch)
}

/// The range of Ψ over which the equilibrium curve of one [`Facing`] exists (θ1 in (0, π),
/// Ψ in (0, π)).
pub fn curve_domain_facing(f: &Design, radius: f64, facing: Facing) -> Option<(f64, f64)> {
    // 1 - cos Ψ = v must give cos θ1 = (e + σ (Rph + d) v) / L1 in (-1, 1),
    // e = L0 - σ (Robj + d).
    let sigma = facing.sign();
    let e = f.l0() - sigma * (f.robj() + f.d());
    let (a, b) = (
        sigma * (-f.l1() - e) / (radius + f.d()),
        sigma * (f.l1() - e) / (radius + f.d()),
    );
    let v_lo = a.min(b).max(0.0);
    let v_hi = a.max(b).min(2.0);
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

fn free_curved(f: &Design, radius: f64, facing: Facing) -> Vec<Equilibrium> {
    let Some((lo, hi)) = curve_domain_facing(f, radius, facing) else {
        return Vec::new();
    };
    // Stay a hair inside the open interval, where the curve's derivatives are finite. The hair
    // must be thinner than the closest equilibria come to θ1 = 0 (with r2 within 1e-5 of r1,
    // θ1 ~ 1e-5 rad, i.e. Ψ within 1e-10 of the end), and θ1 ~ sqrt(end - Ψ) stays resolvable.
    let pad = 1e-14 * (hi - lo).max(1.0);
    let (lo, hi) = (lo + pad, hi - pad);
    let scale = f.l1() + f.l2();
    // θ2 is wrapped into (-π, π], so where the unwrapped angle θ2u crosses ±π (the distal
    // phalanx folded flat back onto the proximal one) the spring torque jumps. Each piece between
    // such folds is searched on its own, with one wrap for the whole piece (θ2 = θ2u - shift),
    // so that the residual is continuous on it and a jump never passes for a root; a root whose
    // θ2 then lies outside (-π, π) belongs to no piece's domain and is dropped by `in_domain`.
    let offset = FRAC_PI_2 - facing.offset();
    let point = |psi: Dual2_64, shift: f64| {
        curve_point_facing(f, radius, facing, psi).map(|mut p| {
            p.theta2 = psi + offset - shift - p.theta1;
            p
        })
    };
    let fold = if facing == Facing::Pinch { PI } else { -PI };
    let folded = |psi: f64| -> [f64; 3] {
        match point(Dual2_64::from_re(psi).derivative(), fold) {
            Some(p) => [p.theta2.re, p.theta2.v1, p.theta2.v2],
            None => [f64::NAN; 3],
        }
    };
    // θ1 falls along the pinch curve and rises along the other (cos θ1 is monotone in Ψ), so
    // the unwrapped θ2 = Ψ + π/2 - θ1 (pinch) stays below hi - θ1(hi) + π/2, and
    // θ2 = Ψ - π/2 - θ1 (away) above lo - θ1(hi) - π/2: where that bound keeps it inside
    // (-π, π) there is no fold to look for.
    let theta1_hi = curve_point_facing(f, radius, facing, hi).map_or(0.0, |p| p.theta1);
    let may_fold = match facing {
        Facing::Pinch => hi - theta1_hi + FRAC_PI_2 >= PI,
        Facing::Away => lo - theta1_hi - FRAC_PI_2 <= -PI,
    };
    let mut ends = vec![lo];
    if may_fold {
        ends.extend(
            all_roots(folded, lo, hi, CURVE_CELLS, 1e-14, 1e-12)
                .into_iter()
                .map(|r| r.x),
        );
    }
    ends.push(hi);
    ends.windows(2)
        .flat_map(|w| {
            let mid = 0.5 * (w[0] + w[1]);
            let unwrapped = point(Dual2_64::from_re(mid), 0.0).map_or(0.0, |p| p.theta2.re);
            let shift = unwrapped - wrap(unwrapped);
            let residual = move |psi: f64| -> [f64; 3] {
                match point(Dual2_64::from_re(psi).derivative(), shift) {
                    Some(p) => {
                        let r = torque_residual(f, &p);
                        [r.re, r.v1, r.v2]
                    }
                    None => [f64::NAN; 3],
                }
            };
            all_roots(residual, w[0], w[1], CURVE_CELLS, 1e-14, 1e-12 * scale)
                .into_iter()
                .map(move |root| (root, shift))
        })
        .filter_map(|(root, shift)| {
            let p = curve_point_facing(f, radius, facing, root.x)?;
            let theta2 = root.x + offset - shift - p.theta1;
            let cp = ContactPoint {
                psi: Some(root.x),
                along: radius * root.x.sin(),
            };
            classify_free(
                f,
                facing,
                p.theta1,
                theta2,
                p.y,
                cp,
                (radius + f.d()) * root.x.sin(),
            )
        })
        .collect()
}

fn free_straight(f: &Design, facing: Facing) -> Option<Equilibrium> {
    // Eq. 5 generalized: the phalanx vertical (φ = σ π/2: pointing up for a pinch, down when
    // facing away), the x-contact fixes θ1, the torque balance
    // τ2 (σ p + L1 sin θ1) = Fa r1 σ p fixes p.
    let sigma = facing.sign();
    let cos_t1 = (f.l0() - sigma * (f.d() + f.robj())) / f.l1();
    if !(cos_t1.abs() < 1.0) {
        return None;
    }
    let theta1 = cos_t1.acos();
    let theta2 = wrap(sigma * FRAC_PI_2 - theta1);
    let tau2 = f.distal_torque(theta2);
    let p = sigma * tau2 * f.l1() * theta1.sin() / (f.fa() * f.r1() - tau2);
    if !(p > 0.0 && p.is_finite()) {
        return None;
    }
    let y = f.l1() * theta1.sin() + sigma * p;
    let cp = ContactPoint {
        psi: None,
        along: p,
    };
    classify_free(f, facing, theta1, theta2, y, cp, p)
}

#[allow(clippy::too_many_arguments)]
fn classify_free(
    f: &Design,
    facing: Facing,
    theta1: f64,
    theta2: f64,
    y: f64,
    contact: ContactPoint,
    moment_arm: f64,
) -> Option<Equilibrium> {
    if !in_domain(f, theta1, theta2, y) {
        return None;
    }
    // Eq. 16: the contact force's moment about the distal joint, F2 (Rph + d) sin Ψ (or F2 p),
    // balances the distal torque, whichever way the normal faces.
    let contact_force = f.distal_torque(theta2) / moment_arm;
    let hessian = match free_derivatives(f, theta1, 0.0, y) {
        Some(d) => Hessian::from_matrix(d.hessian),
        None => Hessian::undetermined(nalgebra::DMatrix::from_element(2, 2, f64::NAN)),
    };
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
    // At the joint the two mirror-image branches of the contact (±Ψ) meet, and θ2(θ1, Y) has a
    // square-root singularity: the Hessian in (θ1, Y) loses its digits as the margin of contact
    // ρ + c shrinks, so past JOINT_CONDITIONING it earns no verdict.
    let hessian = if contact_conditioning(f, theta1, y) > JOINT_CONDITIONING && hessian.determined()
    {
        Hessian::undetermined(hessian.matrix)
    } else {
        hessian
    };
    if !hessian.determined() || !contact_force.is_finite() {
        violations.push(Violation::Undetermined);
    }
    Some(Equilibrium {
        state: State::Free,
        facing,
        y,
        theta1,
        theta2,
        contact,
        contact_force,
        limit_margin: None,
        hessian,
        violations,
    })
}

/// The roots θ1 of A cos θ1 + B sin θ1 = L0 + σ (Rph - Robj) (the x-projection of Eq. 6 with
/// θ2 = θ2ML and a horizontal normal, σ the [`Facing`]'s sign), polished by Newton steps on the
/// cancellation-free form L1 cos θ1 - 2 σ (Rph + d) sin²(Ψ/2) = L0 - σ (Robj + d).
pub fn limit_roots(f: &Design, radius: f64, ml: f64, facing: Facing) -> Vec<f64> {
    let sigma = facing.sign();
    let rd = radius + f.d();
    let (a, b) = (f.l1() + rd * ml.sin(), rd * ml.cos());
    let m = a.hypot(b);
    let ratio = (f.l0() + sigma * (radius - f.robj())) / m;
    if !(ratio.abs() <= 1.0) {
        return Vec::new();
    }
    let gamma = b.atan2(a);
    let delta = ratio.acos();
    let e = f.l0() - sigma * (f.robj() + f.d());
    let h = |t: f64| {
        let half = 0.5 * (t + ml - FRAC_PI_2 + facing.offset());
        let s = half.sin();
        let value = f.l1() * t.cos() - 2.0 * sigma * rd * s * s - e;
        let slope = -f.l1() * t.sin() - 2.0 * sigma * rd * s * half.cos();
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
    facing: Facing,
    theta1: f64,
    y: f64,
    contact: ContactPoint,
    contact_force: f64,
    margin: f64,
    violations: Vec<Violation>,
}

fn limit_points(f: &Design, radius: f64, ml: f64) -> impl Iterator<Item = LimitPoint> + '_ {
    let rd = radius + f.d();
    Facing::ALL
        .into_iter()
        .flat_map(move |facing| {
            limit_roots(f, radius, ml, facing)
                .into_iter()
                .map(move |theta1| (facing, theta1))
        })
        .filter_map(move |(facing, theta1)| {
            // Ψ = α + (α - Ψ)... with α = θ1 + θ2ML - π/2 and α - Ψ = 0 or π, wrapped.
            let psi = wrap(theta1 + ml - FRAC_PI_2 + facing.offset());
            if !(psi > 0.0 && psi < PI) {
                return None;
            }
            let arm = rd * psi.sin();
            let y = f.l1() * theta1.sin() + facing.sign() * arm;
            if !in_domain(f, theta1, ml, y) {
                return None;
            }
            let contact = ContactPoint {
                psi: Some(psi),
                along: radius * psi.sin(),
            };
            // Eq. 14: F2 from the moment balance about the proximal joint (the horizontal force
            // at height Y); compressive for a pinch, tensile when the normal faces away.
            let contact_force = facing.sign() * f.r1() * f.fa() / y;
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
                facing,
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
        .map(|mut p| {
            let d2v = limit_stiffness(f, ml, &p).unwrap_or(f64::NAN);
            let hessian = Hessian::from_matrix(Matrix1::new(d2v));
            if !hessian.determined() || !p.contact_force.is_finite() {
                p.violations.push(Violation::Undetermined);
            }
            Equilibrium {
                state: State::Limit,
                facing: p.facing,
                y: p.y,
                theta1: p.theta1,
                theta2: ml,
                contact: p.contact,
                contact_force: p.contact_force,
                limit_margin: Some(p.margin),
                hessian,
                violations: p.violations,
            }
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

/// Why a design does not hold its object in a stable precision grasp.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reason {
    /// No equilibrium at all: the object cannot touch the distal phalanx on the line of
    /// symmetry (or only where the finger is never in balance).
    NoContact,
    /// Every equilibrium is unstable (the paper's finger without limit or spring, Fig. 4).
    Unstable,
    /// The finger has a mechanical limit but no equilibrium against it, and none of the free
    /// ones is stable (a straight phalanx, Table III's ∞ rows).
    NoLimitEquilibrium,
    /// The stable equilibrium is not a valid precision grasp, for this reason.
    Violation(Violation),
    /// The design itself is invalid (e.g. an object larger than the arc), so it has no
    /// equilibria; used where one of several designs is refused.
    InvalidDesign,
}

impl Reason {
    /// The name used in JSON and CSV: `no_contact`, `unstable`, `no_limit_equilibrium`, a
    /// violation's name (`beyond_tip`, `leaves_limit`, ...), or `invalid_design`.
    pub fn name(self) -> &'static str {
        match self {
            Reason::NoContact => "no_contact",
            Reason::Unstable => "unstable",
            Reason::NoLimitEquilibrium => "no_limit_equilibrium",
            Reason::Violation(v) => v.name(),
            Reason::InvalidDesign => "invalid_design",
        }
    }

    /// A sentence for people.
    pub fn explain(self) -> &'static str {
        match self {
            Reason::NoContact => "the object cannot rest against the distal phalanx",
            Reason::Unstable => "every equilibrium is unstable",
            Reason::NoLimitEquilibrium => {
                "no equilibrium against the mechanical limit, and every free one is unstable"
            }
            Reason::Violation(Violation::BeyondTip) => {
                "the stable equilibrium's contact lies beyond the tip of the distal phalanx (Eq. 12)"
            }
            Reason::Violation(Violation::LeavesLimit) => {
                "at the stable equilibrium the phalanx would flex off its limit (Eq. 13)"
            }
            Reason::Violation(Violation::TensileContact) => {
                "the stable equilibrium needs a pulling (tensile) contact"
            }
            Reason::Violation(Violation::ExceedsLimit) => {
                "the stable equilibrium needs θ2 beyond the mechanical limit"
            }
            Reason::Violation(Violation::Undetermined) => {
                "the equilibrium's stability cannot be computed (the model degenerates)"
            }
            Reason::InvalidDesign => "the design is invalid",
        }
    }
}

impl Serialize for Reason {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// Whether the design holds its object in a stable precision grasp: where, or why not.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Verdict {
    /// A valid, stable precision grasp exists.
    pub stable_grasp: bool,
    /// Where the object settles (mm): the first stable grasp by Y; `None` without one.
    pub y: Option<f64>,
    /// Why there is no stable grasp; `None` when there is one.
    pub reason: Option<Reason>,
}

impl Verdict {
    /// The verdict on a design's equilibria (as [`find_equilibria`] lists them). Without a
    /// stable grasp the reason is, in order: the first violation of the first stable but invalid
    /// equilibrium; no equilibrium at all; an equilibrium without a verdict (`undetermined`:
    /// it might be the grasp); no equilibrium against an existing limit; every equilibrium
    /// unstable.
    pub fn of(f: &Design, equilibria: &[Equilibrium]) -> Verdict {
        if let Some(e) = equilibria.iter().find(|e| e.is_stable_grasp()) {
            return Verdict {
                stable_grasp: true,
                y: Some(e.y),
                reason: None,
            };
        }
        let reason = if let Some(v) = equilibria
            .iter()
            .find(|e| e.stable())
            .and_then(|e| e.violations.first())
        {
            Reason::Violation(*v)
        } else if equilibria.is_empty() {
            Reason::NoContact
        } else if equilibria.iter().any(|e| !e.hessian.determined()) {
            // Some equilibrium earned no verdict: it might be the grasp.
            Reason::Violation(Violation::Undetermined)
        } else if f.limit().is_some() && !equilibria.iter().any(|e| e.state == State::Limit) {
            Reason::NoLimitEquilibrium
        } else {
            Reason::Unstable
        };
        Verdict {
            stable_grasp: false,
            y: None,
            reason: Some(reason),
        }
    }

    /// The verdict for a design that could not be built.
    pub fn invalid_design() -> Verdict {
        Verdict {
            stable_grasp: false,
            y: None,
            reason: Some(Reason::InvalidDesign),
        }
    }
}
