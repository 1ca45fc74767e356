"""The benchmark's maps and its seeded query set.

Each map is read here exactly as the CLI reads it (same classification, same world frame:
metres, x right, y up, row 0 of the grid at the bottom) and handed to the CLI either as the
original file (the bundled maze, the ROS YAMLs) or as a 0/255 PGM written to the scratch
folder (the MovingAI and Bench-MR street maps at a robot's scale, the generated maps), so the
benchmark's exact checks and the planners see the same cells.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from PIL import Image

from exact import Obstacles

ROOT = Path(__file__).resolve().parents[2]

# Pose rule: the disk clears the walls by at least this many radii (centre distance ≥ 1.25 r).
POSE_CLEARANCE = 1.25
ROBOT_RADII = (0.15, 0.20)


@dataclass
class Map:
    """A map: the CLI's arguments for it and the grid the exact checks use."""

    name: str
    kind: str  # what the map is, for the docs
    cli_args: list[str]  # MAP [--resolution M --origin X,Y]
    blocked: np.ndarray  # [iy, ix], row 0 at the bottom
    resolution: float
    origin: tuple[float, float] = (0.0, 0.0)
    note: str = ""
    obstacles: Obstacles | None = field(default=None, repr=False)

    def __post_init__(self):
        self.obstacles = Obstacles(self.blocked, self.resolution, self.origin)

    @property
    def size_m(self) -> tuple[float, float]:
        h, w = self.blocked.shape
        return w * self.resolution, h * self.resolution


@dataclass
class Query:
    map: Map
    index: int
    radius: float
    start: tuple[float, float, float]  # x, y (m), heading (deg)
    goal: tuple[float, float, float]
    geodesic: dict | None = None

    @property
    def key(self) -> str:
        return f"{self.map.name}#{self.index}"


# -- reading maps as the CLI does ---------------------------------------------------------------

def image_blocked(path: Path) -> np.ndarray:
    """An 8-bit grey image read as `load_image` with the default thresholds: occupancy
    p = (255 − v)/255, free iff p < 0.196 (unknown and occupied are blocked)."""
    img = np.asarray(Image.open(path).convert("L"), dtype=float)
    return np.flipud((255.0 - img) / 255.0 >= 0.196)


def read_ros_yaml(path: Path) -> dict:
    """The flat keys of a map_server YAML (enough for these files)."""
    meta = {}
    for line in path.read_text().splitlines():
        if ":" in line and not line.lstrip().startswith("#"):
            key, value = (s.strip() for s in line.split(":", 1))
            meta[key] = value
    return meta


def ros_map(name: str, path: Path, kind: str) -> Map:
    """A ROS map_server map in trinary mode, classified as `load_ros_map` does: shade = mean
    of R, G, B (and alpha if present), p = (255 − shade)/255 (negate 0), free iff
    p < free_thresh."""
    meta = read_ros_yaml(path)
    assert meta.get("negate", "0") in ("0", "false") and meta.get("mode", "trinary") == "trinary"
    img = Image.open(path.parent / meta["image"])
    px = np.asarray(img.convert("RGBA" if "A" in img.mode else "RGB"), dtype=float)
    shade = px.sum(axis=2) / px.shape[2]
    blocked = np.flipud((255.0 - shade) / 255.0 >= float(meta["free_thresh"]))
    origin = [float(v) for v in meta["origin"].strip("[]").split(",")]
    return Map(name, kind, [str(path)], blocked, float(meta["resolution"]),
               (origin[0], origin[1]))


def movingai_blocked(path: Path) -> np.ndarray:
    """A MovingAI .map: '.', 'G' and 'S' passable, everything else blocked."""
    lines = path.read_text().splitlines()
    height = int(lines[1].split()[1])
    rows = lines[4:4 + height]
    grid = np.array([[c not in ".GS" for c in row] for row in rows], dtype=bool)
    return np.flipud(grid)


