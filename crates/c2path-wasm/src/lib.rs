//! # c2path-wasm
//!
//! The browser binding of [`c2path`], used by the playground in `web/`. A thin skin: every
//! method delegates to the core crate in one step; the plain-Rust helpers it needs (request
//! parsing, edits in image coordinates, flattening) live in [`inner`] and are unit-tested
//! natively.
//!
//! From JavaScript (`wasm-bindgen --target web`):
//!
//! ```js
//! import init, { Planner } from './pkg/c2path_wasm.js';
//! await init();
//! const planner = Planner.fromImage(pngBytes, 0.05, 0, 0);
//! planner.fillRect(10, 10, 20, 20, 1);           // image columns / rows, 1 = occupied
//! const plan = planner.plan([0.55, 7.925, 0], [9.5, 0.575, -Math.PI / 2],
//!                           { robotRadius: 0.2, method: 'reproduce' });
//! plan.length; plan.samples.curvature;           // numbers and Float64Arrays
//! ```
//!
//! * Units are the core's: metres and **radians**; the world frame has x right, y up and the
//!   origin at the map image's bottom-left corner. Map edits use image columns and rows (row 0
//!   at the top), the order of a canvas `ImageData`.
//! * Errors are thrown as JavaScript `Error`s whose `message` is the core error's one-line
//!   `Display` text, with `kind` (e.g. `"blocked"`, `"no-path"`, `"input"`) and, when the error
//!   is about one end of the query, `end` (`"start"` / `"goal"`).
//! * Every argument is validated here or by the core before use; no input makes the module
//!   panic (a panic would be printed with `console.error`).
#![warn(missing_docs)]

pub mod inner;

use c2path::nalgebra::Point2;
use c2path::{
    ClearanceReport, Method, OccupancyGrid, Plan, PlanOptions, Planner, SafeReport, Thresholds,
};
use inner::{Failure, Request};
use js_sys::{Array, Float64Array, Object, Reflect};
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(js_namespace = console, js_name = error)]
    fn console_error(message: &str);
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

/// The name of the core's default method ([`PlanOptions::default`]).
#[wasm_bindgen(js_name = defaultMethod)]
pub fn default_method() -> String {
    PlanOptions::default().method().name().to_string()
}

/// The version of this module (the workspace's, shared with the core crate).
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// A [`Failure`] as a thrown JavaScript `Error` with `kind` and `end` properties.
fn throw(f: Failure) -> JsValue {
    let e = js_sys::Error::new(&f.message);
    e.set_name("C2pathError");
    let v: JsValue = e.into();
    set(&v, "kind", f.kind);
    if let Some(end) = f.end {
        set(&v, "end", end);
    }
    v
}

fn core(e: c2path::Error) -> JsValue {
    throw(e.into())
}

/// `obj[key] = value` on an object this module just created (cannot fail).
fn set(obj: &JsValue, key: &str, value: impl Into<JsValue>) {
    let _ = Reflect::set(obj, &JsValue::from_str(key), &value.into());
}

fn f64s(v: &[f64]) -> Float64Array {
    Float64Array::from(v)
}

/// `obj[key]` of the argument named `what`; `undefined` / `null` (or no object) are `None`.
fn field(obj: &JsValue, what: &str, key: &str) -> Result<Option<JsValue>, JsValue> {
    if obj.is_undefined() || obj.is_null() {
        return Ok(None);
    }
    let v = Reflect::get(obj, &JsValue::from_str(key))
        .map_err(|_| throw(Failure::input(format!("{what} must be an object"))))?;
    Ok((!v.is_undefined() && !v.is_null()).then_some(v))
}

/// An optional number `obj[key]`.
fn opt_number(obj: &JsValue, what: &str, key: &str) -> Result<Option<f64>, JsValue> {
    field(obj, what, key)?
        .map(|v| {
            v.as_f64()
                .ok_or_else(|| throw(Failure::input(format!("{what}.{key} must be a number"))))
        })
        .transpose()
}

