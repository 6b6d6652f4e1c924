//! Python objects to design values, numbers to numpy arrays, arrays to the library's grids.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyByteArray, PyDict, PyFloat, PyList, PyString, PyTuple};

use stablegrasp::numerics::range::GridRange;
use stablegrasp::{Origin, Param, RawDesign, Value};

use crate::{design_error, option_error};

/// Where a keyword argument came from, for messages: `keyword argument Rph=nan`.
pub(crate) fn keyword_origin(key: &str, shown: &str) -> Origin {
    Origin::Flag {
        flag: "keyword argument".to_string(),
        arg: format!("{key}={shown}"),
    }
}

/// One keyword argument's value: a number (int, float, numpy scalar), `None` (no mechanical
/// limit) or a string as on the command line (`"inf"`, `"none"`, `"140"`).
pub(crate) fn read_value(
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
pub(crate) fn param_of(key: &str, origin: &Origin) -> Result<Param, stablegrasp::Error> {
    Param::from_key(key).ok_or_else(|| stablegrasp::Error::UnknownKey {
        key: key.to_string(),
        origin: origin.clone(),
        known: Param::known_keys(),
    })
}

/// Apply keyword arguments to raw values, each with its own origin.
pub(crate) fn apply_keywords(
    raw: &mut RawDesign,
    params: Option<&Bound<'_, PyDict>>,
) -> PyResult<()> {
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
pub(crate) fn value_object<'py>(py: Python<'py>, v: Value) -> Bound<'py, PyAny> {
    match v {
        Value::Number(x) => PyFloat::new(py, x).into_any(),
        Value::None => py.None().into_bound(py),
    }
}

// ---------------------------------------------------------------------------------------------
// numpy arrays
// ---------------------------------------------------------------------------------------------

/// A numpy float64 array holding `values` (writable, owning its memory), reshaped to `shape`.
pub(crate) fn array_f64<'py>(
    py: Python<'py>,
    values: &[f64],
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    let bytes: Vec<u8> = values.iter().flat_map(|x| x.to_ne_bytes()).collect();
    let buffer = PyByteArray::new(py, &bytes);
    let np = py.import("numpy")?;
    let array = np.call_method1("frombuffer", (buffer, "float64"))?;
    array.call_method1("reshape", (PyTuple::new(py, shape)?,))
}

/// A numpy array of strings (`<U` dtype), reshaped to `shape`.
pub(crate) fn array_str<'py>(
    py: Python<'py>,
    values: &[&str],
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    let np = py.import("numpy")?;
    let array = np.call_method1("array", (PyList::new(py, values)?, "str"))?;
    array.call_method1("reshape", (PyTuple::new(py, shape)?,))
}

/// The values of a 1-D sequence (list, tuple or numpy array) as f64.
pub(crate) fn f64_vec(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<f64>> {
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

pub(crate) fn repr(obj: &Bound<'_, PyAny>) -> String {
    obj.repr()
        .map_or_else(|_| "?".to_string(), |r| r.to_string())
}

/// A parsed JSON text as Python objects (`json.loads`): the command line's JSON, verbatim.
pub(crate) fn json_object<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// The evenly spaced range `values` stands for, as the library's `FROM:TO:N` grid, checked
/// like the command line's. `values` must be increasing and evenly spaced (`numpy.linspace`).
pub(crate) fn grid_of(what: &str, values: &[f64]) -> PyResult<GridRange> {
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
pub(crate) fn check_even(what: &str, values: &[f64], expected: &[f64]) -> PyResult<()> {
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
pub(crate) fn grid_tuple(what: &str, t: (f64, f64, usize)) -> PyResult<GridRange> {
    GridRange::parse(what, &format!("{}:{}:{}", t.0, t.1, t.2), t.2).map_err(design_error)
}
