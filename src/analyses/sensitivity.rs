//! Exact sensitivities of a stable grasp to the design's parameters (issue 12, item 5): how far
//! the grasp's position Y and its holding force move per unit of each parameter.
//!
//! **Position.** A grasp is a root z of its state's equilibrium conditions G(z, p) = 0: free,
//! z = (θ1, Y) and G = ∇V(θ1, Y) (Eq. 8's gradient); against the limit, z = Y and G = dV/dY with
//! θ2 = θ2ML and θ1 from the contact condition. By the implicit function theorem
//! dz/dp = -(∂G/∂z)⁻¹ ∂G/∂p, where ∂G/∂z is the Hessian of V in the state's coordinates and
//! ∂G/∂p its mixed derivative with the parameter. Both come from one second-order dual
//! evaluation of the same energy the solver uses ([`free_energy`], [`limit_energy`]), with the
//! design read through [`crate::finger::design::Perturbed`]: the parameter is a dual number too,
//! so every partial derivative is exact (automatic differentiation), none a finite difference.
//!
//! **Holding force.** The largest force along the relaxed branch
//! ([`crate::analyses::quality::holding_force`]). At a
//! smooth interior peak Y* the force F(Y, p) = ∂V/∂Y (θ relaxed) has ∂F/∂Y = 0, so by the
//! envelope theorem dFmax/dp = ∂F/∂p at Y*: free, F = V_Y(θ1(Y, p), Y, p) with V_θ = 0, so
//! ∂F/∂p = V_Yp - V_Yθ V_θp / V_θθ; against the limit θ1 follows from the constraint and
//! F = dV/dY, ∂F/∂p = V_Yp of the limit energy. Where the force peaks at the kink where the
//! contact, against the limit, reaches the tip and passes to the end corner, the switch Y_s(p)
//! moves: dFmax/dp = F_p + F_Y dY_s/dp with Ψ(Y_s, p) = Ψtip(p). Where the force peaks where
//! the finger leaves the limit (or reaches it), Table III's grasps pushed in, whether the
//! finger then snaps (the end of the branch) or goes on free (a kink), the switch
//! z* = (θ1*, Y*)(p) is the root of θ2c(θ1, Y, p) = θ2ML(p) and ∂V/∂θ1 = 0 (the limit's
//! reaction vanishes: it is the multiplier of that constraint, proportional to ∂V/∂θ1), and
//! moves as dz*/dp = -(∂g/∂z)⁻¹ ∂g/∂p. The force is continuous there (against the limit
//! F = V_θ dθ1/dY + V_Y, free F = V_Y, and V_θ = 0 at z*), so the peak is one smooth function
//! on the switch manifold, Fmax(p) = V_Y(z*(p), p), and dFmax/dp = V_Yp + V_Yθ dθ1*/dp +
//! V_YY dY*/dp; either state's one-sided form F_p + F_Y dY*/dp gives the same number (the
//! derivation in full beside `limit_switch`). The tip kink is the peak on whichever side of it
//! the golden-section search stops (the peak sample may already have the end corner touching).
//! Where the free finger's contact passes to the end corner at the peak, V is continuously
//! differentiable across the switch and its Hessian jumps (a kink of F): the switch is the root
//! of Ψ(θ1, θ2c, Y, p) = Ψtip(p) and ∂V/∂θ1 = 0, differentiated as the limit's switch
//! (`Boundary::Tip`, derivation beside `free_tip_kink`). Where the force peaks at the end of
//! its branch for another reason (a snap of the free finger, the contact lost, the palm), the
//! derivative is not given: such a direction reports `null` and the reason, never a number that
//! might be wrong.
//!
//! Units: dY/dp in mm per unit of p (mm/mm, mm/rad, mm/N, mm/(N·mm/rad)); dF/dp in N per unit.

use nalgebra::{Matrix2, Matrix3, SVector, Vector2, Vector3};
use num_dual::{Dual2SVec64, DualSVec64, gradient, hessian};
use serde_json::{Map, Value as Json};

use crate::analyses::pullout::{Finger, PathState, Relaxed, sample, step_to};
use crate::analyses::quality::{Direction, Holding, Peak, Stop, Walk, holding_of, resume, walk};
use crate::finger::design::{Design, Param, Value};
use crate::finger::energy::{free_energy, limit_energy};
use crate::finger::equilibrium::{Equilibrium, State, find_equilibria, nearest_branch};
use crate::finger::geometry::{contact_angle, theta1_at_limit, theta2_from_contact, tip_angle};

/// The parameters whose sensitivities are reported, in the order of the JSON output: every
/// stored parameter ([`Param::ALL`]) and the pulley ratio r2/r1 (which keeps r2 and moves r1 =
/// r2 / ratio, as `--set ratio=` does).
pub const PARAMS: [Param; 13] = [
    Param::L0,
    Param::L1,
    Param::L2,
    Param::R1,
    Param::R2,
    Param::D,
    Param::Rph,
    Param::Theta2Ml,
    Param::K,
    Param::Theta20,
    Param::Fa,
    Param::Robj,
    Param::Ratio,
];

/// Why a parameter has no sensitivity for this design, `None` when it has one: Rph of a
/// straight phalanx (infinite, not a number to vary), θ2ML without a mechanical limit.
pub fn not_applicable(f: &Design, param: Param) -> Option<&'static str> {
    match (param, f.value(param)) {
        (Param::Rph, Value::Number(x)) if x.is_infinite() => {
            Some("a straight phalanx: Rph is infinite")
        }
        (Param::Theta2Ml, Value::None) => Some("no mechanical limit"),
        _ => None,
    }
}

/// The value of a parameter that applies (see [`not_applicable`]).
fn value_of(f: &Design, param: Param) -> Option<f64> {
    match f.value(param) {
        Value::Number(x) if x.is_finite() => Some(x),
        _ => None,
    }
}

/// The Hessian of the free-state energy V(θ1, Y, p) with the object on the line of symmetry,
/// in (θ1, Y, p) (units N·mm over the product of the coordinates' units).
fn free_hessian(f: &Design, param: Param, theta1: f64, y: f64) -> Option<nalgebra::Matrix3<f64>> {
    let p0 = value_of(f, param)?;
    let q = SVector::from([theta1, y, p0]);
    hessian(
        |v: SVector<Dual2SVec64<3>, 3>| {
            let g = f.perturbed(param, v[2])?;
            free_energy(&g, v[0], Dual2SVec64::<3>::from(0.0), v[1])
        },
        &q,
    )
    .map(|(_, _, h)| h)
}

