//! The binding's plain-Rust layer: everything that can be checked without a JavaScript engine
//! (errors as the page sees them, reading the page's objects with serde, grid edits in image
//! coordinates). The `#[wasm_bindgen]` skin in `lib.rs` only moves values across the boundary.

use c2path::nalgebra::Point2;
use c2path::{
    ArcLengthTable, DEFAULT_ACCURACY, End, Error, MapMode, Occupancy, OccupancyGrid, PlanOptions,
    Pose, RosMapYaml, Spline,
};
use serde::Deserialize;
use serde::de::{Deserializer, Visitor};

/// A failure as the page sees it: the message (the core error's `Display` text), a short
/// machine-readable `kind`, and for errors about one end of the query, that end.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// `"input"` for malformed arguments, otherwise the core's [`Error::kind`].
    pub kind: &'static str,
    /// The core's [`Error::end`].
    pub end: Option<End>,
    /// One line for the user.
    pub message: String,
}

impl Failure {
    /// A malformed argument at the JavaScript boundary.
    pub fn input(message: impl Into<String>) -> Self {
        Failure {
            kind: "input",
            end: None,
            message: message.into(),
        }
    }
}

impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        Failure {
            kind: e.kind(),
            end: e.end(),
            message: e.to_string(),
        }
    }
}

/// `Result` of the binding layer.
pub type Result<T, E = Failure> = std::result::Result<T, E>;

/// The longest message made from the page's own text (an unknown key is quoted in it).
const MAX_MESSAGE: usize = 300;

/// `text` on one line and bounded: control characters escaped, cut after about
/// [`MAX_MESSAGE`] bytes.
fn one_line(text: &str) -> String {
    let mut out = String::with_capacity(text.len().min(MAX_MESSAGE + 16));
    for c in text.chars() {
        if out.len() >= MAX_MESSAGE {
            out.push('…');
            break;
        }
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// A deserializer that reads a struct as a map of **all** its keys.
///
/// serde-wasm-bindgen reads a struct by looking up the field names it knows, so it never sees
/// a key it does not know and `#[serde(deny_unknown_fields)]` has no effect
/// (RReverser/serde-wasm-bindgen#39). Reading the object as a map hands every key to the
/// derived visitor, which then rejects strays like `serde_json` does. Only the top-level
/// struct is read this way; everything else goes to the wrapped deserializer unchanged.
pub struct AllKeys<D>(pub D);

impl<'de, D: Deserializer<'de>> Deserializer<'de> for AllKeys<D> {
    type Error = D::Error;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, D::Error> {
        self.0.deserialize_any(visitor)
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, D::Error> {
        self.0.deserialize_map(visitor)
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        option unit unit_struct newtype_struct seq tuple tuple_struct map enum identifier
        ignored_any
    }
}

/// Reads the argument named `what` with serde.
///
/// # Errors
/// [`Failure::input`] naming the key: `options.robot_radius: invalid type: string "big",
/// expected f64`, `options.robotRadius: unknown field `robotRadius`, expected one of …`.
pub fn read<'de, T: Deserialize<'de>, D: Deserializer<'de>>(what: &str, d: D) -> Result<T> {
    read_with(what, d, |e| e.to_string())
}

/// [`read`], with `text` giving the message of the deserializer's error (serde-wasm-bindgen's
/// displays as a JavaScript `Error`'s `toString()`, with an `Error: ` in front).
pub fn read_with<'de, T, D>(what: &str, d: D, text: impl FnOnce(D::Error) -> String) -> Result<T>
where
    T: Deserialize<'de>,
    D: Deserializer<'de>,
{
    serde_path_to_error::deserialize(AllKeys(d)).map_err(|e| {
        let path = e.path().to_string();
        let at = if path == "." {
            what.to_owned()
        } else {
            format!("{what}.{path}")
        };
        Failure::input(one_line(&format!("{at}: {}", text(e.into_inner()))))
    })
}

/// The planner settings of the page: [`PlanOptions`] as serde reads it, with the CLI's JSON
/// keys (`robot_radius`, `cell_size`, `spacing`, `method`, `sample_step`, …); a missing key is
/// the core's default. The values are checked by the core when it plans.
///
/// # Errors
/// [`Failure::input`] for an unknown key or a value of the wrong type, naming the key.
pub fn options<'de, D: Deserializer<'de>>(d: D) -> Result<PlanOptions> {
    read("options", d)
}

/// The fields of a ROS map_server YAML file, as the page read them, with the YAML's keys.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RosMeta {
    /// Metres per pixel.
    pub resolution: f64,
    /// World position (m) of the image's bottom-left corner: the YAML's `origin` without the
    /// yaw (the page refuses rotated maps).
    pub origin: [f64; 2],
    /// map_server's `negate`.
    #[serde(default)]
    pub negate: bool,
    /// map_server's `occupied_thresh`.
    pub occupied_thresh: f64,
    /// map_server's `free_thresh`.
    pub free_thresh: f64,
    /// map_server's `mode`; `None`: trinary.
    #[serde(default)]
    pub mode: Option<String>,
}

