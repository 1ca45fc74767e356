"""Shared fixtures: the repository's maps and the CLI, the independent reference of the JSON."""

import json
import math
import os
import pathlib
import subprocess

import pytest

import c2path

ROOT = pathlib.Path(__file__).resolve().parents[3]
MAZE = ROOT / "assets" / "maze.png"
ROS_YAML = ROOT / "assets" / "ros" / "turtlebot3_world.yaml"


def maze_settings():
    """The paper's Table I settings on the bundled maze, as the CLI reads them (degrees)."""
    doc = json.loads((ROOT / "assets" / "maze.json").read_text())
    return doc["settings"]


def radians(pose_deg):
    x, y, deg = pose_deg
    return (x, y, math.radians(deg))


def cli_binary():
    """The `c2path` binary: $C2PATH_CLI, else the workspace's debug build (built if missing,
    as `cargo test --workspace` leaves it)."""
    if os.environ.get("C2PATH_CLI"):
        return os.environ["C2PATH_CLI"]
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    binary = target / "debug" / "c2path"
    if not binary.exists():
        subprocess.run(
            ["cargo", "build", "-q", "-p", "c2path-cli"], cwd=ROOT, check=True
        )
    return str(binary)


def run_cli(map_path, start_deg, goal_deg, *args):
    """The CLI's --json document for one query (poses in degrees, as on its command line)."""
    fmt = lambda p: ",".join(repr(float(v)) for v in p)  # noqa: E731
    out = subprocess.run(
        [
            cli_binary(),
            "plan",
            str(map_path),
            "--start",
            fmt(start_deg),
            "--goal",
            fmt(goal_deg),
            "--json",
            "-",
            *args,
        ],
        cwd=ROOT,
        check=True,
        capture_output=True,
        text=True,
    )
    return json.loads(out.stdout)


def without_time(doc):
    doc = dict(doc)
    doc.pop("time_ms")
    return doc


@pytest.fixture(scope="session")
def maze():
    return c2path.load_map(str(MAZE))


@pytest.fixture(scope="session")
def maze_planner(maze):
    return c2path.Planner(maze)


@pytest.fixture(scope="session")
def setting1():
    s = maze_settings()[0]
    return radians(s["start"]), radians(s["goal"])
