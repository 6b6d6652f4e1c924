//! The gripper's pull-out curve (the paper's Section II.D, extended to two fingers): the object
//! is moved along y (as by the experiments' spindle) while it may slide freely in x, each finger
//! relaxing at every position; the force needed is Fobj,y = ∂V/∂Y along this path of minimum
//! energy. Stable equilibria in y are zero crossings with positive slope.
//!
//! At each sample Y the object settles at a local minimum of the relaxed energy in X, and each
//! finger at a local minimum of its own energy in θ1 (free, with θ2 <= θ2ML) or against its limit
//! when the contact presses it there (Eq. 13). The path is followed by continuation: from the
//! previous sample's X and θ1's, the nearest minimum. When the minimum in X disappears (the
//! relaxed X-stiffness turns negative) the object slides downhill; it is *lost sideways* when it
//! slides until a finger can no longer touch it, or past a proximal joint (-L0_left < X <
//! L0_right is required: beyond, it would meet a proximal phalanx, which the model leaves out). It is *released* when at some Y a finger can no
//! longer hold it at all (pulled out along y, e.g. its contact passing the tip, Eq. 12).
//!
//! The curve ([`pullout`]) is written once over [`GripperModel`]: the paper-form gripper (the
//! fingers relaxed by [`relax`], closed forms) and the gripper of general fingers (each relaxed by
//! [`crate::general::pullout::relax_at`], its contact switching between profiles, end corners
//! and bounds on the way) give their relaxed force ∇V*(X, Y) and 2×2 stiffness; the settling in X
//! and the losses are the same code.

use std::f64::consts::PI;

use num_dual::{Dual64, first_derivative, third_derivative};
use serde::Serialize;

use super::energy::{FingerMode, GripperDerivatives, Modes, gripper_derivatives};
use super::model::{GripperModel, HeldAt};
use super::{Gripper, Side};
use crate::error::{Error, Result};
use crate::finger::design::{Design, Phalanx};
use crate::finger::energy::free_energy;
use crate::finger::geometry::{beyond_tip, contact_point, theta1_at_limit, theta2_from_contact};
use crate::numerics::roots::all_roots;

/// The samples of a pull-out: Y from `from` to `to` (mm), `samples` evenly spaced values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PulloutSpec {
    /// First object position Y (mm).
    pub from: f64,
    /// Last object position Y (mm).
    pub to: f64,
    /// Number of samples, at least 2.
    pub samples: usize,
}

/// The most samples one pull-out may have.
pub const MAX_SAMPLES: usize = 100_000;

impl PulloutSpec {
    /// A checked spec: finite `from` < `to`, 2 <= `samples` <= [`MAX_SAMPLES`]. The options'
    /// names are for the messages.
    pub fn try_new(from: f64, to: f64, samples: usize) -> Result<PulloutSpec> {
        let bad = |option: &str, value: String, reason: &str| Error::InvalidOption {
            option: option.to_string(),
            value,
            reason: reason.to_string(),
        };
        if !from.is_finite() {
            return Err(bad(
                "--from",
                from.to_string(),
                "must be a finite number (mm)",
            ));
        }
        if !to.is_finite() {
            return Err(bad("--to", to.to_string(), "must be a finite number (mm)"));
        }
        if !(from < to) {
            return Err(bad(
                "--to",
                to.to_string(),
                &format!("must be larger than --from {from}"),
            ));
        }
        if !(2..=MAX_SAMPLES).contains(&samples) {
            return Err(bad(
                "--samples",
                samples.to_string(),
                &format!("must be between 2 and {MAX_SAMPLES}"),
            ));
        }
        Ok(PulloutSpec { from, to, samples })
    }

    /// The default for a gripper: from Y = 44 mm, where the experiments placed the object (or just
    /// above the palm for a large object, Robj + 5 mm), to the longest finger's reach
    /// L1 + L2 + Robj, in 1 mm steps.
    pub fn default_for(g: &Gripper) -> PulloutSpec {
        let from = 44.0_f64.max(g.robj() + 5.0);
        let reach = |f: &Design| f.l1() + f.l2() + f.robj();
        let to = reach(g.left()).max(reach(g.right())).max(from + 1.0);
        let samples = ((to - from).round() as usize + 1).clamp(2, MAX_SAMPLES);
        PulloutSpec { from, to, samples }
    }

