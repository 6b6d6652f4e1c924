//! Geometry of the left finger touching the object: the contact condition of Eq. 6 (curved
//! distal phalanx) or Eq. 2 (straight), solved in closed form for the dependent angle.
//!
//! Frame (MODEL.md): proximal joint at P0 = (-L0, 0), line of symmetry x = 0, +y away from the
//! palm. θ1 is the proximal phalanx's angle from +x, θ2 the distal joint angle (relative), both
//! counter-clockwise; φ = θ1 + θ2. Distal joint J = P0 + L1 (cos θ1, sin θ1); inner normal
//! n = (sin φ, -cos φ), phalanx direction u = (cos φ, sin φ). The object's centre is O = (x, y);
//! the single-finger model keeps x = 0.
//!
//! The functions are generic over num-dual's number types so that the energy built on them has
//! exact derivatives; with `f64` they give plain values.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use num_dual::{DualNum, DualStruct};

use crate::finger::design::{Design, Over, Phalanx, View};
use crate::numerics::angle::atan2;

/// The multiple of 2π to subtract from `angle` to bring it into (-π, π].
fn wrap_shift(angle: f64) -> f64 {
    let wrapped = (angle + PI).rem_euclid(TAU) - PI;
    let wrapped = if wrapped <= -PI {
        wrapped + TAU
    } else {
        wrapped
    };
    angle - wrapped
}

/// Wrap a (dual) angle into (-π, π] without touching its derivatives.
pub fn wrap<D: DualNum<Primitive = f64>>(angle: D) -> D {
    let shift = wrap_shift(angle.re());
    angle - shift
}

/// The terms of the contact condition with the object at (x, y) and the proximal phalanx at θ1:
/// D = J - O, ρ = |D|, c (see [`theta2_from_contact`]) and ρ + c, the margin of contact
/// (negative: the object cannot touch), factored so that it keeps its precision where it is
/// small: near the edge of contact, and everywhere when the object nearly fits the arc
/// (Rph - Robj small), where ρ² - c² would cancel.
pub struct ContactTerms<D> {
    /// Dx (mm).
    pub dx: D,
    /// Dy (mm).
    pub dy: D,
    /// ρ (mm).
    pub rho: D,
    /// c (mm).
    pub c: D,
    /// ρ + c (mm).
    pub rho_plus_c: D,
    /// The relative rounding error of ρ + c: ε ρ over the smaller of its factors
    /// g ∓ (ρ - Rph - d) (curved) or over ρ + c itself (straight). Large only where the
    /// contact's two mirror-image branches meet, at the joint.
    pub rounding: f64,
}

/// [`ContactTerms`] at a configuration, for a design read through [`View`] (plain or
/// [`crate::finger::design::Perturbed`]).
pub fn contact_terms<F: View, D: Over<F::N>>(f: &F, theta1: D, x: D, y: D) -> ContactTerms<D> {
    let (s1, c1) = theta1.sin_cos();
    let dx = c1 * f.l1() - f.l0() - x;
    let dy = s1 * f.l1() - y;
    let rho2 = dx.clone() * dx.clone() + dy.clone() * dy.clone();
    let rho = rho2.clone().sqrt();
    let (c, rho_plus_c, rounding) = match f.radius() {
        None => {
            let c = -(f.d() + f.robj());
            let margin = rho.clone() + c;
            let rounding = f64::EPSILON * rho.re() / margin.re();
            (D::from(c), margin, rounding)
        }
        Some(radius) => {
            // (Rph - Robj)² - (Rph + d)² = -(Robj + d)(2 Rph + d - Robj), written so that a very
            // large Rph does not cancel catastrophically.
            let k = (f.robj() + f.d()) * (radius * 2.0 + f.d() - f.robj());
            let c = -(rho2 + k) / ((radius + f.d()) * 2.0);
            // ρ + c = (g² - (ρ - Rph - d)²) / (2 (Rph + d)) with g = Rph - Robj.
            let g = radius - f.robj();
            let q = rho.clone() - (radius + f.d());
            let factor = (g.re() - q.re()).min(g.re() + q.re());
            let rounding = f64::EPSILON * rho.re() / factor;
            let margin = (-q.clone() + g) * (q + g) / ((radius + f.d()) * 2.0);
            (c, margin, rounding)
        }
    };
    ContactTerms {
        dx,
        dy,
        rho,
        c,
        rho_plus_c,
        rounding,
    }
}

