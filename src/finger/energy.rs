//! The potential energy of finger and object, written once and generic over num-dual's number
//! types: gradients and Hessians come from automatic differentiation, not finite differences.

use nalgebra::{Matrix2, SVector, Vector2};
use num_dual::{hessian, second_derivative};

use crate::finger::design::{Design, Over, View};
use crate::finger::geometry::{theta1_at_limit, theta2_from_contact};

/// Eq. 15 (Eq. 7 when K = 0): V = Fa (r1 θ1 + r2 θ2) + ½ K (θ2 - θ20)², in N·mm. Closing the
/// finger (decreasing θ1, θ2) lowers V: the cable's work.
pub fn potential<F: View, D: Over<F::N>>(f: &F, theta1: D, theta2: D) -> D {
    let spring = theta2.clone() - f.theta2_0();
    theta1 * (f.fa() * f.r1())
        + theta2 * (f.fa() * f.r2())
        + spring.clone() * spring * (f.k() * 0.5)
}

/// The free-state energy V(θ1, Y) (N·mm) with the object at (x, y) and θ2 eliminated by the
/// contact condition; `None` where the object cannot touch the phalanx.
pub fn free_energy<F: View, D: Over<F::N>>(f: &F, theta1: D, x: D, y: D) -> Option<D> {
    let theta2 = theta2_from_contact(f, theta1.clone(), x, y)?;
    Some(potential(f, theta1, theta2))
}

/// The energy against the limit V(Y) (N·mm): θ2 = θ2ML and θ1 from the contact condition on the
/// root `branch` (0 or 1) of [`theta1_at_limit`].
pub fn limit_energy<F: View, D: Over<F::N>>(
    f: &F,
    theta2_ml: F::N,
    branch: usize,
    x: D,
    y: D,
) -> Option<D> {
    let [a, b] = theta1_at_limit(f, theta2_ml, x, y);
    let theta1 = if branch == 0 { a } else { b }?;
    Some(potential(f, theta1, D::from(theta2_ml)))
}

/// Value, gradient and Hessian of a function of two variables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Derivatives2 {
    /// The value.
    pub value: f64,
    /// The gradient.
    pub gradient: Vector2<f64>,
    /// The (symmetric) Hessian.
    pub hessian: Matrix2<f64>,
}

/// Exact value, gradient and Hessian of the free-state energy in the generalized coordinates
/// (θ1, Y) at object abscissa x (Eq. 8). Units: N·mm, (N·mm/rad, N), and
/// ((N·mm/rad², N/rad), (N/rad, N/mm)).
pub fn free_derivatives(f: &Design, theta1: f64, x: f64, y: f64) -> Option<Derivatives2> {
    let q = SVector::from([theta1, y]);
    let (value, gradient, hessian) =
        hessian(|v: SVector<_, 2>| free_energy(f, v[0], x.into(), v[1]), &q)?;
    Some(Derivatives2 {
        value,
        gradient,
        hessian,
    })
}

/// Exact V, dV/dY (N) and d²V/dY² (N/mm) against the limit, on root `branch` of the contact
/// condition (Section II.B.2).
pub fn limit_derivatives(
    f: &Design,
    theta2_ml: f64,
    branch: usize,
    x: f64,
    y: f64,
) -> Option<(f64, f64, f64)> {
    second_derivative(|y| limit_energy(f, theta2_ml, branch, x.into(), y), y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn potential_is_eq15() {
        let f = Design::default().with(
            crate::finger::design::Param::K,
            crate::finger::design::Value::Number(70.0),
        );
        let f = f
            .unwrap()
            .with(
                crate::finger::design::Param::Theta20,
                crate::finger::design::Value::Number(0.4),
            )
            .unwrap();
        let v: f64 = potential(&f, 1.2, 0.3);
        let expected = 12.8 * (15.5 * 1.2 + 4.7 * 0.3) + 0.5 * 70.0 * (0.3_f64 - 0.4).powi(2);
        assert_relative_eq!(v, expected, max_relative = 1e-15);
    }

    #[test]
    fn free_hessian_matches_finite_differences() {
        let f = Design::default();
        let (t1, y) = (1.25, 118.0);
        let d = free_derivatives(&f, t1, 0.0, y).unwrap();
        let v = |a: f64, b: f64| free_energy(&f, a, 0.0, b).unwrap();
        let h = 1e-4;
        let g0 = (v(t1 + h, y) - v(t1 - h, y)) / (2.0 * h);
        let g1 = (v(t1, y + h) - v(t1, y - h)) / (2.0 * h);
        assert_relative_eq!(d.gradient[0], g0, max_relative = 1e-6);
        assert_relative_eq!(d.gradient[1], g1, max_relative = 1e-6);
        let h = 1e-3;
        let h00 = (v(t1 + h, y) - 2.0 * v(t1, y) + v(t1 - h, y)) / (h * h);
        let h11 = (v(t1, y + h) - 2.0 * v(t1, y) + v(t1, y - h)) / (h * h);
        let h01 = (v(t1 + h, y + h) - v(t1 + h, y - h) - v(t1 - h, y + h) + v(t1 - h, y - h))
            / (4.0 * h * h);
        assert_relative_eq!(d.hessian[(0, 0)], h00, max_relative = 1e-4);
        assert_relative_eq!(d.hessian[(1, 1)], h11, max_relative = 1e-4);
        assert_relative_eq!(d.hessian[(0, 1)], h01, max_relative = 1e-4);
        assert_relative_eq!(d.hessian[(0, 1)], d.hessian[(1, 0)], max_relative = 1e-14);
    }
}
