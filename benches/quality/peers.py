"""The planners measured: the c2path CLI (raw, reproduce, safe, geodesic) and OMPL's
PathSimplifier on the same A* input.

OMPL sees a 2-D `RealVectorStateSpace` bounded by the map's rectangle, an exact disk validity
checker (`Obstacles.disk_checker`) and its default `DiscreteMotionValidator`, which checks
states every `CHECK_STEP` metres along a motion: a motion between two valid states is
accepted if those states are valid, so it may cut a corner between them (the exact check in
`metrics.py` reports it). OMPL ignores the headings and keeps no margin beyond r.
"""

from __future__ import annotations

import json
import subprocess
import time

import numpy as np

from maps import ROOT, Query

C2PATH = ROOT / "target/release/c2path"
TIMEOUT_S = 300  # per CLI call
CHECK_STEP = 0.005  # m between OMPL's state checks along a motion
OMPL_VARIANTS = ("ompl partial+bspline", "ompl rope+bspline", "ompl simplifyMax")


def pose_arg(p) -> str:
    return ",".join(repr(v) for v in p)


def c2path(args: list[str]) -> tuple[int, dict | None, str]:
    """Runs the CLI with `--json -`: exit code, parsed JSON (None on failure), stderr."""
    try:
        out = subprocess.run([str(C2PATH), *args, "--json", "-"], capture_output=True,
                             text=True, timeout=TIMEOUT_S, check=False)
    except subprocess.TimeoutExpired:
        return -1, None, f"no answer within {TIMEOUT_S} s"
    doc = json.loads(out.stdout) if out.returncode == 0 else None
    return out.returncode, doc, out.stderr.strip()


def plan(q: Query, method: str, extra: tuple[str, ...] = ()) -> tuple[int, dict | None, str]:
    return c2path(["plan", *q.map.cli_args, "--start", pose_arg(q.start), "--goal",
                   pose_arg(q.goal), "--robot-radius", repr(q.radius), "--method", method,
                   *extra])


def geodesic(q: Query) -> tuple[int, dict | None, str]:
    return c2path(["geodesic", *q.map.cli_args, "--start", pose_arg(q.start[:2]), "--goal",
                   pose_arg(q.goal[:2]), "--robot-radius", repr(q.radius)])


def has_flag(flag: str) -> bool:
    """Whether `c2path plan --help` lists a flag (e.g. --max-curvature)."""
    out = subprocess.run([str(C2PATH), "plan", "--help"], capture_output=True, text=True,
                         check=False)
    return flag in out.stdout


class Ompl:
    """OMPL's PathSimplifier with one seed for the whole run."""

    def __init__(self, seed: int):
        from ompl import base as ob
        from ompl import geometric as og
        from ompl import util as ou

        ou.RNG.setSeed(seed)
        ou.setLogLevel(ou.LogLevel.LOG_WARN)
        self.ob, self.og = ob, og

    def simplify(self, q: Query, waypoints: list, variant: str):
        """The A* waypoints simplified by `variant`: (points, ms in process, check count)."""
        ob, og = self.ob, self.og
        space = ob.RealVectorStateSpace(2)
        x0, y0, x1, y1 = q.map.obstacles.rect
        bounds = ob.RealVectorBounds(2)
        bounds.setLow(0, x0)
        bounds.setLow(1, y0)
        bounds.setHigh(0, x1)
        bounds.setHigh(1, y1)
        space.setBounds(bounds)
        si = ob.SpaceInformation(space)
        valid = q.map.obstacles.disk_checker(q.radius)
        calls = [0]

        def checker(state) -> bool:
            calls[0] += 1
            return valid(state[0], state[1])

        si.setStateValidityChecker(checker)
        # OMPL's resolution is a fraction of the space's extent (the map's diagonal).
        si.setStateValidityCheckingResolution(CHECK_STEP / space.getMaximumExtent())
        si.setup()
        path = og.PathGeometric(si)
        for x, y in waypoints:
            s = si.allocState()
            s[0], s[1] = x, y
            path.append(s)
        simplifier = og.PathSimplifier(si)
        t0 = time.perf_counter()
        if variant == "ompl partial+bspline":
            simplifier.partialShortcutPath(path)
            simplifier.smoothBSpline(path)
        elif variant == "ompl rope+bspline":
            simplifier.ropeShortcutPath(path)
            simplifier.smoothBSpline(path)
        elif variant == "ompl simplifyMax":
            simplifier.simplifyMax(path)
        else:
            raise ValueError(variant)
        ms = (time.perf_counter() - t0) * 1e3
        pts = np.array([[path.getState(i)[0], path.getState(i)[1]]
                        for i in range(path.getStateCount())])
        return pts, ms, calls[0]
