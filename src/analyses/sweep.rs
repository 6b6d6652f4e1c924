//! One parameter swept for several objects and designs, with every equilibrium along it:
//! Fig. 10's stable position against Rph for each object and both pulley ratios.

use rayon::prelude::*;

use crate::error::Origin;
use crate::finger::design::{Design, Param, Value};
use crate::finger::equilibrium::{Equilibrium, Reason, Verdict, find_equilibria};
use crate::finger::variants::Variant;
use crate::numerics::range::GridRange;

/// The equilibria of one design of the sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRow {
    /// The variant's label (e.g. "r1=10").
    pub series: String,
    /// Object radius (mm).
    pub robj: f64,
    /// Value of the swept parameter.
    pub over: f64,
    /// Every equilibrium, by increasing Y; `None` when the values make an invalid design.
    pub equilibria: Option<Vec<Equilibrium>>,
}

impl SweepRow {
    /// The stable precision grasp's object position (mm), if any.
    pub fn grasp_y(&self) -> Option<f64> {
        self.equilibria
            .as_ref()?
            .iter()
            .find(|e| e.is_stable_grasp())
            .map(|e| e.y)
    }
}

/// Every (variant, object, value) in parallel, in that nesting order.
pub fn sweep(
    variants: &[Variant],
    over: Param,
    range: &GridRange,
    objects: &[f64],
) -> Vec<SweepRow> {
    let cells: Vec<(&Variant, f64, f64)> = variants
        .iter()
        .flat_map(|v| {
            objects
                .iter()
                .flat_map(move |&r| range.values().into_iter().map(move |x| (v, r, x)))
        })
        .collect();
    cells
        .par_iter()
        .map(|&(v, robj, x)| {
            let design = v
                .design
                .with(Param::Robj, Value::Number(robj))
                .and_then(|d| d.with(over, Value::Number(x)));
            SweepRow {
                series: v.label.clone(),
                robj,
                over: x,
                equilibria: design.ok().map(|d| find_equilibria(&d)),
            }
        })
        .collect()
}

/// What a sweep of arbitrary designs reports for one design: how many equilibria it has, where
/// its stable precision grasp is and how stiff, or why it has none (the vocabulary of
/// [`Reason::name`], as in `equilibria --json`'s verdict).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignOutcome {
    /// Number of equilibria in the physical domain ([`find_equilibria`]); 0 for an invalid
    /// design.
    pub count: usize,
    /// The stable precision grasp's object position Yobj (mm): the first by Y, as in
    /// [`Verdict::of`].
    pub stable_y: Option<f64>,
    /// Its stiffness along Y with the finger relaxed, 1 / (H⁻¹)_YY (N/mm; d²V/dY² against the
    /// limit, Eq. 8): the slope of the pull-out force there.
    pub stiffness: Option<f64>,
    /// Why there is no stable precision grasp ([`Verdict::of`]; `invalid_design` for values
    /// that make no design); `None` when there is one.
    pub reason: Option<Reason>,
}

impl DesignOutcome {
    /// The outcome of one design, or of values that made none (`None`).
    pub fn of(design: Option<&Design>) -> DesignOutcome {
        let Some(f) = design else {
            return DesignOutcome {
                count: 0,
                stable_y: None,
                stiffness: None,
                reason: Some(Reason::InvalidDesign),
            };
        };
        let eqs = find_equilibria(f);
        let verdict = Verdict::of(f, &eqs);
        let grasp = eqs.iter().find(|e| e.is_stable_grasp());
        DesignOutcome {
            count: eqs.len(),
            stable_y: verdict.y,
            stiffness: grasp.map(|e| e.hessian.stiffness),
            reason: verdict.reason,
        }
    }
}

/// Design `i` of a sweep: `base` with each column's `i`-th value set. `None` where the values
/// make an invalid design. `i` must be below every column's length.
pub fn design_at(base: &Design, columns: &[(Param, Vec<f64>)], i: usize) -> Option<Design> {
    let mut raw = base.raw().clone();
    for (param, values) in columns {
        raw.set(*param, Value::Number(values[i]), Origin::Program);
    }
    Design::try_from(&raw).ok()
}

/// The outcome of every design of a sweep over arbitrary values, in parallel and in order:
/// design `i` is `base` with each column's `i`-th value set ([`design_at`]). Every column has
/// the same length, the number of designs (a shorter one ends the sweep). `progress` is called
/// once per finished design.
pub fn outcomes(
    base: &Design,
    columns: &[(Param, Vec<f64>)],
    progress: &(dyn Fn() + Sync),
) -> Vec<DesignOutcome> {
    let n = columns.iter().map(|(_, v)| v.len()).min().unwrap_or(0);
    (0..n)
        .into_par_iter()
        .map(|i| {
            let outcome = DesignOutcome::of(design_at(base, columns, i).as_ref());
            progress();
            outcome
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analyses::pullout::{PulloutOptions, try_pullout};
    use crate::paper::FIG5;

    #[test]
    fn fig5_outcome_is_the_captions_grasp_with_the_pullout_slope_as_stiffness() {
        let f = Design::default(); // the finger of Fig. 5
        let o = DesignOutcome::of(Some(&f));
        // Fig. 5's caption: an unstable free-state equilibrium and the stable one at the limit.
        assert_eq!((o.count, o.reason), (2, None));
        let y = o.stable_y.expect("Fig. 5 has a stable grasp");
        assert!((y - FIG5.stable_y.unwrap()).abs() <= 0.1, "{y}");
        // The stiffness is the slope of the pull-out force through the grasp (central difference).
        let h = 0.01;
        let run = try_pullout(
            &f,
            &PulloutOptions {
                from: y - h,
                to: y + h,
                step: h,
                reverse: false,
            },
        )
        .unwrap();
        let slope = (run.samples[2].force - run.samples[0].force) / (2.0 * h);
        let k = o.stiffness.unwrap();
        assert!(
            (slope - k).abs() <= 1e-3 * k.abs(),
            "slope {slope}, stiffness {k}"
        );
    }

    #[test]
    fn outcomes_keep_the_order_and_mark_invalid_designs() {
        let base = Design::default();
        let columns = vec![(Param::Robj, vec![20.0, 150.0, 20.0])];
        let out = outcomes(&base, &columns, &|| {});
        assert_eq!(out.len(), 3);
        assert_eq!(out[0], out[2]);
        assert_eq!(out[0], DesignOutcome::of(Some(&base)));
        // Robj 150 mm does not fit the arc of Rph 140 mm: no design.
        assert_eq!(out[1].reason, Some(Reason::InvalidDesign));
        assert_eq!((out[1].count, out[1].stable_y), (0, None));
    }
}
