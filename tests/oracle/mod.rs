//! An independent reference implementation of the finger model, written from
//! `shared/MODEL.md` alone, for the tests to check the solver against.
//!
//! It reads a design's parameters through `Design`'s getters and calls nothing else of the
//! crate: its geometry, energy, derivatives, contact forces, validity rules and equilibrium
//! search are its own. Where the solver parametrizes the equilibrium curve by the contact angle
//! Ψ and differentiates the energy with dual numbers, this oracle
//! - writes the contact condition as one scalar function g(θ1, φ, Y) = D·n - c (MODEL.md,
//!   "Eliminating θ2") and takes its partial derivatives by hand;
//! - gets ∂V/∂θ1 and ∂V/∂Y by implicit differentiation of g = 0 (∂φ/∂θ1 = -g_θ1/g_φ,
//!   ∂φ/∂Y = -g_Y/g_φ), and the Hessian by central differences of that gradient with
//!   Richardson extrapolation;
//! - gets the contact force and the limit's reaction as the KKT multipliers of the
//!   non-penetration constraint and of the limit, which reproduce Eqs. 13, 14 and 16;
//! - finds the equilibria on the two families of configurations where the contact normal is
//!   horizontal (∂V/∂Y = 0 ⟺ g_Y = 0): the arc's centre at x = +(Rph - Robj) (s = +1, the
//!   paper's Ψ = α) or at x = -(Rph - Robj) (s = -1, Ψ = α - π), each parametrized by θ1,
//!   with the torque balance ∂V/∂θ1 = 0 solved by a dense sign and minimum scan.
//!
//! Angles: θ2 is wrapped into (-π, π], the documented domain, and the spring acts on that θ2.

#![allow(dead_code)]
// each test file uses its own subset
// `!(x < y)` is deliberate, as in the crate: it is true when x is NaN, so a NaN never passes.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::f64::consts::{FRAC_PI_2, PI};

use stablegrasp::Design;
use stablegrasp::finger::design::Phalanx;

/// The parameters of one finger design (mm, N, rad, N·mm/rad).
#[derive(Debug, Clone, Copy)]
pub struct Params {
    /// L0: the proximal joint is at (-L0, 0) (mm).
    pub l0: f64,
    /// L1: proximal phalanx length (mm).
    pub l1: f64,
    /// L2: distal phalanx length, the extent of its contact surface (mm).
    pub l2: f64,
    /// r1: proximal pulley radius (mm).
    pub r1: f64,
    /// r2: distal pulley radius (mm).
    pub r2: f64,
    /// d: material thickness of the distal phalanx (mm).
    pub d: f64,
    /// Rph; `None` for a straight phalanx.
    pub rph: Option<f64>,
    /// θ2ML; `None` without a limit.
    pub ml: Option<f64>,
    /// K: distal torsion spring stiffness (N·mm/rad).
    pub k: f64,
    /// θ20: the spring's rest angle (rad).
    pub t20: f64,
    /// Fa: cable tension (N).
    pub fa: f64,
    /// Robj: object radius (mm).
    pub robj: f64,
}

/// ∂g/∂θ1 (at fixed φ), ∂g/∂φ and ∂g/∂Y of the contact condition.
#[derive(Debug, Clone, Copy)]
pub struct Partials {
    /// ∂g/∂θ1 at fixed φ and Y (mm/rad).
    pub t1: f64,
    /// ∂g/∂φ (mm/rad).
    pub phi: f64,
    /// ∂g/∂Y (dimensionless).
    pub y: f64,
}

/// Where the object touches the distal phalanx.
#[derive(Debug, Clone, Copy)]
pub struct Contact {
    /// Ψ (rad) on the arc, `None` for a straight phalanx.
    pub psi: Option<f64>,
    /// Distance from the distal joint along the phalanx (mm): Rph sin Ψ, or p.
    pub along: f64,
}

/// Free or against the limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OState {
    /// θ2 free; coordinates (θ1, Y).
    Free,
    /// θ2 = θ2ML; coordinate Y.
    Limit,
}

/// One equilibrium found by the oracle.
#[derive(Debug, Clone)]
pub struct OEq {
    /// Free or against the limit.
    pub state: OState,
    /// θ1 (rad).
    pub theta1: f64,
    /// θ2 wrapped into (-π, π].
    pub theta2: f64,
    /// Yobj (mm).
    pub y: f64,
    /// Where the object touches the phalanx.
    pub contact: Contact,
    /// +1: contact normal pointing at the arc's centre on +x (the paper's Ψ = α); -1 the other.
    pub family: i8,
    /// F2 (N), positive when compressive (Eq. 16 free, Eq. 14 against the limit).
    pub contact_force: f64,
    /// Eq. 13's margin F2 (Rph + d) sin Ψ - (r2 Fa + K (θ2ML - θ20)) (N·mm), limit state only.
    pub limit_margin: Option<f64>,
    /// Hessian of V in (θ1, Y) (free, row-major 2×2) or d²V/dY² (limit).
    pub hessian: Vec<f64>,
    /// Error bound of the Hessian's entries (finite-difference estimate).
    pub hessian_err: f64,
    /// `Some(true)` positive definite, `Some(false)` not, `None` too close to neutral (or not
    /// computable) to decide.
    pub stable: Option<bool>,
    /// Why it is not a valid precision grasp.
    pub violations: Vec<&'static str>,
    /// Violations whose deciding quantity is within round-off of its threshold.
    pub ambiguous: Vec<&'static str>,
    /// Within round-off of the edge of the documented domain.
    pub at_edge: bool,
}

/// θ wrapped into (-π, π].
pub fn wrap(t: f64) -> f64 {
    let w = t - 2.0 * PI * (t / (2.0 * PI)).round();
    if w <= -PI { w + 2.0 * PI } else { w }
}

/// The smaller eigenvalue of the symmetric 2×2 [[a, b], [b, c]].
pub fn min_eig2(a: f64, b: f64, c: f64) -> f64 {
    let m = 0.5 * (a + c);
    let r = (0.25 * (a - c) * (a - c) + b * b).sqrt();
    // The product of the eigenvalues is the determinant: avoid cancellation in m - r.
    if m > 0.0 {
        (a * c - b * b) / (m + r)
    } else {
        m - r
    }
}

impl Params {
    /// The parameters of a checked design.
    pub fn of(f: &Design) -> Params {
        Params {
            l0: f.l0(),
            l1: f.l1(),
            l2: f.l2(),
            r1: f.r1(),
            r2: f.r2(),
            d: f.d(),
            rph: match f.phalanx() {
                Phalanx::Curved { radius } => Some(radius),
                Phalanx::Straight => None,
            },
            ml: f.limit(),
            k: f.k(),
            t20: f.theta2_0(),
            fa: f.fa(),
            robj: f.robj(),
        }
    }

