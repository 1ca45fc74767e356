"""The benchmark's tables (printed) and docs/quality.md (written), from one run's results."""

from __future__ import annotations

import datetime
import math
import os
import platform
import subprocess
from dataclasses import dataclass
from importlib import metadata

import metrics
import peers
from maps import POSE_CLEARANCE, ROBOT_RADII, ROOT

# c2path's documented accuracy of `clearance.min_distance` (DEFAULT_DISTANCE_ACCURACY), m
C2PATH_ACCURACY = 1e-3


@dataclass
class Run:
    maps: list
    results: list[dict]
    rejected: dict
    methods: tuple
    args: object
    per_map: int
    seconds: float
    max_curvature: bool

    def rows(self, method: str, map_name: str | None = None) -> list[dict]:
        return [r["methods"][method] for r in self.results
                if r["methods"].get(method) and map_name in (None, r["map"])]

    def summary(self, method: str, map_name: str | None = None) -> dict:
        n = sum(map_name in (None, r["map"]) for r in self.results)
        return metrics.summarise(self.rows(method, map_name), n)


# -- formatting -------------------------------------------------------------------------------

def f(x, digits=3) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "—"
    if isinstance(x, float) and math.isinf(x):
        return "∞"
    return f"{x:.{digits}f}"


def mm(x, digits=1) -> str:
    return f(x * 1e3 if x is not None else None, digits)


def table(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines)


def count(n, of) -> str:
    return f"{n}/{of}"


# -- the tables -------------------------------------------------------------------------------

def quality_table(run: Run) -> str:
    rows = []
    for method in run.methods:
        s = run.summary(method)
        rows.append([
            method, count(s["found"], s["queries"]), count(s["collision_free"], s["found"]),
            count(s["certified"], s["found"]) if s["certified"] is not None else "—",
            f(s["ratio_median"]), f(s["ratio_max"]), f(s["aol_median"]), f(s["aol_max"]),
            f"{s['cusps']} ({s['cusp_plans']})", mm(s["gap_median"]), mm(s["gap_min"], 3),
            f(s["time_median"], 1), f(s["time_max"], 1),
        ])
    return table(["method", "found", "collision-free (exact)", "certified",
                  "length/geodesic median", "max", "AOL median (rad/m)", "max",
                  "cusps (plans)", "clearance − r median (mm)", "min (mm)",
                  "time median (ms)", "max"], rows)


def curvature_table(run: Run) -> str:
    rows = []
    for method in run.methods:
        s = run.summary(method)
        turns = (f"{s['turn_plans']} / {s['turns']} / {f(math.degrees(s['turn_angle']), 0)}°"
                 if "turns" in s else "—")
        rows.append([method, f(s["kappa_median"], 2), f(s["kappa_max"], 2),
                     f(s["kr_median"], 2), f(s["kr_max"], 2),
                     count(s["kr_over_4"], s["found"]), turns,
                     f"{s['cusps']} ({s['cusp_plans']})"])
    return table(["method", "max \\|κ\\| median (1/m)", "max (1/m)", "max \\|κ\\|·r median",
                  "max \\|κ\\|·r max", "plans above 4/r", "turns in place: plans / turns / total",
                  "cusps (plans)"], rows)


def max_curvature_table(run: Run) -> str:
    if not run.max_curvature:
        return ("`c2path plan --help` has no `--max-curvature` in this build: the columns "
                "*share of queries solved with K = 1/r and K = 2/r* are not measured.")
    rows = []
    n = len(run.results)
    for k in (1, 2):
        got = [r["max_curvature"][k] for r in run.results]
        rows.append([f"K = {k}/r", count(sum(g["exit"] == 0 for g in got), n),
                     count(sum(g["exit"] == 3 for g in got), n),
                     count(sum(g["within"] for g in got), n),
                     count(sum(g["certified"] for g in got), n)])
    return table(["c2path safe --max-curvature", "succeeded", "exit 3 (impossible)",
                  "max \\|κ\\| ≤ K", "certified"], rows)