impl RosMeta {
    /// The core's metadata (validated by the core when the image is decoded).
    ///
    /// # Errors
    /// The core's error for an unknown mode.
    pub fn yaml(&self) -> Result<RosMapYaml> {
        Ok(RosMapYaml {
            image: Default::default(),
            resolution: self.resolution,
            origin: Point2::from(self.origin),
            negate: self.negate,
            occupied_thresh: self.occupied_thresh,
            free_thresh: self.free_thresh,
            mode: match &self.mode {
                Some(m) => m.parse::<MapMode>()?,
                None => MapMode::default(),
            },
        })
    }
}

/// A pose from `[x (m), y (m), heading (rad)]`.
///
/// # Errors
/// [`Failure::input`] unless exactly three numbers are given (finiteness is the core's check).
pub fn pose(which: &str, v: &[f64]) -> Result<Pose> {
    match v {
        &[x, y, heading] => Ok(Pose::new(x, y, heading)),
        _ => Err(Failure::input(format!(
            "{which} must be [x, y, heading], got {} numbers",
            v.len()
        ))),
    }
}

/// The cell state of a page code: 0 free, 1 occupied, 2 unknown.
///
/// # Errors
/// [`Failure::input`] for any other code.
pub fn occupancy(code: u8) -> Result<Occupancy> {
    match code {
        0 => Ok(Occupancy::Free),
        1 => Ok(Occupancy::Occupied),
        2 => Ok(Occupancy::Unknown),
        _ => Err(Failure::input(format!(
            "cell state must be 0 (free), 1 (occupied) or 2 (unknown), got {code}"
        ))),
    }
}

/// The page code of a cell state; inverse of [`occupancy`].
pub fn code(state: Occupancy) -> u8 {
    match state {
        Occupancy::Free => 0,
        Occupancy::Occupied => 1,
        Occupancy::Unknown => 2,
    }
}

/// The grid's cells as page codes in **image order** (index `row * width + col`, row 0 at
/// the top), the order of a canvas `ImageData`.
pub fn image_codes(grid: &OccupancyGrid) -> Vec<u8> {
    let w = grid.width();
    grid.cells()
        .chunks_exact(w)
        .rev()
        .flat_map(|row| row.iter().map(|&c| code(c)))
        .collect()
}

/// The grid cell `(ix, iy)` of image pixel `(col, row)`.
fn image_to_cell(grid: &OccupancyGrid, col: usize, row: usize) -> (usize, usize) {
    (col, grid.height() - 1 - row)
}

/// Sets the cells at image indices `row * width + col`; returns how many changed.
///
/// # Errors
/// [`Failure::input`] if any index is outside the image; then nothing is changed.
pub fn set_cells(grid: &mut OccupancyGrid, indices: &[u32], state: Occupancy) -> Result<usize> {
    let (w, n) = (grid.width(), grid.width() * grid.height());
    if let Some(&bad) = indices.iter().find(|&&i| i as usize >= n) {
        return Err(Failure::input(format!(
            "cell index {bad} is outside the {w}×{} map",
            grid.height()
        )));
    }
    let mut changed = 0;
    for &i in indices {
        let (col, row) = (i as usize % w, i as usize / w);
        let (ix, iy) = image_to_cell(grid, col, row);
        if grid.get(ix, iy) != Some(state) {
            grid.set(ix, iy, state);
            changed += 1;
        }
    }
    Ok(changed)
}

/// Sets every cell of the image rectangle `[col0, col1) × [row0, row1)`, clipped to the map
/// (the corners may be given in any order and lie outside); returns how many changed.
pub fn fill_rect(
    grid: &mut OccupancyGrid,
    (col0, row0): (i64, i64),
    (col1, row1): (i64, i64),
    state: Occupancy,
) -> usize {
    let clip = |a: i64, b: i64, n: usize| -> (usize, usize) {
        let (lo, hi) = (a.min(b), a.max(b));
        let n = n as i64;
        (lo.clamp(0, n) as usize, hi.clamp(0, n) as usize)
    };
    let (c0, c1) = clip(col0, col1, grid.width());
    let (r0, r1) = clip(row0, row1, grid.height());
    let mut changed = 0;
    for row in r0..r1 {
        for col in c0..c1 {
            let (ix, iy) = image_to_cell(grid, col, row);
            if grid.get(ix, iy) != Some(state) {
                grid.set(ix, iy, state);
                changed += 1;
            }
        }
    }
    changed
}