    /// 1 / (Rph + d) (1/mm), 0 for a straight phalanx.
    pub fn kappa(&self) -> f64 {
        self.rph.map_or(0.0, |r| 1.0 / (r + self.d))
    }

    /// Ratio of the contact gap to -g: (Rph + d) / (Rph - Robj), 1 for a straight phalanx.
    pub fn sigma(&self) -> f64 {
        self.rph.map_or(1.0, |r| (r + self.d) / (r - self.robj))
    }

    /// The distal joint J (mm).
    pub fn joint(&self, t1: f64) -> [f64; 2] {
        [-self.l0 + self.l1 * t1.cos(), self.l1 * t1.sin()]
    }

    /// Torque of cable and spring at the distal joint, ∂V/∂θ2 = r2 Fa + K (θ2 - θ20) (N·mm).
    pub fn tau2(&self, t2: f64) -> f64 {
        self.r2 * self.fa + self.k * (t2 - self.t20)
    }

    /// V = Fa (r1 θ1 + r2 θ2) + ½ K (θ2 - θ20)² (N·mm), Eqs. 7 and 15.
    pub fn energy(&self, t1: f64, t2: f64) -> f64 {
        self.fa * (self.r1 * t1 + self.r2 * t2) + 0.5 * self.k * (t2 - self.t20).powi(2)
    }

    /// c of the contact condition D·n = c (mm). For a curved phalanx
    /// ((Rph - Robj)² - ρ² - (Rph + d)²) / (2 (Rph + d)), with the difference of squares
    /// factored so that a large Rph loses nothing; -(d + Robj) for a straight one.
    fn c_of(&self, rho2: f64) -> f64 {
        match self.rph {
            Some(r) => {
                -((self.robj + self.d) * (2.0 * r - self.robj + self.d) + rho2)
                    / (2.0 * (r + self.d))
            }
            None => -(self.d + self.robj),
        }
    }

    /// D = J - O for the object at (0, Y).
    fn d_vec(&self, t1: f64, y: f64) -> [f64; 2] {
        let j = self.joint(t1);
        [j[0], j[1] - y]
    }

    /// The contact condition g = D·n - c (mm): zero when the object touches the phalanx.
    pub fn g(&self, t1: f64, phi: f64, y: f64) -> f64 {
        let dv = self.d_vec(t1, y);
        let dn = dv[0] * phi.sin() - dv[1] * phi.cos();
        dn - self.c_of(dv[0] * dv[0] + dv[1] * dv[1])
    }

    /// W = C - O (mm), the arc's centre seen from the object's centre (curved phalanx);
    /// |W| = Rph - Robj at contact.
    pub fn w_vec(&self, t1: f64, phi: f64, y: f64) -> [f64; 2] {
        let rd = self.rph.map_or(0.0, |r| r + self.d);
        let j = self.joint(t1);
        [j[0] + rd * phi.sin(), j[1] - rd * phi.cos() - y]
    }

    /// The partial derivatives of g, by hand: g = D·n + κ ρ²/2 + const, so
    /// g_θ1 = J'·n + κ D·J', g_φ = D·u, g_Y = cos φ - κ D_y. For an arc, n + κ D = κ W, so
    /// these are g_θ1 = κ J'·W, g_φ = W·u, g_Y = -κ W_y, free of the cancellation between
    /// terms of size Rph when the object nearly fills the arc. `w`: W if known exactly.
    pub fn partials_with(&self, t1: f64, phi: f64, y: f64, w: Option<[f64; 2]>) -> Partials {
        let jp = [-self.l1 * t1.sin(), self.l1 * t1.cos()];
        let (n, u) = ([phi.sin(), -phi.cos()], [phi.cos(), phi.sin()]);
        match self.rph {
            Some(_) => {
                let w = w.unwrap_or_else(|| self.w_vec(t1, phi, y));
                let kappa = self.kappa();
                Partials {
                    t1: kappa * (jp[0] * w[0] + jp[1] * w[1]),
                    phi: w[0] * u[0] + w[1] * u[1],
                    y: -kappa * w[1],
                }
            }
            None => {
                let dv = self.d_vec(t1, y);
                Partials {
                    t1: jp[0] * n[0] + jp[1] * n[1],
                    phi: dv[0] * u[0] + dv[1] * u[1],
                    y: phi.cos(),
                }
            }
        }
    }

    /// The partial derivatives of g at (θ1, φ, Y).
    pub fn partials(&self, t1: f64, phi: f64, y: f64) -> Partials {
        self.partials_with(t1, phi, y, None)
    }

    /// The contact point of a configuration that satisfies the contact condition. Curved:
    /// W = (Rph - Robj)(cos(α - Ψ), sin(α - Ψ)) gives (Rph - Robj) sin Ψ = -W·u and
    /// (Rph - Robj) cos Ψ = W·n. Straight: p = (O - J)·u = -D·u.
    pub fn contact(&self, t1: f64, phi: f64, y: f64) -> Contact {
        self.contact_with(t1, phi, y, None)
    }

    /// The contact point, with W if known exactly.
    pub fn contact_with(&self, t1: f64, phi: f64, y: f64, w: Option<[f64; 2]>) -> Contact {
        let (n, u) = ([phi.sin(), -phi.cos()], [phi.cos(), phi.sin()]);
        match self.rph {
            Some(r) => {
                let w = w.unwrap_or_else(|| self.w_vec(t1, phi, y));
                let psi = (-(w[0] * u[0] + w[1] * u[1])).atan2(w[0] * n[0] + w[1] * n[1]);
                Contact {
                    psi: Some(psi),
                    along: r * psi.sin(),
                }
            }
            None => {
                let dv = self.d_vec(t1, y);
                Contact {
                    psi: None,
                    along: -(dv[0] * u[0] + dv[1] * u[1]),
                }
            }
        }
    }

