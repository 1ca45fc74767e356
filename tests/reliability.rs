//! Issue #7: every bad input gets a typed error with a clear one-line message, nothing panics,
//! hangs or allocates without bound. One test per input class of `docs/reliability.md` (the
//! table there names these tests), then property tests over the public API.

use std::f64::consts::PI;
use std::path::Path;
use std::time::{Duration, Instant};

use c2path::nalgebra::Point2;
use c2path::{
    ArcLengthTable, End, Error, MAX_ANCHORS, MAX_MAP_CELLS, MAX_SAMPLES, Method, Occupancy,
    OccupancyGrid, PlanOptions, Planner, Pose, SearchLattice, Spline, Thresholds, decode_image,
    equidistant_points, heading_vector, load_image, load_movingai_map, load_ros_map,
    parse_movingai_map, parse_ros_yaml, parse_scenarios, sample,
};
use proptest::prelude::*;

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

/// A grid from text rows, top row first: `#` occupied, `?` unknown, anything else free.
fn grid(rows: &[&str], res: f64) -> OccupancyGrid {
    let (w, h) = (rows[0].len(), rows.len());
    let cells = rows
        .iter()
        .rev()
        .flat_map(|r| {
            r.chars().map(|c| match c {
                '#' => Occupancy::Occupied,
                '?' => Occupancy::Unknown,
                _ => Occupancy::Free,
            })
        })
        .collect();
    OccupancyGrid::new(w, h, res, Point2::origin(), cells).unwrap()
}

/// A free 4 m × 3 m room at 0.05 m per pixel.
fn room() -> Planner {
    Planner::new(OccupancyGrid::filled(80, 60, 0.05, Point2::origin(), Occupancy::Free).unwrap())
}

fn a() -> Pose {
    Pose::new(0.5, 0.5, 0.0)
}

fn b() -> Pose {
    Pose::new(3.5, 2.5, PI / 2.0)
}

/// Asserts the error's message is one non-empty line, and returns the error.
fn one_line(e: Error) -> Error {
    let msg = e.to_string();
    assert!(!msg.is_empty() && !msg.contains('\n'), "{msg:?}");
    // Extreme numbers are shown in scientific notation, not as hundreds of digits.
    assert!(msg.len() < 400, "{msg:?}");
    e
}

fn plan_err(planner: &Planner, start: Pose, goal: Pose, o: &PlanOptions) -> Error {
    one_line(planner.plan(start, goal, o).expect_err("expected an error"))
}

/// The name carried by a `NonFinite` / `OutOfRange` error.
fn name_of(e: &Error) -> &'static str {
    match e {
        Error::NonFinite { name, .. } | Error::OutOfRange { name, .. } => name,
        other => panic!("not a number error: {other:?}"),
    }
}

/// A scratch file unique to this test process.
fn scratch(name: &str, bytes: &[u8]) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("c2path-reliability-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

/// A PNG file made of the given chunks (CRC computed), after the signature.
fn png(chunks: &[(&[u8; 4], Vec<u8>)]) -> Vec<u8> {
    fn crc32(bytes: &[u8]) -> u32 {
        let mut c = !0u32;
        for &b in bytes {
            c ^= u32::from(b);
            for _ in 0..8 {
                c = if c & 1 != 0 {
                    0xEDB8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
            }
        }
        !c
    }
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    for (kind, data) in chunks {
        out.extend((data.len() as u32).to_be_bytes());
        let mut body = kind.to_vec();
        body.extend(data);
        out.extend(&body);
        out.extend(crc32(&body).to_be_bytes());
    }
    out
}

/// An IHDR chunk for an 8-bit grey image of `w × h`.
fn ihdr(w: u32, h: u32) -> (&'static [u8; 4], Vec<u8>) {
    let mut d = w.to_be_bytes().to_vec();
    d.extend(h.to_be_bytes());
    d.extend([8, 0, 0, 0, 0]);
    (b"IHDR", d)
}

/// Checks the C² PCBC invariants of a fitted curve: interpolation, C⁰/C¹/C² joints, and the
/// end tangents along the headings.
fn assert_c2(s: &Spline, anchors: &[Point2<f64>], sh: f64, gh: f64) {
    assert_eq!(s.anchors(), anchors);
    let segs = s.segments();
    for w in segs.windows(2) {
        let scale = 1.0 + w[0].deriv(1.0).norm() + w[0].deriv2(1.0).norm();
        assert_eq!(w[0].end(), w[1].start());
        assert!((w[0].deriv(1.0) - w[1].deriv(0.0)).norm() <= 1e-9 * scale);
        assert!((w[0].deriv2(1.0) - w[1].deriv2(0.0)).norm() <= 1e-7 * scale);
    }
    let d0 = segs[0].deriv(0.0).normalize();
    let dn = segs[segs.len() - 1].deriv(1.0).normalize();
    assert!((d0 - heading_vector(sh)).norm() < 1e-9, "{d0} vs {sh}");
    assert!((dn - heading_vector(gh)).norm() < 1e-9, "{dn} vs {gh}");
}

// ---------------------------------------------------------------------------------------------
// Numbers
// ---------------------------------------------------------------------------------------------

#[test]
fn non_finite_pose_coordinates_and_headings_are_named() {
    let p = room();
    let o = PlanOptions::default();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let cases = [
            (Pose::new(bad, 0.5, 0.0), b(), "start x"),
            (Pose::new(0.5, bad, 0.0), b(), "start y"),
            (Pose::new(0.5, 0.5, bad), b(), "start heading"),
            (a(), Pose::new(bad, 2.5, 0.0), "goal x"),
            (a(), Pose::new(3.5, bad, 0.0), "goal y"),
            (a(), Pose::new(3.5, 2.5, bad), "goal heading"),
        ];
        for (s, g, name) in cases {
            let e = plan_err(&p, s, g, &o);
            assert!(matches!(e, Error::NonFinite { .. }), "{e:?}");
            assert_eq!(name_of(&e), name);
            assert!(e.to_string().contains(name), "{e}");
        }
    }
}

#[test]
fn bad_option_values_are_named() {
    let p = room();
    let d = PlanOptions::default;
    type Set = fn(PlanOptions, f64) -> PlanOptions;
    let setters: [(Set, &str); 5] = [
        (|o, v| o.with_robot_radius(v), "robot radius"),
        (|o, v| o.with_cell_size(v), "cell size"),
        (|o, v| o.with_spacing(v), "spacing"),
        (|o, v| o.with_sample_step(v), "sample step"),
        (|o, v| o.with_accuracy(v), "accuracy"),
    ];
    for (set, name) in setters {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0, -1.0] {
            let o = set(d(), bad);
            let e = one_line(o.validate().unwrap_err());
            assert_eq!(name_of(&e), name, "{bad}");
            let e = plan_err(&p, a(), b(), &o);
            assert_eq!(name_of(&e), name, "{bad}");
        }
    }
}