/// How many digits the contact's closed form loses at a configuration with the object at
/// (0, y): [`ContactTerms::rounding`], the relative rounding of the margin of contact. It grows
/// where the contact's two mirror-image branches (±Ψ) meet, at the joint, and θ2(θ1, Y) has a
/// square-root singularity there.
pub fn contact_conditioning(f: &Design, theta1: f64, y: f64) -> f64 {
    contact_terms(f, theta1, 0.0, y).rounding
}

/// θ2 (rad) for which the distal phalanx touches the object at (x, y) when the proximal phalanx
/// is at θ1: the closed form of MODEL.md. With D = J - O, ρ = |D|, β = atan2(Dy, Dx), the contact
/// condition Dx sin φ - Dy cos φ = c gives φ = β + π - asin(c/ρ) for the physical branch (the
/// contact ahead of the joint: the other root, φ = β + asin(c/ρ), is its mirror image behind
/// the joint). c = ((Rph - Robj)² - ρ² - (Rph + d)²) / (2 (Rph + d)) for a curved phalanx
/// (Eq. 6 squared and added), c = -(d + Robj) for a straight one (Eq. 2).
///
/// `None` where the object cannot touch the phalanx (|c| > ρ). The result is wrapped into (-π, π].
pub fn theta2_from_contact<F: View, D: Over<F::N>>(f: &F, theta1: D, x: D, y: D) -> Option<D> {
    let ContactTerms {
        dx,
        dy,
        rho,
        c,
        rho_plus_c,
        ..
    } = contact_terms(f, theta1.clone(), x, y);
    if !(rho_plus_c.re() >= 0.0) {
        return None;
    }
    // sin(φ - β) = c/ρ on the physical branch φ - β = π - asin(c/ρ), whose cosine is
    // -sqrt(ρ² - c²)/ρ; ρ² - c² = (ρ + c)(ρ - c).
    let rho_minus_c = rho * 2.0 - rho_plus_c.clone();
    let cos_part = -(rho_plus_c * rho_minus_c).sqrt();
    let phi = dy.atan2(dx) + c.atan2(cos_part);
    Some(wrap(phi - theta1))
}

/// Where the object touches the distal phalanx.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPoint {
    /// Ψ (rad), the angle of the contact on the arc, 0 at the joint (Fig. 2); `None` for a
    /// straight phalanx.
    pub psi: Option<f64>,
    /// Distance of the contact from the distal joint along the phalanx (mm): Rph sin Ψ for a
    /// curved phalanx (Eq. 12), p for a straight one (Eq. 2). Positive ahead of the joint.
    pub along: f64,
}

/// The contact point for a configuration that satisfies the contact condition. With s = (O - J)·u
/// and t = Rph + d - (O - J)·n, the object's centre relative to the arc's centre gives
/// (Rph - Robj)(sin Ψ, cos Ψ) = (s, t), so Ψ = atan2(s, t); a straight phalanx has p = s.
pub fn contact_point(f: &Design, theta1: f64, theta2: f64, x: f64, y: f64) -> ContactPoint {
    let phi = theta1 + theta2;
    let (jx, jy) = (-f.l0() + f.l1() * theta1.cos(), f.l1() * theta1.sin());
    let (ox, oy) = (x - jx, y - jy);
    let s = ox * phi.cos() + oy * phi.sin();
    match f.phalanx() {
        Phalanx::Straight => ContactPoint {
            psi: None,
            along: s,
        },
        Phalanx::Curved { radius } => {
            let psi = contact_angle(f, theta1, theta2, x, y).unwrap_or(f64::NAN);
            ContactPoint {
                psi: Some(psi),
                along: radius * psi.sin(),
            }
        }
    }
}

/// Ψ (rad) of [`contact_point`] for a curved phalanx, generic over the number types of the
/// configuration and of the design (see [`View`]): Ψ = atan2(s, t), s = (O - J)·u,
/// t = Rph + d - (O - J)·n. `None` for a straight phalanx.
pub fn contact_angle<F: View, D: Over<F::N>>(f: &F, theta1: D, theta2: D, x: D, y: D) -> Option<D> {
    let radius = f.radius()?;
    let (sp, cp) = (theta1.clone() + theta2).sin_cos();
    let (s1, c1) = theta1.sin_cos();
    let ox = x - (c1 * f.l1() - f.l0());
    let oy = y - s1 * f.l1();
    let s = ox.clone() * cp.clone() + oy.clone() * sp.clone();
    let t = -(ox * sp - oy * cp) + (radius + f.d());
    // Exact derivatives at t = 0 too (Ψ = ±π/2, a tip with Rph < L2): num-dual's atan2 gives NaN.
    Some(atan2(s, t))
}

