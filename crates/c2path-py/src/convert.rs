//! The core's serde schema in Python: JSON values as Python objects, and the small dicts of
//! nested options (`profile=`, `clearance=`) read back with serde.

use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString};
use serde_json::Value;

use crate::errors;

/// How JSON arrays of numbers come out in Python.
#[derive(Clone, Copy, PartialEq)]
pub enum Arrays {
    /// As lists: the JSON document's own layout (`to_dict`).
    Lists,
    /// A non-empty array of numbers as a float64 numpy array (`Plan.profile["v"]`).
    Numpy,
}

/// `value` as Python objects: objects are dicts, arrays lists (or numpy arrays, see
/// [`Arrays`]), numbers ints or floats, null None.
pub fn to_py(py: Python<'_>, value: &Value, arrays: Arrays) -> PyResult<Py<PyAny>> {
    Ok(match value {
        Value::Null => py.None(),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any().unbind(),
        Value::Number(n) => match (n.as_i64(), n.as_u64(), n.as_f64()) {
            (Some(i), _, _) => i.into_pyobject(py)?.into_any().unbind(),
            (None, Some(u), _) => u.into_pyobject(py)?.into_any().unbind(),
            (_, _, f) => f.unwrap_or(f64::NAN).into_pyobject(py)?.into_any().unbind(),
        },
        Value::String(s) => PyString::new(py, s).into_any().unbind(),
        Value::Array(items) => {
            let numbers: Option<Vec<f64>> = items.iter().map(Value::as_f64).collect();
            match numbers {
                Some(v) if arrays == Arrays::Numpy && !v.is_empty() => {
                    PyArray1::from_vec(py, v).into_any().unbind()
                }
                _ => {
                    let list = PyList::empty(py);
                    for item in items {
                        list.append(to_py(py, item, arrays)?)?;
                    }
                    list.into_any().unbind()
                }
            }
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, v) in map {
                dict.set_item(k, to_py(py, v, arrays)?)?;
            }
            dict.into_any().unbind()
        }
    })
}

/// A core value serialised to JSON, then as Python objects (see [`to_py`]).
pub fn serde_to_py<T: serde::Serialize>(
    py: Python<'_>,
    value: &T,
    arrays: Arrays,
) -> PyResult<Py<PyAny>> {
    let json = serde_json::to_value(value).map_err(|e| errors::input(e.to_string()))?;
    to_py(py, &json, arrays)
}

/// A dict of plain values (str keys; bool, int, float, str, None values, nested dicts) as a
/// JSON value, for serde. `what` names the argument in errors.
fn from_py(what: &str, obj: &Bound<'_, PyAny>) -> PyResult<Value> {
    if obj.is_none() {
        Ok(Value::Null)
    } else if let Ok(b) = obj.cast::<PyBool>() {
        Ok(Value::Bool(b.is_true()))
    } else if obj.is_instance_of::<PyInt>() {
        let i: i64 = obj.extract()?;
        Ok(Value::from(i))
    } else if obj.is_instance_of::<PyFloat>() {
        let f: f64 = obj.extract()?;
        // JSON has no NaN: the core's kind of error, naming the option.
        serde_json::Number::from_f64(f)
            .map(Value::Number)
            .ok_or_else(|| {
                errors::with_kind(
                    "non-finite",
                    format!("{what} must be a finite number, got {f}"),
                )
            })
    } else if let Ok(s) = obj.cast::<PyString>() {
        Ok(Value::String(s.to_cow()?.into_owned()))
    } else if let Ok(d) = obj.cast::<PyDict>() {
        let mut map = serde_json::Map::new();
        for (k, v) in d.iter() {
            let key: String = k
                .extract()
                .map_err(|_| errors::input(format!("{what}: keys must be strings")))?;
            let value = from_py(&format!("{what}.{key}"), &v)?;
            map.insert(key, value);
        }
        Ok(Value::Object(map))
    } else {
        Err(errors::input(format!(
            "{what}: a {} is not an option value",
            obj.get_type().name()?
        )))
    }
}

/// A nested options dict (`profile=`, `clearance=`) read with the core's serde: a missing key
/// is the core's default, an unknown key or a wrong type an `"input"` error naming it.
pub fn options_dict<T: serde::de::DeserializeOwned>(
    what: &str,
    dict: &Bound<'_, PyDict>,
) -> PyResult<T> {
    let value = from_py(what, dict.as_any())?;
    serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        errors::input(format!("{what}.{path}: {}", e.into_inner()))
    })
}

/// Points as an (n, 2) float64 array.
pub fn points<'py>(
    py: Python<'py>,
    pts: impl ExactSizeIterator<Item = [f64; 2]>,
) -> PyResult<Bound<'py, PyAny>> {
    rows(py, pts)
}

/// Rows of `K` numbers as an (n, K) float64 array.
pub fn rows<'py, const K: usize>(
    py: Python<'py>,
    rows: impl ExactSizeIterator<Item = [f64; K]>,
) -> PyResult<Bound<'py, PyAny>> {
    let n = rows.len();
    let flat: Vec<f64> = rows.flatten().collect();
    let a = Array2::from_shape_vec((n, K), flat).map_err(|e| errors::input(e.to_string()))?;
    Ok(a.into_pyarray(py).into_any())
}

/// Bezier segments as an (n, 4, 2) float64 array.
pub fn segments<'py>(py: Python<'py>, segs: &[c2path::CubicBezier]) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<f64> = segs
        .iter()
        .flat_map(|b| b.points.iter().flat_map(|p| [p.x, p.y]))
        .collect();
    let a = Array3::from_shape_vec((segs.len(), 4, 2), flat)
        .map_err(|e| errors::input(e.to_string()))?;
    Ok(a.into_pyarray(py).into_any())
}
