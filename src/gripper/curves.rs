//! Each finger's *equilibrium curves*: the object positions at which the finger, pushing the
//! object along a given line of action, is itself in equilibrium.
//!
//! Why curves suffice. At an equilibrium of the gripper the object feels two contact forces that
//! cancel, so they are equal, opposite and on one line, the line of action through the object's
//! centre O. Write its direction as e(η) = (cos η, sin η), the push of the left finger on the
//! object. Each finger's whole-finger moment balance about its proximal joint (θ1 varied with θ2
//! fixed, valid free and against the limit: Eqs. 3 and 14) gives F2 B = Fa r1, B the distance of
//! the line from the joint. Rotating a finger and its object rigidly about the proximal joint
//! changes neither the cable's and spring's torques (they depend on θ2 only, and V is linear in
//! θ1) nor the contact geometry, so a finger's equilibria with the line at angle η are its
//! equilibria with a horizontal line (η = 0) rotated by η about the joint. With a horizontal line
//! (the contact normal horizontal: Ψ = α, Eq. 9) and the object at (a, h) relative to the joint
//! (a toward the other finger, h = B the height), the finger's equilibria form curves:
//!
//! - free, curved phalanx: the distal balance (r2 Fa + K (θ2 - θ20)) h = Fa r1 (Rph + d) sin Ψ
//!   (Eqs. 10-11, 16) with Ψ = θ1 + θ2 - π/2 is linear in (cos θ1, sin θ1) for given θ2:
//!   sin θ1 P + cos θ1 Q = 0, P = τ2 L1 - (Fa r1 - τ2)(Rph + d) sin θ2,
//!   Q = (Fa r1 - τ2)(Rph + d) cos θ2, so θ1 is explicit in θ2 (two roots, θ1 and θ1 - π);
//! - free, straight phalanx: the phalanx vertical, θ1 = π/2 - θ2, p = τ2 L1 sin θ1 / (Fa r1 - τ2)
//!   (Eq. 5 generalized);
//! - against the limit, curved: θ2 = θ2ML, Ψ = θ1 + θ2ML - π/2, parameter θ1;
//! - against the limit, straight: θ1 = π/2 - θ2ML, parameter p (a vertical segment).
//!
//! In every case a = L1 cos θ1 + d + Robj - 2 (Rph + d) sin²(Ψ/2) (curved; L1 cos θ1 + d + Robj
//! straight) and h = L1 sin θ1 + (Rph + d) sin Ψ (curved; L1 sin θ1 + p straight), from Eq. 6.
//! [`super::equilibrium`] pairs a left and a right curve. The single-finger equilibria are the
//! points with a = L0 (the object on x = 0).
//!
//! Each curve is cut into pieces on which h is monotone (at the roots of dh/ds, found by the
//! complete 1-D search of [`crate::numerics::roots`] on exact derivatives), so that a piece can be
//! inverted: s(h).

use std::f64::consts::{FRAC_PI_2, PI};

use num_dual::{Dual2_64, Dual3_64, DualNum};

use crate::finger::design::{Design, Phalanx};
use crate::finger::equilibrium::State;
use crate::numerics::roots::{all_roots, refine};

/// Which of a finger's equilibrium curves, and what its parameter s is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CurveKind {
    /// Free state, curved phalanx; s = θ2 (rad). `upper` picks the root θ1 in (0, π), otherwise
    /// the root θ1 - π (needed only when the line of action can tilt, unequal Fa r1).
    FreeCurved {
        /// θ1 in (0, π) when true, in (-π, 0) when false.
        upper: bool,
    },
    /// Free state, straight phalanx; s = θ1 (rad).
    FreeStraight,
    /// Against the limit, curved phalanx; s = θ1 (rad).
    LimitCurved,
    /// Against the limit, straight phalanx; s = p (mm), the contact's distance from the joint.
    LimitStraight,
}

impl CurveKind {
    /// The finger's state on this curve.
    pub fn state(self) -> State {
        match self {
            CurveKind::FreeCurved { .. } | CurveKind::FreeStraight => State::Free,
            CurveKind::LimitCurved | CurveKind::LimitStraight => State::Limit,
        }
    }
}

/// A point of an equilibrium curve, in the finger's unrotated frame (horizontal line of action).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePoint<D> {
    /// θ1 (rad), before the rotation by the line's angle.
    pub theta1: D,
    /// θ2 (rad).
    pub theta2: D,
    /// Horizontal offset of the object's centre from the proximal joint, toward the other finger
    /// (mm).
    pub a: D,
    /// Height of the object's centre above the proximal joint (mm): the moment arm B of the
    /// contact force about the joint.
    pub h: D,
    /// Moment arm of the contact force about the distal joint (mm): (Rph + d) sin Ψ, or p.
    pub arm: D,
    /// Ψ (rad) for a curved phalanx.
    pub psi: Option<D>,
}