/// The Hessian of the energy against the limit V(Y, p) (root `branch` of the contact
/// condition) in (Y, p).
fn limit_hessian(f: &Design, param: Param, branch: usize, y: f64) -> Option<Matrix2<f64>> {
    let p0 = value_of(f, param)?;
    let q = SVector::from([y, p0]);
    hessian(
        |v: SVector<Dual2SVec64<2>, 2>| {
            let g = f.perturbed(param, v[1])?;
            let ml = g.limit()?;
            limit_energy(&g, ml, branch, Dual2SVec64::<2>::from(0.0), v[0])
        },
        &q,
    )
    .map(|(_, _, h)| h)
}

/// dY/dp (mm per unit of p) of an equilibrium (free or against the limit) by the implicit
/// function theorem; `None` where the parameter does not apply or the Hessian is singular.
pub fn position_derivative(f: &Design, e: &Equilibrium, param: Param) -> Option<f64> {
    not_applicable(f, param).is_none().then_some(())?;
    let d = match e.state {
        State::Free => {
            let h = free_hessian(f, param, e.theta1, e.y)?;
            let hzz = Matrix2::new(h[(0, 0)], h[(0, 1)], h[(1, 0)], h[(1, 1)]);
            let hzp = Vector2::new(h[(0, 2)], h[(1, 2)]);
            let dz = -hzz.lu().solve(&hzp)?;
            dz[1]
        }
        State::Limit => {
            let ml = f.limit()?;
            let branch = nearest_branch(f, ml, e.y, e.theta1)?;
            let h = limit_hessian(f, param, branch, e.y)?;
            -h[(0, 1)] / h[(0, 0)]
        }
    };
    d.is_finite().then_some(d)
}