#[test]
fn absurdly_small_sizes_hit_documented_limits_quickly() {
    let p = room();
    let t0 = Instant::now();
    // r = 1 µm: with the paper's lattice (cell size follows), 4·10¹² search cells; the safe
    // method searches one cell per pixel, and its anchor spacing h = 4 µm is the limit.
    let paper = PlanOptions::default().with_method(Method::Reproduce);
    let e = plan_err(&p, a(), b(), &paper.clone().with_robot_radius(1e-6));
    assert!(matches!(e, Error::MapTooLarge { .. }), "{e:?}");
    let safe = plan_err(
        &p,
        a(),
        b(),
        &PlanOptions::default().with_robot_radius(1e-6),
    );
    assert!(
        matches!(
            safe,
            Error::OutOfRange {
                name: "spacing",
                ..
            }
        ),
        "{safe:?}"
    );
    assert_eq!(
        e.to_string(),
        "map too large: 1.20e13 cells exceeds the limit of 16777216"
    );
    // The robot spanning 4000 cells: the window limit.
    let e = plan_err(&p, a(), b(), &PlanOptions::default().with_cell_size(1e-4));
    assert!(
        matches!(
            e,
            Error::OutOfRange {
                name: "cell size",
                ..
            }
        ),
        "{e:?}"
    );
    // A spacing of 1 nm: more than MAX_ANCHORS anchors.
    let e = plan_err(&p, a(), b(), &PlanOptions::default().with_spacing(1e-9));
    assert!(
        matches!(
            e,
            Error::OutOfRange {
                name: "spacing",
                ..
            }
        ),
        "{e:?}"
    );
    // A sample step of 1 nm: more than MAX_SAMPLES samples.
    let e = plan_err(&p, a(), b(), &PlanOptions::default().with_sample_step(1e-9));
    assert!(
        matches!(
            e,
            Error::OutOfRange {
                name: "sample step",
                ..
            }
        ),
        "{e:?}"
    );
    // Subnormal and huge values.
    for v in [f64::MIN_POSITIVE, 5e-324] {
        let e = plan_err(&p, a(), b(), &paper.clone().with_robot_radius(v));
        assert!(matches!(e, Error::MapTooLarge { .. }), "{v}: {e:?}");
        let e = plan_err(&p, a(), b(), &PlanOptions::default().with_robot_radius(v));
        assert!(
            matches!(
                e,
                Error::OutOfRange {
                    name: "spacing",
                    ..
                }
            ),
            "{v}: {e:?}"
        );
    }
    // A robot larger than the map: the start pose is already in collision with the border.
    let e = plan_err(
        &p,
        a(),
        b(),
        &PlanOptions::default().with_robot_radius(1e300),
    );
    assert!(
        matches!(
            e,
            Error::InCollision {
                end: End::Start,
                ..
            }
        ),
        "{e:?}"
    );
    // r = f64::MAX: the default spacing 4 r overflows, and says so.
    let e = plan_err(
        &p,
        a(),
        b(),
        &PlanOptions::default().with_robot_radius(f64::MAX),
    );
    assert_eq!(name_of(&e), "spacing");
    assert!(t0.elapsed() < Duration::from_secs(5), "{:?}", t0.elapsed());
}

#[test]
fn tiny_accuracy_is_clamped_not_a_hang() {
    // 1e-300 m is raised to MIN_ACCURACY; the plan still finishes promptly.
    let p = room();
    let t0 = Instant::now();
    let plan = p
        .plan(a(), b(), &PlanOptions::default().with_accuracy(1e-300))
        .unwrap();
    assert!(plan.length > 3.0);
    assert!(t0.elapsed() < Duration::from_secs(10), "{:?}", t0.elapsed());
}

#[test]
fn bad_grid_numbers_are_errors() {
    let o = Point2::origin();
    for res in [f64::NAN, f64::INFINITY, 0.0, -0.05] {
        let e = one_line(OccupancyGrid::filled(4, 4, res, o, Occupancy::Free).unwrap_err());
        assert_eq!(name_of(&e), "resolution");
    }
    for origin in [
        Point2::new(f64::NAN, 0.0),
        Point2::new(0.0, f64::NEG_INFINITY),
    ] {
        let e = one_line(OccupancyGrid::filled(4, 4, 0.1, origin, Occupancy::Free).unwrap_err());
        assert!(matches!(e, Error::NonFinite { .. }), "{e:?}");
    }
    // A map spanning more than 1e9 m, or whose far corner overflows.
    assert!(OccupancyGrid::filled(4, 4, 1e300, o, Occupancy::Free).is_err());
    for x in [f64::MAX, 1e300, 2e9, -1e9] {
        let e = OccupancyGrid::filled(4, 4, 1.0, Point2::new(0.0, x), Occupancy::Free).unwrap_err();
        assert_eq!(name_of(&one_line(e)), "origin y", "{x}");
    }
    assert!(OccupancyGrid::filled(4, 4, 1.0, Point2::new(1e7, -1e7), Occupancy::Free).is_ok());
    let e = one_line(OccupancyGrid::filled(1 << 13, 1 << 13, 0.1, o, Occupancy::Free).unwrap_err());
    assert!(matches!(e, Error::MapTooLarge { .. }), "{e:?}");
    let e = OccupancyGrid::filled(usize::MAX, usize::MAX, 0.1, o, Occupancy::Free).unwrap_err();
    assert!(matches!(e, Error::MapTooLarge { .. }), "{e:?}");
    let t = Thresholds {
        free: f64::NAN,
        ..Thresholds::default()
    };
    assert!(OccupancyGrid::from_luma(1, 1, &[255], 0.1, o, t).is_err());
    let t = Thresholds {
        occupied: 2.0,
        ..Thresholds::default()
    };
    assert!(OccupancyGrid::from_luma(1, 1, &[255], 0.1, o, t).is_err());
    assert!(
        OccupancyGrid::from_luma(usize::MAX, 2, &[255], 0.1, o, Thresholds::default()).is_err()
    );
}

