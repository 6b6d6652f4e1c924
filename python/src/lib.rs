//! `stablegrasp._core`: the Python bindings of the stablegrasp library (PyO3, abi3).
//!
//! Every number comes from the Rust library: a `Design` wraps [`stablegrasp::Design`]
//! built through [`stablegrasp::RawDesign`] (so validation and messages are the command
//! line's), `equilibria()` is [`find_equilibria`] reported as `equilibria --json` reports it
//! ([`stablegrasp::output::report::EquilibriumJson`]), and the analyses are the library's
//! `analyses` functions. The Python side (`stablegrasp/__init__.py`) only turns buffers into
//! numpy arrays.
//!
//! - `convert`: keyword arguments to design values, numbers to numpy arrays, grids;
//! - `design`, `general`: the paper's finger and the general one;
//! - `equilibrium`, `pullout`: what the analyses return;
//! - `sweep`: many designs at once, with the GIL released.
//!
//! Numbers cross the boundary as native-endian `float64` buffers (`bytes`), which numpy reads
//! without a copy per element and which the abi3 stable ABI allows.

// `!(x <= y)` is deliberate, as in the library: it is true when x is NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod convert;
mod design;
mod equilibrium;
mod general;
mod pullout;
mod sweep;

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use stablegrasp::find_equilibria;

use crate::design::Design;
use crate::equilibrium::Equilibrium;
use crate::general::GeneralDesign;
use crate::pullout::Pullout;
use crate::sweep::{_sweep, sweep_reasons};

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