/// The sensitivity of one direction's holding force: ∂Fmax/∂p for each parameter that applies
/// (N per unit of p), or why the peak is not differentiated.
#[derive(Debug, Clone, PartialEq)]
pub enum ForceSensitivity {
    /// d(holding force)/dp for each applicable parameter, in [`PARAMS`] order.
    Exact(Vec<(Param, f64)>),
    /// The peak is not a smooth interior maximum: the reason.
    NotDifferentiable(&'static str),
}

/// The holding force's sensitivities out and in.
#[derive(Debug, Clone, PartialEq)]
pub struct HoldingSensitivity {
    /// Pulled out.
    pub out: ForceSensitivity,
    /// Pushed in.
    pub inward: ForceSensitivity,
}

/// Every sensitivity of one stable grasp.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivity {
    /// dY/dp (mm per unit of p) for each applicable parameter, in [`PARAMS`] order.
    pub y: Vec<(Param, f64)>,
    /// The parameters left out, and why ([`not_applicable`]).
    pub skipped: Vec<(Param, &'static str)>,
    /// The holding force's sensitivities (`None` when not asked for: they cost a walk along
    /// the branch in each direction).
    pub holding_force: Option<HoldingSensitivity>,
}

/// Gap (mm) between a peak and the end of its branch, or a state change, below which the peak
/// counts as lying there (the golden-section search stops at 1e-5 mm, the branch's end at 1e-4).
const END_GAP: f64 = 1e-3;

/// Gap (mm) between a peak and a kink of the force inside the branch below which the peak is the
/// kink: ten times the golden-section search's resolution (1e-5 mm). A smooth maximum farther
/// from the kink than this is a different peak, not differentiated as the kink.
const KINK_GAP: f64 = 1e-4;

/// The relaxed finger at `y` on the walk's branch: resumed from the last sample before `y`.
fn finger_on(fc: &Finger, w: &Walk, y: f64) -> Relaxed {
    let sign = match w.direction {
        Direction::Out => 1.0,
        Direction::In => -1.0,
    };
    let from = w
        .samples
        .iter()
        .filter(|s| sign * (y - s.y) > 0.0)
        .max_by(|a, b| (sign * a.y).total_cmp(&(sign * b.y)))
        .or(w.samples.first());
    step_to(fc, from.map(resume), y)
}

/// ∂Fmax/∂p of one direction's peak (see the module's text).
pub fn peak_sensitivity(f: &Design, w: &Walk, peak: &Peak) -> ForceSensitivity {
    use ForceSensitivity::NotDifferentiable as Nd;
    if !(peak.force > 0.0) {
        return Nd("the grasp resists no force in this direction");
    }
    let y = peak.y;
    if w.samples.first().is_some_and(|g| (g.y - y).abs() < END_GAP) {
        return Nd(
            "the resisting force is largest at the grasp itself, where it is zero: the grasp resists no force in this direction",
        );
    }
    let fc = Finger::new(f);
    let sign = match w.direction {
        Direction::Out => 1.0,
        Direction::In => -1.0,
    };
    if (y - peak.end).abs() < END_GAP {
        // The branch ends where the finger, against the limit, leaves it and snaps: the force
        // peaks at the switch, where the limit's reaction vanishes.
        if peak.stop == Stop::Snap
            && let (Relaxed::Limit(t), Some(ml)) = (finger_on(&fc, w, y), f.limit())
            && let Some(exact) = limit_switch(f, ml, t, y, sign, PathState::Limit)
        {
            return exact;
        }
        return Nd(match peak.stop {
            Stop::Snap => "the force peaks where the finger snaps, at the end of its branch",
            Stop::LostContact => {
                "the force peaks where the contact is lost, at the end of its branch"
            }
            Stop::Palm => "the force peaks at the palm",
            Stop::UnstableEquilibrium | Stop::CornerEquilibrium => {
                "the force peaks at the end of its branch"
            }
        });
    }
    let r = finger_on(&fc, w, y);
    let (s, _) = sample(&fc, y, r);
    if s.state == PathState::NoContact {
        return Nd("no contact at the peak");
    }
    let state_at = |dy: f64| sample(&fc, y + dy, step_to(&fc, Some(r), y + dy)).0.state;
    let (before, after) = (state_at(-sign * END_GAP), state_at(sign * END_GAP));
    // The contact, against the limit, passes from the profile to the end corner at the peak:
    // the golden-section search leaves the peak on either side of the kink (within 1e-5 mm).
    if before == PathState::Limit
        && after == PathState::Corner
        && let (Relaxed::Limit(t), Some(ml)) = (r, f.limit())
    {
        return tip_kink(f, ml, t, y, sign);
    }
    if before == PathState::Free
        && after == PathState::Corner
        && let Relaxed::Free(t) = r
        && let Some(exact) = free_tip_kink(f, t, y, sign)
    {
        return exact;
    }
    if s.state == PathState::Corner {
        return Nd(
            "the force peaks with the end corner of the distal phalanx touching, which is not differentiated",
        );
    }
    let on_profile = [before, after].iter().all(|s| s.on_phalanx());
    if on_profile
        && (before != s.state || after != s.state)
        && let (Some(t), Some(ml)) = (r.theta1(), f.limit())
        && let Some(exact) = limit_switch(f, ml, t, y, sign, before)
    {
        return exact;
    }
    if before != s.state || after != s.state {
        return Nd(
            "the force peaks where the finger changes state (free, limit, end corner): a kink",
        );
    }
    let mut out = Vec::new();
    for param in PARAMS {
        if not_applicable(f, param).is_some() {
            continue;
        }
        let d = match r {
            Relaxed::Free(t) => free_hessian(f, param, t, y).map(|h| {
                // F = V_Y with V_θ = 0: ∂F/∂p = V_Yp + V_Yθ ∂θ/∂p, ∂θ/∂p = -V_θp / V_θθ.
                h[(1, 2)] - h[(1, 0)] * h[(0, 2)] / h[(0, 0)]
            }),
            Relaxed::Limit(t) => f.limit().and_then(|ml| {
                let branch = nearest_branch(f, ml, y, t)?;
                limit_hessian(f, param, branch, y).map(|h| h[(0, 1)])
            }),
            Relaxed::NoContact => None,
        };
        match d {
            Some(d) if d.is_finite() => out.push((param, sign * d)),
            _ => return Nd("the energy's derivatives cannot be computed at the peak"),
        }
    }
    ForceSensitivity::Exact(out)
}

/// The contact's angle past the tip, Ψ - Ψtip (rad), against the limit at object position Y on
/// root `branch` of the contact condition, and its gradient in (Y, p).
fn tip_gap(
    f: &Design,
    param: Param,
    ml: f64,
    branch: usize,
    y: f64,
) -> Option<(f64, Vector2<f64>)> {
    let p0 = value_of(f, param)?;
    let q = SVector::from([y, p0]);
    gradient(
        |v: SVector<DualSVec64<2>, 2>| {
            let g = f.perturbed(param, v[1])?;
            let ml = g.limit().unwrap_or(DualSVec64::<2>::from(ml));
            let zero = DualSVec64::<2>::from(0.0);
            let t1 = theta1_at_limit(&g, ml, zero, v[0])[branch]?;
            Some(contact_angle(&g, t1, ml, zero, v[0])? - tip_angle(&g)?)
        },
        &q,
    )
}

/// Where the contact against the limit, on root `branch` of the contact condition, reaches the
/// tip of the distal phalanx (mm): Newton steps on c(Y) = Ψ - Ψtip = 0 from `y` (the
/// golden-section peak is within 1e-5 mm of it). `None` if c cannot be evaluated.
fn tip_switch(f: &Design, ml: f64, branch: usize, y: f64) -> Option<f64> {
    let mut ys = y;
    for _ in 0..20 {
        let (c, g) = tip_gap(f, Param::L1, ml, branch, ys)?;
        let step = c / g[0];
        ys -= step;
        if !(step.abs() > 1e-13 * ys.abs()) {
            break;
        }
    }
    ys.is_finite().then_some(ys)
}

/// The holding force when it peaks where the contact, against the limit, reaches the tip of the
/// distal phalanx and passes to the end corner (Table III's grasps pulled out): the force rises
/// along the limit up to the switch Y_s and falls on the corner, so Fmax = F(Y_s(p), p) with
/// Y_s from Ψ(Y, p) = Ψtip(p): dFmax/dp = F_p + F_Y dY_s/dp, dY_s/dp = -c_p / c_Y with
/// c = Ψ - Ψtip, every partial derivative exact. `sign` is +1 out, -1 in.
fn tip_kink(f: &Design, ml: f64, theta1: f64, y: f64, sign: f64) -> ForceSensitivity {
    use ForceSensitivity::NotDifferentiable as Nd;
    let Some(branch) = nearest_branch(f, ml, y, theta1) else {
        return Nd("the energy's derivatives cannot be computed at the peak");
    };
    let Some(ys) = tip_switch(f, ml, branch, y) else {
        return Nd("the energy's derivatives cannot be computed at the peak");
    };
    if !((ys - y).abs() < KINK_GAP) {
        return Nd(
            "the force peaks where the finger changes state (free, limit, end corner): a kink",
        );
    }
    let mut out = Vec::new();
    for param in PARAMS {
        if not_applicable(f, param).is_some() {
            continue;
        }
        let (Some(h), Some((_, c))) = (
            limit_hessian(f, param, branch, ys),
            tip_gap(f, param, ml, branch, ys),
        ) else {
            return Nd("the energy's derivatives cannot be computed at the peak");
        };
        // The resisting force sign F must rise into the switch along the walk (d(sign F) /
        // d(sign Y) = F_Y > 0): the peak is the kink, not a smooth maximum just before it.
        if !(h[(0, 0)] > 0.0) {
            return Nd(
                "the force peaks just before the contact reaches the tip: neither the kink nor a resolved smooth maximum",
            );
        }
        let dys = -c[1] / c[0];
        let d = sign * (h[(0, 1)] + h[(0, 0)] * dys);
        if !d.is_finite() {
            return Nd("the energy's derivatives cannot be computed at the peak");
        }
        out.push((param, d));
    }
    ForceSensitivity::Exact(out)
}

/// The free energy at a switch between the free finger with its contact on the profile and a
/// boundary of that state ([`Boundary`]: the limit, the tip), at (θ1, Y) and one parameter p:
/// the two conditions that define the switch and their
/// derivatives, every one exact (one second-order dual evaluation of [`free_energy`] and one
/// first-order evaluation of [`theta2_from_contact`], the design read through
/// [`crate::finger::design::Perturbed`]).
struct SwitchTerms {
    /// (g1, g2) = (the boundary's gap, θ2c - θ2ML or Ψ - Ψtip, ∂V/∂θ1): rad, N·mm/rad. Both
    /// vanish at the switch.
    g: Vector2<f64>,
    /// ∂g1/∂(θ1, Y, p).
    g1: Vector3<f64>,
    /// The Hessian of the free energy V(θ1, Y, p): its first row is ∂g2/∂(θ1, Y, p), its
    /// second ∂F/∂(θ1, Y, p) with F = ∂V/∂Y the force on the object.
    h: Matrix3<f64>,
}

impl SwitchTerms {
    /// ∂(g1, g2)/∂(θ1, Y): the switch conditions' Jacobian in the configuration.
    fn jz(&self) -> Matrix2<f64> {
        Matrix2::new(self.g1[0], self.g1[1], self.h[(0, 0)], self.h[(0, 1)])
    }

