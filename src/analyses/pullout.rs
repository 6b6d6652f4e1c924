//! The quasi-static pull-out experiment of Section II.D: the object is moved along Y and at each
//! position the finger relaxes to the nearest minimum of V, starting from where it was. The
//! force Fobj,y = ∂V/∂Y is what the paper's sensor measures (Figs. 7-9); its zero crossings
//! with positive slope are the stable equilibria.
//!
//! At a fixed Y the finger has one degree of freedom, θ1: θ2 follows from the contact, on the
//! distal profile where that contact lies on the phalanx (Eq. 12) and at the phalanx's end corner
//! beyond it (GENERAL.md: the corner is a point, so the contact normal is along O - tip and
//! |O - tip| = Robj fixes θ2). The two contact curves θ2(θ1) meet tangentially where the profile's
//! contact reaches the tip, so V stays smooth across the switch. The mechanical limit confines
//! the finger to θ2(θ1, Y) <= θ2ML. The finger relaxes by a safeguarded
//! Newton descent on V(θ1; Y) inside that set; when the descent runs into the limit and the
//! energy still falls beyond it, the finger rests against the limit (the Karush-Kuhn-Tucker form
//! of Eq. 13). By the envelope theorem the force along the path is the partial derivative
//! ∂V/∂Y at the relaxed θ1.

use serde::Serialize;

use nalgebra::SVector;
use num_dual::{Dual2_64, DualNum, DualSVec64, gradient, hessian};

use crate::error::{Error, Result};
use crate::finger::design::Design;
use crate::finger::energy::potential;
use crate::finger::geometry::{
    ContactPoint, beyond_tip, contact_point, pinches, theta1_at_limit, theta2_from_contact,
    tip_angle, wrap,
};
use crate::general::design::GeneralDesign;
use crate::numerics::angle::atan2;

/// Where the finger is at one sample of the path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PathState {
    /// The distal phalanx is free (θ2 < θ2ML) and touches the object on its surface.
    Free,
    /// The distal phalanx rests against its mechanical limit.
    Limit,
    /// The object touches the distal phalanx's end corner (the tip of its profile, GENERAL.md),
    /// free or against the limit: past the tip, where the profile's contact would leave the
    /// phalanx (Eq. 12).
    Corner,
    /// The finger cannot touch the object at this Y (or closes past it): no contact force.
    NoContact,
}

impl PathState {
    /// The name used in JSON and CSV.
    pub fn name(self) -> &'static str {
        match self {
            PathState::Free => "free",
            PathState::Limit => "limit",
            PathState::Corner => "corner",
            PathState::NoContact => "no_contact",
        }
    }

    /// Whether the contact lies on the distal phalanx's profile (free or limit).
    pub fn on_phalanx(self) -> bool {
        matches!(self, PathState::Free | PathState::Limit)
    }

    /// Whether the finger touches the object (on its profile or at its end corner).
    pub fn touches(self) -> bool {
        self != PathState::NoContact
    }
}

/// One sample of the pull-out path.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Object position Yobj (mm).
    pub y: f64,
    /// Fobj,y = ∂V/∂Y (N): positive when the finger pulls the object back toward the palm.
    /// Zero without contact.
    pub force: f64,
    /// θ1 (rad), `None` without contact.
    pub theta1: Option<f64>,
    /// θ2 (rad), `None` without contact.
    pub theta2: Option<f64>,
    /// Ψ (rad), `None` for a straight phalanx or without contact.
    pub psi: Option<f64>,
    /// Contact position along the distal phalanx from its joint (mm), `None` without contact.
    pub contact: Option<f64>,
    /// Free, limit (on the profile), corner, or no contact.
    pub state: PathState,
    /// V at the relaxed finger (N·mm), `None` without contact.
    #[serde(skip)]
    pub energy: Option<f64>,
    /// Whether the equilibrium model covers this configuration: the contact pinches the object
    /// toward the line of symmetry ([`crate::finger::geometry::pinches`]) and the finger rests at a
    /// stationary point of V (free) or against its limit, not stopped by the edge of the
    /// domain (the proximal phalanx flat on the palm). Zero crossings count only here.
    #[serde(skip)]
    pub modelled: bool,
}

