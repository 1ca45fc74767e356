//! Issue #7 for the browser binding, natively: the page's inputs go through the plain-Rust
//! layer (`inner`: options read with serde, here from `serde_json` values and plain serde maps
//! as the binding reads them from JavaScript objects) and the core; every bad one must come
//! back as a `Failure` with a one-line message — never a panic, which in wasm would abort the
//! module. (The browser-level
//! tests of the same inputs are in web/tests/playground.test.mjs, "bad inputs are errors".)

use c2path::nalgebra::Point2;
use c2path::{
    Occupancy, OccupancyGrid, PlanOptions, PlanReport, Planner, ProfileOptions, Thresholds,
};
use c2path_wasm::inner::{self, Failure, RosMeta};
use serde::de::value::{Error as ValueError, MapDeserializer};
use serde::de::{Deserializer, IntoDeserializer, Visitor};
use serde_json::json;

fn room() -> OccupancyGrid {
    OccupancyGrid::filled(40, 30, 0.05, Point2::origin(), Occupancy::Free).unwrap()
}

fn assert_clean(f: &Failure) {
    assert!(!f.message.is_empty() && !f.message.contains('\n'), "{f:?}");
    assert!(f.message.len() < 400, "{f:?}");
    assert!(!f.kind.is_empty(), "{f:?}");
}

/// A value of the page's options object as serde-wasm-bindgen hands it to serde: a number
/// (any `f64`: NaN and ±∞ too, which a `serde_json::Value` cannot hold) or a string, `Some`
/// when an `Option` is asked for.
#[derive(Debug, Clone)]
enum Js {
    Number(f64),
    Text(String),
}

impl<'de> Deserializer<'de> for Js {
    type Error = ValueError;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, ValueError> {
        match self {
            Js::Number(x) => visitor.visit_f64(x),
            Js::Text(s) => visitor.visit_string(s),
        }
    }

    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, ValueError> {
        visitor.visit_some(self)
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, ValueError> {
        match self {
            Js::Text(s) => visitor.visit_enum(s.into_deserializer()),
            number => number.deserialize_any(visitor),
        }
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        unit unit_struct newtype_struct seq tuple tuple_struct map struct identifier
        ignored_any
    }
}

impl<'de> IntoDeserializer<'de, ValueError> for Js {
    type Deserializer = Js;

