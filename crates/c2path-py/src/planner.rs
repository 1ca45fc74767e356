//! `c2path.Planner`: the core's planner, its options as keyword arguments, planning with the
//! GIL released, and batches on several threads.

use std::num::NonZeroUsize;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use c2path::nalgebra::Point2;
use c2path::{
    ArcLengthTable, ClearanceOptions, CubicBezier, DEFAULT_ACCURACY, Method, PlanOptions, Planner,
    Pose, Spline,
};
use numpy::{PyReadonlyArray3, PyUntypedArrayMethods};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use serde::de::DeserializeOwned;

use crate::convert::{self, Arrays};
use crate::errors;
use crate::grid::PyGrid;
use crate::plan::PyPlan;

/// The planner's settings as Python gives them: every [`PlanOptions`] field by its serde name,
/// `None` (or absent) for the core's default.
#[derive(Default)]
pub struct OptionArgs<'py> {
    method: Option<String>,
    robot_radius: Option<f64>,
    cell_size: Option<f64>,
    spacing: Option<f64>,
    search: Option<String>,
    sample_step: Option<f64>,
    accuracy: Option<f64>,
    safety_margin: Option<f64>,
    max_refinements: Option<usize>,
    front_end: Option<String>,
    end_turns: Option<String>,
    max_curvature: Option<f64>,
    clearance: Option<Bound<'py, PyDict>>,
    profile: Option<Bound<'py, PyDict>>,
}

/// A name of one of the core's enums (`"jps"`, `"lattice"`, `"rotate"`) read with its serde.
fn variant<T: DeserializeOwned>(what: &str, name: String) -> PyResult<T> {
    serde_json::from_value(serde_json::Value::String(name))
        .map_err(|e| errors::input(format!("{what}: {e}")))
}

impl<'py> OptionArgs<'py> {
    /// The core's options: its defaults, with every argument given set by its setter.
    fn build(self) -> PyResult<PlanOptions> {
        let mut o = PlanOptions::default();
        if let Some(m) = self.method {
            o = o.with_method(m.parse::<Method>().map_err(errors::core)?);
        }
        if let Some(r) = self.robot_radius {
            o = o.with_robot_radius(r);
        }
        o = o
            .with_cell_size(self.cell_size)
            .with_spacing(self.spacing)
            .with_safety_margin(self.safety_margin)
            .with_max_curvature(self.max_curvature);
        if let Some(s) = self.search {
            o = o.with_search(variant("search", s)?);
        }
        if let Some(ds) = self.sample_step {
            o = o.with_sample_step(ds);
        }
        if let Some(a) = self.accuracy {
            o = o.with_accuracy(a);
        }
        if let Some(n) = self.max_refinements {
            o = o.with_max_refinements(n);
        }
        if let Some(f) = self.front_end {
            o = o.with_front_end(variant("front_end", f)?);
        }
        if let Some(e) = self.end_turns {
            o = o.with_end_turns(variant::<c2path::EndTurns>("end_turns", e)?);
        }
        if let Some(d) = self.clearance {
            o = o.with_clearance(convert::options_dict("clearance", &d)?);
        }
        if let Some(d) = self.profile {
            o = o.with_profile(convert::options_dict("profile", &d)?);
        }
        // Checked now, so that a batch reports a bad option before planning anything.
        o.validate().map_err(errors::core)?;
        Ok(o)
    }