/// A zero crossing of the force on the phalanx: an equilibrium met along the path.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Crossing {
    /// Where the force vanishes (mm), by linear interpolation between samples.
    pub y: f64,
    /// Whether the force rises through zero with Y (negative to positive): stable.
    pub stable: bool,
}

/// A snap: the local minimum the finger was in disappears and θ1 jumps (Fig. 4's "θ1 rapidly
/// decreases").
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Snap {
    /// Object position of the sample after the jump (mm).
    pub y: f64,
    /// θ1 before the jump (rad).
    pub theta1_before: f64,
    /// θ1 after the jump (rad).
    pub theta1_after: f64,
}

/// A whole pull-out path, in the order it was run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Pullout {
    /// The samples, in the order of travel.
    pub samples: Vec<Sample>,
    /// Zero crossings of the force with the contact on the phalanx, in the order of travel.
    pub crossings: Vec<Crossing>,
    /// Snaps of the finger, in the order of travel.
    pub snaps: Vec<Snap>,
}

/// The range and direction of a pull-out run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PulloutOptions {
    /// Lowest object position (mm).
    pub from: f64,
    /// Highest object position (mm).
    pub to: f64,
    /// Distance between samples (mm).
    pub step: f64,
    /// Run from `to` down to `from` (the object pushed in) instead of pulling it out.
    pub reverse: bool,
}

impl Default for PulloutOptions {
    /// 40 to 200 mm in 0.5 mm steps, pulling out: the range of Figs. 7-9.
    fn default() -> Self {
        PulloutOptions {
            from: 40.0,
            to: 200.0,
            step: 0.5,
            reverse: false,
        }
    }
}

/// Most samples a run may have.
pub const MAX_SAMPLES: f64 = 1e7;

impl PulloutOptions {
    /// Check the range: finite, from < to, step > 0, and not more than [`MAX_SAMPLES`].
    pub fn validate(&self) -> Result<()> {
        let bad = |option: &str, value: f64, reason: &str| Error::InvalidOption {
            option: option.to_string(),
            value: value.to_string(),
            reason: reason.to_string(),
        };
        for (name, v) in [
            ("--from", self.from),
            ("--to", self.to),
            ("--step", self.step),
        ] {
            if !v.is_finite() {
                return Err(bad(name, v, "must be a finite number"));
            }
        }
        if !(self.from < self.to) {
            let reason = format!("must be smaller than --to = {}", self.to);
            return Err(bad("--from", self.from, &reason));
        }
        if !(self.step > 0.0) {
            return Err(bad("--step", self.step, "must be positive"));
        }
        if (self.to - self.from) / self.step > MAX_SAMPLES {
            let reason = format!(
                "gives more than {MAX_SAMPLES:e} samples over {}..{}",
                self.from, self.to
            );
            return Err(bad("--step", self.step, &reason));
        }
        Ok(())
    }

    /// The sample positions, in the order of travel.
    pub fn positions(&self) -> Vec<f64> {
        let n = ((self.to - self.from) / self.step + 1e-9).floor() as usize;
        let mut ys: Vec<f64> = (0..=n).map(|i| self.from + self.step * i as f64).collect();
        if self.reverse {
            ys.reverse();
        }
        ys
    }
}

/// The paper's finger together with the end corner of its distal phalanx, placed as the general
/// model places it ([`crate::general::design::Phalanx::corner`]: the profile's far end).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Finger<'a> {
    pub(crate) f: &'a Design,
    /// The end corner in the distal phalanx's frame (mm): the corner is J + Rot(φ) `corner`.
    corner: [f64; 2],
    /// The distal phalanx's reach from its joint (mm): no point of its profile ahead of the
    /// joint and up to the corner is farther from J than the corner (along the arc both of the
    /// corner's coordinates grow from the joint end).
    reach: f64,
}

impl<'a> Finger<'a> {
    pub(crate) fn new(f: &'a Design) -> Finger<'a> {
        let (a, b) = GeneralDesign::from_paper(f).phalanges[1].corner();
        Finger {
            f,
            corner: [a, -b],
            reach: a.hypot(b),
        }
    }
}

/// Which part of the distal phalanx touches the object.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Touch {
    /// Its profile (arc or straight), within the phalanx (Eq. 12).
    Profile,
    /// Its end corner, a point.
    Corner,
}