    /// φ of the physical branch at (θ1, Y): the contact condition has two solutions, mirror
    /// images (±Ψ, ±p) in the line through J and O; the physical one has its contact ahead
    /// of the joint, -D·u > 0 (for an arc -D·u = -W·u = (Rph - Robj) sin Ψ). `None` when the
    /// object cannot touch the phalanx.
    ///
    /// Straight: sin(φ - β) = c/ρ with c = -(d + Robj), β = arg D. Curved: the arc's centre C
    /// lies on the circle of radius Rph + d about J and on the circle of radius Rph - Robj
    /// about O; their intersection, with the angle γ at O between O→J and O→C from
    /// cos γ = (ρ² + δ² - (Rph + d)²) / (2 ρ δ), δ = Rph - Robj, with (Rph + d)² - δ² factored.
    /// (The form sin(φ - β) = c/ρ is near its tangency c/ρ = -1 when the object nearly fills
    /// the arc, and loses half the digits there.)
    pub fn contact_phi(&self, t1: f64, y: f64) -> Option<f64> {
        let dv = self.d_vec(t1, y);
        let rho = dv[0].hypot(dv[1]);
        let ahead = |phi: f64| dv[0] * phi.cos() + dv[1] * phi.sin() < 0.0;
        match self.rph {
            None => {
                let ratio = self.c_of(rho * rho) / rho;
                if !(ratio.abs() <= 1.0) {
                    return None;
                }
                let beta = dv[1].atan2(dv[0]);
                let a = ratio.asin();
                [beta + a, beta + PI - a]
                    .into_iter()
                    .find(|&phi| ahead(phi))
            }
            Some(r) => {
                let delta = r - self.robj;
                // ρ² + δ² - (Rph + d)² with (Rph + d)² - δ² = (d + Robj)(2 Rph + d - Robj).
                let lift = (self.d + self.robj) * (2.0 * r + self.d - self.robj);
                let cos_g = (rho * rho - lift) / (2.0 * rho * delta);
                if !(cos_g.abs() <= 1.0) {
                    return None;
                }
                let (sg, cg) = (cos_g.acos().sin(), cos_g);
                // The unit vector from O toward J is D/ρ; C = O + δ R(±γ) D/ρ.
                let e = [dv[0] / rho, dv[1] / rho];
                [1.0, -1.0]
                    .into_iter()
                    .map(|sign: f64| {
                        let we = [cg * e[0] - sign * sg * e[1], sign * sg * e[0] + cg * e[1]];
                        // n = (C - J)/(Rph + d) = (W - D)/(Rph + d) = (sin φ, -cos φ).
                        let nx = delta * we[0] - dv[0];
                        let ny = delta * we[1] - dv[1];
                        nx.atan2(-ny)
                    })
                    .find(|&phi| ahead(phi))
            }
        }
    }

    /// θ2 (wrapped) and φ of the free state at (θ1, Y).
    pub fn free_config(&self, t1: f64, y: f64) -> Option<(f64, f64)> {
        let phi = self.contact_phi(t1, y)?;
        Some((wrap(phi - t1), phi))
    }

    /// V(θ1, Y) in the free state (N·mm).
    pub fn free_energy(&self, t1: f64, y: f64) -> Option<f64> {
        let (t2, _) = self.free_config(t1, y)?;
        Some(self.energy(t1, t2))
    }

    /// ∇V(θ1, Y) in the free state: ∂V/∂θ1 = Fa r1 + τ2 (∂φ/∂θ1 - 1), ∂V/∂Y = τ2 ∂φ/∂Y, and
    /// the size of the terms each is made of (for round-off tolerances).
    pub fn free_gradient_with_scale(&self, t1: f64, y: f64) -> Option<([f64; 2], [f64; 2])> {
        let (t2, phi) = self.free_config(t1, y)?;
        let p = self.partials(t1, phi, y);
        let tau = self.tau2(t2);
        let (phi_t1, phi_y) = (-p.t1 / p.phi, -p.y / p.phi);
        let g = [self.fa * self.r1 + tau * (phi_t1 - 1.0), tau * phi_y];
        let scale_y = tau.abs() * (1.0 + self.kappa() * p.t1.abs().max(self.l1)) / p.phi.abs();
        let s = [
            self.fa * self.r1 + tau.abs() * (phi_t1.abs() + 1.0),
            scale_y,
        ];
        Some((g, s))
    }

    /// ∇V(θ1, Y) in the free state.
    pub fn free_gradient(&self, t1: f64, y: f64) -> Option<[f64; 2]> {
        Some(self.free_gradient_with_scale(t1, y)?.0)
    }

    /// The steps of the finite differences at (θ1, Y): 1e-4 rad and 1e-4 L1 mm, shrunk where
    /// the contact exists only in a thin region: an object nearly as large as the arc (the
    /// gap Rph - Robj) or a contact near either end of the arc (sin Ψ) or near the joint (p).
    fn steps(&self, t1: f64, y: f64) -> [f64; 2] {
        let mut f = 1.0f64;
        if let Some(r) = self.rph {
            f = f.min(10.0 * (r - self.robj) / self.l1);
        }
        if let Some(phi) = self.contact_phi(t1, y) {
            let c = self.contact(t1, phi, y);
            f = f.min(match c.psi {
                Some(psi) => psi.sin().abs(),
                None => c.along.abs() / self.l1,
            });
        }
        let f = f.max(1e-9);
        [1e-4 * f, 1e-4 * f * self.l1]
    }

    /// The gap Rph - Robj (mm), infinite for a straight phalanx: how far the design is from
    /// the degenerate object that fills the arc.
    pub fn gap(&self) -> f64 {
        self.rph.map_or(f64::INFINITY, |r| r - self.robj)
    }

    /// The relative precision the geometry can be computed to: quantities of size Rph + L1
    /// cancel down to the gap, so rounding is amplified by (Rph + L1) / gap.
    pub fn conditioning(&self) -> f64 {
        f64::EPSILON * (1.0 + self.rph.map_or(0.0, |r| (r + self.l1) / self.gap()))
    }

    /// The Hessian of V(θ1, Y) in the free state, row-major, by central differences of the
    /// exact gradient with one Richardson step ((4 D(h/2) - D(h)) / 3, error O(h⁴)), with an
    /// error estimate (the Richardson correction, the asymmetry, and the round-off of the
    /// gradient's terms over the step).
    pub fn free_hessian(&self, t1: f64, y: f64) -> Option<([f64; 4], f64)> {
        let (m, e) = self.free_hessian_entries(t1, y)?;
        Some((m, e.iter().fold(0.0, |a: f64, b| a.max(*b))))
    }

    /// [`Params::free_hessian`] with an error estimate for each entry (row-major).
    pub fn free_hessian_entries(&self, t1: f64, y: f64) -> Option<([f64; 4], [f64; 4])> {
        let x = [t1, y];
        let (_, scale) = self.free_gradient_with_scale(t1, y)?;
        let h = self.steps(t1, y);
        let mut m = [0.0; 4];
        let mut err = [0.0; 4];
        for j in 0..2 {
            let diff = |step: f64| -> Option<[f64; 2]> {
                let mut a = x;
                let mut b = x;
                a[j] += step;
                b[j] -= step;
                let (ga, gb) = (
                    self.free_gradient(a[0], a[1])?,
                    self.free_gradient(b[0], b[1])?,
                );
                Some([
                    (ga[0] - gb[0]) / (2.0 * step),
                    (ga[1] - gb[1]) / (2.0 * step),
                ])
            };
            let (coarse, fine) = (diff(h[j])?, diff(0.5 * h[j])?);
            for i in 0..2 {
                let r = (4.0 * fine[i] - coarse[i]) / 3.0;
                m[2 * i + j] = r;
                err[2 * i + j] = (r - fine[i])
                    .abs()
                    .max(1e3 * f64::EPSILON * scale[i] / h[j]);
            }
        }
        let asym = (m[1] - m[2]).abs();
        let off = 0.5 * (m[1] + m[2]);
        m[1] = off;
        m[2] = off;
        let e_off = err[1].max(err[2]).max(asym);
        err[1] = e_off;
        err[2] = e_off;
        if m.iter().all(|v| v.is_finite()) {
            Some((m, err))
        } else {
            None
        }
    }

