//! `--png`: pictures of plans — the map with the A* waypoints, the anchors, the smoothed path
//! (coloured by |κ|, or by method when comparing), robot disks where the clearance is
//! violated, the start and goal poses; below it κ(s) and, with a speed profile, v(s).
//!
//! Drawn with plotters on an RGB buffer and written with the `image` crate. The font is the
//! DejaVu Sans subset shipped in `assets/fonts/` (no system fonts are needed).

use std::path::Path;
use std::sync::OnceLock;

use c2path::{Method, Occupancy, OccupancyGrid, Plan, PlanOptions, Planner, Pose, Sample};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::Failure;

const FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans-subset.ttf");

/// Picture width (px): one plan, and a comparison (two map panels side by side).
const WIDTH: u32 = 1200;
const COMPARE_WIDTH: u32 = 1400;
/// Header (title and legend) height (px).
const HEADER: u32 = 64;
/// Height of the κ(s) and v(s) panels (px).
const KAPPA_PANEL: u32 = 320;
const SPEED_PANEL: u32 = 260;
/// The map panel's axis areas, margin and (in comparisons) caption (px).
const MAP_MARGIN: u32 = 10;
const MAP_X_AXIS: u32 = 36;
const MAP_Y_AXIS: u32 = 52;
const MAP_CAPTION: u32 = 26;
/// The tallest map panel (px).
const MAX_MAP_HEIGHT: u32 = 1100;
/// Polylines are thinned to vertices at least this far apart (px): plotters draws thick
/// lines per segment, and 1 px segments come out ragged.
const MIN_SEGMENT_PX: f64 = 3.0;

const WALL: RGBColor = RGBColor(64, 64, 64);
const UNKNOWN: RGBColor = RGBColor(205, 205, 205);
const WAYPOINT: RGBColor = RGBColor(120, 120, 120);
const VIOLATION: RGBColor = RGBColor(220, 30, 30);
const POSE: RGBColor = RGBColor(0, 0, 0);
/// Turns in place at the ends.
const TURN: RGBColor = RGBColor(230, 120, 0);

/// The colour of a method's curve in comparisons (colour-blind safe Okabe–Ito hues).
pub fn method_colour(name: &str) -> RGBColor {
    match name {
        "raw" => RGBColor(230, 159, 0),
        "regression" => RGBColor(0, 114, 178),
        "reproduce" => RGBColor(0, 158, 115),
        "safe" => RGBColor(204, 121, 167),
        _ => RGBColor(86, 180, 233),
    }
}

/// One curve to draw.
pub struct Track<'a> {
    /// Its name in the legend (the method).
    pub name: String,
    /// The plan (with its speed profile).
    pub plan: &'a Plan,
}

/// Everything in one picture.
pub struct Scene<'a> {
    /// The first header line.
    pub title: String,
    /// The map.
    pub grid: &'a OccupancyGrid,
    /// Start and goal poses.
    pub start: Pose,
    /// Goal pose.
    pub goal: Pose,
    /// Robot radius (m), for the violation disks.
    pub robot_radius: f64,
    /// One track: coloured by |κ|; several: a comparison, one colour each.
    pub tracks: Vec<Track<'a>>,
}

/// The world rectangle shown: the known part of the map plus the paths, with a margin.
fn view(scene: &Scene) -> (f64, f64, f64, f64) {
    let g = scene.grid;
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    let mut add = |x: f64, y: f64| {
        x0 = x0.min(x);
        y0 = y0.min(y);
        x1 = x1.max(x);
        y1 = y1.max(y);
    };
    let res = g.resolution();
    for iy in 0..g.height() {
        for ix in 0..g.width() {
            if g.get(ix, iy) != Some(Occupancy::Unknown) {
                let c = g.cell_center(ix, iy);
                add(c.x - res / 2.0, c.y - res / 2.0);
                add(c.x + res / 2.0, c.y + res / 2.0);
            }
        }
    }
    for t in &scene.tracks {
        for s in &t.plan.samples {
            add(s.x, s.y);
        }
    }
    for p in [scene.start.position, scene.goal.position] {
        add(p.x, p.y);
    }
    let m = (0.03 * (x1 - x0).max(y1 - y0)).max(2.0 * res);
    let (o, size) = (g.origin(), g.size());
    // Never beyond the map, never smaller than a robot.
    (
        (x0 - m).max(o.x),
        (y0 - m).max(o.y),
        (x1 + m).min(o.x + size.x).max(x0 + scene.robot_radius),
        (y1 + m).min(o.y + size.y).max(y0 + scene.robot_radius),
    )
}