/// A φ with A cos φ + B sin φ = k at the upper end of the interval where A cos φ + B sin φ < k:
/// φ = atan2(B, A) - acos(k / |(A, B)|). `None` where |k| > |(A, B)|.
fn upper_rotation<D: DualNum<Primitive = f64>>(a: D, b: D, k: D) -> Option<D> {
    let r = (a.clone() * a.clone() + b.clone() * b.clone()).sqrt();
    let ratio = k / r;
    if !(ratio.re().abs() <= 1.0) {
        return None;
    }
    Some(atan2(b, a) - ratio.acos())
}

/// θ2 (rad) at which the end corner touches the object at (0, y) with the proximal phalanx at
/// θ1. With q = J - O and p the corner in the distal frame, |q + Rot(φ) p| = Robj reads
/// A cos φ + B sin φ = k, A = q·p, B = q × p, k = (Robj² - |p|² - |q|²)/2, and the corner lies
/// inside the object where A cos φ + B sin φ < k. The finger closes onto the object from open
/// (φ falling), so it meets the object at the upper end of that interval ([`upper_rotation`]).
fn corner_theta2<D: DualNum<Primitive = f64>>(fc: &Finger, theta1: D, y: D) -> Option<D> {
    let f = fc.f;
    let (s1, c1) = theta1.sin_cos();
    let qx = c1 * f.l1() - f.l0();
    let qy = s1 * f.l1() - y;
    let [px, py] = fc.corner;
    let a = qx.clone() * px + qy.clone() * py;
    let b = qy.clone() * px - qx.clone() * py;
    let k =
        (-(qx.clone() * qx + qy.clone() * qy) + (f.robj() * f.robj() - px * px - py * py)) * 0.5;
    let phi = upper_rotation(a, b, k)?;
    Some(wrap(phi - theta1))
}

/// θ1 (rad) at which the end corner touches the object at (0, y) with the distal joint held at
/// θ2 = `theta2` (the limit): the corner J1 + Rot(θ1) w with w = (L1, 0) + Rot(θ2) p turns
/// rigidly about J1, |J1 - O + Rot(θ1) w| = Robj. Both roots.
fn corner_theta1_at_limit(fc: &Finger, theta2: f64, y: f64) -> [Option<f64>; 2] {
    let f = fc.f;
    let [px, py] = fc.corner;
    let (s, c) = theta2.sin_cos();
    let w = [f.l1() + c * px - s * py, s * px + c * py];
    let q = [-f.l0(), -y];
    let a = q[0] * w[0] + q[1] * w[1];
    let b = q[1] * w[0] - q[0] * w[1];
    let k = 0.5 * (f.robj() * f.robj() - (w[0] * w[0] + w[1] * w[1]) - (q[0] * q[0] + q[1] * q[1]));
    let r = a.hypot(b);
    if !((k / r).abs() <= 1.0) {
        return [None, None];
    }
    let (base, delta) = (b.atan2(a), (k / r).acos());
    [Some(wrap(base + delta)), Some(wrap(base - delta))]
}

/// θ2 (rad) where the distal phalanx, closing from open with the proximal phalanx at θ1, first
/// touches the object at (0, y), and what touches: the profile where its contact lies on the
/// phalanx ([`theta2_from_contact`], Eq. 12), the end corner beyond. `None` without contact.
pub(crate) fn touching_theta2<D: DualNum<Primitive = f64>>(
    fc: &Finger,
    theta1: D,
    y: D,
) -> Option<(D, Touch)> {
    let f = fc.f;
    if let Some(t2) = theta2_from_contact(f, theta1.clone(), D::from(0.0), y.clone()) {
        let cp = contact_point(f, theta1.re(), t2.re(), 0.0, y.re());
        if !beyond_tip(f, &cp) {
            return Some((t2, Touch::Profile));
        }
    }
    corner_theta2(fc, theta1, y).map(|t2| (t2, Touch::Corner))
}

/// V(θ1, Y) (N·mm) with θ2 from the contact ([`touching_theta2`]) and Eq. 15's potential.
pub(crate) fn contact_energy<D: DualNum<Primitive = f64>>(
    fc: &Finger,
    theta1: D,
    y: D,
) -> Option<D> {
    let (theta2, _) = touching_theta2(fc, theta1.clone(), y)?;
    Some(potential(fc.f, theta1, theta2))
}

