"""Arrays in and out: shapes, dtypes, row order, and the plan's arrays against its own JSON."""

import math

import numpy as np
import pytest

import c2path


def test_plan_arrays_have_their_shapes_and_the_json_numbers(maze_planner, setting1):
    plan = maze_planner.plan(*setting1)
    doc = plan.to_dict()
    for name, width in [("waypoints", 2), ("anchors", 2), ("samples", 5)]:
        a = getattr(plan, name)
        assert a.dtype == np.float64 and a.ndim == 2 and a.shape[1] == width, name
        np.testing.assert_array_equal(a, np.array(doc[name]))
    seg = plan.segments
    assert seg.dtype == np.float64 and seg.shape == (len(doc["segments"]), 4, 2)
    np.testing.assert_array_equal(seg, np.array(doc["segments"]))
    # The curve is C0: each segment starts where the previous one ends, at the anchors.
    np.testing.assert_array_equal(seg[1:, 0], seg[:-1, 3])
    np.testing.assert_array_equal(plan.anchors, np.vstack([seg[:, 0], seg[-1:, 3]]))
    assert plan.length == doc["length"] and plan.max_abs_curvature == doc["max_abs_curvature"]
    assert plan.method == "safe" and plan.start == list(setting1[0])
    profile = plan.profile
    assert profile["v"].dtype == np.float64 and profile["v"].shape == (len(plan.samples),)
    np.testing.assert_array_equal(profile["t"], np.array(doc["profile"]["t"]))
    assert profile["travel_time"] == doc["profile"]["travel_time"]
    assert plan.clearance["certified"] is True and plan.clearance["violations"] == []
    assert plan.safe["front_end"] == doc["safe"]["front_end"]
    assert plan.search == doc["search"]
    assert plan.turns == doc["turns"]
    # The defaults are the core's: the plan was made for the default robot radius.
    assert plan.robot_radius == c2path.defaults()["robot_radius"]


def test_sample_and_at_are_the_cores_points(maze_planner, setting1):
    plan = maze_planner.plan(*setting1)
    samples = plan.samples
    # The plan's own step (the default: 1 cm on a path this short) gives its own samples.
    step = plan.to_dict()["sample_step"]
    assert c2path.defaults()["sample_step"] is None and step == 0.01
    np.testing.assert_array_equal(plan.sample(step), samples)
    coarse = plan.sample(0.5)
    assert coarse.shape[1] == 5 and coarse[0, 0] == 0.0 and coarse[-1, 0] == plan.length
    # at(s) lands on the samples (to the arc-length table's accuracy) ...
    idx = np.arange(0, len(samples), 97)
    pts = plan.at(samples[idx, 0])
    assert pts.shape == (len(idx), 5)
    np.testing.assert_allclose(pts[:, 1:3], samples[idx, 1:3], atol=1e-6)
    one = plan.at(float(samples[5, 0]))
    assert one.shape == (5,)
    np.testing.assert_allclose(one, samples[5], atol=1e-6)
    # ... and the positions are an arc-length parametrisation: consecutive points of a fine
    # sampling are their s step apart (a chord is shorter than its arc by O(step³ κ²)).
    fine = plan.sample(0.001)
    chords = np.hypot(*np.diff(fine[:, 1:3], axis=0).T)
    np.testing.assert_allclose(chords, np.diff(fine[:, 0]), rtol=0, atol=2e-6)
    with pytest.raises(c2path.Error) as e:
        plan.at(plan.length + 0.01)
    assert e.value.kind == "out-of-range"
    with pytest.raises(c2path.Error) as e:
        plan.at(math.nan)
    assert e.value.kind == "non-finite"
    with pytest.raises(c2path.Error) as e:
        plan.sample(0.0)
    assert e.value.kind == "out-of-range"


def test_row_order_is_top_down_unless_bottom_up():
    # 3 rows × 4 columns; only the top-left cell is occupied (image order).
    mask = np.zeros((3, 4), dtype=bool)
    mask[0, 0] = True
    top = c2path.OccupancyGrid.from_array(mask, 0.5, origin=(1.0, 2.0))
    assert (top.width, top.height, top.resolution, top.origin) == (4, 3, 0.5, (1.0, 2.0))
    codes = top.to_array()
    assert codes.dtype == np.uint8 and codes.shape == (3, 4)
    np.testing.assert_array_equal(codes, mask.astype(np.uint8))
    # The same array bottom-up puts the cell at the bottom-left: the grids are mirror images.
    bottom = c2path.OccupancyGrid.from_array(mask, 0.5, origin=(1.0, 2.0), bottom_up=True)
    np.testing.assert_array_equal(bottom.to_array(), mask[::-1].astype(np.uint8))
    np.testing.assert_array_equal(bottom.to_array(bottom_up=True), mask.astype(np.uint8))
    assert top != bottom
    # uint8 codes: 2 is unknown, and unknown blocks like occupied.
    codes = np.array([[0, 1, 2, 0]], dtype=np.uint8)
    np.testing.assert_array_equal(c2path.OccupancyGrid.from_array(codes, 1.0).to_array(), codes)


def test_row_order_decides_where_the_wall_is():
    """A wall in the top half of the array blocks a start in the top half of the world."""
    mask = np.zeros((40, 60), dtype=bool)  # 3 m × 2 m at 5 cm
    mask[:20, 28:32] = True  # the upper half of a wall at x ≈ 1.5 m
    planner = c2path.Planner(c2path.OccupancyGrid.from_array(mask, 0.05))
    low = planner.plan((0.5, 0.5, 0.0), (2.5, 0.5, 0.0))
    assert low.length == pytest.approx(2.0, abs=1e-6)  # straight under the wall
    flipped = c2path.Planner(c2path.OccupancyGrid.from_array(mask, 0.05, bottom_up=True))
    around = flipped.plan((0.5, 0.5, 0.0), (2.5, 0.5, 0.0))
    assert around.length > 2.2 and around.clearance["certified"]


def test_check_curve_measures_a_plan_as_the_planner_did(maze_planner, setting1):
    plan = maze_planner.plan(*setting1, method="reproduce")
    m = maze_planner.check_curve(plan.segments)
    assert m["length"] == plan.length and m["max_abs_curvature"] == plan.max_abs_curvature
    assert m["clearance"]["certified"] is False  # the paper's method cuts a wall here
    assert m["clearance"]["min_distance"] == plan.clearance["min_distance"]
    assert len(m["clearance"]["violations"]) == len(plan.clearance["violations"])
    # A straight segment through the maze's outer wall, as a Bezier with thirds as inner points.
    a, b = np.array([0.55, 7.925]), np.array([0.55, 9.0])
    line = np.array([[a, a + (b - a) / 3, a + 2 * (b - a) / 3, b]])
    hit = maze_planner.check_curve(line, robot_radius=0.1)
    assert hit["length"] == pytest.approx(1.075, abs=1e-9) and hit["max_abs_curvature"] == 0.0
    assert not hit["clearance"]["collision_free"] and hit["clearance"]["min_distance"] == 0.0
    with pytest.raises(c2path.Error) as e:
        maze_planner.check_curve(np.zeros((2, 3, 2)))
    assert e.value.kind == "input"
    broken = np.concatenate([line, line + 1.0])  # the second segment does not start at the first's end
    with pytest.raises(c2path.Error) as e:
        maze_planner.check_curve(broken)
    assert e.value.kind == "bad-anchors"
