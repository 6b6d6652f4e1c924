//! Every root of a smooth function of one variable on an interval, none missed.
//!
//! A sign scan alone misses a pair of roots that lie between two samples (near a double root,
//! where a stable and an unstable equilibrium merge). So the interval is first cut into pieces on
//! which the function is monotone, at the roots of its derivative (found by a sign scan of the
//! exact derivative and refined); each monotone piece holds at most one root, found by
//! bracketing. A critical point where the function itself vanishes is a double root.

/// Why a refinement stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Termination {
    /// The bracket shrank below the tolerance, or the function vanished exactly.
    Converged,
    /// The iteration limit was reached first; the root is the best bracketed estimate.
    MaxIterations,
}

/// A root found by [`all_roots`] or [`refine`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// Where the function vanishes.
    pub x: f64,
    /// Whether this is a double root (a tangency: the function touches zero without crossing).
    pub double: bool,
    /// Iterations of the refinement.
    pub iterations: usize,
    /// Why the refinement stopped.
    pub termination: Termination,
}

const MAX_ITERATIONS: usize = 200;

/// Refine a root of `f` inside a bracket [lo, hi] across which `f` changes sign, by Newton steps
/// that are kept inside the bracket (bisection whenever a step would leave it or shrink it too
/// slowly). `f(x)` returns the value and the derivative. `f_lo` is the value at `lo`.
pub fn refine(f: impl Fn(f64) -> (f64, f64), lo: f64, hi: f64, f_lo: f64, xtol: f64) -> Root {
    let (mut lo, mut hi) = (lo, hi);
    // Orient the bracket so that f(lo) < 0 < f(hi).
    if f_lo > 0.0 {
        std::mem::swap(&mut lo, &mut hi);
    }
    let mut x = 0.5 * (lo + hi);
    let mut last_step = (hi - lo).abs();
    for iterations in 1..=MAX_ITERATIONS {
        let (fx, dfx) = f(x);
        if fx == 0.0 {
            return root(x, iterations, Termination::Converged);
        }
        if fx < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - fx / dfx;
        let inside = (newton - lo) * (newton - hi) < 0.0;
        let step = if inside && (newton - x).abs() < 0.5 * last_step {
            newton - x
        } else {
            0.5 * (lo + hi) - x
        };
        last_step = step.abs();
        x += step;
        if (hi - lo).abs() <= xtol || step.abs() <= 0.25 * xtol {
            return root(x, iterations, Termination::Converged);
        }
    }
    root(x, MAX_ITERATIONS, Termination::MaxIterations)
}

fn root(x: f64, iterations: usize, termination: Termination) -> Root {
    Root {
        x,
        double: false,
        iterations,
        termination,
    }
}

/// Every root of g on [a, b], in increasing order. `eval(x)` returns [g, g', g''] (exact, e.g.
/// from a second-order dual number). The interval is sampled at `cells + 1` points; `gtol` is
/// the magnitude below which a critical value counts as zero (a double root), `xtol` the
/// precision of each root in x. Roots closer than a few `xtol` merge into one double root.
pub fn all_roots(
    eval: impl Fn(f64) -> [f64; 3],
    a: f64,
    b: f64,
    cells: usize,
    xtol: f64,
    gtol: f64,
) -> Vec<Root> {
    all_roots_split(
        |x| {
            let v = eval(x);
            [v[0], v[1]]
        },
        &eval,
        a,
        b,
        cells,
        xtol,
        gtol,
    )
}

