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
//! moves: dFmax/dp = F_p + F_Y dY_s/dp with Ψ(Y_s, p) = Ψtip(p). Where the force
//! peaks at the end of its branch (a snap, the contact lost, the palm), at another change of the
//! finger's state (free ↔ limit, free → corner) or with the end corner touching, the derivative
//! is not given: such a direction reports `null` and the reason, never a number that might be
//! wrong.
//!
//! Units: dY/dp in mm per unit of p (mm/mm, mm/rad, mm/N, mm/(N·mm/rad)); dF/dp in N per unit.

use nalgebra::{Matrix2, SVector, Vector2};
use num_dual::{Dual2SVec64, DualSVec64, gradient, hessian};
use serde_json::{Map, Value as Json};

use crate::analyses::pullout::{Finger, PathState, Relaxed, sample, step_to};
use crate::analyses::quality::{Direction, Holding, Peak, Stop, Walk, holding_of, resume, walk};
use crate::finger::design::{Design, Param, Value};
use crate::finger::energy::{free_energy, limit_energy};
use crate::finger::equilibrium::{Equilibrium, State, find_equilibria, nearest_branch};
use crate::finger::geometry::{contact_angle, theta1_at_limit, tip_angle};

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
    if (y - peak.end).abs() < END_GAP {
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
    let fc = Finger::new(f);
    let r = finger_on(&fc, w, y);
    let (s, _) = sample(&fc, y, r);
    match s.state {
        PathState::Corner => {
            return Nd(
                "the force peaks with the end corner of the distal phalanx touching, which is not differentiated",
            );
        }
        PathState::NoContact => return Nd("no contact at the peak"),
        PathState::Free | PathState::Limit => {}
    }
    let sign = match w.direction {
        Direction::Out => 1.0,
        Direction::In => -1.0,
    };
    let state_at = |dy: f64| sample(&fc, y + dy, step_to(&fc, Some(r), y + dy)).0.state;
    let (before, after) = (state_at(-sign * END_GAP), state_at(sign * END_GAP));
    if s.state == PathState::Limit
        && before == PathState::Limit
        && after == PathState::Corner
        && let (Relaxed::Limit(t), Some(ml)) = (r, f.limit())
    {
        return tip_kink(f, ml, t, y, sign);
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
    // Refine the switch by Newton steps on c(Y) = 0 (the golden-section peak is within 1e-5 mm).
    let mut ys = y;
    for _ in 0..20 {
        let Some((c, g)) = tip_gap(f, Param::L1, ml, branch, ys) else {
            return Nd("the energy's derivatives cannot be computed at the peak");
        };
        let step = c / g[0];
        ys -= step;
        if !(step.abs() > 1e-13 * ys.abs()) {
            break;
        }
    }
    if !((ys - y).abs() < END_GAP) {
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
        let mut m = Map::new();
        m.insert("Y".into(), by_symbol(&self.y));
        let hf = self.holding_force.as_ref().map_or(Json::Null, |h| {
            let mut o = Map::new();
            o.insert("out".into(), h.out.to_json());
            o.insert("in".into(), h.inward.to_json());
            let reasons: Map<_, _> = [("out", &h.out), ("in", &h.inward)]
                .into_iter()
                .filter_map(|(k, s)| s.reason().map(|r| (k.to_string(), Json::from(r))))
                .collect();
            o.insert("not_differentiable".into(), Json::Object(reasons));
            Json::Object(o)
        });
        m.insert("holding_force".into(), hf);
        let skipped: Map<_, _> = self
            .skipped
            .iter()
            .map(|(p, r)| (p.symbol().to_string(), Json::from(*r)))
            .collect();
        m.insert("skipped".into(), Json::Object(skipped));
        Json::Object(m)
    }
}
