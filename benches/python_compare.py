#!/usr/bin/env python3
"""c2path from Python against what Python roboticists use today: PythonRobotics' grid A*
(`PathPlanning/AStar/a_star.py`) followed by its `cubic_spline_planner` (a natural cubic
spline in x(s), y(s) through the A* waypoints, s the cumulative chord length).

The baseline is written here in plain Python/numpy after the published algorithms (the
repository is not a package):

* the obstacle map of `AStarPlanner.calc_obstacle_map`: a grid cell is an obstacle if an
  obstacle point lies within the robot radius of its centre (the obstacle points are the
  centres of the map's blocked cells; computed with numpy, once per map like the original's
  constructor, and not timed);
* `AStarPlanner.planning`: 8-connected motion model (costs 1 and √2), Euclidean heuristic
  (weight 1), nodes keyed by grid index, the path backtracked from the goal — with one change
  in the baseline's favour: the open set is a binary heap instead of `min()` over a dict,
  which is O(n) per expansion and would make the baseline slower still;
* `cubic_spline_planner.CubicSpline1D` / `CubicSpline2D`: the natural spline's coefficient
  system solved densely with `np.linalg.solve` as published, and `calc_spline_course`
  sampling position, yaw and curvature every 0.01 m (c2path's sample step), included in the
  time as c2path's sampling is.

Both paths are then measured by the same exact tools of the core (`Planner.check_curve`):
length and max |κ| of the curve itself (each spline piece is a cubic, so exactly a cubic
Bezier), and the certified clearance check of the robot disk against the grid's cells (parry,
no sampling). c2path's plan time is the wall time of `planner.plan(...)` from Python; the
core's own `time_ms` is measured around the core's call inside the binding, so their
difference is the Python call overhead.

Run from the repository root after `pip install ./crates/c2path-py`:

    python3 benches/python_compare.py            # prints the table
    python3 benches/python_compare.py --write    # and rewrites it in docs/python.md
"""

from __future__ import annotations

import argparse
import bisect
import heapq
import json
import math
import os
import pathlib
import platform
import statistics
import time

import numpy as np

import c2path

ROOT = pathlib.Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "python.md"
BEGIN, END = "<!-- python_compare:begin -->", "<!-- python_compare:end -->"
R = c2path.defaults()["robot_radius"]


# -- the PythonRobotics-style baseline --------------------------------------------------------