    /// The options in a `**options` dict: an unknown name is a `TypeError`, as for any
    /// Python function.
    fn from_kwargs(kwargs: Option<&Bound<'py, PyDict>>) -> PyResult<PlanOptions> {
        let Some(kw) = kwargs else {
            return OptionArgs::default().build();
        };
        let known = serde_json::to_value(PlanOptions::default())
            .map_err(|e| errors::input(e.to_string()))?;
        for key in kw.keys() {
            let key: String = key.extract()?;
            if known.get(&key).is_none() {
                return Err(PyTypeError::new_err(format!(
                    "unexpected keyword argument '{key}' (the options are the keys of c2path.defaults())"
                )));
            }
        }
        fn item<'py, T>(kw: &Bound<'py, PyDict>, key: &str) -> PyResult<Option<T>>
        where
            T: for<'a> FromPyObject<'a, 'py>,
            for<'a> <T as FromPyObject<'a, 'py>>::Error: Into<PyErr>,
        {
            match kw.get_item(key)? {
                Some(v) if !v.is_none() => Ok(Some(v.extract().map_err(Into::into)?)),
                _ => Ok(None),
            }
        }
        OptionArgs {
            method: item(kw, "method")?,
            robot_radius: item(kw, "robot_radius")?,
            cell_size: item(kw, "cell_size")?,
            spacing: item(kw, "spacing")?,
            search: item(kw, "search")?,
            sample_step: item(kw, "sample_step")?,
            accuracy: item(kw, "accuracy")?,
            safety_margin: item(kw, "safety_margin")?,
            max_refinements: item(kw, "max_refinements")?,
            front_end: item(kw, "front_end")?,
            end_turns: item(kw, "end_turns")?,
            max_curvature: item(kw, "max_curvature")?,
            clearance: item(kw, "clearance")?,
            profile: item(kw, "profile")?,
        }
        .build()
    }
}

/// A pose from `(x, y, heading)` (m, m, rad): any sequence of three numbers.
fn pose(which: &str, v: Vec<f64>) -> PyResult<Pose> {
    match v[..] {
        [x, y, heading] => Ok(Pose::new(x, y, heading)),
        _ => Err(errors::input(format!(
            "{which} must be (x, y, heading), got {} numbers",
            v.len()
        ))),
    }
}

/// One query, planned and timed by the core's clock (ms), with the GIL released by the caller.
fn timed(
    planner: &Planner,
    start: Pose,
    goal: Pose,
    options: &PlanOptions,
) -> c2path::Result<(c2path::Plan, f64)> {
    let t0 = Instant::now();
    let plan = planner.plan(start, goal, options)?;
    Ok((plan, t0.elapsed().as_secs_f64() * 1e3))
}

/// A map prepared for planning (its obstacle structure and a cache of search lattices), for
/// any number of queries. Safe to share between threads: planning releases the GIL.
#[pyclass(name = "Planner", module = "c2path", frozen)]
pub struct PyPlanner {
    planner: Planner,
    name: String,
}

#[pymethods]
impl PyPlanner {
    /// Prepares `grid` for planning.
    #[new]
    fn new(py: Python<'_>, grid: &PyGrid) -> Self {
        let g = grid.grid.clone();
        PyPlanner {
            planner: py.detach(|| Planner::new(g)),
            name: grid.name.clone(),
        }
    }

    /// The map planned on.
    #[getter]
    fn grid(&self) -> PyGrid {
        PyGrid {
            grid: self.planner.grid().clone(),
            name: self.name.clone(),
        }
    }