    /// The size of the gradient's slopes at (θ1, Y) (row-major, |∂G_i/∂x_j|) from one-sided
    /// differences of 1e-9 rad and 1e-9 L1 mm, the larger side: only a scale for round-off
    /// tolerances where the point lies so close to the edge of contact that the central
    /// Hessian cannot be formed.
    pub fn local_slope(&self, t1: f64, y: f64) -> Option<[f64; 4]> {
        let g0 = self.free_gradient(t1, y)?;
        let h = [1e-9, 1e-9 * self.l1];
        let mut m = [0.0f64; 4];
        for j in 0..2 {
            for sign in [1.0, -1.0] {
                let mut x = [t1, y];
                x[j] += sign * h[j];
                if let Some(g) = self.free_gradient(x[0], x[1]) {
                    for i in 0..2 {
                        m[2 * i + j] = m[2 * i + j].max((g[i] - g0[i]).abs() / h[j]);
                    }
                }
            }
        }
        Some(m)
    }

    /// Newton's method on ∇V = 0 in the free state from (θ1, Y), with the finite-difference
    /// Hessian; the converged point, or `None` if it leaves the contact or does not converge.
    pub fn newton_free(&self, t1: f64, y: f64) -> Option<(f64, f64)> {
        // Damped: each step is clipped to 0.05 rad and 0.05 L1 and halved until the gradient,
        // measured against the size of its terms, shrinks.
        let size = |t: f64, yy: f64| -> Option<f64> {
            let (g, s) = self.free_gradient_with_scale(t, yy)?;
            Some((g[0] / s[0]).hypot(g[1] / s[1]))
        };
        let (mut t, mut yy) = (t1, y);
        let mut r = size(t, yy)?;
        for _ in 0..60 {
            let g = self.free_gradient(t, yy)?;
            let (m, _) = self.free_hessian(t, yy)?;
            let det = m[0] * m[3] - m[1] * m[2];
            if !(det.abs() > 0.0) {
                return None;
            }
            let mut dt = (m[3] * g[0] - m[1] * g[1]) / det;
            let mut dy = (m[0] * g[1] - m[2] * g[0]) / det;
            let clip = (0.05 / dt.abs()).min(0.05 * self.l1 / dy.abs()).min(1.0);
            dt *= clip;
            dy *= clip;
            if dt.abs() <= 1e-15 * (1.0 + t.abs()) && dy.abs() <= 1e-15 * (self.l1 + yy.abs()) {
                return Some((t, yy));
            }
            let mut moved = false;
            for _ in 0..40 {
                if let Some(rn) = size(t - dt, yy - dy)
                    && rn < r
                {
                    t -= dt;
                    yy -= dy;
                    r = rn;
                    moved = true;
                    break;
                }
                dt *= 0.5;
                dy *= 0.5;
            }
            if !moved {
                break;
            }
        }
        // Round-off can keep the last steps from shrinking below 1e-15; accept a point whose
        // gradient is at round-off level.
        let (g, s) = self.free_gradient_with_scale(t, yy)?;
        (g[0].abs() <= 1e-9 * s[0] && g[1].abs() <= 1e-9 * s[1]).then_some((t, yy))
    }

    /// Both roots θ1 (wrapped into (-π, π]) of the contact condition with θ2 held at `ml` and
    /// the object at (0, Y), in a fixed order (branch 0 and 1). Curved: the arc's centre is
    /// C = P0 + R(θ1) w with w = (L1, 0) + (Rph + d)(sin θ2ML, -cos θ2ML), and |C - O| =
    /// Rph - Robj with q = O - P0 gives (R(θ1) w)·q = (|w|² + |q|² - (Rph - Robj)²) / 2.
    /// Straight: |q| sin(φ - arg q) = d + Robj + L1 sin θ2ML. Each root polished by Newton.
    pub fn limit_theta1s(&self, ml: f64, y: f64) -> [Option<f64>; 2] {
        let q = [self.l0, y];
        let qn = q[0].hypot(q[1]);
        let gq = q[1].atan2(q[0]);
        let raw: [Option<f64>; 2] = match self.rph {
            Some(r) => {
                let rd = r + self.d;
                let w = [self.l1 + rd * ml.sin(), -rd * ml.cos()];
                let wn = w[0].hypot(w[1]);
                let m = 0.5
                    * (self.l1 * self.l1
                        + 2.0 * self.l1 * rd * ml.sin()
                        + (self.robj + self.d) * (2.0 * r - self.robj + self.d)
                        + qn * qn);
                let ratio = m / (wn * qn);
                if !(ratio.abs() <= 1.0) {
                    return [None, None];
                }
                let base = gq - w[1].atan2(w[0]);
                let a = ratio.acos();
                [Some(base - a), Some(base + a)]
            }
            None => {
                let ratio = (self.d + self.robj + self.l1 * ml.sin()) / qn;
                if !(ratio.abs() <= 1.0) {
                    return [None, None];
                }
                let a = ratio.asin();
                [Some(gq + a - ml), Some(gq + PI - a - ml)]
            }
        };
        raw.map(|t| {
            let mut t = t?;
            for _ in 0..3 {
                let p = self.partials(t, t + ml, y);
                let slope = p.t1 + p.phi;
                if slope.abs() > 0.0 {
                    t -= self.g(t, t + ml, y) / slope;
                }
            }
            Some(wrap(t))
        })
    }

    /// dV/dY against the limit: V = Fa (r1 θ1(Y) + r2 θ2ML) + const with
    /// θ1'(Y) = -g_Y / (g_θ1 + g_φ).
    pub fn limit_dvdy(&self, ml: f64, t1: f64, y: f64) -> f64 {
        let p = self.partials(t1, t1 + ml, y);
        -self.fa * self.r1 * p.y / (p.t1 + p.phi)
    }