/// Blue → orange → red for |κ| from 0 to `max`.
fn kappa_colour(k: f64, max: f64) -> RGBColor {
    let t = if max > 0.0 {
        (k.abs() / max).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let stops = [(40.0, 80.0, 200.0), (240.0, 150.0, 20.0), (200.0, 0.0, 0.0)];
    let (a, b, u) = if t < 0.5 {
        (stops[0], stops[1], t * 2.0)
    } else {
        (stops[1], stops[2], t * 2.0 - 1.0)
    };
    let mix = |p: f64, q: f64| (p + (q - p) * u).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn font(size: f64) -> TextStyle<'static> {
    ("sans-serif", size).into_font().color(&BLACK)
}

fn err<E: std::fmt::Debug>(e: E) -> String {
    format!("drawing failed: {e:?}")
}

/// Renders `scene` and writes it as a PNG to `path`.
///
/// # Errors
/// A message if the scene has no track, drawing fails, or the file cannot be written.
pub fn write_png(scene: &Scene, path: &Path) -> Result<(), String> {
    let img = render(scene)?;
    img.save_with_format(path, image::ImageFormat::Png)
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// Renders `scene` to an RGB image.
///
/// # Errors
/// A message if the scene has no track or drawing fails.
pub fn render(scene: &Scene) -> Result<image::RgbImage, String> {
    static FONT_OK: OnceLock<bool> = OnceLock::new();
    let font_ok = *FONT_OK.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).is_ok()
    });
    if !font_ok {
        return Err("the embedded font is invalid".into());
    }
    let n = scene.tracks.len();
    if n == 0 {
        return Err("nothing to draw".into());
    }
    let single = n == 1;
    let (width, cols) = if single {
        (WIDTH, 1)
    } else {
        (COMPARE_WIDTH, 2)
    };
    let rows = n.div_ceil(cols) as u32;
    let caption = if single { 0 } else { MAP_CAPTION };
    let view = view(scene);
    let plot_w = width / cols as u32 - 2 * MAP_MARGIN - MAP_Y_AXIS;
    let mut scale = f64::from(plot_w) / (view.2 - view.0); // px per metre
    let mut plot_h = (view.3 - view.1) * scale;
    if plot_h > f64::from(MAX_MAP_HEIGHT) {
        scale *= f64::from(MAX_MAP_HEIGHT) / plot_h;
        plot_h = f64::from(MAX_MAP_HEIGHT);
    }
    let map_h = plot_h.round().max(80.0) as u32 + 2 * MAP_MARGIN + MAP_X_AXIS + caption;
    let has_speed = !scene.tracks.is_empty();
    let height = HEADER + rows * map_h + KAPPA_PANEL + if has_speed { SPEED_PANEL } else { 0 };
    let mut buf = vec![255u8; (width * height * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (header, rest) = root.split_vertically(HEADER);
        let (maps, rest) = rest.split_vertically(rows * map_h);
        let (kappa, speed) = rest.split_vertically(KAPPA_PANEL);
        let kmax = scene
            .tracks
            .iter()
            .flat_map(|t| &t.plan.samples)
            .fold(0.0_f64, |m, s| m.max(s.curvature.abs()));
        draw_header(&header, scene, kmax)?;
        let panels = maps.split_evenly((rows as usize, cols));
        for (track, panel) in scene.tracks.iter().zip(&panels) {
            draw_map(panel, scene, track, view, scale, kmax)?;
        }
        draw_kappa(&kappa, scene)?;
        if has_speed {
            draw_speed(&speed, scene)?;
        }
        root.present().map_err(err)?;
    }
    image::RgbImage::from_raw(width, height, buf).ok_or_else(|| "bad image buffer".into())
}

