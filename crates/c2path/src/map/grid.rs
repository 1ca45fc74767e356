//! Stage 1: the occupancy grid, in the ROS map_server frame.
//!
//! World frame: metres, x right, y up. The grid's `origin` is the world position of the
//! **bottom-left corner** of the bottom-left pixel (map_server convention). Cells are stored
//! row-major from the bottom row up: cell `(ix, iy)` covers
//! `origin + [ix·res, (ix+1)·res] × [iy·res, (iy+1)·res]`. Image row 0 (the top row of a
//! picture) is therefore `iy = height − 1`.

use nalgebra::{Point2, Vector2};

use crate::error::{Error, Result, finite, positive};

/// The largest number of pixels a map may have (4096 × 4096).
///
/// Planning state is a few bytes per cell; this bound keeps the worst case of every stage well
/// under a gigabyte, and lets loaders refuse absurd headers before allocating.
pub const MAX_MAP_CELLS: usize = 1 << 24;

/// The state of one map cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Occupancy {
    /// Known free space.
    Free,
    /// Known obstacle.
    Occupied,
    /// Neither; planning treats it as blocked.
    Unknown,
}

/// map_server's trinary thresholds on the occupancy probability `p = (255 − v)/255`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Thresholds {
    /// `p < free` is free (map_server default 0.196).
    pub free: f64,
    /// `p > occupied` is occupied (map_server default 0.65).
    pub occupied: f64,
    /// If true, `p = v/255` instead (map_server's `negate: 1`).
    pub negate: bool,
}

impl Default for Thresholds {
    fn default() -> Self {
        Thresholds {
            free: 0.196,
            occupied: 0.65,
            negate: false,
        }
    }
}

impl Thresholds {
    /// Classifies one 8-bit luma value.
    pub fn classify(&self, v: u8) -> Occupancy {
        self.classify_probability(self.probability(f64::from(v)))
    }

    /// The occupancy probability of a shade in [0, 255]: `(255 − shade)/255`, or `shade/255`
    /// with `negate`.
    pub(crate) fn probability(&self, shade: f64) -> f64 {
        if self.negate {
            shade / 255.0
        } else {
            (255.0 - shade) / 255.0
        }
    }

    /// Occupied above `occupied`, free below `free`, unknown in between.
    pub(crate) fn classify_probability(&self, p: f64) -> Occupancy {
        if p > self.occupied {
            Occupancy::Occupied
        } else if p < self.free {
            Occupancy::Free
        } else {
            Occupancy::Unknown
        }
    }

    /// Both thresholds finite and in [0, 1] (errors name them as map_server does).
    pub(crate) fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("free_thresh", self.free),
            ("occupied_thresh", self.occupied),
        ] {
            finite(name, v)?;
            if !(0.0..=1.0).contains(&v) {
                return Err(Error::OutOfRange {
                    name,
                    value: v,
                    expected: "must be in [0, 1]",
                });
            }
        }
        Ok(())
    }
}

/// An occupancy grid with a resolution (metres per cell) and an origin.
///
/// Deserialised through [`OccupancyGrid::new`], so a grid read from JSON is checked like one
/// built in code (dimensions, cell count, resolution, origin).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "RawGrid"))]
pub struct OccupancyGrid {
    width: usize,
    height: usize,
    resolution: f64,
    origin: Point2<f64>,
    cells: Vec<Occupancy>,
}

/// The serialised fields of an [`OccupancyGrid`], before [`OccupancyGrid::new`] checks them.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGrid {
    width: usize,
    height: usize,
    resolution: f64,
    origin: Point2<f64>,
    cells: Vec<Occupancy>,
}

#[cfg(feature = "serde")]
impl TryFrom<RawGrid> for OccupancyGrid {
    type Error = Error;

    fn try_from(g: RawGrid) -> Result<Self> {
        OccupancyGrid::new(g.width, g.height, g.resolution, g.origin, g.cells)
    }
}