def write_pgm(path: Path, blocked: np.ndarray) -> None:
    """A 0 (blocked) / 255 (free) PGM, image row 0 the top."""
    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(np.where(np.flipud(blocked), 0, 255).astype(np.uint8), "L").save(path)


def pgm_map(name: str, kind: str, blocked: np.ndarray, resolution: float, scratch: Path,
            note: str = "") -> Map:
    path = scratch / f"{name}.pgm"
    write_pgm(path, blocked)
    return Map(name, kind, [str(path), "--resolution", repr(resolution), "--origin", "0,0"],
               blocked, resolution, note=note)


# -- generated maps ---------------------------------------------------------------------------

def rooms(seed: int, res: float = 0.05) -> np.ndarray:
    """A 12 × 9 m floor of 3 × 3 rooms, walls 0.1 m thick, one door 0.7–1.0 m wide in every
    wall between neighbouring rooms, and a few boxes (furniture) kept 1 m clear of the doors."""
    rng = random.Random(seed)
    w, h, t = round(12 / res), round(9 / res), round(0.1 / res)
    g = np.zeros((h, w), dtype=bool)
    g[:t, :] = g[-t:, :] = True
    g[:, :t] = g[:, -t:] = True
    xs = [round(i * w / 3) for i in range(4)]
    ys = [round(j * h / 3) for j in range(4)]
    doors = []
    for x in xs[1:3]:  # vertical walls, a door in each of the 3 rows of rooms
        g[:, x - t // 2:x + t - t // 2] = True
        for j in range(3):
            width = round(rng.uniform(0.7, 1.0) / res)
            y = rng.randint(ys[j] + t + 2, ys[j + 1] - t - 2 - width)
            g[y:y + width, x - t // 2:x + t - t // 2] = False
            doors.append((x, y + width / 2))
    for y in ys[1:3]:  # horizontal walls
        g[y - t // 2:y + t - t // 2, :] = True
        for i in range(3):
            width = round(rng.uniform(0.7, 1.0) / res)
            x = rng.randint(xs[i] + t + 2, xs[i + 1] - t - 2 - width)
            g[y - t // 2:y + t - t // 2, x:x + width] = False
            doors.append((x + width / 2, y))
    boxes = 0
    while boxes < 12:
        bw, bh = (round(rng.uniform(0.3, 1.0) / res) for _ in range(2))
        x, y = rng.randint(t, w - t - bw), rng.randint(t, h - t - bh)
        cx, cy = x + bw / 2, y + bh / 2
        if all(math.hypot(cx - dx, cy - dy) * res > 1.0 + max(bw, bh) * res / 2
               for dx, dy in doors):
            g[y:y + bh, x:x + bw] = True
            boxes += 1
    return g


def clutter(seed: int, res: float = 0.05) -> np.ndarray:
    """A 10 × 10 m open floor with 60 random boxes (sides 0.2–0.8 m) and discs (radius
    0.1–0.4 m)."""
    rng = random.Random(seed)
    n = round(10 / res)
    g = np.zeros((n, n), dtype=bool)
    yy, xx = np.mgrid[0:n, 0:n]
    for k in range(60):
        cx, cy = rng.uniform(0, n), rng.uniform(0, n)
        if k % 2 == 0:
            a, b = (rng.uniform(0.1, 0.4) / res for _ in range(2))
            g |= (np.abs(xx + 0.5 - cx) <= a) & (np.abs(yy + 0.5 - cy) <= b)
        else:
            rad = rng.uniform(0.1, 0.4) / res
            g |= np.hypot(xx + 0.5 - cx, yy + 0.5 - cy) <= rad
    return g


# -- the map set --------------------------------------------------------------------------------

# MovingAI and Bench-MR street maps: metres per cell for a robot of r = 0.15–0.2 m, and the
# side (cells) of the top-left square kept of the two 512 × 512 maps (whole, at a scale where
# the robot passes their doors and corridors, they are 100–256 m wide: paths of several
# hundred metres, thousands of A* waypoints, and OMPL's rope shortcut takes minutes a query).
GRID_MAPS = {
    "arena": ("movingai/arena.map", 0.2, None, "Dragon Age: Origins arena"),
    "lak304d": ("movingai/lak304d.map", 0.2, None, "Dragon Age: Origins"),
    "64room_000": ("movingai/64room_000.map", 0.5, 128,
                   "rooms of 63 × 63 cells, doors 1 cell wide"),
    "maze512-4-0": ("movingai/maze512-4-0.map", 0.2, 128, "maze, corridors 4 cells wide"),
    "Berlin_0_256": ("bench-mr/Berlin_0_256.map", 0.1, None, "street map (Bench-MR)"),
    "Denver_1_256": ("bench-mr/Denver_1_256.map", 0.1, None, "street map (Bench-MR)"),
}


def load_maps(scratch: Path, seed: int) -> list[Map]:
    maze = ROOT / "assets/maze.png"
    maps = [Map("maze", "the bundled maze (corridors 0.8–0.95 m)",
                [str(maze), "--resolution", "0.05", "--origin", "0,0"],
                image_blocked(maze), 0.05)]
    for name, (path, scale, crop, kind) in GRID_MAPS.items():
        blocked = movingai_blocked(ROOT / "tests/data" / path)
        note = ""
        if crop:
            blocked = blocked[-crop:, :crop]  # row 0 is the bottom: the file's first rows
            note = f"top-left {crop} × {crop} cells"
        maps.append(pgm_map(name, f"MovingAI {kind}", blocked, scale, scratch, note=note))
    maps.append(ros_map("turtlebot3_world", ROOT / "assets/ros/turtlebot3_world.yaml",
                        "TurtleBot3 world (ROS map_server)"))
    maps.append(ros_map("freiburg079", ROOT / "tests/data/bench-mr/freiburg.yaml",
                        "Freiburg 079 SLAM map (Bench-MR, noisy laser map)"))
    maps.append(pgm_map("rooms", "generated: 3 × 3 rooms with doors and furniture",
                        rooms(seed), 0.05, scratch, note=f"seed {seed}"))
    maps.append(pgm_map("clutter", "generated: 60 random boxes and discs",
                        clutter(seed + 1), 0.05, scratch, note=f"seed {seed + 1}"))
    return maps


# -- queries ------------------------------------------------------------------------------------

def draw_pose(rng: random.Random, m: Map, r: float) -> tuple[float, float, float]:
    """A uniform position in the map's rectangle where the disk's centre is at least
    1.25 r from every blocked cell, and a uniform heading in [−180°, 180°)."""
    x0, y0, x1, y1 = m.obstacles.rect
    while True:
        x = round(rng.uniform(x0, x1), 4)
        y = round(rng.uniform(y0, y1), 4)
        heading = round(rng.uniform(-180.0, 180.0), 2)
        if m.obstacles.point_distances(np.array([[x, y]]))[0] >= POSE_CLEARANCE * r:
            return x, y, heading


def draw_queries(m: Map, count: int, seed: int, reachable, max_draws: int = 50):
    """`count` queries on map `m`: the radius uniform in [0.15, 0.2] m (1 mm steps), start
    and goal by `draw_pose`, kept iff `reachable(query)` (a collision-free path of the disk
    exists: the geodesic is found). Returns the kept queries and the number rejected."""
    rng = random.Random(seed)
    kept, rejected = [], 0
    while len(kept) < count and len(kept) + rejected < max_draws * count:
        r = round(rng.uniform(*ROBOT_RADII), 3)
        q = Query(m, len(kept), r, draw_pose(rng, m, r), draw_pose(rng, m, r))
        if reachable(q):
            kept.append(q)
        else:
            rejected += 1
    return kept, rejected