    /// ∂(g1, g2)/∂p.
    fn jp(&self) -> Vector2<f64> {
        Vector2::new(self.g1[2], self.h[(0, 2)])
    }

    /// d(θ1*, Y*)/dp: how the switch moves with p (implicit function theorem on g = 0).
    fn dz(&self) -> Option<Vector2<f64>> {
        self.jz().lu().solve(&self.jp()).map(|d| -d)
    }

    /// dθ1/dY along the limit, -∂g1/∂Y / ∂g1/∂θ1 (rad/mm).
    fn limit_slope(&self) -> f64 {
        -self.g1[1] / self.g1[0]
    }

    /// dF/dY (N/mm) at the switch along the limit: F_L(Y) = d/dY V(θ1L(Y), Y) = V_θ θ1L' + V_Y,
    /// whose derivative at V_θ = 0 is V_θθ θ1L'² + 2 V_θY θ1L' + V_YY.
    fn limit_stiffness(&self) -> f64 {
        let a = self.limit_slope();
        let h = &self.h;
        h[(0, 0)] * a * a + 2.0 * h[(0, 1)] * a + h[(1, 1)]
    }

    /// dF/dY (N/mm) at the switch along the free branch: the Schur complement
    /// V_YY - V_θY² / V_θθ.
    fn free_stiffness(&self) -> f64 {
        let h = &self.h;
        h[(1, 1)] - h[(0, 1)] * h[(0, 1)] / h[(0, 0)]
    }
}

/// Which boundary of the free finger's profile state a switch lies on: g1 = 0 there.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Boundary {
    /// The mechanical limit: g1 = θ2c(θ1, Y, p) - θ2ML(p).
    Limit,
    /// The tip of the distal phalanx, where the profile's contact passes to the end corner:
    /// g1 = Ψ(θ1, θ2c, Y, p) - Ψtip(p).
    Tip,
}

fn switch_terms(f: &Design, param: Param, theta1: f64, y: f64) -> Option<SwitchTerms> {
    boundary_terms(f, param, Boundary::Limit, theta1, y)
}

/// [`SwitchTerms`] at (θ1, Y) on either boundary.
fn boundary_terms(
    f: &Design,
    param: Param,
    boundary: Boundary,
    theta1: f64,
    y: f64,
) -> Option<SwitchTerms> {
    let p0 = value_of(f, param)?;
    let q = SVector::from([theta1, y, p0]);
    let (_, grad, h) = hessian(
        |v: SVector<Dual2SVec64<3>, 3>| {
            let g = f.perturbed(param, v[2])?;
            free_energy(&g, v[0], Dual2SVec64::<3>::from(0.0), v[1])
        },
        &q,
    )?;
    let (c, g1) = gradient(
        |v: SVector<DualSVec64<3>, 3>| {
            let g = f.perturbed(param, v[2])?;
            let zero = DualSVec64::<3>::from(0.0);
            let theta2 = theta2_from_contact(&g, v[0], zero, v[1])?;
            match boundary {
                Boundary::Limit => Some(theta2 - g.limit()?),
                Boundary::Tip => {
                    Some(contact_angle(&g, v[0], theta2, zero, v[1])? - tip_angle(&g)?)
                }
            }
        },
        &q,
    )?;
    Some(SwitchTerms {
        g: Vector2::new(c, grad[0]),
        g1,
        h,
    })
}

/// The switch between the free finger and the finger against the limit nearest (θ1, Y): the
/// root of [`SwitchTerms::g`] by Newton steps, `None` if they do not converge.
fn switch_point(f: &Design, theta1: f64, y: f64) -> Option<(f64, f64)> {
    boundary_point(f, Boundary::Limit, theta1, y)
}

/// The switch on `boundary` nearest (θ1, Y): Newton steps on [`SwitchTerms::g`].
fn boundary_point(f: &Design, boundary: Boundary, theta1: f64, y: f64) -> Option<(f64, f64)> {
    let (mut t, mut ys) = (theta1, y);
    for _ in 0..30 {
        let st = boundary_terms(f, Param::L0, boundary, t, ys)?;
        let step = st.jz().lu().solve(&st.g)?;
        t -= step[0];
        ys -= step[1];
        if !(step[0].is_finite() && step[1].is_finite()) {
            return None;
        }
        if step[0].abs() <= 1e-14 && step[1].abs() <= 1e-13 * ys.abs().max(1.0) {
            return Some((t, ys));
        }
    }
    None
}