/// An optional string `obj[key]`.
fn opt_string(obj: &JsValue, what: &str, key: &str) -> Result<Option<String>, JsValue> {
    field(obj, what, key)?
        .map(|v| {
            v.as_string()
                .ok_or_else(|| throw(Failure::input(format!("{what}.{key} must be a string"))))
        })
        .transpose()
}

/// A map prepared for planning: the occupancy grid and, built from it, the core's
/// [`Planner`] (its obstacle structure). Edits change the grid in place and mark the planner
/// stale; the next [`plan`](RawPlanner::plan) rebuilds it (a fraction of a millisecond on the
/// bundled maze), and queries without edits reuse it.
#[wasm_bindgen(js_name = Planner)]
pub struct RawPlanner {
    grid: OccupancyGrid,
    planner: Option<Planner>,
}

#[wasm_bindgen(js_class = Planner)]
impl RawPlanner {
    fn from_grid(grid: OccupancyGrid) -> RawPlanner {
        RawPlanner {
            planner: Some(Planner::new(grid.clone())),
            grid,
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

    /// A planner from the image of a ROS map_server map and its YAML metadata as an object
    /// `{ resolution, originX, originY, negate, occupiedThresh, freeThresh, mode }` (the core's
    /// `decode_ros_image`, which validates them; `mode` defaults to `"trinary"`).
    ///
    /// The YAML text itself is read by the page: the core's YAML parser would triple the size
    /// of this module.
    #[wasm_bindgen(js_name = fromRosImage)]
    pub fn from_ros_image(image: &[u8], meta: JsValue) -> Result<RawPlanner, JsValue> {
        let number = |key: &str| -> Result<f64, JsValue> {
            opt_number(&meta, "meta", key)?
                .ok_or_else(|| throw(Failure::input(format!("meta.{key} is required"))))
        };
        let negate = field(&meta, "meta", "negate")?.is_some_and(|v| v.is_truthy());
        let ros = inner::RosMeta {
            resolution: number("resolution")?,
            origin_x: number("originX")?,
            origin_y: number("originY")?,
            negate,
            occupied_thresh: number("occupiedThresh")?,
            free_thresh: number("freeThresh")?,
            mode: opt_string(&meta, "meta", "mode")?,
        };
        let grid = c2path::decode_ros_image(image, &ros.yaml().map_err(throw)?).map_err(core)?;
        Ok(Self::from_grid(grid))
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

    /// Plans from `start` to `goal`, each `[x (m), y (m), heading (rad)]`.
    ///
    /// `options` (all optional): `robotRadius`, `cellSize` (`null`: the radius), `spacing`
    /// (`null`: 4 × radius), `method` (one of [`methods`]), `sampleStep` (m).
    ///
    /// Returns a plain object: `method`, `spacing`, `length`, `maxAbsCurvature`, `search`
    /// (`cellSize`, `window`, `expanded`, `latticeLength`), `waypoints` and `anchors`
    /// (`Float64Array`s `x0, y0, x1, y1, …`), `controlPoints` (eight numbers per Bezier
    /// segment), `samples` (`Float64Array` columns `s`, `x`, `y`, `heading`, `curvature`),
    /// `clearance` (the core's certified check, see `clearance_object`), `safe` (what the
    /// safe method changed, `null` for the others) and `profile` (the core's speed profile
    /// along the samples, see `profile_object`).
    pub fn plan(
        &mut self,
        start: &[f64],
        goal: &[f64],
        options: JsValue,
    ) -> Result<JsValue, JsValue> {
        let start = inner::pose("start", start).map_err(throw)?;
        let goal = inner::pose("goal", goal).map_err(throw)?;
        let request = Request {
            robot_radius: opt_number(&options, "options", "robotRadius")?,
            cell_size: opt_number(&options, "options", "cellSize")?,
            spacing: opt_number(&options, "options", "spacing")?,
            method: opt_string(&options, "options", "method")?,
            sample_step: opt_number(&options, "options", "sampleStep")?,
        };
        let options = request.options().map_err(throw)?;
        let plan = self.planner().plan(start, goal, &options).map_err(core)?;
        Ok(plan_object(&plan))
    }
}

/// The plan as a plain JavaScript object of numbers and `Float64Array`s.
fn plan_object(plan: &Plan) -> JsValue {
    let o: JsValue = Object::new().into();
    set(&o, "method", plan.method.name());
    set(&o, "spacing", plan.spacing);
    set(&o, "length", plan.length);
    set(&o, "maxAbsCurvature", plan.max_abs_curvature);
    let search: JsValue = Object::new().into();
    set(&search, "cellSize", plan.search.cell_size);
    set(&search, "window", plan.search.window as f64);
    set(&search, "expanded", plan.search.expanded as f64);
    set(&search, "latticeLength", plan.search.lattice_length);
    set(&o, "search", search);
    set(&o, "waypoints", f64s(&inner::xy(&plan.waypoints)));
    set(&o, "anchors", f64s(&inner::xy(&plan.anchors)));
    set(
        &o,
        "controlPoints",
        f64s(&inner::control_points(&plan.spline)),
    );
    let samples: JsValue = Object::new().into();
    let [s, x, y, heading, curvature] = inner::sample_columns(&plan.samples);
    for (key, col) in [
        ("s", &s),
        ("x", &x),
        ("y", &y),
        ("heading", &heading),
        ("curvature", &curvature),
    ] {
        set(&samples, key, f64s(col));
    }
    set(&o, "samples", samples);
    set(&o, "clearance", clearance_object(&plan.clearance));
    set(
        &o,
        "safe",
        plan.safe.as_ref().map_or(JsValue::NULL, safe_object),
    );
    set(&o, "profile", profile_object(&plan.profile));
    o
}

/// The plan's speed profile: `travelTime` (s) and `Float64Array`s `v`, `t`, `omega`,
/// `omegaLeft`, `omegaRight` (one per sample).
fn profile_object(p: &c2path::Profile) -> JsValue {
    let o: JsValue = Object::new().into();
    set(&o, "travelTime", p.travel_time);
    set(&o, "v", f64s(&p.v));
    set(&o, "t", f64s(&p.t));
    set(&o, "omega", f64s(&p.omega));
    set(&o, "omegaLeft", f64s(&p.omega_left));
    set(&o, "omegaRight", f64s(&p.omega_right));
    o
}

/// The certified clearance check: `robotRadius`, `minDistance` (centre line to the nearest
/// obstacle, m), `collisionFree`, `certified`, `violations` (`[{ sFrom, sTo, minDistance }]`).
fn clearance_object(c: &ClearanceReport) -> JsValue {
    let o: JsValue = Object::new().into();
    set(&o, "robotRadius", c.robot_radius);
    set(&o, "minDistance", c.min_distance);
    set(&o, "collisionFree", c.collision_free);
    set(&o, "certified", c.certified);
    let list = Array::new();
    for v in &c.violations {
        let item: JsValue = Object::new().into();
        set(&item, "sFrom", v.s_from);
        set(&item, "sTo", v.s_to);
        set(&item, "minDistance", v.min_distance);
        list.push(&item);
    }
    set(&o, "violations", list);
    o
}

/// What the safe method changed: `margin`, `rounds`, `refinedRegions`, `addedAnchors`,
/// `fallback`.
fn safe_object(r: &SafeReport) -> JsValue {
    let o: JsValue = Object::new().into();
    set(&o, "margin", r.margin);
    set(&o, "rounds", r.rounds as f64);
    set(&o, "refinedRegions", r.refined_regions as f64);
    set(&o, "addedAnchors", r.added_anchors as f64);
    set(&o, "fallback", r.fallback);
    o
}