class AStarPlanner:
    """PythonRobotics' AStarPlanner on an occupancy grid (see the module docs)."""

    MOTION = [(1, 0, 1.0), (0, 1, 1.0), (-1, 0, 1.0), (0, -1, 1.0),
              (-1, -1, math.sqrt(2)), (-1, 1, math.sqrt(2)),
              (1, -1, math.sqrt(2)), (1, 1, math.sqrt(2))]

    def __init__(self, blocked: np.ndarray, resolution: float, origin, rr: float):
        """`blocked[iy, ix]`, row 0 at the bottom; `rr` the robot radius."""
        self.resolution = resolution
        self.min_x, self.min_y = origin
        self.y_width, self.x_width = blocked.shape
        self.obstacle_map = self.calc_obstacle_map(blocked, rr)

    def calc_obstacle_map(self, blocked: np.ndarray, rr: float) -> np.ndarray:
        # a_star.py: obstacle if hypot(obstacle point − cell centre) <= rr, for the obstacle
        # points at the blocked cells' centres; vectorised over the offsets within rr.
        k = int(math.floor(rr / self.resolution))
        h, w = blocked.shape
        out = blocked.copy()
        for dy in range(-k, k + 1):
            for dx in range(-k, k + 1):
                if math.hypot(dx, dy) * self.resolution > rr or (dx, dy) == (0, 0):
                    continue
                src = blocked[max(0, -dy):h - max(0, dy), max(0, -dx):w - max(0, dx)]
                out[max(0, dy):h - max(0, -dy), max(0, dx):w - max(0, -dx)] |= src
        return out

    def calc_xy_index(self, position, min_pos):
        return int(math.floor((position - min_pos) / self.resolution))

    def calc_grid_position(self, index, min_position):
        return index * self.resolution + min_position + self.resolution / 2.0

    def verify_node(self, ix, iy):
        if ix < 0 or iy < 0 or ix >= self.x_width or iy >= self.y_width:
            return False
        return not self.obstacle_map[iy, ix]

    def planning_as_published(self, sx, sy, gx, gy):
        """a_star.py's loop itself: the open set a dict, the next node `min()` over it by
        cost + heuristic (O(n) per expansion). Same path as `planning` up to ties."""
        start = (self.calc_xy_index(sx, self.min_x), self.calc_xy_index(sy, self.min_y))
        goal = (self.calc_xy_index(gx, self.min_x), self.calc_xy_index(gy, self.min_y))
        heuristic = lambda n: math.hypot(n[0] - goal[0], n[1] - goal[1])  # noqa: E731
        open_set, closed_set = {start: (0.0, None)}, {}
        while open_set:
            c_id = min(open_set, key=lambda o: open_set[o][0] + heuristic(o))
            cost, par = open_set.pop(c_id)
            closed_set[c_id] = (cost, par)
            if c_id == goal:
                break
            for mx, my, mc in self.MOTION:
                node = (c_id[0] + mx, c_id[1] + my)
                if not self.verify_node(*node) or node in closed_set:
                    continue
                if node not in open_set or open_set[node][0] > cost + mc:
                    open_set[node] = (cost + mc, c_id)
        else:
            raise RuntimeError("the baseline's A* found no path")
        return self.calc_final_path(goal, lambda n: closed_set[n][1])

    def planning(self, sx, sy, gx, gy):
        start = (self.calc_xy_index(sx, self.min_x), self.calc_xy_index(sy, self.min_y))
        goal = (self.calc_xy_index(gx, self.min_x), self.calc_xy_index(gy, self.min_y))
        heuristic = lambda n: math.hypot(n[0] - goal[0], n[1] - goal[1])  # noqa: E731
        cost = {start: 0.0}
        parent = {start: None}
        open_heap = [(heuristic(start), start)]
        closed = set()
        while open_heap:
            _, current = heapq.heappop(open_heap)
            if current in closed:
                continue
            if current == goal:
                break
            closed.add(current)
            for mx, my, mc in self.MOTION:
                node = (current[0] + mx, current[1] + my)
                if node in closed or not self.verify_node(*node):
                    continue
                c = cost[current] + mc
                if c < cost.get(node, math.inf):
                    cost[node] = c
                    parent[node] = current
                    heapq.heappush(open_heap, (c + heuristic(node), node))
        else:
            raise RuntimeError("the baseline's A* found no path")
        return self.calc_final_path(goal, parent.get)

    def calc_final_path(self, goal, parent_of):
        """The path backtracked from the goal by `parent_of`, from the start."""
        rx, ry, node = [], [], goal
        while node is not None:
            rx.append(self.calc_grid_position(node[0], self.min_x))
            ry.append(self.calc_grid_position(node[1], self.min_y))
            node = parent_of(node)
        return rx[::-1], ry[::-1]


