//! `c2path`: plan smooth C² paths from the command line.
//!
//! Exit codes: 0 success; 2 bad usage or bad input (one `error: …` line on stderr); 3 no path
//! (start or goal blocked, or the goal unreachable).
//!
//! A reader that goes away is not an error (as ripgrep, fd, jq): when stdout is a closed
//! pipe the command stops writing and exits 0 without a message; a closed stderr loses the
//! summary or the error line, never the exit code. No write panics (no `println!`).

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use c2path::nalgebra::Point2;
use c2path::{
    DEFAULT_RESOLUTION, EndTurns, Error, FrontEnd, Method, PlanOptions, PlanReport, Planner, Pose,
    SearchAlgorithm, SearchLattice, Searcher,
};
use clap::{Parser, Subcommand};
use serde_json::json;

mod bundled;
mod geodesic;
mod paper;
mod render;
mod speed;

#[derive(Parser, Debug)]
#[command(
    name = "c2path",
    version,
    about = "C² piecewise cubic Bezier paths for differential-drive robots (Luan & Thinh 2021)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Plan a path. Without MAP, runs the paper's setting on the bundled maze.
    Plan(PlanArgs),
    /// Solve every query of a MovingAI scenario file in point-robot mode and compare the
    /// lengths with the optimal ones.
    BenchScen(BenchArgs),
    /// Run the paper's experiments (Table I, settings 1 and 2 on the bundled maze) with every
    /// method: compare pictures, a markdown table and the paper's claims checked.
    Paper(paper::PaperArgs),
    /// The geodesic: the shortest collision-free path of the robot disk (no headings, no
    /// curvature limit), a lower bound of every planner's length.
    Geodesic(geodesic::GeodesicArgs),
}

#[derive(clap::Args, Debug)]
struct PlanArgs {
    /// Map: a .png / .pgm image, a MovingAI .map file or a ROS map_server .yaml. Default:
    /// the bundled maze.
    map: Option<PathBuf>,
    /// Start pose X,Y,DEG (metres, metres, degrees). Default: the paper's setting.
    #[arg(long, value_parser = parse_pose, allow_hyphen_values = true)]
    start: Option<Pose>,
    /// Goal pose X,Y,DEG (metres, metres, degrees). Default: the paper's setting.
    #[arg(long, value_parser = parse_pose, allow_hyphen_values = true)]
    goal: Option<Pose>,
    /// Which of the paper's Table I settings to run on the bundled maze (1 or 2).
    #[arg(long, default_value_t = 1)]
    setting: usize,
    /// Robot radius r (m).
    #[arg(long, default_value_t = PlanOptions::default().robot_radius(), allow_hyphen_values = true)]
    robot_radius: f64,
    /// Search cell size c (m). Default: the robot radius.
    #[arg(long, allow_hyphen_values = true)]
    cell_size: Option<f64>,
    /// How the anchors are chosen: raw, regression, reproduce (the paper's) or safe
    /// (reproduce refined until the clearance is certified).
    #[arg(long, default_value_t = PlanOptions::default().method(), value_parser = parse_method)]
    method: Method,
    /// Anchor spacing h of the reproduce method (m). Default: 4 × robot radius.
    #[arg(long, allow_hyphen_values = true)]
    spacing: Option<f64>,
    /// Metres per pixel of an image map.
    #[arg(long, default_value_t = DEFAULT_RESOLUTION, allow_hyphen_values = true)]
    resolution: f64,
    /// World position X,Y of the image's bottom-left corner (m).
    #[arg(long, value_parser = parse_xy, allow_hyphen_values = true)]
    origin: Option<Point2<f64>>,
    /// Arc-length step of the output samples (m). Default: 0.01, longer on paths over 1 km
    /// (at most 100 000 samples; the JSON's `sample_step` is the one used).
    #[arg(long, allow_hyphen_values = true)]
    sample_step: Option<f64>,
    /// The safe method's front end: `taut` (the lattice path pulled taut) or `lattice` (the
    /// paper's lattice staircase, refined).
    #[arg(long, default_value = PlanOptions::default().front_end().name(), value_parser = parse_front_end)]
    front_end: FrontEnd,
    /// How the path meets the headings: `auto` (each end: a turn in place where faster, or
    /// where the curve would turn tighter than 2/r), `curve` (the paper's ends, eq. 12–14) or
    /// `rotate` (turns in place at both ends). Default: auto for safe, curve for the others.
    #[arg(long, value_parser = parse_end_turns)]
    end_turns: Option<EndTurns>,
    /// A bound K on the curvature (1/m): the path then has |κ| ≤ K everywhere, proven, or the
    /// plan fails with exit code 3. Default: no bound.
    #[arg(long, allow_hyphen_values = true)]
    max_curvature: Option<f64>,
    /// Write the result as JSON to FILE, or to stdout with `-`.
    #[arg(long, value_name = "FILE|-")]
    json: Option<String>,
    /// Draw a PNG picture to FILE: the map, the path coloured by |κ|, κ(s) and v(s).
    #[arg(long, value_name = "FILE")]
    png: Option<PathBuf>,
    /// With --png: plan with every method and draw them in one picture.
    #[arg(long, requires = "png")]
    compare: bool,
    #[command(flatten)]
    profile: speed::ProfileArgs,
}