    fn into_deserializer(self) -> Js {
        self
    }
}

/// The options object `{ key: value, … }` read by the binding.
fn options(entries: Vec<(&'static str, Js)>) -> inner::Result<PlanOptions> {
    inner::options(MapDeserializer::<_, ValueError>::new(entries.into_iter()))
}

fn one_number(key: &'static str, value: f64) -> inner::Result<PlanOptions> {
    options(vec![(key, Js::Number(value))])
}

/// What the page gets for `options`: the options, checked as every plan checks them.
fn checked(o: inner::Result<PlanOptions>) -> inner::Result<PlanOptions> {
    let o = o?;
    o.validate()?;
    Ok(o)
}

#[test]
fn every_option_rejects_non_finite_and_non_positive_numbers() {
    for bad in [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        0.0,
        -1.0,
        1e-300,
    ] {
        for key in ["robot_radius", "cell_size", "spacing", "sample_step"] {
            match checked(one_number(key, bad)) {
                // 1e-300 is a valid positive number here; the plan rejects it by the limits.
                Ok(o) => {
                    assert_eq!(bad, 1e-300);
                    let p = Planner::new(room());
                    let e = p.plan(
                        inner::pose("start", &[0.5, 0.5, 0.0]).unwrap(),
                        inner::pose("goal", &[1.5, 1.0, 0.0]).unwrap(),
                        &o,
                    );
                    assert_clean(&Failure::from(e.unwrap_err()));
                }
                Err(f) => {
                    assert_clean(&f);
                    assert!(matches!(f.kind, "non-finite" | "out-of-range"), "{f:?}");
                }
            }
        }
    }
    for m in ["", "SAFE", "reproduce ", "\u{1b}[2J", &"x".repeat(10_000)] {
        let f = inner::options(json!({ "method": m })).unwrap_err();
        assert_eq!(f.kind, "input");
        assert!(
            f.message.starts_with("options.method: unknown variant"),
            "{f:?}"
        );
        assert_clean(&f);
    }
}

#[test]
fn options_of_the_wrong_shape_are_input_errors_naming_the_key() {
    let cases = [
        (
            json!({ "robotRadius": 0.2 }),
            "options.robotRadius: unknown field",
        ),
        (
            json!({ "robot_radius": "0.2" }),
            "options.robot_radius: invalid type",
        ),
        (
            json!({ "robot_radius": null }),
            "options.robot_radius: invalid type",
        ),
        (
            json!({ "max_refinements": 2.5 }),
            "options.max_refinements: invalid type",
        ),
        (
            json!({ "max_refinements": -1 }),
            "options.max_refinements: invalid value",
        ),
        (
            json!({ "search": "dijkstra" }),
            "options.search: unknown variant",
        ),
        (json!({ "profile": 1 }), "options.profile: invalid type"),
        (
            json!({ "profile": { "max_speed": "fast" } }),
            "options.profile.max_speed: invalid type",
        ),
        (json!([0.2]), "options: invalid type"),
        (json!("safe"), "options: invalid type"),
    ];
    for (value, want) in cases {
        let f = inner::options(value.clone()).unwrap_err();
        assert_eq!(f.kind, "input", "{value}");
        assert!(f.message.starts_with(want), "{value}: {}", f.message);
        assert_clean(&f);
    }
    // A nested options object may name only some of its keys: the rest are the defaults.
    let o = inner::options(json!({ "profile": { "max_speed": 1.0 } })).unwrap();
    assert_eq!(o.profile().max_speed(), 1.0);
    assert_eq!(
        o.profile().max_accel(),
        ProfileOptions::default().max_accel()
    );
    // Every key the core serialises is one it reads back.
    let all = serde_json::to_value(PlanOptions::default()).unwrap();
    assert_eq!(inner::options(all).unwrap(), PlanOptions::default());
}

#[test]
fn poses_need_three_numbers_and_cell_codes_three_states() {
    for v in [&[][..], &[1.0], &[1.0, 2.0], &[1.0, 2.0, 3.0, 4.0]] {
        assert_eq!(inner::pose("start", v).unwrap_err().kind, "input");
    }
    for code in 3..=u8::MAX {
        assert_eq!(inner::occupancy(code).unwrap_err().kind, "input");
    }
}

#[test]
fn edits_out_of_range_are_errors_or_clipped() {
    let mut g = room();
    for idx in [1200, u32::MAX] {
        assert_eq!(
            inner::set_cells(&mut g, &[0, idx], Occupancy::Occupied)
                .unwrap_err()
                .kind,
            "input"
        );
    }
    assert_eq!(g, room(), "all or nothing");
    let big = i64::from(i32::MAX);
    let small = i64::from(i32::MIN);
    for (a, b) in [
        ((small, small), (big, big)),
        ((big, 0), (small, 5)),
        ((50, 50), (60, 60)),
    ] {
        let n = inner::fill_rect(&mut g, a, b, Occupancy::Unknown);
        assert!(n <= 1200);
    }
}

#[test]
fn images_and_ros_metadata_from_the_page() {
    let meta = RosMeta {
        resolution: 0.05,
        origin: [0.0, 0.0],
        negate: false,
        occupied_thresh: 0.65,
        free_thresh: 0.196,
        mode: None,
    };
    let pgm = b"P5\n2 2\n255\n\x00\xff\xff\xff";
    assert!(c2path::decode_ros_image(pgm, &meta.yaml().unwrap()).is_ok());
    let bad_numbers = [
        RosMeta {
            resolution: f64::NAN,
            ..meta.clone()
        },
        RosMeta {
            resolution: -1.0,
            ..meta.clone()
        },
        RosMeta {
            origin: [f64::INFINITY, 0.0],
            ..meta.clone()
        },
        RosMeta {
            origin: [0.0, 1e300],
            ..meta.clone()
        },
        RosMeta {
            free_thresh: 0.9,
            ..meta.clone()
        },
        RosMeta {
            occupied_thresh: f64::NAN,
            ..meta.clone()
        },
    ];
    for m in bad_numbers {
        let f = Failure::from(c2path::decode_ros_image(pgm, &m.yaml().unwrap()).unwrap_err());
        assert_clean(&f);
        assert!(
            matches!(f.kind, "non-finite" | "out-of-range"),
            "{m:?}: {f:?}"
        );
    }
    let f = RosMeta {
        mode: Some("fancy\r\n".into()),
        ..meta.clone()
    }
    .yaml()
    .unwrap_err();
    assert_eq!(f.kind, "bad-map");
    assert!(
        !f.message.contains('\n') && !f.message.contains('\r'),
        "{f:?}"
    );
    // Bytes that are no image, truncated, or a bomb header.
    let bomb = b"P5\n100000 100000\n255\n";
    for bytes in [&b""[..], b"P5\n2 2\n255\n\x00", b"\x89PNG\r\n\x1a\n", bomb] {
        let f = Failure::from(c2path::decode_ros_image(bytes, &meta.yaml().unwrap()).unwrap_err());
        assert_clean(&f);
        let g = c2path::decode_image(bytes, 0.05, Point2::origin(), Thresholds::default());
        assert_clean(&Failure::from(g.unwrap_err()));
    }
}

/// The tests' seeded generator (`fastrand`), with the page's kinds of numbers.
struct Rng(fastrand::Rng);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0.u64(..)
    }

