//! What a plan returns: the path and everything measured on it, the one schema of the plan
//! for every skin (CLI JSON, browser, Python).

use nalgebra::Point2;

use super::ends::Turn;
#[cfg(doc)]
use super::options::PlanOptions;
use super::options::Pose;
use crate::clearance::ClearanceReport;
use crate::curve::{Sample, Spline};
use crate::plan::SafeReport;
use crate::profile::Profile;
use crate::resample::Method;
use crate::search::{LatticePath, SearchAlgorithm, SearchLattice};

/// What the search stage did.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SearchStats {
    /// The lattice search that ran (`"astar"`, `"jps"`).
    pub algorithm: SearchAlgorithm,
    /// Search cell side `c` (m).
    pub cell_size: f64,
    /// Window side `k` (cells).
    pub window: usize,
    /// Nodes expanded by A\*.
    pub expanded: usize,
    /// Length of the lattice path (m).
    pub lattice_length: f64,
}

impl SearchStats {
    /// The statistics of `path`, found on `lattice`.
    pub(crate) fn of(
        algorithm: SearchAlgorithm,
        lattice: &SearchLattice,
        path: &LatticePath,
    ) -> Self {
        SearchStats {
            algorithm,
            cell_size: lattice.cell_size(),
            window: lattice.window(),
            expanded: path.expanded,
            lattice_length: path.cost,
        }
    }
}

/// A planned path and what it took.
///
/// This is the schema of the plan as it leaves the library: serialised with serde, it is the
/// CLI's `--json` document (inside a [`PlanReport`], which adds the map's name and the time),
/// the browser binding's plan object and the Python package's `Plan.to_dict()`. Points are
/// `[x, y]` arrays, poses `[x, y, heading]`, samples `[s, x, y, heading, curvature]`; the
/// curve is written as `segments`, four control points each.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Plan {
    /// The method that chose the anchors.
    pub method: Method,
    /// The robot radius r (m) the plan was made and checked for.
    pub robot_radius: f64,
    /// The spacing `h` used (m).
    pub spacing: f64,
    /// The start pose asked for.
    pub start: Pose,
    /// The goal pose asked for.
    pub goal: Pose,
    /// Search statistics.
    pub search: SearchStats,
    /// The A\* waypoints: start, lattice positions, goal.
    pub waypoints: Vec<Point2<f64>>,
    /// The anchors of the final curve.
    pub anchors: Vec<Point2<f64>>,
    /// The final C² curve.
    #[cfg_attr(feature = "serde", serde(rename = "segments"))]
    pub spline: Spline,
    /// Its arc length (m).
    pub length: f64,
    /// Its largest |κ| (1/m).
    pub max_abs_curvature: f64,
    /// The arc-length step of the samples (m): as set, or the default for this length
    /// ([`PlanOptions::sample_step_for`](crate::PlanOptions::sample_step_for)).
    pub sample_step: f64,
    /// Samples every `sample_step` of arc length, plus the end.
    pub samples: Vec<Sample>,
    /// The certified clearance check of the final curve (for every method).
    pub clearance: ClearanceReport,
    /// What the safe method changed (`None` for the other methods).
    pub safe: Option<SafeReport>,
    /// The turns in place at the ends (empty when the curve meets both headings itself; see
    /// [`EndTurns`](crate::EndTurns)).
    pub turns: Vec<Turn>,
    /// The time-optimal speed profile along `samples` for the robot's limits
    /// ([`PlanOptions::with_profile`]).
    pub profile: Profile,
}

/// A plan with what the caller knows about it: the map's name and the time planning took.
/// Its serialisation is the CLI's `--json` document, key for key.
#[cfg(feature = "serde")]
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct PlanReport<'a> {
    /// The map's name (a file path, or what the caller calls it).
    pub map: &'a str,
    /// The plan.
    #[serde(flatten)]
    pub plan: &'a Plan,
    /// Wall-clock time of planning (ms), measured by the caller.
    pub time_ms: f64,
}

#[cfg(all(test, feature = "serde"))]
mod tests {
    use super::*;
    use crate::map::{Occupancy, OccupancyGrid};
    use crate::plan::{PlanOptions, Planner};
    use serde_json::{Value, json};