    /// d²V/dY² at a limit equilibrium, by hand: where g_Y = 0, θ1' = 0 and
    /// θ1'' = -(∂g_Y/∂Y) / (g_θ1 + g_φ) = -κ / (g_θ1 + g_φ).
    pub fn limit_stiffness(&self, ml: f64, t1: f64, y: f64) -> f64 {
        let p = self.partials(t1, t1 + ml, y);
        -self.fa * self.r1 * self.kappa() / (p.t1 + p.phi)
    }

    /// V(Y) against the limit on the root of the contact condition nearest to `t1`.
    pub fn limit_energy_near(&self, ml: f64, t1: f64, y: f64) -> Option<f64> {
        let t = self
            .limit_theta1s(ml, y)
            .into_iter()
            .flatten()
            .min_by(|a, b| (a - t1).abs().total_cmp(&(b - t1).abs()))?;
        Some(self.energy(t, ml))
    }

    /// d²V/dY² against the limit by central second differences of V(Y) with Richardson, and
    /// the estimate of its error (the Richardson correction).
    pub fn limit_stiffness_fd(&self, ml: f64, t1: f64, y: f64) -> Option<(f64, f64)> {
        let v = |yy: f64| self.limit_energy_near(ml, t1, yy);
        let d2 = |h: f64| -> Option<f64> { Some((v(y + h)? - 2.0 * v(y)? + v(y - h)?) / (h * h)) };
        let h = 1e-3 * self.l1.min(self.l2);
        let (coarse, fine) = (d2(h)?, d2(0.5 * h)?);
        let r = (4.0 * fine - coarse) / 3.0;
        Some((
            r,
            (r - fine).abs() + 1e3 * f64::EPSILON * v(y)?.abs() / (h * h),
        ))
    }

    /// The angle Ψ at which the arc ends (GENERAL.md: where Rph sin Ψ = L2, π/2 when Rph <= L2).
    fn tip_angle(&self) -> Option<f64> {
        self.rph.map(|r| {
            if self.l2 < r {
                (self.l2 / r).asin()
            } else {
                FRAC_PI_2
            }
        })
    }

    /// Eq. 12 at its upper end: the contact lies beyond the tip. With whether it is within
    /// round-off of the tip.
    pub fn beyond_tip(&self, c: &Contact) -> (bool, bool) {
        match (c.psi, self.tip_angle()) {
            (Some(psi), Some(tip)) => (psi > tip, (psi - tip).abs() <= 1e-9),
            _ => (
                c.along > self.l2,
                (c.along - self.l2).abs() <= 1e-9 * self.l2,
            ),
        }
    }

    /// The documented domain: θ1 in (0, π), θ2 in (-π, π), contact ahead of the joint
    /// (Ψ in (0, π) or p > 0), Y > Robj; and whether the point is within round-off of its edge.
    pub fn in_domain(&self, t1: f64, t2: f64, y: f64, c: &Contact) -> (bool, bool) {
        let ahead = c.psi.map_or(c.along, |p| p.min(PI - p));
        let margins = [t1, PI - t1, PI - t2.abs(), (y - self.robj) / self.l1];
        let inside = margins.iter().all(|m| *m > 0.0) && ahead > 0.0;
        let edge = margins.iter().any(|m| m.abs() <= 1e-9)
            || ahead.abs() <= 1e-9 * c.psi.map_or(self.l1, |_| 1.0);
        (inside, edge)
    }

    /// Every equilibrium of the design in the documented domain (free and against the limit),
    /// by increasing Y.
    pub fn equilibria(&self) -> Vec<OEq> {
        let mut out = Vec::new();
        for s in [1i8, -1] {
            match self.rph {
                Some(_) => out.extend(self.free_family(s)),
                None => out.extend(self.straight_family(s)),
            }
            if let (Some(ml), Some(_)) = (self.ml, self.rph) {
                out.extend(self.limit_family(ml, s));
            }
        }
        out.sort_by(|a, b| a.y.total_cmp(&b.y));
        out
    }

    /// The free-state configuration of family `s` at θ1 where the contact normal is
    /// horizontal: the arc's centre at C = (s (Rph - Robj), Y). With v = (Robj + d + s Jx) /
    /// (Rph + d) in [0, 2], φ = s π/2 + δ, δ = 2 asin(√(v/2)) = Ψ, and Y = Jy - (Rph + d) cos φ.
    pub fn family_point(&self, s: i8, t1: f64) -> Option<(f64, f64)> {
        let r = self.rph?;
        let rd = r + self.d;
        let j = self.joint(t1);
        let v = (self.robj + self.d + f64::from(s) * j[0]) / rd;
        if !(0.0..=2.0).contains(&v) {
            return None;
        }
        let delta = 2.0 * (0.5 * v).sqrt().min(1.0).asin();
        let phi = f64::from(s) * FRAC_PI_2 + delta;
        Some((phi, j[1] - rd * phi.cos()))
    }

    /// ∂V/∂θ1 on family `s` at θ1 (N·mm), with the size of its terms.
    pub fn family_residual(&self, s: i8, t1: f64) -> Option<(f64, f64)> {
        let (phi, y) = self.family_point(s, t1)?;
        // On the family the arc's centre is exactly W = (s (Rph - Robj), 0) from O.
        let p = self.partials_with(t1, phi, y, Some([f64::from(s) * self.gap(), 0.0]));
        let tau = self.tau2(wrap(phi - t1));
        let phi_t1 = -p.t1 / p.phi;
        let r = self.fa * self.r1 + tau * (phi_t1 - 1.0);
        let scale = self.fa * self.r1 + tau.abs() * (phi_t1.abs() + 1.0);
        if r.is_finite() {
            Some((r, scale))
        } else {
            None
        }
    }

    /// The θ1 interval of family `s`: v from 0 to 2 gives
    /// cos θ1 = (L0 - s (Robj + d) + s v (Rph + d)) / L1.
    pub fn family_interval(&self, s: i8) -> Option<(f64, f64)> {
        let r = self.rph?;
        let sf = f64::from(s);
        let c0 = (self.l0 - sf * (self.robj + self.d)) / self.l1;
        let c2 = c0 + sf * 2.0 * (r + self.d) / self.l1;
        let (lo, hi) = (c0.min(c2).max(-1.0), c0.max(c2).min(1.0));
        if !(lo < hi) {
            return None;
        }
        Some((hi.acos(), lo.acos()))
    }