/// The samples' points, keeping only vertices `min` apart (and always the last).
fn thinned(samples: &[Sample], min: f64) -> Vec<&Sample> {
    let mut out: Vec<&Sample> = Vec::new();
    for (i, s) in samples.iter().enumerate() {
        let far = out
            .last()
            .is_none_or(|p| (p.x - s.x).hypot(p.y - s.y) >= min);
        if far || i + 1 == samples.len() {
            out.push(s);
        }
    }
    out
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;
/// A chart of f64 × f64 on an [`Area`].
type Chart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

fn draw_header(area: &Area, scene: &Scene, kmax: f64) -> Result<(), String> {
    area.draw_text(&scene.title, &font(22.0), (14, 8))
        .map_err(err)?;
    let y = 42;
    let mut x = 14;
    let text = font(15.0);
    let label = |x: &mut i32, s: &str| -> Result<(), String> {
        area.draw_text(s, &text, (*x, y - 8)).map_err(err)?;
        *x += (s.chars().count() as i32) * 8 + 22;
        Ok(())
    };
    // Map legend: waypoints, anchors, violations, poses.
    area.draw(&Circle::new((x + 6, y), 3, WAYPOINT.filled()))
        .map_err(err)?;
    x += 16;
    label(&mut x, "A* waypoints")?;
    area.draw(&Circle::new((x + 6, y), 5, BLACK.stroke_width(2)))
        .map_err(err)?;
    x += 18;
    label(&mut x, "anchors")?;
    area.draw(&Circle::new((x + 8, y), 8, VIOLATION.mix(0.25).filled()))
        .map_err(err)?;
    area.draw(&Circle::new((x + 8, y), 8, VIOLATION.stroke_width(1)))
        .map_err(err)?;
    x += 22;
    label(&mut x, "robot where clearance < r")?;
    area.draw(&PathElement::new(
        vec![(x, y), (x + 22, y)],
        POSE.stroke_width(3),
    ))
    .map_err(err)?;
    area.draw(&Polygon::new(
        vec![(x + 28, y), (x + 18, y - 6), (x + 18, y + 6)],
        POSE.filled(),
    ))
    .map_err(err)?;
    x += 36;
    label(&mut x, "start / goal heading")?;
    if scene.tracks.len() == 1 {
        // Colour bar of |κ|.
        label(&mut x, "|κ|: 0")?;
        x -= 14;
        for i in 0..120 {
            let c = kappa_colour(f64::from(i) / 119.0 * kmax, kmax);
            area.draw(&Rectangle::new(
                [(x + i, y - 6), (x + i + 1, y + 6)],
                c.filled(),
            ))
            .map_err(err)?;
        }
        x += 128;
        label(&mut x, &format!("{kmax:.2} 1/m"))?;
    }
    Ok(())
}

fn draw_map(
    area: &Area,
    scene: &Scene,
    track: &Track,
    (x0, y0, x1, y1): (f64, f64, f64, f64),
    scale: f64,
    kmax: f64,
) -> Result<(), String> {
    let single = scene.tracks.len() == 1;
    let caption_colour = method_colour(&track.name);
    let mut builder = ChartBuilder::on(area);
    builder
        .margin(MAP_MARGIN)
        .x_label_area_size(MAP_X_AXIS)
        .y_label_area_size(MAP_Y_AXIS);
    if !single {
        let p = track.plan;
        let mut caption = format!(
            "{}: {:.2} m, max |κ| {:.2} 1/m, min clearance {:.3} m",
            track.name, p.length, p.max_abs_curvature, p.clearance.min_distance
        );
        caption.push_str(&format!(", {:.1} s", p.profile.travel_time));
        builder.caption(caption, font(16.0).color(&caption_colour));
    }
    let mut chart = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .label_style(font(14.0))
        .axis_desc_style(font(15.0))
        .draw()
        .map_err(err)?;
    // Obstacles and unknown space, one rectangle per run of equal cells in a row.
    let g = scene.grid;
    let res = g.resolution();
    let o = g.origin();
    let mut rects = Vec::new();
    for iy in 0..g.height() {
        let yb = o.y + iy as f64 * res;
        if yb + res < y0 || yb > y1 {
            continue;
        }
        let mut ix = 0;
        while ix < g.width() {
            let state = g.get(ix, iy).unwrap_or(Occupancy::Unknown);
            let start = ix;
            while ix < g.width() && g.get(ix, iy) == Some(state) {
                ix += 1;
            }
            let colour = match state {
                Occupancy::Free => continue,
                Occupancy::Occupied => WALL,
                Occupancy::Unknown => UNKNOWN,
            };
            let xa = (o.x + start as f64 * res).max(x0);
            let xb = (o.x + ix as f64 * res).min(x1);
            if xa < xb {
                rects.push(Rectangle::new(
                    [(xa, yb.max(y0)), (xb, (yb + res).min(y1))],
                    colour.filled(),
                ));
            }
        }
    }
    chart.draw_series(rects).map_err(err)?;
    // Robot disks where the clearance is violated, every half radius of arc length.
    let r = scene.robot_radius;
    let r_px = (r * scale).round().max(2.0) as i32;
    let mut disks = Vec::new();
    for v in &track.plan.clearance.violations {
        let mut next = v.s_from;
        for s in &track.plan.samples {
            if s.s >= next && s.s <= v.s_to + 1e-9 {
                disks.push((s.x, s.y));
                next = s.s + r / 2.0;
            }
        }
    }
    chart
        .draw_series(
            disks
                .iter()
                .map(|&p| Circle::new(p, r_px, VIOLATION.mix(0.16).filled())),
        )
        .map_err(err)?;
    chart
        .draw_series(
            disks
                .iter()
                .map(|&p| Circle::new(p, r_px, VIOLATION.mix(0.7).stroke_width(1))),
        )
        .map_err(err)?;
    // The A* waypoints.
    let w = &track.plan.waypoints;
    chart
        .draw_series(std::iter::once(PathElement::new(
            w.iter().map(|p| (p.x, p.y)).collect::<Vec<_>>(),
            WAYPOINT.mix(0.7).stroke_width(1),
        )))
        .map_err(err)?;
    chart
        .draw_series(
            w.iter()
                .map(|p| Circle::new((p.x, p.y), 3, WAYPOINT.filled())),
        )
        .map_err(err)?;
    // The smoothed path: by |κ| (the largest in each drawn piece, so spikes stay visible),
    // or in the method's colour when comparing.
    let min = MIN_SEGMENT_PX / scale;
    let samples = &track.plan.samples;
    if single {
        let mut pieces = Vec::new();
        let (mut from, mut k) = (0, 0.0_f64);
        for (i, s) in samples.iter().enumerate() {
            k = k.max(s.curvature.abs());
            let a = &samples[from];
            if i > from && ((a.x - s.x).hypot(a.y - s.y) >= min || i + 1 == samples.len()) {
                pieces.push(PathElement::new(
                    vec![(a.x, a.y), (s.x, s.y)],
                    kappa_colour(k, kmax).stroke_width(4),
                ));
                from = i;
                k = s.curvature.abs();
            }
        }
        chart.draw_series(pieces).map_err(err)?;
    } else {
        chart
            .draw_series(std::iter::once(PathElement::new(
                thinned(samples, min)
                    .iter()
                    .map(|s| (s.x, s.y))
                    .collect::<Vec<_>>(),
                method_colour(&track.name).stroke_width(3),
            )))
            .map_err(err)?;
    }
    // Anchors on top.
    chart
        .draw_series(
            track
                .plan
                .anchors
                .iter()
                .map(|p| Circle::new((p.x, p.y), 5, BLACK.stroke_width(2))),
        )
        .map_err(err)?;
    // Start and goal: arrows along the heading, 3 robot radii long.
    for (pose, name) in [(scene.start, "start"), (scene.goal, "goal")] {
        let p = pose.position;
        let (c, s) = (pose.heading.cos(), pose.heading.sin());
        let len = 3.0 * r;
        let tip = (p.x + c * len, p.y + s * len);
        let back = 0.35 * len;
        let side = 0.18 * len;
        let head = vec![
            tip,
            (tip.0 - c * back - s * side, tip.1 - s * back + c * side),
            (tip.0 - c * back + s * side, tip.1 - s * back - c * side),
        ];
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(p.x, p.y), (tip.0 - c * back * 0.5, tip.1 - s * back * 0.5)],
                POSE.stroke_width(4),
            )))
            .map_err(err)?;
        chart
            .draw_series(std::iter::once(Polygon::new(head, POSE.filled())))
            .map_err(err)?;
        chart
            .draw_series(std::iter::once(Circle::new((p.x, p.y), 5, POSE.filled())))
            .map_err(err)?;
        // A turn in place here: an arc round the pose from the heading turned from to the
        // heading turned to, with its angle.
        for t in track
            .plan
            .turns
            .iter()
            .filter(|t| (t.at == c2path::End::Start) == (name == "start"))
        {
            let d = t.to - t.from;
            let sweep = d.sin().atan2(d.cos());
            let radius = 1.6 * r;
            let arc: Vec<(f64, f64)> = (0..=24)
                .map(|i| {
                    let a = t.from + sweep * f64::from(i) / 24.0;
                    (p.x + radius * a.cos(), p.y + radius * a.sin())
                })
                .collect();
            let end = t.from + sweep;
            let (ex, ey) = (p.x + radius * end.cos(), p.y + radius * end.sin());
            // The arrowhead points along the turn.
            let (tx, ty) = (-end.sin() * sweep.signum(), end.cos() * sweep.signum());
            let (hb, hs) = (0.5 * r, 0.25 * r);
            let head = vec![
                (ex + tx * 0.3 * r, ey + ty * 0.3 * r),
                (ex - tx * hb + ty * hs, ey - ty * hb - tx * hs),
                (ex - tx * hb - ty * hs, ey - ty * hb + tx * hs),
            ];
            chart
                .draw_series(std::iter::once(PathElement::new(arc, TURN.stroke_width(3))))
                .map_err(err)?;
            chart
                .draw_series(std::iter::once(Polygon::new(head, TURN.filled())))
                .map_err(err)?;
            let mid = t.from + 0.5 * sweep;
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("turn {:.0}°", sweep.to_degrees()),
                    (
                        p.x + 1.15 * radius * mid.cos(),
                        p.y + 1.15 * radius * mid.sin(),
                    ),
                    font(15.0).color(&TURN),
                )))
                .map_err(err)?;
        }
        // The label behind the pose, away from the arrow.
        let (lx, ly) = (p.x - c * 0.6 * len, p.y - s * 0.6 * len - 0.1 * len);
        let lx = lx.clamp(x0, x1 - 0.5);
        let ly = ly.clamp(y0 + 0.2, y1);
        chart
            .draw_series(std::iter::once(Text::new(
                name.to_owned(),
                (lx, ly),
                font(16.0).color(&POSE),
            )))
            .map_err(err)?;
    }
    Ok(())
}

