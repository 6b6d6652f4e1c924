//! `stablegrasp._core`: the Python bindings of the stablegrasp library (PyO3, abi3).
//!
//! Every number comes from the Rust library: a [`Design`] wraps [`stablegrasp::Design`] built
//! through [`RawDesign`] (so validation and messages are the command line's), `equilibria()`
//! is [`find_equilibria`] reported as `equilibria --json` reports it
//! ([`EquilibriumJson`]), and the analyses are the library's `analyses` functions. The Python
//! side (`stablegrasp/__init__.py`) only turns buffers into numpy arrays.
//!
//! Numbers cross the boundary as native-endian `float64` buffers (`bytes`), which numpy reads
//! without a copy per element and which the abi3 stable ABI allows.

// `!(x <= y)` is deliberate, as in the library: it is true when x is NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::path::{Path, PathBuf};

use pyo3::basic::CompareOp;
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyByteArray, PyBytes, PyDict, PyFloat, PyList, PyString, PyTuple};

use stablegrasp::analyses::landscape::{LandscapeOptions, try_landscape};
use stablegrasp::analyses::limits::{LimitsOptions, default_scan, try_limits};
use stablegrasp::analyses::map::{MapOptions, try_map};
use stablegrasp::analyses::pullout::{PulloutOptions, try_pullout};
use stablegrasp::analyses::sweep::outcomes;
use stablegrasp::finger::equilibrium::{Reason, Verdict, Violation};
use stablegrasp::general::design::{GeneralDesign as RustGeneral, RawGeneral};
use stablegrasp::general::report::general_report;
use stablegrasp::numerics::range::GridRange;
use stablegrasp::output::report::EquilibriumJson;
use stablegrasp::output::reports::LimitsReport;
use stablegrasp::output::write::Report;
use stablegrasp::{Origin, Param, RawDesign, Value, find_equilibria};

create_exception!(
    _core,
    DesignError,
    PyValueError,
    "A design, a value or an option the model cannot take; the message is the command line's, naming the value and where it came from."
);

/// A library error as a Python `DesignError` with the command line's message.
fn design_error(e: stablegrasp::Error) -> PyErr {
    DesignError::new_err(e.to_string())
}

/// A `DesignError` for a bad option of an analysis, worded as the library words them.
fn option_error(option: &str, value: String, reason: &str) -> PyErr {
    design_error(stablegrasp::Error::InvalidOption {
        option: option.to_string(),
        value,
        reason: reason.to_string(),
    })
}

// ---------------------------------------------------------------------------------------------
// Design values from Python objects
// ---------------------------------------------------------------------------------------------

/// Where a keyword argument came from, for messages: `keyword argument Rph=nan`.
fn keyword_origin(key: &str, shown: &str) -> Origin {
    Origin::Flag {
        flag: "keyword argument".to_string(),
        arg: format!("{key}={shown}"),
    }
}

/// One keyword argument's value: a number (int, float, numpy scalar), `None` (no mechanical
/// limit) or a string as on the command line (`"inf"`, `"none"`, `"140"`).
fn read_value(
    key: &str,
    obj: &Bound<'_, PyAny>,
    origin: &Origin,
) -> Result<Value, stablegrasp::Error> {
    let shown = || {
        obj.repr()
            .map_or_else(|_| "?".to_string(), |r| r.to_string())
    };
    let bad = |reason: &str| stablegrasp::Error::BadValue {
        key: key.to_string(),
        value: shown(),
        origin: origin.clone(),
        reason: reason.to_string(),
    };
    if obj.is_none() {
        return Ok(Value::None);
    }
    if obj.is_instance_of::<PyBool>() {
        return Err(bad("expected a number, `inf` or `none`, not a bool"));
    }
    if let Ok(text) = obj.cast::<PyString>() {
        let text = text.to_string();
        return Value::parse(&text).map_err(|reason| bad(&reason));
    }
    match obj.extract::<f64>() {
        Ok(x) => Ok(Value::Number(x)),
        Err(_) => {
            let kind = obj
                .get_type()
                .name()
                .map_or_else(|_| "?".to_string(), |n| n.to_string());
            Err(bad(&format!(
                "expected a number, `inf` or `none`, not {kind}"
            )))
        }
    }
}

