//! `c2path paper` recomputes the paper's experiments; the orderings that hold on the bundled
//! maze (docs/paper/README.md reads them) are asserted here, so a change that breaks one
//! shows up as a failing test rather than a stale document.

use serde_json::Value;

mod common;
use common::{c2path, scratch_dir};

#[test]
fn paper_table_orderings() {
    let dir = scratch_dir().join("paper");
    let out = c2path(&["paper", "--out", dir.to_str().unwrap(), "--json", "-"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["robot_radius"], 0.2);
    assert_eq!(doc["spacing"], 0.8);
    let settings = doc["settings"].as_array().unwrap();
    assert_eq!(settings.len(), 2);
    for s in settings {
        let name = s["name"].as_str().unwrap();
        let row = |m: &str| {
            s["rows"]
                .as_array()
                .unwrap()
                .iter()
                .find(|r| r["method"] == m)
                .unwrap_or_else(|| panic!("{name}: no {m} row"))
                .clone()
        };
        let f = |m: &str, k: &str| row(m)[k].as_f64().unwrap();
        let (raw, reg, rep, safe) = ("raw", "regression", "reproduce", "safe");
        // The paper: reproduce has the lowest peak curvature and bending energy of the three,
        // and the shortest travel time; regression keeps spikes above reproduce's.
        for k in ["max_abs_curvature", "bending_energy", "travel_time"] {
            assert!(f(rep, k) < f(reg, k), "{name} {k}: reproduce vs regression");
            assert!(f(rep, k) < f(raw, k), "{name} {k}: reproduce vs raw");
        }
        // Raw waypoints: by far the worst spikes and the most curvature variation.
        for m in [reg, rep, safe] {
            assert!(
                f(raw, "max_abs_curvature") > 2.0 * f(m, "max_abs_curvature"),
                "{name} {m}"
            );
            assert!(f(raw, "curvature_variation") > 4.0 * f(m, "curvature_variation"));
        }
        // The fragile comparison (docs/paper/README.md): regression's few anchors make less
        // total curvature variation than reproduce's many in setting 1, more in setting 2.
        let (smoother, rougher) = if name.contains("setting 1") {
            (reg, rep)
        } else {
            (rep, reg)
        };
        assert!(
            f(smoother, "curvature_variation") < f(rougher, "curvature_variation"),
            "{name}: {smoother} vs {rougher}"
        );
        // Clearance: only the safe method keeps the robot disk off the walls, certified.
        for m in [raw, reg, rep] {
            assert_eq!(row(m)["collision_free"], false, "{name} {m}");
            assert!(f(m, "min_clearance") < 0.2);
        }
        assert_eq!(row(safe)["certified"], true, "{name}");
        assert!(f(safe, "min_clearance") >= 0.2);
        assert!(f(safe, "max_abs_curvature") < f(reg, "max_abs_curvature"));
    }
    // The files: two pictures that decode, and the table.
    for n in [1, 2] {
        let img = image::open(dir.join(format!("setting{n}.png"))).unwrap();
        assert_eq!(img.width(), 1400);
        assert!(img.height() > 1000);
    }
    let md = std::fs::read_to_string(dir.join("results.md")).unwrap();
    assert!(md.contains("| method | length (m) |"), "{md}");
    assert!(md.contains("![setting 1](setting1.png)"));
    assert_eq!(md.matches("| reproduce |").count(), 2);
    std::fs::remove_dir_all(&dir).ok();
}