class CubicSpline1D:
    """cubic_spline_planner.CubicSpline1D: the natural cubic spline y(x)."""

    def __init__(self, x, y):
        h = np.diff(x)
        if np.any(h < 0):
            raise ValueError("x coordinates must be sorted in ascending order")
        self.x, self.y, self.nx = x, y, len(x)
        self.a = [iy for iy in y]
        self.c = np.linalg.solve(self.__calc_A(h), self.__calc_B(h, self.a))
        self.b, self.d = [], []
        for i in range(self.nx - 1):
            self.d.append((self.c[i + 1] - self.c[i]) / (3.0 * h[i]))
            self.b.append(1.0 / h[i] * (self.a[i + 1] - self.a[i])
                          - h[i] / 3.0 * (2.0 * self.c[i] + self.c[i + 1]))

    def calc_position(self, x):
        i = self.__search_index(x)
        dx = x - self.x[i]
        return self.a[i] + self.b[i] * dx + self.c[i] * dx ** 2.0 + self.d[i] * dx ** 3.0

    def calc_first_derivative(self, x):
        i = self.__search_index(x)
        dx = x - self.x[i]
        return self.b[i] + 2.0 * self.c[i] * dx + 3.0 * self.d[i] * dx ** 2.0

    def calc_second_derivative(self, x):
        i = self.__search_index(x)
        dx = x - self.x[i]
        return 2.0 * self.c[i] + 6.0 * self.d[i] * dx

    def __search_index(self, x):
        return min(bisect.bisect(self.x, x) - 1, self.nx - 2)

    def __calc_A(self, h):
        A = np.zeros((self.nx, self.nx))
        A[0, 0] = 1.0
        for i in range(self.nx - 1):
            if i != (self.nx - 2):
                A[i + 1, i + 1] = 2.0 * (h[i] + h[i + 1])
            A[i + 1, i] = h[i]
            A[i, i + 1] = h[i]
        A[0, 1] = 0.0
        A[self.nx - 1, self.nx - 2] = 0.0
        A[self.nx - 1, self.nx - 1] = 1.0
        return A

    def __calc_B(self, h, a):
        B = np.zeros(self.nx)
        for i in range(self.nx - 2):
            B[i + 1] = 3.0 * (a[i + 2] - a[i + 1]) / h[i + 1] - 3.0 * (a[i + 1] - a[i]) / h[i]
        return B


class CubicSpline2D:
    """cubic_spline_planner.CubicSpline2D: x(s), y(s), s the cumulative chord length."""

    def __init__(self, x, y):
        self.s = self.__calc_s(x, y)
        self.sx = CubicSpline1D(self.s, x)
        self.sy = CubicSpline1D(self.s, y)

    def __calc_s(self, x, y):
        ds = np.hypot(np.diff(x), np.diff(y))
        s = [0.0]
        s.extend(np.cumsum(ds))
        return s

    def calc_position(self, s):
        return self.sx.calc_position(s), self.sy.calc_position(s)

    def calc_curvature(self, s):
        dx, ddx = self.sx.calc_first_derivative(s), self.sx.calc_second_derivative(s)
        dy, ddy = self.sy.calc_first_derivative(s), self.sy.calc_second_derivative(s)
        return (ddy * dx - ddx * dy) / ((dx ** 2 + dy ** 2) ** (3 / 2))

    def calc_yaw(self, s):
        return math.atan2(self.sy.calc_first_derivative(s), self.sx.calc_first_derivative(s))

    def bezier_segments(self) -> np.ndarray:
        """The spline's pieces as cubic Bezier control points, shape (n, 4, 2): on [s_i,
        s_i + h], p(t) = a + b t + c t² + d t³ is the Bezier with P0 = a, P1 = a + bh/3,
        P2 = a + 2bh/3 + ch²/3, P3 = the next knot (= a + bh + ch² + dh³)."""
        out = []
        for i in range(len(self.s) - 1):
            h = self.s[i + 1] - self.s[i]
            pts = []
            for sp in (self.sx, self.sy):
                a, b, c = sp.a[i], sp.b[i] * h, sp.c[i] * h * h
                pts.append((a, a + b / 3.0, a + 2.0 * b / 3.0 + c / 3.0, sp.a[i + 1]))
            out.append(list(zip(*pts)))
        return np.array(out, dtype=float)


def calc_spline_course(x, y, ds=0.1):
    sp = CubicSpline2D(x, y)
    s = list(np.arange(0, sp.s[-1], ds))
    rx, ry, ryaw, rk = [], [], [], []
    for i_s in s:
        ix, iy = sp.calc_position(i_s)
        rx.append(ix)
        ry.append(iy)
        ryaw.append(sp.calc_yaw(i_s))
        rk.append(sp.calc_curvature(i_s))
    return rx, ry, ryaw, rk, s, sp


def baseline(astar: AStarPlanner, start, goal, step, published=False):
    search = astar.planning_as_published if published else astar.planning
    rx, ry = search(start[0], start[1], goal[0], goal[1])
    # The A* path runs between cell centres: from the start and to the goal themselves.
    rx[0], ry[0], rx[-1], ry[-1] = start[0], start[1], goal[0], goal[1]
    return calc_spline_course(rx, ry, ds=step)