impl OccupancyGrid {
    /// A grid from cells stored bottom row first (`cells[iy * width + ix]`).
    ///
    /// # Errors
    /// [`Error::EmptyMap`] for a zero dimension, [`Error::MapTooLarge`] past
    /// [`MAX_MAP_CELLS`], [`Error::BadMap`] if `cells` has the wrong length, and
    /// [`Error::NonFinite`] / [`Error::OutOfRange`] for a bad resolution or origin (the whole
    /// map must lie within 1e9 m of the world origin).
    pub fn new(
        width: usize,
        height: usize,
        resolution: f64,
        origin: Point2<f64>,
        cells: Vec<Occupancy>,
    ) -> Result<Self> {
        check_dimensions(width, height)?;
        positive("resolution", resolution)?;
        finite("origin x", origin.x)?;
        finite("origin y", origin.y)?;
        let extent = resolution * width.max(height) as f64;
        if !(origin.x.abs() + extent).is_finite()
            || !(origin.y.abs() + extent).is_finite()
            || extent > 1e9
        {
            return Err(Error::OutOfRange {
                name: "resolution",
                value: resolution,
                expected: "the map must span less than 1e9 m",
            });
        }
        // Far from (0, 0) a cell is below the coordinates' precision (at 1e300 m every cell
        // centre rounds to the origin): keep the whole map within 1e9 m, where rounding is
        // below 1e-6 m and every later stage (clearance accepts up to 1e12 m) stays exact.
        for (name, v) in [("origin x", origin.x), ("origin y", origin.y)] {
            if v.abs() + extent > 1e9 {
                return Err(Error::OutOfRange {
                    name,
                    value: v,
                    expected: "the map must lie within 1e9 m of (0, 0)",
                });
            }
        }
        if cells.len() != width * height {
            return Err(Error::BadMap {
                reason: format!("{} cells given for a {width}×{height} grid", cells.len()),
            });
        }
        Ok(OccupancyGrid {
            width,
            height,
            resolution,
            origin,
            cells,
        })
    }

    /// A grid with every cell in state `fill`.
    ///
    /// # Errors
    /// As [`OccupancyGrid::new`].
    pub fn filled(
        width: usize,
        height: usize,
        resolution: f64,
        origin: Point2<f64>,
        fill: Occupancy,
    ) -> Result<Self> {
        check_dimensions(width, height)?;
        Self::new(
            width,
            height,
            resolution,
            origin,
            vec![fill; width * height],
        )
    }

    /// A grid from one flag per cell, bottom row first (`blocked[iy * width + ix]`): `true`
    /// is [`Occupancy::Occupied`], `false` is [`Occupancy::Free`].
    ///
    /// # Errors
    /// As [`OccupancyGrid::new`]; [`Error::BadMap`] if `blocked` does not yield exactly
    /// `width × height` flags (it is read no further than one past that).
    pub fn from_blocked(
        width: usize,
        height: usize,
        resolution: f64,
        origin: Point2<f64>,
        blocked: impl IntoIterator<Item = bool>,
    ) -> Result<Self> {
        check_dimensions(width, height)?;
        let cells = blocked
            .into_iter()
            .take(width * height + 1)
            .map(|b| match b {
                true => Occupancy::Occupied,
                false => Occupancy::Free,
            })
            .collect();
        Self::new(width, height, resolution, origin, cells)
    }

    /// A grid from 8-bit luma pixels in **image order** (row 0 is the top row), classified
    /// with `thresholds` (map_server's trinary mode).
    ///
    /// # Errors
    /// As [`OccupancyGrid::new`], plus [`Error::OutOfRange`] for thresholds outside [0, 1].
    pub fn from_luma(
        width: usize,
        height: usize,
        luma: &[u8],
        resolution: f64,
        origin: Point2<f64>,
        thresholds: Thresholds,
    ) -> Result<Self> {
        check_dimensions(width, height)?;
        thresholds.validate()?;
        if luma.len() != width * height {
            return Err(Error::BadMap {
                reason: format!("{} pixels given for a {width}×{height} image", luma.len()),
            });
        }
        let mut cells = Vec::with_capacity(width * height);
        for row in luma.chunks_exact(width).rev() {
            cells.extend(row.iter().map(|&v| thresholds.classify(v)));
        }
        Self::new(width, height, resolution, origin, cells)
    }

    /// Number of cells along x.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Number of cells along y.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Metres per cell.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// World position of the bottom-left corner of cell (0, 0).
    pub fn origin(&self) -> Point2<f64> {
        self.origin
    }

    /// World size of the map, in metres.
    pub fn size(&self) -> Vector2<f64> {
        Vector2::new(
            self.width as f64 * self.resolution,
            self.height as f64 * self.resolution,
        )
    }

    /// The cells, bottom row first.
    pub fn cells(&self) -> &[Occupancy] {
        &self.cells
    }

    /// The state of cell `(ix, iy)`, `None` outside the grid.
    pub fn get(&self, ix: usize, iy: usize) -> Option<Occupancy> {
        (ix < self.width && iy < self.height).then(|| self.cells[iy * self.width + ix])
    }

