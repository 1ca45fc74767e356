//! Issue 14: drivable ends and the curvature bound, on a room and on the bundled maze.
//!
//! Each end mode with headings opposite to the way out and the way in; the curve's end
//! tangents exactly as the turns say; the travel time with the turns; the curvature bound
//! met (checked against a dense search independent of the exact maximum) or refused with a
//! typed error.

use std::f64::consts::PI;

use c2path::nalgebra::Point2;
use c2path::{EndTurns, Error, Method, Occupancy, OccupancyGrid, Plan, PlanOptions, Planner, Pose};

/// A 6 m × 3 m room at 5 cm per pixel, free.
fn room() -> Planner {
    Planner::new(OccupancyGrid::filled(120, 60, 0.05, Point2::origin(), Occupancy::Free).unwrap())
}

/// The signed angle from heading `a` to heading `b`, in (−π, π].
fn turn(a: f64, b: f64) -> f64 {
    let d = (b - a).rem_euclid(2.0 * PI);
    if d > PI { d - 2.0 * PI } else { d }
}

fn start_tangent(p: &Plan) -> f64 {
    p.spline.segments()[0].heading(0.0)
}

fn end_tangent(p: &Plan) -> f64 {
    let s = p.spline.segments();
    s[s.len() - 1].heading(1.0)
}

/// The largest |κ| found by sampling every segment at 2 000 parameter steps: a lower bound
/// of the true maximum, independent of the exact one.
fn dense_max_curvature(p: &Plan) -> f64 {
    p.spline
        .segments()
        .iter()
        .flat_map(|b| (0..=2000).map(move |i| b.curvature(f64::from(i) / 2000.0).abs()))
        .fold(0.0, f64::max)
}

/// The way out goes east: a start heading west (opposite) and a goal heading east when the
/// path arrives going west into it… here the goal is east of the start, so the way in goes
/// east too and the goal heading west is opposite to it.
fn opposite_query() -> (Pose, Pose) {
    (Pose::new(1.0, 1.5, PI), Pose::new(5.0, 1.5, PI))
}

#[test]
fn curve_ends_meet_the_headings_and_rotate_ends_turn_in_place() {
    let planner = room();
    let (start, goal) = opposite_query();
    let base = PlanOptions::default();
    // The paper's ends: no turn, the curve leaves and arrives along the headings, exactly.
    let curve = planner
        .plan(start, goal, &base.clone().with_end_turns(EndTurns::Curve))
        .unwrap();
    assert!(curve.turns.is_empty());
    assert!(turn(start_tangent(&curve), start.heading).abs() < 1e-12);
    assert!(turn(end_tangent(&curve), goal.heading).abs() < 1e-12);
    // It has to loop twice for that: tight turns at both ends.
    assert!(curve.max_abs_curvature > 2.0 / base.robot_radius());
    // Turns in place: from the start heading to the way out (east), from the way in (east)
    // to the goal heading; the curve in between is the straight line.
    let rotate = planner
        .plan(start, goal, &base.clone().with_end_turns(EndTurns::Rotate))
        .unwrap();
    assert_eq!(rotate.turns.len(), 2);
    let (t0, t1) = (rotate.turns[0], rotate.turns[1]);
    assert_eq!(t0.at, c2path::End::Start);
    assert_eq!(t1.at, c2path::End::Goal);
    assert_eq!(t0.from, start.heading);
    assert_eq!(t1.to, goal.heading);
    assert!(turn(t0.to, 0.0).abs() < 1e-12, "{t0:?}");
    assert!(turn(t1.from, 0.0).abs() < 1e-12, "{t1:?}");
    assert_eq!(t0.to, start_tangent(&rotate));
    assert!(turn(t1.from, end_tangent(&rotate)).abs() < 1e-12);
    assert!(
        rotate.max_abs_curvature < 1e-9,
        "a straight line: {}",
        rotate.max_abs_curvature
    );
    assert!((rotate.length - 4.0).abs() < 1e-9);
    // Each half turn takes the fastest in-place time; the travel time adds both to the
    // driving time, and the robot starts driving after the first.
    let o = base.profile();
    let half = o.turn_duration(PI);
    assert!((t0.duration - half).abs() < 1e-12 && (t1.duration - half).abs() < 1e-12);
    assert!((rotate.profile.t[0] - half).abs() < 1e-12);
    let drive = rotate.profile.t[rotate.profile.t.len() - 1] - half;
    assert!((rotate.profile.travel_time - (drive + 2.0 * half)).abs() < 1e-9);
    // Auto: the loops are tighter than 2/r, so both ends turn in place.
    let auto = planner.plan(start, goal, &base).unwrap();
    assert_eq!(auto.turns, rotate.turns);
    assert_eq!(auto.length, rotate.length);
}

