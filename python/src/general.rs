//! `GeneralDesign`: a general finger (GENERAL.md) read from TOML.

use std::path::{Path, PathBuf};

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use stablegrasp::general::design::{GeneralDesign as RustGeneral, RawGeneral};
use stablegrasp::general::report::general_report;

use crate::convert::json_object;
use crate::design_error;

/// A general finger (GENERAL.md: M phalanges, contact profiles, actuation, bounds), read from a
/// TOML design file with `Design.from_toml`.
#[pyclass(frozen, module = "stablegrasp", name = "GeneralDesign")]
pub(crate) struct GeneralDesign {
    inner: RustGeneral,
    text: String,
    path: PathBuf,
}

impl GeneralDesign {
    pub(crate) fn parse(path: &Path, text: &str) -> PyResult<GeneralDesign> {
        let raw = RawGeneral::from_toml(path, text).map_err(design_error)?;
        let inner = RustGeneral::try_from(&raw).map_err(design_error)?;
        Ok(GeneralDesign {
            inner,
            text: text.to_string(),
            path: path.to_path_buf(),
        })
    }
}

#[pymethods]
impl GeneralDesign {
    #[new]
    fn py_new(text: &str) -> PyResult<GeneralDesign> {
        GeneralDesign::parse(Path::new("<string>"), text)
    }

    /// Every symmetric equilibrium, as dicts with the keys of `stablegrasp equilibria --json`
    /// for a general design (`y`, `angles`, `contacts`, `limits`, `stable`, `valid`, ...).
    fn equilibria<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let report = general_report(&self.inner);
        let text = serde_json::to_string(&report.equilibria)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        json_object(py, &text)
    }

    /// The design with the design file's keys, as `equilibria --json`'s `design`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = self.inner.to_json().to_string();
        json_object(py, &text)
    }

    /// The TOML text it was read from.
    fn to_toml(&self) -> String {
        self.text.clone()
    }

    fn __repr__(&self) -> String {
        format!(
            "GeneralDesign({} phalanges, from {})",
            self.inner.m(),
            self.path.display()
        )
    }

    fn __getnewargs__(&self) -> (String,) {
        (self.text.clone(),)
    }
}
