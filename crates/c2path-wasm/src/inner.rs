//! The binding's plain-Rust layer: everything that can be checked without a JavaScript engine
//! (request parsing, grid edits in image coordinates, flattening a plan into columns). The
//! `#[wasm_bindgen]` skin in `lib.rs` only moves values across the boundary.

use c2path::nalgebra::Point2;
use c2path::{
    Error, MapMode, Method, Occupancy, OccupancyGrid, PlanOptions, Pose, RosMapYaml, Sample, Spline,
};

/// A failure as the page sees it: the message (the core error's `Display` text), a short
/// machine-readable `kind`, and for blocked / outside-the-map errors the end it concerns.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// `"input"` for malformed arguments, otherwise the core error variant in kebab case.
    pub kind: &'static str,
    /// `"start"` or `"goal"` when the error is about one end of the query.
    pub end: Option<&'static str>,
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
        let end = |e: c2path::End| {
            Some(if e == c2path::End::Start {
                "start"
            } else {
                "goal"
            })
        };
        let (kind, end) = match &e {
            Error::NonFinite { .. } => ("non-finite", None),
            Error::OutOfRange { .. } => ("out-of-range", None),
            Error::OutsideMap { end: e, .. } => ("outside-map", end(*e)),
            Error::Blocked { end: e, .. } => ("blocked", end(*e)),
            Error::InCollision { end: e, .. } => ("in-collision", end(*e)),
            Error::NoPath { .. } => ("no-path", None),
            Error::StartEqualsGoal => ("start-equals-goal", None),
            Error::MapTooLarge { .. } => ("map-too-large", None),
            Error::EmptyMap { .. } => ("empty-map", None),
            Error::BadMap { .. } => ("bad-map", None),
            Error::UnknownMethod(..) => ("unknown-method", None),
            _ => ("error", None),
        };
        Failure {
            kind,
            end,
            message: e.to_string(),
        }
    }
}

/// `Result` of the binding layer.
pub type Result<T, E = Failure> = std::result::Result<T, E>;

/// A planning request with the page's optional settings; `None` means the core's default.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Request {
    /// Robot radius r (m).
    pub robot_radius: Option<f64>,
    /// Search cell size c (m); `None`: the robot radius.
    pub cell_size: Option<f64>,
    /// Anchor spacing h (m); `None`: 4 r.
    pub spacing: Option<f64>,
    /// Method name, as [`Method`]'s `FromStr`.
    pub method: Option<String>,
    /// Arc-length step of the samples (m).
    pub sample_step: Option<f64>,
}

impl Request {
    /// The core's options for this request, validated by the core.
    ///
    /// # Errors
    /// The core's error for an unknown method or a bad number.
    pub fn options(&self) -> Result<PlanOptions> {
        let mut o = PlanOptions::default()
            .with_cell_size(self.cell_size)
            .with_spacing(self.spacing);
        if let Some(r) = self.robot_radius {
            o = o.with_robot_radius(r);
        }
        if let Some(m) = &self.method {
            o = o.with_method(m.parse::<Method>()?);
        }
        if let Some(ds) = self.sample_step {
            o = o.with_sample_step(ds);
        }
        o.validate()?;
        Ok(o)
    }
}

/// The fields of a ROS map_server YAML file, as the page read them.
#[derive(Debug, Clone, PartialEq)]
pub struct RosMeta {
    /// Metres per pixel.
    pub resolution: f64,
    /// World x of the image's bottom-left corner (m).
    pub origin_x: f64,
    /// World y of the image's bottom-left corner (m).
    pub origin_y: f64,
    /// map_server's `negate`.
    pub negate: bool,
    /// map_server's `occupied_thresh`.
    pub occupied_thresh: f64,
    /// map_server's `free_thresh`.
    pub free_thresh: f64,
    /// map_server's `mode`; `None`: trinary.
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
            origin: Point2::new(self.origin_x, self.origin_y),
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

/// Points as `[x0, y0, x1, y1, …]`.
pub fn xy(points: &[Point2<f64>]) -> Vec<f64> {
    points.iter().flat_map(|p| [p.x, p.y]).collect()
}

/// The spline's control points, eight numbers per segment: `x0 y0 x1 y1 x2 y2 x3 y3`.
pub fn control_points(spline: &Spline) -> Vec<f64> {
    spline
        .segments()
        .iter()
        .flat_map(|b| b.points.iter().flat_map(|p| [p.x, p.y]))
        .collect()
}

/// The samples as columns: s, x, y, heading, curvature.
pub fn sample_columns(samples: &[Sample]) -> [Vec<f64>; 5] {
    let col = |f: fn(&Sample) -> f64| samples.iter().map(f).collect::<Vec<_>>();
    [
        col(|s| s.s),
        col(|s| s.x),
        col(|s| s.y),
        col(|s| s.heading),
        col(|s| s.curvature),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use c2path::{Planner, Thresholds};

    fn room() -> OccupancyGrid {
        // 40 × 30 px at 0.05 m: 2 m × 1.5 m, free.
        OccupancyGrid::filled(40, 30, 0.05, Point2::origin(), Occupancy::Free).unwrap()
    }

    #[test]
    fn defaults_are_the_cores() {
        assert_eq!(
            Request::default().options().unwrap(),
            PlanOptions::default()
        );
        let o = Request {
            robot_radius: Some(0.3),
            method: Some("raw".into()),
            ..Request::default()
        }
        .options()
        .unwrap();
        assert_eq!(o.robot_radius(), 0.3);
        assert_eq!(o.cell_size(), 0.3);
        assert_eq!(o.method(), Method::Raw);
    }

    #[test]
    fn bad_requests_carry_the_core_message() {
        let f = Request {
            robot_radius: Some(f64::NAN),
            ..Request::default()
        }
        .options()
        .unwrap_err();
        assert_eq!(f.kind, "non-finite");
        assert!(f.message.contains("robot radius"), "{}", f.message);
        let f = Request {
            method: Some("spline".into()),
            ..Request::default()
        }
        .options()
        .unwrap_err();
        assert_eq!(f.kind, "unknown-method");
        assert!(f.message.contains("reproduce"), "{}", f.message);
        assert_eq!(pose("start", &[1.0, 2.0]).unwrap_err().kind, "input");
        assert_eq!(occupancy(3).unwrap_err().kind, "input");
    }

    #[test]
    fn blocked_goal_names_the_goal() {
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
        assert_eq!(f.end, Some("goal"));
    }

    #[test]
    fn ros_metadata_reaches_the_core() {
        let meta = RosMeta {
            resolution: 0.05,
            origin_x: -10.0,
            origin_y: -10.0,
            negate: false,
            occupied_thresh: 0.65,
            free_thresh: 0.196,
            mode: None,
        };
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
    fn flattening_keeps_every_number() {
        let planner = Planner::new(room());
        let plan = planner
            .plan(
                Pose::new(0.4, 0.4, 0.0),
                Pose::new(1.6, 1.1, 1.0),
                &PlanOptions::default(),
            )
            .unwrap();
        let cp = control_points(&plan.spline);
        assert_eq!(cp.len(), 8 * plan.spline.len());
        assert_eq!(cp[0], plan.spline.segments()[0].points[0].x);
        assert_eq!(xy(&plan.anchors).len(), 2 * plan.anchors.len());
        let [s, x, _, _, k] = sample_columns(&plan.samples);
        assert_eq!(s.len(), plan.samples.len());
        assert_eq!(x[3], plan.samples[3].x);
        assert_eq!(k.last(), plan.samples.last().map(|p| &p.curvature));
    }
}
