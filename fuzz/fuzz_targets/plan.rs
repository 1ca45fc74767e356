//! The one-call planner on small arbitrary grids with arbitrary options and poses.
//!
//! Invariant: every input gives a typed error, or a plan whose curve starts and ends at the
//! poses, is C² at every joint, and whose numbers are finite; under a curvature bound its
//! (exact) max |κ| is within it; its turns in place are finite; never a panic, a hang
//! (libFuzzer `-timeout`) or a huge allocation (`-rss_limit_mb`).
#![no_main]

use c2path::nalgebra::Point2;
use c2path::{
    EndTurns, Method, Occupancy, OccupancyGrid, PlanOptions, Planner, Pose, ProfileOptions,
    SearchAlgorithm, Spline,
};
use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;

mod num;

/// A number: usually a nice `u8` scaled by this target, sometimes any f64.
type Num = num::Num<u8>;

#[derive(Arbitrary, Debug)]
struct Input {
    width: u8,
    height: u8,
    resolution: Num,
    origin: (Num, Num),
    /// Cell states, two bits each (free, occupied, unknown, free), bottom row first.
    cells: Vec<u8>,
    start: (Num, Num, Num),
    goal: (Num, Num, Num),
    robot_radius: Num,
    cell_size: Option<Num>,
    spacing: Option<Num>,
    sample_step: Num,
    accuracy: Option<Num>,
    method: u8,
    search: u8,
    end_turns: Option<u8>,
    /// In units of 1/r.
    max_curvature: Option<Num>,
    /// The wheels (radius, separation, top speed) and the turn's angular acceleration: they
    /// decide the turns in place and their durations.
    wheels: Option<(Num, Num, Num, Num)>,
}

fuzz_target!(|input: Input| {
    let (w, h) = (
        usize::from(input.width % 40) + 1,
        usize::from(input.height % 40) + 1,
    );
    let res = input.resolution.get(|v| (v + 1.0) / 64.0);
    let origin = Point2::new(
        input.origin.0.get(|v| v - 128.0),
        input.origin.1.get(|v| (v - 128.0) / 8.0),
    );
    let cells: Vec<Occupancy> = (0..w * h)
        .map(|i| {
            let byte = input.cells.get(i / 4).copied().unwrap_or(0);
            match (byte >> (2 * (i % 4))) & 3 {
                1 => Occupancy::Occupied,
                2 => Occupancy::Unknown,
                _ => Occupancy::Free,
            }
        })
        .collect();
    let Ok(grid) = OccupancyGrid::new(w, h, res, origin, cells) else {
        return;
    };
    let size = grid.size();
    let pose = |(x, y, t): (Num, Num, Num)| {
        Pose::new(
            x.get(|v| origin.x + size.x * (v - 10.0) / 230.0),
            y.get(|v| origin.y + size.y * (v - 10.0) / 230.0),
            t.get(|v| (v - 128.0) * std::f64::consts::PI / 128.0),
        )
    };
    let (start, goal) = (pose(input.start), pose(input.goal));
    let r = input.robot_radius.get(|v| res * (v + 1.0) / 32.0);
    let mut options = PlanOptions::default()
        .with_robot_radius(r)
        .with_cell_size(input.cell_size.map(|c| c.get(|v| r * (v + 1.0) / 64.0)))
        .with_spacing(input.spacing.map(|s| s.get(|v| r * (v + 1.0) / 16.0)))
        .with_sample_step(
            input
                .sample_step
                .get(|v| size.x.max(size.y) * (v + 1.0) / 2560.0),
        )
        .with_method(Method::ALL[usize::from(input.method) % Method::ALL.len()])
        .with_search(SearchAlgorithm::ALL[usize::from(input.search) % SearchAlgorithm::ALL.len()]);
    if let Some(e) = input.end_turns {
        options = options.with_end_turns(EndTurns::ALL[usize::from(e) % EndTurns::ALL.len()]);
    }
    let limit = input
        .max_curvature
        .map(|k| k.get(|v| (v + 1.0) / (16.0 * r)));
    options = options.with_max_curvature(limit);
    if let Some((radius, separation, speed, accel)) = input.wheels {
        let profile = ProfileOptions::default()
            .with_wheel_radius(radius.get(|v| (v + 1.0) / 512.0))
            .with_wheel_separation(separation.get(|v| (v + 1.0) / 256.0))
            .with_max_wheel_speed(speed.get(|v| (v + 1.0) / 8.0))
            .with_max_angular_accel(accel.get(|v| (v + 1.0) / 8.0));
        options = options.with_profile(profile);
    }
    if let Some(a) = input.accuracy {
        options = options.with_accuracy(a.get(|v| 10f64.powi(-(v as i32 % 14))));
    }
    let Ok(plan) = Planner::new(grid).plan(start, goal, &options) else {
        return;
    };
    assert_eq!(plan.spline.start(), start.position);
    assert_eq!(plan.spline.end(), goal.position);
    assert_eq!(plan.anchors.len(), plan.spline.len() + 1);
    assert!(plan.length.is_finite());
    assert!(plan.length >= (goal.position - start.position).norm() * (1.0 - 1e-9));
    assert!(!plan.max_abs_curvature.is_nan());
    if let Some(k) = limit {
        assert!(
            plan.max_abs_curvature <= k,
            "max |κ| {} over the bound {k}",
            plan.max_abs_curvature
        );
    }
    assert!(plan.profile.travel_time.is_finite() && plan.profile.travel_time >= 0.0);
    for t in &plan.turns {
        assert!(t.from.is_finite() && t.to.is_finite());
        assert!(t.duration.is_finite() && t.duration >= 0.0);
    }
    check_c2(&plan.spline);
    for s in &plan.samples {
        assert!(s.s.is_finite() && s.x.is_finite() && s.y.is_finite() && s.heading.is_finite());
        assert!(!s.curvature.is_nan());
    }
});

/// C⁰, C¹ and C² at every joint, relative to the curve's scale.
fn check_c2(spline: &Spline) {
    let segs = spline.segments();
    let scale = segs
        .iter()
        .flat_map(|s| s.points)
        .map(|p| p.coords.amax())
        .fold(1.0, f64::max);
    for w in segs.windows(2) {
        assert_eq!(w[0].end(), w[1].start());
        let d1 = (w[0].deriv(1.0) - w[1].deriv(0.0)).norm();
        let d2 = (w[0].deriv2(1.0) - w[1].deriv2(0.0)).norm();
        assert!(d1 <= 1e-9 * scale, "C1 gap {d1} at scale {scale}");
        assert!(d2 <= 1e-6 * scale, "C2 gap {d2} at scale {scale}");
    }
}
