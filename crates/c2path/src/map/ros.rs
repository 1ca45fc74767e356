//! Stage 1 (loaders): ROS map_server maps — a YAML metadata file naming an image.
//!
//! The YAML fields are those of map_server (ROS 1) and nav2_map_server (ROS 2):
//! `image` (relative to the YAML file, or absolute), `resolution` (m/pixel), `origin`
//! `[x, y, yaw]` (the pose of the bottom-left corner of the bottom-left pixel),
//! `negate` (0/1 or a boolean), `occupied_thresh`, `free_thresh` and the optional `mode`
//! (`trinary`, the default, `scale` or `raw`). Unknown fields are ignored, as map_server does.
//!
//! Pixels are read as nav2_map_server does: the *shade* of a pixel is the mean of its red,
//! green and blue channels (a grey pixel's value), and in trinary mode the alpha channel of an
//! image that has one is averaged in too. The occupancy probability is
//! `p = (255 − shade)/255`, or `p = shade/255` with `negate`. Since the planner only knows
//! free, occupied and unknown cells, the modes become ([`MapMode`]):
//!
//! | mode | free | occupied | unknown (blocked) |
//! |---|---|---|---|
//! | trinary | `p < free_thresh` | `p > occupied_thresh` | everything else |
//! | scale | `p < free_thresh` | `p > occupied_thresh` | in between (a partial occupancy cannot be planned through), or any transparency |
//! | raw | `v/100 < free_thresh` | `v/100 > occupied_thresh` | in between, or `v > 100` |
//!
//! In raw mode the rounded shade `v` *is* the message value (0 = free … 100 = occupied, above
//! that unknown); `negate` does not apply there (nav2's behaviour).
//!
//! A non-zero origin yaw is rejected: [`OccupancyGrid`] is axis-aligned, and resampling a
//! rotated image onto it would invent cells (map_server itself notes that most of ROS ignores
//! the yaw).
//!
//! The YAML is parsed with [`serde_saphyr`]: of the maintained successors of the archived
//! `serde_yaml`, it is pure Rust with `unsafe` forbidden, fuzzed and documented as panic-free,
//! and it enforces resource budgets against alias bombs; `serde_yaml_ng` and `serde_norway`
//! still sit on `unsafe-libyaml`, a machine translation of C.

use std::path::{Path, PathBuf};

use nalgebra::Point2;

use super::file::{excerpt, read_at_most, read_bounded, shown};
use super::grid::{Occupancy, OccupancyGrid, Thresholds};
use super::image::decode_bounded;
use crate::error::{Error, Result, finite, positive};

/// The largest map_server YAML file read (64 KiB; real ones are a few hundred bytes).
pub const MAX_YAML_BYTES: usize = 64 << 10;

/// The largest origin yaw (rad, in absolute value) accepted as "no rotation".
pub const YAW_TOLERANCE: f64 = 1e-9;

/// How map_server interprets pixel values (the YAML's `mode`); see the module docs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum MapMode {
    /// Free, occupied or unknown by the two thresholds (map_server's default).
    #[default]
    Trinary,
    /// As trinary, but transparent pixels are unknown and the band between the thresholds is
    /// a graded occupancy (blocked for planning).
    Scale,
    /// The pixel value is the occupancy in percent (0–100); above 100 is unknown.
    Raw,
}

impl std::str::FromStr for MapMode {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self> {
        match s {
            "trinary" => Ok(MapMode::Trinary),
            "scale" => Ok(MapMode::Scale),
            "raw" => Ok(MapMode::Raw),
            other => Err(Error::BadMap {
                reason: format!(
                    "unknown mode `{}` (expected trinary, scale or raw)",
                    excerpt(other, 40)
                ),
            }),
        }
    }
}

/// The metadata of a map_server YAML file, validated.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RosMapYaml {
    /// The image file, already resolved against the YAML file's directory.
    pub image: PathBuf,
    /// Metres per pixel.
    pub resolution: f64,
    /// World position (m) of the bottom-left corner of the bottom-left pixel.
    pub origin: Point2<f64>,
    /// Whether white means occupied (`p = shade/255`).
    pub negate: bool,
    /// Pixels with `p` above this are occupied.
    pub occupied_thresh: f64,
    /// Pixels with `p` below this are free.
    pub free_thresh: f64,
    /// How pixel values are read.
    pub mode: MapMode,
}