/// The holding force when it peaks where the finger leaves the mechanical limit (or, walking
/// the other way, reaches it): `None` when no such switch lies at the peak (the caller gives its
/// reason), the derivatives or the reason they are not given otherwise. `from` is the finger's
/// state on the side the walk comes from, `sign` +1 out, -1 in.
///
/// **Derivation.** With θ2c(θ1, Y, p) the distal angle at which the profile touches the object
/// and V(θ1, Y, p) the free energy (θ2 = θ2c), the finger rests against the limit where
/// θ2c = θ2ML and its reaction there is the Karush-Kuhn-Tucker multiplier of that constraint,
/// proportional to ∂V/∂θ1 (the limit holds while V rises into the free side). It leaves the
/// limit where the reaction vanishes: the switch z* = (θ1*, Y*) is the root of
///
/// g1 = θ2c(θ1, Y, p) - θ2ML(p) = 0,  g2 = ∂V/∂θ1(θ1, Y, p) = 0,
///
/// so dz*/dp = -(∂g/∂z)⁻¹ ∂g/∂p (implicit function theorem). The force is continuous across
/// the switch: against the limit θ1 = θ1L(Y) from g1 = 0 and F_L = d/dY V(θ1L(Y), Y) =
/// V_θ θ1L' + V_Y; free, F_f = V_Y at V_θ = 0; at z* (V_θ = 0) both are V_Y. The force's peak is
/// therefore not a one-sided limit of either state but the value of one smooth function on the
/// switch manifold, Fmax(p) = V_Y(θ1*(p), Y*(p), p), and
///
/// dFmax/dp = V_Yp + V_Yθ dθ1*/dp + V_YY dY*/dp.
///
/// Either one-sided form gives the same number, F_L,p + F_L,Y dY*/dp = F_f,p + F_f,Y dY*/dp,
/// since F_L(Y*(p), p) and F_f(Y*(p), p) are both Fmax(p) (a unit test checks it). The peak
/// stays at the switch for nearby p when the resisting force rises strictly into it on the side
/// the walk comes from (F_Y > 0 there: [`SwitchTerms::limit_stiffness`] or
/// [`SwitchTerms::free_stiffness`]) and, beyond it, falls on the other state (a kink) or the
/// branch ends (a snap: the free stationary point there is no minimum, Table III's grasps
/// pushed in).
fn limit_switch(
    f: &Design,
    ml: f64,
    theta1: f64,
    y: f64,
    sign: f64,
    from: PathState,
) -> Option<ForceSensitivity> {
    use ForceSensitivity::NotDifferentiable as Nd;
    let (t, ys) = switch_point(f, theta1, y)?;
    if !((ys - y).abs() < END_GAP && (t - theta1).abs() < 1e-3) {
        return None;
    }
    let st = switch_terms(f, Param::L0, t, ys)?;
    // The switch is the limit's: θ2 there is θ2ML (not a mirror root wrapped by 2π).
    if !((st.g[0]).abs() < 1e-9 && (theta2_from_contact(f, t, 0.0, ys)? - ml).abs() < 1e-9) {
        return None;
    }
    let rising = match from {
        PathState::Limit => st.limit_stiffness(),
        PathState::Free => st.free_stiffness(),
        PathState::Corner | PathState::NoContact => f64::NAN,
    };
    if !(rising > 0.0) {
        return Some(Nd(
            "the force peaks just before the finger leaves or reaches the limit: neither the switch nor a resolved smooth maximum",
        ));
    }
    Some(on_manifold(f, Boundary::Limit, t, ys, sign))
}

/// dFmax/dp = V_Yp + V_Yθ dθ1*/dp + V_YY dY*/dp (`sign` +1 out, -1 in) for every applicable
/// parameter, at the switch z* = (θ1*, Y*) on `boundary`: the peak's value as one smooth function
/// on the switch manifold (the derivation beside [`limit_switch`]).
fn on_manifold(f: &Design, boundary: Boundary, t: f64, ys: f64, sign: f64) -> ForceSensitivity {
    let mut out = Vec::new();
    for param in PARAMS {
        if not_applicable(f, param).is_some() {
            continue;
        }
        let d = boundary_terms(f, param, boundary, t, ys).and_then(|st| {
            let dz = st.dz()?;
            let h = &st.h;
            Some(sign * (h[(1, 2)] + h[(1, 0)] * dz[0] + h[(1, 1)] * dz[1]))
        });
        match d {
            Some(d) if d.is_finite() => out.push((param, d)),
            _ => {
                return ForceSensitivity::NotDifferentiable(
                    "the energy's derivatives cannot be computed at the peak",
                );
            }
        }
    }
    ForceSensitivity::Exact(out)
}

/// The holding force when the free finger's force peaks where the contact reaches the tip of
/// the distal phalanx and passes to its end corner. The two contact curves θ2(θ1, Y) meet
/// tangentially there, so V is continuously differentiable across the switch but its second
/// derivatives jump: F = V_Y (θ1 relaxed) is continuous with a kink. The switch z* = (θ1*, Y*)
/// is the root of g1 = Ψ(θ1, θ2c, Y, p) - Ψtip(p) = 0 and g2 = ∂V/∂θ1 = 0; V_θ and V_Y are
/// continuous across the surface g1 = 0, so their derivatives along it (every direction the
/// switch moves in with p) are the same from both sides (a jump of a continuous function's
/// gradient across a surface is normal to it), and dz*/dp and dFmax/dp = V_Yp + V_Yθ dθ1*/dp +
/// V_YY dY*/dp come out the same with either side's Hessian (a unit test checks it with the
/// corner's). The profile side's is used. `None` when no such switch lies at the peak.
fn free_tip_kink(f: &Design, theta1: f64, y: f64, sign: f64) -> Option<ForceSensitivity> {
    let (t, ys) = boundary_point(f, Boundary::Tip, theta1, y)?;
    if !((ys - y).abs() < KINK_GAP && (t - theta1).abs() < 1e-3) {
        return None;
    }
    let st = boundary_terms(f, Param::L0, Boundary::Tip, t, ys)?;
    if !(st.g[0].abs() < 1e-9) {
        return None;
    }
    // The resisting force must rise into the kink on the profile (F_Y > 0 along the walk).
    if !(st.free_stiffness() > 0.0) {
        return Some(ForceSensitivity::NotDifferentiable(
            "the force peaks just before the contact reaches the tip: neither the kink nor a resolved smooth maximum",
        ));
    }
    Some(on_manifold(f, Boundary::Tip, t, ys, sign))
}

/// The holding force's sensitivities from the walks out and in and their peaks.
pub fn holding_sensitivity_of(
    f: &Design,
    holding: &Holding,
    out: &Walk,
    inward: &Walk,
) -> HoldingSensitivity {
    HoldingSensitivity {
        out: peak_sensitivity(f, out, &holding.out),
        inward: peak_sensitivity(f, inward, &holding.inward),
    }
}

/// The sensitivities of a stable grasp: dY/dp always, the holding force's when `holding` is set
/// (it walks the branch both ways, as [`crate::analyses::quality::holding_force`] does).
pub fn sensitivity(f: &Design, grasp: &Equilibrium, holding: bool) -> Sensitivity {
    let skipped = PARAMS
        .into_iter()
        .filter_map(|p| not_applicable(f, p).map(|r| (p, r)))
        .collect();
    let y = PARAMS
        .into_iter()
        .filter(|p| not_applicable(f, *p).is_none())
        .map(|p| (p, position_derivative(f, grasp, p).unwrap_or(f64::NAN)))
        .collect();
    let holding_force = holding.then(|| {
        let out = walk(f, grasp, Direction::Out);
        let inward = walk(f, grasp, Direction::In);
        let h = holding_of(f, &out, &inward);
        holding_sensitivity_of(f, &h, &out, &inward)
    });
    Sensitivity {
        y,
        skipped,
        holding_force,
    }
}

/// The sensitivities of every stable valid grasp of a design, with the grasp.
pub fn grasp_sensitivities(f: &Design, holding: bool) -> Vec<(Equilibrium, Sensitivity)> {
    find_equilibria(f)
        .into_iter()
        .filter(Equilibrium::is_stable_grasp)
        .map(|e| {
            let s = sensitivity(f, &e, holding);
            (e, s)
        })
        .collect()
}