/// V(θ1; Y) and its first two θ1-derivatives at fixed Y, with θ2 and dθ2/dθ1.
#[derive(Debug, Clone, Copy)]
struct Probe {
    v: f64,
    dv: f64,
    d2v: f64,
    theta2: f64,
    dtheta2: f64,
}

fn probe(fc: &Finger, y: f64, theta1: f64) -> Option<Probe> {
    // The physical domain: the proximal phalanx above the palm.
    if !(theta1 > 0.0 && theta1 < std::f64::consts::PI) {
        return None;
    }
    // One second-order evaluation gives V's and θ2's derivatives along θ1 together.
    let t = Dual2_64::from_re(theta1).derivative();
    let (t2, _) = touching_theta2(fc, t, Dual2_64::from(y))?;
    let e = potential(fc.f, t, t2);
    let (v, dv, d2v) = (e.re, e.v1, e.v2);
    let (theta2, dtheta2) = (t2.re, t2.v1);
    Some(Probe {
        v,
        dv,
        d2v,
        theta2,
        dtheta2,
    })
}

/// Where the finger relaxed to at one Y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Relaxed {
    Free(f64),
    Limit(f64),
    NoContact,
}

impl Relaxed {
    /// θ1 (rad) where the finger touches.
    pub(crate) fn theta1(self) -> Option<f64> {
        match self {
            Relaxed::Free(t) | Relaxed::Limit(t) => Some(t),
            Relaxed::NoContact => None,
        }
    }
}

fn exceeds(f: &Design, theta2: f64) -> bool {
    f.limit().is_some_and(|ml| theta2 > ml)
}

/// The θ1 at which θ2(θ1, Y) = θ2ML nearest to `near`: the roots of the contact condition at
/// the limit, on the profile and at the corner, that [`touching_theta2`] confirms.
fn limit_theta1(fc: &Finger, y: f64, near: f64) -> Option<f64> {
    let f = fc.f;
    let ml = f.limit()?;
    let [a, b] = theta1_at_limit(f, ml, 0.0, y);
    let [c, d] = corner_theta1_at_limit(fc, ml, y);
    let mut roots = [a, b, c, d];
    // Nearest first (a stable sort: of equally near roots the first listed), then the first
    // that the contact confirms: the same root as confirming all and taking the nearest, with
    // one or two evaluations of the contact instead of four (this runs at every step along a
    // limit branch).
    roots.sort_by(|x, y| match (x, y) {
        (Some(x), Some(y)) => (x - near).abs().total_cmp(&(y - near).abs()),
        (Some(_), None) => std::cmp::Ordering::Less,
        (None, Some(_)) => std::cmp::Ordering::Greater,
        (None, None) => std::cmp::Ordering::Equal,
    });
    roots
        .into_iter()
        .flatten()
        .filter(|t| *t > 0.0 && *t < std::f64::consts::PI)
        .find(|&t| touching_theta2(fc, t, y).is_some_and(|(t2, _)| (t2 - ml).abs() < 1e-7))
}

/// At the limit θ1 = `tb`: does the energy rise into the free side (the finger stays on the
/// limit)? Returns the free side's direction otherwise.
fn limit_holds(p: &Probe) -> (bool, f64) {
    // The free side is where θ2 decreases: direction -sign(dθ2/dθ1).
    let inward = -p.dtheta2.signum();
    (p.dv * inward >= 0.0, inward)
}

const MAX_STEP: f64 = 0.05;