/// [`all_roots`] with g and g' from `sample` (every sample, the roots' refinement and the
/// values at the critical points) and g'' from `curvature` (which returns [g, g', g''], called
/// only where a critical point of g is refined): the same search, for a g whose first
/// derivative is much cheaper to evaluate than its second (a lower-order dual number). With
/// `sample(x)` equal to the first two entries of `curvature(x)` it returns what [`all_roots`]
/// returns, to the bit.
pub fn all_roots_split(
    sample: impl Fn(f64) -> [f64; 2],
    curvature: impl Fn(f64) -> [f64; 3],
    a: f64,
    b: f64,
    cells: usize,
    xtol: f64,
    gtol: f64,
) -> Vec<Root> {
    let eval = sample;
    let n = cells.max(2);
    let xs: Vec<f64> = (0..=n).map(|i| a + (b - a) * i as f64 / n as f64).collect();
    let vals: Vec<[f64; 2]> = xs.iter().map(|&x| eval(x)).collect();

    // Break points: the ends and every critical point of g, each with its value of g.
    let mut breaks: Vec<(f64, f64, bool)> = vec![(a, vals[0][0], false)];
    for i in 0..n {
        let (d0, d1) = (vals[i][1], vals[i + 1][1]);
        if i > 0 && d0 == 0.0 {
            breaks.push((xs[i], vals[i][0], true));
        } else if d0 * d1 < 0.0 {
            let c = refine(
                |x| {
                    let v = curvature(x);
                    (v[1], v[2])
                },
                xs[i],
                xs[i + 1],
                d0,
                xtol,
            );
            breaks.push((c.x, eval(c.x)[0], true));
        }
    }
    breaks.push((b, vals[n][0], false));

    let mut roots: Vec<Root> = Vec::new();
    for (k, &(x, g, critical)) in breaks.iter().enumerate() {
        if g == 0.0 || (critical && g.abs() <= gtol) {
            roots.push(Root {
                x,
                double: critical,
                iterations: 0,
                termination: Termination::Converged,
            });
        }
        if let Some(&(x1, g1, _)) = breaks.get(k + 1)
            && g * g1 < 0.0
        {
            let r = refine(
                |x| {
                    let v = eval(x);
                    (v[0], v[1])
                },
                x,
                x1,
                g,
                xtol,
            );
            roots.push(r);
        }
    }
    roots.sort_by(|p, q| p.x.total_cmp(&q.x));
    // Merge roots that coincide within the tolerance: the two sides of a double root.
    let mut merged: Vec<Root> = Vec::with_capacity(roots.len());
    for r in roots {
        match merged.last_mut() {
            Some(last) if (r.x - last.x).abs() <= 4.0 * xtol => last.double = true,
            _ => merged.push(r),
        }
    }
    merged
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    fn poly(coeffs: &'static [f64]) -> impl Fn(f64) -> [f64; 3] {
        move |x| {
            let (mut v, mut d, mut dd) = (0.0, 0.0, 0.0);
            for &c in coeffs.iter().rev() {
                dd = dd * x + 2.0 * d;
                d = d * x + v;
                v = v * x + c;
            }
            [v, d, dd]
        }
    }

    #[test]
    fn finds_simple_roots() {
        // (x - 0.1)(x - 0.5)(x - 0.9) = x³ - 1.5x² + 0.59x - 0.045
        let f = poly(&[-0.045, 0.59, -1.5, 1.0]);
        let r = all_roots(&f, 0.0, 1.0, 4, 1e-14, 1e-14);
        assert_eq!(r.len(), 3);
        for (r, e) in r.iter().zip([0.1, 0.5, 0.9]) {
            assert_abs_diff_eq!(r.x, e, epsilon = 1e-12);
            assert!(!r.double);
        }
    }

    #[test]
    fn finds_a_close_pair_inside_one_cell() {
        // (x - 0.5)(x - 0.5001): both roots between two samples of a 3-cell grid.
        let f = poly(&[0.25005, -1.0001, 1.0]);
        let r = all_roots(&f, 0.0, 1.0, 3, 1e-14, 1e-16);
        assert_eq!(r.len(), 2, "{r:?}");
        assert_abs_diff_eq!(r[0].x, 0.5, epsilon = 1e-10);
        assert_abs_diff_eq!(r[1].x, 0.5001, epsilon = 1e-10);
    }

    #[test]
    fn reports_a_tangency_as_one_double_root() {
        // (x - 0.3)²: touches zero without crossing.
        let f = poly(&[0.09, -0.6, 1.0]);
        let r = all_roots(&f, 0.0, 1.0, 7, 1e-14, 1e-12);
        assert_eq!(r.len(), 1, "{r:?}");
        assert!(r[0].double);
        assert_abs_diff_eq!(r[0].x, 0.3, epsilon = 1e-9);
    }

    #[test]
    fn split_search_needs_the_curvature_only_at_critical_points() {
        // (x - 0.5)(x - 0.5001) again, with g'' withheld from the samples: the same two roots
        // (the known ones), and g'' asked for only while the one critical point (x = 0.50005)
        // is refined.
        let f = poly(&[0.25005, -1.0001, 1.0]);
        let calls = std::cell::Cell::new(0usize);
        let curvature = |x: f64| {
            calls.set(calls.get() + 1);
            f(x)
        };
        let sample = |x: f64| {
            let v = f(x);
            [v[0], v[1]]
        };
        let r = all_roots_split(sample, curvature, 0.0, 1.0, 3, 1e-14, 1e-16);
        assert_eq!(r.len(), 2, "{r:?}");
        assert_abs_diff_eq!(r[0].x, 0.5, epsilon = 1e-10);
        assert_abs_diff_eq!(r[1].x, 0.5001, epsilon = 1e-10);
        assert!(calls.get() > 0 && calls.get() < 10, "{} calls", calls.get());
    }

    #[test]
    fn no_roots_no_answers() {
        let f = poly(&[1.0, 0.0, 1.0]);
        assert!(all_roots(&f, -2.0, 2.0, 5, 1e-14, 1e-12).is_empty());
    }
}
