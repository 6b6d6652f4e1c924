//! `Equilibrium`: one equilibrium with the fields of `stablegrasp equilibria --json`.

use pyo3::prelude::*;
use pyo3::types::PyDict;

use stablegrasp::finger::equilibrium::Violation;
use stablegrasp::output::report::EquilibriumJson;

/// One equilibrium of finger and object, with the fields of `stablegrasp equilibria --json`.
#[pyclass(frozen, module = "stablegrasp", name = "Equilibrium")]
pub(crate) struct Equilibrium {
    /// Object position Yobj (mm).
    #[pyo3(get)]
    y: f64,
    /// Proximal phalanx angle θ1 (rad).
    #[pyo3(get)]
    theta1: f64,
    /// Distal joint angle θ2 (rad).
    #[pyo3(get)]
    theta2: f64,
    /// Ψ (rad): where on the arc the object touches; `None` for a straight phalanx.
    #[pyo3(get)]
    psi: Option<f64>,
    /// Contact position along the distal phalanx from its joint (mm).
    #[pyo3(get)]
    contact: f64,
    /// Contact force F2 (N), positive when compressive.
    #[pyo3(get)]
    contact_force: f64,
    /// `"free"` (coordinates θ1, Y) or `"limit"` (θ2 = θ2ML, coordinate Y).
    #[pyo3(get)]
    state: &'static str,
    /// Whether the Hessian of V is positive definite (Eq. 8).
    #[pyo3(get)]
    stable: bool,
    /// The Hessian's eigenvalues, ascending.
    #[pyo3(get)]
    eigenvalues: Vec<f64>,
    /// Whether `violations` is empty: a valid precision grasp.
    #[pyo3(get)]
    valid: bool,
    /// Why it is not a valid precision grasp (`beyond_tip`, `leaves_limit`, ...).
    #[pyo3(get)]
    violations: Vec<&'static str>,
    /// The Hessian of V in the state's coordinates, Y last (rows of N·mm/rad², N/rad, N/mm).
    #[pyo3(get)]
    hessian: Vec<Vec<f64>>,
    /// The object's stiffness along Y with the finger relaxed, 1 / (H⁻¹)_YY (N/mm).
    #[pyo3(get)]
    stiffness: f64,
}

impl Equilibrium {
    pub(crate) fn new(e: &stablegrasp::Equilibrium) -> Equilibrium {
        let j = EquilibriumJson::from(e);
        let m = &e.hessian.matrix;
        Equilibrium {
            y: j.y,
            theta1: j.theta1,
            theta2: j.theta2,
            psi: j.psi,
            contact: j.contact,
            contact_force: j.contact_force,
            state: j.state.name(),
            stable: j.stable,
            eigenvalues: j.eigenvalues,
            valid: j.valid,
            violations: j.violations.iter().map(|v: &Violation| v.name()).collect(),
            hessian: (0..m.nrows())
                .map(|i| (0..m.ncols()).map(|k| m[(i, k)]).collect())
                .collect(),
            stiffness: e.hessian.stiffness,
        }
    }
}

#[pymethods]
impl Equilibrium {
    /// The fields of `stablegrasp equilibria --json` as a dict, with the same keys and values.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("y", self.y)?;
        d.set_item("theta1", self.theta1)?;
        d.set_item("theta2", self.theta2)?;
        d.set_item("psi", self.psi)?;
        d.set_item("contact", self.contact)?;
        d.set_item("contact_force", self.contact_force)?;
        d.set_item("state", self.state)?;
        d.set_item("stable", self.stable)?;
        d.set_item("eigenvalues", self.eigenvalues.clone())?;
        d.set_item("valid", self.valid)?;
        d.set_item("violations", self.violations.clone())?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        let psi = self.psi.map_or("None".to_string(), |p| format!("{p:.4}"));
        format!(
            "Equilibrium(y={:.4}, theta1={:.4}, theta2={:.4}, psi={psi}, state={:?}, stable={}, valid={}, violations={:?})",
            self.y,
            self.theta1,
            self.theta2,
            self.state,
            py_bool(self.stable),
            py_bool(self.valid),
            self.violations
        )
    }
}

pub(crate) fn py_bool(b: bool) -> &'static str {
    if b { "True" } else { "False" }
}