    /// Plans a C² path from `start` to `goal`, each `(x, y, heading)` in metres and radians.
    ///
    /// Every keyword is a field of the core's `PlanOptions`; `None` (the default) means the
    /// core's default, listed by `c2path.defaults()`: `method` (`"safe"`, the certified
    /// default; `"reproduce"` is the paper's; `"raw"`, `"regression"`), `robot_radius` (m),
    /// `cell_size` and `spacing` (m; follow the robot radius), `search` (`"astar"` /
    /// `"jps"`), `sample_step` (m), `accuracy` (m), `safety_margin` (m), `max_refinements`,
    /// `front_end` (`"taut"` / `"lattice"`), `end_turns` (`"auto"` / `"curve"` /
    /// `"rotate"`), `max_curvature` (1/m, a proven bound), `clearance` and `profile` (dicts
    /// with the keys of `c2path.defaults()["clearance"]` / `["profile"]`; missing keys are
    /// the defaults).
    ///
    /// Raises `c2path.NoPathError` when there is no path (`kind`: `"blocked"`,
    /// `"in-collision"`, `"no-path"`, `"curvature-bound"`), `c2path.Error` for bad input.
    #[pyo3(signature = (start, goal, *, method = None, robot_radius = None, cell_size = None,
        spacing = None, search = None, sample_step = None, accuracy = None, safety_margin = None,
        max_refinements = None, front_end = None, end_turns = None, max_curvature = None,
        clearance = None, profile = None))]
    #[allow(clippy::too_many_arguments)]
    fn plan(
        &self,
        py: Python<'_>,
        start: Vec<f64>,
        goal: Vec<f64>,
        method: Option<String>,
        robot_radius: Option<f64>,
        cell_size: Option<f64>,
        spacing: Option<f64>,
        search: Option<String>,
        sample_step: Option<f64>,
        accuracy: Option<f64>,
        safety_margin: Option<f64>,
        max_refinements: Option<usize>,
        front_end: Option<String>,
        end_turns: Option<String>,
        max_curvature: Option<f64>,
        clearance: Option<Bound<'_, PyDict>>,
        profile: Option<Bound<'_, PyDict>>,
    ) -> PyResult<PyPlan> {
        let options = OptionArgs {
            method,
            robot_radius,
            cell_size,
            spacing,
            search,
            sample_step,
            accuracy,
            safety_margin,
            max_refinements,
            front_end,
            end_turns,
            max_curvature,
            clearance,
            profile,
        }
        .build()?;
        let (start, goal) = (pose("start", start)?, pose("goal", goal)?);
        let planner = &self.planner;
        let (plan, ms) = py
            .detach(|| timed(planner, start, goal, &options))
            .map_err(errors::core)?;
        Ok(PyPlan::new(plan, self.name.clone(), ms, options.accuracy()))
    }

    /// Plans every `(start, goal)` of `queries` with the same `**options` as `plan`, on
    /// `threads` threads (default: one per core), the GIL released. Returns the plans in the
    /// order of `queries`, each equal to what `plan` gives for it. A failed query raises its
    /// error (the first in query order, with `index` set to its position) unless
    /// `return_errors=True`, which puts the exception in its place instead.
    #[pyo3(signature = (queries, *, threads = None, return_errors = false, **options))]
    fn plan_many<'py>(
        &self,
        py: Python<'py>,
        queries: &Bound<'py, PyAny>,
        threads: Option<usize>,
        return_errors: bool,
        options: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyList>> {
        let options = OptionArgs::from_kwargs(options)?;
        let mut poses = Vec::new();
        for (i, q) in queries.try_iter()?.enumerate() {
            let q = q?;
            let (start, goal): (Vec<f64>, Vec<f64>) = q.extract().map_err(|_| {
                PyTypeError::new_err(format!("queries[{i}] must be a pair (start, goal)"))
            })?;
            poses.push((pose("start", start)?, pose("goal", goal)?));
        }
        let threads = match threads {
            Some(0) => return Err(errors::input("threads must be at least 1")),
            Some(n) => n,
            None => std::thread::available_parallelism().map_or(1, NonZeroUsize::get),
        }
        .min(poses.len().max(1));
        let planner = &self.planner;
        let results = py.detach(|| {
            let next = AtomicUsize::new(0);
            let mut done: Vec<(usize, c2path::Result<(c2path::Plan, f64)>)> =
                std::thread::scope(|scope| {
                    let workers: Vec<_> = (0..threads)
                        .map(|_| {
                            scope.spawn(|| {
                                let mut mine = Vec::new();
                                loop {
                                    let i = next.fetch_add(1, Ordering::Relaxed);
                                    let Some(&(start, goal)) = poses.get(i) else {
                                        return mine;
                                    };
                                    mine.push((i, timed(planner, start, goal, &options)));
                                }
                            })
                        })
                        .collect();
                    workers
                        .into_iter()
                        .flat_map(|w| w.join().unwrap_or_default())
                        .collect()
                });
            done.sort_by_key(|(i, _)| *i);
            done
        });
        if results.len() != poses.len() {
            return Err(errors::input("a planning thread failed"));
        }
        let out = PyList::empty(py);
        for (i, result) in results {
            match result {
                Ok((plan, ms)) => {
                    let plan = PyPlan::new(plan, self.name.clone(), ms, options.accuracy());
                    out.append(Bound::new(py, plan)?)?;
                }
                Err(e) => {
                    let err = errors::core(e);
                    err.value(py).setattr("index", i)?;
                    if !return_errors {
                        return Err(err);
                    }
                    out.append(err.value(py))?;
                }
            }
        }
        Ok(out)
    }

    /// Measures any curve on this map with the core's exact tools: `segments` is an (n, 4, 2)
    /// float64 array of cubic Bezier control points, each segment starting exactly where the
    /// previous one ends. Returns a dict: `length` (m), `max_abs_curvature` (1/m, exact) and
    /// `clearance` (the certified check for the disk of `robot_radius`, default the core's, as
    /// in `Plan.clearance`). For comparing other planners' curves with c2path's.
    #[pyo3(signature = (segments, robot_radius = None))]
    fn check_curve(
        &self,
        py: Python<'_>,
        segments: PyReadonlyArray3<'_, f64>,
        robot_radius: Option<f64>,
    ) -> PyResult<Py<PyAny>> {
        let shape = segments.shape();
        if shape[1] != 4 || shape[2] != 2 {
            return Err(errors::input(format!(
                "segments must have shape (n, 4, 2), got {shape:?}"
            )));
        }
        let flat = segments
            .as_slice()
            .map_err(|e| errors::input(e.to_string()))?;
        let segs = flat
            .chunks_exact(8)
            .map(|c| {
                let p = |i: usize| Point2::new(c[2 * i], c[2 * i + 1]);
                CubicBezier::new(p(0), p(1), p(2), p(3))
            })
            .collect();
        let r = robot_radius.unwrap_or(PlanOptions::default().robot_radius());
        let obstacles = self.planner.obstacles();
        let measured = py.detach(|| -> c2path::Result<_> {
            let spline = Spline::from_segments(segs)?;
            let clearance = obstacles.check_spline(&spline, r, &ClearanceOptions::default())?;
            let length = ArcLengthTable::new(&spline, DEFAULT_ACCURACY)?.total_length();
            Ok((length, spline.max_abs_curvature(), clearance))
        });
        let (length, max_abs_curvature, clearance) = measured.map_err(errors::core)?;
        let doc = serde_json::json!({
            "length": length,
            "max_abs_curvature": max_abs_curvature,
            "clearance": clearance,
        });
        convert::to_py(py, &doc, Arrays::Numpy)
    }

    fn __repr__(&self) -> String {
        let g = self.planner.grid();
        format!(
            "Planner({:?}: {}×{} cells of {} m)",
            self.name,
            g.width(),
            g.height(),
            g.resolution()
        )
    }
}

/// The core's default options, `PlanOptions::default()` serialised: the keywords of
/// `Planner.plan` with their values (`cell_size`, `spacing`, `safety_margin`, `end_turns` and
/// `max_curvature` are None: they follow the robot radius and the method, or are unset).
#[pyfunction]
pub fn defaults(py: Python<'_>) -> PyResult<Py<PyAny>> {
    convert::serde_to_py(py, &PlanOptions::default(), Arrays::Lists)
}

/// The names of the smoothing methods, in the core's order.
#[pyfunction]
pub fn methods(py: Python<'_>) -> PyResult<Bound<'_, PyTuple>> {
    PyTuple::new(py, Method::ALL.iter().map(|m| m.name()))
}
