//! The Python module `ssp_master` (built by maturin with the `python` feature): `run(path,
//! stop_time=None, clock="nanoseconds")` returns a dict of the outcome, the values as little-endian f64 bytes
//! (rows × names, row-major) for `numpy.frombuffer`.

use std::path::PathBuf;

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

/// Runs the SSP file at `path` up to `stop_time` (s; the SSD's DefaultExperiment if None) on
/// the `clock` "nanoseconds" (libcosim's) or "accumulated" (t += h: FMPy's and Ecos's).
#[pyfunction]
#[pyo3(signature = (path, stop_time=None, clock="nanoseconds"))]
fn run<'py>(
    py: Python<'py>,
    path: PathBuf,
    stop_time: Option<f64>,
    clock: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let clock = match clock {
        "nanoseconds" => crate::Clock::Nanoseconds,
        "accumulated" => crate::Clock::Accumulated,
        other => {
            return Err(PyValueError::new_err(format!(
                "clock {other:?}: use \"nanoseconds\" (libcosim's) or \"accumulated\" (t += h)"
            )));
        }
    };
    // The run holds no Python object: other Python threads go on meanwhile.
    let outcome = py
        .detach(|| crate::run_with_clock(&path, stop_time, clock))
        .map_err(|e| PyRuntimeError::new_err(format!("{}: {e}", path.display())))?;
    let bytes: Vec<u8> = outcome
        .values
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let result = PyDict::new(py);
    result.set_item("system", outcome.system)?;
    result.set_item("status", outcome.status.as_str())?;
    result.set_item("message", outcome.message)?;
    result.set_item("names", outcome.names)?;
    result.set_item("rows", outcome.rows)?;
    result.set_item("values", PyBytes::new(py, &bytes))?;
    result.set_item("step_size_ns", outcome.step_size_ns)?;
    result.set_item("last_time_ns", outcome.last_time_ns)?;
    result.set_item("log", outcome.log)?;
    Ok(result)
}

#[pymodule]
fn ssp_master(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_function(wrap_pyfunction!(run, module)?)?;
    Ok(())
}
