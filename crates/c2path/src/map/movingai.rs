//! MovingAI grid benchmarks: `.map` files and their `.map.scen` scenarios.

use std::path::Path;

use nalgebra::Point2;

use super::file::{excerpt, read_text, with_path};
use super::grid::{Occupancy, OccupancyGrid, check_dimensions};
use crate::error::{Error, Result};

/// Parses a MovingAI `.map` file (`type octile`, `height H`, `width W`, `map`, then H rows of
/// W characters). `.`, `G` and `S` are passable; `@`, `O`, `T`, `W` are not.
///
/// The grid has resolution 1 and origin (0, 0). MovingAI's (0, 0) is the **upper-left** cell;
/// [`movingai_cell`] converts its coordinates to grid cells.
///
/// # Errors
/// [`Error::BadMap`] with the line number for a wrong header, ragged or missing rows, or an
/// unknown character; [`Error::MapTooLarge`] for dimensions past [`MAX_MAP_CELLS`](crate::MAX_MAP_CELLS).
pub fn parse_movingai_map(text: &str) -> Result<OccupancyGrid> {
    let bad = |line: usize, what: String| Error::BadMap {
        reason: format!("line {line}: {what}"),
    };
    let mut lines = text.lines().map(|l| l.trim_end_matches('\r'));
    let mut header = |n: usize, key: &str| -> Result<Option<String>> {
        let line = lines
            .next()
            .ok_or_else(|| bad(n, format!("missing header line `{key} …`")))?;
        let mut parts = line.split_whitespace();
        if parts.next() != Some(key) {
            return Err(bad(
                n,
                format!("expected `{key}`, found `{}`", excerpt(line, 40)),
            ));
        }
        Ok(parts.next().map(str::to_owned))
    };
    let kind = header(1, "type")?;
    if kind.as_deref() != Some("octile") {
        return Err(bad(1, "only `type octile` maps are supported".into()));
    }
    let number = |n: usize, v: Option<String>| -> Result<usize> {
        v.as_deref()
            .and_then(|s| s.parse::<usize>().ok())
            .ok_or_else(|| bad(n, "expected a whole number".into()))
    };
    let height = number(2, header(2, "height")?)?;
    let width = number(3, header(3, "width")?)?;
    header(4, "map")?;
    // Before the rows are read: a huge header must not size any allocation.
    check_dimensions(width, height)?;
    let mut rows: Vec<Vec<Occupancy>> = Vec::with_capacity(height);
    for (k, line) in lines.by_ref().take(height).enumerate() {
        let n = k + 5;
        let row: Vec<Occupancy> = line
            .chars()
            .map(|c| match c {
                '.' | 'G' | 'S' => Ok(Occupancy::Free),
                '@' | 'O' | 'T' | 'W' => Ok(Occupancy::Occupied),
                c => Err(bad(n, format!("unknown map character {c:?}"))),
            })
            .collect::<Result<_>>()?;
        if row.len() != width {
            return Err(bad(
                n,
                format!("row has {} cells, the header says {width}", row.len()),
            ));
        }
        rows.push(row);
    }
    if rows.len() != height {
        return Err(bad(
            rows.len() + 5,
            format!("{} rows, the header says {height}", rows.len()),
        ));
    }
    if let Some((k, _)) = lines.enumerate().find(|(_, l)| !l.trim().is_empty()) {
        return Err(bad(height + 5 + k, "more rows than the header says".into()));
    }
    let cells = rows.into_iter().rev().flatten().collect();
    OccupancyGrid::new(width, height, 1.0, Point2::origin(), cells)
}

/// Loads a MovingAI `.map` file; see [`parse_movingai_map`].
///
/// # Errors
/// [`Error::BadMap`] if the file cannot be read or is not UTF-8; otherwise as
/// [`parse_movingai_map`].
pub fn load_movingai_map(path: impl AsRef<Path>) -> Result<OccupancyGrid> {
    let path = path.as_ref();
    let text = read_text(path)?;
    parse_movingai_map(&text).map_err(|e| with_path(e, path))
}