/// The point of curve `kind` at parameter s; `None` where the curve has no point (a degenerate
/// balance, or a kind that does not apply to this design).
pub fn eval<D: DualNum<Primitive = f64>>(
    f: &Design,
    kind: CurveKind,
    s: D,
) -> Option<CurvePoint<D>> {
    let m = f.fa() * f.r1();
    let tau2 = |t2: D| (t2 - f.theta2_0()) * f.k() + f.r2() * f.fa();
    match (kind, f.phalanx()) {
        (CurveKind::FreeCurved { upper }, Phalanx::Curved { radius }) => {
            let rd = radius + f.d();
            let theta2 = s;
            let t = tau2(theta2.clone());
            let rest = (-t.clone() + m) * rd;
            let (s2, c2) = theta2.clone().sin_cos();
            let p = t * f.l1() - rest.clone() * s2;
            let q = rest * c2;
            let sq = q.re();
            if !(sq.abs() > 0.0) {
                return None;
            }
            let sigma = if upper { sq.signum() } else { -sq.signum() };
            let theta1 = (q * sigma).atan2(p * (-sigma));
            Some(curved_point(f, radius, theta1, theta2))
        }
        (CurveKind::FreeStraight, Phalanx::Straight) => {
            let theta1 = s;
            let theta2 = -theta1.clone() + FRAC_PI_2;
            let t = tau2(theta2.clone());
            let denom = -t.clone() + m;
            if !(denom.re().abs() > 0.0) {
                return None;
            }
            let (s1, c1) = theta1.clone().sin_cos();
            let p = t * s1.clone() * f.l1() / denom;
            Some(CurvePoint {
                a: c1 * f.l1() + (f.d() + f.robj()),
                h: s1 * f.l1() + p.clone(),
                theta1,
                theta2,
                arm: p,
                psi: None,
            })
        }
        (CurveKind::LimitCurved, Phalanx::Curved { radius }) => {
            let ml = f.limit()?;
            Some(curved_point(f, radius, s, D::from(ml)))
        }
        (CurveKind::LimitStraight, Phalanx::Straight) => {
            let ml = f.limit()?;
            let theta1 = FRAC_PI_2 - ml;
            let p = s;
            Some(CurvePoint {
                a: D::from(f.l1() * theta1.cos() + f.d() + f.robj()),
                h: p.clone() + f.l1() * theta1.sin(),
                theta1: D::from(theta1),
                theta2: D::from(ml),
                arm: p,
                psi: None,
            })
        }
        _ => None,
    }
}

/// The configuration (θ1, θ2) with horizontal contact normal, Ψ = θ1 + θ2 - π/2, and where it
/// puts the object: Eq. 6 with α = Ψ, written free of the cancellation a large Rph would cause.
fn curved_point<D: DualNum<Primitive = f64>>(
    f: &Design,
    radius: f64,
    theta1: D,
    theta2: D,
) -> CurvePoint<D> {
    let rd = radius + f.d();
    // Wrapped into (-π, π], so that a finger folded past θ2 = π is judged on its contact angle.
    let psi = crate::finger::geometry::wrap(theta1.clone() + theta2.clone() - FRAC_PI_2);
    let half = (psi.clone() * 0.5).sin();
    let (s1, c1) = theta1.clone().sin_cos();
    let arm = psi.clone().sin() * rd;
    CurvePoint {
        a: c1 * f.l1() + (f.d() + f.robj()) - half.clone() * half * (2.0 * rd),
        h: s1 * f.l1() + arm.clone(),
        theta1,
        theta2,
        arm,
        psi: Some(psi),
    }
}

/// A piece of an equilibrium curve on which the height h is strictly monotone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// The curve.
    pub kind: CurveKind,
    /// Parameter interval [lo, hi] (rad, or mm for [`CurveKind::LimitStraight`]).
    pub lo: f64,
    /// Upper end of the parameter interval.
    pub hi: f64,
    /// h at `lo` (mm).
    pub h_lo: f64,
    /// h at `hi` (mm).
    pub h_hi: f64,
}

impl Piece {
    /// The smallest and largest h on the piece (mm).
    pub fn h_range(&self) -> (f64, f64) {
        (self.h_lo.min(self.h_hi), self.h_lo.max(self.h_hi))
    }

