//! `c2path.Plan`: the core's plan, its arrays as numpy arrays, its JSON the CLI's.

use std::sync::OnceLock;

use c2path::{ArcLengthTable, Plan, PlanReport, Sample};
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;

use crate::convert::{self, Arrays};
use crate::errors;

/// A planned path. Arrays are float64 numpy arrays, fresh copies on each access; nested
/// reports (`clearance`, `safe`, `profile`, `search`, `turns`) are dicts with the CLI JSON's
/// keys, their lists of numbers as numpy arrays. `to_dict()` / `to_json()` are the CLI's
/// `--json` document.
#[pyclass(name = "Plan", module = "c2path", frozen)]
pub struct PyPlan {
    plan: Plan,
    map: String,
    time_ms: f64,
    accuracy: f64,
    /// The u ↔ s table of the curve, built on the first `sample` / `at`.
    table: OnceLock<c2path::Result<ArcLengthTable>>,
}

impl PyPlan {
    /// The plan of map `map`, planned in `time_ms` with arc-length `accuracy`.
    pub fn new(plan: Plan, map: String, time_ms: f64, accuracy: f64) -> Self {
        PyPlan {
            plan,
            map,
            time_ms,
            accuracy,
            table: OnceLock::new(),
        }
    }

    fn table(&self) -> PyResult<&ArcLengthTable> {
        self.table
            .get_or_init(|| ArcLengthTable::new(&self.plan.spline, self.accuracy))
            .as_ref()
            .map_err(|e| errors::core(e.clone()))
    }

    fn report(&self) -> PyResult<String> {
        let report = PlanReport {
            map: &self.map,
            plan: &self.plan,
            time_ms: self.time_ms,
        };
        // Straight from the schema's types, as the CLI writes it (keys in their order).
        serde_json::to_string(&report).map_err(|e| errors::input(e.to_string()))
    }
}

/// Samples as an (n, 5) array of rows `[s, x, y, heading, curvature]`.
fn sample_rows<'py>(py: Python<'py>, samples: &[Sample]) -> PyResult<Bound<'py, PyAny>> {
    convert::rows(py, samples.iter().map(|&p| <[f64; 5]>::from(p)))
}

#[pymethods]
impl PyPlan {
    /// Arc length of the curve (m).
    #[getter]
    fn length(&self) -> f64 {
        self.plan.length
    }

    /// Largest |κ| of the curve (1/m), exact.
    #[getter]
    fn max_abs_curvature(&self) -> f64 {
        self.plan.max_abs_curvature
    }

