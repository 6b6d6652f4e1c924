//! Geometry and energy of the general finger (GENERAL.md, "Frame" and "Energy"), written once and
//! generic over num-dual's number types so that every derivative is exact.
//!
//! A point fixed to phalanx i is given in its frame as p = (p.x, p.y): the world point is
//! Ji + Rot(φi) p, so ui = Rot(φi)(1, 0) and the inner normal ni = Rot(φi)(0, -1). The straight
//! profile is p = (s, -di); the arc's centre is (0, -(Ri + di)) and its point at angle Ψ is
//! (Ri sin Ψ, -(Ri + di) + Ri cos Ψ) (Eq. 6).

use std::f64::consts::PI;

use num_dual::DualNum;

use crate::general::design::{Actuation, FourBar, GeneralDesign, Phalanx, Profile, TorqueTable};

/// A 2-D point or vector.
pub type P2<D> = [D; 2];

/// atan2 with exact derivatives (at x = 0 too) and f64's value: [`crate::numerics::angle::atan2`].
pub use crate::numerics::angle::atan2;

/// Rot(φ) p for a dual angle and a constant p.
pub fn rot<D: DualNum<Primitive = f64>>(phi: &D, p: [f64; 2]) -> P2<D> {
    let (s, c) = phi.sin_cos();
    [c.clone() * p[0] - s.clone() * p[1], s * p[0] + c * p[1]]
}

/// The joints J1..J(M+1) (mm) and absolute angles φ1..φM (rad) of the chain at joint angles θ.
pub fn chain<D: DualNum<Primitive = f64>>(f: &GeneralDesign, theta: &[D]) -> (Vec<P2<D>>, Vec<D>) {
    let mut joints = Vec::with_capacity(theta.len() + 1);
    let mut phis = Vec::with_capacity(theta.len());
    let mut j = [D::from(-f.l0), D::from(0.0)];
    let mut phi = D::from(0.0);
    joints.push(j.clone());
    for (t, p) in theta.iter().zip(&f.phalanges) {
        phi += t.clone();
        let d = rot(&phi, [p.length, 0.0]);
        j = [j[0].clone() + d[0].clone(), j[1].clone() + d[1].clone()];
        joints.push(j.clone());
        phis.push(phi.clone());
    }
    (joints, phis)
}

/// A contact candidate (GENERAL.md, "Equilibria").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Candidate {
    /// The palm, the line y = 0.
    Palm,
    /// The profile of phalanx i (0-based index).
    Profile(usize),
    /// The end corner of phalanx i (0-based index).
    Corner(usize),
}

impl Candidate {
    /// The phalanx number in the JSON convention: 1-based, 0 for the palm.
    pub fn phalanx_number(self) -> usize {
        match self {
            Candidate::Palm => 0,
            Candidate::Profile(i) | Candidate::Corner(i) => i + 1,
        }
    }

    /// The JSON `at` name.
    pub fn at(self) -> &'static str {
        match self {
            Candidate::Palm => "palm",
            Candidate::Profile(_) => "profile",
            Candidate::Corner(_) => "corner",
        }
    }
}

/// The gap (mm) between the object at O = (0, y) and one candidate: [`gap_at`] with X = 0, the
/// symmetric case of two mirrored fingers.
pub fn gap<D: DualNum<Primitive = f64>>(
    f: &GeneralDesign,
    c: Candidate,
    joints: &[P2<D>],
    phis: &[D],
    y: &D,
) -> D {
    gap_at(f, c, joints, phis, &D::from(0.0), y)
}

/// The gap (mm) between the object at O = (x, y) (in the finger's own frame) and one
/// candidate: positive when apart, zero at contact, and of unit gradient in O so that its KKT
/// multiplier is the contact force (N). For a profile this is the gap to the whole line
/// (straight) or circle (arc) that carries it; where along the profile the contact lies is
/// checked separately. X = 0 gives [`gap`]'s values bit for bit (0 - a = -a, a - 0 = a).
pub fn gap_at<D: DualNum<Primitive = f64>>(
    f: &GeneralDesign,
    c: Candidate,
    joints: &[P2<D>],
    phis: &[D],
    x: &D,
    y: &D,
) -> D {
    match c {
        Candidate::Palm => y.clone() - f.robj,
        Candidate::Corner(i) => {
            let e = corner_point(&f.phalanges[i], &joints[i], &phis[i]);
            ((e[0].clone() - x.clone()).powi(2) + (e[1].clone() - y.clone()).powi(2)).sqrt()
                - f.robj
        }
        Candidate::Profile(i) => {
            let p = &f.phalanges[i];
            match p.profile {
                Profile::Straight => {
                    let n = rot(&phis[i], [0.0, -1.0]);
                    let ox = x.clone() - joints[i][0].clone();
                    let oy = y.clone() - joints[i][1].clone();
                    ox * n[0].clone() + oy * n[1].clone() - (p.thickness + f.robj)
                }
                Profile::Arc { radius } => {
                    let c = rot(&phis[i], [0.0, -(radius + p.thickness)]);
                    let cx = joints[i][0].clone() + c[0].clone() - x.clone();
                    let cy = joints[i][1].clone() + c[1].clone() - y.clone();
                    -(cx.clone() * cx + cy.clone() * cy).sqrt() + (radius - f.robj)
                }
            }
        }
    }
}

