//! # c2path-py
//!
//! The Python binding of [`c2path`]: the extension module `c2path._c2path`, which the Python
//! package `c2path` (`python/c2path/`) re-exports. A thin skin, like the browser binding:
//! every method delegates to the core crate, and what leaves it is the core's serde schema
//! (STYLE.md §11) — `Plan.to_json()` is `serde_json` of the core's `PlanReport`, the CLI's
//! `--json` document; the plan's arrays are the core's numbers copied into numpy arrays.
//!
//! * Units are the core's: metres and radians; the world frame has x right, y up.
//! * Errors: the core's [`c2path::Error`] becomes `c2path.Error` (a `ValueError`) with `kind`
//!   ([`c2path::Error::kind`]) and `end`; the no-path errors
//!   ([`c2path::Error::is_no_path`]) are its subclass `c2path.NoPathError`. A malformed
//!   argument the core never sees (a 3-D array, an unknown option name in a dict) is
//!   `c2path.Error` with kind `"input"`, as in the browser binding; a value of the wrong
//!   Python type is a `TypeError`.
//! * Planning releases the GIL; `Planner.plan_many` plans a batch on several threads.
#![warn(missing_docs)]

mod convert;
mod errors;
mod grid;
mod plan;
mod planner;

use pyo3::prelude::*;

/// The extension module `c2path._c2path`.
#[pymodule]
fn _c2path(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("Error", py.get_type::<errors::Error>())?;
    m.add("NoPathError", py.get_type::<errors::NoPathError>())?;
    m.add_class::<grid::PyGrid>()?;
    m.add_class::<planner::PyPlanner>()?;
    m.add_class::<plan::PyPlan>()?;
    m.add_function(wrap_pyfunction!(grid::load_map, m)?)?;
    m.add_function(wrap_pyfunction!(planner::defaults, m)?)?;
    m.add_function(wrap_pyfunction!(planner::methods, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("DEFAULT_RESOLUTION", c2path::DEFAULT_RESOLUTION)?;
    Ok(())
}