    /// The method that chose the anchors (`"safe"`, `"reproduce"`, …).
    #[getter]
    fn method(&self) -> &'static str {
        self.plan.method.name()
    }

    /// The robot radius the plan was made and checked for (m).
    #[getter]
    fn robot_radius(&self) -> f64 {
        self.plan.robot_radius
    }

    /// The anchor spacing h used (m).
    #[getter]
    fn spacing(&self) -> f64 {
        self.plan.spacing
    }

    /// The start pose asked for, (x, y, heading).
    #[getter]
    fn start(&self) -> [f64; 3] {
        self.plan.start.into()
    }

    /// The goal pose asked for, (x, y, heading).
    #[getter]
    fn goal(&self) -> [f64; 3] {
        self.plan.goal.into()
    }

    /// The search's waypoints (start, lattice positions, goal), shape (n, 2).
    #[getter]
    fn waypoints<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::points(py, self.plan.waypoints.iter().map(|p| [p.x, p.y]))
    }

    /// The anchors of the curve, shape (n, 2).
    #[getter]
    fn anchors<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::points(py, self.plan.anchors.iter().map(|p| [p.x, p.y]))
    }

    /// The curve's cubic Bezier segments, shape (n, 4, 2): four control points each.
    #[getter]
    fn segments<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::segments(py, self.plan.spline.segments())
    }

    /// The samples every `sample_step` (plus the end and where the curve turns fast), shape
    /// (n, 5): columns s (m), x (m), y (m), heading (rad), signed curvature (1/m).
    #[getter]
    fn samples<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        sample_rows(py, &self.plan.samples)
    }

    /// The certified clearance check: `robot_radius`, `min_distance`, `collision_free`,
    /// `certified`, `violations` (dicts with `s_from`, `s_to`, `min_distance`).
    #[getter]
    fn clearance(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        convert::serde_to_py(py, &self.plan.clearance, Arrays::Numpy)
    }

    /// What the safe method changed (None for the other methods).
    #[getter]
    fn safe(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        convert::serde_to_py(py, &self.plan.safe, Arrays::Numpy)
    }

    /// The turns in place at the ends: dicts with `at`, `from`, `to`, `duration`.
    #[getter]
    fn turns(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        convert::serde_to_py(py, &self.plan.turns, Arrays::Numpy)
    }

    /// The speed profile along `samples`: `travel_time`, `options`, and arrays `v`, `t`,
    /// `omega`, `omega_left`, `omega_right`.
    #[getter]
    fn profile(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        convert::serde_to_py(py, &self.plan.profile, Arrays::Numpy)
    }

    /// What the search did: `algorithm`, `cell_size`, `window`, `expanded`,
    /// `lattice_length`.
    #[getter]
    fn search(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        convert::serde_to_py(py, &self.plan.search, Arrays::Numpy)
    }

    /// The core's planning time (ms), measured around the core's call alone.
    #[getter]
    fn time_ms(&self) -> f64 {
        self.time_ms
    }

    /// The map's name (the report's `map`).
    #[getter]
    fn map(&self) -> String {
        self.map.clone()
    }

    /// The plan as the CLI's `--json` document (`c2path plan … --json -`): the same keys and
    /// numbers, as one line of JSON.
    fn to_json(&self) -> PyResult<String> {
        self.report()
    }

    /// The plan as the CLI's `--json` document, parsed: `json.loads(plan.to_json())`.
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let text = self.report()?;
        let json = py.import("json")?;
        Ok(json.call_method1("loads", (text,))?.unbind())
    }

    /// The curve sampled every `step` metres of arc length (plus the end, and more samples
    /// where it turns fast), shape (n, 5) as `samples`; `plan.sample(step)` with the plan's
    /// own `sample_step` is `plan.samples`. The turns in place at the ends are not in it
    /// (see `turns`).
    fn sample<'py>(&self, py: Python<'py>, step: f64) -> PyResult<Bound<'py, PyAny>> {
        let table = self.table()?;
        let spline = &self.plan.spline;
        let samples = py
            .detach(|| c2path::sample(spline, table, step))
            .map_err(errors::core)?;
        sample_rows(py, &samples)
    }

    /// The point at arc length `s` (m, in [0, length]): `[s, x, y, heading, curvature]`, shape
    /// (5,); for a 1-D array (or sequence) of arc lengths, shape (n, 5).
    fn at<'py>(&self, py: Python<'py>, s: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let table = self.table()?;
        let spline = &self.plan.spline;
        let one = |s: f64| c2path::sample_at(spline, table, s).map_err(errors::core);
        if let Ok(s) = s.extract::<f64>() {
            let p = one(s)?;
            return Ok(numpy::PyArray1::from_slice(py, &<[f64; 5]>::from(p)).into_any());
        }
        let many: Vec<f64> = match s.extract::<PyReadonlyArray1<'_, f64>>() {
            Ok(a) => a.as_array().to_vec(),
            Err(_) => s.extract()?,
        };
        let points = many.into_iter().map(one).collect::<PyResult<Vec<_>>>()?;
        sample_rows(py, &points)
    }

    fn __repr__(&self) -> String {
        format!(
            "Plan(method {:?}, length {:.3} m, max |κ| {:.3} 1/m, min clearance {:.3} m, certified {}, {} samples)",
            self.plan.method.name(),
            self.plan.length,
            self.plan.max_abs_curvature,
            self.plan.clearance.min_distance,
            if self.plan.clearance.certified {
                "True"
            } else {
                "False"
            },
            self.plan.samples.len()
        )
    }
}