    fn plan(method: Method) -> Plan {
        let grid = OccupancyGrid::filled(40, 30, 0.05, Point2::origin(), Occupancy::Free).unwrap();
        Planner::new(grid)
            .plan(
                Pose::new(0.4, 0.4, 0.0),
                Pose::new(1.6, 1.1, 1.0),
                &PlanOptions::default().with_method(method),
            )
            .unwrap()
    }

    /// The keys of `v`, recursively (an array stands for its first element).
    fn keys(v: &Value, path: &str, out: &mut Vec<String>) {
        match v {
            Value::Object(m) => {
                for (k, x) in m {
                    let p = format!("{path}/{k}");
                    out.push(p.clone());
                    keys(x, &p, out);
                }
            }
            Value::Array(a) => {
                if let Some(x) = a.first() {
                    keys(x, &format!("{path}[]"), out);
                }
            }
            _ => {}
        }
    }

    /// The report is the CLI's documented JSON, key for key, and the plan reads back from it.
    #[test]
    fn the_report_is_the_documented_schema_and_round_trips() {
        let p = plan(Method::Safe);
        let v = serde_json::to_value(PlanReport {
            map: "room",
            plan: &p,
            time_ms: 1.5,
        })
        .unwrap();
        let mut got = Vec::new();
        keys(&v, "", &mut got);
        let top: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
        let mut want = vec![
            "map",
            "method",
            "robot_radius",
            "spacing",
            "start",
            "goal",
            "search",
            "waypoints",
            "anchors",
            "segments",
            "length",
            "max_abs_curvature",
            "sample_step",
            "samples",
            "clearance",
            "safe",
            "turns",
            "profile",
            "time_ms",
        ];
        want.sort_unstable(); // a serde_json map is sorted
        assert_eq!(top, want);
        for nested in [
            "/search/algorithm",
            "/search/cell_size",
            "/search/window",
            "/search/expanded",
            "/search/lattice_length",
            "/clearance/robot_radius",
            "/clearance/min_distance",
            "/clearance/collision_free",
            "/clearance/certified",
            "/clearance/violations",
            "/safe/margin",
            "/safe/pushed",
            "/safe/front_end",
            "/profile/travel_time",
            "/profile/options/max_wheel_speed",
            "/profile/omega_right",
        ] {
            assert!(got.iter().any(|k| k == nested), "{nested} missing: {got:?}");
        }
        assert_eq!(v["start"], json!([0.4, 0.4, 0.0]));
        assert_eq!(v["method"], json!("safe"));
        let s = &p.samples[3];
        assert_eq!(
            v["samples"][3],
            json!([s.s, s.x, s.y, s.heading, s.curvature])
        );
        assert_eq!(v["segments"][0][0], json!([0.4, 0.4]));
        assert_eq!(v["time_ms"], json!(1.5));
        // The plan's part reads back into an equal plan (through a Value: no float text).
        let back: Plan = serde_json::from_value(v.clone()).unwrap();
        assert_eq!(back, p);
        assert_eq!(
            serde_json::to_value(plan(Method::Raw)).unwrap()["safe"],
            Value::Null
        );
    }

    /// Options read from JSON: a missing key is the default, an unknown key or a wrong type
    /// is an error, and the values are checked when planning.
    #[test]
    fn options_deserialise_with_defaults_and_no_unknown_keys() {
        let o: PlanOptions = serde_json::from_value(json!({})).unwrap();
        assert_eq!(o, PlanOptions::default());
        let o: PlanOptions =
            serde_json::from_value(json!({"robot_radius": 0.3, "method": "raw"})).unwrap();
        assert_eq!(
            o,
            PlanOptions::default()
                .with_robot_radius(0.3)
                .with_method(Method::Raw)
        );
        assert_eq!(o.cell_size(), 0.3);
        for bad in [
            json!({"robotRadius": 0.3}),
            json!({"robot_radius": "big"}),
            json!({"method": "spline"}),
        ] {
            assert!(
                serde_json::from_value::<PlanOptions>(bad.clone()).is_err(),
                "{bad}"
            );
        }
        let o: PlanOptions = serde_json::from_value(json!({"robot_radius": -1.0})).unwrap();
        assert!(o.validate().is_err());
        let d = serde_json::to_value(PlanOptions::default()).unwrap();
        assert_eq!(d["robot_radius"], json!(0.2));
        assert_eq!(d["cell_size"], Value::Null);
    }
}