/// The parameter a key names, or the command line's unknown-key error.
fn param_of(key: &str, origin: &Origin) -> Result<Param, stablegrasp::Error> {
    Param::from_key(key).ok_or_else(|| stablegrasp::Error::UnknownKey {
        key: key.to_string(),
        origin: origin.clone(),
        known: Param::known_keys(),
    })
}

/// Apply keyword arguments to raw values, each with its own origin.
fn apply_keywords(raw: &mut RawDesign, params: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
    let Some(params) = params else { return Ok(()) };
    for (key, obj) in params.iter() {
        let key: String = key.extract()?;
        let shown = obj
            .repr()
            .map_or_else(|_| "?".to_string(), |r| r.to_string());
        let origin = keyword_origin(&key, &shown);
        let param = param_of(&key, &origin).map_err(design_error)?;
        let value = read_value(&key, &obj, &origin).map_err(design_error)?;
        raw.set(param, value, origin);
    }
    Ok(())
}

/// The value of a parameter as Python sees it: a float (`inf` for a straight phalanx) or
/// `None` for an absent mechanical limit.
fn value_object<'py>(py: Python<'py>, v: Value) -> Bound<'py, PyAny> {
    match v {
        Value::Number(x) => PyFloat::new(py, x).into_any(),
        Value::None => py.None().into_bound(py),
    }
}

// ---------------------------------------------------------------------------------------------
// numpy arrays
// ---------------------------------------------------------------------------------------------

/// A numpy float64 array holding `values` (writable, owning its memory), reshaped to `shape`.
fn array_f64<'py>(py: Python<'py>, values: &[f64], shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
    let bytes: Vec<u8> = values.iter().flat_map(|x| x.to_ne_bytes()).collect();
    let buffer = PyByteArray::new(py, &bytes);
    let np = py.import("numpy")?;
    let array = np.call_method1("frombuffer", (buffer, "float64"))?;
    array.call_method1("reshape", (PyTuple::new(py, shape)?,))
}

/// A numpy array of strings (`<U` dtype), reshaped to `shape`.
fn array_str<'py>(
    py: Python<'py>,
    values: &[&str],
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    let np = py.import("numpy")?;
    let array = np.call_method1("array", (PyList::new(py, values)?, "str"))?;
    array.call_method1("reshape", (PyTuple::new(py, shape)?,))
}

