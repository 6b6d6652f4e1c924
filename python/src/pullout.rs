//! `Pullout`: a pull-out run (Section II.D) as numpy arrays.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use stablegrasp::analyses::pullout::PulloutOptions;

use crate::convert::{array_f64, array_str, check_even};
use crate::{design_error, option_error};

/// A quasi-static pull-out run (Section II.D): numpy arrays per sample, and the run's zero
/// crossings and snaps as in `stablegrasp pullout --json`.
#[pyclass(frozen, module = "stablegrasp", name = "Pullout")]
pub(crate) struct Pullout {
    /// Object positions Yobj (mm), in the order of travel.
    #[pyo3(get)]
    y: Py<PyAny>,
    /// Fobj,y = ∂V/∂Y (N), positive when the finger pulls the object back; 0 without contact.
    #[pyo3(get)]
    force: Py<PyAny>,
    /// θ1 (rad), NaN without contact.
    #[pyo3(get)]
    theta1: Py<PyAny>,
    /// θ2 (rad), NaN without contact.
    #[pyo3(get)]
    theta2: Py<PyAny>,
    /// Ψ (rad), NaN for a straight phalanx or without contact.
    #[pyo3(get)]
    psi: Py<PyAny>,
    /// Contact position along the distal phalanx (mm), NaN without contact.
    #[pyo3(get)]
    contact: Py<PyAny>,
    /// `free`, `limit`, `corner` or `no_contact` per sample.
    #[pyo3(get)]
    state: Py<PyAny>,
    /// Zero crossings of the force on the phalanx: dicts `{"y", "stable"}`.
    #[pyo3(get)]
    crossings: Py<PyAny>,
    /// Snaps of the finger: dicts `{"y", "theta1_before", "theta1_after"}`.
    #[pyo3(get)]
    snaps: Py<PyAny>,
}

impl Pullout {
    /// The arrays and lists of a run of the library.
    pub(crate) fn new(
        py: Python<'_>,
        run: &stablegrasp::analyses::pullout::Pullout,
    ) -> PyResult<Pullout> {
        let n = run.samples.len();
        let column = |get: &dyn Fn(&stablegrasp::analyses::pullout::Sample) -> Option<f64>| {
            run.samples
                .iter()
                .map(|s| get(s).unwrap_or(f64::NAN))
                .collect::<Vec<f64>>()
        };
        let states: Vec<&str> = run.samples.iter().map(|s| s.state.name()).collect();
        let crossings = PyList::empty(py);
        for c in &run.crossings {
            let d = PyDict::new(py);
            d.set_item("y", c.y)?;
            d.set_item("stable", c.stable)?;
            crossings.append(d)?;
        }
        let snaps = PyList::empty(py);
        for s in &run.snaps {
            let d = PyDict::new(py);
            d.set_item("y", s.y)?;
            d.set_item("theta1_before", s.theta1_before)?;
            d.set_item("theta1_after", s.theta1_after)?;
            snaps.append(d)?;
        }
        Ok(Pullout {
            y: array_f64(py, &column(&|s| Some(s.y)), &[n])?.unbind(),
            force: array_f64(py, &column(&|s| Some(s.force)), &[n])?.unbind(),
            theta1: array_f64(py, &column(&|s| s.theta1), &[n])?.unbind(),
            theta2: array_f64(py, &column(&|s| s.theta2), &[n])?.unbind(),
            psi: array_f64(py, &column(&|s| s.psi), &[n])?.unbind(),
            contact: array_f64(py, &column(&|s| s.contact), &[n])?.unbind(),
            state: array_str(py, &states, &[n])?.unbind(),
            crossings: crossings.into_any().unbind(),
            snaps: snaps.into_any().unbind(),
        })
    }
}

#[pymethods]
impl Pullout {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let n = self.y.bind(py).len()?;
        let c = self.crossings.bind(py).len()?;
        let s = self.snaps.bind(py).len()?;
        Ok(format!("Pullout({n} samples, {c} crossings, {s} snaps)"))
    }
}

/// The run the positions stand for: evenly spaced, increasing (pull out) or decreasing
/// (`reverse`, pushed in).
pub(crate) fn pullout_options(ys: &[f64]) -> PyResult<PulloutOptions> {
    let shown = || format!("{ys:?}");
    if ys.len() < 2 {
        return Err(option_error("y", shown(), "needs at least 2 positions"));
    }
    let reverse = ys[1] < ys[0];
    let (first, last) = (ys[0], ys[ys.len() - 1]);
    let opts = PulloutOptions {
        from: first.min(last),
        to: first.max(last),
        step: (ys[1] - ys[0]).abs(),
        reverse,
    };
    opts.validate().map_err(design_error)?;
    check_even("y", ys, &opts.positions())?;
    Ok(opts)
}