    /// The parameter s at which h(s) = `target`, `None` outside the piece's range.
    pub fn invert(&self, f: &Design, target: f64) -> Option<f64> {
        let (lo, hi) = self.h_range();
        let tol = 1e-13 * (1.0 + lo.abs().max(hi.abs()));
        if !(target >= lo - tol && target <= hi + tol) {
            return None;
        }
        if (target - self.h_lo).abs() <= tol {
            return Some(self.lo);
        }
        if (target - self.h_hi).abs() <= tol {
            return Some(self.hi);
        }
        let h = |s: f64| {
            let p = eval(f, self.kind, Dual2_64::from_re(s).derivative())?;
            Some((p.h.re - target, p.h.v1))
        };
        let r = refine(
            |s| h(s).unwrap_or((f64::NAN, f64::NAN)),
            self.lo,
            self.hi,
            self.h_lo - target,
            1e-15 * (self.hi - self.lo).abs().max(1.0),
        );
        Some(r.x)
    }
}

/// Cells of the sign scans that cut curves into monotone pieces; the dense-scan tests check that
/// no fold is missed.
const PIECE_CELLS: usize = 64;

/// The smooth parameter intervals of the curves of design `f`. `tilting` adds the second root of
/// the free curved balance, needed only when the line of action can tilt (the fingers' Fa r1
/// differ).
fn intervals(f: &Design, tilting: bool) -> Vec<(CurveKind, f64, f64)> {
    let m = f.fa() * f.r1();
    // Where τ2 = Fa r1: the free balance degenerates there (Q = 0, p infinite).
    let singular = (f.k() > 0.0).then(|| f.theta2_0() + (m - f.r2() * f.fa()) / f.k());
    let cut = |lo: f64, hi: f64, at: &[f64]| -> Vec<(f64, f64)> {
        let mut pts: Vec<f64> = vec![lo];
        pts.extend(at.iter().copied().filter(|&c| c > lo && c < hi));
        pts.push(hi);
        pts.sort_by(f64::total_cmp);
        pts.windows(2).map(|w| (w[0], w[1])).collect()
    };
    let mut out = Vec::new();
    match f.phalanx() {
        Phalanx::Curved { .. } => {
            let mut at = vec![-FRAC_PI_2, FRAC_PI_2];
            at.extend(singular);
            for upper in [true, false] {
                if !upper && !tilting {
                    continue;
                }
                for (lo, hi) in cut(-PI, PI, &at) {
                    out.push((CurveKind::FreeCurved { upper }, lo, hi));
                }
            }
            if let Some(ml) = f.limit() {
                out.push((CurveKind::LimitCurved, FRAC_PI_2 - ml, 1.5 * PI - ml));
            }
        }
        Phalanx::Straight => {
            let at: Vec<f64> = singular.map(|t| FRAC_PI_2 - t).into_iter().collect();
            for (lo, hi) in cut(-FRAC_PI_2, 1.5 * PI, &at) {
                out.push((CurveKind::FreeStraight, lo, hi));
            }
            if f.limit().is_some() {
                out.push((CurveKind::LimitStraight, 0.0, 2.0 * (f.l1() + f.l2())));
            }
        }
    }
    out
}

/// Every h-monotone piece of every equilibrium curve of design `f`. `tilting` adds the second
/// root θ1 - π of the free curved balance, needed only when the line of action can tilt (the
/// fingers' Fa r1 differ).
pub fn pieces(f: &Design, tilting: bool) -> Vec<Piece> {
    let scale = f.l0() + f.l1() + f.l2();
    let mut out = Vec::new();
    for (kind, lo, hi) in intervals(f, tilting) {
        // Stay a hair inside the open interval, where the curve is smooth.
        let pad = 1e-9 * (hi - lo);
        let (lo, hi) = (lo + pad, hi - pad);
        let h = |s: f64| eval(f, kind, s).map(|p| p.h);
        let dh = |s: f64| -> [f64; 3] {
            match eval(f, kind, Dual3_64::from_re(s).derivative()) {
                Some(p) => [p.h.v1, p.h.v2, p.h.v3],
                None => [f64::NAN; 3],
            }
        };
        let mut breaks = vec![lo];
        breaks.extend(
            all_roots(dh, lo, hi, PIECE_CELLS, 1e-14, 1e-12 * scale)
                .into_iter()
                .map(|r| r.x)
                .filter(|&x| x > lo && x < hi),
        );
        breaks.push(hi);
        for w in breaks.windows(2) {
            let (a, b) = (w[0], w[1]);
            let (Some(ha), Some(hb)) = (h(a), h(b)) else {
                continue;
            };
            if !((hb - ha).abs() > 1e-12 * scale) {
                continue;
            }
            out.push(Piece {
                kind,
                lo: a,
                hi: b,
                h_lo: ha,
                h_hi: hb,
            });
        }
    }
    out
}