/// The values of a 1-D sequence (list, tuple or numpy array) as f64.
fn f64_vec(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<f64>> {
    let np = obj.py().import("numpy")?;
    let array = np
        .call_method1("asarray", (obj, "float64"))
        .map_err(|_| option_error(what, repr(obj), "must be a 1-D sequence of numbers"))?;
    let ndim: usize = array.getattr("ndim")?.extract()?;
    if ndim != 1 {
        return Err(option_error(
            what,
            repr(obj),
            "must be a 1-D sequence of numbers",
        ));
    }
    array.call_method0("tolist")?.extract()
}

fn repr(obj: &Bound<'_, PyAny>) -> String {
    obj.repr()
        .map_or_else(|_| "?".to_string(), |r| r.to_string())
}

/// A parsed JSON text as Python objects (`json.loads`): the command line's JSON, verbatim.
fn json_object<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// The evenly spaced range `values` stands for, as the library's `FROM:TO:N` grid, checked
/// like the command line's. `values` must be increasing and evenly spaced (`numpy.linspace`).
fn grid_of(what: &str, values: &[f64]) -> PyResult<GridRange> {
    let shown = || format!("{values:?}");
    if values.len() < 2 {
        return Err(option_error(what, shown(), "needs at least 2 values"));
    }
    let (from, to, n) = (values[0], values[values.len() - 1], values.len());
    let grid = GridRange::parse(what, &format!("{from}:{to}:{n}"), n).map_err(design_error)?;
    check_even(what, values, &grid.values())?;
    Ok(grid)
}

/// Refuse values that are not the evenly spaced `expected` (within 1e-9 of the spacing).
fn check_even(what: &str, values: &[f64], expected: &[f64]) -> PyResult<()> {
    let spacing = if values.len() > 1 {
        (values[1] - values[0]).abs()
    } else {
        1.0
    };
    let uneven = values.len() != expected.len()
        || values
            .iter()
            .zip(expected)
            .any(|(a, b)| !((a - b).abs() <= 1e-9 * spacing));
    if uneven {
        return Err(option_error(
            what,
            format!("{values:?}"),
            "must be evenly spaced and ordered (e.g. numpy.linspace or numpy.arange)",
        ));
    }
    Ok(())
}

/// A `(from, to, points)` tuple as the library's grid, checked like `FROM:TO:N`.
fn grid_tuple(what: &str, t: (f64, f64, usize)) -> PyResult<GridRange> {
    GridRange::parse(what, &format!("{}:{}:{}", t.0, t.1, t.2), t.2).map_err(design_error)
}

// ---------------------------------------------------------------------------------------------
// Equilibrium
// ---------------------------------------------------------------------------------------------

/// One equilibrium of finger and object, with the fields of `stablegrasp equilibria --json`.
#[pyclass(frozen, module = "stablegrasp", name = "Equilibrium")]
struct Equilibrium {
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
    fn new(e: &stablegrasp::Equilibrium) -> Equilibrium {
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

fn py_bool(b: bool) -> &'static str {
    if b { "True" } else { "False" }
}

// ---------------------------------------------------------------------------------------------
// Pull-out
// ---------------------------------------------------------------------------------------------

/// A quasi-static pull-out run (Section II.D): numpy arrays per sample, and the run's zero
/// crossings and snaps as in `stablegrasp pullout --json`.
#[pyclass(frozen, module = "stablegrasp", name = "Pullout")]
struct Pullout {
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
    /// `free`, `limit`, `beyond_tip` or `no_contact` per sample.
    #[pyo3(get)]
    state: Py<PyAny>,
    /// Zero crossings of the force on the phalanx: dicts `{"y", "stable"}`.
    #[pyo3(get)]
    crossings: Py<PyAny>,
    /// Snaps of the finger: dicts `{"y", "theta1_before", "theta1_after"}`.
    #[pyo3(get)]
    snaps: Py<PyAny>,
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
fn pullout_options(ys: &[f64]) -> PyResult<PulloutOptions> {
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

// ---------------------------------------------------------------------------------------------
// Design
// ---------------------------------------------------------------------------------------------

/// A finger design with its object (the paper's parameters, Table I). Keyword arguments are the
/// paper's symbols or the descriptive names of design files (`Rph=140`, `theta2_ml=0.78`,
/// `Robj=40`, `Rph=math.inf` for a straight phalanx, `theta2_ml=None` for no mechanical limit,
/// `ratio=0.3` for r2/r1); the others keep the default, the finger of Fig. 5. Units: mm, N, rad,
/// N·mm/rad. Immutable: `replace` makes a changed copy.
#[pyclass(frozen, module = "stablegrasp", name = "Design")]
struct Design {
    inner: stablegrasp::Design,
}

impl Design {
    fn build(raw: &RawDesign) -> PyResult<Design> {
        let inner = stablegrasp::Design::try_from(raw).map_err(design_error)?;
        Ok(Design { inner })
    }

    /// This design's values as raw keyword values (r1 left out when `skip_r1`, so that a change
    /// of the pulley ratio can set it).
    fn raw_values(&self, skip_r1: bool) -> RawDesign {
        let mut raw = RawDesign::default();
        for p in Param::ALL {
            if skip_r1 && p == Param::R1 {
                continue;
            }
            let v = self.inner.value(p);
            raw.set(p, v, keyword_origin(p.symbol(), &v.to_string()));
        }
        raw
    }

    fn values_key(&self) -> Vec<u64> {
        Param::ALL
            .iter()
            .map(|&p| match self.inner.value(p) {
                Value::Number(x) => x.to_bits(),
                // No f64 has this bit pattern as a design value (it is a NaN).
                Value::None => u64::MAX,
            })
            .collect()
    }
}

/// Whether TOML text is the general form of GENERAL.md (`[[phalanx]]` tables), the rule of
/// `stablegrasp equilibria --design`.
fn is_general(text: &str) -> bool {
    text.lines()
        .any(|l| l.trim_start().starts_with("[[phalanx]]"))
}

/// The text and the path (for messages) of `path_or_text`: a path (`str` without `=` or a
/// newline, or `os.PathLike`) is read, anything else is TOML text.
fn toml_source(obj: &Bound<'_, PyAny>) -> PyResult<(PathBuf, String)> {
    let py = obj.py();
    let is_pathlike = obj.is_instance(&py.import("os")?.getattr("PathLike")?)?;
    let text: Option<String> = if is_pathlike {
        None
    } else {
        let s: String = obj.extract().map_err(|_| {
            option_error(
                "path_or_text",
                repr(obj),
                "must be a path or the text of a TOML design file",
            )
        })?;
        (s.contains('=') || s.contains('\n')).then_some(s)
    };
    match text {
        Some(t) => Ok((PathBuf::from("<string>"), t)),
        None => {
            let path: PathBuf = py.import("os")?.call_method1("fspath", (obj,))?.extract()?;
            let text = std::fs::read_to_string(&path).map_err(|source| {
                design_error(stablegrasp::Error::ReadFile {
                    path: path.clone(),
                    source,
                })
            })?;
            Ok((path, text))
        }
    }
}

#[pymethods]
impl Design {
    #[new]
    #[pyo3(signature = (**params))]
    fn py_new(params: Option<&Bound<'_, PyDict>>) -> PyResult<Design> {
        let mut raw = RawDesign::default();
        apply_keywords(&mut raw, params)?;
        Design::build(&raw)
    }

    /// Read a TOML design file (a path) or its text: the paper's flat parameters (as
    /// `stablegrasp --design`), or the general form of GENERAL.md (`[[phalanx]]` tables), which
    /// gives a `GeneralDesign`.
    #[staticmethod]
    fn from_toml(py: Python<'_>, path_or_text: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let (path, text) = toml_source(path_or_text)?;
        if is_general(&text) {
            let g = GeneralDesign::parse(&path, &text)?;
            return Ok(Py::new(py, g)?.into_any());
        }
        let mut raw = RawDesign::default();
        raw.apply_toml(&path, &text).map_err(design_error)?;
        Ok(Py::new(py, Design::build(&raw)?)?.into_any())
    }

    /// A copy with some parameters changed (the same keywords as `Design(...)`), checked anew.
    #[pyo3(signature = (**changes))]
    fn replace(&self, changes: Option<&Bound<'_, PyDict>>) -> PyResult<Design> {
        let sets_ratio = changes.is_some_and(|c| {
            c.keys().iter().any(|k| {
                k.extract::<String>()
                    .is_ok_and(|k| Param::from_key(&k) == Some(Param::Ratio))
            })
        });
        let sets_r1 = changes.is_some_and(|c| {
            c.keys().iter().any(|k| {
                k.extract::<String>()
                    .is_ok_and(|k| Param::from_key(&k) == Some(Param::R1))
            })
        });
        let mut raw = self.raw_values(sets_ratio && !sets_r1);
        apply_keywords(&mut raw, changes)?;
        Design::build(&raw)
    }

    /// The design as a TOML design file that `from_toml` and `stablegrasp --design` read back
    /// to the same values (`"inf"` for a straight phalanx, `"none"` without a limit).
    fn to_toml(&self) -> String {
        let mut s = String::new();
        for p in Param::ALL {
            let v = match self.inner.value(p) {
                Value::Number(x) if x.is_infinite() => "\"inf\"".to_string(),
                Value::Number(x) => format!("{x:?}"),
                Value::None => "\"none\"".to_string(),
            };
            s.push_str(&format!("{} = {v}\n", p.symbol()));
        }
        s
    }

    /// Every parameter by its symbol (the keys of `equilibria --json`'s `design`), with
    /// `math.inf` for a straight phalanx's Rph and `None` for an absent θ2ML.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for p in Param::ALL {
            d.set_item(p.symbol(), value_object(py, self.inner.value(p)))?;
        }
        Ok(d)
    }

    /// L0: half the palm width (mm).
    #[getter(L0)]
    fn l0(&self) -> f64 {
        self.inner.l0()
    }
    /// L1: proximal phalanx length (mm).
    #[getter(L1)]
    fn l1(&self) -> f64 {
        self.inner.l1()
    }
    /// L2: distal phalanx length (mm).
    #[getter(L2)]
    fn l2(&self) -> f64 {
        self.inner.l2()
    }
    /// r1: proximal pulley radius (mm).
    #[getter]
    fn r1(&self) -> f64 {
        self.inner.r1()
    }
    /// r2: distal pulley radius (mm).
    #[getter]
    fn r2(&self) -> f64 {
        self.inner.r2()
    }
    /// r2/r1: the pulley ratio.
    #[getter]
    fn ratio(&self) -> f64 {
        self.inner.r2() / self.inner.r1()
    }
    /// d: thickness offset of the distal contact surface (mm).
    #[getter]
    fn d(&self) -> f64 {
        self.inner.d()
    }
    /// Rph: radius of the concave distal phalanx (mm), `inf` for a straight one.
    #[getter(Rph)]
    fn rph(&self) -> f64 {
        match self.inner.value(Param::Rph) {
            Value::Number(x) => x,
            Value::None => f64::INFINITY,
        }
    }
    /// θ2ML: mechanical limit of the distal joint (rad), `None` without one.
    #[getter]
    fn theta2_ml(&self) -> Option<f64> {
        self.inner.limit()
    }
    /// K: torsion spring stiffness (N·mm/rad).
    #[getter(K)]
    fn k(&self) -> f64 {
        self.inner.k()
    }
    /// θ20: spring rest angle (rad).
    #[getter]
    fn theta2_0(&self) -> f64 {
        self.inner.theta2_0()
    }
    /// Fa: actuation cable tension (N).
    #[getter(Fa)]
    fn fa(&self) -> f64 {
        self.inner.fa()
    }
    /// Robj: object radius (mm).
    #[getter(Robj)]
    fn robj(&self) -> f64 {
        self.inner.robj()
    }

    /// Every equilibrium in the physical domain, by increasing y (free and against the limit,
    /// Eqs. 9-16; stability from the Hessian, Eq. 8).
    fn equilibria(&self) -> Vec<Equilibrium> {
        find_equilibria(&self.inner)
            .iter()
            .map(Equilibrium::new)
            .collect()
    }

    /// Whether there is a stable precision grasp: `{"stable_grasp", "y", "reason"}` as in
    /// `equilibria --json`'s `verdict`.
    fn verdict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let v = Verdict::of(&self.inner, &find_equilibria(&self.inner));
        let d = PyDict::new(py);
        d.set_item("stable_grasp", v.stable_grasp)?;
        d.set_item("y", v.y)?;
        d.set_item("reason", v.reason.map(Reason::name))?;
        Ok(d)
    }

    /// The quasi-static pull-out run (Section II.D) over evenly spaced positions `y` (mm,
    /// increasing pulls out, decreasing pushes in), or `start`, `stop`, `step` (default 40 to
    /// 200 mm by 0.5 mm, as Figs. 7-9).
    #[pyo3(signature = (y = None, *, start = None, stop = None, step = None))]
    fn pullout(
        &self,
        py: Python<'_>,
        y: Option<&Bound<'_, PyAny>>,
        start: Option<f64>,
        stop: Option<f64>,
        step: Option<f64>,
    ) -> PyResult<Pullout> {
        let opts = match y {
            Some(y) => {
                if start.is_some() || stop.is_some() || step.is_some() {
                    return Err(option_error(
                        "y",
                        repr(y),
                        "give the positions or start/stop/step, not both",
                    ));
                }
                pullout_options(&f64_vec(y, "y")?)?
            }
            None => {
                let d = PulloutOptions::default();
                PulloutOptions {
                    from: start.unwrap_or(d.from),
                    to: stop.unwrap_or(d.to),
                    step: step.unwrap_or(d.step),
                    reverse: false,
                }
            }
        };
        let f = &self.inner;
        let run = py.detach(|| try_pullout(f, &opts)).map_err(design_error)?;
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

    /// The potential energy V (Eq. 15, N·mm) over the grid of evenly spaced object positions
    /// `y` (mm) and proximal angles `theta1` (rad): a 2-D array of shape
    /// `(len(theta1), len(y))`, one row per θ1 as `landscape --json`, NaN where the object
    /// cannot touch the phalanx.
    fn landscape<'py>(
        &self,
        py: Python<'py>,
        y: &Bound<'py, PyAny>,
        theta1: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let gy = grid_of("y", &f64_vec(y, "y")?)?;
        let gt = grid_of("theta1", &f64_vec(theta1, "theta1")?)?;
        let opts = LandscapeOptions {
            y_from: gy.from,
            y_to: gy.to,
            y_points: gy.points,
            theta1_from: gt.from,
            theta1_to: gt.to,
            theta1_points: gt.points,
        };
        let f = &self.inner;
        let l = py
            .detach(|| try_landscape(f, &opts, &|_| {}))
            .map_err(design_error)?;
        array_f64(py, &l.energy, &[gt.points, gy.points])
    }

    /// For each value of `over` (a `(from, to, points)` range) and each object, the intervals of
    /// `param` with a stable precision grasp, each end with its reason: the dict of
    /// `stablegrasp limits --json` (Figs. 11-12). `scan` is the `(from, to, points)` range
    /// scanned for `param` (default: Table I's, 64 points); ends are bisected to `tolerance`.
    #[pyo3(signature = (param, over, over_range, *, objects = vec![20.0, 40.0, 55.0], scan = None, tolerance = 1e-6))]
    #[allow(clippy::too_many_arguments)]
    fn limits<'py>(
        &self,
        py: Python<'py>,
        param: &str,
        over: &str,
        over_range: (f64, f64, usize),
        objects: Vec<f64>,
        scan: Option<(f64, f64, usize)>,
        tolerance: f64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let param = param.parse::<Param>().map_err(design_error)?;
        let over_param = over.parse::<Param>().map_err(design_error)?;
        let scan = match scan {
            Some(t) => grid_tuple("scan", t)?,
            None => default_scan(param, &self.inner),
        };
        let opts = LimitsOptions {
            param,
            scan,
            over: over_param,
            over_range: grid_tuple("over_range", over_range)?,
            objects,
            tolerance,
        };
        let f = &self.inner;
        let rows = py
            .detach(|| try_limits(f, &opts, &|| {}))
            .map_err(design_error)?;
        let mut out = Vec::new();
        LimitsReport {
            options: &opts,
            rows: &rows,
        }
        .write_json(&mut out)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
        json_object(py, &String::from_utf8_lossy(&out))
    }

    /// Every design of the grid over `x` and `y` (parameters, each with a `(from, to, points)`
    /// range) classified as `stablegrasp map` does: a dict of 2-D arrays of shape
    /// `(y_points, x_points)`: `class` (strings), `grasp_y`, `stiffness`, `tip_margin`,
    /// `limit_margin`, `contact_force`, `limit_clearance` (NaN where absent), with `x_values`,
    /// `y_values` and the parameter names `x`, `y`.
    fn map<'py>(
        &self,
        py: Python<'py>,
        x: &str,
        x_range: (f64, f64, usize),
        y: &str,
        y_range: (f64, f64, usize),
    ) -> PyResult<Bound<'py, PyDict>> {
        let (px, py_param) = (
            x.parse::<Param>().map_err(design_error)?,
            y.parse::<Param>().map_err(design_error)?,
        );
        let (gx, gy) = (
            grid_tuple("x_range", x_range)?,
            grid_tuple("y_range", y_range)?,
        );
        let opts = MapOptions {
            x: (px, gx),
            y: (py_param, gy),
        };
        let f = &self.inner;
        let cells = py
            .detach(|| try_map(f, &opts, &|| {}))
            .map_err(design_error)?;
        let shape = [gy.points, gx.points];
        let d = PyDict::new(py);
        d.set_item("x", px.symbol())?;
        d.set_item("y", py_param.symbol())?;
        d.set_item("x_values", array_f64(py, &gx.values(), &[gx.points])?)?;
        d.set_item("y_values", array_f64(py, &gy.values(), &[gy.points])?)?;
        let classes: Vec<&str> = cells.iter().map(|c| c.class.name()).collect();
        d.set_item("class", array_str(py, &classes, &shape)?)?;
        type Field = fn(&stablegrasp::analyses::map::Cell) -> Option<f64>;
        let fields: [(&str, Field); 6] = [
            ("grasp_y", |c| c.grasp_y),
            ("stiffness", |c| c.stiffness),
            ("tip_margin", |c| c.tip_margin),
            ("limit_margin", |c| c.limit_margin),
            ("contact_force", |c| c.contact_force),
            ("limit_clearance", |c| c.limit_clearance),
        ];
        for (name, get) in fields {
            let v: Vec<f64> = cells.iter().map(|c| get(c).unwrap_or(f64::NAN)).collect();
            d.set_item(name, array_f64(py, &v, &shape)?)?;
        }
        Ok(d)
    }

    fn __repr__(&self) -> String {
        let items: Vec<String> = Param::ALL
            .iter()
            .map(|&p| {
                let v = match self.inner.value(p) {
                    Value::Number(x) if x.is_infinite() => "inf".to_string(),
                    Value::Number(x) => format!("{x:?}"),
                    Value::None => "None".to_string(),
                };
                format!("{}={v}", p.symbol())
            })
            .collect();
        format!("Design({})", items.join(", "))
    }

    fn __richcmp__(&self, other: &Bound<'_, PyAny>, op: CompareOp) -> Py<PyAny> {
        let py = other.py();
        let Ok(other) = other.cast::<Design>() else {
            return py.NotImplemented();
        };
        let same = self.values_key() == other.get().values_key();
        match op {
            CompareOp::Eq => PyBool::new(py, same).to_owned().into_any().unbind(),
            CompareOp::Ne => PyBool::new(py, !same).to_owned().into_any().unbind(),
            _ => py.NotImplemented(),
        }
    }

    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        self.values_key().hash(&mut h);
        h.finish()
    }

    /// Pickling: the design is rebuilt from its keyword arguments.
    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
        Ok((PyTuple::empty(py), self.to_dict(py)?))
    }
}