/// The end corner of a phalanx whose joint is `j` and direction `phi` (mm).
pub fn corner_point<D: DualNum<Primitive = f64>>(p: &Phalanx, j: &P2<D>, phi: &D) -> P2<D> {
    let (a, b) = p.corner();
    let d = rot(phi, [a, -b]);
    [j[0].clone() + d[0].clone(), j[1].clone() + d[1].clone()]
}

/// Where the object at (0, y) touches phalanx i's profile (or its supporting line or circle):
/// the distance from the joint along the phalanx (mm), R sin Ψ for an arc, and Ψ itself (rad;
/// `None` for a straight profile).
pub fn profile_position(
    f: &GeneralDesign,
    i: usize,
    joint: P2<f64>,
    phi: f64,
    y: f64,
) -> (f64, Option<f64>) {
    profile_position_at(f, i, joint, phi, [0.0, y])
}

/// [`profile_position`] with the object at O = (x, y) in the finger's own frame.
pub fn profile_position_at(
    f: &GeneralDesign,
    i: usize,
    joint: P2<f64>,
    phi: f64,
    o: P2<f64>,
) -> (f64, Option<f64>) {
    let p = &f.phalanges[i];
    let o = local(joint, phi, o);
    match p.profile {
        Profile::Straight => (o[0], None),
        Profile::Arc { radius } => {
            let t = radius + p.thickness + o[1];
            let psi = o[0].atan2(t);
            (radius * psi.sin(), Some(psi))
        }
    }
}

/// A world point q in the frame of a phalanx with joint j and direction φ.
pub fn local(j: P2<f64>, phi: f64, q: P2<f64>) -> P2<f64> {
    let (s, c) = phi.sin_cos();
    let (dx, dy) = (q[0] - j[0], q[1] - j[1]);
    [c * dx + s * dy, -s * dx + c * dy]
}

/// The distance (mm) from O = (0, y) to phalanx i's finite profile (the segment or arc between
/// the joint end and the corner), for the no-penetration check.
pub fn profile_distance(f: &GeneralDesign, i: usize, joint: P2<f64>, phi: f64, y: f64) -> f64 {
    profile_distance_at(f, i, joint, phi, [0.0, y])
}

/// [`profile_distance`] with the object at O = (x, y) in the finger's own frame.
pub fn profile_distance_at(
    f: &GeneralDesign,
    i: usize,
    joint: P2<f64>,
    phi: f64,
    o: P2<f64>,
) -> f64 {
    let p = &f.phalanges[i];
    let o = local(joint, phi, o);
    match (p.profile, p.end_angle()) {
        (Profile::Arc { radius }, Some(end)) => {
            let (cx, cy) = (0.0, -(radius + p.thickness));
            let (dx, dy) = (o[0] - cx, o[1] - cy);
            let psi = dx.atan2(dy);
            if (0.0..=end).contains(&psi) {
                (dx.hypot(dy) - radius).abs()
            } else {
                let start = [0.0, -p.thickness];
                let (a, b) = p.corner();
                let stop = [a, -b];
                (o[0] - start[0])
                    .hypot(o[1] - start[1])
                    .min((o[0] - stop[0]).hypot(o[1] - stop[1]))
            }
        }
        _ => {
            let s = o[0].clamp(0.0, p.length);
            (o[0] - s).hypot(o[1] + p.thickness)
        }
    }
}

// ---- energy --------------------------------------------------------------------------------

/// |P - J1| (mm) for the four-bar at distal angle θ2: it depends on θ2 alone, since
/// P - J1 = Rot(θ1) q with q = (L1, 0) + c (cos(θ2 + ψ), sin(θ2 + ψ)).
pub fn coupler_span(l1: f64, f: &FourBar, theta2: f64) -> f64 {
    let g = theta2 + f.psi;
    (l1 + f.c * g.cos()).hypot(f.c * g.sin())
}