/// How far the contact condition is from holding (mm): |C - O| - (Rph - Robj) for a curved
/// phalanx with arc centre C = J + (Rph + d) n, (O - J)·n - (d + Robj) for a straight one.
/// Zero when the object touches the phalanx's surface; used to check solutions.
pub fn contact_residual(f: &Design, theta1: f64, theta2: f64, x: f64, y: f64) -> f64 {
    let phi = theta1 + theta2;
    let (jx, jy) = (-f.l0() + f.l1() * theta1.cos(), f.l1() * theta1.sin());
    let (nx, ny) = (phi.sin(), -phi.cos());
    match f.phalanx() {
        Phalanx::Straight => (x - jx) * nx + (y - jy) * ny - (f.d() + f.robj()),
        Phalanx::Curved { radius } => {
            let (cx, cy) = (jx + (radius + f.d()) * nx, jy + (radius + f.d()) * ny);
            (cx - x).hypot(cy - y) - (radius - f.robj())
        }
    }
}

/// Whether the contact force pushes the object toward the line of symmetry (+x), as a pinch
/// between two opposing fingers needs. The force on the object acts along the surface normal:
/// from the contact toward the arc's centre C = J + (Rph + d) n for a curved phalanx, along n
/// for a straight one. A finger curled so far that it pushes the object away from the other
/// finger (at equilibrium: the contact normal pointing to -x) does not hold it.
pub fn pinches(f: &Design, theta1: f64, theta2: f64, x: f64) -> bool {
    let nx = (theta1 + theta2).sin();
    match f.phalanx() {
        Phalanx::Straight => nx > 0.0,
        Phalanx::Curved { radius } => {
            let cx = -f.l0() + f.l1() * theta1.cos() + (radius + f.d()) * nx;
            cx > x
        }
    }
}

/// The largest Ψ on the physical arc: the tip, where Rph sin Ψ = L2 (Eq. 12). An arc whose
/// radius is smaller than L2 is taken to end at the quarter circle, Ψ = π/2.
pub fn tip_angle<F: View>(f: &F) -> Option<F::N> {
    let radius = f.radius()?;
    Some(if f.l2().re() < radius.re() {
        (f.l2() / radius).asin()
    } else {
        F::N::from(FRAC_PI_2)
    })
}

/// Whether the contact lies beyond the tip of the phalanx (Eq. 12 fails at its upper end).
pub fn beyond_tip(f: &Design, contact: &ContactPoint) -> bool {
    match (contact.psi, tip_angle(f)) {
        (Some(psi), Some(tip)) => psi > tip,
        _ => contact.along > f.l2(),
    }
}