    /// Sample number `i` (mm).
    pub fn y(&self, i: usize) -> f64 {
        if i + 1 >= self.samples {
            self.to
        } else {
            self.from + (self.to - self.from) * i as f64 / (self.samples - 1) as f64
        }
    }
}

/// A finger relaxed with the object held fixed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Relaxed {
    /// Free, or which root against the limit.
    pub mode: FingerMode,
    /// θ1 (rad), the finger's own frame.
    pub theta1: f64,
    /// θ2 (rad).
    pub theta2: f64,
}

/// One sample of the pull-out curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PulloutSample<R = Relaxed> {
    /// Object position Y (mm), prescribed.
    pub y: f64,
    /// Object position X (mm), where it settles.
    pub x: f64,
    /// Fobj,y = ∂V/∂Y (N), Section II.D: the force that must pull the object along +y to hold it
    /// at Y; positive when the fingers draw it toward the palm, negative when they push it out.
    /// Stable equilibria are zero crossings with positive slope.
    pub force_y: f64,
    /// The relaxed stiffness in X, d²V/dX² with the fingers relaxed at fixed Y (N/mm).
    pub stiffness_x: f64,
    /// The slope of the pull-out force, the stiffness in Y with X and the fingers relaxed (N/mm).
    pub stiffness_y: f64,
    /// The left finger (the paper form's [`Relaxed`], a general finger's
    /// [`crate::general::pullout::Relaxed`]).
    pub left: R,
    /// The right finger.
    pub right: R,
}

/// How the object is lost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LossReason {
    /// It slid sideways until a finger could no longer touch it.
    Sideways,
    /// A finger can no longer hold it at this Y: pulled out along y.
    Released,
}

/// Where the object is lost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Loss {
    /// The sample Y at which it is lost (mm).
    pub y: f64,
    /// X where it was last held (mm).
    pub x: f64,
    /// The side toward which it escaped (`None`: either, from a symmetric ridge, or along y).
    pub side: Option<Side>,
    /// Why.
    pub reason: LossReason,
}

/// A pull-out curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Pullout<R = Relaxed> {
    /// The samples asked for.
    pub spec: PulloutSpec,
    /// The samples at which the object is held, in order of Y. Samples before the fingers first
    /// touch the object are left out.
    pub samples: Vec<PulloutSample<R>>,
    /// Where the object is lost, if it is within the range.
    pub lost: Option<Loss>,
}

/// The θ1 intervals in (0, π) on which the object at (x, y) (finger frame) touches the distal
/// phalanx: |J - O| between Robj + d and 2 Rph + d - Robj (curved), above Robj + d (straight).
pub fn contact_intervals(f: &Design, x: f64, y: f64) -> Vec<(f64, f64)> {
    let (vx, vy) = (x + f.l0(), y);
    let s = vx.hypot(vy);
    if !(s > 0.0) {
        return Vec::new();
    }
    let nu = vy.atan2(vx);
    let rho_min = f.robj() + f.d();
    let rho_max = match f.phalanx() {
        Phalanx::Curved { radius } => 2.0 * radius + f.d() - f.robj(),
        Phalanx::Straight => f64::INFINITY,
    };
    let l1 = f.l1();
    let c = |rho: f64| (s * s + l1 * l1 - rho * rho) / (2.0 * l1 * s);
    let u_lo = c(rho_min).clamp(-1.0, 1.0).acos();
    let u_hi = if rho_max.is_finite() {
        c(rho_max).clamp(-1.0, 1.0).acos()
    } else {
        PI
    };
    if !(u_lo < u_hi) {
        return Vec::new();
    }
    let mut out = Vec::new();
    // Where |J - O| > Robj + d holds everywhere (u_lo = 0) the two pieces are one interval.
    let pieces = if u_lo > 0.0 {
        vec![(nu + u_lo, nu + u_hi), (nu - u_hi, nu - u_lo)]
    } else {
        vec![(nu - u_hi, nu + u_hi)]
    };
    for (a, b) in pieces {
        let (a, b) = (a.max(0.0), b.min(PI));
        if b > a {
            out.push((a, b));
        }
    }
    out.sort_by(|p, q| p.0.total_cmp(&q.0));
    out
}