#[test]
fn start_equal_to_goal_is_a_clear_error() {
    let p = room();
    let o = PlanOptions::default();
    let e = plan_err(&p, a(), a(), &o);
    assert_eq!(e, Error::StartEqualsGoal);
    // Same position, different heading: still nothing to plan (a turn in place is not a path).
    let e = plan_err(&p, a(), Pose::new(0.5, 0.5, PI), &o);
    assert_eq!(e, Error::StartEqualsGoal);
    // Checked before the map: also for a pose off the map.
    let off = Pose::new(-7.0, 0.0, 0.0);
    assert_eq!(plan_err(&p, off, off, &o), Error::StartEqualsGoal);
}

// ---------------------------------------------------------------------------------------------
// Maps
// ---------------------------------------------------------------------------------------------

#[test]
fn empty_truncated_and_corrupt_images() {
    let decode = |bytes: &[u8]| decode_image(bytes, 0.05, Point2::origin(), Thresholds::default());
    let good = png(&[
        ihdr(2, 1),
        (
            b"IDAT",
            vec![
                0x78, 0x9c, 0x63, 0x60, 0xf8, 0x0f, 0x00, 0x01, 0x01, 0x01, 0x00,
            ],
        ),
        (b"IEND", vec![]),
    ]);
    let pgm = b"P5\n3 2\n255\n\x00\xff\xff\xff\xcd\xff".to_vec();
    let mut cases: Vec<Vec<u8>> = vec![
        vec![],
        b"P5".to_vec(),
        b"P5\n3 2\n255\n\x00\xff".to_vec(), // truncated pixels
        b"P5\n3 x\n255\n".to_vec(),         // bad header
        b"P5\n0 0\n255\n".to_vec(),         // zero size
        b"P5\n3 2\n0\n\x00\x00\x00\x00\x00\x00".to_vec(), // maxval 0
        b"GIF89a".to_vec(),
        b"\x89PNG\r\n\x1a\n".to_vec(),
        png(&[ihdr(2, 1)]), // no IDAT
        png(&[ihdr(0, 1), (b"IEND", vec![])]),
    ];
    // Every prefix of a valid PNG and PGM.
    for file in [&good, &pgm] {
        for n in 0..file.len() {
            cases.push(file[..n].to_vec());
        }
    }
    // A flipped bit in every byte of the PNG (CRC, header or data).
    for i in 8..good.len() {
        let mut c = good.clone();
        c[i] ^= 0x10;
        cases.push(c);
    }
    for bytes in &cases {
        if let Err(e) = decode(bytes) {
            one_line(e.clone());
            assert!(
                matches!(e, Error::BadMap { .. } | Error::EmptyMap { .. }),
                "{bytes:?}: {e:?}"
            );
        }
    }
    assert!(decode(&good).is_ok());
    assert!(decode(&pgm).is_ok());
    // The file loaders name the file.
    let empty = scratch("empty.png", b"");
    match load_image(&empty, 0.05, Point2::origin(), Thresholds::default()) {
        Err(Error::BadMap { reason }) => assert!(reason.contains("empty.png"), "{reason}"),
        other => panic!("{other:?}"),
    }
    let e = load_image(
        "/nonexistent/x.png",
        0.05,
        Point2::origin(),
        Thresholds::default(),
    );
    assert!(matches!(e, Err(Error::BadMap { .. })), "{e:?}");
}

#[test]
fn decompression_bomb_headers_are_rejected_before_allocating() {
    let decode = |bytes: &[u8]| decode_image(bytes, 0.05, Point2::origin(), Thresholds::default());
    let t0 = Instant::now();
    // A PNG header claiming 100 000 × 100 000 pixels (10 GB of luma), with a tiny IDAT.
    let bomb = png(&[
        ihdr(100_000, 100_000),
        (b"IDAT", vec![0x78, 0x9c, 0x03, 0x00]),
        (b"IEND", vec![]),
    ]);
    let e = one_line(decode(&bomb).unwrap_err());
    assert!(
        matches!(e, Error::MapTooLarge { .. } | Error::BadMap { .. }),
        "{e:?}"
    );
    // Within the side limit but past MAX_MAP_CELLS: 16384 × 16384.
    let idat = (b"IDAT", vec![0x78, 0x9c, 0x03, 0x00]);
    let e = one_line(decode(&png(&[ihdr(1 << 14, 1 << 14), idat.clone()])).unwrap_err());
    assert!(matches!(e, Error::MapTooLarge { .. }), "{e:?}");
    let e = one_line(decode(&png(&[ihdr(1 << 14, 1 << 14)])).unwrap_err());
    assert!(
        matches!(e, Error::MapTooLarge { .. } | Error::BadMap { .. }),
        "{e:?}"
    );
    // A PGM header of 4 billion pixels, and one of u32::MAX × u32::MAX.
    for header in [
        &b"P5\n65536 65536\n255\n"[..],
        b"P5\n4294967295 4294967295\n255\n",
    ] {
        let e = one_line(decode(header).unwrap_err());
        assert!(
            matches!(e, Error::MapTooLarge { .. } | Error::BadMap { .. }),
            "{e:?}"
        );
    }
    assert!(t0.elapsed() < Duration::from_secs(2), "{:?}", t0.elapsed());
}