    /// Mostly a plausible number in `[lo, hi)`, sometimes any bit pattern or a special value.
    fn number(&mut self, lo: f64, hi: f64) -> f64 {
        match self.next() % 8 {
            0 => f64::from_bits(self.next()),
            1 => [f64::NAN, f64::INFINITY, -0.0, 1e-300, 1e300, f64::MAX][self.next() as usize % 6],
            _ => lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64,
        }
    }

    fn maybe(&mut self, lo: f64, hi: f64) -> Option<f64> {
        (!self.next().is_multiple_of(3)).then(|| self.number(lo, hi))
    }
}

/// What the page can send to `plan`: any numbers for the poses and options, any method name,
/// on a map the user painted. A plan or a clean `Failure`, never a panic.
#[test]
fn page_inputs_never_panic() {
    let mut rng = Rng(fastrand::Rng::with_seed(0x9e37_79b9_7f4a_7c15));
    let methods = ["raw", "regression", "reproduce", "safe", "bogus"];
    let mut plans = 0;
    for _ in 0..500 {
        let mut g = room();
        for _ in 0..rng.next() % 40 {
            let code = (rng.next() % 4) as u8;
            match inner::occupancy(code) {
                Ok(state) => {
                    let _ = inner::set_cells(&mut g, &[(rng.next() % 1300) as u32], state);
                }
                Err(f) => assert_clean(&f),
            }
        }
        // A rectangle: mostly a small one near the map, sometimes corners anywhere in i32.
        let (a, b) = if rng.next().is_multiple_of(8) {
            let corner = |rng: &mut Rng| (rng.next() as i32 as i64, rng.next() as i32 as i64);
            (corner(&mut rng), corner(&mut rng))
        } else {
            let a = ((rng.next() % 50) as i64 - 5, (rng.next() % 40) as i64 - 5);
            (
                a,
                (a.0 + (rng.next() % 9) as i64, a.1 + (rng.next() % 9) as i64),
            )
        };
        inner::fill_rect(&mut g, a, b, Occupancy::Occupied);
        // Mostly a pose, sometimes too few or too many numbers.
        let n = if rng.next().is_multiple_of(4) {
            rng.next() % 5
        } else {
            3
        };
        // Coordinates mostly near the 2 m × 1.5 m room, sometimes outside it.
        let ranges = [(0.1, 1.9), (0.1, 1.4), (-4.0, 4.0), (-1.0, 1.0)];
        let mut pose = |n: u64| -> Vec<f64> {
            (0..n as usize)
                .map(|i| {
                    let (lo, hi) = ranges[i.min(3)];
                    rng.number(lo, hi)
                })
                .collect()
        };
        let (start, goal) = (pose(n), pose(3));
        let mut entries = vec![];
        for (key, lo, hi) in [
            ("robot_radius", 0.01, 0.3),
            ("cell_size", 0.01, 0.3),
            ("spacing", 0.05, 1.0),
            ("sample_step", 0.005, 0.1),
        ] {
            if let Some(v) = rng.maybe(lo, hi) {
                entries.push((key, Js::Number(v)));
            }
        }
        if !rng.next().is_multiple_of(4) {
            let m = methods[rng.next() as usize % 5];
            entries.push(("method", Js::Text(m.into())));
        }
        let result = (|| -> inner::Result<()> {
            let s = inner::pose("start", &start)?;
            let t = inner::pose("goal", &goal)?;
            let o = options(entries)?;
            let plan = Planner::new(g.clone()).plan(s, t, &o)?;
            // What the binding hands to the page: the report in the core's schema.
            let report = PlanReport {
                map: "room",
                plan: &plan,
                time_ms: 1.0,
            };
            let doc = serde_json::to_value(report).expect("a plan always serialises");
            assert_eq!(doc["samples"].as_array().unwrap().len(), plan.samples.len());
            assert_eq!(doc["segments"].as_array().unwrap().len(), plan.spline.len());
            assert_eq!(inner::image_codes(&g).len(), 1200);
            Ok(())
        })();
        match result {
            Ok(()) => plans += 1,
            Err(f) => assert_clean(&f),
        }
    }
    assert!(plans >= 10, "some random requests must succeed: {plans}");
}
