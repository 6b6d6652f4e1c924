//! Stability of an equilibrium from the Hessian of the potential energy (Eq. 8): stable when it
//! is positive definite, i.e. every eigenvalue is positive.

use nalgebra::{DMatrix, SMatrix};

/// What the Hessian says about an equilibrium.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stability {
    /// Positive definite: a local minimum of V.
    Stable,
    /// At least one negative eigenvalue: a saddle or a maximum.
    Unstable,
    /// The smallest eigenvalue vanishes (within the tolerance) and none is negative: the
    /// stable and unstable equilibria merge here.
    Neutral,
    /// The Hessian could not be computed (an entry is NaN or infinite, as where the model
    /// degenerates): no verdict, and never stable.
    Undetermined,
}

/// Size below which an eigenvalue of the diagonally scaled Hessian counts as zero.
pub const NEUTRAL_TOLERANCE: f64 = 1e-9;

/// The Hessian of V at an equilibrium, in the state's generalized coordinates, the object's
/// coordinate (Y) last.
#[derive(Debug, Clone, PartialEq)]
pub struct Hessian {
    /// The matrix (units per coordinate pair: N·mm/rad², N/rad, N/mm).
    pub matrix: DMatrix<f64>,
    /// Its eigenvalues, ascending.
    pub eigenvalues: Vec<f64>,
    /// The object's stiffness along Y when the finger relaxes, 1 / (H⁻¹)_YY (N/mm): the slope
    /// of the pull-out force at the equilibrium. d²V/dY² against the limit.
    pub stiffness: f64,
    /// Stable, unstable or neutral.
    pub stability: Stability,
}

impl Hessian {
    /// Analyse a symmetric N×N Hessian.
    ///
    /// The coordinates have different units (rad, mm), so the eigenvalues' sizes cannot be
    /// compared with each other. Definiteness is decided on the congruent matrix
    /// S⁻¹ H S⁻¹ with S = diag(√|H_ii|), whose eigenvalues are dimensionless and have the same
    /// signs as H's (Sylvester's law of inertia); an eigenvalue of it within
    /// [`NEUTRAL_TOLERANCE`] of zero makes the equilibrium neutral.
    ///
    /// A matrix with a NaN or infinite entry is [`Stability::Undetermined`], with NaN
    /// eigenvalues and stiffness: a Hessian that cannot be computed earns no verdict.
    pub fn from_matrix<const N: usize>(m: SMatrix<f64, N, N>) -> Hessian {
        let matrix = DMatrix::from_column_slice(N, N, m.as_slice());
        if !matrix.iter().all(|h| h.is_finite()) {
            return Hessian::undetermined(matrix);
        }
        if N == 1 {
            // One coordinate (against the limit): the eigenvalue is d²V/dY² itself.
            let h = m[(0, 0)];
            let stability = if h < 0.0 {
                Stability::Unstable
            } else if h > 0.0 {
                Stability::Stable
            } else {
                Stability::Neutral
            };
            return Hessian {
                matrix,
                eigenvalues: vec![h],
                stiffness: h,
                stability,
            };
        }
        let mut eigenvalues: Vec<f64> = matrix
            .clone()
            .symmetric_eigenvalues()
            .iter()
            .copied()
            .collect();
        eigenvalues.sort_by(f64::total_cmp);
        let mut s: Vec<f64> = (0..N).map(|i| matrix[(i, i)].abs().sqrt()).collect();
        // A vanishing diagonal entry (∂²V/∂Y² of a straight phalanx) is scaled by its row, so
        // that its off-diagonal entries count at full size: with them the matrix is indefinite
        // whatever the units (a 2×2 minor [[a, b], [b, 0]] has determinant -b² < 0).
        for i in 0..N {
            if !(s[i] > 0.0) {
                let row = (0..N)
                    .filter(|&j| j != i && s[j] > 0.0)
                    .map(|j| matrix[(i, j)].abs() / s[j])
                    .fold(0.0, f64::max);
                s[i] = if row > 0.0 { row } else { 1.0 };
            }
        }
        let scaled = DMatrix::from_fn(N, N, |i, j| matrix[(i, j)] / (s[i] * s[j]));
        let scaled_eigenvalues = scaled.symmetric_eigenvalues();
        if !scaled_eigenvalues.iter().all(|l| l.is_finite())
            || !eigenvalues.iter().all(|l| l.is_finite())
        {
            return Hessian::undetermined(matrix);
        }
        let smallest = scaled_eigenvalues.min();
        let stability = if smallest > NEUTRAL_TOLERANCE {
            Stability::Stable
        } else if smallest < -NEUTRAL_TOLERANCE {
            Stability::Unstable
        } else {
            Stability::Neutral
        };
        let stiffness = match matrix.clone().try_inverse() {
            Some(inv) => 1.0 / inv[(N - 1, N - 1)],
            None => 0.0,
        };
        Hessian {
            matrix,
            eigenvalues,
            stiffness,
            stability,
        }
    }