    fn free_family(&self, s: i8) -> Vec<OEq> {
        let Some((a, b)) = self.family_interval(s) else {
            return Vec::new();
        };
        // Samples clustered at the interval's ends, where Ψ ~ √(θ1 - a) changes fastest.
        let at = |t: f64| a + (b - a) * t;
        let f = |t: f64| self.family_residual(s, at(t));
        let roots = scan_roots_at(f, &clustered(600));
        roots
            .into_iter()
            .filter_map(|t| {
                let t1 = at(t);
                let (_, y) = self.family_point(s, t1)?;
                // Near the family's ends Ψ ~ √(θ1 - a), so one ulp of θ1 moves the torque
                // balance far: polish the root by Newton in (θ1, Y) when it stays close.
                let (t1, y) = match self.newton_free(t1, y) {
                    Some((tn, yn)) if (tn - t1).abs() < 1e-6 && (yn - y).abs() < 1e-6 * self.l1 => {
                        (tn, yn)
                    }
                    _ => (t1, y),
                };
                self.classify_free(t1, y, s)
            })
            .collect()
    }

    /// A straight phalanx: g_Y = cos φ = 0 gives φ = s π/2 and the contact condition
    /// Jx = -s (d + Robj); the torque balance is then a function of p = s (Y - Jy) > 0,
    /// scanned on a logarithmic grid.
    fn straight_family(&self, s: i8) -> Vec<OEq> {
        let sf = f64::from(s);
        let c = (self.l0 - sf * (self.d + self.robj)) / self.l1;
        if !(c.abs() < 1.0) {
            return Vec::new();
        }
        let t1 = c.acos();
        let phi = sf * FRAC_PI_2;
        let jy = self.l1 * t1.sin();
        let p_of = |t: f64| self.l1 * 10f64.powf(-12.0 + 24.0 * t);
        let f = |t: f64| {
            let y = jy + sf * p_of(t);
            let p = self.partials(t1, phi, y);
            let tau = self.tau2(wrap(phi - t1));
            let phi_t1 = -p.t1 / p.phi;
            let r = self.fa * self.r1 + tau * (phi_t1 - 1.0);
            Some((r, self.fa * self.r1 + tau.abs() * (phi_t1.abs() + 1.0)))
        };
        scan_roots(f, 400)
            .into_iter()
            .filter_map(|t| self.classify_free(t1, jy + sf * p_of(t), s))
            .collect()
    }

    /// Against the limit: g_Y = 0 with the contact condition puts the arc's centre at
    /// (s (Rph - Robj), Y): Cx(θ1) = -L0 + L1 cos θ1 + (Rph + d) sin(θ1 + θ2ML). Its roots are
    /// those of A cos θ1 + B sin θ1 = L0 + s (Rph - Robj), A = L1 + (Rph + d) sin θ2ML,
    /// B = (Rph + d) cos θ2ML, polished by Newton on the cancellation-free form
    /// Cx - s (Rph - Robj) = -L0 + L1 cos θ1 + s (Robj + d) - 2 s (Rph + d) sin²((φ - s π/2)/2).
    fn limit_family(&self, ml: f64, s: i8) -> Vec<OEq> {
        let Some(r) = self.rph else {
            return Vec::new();
        };
        let (sf, rd) = (f64::from(s), r + self.d);
        let (a, b) = (self.l1 + rd * ml.sin(), rd * ml.cos());
        let ratio = (self.l0 + sf * (r - self.robj)) / a.hypot(b);
        if !(ratio.abs() <= 1.0) {
            return Vec::new();
        }
        let gamma = b.atan2(a);
        let h = |t: f64| {
            let half = 0.5 * (t + ml - sf * FRAC_PI_2);
            let value = -self.l0 + self.l1 * t.cos() + sf * (self.robj + self.d)
                - 2.0 * sf * rd * half.sin().powi(2);
            let slope = -self.l1 * t.sin() - 2.0 * sf * rd * half.sin() * half.cos();
            (value, slope)
        };
        let delta = ratio.acos();
        let mut roots: Vec<f64> = Vec::new();
        for start in [gamma - delta, gamma + delta] {
            let mut t = start;
            for _ in 0..4 {
                let (v, sl) = h(t);
                if sl.abs() > 0.0 {
                    t -= v / sl;
                }
            }
            let t = wrap(t);
            if !roots.iter().any(|x| (x - t).abs() < 1e-12) {
                roots.push(t);
            }
        }
        roots
            .into_iter()
            .filter_map(|t1| {
                let phi = t1 + ml;
                let y = self.l1 * t1.sin() - rd * phi.cos();
                self.classify_limit(ml, t1, y, s)
            })
            .collect()
    }

    /// Which family a configuration with a horizontal contact normal belongs to: +1 when the
    /// arc's centre lies at +x from the object (a straight phalanx: φ = π/2), -1 otherwise.
    pub fn family_of(&self, t1: f64, phi: f64, y: f64) -> i8 {
        let side = match self.rph {
            Some(_) => self.w_vec(t1, phi, y)[0],
            None => phi.sin(),
        };
        if side >= 0.0 { 1 } else { -1 }
    }

    /// Every free-state equilibrium found by a dense 2-D scan of ∇V over (θ1, Y) in
    /// (0, π) × (Robj, `y_max`): the cells where ∂V/∂θ1 changes sign among the corners, each
    /// refined by damped Newton from its centre (or corners); duplicates merged.
    pub fn scan_free_2d(&self, n_t: usize, n_y: usize, y_max: f64) -> Vec<OEq> {
        let t_at = |i: usize| PI * i as f64 / n_t as f64;
        let y_at = |j: usize| self.robj + (y_max - self.robj) * j as f64 / n_y as f64;
        let grid: Vec<Vec<Option<[f64; 2]>>> = (0..=n_t)
            .map(|i| {
                (0..=n_y)
                    .map(|j| self.free_gradient(t_at(i), y_at(j)))
                    .collect()
            })
            .collect();
        let mut out: Vec<OEq> = Vec::new();
        for i in 0..n_t {
            for j in 0..n_y {
                let corners = [
                    grid[i][j],
                    grid[i + 1][j],
                    grid[i][j + 1],
                    grid[i + 1][j + 1],
                ];
                let Some(c) = corners.into_iter().collect::<Option<Vec<[f64; 2]>>>() else {
                    continue;
                };
                // Every cell the curve ∂V/∂θ1 = 0 passes through is a candidate, not only
                // those where ∂V/∂Y changes sign too: ∂V/∂Y = 0 can be a pair of curves
                // closer together than the grid (a straight phalanx has ∂²V/∂Y² = 0 there).
                if !(c.iter().any(|g| g[0] > 0.0) && c.iter().any(|g| g[0] <= 0.0)) {
                    continue;
                }
                // Newton from the cell's centre, else from its corners; it must land in the
                // scanned region (a straight phalanx has ∇V → 0 as p → ∞).
                let (tc, yc) = (0.5 * (t_at(i) + t_at(i + 1)), 0.5 * (y_at(j) + y_at(j + 1)));
                let starts = [
                    (tc, yc),
                    (t_at(i), y_at(j)),
                    (t_at(i + 1), y_at(j)),
                    (t_at(i), y_at(j + 1)),
                    (t_at(i + 1), y_at(j + 1)),
                ];
                let Some((t, y)) = starts.into_iter().find_map(|(t0, y0)| {
                    self.newton_free(t0, y0)
                        .filter(|&(_, y)| y > self.robj && y < y_max)
                }) else {
                    continue;
                };
                let dup = out
                    .iter()
                    .any(|o| (o.theta1 - t).abs() < 1e-7 && (o.y - y).abs() < 1e-7 * self.l1);
                if !dup && let Some(o) = self.classify_free(t, y, 0) {
                    out.push(o);
                }
            }
        }
        out
    }

