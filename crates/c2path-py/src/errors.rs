//! The package's exceptions: the core's errors with their `kind`, and the binding's own
//! `"input"` errors.

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(
    c2path,
    Error,
    PyValueError,
    "A c2path error: `kind` is the core's stable name of it (`\"non-finite\"`, \
     `\"out-of-range\"`, `\"no-path\"`, …, or `\"input\"` for a malformed argument), `end` is \
     `\"start\"` / `\"goal\"` for an error about one end of the query, else None."
);
create_exception!(
    c2path,
    NoPathError,
    Error,
    "The query is valid but has no path: an end where the robot does not fit (`\"blocked\"`, \
     `\"in-collision\"`), an unreachable goal (`\"no-path\"`) or none within the curvature \
     bound (`\"curvature-bound\"`)."
);

/// `c2path.Error` (or `NoPathError` if `no_path`) with `message`, `kind` and `end`.
fn raise(py: Python<'_>, no_path: bool, message: String, kind: &str, end: Option<&str>) -> PyErr {
    let err = if no_path {
        NoPathError::new_err(message)
    } else {
        Error::new_err(message)
    };
    let value = err.value(py);
    // Setting an attribute on a fresh exception instance cannot fail short of memory
    // exhaustion; the exception is raised either way.
    let _ = value.setattr("kind", kind);
    let _ = value.setattr("end", end);
    err
}

/// The core's error as a Python exception.
pub fn core(e: c2path::Error) -> PyErr {
    Python::attach(|py| {
        let end = e.end().map(|end| end.to_string());
        raise(py, e.is_no_path(), e.to_string(), e.kind(), end.as_deref())
    })
}

/// A malformed argument: `c2path.Error` with kind `"input"`.
pub fn input(message: impl Into<String>) -> PyErr {
    with_kind("input", message)
}

/// `c2path.Error` with `kind` (one of the core's kinds, for a check the binding makes on its
/// side of the boundary, or `"input"`).
pub fn with_kind(kind: &str, message: impl Into<String>) -> PyErr {
    Python::attach(|py| raise(py, false, message.into(), kind, None))
}
