//! The pipeline on the bundled maze with the paper's Table I settings.

use c2path::nalgebra::Point2;
use c2path::{
    ArcLengthTable, DEFAULT_ACCURACY, MAX_SAMPLE_TURN, Method, PlanOptions, Planner, Pose, Spline,
};

fn maze() -> (Planner, Vec<(Pose, Pose)>) {
    let (grid, poses) = c2path_suite::maze();
    assert_eq!((grid.width(), grid.height()), (200, 170));
    (Planner::new(grid), poses)
}

#[test]
fn reproduce_is_smoother_than_raw_in_both_settings() {
    let (planner, settings) = maze();
    assert_eq!(settings.len(), 2);
    for (i, &(start, goal)) in settings.iter().enumerate() {
        let k = |m| {
            let plan = planner
                .plan(start, goal, &PlanOptions::default().with_method(m))
                .unwrap();
            plan.max_abs_curvature
        };
        let (raw, reproduce) = (k(Method::Raw), k(Method::Reproduce));
        eprintln!(
            "setting {}: max |κ| raw {raw:.3}, reproduce {reproduce:.3}",
            i + 1
        );
        assert!(reproduce < raw, "setting {}: {reproduce} vs {raw}", i + 1);
    }
}

#[test]
fn reproduce_anchors_are_equidistant_on_the_first_curve() {
    let (planner, settings) = maze();
    let (start, goal) = settings[0];
    // The paper's reproduce method (the default is now `safe`, which refines these anchors).
    let opts = PlanOptions::default().with_method(Method::Reproduce);
    let raw = planner
        .plan(start, goal, &opts.clone().with_method(Method::Raw))
        .unwrap();
    let plan = planner.plan(start, goal, &opts).unwrap();
    assert_eq!(plan.anchors[0], start.position);
    assert_eq!(*plan.anchors.last().unwrap(), goal.position);
    // Locate every anchor on the raw curve by its arc length and compare the gaps.
    let first = Spline::fit(&raw.waypoints, start.heading, goal.heading).unwrap();
    let table = ArcLengthTable::new(&first, DEFAULT_ACCURACY).unwrap();
    let total = table.total_length();
    let m = plan.anchors.len() - 1;
    assert_eq!(m, (total / 0.8).ceil() as usize);
    let gap = total / m as f64;
    assert!(gap <= 0.8);
    for (i, a) in plan.anchors.iter().enumerate() {
        let (seg, u) = table.locate(i as f64 * gap);
        let p = first.segments()[seg].eval(u);
        assert!((p - a).norm() < 1e-9, "anchor {i}");
        let s = table.length_at(seg, u).unwrap();
        assert!(
            (s - i as f64 * gap).abs() <= 1e-6 * gap,
            "anchor {i}: s = {s}"
        );
    }
}

#[test]
fn regression_keeps_a_subsequence_with_long_hops() {
    let (planner, settings) = maze();
    for &(start, goal) in &settings {
        let plan = planner
            .plan(
                start,
                goal,
                &PlanOptions::default().with_method(Method::Regression),
            )
            .unwrap();
        let w = &plan.waypoints;
        let mut idx = Vec::new();
        let mut from = 0;
        for a in &plan.anchors {
            let k = from
                + w[from..]
                    .iter()
                    .position(|p| p == a)
                    .expect("anchor not a waypoint");
            idx.push(k);
            from = k + 1;
        }
        assert_eq!(idx[0], 0);
        assert_eq!(*idx.last().unwrap(), w.len() - 1);
        // visible hops: far fewer anchors than waypoints, and some hop skips several
        assert!(
            plan.anchors.len() * 3 < w.len(),
            "{} of {}",
            plan.anchors.len(),
            w.len()
        );
        assert!(idx.windows(2).any(|p| p[1] - p[0] >= 5));
        // every hop is clear for the robot disk
        for p in plan.anchors.windows(2) {
            if p[1] != w[w.len() - 1] && p[0] != w[0] {
                assert!(planner.obstacles().segment_clear(p[0], p[1], 0.2).unwrap());
            }
        }
    }
}

#[test]
fn samples_cover_the_curve_at_the_requested_step() {
    let (planner, settings) = maze();
    let (start, goal) = settings[1];
    let step = 0.05;
    let plan = planner
        .plan(start, goal, &PlanOptions::default().with_sample_step(step))
        .unwrap();
    let n = plan.samples.len();
    // Every multiple of the step is a sample, exactly.
    let regular: Vec<f64> = plan
        .samples
        .iter()
        .map(|p| p.s)
        .filter(|s| (s / step - (s / step).round()).abs() < 1e-9)
        .collect();
    assert_eq!(regular.len(), (plan.length / step).floor() as usize + 1);
    for (i, s) in regular.iter().enumerate() {
        assert!((s - step * i as f64).abs() < 1e-12);
    }
    let last = plan.samples[n - 1];
    assert!((last.s - plan.length).abs() < 1e-12);
    assert!((Point2::new(last.x, last.y) - goal.position).norm() < 1e-12);
    assert!((plan.samples[0].heading - start.heading).abs() < 1e-12);
    // Between them, samples where a segment turns faster than MAX_SAMPLE_TURN per step, and
    // only there; consecutive samples are at most a step apart along the curve, so in the
    // plane too.
    let table = ArcLengthTable::new(&plan.spline, 1e-9).unwrap();
    for p in &plan.samples {
        if regular.contains(&p.s) || p.s == plan.length {
            continue;
        }
        let (seg, _) = table.locate(p.s);
        let peak = plan.spline.segments()[seg].max_abs_curvature().value;
        assert!(
            peak * step > MAX_SAMPLE_TURN,
            "extra sample at {} (κ {peak})",
            p.s
        );
    }
    for p in plan.samples.windows(2) {
        assert!(p[1].s > p[0].s);
        let d = (Point2::new(p[1].x, p[1].y) - Point2::new(p[0].x, p[0].y)).norm();
        assert!(d <= step + 1e-9, "{d}");
    }
}

#[test]
fn replanning_with_cached_lattices_gives_the_fresh_planners_plans() {
    // Six settings (more than the planner keeps lattices for), each planned three times in
    // turn, plus a different query between: every plan equals a fresh planner's, so the
    // cached lattices (and their eviction) change nothing but the time.
    let (planner, settings) = maze();
    let (grid, _) = c2path_suite::maze();
    let options: Vec<PlanOptions> = [(0.2, 0.2), (0.2, 0.1), (0.15, 0.15), (0.25, 0.2)]
        .iter()
        .flat_map(|&(r, c)| {
            let base = PlanOptions::default()
                .with_robot_radius(r)
                .with_cell_size(c);
            [base.clone(), base.with_method(Method::Reproduce)]
        })
        .take(6)
        .collect();
    let mut planned = 0;
    for round in 0..3 {
        for (i, o) in options.iter().enumerate() {
            let (start, goal) = settings[(i + round) % 2];
            let cached = planner.plan(start, goal, o);
            let fresh = Planner::new(grid.clone()).plan(start, goal, o);
            assert_eq!(cached, fresh, "round {round}, options {i}");
            planned += usize::from(cached.is_ok());
        }
    }
    assert_eq!(planned, 18, "every setting has a path");
}
