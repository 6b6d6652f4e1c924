//! Eigenvalues of a symmetric 4×4 matrix, fast: Householder reduction to tridiagonal form, then
//! the implicit QL iteration with Wilkinson shifts (the textbook `tred2`/`tqli` pair, values
//! only). The Section II.A sweep needs two such spectra per design for a million designs; this is
//! several times faster than the general dense solver, and the tests check it against
//! nalgebra's on random matrices.

use nalgebra::Matrix4;

const N: usize = 4;

/// The eigenvalues of the symmetric matrix `m` (only its lower triangle is read), ascending.
pub fn symmetric_eigenvalues4(m: &Matrix4<f64>) -> [f64; 4] {
    let (d, e) = tridiagonal(m);
    ql(d, e)
}

/// How many eigenvalues of the symmetric matrix `m` lie below each of `xs`: Sylvester's law of
/// inertia applied to T - x I, T the tridiagonal form (the Sturm sequence count), without
/// computing the eigenvalues.
pub fn count_below4<const K: usize>(m: &Matrix4<f64>, xs: [f64; K]) -> [usize; K] {
    let (d, e) = tridiagonal(m);
    xs.map(|x| {
        let mut count = 0;
        let mut q = 1.0;
        for i in 0..N {
            let off = if i == 0 { 0.0 } else { e[i - 1] * e[i - 1] };
            q = d[i] - x - if i == 0 { 0.0 } else { off / q };
            if q == 0.0 {
                q = -f64::EPSILON
                    * (e[i.saturating_sub(1)].abs() + d[i].abs()).max(f64::MIN_POSITIVE);
            }
            if q < 0.0 {
                count += 1;
            }
        }
        count
    })
}

/// √(a² + b²): plain arithmetic where it cannot overflow (much faster than `hypot`).
fn norm2(a: f64, b: f64) -> f64 {
    if a.abs() < 1e150 && b.abs() < 1e150 {
        (a * a + b * b).sqrt()
    } else {
        a.hypot(b)
    }
}

/// Householder reduction of a symmetric 4×4 matrix: diagonal d and off-diagonal e (e[i] couples
/// d[i] and d[i + 1], e[3] = 0) of an orthogonally similar tridiagonal matrix.
fn tridiagonal(m: &Matrix4<f64>) -> ([f64; N], [f64; N]) {
    let mut a = [[0.0; N]; N];
    for (i, row) in a.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = if i >= j { m[(i, j)] } else { m[(j, i)] };
        }
    }
    // Householder: zero column k below the subdiagonal, for k = 0, 1.
    let mut e = [0.0; N]; // e[i] couples d[i] and d[i + 1]
    for k in 0..N - 2 {
        let norm = (k + 1..N).map(|i| a[i][k] * a[i][k]).sum::<f64>().sqrt();
        if norm == 0.0 {
            e[k] = 0.0;
            continue;
        }
        let alpha = if a[k + 1][k] > 0.0 { -norm } else { norm };
        let mut v = [0.0; N];
        for i in k + 1..N {
            v[i] = a[i][k];
        }
        v[k + 1] -= alpha;
        let vn = (k + 1..N).map(|i| v[i] * v[i]).sum::<f64>().sqrt();
        if vn == 0.0 {
            e[k] = a[k + 1][k];
            continue;
        }
        for vi in v.iter_mut().skip(k + 1) {
            *vi /= vn;
        }
        // A ← H A H with H = I - 2 v vᵀ on the trailing block: A - 2 v wᵀ - 2 w vᵀ,
        // w = p - (vᵀ p) v, p = A v.
        let mut p = [0.0; N];
        for i in k + 1..N {
            p[i] = (k + 1..N).map(|j| a[i][j] * v[j]).sum();
        }
        let vp: f64 = (k + 1..N).map(|i| v[i] * p[i]).sum();
        let mut w = [0.0; N];
        for i in k + 1..N {
            w[i] = p[i] - vp * v[i];
        }
        for i in k + 1..N {
            for j in k + 1..N {
                a[i][j] -= 2.0 * (v[i] * w[j] + w[i] * v[j]);
            }
        }
        e[k] = alpha;
    }
    e[N - 2] = a[N - 1][N - 2];
    e[N - 1] = 0.0;
    let mut d = [0.0; N];
    for (i, di) in d.iter_mut().enumerate() {
        *di = a[i][i];
    }
    (d, e)
}