    /// True if cell `(ix, iy)` exists and is free.
    pub fn is_free(&self, ix: usize, iy: usize) -> bool {
        self.get(ix, iy) == Some(Occupancy::Free)
    }

    /// The runs `[x0, x1)` of non-free cells of row `iy` (0 is the bottom row), left to right.
    pub(crate) fn blocked_runs(&self, iy: usize) -> impl Iterator<Item = (usize, usize)> + '_ {
        let row = &self.cells[iy * self.width..(iy + 1) * self.width];
        let mut ix = 0;
        std::iter::from_fn(move || {
            while ix < row.len() && row[ix] == Occupancy::Free {
                ix += 1;
            }
            let x0 = ix;
            while ix < row.len() && row[ix] != Occupancy::Free {
                ix += 1;
            }
            (ix > x0).then_some((x0, ix))
        })
    }

    /// Sets cell `(ix, iy)`; returns false (and changes nothing) outside the grid.
    pub fn set(&mut self, ix: usize, iy: usize, state: Occupancy) -> bool {
        if ix < self.width && iy < self.height {
            self.cells[iy * self.width + ix] = state;
            true
        } else {
            false
        }
    }

    /// True if the world point lies inside the map's rectangle (borders included).
    pub fn contains(&self, p: Point2<f64>) -> bool {
        let d = p - self.origin;
        let size = self.size();
        d.x >= 0.0 && d.y >= 0.0 && d.x <= size.x && d.y <= size.y
    }

    /// The cell containing world point `p`, `None` outside the map. A point on the far border
    /// belongs to the last cell.
    pub fn world_to_cell(&self, p: Point2<f64>) -> Option<(usize, usize)> {
        if !self.contains(p) {
            return None;
        }
        let d = (p - self.origin) / self.resolution;
        let ix = (d.x.floor() as usize).min(self.width - 1);
        let iy = (d.y.floor() as usize).min(self.height - 1);
        Some((ix, iy))
    }

    /// World position of the centre of cell `(ix, iy)`.
    pub fn cell_center(&self, ix: usize, iy: usize) -> Point2<f64> {
        self.origin
            + Vector2::new(
                (ix as f64 + 0.5) * self.resolution,
                (iy as f64 + 0.5) * self.resolution,
            )
    }

    /// Number of free cells.
    pub fn free_count(&self) -> usize {
        self.cells.iter().filter(|&&c| c == Occupancy::Free).count()
    }
}

/// [`Error::EmptyMap`] for a zero dimension, [`Error::MapTooLarge`] past [`MAX_MAP_CELLS`].
pub(crate) fn check_dimensions(width: usize, height: usize) -> Result<()> {
    if width == 0 || height == 0 {
        return Err(Error::EmptyMap {
            reason: "width and height must be at least 1",
        });
    }
    let cells = width as u128 * height as u128;
    if cells > MAX_MAP_CELLS as u128 {
        return Err(Error::MapTooLarge {
            cells,
            limit: MAX_MAP_CELLS,
        });
    }
    Ok(())
}