/// Where a curve has its largest |κ|, for the page's chart and map marker.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CurvaturePeak {
    /// The largest |κ| (1/m): [`Spline::max_abs_curvature`], a plan's `max_abs_curvature`.
    pub value: f64,
    /// The signed κ there (1/m; positive turns left).
    pub curvature: f64,
    /// The segment it is on.
    pub segment: usize,
    /// Its parameter `u ∈ [0, 1]` on that segment.
    pub u: f64,
    /// Its arc length from the start (m, eq. 15).
    pub s: f64,
    /// Its position (m).
    pub x: f64,
    /// Its position (m).
    pub y: f64,
}

/// The core's exact maximum of |κ| over `spline` and where it is.
///
/// # Errors
/// None in practice: the arc-length table's accuracy is the core's valid default.
pub fn curvature_peak(spline: &Spline) -> Result<CurvaturePeak> {
    let peak = spline.max_abs_curvature_at();
    let segment = &spline.segments()[peak.segment];
    let s = ArcLengthTable::new(spline, DEFAULT_ACCURACY)?
        .length_at(peak.segment, peak.u)
        .unwrap_or(0.0);
    let p = segment.eval(peak.u);
    Ok(CurvaturePeak {
        value: peak.value,
        curvature: segment.curvature(peak.u),
        segment: peak.segment,
        u: peak.u,
        s,
        x: p.x,
        y: p.y,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use c2path::{Method, Planner, Thresholds};
    use serde_json::json;

    fn room() -> OccupancyGrid {
        // 40 × 30 px at 0.05 m: 2 m × 1.5 m, free.
        OccupancyGrid::filled(40, 30, 0.05, Point2::origin(), Occupancy::Free).unwrap()
    }

    #[test]
    fn missing_keys_are_the_cores_defaults() {
        assert_eq!(options(json!({})).unwrap(), PlanOptions::default());
        let o =
            options(json!({ "robot_radius": 0.3, "method": "raw", "cell_size": null })).unwrap();
        assert_eq!(o.robot_radius(), 0.3);
        assert_eq!(o.cell_size(), 0.3);
        assert_eq!(o.method(), Method::Raw);
        // The defaults serialised read back as the defaults: the page's `defaults()`.
        let d = serde_json::to_value(PlanOptions::default()).unwrap();
        assert_eq!(options(d).unwrap(), PlanOptions::default());
    }

    #[test]
    fn unknown_keys_and_wrong_types_name_the_key() {
        for (value, want) in [
            (
                json!({ "robotRadius": 0.3 }),
                "options.robotRadius: unknown field `robotRadius`, expected one of",
            ),
            (
                json!({ "robot_radius": "big" }),
                "options.robot_radius: invalid type: string \"big\"",
            ),
            (
                json!({ "method": "spline" }),
                "options.method: unknown variant `spline`",
            ),
            (
                json!({ "profile": { "max_speed": true } }),
                "options.profile",
            ),
            (json!([1, 2]), "options: invalid type: sequence"),
        ] {
            let f = options(value).unwrap_err();
            assert_eq!(f.kind, "input");
            assert!(f.message.starts_with(want), "{}", f.message);
        }
    }

    #[test]
    fn messages_quoting_the_page_stay_one_short_line() {
        let key = format!("a\nb\u{1b}{}", "x".repeat(5000));
        let mut o = serde_json::Map::new();
        o.insert(key, json!(1));
        let f = options(serde_json::Value::Object(o)).unwrap_err();
        assert!(
            !f.message.contains('\n') && !f.message.contains('\u{1b}'),
            "{}",
            f.message
        );
        assert!(f.message.len() <= MAX_MESSAGE + 16, "{}", f.message.len());
    }

    #[test]
    fn core_errors_keep_their_kind_and_end() {
        let mut g = room();
        fill_rect(&mut g, (30, 0), (40, 30), Occupancy::Occupied);
        let planner = Planner::new(g);
        let f: Failure = planner
            .plan(
                Pose::new(0.5, 0.5, 0.0),
                Pose::new(1.8, 0.5, 0.0),
                &PlanOptions::default(),
            )
            .unwrap_err()
            .into();
        assert!(matches!(f.kind, "blocked" | "in-collision"), "{f:?}");
        assert_eq!(f.end, Some(End::Goal));
        let nan = PlanOptions::default().with_robot_radius(f64::NAN);
        let f = Failure::from(nan.validate().unwrap_err());
        assert_eq!(f.kind, "non-finite");
        assert_eq!(pose("start", &[1.0, 2.0]).unwrap_err().kind, "input");
        assert_eq!(occupancy(3).unwrap_err().kind, "input");
    }

    #[test]
    fn ros_metadata_reaches_the_core() {
        let meta: RosMeta = read(
            "meta",
            json!({ "resolution": 0.05, "origin": [-10.0, -10.0], "negate": false,
                    "occupied_thresh": 0.65, "free_thresh": 0.196 }),
        )
        .unwrap();
        let y = meta.yaml().unwrap();
        assert_eq!(
            (y.origin, y.mode),
            (Point2::new(-10.0, -10.0), MapMode::Trinary)
        );
        let pgm = std::fs::read(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/ros/turtlebot3_world.pgm"
        ))
        .unwrap();
        let g = c2path::decode_ros_image(&pgm, &y).unwrap();
        assert_eq!((g.width(), g.height()), (384, 384));
        let bad = RosMeta {
            mode: Some("binary".into()),
            ..meta
        };
        assert_eq!(bad.yaml().unwrap_err().kind, "bad-map");
        let f = read::<RosMeta, _>("meta", json!({ "resolution": 0.05 })).unwrap_err();
        assert!(
            f.message.starts_with("meta: missing field"),
            "{}",
            f.message
        );
    }

    #[test]
    fn edits_are_in_image_coordinates() {
        let mut g = room();
        // The top-left image pixel is cell (0, height − 1).
        assert_eq!(set_cells(&mut g, &[0], Occupancy::Occupied).unwrap(), 1);
        assert_eq!(g.get(0, 29), Some(Occupancy::Occupied));
        assert_eq!(set_cells(&mut g, &[0], Occupancy::Occupied).unwrap(), 0);
        assert_eq!(image_codes(&g)[0], 1);
        assert!(set_cells(&mut g, &[0, 1200], Occupancy::Free).is_err());
        assert_eq!(g.get(0, 29), Some(Occupancy::Occupied), "all or nothing");
        // Reversed, partly outside corners are clipped.
        let n = fill_rect(&mut g, (45, 2), (38, -5), Occupancy::Unknown);
        assert_eq!(n, 2 * 2);
        assert_eq!(g.get(39, 28), Some(Occupancy::Unknown));
        assert_eq!(g.get(39, 27), Some(Occupancy::Free));
    }

    #[test]
    fn image_codes_round_trip_through_luma() {
        let luma: Vec<u8> = (0..12).map(|i| [255, 0, 205][i % 3]).collect();
        let g = OccupancyGrid::from_luma(4, 3, &luma, 1.0, Point2::origin(), Thresholds::default())
            .unwrap();
        let codes: Vec<u8> = (0..12).map(|i| [0, 1, 2][i % 3]).collect();
        assert_eq!(image_codes(&g), codes);
    }

    #[test]
    fn the_curvature_peak_is_the_plans_max_and_lies_on_its_samples_path() {
        let grid = room();
        let plan = Planner::new(grid)
            .plan(
                Pose::new(0.4, 0.4, 0.0),
                // A goal heading back the way the path arrives: a tight end.
                Pose::new(1.6, 1.1, 2.5),
                &PlanOptions::default().with_method(Method::Reproduce),
            )
            .unwrap();
        let p = curvature_peak(&plan.spline).unwrap();
        assert_eq!(p.value, plan.max_abs_curvature);
        // κ(u) there is the maximum: the core's bound is at most ~1e-15 relative above it.
        assert!(
            p.curvature.abs() <= p.value && p.curvature.abs() >= p.value * (1.0 - 1e-12),
            "κ(u) = {} vs max {}",
            p.curvature,
            p.value
        );
        assert!((0.0..=plan.length + 1e-9).contains(&p.s), "s = {}", p.s);
        // The samples pass through the peak's position at its arc length (to the sample
        // spacing's chord error).
        let near = plan
            .samples
            .iter()
            .min_by(|a, b| (a.s - p.s).abs().total_cmp(&(b.s - p.s).abs()))
            .unwrap();
        let d = ((near.x - p.x).powi(2) + (near.y - p.y).powi(2)).sqrt();
        assert!(
            d <= (near.s - p.s).abs() + 1e-6,
            "sample {near:?} vs peak {p:?}"
        );
    }
}
