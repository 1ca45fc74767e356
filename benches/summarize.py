#!/usr/bin/env python3
"""Turns criterion's results (target/criterion/*/new/estimates.json) into the tables of
docs/performance.md, and writes the numbers they quote to docs/bench-results.json.

Usage: python3 benches/summarize.py [TARGET_DIR] > /tmp/tables.md

Every time is criterion's median (point estimate of the median of the samples). Ratios are
taken between benchmarks of the same group, which ran in the same process minutes apart.
Standard library only.
"""

import json
import os
import sys
from collections import defaultdict

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TARGET = sys.argv[1] if len(sys.argv) > 1 else os.environ.get(
    "CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
CRITERION = os.path.join(TARGET, "criterion")


def load():
    """{group: {function: {"ns": median ns per iteration, "elements": n or None}}}"""
    out = defaultdict(dict)
    for dirpath, _, files in os.walk(CRITERION):
        if not dirpath.endswith(os.sep + "new") or "benchmark.json" not in files:
            continue
        with open(os.path.join(dirpath, "benchmark.json")) as f:
            bench = json.load(f)
        with open(os.path.join(dirpath, "estimates.json")) as f:
            est = json.load(f)
        med = est["median"]
        thr = bench.get("throughput") or {}
        fn = bench["function_id"] or ""
        if bench.get("value_str"):
            fn = f"{fn}/{bench['value_str']}" if fn else bench["value_str"]
        out[bench["group_id"]][fn] = {
            "ns": med["point_estimate"],
            "ns_low": med["confidence_interval"]["lower_bound"],
            "ns_high": med["confidence_interval"]["upper_bound"],
            "elements": thr.get("Elements"),
        }
    return out


def counts(name):
    path = os.path.join(CRITERION, "c2path-counts", f"{name}.json")
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        return json.load(f)


def fmt(x, digits=3):
    if x >= 100:
        return f"{x:.0f}"
    return f"{x:.{digits}g}"


def astar_table(res):
    cnt = counts("astar")
    maps = ["arena", "lak304d", "64room_000", "maze512-4-0"]
    solvers = ["c2path-astar", "c2path-jps", "pathfinding-astar", "grid_pathfinding-jps"]
    lines = [
        "| map / mode | queries | µs/query: c2path A\\* | c2path JPS | pathfinding A\\* | "
        "grid_pathfinding JPS | **A\\* speed-up** | **JPS speed-up** | "
        "expanded/s: A\\* | JPS (jump points) | pathfinding |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for m in maps:
        for mode in ["point", "window"]:
            g = res.get(f"astar/{m}/{mode}")
            if not g or any(s not in g for s in solvers):
                continue
            n = g["c2path-astar"]["elements"]
            us = {s: g[s]["ns"] / n / 1e3 for s in solvers}
            peer = us["pathfinding-astar"]
            exp = cnt.get(f"{m}/{mode}", {}).get("expanded", {})

            def rate(s, key):
                if key not in exp:
                    return "–"
                return f"{exp[key] / (g[s]['ns'] / 1e9) / 1e6:.1f} M"

            lines.append(
                f"| {m} / {mode} | {n} | {fmt(us['c2path-astar'])} | {fmt(us['c2path-jps'])} | "
                f"{fmt(peer)} | {fmt(us['grid_pathfinding-jps'])} | "
                f"**{peer / us['c2path-astar']:.1f}×** | **{peer / us['c2path-jps']:.1f}×** | "
                f"{rate('c2path-astar', 'c2path-astar')} | {rate('c2path-jps', 'c2path-jps')} | "
                f"{rate('pathfinding-astar', 'pathfinding-astar')} |")
    return "\n".join(lines)


def per_element_table(res, groups, unit="ns", label="n"):
    """Rows = parameter, columns = (group, function) series, value = time per element."""
    cols = []
    rows = set()
    for gname, fname in groups:
        g = res.get(gname, {})
        series = {}
        for fn, v in g.items():
            if fname is None:
                key = fn
            else:
                if not fn.startswith(fname + "/"):
                    continue
                key = fn[len(fname) + 1:]
            series[key] = v
            rows.add(key)
        cols.append((f"{gname}" + (f" {fname}" if fname else ""), series))
    scale = {"ns": 1, "µs": 1e3, "ms": 1e6}[unit]

    def num(k):
        try:
            return float(k)
        except ValueError:
            return float("inf")

    lines = ["| " + label + " | " + " | ".join(c for c, _ in cols) + " |",
             "|---:|" + "---:|" * len(cols)]
    for r in sorted(rows, key=num):
        cells = []
        for _, s in cols:
            v = s.get(r)
            if v is None:
                cells.append("–")
            else:
                per = v["ns"] / (v["elements"] or 1) / scale
                cells.append(fmt(per))
        lines.append(f"| {r} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def plan_table(res):
    g = res.get("plan/maze", {})
    lines = ["| benchmark | median | 95 % CI of the median |", "|---|---:|---:|"]
    for fn in sorted(g):
        v = g[fn]
        lines.append(f"| {fn} | {v['ns'] / 1e6:.3f} ms | "
                     f"{v['ns_low'] / 1e6:.3f} – {v['ns_high'] / 1e6:.3f} ms |")
    return "\n".join(lines)


def simple_table(res, group, unit="µs"):
    g = res.get(group, {})
    scale = {"ns": 1, "µs": 1e3, "ms": 1e6}[unit]
    lines = [f"| {group} | median per iteration | per element |", "|---|---:|---:|"]
    for fn in sorted(g):
        v = g[fn]
        per = v["ns"] / (v["elements"] or 1) / scale
        lines.append(f"| {fn} | {v['ns'] / scale:.4g} {unit} | {per:.4g} {unit} |")
    return "\n".join(lines)


def main():
    res = load()
    print("## A*\n")
    print(astar_table(res))
    print("\n## fit (ns per anchor)\n")
    print(per_element_table(res, [("fit/tridiagonal", None), ("fit/refit", None),
                                  ("fit/output-floor", None), ("fit/dense-lu", None)]))
    print("\n## arc length (ns per segment; locate: ns per query)\n")
    print(per_element_table(res, [("arclength/total", "c2path-table"),
                                  ("arclength/total", "c2path-segment_length"),
                                  ("arclength/total", "kurbo-arclen"),
                                  ("arclength/locate", None),
                                  ("arclength/walk", None)]))
    print("\n## resample (ns per output point)\n")
    print(per_element_table(res, [("resample", "equidistant"), ("resample", "reproduce"),
                                  ("resample", "sample-1cm")], label="waypoints"))
    print("\n## clearance\n")
    print(simple_table(res, "clearance/build", "ms"))
    print()
    print(simple_table(res, "clearance/check", "µs"))
    print()
    print(simple_table(res, "clearance/segment", "µs"))
    print("\n## plan (bundled maze)\n")
    print(plan_table(res))
    keep = {g: {f: {"median_ns": v["ns"], "ci95_ns": [v["ns_low"], v["ns_high"]],
                    "elements": v["elements"]} for f, v in sorted(fns.items())}
            for g, fns in sorted(res.items())}
    keep["astar-expanded"] = counts("astar")
    with open(os.path.join(ROOT, "docs", "bench-results.json"), "w") as f:
        json.dump(keep, f, indent=1, ensure_ascii=False)
        f.write("\n")


if __name__ == "__main__":
    main()