#[derive(clap::Args, Debug)]
struct BenchArgs {
    /// The MovingAI .map file.
    map: PathBuf,
    /// Its .map.scen scenario file.
    scen: PathBuf,
    /// The search: `astar` (the paper's) or `jps` (Jump Point Search, same optimal lengths).
    #[arg(long, default_value = PlanOptions::default().search().name(), value_parser = parse_algorithm)]
    algorithm: SearchAlgorithm,
    /// Write per-query results as JSON to FILE, or to stdout with `-`.
    #[arg(long, value_name = "FILE|-")]
    json: Option<String>,
}

/// A failure with the exit code it maps to.
struct Failure {
    code: u8,
    message: String,
}

impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        let code = if e.is_no_path() { 3 } else { 2 };
        Failure {
            code,
            message: e.to_string(),
        }
    }
}

fn fail(message: impl Into<String>) -> Failure {
    Failure {
        code: 2,
        message: message.into(),
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            if !e.use_stderr() {
                // --help and --version
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            let text = e.render().to_string();
            let first = text.lines().next().unwrap_or("error: bad usage");
            let _ = emit(Stream::Stderr, &format!("{first} (see `c2path --help`)"));
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Plan(args) => run_plan(&args),
        Command::BenchScen(args) => run_bench(&args),
        Command::Paper(args) => paper::run(&args),
        Command::Geodesic(args) => geodesic::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) if f.code == 0 => ExitCode::SUCCESS, // stdout went away: see `emit`
        Err(f) => {
            let _ = emit(Stream::Stderr, &format!("error: {}", f.message));
            ExitCode::from(f.code)
        }
    }
}

/// Where [`emit`] writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stream {
    Stdout,
    Stderr,
}

/// Writes `text` and a newline to `stream`, flushed (see [`write_to`]). A closed pipe is the reader going
/// away, not a failure: on stdout it stops the command quietly (a [`Failure`] with code 0,
/// which `main` turns into exit 0 without a message); on stderr the line is dropped. Any
/// other write error is a failure naming the stream (exit 2).
fn emit(stream: Stream, text: &str) -> Result<(), Failure> {
    write_to(stream, |w| writeln!(w, "{text}"))
}

/// Runs `write` on `stream` and flushes it; a closed pipe and other errors as [`emit`].
fn write_to(
    stream: Stream,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), Failure> {
    let written = match stream {
        Stream::Stdout => {
            let mut out = std::io::stdout().lock();
            write(&mut out).and_then(|()| out.flush())
        }
        Stream::Stderr => {
            let mut err = std::io::stderr().lock();
            write(&mut err).and_then(|()| err.flush())
        }
    };
    match written {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => match stream {
            Stream::Stdout => Err(Failure {
                code: 0,
                message: String::new(),
            }),
            Stream::Stderr => Ok(()),
        },
        Err(e) => {
            let name = match stream {
                Stream::Stdout => "stdout",
                Stream::Stderr => "stderr",
            };
            Err(fail(format!("{name}: {e}")))
        }
    }
}

fn parse_numbers(s: &str, n: usize, what: &str) -> Result<Vec<f64>, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|p| p.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("expected {what}, got `{s}`"))?;
    if v.len() != n {
        return Err(format!("expected {what}, got `{s}`"));
    }
    if let Some(bad) = v.iter().find(|x| !x.is_finite()) {
        return Err(format!("{bad} is not a finite number in `{s}`"));
    }
    Ok(v)
}

fn parse_pose(s: &str) -> Result<Pose, String> {
    let v = parse_numbers(s, 3, "X,Y,DEG")?;
    Ok(Pose::new(v[0], v[1], v[2].to_radians()))
}

fn parse_xy(s: &str) -> Result<Point2<f64>, String> {
    let v = parse_numbers(s, 2, "X,Y")?;
    Ok(Point2::new(v[0], v[1]))
}

fn parse_method(s: &str) -> Result<Method, String> {
    s.parse().map_err(|e: Error| e.to_string())
}