#[test]
fn auto_keeps_the_curve_where_the_heading_already_fits() {
    let planner = room();
    // Start heading east (the way out), goal heading 20° off the way in: no start turn; at
    // the goal the curve bends gently, which is faster than stopping to turn.
    let (start, goal) = (Pose::new(1.0, 1.5, 0.0), Pose::new(5.0, 1.5, 0.35));
    let auto = planner.plan(start, goal, &PlanOptions::default()).unwrap();
    assert!(auto.turns.is_empty(), "{:?}", auto.turns);
    assert!(turn(start_tangent(&auto), start.heading).abs() < 1e-12);
    assert!(turn(end_tangent(&auto), goal.heading).abs() < 1e-12);
    assert!(auto.clearance.certified);
}

#[test]
fn the_paper_methods_keep_the_papers_ends_by_default() {
    let planner = room();
    let (start, goal) = opposite_query();
    for m in [Method::Raw, Method::Regression, Method::Reproduce] {
        let o = PlanOptions::default().with_method(m);
        assert_eq!(o.end_turns(), EndTurns::Curve);
        let p = planner.plan(start, goal, &o).unwrap();
        assert!(p.turns.is_empty(), "{m}");
        assert!(turn(start_tangent(&p), start.heading).abs() < 1e-12, "{m}");
        // and they can turn in place when asked
        let r = planner
            .plan(start, goal, &o.with_end_turns(EndTurns::Rotate))
            .unwrap();
        assert_eq!(r.turns.len(), 2, "{m}");
    }
}

#[test]
fn opposite_headings_on_the_maze_give_no_near_cusp() {
    let (grid, settings) = c2path_suite::maze();
    let planner = Planner::new(grid);
    let r = PlanOptions::default().robot_radius();
    for (start, goal) in settings {
        // Both headings reversed: the start faces away from the way out, the goal heading
        // points back the way the path arrives.
        let start = Pose::new(start.position.x, start.position.y, start.heading + PI);
        let goal = Pose::new(goal.position.x, goal.position.y, goal.heading + PI);
        let paper = planner
            .plan(
                start,
                goal,
                &PlanOptions::default().with_end_turns(EndTurns::Curve),
            )
            .unwrap();
        let safe = planner.plan(start, goal, &PlanOptions::default()).unwrap();
        assert!(safe.clearance.certified);
        assert!(!safe.turns.is_empty());
        assert!(
            safe.max_abs_curvature <= 4.0 / r,
            "{} 1/m (the paper's ends: {})",
            safe.max_abs_curvature,
            paper.max_abs_curvature
        );
        // No cusp: the heading turns by at most 60° within any centimetre.
        for w in safe.samples.windows(2) {
            let ds = w[1].s - w[0].s;
            if ds <= 0.01 {
                assert!(turn(w[0].heading, w[1].heading).abs() <= PI / 3.0);
            }
        }
    }
}