/// How far the four-bar at distal angle θ2 is from coming apart (mm⁴): (2 a |q|)² - (|q|² + a² - b²)²
/// with q as in [`coupler_span`]; the linkage assembles where it is >= 0 (|cos(θa - θ1 - β)| <= 1
/// in [`input_offset`]). Smooth in θ2, so the complete root search finds where it assembles.
pub fn assembly_margin<D: DualNum<Primitive = f64>>(l1: f64, f: &FourBar, theta2: &D) -> D {
    let g = theta2.clone() + f.psi;
    let (s, c) = g.sin_cos();
    let qx = c * f.c + l1;
    let qy = s * f.c;
    let q2 = qx.clone() * qx + qy.clone() * qy;
    let e = q2.clone() + (f.a * f.a - f.b * f.b);
    q2 * (4.0 * f.a * f.a) - e.clone() * e
}

/// θa - θ1 (rad) for the four-bar at distal angle θ2: the loop closure |A - P| = b on the
/// chosen branch. With q as in [`coupler_span`] and β = arg q, A - J1 = a e(θa) gives
/// cos(θa - θ1 - β) = (a² + |q|² - b²) / (2 a |q|); branch +1 takes the positive angle, which
/// makes (P - J1) × (A - J1) = a |q| sin(θa - θ1 - β) > 0. `None` where it does not assemble.
pub fn input_offset<D: DualNum<Primitive = f64>>(l1: f64, f: &FourBar, theta2: &D) -> Option<D> {
    let g = theta2.clone() + f.psi;
    let (s, c) = g.sin_cos();
    let qx = c.clone() * f.c + l1;
    let qy = s.clone() * f.c;
    let q2 = qx.clone() * qx.clone() + qy.clone() * qy;
    let q = q2.clone().sqrt();
    // arg q, continuous in θ2: measured from the longer of the two vectors it sums.
    let beta = if f.c > l1 {
        g + atan2(-s * l1, c * l1 + f.c)
    } else {
        atan2(s * f.c, c * f.c + l1)
    };
    let cos_arg = (q2 + (f.a * f.a - f.b * f.b)) / (q * (2.0 * f.a));
    if !(cos_arg.re().abs() <= 1.0) {
        return None;
    }
    Some(beta + cos_arg.acos() * f.branch)
}

/// ∫ from θ0 to θ of the table's T (N·mm): exact for the piecewise-linear T held constant
/// beyond the ends (Eq. 18).
pub fn table_integral<D: DualNum<Primitive = f64>>(t: &TorqueTable, theta0: f64, theta: &D) -> D {
    antiderivative(t, theta) - antiderivative(t, &D::from(theta0))
}

/// An antiderivative G of T with G(θ of the first point) = 0.
fn antiderivative<D: DualNum<Primitive = f64>>(t: &TorqueTable, theta: &D) -> D {
    let pts = &t.points;
    let x = theta.re();
    let (t0, v0) = pts[0];
    if x <= t0 || pts.len() == 1 {
        return (theta.clone() - t0) * v0;
    }
    let mut acc = 0.0;
    for w in pts.windows(2) {
        let ((a, ta), (b, tb)) = (w[0], w[1]);
        let slope = (tb - ta) / (b - a);
        if x <= b {
            let d = theta.clone() - a;
            return d.clone() * ta + d.clone() * d * (0.5 * slope) + acc;
        }
        acc += 0.5 * (ta + tb) * (b - a);
    }
    let (tn, vn) = pts[pts.len() - 1];
    (theta.clone() - tn) * vn + acc
}

/// The table's T at θ (N·mm) and its one-sided slopes dT/dθ from the left and from the right
/// (N·mm/rad): they differ at a point of the table, where V is only C¹.
pub fn table_torque(t: &TorqueTable, theta: f64) -> (f64, f64, f64) {
    let pts = &t.points;
    let n = pts.len();
    let slope = |k: usize| (pts[k + 1].1 - pts[k].1) / (pts[k + 1].0 - pts[k].0);
    let seg_slope = |x: f64, left: bool| -> f64 {
        if n == 1 {
            return 0.0;
        }
        for k in 0..n - 1 {
            let (a, b) = (pts[k].0, pts[k + 1].0);
            let inside = if left {
                x > a && x <= b
            } else {
                x >= a && x < b
            };
            if inside {
                return slope(k);
            }
        }
        0.0
    };
    let value = if theta <= pts[0].0 {
        pts[0].1
    } else if theta >= pts[n - 1].0 {
        pts[n - 1].1
    } else {
        let k = (0..n - 1).find(|&k| theta <= pts[k + 1].0).unwrap_or(0);
        pts[k].1 + slope(k) * (theta - pts[k].0)
    };
    (value, seg_slope(theta, true), seg_slope(theta, false))
}

