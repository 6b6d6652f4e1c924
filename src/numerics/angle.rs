//! Angles with exact derivatives.

use num_dual::DualNum;

/// atan2(y, x) (rad, in (-π, π]) with exact derivatives everywhere but the origin (num-dual's
/// `atan2` divides by x, so its derivatives are NaN where x = 0): the derivatives of atan(y/x) or
/// -atan(x/y), whichever is bounded (the two differ from atan2 by a constant), and the value of
/// the plain f64 `atan2`, to the bit.
pub fn atan2<D: DualNum<Primitive = f64>>(y: D, x: D) -> D {
    let value = y.re().atan2(x.re());
    if D::NDERIV == 0 {
        // A plain number: nothing to differentiate (and no atan to spend on it).
        return D::from(value);
    }
    let base = if x.re().abs() >= y.re().abs() {
        (y / x).atan()
    } else {
        -(x / y).atan()
    };
    // (base - base.re) has a zero value and base's derivatives; adding the value keeps it exact.
    let re = base.re();
    base - re + value
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual64;

    /// The value is f64's atan2 to the bit, and the derivative is d/dt atan2(y(t), x(t)) =
    /// (x y' - y x') / (x² + y²), on every side of the origin and on both axes (where num-dual's
    /// own atan2 gives NaN derivatives at x = 0).
    #[test]
    fn value_to_the_bit_and_the_exact_derivative() {
        for i in 0..720 {
            let a = i as f64 * std::f64::consts::PI / 360.0 - std::f64::consts::PI;
            for r in [1e-3, 0.7, 3.0, 250.0] {
                let (x, y) = (r * a.cos(), r * a.sin());
                // x(t) = x + 0.3 t, y(t) = y - 1.1 t.
                let (dx, dy) = (0.3, -1.1);
                let z = atan2(Dual64::new(y, dy), Dual64::new(x, dx));
                assert_eq!(z.re.to_bits(), y.atan2(x).to_bits(), "at ({x}, {y})");
                let exact = (x * dy - y * dx) / (x * x + y * y);
                assert!(
                    (z.eps - exact).abs() <= 1e-12 * exact.abs().max(1.0),
                    "at ({x}, {y})"
                );
            }
        }
        // Exactly on the axis x = 0.
        let z = atan2(Dual64::new(2.0, 0.0), Dual64::new(0.0, 1.0));
        assert_eq!(z.re.to_bits(), std::f64::consts::FRAC_PI_2.to_bits());
        assert!((z.eps + 0.5).abs() < 1e-15);
    }
}
