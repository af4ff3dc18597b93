//! Bindings of `racingline::io`: instance files and the benchmark reference tables, as plain dicts.

use crate::conversions::{guard, regions_to_py};
use crate::errors::CoreError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use racingline::io;
use std::path::PathBuf;

/// Reads an instance file (`.dat`, `.cetsp`, `.json`, `.yaml`): a dict with `name`, `regions` (dicts in
/// their serde form), `depot`, `dim`, `format`, `reference`.
#[pyfunction]
fn read_instance<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let inst = io::read_instance(&path).map_err(CoreError::from)?;
        let d = PyDict::new(py);
        d.set_item("name", &inst.name)?;
        d.set_item("regions", regions_to_py(py, &inst.regions)?)?;
        d.set_item("depot", inst.depot)?;
        d.set_item("dim", inst.dim)?;
        d.set_item("format", format!("{:?}", inst.format).to_ascii_lowercase())?;
        d.set_item("reference", inst.reference)?;
        Ok(d)
    })
}

/// Reads Gentilini's `optima.csv`: instance name → optimal tour length.
#[pyfunction]
fn read_gentilini_optima<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let table = io::read_gentilini_optima(&path).map_err(CoreError::from)?;
        let d = PyDict::new(py);
        for (name, rec) in table {
            d.set_item(name, rec.optimal_length)?;
        }
        Ok(d)
    })
}

/// Reads Mennell's `best_known.csv`: instance name → dict of the row's fields.
#[pyfunction]
fn read_mennell_best_known<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let table = io::read_mennell_best_known(&path).map_err(CoreError::from)?;
        let d = PyDict::new(py);
        for (name, rec) in table {
            let row = PyDict::new(py);
            row.set_item("n_targets", rec.n_targets)?;
            row.set_item("radius", rec.radius)?;
            row.set_item("thesis_reference_value", rec.thesis_reference_value)?;
            row.set_item("best_known_value", rec.best_known_value)?;
            row.set_item("best_known_source", rec.best_known_source)?;
            row.set_item("best_lower_bound", rec.best_lower_bound)?;
            row.set_item("optimality_note", rec.optimality_note)?;
            d.set_item(name, row)?;
        }
        Ok(d)
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(read_instance, m)?)?;
    m.add_function(wrap_pyfunction!(read_gentilini_optima, m)?)?;
    m.add_function(wrap_pyfunction!(read_mennell_best_known, m)?)?;
    Ok(())
}