/// Every local minimum of a finger's energy over its own configuration with the object fixed at
/// (x, y) (finger frame) and the contact on the phalanx (Eq. 12): free minima (∂V/∂θ1 = 0,
/// ∂²V/∂θ1² > 0, θ2 <= θ2ML), and the limit configuration when the contact presses the phalanx
/// onto the limit (moving θ2 off the limit would raise V: Eq. 13).
pub fn relaxed_configurations(f: &Design, x: f64, y: f64) -> Vec<Relaxed> {
    let mut out = Vec::new();
    let v3 = |t: f64| -> [f64; 3] {
        match third_derivative(|t| free_energy(f, t, x.into(), y.into()), t) {
            Some((_, g, g1, g2)) => [g, g1, g2],
            None => [f64::NAN; 3],
        }
    };
    let scale = f.fa() * f.r1();
    for (a, b) in contact_intervals(f, x, y) {
        let pad = 1e-9 * (b - a);
        for r in all_roots(v3, a + pad, b - pad, 32, 1e-13, 1e-12 * scale) {
            if r.double || !(v3(r.x)[1] > 0.0) {
                continue;
            }
            let Some(theta2) = theta2_from_contact(f, r.x, x, y) else {
                continue;
            };
            if f.limit().is_some_and(|ml| theta2 > ml)
                || beyond_tip(f, &contact_point(f, r.x, theta2, x, y))
            {
                continue;
            }
            out.push(Relaxed {
                mode: FingerMode::Free,
                theta1: r.x,
                theta2,
            });
        }
    }
    if let Some(ml) = f.limit() {
        for (branch, t) in theta1_at_limit(f, ml, x, y).into_iter().enumerate() {
            let Some(t) = t else { continue };
            if !(t > 0.0 && t < PI) {
                continue;
            }
            let cp = contact_point(f, t, ml, x, y);
            if !(cp.along > 0.0)
                || cp.psi.is_some_and(|p| !(p > 0.0 && p < PI))
                || beyond_tip(f, &cp)
            {
                continue;
            }
            if limit_pressure(f, t, x, y).is_some_and(|p| p >= 0.0) {
                out.push(Relaxed {
                    mode: FingerMode::Limit { branch },
                    theta1: t,
                    theta2: ml,
                });
            }
        }
    }
    out
}

/// How hard the contact presses a finger against its mechanical limit, in the energy form of
/// Eq. 13: with the object held at (x, y) (finger frame) and the finger at the limit with
/// proximal angle `theta1`, the rise of V per radian of θ1 as the finger leaves the limit along
/// its free contact curve (θ2 decreasing), N·mm/rad. The limit holds where it is >= 0. `None`
/// where the design has no limit or the free closed form does not describe this configuration
/// (another branch of the contact condition).
pub fn limit_pressure(f: &Design, theta1: f64, x: f64, y: f64) -> Option<f64> {
    let ml = f.limit()?;
    // The free closed form must describe this configuration (the same branch) ...
    let (t2, dt2) = first_derivative(
        |t: Dual64| theta2_from_contact(f, t, x.into(), y.into()),
        theta1,
    )?;
    if !((t2 - ml).abs() < 1e-8) {
        return None;
    }
    // ... and V must rise when θ2 leaves the limit (decreases).
    let (_, g) = first_derivative(
        |t: Dual64| free_energy(f, t, x.into(), y.into()).unwrap_or(Dual64::from(0.0)),
        theta1,
    );
    let away = -dt2.signum();
    Some(g * away)
}