/// Joint i's share of V (N·mm): V = Σi vi(θi) is separable for every actuation of GENERAL.md.
/// vi = Fa ri θi (tendon), Ta θ1 and Ta (θa - θ1)(θ2) (four-bar: θa - θ1 depends on θ2 alone, see
/// [`input_offset`]), ∫ from θi0 to θi of Ti (torque tables); plus the spring ½ Ki (θi - θi0)²
/// (Eqs. 15, 18). `None` where the linkage does not assemble.
pub fn joint_energy<D: DualNum<Primitive = f64>>(
    f: &GeneralDesign,
    i: usize,
    theta: &D,
) -> Option<D> {
    let p = &f.phalanges[i];
    let actuation = match &f.actuation {
        Actuation::Tendon { force, pulleys } => theta.clone() * (force * pulleys[i]),
        Actuation::FourBar(fb) if i == 0 => theta.clone() * fb.torque,
        Actuation::FourBar(fb) => input_offset(f.phalanges[0].length, fb, theta)? * fb.torque,
        Actuation::Tables(tables) => table_integral(&tables[i], p.rest, theta),
    };
    let d = theta.clone() - p.rest;
    Some(actuation + d.clone() * d * (0.5 * p.stiffness))
}

/// The potential energy V(θ) = Va(θ) + Σ ½ Ki (θi - θi0)² (Eqs. 15, 18), in N·mm: the sum of
/// [`joint_energy`] over the joints.
pub fn energy<D: DualNum<Primitive = f64>>(f: &GeneralDesign, theta: &[D]) -> Option<D> {
    let mut v = D::from(0.0);
    for (i, t) in theta.iter().enumerate() {
        v += joint_energy(f, i, t)?;
    }
    Some(v)
}

/// The search domain of joint i's angle (rad): θ1 in (0, π) keeps the proximal phalanx above the
/// palm, the others in (-π, π); intersected with the joint's bounds.
pub fn joint_domain(f: &GeneralDesign, i: usize) -> (f64, f64) {
    let (lo, hi) = if i == 0 { (0.0, PI) } else { (-PI, PI) };
    let p = &f.phalanges[i];
    (
        p.min.map_or(lo, |m| m.max(lo)),
        p.max.map_or(hi, |m| m.min(hi)),
    )
}

/// The gap of candidate `c` (mm, [`gap_at`]) with its gradient and Hessian in z = (θ1..θM, X, Y),
/// the object at O = (X, Y) in the finger's own frame: exact (num-dual), with fixed-size dual
/// numbers for the usual sizes.
pub fn gap_jet(
    f: &GeneralDesign,
    c: Candidate,
    theta: &[f64],
    x: f64,
    y: f64,
) -> Option<(f64, nalgebra::DVector<f64>, nalgebra::DMatrix<f64>)> {
    use nalgebra::{DMatrix, DVector, SVector};
    use num_dual::{Dual2DVec64, Dual2SVec64, hessian};
    fn eval<D: DualNum<Primitive = f64>>(f: &GeneralDesign, c: Candidate, s: &[D]) -> D {
        let m = s.len() - 2;
        let (jj, ph) = chain(f, &s[..m]);
        gap_at(f, c, &jj, &ph, &s[m], &s[m + 1])
    }
    fn fixed<const N: usize>(
        f: &GeneralDesign,
        c: Candidate,
        z: &[f64],
    ) -> Option<(f64, DVector<f64>, DMatrix<f64>)> {
        let q = SVector::<f64, N>::from_column_slice(z);
        let (v, g, h) = hessian(
            |q: SVector<Dual2SVec64<N>, N>| Some(eval(f, c, q.as_slice())),
            &q,
        )?;
        Some((
            v,
            DVector::from_column_slice(g.as_slice()),
            DMatrix::from_column_slice(N, N, h.as_slice()),
        ))
    }
    let mut z = theta.to_vec();
    z.push(x);
    z.push(y);
    match z.len() {
        4 => fixed::<4>(f, c, &z),
        5 => fixed::<5>(f, c, &z),
        6 => fixed::<6>(f, c, &z),
        7 => fixed::<7>(f, c, &z),
        _ => hessian(
            |q: DVector<Dual2DVec64>| Some(eval(f, c, q.as_slice())),
            &DVector::from_column_slice(&z),
        ),
    }
}