/// Relax the finger at object position `y`, starting from θ1 = `start`.
pub(crate) fn relax(fc: &Finger, y: f64, start: f64) -> Relaxed {
    let f = fc.f;
    let gtol = 1e-11 * f.fa() * f.r1();
    let mut t = start;
    let mut p = match probe(fc, y, t) {
        Some(p) if !exceeds(f, p.theta2) => p,
        Some(_) => {
            // The start lies beyond the limit: begin on the limit.
            let Some(tb) = limit_theta1(fc, y, t) else {
                return Relaxed::NoContact;
            };
            let Some(pb) = probe(fc, y, tb) else {
                return Relaxed::NoContact;
            };
            let (holds, inward) = limit_holds(&pb);
            if holds {
                return Relaxed::Limit(tb);
            }
            t = tb + 1e-9 * inward;
            match probe(fc, y, t) {
                Some(p) => p,
                None => return Relaxed::NoContact,
            }
        }
        None => return Relaxed::NoContact,
    };
    for _ in 0..200 {
        if p.dv.abs() <= gtol && p.d2v > 0.0 {
            return Relaxed::Free(t);
        }
        let downhill = -p.dv.signum();
        let mut step = if p.d2v > 0.0 {
            -p.dv / p.d2v
        } else {
            downhill * MAX_STEP
        };
        step = step.clamp(-MAX_STEP, MAX_STEP);
        if step == 0.0 {
            return Relaxed::Free(t);
        }
        let mut accepted = None;
        for _ in 0..60 {
            let tn = t + step;
            match probe(fc, y, tn) {
                None => step *= 0.5,
                Some(q) if exceeds(f, q.theta2) => {
                    // The descent runs into the limit between t and tn.
                    let Some(tb) = limit_theta1(fc, y, t) else {
                        step *= 0.5;
                        continue;
                    };
                    if (tb - t) * step <= 0.0 || (tb - t).abs() > step.abs() {
                        step *= 0.5;
                        continue;
                    }
                    let Some(pb) = probe(fc, y, tb) else {
                        step *= 0.5;
                        continue;
                    };
                    if limit_holds(&pb).0 {
                        return Relaxed::Limit(tb);
                    }
                    // A free minimum lies before the limit: shorten the step.
                    step = 0.5 * (tb - t);
                }
                Some(q)
                    if q.v <= p.v + 1e-4 * p.dv * step
                        || (q.v - p.v).abs() <= 1e-14 * p.v.abs() =>
                {
                    accepted = Some((tn, q));
                    break;
                }
                Some(_) => step *= 0.5,
            }
            if step.abs() < 1e-14 {
                break;
            }
        }
        match accepted {
            Some((tn, q)) => {
                let moved = (tn - t).abs();
                t = tn;
                p = q;
                if moved < 1e-13 && p.d2v > 0.0 {
                    return Relaxed::Free(t);
                }
            }
            // No step downhill stays in contact: the finger closes past the object.
            None if p.d2v > 0.0 && p.dv.abs() <= 1e3 * gtol => return Relaxed::Free(t),
            None => return Relaxed::NoContact,
        }
    }
    Relaxed::Free(t)
}

/// The most open θ1 at which the finger touches the object at `y` without exceeding the limit
/// and closing further lowers V (dV/dθ1 > 0): where the finger first meets the object when it
/// closes from open. (Where the contact only grazes the object, as the end corner does at the
/// edge of its reach, V falls the other way: the finger slides off there, not onto the object.)
pub(crate) fn first_touch(fc: &Finger, y: f64) -> Option<f64> {
    let n = 400;
    // The most open θ1 of the grid that touches, should none of them lower V on closing.
    let mut touching = None;
    let (lo, hi) = reach_range(fc, y, n);
    for i in (lo..hi).rev() {
        let t = std::f64::consts::PI * i as f64 / n as f64;
        // Out of the distal phalanx's reach from its joint J(θ1) the object touches nothing.
        let (jx, jy) = (-fc.f.l0() + fc.f.l1() * t.cos(), fc.f.l1() * t.sin());
        if jx.hypot(y - jy) > fc.f.robj() + fc.reach + 1e-6 {
            continue;
        }
        // The contact in f64 first (most of the grid misses the object, and a pull-out past
        // the escape misses it everywhere); the second-order probe only where it touches.
        if touching_theta2(fc, t, y).is_none_or(|(t2, _)| exceeds(fc.f, t2)) {
            continue;
        }
        if let Some(p) = probe(fc, y, t).filter(|p| !exceeds(fc.f, p.theta2)) {
            if p.dv > 0.0 {
                return Some(t);
            }
            touching.get_or_insert(t);
        }
    }
    touching.or_else(|| limit_theta1(fc, y, std::f64::consts::FRAC_PI_2))
}

