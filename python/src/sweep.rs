//! `sweep`'s kernel: many designs in parallel with the GIL released, results as buffers.

use pyo3::prelude::*;
use pyo3::types::PyBytes;

use stablegrasp::Param;
use stablegrasp::analyses::sweep::outcomes;
use stablegrasp::finger::equilibrium::{Reason, Violation};

use crate::convert::{keyword_origin, param_of};
use crate::design::Design;
use crate::design_error;

/// Every reason a sweep reports, by code: 0 is "" (a stable grasp exists).
pub(crate) fn reasons() -> [Option<Reason>; 10] {
    [
        None,
        Some(Reason::NoContact),
        Some(Reason::Unstable),
        Some(Reason::NoLimitEquilibrium),
        Some(Reason::Violation(Violation::BeyondTip)),
        Some(Reason::Violation(Violation::LeavesLimit)),
        Some(Reason::Violation(Violation::TensileContact)),
        Some(Reason::Violation(Violation::ExceedsLimit)),
        Some(Reason::Violation(Violation::Undetermined)),
        Some(Reason::InvalidDesign),
    ]
}

/// The code of a reason in [`reasons`] (exhaustive: a new reason must be listed there).
pub(crate) fn reason_code(r: Option<Reason>) -> u8 {
    match r {
        None => 0,
        Some(Reason::NoContact) => 1,
        Some(Reason::Unstable) => 2,
        Some(Reason::NoLimitEquilibrium) => 3,
        Some(Reason::Violation(v)) => match v {
            Violation::BeyondTip => 4,
            Violation::LeavesLimit => 5,
            Violation::TensileContact => 6,
            Violation::ExceedsLimit => 7,
            Violation::Undetermined => 8,
        },
        Some(Reason::InvalidDesign) => 9,
    }
}

/// The names of the sweep's reason codes (`""`, `no_contact`, `unstable`, ...), the vocabulary
/// of `equilibria --json`'s verdict.
#[pyfunction]
pub(crate) fn sweep_reasons() -> Vec<&'static str> {
    reasons()
        .iter()
        .map(|r| r.map_or("", Reason::name))
        .collect()
}

/// The buffers of a sweep: count, stable_y, stiffness, reason codes.
pub(crate) type SweepBuffers<'py> = (
    Bound<'py, PyBytes>,
    Bound<'py, PyBytes>,
    Bound<'py, PyBytes>,
    Bound<'py, PyBytes>,
);

/// The sweep's kernel: `base` with each column (native float64 bytes) set design by design,
/// in parallel with the GIL released. Returns the buffers of `count` (int64), `stable_y`,
/// `stiffness` (float64, NaN where none) and the reason codes (uint8, see `sweep_reasons`).
#[pyfunction]
#[pyo3(signature = (base, keys, columns, progress = false))]
pub(crate) fn _sweep<'py>(
    py: Python<'py>,
    base: &Design,
    keys: Vec<String>,
    columns: Vec<Vec<u8>>,
    progress: bool,
) -> PyResult<SweepBuffers<'py>> {
    let mut cols = Vec::with_capacity(keys.len());
    let mut sets_ratio = false;
    for (key, bytes) in keys.iter().zip(&columns) {
        let origin = keyword_origin(key, "[...]");
        let param = param_of(key, &origin).map_err(design_error)?;
        sets_ratio |= param == Param::Ratio;
        let values: Vec<f64> = bytes
            .chunks_exact(8)
            .map(|c| f64::from_ne_bytes(c.try_into().unwrap_or([0; 8])))
            .collect();
        cols.push((param, values));
    }
    // A swept ratio sets r1 itself: the base keeps r1 only as the default would.
    let sets_r1 = cols.iter().any(|(p, _)| *p == Param::R1);
    let base = if sets_ratio && !sets_r1 {
        Design::build(&base.raw_values(true))?.inner
    } else {
        base.inner.clone()
    };
    let n = cols.iter().map(|(_, v)| v.len()).min().unwrap_or(0);
    let bar = if progress {
        indicatif::ProgressBar::new(n as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    let out = py.detach(|| {
        let tick = || bar.inc(1);
        outcomes(&base, &cols, &tick)
    });
    bar.finish_and_clear();
    let count: Vec<u8> = out
        .iter()
        .flat_map(|o| (o.count as i64).to_ne_bytes())
        .collect();
    let y: Vec<u8> = out
        .iter()
        .flat_map(|o| o.stable_y.unwrap_or(f64::NAN).to_ne_bytes())
        .collect();
    let k: Vec<u8> = out
        .iter()
        .flat_map(|o| o.stiffness.unwrap_or(f64::NAN).to_ne_bytes())
        .collect();
    let codes: Vec<u8> = out.iter().map(|o| reason_code(o.reason)).collect();
    Ok((
        PyBytes::new(py, &count),
        PyBytes::new(py, &y),
        PyBytes::new(py, &k),
        PyBytes::new(py, &codes),
    ))
}
