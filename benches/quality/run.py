#!/usr/bin/env python3
"""Issue 13's quality benchmark (and issue 14's columns): c2path against OMPL's
PathSimplifier and the geodesic lower bound, on one seeded query set, in one run.

Set-up (Python 3.11), then one command from the repository root:

    pip install ompl==2.0.1 numpy==2.4.6 scipy==1.17.1 pillow==13.0.0
    cargo build --release -p c2path-cli
    python3 benches/quality/run.py            # the full set; --quick for 1 query a map

It prints the tables and writes docs/quality.md (with --quick: only prints). Per-query
results go to target/quality/results.json.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from dataclasses import replace
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, str(HERE))

# distribution: version prefix required
REQUIRED = {"ompl": "2.", "numpy": "", "scipy": "", "pillow": ""}


def check_setup() -> None:
    from importlib import metadata

    missing = []
    for dist, prefix in REQUIRED.items():
        try:
            version = metadata.version(dist)
        except metadata.PackageNotFoundError:
            missing.append(dist)
            continue
        if not version.startswith(prefix):
            missing.append(f"{dist} {prefix}x (found {version})")
    if missing:
        sys.exit(f"missing {', '.join(missing)}: run the pip line at the top of {__file__}")


check_setup()

import numpy as np  # noqa: E402

import metrics  # noqa: E402
import peers  # noqa: E402
import report  # noqa: E402
from maps import ROOT, draw_queries, load_maps  # noqa: E402

SEED = 2025
QUERIES_PER_MAP = 10
C2PATH_METHODS = ("raw", "reproduce", "safe")
METHODS = tuple(f"c2path {m}" for m in C2PATH_METHODS) + peers.OMPL_VARIANTS


def run_query(q, ompl, max_curvature: bool, log) -> dict:
    """Every method on one query: their metrics (None where no plan) and the failures."""
    geo = q.geodesic["length"]
    obstacles, r = q.map.obstacles, q.radius
    out = {"key": q.key, "map": q.map.name, "radius": r, "start": q.start, "goal": q.goal,
           "geodesic": geo, "methods": {}, "errors": []}
    waypoints = None
    for method in C2PATH_METHODS:
        code, doc, err = peers.plan(q, method)
        name = f"c2path {method}"
        if code != 0:
            out["methods"][name] = None
            if code != 3:
                out["errors"].append(f"{name}: exit {code}: {err}")
            continue
        m = metrics.c2path_metrics(doc, r, obstacles)
        out["methods"][name] = m
        if method == "raw":
            waypoints = doc["waypoints"]
            out["astar_input"] = metrics.polyline_metrics(np.asarray(waypoints), r, obstacles)
            out["astar_input"]["radius"] = r
    for variant in peers.OMPL_VARIANTS:
        if waypoints is None:
            out["methods"][variant] = None
            continue
        pts, ms, checks = ompl.simplify(q, waypoints, variant)
        m = metrics.polyline_metrics(pts, r, obstacles)
        m.update(time_ms=ms, checks=checks)
        out["methods"][variant] = m
    for m in out["methods"].values():
        if m is not None:
            m["radius"] = r
            m["ratio"] = m["length"] / geo
    safe = out["methods"].get("c2path safe")
    if safe and safe["ratio"] > metrics.RATIO_MAX:
        # Is the detour the margin's? The geodesic of the disk grown by the default margin says.
        code, doc, _ = peers.geodesic(replace(q, radius=r * (1 + metrics.DEFAULT_MARGIN)))
        out["geodesic_with_margin"] = doc["length"] if code == 0 else None
    if max_curvature:
        out["max_curvature"] = {}
        for k in (1, 2):
            code, doc, err = peers.plan(q, "safe", ("--max-curvature", repr(k / r)))
            ok = code == 0
            out["max_curvature"][k] = {
                "exit": code,
                "within": ok and doc["max_abs_curvature"] <= k / r * (1 + 1e-9),
                "certified": ok and doc["clearance"]["certified"],
            }
            if code not in (0, 3):
                out["errors"].append(f"safe --max-curvature {k}/r: exit {code}: {err}")
    log(q, out)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="1 query per map; print only")
    ap.add_argument("--queries", type=int, default=QUERIES_PER_MAP, help="queries per map")
    ap.add_argument("--seed", type=int, default=SEED)
    ap.add_argument("--scratch", type=Path, default=ROOT / "target/quality")
    ap.add_argument("--doc", type=Path, default=ROOT / "docs/quality.md")
    args = ap.parse_args()
    per_map = 1 if args.quick else args.queries
    if not peers.C2PATH.exists():
        sys.exit(f"{peers.C2PATH} is missing: cargo build --release -p c2path-cli")
    t0 = time.perf_counter()
    maps = load_maps(args.scratch, args.seed)
    ompl = peers.Ompl(args.seed)
    max_curvature = peers.has_flag("--max-curvature")
    results, rejected = [], {}

    def reachable(q) -> bool:
        code, doc, _ = peers.geodesic(q)
        q.geodesic = doc
        return code == 0

    def log(q, out):
        safe = out["methods"].get("c2path safe")
        print(f"  {q.key:18} r={q.radius:.3f} geodesic {out['geodesic']:7.2f} m  safe "
              + (f"{safe['ratio']:.3f}" if safe else "none"), flush=True)

    for i, m in enumerate(maps):
        queries, rejected[m.name] = draw_queries(m, per_map, args.seed * 100 + i, reachable)
        print(f"{m.name}: {len(queries)} queries ({rejected[m.name]} pairs rejected: no "
              "collision-free path)", flush=True)
        results += [run_query(q, ompl, max_curvature, log) for q in queries]
    seconds = time.perf_counter() - t0
    run = report.Run(maps, results, rejected, METHODS, args, per_map, seconds, max_curvature)
    print(report.tables(run))
    args.scratch.mkdir(parents=True, exist_ok=True)
    (args.scratch / "results.json").write_text(json.dumps(results, indent=1))
    if not args.quick:
        args.doc.write_text(report.document(run))
        print(f"wrote {args.doc.relative_to(ROOT)} ({seconds:.0f} s)")
    sys.stdout.flush()
    # OMPL's nanobind module reports its static types as "leaked" at interpreter exit.
    os._exit(0)


if __name__ == "__main__":
    main()