fn by_symbol(values: &[(Param, f64)]) -> Json {
    Json::Object(
        values
            .iter()
            .map(|(p, v)| (p.symbol().to_string(), Json::from(*v)))
            .collect::<Map<_, _>>(),
    )
}

impl ForceSensitivity {
    /// The derivatives by parameter symbol, `null` when not differentiable.
    pub fn to_json(&self) -> Json {
        match self {
            ForceSensitivity::Exact(v) => by_symbol(v),
            ForceSensitivity::NotDifferentiable(_) => Json::Null,
        }
    }

    /// Why it is not differentiable, `None` when it is.
    pub fn reason(&self) -> Option<&'static str> {
        match self {
            ForceSensitivity::Exact(_) => None,
            ForceSensitivity::NotDifferentiable(r) => Some(r),
        }
    }

    /// The derivative with respect to one parameter, if given.
    pub fn get(&self, param: Param) -> Option<f64> {
        match self {
            ForceSensitivity::Exact(v) => v.iter().find(|(p, _)| *p == param).map(|(_, d)| *d),
            ForceSensitivity::NotDifferentiable(_) => None,
        }
    }
}

impl Sensitivity {
    /// dY/dp for one parameter, if it applies.
    pub fn dy(&self, param: Param) -> Option<f64> {
        self.y.iter().find(|(p, _)| *p == param).map(|(_, d)| *d)
    }

    /// The JSON object `{"Y": {symbol: dY/dp}, "holding_force": {"out": {...} | null,
    /// "in": {...} | null, "not_differentiable": {direction: reason}}, "skipped": {symbol:
    /// reason}}`; `holding_force` is `null` when not computed.
    pub fn to_json(&self) -> Json {
        sensitivity_json(
            by_symbol(&self.y),
            self.holding_force.as_ref().map(|h| {
                [
                    (h.out.to_json(), h.out.reason()),
                    (h.inward.to_json(), h.inward.reason()),
                ]
            }),
            self.skipped
                .iter()
                .map(|(p, r)| (p.symbol().to_string(), *r)),
        )
    }
}

