//! The one error type of the crate.

use thiserror::Error;

/// Which end of a query an error is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum End {
    /// The start pose.
    Start,
    /// The goal pose.
    Goal,
}

impl std::fmt::Display for End {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            End::Start => "start",
            End::Goal => "goal",
        })
    }
}

/// Everything that can go wrong in c2path.
///
/// Every public function that can fail returns this error; no input makes the crate panic.
/// The `Display` text is one line, meant for end users (the CLI prints it after `error: `).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum Error {
    /// A number that must be finite is NaN or infinite.
    #[error("{name} must be a finite number, got {}", num(.value))]
    NonFinite {
        /// The parameter's name, as the user sees it.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A number is outside its documented range.
    #[error("{name} = {} is out of range: {expected}", num(.value))]
    OutOfRange {
        /// The parameter's name.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// The allowed range, in words.
        expected: &'static str,
    },
    /// The start or goal position lies outside the map.
    #[error("{end} ({}, {}) is outside the map", num(.x), num(.y))]
    OutsideMap {
        /// Start or goal.
        end: End,
        /// World x of the position (m).
        x: f64,
        /// World y of the position (m).
        y: f64,
    },
    /// No feasible robot position near the start or goal: it is in or too close to an obstacle.
    #[error("{end} ({}, {}) is blocked: the robot does not fit there", num(.x), num(.y))]
    Blocked {
        /// Start or goal.
        end: End,
        /// World x of the position (m).
        x: f64,
        /// World y of the position (m).
        y: f64,
    },
    /// The robot disk at the start or goal overlaps an obstacle (or leaves the map).
    #[error("{end} ({}, {}) is in collision: the robot disk of radius {} m is {distance:.3} m from an obstacle", num(.x), num(.y), num(.radius))]
    InCollision {
        /// Start or goal.
        end: End,
        /// World x of the position (m).
        x: f64,
        /// World y of the position (m).
        y: f64,
        /// Distance from the position to the nearest obstacle (m).
        distance: f64,
        /// The robot radius (m).
        radius: f64,
    },
    /// The goal cannot be reached from the start.
    #[error("no path: the goal is not reachable from the start ({expanded} positions searched){}", finer_hint(.finer))]
    NoPath {
        /// How many search nodes were expanded before the search ran dry.
        expanded: usize,
        /// A finer search cell size (m) that may find a path, where the cell size was set
        /// explicitly (with the default one, the planner tries the finer ones itself).
        finer: Option<f64>,
    },
    /// Start and goal are at the same position; there is nothing to plan.
    #[error("start and goal are at the same position")]
    StartEqualsGoal,
    /// The map (or the search lattice made from it) would exceed the documented size limit.
    #[error("map too large: {} cells exceeds the limit of {limit}", count(*.cells))]
    MapTooLarge {
        /// Requested number of cells.
        cells: u128,
        /// The limit.
        limit: usize,
    },
    /// The map has no cells, or the search lattice has no window position at all.
    #[error("map is empty: {reason}")]
    EmptyMap {
        /// Why.
        reason: &'static str,
    },
    /// A map or scenario file could not be read or parsed.
    #[error("bad map file: {reason}")]
    BadMap {
        /// What is wrong, with the line number where it applies.
        reason: String,
    },
    /// A smoothing method name that is not known.
    #[error("unknown method `{0}` (expected one of: {1})")]
    UnknownMethod(String, &'static str),
    /// A computation needed more work than its budget allows (it stopped instead of
    /// answering: a budget is never a reason for a wrong answer).
    #[error("{task} needs more than its budget of {budget} work units")]
    BudgetExceeded {
        /// What ran out.
        task: &'static str,
        /// The budget.
        budget: usize,
    },
    /// No curve within the curvature bound was found (see `PlanOptions::with_max_curvature`).
    #[error("no path within max curvature {} 1/m (best found: {} 1/m at s = {:.3} m)", num(.limit), num_up(.best), .at)]
    CurvatureBound {
        /// The bound K (1/m).
        limit: f64,
        /// The lowest largest |κ| of the curves tried (1/m).
        best: f64,
        /// Where that curve's |κ| peaks (arc length, m).
        at: f64,
    },
    /// The anchors given to the spline fit are unusable.
    #[error("bad anchors: {reason}")]
    BadAnchors {
        /// What is wrong.
        reason: String,
    },
}

impl Error {
    /// A stable, machine-readable name of the variant, in kebab case: `"non-finite"`,
    /// `"out-of-range"`, `"outside-map"`, `"blocked"`, `"in-collision"`, `"no-path"`,
    /// `"start-equals-goal"`, `"map-too-large"`, `"empty-map"`, `"bad-map"`,
    /// `"unknown-method"`, `"budget-exceeded"`, `"curvature-bound"`, `"bad-anchors"`.
    ///
    /// The skins use it instead of matching on variants: the browser binding's `Error.kind`,
    /// the Python package's `Error.kind`, the JSON of a failed plan. A name never changes once
    /// released; a new variant gets a new name.
    pub fn kind(&self) -> &'static str {
        match self {
            Error::NonFinite { .. } => "non-finite",
            Error::OutOfRange { .. } => "out-of-range",
            Error::OutsideMap { .. } => "outside-map",
            Error::Blocked { .. } => "blocked",
            Error::InCollision { .. } => "in-collision",
            Error::NoPath { .. } => "no-path",
            Error::StartEqualsGoal => "start-equals-goal",
            Error::MapTooLarge { .. } => "map-too-large",
            Error::EmptyMap { .. } => "empty-map",
            Error::BadMap { .. } => "bad-map",
            Error::UnknownMethod(..) => "unknown-method",
            Error::BudgetExceeded { .. } => "budget-exceeded",
            Error::CurvatureBound { .. } => "curvature-bound",
            Error::BadAnchors { .. } => "bad-anchors",
        }
    }

    /// The end of the query the error is about, for the errors that concern one.
    pub fn end(&self) -> Option<End> {
        match self {
            Error::OutsideMap { end, .. }
            | Error::Blocked { end, .. }
            | Error::InCollision { end, .. } => Some(*end),
            _ => None,
        }
    }

    /// True if the query is valid but has no path: an end where the robot does not fit
    /// ([`Error::Blocked`], [`Error::InCollision`]), a goal that cannot be reached
    /// ([`Error::NoPath`]) or not within the curvature bound ([`Error::CurvatureBound`]). The
    /// CLI exits with 3 for these, 2 for every other error.
    pub fn is_no_path(&self) -> bool {
        matches!(
            self,
            Error::Blocked { .. }
                | Error::InCollision { .. }
                | Error::NoPath { .. }
                | Error::CurvatureBound { .. }
        )
    }
}

