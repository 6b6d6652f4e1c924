//! The maximum of a unimodal function of one variable on an interval, by golden-section search.

/// The maximum of `f` on [a, b], assumed unimodal there: golden-section search until the bracket
/// is narrower than `tol`, then `f` at the bracket's middle. Returns (x, f(x)). `f` may return
/// `f64::NEG_INFINITY` where it is undefined; the search then moves away from there.
pub fn golden_max(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, tol: f64) -> (f64, f64) {
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (a, b);
    let (mut c, mut d) = (b - phi * (b - a), a + phi * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    while (b - a).abs() > tol {
        if fc >= fd {
            (b, d, fd) = (d, c, fc);
            c = b - phi * (b - a);
            fc = f(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + phi * (b - a);
            fd = f(d);
        }
    }
    let mid = 0.5 * (a + b);
    (mid, f(mid))
}

#[cfg(test)]
mod tests {
    use super::golden_max;

    #[test]
    fn finds_the_peak_of_a_parabola_and_of_a_kink() {
        let (x, fx) = golden_max(|x| -(x - 0.3) * (x - 0.3), 0.0, 1.0, 1e-9);
        assert!((x - 0.3).abs() < 1e-8 && fx.abs() < 1e-15);
        let (x, _) = golden_max(|x| -(x - 0.7f64).abs(), 0.0, 1.0, 1e-9);
        assert!((x - 0.7).abs() < 1e-8);
        let (x, _) = golden_max(
            |x| if x < 0.2 { f64::NEG_INFINITY } else { -x },
            0.0,
            1.0,
            1e-9,
        );
        assert!((x - 0.2).abs() < 1e-8);
    }
}