#[test]
fn the_curvature_bound_is_met_or_refused() {
    let (grid, settings) = c2path_suite::maze();
    let planner = Planner::new(grid);
    let r = PlanOptions::default().robot_radius();
    for &(start, goal) in &settings {
        let o = PlanOptions::default().with_max_curvature(2.0 / r);
        let p = planner.plan(start, goal, &o).unwrap();
        assert!(p.clearance.certified);
        assert!(p.max_abs_curvature <= 2.0 / r);
        let dense = dense_max_curvature(&p);
        assert!(
            dense <= p.max_abs_curvature * (1.0 + 1e-12),
            "{dense} > {}",
            p.max_abs_curvature
        );
        // A bound no curve through this maze can meet: turns of radius ≥ 100 m.
        let e = planner
            .plan(start, goal, &o.with_max_curvature(0.01))
            .unwrap_err();
        let Error::CurvatureBound { limit, best, at } = e else {
            panic!("{e:?}")
        };
        assert_eq!(limit, 0.01);
        assert!(best > 0.01 && at >= 0.0);
        assert_eq!(e.kind(), "curvature-bound");
        assert!(e.is_no_path());
        assert!(
            e.to_string()
                .starts_with("no path within max curvature 0.01 1/m (best found: ")
        );
    }
    // The paper's methods are only checked against the bound: the raw curve's spikes fail.
    let (start, goal) = settings[0];
    let raw = PlanOptions::default()
        .with_method(Method::Raw)
        .with_max_curvature(2.0 / r);
    assert!(matches!(
        planner.plan(start, goal, &raw),
        Err(Error::CurvatureBound { .. })
    ));
    // A bound must be a positive number.
    for bad in [0.0, -1.0, f64::NAN] {
        let o = PlanOptions::default().with_max_curvature(bad);
        assert!(o.validate().is_err(), "{bad}");
    }
}

/// Issue 17, item 4: the paper's lattice (c = r, aligned to the map's origin) can miss a
/// passage the robot fits through; with the default cell size the planner tries finer
/// lattices before there is no path, and with an explicit one its error suggests a finer one.
#[test]
fn a_coarse_lattice_retries_finer_cells() {
    let (grid, settings) = c2path_suite::maze();
    let planner = Planner::new(grid);
    let (start, goal) = settings[0];
    // r = 0.35 m: c = r finds no path through the 0.9 m corridors, finer cells do.
    let o = PlanOptions::default()
        .with_robot_radius(0.35)
        .with_method(Method::Reproduce);
    let p = planner.plan(start, goal, &o).unwrap();
    assert!(p.search.cell_size < 0.35, "{}", p.search.cell_size);
    let e = planner
        .plan(start, goal, &o.clone().with_cell_size(0.35))
        .unwrap_err();
    let Error::NoPath { finer, .. } = e else {
        panic!("{e:?}")
    };
    assert_eq!(finer, Some(0.175));
    assert!(
        e.to_string()
            .ends_with("; a finer cell size (e.g. 0.175) may find one"),
        "{e}"
    );
    // The safe method searches one cell per pixel anyway; with the coarse cell set, its
    // error suggests the finer one too.
    let safe = PlanOptions::default().with_robot_radius(0.35);
    assert!(
        planner
            .plan(start, goal, &safe)
            .unwrap()
            .clearance
            .certified
    );
    let e = planner
        .plan(start, goal, &safe.with_cell_size(0.35))
        .unwrap_err();
    assert!(
        matches!(e, Error::NoPath { finer: Some(f), .. } if f == 0.175),
        "{e:?}"
    );
}

/// Ends with no slack at all: the start (maze) or the goal (TurtleBot3) exactly r from a
/// wall. The taut leg from such an end must leave the wall (before: it ran along it at
/// r + 4 mm for 1.6 m and the curve turned at 174 1/m at the next corner), and a turned end
/// must not leave towards the wall (before: the TurtleBot3 goal was reached along a chord
/// 9° into the wall, 0.08 mm inside the clearance, uncertified).
#[test]
fn ends_exactly_r_from_a_wall_are_certified_and_drivable() {
    let (grid, _) = c2path_suite::maze();
    let maze = Planner::new(grid);
    let ros = c2path::load_ros_map(c2path_suite::asset("ros/turtlebot3_world.yaml")).unwrap();
    let turtlebot = Planner::new(ros);
    let r = PlanOptions::default().robot_radius();
    let cases = [
        // The maze's wall from y = 4.2 m above the start, which heads along it.
        (
            &maze,
            Pose::new(4.5, 4.0, 0.0),
            Pose::new(7.5, 6.0, PI / 4.0),
        ),
        // The TurtleBot3 goal 0.2 m east of a pixel corner at (1.3, −1.0).
        (
            &turtlebot,
            Pose::new(-1.5, 1.0, 0.0),
            Pose::new(1.5, -1.0, 0.0),
        ),
    ];
    for (planner, start, goal) in cases {
        let end = [start.position, goal.position]
            .map(|p| planner.obstacles().distance(p))
            .into_iter()
            .fold(f64::INFINITY, f64::min);
        assert!(
            (end - r).abs() < 1e-12,
            "an end exactly r from a wall: {end}"
        );
        let p = planner.plan(start, goal, &PlanOptions::default()).unwrap();
        assert!(
            p.clearance.certified,
            "{start:?} → {goal:?}: {:?}",
            p.clearance
        );
        assert!(
            p.max_abs_curvature <= 4.0 / r && dense_max_curvature(&p) <= p.max_abs_curvature,
            "{start:?} → {goal:?}: {} 1/m",
            p.max_abs_curvature
        );
    }
}

