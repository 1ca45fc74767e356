//! Issue 16, item 4: long paths. The default sample step works for any path the planner can
//! produce, a step set too small is refused before the work (naming the option), and the
//! regression method keeps the output of the full scan it replaced.

use c2path::nalgebra::Point2;
use c2path::{
    DEFAULT_SAMPLE_STEP, DEFAULT_SAMPLES, Error, Method, OccupancyGrid, PlanOptions, Planner, Pose,
    regression_search,
};
use c2path_suite::{SERPENTINE_RADIUS, serpentine};

/// A straight corridor 11 km long: 2200 × 3 px of 5 m, the middle row free.
fn corridor() -> OccupancyGrid {
    let (w, h) = (2200, 3);
    OccupancyGrid::from_blocked(
        w,
        h,
        5.0,
        Point2::origin(),
        (0..w * h).map(move |k| k / w != 1),
    )
    .unwrap()
}

/// Before: the default 1 cm step gave this 10.98 km path 1.098 × 10⁶ samples, and the plan
/// failed after planning with "sample step = 0.01 is out of range", an option the user never
/// set. Now the default step grows to length / 10⁵ and the plan reports it.
#[test]
fn the_default_sample_step_works_for_an_11_km_path() {
    let planner = Planner::new(corridor());
    let (start, goal) = (Pose::new(10.0, 7.5, 0.0), Pose::new(10_990.0, 7.5, 0.0));
    for method in Method::ALL {
        let options = PlanOptions::default()
            .with_robot_radius(2.0)
            .with_method(method);
        let plan = planner.plan(start, goal, &options).unwrap();
        assert!(
            (plan.length - 10_980.0).abs() < 1.0,
            "{method}: {}",
            plan.length
        );
        assert_eq!(plan.sample_step, plan.length / DEFAULT_SAMPLES as f64);
        // Every step, the end, and no more than the sharp-turn extras.
        let n = (plan.length / plan.sample_step).floor() as usize + 1;
        assert!(
            plan.samples.len() >= n && plan.samples.len() <= n + 1 + 64,
            "{}",
            plan.samples.len()
        );
    }
    // A short path keeps the 1 cm step.
    let short = planner
        .plan(
            start,
            Pose::new(30.0, 7.5, 0.0),
            &PlanOptions::default().with_robot_radius(2.0),
        )
        .unwrap();
    assert_eq!(short.sample_step, DEFAULT_SAMPLE_STEP);
}

/// A step the user set that is too small for the distance between the ends fails before the
/// search, naming the option: the goal here is walled off, and the error is still the step's,
/// not "no path".
#[test]
fn a_sample_step_too_small_for_the_query_is_refused_before_the_work() {
    let mut grid = corridor();
    grid.set(1000, 1, c2path::Occupancy::Occupied);
    let planner = Planner::new(grid);
    let (start, goal) = (Pose::new(10.0, 7.5, 0.0), Pose::new(10_990.0, 7.5, 0.0));
    let options = PlanOptions::default()
        .with_robot_radius(2.0)
        .with_sample_step(0.001);
    match planner.plan(start, goal, &options) {
        Err(Error::OutOfRange { name, value, .. }) => {
            assert_eq!((name, value), ("sample step", 0.001));
        }
        other => panic!("{other:?}"),
    }
    // Unset, the same query is the map's answer.
    let unset = options.with_sample_step(None);
    assert!(matches!(
        planner.plan(start, goal, &unset),
        Err(Error::NoPath { .. })
    ));
}

/// The regression method through the planner against the full scan (`regression_search`,
/// the old algorithm, kept public as the oracle) on the serpentine: the same anchors.
#[test]
fn regression_keeps_the_output_of_the_full_scan_on_the_serpentine() {
    let (grid, start, goal) = serpentine(96);
    let planner = Planner::new(grid);
    let options = PlanOptions::default()
        .with_robot_radius(SERPENTINE_RADIUS)
        .with_method(Method::Regression);
    let plan = planner.plan(start, goal, &options).unwrap();
    let scan = regression_search(&plan.waypoints, |a, b| {
        matches!(
            planner.obstacles().segment_clear(a, b, SERPENTINE_RADIUS),
            Ok(true)
        )
    });
    assert!(plan.waypoints.len() > 1000, "{}", plan.waypoints.len());
    assert!(scan.len() > 40, "{}", scan.len());
    assert_eq!(plan.anchors, scan);
}

/// Before: on the 1024² px serpentine (12.9 km) the safe plan was not certified (506
/// violations, two at every U-turn, 15 s of refinement rounds and the dense fallback; from
/// 768² px on): the taut polyline was given at most 125 000 evenly spaced points, 10 cm
/// apart here, which cut the corners it rounds round each wall end at r + δ by more than δ.
/// Now every vertex is kept (`taut::resample_long`), and the first curve is certified.
#[test]
fn safe_is_certified_on_the_13_km_serpentine() {
    let (grid, start, goal) = serpentine(1024);
    let planner = Planner::new(grid);
    let options = PlanOptions::default().with_robot_radius(SERPENTINE_RADIUS);
    let plan = planner.plan(start, goal, &options).unwrap();
    assert!(plan.length > 12_800.0, "{}", plan.length);
    assert!(
        plan.clearance.certified,
        "{:?}",
        plan.clearance.violations.len()
    );
    assert!(plan.clearance.violations.is_empty());
    assert!(plan.clearance.min_distance >= SERPENTINE_RADIUS - c2path::TOUCH_TOLERANCE);
    let report = plan.safe.unwrap();
    assert_eq!((report.rounds, report.fallback), (0, false));
}