def per_map_table(run: Run) -> str:
    rows = []
    for m in run.maps:
        cells = [m.name, str(sum(r["map"] == m.name for r in run.results))]
        for method in ("c2path safe", "ompl rope+bspline"):
            s = run.summary(method, m.name)
            cells += [str(s["found"]), f(s["ratio_median"]), f(s["ratio_max"]),
                      count(s["collision_free"], s["found"])]
        rows.append(cells)
    return table(["map", "queries", "safe: found", "length/geodesic median", "max",
                  "collision-free", "OMPL rope: found", "length/geodesic median", "max",
                  "collision-free"], rows)


def targets(run: Run) -> str:
    s = run.summary("c2path safe")
    n = s["queries"]
    checks = [
        ("collision-free and certified on every query",
         (f"found {s['found']}/{n}, certified {s['certified']}/{n}, collision-free (exact) "
          f"{s['collision_free']}/{n}"),
         s["certified"] == n and s["collision_free"] == n),
        ("length/geodesic median ≤ 1.05", f(s["ratio_median"]), s["ratio_median"] <= 1.05),
        (f"length/geodesic max ≤ {metrics.RATIO_MAX}", f(s["ratio_max"]),
         s["ratio_max"] <= metrics.RATIO_MAX),
        ("AOL median ≤ 0.8 rad/m", f(s["aol_median"]), s["aol_median"] <= 0.8),
        ("no plan with max \\|κ\\| above 4/r",
         f"{s['kr_over_4']} above (max {f(s['kr_max'], 2)}/r)", s["kr_over_4"] == 0),
        ("max \\|κ\\| median ≤ 2/r", f"{f(s['kr_median'], 2)}/r", s["kr_median"] <= 2.0),
        ("no cusps", f"{s['cusps']}", s["cusps"] == 0),
    ]
    return table(["target (issue 13 / 14, safe with default options)", "measured", "met"],
                 [[t, v, "yes" if ok else "**no**"] for t, v, ok in checks])


def tables(run: Run) -> str:
    return "\n\n".join([
        f"{len(run.results)} queries on {len(run.maps)} maps, {run.seconds:.0f} s",
        quality_table(run), curvature_table(run), max_curvature_table(run),
        per_map_table(run), targets(run), "\n".join(f"- {n}" for n in findings(run))])


# -- findings: everything that is not as it should be ------------------------------------------