/// Two random queries on the bundled maze whose curves follow a diagonal gap (the route of
/// a disk slightly larger than the robot), where the refinement packs anchors. Before the
/// refined anchors were graded, the first reached |κ| = 3.3·10¹⁰ 1/m 0.8 m before the goal
/// (gaps of 3.2 cm beside 19.9 cm); before the finished curve's ends were checked, the
/// second's refinement bent its start to 25.8 1/m (5.2/r) after the sketch had been judged
/// gentle enough to keep the start heading. Now both stay within 4/r (the exact maximum,
/// and a dense search below it), certified, with no neighbouring anchor gaps more than
/// 2.5 times apart, and the second turns in place at the start.
#[test]
fn refined_curves_through_gaps_stay_drivable() {
    let (grid, _) = c2path_suite::maze();
    let planner = Planner::new(grid);
    let options = PlanOptions::default();
    let r = options.robot_radius();
    let deg = PI / 180.0;
    let queries = [
        (
            Pose::new(
                0.766_139_545_863_851_6,
                2.046_546_405_315_422,
                -29.109_944_314_272_497 * deg,
            ),
            Pose::new(
                5.532_650_040_608_67,
                1.352_081_049_888_680_4,
                14.646_918_791_571_295 * deg,
            ),
        ),
        (
            Pose::new(
                2.712_354_840_116_775,
                3.472_289_664_206_013_3,
                -44.756_385_655_098_54 * deg,
            ),
            Pose::new(
                0.774_295_159_848_550_6,
                1.844_024_140_531_388_6,
                -144.558_327_398_592_7 * deg,
            ),
        ),
    ];
    for (i, (start, goal)) in queries.into_iter().enumerate() {
        let plan = planner.plan(start, goal, &options).unwrap();
        let safe = plan.safe.unwrap();
        assert!(safe.through_gap && safe.rounds > 0, "{i}: {safe:?}");
        assert!(plan.clearance.certified, "{i}");
        let dense = dense_max_curvature(&plan);
        assert!(dense <= plan.max_abs_curvature * (1.0 + 1e-9), "{i}");
        assert!(
            plan.max_abs_curvature <= 4.0 / r,
            "{i}: {} 1/m",
            plan.max_abs_curvature
        );
        let anchors = plan.spline.anchors();
        let gaps: Vec<f64> = anchors.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
        for w in gaps.windows(2) {
            assert!(w[0] <= 2.5 * w[1] && w[1] <= 2.5 * w[0], "{i}: {w:?}");
        }
        for t in &plan.turns {
            let tangent = match t.at {
                c2path::End::Start => start_tangent(&plan),
                c2path::End::Goal => end_tangent(&plan),
            };
            let curve_side = if t.at == c2path::End::Start {
                t.to
            } else {
                t.from
            };
            assert!(turn(tangent, curve_side).abs() < 1e-9, "{i}: {t:?}");
        }
        if i == 1 {
            assert!(
                plan.turns.iter().any(|t| t.at == c2path::End::Start),
                "{:?}",
                plan.turns
            );
        }
    }
}