/// The arc length (m) where `plan`'s |κ| is largest (exact, at the segment's peak).
fn peak_position(plan: &Plan) -> f64 {
    let peak = plan.spline.max_abs_curvature_at();
    c2path::ArcLengthTable::new(&plan.spline, c2path::DEFAULT_ACCURACY)
        .ok()
        .and_then(|t| t.length_at(peak.segment, peak.u))
        .unwrap_or(0.0)
}

/// The longest path of the scene's tracks (m), at least 1 µm.
fn longest_path(scene: &Scene) -> f64 {
    scene
        .tracks
        .iter()
        .map(|t| t.plan.samples.last().map_or(0.0, |s| s.s))
        .fold(0.0_f64, f64::max)
        .max(1e-6)
}

/// A track's colour: blue when it is alone, else its method's.
fn track_colour(t: &Track, single: bool) -> RGBColor {
    if single {
        RGBColor(40, 80, 200)
    } else {
        method_colour(&t.name)
    }
}

/// A chart over arc length `0..smax` with its grid drawn: the frame of the κ and speed panels.
fn along_path_chart<'a, 'b>(
    area: &'a Area<'b>,
    caption: String,
    smax: f64,
    y: std::ops::Range<f64>,
    y_desc: &str,
) -> Result<Chart<'a, 'b>, String> {
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .margin_top(8)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .caption(caption, font(17.0))
        .build_cartesian_2d(0.0..smax, y)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("arc length s (m)")
        .y_desc(y_desc)
        .label_style(font(14.0))
        .axis_desc_style(font(15.0))
        .max_light_lines(1)
        .light_line_style(RGBColor(245, 245, 245))
        .bold_line_style(RGBColor(220, 220, 220))
        .draw()
        .map_err(err)?;
    Ok(chart)
}

