//! The gripper's potential energy, V = V_left(θ1L; X, Y) + V_right(θ1R; -X, Y) (the paper's
//! Eq. 1, with each finger's energy Eq. 15), written once and generic over num-dual's number
//! types, so that its gradient and Hessian in the generalized coordinates are exact.
//!
//! Generalized coordinates, in this order: θ1 of the left finger if it is free, θ1 of the right
//! finger if it is free, then the object's X and Y. A finger against its mechanical limit has
//! θ2 = θ2ML and θ1 from the contact condition (one root of [`theta1_at_limit`], the
//! [`FingerMode::Limit`] branch), so it contributes no coordinate: the Hessian is 2×2 (both at
//! the limit) up to 4×4 (both free).

use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use num_dual::{Dual2SVec64, DualNum, hessian};

use super::{Gripper, Side};
use crate::finger::energy::{free_energy, potential};
use crate::finger::equilibrium::State;
use crate::finger::geometry::theta1_at_limit;
use crate::finger::stability::Hessian;

/// How one finger enters the energy.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FingerMode {
    /// θ2 free, eliminated by the contact condition (θ1 is a generalized coordinate).
    Free,
    /// θ2 = θ2ML; θ1 is root `branch` (0 or 1) of [`theta1_at_limit`] at the object's position.
    Limit {
        /// Which root of the contact condition.
        branch: usize,
    },
}

impl FingerMode {
    /// The finger's state.
    pub fn state(self) -> State {
        match self {
            FingerMode::Free => State::Free,
            FingerMode::Limit { .. } => State::Limit,
        }
    }
}

/// The modes of both fingers: which coordinates exist and how V is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Modes {
    /// The left finger.
    pub left: FingerMode,
    /// The right finger.
    pub right: FingerMode,
}

impl Modes {
    /// One finger's mode.
    pub fn of(&self, side: Side) -> FingerMode {
        match side {
            Side::Left => self.left,
            Side::Right => self.right,
        }
    }

    /// The number of generalized coordinates, 2 to 4.
    pub fn dimension(&self) -> usize {
        2 + [self.left, self.right]
            .iter()
            .filter(|m| **m == FingerMode::Free)
            .count()
    }

    /// The names of the generalized coordinates, in order (`theta1_left`, `theta1_right`, `x`,
    /// `y`).
    pub fn coordinate_names(&self) -> Vec<&'static str> {
        let mut v = Vec::with_capacity(4);
        if self.left == FingerMode::Free {
            v.push("theta1_left");
        }
        if self.right == FingerMode::Free {
            v.push("theta1_right");
        }
        v.extend(["x", "y"]);
        v
    }
}

/// One finger's energy (N·mm) with the object at (x, y) in the finger's own frame: Eq. 15 with
/// θ2 from the contact condition (free) or θ1 from it (against the limit). `theta1` is used only
/// by a free finger. `None` where the object cannot touch the phalanx.
pub fn finger_energy<D: DualNum<Primitive = f64>>(
    f: &crate::Design,
    mode: FingerMode,
    theta1: Option<D>,
    x: D,
    y: D,
) -> Option<D> {
    match mode {
        FingerMode::Free => free_energy(f, theta1?, x, y),
        FingerMode::Limit { branch } => {
            let ml = f.limit()?;
            let roots = theta1_at_limit(f, ml, x, y);
            let t1 = roots.into_iter().nth(branch)??;
            Some(potential(f, t1, D::from(ml)))
        }
    }
}

/// The gripper's energy V (N·mm), Eq. 1 generalized: the left finger with the object at (X, Y),
/// the right finger with it at (-X, Y) in its mirrored frame.
pub fn gripper_energy<D: DualNum<Primitive = f64>>(
    g: &Gripper,
    modes: &Modes,
    theta1_left: Option<D>,
    theta1_right: Option<D>,
    x: D,
    y: D,
) -> Option<D> {
    pair_energy(g.left(), g.right(), modes, theta1_left, theta1_right, x, y)
}

