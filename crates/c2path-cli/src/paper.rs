//! `c2path paper`: the paper's experiments (Table I, settings 1 and 2 on the bundled maze)
//! for every method, as pictures, a markdown table and the paper's claims checked.

use std::fmt::Write as _;
use std::path::PathBuf;

use c2path::{
    CurveMetrics, Method, Plan, PlanOptions, Planner, Pose, ProfileOptions, curve_metrics,
};
use serde_json::{Value, json};

use crate::render::{Scene, Track, write_png};
use crate::{Failure, bundled, fail, speed};

#[derive(clap::Args, Debug)]
pub struct PaperArgs {
    /// Directory for setting1.png, setting2.png and results.md (created if missing).
    #[arg(long, default_value = "docs/paper")]
    out: PathBuf,
    /// Also write the numbers as JSON to FILE, or to stdout with `-`.
    #[arg(long, value_name = "FILE|-")]
    json: Option<String>,
    #[command(flatten)]
    profile: speed::ProfileArgs,
}

/// One method on one setting.
struct Row {
    plan: Plan,
    metrics: CurveMetrics,
}

impl Row {
    fn name(&self) -> &'static str {
        self.plan.method.name()
    }

    fn json(&self) -> Value {
        let c = &self.plan.clearance;
        json!({
            "method": self.name(),
            "length": self.plan.length,
            "max_abs_curvature": self.plan.max_abs_curvature,
            "curvature_variation": self.metrics.curvature_variation,
            "bending_energy": self.metrics.bending_energy,
            "min_clearance": c.min_distance,
            "collision_free": c.collision_free,
            "certified": c.certified,
            "violations": c.violations.len(),
            "travel_time": self.plan.profile.travel_time,
            "anchors": self.plan.anchors.len(),
        })
    }
}

struct Setting {
    name: String,
    start: Pose,
    goal: Pose,
    rows: Vec<Row>,
}

impl Setting {
    fn row(&self, m: Method) -> Option<&Row> {
        self.rows.iter().find(|r| r.plan.method == m)
    }
}