#[cfg(test)]
impl OccupancyGrid {
    /// A free `w × h` map of `res` m per cell with its lower-left corner at the origin, the
    /// cells `[x0, x1) × [y0, y1)` of each `[x0, y0, x1, y1]` of `blocks` occupied (tests).
    pub(crate) fn with_blocks(w: usize, h: usize, res: f64, blocks: &[[usize; 4]]) -> Self {
        let mut grid = OccupancyGrid::filled(w, h, res, Point2::origin(), Occupancy::Free)
            .expect("a valid test map");
        for &[x0, y0, x1, y1] in blocks {
            for iy in y0..y1 {
                for ix in x0..x1 {
                    grid.set(ix, iy, Occupancy::Occupied);
                }
            }
        }
        grid
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_server_thresholds() {
        let t = Thresholds::default();
        assert_eq!(t.classify(255), Occupancy::Free);
        assert_eq!(t.classify(254), Occupancy::Free);
        assert_eq!(t.classify(0), Occupancy::Occupied);
        assert_eq!(t.classify(205), Occupancy::Unknown); // map_server's unknown grey
        // p = (255 − v)/255 < 0.196  ⇔  v > 205.02
        assert_eq!(t.classify(206), Occupancy::Free);
        // p > 0.65 ⇔ v < 89.25
        assert_eq!(t.classify(89), Occupancy::Occupied);
        assert_eq!(t.classify(90), Occupancy::Unknown);
        let n = Thresholds { negate: true, ..t };
        assert_eq!(n.classify(0), Occupancy::Free);
        assert_eq!(n.classify(255), Occupancy::Occupied);
    }

    #[test]
    fn image_rows_are_flipped_into_the_world_frame() {
        // 2×2 image: top-left black, rest white.
        let g = OccupancyGrid::from_luma(
            2,
            2,
            &[0, 255, 255, 255],
            0.5,
            Point2::new(1.0, 2.0),
            Thresholds::default(),
        )
        .unwrap();
        assert_eq!(g.get(0, 1), Some(Occupancy::Occupied));
        assert_eq!(g.get(0, 0), Some(Occupancy::Free));
        assert_eq!(g.world_to_cell(Point2::new(1.1, 2.9)), Some((0, 1)));
        assert_eq!(g.world_to_cell(Point2::new(2.0, 3.0)), Some((1, 1)));
        assert_eq!(g.world_to_cell(Point2::new(0.99, 2.5)), None);
        assert_eq!(g.cell_center(1, 0), Point2::new(1.75, 2.25));
        assert_eq!(g.free_count(), 3);
    }

    #[test]
    fn bad_grids_are_errors() {
        let o = Point2::origin();
        assert!(matches!(
            OccupancyGrid::filled(0, 3, 1.0, o, Occupancy::Free),
            Err(Error::EmptyMap { .. })
        ));
        assert!(matches!(
            OccupancyGrid::filled(100_000, 100_000, 1.0, o, Occupancy::Free),
            Err(Error::MapTooLarge { .. })
        ));
        assert!(matches!(
            OccupancyGrid::filled(3, 3, -1.0, o, Occupancy::Free),
            Err(Error::OutOfRange { .. })
        ));
        assert!(matches!(
            OccupancyGrid::filled(3, 3, f64::NAN, o, Occupancy::Free),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            OccupancyGrid::new(3, 3, 1.0, o, vec![Occupancy::Free; 8]),
            Err(Error::BadMap { .. })
        ));
        // Flags: too few, too many (an endless iterator is read one past the cells).
        for n in [8, 10] {
            let flags = std::iter::repeat_n(false, n);
            let bad = OccupancyGrid::from_blocked(3, 3, 1.0, o, flags);
            assert!(matches!(bad, Err(Error::BadMap { .. })), "{n}");
        }
        let endless = OccupancyGrid::from_blocked(3, 3, 1.0, o, std::iter::repeat(true));
        assert!(matches!(endless, Err(Error::BadMap { .. })));
    }

    #[test]
    fn blocked_flags_are_cells_bottom_row_first() {
        let flags = [true, false, false, false, false, true];
        let g = OccupancyGrid::from_blocked(3, 2, 0.5, Point2::new(1.0, 2.0), flags).unwrap();
        assert_eq!((g.width(), g.height(), g.resolution()), (3, 2, 0.5));
        assert_eq!(g.get(0, 0), Some(Occupancy::Occupied));
        assert_eq!(g.get(2, 1), Some(Occupancy::Occupied));
        assert_eq!(g.free_count(), 4);
    }

    /// A grid read from JSON is checked like one built by `new`: the hostile documents that
    /// deserialised into a broken grid (and panicked later, in the obstacle merge) are errors.
    #[cfg(feature = "serde")]
    #[test]
    fn deserialising_goes_through_new() {
        let g = OccupancyGrid::filled(3, 2, 0.1, Point2::new(1.0, 2.0), Occupancy::Free).unwrap();
        let json = serde_json::to_string(&g).unwrap();
        assert_eq!(serde_json::from_str::<OccupancyGrid>(&json).unwrap(), g);
        let cells = r#""cells":["free","free","free","free","free","free"]"#;
        for (bad, why) in [
            (
                json.replace(cells, r#""cells":["free"]"#),
                "cells given for a 3×2 grid",
            ),
            (json.replace(r#""width":3"#, r#""width":0"#), "map is empty"),
            (
                json.replace(r#""resolution":0.1"#, r#""resolution":-1.0"#),
                "resolution",
            ),
            (
                json.replace(r#""origin":[1.0,2.0]"#, r#""origin":[1e300,2.0]"#),
                "1e9 m",
            ),
            (
                json.replace(r#""width":3"#, r#""width":100000000"#),
                "map too large",
            ),
            (
                json.replace(r#""height":2"#, r#""height":2,"extra":1"#),
                "unknown field",
            ),
        ] {
            let e = serde_json::from_str::<OccupancyGrid>(&bad)
                .unwrap_err()
                .to_string();
            assert!(e.contains(why), "{bad}: {e}");
        }
    }
}