/// [`gripper_energy`] for a left and a right design given separately (they must hold the same
/// object; [`Gripper::try_new`] checks that).
pub fn pair_energy<D: DualNum<Primitive = f64>>(
    left: &crate::Design,
    right: &crate::Design,
    modes: &Modes,
    theta1_left: Option<D>,
    theta1_right: Option<D>,
    x: D,
    y: D,
) -> Option<D> {
    let vl = finger_energy(left, modes.left, theta1_left, x.clone(), y.clone())?;
    let vr = finger_energy(right, modes.right, theta1_right, -x, y)?;
    Some(vl + vr)
}

/// Value, gradient and Hessian of V in the generalized coordinates of [`Modes`].
#[derive(Debug, Clone, PartialEq)]
pub struct GripperDerivatives {
    /// V (N·mm).
    pub value: f64,
    /// ∂V/∂q: N·mm/rad for a θ1, N for X and Y.
    pub gradient: DVector<f64>,
    /// ∂²V/∂q² (symmetric): N·mm/rad², N/rad, N/mm.
    pub hessian: DMatrix<f64>,
}

fn split<D: Clone, const N: usize>(modes: &Modes, v: &SVector<D, N>) -> [Option<D>; 2] {
    let mut i = 0;
    let mut next = |m: FingerMode| {
        (m == FingerMode::Free).then(|| {
            i += 1;
            v[i - 1].clone()
        })
    };
    let l = next(modes.left);
    let r = next(modes.right);
    [l, r]
}

fn derivatives_n<const N: usize>(
    left: &crate::Design,
    right: &crate::Design,
    modes: &Modes,
    q: &[f64],
) -> Option<(f64, SVector<f64, N>, SMatrix<f64, N, N>)> {
    let q = SVector::<f64, N>::from_column_slice(q);
    hessian(
        |v: SVector<Dual2SVec64<N>, N>| {
            let [tl, tr] = split(modes, &v);
            pair_energy(left, right, modes, tl, tr, v[N - 2], v[N - 1])
        },
        &q,
    )
}

/// Exact value, gradient and Hessian of V at the generalized coordinates `q` (length
/// [`Modes::dimension`]: θ1's of the free fingers, then X, Y), by automatic differentiation of
/// the whole of V at once. `None` where a finger cannot touch the object, or when `q` has the
/// wrong length. [`gripper_derivatives`] gives the same numbers faster.
pub fn gripper_derivatives_joint(
    g: &Gripper,
    modes: &Modes,
    q: &[f64],
) -> Option<GripperDerivatives> {
    if q.len() != modes.dimension() {
        return None;
    }
    macro_rules! dyn_out {
        ($n:literal) => {{
            let (value, grad, hess) = derivatives_n::<$n>(g.left(), g.right(), modes, q)?;
            Some(GripperDerivatives {
                value,
                gradient: DVector::from_column_slice(grad.as_slice()),
                hessian: DMatrix::from_column_slice($n, $n, hess.as_slice()),
            })
        }};
    }
    match q.len() {
        2 => dyn_out!(2),
        3 => dyn_out!(3),
        4 => dyn_out!(4),
        _ => None,
    }
}

/// One finger's energy, gradient and Hessian in its own coordinates, (θ1, x, y) when free and
/// (x, y) against the limit (the 3×3 block is then used only in its lower-right 2×2), exact.
fn finger_derivatives(
    f: &crate::Design,
    mode: FingerMode,
    theta1: Option<f64>,
    x: f64,
    y: f64,
) -> Option<(f64, SVector<f64, 3>, SMatrix<f64, 3, 3>)> {
    match mode {
        FingerMode::Free => {
            let q = SVector::from([theta1?, x, y]);
            hessian(
                |v: SVector<Dual2SVec64<3>, 3>| free_energy(f, v[0], v[1], v[2]),
                &q,
            )
        }
        FingerMode::Limit { .. } => {
            let q = SVector::from([x, y]);
            let (v, g2, h2) = hessian(
                |v: SVector<Dual2SVec64<2>, 2>| finger_energy(f, mode, None, v[0], v[1]),
                &q,
            )?;
            let mut g = SVector::<f64, 3>::zeros();
            let mut h = SMatrix::<f64, 3, 3>::zeros();
            for i in 0..2 {
                g[i + 1] = g2[i];
                for j in 0..2 {
                    h[(i + 1, j + 1)] = h2[(i, j)];
                }
            }
            Some((v, g, h))
        }
    }
}