/// The relaxed configuration nearest to `hint` (θ1, rad) — continuation — or, without a hint,
/// the most open one (largest θ1), where a finger closing onto the object stops first.
pub fn relax(f: &Design, x: f64, y: f64, hint: Option<f64>) -> Option<Relaxed> {
    let all = relaxed_configurations(f, x, y);
    match hint {
        Some(h) => all
            .into_iter()
            .min_by(|a, b| (a.theta1 - h).abs().total_cmp(&(b.theta1 - h).abs())),
        None => all.into_iter().max_by(|a, b| a.theta1.total_cmp(&b.theta1)),
    }
}

/// The paper-form gripper relaxed at object position (x, y).
#[derive(Debug, Clone)]
pub(crate) struct Held {
    pub(crate) left: Relaxed,
    pub(crate) right: Relaxed,
    pub(crate) derivatives: GripperDerivatives,
}

/// The paper-form gripper relaxed at (x, y): each finger by [`relax`] from its θ1 hint.
pub(crate) fn hold(g: &Gripper, x: f64, y: f64, hints: [Option<f64>; 2]) -> Option<Held> {
    // Between the proximal joints; beyond, the object has left the fingertips' grasp (it would
    // meet a proximal phalanx, which the model does not include).
    if !(x > -g.left().l0() && x < g.right().l0()) {
        return None;
    }
    let left = relax(g.left(), x, y, hints[0])?;
    let right = relax(g.right(), -x, y, hints[1])?;
    let modes = Modes {
        left: left.mode,
        right: right.mode,
    };
    let mut q = Vec::with_capacity(4);
    for r in [left, right] {
        if r.mode == FingerMode::Free {
            q.push(r.theta1);
        }
    }
    q.extend([x, y]);
    let d = gripper_derivatives(g, &modes, &q)?;
    Some(Held {
        left,
        right,
        derivatives: d,
    })
}

/// The gripper relaxed with the object held at a prescribed position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelaxedForce {
    /// The force (∂V/∂X, ∂V/∂Y) (N) that holds the object there: by the envelope theorem the
    /// partial derivatives of V at the relaxed configuration.
    pub force: [f64; 2],
    /// V at the relaxed configuration (N·mm).
    pub energy: f64,
    /// The left and the right finger.
    pub fingers: [Relaxed; 2],
}

/// The gripper with the object held at (x, y) and both fingers relaxed ([`relax`], continued
/// from the θ1 `hints` of the left and right finger, or from open without them). `None` where a
/// finger cannot hold the object there, or the object is not between the proximal joints.
pub fn relaxed_force(g: &Gripper, x: f64, y: f64, hints: [Option<f64>; 2]) -> Option<RelaxedForce> {
    let h = hold(g, x, y, hints)?;
    let n = h.derivatives.gradient.len();
    Some(RelaxedForce {
        force: [h.derivatives.gradient[n - 2], h.derivatives.gradient[n - 1]],
        energy: h.derivatives.value,
        fingers: [h.left, h.right],
    })
}

enum Settle<F> {
    Held(Box<HeldAt<F>>),
    Lost(Option<Side>, LossReason),
}