/// The grid cell of MovingAI cell `(x, y)` (x the column, y the row from the **top**) on a map
/// `height` rows high, or `None` outside it.
pub fn movingai_cell(x: usize, y: usize, height: usize) -> Option<(usize, usize)> {
    (y < height).then(|| (x, height - 1 - y))
}

/// One query of a MovingAI `.map.scen` file.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Scenario {
    /// The difficulty bucket.
    pub bucket: u32,
    /// The map's name as written in the file.
    pub map: String,
    /// Map width, in cells.
    pub width: usize,
    /// Map height, in cells.
    pub height: usize,
    /// Start cell (MovingAI coordinates: column, row from the top).
    pub start: (usize, usize),
    /// Goal cell (MovingAI coordinates).
    pub goal: (usize, usize),
    /// The optimal octile length without corner cutting.
    pub optimal_length: f64,
}

impl Scenario {
    /// Start and goal as grid cells `[ix, iy]` (bottom row first, as [`OccupancyGrid`] and
    /// the point-robot [`SearchLattice`](crate::SearchLattice) index them) of the map of
    /// [`Scenario::width`] × [`Scenario::height`] cells; `None` if either lies outside it.
    pub fn cells(&self) -> Option<([usize; 2], [usize; 2])> {
        let cell = |(x, y): (usize, usize)| match x < self.width {
            true => movingai_cell(x, y, self.height).map(|(ix, iy)| [ix, iy]),
            false => None,
        };
        Some((cell(self.start)?, cell(self.goal)?))
    }
}

/// Parses a `.map.scen` file: `version 1` (or `version 1.0`), then one tab- or space-separated
/// query per line: bucket, map, width, height, start x, start y, goal x, goal y, optimal length.
///
/// # Errors
/// [`Error::BadMap`] with the line number for a wrong version, a wrong number of columns or a
/// value that does not parse.
pub fn parse_scenarios(text: &str) -> Result<Vec<Scenario>> {
    let bad = |line: usize, what: String| Error::BadMap {
        reason: format!("scenario line {line}: {what}"),
    };
    let mut lines = text.lines().map(|l| l.trim_end_matches('\r'));
    let version = lines.next().unwrap_or("");
    let mut parts = version.split_whitespace();
    match (
        parts.next(),
        parts.next().and_then(|v| v.parse::<f64>().ok()),
    ) {
        (Some("version"), Some(1.0)) => {}
        _ => {
            return Err(bad(
                1,
                format!("expected `version 1`, found `{}`", excerpt(version, 40)),
            ));
        }
    }
    let mut out = Vec::new();
    for (k, line) in lines.enumerate() {
        let n = k + 2;
        if line.trim().is_empty() {
            continue;
        }
        let cols: Vec<&str> = line.split_whitespace().collect();
        if cols.len() != 9 {
            return Err(bad(n, format!("expected 9 columns, found {}", cols.len())));
        }
        let int = |i: usize| -> Result<usize> {
            cols[i]
                .parse::<usize>()
                .map_err(|_| bad(n, format!("column {} is not a whole number", i + 1)))
        };
        let optimal_length: f64 = cols[8]
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite() && *v >= 0.0)
            .ok_or_else(|| bad(n, "column 9 is not a length".into()))?;
        let s = Scenario {
            bucket: u32::try_from(int(0)?).map_err(|_| bad(n, "bucket too large".into()))?,
            map: cols[1].to_owned(),
            width: int(2)?,
            height: int(3)?,
            start: (int(4)?, int(5)?),
            goal: (int(6)?, int(7)?),
            optimal_length,
        };
        if s.start.0 >= s.width
            || s.goal.0 >= s.width
            || s.start.1 >= s.height
            || s.goal.1 >= s.height
        {
            return Err(bad(n, "start or goal outside the stated map size".into()));
        }
        out.push(s);
    }
    Ok(out)
}