/// The grid indices i in [lo, hi) of `first_touch`'s θ1 = π i / n, 1 <= i < n, that can lie within
/// the distal phalanx's reach of the object at (0, y): |J(θ1) - O| <= Robj + reach + 1e-6 with
/// J = (-L0 + L1 cos θ1, L1 sin θ1). Since |J - O|² = L0² + L1² + y² - 2 L1 ρ cos(θ1 - α),
/// ρ = |(L0, y)|, α = atan2(y, L0), the reach is the θ1-interval |θ1 - α| <= acos(k),
/// k = (L0² + L1² + y² - R²) / (2 L1 ρ), widened by 1e-6 rad for rounding; the scan tests every
/// index in it again, so the range only skips indices the test would skip.
fn reach_range(fc: &Finger, y: f64, n: usize) -> (usize, usize) {
    let (l0, l1) = (fc.f.l0(), fc.f.l1());
    let reach = fc.f.robj() + fc.reach + 1e-6;
    if !(y > 0.0) {
        // α would leave (0, π) and the interval could wrap: scan everything.
        return (1, n);
    }
    let rho = l0.hypot(y);
    let k = (l0 * l0 + l1 * l1 + y * y - reach * reach) / (2.0 * l1 * rho);
    if !(k <= 1.0) {
        // The object lies beyond the reach for every θ1 (or the numbers are not finite: scan
        // nothing only when that is certain).
        return if k.is_finite() { (1, 1) } else { (1, n) };
    }
    if k <= -1.0 {
        return (1, n);
    }
    let (alpha, half) = (y.atan2(l0), k.acos());
    let to_index = |t: f64| t * n as f64 / std::f64::consts::PI;
    let lo = to_index(alpha - half - 1e-6).ceil().max(1.0);
    let hi = (to_index(alpha + half + 1e-6).floor() + 1.0).min(n as f64);
    if lo >= hi {
        return (1, 1);
    }
    (lo as usize, hi as usize)
}

/// Whether the end corner's push on the object, along O - corner, points toward the line of
/// symmetry (+x): the corner lies left of the object's centre.
fn corner_pinches(fc: &Finger, theta1: f64, theta2: f64) -> bool {
    let f = fc.f;
    let phi = theta1 + theta2;
    let [px, py] = fc.corner;
    let ex = -f.l0() + f.l1() * theta1.cos() + phi.cos() * px - phi.sin() * py;
    ex < 0.0
}

/// The sample at a relaxed configuration, with dθ1/dY along the path for snap detection.
pub(crate) fn sample(fc: &Finger, y: f64, r: Relaxed) -> (Sample, f64) {
    let f = fc.f;
    let no_contact = Sample {
        y,
        force: 0.0,
        theta1: None,
        theta2: None,
        psi: None,
        contact: None,
        state: PathState::NoContact,
        energy: None,
        modelled: false,
    };
    let Some(theta1) = r.theta1() else {
        return (no_contact, 0.0);
    };
    let Some((theta2, touch)) = touching_theta2(fc, theta1, y) else {
        return (no_contact, 0.0);
    };
    // dV/dθ1 along the contact at the relaxed θ1 (for the stationarity test below).
    let mut dv = f64::NAN;
    let (theta2, energy, force, slope) = match (r, f.limit()) {
        (Relaxed::Limit(_), Some(ml)) => {
            // θ1(Y) from θ2(θ1, Y) = θ2ML: dθ1/dY = -(∂θ2/∂Y)/(∂θ2/∂θ1), and V = Fa r1 θ1(Y)
            // + const (Section II.B.2), so the force is Fa r1 dθ1/dY.
            let q = SVector::from([theta1, y]);
            let g = gradient(
                |v: SVector<DualSVec64<2>, 2>| touching_theta2(fc, v[0], v[1]).map(|t| t.0),
                &q,
            );
            let dtheta1 = g.map_or(f64::NAN, |(_, g)| -g[1] / g[0]);
            let v = potential(f, theta1, ml);
            (ml, v, f.fa() * f.r1() * dtheta1, dtheta1)
        }
        _ => {
            let q = SVector::from([theta1, y]);
            match hessian(|v: SVector<_, 2>| contact_energy(fc, v[0], v[1]), &q) {
                Some((v, g, h)) => {
                    dv = g[0];
                    (theta2, v, g[1], -h[(0, 1)] / h[(0, 0)])
                }
                None => (theta2, f64::NAN, f64::NAN, f64::NAN),
            }
        }
    };
    // A free finger must sit where dV/dθ1 vanishes; one stopped at the edge of the domain
    // (θ1 = 0: flat on the palm) is held by a constraint the model does not describe.
    // (dV/dθ1 of V(θ1, θ2(θ1, Y)) is the gradient's first entry of the Hessian's evaluation
    // above: the same quantity as the relaxation's probe, read instead of evaluated again.)
    let stationary = match r {
        Relaxed::Free(_) => dv.abs() <= 1e-6 * f.fa() * f.r1(),
        _ => true,
    };
    let (state, psi, contact, pinch) = match touch {
        Touch::Profile => {
            let cp: ContactPoint = contact_point(f, theta1, theta2, 0.0, y);
            let state = if matches!(r, Relaxed::Limit(_)) {
                PathState::Limit
            } else {
                PathState::Free
            };
            (state, cp.psi, cp.along, pinches(f, theta1, theta2, 0.0))
        }
        Touch::Corner => (
            PathState::Corner,
            tip_angle(f),
            fc.corner[0],
            corner_pinches(fc, theta1, theta2),
        ),
    };
    let s = Sample {
        y,
        force,
        theta1: Some(theta1),
        theta2: Some(theta2),
        psi,
        contact: Some(contact),
        state,
        energy: Some(energy),
        modelled: pinch && stationary,
    };
    (s, slope)
}

