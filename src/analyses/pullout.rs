//! The quasi-static pull-out experiment of Section II.D: the object is moved along Y and at each
//! position the finger relaxes to the nearest minimum of V, starting from where it was. The
//! force Fobj,y = ∂V/∂Y is what the paper's sensor measures (Figs. 7-9); its zero crossings
//! with positive slope are the stable equilibria.
//!
//! At a fixed Y the finger has one degree of freedom, θ1 (θ2 follows from the contact), and the
//! mechanical limit confines it to θ2(θ1, Y) <= θ2ML. The finger relaxes by a safeguarded
//! Newton descent on V(θ1; Y) inside that set; when the descent runs into the limit and the
//! energy still falls beyond it, the finger rests against the limit (the Karush-Kuhn-Tucker form
//! of Eq. 13). By the envelope theorem the force along the path is the partial derivative
//! ∂V/∂Y at the relaxed θ1.

use serde::Serialize;

use num_dual::{Dual2_64, Dual64, first_derivative, second_derivative};

use crate::error::{Error, Result};
use crate::finger::design::Design;
use crate::finger::energy::free_energy;
use crate::finger::geometry::{
    ContactPoint, beyond_tip, contact_point, pinches, theta1_at_limit, theta2_from_contact,
};

/// Where the finger is at one sample of the path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PathState {
    /// The distal phalanx is free (θ2 < θ2ML) and touches the object on its surface.
    Free,
    /// The distal phalanx rests against its mechanical limit.
    Limit,
    /// The relaxed contact would lie beyond the phalanx's tip (Eq. 12): the model no longer
    /// describes the real finger, whose tip corner touches the object.
    BeyondTip,
    /// The finger cannot touch the object at this Y (or closes past it): no contact force.
    NoContact,
}