/// The suggestion of [`Error::NoPath`].
fn finer_hint(finer: &Option<f64>) -> String {
    finer.map_or_else(String::new, |c| {
        format!("; a finer cell size (e.g. {}) may find one", num(&c))
    })
}

/// `Result` with this crate's [`Error`](enum@Error).
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Checks that `value` is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NonFinite { name, value })
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(Error::OutOfRange {
            name,
            value,
            expected: "must be > 0",
        })
    }
}

/// A number as an error message shows it: plain for everyday magnitudes, in scientific
/// notation for extreme ones (`1e300`, not three hundred digits), so the message stays short.
pub(crate) fn num(value: &f64) -> Num {
    Num(*value)
}

/// See [`num`].
pub(crate) struct Num(f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        if v == 0.0 || !v.is_finite() || (1e-4..1e9).contains(&v.abs()) {
            write!(f, "{v}")
        } else {
            write!(f, "{v:e}")
        }
    }
}

/// A computed value as an error message shows it, rounded *up* to four significant digits
/// (`3.892` for 3.8910579…), so that a message never shows a value that missed a bound as one
/// that meets it; extreme magnitudes and non-finite values as [`num`] shows them.
pub(crate) fn num_up(value: &f64) -> NumUp {
    NumUp(*value)
}

/// See [`num_up`].
pub(crate) struct NumUp(f64);