    /// Every equilibrium against the limit θ2 = `ml` found by a dense scan along Y in
    /// (Robj, `y_max`): on each root of the contact condition, the sign changes of g_Y (where
    /// dV/dY = Fa r1 θ1'(Y) = -Fa r1 g_Y / (g_θ1 + g_φ) vanishes), bisected.
    pub fn scan_limit_y(&self, ml: f64, n: usize, y_max: f64) -> Vec<OEq> {
        let y_at = |k: usize| self.robj + (y_max - self.robj) * k as f64 / n as f64;
        let gy = |branch: usize, y: f64| -> Option<(f64, f64)> {
            let t = self.limit_theta1s(ml, y)[branch]?;
            Some((self.partials(t, t + ml, y).y, t))
        };
        let mut out: Vec<OEq> = Vec::new();
        for branch in 0..2 {
            let mut prev = gy(branch, y_at(0));
            for k in 1..=n {
                let cur = gy(branch, y_at(k));
                if let (Some((a, ta)), Some((b, tb))) = (prev, cur)
                    && (a > 0.0) != (b > 0.0)
                    && (ta - tb).abs() < 0.1
                {
                    let (mut lo, mut hi, mut fl) = (y_at(k - 1), y_at(k), a);
                    for _ in 0..200 {
                        let m = 0.5 * (lo + hi);
                        if !(m > lo && m < hi) {
                            break;
                        }
                        match gy(branch, m) {
                            Some((fm, _)) if (fm > 0.0) == (fl > 0.0) => {
                                lo = m;
                                fl = fm;
                            }
                            Some(_) => hi = m,
                            None => break,
                        }
                    }
                    let y = 0.5 * (lo + hi);
                    if let Some((_, t)) = gy(branch, y)
                        && let Some(o) = self.classify_limit(ml, t, y, 0)
                    {
                        out.push(o);
                    }
                }
                prev = cur;
            }
        }
        out
    }

    /// The free-state equilibrium at (θ1, Y) with its stability, forces and violations, or
    /// `None` outside the documented domain.
    pub fn classify_free(&self, t1: f64, y: f64, family: i8) -> Option<OEq> {
        let (t2, phi) = self.free_config(t1, y)?;
        let contact = self.contact(t1, phi, y);
        let (inside, at_edge) = self.in_domain(t1, t2, y, &contact);
        if !inside {
            return None;
        }
        let p = self.partials(t1, phi, y);
        let family = if family != 0 {
            family
        } else {
            self.family_of(t1, phi, y)
        };
        let tau = self.tau2(t2);
        // KKT: ∂V/∂θ2 = F2 ∂gap/∂θ2 with gap = -σ g, so F2 = τ2 / (-σ g_φ) (Eq. 16).
        let contact_force = tau / (-self.sigma() * p.phi);
        let (stable, hessian, hessian_err) = match self.free_hessian_entries(t1, y) {
            Some((m, e)) => {
                // Positive definite iff H00 > 0 and det H > 0 (Sylvester); decided only when
                // each holds or fails by more than the entries' errors can change it.
                let floor = 1e-12 * (m[0].abs() + m[3].abs() + 2.0 * m[1].abs());
                let e = e.map(|x| x.max(floor));
                let det = m[0] * m[3] - m[1] * m[2];
                let det_err = e[0] * m[3].abs()
                    + e[3] * m[0].abs()
                    + 2.0 * e[1] * m[1].abs()
                    + e[0] * e[3]
                    + e[1] * e[1];
                let stable = if m[0] > e[0] && det > det_err {
                    Some(true)
                } else if m[0] < -e[0] || m[3] < -e[3] || det < -det_err {
                    Some(false)
                } else {
                    None
                };
                // A straight phalanx has ∂²V/∂Y² = 0 at its free equilibria (the phalanx is
                // vertical whatever p, Eq. 5): never positive definite, even where ∂²V/∂θ1∂Y is
                // too small to tell a saddle from a neutral point.
                let stable = if self.rph.is_none() {
                    stable.or(Some(false))
                } else {
                    stable
                };
                let err = e.iter().fold(0.0, |a: f64, b| a.max(*b));
                (stable, m.to_vec(), err)
            }
            None => (None, vec![f64::NAN; 4], f64::NAN),
        };
        let mut violations = Vec::new();
        let mut ambiguous = Vec::new();
        let (beyond, near_tip) = self.beyond_tip(&contact);
        if beyond {
            violations.push("beyond_tip");
        }
        if near_tip {
            ambiguous.push("beyond_tip");
        }
        if !(contact_force > 0.0) {
            violations.push("tensile_contact");
        }
        if tau.abs() <= 1e-9 * (self.r2 * self.fa + self.k * (PI + self.t20.abs())) {
            ambiguous.push("tensile_contact");
        }
        if let Some(ml) = self.ml {
            if t2 > ml {
                violations.push("exceeds_limit");
            }
            if (t2 - ml).abs() <= 1e-9 {
                ambiguous.push("exceeds_limit");
            }
        }
        Some(OEq {
            state: OState::Free,
            theta1: t1,
            theta2: t2,
            y,
            contact,
            family,
            contact_force,
            limit_margin: None,
            hessian,
            hessian_err,
            stable,
            violations,
            ambiguous,
            at_edge,
        })
    }