impl PathState {
    /// The name used in JSON and CSV.
    pub fn name(self) -> &'static str {
        match self {
            PathState::Free => "free",
            PathState::Limit => "limit",
            PathState::BeyondTip => "beyond_tip",
            PathState::NoContact => "no_contact",
        }
    }

    /// Whether the contact lies on the modelled phalanx (free or limit).
    pub fn on_phalanx(self) -> bool {
        matches!(self, PathState::Free | PathState::Limit)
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
    /// Free, limit, beyond the tip, or no contact.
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

/// V(θ1; Y) and its first two θ1-derivatives at fixed Y, with θ2 and dθ2/dθ1.
#[derive(Debug, Clone, Copy)]
struct Probe {
    v: f64,
    dv: f64,
    d2v: f64,
    theta2: f64,
    dtheta2: f64,
}

fn probe(f: &Design, y: f64, theta1: f64) -> Option<Probe> {
    // The physical domain: the proximal phalanx above the palm.
    if !(theta1 > 0.0 && theta1 < std::f64::consts::PI) {
        return None;
    }
    let (v, dv, d2v) = second_derivative(
        |t: Dual2_64| free_energy(f, t, Dual2_64::from(0.0), Dual2_64::from(y)),
        theta1,
    )?;
    let (theta2, dtheta2) = first_derivative(
        |t: Dual64| theta2_from_contact(f, t, Dual64::from(0.0), Dual64::from(y)),
        theta1,
    )?;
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
enum Relaxed {
    Free(f64),
    Limit(f64),
    NoContact,
}

fn exceeds(f: &Design, theta2: f64) -> bool {
    f.limit().is_some_and(|ml| theta2 > ml)
}

/// The θ1 at which θ2(θ1, Y) = θ2ML nearest to `near` (both roots of the contact condition at
/// the limit are candidates).
fn limit_theta1(f: &Design, y: f64, near: f64) -> Option<f64> {
    let ml = f.limit()?;
    theta1_at_limit(f, ml, 0.0, y)
        .into_iter()
        .flatten()
        .filter(|t| *t > 0.0 && *t < std::f64::consts::PI)
        .filter(|t| probe(f, y, *t).is_some_and(|p| (p.theta2 - ml).abs() < 1e-7))
        .min_by(|a, b| (a - near).abs().total_cmp(&(b - near).abs()))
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
fn relax(f: &Design, y: f64, start: f64) -> Relaxed {
    let gtol = 1e-11 * f.fa() * f.r1();
    let mut t = start;
    let mut p = match probe(f, y, t) {
        Some(p) if !exceeds(f, p.theta2) => p,
        Some(_) => {
            // The start lies beyond the limit: begin on the limit.
            let Some(tb) = limit_theta1(f, y, t) else {
                return Relaxed::NoContact;
            };
            let Some(pb) = probe(f, y, tb) else {
                return Relaxed::NoContact;
            };
            let (holds, inward) = limit_holds(&pb);
            if holds {
                return Relaxed::Limit(tb);
            }
            t = tb + 1e-9 * inward;
            match probe(f, y, t) {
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
            match probe(f, y, tn) {
                None => step *= 0.5,
                Some(q) if exceeds(f, q.theta2) => {
                    // The descent runs into the limit between t and tn.
                    let Some(tb) = limit_theta1(f, y, t) else {
                        step *= 0.5;
                        continue;
                    };
                    if (tb - t) * step <= 0.0 || (tb - t).abs() > step.abs() {
                        step *= 0.5;
                        continue;
                    }
                    let Some(pb) = probe(f, y, tb) else {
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

/// The most open θ1 at which the finger touches the object at `y` without exceeding the limit:
/// where the finger first meets the object when it closes from open.
fn first_touch(f: &Design, y: f64) -> Option<f64> {
    let n = 400;
    (1..n)
        .rev()
        .map(|i| std::f64::consts::PI * i as f64 / n as f64)
        .find(|&t| probe(f, y, t).is_some_and(|p| !exceeds(f, p.theta2)))
        .or_else(|| limit_theta1(f, y, std::f64::consts::FRAC_PI_2))
}

/// The sample at a relaxed configuration, with dθ1/dY along the path for snap detection.
fn sample(f: &Design, y: f64, r: Relaxed) -> (Sample, f64) {
    let (theta1, theta2, state) = match r {
        Relaxed::NoContact => {
            let s = Sample {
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
            return (s, 0.0);
        }
        Relaxed::Free(t) => (
            t,
            theta2_from_contact(f, t, 0.0, y).unwrap_or(f64::NAN),
            PathState::Free,
        ),
        Relaxed::Limit(t) => (t, f.limit().unwrap_or(f64::NAN), PathState::Limit),
    };
    let (energy, force, slope) = match state {
        PathState::Limit => {
            // V(Y) = Fa r1 θ1(Y) + const on the branch through θ1 (Section II.B.2).
            let ml = theta2;
            let branch = theta1_at_limit(f, ml, 0.0, y)
                .iter()
                .enumerate()
                .filter_map(|(i, r)| r.map(|r| (i, (r - theta1).abs())))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map_or(0, |(i, _)| i);
            let dtheta1 = first_derivative(
                |yy: Dual64| theta1_at_limit(f, ml, Dual64::from(0.0), yy)[branch],
                y,
            )
            .map_or(f64::NAN, |(_, d)| d);
            let v = crate::finger::energy::potential(f, theta1, ml);
            (v, f.fa() * f.r1() * dtheta1, dtheta1)
        }
        _ => {
            let d = crate::finger::energy::free_derivatives(f, theta1, 0.0, y);
            match d {
                Some(d) => {
                    let slope = -d.hessian[(0, 1)] / d.hessian[(0, 0)];
                    (d.value, d.gradient[1], slope)
                }
                None => (f64::NAN, f64::NAN, f64::NAN),
            }
        }
    };
    // A free finger must sit where dV/dθ1 vanishes; one stopped at the edge of the domain
    // (θ1 = 0: flat on the palm) is held by a constraint the model does not describe.
    let stationary = match r {
        Relaxed::Free(t) => probe(f, y, t).is_some_and(|p| p.dv.abs() <= 1e-6 * f.fa() * f.r1()),
        _ => true,
    };
    let cp: ContactPoint = contact_point(f, theta1, theta2, 0.0, y);
    let state = if beyond_tip(f, &cp) {
        PathState::BeyondTip
    } else {
        state
    };
    let s = Sample {
        y,
        force,
        theta1: Some(theta1),
        theta2: Some(theta2),
        psi: cp.psi,
        contact: Some(cp.along),
        state,
        energy: Some(energy),
        modelled: pinches(f, theta1, theta2, 0.0) && stationary,
    };
    (s, slope)
}

/// Run the pull-out experiment on a design.
pub fn try_pullout(f: &Design, opts: &PulloutOptions) -> Result<Pullout> {
    opts.validate()?;
    let ys = opts.positions();
    let mut samples = Vec::with_capacity(ys.len());
    let mut slopes = Vec::with_capacity(ys.len());
    let mut at: Option<Relaxed> = None;
    for &y in &ys {
        let start = match at {
            Some(Relaxed::Free(t)) | Some(Relaxed::Limit(t)) => Some(t),
            _ => first_touch(f, y),
        };
        let mut r = start.map_or(Relaxed::NoContact, |t| relax(f, y, t));
        if r == Relaxed::NoContact && matches!(at, Some(Relaxed::Free(_) | Relaxed::Limit(_))) {
            // The previous configuration no longer touches the object (a long step): the
            // finger closes onto it again from open.
            r = first_touch(f, y).map_or(Relaxed::NoContact, |t| relax(f, y, t));
        }
        let (s, slope) = sample(f, y, r);
        samples.push(s);
        slopes.push(slope);
        at = Some(r);
    }
    let snaps = find_snaps(&samples, &slopes, opts.step);
    let crossings = find_crossings(&samples, &snaps);
    Ok(Pullout {
        samples,
        crossings,
        snaps,
    })
}

/// A jump of θ1 between neighbouring samples far larger than the smooth path allows: more than
/// 0.01 rad plus three times what the slope dθ1/dY on either side predicts over the step (the
/// smaller one: before a fold the slope diverges, after the jump it is ordinary again).
fn find_snaps(samples: &[Sample], slopes: &[f64], step: f64) -> Vec<Snap> {
    let mut snaps = Vec::new();
    for i in 1..samples.len() {
        let (a, b) = (&samples[i - 1], &samples[i]);
        let (Some(t0), Some(t1)) = (a.theta1, b.theta1) else {
            continue;
        };
        let slope = slopes[i - 1].abs().min(slopes[i].abs());
        let smooth = if slope.is_finite() {
            3.0 * slope * step
        } else {
            0.0
        };
        if (t1 - t0).abs() > 0.01 + smooth {
            snaps.push(Snap {
                y: b.y,
                theta1_before: t0,
                theta1_after: t1,
            });
        }
    }
    snaps
}

/// Zero crossings of the force between neighbouring samples on the phalanx in configurations
/// the equilibrium model covers ([`Sample::modelled`]), not across a snap.
fn find_crossings(samples: &[Sample], snaps: &[Snap]) -> Vec<Crossing> {
    let mut out = Vec::new();
    for w in samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if !(a.state.on_phalanx() && b.state.on_phalanx() && a.modelled && b.modelled) {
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
    probe(f, y, theta1).map(|p| limit_holds(&p).0)
}

/// The lowest θ1 the mechanical limit allows at object position `y` (Fig. 5's lower bound):
/// the root of θ2(θ1, Y) = θ2ML nearest to `near`.
pub fn limit_bound(f: &Design, y: f64, near: f64) -> Option<f64> {
    limit_theta1(f, y, near)
}

/// Relax the finger at one object position from the open hand (as at the first sample).
pub fn relaxed_at(f: &Design, y: f64) -> Option<Sample> {
    let start = first_touch(f, y)?;
    Some(sample(f, y, relax(f, y, start)).0)
}