/// The YAML as written; `RosMapYaml` is its validated form.
#[derive(serde::Deserialize)]
struct RawYaml {
    image: String,
    resolution: f64,
    origin: Vec<f64>,
    negate: Negate,
    occupied_thresh: f64,
    free_thresh: f64,
    #[serde(default)]
    mode: Option<String>,
}

/// map_server accepts `negate: 0 / 1` and `negate: true / false`.
#[derive(serde::Deserialize)]
#[serde(untagged)]
enum Negate {
    Int(i64),
    Bool(bool),
}

fn bad(reason: impl Into<String>) -> Error {
    Error::BadMap {
        reason: reason.into(),
    }
}

/// Parses a map_server YAML file's text; a relative `image` is resolved against `base_dir`
/// (the YAML file's directory).
///
/// # Errors
/// [`Error::BadMap`] for text over [`MAX_YAML_BYTES`], YAML that does not parse, a missing
/// or ill-typed required field (`image`, `resolution`, `origin`, `negate`,
/// `occupied_thresh`, `free_thresh`), an empty image name, an `origin` without exactly three
/// numbers, a `negate` other than 0 / 1 / a boolean, an unknown `mode`, or an origin yaw
/// beyond [`YAW_TOLERANCE`] (rotated maps are not supported); [`Error::NonFinite`] /
/// [`Error::OutOfRange`] for a bad resolution, origin or thresholds (which must satisfy
/// `0 ≤ free_thresh ≤ occupied_thresh ≤ 1`).
pub fn parse_ros_yaml(text: &str, base_dir: &Path) -> Result<RosMapYaml> {
    if text.len() > MAX_YAML_BYTES {
        return Err(bad(format!(
            "the map YAML is larger than the limit of {MAX_YAML_BYTES} bytes"
        )));
    }
    let raw: RawYaml = serde_saphyr::from_str(text).map_err(|e| {
        // One line, as every error of the crate: drop the source snippet and line breaks.
        let msg = e.without_snippet().to_string();
        let msg = msg.split_whitespace().collect::<Vec<_>>().join(" ");
        // It may quote the file: bound it and escape control characters (issue #7).
        bad(excerpt(&msg, 300))
    })?;
    if raw.image.trim().is_empty() {
        return Err(bad("the `image` field is empty"));
    }
    let image = base_dir.join(&raw.image);
    let resolution = positive("resolution", raw.resolution)?;
    let [x, y, yaw] = <[f64; 3]>::try_from(raw.origin.as_slice()).map_err(|_| {
        bad(format!(
            "`origin` must be [x, y, yaw], got {} numbers",
            raw.origin.len()
        ))
    })?;
    finite("origin x", x)?;
    finite("origin y", y)?;
    finite("origin yaw", yaw)?;
    if yaw.abs() > YAW_TOLERANCE {
        return Err(bad(format!(
            "origin yaw {yaw} rad is not supported: c2path maps are axis-aligned \
             (rotate the image and set the yaw to 0)"
        )));
    }
    let negate = match raw.negate {
        Negate::Int(0) | Negate::Bool(false) => false,
        Negate::Int(1) | Negate::Bool(true) => true,
        Negate::Int(n) => return Err(bad(format!("`negate` must be 0 or 1, got {n}"))),
    };
    let mode = match raw.mode.as_deref() {
        None => MapMode::Trinary,
        Some(m) => m.trim().parse()?,
    };
    let meta = RosMapYaml {
        image,
        resolution,
        origin: Point2::new(x, y),
        negate,
        occupied_thresh: raw.occupied_thresh,
        free_thresh: raw.free_thresh,
        mode,
    };
    meta.validate()?;
    Ok(meta)
}

impl RosMapYaml {
    /// Checks the numbers (a caller may have built or edited the struct by hand).
    fn validate(&self) -> Result<()> {
        positive("resolution", self.resolution)?;
        finite("origin x", self.origin.x)?;
        finite("origin y", self.origin.y)?;
        self.thresholds().validate()?;
        if self.free_thresh > self.occupied_thresh {
            return Err(Error::OutOfRange {
                name: "free_thresh",
                value: self.free_thresh,
                expected: "must not exceed occupied_thresh",
            });
        }
        Ok(())
    }