# -- the maps and queries -----------------------------------------------------------------------

def maze_queries():
    doc = json.loads((ROOT / "assets" / "maze.json").read_text())
    rad = lambda p: (p[0], p[1], math.radians(p[2]))  # noqa: E731
    qs = [(rad(s["start"]), rad(s["goal"])) for s in doc["settings"]]
    return qs + [((0.55, 0.575, math.pi / 2), (0.55, 7.925, 0.0)),
                 ((9.5, 0.575, math.pi), (0.55, 7.925, -math.pi / 2)),
                 ((4.5, 4.0, 0.0), (7.5, 6.0, math.pi / 4)),
                 ((2.5, 4.0, 0.0), (5.0, 7.925, 0.0))]


TURTLEBOT_QUERIES = [((-1.8, -0.5, 0.0), (1.8, 0.5, 0.0)),
                     ((-0.5, -1.8, math.pi / 2), (0.5, 1.8, math.pi / 2)),
                     ((-1.5, 1.0, 0.0), (1.5, -1.0, 0.0)),
                     ((0.0, -1.6, 0.0), (0.0, 1.6, math.pi)),
                     ((-1.9, 0.0, -math.pi / 2), (1.9, 0.0, math.pi / 2))]


# -- measuring ----------------------------------------------------------------------------------

def measure_c2path(planner, start, goal, repeats):
    planner.plan(start, goal)  # warm the lattice cache as a planner serving queries has it
    walls, cores = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        plan = planner.plan(start, goal)
        walls.append((time.perf_counter() - t0) * 1e3)
        cores.append(plan.time_ms)
    overhead = [w - c for w, c in zip(walls, cores)]
    return plan, statistics.median(walls), statistics.median(cores), statistics.median(overhead)


