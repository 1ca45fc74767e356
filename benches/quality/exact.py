"""Exact distances from points and segments to a grid's blocked cells (the disk checks).

Every cell that is not free is a closed axis-aligned square, and so is all the space outside
the map: the grid is padded with a ring of blocked cells wider than any robot. A disk of
radius r at p is clear iff the Euclidean distance from p to the union of those squares is at
least r. Only blocked cells with a free 4-neighbour ("boundary cells") can be nearest to a
free point, so the queries search a k-d tree of their centres and then compute exact
point-to-square and segment-to-square distances; nothing is sampled.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.ndimage import distance_transform_edt
from scipy.spatial import cKDTree

SQRT2 = math.sqrt(2.0)


class Obstacles:
    """The blocked squares of a grid (row 0 = the bottom row, as the CLI stores it)."""

    def __init__(self, blocked: np.ndarray, resolution: float, origin: tuple[float, float],
                 pad_m: float = 1.0):
        height, width = blocked.shape
        self.res = float(resolution)
        self.h = self.res / 2.0
        self.pad = int(math.ceil(pad_m / self.res)) + 2
        p = self.pad
        padded = np.ones((height + 2 * p, width + 2 * p), dtype=bool)
        padded[p:p + height, p:p + width] = blocked
        self.blocked = padded
        self.x0 = origin[0] - p * self.res
        self.y0 = origin[1] - p * self.res
        self.rect = (origin[0], origin[1], origin[0] + width * self.res,
                     origin[1] + height * self.res)
        free = ~padded
        near_free = np.zeros_like(padded)
        near_free[1:, :] |= free[:-1, :]
        near_free[:-1, :] |= free[1:, :]
        near_free[:, 1:] |= free[:, :-1]
        near_free[:, :-1] |= free[:, 1:]
        iy, ix = np.nonzero(padded & near_free)
        self.centres = np.column_stack([self.x0 + (ix + 0.5) * self.res,
                                        self.y0 + (iy + 0.5) * self.res])
        self.tree = cKDTree(self.centres)
        # Distance from each cell centre to the nearest blocked cell centre (0 if blocked).
        self.edt = distance_transform_edt(free) * self.res

    # -- cells -----------------------------------------------------------------------------

    def cell_of(self, x: float, y: float) -> tuple[int, int] | None:
        """(ix, iy) of the padded grid's cell holding (x, y), or None outside the padding."""
        ix = math.floor((x - self.x0) / self.res)
        iy = math.floor((y - self.y0) / self.res)
        ny, nx = self.blocked.shape
        if 0 <= ix < nx and 0 <= iy < ny:
            return ix, iy
        return None

    def in_blocked_cell(self, pts: np.ndarray) -> np.ndarray:
        """True where a point lies in (the closure of) no free cell's interior: inside a
        blocked cell or outside the padded grid."""
        ix = np.floor((pts[:, 0] - self.x0) / self.res).astype(np.int64)
        iy = np.floor((pts[:, 1] - self.y0) / self.res).astype(np.int64)
        ny, nx = self.blocked.shape
        inside = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
        out = np.ones(len(pts), dtype=bool)
        out[inside] = self.blocked[iy[inside], ix[inside]]
        return out

    # -- points ----------------------------------------------------------------------------

    def point_distances(self, pts: np.ndarray) -> np.ndarray:
        """Exact distance from each point to the blocked squares (0 inside one)."""
        pts = np.asarray(pts, dtype=float).reshape(-1, 2)
        nearest, _ = self.tree.query(pts)
        lists = self.tree.query_ball_point(pts, nearest + self.h * SQRT2 + 1e-12)
        counts = np.fromiter((len(c) for c in lists), dtype=np.int64, count=len(lists))
        idx = np.fromiter((i for c in lists for i in c), dtype=np.int64, count=counts.sum())
        owner = np.repeat(np.arange(len(pts)), counts)
        d = box_point_distance(self.centres[idx], self.h, pts[owner])
        out = np.full(len(pts), np.inf)
        np.minimum.at(out, owner, d)
        out[self.in_blocked_cell(pts)] = 0.0
        return out

    # -- segments --------------------------------------------------------------------------

    def segment_distance(self, a: np.ndarray, b: np.ndarray, upper: float) -> float:
        """Exact distance from segment ab to the blocked squares, given an upper bound of it
        (e.g. the distance of an end point)."""
        mid = (a + b) / 2.0
        reach = float(np.linalg.norm(b - a)) / 2.0 + upper + self.h * SQRT2 + 1e-12
        idx = self.tree.query_ball_point(mid, reach)
        if not idx:
            return upper
        return min(upper, float(box_segment_distance(self.centres[idx], self.h, a, b).min()))

    def polyline_distances(self, pts: np.ndarray) -> np.ndarray:
        """Exact distance of each segment of a polyline to the blocked squares."""
        pts = np.asarray(pts, dtype=float).reshape(-1, 2)
        ends = self.point_distances(pts)
        return np.array([self.segment_distance(pts[i], pts[i + 1], min(ends[i], ends[i + 1]))
                         for i in range(len(pts) - 1)])

    # -- OMPL's state validity -------------------------------------------------------------

    def disk_checker(self, r: float):
        """A fast exact predicate `valid(x, y)`: the disk of radius r at (x, y) is clear of
        every blocked square and inside the map.

        Each cell is classified once from the centre-to-centre distance transform E: the
        distance d(p) of a point in a cell with centre c satisfies E − 2√2·h ≤ d(p) ≤
        E − h + √2·h (h the half cell), so most cells are surely valid or surely invalid;
        in the band between, the exact point-to-square distances of the boundary cells within
        r + 2√2·h of c decide (computed once per cell, then a short loop per call)."""
        h = self.h
        surely_valid = self.edt - 2.0 * SQRT2 * h >= r
        surely_invalid = self.blocked | (self.edt - h + SQRT2 * h < r)
        status = np.where(surely_valid, 1, np.where(surely_invalid, 0, 2)).astype(np.uint8)
        ny, nx = status.shape
        flat = status.tobytes()
        x0, y0, res, rr = self.x0, self.y0, self.res, r * r
        cache: dict[int, list[tuple[float, float]]] = {}
        tree, centres = self.tree, self.centres

        def candidates(k: int) -> list[tuple[float, float]]:
            iy, ix = divmod(k, nx)
            c = (x0 + (ix + 0.5) * res, y0 + (iy + 0.5) * res)
            idx = tree.query_ball_point(c, r + 2.0 * SQRT2 * h + 1e-12)
            q = centres[idx]
            order = np.argsort(np.hypot(q[:, 0] - c[0], q[:, 1] - c[1]))
            return [(float(u), float(v)) for u, v in q[order]]

        def valid(x: float, y: float) -> bool:
            ix = int((x - x0) // res)
            iy = int((y - y0) // res)
            if not (0 <= ix < nx and 0 <= iy < ny):
                return False
            k = iy * nx + ix
            s = flat[k]
            if s != 2:
                return s == 1
            near = cache.get(k)
            if near is None:
                near = cache[k] = candidates(k)
            for qx, qy in near:
                dx = abs(x - qx) - h
                dy = abs(y - qy) - h
                if dx < 0.0:
                    dx = 0.0
                if dy < 0.0:
                    dy = 0.0
                if dx * dx + dy * dy < rr:
                    return False
            return True

        return valid


def box_point_distance(centres: np.ndarray, h: float, pts: np.ndarray) -> np.ndarray:
    """Distance from points to squares of half side h (row-wise, broadcasting)."""
    d = np.maximum(np.abs(pts - centres) - h, 0.0)
    return np.hypot(d[..., 0], d[..., 1])


def box_segment_distance(centres: np.ndarray, h: float, a: np.ndarray,
                         b: np.ndarray) -> np.ndarray:
    """Exact distance from segment ab to each square (0 where they meet).

    Disjoint convex polygons are nearest at a vertex of one of them: the segment's ends
    against the square, or the square's corners against the segment."""
    lo, hi = centres - h, centres + h
    d = b - a
    t0 = np.zeros(len(centres))
    t1 = np.ones(len(centres))
    hit = np.ones(len(centres), dtype=bool)
    for axis in (0, 1):
        if d[axis] == 0.0:
            hit &= (lo[:, axis] <= a[axis]) & (a[axis] <= hi[:, axis])
        else:
            ta = (lo[:, axis] - a[axis]) / d[axis]
            tb = (hi[:, axis] - a[axis]) / d[axis]
            t0 = np.maximum(t0, np.minimum(ta, tb))
            t1 = np.minimum(t1, np.maximum(ta, tb))
    hit &= t0 <= t1
    best = np.minimum(box_point_distance(centres, h, a), box_point_distance(centres, h, b))
    dd = float(d @ d)
    for sx in (-h, h):
        for sy in (-h, h):
            corner = centres + np.array([sx, sy])
            if dd == 0.0:
                dist = np.hypot(*(corner - a).T)
            else:
                t = np.clip(((corner - a) @ d) / dd, 0.0, 1.0)
                foot = a + t[:, None] * d
                dist = np.hypot(*(corner - foot).T)
            best = np.minimum(best, dist)
    return np.where(hit, 0.0, best)