    /// The thresholds and `negate` as the grid's [`Thresholds`].
    fn thresholds(&self) -> Thresholds {
        Thresholds {
            free: self.free_thresh,
            occupied: self.occupied_thresh,
            negate: self.negate,
        }
    }

    /// Classifies one pixel given as RGBA (grey images have r = g = b, a = 255).
    fn classify(&self, [r, g, b, a]: [u8; 4], has_alpha: bool) -> Occupancy {
        let rgb = f64::from(r) + f64::from(g) + f64::from(b);
        let t = self.thresholds();
        match self.mode {
            MapMode::Trinary => {
                // nav2 averages the alpha channel in, "to preserve existing behaviour".
                let shade = if has_alpha {
                    (rgb + f64::from(a)) / 4.0
                } else {
                    rgb / 3.0
                };
                t.classify_probability(t.probability(shade))
            }
            MapMode::Scale => {
                if has_alpha && a != u8::MAX {
                    Occupancy::Unknown
                } else {
                    t.classify_probability(t.probability(rgb / 3.0))
                }
            }
            MapMode::Raw => {
                let v = (rgb / 3.0).round();
                if v > 100.0 {
                    Occupancy::Unknown
                } else {
                    t.classify_probability(v / 100.0)
                }
            }
        }
    }
}

/// Decodes the map image (PNG or PGM bytes) described by `meta` into an occupancy grid; for
/// callers without a file system (the browser), which read the image themselves.
///
/// # Errors
/// As [`parse_ros_yaml`] for bad numbers in `meta`; [`Error::BadMap`] for bytes that are not
/// an intact PNG / PGM image; [`Error::MapTooLarge`] for an image over
/// [`MAX_MAP_CELLS`](crate::MAX_MAP_CELLS) pixels (checked before decoding).
pub fn decode_ros_image(bytes: &[u8], meta: &RosMapYaml) -> Result<OccupancyGrid> {
    meta.validate()?;
    let img = decode_bounded(bytes)?;
    let has_alpha = img.color().has_alpha();
    let rgba = img.into_rgba8();
    let (w, h) = (rgba.width() as usize, rgba.height() as usize);
    // Image row 0 is the top of the map: the grid stores the bottom row first.
    let mut cells = Vec::with_capacity(w * h);
    for row in rgba.rows().rev() {
        cells.extend(row.map(|p| meta.classify(p.0, has_alpha)));
    }
    OccupancyGrid::new(w, h, meta.resolution, meta.origin, cells)
}

