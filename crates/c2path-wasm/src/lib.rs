//! # c2path-wasm
//!
//! The browser binding of [`c2path`], used by the playground in `web/`. A thin skin: every
//! method delegates to the core crate in one step, and what crosses the boundary is the core's
//! serde schema (STYLE.md §11); the plain-Rust helpers it needs (reading the page's objects,
//! edits in image coordinates) live in [`inner`] and are unit-tested natively.
//!
//! From JavaScript (`wasm-bindgen --target web`):
//!
//! ```js
//! import init, { Planner, defaults } from './pkg/c2path_wasm.js';
//! await init();
//! const planner = Planner.fromImage(pngBytes, 0.05, 0, 0);
//! planner.name = 'maze.png';                     // the report's `map`
//! planner.fillRect(10, 10, 20, 20, 1);           // image columns / rows, 1 = occupied
//! const plan = planner.plan([0.55, 7.925, 0], [9.5, 0.575, -Math.PI / 2],
//!                           { robot_radius: 0.2, method: 'reproduce' });
//! plan.length; plan.max_abs_curvature;           // the CLI's `--json` document, key for key
//! plan.samples[0];                               // [s, x, y, heading, curvature]
//! defaults().robot_radius;                       // PlanOptions::default(), serialised
//! ```
//!
//! * Units are the core's: metres and **radians**; the world frame has x right, y up and the
//!   origin at the map image's bottom-left corner. Map edits use image columns and rows (row 0
//!   at the top), the order of a canvas `ImageData`.
//! * `options` has the CLI JSON's snake_case keys (`robot_radius`, `cell_size`, `spacing`,
//!   `method`, `sample_step`, …, `profile: { max_speed, … }`): a missing key is the core's
//!   default, an unknown key or a value of the wrong type is an `"input"` error naming the key.
//! * Errors are thrown as JavaScript `Error`s whose `message` is the core error's one-line
//!   `Display` text, with `kind` (the core's `Error::kind`, e.g. `"blocked"`, `"no-path"`, or
//!   `"input"` for a malformed argument) and, when the error is about one end of the query,
//!   `end` (`"start"` / `"goal"`).
//! * Every argument is validated here or by the core before use; no input makes the module
//!   panic (a panic would be printed with `console.error`).
#![warn(missing_docs)]

pub mod inner;

use c2path::nalgebra::Point2;
use c2path::{Method, OccupancyGrid, PlanOptions, PlanReport, Planner, Thresholds};
use inner::Failure;
use js_sys::{Array, Reflect};
use serde::Serialize;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(js_namespace = console, js_name = error)]
    fn console_error(message: &str);

    /// `performance.now()` (ms): wasm32-unknown-unknown has no clock of its own.
    #[wasm_bindgen(js_namespace = performance, js_name = now)]
    fn performance_now() -> f64;
}

/// Installs a panic hook that prints the panic message with `console.error` (instead of a bare
/// "unreachable executed"). Runs when the module is instantiated.
#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        console_error(&format!("c2path-wasm: {info}"))
    }));
}

/// The names of the smoothing methods the core offers, in its order.
#[wasm_bindgen]
pub fn methods() -> Vec<String> {
    Method::ALL.iter().map(|m| m.name().to_string()).collect()
}

/// The core's default settings, [`PlanOptions::default`] serialised: the keys `plan` takes,
/// with their values (`cell_size` and `spacing` are `null`: the robot radius and 4 × radius;
/// `profile` holds the robot's limits of the speed profile).
#[wasm_bindgen]
pub fn defaults() -> Result<JsValue, JsValue> {
    to_js(&PlanOptions::default())
}