/// Runs `c2path paper`.
pub fn run(args: &PaperArgs) -> Result<(), Failure> {
    let maze = bundled::maze().map_err(|e| fail(format!("bundled maze: {e}")))?;
    let options = PlanOptions::default(); // r = 0.2 m (Ø 0.4 m), h = 4r, 1 cm samples
    let profile_options = args.profile.options();
    let options = options.with_profile(profile_options.clone());
    options.validate()?;
    let planner = Planner::new(maze.grid.clone());
    let mut settings = Vec::new();
    for n in [1, 2] {
        let s = maze
            .setting(n)
            .ok_or_else(|| fail(format!("the bundled maze has no setting {n}")))?;
        let mut rows = Vec::new();
        for m in Method::ALL {
            let plan = planner.plan(s.start, s.goal, &options.clone().with_method(m))?;
            let metrics = curve_metrics(&plan.samples)?;
            rows.push(Row { plan, metrics });
        }
        settings.push(Setting {
            name: s.name.clone(),
            start: s.start,
            goal: s.goal,
            rows,
        });
    }
    std::fs::create_dir_all(&args.out).map_err(|e| fail(format!("{}: {e}", args.out.display())))?;
    for (i, s) in settings.iter().enumerate() {
        let scene = Scene {
            title: format!(
                "Bundled maze, Table I {}: raw / regression / reproduce / safe, r = {} m, h = {} m",
                s.name,
                options.robot_radius(),
                options.spacing()
            ),
            grid: planner.grid(),
            start: s.start,
            goal: s.goal,
            robot_radius: options.robot_radius(),
            tracks: s
                .rows
                .iter()
                .map(|r| Track {
                    name: r.name().to_owned(),
                    plan: &r.plan,
                })
                .collect(),
        };
        write_png(&scene, &args.out.join(format!("setting{}.png", i + 1))).map_err(fail)?;
    }
    let md = markdown(&settings, &options, &profile_options);
    let md_path = args.out.join("results.md");
    std::fs::write(&md_path, md).map_err(|e| fail(format!("{}: {e}", md_path.display())))?;
    let doc = json!({
        "robot_radius": options.robot_radius(),
        "spacing": options.spacing(),
        "sample_step": options.sample_step(),
        "settings": settings.iter().map(|s| json!({
            "name": s.name,
            "rows": s.rows.iter().map(Row::json).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    });
    let summary = format!(
        "wrote {}, setting1.png, setting2.png in {}",
        md_path.display(),
        args.out.display()
    );
    crate::write_outputs(args.json.as_deref(), &doc, &summary)
}

/// The verdict of one claim over both settings.
fn verdict(holds: &[(String, bool)]) -> String {
    let yes: Vec<&str> = holds.iter().filter(|h| h.1).map(|h| h.0.as_str()).collect();
    match (yes.len(), holds.len()) {
        (y, n) if y == n => "**holds** in both settings".to_owned(),
        (0, _) => "**does not hold** in either setting".to_owned(),
        _ => format!("holds only in {}", yes.join(", ")),
    }
}

fn markdown(settings: &[Setting], options: &PlanOptions, p: &ProfileOptions) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# The paper's experiments on the bundled maze\n\n\
         Generated by `c2path paper` (do not edit: rerun it). Robot radius r = {} m (Ø {} m), \
         search cell c = r, anchor spacing h = 4r = {} m, samples every {} m of arc length. \
         The curvature integrals are computed from those samples (`c2path::curve_metrics`); \
         max |κ| is the exact maximum of the curve. The clearance is the certified distance \
         from the path to the nearest obstacle (the robot collides where it is below r). \
         Travel time: the time-optimal speed profile from rest to rest with v_max {} m/s, \
         a_max {} m/s², lateral a_max {} m/s², wheel radius {} m, wheel separation {} m, \
         wheel speed ≤ {} rad/s.\n",
        options.robot_radius(),
        2.0 * options.robot_radius(),
        options.spacing(),
        options.sample_step(),
        p.max_speed(),
        p.max_accel(),
        p.max_lateral_accel(),
        p.wheel_radius(),
        p.wheel_separation(),
        p.max_wheel_speed(),
    );
    for (i, s) in settings.iter().enumerate() {
        let _ = writeln!(
            md,
            "## {}: ({:.3}, {:.3}, {:.0}°) → ({:.3}, {:.3}, {:.0}°)\n\n\
             ![{}](setting{}.png)\n\n\
             | method | length (m) | max \\|κ\\| (1/m) | ∫\\|dκ/ds\\| ds (1/m) | ∫κ² ds (1/m) | min clearance (m) | collision-free | travel time (s) |\n\
             |---|---:|---:|---:|---:|---:|---|---:|",
            s.name,
            s.start.position.x,
            s.start.position.y,
            s.start.heading.to_degrees(),
            s.goal.position.x,
            s.goal.position.y,
            s.goal.heading.to_degrees(),
            s.name,
            i + 1,
        );
        for r in &s.rows {
            let c = &r.plan.clearance;
            let free = match (c.certified, c.collision_free) {
                (true, _) => "yes (certified)".to_owned(),
                (false, true) => "yes (not certified)".to_owned(),
                (false, false) => match c.violations.len() {
                    1 => "no (1 stretch)".to_owned(),
                    n => format!("no ({n} stretches)"),
                },
            };
            let _ = writeln!(
                md,
                "| {} | {:.2} | {:.2} | {:.1} | {:.2} | {:.3} | {} | {:.1} |",
                r.name(),
                r.plan.length,
                r.plan.max_abs_curvature,
                r.metrics.curvature_variation,
                r.metrics.bending_energy,
                c.min_distance,
                free,
                r.plan.profile.travel_time,
            );
        }
        md.push('\n');
    }
    // The paper's claims, checked on these numbers.
    let check = |f: &dyn Fn(&Setting) -> Option<bool>| -> String {
        let holds: Vec<(String, bool)> = settings
            .iter()
            .map(|s| (s.name.clone(), f(s).unwrap_or(false)))
            .collect();
        verdict(&holds)
    };
    type Metric = fn(&Row) -> f64;
    let metrics: [(&str, Metric); 4] = [
        ("max |κ|", |r| r.plan.max_abs_curvature),
        ("∫|dκ/ds| ds", |r| r.metrics.curvature_variation),
        ("∫κ² ds", |r| r.metrics.bending_energy),
        ("travel time", |r| r.plan.profile.travel_time),
    ];
    let _ = writeln!(
        md,
        "## The paper's claims, checked\n\n| claim | measure | verdict |\n|---|---|---|"
    );
    for (name, f) in metrics {
        let v = check(&|s| {
            let rep = f(s.row(Method::Reproduce)?);
            Some(rep < f(s.row(Method::Raw)?) && rep < f(s.row(Method::Regression)?))
        });
        let _ = writeln!(
            md,
            "| reproduce is smoother / faster than raw and regression | {} | {v} |",
            name.replace('|', "\\|")
        );
    }
    for (name, f) in &metrics[..3] {
        let v = check(&|s| Some(f(s.row(Method::Regression)?) > f(s.row(Method::Reproduce)?)));
        let _ = writeln!(
            md,
            "| regression leaves curvature spikes (above reproduce) | {} | {v} |",
            name.replace('|', "\\|")
        );
    }
    let v = check(&|s| {
        Some(
            s.row(Method::Raw)?.plan.max_abs_curvature
                > 2.0
                    * s.rows
                        .iter()
                        .filter(|r| r.plan.method != Method::Raw)
                        .map(|r| r.plan.max_abs_curvature)
                        .fold(0.0, f64::max),
        )
    });
    let _ = writeln!(
        md,
        "| raw waypoints make the worst spikes (over twice any other max \\|κ\\|) | max \\|κ\\| | {v} |"
    );
    let v = check(&|s| {
        let r = s.row(Method::Reproduce)?;
        Some(r.plan.clearance.collision_free)
    });
    let _ = writeln!(
        md,
        "| reproduce keeps the robot clear of the walls (not claimed by the paper) | clearance ≥ r | {v} |"
    );
    let v = check(&|s| Some(s.row(Method::Safe)?.plan.clearance.certified));
    let _ = writeln!(
        md,
        "| safe (this project's method) is certified collision-free | clearance ≥ r | {v} |"
    );
    md
}