/// Move the finger to object position `y`: relax from where it was (`at`), or close onto the
/// object from open when it had no contact or no longer touches it (a long step).
pub(crate) fn step_to(fc: &Finger, at: Option<Relaxed>, y: f64) -> Relaxed {
    let from_open =
        |fc: &Finger| first_touch(fc, y).map_or(Relaxed::NoContact, |t| relax(fc, y, t));
    match at.and_then(Relaxed::theta1) {
        Some(t) => match relax(fc, y, t) {
            Relaxed::NoContact => from_open(fc),
            r => r,
        },
        None => from_open(fc),
    }
}

/// Run the pull-out experiment on a design.
pub fn try_pullout(f: &Design, opts: &PulloutOptions) -> Result<Pullout> {
    opts.validate()?;
    let fc = Finger::new(f);
    let ys = opts.positions();
    let mut samples = Vec::with_capacity(ys.len());
    let mut slopes = Vec::with_capacity(ys.len());
    let mut fingers = Vec::with_capacity(ys.len());
    let mut at: Option<Relaxed> = None;
    for &y in &ys {
        let r = step_to(&fc, at, y);
        let (s, slope) = sample(&fc, y, r);
        samples.push(s);
        slopes.push(slope);
        fingers.push(r);
        at = Some(r);
    }
    let snaps = find_snaps(&fc, &samples, &fingers, &slopes, opts.step);
    let crossings = find_crossings(&samples, &snaps);
    Ok(Pullout {
        samples,
        crossings,
        snaps,
    })
}

/// Whether the path snaps between two neighbouring samples: `a` at `a.0` with the finger `a.1`
/// and the sample `a.2`, and `b`, the next sample along the path, `step` mm away
/// ([`snap_at`]).
pub(crate) fn snapped(
    fc: &Finger,
    a: (f64, Relaxed, &Sample),
    b: &Sample,
    slope: f64,
    step: f64,
) -> bool {
    snap_at(fc, a, b, slope, step).is_some()
}