/// The version of this module (the workspace's, shared with the core crate).
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// Where the curve `segments` (a plan's `segments`: four `[x, y]` control points each) has its
/// largest |κ|, by the core's exact maximum: `{ value, curvature, segment, u, s, x, y }` —
/// `value` is the plan's `max_abs_curvature`, `curvature` the signed κ there, `s` its arc
/// length (m). For the page's κ(s) chart (a spike narrower than the sample step) and map.
#[wasm_bindgen(js_name = curvaturePeak)]
pub fn curvature_peak(segments: JsValue) -> Result<JsValue, JsValue> {
    let spline: c2path::Spline = serde_wasm_bindgen::from_value(segments)
        .map_err(|e| throw(Failure::input(format!("segments: {e}"))))?;
    to_js(&inner::curvature_peak(&spline).map_err(throw)?)
}

/// A [`Failure`] as a thrown JavaScript `Error` with `kind` and `end` properties.
fn throw(f: Failure) -> JsValue {
    let e = js_sys::Error::new(&f.message);
    e.set_name("C2pathError");
    let _ = Reflect::set(&e, &"kind".into(), &f.kind.into());
    if let Some(end) = f.end {
        let _ = Reflect::set(&e, &"end".into(), &end.to_string().into());
    }
    e.into()
}

fn core(e: c2path::Error) -> JsValue {
    throw(e.into())
}

/// `value` in the core's schema as plain JavaScript objects and arrays, laid out like
/// `serde_json` (`None` is `null`, maps are objects).
fn to_js<T: Serialize>(value: &T) -> Result<JsValue, JsValue> {
    Ok(value.serialize(&serde_wasm_bindgen::Serializer::json_compatible())?)
}

#[wasm_bindgen(inline_js = r#"
export function rows(flat, width) {
  const out = new Array(flat.length / width);
  for (let i = 0, k = 0; i < out.length; i++, k += width) {
    const row = new Array(width);
    for (let j = 0; j < width; j++) row[j] = flat[k + j];
    out[i] = row;
  }
  return out;
}
export function numbers(flat) {
  const out = new Array(flat.length);
  for (let i = 0; i < out.length; i++) out[i] = flat[i];
  return out;
}
"#)]
extern "C" {
    /// The plain arrays of `width` numbers each that `flat` holds, in order.
    fn rows(flat: &js_sys::Float64Array, width: usize) -> JsValue;
    /// `flat` as a plain array of numbers.
    fn numbers(flat: &js_sys::Float64Array) -> JsValue;
}

/// [`to_js`] of the [`PlanReport`] of `plan`, the same document, with its long arrays
/// (`samples`, `waypoints`, `anchors` and the profile's `v`, `t`, `omega`, `omega_left`,
/// `omega_right`) made in JavaScript from one copy of their numbers each: serde-wasm-bindgen
/// crosses the boundary for every number, which took 2.2 ms of a 5.1 ms safe re-plan on the
/// bundled maze.
fn report_js(name: &str, mut plan: c2path::Plan, time_ms: f64) -> Result<JsValue, JsValue> {
    let samples = std::mem::take(&mut plan.samples);
    let points = [
        ("waypoints", std::mem::take(&mut plan.waypoints)),
        ("anchors", std::mem::take(&mut plan.anchors)),
    ];
    let profile = &mut plan.profile;
    let series = [
        ("v", std::mem::take(&mut profile.v)),
        ("t", std::mem::take(&mut profile.t)),
        ("omega", std::mem::take(&mut profile.omega)),
        ("omega_left", std::mem::take(&mut profile.omega_left)),
        ("omega_right", std::mem::take(&mut profile.omega_right)),
    ];
    let out = to_js(&PlanReport {
        map: name,
        plan: &plan,
        time_ms,
    })?;
    let flat: Vec<f64> = samples.into_iter().flat_map(<[f64; 5]>::from).collect();
    let samples = rows(&js_sys::Float64Array::from(&flat[..]), 5);
    Reflect::set(&out, &"samples".into(), &samples)?;
    for (key, points) in points {
        let flat: Vec<f64> = points.iter().flat_map(|p| [p.x, p.y]).collect();
        let points = rows(&js_sys::Float64Array::from(&flat[..]), 2);
        Reflect::set(&out, &key.into(), &points)?;
    }
    let profile = Reflect::get(&out, &"profile".into())?;
    for (key, values) in series {
        let values = numbers(&js_sys::Float64Array::from(&values[..]));
        Reflect::set(&profile, &key.into(), &values)?;
    }
    Ok(out)
}