fn run_plan(args: &PlanArgs) -> Result<(), Failure> {
    let (grid, start, goal, map_name) = match &args.map {
        Some(path) => {
            let origin = args.origin.unwrap_or_else(Point2::origin);
            let grid = c2path::load_map(path, args.resolution, origin)?;
            let (Some(start), Some(goal)) = (args.start, args.goal) else {
                return Err(fail("--start and --goal are required with a map"));
            };
            (grid, start, goal, path.display().to_string())
        }
        None => {
            let maze = bundled::maze().map_err(|e| fail(format!("bundled maze: {e}")))?;
            let setting = maze.setting(args.setting).ok_or_else(|| {
                fail(format!(
                    "--setting {} does not exist (the bundled maze has 1 and 2)",
                    args.setting
                ))
            })?;
            let (start, goal) = (
                args.start.unwrap_or(setting.start),
                args.goal.unwrap_or(setting.goal),
            );
            let name = format!("bundled maze, {}", setting.name);
            (maze.grid, start, goal, name)
        }
    };
    let options = PlanOptions::default()
        .with_robot_radius(args.robot_radius)
        .with_cell_size(args.cell_size)
        .with_spacing(args.spacing)
        .with_method(args.method)
        .with_sample_step(args.sample_step)
        .with_front_end(args.front_end)
        .with_end_turns(args.end_turns)
        .with_max_curvature(args.max_curvature)
        .with_profile(args.profile.options());
    options.validate()?;
    let t0 = Instant::now();
    let planner = Planner::new(grid);
    let plan = planner.plan(start, goal, &options)?;
    let ms = t0.elapsed().as_secs_f64() * 1e3;
    let verdict = match (plan.clearance.certified, plan.clearance.collision_free) {
        (true, _) => "certified collision-free".to_owned(),
        (false, true) => "not certified (near-tangency)".to_owned(),
        (false, false) => format!("{} collisions", plan.clearance.violations.len()),
    };
    let summary = format!(
        "{map_name}: method {}, length {:.3} m, max |κ| {:.3} 1/m, min clearance {:.3} m ({verdict}), {} waypoints → {} anchors, {} expanded, {ms:.2} ms",
        plan.method,
        plan.length,
        plan.max_abs_curvature,
        plan.clearance.min_distance,
        plan.waypoints.len(),
        plan.anchors.len(),
        plan.search.expanded,
    );
    let report = PlanReport {
        map: &map_name,
        plan: &plan,
        time_ms: ms,
    };
    let summary = format!("{summary}, travel time {:.2} s", plan.profile.travel_time);
    if let Some(path) = &args.png {
        let picture = render::PlanPicture {
            path,
            map_name: &map_name,
            planner: &planner,
            options: &options,
            start,
            goal,
            compare: args.compare,
        };
        render::plan_png(&picture, &plan)?;
    }
    write_outputs(args.json.as_deref(), &report, &summary)
}

/// Writes `doc` where `--json` says, and the human summary to stdout, or to stderr when the
/// JSON goes to stdout. The JSON is serialised straight into the output (a long plan's
/// document is hundreds of MB as a `serde_json::Value`), and only when asked for.
fn write_outputs(
    json: Option<&str>,
    doc: &impl serde::Serialize,
    summary: &str,
) -> Result<(), Failure> {
    let write_json = |w: &mut dyn Write| -> std::io::Result<()> {
        let mut w = std::io::BufWriter::with_capacity(1 << 16, w);
        serde_json::to_writer(&mut w, doc)?;
        writeln!(w)?;
        w.flush()
    };
    match json {
        Some("-") => {
            write_to(Stream::Stdout, write_json)?;
            emit(Stream::Stderr, summary)
        }
        Some(file) => {
            let mut out = std::fs::File::create(file).map_err(|e| fail(format!("{file}: {e}")))?;
            write_json(&mut out).map_err(|e| fail(format!("{file}: {e}")))?;
            emit(Stream::Stdout, summary)
        }
        None => emit(Stream::Stdout, summary),
    }
}

fn parse_front_end(s: &str) -> Result<FrontEnd, String> {
    FrontEnd::ALL
        .into_iter()
        .find(|f| f.name() == s)
        .ok_or_else(|| format!("unknown front end `{s}` (expected one of: taut, lattice)"))
}

fn parse_end_turns(s: &str) -> Result<EndTurns, String> {
    EndTurns::ALL
        .into_iter()
        .find(|m| m.name() == s)
        .ok_or_else(|| format!("unknown end turns `{s}` (expected one of: auto, curve, rotate)"))
}

fn parse_algorithm(s: &str) -> Result<SearchAlgorithm, String> {
    SearchAlgorithm::ALL
        .into_iter()
        .find(|a| a.name() == s)
        .ok_or_else(|| format!("unknown search `{s}` (expected one of: astar, jps)"))
}

