//! JSON text → every public type that derives `Deserialize` (issue 16), the way the web page
//! and a library caller read options, maps, curves and plans. The first byte picks the type.
//! Invariant: an error, or a value that satisfies its constructor's checks and survives a
//! round trip through JSON unchanged; never a panic, hang or huge allocation.
#![no_main]

use std::fmt::Debug;

use c2path::{
    ClearanceOptions, ClearanceReport, CubicBezier, Geodesic, OccupancyGrid, Plan, PlanOptions,
    Pose, Profile, ProfileOptions, SafeReport, Sample, Scenario, Spline, Turn,
};
use libfuzzer_sys::fuzz_target;
use serde::Serialize;
use serde::de::DeserializeOwned;

/// Parses `text` as a `T`; a value must serialise and parse back equal. Returns the value.
fn round_trip<T>(text: &[u8]) -> Option<T>
where
    T: DeserializeOwned + Serialize + PartialEq + Debug,
{
    let value: T = serde_json::from_slice(text).ok()?;
    let again = serde_json::to_string(&value).expect("a parsed value serialises");
    let back: T = serde_json::from_str(&again).expect("its own JSON parses");
    assert_eq!(back, value, "{again}");
    Some(value)
}

fuzz_target!(|data: &[u8]| {
    let Some((&selector, text)) = data.split_first() else {
        return;
    };
    match selector % 14 {
        0 => {
            if let Some(o) = round_trip::<PlanOptions>(text) {
                // validate() gives a typed one-line error or accepts; never panics.
                if let Err(e) = o.validate() {
                    assert!(!e.to_string().contains('\n'), "{e}");
                }
            }
        }
        1 => {
            if let Some(g) = round_trip::<OccupancyGrid>(text) {
                assert_eq!(g.cells().len(), g.width() * g.height());
                assert!(g.width() > 0 && g.height() > 0);
                assert!(g.resolution().is_finite() && g.resolution() > 0.0);
                assert!(g.origin().x.is_finite() && g.origin().y.is_finite());
            }
        }
        2 => {
            if let Some(s) = round_trip::<Spline>(text) {
                let segs = s.segments();
                assert!(!segs.is_empty());
                assert!(segs.iter().all(CubicBezier::is_finite));
                assert!(segs.windows(2).all(|w| w[0].end() == w[1].start()));
            }
        }
        3 => drop(round_trip::<Plan>(text)),
        4 => drop(round_trip::<CubicBezier>(text)),
        5 => drop(round_trip::<Sample>(text)),
        6 => {
            if let Some(p) = round_trip::<ProfileOptions>(text)
                && let Err(e) = p.validate()
            {
                assert!(!e.to_string().contains('\n'), "{e}");
            }
        }
        7 => drop(round_trip::<ClearanceOptions>(text)),
        8 => drop(round_trip::<ClearanceReport>(text)),
        9 => drop(round_trip::<SafeReport>(text)),
        10 => drop(round_trip::<Profile>(text)),
        11 => drop(round_trip::<Turn>(text)),
        12 => drop(round_trip::<Geodesic>(text)),
        _ => {
            drop(round_trip::<Scenario>(text));
            let _ = round_trip::<Pose>(text);
        }
    }
});