/// Reads the argument `what` (a plain object) with serde into `T`, see [`inner::read`].
fn from_js<T: for<'de> serde::Deserialize<'de>>(what: &str, value: JsValue) -> Result<T, JsValue> {
    if !value.is_object() || Array::is_array(&value) {
        return Err(throw(Failure::input(format!("{what} must be an object"))));
    }
    let message = |e: serde_wasm_bindgen::Error| match JsValue::from(e).dyn_into::<js_sys::Error>()
    {
        Ok(e) => String::from(e.message()),
        Err(v) => format!("{v:?}"),
    };
    inner::read_with(what, serde_wasm_bindgen::Deserializer::from(value), message).map_err(throw)
}

/// A map prepared for planning: the occupancy grid and, built from it, the core's
/// [`Planner`] (its obstacle structure). Edits change the grid in place and mark the planner
/// stale; the next [`plan`](RawPlanner::plan) rebuilds it (a fraction of a millisecond on the
/// bundled maze), and queries without edits reuse it.
#[wasm_bindgen(js_name = Planner)]
pub struct RawPlanner {
    grid: OccupancyGrid,
    planner: Option<Planner>,
    name: String,
}

#[wasm_bindgen(js_class = Planner)]
impl RawPlanner {
    fn from_grid(grid: OccupancyGrid) -> RawPlanner {
        RawPlanner {
            planner: Some(Planner::new(grid.clone())),
            grid,
            name: String::from("map"),
        }
    }

    /// A planner from 8-bit luma pixels in image order (row 0 at the top), classified with
    /// map_server's default thresholds; `resolution` in m/px, the image's bottom-left corner at
    /// world (`origin_x`, `origin_y`).
    #[wasm_bindgen(js_name = fromLuma)]
    pub fn from_luma(
        width: usize,
        height: usize,
        luma: &[u8],
        resolution: f64,
        origin_x: f64,
        origin_y: f64,
    ) -> Result<RawPlanner, JsValue> {
        let origin = Point2::new(origin_x, origin_y);
        let grid = OccupancyGrid::from_luma(
            width,
            height,
            luma,
            resolution,
            origin,
            Thresholds::default(),
        )
        .map_err(core)?;
        Ok(Self::from_grid(grid))
    }

    /// A planner from the bytes of a PNG or PGM file (the core's `decode_image`).
    #[wasm_bindgen(js_name = fromImage)]
    pub fn from_image(
        bytes: &[u8],
        resolution: f64,
        origin_x: f64,
        origin_y: f64,
    ) -> Result<RawPlanner, JsValue> {
        let origin = Point2::new(origin_x, origin_y);
        let grid =
            c2path::decode_image(bytes, resolution, origin, Thresholds::default()).map_err(core)?;
        Ok(Self::from_grid(grid))
    }

    /// A planner from the image of a ROS map_server map and its YAML metadata as an object with
    /// the YAML's keys, `{ resolution, origin: [x, y], negate, occupied_thresh, free_thresh,
    /// mode }` (the core's `decode_ros_image`, which validates them; `negate` defaults to
    /// false, `mode` to `"trinary"`).
    ///
    /// The YAML text itself is read by the page: the core's YAML parser would triple the size
    /// of this module.
    #[wasm_bindgen(js_name = fromRosImage)]
    pub fn from_ros_image(image: &[u8], meta: JsValue) -> Result<RawPlanner, JsValue> {
        let meta: inner::RosMeta = from_js("meta", meta)?;
        let grid = c2path::decode_ros_image(image, &meta.yaml().map_err(throw)?).map_err(core)?;
        Ok(Self::from_grid(grid))
    }