/// The `sensitivity` JSON object of either finger form: `{"Y": y, "holding_force": {"out",
/// "in", "not_differentiable": {direction: reason}} | null, "skipped": {name: reason}}`, from
/// dY/dp already keyed by name, the holding force's (derivatives, reason why not) pulled out and
/// pushed in (`None`: not computed) and the names skipped with their reasons.
pub(crate) fn sensitivity_json<'a>(
    y: Json,
    holding: Option<[(Json, Option<&str>); 2]>,
    skipped: impl Iterator<Item = (String, &'a str)>,
) -> Json {
    let mut m = Map::new();
    m.insert("Y".into(), y);
    let hf = holding.map_or(Json::Null, |[(out, out_why), (inward, in_why)]| {
        let mut o = Map::new();
        o.insert("out".into(), out);
        o.insert("in".into(), inward);
        let reasons: Map<_, _> = [("out", out_why), ("in", in_why)]
            .into_iter()
            .filter_map(|(k, r)| r.map(|r| (k.to_string(), Json::from(r))))
            .collect();
        o.insert("not_differentiable".into(), Json::Object(reasons));
        Json::Object(o)
    });
    m.insert("holding_force".into(), hf);
    let skipped: Map<_, _> = skipped.map(|(p, r)| (p, Json::from(r))).collect();
    m.insert("skipped".into(), Json::Object(skipped));
    Json::Object(m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::finger::design::View;
    use num_dual::DualNum;
    use std::f64::consts::PI;

    /// Table III's grasp at Rph 140, Robj 20 (the paper's Fig. 5 finger, θ2ML 0.78) pushed in:
    /// the force peaks where the finger leaves the limit and snaps.
    fn pushed_in() -> (Design, Walk, Peak) {
        let f = Design::from_sources(None, &["theta2_ml=0.78"]).unwrap();
        let e = find_equilibria(&f)
            .into_iter()
            .find(Equilibrium::is_stable_grasp)
            .unwrap();
        let (out, inward) = (walk(&f, &e, Direction::Out), walk(&f, &e, Direction::In));
        let peak = holding_of(&f, &out, &inward).inward;
        assert_eq!(peak.stop, Stop::Snap);
        (f, inward, peak)
    }

    #[test]
    fn both_one_sided_forms_of_the_switch_derivative_agree_with_the_manifold_form() {
        // The limit side's F_L = dV_L/dY is the limit energy of the solver (θ1 from the closed
        // form of θ2 = θ2ML), the free side's F_f = V_Y at V_θ = 0 the free energy reduced on
        // θ1: two formulations that meet only at the switch.
        let (f, w, peak) = pushed_in();
        let exact = peak_sensitivity(&f, &w, &peak);
        let fc = Finger::new(&f);
        let Relaxed::Limit(t) = finger_on(&fc, &w, peak.y) else {
            panic!("not on the limit at the peak");
        };
        let (ts, ys) = switch_point(&f, t, peak.y).unwrap();
        assert!((ys - peak.end).abs() < 1e-4, "{ys} vs {}", peak.end);
        let ml = f.limit().unwrap();
        let branch = nearest_branch(&f, ml, ys, ts).unwrap();
        for param in PARAMS {
            let st = switch_terms(&f, param, ts, ys).unwrap();
            let dys = st.dz().unwrap()[1];
            let hl = limit_hessian(&f, param, branch, ys).unwrap();
            let from_limit = hl[(0, 1)] + hl[(0, 0)] * dys;
            let hf = free_hessian(&f, param, ts, ys).unwrap();
            let free_p = hf[(1, 2)] - hf[(1, 0)] * hf[(0, 2)] / hf[(0, 0)];
            let free_y = hf[(1, 1)] - hf[(0, 1)] * hf[(0, 1)] / hf[(0, 0)];
            let from_free = free_p + free_y * dys;
            // Pushed in, the resisting force is -F.
            let d = -exact.get(param).unwrap();
            let tol = 1e-8 * (1.0 + d.abs());
            assert!((from_limit - d).abs() < tol, "{param}: {from_limit} vs {d}");
            assert!((from_free - d).abs() < tol, "{param}: {from_free} vs {d}");
            // The two sides' slopes differ (a snap follows), the limit's is the solver's.
            assert!((st.limit_stiffness() - hl[(0, 0)]).abs() < 1e-9 * hl[(0, 0)].abs());
            assert!(st.limit_stiffness() > 0.0);
        }
    }

    #[test]
    fn the_switch_moves_as_its_derivative_says() {
        // dY*/dp against central differences of the switch solved again on the perturbed
        // design (Newton on the same two conditions, each design on its own).
        let (f, w, peak) = pushed_in();
        let fc = Finger::new(&f);
        let t = finger_on(&fc, &w, peak.y).theta1().unwrap();
        let (ts, ys) = switch_point(&f, t, peak.y).unwrap();
        for param in PARAMS {
            let x = value_of(&f, param).unwrap();
            let h = 1e-5 * x.abs().max(0.1);
            let at = |x: f64| {
                let g = f.with(param, Value::Number(x)).ok()?;
                let (t, y) = switch_point(&g, ts, ys).unwrap();
                Some(Vector2::new(t, y))
            };
            // Central, or the one-sided second-order form where p - h is no design (K = 0).
            let fd = match (at(x + h), at(x - h)) {
                (Some(a), Some(b)) => (a - b) / (2.0 * h),
                (Some(a), None) => {
                    (at(x + 2.0 * h).unwrap() * -1.0 + a * 4.0 - at(x).unwrap() * 3.0) / (2.0 * h)
                }
                _ => panic!("{param}: no design at {x} + {h}"),
            };
            let dz = switch_terms(&f, param, ts, ys).unwrap().dz().unwrap();
            for i in 0..2 {
                assert!(
                    (dz[i] - fd[i]).abs() < 1e-6 * (1.0 + dz[i].abs()),
                    "{param} [{i}]: {} vs {}",
                    dz[i],
                    fd[i]
                );
            }
        }
    }

    /// V against the limit with the end corner touching, V_C(Y, p) = Fa (r1 θ1C + r2 θ2ML) +
    /// ½ K (θ2ML - θ20)², θ1C(Y, p) the root nearest `near` of |K(θ1) - O| = Robj for the corner
    /// K = J + Rot(θ1 + θ2ML)(a, -b), a = Rph sin Ψtip, b = d + Rph (1 - cos Ψtip): the same
    /// circle-against-circle closed form as the profile's, written here from the geometry alone
    /// (A cos θ1 + B sin θ1 = k with w = (L1, 0) + Rot(θ2ML)(a, -b), q = (-L0, -Y)). Its Hessian
    /// in (Y, p): F_C = V_C,Y on the corner side of the tip kink, with its slope and p-partial.
    fn corner_side(f: &Design, param: Param, y: f64, near: f64) -> (f64, Matrix2<f64>) {
        let p0 = value_of(f, param).unwrap();
        let q = SVector::from([y, p0]);
        let (_, g, h) = hessian(
            |v: SVector<Dual2SVec64<2>, 2>| {
                let g = f.perturbed(param, v[1])?;
                let ml = g.limit()?;
                let radius = g.radius()?;
                let tip = tip_angle(&g)?;
                let a = radius * tip.sin();
                let b = g.d() + radius * (-tip.cos() + 1.0);
                let (s2, c2) = ml.sin_cos();
                let w = [g.l1() + c2 * a + s2 * b, s2 * a - c2 * b];
                let qv = [-g.l0(), -v[0]];
                let aa = qv[0] * w[0] + qv[1] * w[1];
                let bb = qv[1] * w[0] - qv[0] * w[1];
                let k = (g.robj() * g.robj()
                    - (w[0] * w[0] + w[1] * w[1])
                    - (qv[0] * qv[0] + qv[1] * qv[1]))
                    * 0.5;
                let r = (aa * aa + bb * bb).sqrt();
                let (base, delta) = (bb.atan2(aa), (k / r).acos());
                // Each root taken to the turn of θ1 nearest `near`.
                let turn =
                    |t: Dual2SVec64<2>| t + (2.0 * PI) * ((near - t.re) / (2.0 * PI)).round();
                let t1 = [turn(base + delta), turn(base - delta)]
                    .into_iter()
                    .min_by(|x, y| (x.re - near).abs().total_cmp(&(y.re - near).abs()))?;
                Some(crate::finger::energy::potential(&g, t1, ml))
            },
            &q,
        )
        .unwrap();
        (g[0], h)
    }

    #[test]
    fn both_sides_of_the_tip_kink_give_the_same_total_derivative() {
        // Table III's Rph 80 / Robj 55 and Rph 100 / Robj 40 pulled out: the force rises along
        // the limit with the contact on the profile and falls with the end corner touching.
        for sets in [["Rph=80", "Robj=55"], ["Rph=100", "Robj=40"]] {
            let f = Design::from_sources(None, &[sets[0], sets[1], "theta2_ml=0.78"]).unwrap();
            let e = find_equilibria(&f)
                .into_iter()
                .find(Equilibrium::is_stable_grasp)
                .unwrap();
            let (out, inward) = (walk(&f, &e, Direction::Out), walk(&f, &e, Direction::In));
            let peak = holding_of(&f, &out, &inward).out;
            let exact = peak_sensitivity(&f, &out, &peak);
            assert!(exact.reason().is_none(), "{sets:?}: {:?}", exact.reason());
            let fc = Finger::new(&f);
            let Relaxed::Limit(t) = finger_on(&fc, &out, peak.y) else {
                panic!("{sets:?}: not on the limit at the peak");
            };
            let ml = f.limit().unwrap();
            let branch = nearest_branch(&f, ml, peak.y, t).unwrap();
            let ys = tip_switch(&f, ml, branch, peak.y).unwrap();
            assert!((ys - peak.y).abs() < 1e-4, "{sets:?}: {ys} vs {}", peak.y);
            for param in PARAMS {
                let (_, c) = tip_gap(&f, param, ml, branch, ys).unwrap();
                let dys = -c[1] / c[0];
                let hl = limit_hessian(&f, param, branch, ys).unwrap();
                let (fc_force, hc) = corner_side(&f, param, ys, t);
                let fl_force = limit_energy_force(&f, ml, branch, ys);
                // F is continuous at the kink, its slope is not: it rises on the profile and
                // falls on the corner.
                assert!(
                    (fc_force - fl_force).abs() < 1e-9,
                    "{param}: {fc_force} vs {fl_force}"
                );
                assert!(hl[(0, 0)] > 0.0 && hc[(0, 0)] < 0.0, "{param}: {hl} {hc}");
                let from_profile = hl[(0, 1)] + hl[(0, 0)] * dys;
                let from_corner = hc[(0, 1)] + hc[(0, 0)] * dys;
                let d = exact.get(param).unwrap();
                let tol = 1e-8 * (1.0 + d.abs());
                assert!(
                    (from_profile - d).abs() < tol,
                    "{param}: {from_profile} vs {d}"
                );
                assert!(
                    (from_corner - d).abs() < tol,
                    "{param}: {from_corner} vs {d}"
                );
            }
        }
    }

    /// The free energy with the end corner touching, V_C(θ1, Y, p) = V(θ1, θ2C): θ2C from
    /// |J + Rot(θ1 + θ2)(a, -b) - O| = Robj (the corner as in [`corner_side`]), A cos φ + B sin φ
    /// = k with q = J - O, A = q·(a, -b), B = q × (a, -b), at the root nearest `phi`. Value,
    /// gradient and Hessian in (θ1, Y, p).
    fn corner_free(
        f: &Design,
        param: Param,
        theta1: f64,
        y: f64,
        phi: f64,
    ) -> (f64, Vector3<f64>, Matrix3<f64>) {
        let p0 = value_of(f, param).unwrap();
        let q = SVector::from([theta1, y, p0]);
        hessian(
            |v: SVector<Dual2SVec64<3>, 3>| {
                let g = f.perturbed(param, v[2])?;
                let radius = g.radius()?;
                let tip = tip_angle(&g)?;
                let (a, b) = (radius * tip.sin(), g.d() + radius * (-tip.cos() + 1.0));
                let (s1, c1) = v[0].sin_cos();
                let qv = [c1 * g.l1() - g.l0(), s1 * g.l1() - v[1]];
                let aa = qv[0] * a - qv[1] * b;
                let bb = qv[1] * a + qv[0] * b;
                let k =
                    (g.robj() * g.robj() - (a * a + b * b) - (qv[0] * qv[0] + qv[1] * qv[1])) * 0.5;
                let r = (aa * aa + bb * bb).sqrt();
                let (base, delta) = (bb.atan2(aa), (k / r).acos());
                let turn = |t: Dual2SVec64<3>| t + (2.0 * PI) * ((phi - t.re) / (2.0 * PI)).round();
                let p = [turn(base + delta), turn(base - delta)]
                    .into_iter()
                    .min_by(|x, y| (x.re - phi).abs().total_cmp(&(y.re - phi).abs()))?;
                Some(crate::finger::energy::potential(&g, v[0], p - v[0]))
            },
            &q,
        )
        .unwrap()
    }

    #[test]
    fn both_sides_of_the_free_tip_kink_give_the_same_total_derivative() {
        // A spring finger without a limit (a seeded random design of the survey) pulled out:
        // the free finger's force rises with the contact on the profile and falls with the end
        // corner touching.
        let sets = [
            "L0=35.05173590647354",
            "L1=71.01353941731199",
            "L2=108.74652988822872",
            "r1=18.556933664262143",
            "r2=4.3639076239490935",
            "d=9.574800646830829",
            "Rph=198.05990845634057",
            "theta2_ml=none",
            "K=101.20230983636095",
            "theta2_0=-0.16698645973183407",
            "Fa=9.37756551792084",
            "Robj=58.12826089868748",
        ];
        let f = Design::from_sources(None, &sets).unwrap();
        let e = find_equilibria(&f)
            .into_iter()
            .find(Equilibrium::is_stable_grasp)
            .unwrap();
        assert_eq!(e.state, State::Free);
        let (out, inward) = (walk(&f, &e, Direction::Out), walk(&f, &e, Direction::In));
        let peak = holding_of(&f, &out, &inward).out;
        let exact = peak_sensitivity(&f, &out, &peak);
        assert!(exact.reason().is_none(), "{:?}", exact.reason());
        let fc = Finger::new(&f);
        let Relaxed::Free(t) = finger_on(&fc, &out, peak.y) else {
            panic!("not free at the peak");
        };
        let (ts, ys) = boundary_point(&f, Boundary::Tip, t, peak.y).unwrap();
        assert!((ys - peak.y).abs() < 1e-4, "{ys} vs {}", peak.y);
        let phi = ts + theta2_from_contact(&f, ts, 0.0, ys).unwrap();
        for param in PARAMS {
            if not_applicable(&f, param).is_some() {
                continue;
            }
            let st = boundary_terms(&f, param, Boundary::Tip, ts, ys).unwrap();
            let (_, gc, hc) = corner_free(&f, param, ts, ys, phi);
            // V and its gradient are continuous at the switch (the corner's V_θ vanishes too).
            let (_, gp, _) = hessian(
                |v: SVector<Dual2SVec64<3>, 3>| {
                    let g = f.perturbed(param, v[2])?;
                    free_energy(&g, v[0], Dual2SVec64::<3>::from(0.0), v[1])
                },
                &SVector::from([ts, ys, value_of(&f, param).unwrap()]),
            )
            .unwrap();
            for i in 0..3 {
                assert!(
                    (gc[i] - gp[i]).abs() < 1e-8 * (1.0 + gp[i].abs()),
                    "{param} [{i}]"
                );
            }
            // Either side's Hessian in the manifold form.
            let side = |h: &Matrix3<f64>| {
                let jz = Matrix2::new(st.g1[0], st.g1[1], h[(0, 0)], h[(0, 1)]);
                let dz = -jz.lu().solve(&Vector2::new(st.g1[2], h[(0, 2)])).unwrap();
                h[(1, 2)] + h[(1, 0)] * dz[0] + h[(1, 1)] * dz[1]
            };
            let d = exact.get(param).unwrap();
            let tol = 1e-7 * (1.0 + d.abs());
            assert!(
                (side(&st.h) - d).abs() < tol,
                "{param}: {} vs {d}",
                side(&st.h)
            );
            assert!((side(&hc) - d).abs() < tol, "{param}: {} vs {d}", side(&hc));
            // The kink: the reduced slope rises on the profile and falls on the corner.
            let corner_slope = hc[(1, 1)] - hc[(0, 1)] * hc[(0, 1)] / hc[(0, 0)];
            assert!(st.free_stiffness() > 0.0 && corner_slope < 0.0, "{param}");
        }
    }

    /// F = dV/dY against the limit on the profile, root `branch`.
    fn limit_energy_force(f: &Design, ml: f64, branch: usize, y: f64) -> f64 {
        crate::finger::energy::limit_derivatives(f, ml, branch, 0.0, y)
            .unwrap()
            .1
    }
}
