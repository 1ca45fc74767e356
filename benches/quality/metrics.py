"""Bench-MR's path-quality metrics (Heiden et al. 2020), per plan and over the query set.

Polylines (OMPL's output) and c2path's curves are measured alike wherever the data allows:
- collision-free: exact (polylines: segment-to-square distances ≥ r − 1e-9; c2path: its own
  certified report, cross-checked with exact point distances of its samples);
- length, and its ratio to the geodesic (the shortest collision-free length, a lower bound);
- max |κ|: c2path's exact `max_abs_curvature`; polylines: the discrete (Menger) curvature
  of consecutive vertex triples, 1/circumradius = 2 sin(turn)/|chord| (a polyline's true
  curvature is infinite at every corner: this is the usual finite proxy);
- AOL (angle over length): Σ|Δheading| / length along the driven path (c2path: its samples,
  turns in place excluded and reported as turns);
- cusps: places where the heading changes by more than 60° within 1 cm of path.
"""

from __future__ import annotations

import math
import statistics

import numpy as np

CUSP_ANGLE = math.radians(60.0)
CUSP_WINDOW = 0.01  # m
TOLERANCE = 1e-9  # m, of the exact collision check
RATIO_MAX = 1.12  # issue 13's target for safe's largest length/geodesic
DEFAULT_MARGIN = 0.25  # × r: the safe method's default safety margin δ (PlanOptions)


def wrap(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2.0 * np.pi) - np.pi


def count_cusps(s: np.ndarray, theta: np.ndarray) -> int:
    """Places where the (unwrapped) heading θ(s) spans more than 60° within 1 cm of arc:
    windows [s_i, s_i + 1 cm] whose range of θ exceeds the angle, overlapping ones merged."""
    cusps, covered_to = 0, -math.inf
    j = 0
    for i in range(len(s)):
        j = max(j, i)
        while j + 1 < len(s) and s[j + 1] <= s[i] + CUSP_WINDOW:
            j += 1
        window = theta[i:j + 1]
        if window.max() - window.min() > CUSP_ANGLE:
            if s[i] > covered_to:
                cusps += 1
            covered_to = s[j]
    return cusps


def polyline_metrics(pts: np.ndarray, r: float, obstacles) -> dict:
    """The metrics of a polyline driven vertex to vertex (headings ignored at the ends)."""
    d = np.diff(pts, axis=0)
    seg = np.hypot(d[:, 0], d[:, 1])
    keep = seg > 1e-12
    clear = obstacles.polyline_distances(pts)
    dist = float(clear.min()) if len(clear) else float(obstacles.point_distances(pts)[0])
    d, seg = d[keep], seg[keep]
    heading = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    turn = np.diff(heading)
    # the vertices between kept segments: Menger curvature 2 sin(turn) / chord (a straight
    # reversal has no circle: infinite)
    chord = np.hypot(*(d[:-1] + d[1:]).T)
    kappa = np.where(chord > 0, 2.0 * np.abs(np.sin(turn)) / np.maximum(chord, 1e-300), np.inf)
    length = float(seg.sum())
    s = np.concatenate([[0.0], np.cumsum(seg)])
    s_pairs = np.repeat(s, 2)[1:-1]
    theta_pairs = np.repeat(heading, 2)
    return {
        "length": length,
        "max_kappa": float(kappa.max()) if len(kappa) else 0.0,
        "aol": float(np.abs(turn).sum() / length) if length > 0 else 0.0,
        "cusps": count_cusps(s_pairs, theta_pairs) if len(heading) else 0,
        "min_distance": dist,
        "collision_free": dist >= r - TOLERANCE,
        "vertices": len(pts),
    }


def c2path_metrics(doc: dict, r: float, obstacles) -> dict:
    """The metrics of a c2path plan from its JSON, with the exact cross-check of its samples."""
    samples = np.asarray(doc["samples"], dtype=float)
    s, xy, heading = samples[:, 0], samples[:, 1:3], samples[:, 3]
    theta = np.unwrap(heading)
    sample_distance = float(obstacles.point_distances(xy).min())
    turns = doc.get("turns") or []
    clearance = doc["clearance"]
    return {
        "length": doc["length"],
        "max_kappa": doc["max_abs_curvature"],
        "aol": float(np.abs(np.diff(theta)).sum() / doc["length"]) if doc["length"] > 0 else 0.0,
        "cusps": count_cusps(s, theta),
        "min_distance": min(clearance["min_distance"], sample_distance),
        "reported_min_distance": clearance["min_distance"],
        "collision_free": bool(clearance["certified"]) and sample_distance >= r - TOLERANCE,
        "certified": bool(clearance["certified"]),
        "reported_collision_free": bool(clearance["collision_free"]),
        "sample_distance": sample_distance,
        "margin": (doc.get("safe") or {}).get("margin"),
        "turns": len(turns),
        "turn_angle": float(sum(abs(wrap(np.array(t["to"] - t["from"]))) for t in turns)),
        "travel_time": doc["profile"]["travel_time"],
        "time_ms": doc["time_ms"],
    }


# -- aggregation --------------------------------------------------------------------------------

def median(xs):
    return statistics.median(xs) if xs else math.nan


def summarise(rows: list[dict], n_queries: int) -> dict:
    """One method's figures over the query set. `rows` holds the found plans' metrics, each
    with `ratio` (length / geodesic) and `radius`."""
    found = len(rows)
    kr = [m["max_kappa"] * m["radius"] for m in rows]
    gap = [m["min_distance"] - m["radius"] for m in rows]
    summary = {
        "found": found,
        "queries": n_queries,
        "collision_free": sum(m["collision_free"] for m in rows),
        "certified": sum(m.get("certified", False) for m in rows) if rows and
        "certified" in rows[0] else None,
        "ratio_median": median([m["ratio"] for m in rows]),
        "ratio_max": max((m["ratio"] for m in rows), default=math.nan),
        "kappa_median": median([m["max_kappa"] for m in rows]),
        "kappa_max": max((m["max_kappa"] for m in rows), default=math.nan),
        "kr_median": median(kr),
        "kr_max": max(kr, default=math.nan),
        "kr_over_4": sum(k > 4.0 for k in kr),
        "aol_median": median([m["aol"] for m in rows]),
        "aol_max": max((m["aol"] for m in rows), default=math.nan),
        "cusps": sum(m["cusps"] for m in rows),
        "cusp_plans": sum(m["cusps"] > 0 for m in rows),
        "gap_median": median(gap),
        "gap_min": min(gap, default=math.nan),
        "time_median": median([m["time_ms"] for m in rows]),
        "time_max": max((m["time_ms"] for m in rows), default=math.nan),
    }
    if rows and "turns" in rows[0]:
        summary["turn_plans"] = sum(m["turns"] > 0 for m in rows)
        summary["turns"] = sum(m["turns"] for m in rows)
        summary["turn_angle"] = sum(m["turn_angle"] for m in rows)
    return summary