    /// The map's name, the `map` of every plan report (default `"map"`).
    #[wasm_bindgen(getter)]
    pub fn name(&self) -> String {
        self.name.clone()
    }

    /// Sets the map's name (a preset's or a file's).
    #[wasm_bindgen(setter)]
    pub fn set_name(&mut self, name: String) {
        self.name = name;
    }

    /// Map width (pixels).
    #[wasm_bindgen(getter)]
    pub fn width(&self) -> usize {
        self.grid.width()
    }

    /// Map height (pixels).
    #[wasm_bindgen(getter)]
    pub fn height(&self) -> usize {
        self.grid.height()
    }

    /// Metres per pixel.
    #[wasm_bindgen(getter)]
    pub fn resolution(&self) -> f64 {
        self.grid.resolution()
    }

    /// World x of the map's bottom-left corner (m).
    #[wasm_bindgen(getter, js_name = originX)]
    pub fn origin_x(&self) -> f64 {
        self.grid.origin().x
    }

    /// World y of the map's bottom-left corner (m).
    #[wasm_bindgen(getter, js_name = originY)]
    pub fn origin_y(&self) -> f64 {
        self.grid.origin().y
    }

    /// The cells in image order: 0 free, 1 occupied, 2 unknown.
    pub fn occupancy(&self) -> Vec<u8> {
        inner::image_codes(&self.grid)
    }

    /// Sets the cells at image indices `row * width + col` to `state` (0 free, 1 occupied,
    /// 2 unknown); returns how many changed. All or nothing: an index outside the map throws.
    #[wasm_bindgen(js_name = setCells)]
    pub fn set_cells(&mut self, indices: &[u32], state: u8) -> Result<usize, JsValue> {
        let state = inner::occupancy(state).map_err(throw)?;
        let n = inner::set_cells(&mut self.grid, indices, state).map_err(throw)?;
        self.touched(n);
        Ok(n)
    }

    /// Sets the image rectangle `[col0, col1) × [row0, row1)` (clipped to the map, corners in
    /// any order) to `state`; returns how many cells changed.
    #[wasm_bindgen(js_name = fillRect)]
    pub fn fill_rect(
        &mut self,
        col0: i32,
        row0: i32,
        col1: i32,
        row1: i32,
        state: u8,
    ) -> Result<usize, JsValue> {
        let state = inner::occupancy(state).map_err(throw)?;
        let n = inner::fill_rect(
            &mut self.grid,
            (col0.into(), row0.into()),
            (col1.into(), row1.into()),
            state,
        );
        self.touched(n);
        Ok(n)
    }

    fn touched(&mut self, changed: usize) {
        if changed > 0 {
            self.planner = None;
        }
    }

    /// Rebuilds the obstacle structure now if an edit made it stale (else does nothing), so
    /// that the next `plan` times the query alone.
    pub fn prepare(&mut self) {
        self.planner();
    }

    fn planner(&mut self) -> &Planner {
        self.planner
            .get_or_insert_with(|| Planner::new(self.grid.clone()))
    }

    /// Plans from `start` to `goal`, each `[x (m), y (m), heading (rad)]`, with `options`
    /// (see the crate docs; `undefined` or `{}`: the core's defaults).
    ///
    /// Returns the core's `PlanReport`: the CLI's `--json` document, key for key (`map` is
    /// [`name`](RawPlanner::name), `time_ms` the core's planning time by `performance.now()`).
    pub fn plan(
        &mut self,
        start: &[f64],
        goal: &[f64],
        options: JsValue,
    ) -> Result<JsValue, JsValue> {
        let start = inner::pose("start", start).map_err(throw)?;
        let goal = inner::pose("goal", goal).map_err(throw)?;
        let options = if options.is_undefined() || options.is_null() {
            PlanOptions::default()
        } else {
            from_js("options", options)?
        };
        let t0 = performance_now();
        let plan = self.planner().plan(start, goal, &options).map_err(core)?;
        let time_ms = performance_now() - t0;
        report_js(&self.name, plan, time_ms)
    }
}