/// Exact value, gradient and Hessian of V at the generalized coordinates `q` (length
/// [`Modes::dimension`]: θ1's of the free fingers, then X, Y). Each finger's energy is
/// differentiated in its own coordinates (θ1, x, y) by automatic differentiation and the blocks
/// are added with the right finger's x = -X; the tests check this against
/// [`gripper_derivatives_joint`]. `None` where a finger cannot touch the object, or when `q` has
/// the wrong length.
pub fn gripper_derivatives(g: &Gripper, modes: &Modes, q: &[f64]) -> Option<GripperDerivatives> {
    let n = modes.dimension();
    if q.len() != n {
        return None;
    }
    let (x, y) = (q[n - 2], q[n - 1]);
    let mut value = 0.0;
    let mut gradient = DVector::zeros(n);
    let mut hessian = DMatrix::zeros(n, n);
    let mut next = 0;
    for side in Side::BOTH {
        let mode = modes.of(side);
        let theta1 = (mode == FingerMode::Free).then(|| {
            next += 1;
            q[next - 1]
        });
        let (v, gf, hf) = finger_derivatives(g.finger(side), mode, theta1, side.sign() * x, y)?;
        // The finger's own coordinates (θ1, x, y) as (global index, sign of the chain rule).
        let map = [
            theta1.map(|_| (next - 1, 1.0)),
            Some((n - 2, side.sign())),
            Some((n - 1, 1.0)),
        ];
        value += v;
        for (i, mi) in map.iter().enumerate() {
            let Some((gi, si)) = *mi else { continue };
            gradient[gi] += si * gf[i];
            for (j, mj) in map.iter().enumerate() {
                let Some((gj, sj)) = *mj else { continue };
                hessian[(gi, gj)] += si * sj * hf[(i, j)];
            }
        }
    }
    Some(GripperDerivatives {
        value,
        gradient,
        hessian,
    })
}

/// The Hessian of V at `q`, analysed (eigenvalues, scale-free definiteness, and the object's
/// stiffness along Y with the fingers and X relaxed; see [`Hessian::from_matrix`]).
pub fn gripper_hessian(
    g: &Gripper,
    modes: &Modes,
    q: &[f64],
) -> Option<(GripperDerivatives, Hessian)> {
    let d = gripper_derivatives(g, modes, q)?;
    let h = match q.len() {
        2 => Hessian::from_matrix(SMatrix::<f64, 2, 2>::from_column_slice(
            d.hessian.as_slice(),
        )),
        3 => Hessian::from_matrix(SMatrix::<f64, 3, 3>::from_column_slice(
            d.hessian.as_slice(),
        )),
        _ => Hessian::from_matrix(SMatrix::<f64, 4, 4>::from_column_slice(
            d.hessian.as_slice(),
        )),
    };
    Some((d, h))
}

/// The gradient and 4×4 Hessian of V for two free fingers, `left` and `right`, at
/// q = (θ1L, θ1R, X, Y), without allocation: the fast path of the Section II.A sweep. Same
/// numbers as [`gripper_derivatives`] (each finger differentiated in its own coordinates).
pub fn free_free_hessian(
    left: &crate::Design,
    right: &crate::Design,
    q: [f64; 4],
) -> Option<(SVector<f64, 4>, SMatrix<f64, 4, 4>)> {
    let mut grad = SVector::<f64, 4>::zeros();
    let mut hess = SMatrix::<f64, 4, 4>::zeros();
    for (k, (f, sign)) in [(left, 1.0), (right, -1.0)].into_iter().enumerate() {
        let (_, gf, hf) = finger_derivatives(f, FingerMode::Free, Some(q[k]), sign * q[2], q[3])?;
        let map = [(k, 1.0), (2, sign), (3, 1.0)];
        for (i, &(gi, si)) in map.iter().enumerate() {
            grad[gi] += si * gf[i];
            for (j, &(gj, sj)) in map.iter().enumerate() {
                hess[(gi, gj)] += si * sj * hf[(i, j)];
            }
        }
    }
    Some((grad, hess))
}