/// Scenario files at least this long get a progress bar (on a terminal only).
const PROGRESS_QUERIES: usize = 1000;

/// One difficulty bucket of a scenario file: queries, optimal lengths found, and sums.
#[derive(Default)]
struct Bucket {
    queries: usize,
    optimal: usize,
    length: f64,
    expanded: usize,
    seconds: f64,
}

fn run_bench(args: &BenchArgs) -> Result<(), Failure> {
    let grid = c2path::load_movingai_map(&args.map)?;
    let scenarios = c2path::load_scenarios(&args.scen)?;
    if let Some(s) = scenarios
        .iter()
        .find(|s| s.width != grid.width() || s.height != grid.height())
    {
        return Err(fail(format!(
            "the scenario file is for a {}×{} map, the map is {}×{}",
            s.width,
            s.height,
            grid.width(),
            grid.height()
        )));
    }
    let n = scenarios.len();
    let lattice = SearchLattice::point_robot(&grid);
    let mut searcher = Searcher::new(&lattice);
    let (mut solved, mut optimal) = (0usize, 0usize);
    let mut buckets: std::collections::BTreeMap<u32, Bucket> = Default::default();
    let mut rows = Vec::with_capacity(n);
    // Drawn on stderr, and only when stderr is a terminal.
    let progress = if n >= PROGRESS_QUERIES {
        indicatif::ProgressBar::new(n as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    progress.set_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} {pos}/{len} queries [{bar:40}] {elapsed_precise}, eta {eta}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    let t0 = Instant::now();
    for (i, s) in scenarios.iter().enumerate() {
        // A query outside the map is unsolved, not searched.
        let q0 = Instant::now();
        let result = s
            .cells()
            .map(|(a, b)| searcher.search(args.algorithm, a, b));
        let seconds = q0.elapsed().as_secs_f64();
        let length = result
            .as_ref()
            .and_then(|r| r.as_ref().ok())
            .map(|p| p.cost);
        let ok = length
            .is_some_and(|l| (l - s.optimal_length).abs() <= 1e-4 * s.optimal_length.max(1.0));
        let expanded = match &result {
            Some(Ok(p)) => p.expanded,
            Some(Err(Error::NoPath { expanded, .. })) => *expanded,
            _ => 0,
        };
        solved += usize::from(length.is_some());
        optimal += usize::from(ok);
        let bucket = buckets.entry(s.bucket).or_default();
        bucket.queries += 1;
        bucket.optimal += usize::from(ok);
        bucket.length += s.optimal_length;
        bucket.expanded += expanded;
        bucket.seconds += seconds;
        rows.push(json!({
            "bucket": s.bucket,
            "start": [s.start.0, s.start.1],
            "goal": [s.goal.0, s.goal.1],
            "optimal_length": s.optimal_length,
            "length": length,
            "expanded": expanded,
            "optimal": ok,
            "us": seconds * 1e6,
        }));
        if i % 64 == 63 {
            progress.set_position(i as u64 + 1);
        }
    }
    progress.finish_and_clear();
    let mean_us = t0.elapsed().as_secs_f64() * 1e6 / n.max(1) as f64;
    let mut table = format!(
        "{:>6} {:>7} {:>9} {:>11} {:>13} {:>10}\n",
        "bucket", "queries", "optimal", "mean length", "mean expanded", "mean us"
    );
    for (id, b) in &buckets {
        let q = b.queries.max(1) as f64;
        table += &format!(
            "{id:>6} {:>7} {:>9} {:>11.2} {:>13.1} {:>10.2}\n",
            b.queries,
            format!("{}/{}", b.optimal, b.queries),
            b.length / q,
            b.expanded as f64 / q,
            b.seconds * 1e6 / q,
        );
    }
    let summary =
        format!("{table}solved {solved}/{n} optimal {optimal}/{n} mean {mean_us:.1} us/query");
    let doc = json!({
        "map": args.map.display().to_string(),
        "algorithm": args.algorithm.name(),
        "queries": n,
        "solved": solved,
        "optimal": optimal,
        "mean_us_per_query": mean_us,
        "buckets": buckets.iter().map(|(id, b)| json!({
            "bucket": id,
            "queries": b.queries,
            "optimal": b.optimal,
            "mean_optimal_length": b.length / b.queries.max(1) as f64,
            "mean_expanded": b.expanded as f64 / b.queries.max(1) as f64,
            "mean_us": b.seconds * 1e6 / b.queries.max(1) as f64,
        })).collect::<Vec<_>>(),
        "results": rows,
    });
    write_outputs(args.json.as_deref(), &doc, &summary)
}
