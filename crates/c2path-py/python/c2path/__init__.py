"""c2path: smooth, continuous-curvature (C²) paths for differential-drive robots.

The Rust library c2path (Luan & Thinh 2021, with A* / JPS front ends and a certified
clearance check) from Python, numpy in and out::

    import math
    import c2path

    grid = c2path.load_map("assets/maze.png", resolution=0.05)
    planner = c2path.Planner(grid)
    plan = planner.plan(start=(0.55, 7.925, 0.0), goal=(9.5, 0.575, -math.pi / 2))
    plan.length, plan.max_abs_curvature, plan.clearance["certified"]
    plan.samples          # (n, 5) float64: s, x, y, heading, curvature
    plan.to_json()        # the CLI's --json document

Units are metres and radians; the world frame has x right, y up, the map's bottom-left corner
at its origin. ``planner.plan`` takes every field of the core's ``PlanOptions`` as a keyword,
``None`` meaning the core's default (``c2path.defaults()`` lists them).
"""

from ._c2path import (
    DEFAULT_RESOLUTION,
    Error,
    NoPathError,
    OccupancyGrid,
    Plan,
    Planner,
    __version__,
    defaults,
    load_map,
    methods,
)

__all__ = [
    "DEFAULT_RESOLUTION",
    "Error",
    "NoPathError",
    "OccupancyGrid",
    "Plan",
    "Planner",
    "__version__",
    "defaults",
    "load_map",
    "methods",
]
