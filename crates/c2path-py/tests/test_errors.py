"""Every error the package can raise: the core's kinds (Error::kind) as c2path.Error /
c2path.NoPathError, the binding's "input" errors, and TypeErrors; bad input never crashes.

"bad-anchors" (a curve whose segments do not join) is raised by Planner.check_curve, tested
in test_arrays.py. Not reachable through this API (covered by the core's tests):
"budget-exceeded", the geodesic's work budget."""

import math

import numpy as np
import pytest

import c2path
from conftest import MAZE


def room(width=60, height=40, walls=()):
    """A free room of width × height cells at 5 cm, with (row-slice, column-slice) walls in
    image order (row 0 on top)."""
    mask = np.zeros((height, width), dtype=bool)
    for rows, cols in walls:
        mask[rows, cols] = True
    return c2path.Planner(c2path.OccupancyGrid.from_array(mask, 0.05))


def kind_of(exc_type, fn, *args, **kwargs):
    with pytest.raises(exc_type) as e:
        fn(*args, **kwargs)
    return e.value


def test_error_is_a_value_error_and_no_path_is_an_error():
    assert issubclass(c2path.Error, ValueError)
    assert issubclass(c2path.NoPathError, c2path.Error)


@pytest.mark.parametrize(
    "kwargs, kind",
    [
        ({"start": (math.nan, 0.5, 0.0)}, "non-finite"),
        ({"goal": (2.5, 0.5, math.inf)}, "non-finite"),
        ({"robot_radius": -0.2}, "out-of-range"),
        ({"robot_radius": math.nan}, "non-finite"),
        ({"max_refinements": 65}, "out-of-range"),
        ({"safety_margin": 1.0}, "out-of-range"),
        ({"profile": {"max_speed": 0.0}}, "out-of-range"),
        ({"profile": {"max_speed": math.nan}}, "non-finite"),
        ({"start": (-1.0, 0.5, 0.0)}, "outside-map"),
        ({"goal": (2.5, 0.5, 0.0), "start": (2.5, 0.5, 1.0)}, "start-equals-goal"),
        ({"method": "spline"}, "unknown-method"),
        ({"search": "dijkstra"}, "input"),
        ({"front_end": "smooth"}, "input"),
        ({"end_turns": "never"}, "input"),
        ({"profile": {"top_speed": 1.0}}, "input"),
        ({"clearance": {"max_pieces": "many"}}, "input"),
        ({"start": (0.5, 0.5)}, "input"),
    ],
)
def test_bad_queries_raise_the_cores_kind(kwargs, kind):
    planner = room()
    query = {"start": (0.5, 0.5, 0.0), "goal": (2.5, 0.5, 0.0), **kwargs}
    e = kind_of(c2path.Error, planner.plan, **query)
    assert e.kind == kind, e
    assert not isinstance(e, c2path.NoPathError)
    if kind == "outside-map":
        assert e.end == "start"


def test_no_path_kinds_are_no_path_errors():
    # The goal's half of the room is walled off.
    walled = room(walls=[(slice(None), slice(28, 32))])
    e = kind_of(c2path.NoPathError, walled.plan, (0.5, 0.5, 0.0), (2.5, 0.5, 0.0))
    assert e.kind == "no-path" and e.end is None
    # The goal disk overlaps a wall: in collision at the goal.
    e = kind_of(c2path.NoPathError, walled.plan, (0.5, 0.5, 0.0), (1.35, 0.5, 0.0))
    assert (e.kind, e.end) == ("in-collision", "goal")
    # A post at the centre of every 1 m cell: the disk fits at the start, but no window of a
    # lattice of 1 m cells is clear.
    posts = [(slice(r, r + 1), slice(c, c + 1)) for r in (9, 29) for c in (10, 30, 50)]
    e = kind_of(c2path.NoPathError, room(walls=posts).plan, (0.3, 0.3, 0.0), (2.3, 1.3, 0.0),
                method="reproduce", cell_size=1.0)
    assert (e.kind, e.end) == ("blocked", "start")
    # No curve this straight exists around a bend.
    bend = room(walls=[(slice(10, None), slice(28, 32))])
    e = kind_of(c2path.NoPathError, bend.plan, (0.5, 0.5, 0.0), (2.5, 0.5, 0.0),
                max_curvature=0.05)
    assert e.kind == "curvature-bound"


@pytest.mark.parametrize(
    "make, kind",
    [
        (lambda: np.zeros((0, 5), dtype=bool), "empty-map"),
        (lambda: np.zeros((4, 0), dtype=np.uint8), "empty-map"),
        # 10¹⁰ cells without allocating them: refused by the core's size limit.
        (lambda: np.broadcast_to(np.zeros(1, dtype=bool), (100_000, 100_000)), "map-too-large"),
        (lambda: np.zeros((2, 3, 4), dtype=bool), "input"),
        (lambda: np.zeros(7, dtype=bool), "input"),
        (lambda: np.zeros((10, 10), dtype=bool)[:, ::2], "input"),  # not C-contiguous
        (lambda: np.asfortranarray(np.zeros((10, 10), dtype=bool)), "input"),
        (lambda: np.full((3, 3), 7, dtype=np.uint8), "input"),
    ],
)
def test_bad_arrays_raise(make, kind):
    e = kind_of(c2path.Error, c2path.OccupancyGrid.from_array, make(), 0.05)
    assert e.kind == kind, e


@pytest.mark.parametrize("resolution, kind", [(math.nan, "non-finite"), (0.0, "out-of-range"),
                                              (-1.0, "out-of-range"), (1e12, "out-of-range")])
def test_bad_resolutions_raise(resolution, kind):
    e = kind_of(c2path.Error, c2path.OccupancyGrid.from_array, np.zeros((3, 3), bool), resolution)
    assert e.kind == kind


def test_wrong_types_are_type_errors():
    for bad in [np.zeros((3, 3)), np.zeros((3, 3), dtype=np.int64), [[True, False]]]:
        with pytest.raises(TypeError):
            c2path.OccupancyGrid.from_array(bad, 0.05)
    planner = room()
    with pytest.raises(TypeError):
        planner.plan((0.5, 0.5, 0.0), (2.5, 0.5, 0.0), robotRadius=0.3)
    with pytest.raises(TypeError):
        planner.plan((0.5, 0.5, 0.0), (2.5, 0.5, 0.0), robot_radius="big")
    with pytest.raises(TypeError):
        planner.plan("start", (2.5, 0.5, 0.0))
    with pytest.raises(TypeError):
        planner.plan_many([((0.5, 0.5, 0.0), (2.5, 0.5, 0.0))], robotRadius=0.3)


def test_bad_map_files_raise_bad_map(tmp_path):
    e = kind_of(c2path.Error, c2path.load_map, tmp_path / "missing.png")
    assert e.kind == "bad-map" and "missing.png" in str(e)
    corrupt = tmp_path / "corrupt.png"
    corrupt.write_bytes(MAZE.read_bytes()[:200])
    assert kind_of(c2path.Error, c2path.load_map, corrupt).kind == "bad-map"
    yaml = tmp_path / "map.yaml"
    yaml.write_text("image: nowhere.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n")
    assert kind_of(c2path.Error, c2path.load_map, yaml).kind == "bad-map"