/// θ1 (rad) for which the distal phalanx, held at θ2 = `theta2` (the mechanical limit), touches
/// the object at (x, y): both roots of the contact condition, each wrapped into (-π, π], `None`
/// where there is none. Curved: the arc's centre C = P0 + e^{iθ1} w with
/// w = (L1 + (Rph + d) sin θ2, -(Rph + d) cos θ2) moves on a circle about P0, and |C - O| =
/// Rph - Robj gives θ1 = ν + γ ± acos((|w|² + s² - (Rph - Robj)²) / (2 |w| s)), with
/// s = |O - P0|, ν its direction and γ = -arg w. Straight: (O - P0)·n = d + Robj + L1 sin θ2
/// gives φ = ν + asin(h/s) or ν + π - asin(h/s).
///
/// The caller picks the root whose contact lies ahead of the joint.
pub fn theta1_at_limit<F: View, D: Over<F::N>>(f: &F, theta2: F::N, x: D, y: D) -> [Option<D>; 2] {
    let vx = x + f.l0();
    let s2 = vx.clone() * vx.clone() + y.clone() * y.clone();
    let s = s2.clone().sqrt();
    let nu = y.atan2(vx);
    let (sin2, cos2) = theta2.sin_cos();
    match f.radius() {
        Some(radius) => {
            let (a, b) = (f.l1() + (radius + f.d()) * sin2, (radius + f.d()) * cos2);
            let m = (a * a + b * b).sqrt();
            let gamma = b.atan2(a);
            // |w|² - (Rph - Robj)², free of the cancellation that a large Rph would cause.
            let w2_minus_ro2 = f.l1() * f.l1()
                + f.l1() * (radius + f.d()) * sin2 * 2.0
                + (f.d() + f.robj()) * (radius * 2.0 + f.d() - f.robj());
            let cos_arg = (s2 + w2_minus_ro2) / (s.clone() * (m * 2.0));
            if !(cos_arg.re().abs() <= 1.0) {
                return [None, None];
            }
            // Near cos δ = 1 (the circles nearly tangent, as everywhere when the object nearly
            // fits the arc) acos loses half the digits: use 1 - cos δ = (g - s + m)(g + s - m)
            // / (2 m s), g = Rph - Robj, and δ = 2 asin(sqrt((1 - cos δ)/2)).
            let delta = if cos_arg.re() > 0.5 {
                let g = radius - f.robj();
                let one_minus = (-s.clone() + (g + m)) * (s.clone() + (g - m)) / (s * (m * 2.0));
                if one_minus.re() > 0.0 {
                    (one_minus * 0.5).sqrt().asin() * 2.0
                } else {
                    D::from(0.0)
                }
            } else {
                cos_arg.acos()
            };
            let base = nu + gamma;
            [
                Some(wrap(base.clone() + delta.clone())),
                Some(wrap(base - delta)),
            ]
        }
        None => {
            let h = f.d() + f.robj() + f.l1() * sin2;
            let ratio = s.recip() * h;
            if !(ratio.re().abs() <= 1.0) {
                return [None, None];
            }
            let a = ratio.asin();
            [
                Some(wrap(nu.clone() + a.clone() - theta2)),
                Some(wrap(nu - a - theta2 + PI)),
            ]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn wrap_stays_in_half_open_interval() {
        for a in [-7.0, -PI, -3.0, 0.0, 3.0, PI, 7.0, 13.0] {
            let w: f64 = wrap(a);
            assert!(w > -PI - 1e-15 && w <= PI + 1e-15, "{a} -> {w}");
            assert_abs_diff_eq!((a - w) / TAU, ((a - w) / TAU).round(), epsilon = 1e-12);
        }
    }

    fn designs() -> Vec<Design> {
        let base = Design::default();
        let mut out = vec![base.clone()];
        for rph in ["80", "200", "inf", "1e7"] {
            let raw = crate::finger::design::RawDesign::from_sources(None, &[format!("Rph={rph}")]);
            out.push(Design::try_from(&raw.unwrap()).unwrap());
        }
        out
    }

    #[test]
    fn closed_form_theta2_satisfies_the_contact_condition_ahead_of_the_joint() {
        for f in designs() {
            for &(t1, x, y) in &[(1.2, 0.0, 120.0), (1.4, 0.0, 100.0), (0.9, 3.0, 140.0)] {
                let t2 = theta2_from_contact(&f, t1, x, y).expect("contact exists");
                let r = contact_residual(&f, t1, t2, x, y);
                assert_abs_diff_eq!(r, 0.0, epsilon = 1e-8);
                let cp = contact_point(&f, t1, t2, x, y);
                assert!(cp.along > 0.0, "{cp:?}");
                if let Some(psi) = cp.psi {
                    assert!(psi > 0.0);
                }
            }
        }
    }

    #[test]
    fn limit_theta1_roots_satisfy_the_contact_condition() {
        for f in designs() {
            for &y in &[110.0, 140.0, 160.0] {
                for t1 in theta1_at_limit(&f, 0.78, 0.0, y).into_iter().flatten() {
                    let r = contact_residual(&f, t1, 0.78, 0.0, y);
                    assert_abs_diff_eq!(r, 0.0, epsilon = 1e-8);
                }
            }
        }
    }

    #[test]
    fn contact_point_on_the_arc_matches_eq6() {
        // Build a configuration from Eq. 6 directly and read Ψ back.
        let f = Design::default();
        let (t1, t2, psi) = (1.1_f64, 0.5_f64, 0.3_f64);
        let alpha = t1 + t2 - FRAC_PI_2;
        let (r, d, ro) = (140.0, f.d(), f.robj());
        let x =
            -f.l0() + f.l1() * t1.cos() + (r + d) * alpha.cos() - (r - ro) * (alpha - psi).cos();
        let y = f.l1() * t1.sin() + (r + d) * alpha.sin() - (r - ro) * (alpha - psi).sin();
        let cp = contact_point(&f, t1, t2, x, y);
        assert_abs_diff_eq!(cp.psi.unwrap(), psi, epsilon = 1e-12);
        assert_abs_diff_eq!(contact_residual(&f, t1, t2, x, y), 0.0, epsilon = 1e-10);
        let t2_back = theta2_from_contact(&f, t1, x, y).unwrap();
        assert_abs_diff_eq!(t2_back, t2, epsilon = 1e-10);
    }
}