fn draw_kappa(area: &Area, scene: &Scene) -> Result<(), String> {
    let smax = longest_path(scene);
    let single = scene.tracks.len() == 1;
    // The y range: everything, unless a spike would flatten the rest — any peak more than
    // three times the 98th percentile of |κ| over every sample, or one method's peak more
    // than twice every other's; then the rest set the scale and the spikes are clipped (the
    // caption says which reach how high, and where).
    let mut peaks: Vec<(f64, &str, f64)> = scene
        .tracks
        .iter()
        .map(|t| {
            let at = peak_position(t.plan);
            (t.plan.max_abs_curvature, t.name.as_str(), at)
        })
        .collect();
    peaks.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut all: Vec<f64> = scene
        .tracks
        .iter()
        .flat_map(|t| t.plan.samples.iter().map(|s| s.curvature.abs()))
        .filter(|k| k.is_finite())
        .collect();
    all.sort_by(f64::total_cmp);
    let robust = all.get(all.len() * 98 / 100).copied().unwrap_or(0.0);
    let top = peaks.first().map_or(0.0, |p| p.0);
    let second = peaks.get(1).map_or(0.0, |p| p.0);
    let k = if top > 3.0 * robust && robust > 0.0 {
        1.25 * robust
    } else if top > 2.0 * second && second > 0.0 {
        1.25 * second
    } else {
        1.08 * top
    };
    let k = if k.is_finite() { k.max(0.1) } else { 1.0 };
    let over: Vec<String> = peaks
        .iter()
        .filter(|p| p.0 > k)
        .map(|(top, name, at)| format!("{name} reaches {top:.1} at s = {at:.2} m"))
        .collect();
    let caption = if over.is_empty() {
        "curvature along the path".to_owned()
    } else {
        format!(
            "curvature along the path (clipped at ±{k:.1} 1/m: {})",
            over.join(", ")
        )
    };
    let mut chart = along_path_chart(area, caption, smax, -k..k, "κ (1/m)")?;
    if single {
        // Where the clearance is violated: shaded bands.
        for t in &scene.tracks {
            chart
                .draw_series(t.plan.clearance.violations.iter().map(|v| {
                    Rectangle::new([(v.s_from, -k), (v.s_to, k)], VIOLATION.mix(0.15).filled())
                }))
                .map_err(err)?;
        }
    }
    chart
        .draw_series(LineSeries::new(
            [(0.0, 0.0), (smax, 0.0)],
            BLACK.mix(0.5).stroke_width(1),
        ))
        .map_err(err)?;
    for t in &scene.tracks {
        let colour = track_colour(t, single);
        let label = format!(
            "{}: length {:.2} m, max |κ| {:.2} 1/m",
            t.name, t.plan.length, t.plan.max_abs_curvature
        );
        chart
            .draw_series(LineSeries::new(
                t.plan
                    .samples
                    .iter()
                    .map(|s| (s.s, s.curvature.clamp(-k, k))),
                colour.stroke_width(2),
            ))
            .map_err(err)?
            .label(label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(3))
            });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font(font(14.0))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .draw()
        .map_err(err)?;
    Ok(())
}