def findings(run: Run) -> list[str]:
    notes = []
    for r in run.results:
        for e in r["errors"]:
            notes.append(f"{r['key']}: {e}")
        for name in ("c2path raw", "c2path reproduce", "c2path safe"):
            m = r["methods"].get(name)
            if m and m["certified"] and m["sample_distance"] < r["radius"] - metrics.TOLERANCE:
                notes.append(f"{r['key']}: {name} is certified but a sample is "
                             f"{mm(r['radius'] - m['sample_distance'])} mm inside an obstacle "
                             "by the exact check")
            if m and m["sample_distance"] < m["reported_min_distance"] - C2PATH_ACCURACY:
                notes.append(f"{r['key']}: {name}'s reported min distance is "
                             f"{mm(m['reported_min_distance'] - m['sample_distance'])} mm "
                             "above the exact distance of one of its samples (more than its "
                             "documented 1 mm accuracy)")
        safe = r["methods"].get("c2path safe")
        if safe is None:
            notes.append(f"{r['key']}: c2path safe found no plan (geodesic "
                         f"{r['geodesic']:.2f} m)")
        elif not safe["certified"]:
            notes.append(f"{r['key']}: c2path safe is not certified (min distance − r = "
                         f"{mm(safe['min_distance'] - r['radius'])} mm, reported "
                         f"collision-free: {safe['reported_collision_free']})")
        if safe and safe["ratio"] > metrics.RATIO_MAX:
            notes.append(f"{r['key']}: c2path safe length/geodesic {safe['ratio']:.3f}: "
                         + detour(r, safe))
        if safe and safe["max_kappa"] * r["radius"] > 4.0:
            notes.append(f"{r['key']}: c2path safe max |κ| = "
                         f"{safe['max_kappa'] * r['radius']:.2f}/r, in a tight spot: "
                         f"clearance − r = {mm(safe['min_distance'] - r['radius'])} mm, margin "
                         f"δ = {mm(safe['margin'] or 0.0)} mm")
    no_input = [r for r in run.results if r["methods"].get("c2path raw") is None]
    if no_input:
        by_safe = sum(r["methods"].get("c2path safe") is not None for r in no_input)
        notes.append(f"c2path raw (the paper's lattice A*, cells of side r) found no path on "
                     f"{len(no_input)} queries ({', '.join(r['key'] for r in no_input)}), so "
                     f"OMPL had no input there; safe (its own front end) found one on {by_safe}")
    above = [m["reported_min_distance"] - m["sample_distance"] for r in run.results
             for name, m in r["methods"].items() if m and name.startswith("c2path")]
    notes.append("c2path's reported `clearance.min_distance` against the exact distance of its "
                 f"samples: above it in {sum(a > 0 for a in above)}/{len(above)} plans, by at "
                 f"most {mm(max(above, default=0.0))} mm (documented: an upper bound of the "
                 "true minimum, within 1 mm of it)")
    inputs = [r["astar_input"] for r in run.results if "astar_input" in r]
    bad = [a for a in inputs if not a["collision_free"]]
    notes.append(f"A* input (raw's waypoints as a polyline): {len(inputs) - len(bad)}/"
                 f"{len(inputs)} collision-free by the exact check"
                 + (f"; worst {mm(min(a['min_distance'] - a['radius'] for a in bad))} mm"
                    if bad else ""))
    for method in peers.OMPL_VARIANTS:
        rows = run.rows(method)
        hits = [m for m in rows if not m["collision_free"]]
        if hits:
            worst = max(m["radius"] - m["min_distance"] for m in hits)
            notes.append(f"{method}: {len(hits)}/{len(rows)} plans not collision-free by the "
                         f"exact check, deepest {worst * 1e6:.0f} µm inside (the discrete "
                         f"motion check every {peers.CHECK_STEP * 1e3:g} mm passes them)")
    return notes


def detour(r: dict, safe: dict) -> str:
    """Why a safe plan is much longer than the geodesic: the margin, or the route."""
    delta = f"δ = r/{1 / metrics.DEFAULT_MARGIN:g}, the default margin"
    used = safe["margin"] or 0.0
    fell_back = (f"; safe's final margin was {mm(used)} mm (it fell back from δ = "
                 f"{mm(metrics.DEFAULT_MARGIN * r['radius'])} mm)"
                 if used < metrics.DEFAULT_MARGIN * r["radius"] - 1e-12 else "")
    with_margin = r.get("geodesic_with_margin")
    if fell_back and with_margin is not None:
        fell_back += ", though the disk of r + δ has a path"
    if with_margin is None:
        return (f"no path exists for a disk of r + δ ({delta}): the geodesic squeezes through "
                f"a gap that the margin closes{fell_back}")
    ratio = safe["length"] / with_margin
    if ratio <= metrics.RATIO_MAX:
        return (f"the geodesic of r + δ ({delta}) is {with_margin:.2f} m and safe's length "
                f"{ratio:.3f} × it: the geodesic uses a gap narrower than 2(r + δ), which "
                f"safe avoids{fell_back}")
    return (f"safe's length is {ratio:.3f} × the geodesic of r + δ ({delta}): its front end "
            f"chose another way round the obstacles than the shortest one with margin"
            f"{fell_back}")


# -- the document -----------------------------------------------------------------------------

def shell(*cmd: str) -> str:
    try:
        return subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT).stdout.strip()
    except OSError:
        return "?"