/// Settle the object in X at height y from `start`: Newton on ∂V*/∂X = 0 while the relaxed
/// stiffness K_xx is positive, otherwise slide downhill until the next minimum or the loss of
/// contact.
fn settle<G: GripperModel>(
    g: &G,
    y: f64,
    start: &HeldAt<G::Finger>,
    tol: f64,
) -> Settle<G::Finger> {
    let fx = |h: &HeldAt<G::Finger>| h.force[0];
    let kx = |h: &HeldAt<G::Finger>| h.stiffness_x();
    let mut cur = start.clone();
    let mut ridge_side: Option<Side> = Some(Side::Right);
    for _ in 0..60 {
        if fx(&cur).abs() <= tol && kx(&cur) > 0.0 {
            return Settle::Held(Box::new(cur));
        }
        if kx(&cur) > 0.0 {
            let step = (-fx(&cur) / kx(&cur)).clamp(-2.0, 2.0);
            let mut accepted = false;
            let mut s = step;
            for _ in 0..8 {
                if let Some(next) = g.hold(cur.x + s, y, Some(&cur.fingers))
                    && fx(&next).abs() < fx(&cur).abs()
                {
                    cur = next;
                    accepted = true;
                    break;
                }
                s *= 0.5;
            }
            if accepted {
                continue;
            }
        }
        // Slide downhill: the direction of decreasing V.
        let dir = if fx(&cur).abs() > tol {
            -fx(&cur).signum()
        } else {
            // On a ridge (a symmetric gripper at X = 0): either side; report neither.
            ridge_side = None;
            1.0
        };
        let side_of = |d: f64| ridge_side.map(|_| if d > 0.0 { Side::Right } else { Side::Left });
        let mut step = 0.25;
        let mut prev = cur.clone();
        loop {
            let Some(next) = g.hold(prev.x + dir * step, y, Some(&prev.fingers)) else {
                return Settle::Lost(side_of(dir), LossReason::Sideways);
            };
            if fx(&next) * dir > 0.0 {
                // Passed a minimum between prev and next: bisect, then polish with Newton.
                let (mut a, mut b) = (prev, next);
                for _ in 0..60 {
                    if (b.x - a.x).abs() < 1e-9 {
                        break;
                    }
                    let Some(mid) = g.hold(0.5 * (a.x + b.x), y, Some(&a.fingers)) else {
                        break;
                    };
                    if fx(&mid) * dir > 0.0 {
                        b = mid;
                    } else {
                        a = mid;
                    }
                }
                cur = if fx(&a).abs() < fx(&b).abs() { a } else { b };
                break;
            }
            prev = next;
            step = (step * 1.5).min(5.0);
        }
        if fx(&cur).abs() <= tol && !(kx(&cur) > 0.0) {
            // A minimum of V found by bisection where the curvature vanishes: accept it.
            return Settle::Held(Box::new(cur));
        }
    }
    if fx(&cur).abs() <= 1e3 * tol {
        Settle::Held(Box::new(cur))
    } else {
        Settle::Lost(None, LossReason::Sideways)
    }
}

/// The pull-out curve of a gripper of either kind over `spec` (see the module documentation).
/// Until the object is first held (a minimum in X found from X = 0 with both fingers touching
/// it, the fingers closed onto it from open), samples are skipped, as are samples with the
/// object in the palm (Y <= Robj); after that it is followed until it is lost.
pub fn pullout<G: GripperModel>(g: &G, spec: &PulloutSpec) -> Pullout<G::Finger> {
    let tol = 1e-9 * g.force_scale();
    let mut samples = Vec::new();
    let mut lost = None;
    let mut prev: Option<HeldAt<G::Finger>> = None;
    for i in 0..spec.samples {
        let y = spec.y(i);
        if !(y > g.robj()) {
            continue; // the object would overlap the palm
        }
        let outcome = match &prev {
            Some(p) => match g.hold(p.x, y, Some(&p.fingers)) {
                Some(start) => settle(g, y, &start, tol),
                None => Settle::Lost(None, LossReason::Released),
            },
            None => match g.hold(0.0, y, None) {
                Some(start) => settle(g, y, &start, tol),
                None => continue, // the fingers do not touch the object here
            },
        };
        match outcome {
            Settle::Held(h) => {
                let [left, right] = h.fingers.clone();
                samples.push(PulloutSample {
                    y,
                    x: h.x,
                    force_y: h.force[1],
                    stiffness_x: h.stiffness_x(),
                    stiffness_y: h.stiffness_y(),
                    left,
                    right,
                });
                prev = Some(*h);
            }
            Settle::Lost(side, reason) => {
                if let Some(p) = &prev {
                    lost = Some(Loss {
                        y,
                        x: p.x,
                        side,
                        reason,
                    });
                    break;
                }
                // Not held yet at this Y (no minimum in X): try the next sample.
            }
        }
    }
    Pullout {
        spec: *spec,
        samples,
        lost,
    }
}
