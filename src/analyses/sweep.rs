//! One parameter swept for several objects and designs, with every equilibrium along it:
//! Fig. 10's stable position against Rph for each object and both pulley ratios.

use rayon::prelude::*;

use crate::finger::design::{Param, Value};
use crate::finger::equilibrium::{Equilibrium, find_equilibria};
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
