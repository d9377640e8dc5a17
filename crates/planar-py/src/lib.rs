//! `planar._planar`: the extension module behind the Python package
//! `planar` (python/planar/__init__.py re-exports it; the stubs are
//! python/planar/__init__.pyi; docs/python.md is the guide).
//!
//! Units are those of the Rust API: radians and the robot file's length
//! unit, everywhere (files keep their degrees; the loaders convert). Batches
//! are NumPy arrays of float64 in and out; the long ones run with the GIL
//! released, on all cores (rayon), their output in input order.
//!
//! Bad input is a Python exception, never a crash: `InvalidInputError` (a
//! `ValueError`) with the message the command line prints for the same
//! input, `TypeError` for arrays that are not numbers, `NoPathError` when a
//! valid scene has no plan.

use pyo3::exceptions::{PyException, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use numpy::{PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn};
use numpy::{PyUntypedArray, PyUntypedArrayMethods};

mod fk;
mod ik;
mod plan;
mod robot;
mod scene;
mod workspace;

pyo3::create_exception!(
    planar,
    InvalidInputError,
    PyValueError,
    "Invalid input: a file, field, argument or array that planar refuses; the message names it, as the command line's does."
);
pyo3::create_exception!(
    planar,
    NoPathError,
    PyException,
    "A valid scene without a plan: the goal out of reach or in collision, or no path found in the budget; the message says why and what to try."
);

/// Status code of a solved target (`IkResult.status`).
pub(crate) const OK: u8 = 0;
/// Status code of a target proven out of reach.
pub(crate) const UNREACHABLE: u8 = 1;
/// Status code of a target not solved (reachability undecided), and of a
/// target with a NaN or infinite value.
pub(crate) const FAILED: u8 = 2;

/// A message on one line, as the command line prints it.
pub(crate) fn one_line(message: &str) -> String {
    message.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// `InvalidInputError` with `message` on one line.
pub(crate) fn invalid(message: impl std::fmt::Display) -> PyErr {
    InvalidInputError::new_err(one_line(&message.to_string()))
}

/// `value` as a C-contiguous, aligned float64 array (ints and bools
/// converted; a list or tuple of numbers as NumPy reads it; a strided or
/// misaligned array copied). Refuses arrays of objects,
/// strings, bytes, complex numbers, dates and records with a `TypeError`
/// naming `name`.
pub(crate) fn float_array<'py>(
    value: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
    let py = value.py();
    let np = py.import("numpy")?;
    let as_array = np
        .call_method1("asarray", (value,))
        .map_err(|e| PyTypeError::new_err(format!("{name}: not an array of numbers ({e})")))?;
    let array = as_array
        .cast::<PyUntypedArray>()
        .map_err(|_| PyTypeError::new_err(format!("{name}: not an array of numbers")))?;
    let kind = array.dtype().kind();
    if !matches!(kind, b'f' | b'i' | b'u' | b'b') {
        let dtype = array
            .dtype()
            .str()
            .map(|s| s.to_string())
            .unwrap_or_default();
        return Err(PyTypeError::new_err(format!(
            "{name}: an array of numbers is needed, not of dtype {dtype}"
        )));
    }
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", np.getattr("float64")?)?;
    kwargs.set_item("requirements", ["C_CONTIGUOUS", "ALIGNED"])?;
    // `require` rather than `ascontiguousarray`, which makes a 0-d array
    // 1-d and keeps a misaligned buffer (as unpickled arrays may have).
    let converted = np.call_method("require", (&as_array,), Some(&kwargs))?;
    let typed = converted
        .cast_into::<PyArrayDyn<f64>>()
        .map_err(|_| PyTypeError::new_err(format!("{name}: cannot be read as float64")))?;
    Ok(typed.readonly())
}

/// The package's extension module.
#[pymodule]
fn _planar(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("InvalidInputError", py.get_type::<InvalidInputError>())?;
    m.add("NoPathError", py.get_type::<NoPathError>())?;
    m.add("OK", OK)?;
    m.add("UNREACHABLE", UNREACHABLE)?;
    m.add("FAILED", FAILED)?;
    m.add_class::<robot::PyRobot>()?;
    m.add_class::<ik::PyIkSolver>()?;
    m.add_class::<ik::IkResult>()?;
    m.add_class::<workspace::WorkspaceResult>()?;
    m.add_function(wrap_pyfunction!(workspace::workspace, m)?)?;
    m.add_class::<scene::PyScene>()?;
    m.add_class::<plan::PyPlan>()?;
    m.add_function(wrap_pyfunction!(plan::plan, m)?)?;
    Ok(())
}