/// Loads a ROS map_server map: the YAML file at `path` and the image it names.
///
/// ```
/// let grid = c2path::load_ros_map(concat!(
///     env!("CARGO_MANIFEST_DIR"),
///     "/../../assets/ros/turtlebot3_world.yaml"
/// ))?;
/// assert_eq!((grid.width(), grid.height()), (384, 384));
/// assert_eq!(grid.origin(), c2path::nalgebra::Point2::new(-10.0, -10.0));
/// # Ok::<(), c2path::Error>(())
/// ```
///
/// # Errors
/// [`Error::BadMap`] (naming the file) if the YAML or the image cannot be read; otherwise as
/// [`parse_ros_yaml`] and [`decode_ros_image`].
pub fn load_ros_map(path: impl AsRef<Path>) -> Result<OccupancyGrid> {
    let path = path.as_ref();
    let with_path = |e: Error, file: &Path| match e {
        Error::BadMap { reason } if !reason.starts_with(&shown(file)) => Error::BadMap {
            reason: format!("{}: {reason}", shown(file)),
        },
        e => e,
    };
    let bytes = read_at_most(path, MAX_YAML_BYTES as u64)?;
    let text = String::from_utf8(bytes)
        .map_err(|_| bad(format!("{}: not a text file (invalid UTF-8)", shown(path))))?;
    let base = path.parent().unwrap_or_else(|| Path::new(""));
    let meta = parse_ros_yaml(&text, base).map_err(|e| with_path(e, path))?;
    let image = read_bounded(&meta.image)?;
    decode_ros_image(&image, &meta).map_err(|e| with_path(e, &meta.image))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Thresholds;

    const TB3: &str = "image: turtlebot3_world.pgm\nresolution: 0.050000\n\
        origin: [-10.000000, -10.000000, 0.000000]\nnegate: 0\n\
        occupied_thresh: 0.65\nfree_thresh: 0.196\n\n";

    fn meta(mode: MapMode, negate: bool) -> RosMapYaml {
        RosMapYaml {
            image: PathBuf::new(),
            resolution: 0.1,
            origin: Point2::origin(),
            negate,
            occupied_thresh: 0.65,
            free_thresh: 0.196,
            mode,
        }
    }

    #[test]
    fn parses_the_turtlebot3_yaml_and_resolves_the_image() {
        let m = parse_ros_yaml(TB3, Path::new("/maps")).unwrap();
        assert_eq!(m.image, Path::new("/maps/turtlebot3_world.pgm"));
        assert_eq!(m.resolution, 0.05);
        assert_eq!(m.origin, Point2::new(-10.0, -10.0));
        assert!(!m.negate);
        assert_eq!((m.free_thresh, m.occupied_thresh), (0.196, 0.65));
        assert_eq!(m.mode, MapMode::Trinary);
        // absolute image paths stay absolute; booleans, integers and modes are accepted.
        let t = "image: /abs/m.png\nresolution: 1\norigin: [0, 0, 0]\nnegate: true\n\
                 occupied_thresh: 1\nfree_thresh: 0\nmode: raw\nextra_field: ignored\n";
        let m = parse_ros_yaml(t, Path::new("/maps")).unwrap();
        assert_eq!(m.image, Path::new("/abs/m.png"));
        assert!(m.negate);
        assert_eq!(m.mode, MapMode::Raw);
        assert_eq!(m.resolution, 1.0);
    }

    #[test]
    fn bad_yaml_is_a_one_line_error_naming_the_problem() {
        let base = Path::new(".");
        let with = |line: &str, replacement: &str| {
            TB3.lines()
                .map(|l| {
                    if l.starts_with(line) {
                        replacement.to_owned()
                    } else {
                        l.to_owned()
                    }
                })
                .collect::<Vec<_>>()
                .join("\n")
        };
        let cases = [
            (with("resolution", ""), "resolution"),
            (with("image", ""), "image"),
            (with("image", "image: ''"), "image"),
            (with("origin", "origin: [1, 2]"), "origin"),
            (with("origin", "origin: [1, 2, 0.5]"), "yaw"),
            (with("negate", "negate: 2"), "negate"),
            (with("negate", ""), "negate"),
            (with("resolution", "resolution: fast"), "line 2"),
            (format!("{TB3}mode: fancy\n"), "fancy"),
            ("image: [unclosed\n".to_owned(), ""),
            ("- just\n- a list\n".to_owned(), ""),
            (String::new(), ""),
        ];
        for (text, word) in cases {
            match parse_ros_yaml(&text, base) {
                Err(Error::BadMap { reason }) => {
                    assert!(reason.contains(word), "{text:?}: {reason}");
                    assert!(!reason.contains('\n'), "{reason}");
                }
                other => panic!("{text:?}: {other:?}"),
            }
        }
        let numbers = [
            (with("resolution", "resolution: -1"), "resolution"),
            (with("resolution", "resolution: .nan"), "resolution"),
            (with("origin", "origin: [.inf, 0, 0]"), "origin x"),
            (with("free_thresh", "free_thresh: 0.9"), "free_thresh"),
            (
                with("occupied_thresh", "occupied_thresh: 1.5"),
                "occupied_thresh",
            ),
        ];
        for (text, name) in numbers {
            match parse_ros_yaml(&text, base) {
                Err(Error::OutOfRange { name: n, .. } | Error::NonFinite { name: n, .. }) => {
                    assert_eq!(n, name, "{text:?}")
                }
                other => panic!("{text:?}: {other:?}"),
            }
        }
        let huge = format!("{TB3}#{}\n", "x".repeat(MAX_YAML_BYTES));
        assert!(matches!(
            parse_ros_yaml(&huge, base),
            Err(Error::BadMap { .. })
        ));
        // An alias bomb (10¹² nodes if expanded) ends quickly in a result or a budget error,
        // not in running out of memory.
        let mut bomb = String::from("a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n");
        for i in 1..12 {
            let refs = vec![format!("*a{}", i - 1); 10].join(", ");
            bomb.push_str(&format!("a{i}: &a{i} [{refs}]\n"));
        }
        bomb.push_str(TB3);
        let _ = parse_ros_yaml(&bomb, base);
    }

    #[test]
    fn trinary_on_grey_pixels_equals_the_grid_thresholds() {
        // Oracle: OccupancyGrid::from_luma with the same Thresholds, for every grey value.
        for negate in [false, true] {
            let m = meta(MapMode::Trinary, negate);
            let t = Thresholds {
                free: m.free_thresh,
                occupied: m.occupied_thresh,
                negate,
            };
            for v in 0..=255u8 {
                assert_eq!(m.classify([v, v, v, 255], false), t.classify(v), "v = {v}");
            }
        }
    }

    #[test]
    fn modes_follow_nav2_map_server() {
        let tri = meta(MapMode::Trinary, false);
        // Colour: the mean of r, g, b. (0 + 0 + 255)/3 = 85 → p = 0.667 > 0.65: occupied.
        assert_eq!(tri.classify([0, 0, 255, 255], false), Occupancy::Occupied);
        // Trinary averages alpha in: white but fully transparent → shade 191.25 → unknown.
        assert_eq!(tri.classify([255, 255, 255, 0], true), Occupancy::Unknown);
        assert_eq!(tri.classify([255, 255, 255, 255], true), Occupancy::Free);
        let scale = meta(MapMode::Scale, false);
        assert_eq!(
            scale.classify([255, 255, 255, 254], true),
            Occupancy::Unknown
        );
        assert_eq!(scale.classify([255, 255, 255, 255], true), Occupancy::Free);
        assert_eq!(scale.classify([0, 0, 0, 255], true), Occupancy::Occupied);
        assert_eq!(
            scale.classify([128, 128, 128, 255], false),
            Occupancy::Unknown
        );
        let raw = meta(MapMode::Raw, false);
        let v = |v: u8| raw.classify([v, v, v, 255], false);
        assert_eq!(v(0), Occupancy::Free);
        assert_eq!(v(19), Occupancy::Free); // 0.19 < 0.196
        assert_eq!(v(20), Occupancy::Unknown);
        assert_eq!(v(65), Occupancy::Unknown); // not > 0.65
        assert_eq!(v(66), Occupancy::Occupied);
        assert_eq!(v(100), Occupancy::Occupied);
        assert_eq!(v(101), Occupancy::Unknown);
        assert_eq!(v(255), Occupancy::Unknown); // −1 as an unsigned byte
        // negate does not apply to raw values.
        let raw_n = meta(MapMode::Raw, true);
        assert_eq!(raw_n.classify([0, 0, 0, 255], false), Occupancy::Free);
    }

    #[test]
    fn decodes_images_bottom_row_first() {
        // 2×2 PGM: top-left black, top-right unknown grey, bottom row white.
        let pgm = b"P5\n2 2\n255\n\x00\xcd\xff\xff";
        let g = decode_ros_image(pgm, &meta(MapMode::Trinary, false)).unwrap();
        assert_eq!(g.get(0, 1), Some(Occupancy::Occupied));
        assert_eq!(g.get(1, 1), Some(Occupancy::Unknown));
        assert_eq!(g.get(0, 0), Some(Occupancy::Free));
        assert_eq!(g.resolution(), 0.1);
        assert!(decode_ros_image(b"P5\n2 2\n255\n\x00", &meta(MapMode::Raw, false)).is_err());
        let mut m = meta(MapMode::Trinary, false);
        m.resolution = 0.0;
        assert!(matches!(
            decode_ros_image(pgm, &m),
            Err(Error::OutOfRange { .. })
        ));
    }

    #[test]
    fn missing_files_are_errors_naming_them() {
        match load_ros_map("/nonexistent/dir/map.yaml") {
            Err(Error::BadMap { reason }) => assert!(reason.contains("map.yaml"), "{reason}"),
            other => panic!("{other:?}"),
        }
    }
}