#[test]
fn maps_without_free_space_and_tiny_maps() {
    let o = PlanOptions::default().with_robot_radius(0.05);
    // No free cell: the start is blocked.
    let p = Planner::new(grid(&["####", "####", "####"], 0.1));
    let e = plan_err(&p, Pose::new(0.1, 0.1, 0.0), Pose::new(0.3, 0.2, 0.0), &o);
    assert!(
        matches!(
            e,
            Error::InCollision {
                end: End::Start,
                ..
            }
        ),
        "{e:?}"
    );
    // All unknown: the same.
    let p = Planner::new(grid(&["????", "????"], 0.1));
    let e = plan_err(&p, Pose::new(0.1, 0.1, 0.0), Pose::new(0.3, 0.1, 0.0), &o);
    assert!(matches!(e, Error::InCollision { .. }), "{e:?}");
    // 1×1 maps, free and blocked, with robots that do and do not fit.
    for (rows, r) in [(["."], 0.05), (["."], 0.5), (["."], 0.2), (["#"], 0.05)] {
        let p = Planner::new(grid(&rows, 1.0));
        let res = p.plan(
            Pose::new(0.25, 0.25, 0.0),
            Pose::new(0.75, 0.75, 0.0),
            &PlanOptions::default().with_robot_radius(r),
        );
        match res {
            Ok(plan) => {
                assert_eq!(rows, ["."]);
                assert!(plan.length >= 0.5f64.hypot(0.5) - 1e-9);
            }
            Err(e) => {
                one_line(e);
            }
        }
    }
    // A robot larger than the map.
    let p = Planner::new(grid(&["...."], 0.1));
    let e = plan_err(
        &p,
        Pose::new(0.05, 0.05, 0.0),
        Pose::new(0.35, 0.05, 0.0),
        &o.with_robot_radius(1.0),
    );
    assert!(matches!(e, Error::InCollision { .. }), "{e:?}");
    // The search lattice alone says why.
    let e = SearchLattice::new(p.grid(), 1.0, 1.0).unwrap_err();
    assert!(matches!(e, Error::EmptyMap { .. }), "{e:?}");
    // A zero-size grid.
    let e = OccupancyGrid::filled(0, 5, 1.0, Point2::origin(), Occupancy::Free).unwrap_err();
    assert!(matches!(e, Error::EmptyMap { .. }));
}