impl std::fmt::Display for NumUp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        if !(v > 0.0 && v.is_finite() && (1e-4..1e9).contains(&v)) {
            return num(&v).fmt(f);
        }
        // 10^(3 − e) with e the decimal exponent: four digits before the ceiling.
        let exponent = v.log10().floor() as i32;
        let scale = 10f64.powi(3 - exponent);
        let up = (v * scale).ceil() / scale;
        let decimals = (3 - exponent).max(0) as usize;
        write!(f, "{up:.decimals$}")
    }
}

/// A cell count as an error message shows it: exact up to 10⁹, then `8.50e19`.
pub(crate) fn count(cells: u128) -> String {
    if cells < 1_000_000_000 {
        cells.to_string()
    } else {
        format!("{:.2e}", cells as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every variant has its own kind, in kebab case; the no-path kinds are the CLI's exit 3.
    #[test]
    fn kinds_are_distinct_kebab_case_names() {
        let end = End::Goal;
        let all = [
            Error::NonFinite {
                name: "x",
                value: f64::NAN,
            },
            Error::OutOfRange {
                name: "x",
                value: 1.0,
                expected: "",
            },
            Error::OutsideMap {
                end,
                x: 0.0,
                y: 0.0,
            },
            Error::Blocked {
                end,
                x: 0.0,
                y: 0.0,
            },
            Error::InCollision {
                end,
                x: 0.0,
                y: 0.0,
                distance: 0.0,
                radius: 1.0,
            },
            Error::NoPath {
                expanded: 0,
                finer: None,
            },
            Error::StartEqualsGoal,
            Error::MapTooLarge { cells: 0, limit: 0 },
            Error::EmptyMap { reason: "" },
            Error::BadMap {
                reason: String::new(),
            },
            Error::UnknownMethod(String::new(), ""),
            Error::BudgetExceeded {
                task: "",
                budget: 0,
            },
            Error::CurvatureBound {
                limit: 1.0,
                best: 2.0,
                at: 0.0,
            },
            Error::BadAnchors {
                reason: String::new(),
            },
        ];
        let kinds: std::collections::HashSet<_> = all.iter().map(Error::kind).collect();
        assert_eq!(kinds.len(), all.len());
        for k in &kinds {
            assert!(k.chars().all(|c| c.is_ascii_lowercase() || c == '-'), "{k}");
        }
        let no_path: Vec<_> = all
            .iter()
            .filter(|e| e.is_no_path())
            .map(Error::kind)
            .collect();
        assert_eq!(
            no_path,
            ["blocked", "in-collision", "no-path", "curvature-bound"]
        );
        let with_end = all.iter().filter(|e| e.end() == Some(End::Goal)).count();
        assert_eq!(with_end, 3);
    }

    /// The curvature error shows the best value rounded up to four significant digits, never
    /// at or below the bound it missed, and the bound as given.
    #[test]
    fn curvature_bound_message_rounds_the_best_value_up() {
        let message = |limit: f64, best: f64| {
            Error::CurvatureBound {
                limit,
                best,
                at: 3.578,
            }
            .to_string()
        };
        assert_eq!(
            message(0.5, 3.8910579789913737),
            "no path within max curvature 0.5 1/m (best found: 3.892 1/m at s = 3.578 m)"
        );
        let shown = |best: f64| num_up(&best).to_string();
        assert_eq!(shown(2014.7230177834845), "2015");
        assert_eq!(shown(12345.6), "12350");
        assert_eq!(shown(0.012341), "0.01235");
        assert_eq!(shown(2.0), "2.000");
        assert_eq!(shown(2.0000001), "2.001");
        assert_eq!(shown(f64::INFINITY), "inf");
        assert_eq!(shown(3e12), "3e12");
        // Rounding up: the value shown is never below the value, over many magnitudes.
        for i in 0..2000 {
            let v = 1.0001f64.powi(i * 37) * 1.7e-4;
            if v < 1e9 {
                let back: f64 = shown(v).parse().unwrap();
                assert!(
                    back >= v && back <= v * 1.001 + 1e-12,
                    "{v} shown as {back}"
                );
            }
        }
    }
}