/// The 4×4 Hessian of V in (θ1L, θ1R, X, Y) for two identical free fingers at the symmetric
/// configuration θ1L = θ1R = `theta1`, X = 0, Y = `y`, from one finger's exact 3×3 Hessian: the
/// right finger sees the object at (-X, Y) = (0, Y) as well, so its block is the left's with the
/// sign of x flipped. The same matrix as [`free_free_hessian`] with both fingers evaluated.
pub fn symmetric_free_hessian(
    f: &crate::Design,
    theta1: f64,
    y: f64,
) -> Option<nalgebra::Matrix4<f64>> {
    let (_, _, hf) = finger_derivatives(f, FingerMode::Free, Some(theta1), 0.0, y)?;
    let mut h = nalgebra::Matrix4::zeros();
    for (k, sign) in [(0, 1.0), (1, -1.0)] {
        let map = [(k, 1.0), (2, sign), (3, 1.0)];
        for (i, &(gi, si)) in map.iter().enumerate() {
            for (j, &(gj, sj)) in map.iter().enumerate() {
                h[(gi, gj)] += si * sj * hf[(i, j)];
            }
        }
    }
    Some(h)
}

/// The number of negative, zero and positive eigenvalues (the inertia) of a Hessian whose last
/// two coordinates are the object's X and Y (mm) and whose others are angles (rad).
///
/// The coordinates' units differ, so "zero" needs a common scale: lengths are measured in units
/// of `length` (mm; e.g. the finger's length), which makes every entry of the congruent matrix
/// H' = S H S, S = diag(1, .., 1, length, length), an energy (N·mm). Its eigenvalues have the
/// signs of H's (Sylvester's law of inertia), and one within
/// [`crate::finger::stability::NEUTRAL_TOLERANCE`] · ‖H'‖ (Frobenius norm) of zero counts as zero.
/// (Scaling by the diagonal, as [`Hessian::from_matrix`] does, fails when a diagonal entry
/// vanishes: the straight phalanges of Section II.A have ∂²V/∂Y² = 0 exactly.)
pub fn inertia(h: &DMatrix<f64>, length: f64) -> (usize, usize, usize) {
    let n = h.nrows();
    let s = |i: usize| if i + 2 >= n { length } else { 1.0 };
    let scaled = DMatrix::from_fn(n, n, |i, j| h[(i, j)] * s(i) * s(j));
    let tol = crate::finger::stability::NEUTRAL_TOLERANCE * scaled.norm();
    let (mut neg, mut zero, mut pos) = (0, 0, 0);
    for &l in scaled.symmetric_eigenvalues().iter() {
        if l < -tol || l.is_nan() {
            neg += 1;
        } else if l > tol {
            pos += 1;
        } else {
            zero += 1;
        }
    }
    (neg, zero, pos)
}

/// [`inertia`] of a 4×4 Hessian in (θ1L, θ1R, X, Y), without allocation (nalgebra's
/// fixed-size symmetric eigen-solver): the sweep's fast path.
pub fn inertia4(h: &nalgebra::Matrix4<f64>, length: f64) -> (usize, usize, usize) {
    let s = [1.0, 1.0, length, length];
    let scaled = nalgebra::Matrix4::from_fn(|i, j| h[(i, j)] * s[i] * s[j]);
    let tol = crate::finger::stability::NEUTRAL_TOLERANCE * scaled.norm();
    if !tol.is_finite() {
        return (4, 0, 0);
    }
    let eig = scaled.symmetric_eigenvalues();
    let below = eig.iter().filter(|l| **l < -tol).count();
    let up_to = eig.iter().filter(|l| **l <= tol).count();
    (below, up_to - below, 4 - up_to)
}
