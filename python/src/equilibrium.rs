//! `Equilibrium`: one equilibrium with the fields of `stablegrasp equilibria --json`.

use pyo3::prelude::*;
use pyo3::types::PyDict;

use stablegrasp::finger::stability::Hessian;
use stablegrasp::output::report::EquilibriumJson;

/// One equilibrium of finger and object, with the fields of `stablegrasp equilibria --json`.
#[pyclass(frozen, module = "stablegrasp", name = "Equilibrium")]
pub(crate) struct Equilibrium {
    /// Object position Yobj (mm).
    #[pyo3(get)]
    pub(crate) y: f64,
    /// Proximal phalanx angle θ1 (rad).
    #[pyo3(get)]
    theta1: f64,
    /// Distal joint angle θ2 (rad).
    #[pyo3(get)]
    theta2: f64,
    /// Ψ (rad): where on the arc the object touches; `None` for a straight phalanx.
    #[pyo3(get)]
    psi: Option<f64>,
    /// Contact position along the distal phalanx from its joint (mm); `None` where the distal
    /// phalanx does not touch.
    #[pyo3(get)]
    contact: Option<f64>,
    /// Contact force F2 (N), positive when compressive; `None` where the distal phalanx does not
    /// touch.
    #[pyo3(get)]
    contact_force: Option<f64>,
    /// `"free"` (coordinates θ1, Y) or `"limit"` (θ2 = θ2ML, coordinate Y): the distal profile
    /// the only contact; `"corner"` (the distal end corner the only contact) or `"power"` (any
    /// other contacts), from the general model.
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
    /// Why it is not a valid grasp (`beyond_tip`, `leaves_limit`, ...).
    #[pyo3(get)]
    violations: Vec<String>,
    /// [θ1, θ2] (rad).
    #[pyo3(get)]
    angles: Vec<f64>,
    /// The touching contacts as (phalanx: 1 proximal, 2 distal, 0 palm; at: "profile" |
    /// "corner" | "palm"; position along the phalanx from its joint, mm; force, N).
    contacts: Vec<(usize, &'static str, f64, f64)>,
    /// `"precision"` (the distal phalanx the only contact) or `"power"`.
    #[pyo3(get)]
    grasp: &'static str,
    /// The Hessian of V in the state's coordinates, Y last (rows of N·mm/rad², N/rad, N/mm).
    #[pyo3(get)]
    hessian: Vec<Vec<f64>>,
    /// The object's stiffness along Y with the finger relaxed, 1 / (H⁻¹)_YY (N/mm).
    #[pyo3(get)]
    stiffness: f64,
}

impl Equilibrium {
    /// From one entry of `equilibria --json` and the Hessian it was judged by.
    pub(crate) fn new(j: EquilibriumJson, hessian: &Hessian) -> Equilibrium {
        let m = &hessian.matrix;
        Equilibrium {
            y: j.y,
            theta1: j.theta1,
            theta2: j.theta2,
            psi: j.psi,
            contact: j.contact,
            contact_force: j.contact_force,
            state: j.state,
            stable: j.stable,
            eigenvalues: j.eigenvalues,
            valid: j.valid,
            violations: j.violations,
            angles: j.angles,
            contacts: j
                .contacts
                .iter()
                .map(|c| (c.phalanx, c.at, c.position, c.force))
                .collect(),
            grasp: j.grasp,
            hessian: (0..m.nrows())
                .map(|i| (0..m.ncols()).map(|k| m[(i, k)]).collect())
                .collect(),
            stiffness: hessian.stiffness,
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
        d.set_item("angles", self.angles.clone())?;
        d.set_item("contacts", self.contacts(py)?)?;
        d.set_item("grasp", self.grasp)?;
        Ok(d)
    }

    /// The touching contacts: dicts with `phalanx` (1 proximal, 2 distal, 0 the palm), `at`
    /// (`"profile"` | `"corner"` | `"palm"`), `position` (mm along the phalanx from its joint)
    /// and `force` (N), as in `equilibria --json`.
    #[getter]
    fn contacts<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.contacts
            .iter()
            .map(|&(phalanx, at, position, force)| {
                let d = PyDict::new(py);
                d.set_item("phalanx", phalanx)?;
                d.set_item("at", at)?;
                d.set_item("position", position)?;
                d.set_item("force", force)?;
                Ok(d)
            })
            .collect()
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