// ---------------------------------------------------------------------------------------------
// General designs
// ---------------------------------------------------------------------------------------------

/// A general finger (GENERAL.md: M phalanges, contact profiles, actuation, bounds), read from a
/// TOML design file with `Design.from_toml`.
#[pyclass(frozen, module = "stablegrasp", name = "GeneralDesign")]
struct GeneralDesign {
    inner: RustGeneral,
    text: String,
    path: PathBuf,
}

impl GeneralDesign {
    fn parse(path: &Path, text: &str) -> PyResult<GeneralDesign> {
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

// ---------------------------------------------------------------------------------------------
// Sweeps
// ---------------------------------------------------------------------------------------------

/// Every reason a sweep reports, by code: 0 is "" (a stable grasp exists).
fn reasons() -> [Option<Reason>; 10] {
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
fn reason_code(r: Option<Reason>) -> u8 {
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
fn sweep_reasons() -> Vec<&'static str> {
    reasons()
        .iter()
        .map(|r| r.map_or("", Reason::name))
        .collect()
}

/// The buffers of a sweep: count, stable_y, stiffness, reason codes.
type SweepBuffers<'py> = (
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
fn _sweep<'py>(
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

/// Benchmark helper: the mean time of one [`find_equilibria`] call on `design` in Rust
/// (seconds), over `repeats` calls, for `python/bench.py` to subtract from `equilibria()`'s.
#[pyfunction]
fn _rust_equilibria_seconds(py: Python<'_>, design: &Design, repeats: usize) -> f64 {
    let f = &design.inner;
    py.detach(|| {
        let start = std::time::Instant::now();
        for _ in 0..repeats {
            std::hint::black_box(find_equilibria(std::hint::black_box(f)));
        }
        start.elapsed().as_secs_f64() / repeats.max(1) as f64
    })
}

/// The native module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("DesignError", m.py().get_type::<DesignError>())?;
    m.add_class::<Design>()?;
    m.add_class::<GeneralDesign>()?;
    m.add_class::<Equilibrium>()?;
    m.add_class::<Pullout>()?;
    m.add_function(wrap_pyfunction!(sweep_reasons, m)?)?;
    m.add_function(wrap_pyfunction!(_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(_rust_equilibria_seconds, m)?)?;
    Ok(())
}