def measure_baseline(astar, start, goal, step, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        course = baseline(astar, start, goal, step)
        times.append((time.perf_counter() - t0) * 1e3)
    return course, statistics.median(times)


def run(repeats: int, baseline_repeats: int):
    maps = [("maze", c2path.load_map(ROOT / "assets" / "maze.png"), maze_queries()),
            ("turtlebot3", c2path.load_map(ROOT / "assets" / "ros" / "turtlebot3_world.yaml"),
             TURTLEBOT_QUERIES)]
    rows = []
    for name, grid, queries in maps:
        planner = c2path.Planner(grid)
        blocked = grid.to_array(bottom_up=True) != 0
        astar = AStarPlanner(blocked, grid.resolution, grid.origin, R)
        for start, goal in queries:
            plan, wall, core, overhead = measure_c2path(planner, start, goal, repeats)
            # The baseline samples at c2path's step for the same plan (`sample_step` in its
            # JSON: the default grows only past 1 km). (Before: the core's default, which since
            # issue 16 is None, and np.arange(0, L, None) steps by 1 m.)
            step = plan.to_dict()["sample_step"]
            course, base_ms = measure_baseline(astar, start, goal, step, baseline_repeats)
            t0 = time.perf_counter()
            baseline(astar, start, goal, step, published=True)
            published_ms = (time.perf_counter() - t0) * 1e3
            sp = course[5]
            check = planner.check_curve(sp.bezier_segments(), robot_radius=R)
            rows.append({
                "map": name, "start": start, "goal": goal,
                "c2path_ms": wall, "core_ms": core, "overhead_ms": overhead,
                "c2path_length": plan.length, "c2path_kappa": plan.max_abs_curvature,
                "c2path_clear": plan.clearance["certified"],
                "c2path_min_distance": plan.clearance["min_distance"],
                "base_ms": base_ms, "published_ms": published_ms, "base_length": check["length"],
                "base_kappa": check["max_abs_curvature"],
                "base_clear": check["clearance"]["certified"],
                "base_min_distance": check["clearance"]["min_distance"],
                "base_sampled_kappa": float(np.max(np.abs(course[3]))),
            })
            print(f"{name} {start} → {goal}: c2path {wall:.3f} ms (core {core:.3f}), "
                  f"baseline {base_ms:.1f} ms, as published {published_ms:.0f} ms", flush=True)
    return rows


def pose(p):
    return f"({p[0]:g}, {p[1]:g}, {math.degrees(p[2]):g}°)"


def table(rows) -> str:
    out = ["| map | start → goal | c2path ms (core ms) | baseline ms (A* as published) | speed-up (as published) | length c2path / baseline (m) "
           "| max \\|κ\\| c2path / baseline (1/m) | certified collision-free c2path / baseline "
           "| min clearance − r c2path / baseline (m) |",
           "|---|---|---|---|---|---|---|---|---|"]
    yes = lambda b: "yes" if b else "**no**"  # noqa: E731
    for r in rows:
        out.append(
            f"| {r['map']} | {pose(r['start'])} → {pose(r['goal'])} "
            f"| {r['c2path_ms']:.3f} ({r['core_ms']:.3f}) | {r['base_ms']:.1f} ({r['published_ms']:.0f}) "
            f"| {r['base_ms'] / r['c2path_ms']:.0f}× ({r['published_ms'] / r['c2path_ms']:.0f}×) "
            f"| {r['c2path_length']:.3f} / {r['base_length']:.3f} "
            f"| {r['c2path_kappa']:.2f} / {r['base_kappa']:.2f} "
            f"| {yes(r['c2path_clear'])} / {yes(r['base_clear'])} "
            f"| {r['c2path_min_distance'] - R:+.3f} / {r['base_min_distance'] - R:+.3f} |")
    return "\n".join(out)


def summary(rows) -> str:
    lines = []
    for name in sorted({r["map"] for r in rows}, reverse=True):
        rs = [r for r in rows if r["map"] == name]
        speed = [r["base_ms"] / r["c2path_ms"] for r in rs]
        share = [r["overhead_ms"] / r["c2path_ms"] for r in rs]
        lines.append(
            f"- **{name}** ({len(rs)} queries): c2path median {statistics.median(r['c2path_ms'] for r in rs):.3f} ms "
            f"per plan from Python, baseline median {statistics.median(r['base_ms'] for r in rs):.1f} ms; "
            f"speed-up min {min(speed):.0f}×, median {statistics.median(speed):.0f}× "
            f"(with a_star.py's own open set: min {min(r['published_ms'] / r['c2path_ms'] for r in rs):.0f}×); "
            f"Python call overhead (wall time of `planner.plan` − the core's `time_ms`) median "
            f"{statistics.median(r['overhead_ms'] for r in rs) * 1e3:.1f} µs, "
            f"max {max(share) * 100:.2f} % of the plan's time; certified collision-free: "
            f"c2path {sum(r['c2path_clear'] for r in rs)}/{len(rs)}, "
            f"baseline {sum(r['base_clear'] for r in rs)}/{len(rs)}.")
    return "\n".join(lines)


def machine() -> str:
    return (f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores (shared), "
            f"Python {platform.python_version()}, numpy {np.__version__}, c2path {c2path.__version__}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=30, help="c2path plans per query (median)")
    ap.add_argument("--baseline-repeats", type=int, default=3, help="baseline plans per query")
    ap.add_argument("--write", action="store_true", help=f"rewrite the table in {DOC.name}")
    args = ap.parse_args()
    rows = run(args.repeats, args.baseline_repeats)
    text = (f"Measured in one run of `python3 benches/python_compare.py --write` "
            f"({time.strftime('%Y-%m-%d')}; {machine()}); c2path: the default safe method, "
            f"r = {R} m, median of {args.repeats} plans; baseline: median of "
            f"{args.baseline_repeats}.\n\n{table(rows)}\n\n{summary(rows)}\n")
    print()
    print(text)
    if args.write:
        doc = DOC.read_text()
        head, rest = doc.split(BEGIN, 1)
        _, tail = rest.split(END, 1)
        DOC.write_text(f"{head}{BEGIN}\n{text}{END}{tail}")


if __name__ == "__main__":
    main()