/// Eigenvalues of the symmetric tridiagonal matrix (d, e), ascending: implicit QL with shifts.
fn ql(mut d: [f64; N], mut e: [f64; N]) -> [f64; 4] {
    for l in 0..N {
        let mut iterations = 0;
        loop {
            let mut mm = l;
            while mm < N - 1 {
                let dd = d[mm].abs() + d[mm + 1].abs();
                if e[mm].abs() <= f64::EPSILON * dd {
                    break;
                }
                mm += 1;
            }
            if mm == l || iterations >= 60 {
                break;
            }
            iterations += 1;
            let mut g = (d[l + 1] - d[l]) / (2.0 * e[l]);
            let mut r = norm2(g, 1.0);
            g = d[mm] - d[l] + e[l] / (g + r.copysign(g));
            let (mut s, mut c, mut p) = (1.0, 1.0, 0.0);
            let mut deflated = false;
            let mut i = mm;
            while i > l {
                i -= 1;
                let f = s * e[i];
                let b = c * e[i];
                r = norm2(f, g);
                e[i + 1] = r;
                if r == 0.0 {
                    d[i + 1] -= p;
                    e[mm] = 0.0;
                    deflated = true;
                    break;
                }
                s = f / r;
                c = g / r;
                g = d[i + 1] - p;
                r = (d[i] - g) * s + 2.0 * c * b;
                p = s * r;
                d[i + 1] = g + p;
                g = c * r - b;
            }
            if deflated {
                continue;
            }
            d[l] -= p;
            e[l] = g;
            e[mm] = 0.0;
        }
    }
    d.sort_by(f64::total_cmp);
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_nalgebra_on_random_and_special_matrices() {
        // A small deterministic generator (no dependency): xorshift.
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut cases: Vec<Matrix4<f64>> = Vec::new();
        for k in 0..2000 {
            let scale = [1.0, 1e3, 1e-3, 1e6][k % 4];
            let mut m = Matrix4::from_fn(|_, _| next() * scale);
            m = m + m.transpose();
            if k % 5 == 0 {
                m[(3, 3)] = 0.0; // a vanishing diagonal, as ∂²V/∂Y² of straight phalanges
            }
            if k % 7 == 0 {
                // Widely different scales per coordinate, as the Hessian's units.
                let s = Matrix4::from_diagonal(&nalgebra::Vector4::new(80.0, 80.0, 1.0, 0.1));
                m = s * m * s;
            }
            cases.push(m);
        }
        cases.push(Matrix4::identity());
        cases.push(Matrix4::zeros());
        cases.push(Matrix4::from_diagonal(&nalgebra::Vector4::new(
            3.0, -1.0, 2.0, 0.0,
        )));
        cases.push(Matrix4::new(
            6400.0, 0.0, 160.0, 80.0, 0.0, 6400.0, -160.0, 80.0, 160.0, -160.0, 8.0, 0.0, 80.0,
            80.0, 0.0, 0.0,
        ));
        for m in cases {
            let mine = symmetric_eigenvalues4(&m);
            let size0 = m.norm();
            let probes = [-0.5 * size0, -1e-3 * size0, 0.0, 1e-3 * size0, 0.3 * size0];
            let counts = count_below4(&m, probes);
            let mut theirs: Vec<f64> = m.symmetric_eigenvalues().iter().copied().collect();
            theirs.sort_by(f64::total_cmp);
            let size = m.norm().max(1e-300);
            for (a, b) in mine.iter().zip(&theirs) {
                assert!((a - b).abs() <= 1e-12 * size, "{m}: {mine:?} vs {theirs:?}");
            }
            for (x, c) in probes.iter().zip(counts) {
                // Away from the eigenvalues, the Sturm count is the number below the probe.
                if theirs.iter().all(|l| (l - x).abs() > 1e-9 * size) {
                    assert_eq!(c, theirs.iter().filter(|l| *l < x).count(), "{m} at {x}");
                }
            }
        }
    }
}