#[test]
fn movingai_maps_with_bad_headers_rows_or_characters() {
    let cases = [
        ("", "line 1"),
        ("type octile\n", "line 2"),
        ("type grid\nheight 1\nwidth 1\nmap\n.\n", "line 1"),
        ("type octile\nwidth 1\nheight 1\nmap\n.\n", "line 2"),
        ("type octile\nheight -1\nwidth 1\nmap\n.\n", "line 2"),
        ("type octile\nheight 1.5\nwidth 1\nmap\n.\n", "line 2"),
        (
            "type octile\nheight 1\nwidth 99999999999999999999999\nmap\n.\n",
            "line 3",
        ),
        ("type octile\nheight 1\nwidth 1\nmaps\n.\n", "line 4"),
        ("type octile\nheight 1\nwidth 1\n", "line 4"),
        ("type octile\nheight 2\nwidth 2\nmap\n..\n.\n", "line 6"),
        ("type octile\nheight 2\nwidth 2\nmap\n..\n...\n", "line 6"),
        ("type octile\nheight 1\nwidth 2\nmap\n.x\n", "line 5"),
        ("type octile\nheight 1\nwidth 2\nmap\n.\t\n", "line 5"),
        ("type octile\nheight 1\nwidth 2\nmap\n.é\n", "line 5"),
        ("type octile\nheight 3\nwidth 1\nmap\n.\n", "line 6"),
        ("type octile\nheight 1\nwidth 1\nmap\n.\n@\n", "line 6"),
    ];
    for (text, line) in cases {
        match parse_movingai_map(text) {
            Err(Error::BadMap { reason }) => {
                assert!(reason.contains(line), "{text:?}: {reason}");
                assert!(!reason.contains('\n'));
            }
            other => panic!("{text:?}: {other:?}"),
        }
    }
    for text in [
        "type octile\nheight 0\nwidth 5\nmap\n",
        "type octile\nheight 5\nwidth 0\nmap\n\n\n\n\n\n",
    ] {
        assert!(
            matches!(parse_movingai_map(text), Err(Error::EmptyMap { .. })),
            "{text:?}"
        );
    }
    // A header of 10¹⁰ cells with no rows: refused before allocating.
    let e = parse_movingai_map("type octile\nheight 100000\nwidth 100000\nmap\n").unwrap_err();
    assert!(matches!(e, Error::MapTooLarge { .. }));
    // A header within the limit, but the rows missing: an error, not a 16 M-row allocation.
    let e = parse_movingai_map("type octile\nheight 16777216\nwidth 1\nmap\n.\n").unwrap_err();
    assert!(matches!(e, Error::BadMap { .. }));
    // Binary files.
    let bin = scratch("binary.map", &[0xff, 0xfe, 0x00, 0x80]);
    match load_movingai_map(&bin) {
        Err(Error::BadMap { reason }) => assert!(reason.contains("UTF-8"), "{reason}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn scenario_files_with_bad_versions_or_columns() {
    let row = "0\ta.map\t3\t2\t0\t0\t2\t1\t2.4";
    let cases = [
        String::new(),
        "version 2\n".to_owned(),
        "version\n".to_owned(),
        "version x\n".to_owned(),
        "Version 1\n".to_owned(),
        format!("{row}\n"),
        format!("version 1\n{}\n", &row[..row.len() - 4]),
        format!("version 1\n{row}\t7\n"),
        format!("version 1\n{}\n", row.replace("\t3\t", "\t-3\t")),
        format!("version 1\n{}\n", row.replace("2.4", "inf")),
        format!("version 1\n{}\n", row.replace("2.4", "-1")),
        format!("version 1\n{}\n", row.replace("2.4", "NaN")),
        format!("version 1\n{}\n", row.replacen("0", "99999999999", 1)),
        format!("version 1\n{}\n", row.replace("\t2\t1\t", "\t5\t1\t")),
        format!(
            "version 1\n{row}\n{}\n",
            row.replace('\t', " ").replace("a.map", "")
        ),
    ];
    for text in &cases {
        match parse_scenarios(text) {
            Err(Error::BadMap { reason }) => {
                assert!(reason.contains("line"), "{text:?}: {reason}");
                assert!(!reason.contains('\n'));
            }
            other => panic!("{text:?}: {other:?}"),
        }
    }
    assert_eq!(
        parse_scenarios(&format!("version 1.0\r\n{row}\r\n\r\n"))
            .unwrap()
            .len(),
        1
    );
}

#[test]
fn ros_yaml_missing_fields_negative_resolution_and_missing_image() {
    let full = "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n\
                occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    for field in [
        "image",
        "resolution",
        "origin",
        "negate",
        "occupied_thresh",
        "free_thresh",
    ] {
        let text: String = full
            .lines()
            .filter(|l| !l.starts_with(field))
            .map(|l| format!("{l}\n"))
            .collect();
        match parse_ros_yaml(&text, Path::new(".")) {
            Err(Error::BadMap { reason }) => {
                assert!(reason.contains(field), "{field}: {reason}");
                assert!(!reason.contains('\n'));
            }
            other => panic!("{field}: {other:?}"),
        }
    }
    for res in ["-0.05", "0", ".nan", "-.inf"] {
        let text = full.replace("0.05", res);
        let e = one_line(parse_ros_yaml(&text, Path::new(".")).unwrap_err());
        assert_eq!(name_of(&e), "resolution", "{res}");
    }
    // A value with terminal escapes, carriage returns and 500 characters: quoted short and
    // escaped, so the one line cannot rewrite the user's terminal.
    let text = format!("{full}mode: \"\\e[2Jevil\\r{}\"\n", "x".repeat(500));
    match parse_ros_yaml(&text, Path::new(".")) {
        Err(Error::BadMap { reason }) => {
            assert!(reason.contains("unknown mode"), "{reason}");
            assert!(
                !reason.contains('\u{1b}') && !reason.contains('\r'),
                "{reason:?}"
            );
            assert!(reason.len() < 200, "{reason}");
        }
        other => panic!("{other:?}"),
    }
    // An image that does not exist: the error names it.
    let yaml = scratch(
        "missing-image.yaml",
        full.replace("m.pgm", "no-such.pgm").as_bytes(),
    );
    match load_ros_map(&yaml) {
        Err(Error::BadMap { reason }) => assert!(reason.contains("no-such.pgm"), "{reason}"),
        other => panic!("{other:?}"),
    }
    // An image that is a directory, and one that is not an image.
    let dir = yaml.parent().unwrap().display().to_string();
    let yaml = scratch("dir-image.yaml", full.replace("m.pgm", &dir).as_bytes());
    assert!(matches!(load_ros_map(&yaml), Err(Error::BadMap { .. })));
    scratch("not-an-image.pgm", b"hello");
    let yaml = scratch(
        "text-image.yaml",
        full.replace("m.pgm", "not-an-image.pgm").as_bytes(),
    );
    assert!(matches!(load_ros_map(&yaml), Err(Error::BadMap { .. })));
    // An empty YAML file, and a binary one.
    assert!(matches!(
        load_ros_map(scratch("empty.yaml", b"")),
        Err(Error::BadMap { .. })
    ));
    assert!(matches!(
        load_ros_map(scratch("bin.yaml", b"\xff\x00")),
        Err(Error::BadMap { .. })
    ));
}

// ---------------------------------------------------------------------------------------------
// Poses
// ---------------------------------------------------------------------------------------------

#[test]
fn poses_outside_inside_obstacles_and_on_the_border() {
    let p = room();
    let o = PlanOptions::default();
    for (s, end) in [
        (Pose::new(-0.01, 1.0, 0.0), End::Start),
        (Pose::new(1.0, 3.01, 0.0), End::Start),
        (Pose::new(1e300, 1.0, 0.0), End::Start),
        (Pose::new(-1e300, -1e300, 0.0), End::Start),
    ] {
        let e = plan_err(&p, s, b(), &o);
        assert_eq!(
            e,
            Error::OutsideMap {
                end,
                x: s.position.x,
                y: s.position.y
            }
        );
        assert!(e.to_string().len() < 80, "{e}");
        let e = plan_err(&p, b(), s, &o);
        assert!(
            matches!(e, Error::OutsideMap { end: End::Goal, .. }),
            "{e:?}"
        );
    }
    // Inside an obstacle: blocked, naming the end.
    let mut g = OccupancyGrid::filled(80, 60, 0.05, Point2::origin(), Occupancy::Free).unwrap();
    for ix in 30..50 {
        for iy in 0..60 {
            if !(25..35).contains(&iy) || ix > 40 {
                g.set(ix, iy, Occupancy::Occupied);
            }
        }
    }
    let p = Planner::new(g);
    let wall = Pose::new(2.25, 0.5, 0.0);
    let e = plan_err(&p, wall, b(), &o);
    assert!(
        matches!(
            e,
            Error::InCollision {
                end: End::Start,
                ..
            }
        ),
        "{e:?}"
    );
    let e = plan_err(&p, a(), wall, &o);
    assert!(
        matches!(e, Error::InCollision { end: End::Goal, .. }),
        "{e:?}"
    );
    // On the border and in the corners: inside the map, but the robot disk leaves it.
    let p = room();
    for q in [
        Pose::new(0.0, 1.5, 0.0),
        Pose::new(4.0, 3.0, 0.0),
        Pose::new(0.0, 0.0, 0.0),
    ] {
        match p.plan(q, b(), &o) {
            Ok(plan) => assert_eq!(plan.spline.start(), q.position),
            Err(e) => assert!(matches!(one_line(e), Error::InCollision { .. }), "{q:?}"),
        }
    }
}

#[test]
fn goal_in_another_component_fails_fast() {
    // 512 × 512 pixels with a closed wall: every reachable window is expanded, once per
    // lattice (the safe method tries the lattices inflated by δ and δ/4, then the plain one).
    let mut g = OccupancyGrid::filled(512, 512, 0.05, Point2::origin(), Occupancy::Free).unwrap();
    for i in 0..512 {
        g.set(256, i, Occupancy::Occupied);
    }
    let p = Planner::new(g);
    let o = PlanOptions::default().with_robot_radius(0.025);
    let t0 = Instant::now();
    let e = plan_err(&p, Pose::new(1.0, 1.0, 0.0), Pose::new(25.0, 25.0, 0.0), &o);
    match e {
        // Search cells of 0.025 m: 1024² windows, half of them reachable.
        Error::NoPath { expanded, .. } => assert!(expanded <= 1024 * 512, "{expanded}"),
        other => panic!("{other:?}"),
    }
    // Generous: CI machines are shared; the release timings are in docs/reliability.md.
    assert!(t0.elapsed() < Duration::from_secs(60), "{:?}", t0.elapsed());
}

/// The worst case of the search: a 4096 × 4096 map (MAX_MAP_CELLS) with the goal in the other
/// half. Release timings are in docs/reliability.md; run with
/// `cargo test --release --test reliability -- --ignored`.
#[test]
#[ignore = "slow in debug; run in release"]
fn worst_case_4096_squared_other_component() {
    let n = 4096;
    let mut g = OccupancyGrid::filled(n, n, 0.05, Point2::origin(), Occupancy::Free).unwrap();
    assert_eq!(n * n, MAX_MAP_CELLS);
    for i in 0..n {
        g.set(n / 2, i, Occupancy::Occupied);
    }
    let t0 = Instant::now();
    let p = Planner::new(g);
    eprintln!("4096²: Planner::new {:?}", t0.elapsed());
    // r = 0.2: 1024² windows (the paper's c = r); r = 0.05: c = the pixel, 4096² windows.
    for (r, windows) in [(0.2, 1024 * 1024), (0.05, n * n)] {
        for method in [Method::Reproduce, Method::Safe] {
            let t = Instant::now();
            let o = PlanOptions::default()
                .with_robot_radius(r)
                .with_method(method);
            let e = plan_err(
                &p,
                Pose::new(1.0, 1.0, 0.0),
                Pose::new(200.0, 200.0, 0.0),
                &o,
            );
            let Error::NoPath { expanded, .. } = e else {
                panic!("{e:?}")
            };
            assert!(expanded <= windows / 2, "{expanded}");
            eprintln!(
                "4096²: r = {r} {method}: {expanded} expanded, {:?}",
                t.elapsed()
            );
            // A hang detector, not a benchmark: the measured times are in docs/reliability.md.
            assert!(t.elapsed() < Duration::from_secs(600));
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Anchors given directly to the fit
// ---------------------------------------------------------------------------------------------

#[test]
fn anchors_fewer_than_two_duplicates_and_non_finite() {
    let p = |x: f64, y: f64| Point2::new(x, y);
    for anchors in [vec![], vec![p(1.0, 1.0)]] {
        let e = one_line(Spline::fit(&anchors, 0.0, 0.0).unwrap_err());
        assert!(matches!(e, Error::BadAnchors { .. }), "{e:?}");
    }
    for anchors in [
        vec![p(0.0, 0.0), p(0.0, 0.0)],
        vec![p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1e-12)],
    ] {
        match Spline::fit(&anchors, 0.0, 0.0) {
            Err(Error::BadAnchors { reason }) => assert!(reason.contains("coincide"), "{reason}"),
            other => panic!("{other:?}"),
        }
    }
    for bad in [f64::NAN, f64::INFINITY] {
        let e = Spline::fit(&[p(0.0, 0.0), p(bad, 1.0)], 0.0, 0.0).unwrap_err();
        assert!(matches!(e, Error::NonFinite { .. }), "{e:?}");
        let e = Spline::fit(&[p(0.0, 0.0), p(1.0, 1.0)], 0.0, bad).unwrap_err();
        assert_eq!(name_of(&e), "goal heading");
    }
    // Coordinates beyond MAX_COORDINATE (1e12 m), where the derivatives would overflow.
    for x in [f64::MAX, 1e262, 1.000001e12] {
        let e = Spline::fit(&[p(-x, 0.0), p(x, 0.0)], 0.0, 0.0).unwrap_err();
        assert_eq!(name_of(&one_line(e)), "anchor x", "{x}");
    }
    assert!(Spline::fit(&[p(-1e12, 0.0), p(1e12, 1e12)], 0.0, 0.0).is_ok());
    // Too many anchors: refused before any work.
    let many: Vec<_> = (0..=MAX_ANCHORS).map(|i| p(i as f64, 0.0)).collect();
    match Spline::fit(&many, 0.0, 0.0) {
        Err(Error::BadAnchors { reason }) => assert!(reason.contains("limit"), "{reason}"),
        other => panic!("{other:?}"),
    }
    let line = Spline::fit(&[p(0.0, 0.0), p(1.0, 0.0)], 0.0, 0.0).unwrap();
    let t = ArcLengthTable::new(&line, 1e-9).unwrap();
    assert!(equidistant_points(&t, 1.0 / MAX_ANCHORS as f64).is_err());
    assert!(sample(&line, &t, 1.0 / MAX_SAMPLES as f64).is_err());
}

#[test]
fn collinear_turn_back_and_opposite_headings_are_valid_c2_curves() {
    let p = |x: f64, y: f64| Point2::new(x, y);
    let cases = [
        // collinear, uneven spacing
        (
            vec![p(0.0, 0.0), p(1.0, 0.0), p(1.5, 0.0), p(4.0, 0.0)],
            0.0,
            0.0,
        ),
        // a 180° turn-back: out and straight back
        (vec![p(0.0, 0.0), p(2.0, 0.0), p(0.0, 0.0)], 0.0, PI),
        (
            vec![
                p(0.0, 0.0),
                p(1.0, 0.0),
                p(2.0, 0.0),
                p(1.0, 0.0),
                p(0.0, 0.0),
            ],
            0.0,
            PI,
        ),
        // headings opposite to the chord at both ends
        (vec![p(0.0, 0.0), p(3.0, 0.0)], PI, PI),
        (
            vec![p(0.0, 0.0), p(1.0, 1.0), p(2.0, 0.0)],
            -3.0 * PI / 4.0,
            PI / 4.0,
        ),
        // huge and tiny scales
        (
            vec![p(1e6, 1e6), p(1e6 + 0.5, 1e6), p(1e6 + 0.5, 1e6 + 0.5)],
            0.0,
            PI / 2.0,
        ),
        (
            vec![p(0.0, 0.0), p(1e-6, 0.0), p(1e-6, 1e-6)],
            0.0,
            PI / 2.0,
        ),
        // headings far outside [−π, π]
        (vec![p(0.0, 0.0), p(1.0, 0.0)], 1e6, -1e9),
    ];
    for (anchors, sh, gh) in cases {
        let s = Spline::fit(&anchors, sh, gh).unwrap();
        assert_c2(&s, &anchors, sh, gh);
        let t = ArcLengthTable::new(&s, 1e-9).unwrap();
        assert!(t.total_length() >= (anchors[anchors.len() - 1] - anchors[0]).norm());
        let k = s.max_abs_curvature();
        assert!(!k.is_nan());
        for smp in sample(&s, &t, t.total_length() / 50.0).unwrap() {
            assert!(smp.x.is_finite() && smp.y.is_finite() && !smp.curvature.is_nan());
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Bounded work on the paths the limits do not name directly
// ---------------------------------------------------------------------------------------------

#[test]
fn many_segments_at_the_finest_accuracy_stay_bounded() {
    // 20 000 segments of 0.2 m, 100 km from the origin, at MIN_ACCURACY: the per-interval
    // tolerance (1e-13 / 160 000) is below the rounding of an interval's length. Before the
    // rounding floor every interval was split to the bottom (259 entries per segment at 10⁵
    // segments, 7 s); now a smooth segment keeps its 17 entries.
    let n = 20_000;
    let anchors: Vec<_> = (0..n)
        .map(|i| {
            let t = f64::from(i);
            Point2::new(1e5 + 0.2 * t, 1e5 + 0.3 * (0.7 * t).sin())
        })
        .collect();
    let s = Spline::fit(&anchors, 0.0, 0.0).unwrap();
    let t0 = Instant::now();
    let t = ArcLengthTable::new(&s, 1e-13).unwrap();
    assert!(t.entries() <= 20 * n as usize, "{} entries", t.entries());
    let coarse = ArcLengthTable::new(&s, 1e-6).unwrap();
    assert!((t.total_length() - coarse.total_length()).abs() < 1e-6);
    assert!(t0.elapsed() < Duration::from_secs(10), "{:?}", t0.elapsed());
}

#[test]
fn regression_on_a_long_winding_path_is_bounded() {
    // A serpentine corridor: the A* path has thousands of waypoints and few are in sight of
    // each other, the worst case of the regression search's visibility scans.
    let (w, h) = (201, 201);
    let mut g = OccupancyGrid::filled(w, h, 0.05, Point2::origin(), Occupancy::Free).unwrap();
    for (k, iy) in (4..h - 4).step_by(4).enumerate() {
        for ix in 0..w {
            let gap = if k % 2 == 0 { ix >= w - 6 } else { ix < 6 };
            if !gap {
                g.set(ix, iy, Occupancy::Occupied);
            }
        }
    }
    let p = Planner::new(g);
    let o = PlanOptions::default()
        .with_robot_radius(0.025)
        .with_method(Method::Regression);
    let t0 = Instant::now();
    let plan = p
        .plan(Pose::new(0.1, 0.1, 0.0), Pose::new(0.1, 9.95, 0.0), &o)
        .unwrap();
    assert!(plan.waypoints.len() > 2000, "{}", plan.waypoints.len());
    assert!(t0.elapsed() < Duration::from_secs(30), "{:?}", t0.elapsed());
}

// ---------------------------------------------------------------------------------------------
// Property tests
// ---------------------------------------------------------------------------------------------

/// Any f64, with the special values much more likely than uniform bits would make them.
fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -100.0f64..100.0,
        1 => prop::num::f64::ANY,
        1 => prop::sample::select(vec![
            0.0, -0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, f64::MAX, f64::MIN,
            f64::MIN_POSITIVE, 5e-324, 1e-300, 1e300,
        ]),
    ]
}

fn finite_anchors() -> impl Strategy<Value = Vec<Point2<f64>>> {
    prop::collection::vec((-1e3f64..1e3, -1e3f64..1e3), 2..30)
        .prop_map(|v| v.into_iter().map(|(x, y)| Point2::new(x, y)).collect())
}

fn small_grid() -> impl Strategy<Value = OccupancyGrid> {
    (
        1usize..24,
        1usize..24,
        0.02f64..0.5,
        -5.0f64..5.0,
        -5.0f64..5.0,
    )
        .prop_flat_map(|(w, h, res, ox, oy)| {
            prop::collection::vec(
                prop::sample::select(vec![
                    Occupancy::Free,
                    Occupancy::Free,
                    Occupancy::Occupied,
                    Occupancy::Unknown,
                ]),
                w * h,
            )
            .prop_map(move |cells| {
                OccupancyGrid::new(w, h, res, Point2::new(ox, oy), cells).unwrap()
            })
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// For finite anchors within the limits: the C² invariants hold, or the error is the typed
    /// one for coinciding anchors.
    #[test]
    fn fit_is_c2_or_a_typed_error(anchors in finite_anchors(), sh in -10.0f64..10.0, gh in -10.0f64..10.0) {
        match Spline::fit(&anchors, sh, gh) {
            Ok(s) => {
                assert_c2(&s, &anchors, sh, gh);
                let t = ArcLengthTable::new(&s, 1e-9).unwrap();
                prop_assert!(t.total_length().is_finite());
            }
            Err(Error::BadAnchors { reason }) => prop_assert!(reason.contains("coincide")),
            Err(e) => prop_assert!(false, "{e:?}"),
        }
    }

    /// For any numbers at all: no panic, and a typed one-line error or a finite curve.
    #[test]
    fn fit_never_panics(pts in prop::collection::vec((any_f64(), any_f64()), 0..12), sh in any_f64(), gh in any_f64(), acc in any_f64(), step in any_f64()) {
        let anchors: Vec<_> = pts.into_iter().map(|(x, y)| Point2::new(x, y)).collect();
        match Spline::fit(&anchors, sh, gh) {
            Ok(s) => {
                prop_assert!(s.segments().iter().all(|b| b.is_finite()));
                prop_assert!(!s.max_abs_curvature().is_nan());
                if let Ok(t) = ArcLengthTable::new(&s, acc) {
                    let _ = equidistant_points(&t, step);
                    let _ = sample(&s, &t, step);
                    let _ = t.locate(step);
                }
            }
            Err(e) => { one_line(e); }
        }
    }

    /// The planner on random small grids with random poses and options: never a panic; a plan
    /// starts and ends at the poses and is C².
    #[test]
    fn plan_never_panics(
        g in small_grid(),
        s in (any_f64(), any_f64(), any_f64()),
        t in (any_f64(), any_f64(), any_f64()),
        fs in (0.0f64..1.0, 0.0f64..1.0),
        ft in (0.0f64..1.0, 0.0f64..1.0),
        use_fractions in any::<bool>(),
        r in prop_oneof![3 => 0.01f64..0.5, 1 => any_f64()],
        c in prop::option::of(prop_oneof![3 => 0.01f64..0.5, 1 => any_f64()]),
        h in prop::option::of(any_f64()),
        ds in prop_oneof![3 => 0.01f64..0.5, 1 => any_f64()],
        method in prop::sample::select(Method::ALL.to_vec()),
    ) {
        let (o, size) = (g.origin(), g.size());
        let (start, goal) = if use_fractions {
            (
                Pose::new(o.x + fs.0 * size.x, o.y + fs.1 * size.y, s.2),
                Pose::new(o.x + ft.0 * size.x, o.y + ft.1 * size.y, t.2),
            )
        } else {
            (Pose::new(s.0, s.1, s.2), Pose::new(t.0, t.1, t.2))
        };
        let options = PlanOptions::default().with_robot_radius(r).with_cell_size(c).with_spacing(h).with_sample_step(ds).with_method(method);
        match Planner::new(g).plan(start, goal, &options) {
            Ok(plan) => {
                // The plan's own anchors, not the spline's (which would compare with itself);
                // the curve leaves along the start heading unless the robot turns in place
                // first, to the turn's heading (and arrives likewise).
                let (mut sh, mut gh) = (start.heading, goal.heading);
                for t in &plan.turns {
                    match t.at {
                        c2path::End::Start => sh = t.to,
                        c2path::End::Goal => gh = t.from,
                    }
                }
                assert_c2(&plan.spline, &plan.anchors, sh, gh);
                prop_assert_eq!(plan.spline.start(), start.position);
                prop_assert_eq!(plan.spline.end(), goal.position);
                prop_assert!(plan.length.is_finite());
                prop_assert!(plan.samples.iter().all(|p| p.x.is_finite() && p.y.is_finite()));
            }
            Err(e) => { one_line(e); }
        }
    }

    /// The text parsers on arbitrary text: no panic, a one-line error.
    #[test]
    fn parsers_never_panic(text in ".{0,300}", rows in prop::collection::vec("[.@TGSOW?x ]{0,6}", 0..6), h in 0usize..8, w in 0usize..8) {
        let map = format!("type octile\nheight {h}\nwidth {w}\nmap\n{}\n", rows.join("\n"));
        for t in [text.as_str(), map.as_str()] {
            if let Err(e) = parse_movingai_map(t) { one_line(e); }
            if let Err(e) = parse_scenarios(t) { one_line(e); }
            if let Err(e) = parse_ros_yaml(t, Path::new(".")) { one_line(e); }
        }
        let scen = format!("version 1\n{}\n", text.replace('\n', "\t"));
        if let Err(e) = parse_scenarios(&scen) { one_line(e); }
    }

    /// Arbitrary bytes as an image, and a valid PGM header with arbitrary dimensions.
    #[test]
    fn image_decoding_never_panics(bytes in prop::collection::vec(any::<u8>(), 0..200), w in any::<u32>(), h in any::<u32>()) {
        let decode = |b: &[u8]| decode_image(b, 0.05, Point2::origin(), Thresholds::default());
        if let Err(e) = decode(&bytes) { one_line(e); }
        let mut pgm = format!("P5\n{w} {h}\n255\n").into_bytes();
        pgm.extend(&bytes);
        if let Ok(g) = decode(&pgm) {
            prop_assert_eq!(g.width() as u64 * g.height() as u64, u64::from(w) * u64::from(h));
        }
    }

    /// The profile and metrics stages on arbitrary slices and options: a typed error or
    /// finite numbers.
    #[test]
    fn profile_and_metrics_never_panic(
        s in prop::collection::vec(prop_oneof![3 => 0.0f64..10.0, 1 => any_f64()], 0..24),
        k in prop::collection::vec(any_f64(), 0..24),
        sorted in any::<bool>(),
        o in prop::collection::vec(prop_oneof![3 => 0.01f64..5.0, 1 => any_f64()], 8),
    ) {
        let mut s = s;
        if sorted {
            s.sort_by(f64::total_cmp);
            s.dedup();
        }
        let k: Vec<f64> = if sorted { k.iter().copied().cycle().take(s.len()).collect() } else { k };
        // Unsorted inputs may have fewer curvatures than arc lengths: zip keeps the shorter.
        let samples: Vec<c2path::Sample> =
            s.iter().zip(&k).map(|(&s, &k)| c2path::Sample::from([s, 0.0, 0.0, 0.0, k])).collect();
        let options = c2path::ProfileOptions::default()
            .with_wheel_radius(o[0])
            .with_wheel_separation(o[1])
            .with_max_speed(o[2])
            .with_max_accel(o[3])
            .with_max_lateral_accel(o[4])
            .with_max_wheel_speed(o[5])
            .with_start_speed(o[6])
            .with_end_speed(o[7]);
        match c2path::speed_profile(&samples, &options) {
            Ok(p) => prop_assert!(p.v.iter().all(|v| v.is_finite() && *v >= 0.0)),
            Err(e) => { one_line(e); }
        }
        if let Err(e) = c2path::curve_metrics(&samples) { one_line(e); }
    }

    /// Lattice construction with arbitrary radius and cell size: a typed error or a lattice
    /// within MAX_LATTICE_CELLS.
    #[test]
    fn lattice_sizes_are_bounded(g in small_grid(), r in any_f64(), c in any_f64()) {
        if let Ok(l) = SearchLattice::new(&g, r, c) {
            let (nx, ny) = l.dimensions();
            prop_assert!(nx * ny <= c2path::MAX_LATTICE_CELLS);
            prop_assert!(l.window() <= c2path::MAX_WINDOW);
        }
    }
}