fn draw_speed(area: &Area, scene: &Scene) -> Result<(), String> {
    let smax = longest_path(scene);
    let vmax = scene
        .tracks
        .iter()
        .flat_map(|t| &t.plan.profile.v)
        .fold(0.0_f64, |m, &v| m.max(v))
        .max(0.05);
    let times: Vec<String> = scene
        .tracks
        .iter()
        .map(|t| format!("{} {:.1} s", t.name, t.plan.profile.travel_time))
        .collect();
    let caption = format!("time-optimal speed; travel time: {}", times.join(", "));
    let mut chart = along_path_chart(area, caption, smax, 0.0..vmax * 1.15, "v (m/s)")?;
    let single = scene.tracks.len() == 1;
    for t in &scene.tracks {
        let p = &t.plan.profile;
        let colour = track_colour(t, single);
        chart
            .draw_series(LineSeries::new(
                t.plan.samples.iter().zip(&p.v).map(|(s, &v)| (s.s, v)),
                colour.stroke_width(2),
            ))
            .map_err(err)?;
    }
    Ok(())
}

/// What `plan --png` needs besides the plan itself.
pub struct PlanPicture<'a> {
    /// Where to write the PNG.
    pub path: &'a Path,
    /// The map's name, for the title.
    pub map_name: &'a str,
    /// The planner (and its map) the plan came from.
    pub planner: &'a Planner,
    /// The plan's options (with `compare`, every method is planned with them).
    pub options: &'a PlanOptions,
    /// Start pose.
    pub start: Pose,
    /// Goal pose.
    pub goal: Pose,
    /// Draw every method in one picture.
    pub compare: bool,
}

