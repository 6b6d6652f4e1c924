//! `Design`: the paper's finger and object, with every analysis of the library as a method.

use std::path::PathBuf;

use pyo3::basic::CompareOp;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyTuple};

use stablegrasp::analyses::landscape::{LandscapeOptions, try_landscape};
use stablegrasp::analyses::limits::{LimitsOptions, default_scan, try_limits};
use stablegrasp::analyses::map::{MapOptions, try_map};
use stablegrasp::analyses::pullout::{PulloutOptions, try_pullout};
use stablegrasp::finger::equilibrium::{Reason, Verdict};
use stablegrasp::general::equilibria::beyond_closed_form;
use stablegrasp::output::report::{EquilibriumJson, beyond_closed_form_json};
use stablegrasp::output::reports::LimitsReport;
use stablegrasp::output::write::Report;
use stablegrasp::{Param, RawDesign, Value, find_equilibria};

use crate::convert::{
    apply_keywords, array_f64, array_str, f64_vec, grid_of, grid_tuple, json_object,
    keyword_origin, repr, value_object,
};
use crate::equilibrium::Equilibrium;
use crate::general::GeneralDesign;
use crate::pullout::{Pullout, pullout_options};
use crate::{design_error, option_error};

/// A finger design with its object (the paper's parameters, Table I). Keyword arguments are the
/// paper's symbols or the descriptive names of design files (`Rph=140`, `theta2_ml=0.78`,
/// `Robj=40`, `Rph=math.inf` for a straight phalanx, `theta2_ml=None` for no mechanical limit,
/// `ratio=0.3` for r2/r1); the others keep the default, the finger of Fig. 5. Units: mm, N, rad,
/// N·mm/rad. Immutable: `replace` makes a changed copy.
#[pyclass(frozen, module = "stablegrasp", name = "Design")]
pub(crate) struct Design {
    pub(crate) inner: stablegrasp::Design,
}

impl Design {
    pub(crate) fn build(raw: &RawDesign) -> PyResult<Design> {
        let inner = stablegrasp::Design::try_from(raw).map_err(design_error)?;
        Ok(Design { inner })
    }

    /// This design's values as raw keyword values (r1 left out when `skip_r1`, so that a change
    /// of the pulley ratio can set it).
    pub(crate) fn raw_values(&self, skip_r1: bool) -> RawDesign {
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

    pub(crate) fn values_key(&self) -> Vec<u64> {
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
pub(crate) fn is_general(text: &str) -> bool {
    text.lines()
        .any(|l| l.trim_start().starts_with("[[phalanx]]"))
}

/// The text and the path (for messages) of `path_or_text`: a path (`str` without `=` or a
/// newline, or `os.PathLike`) is read, anything else is TOML text.
pub(crate) fn toml_source(obj: &Bound<'_, PyAny>) -> PyResult<(PathBuf, String)> {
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

    /// Every equilibrium in the physical domain, by increasing y, as `equilibria --json` lists
    /// them: those of the paper's closed form (the distal profile the only contact, free or
    /// against the limit, Eqs. 9-16; stability from the Hessian, Eq. 8) and, unless
    /// `other_contacts=False`, the general model's others (`state` `"corner"`, `"power"`).
    #[pyo3(signature = (other_contacts = true))]
    fn equilibria(&self, other_contacts: bool) -> Vec<Equilibrium> {
        let closed = find_equilibria(&self.inner);
        let mut all: Vec<Equilibrium> = closed
            .iter()
            .map(|e| Equilibrium::new(EquilibriumJson::from(e), &e.hessian))
            .collect();
        if other_contacts {
            all.extend(
                beyond_closed_form(&self.inner)
                    .iter()
                    .map(|e| Equilibrium::new(beyond_closed_form_json(&self.inner, e), &e.hessian)),
            );
            all.sort_by(|a, b| a.y.total_cmp(&b.y));
        }
        all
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
        Pullout::new(py, &run)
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
            metric: None,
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
