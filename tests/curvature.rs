//! The exact max |κ| (issue 14) against the sampled search it replaced, on a sharp turn and on
//! the bundled maze's plans: never below it, and where it differs, by how much.

use c2path::nalgebra::Point2;
use c2path::{CubicBezier, Method, PlanOptions, Planner};
use c2path_suite::sampled_max_abs_curvature;

/// max |κ| of `seg` by 10⁶ equal steps of u (f64): a lower bound, close on smooth peaks.
fn dense(seg: &CubicBezier) -> f64 {
    (0..=1_000_000)
        .map(|i| seg.curvature(f64::from(i) / 1e6).abs())
        .fold(0.0, f64::max)
}

#[test]
fn the_sampled_search_ran_low_on_a_sharp_turn() {
    // Found by a random search of 3000 sharp turns: the peak lies between two of the 33
    // samples and the golden refinement stopped when its probes, straddling the peak, agreed
    // to 0.1 %.
    let p = [
        (0.0, 0.0),
        (1.0, 0.0),
        (0.157_75, 0.028_5),
        (0.027_7, 0.437_3),
    ]
    .map(|(x, y)| Point2::new(x, y));
    let seg = CubicBezier::new(p[0], p[1], p[2], p[3]);
    let exact = seg.max_abs_curvature().value;
    let old = sampled_max_abs_curvature(&seg, 1e-3);
    let dense = dense(&seg);
    eprintln!("exact {exact}, sampled {old}, 10⁶ samples {dense}");
    assert!(
        exact >= dense && exact <= dense * (1.0 + 1e-6),
        "{exact} vs {dense}"
    );
    assert!(old < exact * (1.0 - 0.02), "{old} vs {exact}");
}

#[test]
fn exact_is_never_below_the_sampled_search_on_the_maze_plans() {
    let (grid, settings) = c2path_suite::maze();
    let planner = Planner::new(grid);
    for (i, &(start, goal)) in settings.iter().enumerate() {
        for m in [
            Method::Raw,
            Method::Regression,
            Method::Reproduce,
            Method::Safe,
        ] {
            let plan = planner
                .plan(start, goal, &PlanOptions::default().with_method(m))
                .unwrap();
            let at = plan.spline.max_abs_curvature_at();
            assert_eq!(at.value, plan.max_abs_curvature);
            let old = plan
                .spline
                .segments()
                .iter()
                .map(|s| sampled_max_abs_curvature(s, 1e-3))
                .fold(0.0, f64::max);
            let seg = &plan.spline.segments()[at.segment];
            let dense = dense(seg);
            eprintln!(
                "setting {} {m:?}: exact {} (segment {} u {}), sampled {old} ({:+.2e}), \
                 10⁶ samples {dense}",
                i + 1,
                at.value,
                at.segment,
                at.u,
                old / at.value - 1.0
            );
            // The sampled search evaluates |κ| (to a few ulps): it cannot exceed the maximum.
            assert!(at.value >= old * (1.0 - 1e-13), "{} vs {old}", at.value);
            assert!(at.value >= dense && at.value <= dense * (1.0 + 1e-6));
            assert!((seg.curvature(at.u).abs() / at.value - 1.0).abs() < 1e-12);
        }
    }
}