/// `plan --png`: draws `plan` with its speed profile, or with `compare` every method planned
/// on the same query.
///
/// # Errors
/// A planning error of another method (with `compare`), a drawing or writing failure.
pub fn plan_png(pic: &PlanPicture, plan: &Plan) -> Result<(), Failure> {
    let r = pic.options.robot_radius();
    let mut owned = Vec::new();
    if pic.compare {
        for m in Method::ALL {
            let p = if m == plan.method {
                plan.clone()
            } else {
                pic.planner
                    .plan(pic.start, pic.goal, &pic.options.clone().with_method(m))?
            };
            owned.push(p);
        }
    }
    let tracks = if pic.compare {
        owned
            .iter()
            .map(|p| Track {
                name: p.method.name().to_owned(),
                plan: p,
            })
            .collect()
    } else {
        vec![Track {
            name: plan.method.name().to_owned(),
            plan,
        }]
    };
    let title = if pic.compare {
        format!(
            "{}: raw / regression / reproduce / safe, r = {r} m",
            pic.map_name
        )
    } else {
        format!(
            "{}: {}, length {:.2} m, max |κ| {:.2} 1/m, min clearance {:.3} m, travel time {:.2} s",
            pic.map_name,
            plan.method,
            plan.length,
            plan.max_abs_curvature,
            plan.clearance.min_distance,
            plan.profile.travel_time
        )
    };
    let scene = Scene {
        title,
        grid: pic.planner.grid(),
        start: pic.start,
        goal: pic.goal,
        robot_radius: r,
        tracks,
    };
    write_png(&scene, pic.path).map_err(crate::fail)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The colour of `key` in the page's palette (`key: '#rrggbb'` or `KEY = '#rrggbb'`).
    fn page_colour(palette: &str, key: &str) -> Option<RGBColor> {
        let line = palette.lines().find(|l| {
            let l = l.trim_start();
            l.starts_with(&format!("{key}:")) || l.contains(&format!(" {key} ="))
        })?;
        let hex = line.split('\'').nth(1)?.strip_prefix('#')?;
        let byte = |i: usize| u8::from_str_radix(hex.get(i..i + 2)?, 16).ok();
        Some(RGBColor(byte(0)?, byte(2)?, byte(4)?))
    }

    /// The playground colours each method as the pictures do (issue 12): the page's palette
    /// file must hold `method_colour` for every method and for an unknown one, and `TURN`.
    #[test]
    fn the_page_palette_is_the_pictures() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../web/src/palette.js");
        let palette = std::fs::read_to_string(path).expect("web/src/palette.js");
        for m in Method::ALL {
            assert_eq!(
                page_colour(&palette, m.name()),
                Some(method_colour(m.name())),
                "{}",
                m.name()
            );
        }
        assert_eq!(
            page_colour(&palette, "OTHER_METHOD_COLOR"),
            Some(method_colour("another")),
        );
        // The turns in place (issue 14) look the same on the page.
        assert_eq!(page_colour(&palette, "TURN_COLOR"), Some(TURN));
    }
}