    /// The Hessian of an equilibrium whose second derivatives could not be computed (NaN where
    /// a matrix entry is unknown): [`Stability::Undetermined`], NaN eigenvalues and stiffness.
    pub fn undetermined(matrix: DMatrix<f64>) -> Hessian {
        let n = matrix.nrows();
        Hessian {
            matrix,
            eigenvalues: vec![f64::NAN; n],
            stiffness: f64::NAN,
            stability: Stability::Undetermined,
        }
    }

    /// Whether the Hessian earned a verdict (no NaN or infinite entry).
    pub fn determined(&self) -> bool {
        self.stability != Stability::Undetermined
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::{Matrix1, Matrix2};

    #[test]
    fn classifies_by_the_smallest_eigenvalue() {
        let h = Hessian::from_matrix(Matrix2::new(2.0, 1.0, 1.0, 2.0));
        assert_eq!(h.stability, Stability::Stable);
        assert_relative_eq!(h.eigenvalues[0], 1.0, max_relative = 1e-12);
        assert_relative_eq!(h.eigenvalues[1], 3.0, max_relative = 1e-12);
        // Schur complement: 2 - 1/2.
        assert_relative_eq!(h.stiffness, 1.5, max_relative = 1e-12);
        let h = Hessian::from_matrix(Matrix2::new(1.0, 2.0, 2.0, 1.0));
        assert_eq!(h.stability, Stability::Unstable);
        let h = Hessian::from_matrix(Matrix2::new(1.0, 1.0, 1.0, 1.0));
        assert_eq!(h.stability, Stability::Neutral);
        // Badly scaled but clearly indefinite: H_θθ huge, the object's stiffness negative.
        let h = Hessian::from_matrix(Matrix2::new(2.5e9, 15916.0, 15916.0, 0.0564));
        assert_eq!(h.stability, Stability::Unstable);
        assert!(h.stiffness < -0.04);
        let h = Hessian::from_matrix(Matrix1::new(-0.2));
        assert_eq!(h.stability, Stability::Unstable);
        assert_relative_eq!(h.stiffness, -0.2);
    }

    #[test]
    fn a_zero_diagonal_with_coupling_is_a_saddle_in_any_units() {
        // [[a, b], [b, 0]] has determinant -b² < 0: a saddle, however small b is next to a.
        for b in [1.0, 1e-3, 1e-6] {
            let h = Hessian::from_matrix(Matrix2::new(1e3, b, b, 0.0));
            assert_eq!(h.stability, Stability::Unstable, "b = {b}");
        }
        let h = Hessian::from_matrix(Matrix2::new(1e3, 0.0, 0.0, 0.0));
        assert_eq!(h.stability, Stability::Neutral);
    }

    #[test]
    fn a_nan_or_infinite_entry_earns_no_verdict() {
        // A fold with f64::min would skip the NaN and call this stable.
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let h = Hessian::from_matrix(Matrix2::new(2.0, bad, bad, 2.0));
            assert_eq!(h.stability, Stability::Undetermined);
            assert!(h.eigenvalues.iter().all(|l| l.is_nan()));
            assert!(h.stiffness.is_nan());
            let h = Hessian::from_matrix(Matrix2::new(bad, 0.0, 0.0, 1.0));
            assert_eq!(h.stability, Stability::Undetermined);
            let h = Hessian::from_matrix(Matrix1::new(bad));
            assert_eq!(h.stability, Stability::Undetermined);
            assert!(!h.determined());
        }
    }
}