/// Where the path snaps between two neighbouring samples, if it does: `a` at `a.0` with the
/// finger `a.1` and the sample `a.2`, and `b`, the next sample along the path, `step` mm away.
/// Returns the last position on `a`'s branch before the jump (within 1e-7 mm) with the finger
/// there.
///
/// A candidate is a pair where θ1 jumps by more than 0.01 rad plus three times what the slope
/// dθ1/dY on either side predicts over the step (`slope`, the smaller one: before a fold the
/// slope diverges, after the jump it is ordinary again), or where the finger's state changes
/// (free, limit, corner: a release from the limit may jump in θ2 with little change of θ1). The
/// candidate is confirmed by bisection: the path followed from `a` is halved toward the half
/// where θ1 changes most, down to 1e-7 mm, and a snap still jumps there by more than 5e-3 rad.
/// A kink of the path (the finger leaving or reaching the joint limit, the contact passing the
/// tip) or a steep but continuous stretch changes θ1 in proportion to the interval and is no
/// snap.
pub(crate) fn snap_at(
    fc: &Finger,
    a: (f64, Relaxed, &Sample),
    b: &Sample,
    slope: f64,
    step: f64,
) -> Option<(f64, Relaxed)> {
    let (Some(t0), Some(t1)) = (a.2.theta1, b.theta1) else {
        return None;
    };
    let smooth = if slope.is_finite() {
        3.0 * slope.abs() * step
    } else {
        0.0
    };
    if (t1 - t0).abs() <= 0.01 + smooth && a.2.state == b.state {
        return None;
    }
    let (mut ya, mut ra, mut ta) = (a.0, a.1, t0);
    let (mut yb, mut tb) = (b.y, t1);
    for _ in 0..40 {
        if (yb - ya).abs() < 1e-7 {
            break;
        }
        let ym = 0.5 * (ya + yb);
        let rm = step_to(fc, Some(ra), ym);
        let (Some(tm), Some(tn)) = (rm.theta1(), step_to(fc, Some(rm), yb).theta1()) else {
            // The contact is lost in between: the path ends there, which is no smooth path.
            return Some((ya, ra));
        };
        if (tm - ta).abs() >= (tn - tm).abs() {
            (yb, tb) = (ym, tm);
        } else {
            (ya, ra, ta, tb) = (ym, rm, tm, tn);
        }
        if (tb - ta).abs() <= 5e-3 {
            // The larger half already changes θ1 by less than a snap jumps: no jump.
            return None;
        }
    }
    ((tb - ta).abs() > 5e-3).then_some((ya, ra))
}

/// The snaps of a pull-out run ([`snapped`] between neighbouring samples).
fn find_snaps(
    fc: &Finger,
    samples: &[Sample],
    fingers: &[Relaxed],
    slopes: &[f64],
    step: f64,
) -> Vec<Snap> {
    let mut snaps = Vec::new();
    for i in 1..samples.len() {
        let (a, b) = (&samples[i - 1], &samples[i]);
        let slope = slopes[i - 1].abs().min(slopes[i].abs());
        if snapped(fc, (a.y, fingers[i - 1], a), b, slope, step)
            && let (Some(t0), Some(t1)) = (a.theta1, b.theta1)
        {
            snaps.push(Snap {
                y: b.y,
                theta1_before: t0,
                theta1_after: t1,
            });
        }
    }
    snaps
}

/// Zero crossings of the force between neighbouring samples that touch the object (profile or
/// end corner) in configurations the equilibrium model covers ([`Sample::modelled`]), not
/// across a snap.
fn find_crossings(samples: &[Sample], snaps: &[Snap]) -> Vec<Crossing> {
    let mut out = Vec::new();
    for w in samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if !(a.state.touches() && b.state.touches() && a.modelled && b.modelled) {
            continue;
        }
        if snaps.iter().any(|s| s.y == b.y) {
            continue;
        }
        if a.force == 0.0 || a.force * b.force < 0.0 {
            let y = a.y + (b.y - a.y) * a.force / (a.force - b.force);
            let rising = (b.force - a.force) / (b.y - a.y) > 0.0;
            out.push(Crossing { y, stable: rising });
        }
    }
    out
}

/// Against the limit at object position `y` and θ1 = `theta1`: whether the contact presses the
/// distal phalanx onto the limit (Eq. 13, in its energy form: V rises into the free side).
/// `None` where the object cannot touch the phalanx there.
pub fn presses_limit(f: &Design, y: f64, theta1: f64) -> Option<bool> {
    probe(&Finger::new(f), y, theta1).map(|p| limit_holds(&p).0)
}

/// The lowest θ1 the mechanical limit allows at object position `y` (Fig. 5's lower bound):
/// the root of θ2(θ1, Y) = θ2ML nearest to `near`.
pub fn limit_bound(f: &Design, y: f64, near: f64) -> Option<f64> {
    limit_theta1(&Finger::new(f), y, near)
}

/// Relax the finger at one object position from the open hand (as at the first sample).
pub fn relaxed_at(f: &Design, y: f64) -> Option<Sample> {
    let fc = Finger::new(f);
    let start = first_touch(&fc, y)?;
    Some(sample(&fc, y, relax(&fc, y, start)).0)
}