    /// The equilibrium against the limit θ2 = `ml` at (θ1, Y), or `None` outside the domain.
    pub fn classify_limit(&self, ml: f64, t1: f64, y: f64, family: i8) -> Option<OEq> {
        let phi = t1 + ml;
        // On family s the arc's centre is exactly W = (s (Rph - Robj), 0) from O; a point
        // given from outside (family 0) has its W computed.
        let w = (family != 0).then(|| [f64::from(family) * self.gap(), 0.0]);
        let family = if family != 0 {
            family
        } else {
            self.family_of(t1, phi, y)
        };
        let contact = self.contact_with(t1, phi, y, w);
        let (inside, at_edge) = self.in_domain(t1, ml, y, &contact);
        if !inside {
            return None;
        }
        let p = self.partials_with(t1, phi, y, w);
        // KKT with θ2 held: ∂V/∂θ1 = Fa r1 = F2 ∂gap/∂θ1 (θ2 fixed, so φ moves with θ1), and
        // the limit's reaction is what the contact's torque about J leaves of τ2 (Eq. 13).
        let sigma = self.sigma();
        let contact_force = self.fa * self.r1 / (-sigma * (p.t1 + p.phi));
        let arm_torque = contact_force * (-sigma * p.phi);
        let margin = arm_torque - self.tau2(ml);
        let k = -self.fa * self.r1 * self.kappa() / (p.t1 + p.phi);
        let stable = if k.is_finite() && k.abs() > 0.0 {
            Some(k > 0.0)
        } else {
            None
        };
        let mut violations = Vec::new();
        let mut ambiguous = Vec::new();
        let (beyond, near_tip) = self.beyond_tip(&contact);
        if beyond {
            violations.push("beyond_tip");
        }
        if near_tip {
            ambiguous.push("beyond_tip");
        }
        if margin < 0.0 {
            violations.push("leaves_limit");
        }
        if margin.abs() <= 1e-9 * (arm_torque.abs() + self.tau2(ml).abs()) {
            ambiguous.push("leaves_limit");
        }
        if !(contact_force > 0.0) {
            violations.push("tensile_contact");
        }
        Some(OEq {
            state: OState::Limit,
            theta1: t1,
            theta2: ml,
            y,
            contact,
            family,
            contact_force,
            limit_margin: Some(margin),
            hessian: vec![k],
            hessian_err: 1e-9 * k.abs(),
            stable,
            violations,
            ambiguous,
            at_edge,
        })
    }
}

/// The roots in (0, 1) of a function sampled on `n` cells: its sign changes, bisected, and the
/// pairs hidden inside one cell (a local minimum of |f| whose refined minimum changes sign).
/// A sign change whose bisected value is not small against the function's terms is a pole,
/// not a root: near a pole the value is as large as its terms, at a root bisected to the
/// last bit it is far smaller (1e-4 of them even where the root is so steep that one ulp of
/// the parameter changes the value by 1e-7 of its terms). `f` gives the value and the size of the terms it is made of.
pub fn scan_roots(f: impl Fn(f64) -> Option<(f64, f64)>, n: usize) -> Vec<f64> {
    scan_roots_at(f, &(0..=n).map(|i| i as f64 / n as f64).collect::<Vec<_>>())
}

/// `n` uniform cells of (0, 1) plus samples clustered geometrically at both ends, down to
/// 1e-15 from each: a family's residual can have its roots squeezed against an end (an arc
/// so large that the whole curve lies within 1e-9 of the end of its θ1 interval).
pub fn clustered(n: usize) -> Vec<f64> {
    let mut ts: Vec<f64> = (0..=n).map(|i| i as f64 / n as f64).collect();
    for k in 0..=48 {
        let e = 10f64.powf(-3.0 - 0.25 * f64::from(k));
        ts.push(e);
        ts.push(1.0 - e);
    }
    ts.sort_by(f64::total_cmp);
    ts.dedup();
    ts
}

/// [`scan_roots`] on the given increasing samples of (0, 1).
pub fn scan_roots_at(f: impl Fn(f64) -> Option<(f64, f64)>, ts: &[f64]) -> Vec<f64> {
    let n = ts.len() - 1;
    let ts = ts.to_vec();
    let vals: Vec<Option<(f64, f64)>> = ts.iter().map(|&t| f(t)).collect();
    let mut roots = Vec::new();
    let accept_within = |t: f64, tol: f64, roots: &mut Vec<f64>| {
        if let Some((v, s)) = f(t)
            && v.abs() <= tol * s
            && !roots.iter().any(|r: &f64| (r - t).abs() < 1e-13)
        {
            roots.push(t);
        }
    };
    let accept = |t: f64, roots: &mut Vec<f64>| accept_within(t, 1e-4, roots);
    let bisect = |mut a: f64, mut b: f64, fa: f64| -> f64 {
        let mut fa = fa;
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if !(m > a && m < b) {
                break;
            }
            // Signs only, a zero counting as negative: the bracket always holds a change.
            match f(m) {
                Some((fm, _)) if (fm > 0.0) == (fa > 0.0) => {
                    a = m;
                    fa = fm;
                }
                Some(_) => b = m,
                None => break,
            }
        }
        0.5 * (a + b)
    };
    for i in 0..n {
        if let (Some((a, _)), Some((b, _))) = (vals[i], vals[i + 1])
            && (a > 0.0) != (b > 0.0)
        {
            accept(bisect(ts[i], ts[i + 1], a), &mut roots);
        }
    }
    // Hidden pairs: |f| with a local minimum at sample i and no sign change around it.
    for i in 1..n {
        let (Some((a, _)), Some((b, _)), Some((c, _))) = (vals[i - 1], vals[i], vals[i + 1]) else {
            continue;
        };
        if !((a > 0.0) == (b > 0.0)
            && (b > 0.0) == (c > 0.0)
            && b.abs() < a.abs()
            && b.abs() <= c.abs())
        {
            continue;
        }
        // Golden-section search for the minimum of |f| on [t_{i-1}, t_{i+1}].
        let (mut lo, mut hi) = (ts[i - 1], ts[i + 1]);
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let absf = |t: f64| f(t).map_or(f64::INFINITY, |(v, _)| v.abs() * v.signum() * b.signum());
        let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        let (mut f1, mut f2) = (absf(x1), absf(x2));
        for _ in 0..120 {
            if f1.min(f2) <= 0.0 {
                break;
            }
            if f1 < f2 {
                hi = x2;
                x2 = x1;
                f2 = f1;
                x1 = hi - g * (hi - lo);
                f1 = absf(x1);
            } else {
                lo = x1;
                x1 = x2;
                f1 = f2;
                x2 = lo + g * (hi - lo);
                f2 = absf(x2);
            }
        }
        let (xm, fm) = if f1 < f2 { (x1, f1) } else { (x2, f2) };
        if fm <= 0.0 {
            // The sign changes at xm: one root on each side.
            let left = bisect(ts[i - 1], xm, b);
            accept(left, &mut roots);
            if let Some((v, _)) = f(xm) {
                accept(bisect(xm, ts[i + 1], v), &mut roots);
            }
        } else {
            // A touching (double) root or no root: accept the minimum only if it is zero to
            // round-off (a near-miss of 1e-5 of the terms is no root).
            accept_within(xm, 1e-10, &mut roots);
        }
    }
    roots.sort_by(f64::total_cmp);
    roots
}

pub mod check;
pub mod designs;