def machine() -> str:
    cpu = "?"
    try:
        with open("/proc/cpuinfo") as info:
            cpu = next((line.split(":", 1)[1].strip() for line in info
                        if line.startswith("model name")), cpu)
    except OSError:
        pass
    return (f"{platform.system()} {platform.release()} {platform.machine()}, {cpu}, "
            f"{os.cpu_count()} cores (shared), Python {platform.python_version()}")


def maps_table(run: Run) -> str:
    rows = []
    for m in run.maps:
        w, h = m.size_m
        rows.append([m.name, m.kind, f"{m.blocked.shape[1]}×{m.blocked.shape[0]}",
                     f"{m.resolution:g} m" + (f" ({m.note})" if m.note else ""),
                     f"{w:.1f} × {h:.1f} m",
                     str(sum(r["map"] == m.name for r in run.results)),
                     str(run.rejected[m.name])])
    return table(["map", "what", "cells", "cell size", "size", "queries",
                  "pairs rejected"], rows)


def versions() -> str:
    parts = [f"{d} {metadata.version(d)}" for d in ("ompl", "numpy", "scipy", "pillow")]
    return ", ".join(parts)


def document(run: Run) -> str:
    today = datetime.date.today().isoformat()
    commit = shell("git", "rev-parse", "--short", "HEAD")
    changed = shell("git", "status", "--porcelain", "--", ".", ":!docs/quality.md")
    dirty = " (with uncommitted changes)" if changed else ""
    n = len(run.results)
    lo, hi = ROBOT_RADII
    return f"""# Path quality against peers (issues 13 and 14)

Measured by `python3 benches/quality/run.py` on {today}, commit `{commit}`{dirty}:
{n} queries on {len(run.maps)} maps in {run.seconds:.0f} s on {machine()};
{shell(str(peers.C2PATH), "--version")}, {versions()}. The numbers below are as measured;
the query set was fixed (seed and rule) before the first run.

## How to reproduce

    pip install ompl==2.0.1 numpy==2.4.6 scipy==1.17.1 pillow==13.0.0
    cargo build --release -p c2path-cli
    python3 benches/quality/run.py          # rewrites this file; --quick: 1 query a map

Per-query results (every metric of every method) go to `target/quality/results.json`; the
scaled and generated maps are written to `target/quality/` (not committed).

## The query set

Seed {run.args.seed}, {run.per_map} queries a map. For each query: the robot radius r is
drawn uniformly in [{lo}, {hi}] m (1 mm steps); start and goal positions uniformly in the
map's rectangle where the disk's centre is at least {POSE_CLEARANCE} r from every blocked
cell (exact distance), headings uniformly in [−180°, 180°). A pair is kept if the geodesic
exists (a collision-free path of the disk exists; `c2path geodesic` exits 0), otherwise
drawn again ("pairs rejected"). Nothing else is filtered: the same queries go to every
method. Unknown cells count as blocked, and so does everything outside the map.

{maps_table(run)}

- MovingAI and Bench-MR street maps are 1 m per cell in their files; they are written as
  0/255 PGMs at the cell size shown and given to the CLI with `--resolution` (the CLI has no
  scale flag for `.map` files). `64room_000` is at 0.5 m, as in `tests/safe.rs`: its doors
  are one cell wide, and at 0.2 m per cell no robot of r ≥ 0.15 m passes them. The two
  512 × 512 maps are cropped to their top-left 128 × 128 cells: whole, they are 100–256 m
  wide at these scales, with paths of several hundred metres and thousands of A*
  waypoints, on which OMPL's rope shortcut alone takes minutes a query. The crop cuts some
  corridors of the maze (hence its rejected pairs) and leaves a corridor 2 cells (0.4 m)
  wide along its right edge.
- `turtlebot3_world` and `freiburg079` are given as their ROS YAMLs (their own resolution,
  origin and thresholds; Freiburg's free_thresh 0.09 makes the grey outside unknown).
- `rooms` and `clutter` are generated by `benches/quality/maps.py` from the seed.

## The methods and what each ignores

- **c2path raw, reproduce, safe**: `c2path plan MAP --start X,Y,DEG --goal X,Y,DEG
  --robot-radius R --method M --json -` with default options. raw and reproduce are the
  paper's (Luan & Thinh 2021) and promise no clearance; safe keeps a margin (its JSON's
  `safe.margin`) and meets the headings with turns in place where needed (`turns`, counted
  separately: they add no length and are left out of AOL and cusps). Time: the JSON's
  `time_ms`, which includes preparing the map's obstacles.
- **OMPL** {metadata.version("ompl")} (PyPI `ompl`), `PathSimplifier` on the same A* input:
  the waypoints of c2path raw's plan of the same query (the lattice path, start and goal
  included), in a 2-D `RealVectorStateSpace` bounded by the map. **OMPL ignores the
  headings** (its path starts and ends at the positions, in whatever direction) and **keeps
  no margin** (a state is valid iff the disk of radius r around it is clear: touching is
  allowed). State validity is exact (disk against every blocked cell and the map's edge,
  from the grid); motions are checked as OMPL does, by its `DiscreteMotionValidator` at
  `setStateValidityCheckingResolution` = {peers.CHECK_STEP * 1e3:g} mm / the map's diagonal,
  i.e. one state every {peers.CHECK_STEP * 1e3:g} mm, so a motion can cut an obstacle's corner
  between two checked states. Three variants, default parameters: `partialShortcutPath` then
  `smoothBSpline`; `ropeShortcutPath` then `smoothBSpline`; `simplifyMax` (reduce vertices,
  collapse, partial shortcuts, B-spline, repair). OMPL's RNG is seeded once (`RNG.setSeed`).
  Time: the simplifier call measured in-process, with the validity checker in Python (a C++
  checker would be faster); set-up excluded.
- **The geodesic** `c2path geodesic MAP --start X,Y --goal X,Y --robot-radius R --json -`:
  the length of the shortest collision-free path of the disk (exact to about 1e-8 m), which
  ignores headings and curvature: a lower bound of every method's length.

## Metrics (after Bench-MR, Heiden et al. 2020)

- **found**: plans returned (c2path: exit 0; exit 3 is no path; OMPL: an input existed).
- **collision-free (exact)**: polylines: the exact distance of every segment to every blocked
  cell square ≥ r − 1e-9 m. c2path: its certified report *and* every sample (every 1 cm) at
  an exact distance ≥ r − 1e-9 m. **certified**: c2path's own certificate.
- **length/geodesic**: length over the geodesic's length.
- **max |κ|**: c2path: the JSON's exact `max_abs_curvature`. Polylines (OMPL): the discrete
  (Menger) curvature of consecutive vertex triples, 1/circumradius = 2 sin(turn)/chord; a
  polyline's true curvature is infinite at every corner, and this proxy depends on how
  finely it is subdivided. Also in units of 1/r (max |κ|·r).
- **AOL** (angle over length): Σ |Δheading| / length along the driven path (c2path: between
  its samples, turns in place excluded; polylines: the turn at every vertex).
- **cusps**: places where the heading spans more than 60° within 1 cm of path (a polyline
  corner sharper than 60° is one). Turns in place are not cusps here; they are reported as
  **turns** (plans with turns / turns / total angle turned).
- **clearance − r**: the minimum distance of the path to the obstacles, minus r (negative:
  the disk overlaps an obstacle). Polylines: exact. c2path: the smaller of its JSON's
  `clearance.min_distance` (a distance attained on the curve, within 1 mm of the true
  minimum) and the exact distance of its nearest sample.
- **time**: ms per plan.

## Results

{quality_table(run)}

{curvature_table(run)}

{max_curvature_table(run)}

### Issue 13 and 14 targets

{targets(run)}

### Per map: length / geodesic of c2path safe and OMPL rope + B-spline

{per_map_table(run)}

### Findings

{chr(10).join(f"- {x}" for x in findings(run))}
"""
