//! Conversions between Python objects and the core's serde data, and the panic guard of every binding.
//!
//! Regions cross the boundary in their serde form (`{"kind": "ellipse", "center": [x, y], "a": .., "b": ..}`),
//! either as one JSON string or as a list whose items are dicts or objects with a `to_dict()` method (the
//! dataclasses of `racingline.geometry`).

use crate::errors::{InvalidInputError, RacinglineError};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PySequence, PyString, PyTuple};
use racingline::geometry::{Point, Shape};
use serde_json::{Map, Number, Value};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// An empty vector with room for `n` items, or a Python `MemoryError` naming `what` when the memory is not
/// there: a batch of 3·10⁷ rows must not abort the interpreter on its allocation.
pub fn try_vec<T>(n: usize, what: &str) -> PyResult<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|_| {
        pyo3::exceptions::PyMemoryError::new_err(format!(
            "{what}: cannot allocate {n} items of {} bytes",
            std::mem::size_of::<T>()
        ))
    })?;
    Ok(v)
}

/// Runs `f`, turning a Rust panic into a `RacinglineError` so that no panic reaches Python.
pub fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|payload| Err(panic_error(payload)))
}

/// The `RacinglineError` describing a caught panic.
pub fn panic_error(payload: Box<dyn std::any::Any + Send>) -> PyErr {
    let msg = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string());
    RacinglineError::new_err(format!(
        "internal error (a bug in racingline, please report it): {msg}"
    ))
}

/// A Python object (dict, list, tuple, str, number, bool, None, or anything with `to_dict()`) as JSON;
/// `path` names the item in error messages (`regions[3].center[0]`).
pub fn py_to_json(obj: &Bound<'_, PyAny>, path: &str) -> PyResult<Value> {
    if obj.is_none() {
        return Ok(Value::Null);
    }
    if obj.is_instance_of::<PyBool>() {
        return Ok(Value::Bool(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        if let Ok(i) = obj.extract::<i64>() {
            return Ok(Value::Number(i.into()));
        }
        return float_to_json(obj.extract()?, path);
    }
    if obj.is_instance_of::<PyFloat>() {
        return float_to_json(obj.extract()?, path);
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Value::String(s.to_cow()?.into_owned()));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut map = Map::new();
        for (k, v) in d.iter() {
            let key: String = k.extract().map_err(|_| {
                InvalidInputError::new_err(format!("{path}: key {k} must be a string"))
            })?;
            let value = py_to_json(&v, &format!("{path}.{key}"))?;
            map.insert(key, value);
        }
        return Ok(Value::Object(map));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let seq = obj.cast::<PySequence>()?;
        let mut items = Vec::with_capacity(seq.len()?);
        for (i, item) in seq.try_iter()?.enumerate() {
            items.push(py_to_json(&item?, &format!("{path}[{i}]"))?);
        }
        return Ok(Value::Array(items));
    }
    if obj.hasattr("to_dict")? {
        return py_to_json(&obj.call_method0("to_dict")?, path);
    }
    if obj.hasattr("tolist")? {
        // numpy arrays and scalars
        return py_to_json(&obj.call_method0("tolist")?, path);
    }
    Err(PyTypeError::new_err(format!(
        "{path}: cannot convert a {} (expected a dict, list, number or string)",
        obj.get_type().name()?
    )))
}

fn float_to_json(x: f64, path: &str) -> PyResult<Value> {
    Number::from_f64(x)
        .map(Value::Number)
        .ok_or_else(|| InvalidInputError::new_err(format!("{path}: {x}: must be a finite number")))
}

/// JSON as plain Python objects (dicts, lists, floats, ints, strings).
pub fn json_to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => match n.as_i64() {
            Some(i) => i.into_pyobject(py)?.into_any(),
            None => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(a) => {
            let items = a
                .iter()
                .map(|x| json_to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        Value::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// Regions given as a JSON string or a sequence of region dicts / objects with `to_dict()`.
pub fn regions_from_py(obj: &Bound<'_, PyAny>) -> PyResult<Vec<Shape>> {
    if let Ok(s) = obj.cast::<PyString>() {
        return serde_json::from_str(&s.to_cow()?)
            .map_err(|e| InvalidInputError::new_err(format!("regions: {e}")));
    }
    let seq = obj.cast::<PySequence>().map_err(|_| {
        PyTypeError::new_err("regions must be a JSON string or a sequence of regions")
    })?;
    let mut shapes = Vec::with_capacity(seq.len()?);
    for (i, item) in seq.try_iter()?.enumerate() {
        let path = format!("regions[{i}]");
        let value = py_to_json(&item?, &path)?;
        let shape = serde_json::from_value(value)
            .map_err(|e| InvalidInputError::new_err(format!("{path}: {e}")))?;
        shapes.push(shape);
    }
    Ok(shapes)
}

/// Regions as a list of dicts in their serde form.
pub fn regions_to_py<'py>(py: Python<'py>, regions: &[Shape]) -> PyResult<Bound<'py, PyAny>> {
    let value =
        serde_json::to_value(regions).map_err(|e| RacinglineError::new_err(e.to_string()))?;
    json_to_py(py, &value)
}

/// Points as rows of `dim` coordinates (2 drops z).
pub fn points_to_rows(points: &[Point], dim: usize) -> Vec<Vec<f64>> {
    points
        .iter()
        .map(|p| p.iter().take(dim).copied().collect())
        .collect()
}

/// Rows of 2 or 3 coordinates as points (z = 0 for 2-D rows).
pub fn rows_to_points(rows: &[Vec<f64>]) -> PyResult<Vec<Point>> {
    rows.iter()
        .enumerate()
        .map(|(i, r)| match r.as_slice() {
            [x, y] => Ok(Point::new(*x, *y, 0.0)),
            [x, y, z] => Ok(Point::new(*x, *y, *z)),
            _ => Err(InvalidInputError::new_err(format!(
                "points[{i}]: has {} coordinates; expected 2 or 3",
                r.len()
            ))),
        })
        .collect()
}