/// Loads a `.map.scen` file; see [`parse_scenarios`].
///
/// # Errors
/// [`Error::BadMap`] if the file cannot be read; otherwise as [`parse_scenarios`].
pub fn load_scenarios(path: impl AsRef<Path>) -> Result<Vec<Scenario>> {
    let path = path.as_ref();
    let text = read_text(path)?;
    parse_scenarios(&text).map_err(|e| with_path(e, path))
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = "type octile\nheight 2\nwidth 3\nmap\n.@.\nTGS\n";

    #[test]
    fn movingai_rows_are_flipped() {
        let g = parse_movingai_map(SMALL).unwrap();
        assert_eq!((g.width(), g.height()), (3, 2));
        // top row ".@." is iy = 1
        assert_eq!(g.get(1, 1), Some(Occupancy::Occupied));
        assert_eq!(g.get(0, 0), Some(Occupancy::Occupied));
        assert_eq!(g.get(1, 0), Some(Occupancy::Free));
        assert_eq!(movingai_cell(1, 0, 2), Some((1, 1)));
        assert_eq!(movingai_cell(1, 2, 2), None);
        let scen = parse_scenarios("version 1\n0\tsmall.map\t3\t2\t1\t0\t2\t1\t1.414\n").unwrap();
        assert_eq!(scen[0].cells(), Some(([1, 1], [2, 0])));
        for goal in [(2, 2), (3, 0)] {
            let outside = Scenario {
                goal,
                ..scen[0].clone()
            };
            assert_eq!(outside.cells(), None, "{goal:?}");
        }
    }

    #[test]
    fn movingai_errors_name_the_line() {
        let cases = [
            ("", "line 1"),
            ("type grid\nheight 1\nwidth 1\nmap\n.\n", "line 1"),
            ("type octile\nheight x\nwidth 1\nmap\n.\n", "line 2"),
            ("type octile\nheight 2\nwidth 2\nmap\n..\n.\n", "line 6"),
            ("type octile\nheight 1\nwidth 2\nmap\n.?\n", "line 5"),
            ("type octile\nheight 2\nwidth 2\nmap\n..\n", "line 6"),
            ("type octile\nheight 1\nwidth 1\nmap\n.\n.\n", "line 6"),
        ];
        for (text, line) in cases {
            match parse_movingai_map(text) {
                Err(Error::BadMap { reason }) => assert!(reason.contains(line), "{reason}"),
                other => panic!("{text:?}: {other:?}"),
            }
        }
        assert!(matches!(
            parse_movingai_map("type octile\nheight 100000\nwidth 100000\nmap\n"),
            Err(Error::MapTooLarge { .. })
        ));
    }

    #[test]
    fn scenarios_parse_and_reject() {
        let s = parse_scenarios("version 1\n0\ta.map\t3\t2\t0\t0\t2\t1\t2.41421356\n").unwrap();
        assert_eq!(s.len(), 1);
        assert_eq!(s[0].start, (0, 0));
        assert_eq!(s[0].goal, (2, 1));
        assert_eq!(s[0].optimal_length, 2.41421356);
        assert!(parse_scenarios("version 2\n").is_err());
        assert!(parse_scenarios("version 1\n0\ta.map\t3\t2\t0\t0\t2\t1\n").is_err());
        assert!(parse_scenarios("version 1\n0\ta.map\t3\t2\t0\t0\t5\t1\t1\n").is_err());
        assert!(parse_scenarios("version 1\n0\ta.map\t3\t2\t0\t0\t2\t1\tNaN\n").is_err());
    }

    #[test]
    fn quoted_input_is_short_and_escaped() {
        assert_eq!(excerpt("version 2", 40), "version 2");
        assert_eq!(
            excerpt("a\rb\u{1b}[2J\u{202e}c", 40),
            "a\\rb\\u{1b}[2J\\u{202e}c"
        );
        assert_eq!(excerpt(&"x".repeat(100), 3), "xxx…");
        match parse_scenarios(&format!("{}\r\u{b}tail\n", "v".repeat(500))) {
            Err(Error::BadMap { reason }) => {
                assert!(reason.len() < 120 && !reason.contains('\r'), "{reason}")
            }
            other => panic!("{other:?}"),
        }
    }
}
