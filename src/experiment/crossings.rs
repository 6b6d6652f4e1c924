//! Zero crossings of a measured force curve: where Fobj,y = 0 the finger and the object are in
//! equilibrium (Section II.D), and the sign of the force difference across the crossing tells
//! its stability (positive: the force rises with Y, a stable equilibrium).
//!
//! Noise makes a signal near zero cross back and forth. Two defences, both documented options
//! of `stablegrasp analyze`:
//! - [`running_median`]: a centred running median of an odd number of samples (`--smooth N`).
//!   A median leaves a monotonic stretch unchanged, so it does not move a crossing next to a
//!   snap of the finger (a jump in the force, Fig. 7), and it ignores isolated spikes.
//! - hysteresis ([`zero_crossings`], `--precision P`): a crossing is confirmed only when the
//!   signal, having been beyond the band ±P on one side, leaves the band on the other side.
//!   Everything in between is one crossing, reported once.

/// One confirmed zero crossing of a force curve sampled at increasing positions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// Where the force vanishes (mm): the midpoint of the first and the last zero of the
    /// piecewise-linear signal between `from` and `to` (the single interpolated zero when the
    /// signal crosses once; the middle of a flat stretch at exactly zero).
    pub y: f64,
    /// Whether the force difference across the crossing is positive (the force rises through
    /// zero with Y): a stable equilibrium.
    pub stable: bool,
    /// Index of the last sample beyond the band on the side the signal comes from.
    pub from: usize,
    /// Index of the first sample beyond the band on the other side.
    pub to: usize,
}

/// A centred running median of `window` samples (odd; 0 or 1 returns the input). Near the ends
/// the window shrinks symmetrically, so the first and the last samples keep their values.
/// NaN values are not expected (the reader skips them).
pub fn running_median(values: &[f64], window: usize) -> Vec<f64> {
    if window <= 1 || values.len() < 3 {
        return values.to_vec();
    }
    let half = window / 2;
    let n = values.len();
    let mut buf = Vec::with_capacity(2 * half + 1);
    (0..n)
        .map(|i| {
            let h = half.min(i).min(n - 1 - i);
            if h == 0 {
                return values[i];
            }
            let w = &values[i - h..=i + h];
            if w.len() <= SMALL {
                // Insertion sort on the stack: the common short windows, without allocation.
                let mut a = [0.0; SMALL];
                for (k, &v) in w.iter().enumerate() {
                    let mut j = k;
                    while j > 0 && a[j - 1] > v {
                        a[j] = a[j - 1];
                        j -= 1;
                    }
                    a[j] = v;
                }
                return a[h];
            }
            buf.clear();
            buf.extend_from_slice(w);
            let (_, m, _) = buf.select_nth_unstable_by(h, f64::total_cmp);
            *m
        })
        .collect()
}

/// Windows up to this many samples are sorted on the stack.
const SMALL: usize = 15;

/// Which side of the band ±`precision` a value lies on: +1 above, -1 below, 0 inside.
fn side(f: f64, precision: f64) -> i8 {
    if f > precision {
        1
    } else if f < -precision {
        -1
    } else {
        0
    }
}

/// Where the signal vanishes between samples `a` and `b` (opposite signs at both ends): the
/// midpoint of the first and last zero of its linear interpolation.
fn locate(y: &[f64], f: &[f64], a: usize, b: usize) -> f64 {
    let mut first = f64::NAN;
    let mut last = f64::NAN;
    let mut note = |z: f64| {
        if first.is_nan() {
            first = z;
        }
        last = z;
    };
    for j in a..b {
        // Exact zeros at samples are deliberate: a sample that reads 0 is a zero.
        if f[j] == 0.0 {
            note(y[j]);
        } else if f[j] * f[j + 1] < 0.0 {
            note(y[j] + (y[j + 1] - y[j]) * f[j] / (f[j] - f[j + 1]));
        }
    }
    0.5 * (first + last)
}

/// Every confirmed zero crossing of the force `f` sampled at strictly increasing positions `y`,
/// with the hysteresis band ±`precision` (N, >= 0; 0 confirms every sign change). A run that
/// starts or ends inside the band has no crossing there: without contact the sensor reads zero,
/// and nothing shows that the force changed sign.
pub fn zero_crossings(y: &[f64], f: &[f64], precision: f64) -> Vec<Crossing> {
    let mut out = Vec::new();
    let mut current = 0i8;
    let mut last = 0usize;
    for (i, &v) in f.iter().enumerate() {
        let s = side(v, precision);
        if s == 0 {
            continue;
        }
        if current != 0 && s != current {
            out.push(Crossing {
                y: locate(y, f, last, i),
                stable: s > 0,
                from: last,
                to: i,
            });
        }
        current = s;
        last = i;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_keeps_monotonic_runs_and_ends() {
        let v = [3.0, 2.0, 1.0, -0.5, -0.6, -0.7, -0.8];
        assert_eq!(running_median(&v, 5), v);
        let spiky = [0.0, 0.0, 5.0, 0.0, 0.0];
        assert_eq!(running_median(&spiky, 3), [0.0; 5]);
        assert_eq!(running_median(&[1.0, 9.0], 5), [1.0, 9.0]);
    }

    #[test]
    fn one_crossing_per_transition() {
        let y: Vec<f64> = (0..8).map(f64::from).collect();
        let f = [-1.0, -0.5, -0.05, 0.05, -0.05, 0.05, 0.5, 1.0];
        let c = zero_crossings(&y, &f, 0.2);
        assert_eq!(c.len(), 1);
        assert!(c[0].stable);
        // Zeros at 2.5, 3.5 and 4.5: their first and last average to 3.5.
        assert!((c[0].y - 3.5).abs() < 1e-12);
        assert_eq!(zero_crossings(&y, &f, 0.0).len(), 3);
    }
}
