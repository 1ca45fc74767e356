"""A ROS map_server map round trip, the package's shape (stubs, py.typed), and the options
being the core's."""

import ast
import inspect
import pathlib

import numpy as np

import c2path
from conftest import ROS_YAML, without_time


def test_ros_map_round_trips_through_arrays():
    grid = c2path.load_map(ROS_YAML)
    assert (grid.width, grid.height, grid.resolution, grid.origin) == (384, 384, 0.05, (-10.0, -10.0))
    assert grid.name == str(ROS_YAML)
    codes = grid.to_array()
    # The map has all three states (free floor, walls, unknown outside).
    assert set(np.unique(codes)) == {0, 1, 2}
    again = c2path.OccupancyGrid.from_array(codes, grid.resolution, grid.origin, name=grid.name)
    assert again == grid
    bottom = c2path.OccupancyGrid.from_array(
        np.ascontiguousarray(grid.to_array(bottom_up=True)), grid.resolution, grid.origin,
        bottom_up=True, name=grid.name)
    assert bottom == grid
    query = ((-2.0, -0.5, 0.0), (2.0, 0.5, 1.5))
    a = c2path.Planner(grid).plan(*query)
    b = c2path.Planner(again).plan(*query)
    assert without_time(a.to_dict()) == without_time(b.to_dict())
    assert a.clearance["certified"]


def test_plan_takes_every_core_option_as_a_keyword():
    params = inspect.signature(c2path.Planner.plan).parameters
    keywords = [n for n, p in params.items() if p.kind is p.KEYWORD_ONLY]
    assert sorted(keywords) == sorted(c2path.defaults())
    assert all(params[k].default is None for k in keywords)


def test_the_stubs_and_py_typed_ship_and_match():
    pkg = pathlib.Path(c2path.__file__).parent
    assert (pkg / "py.typed").exists()
    stub = ast.parse((pkg / "__init__.pyi").read_text())
    planner = next(n for n in stub.body if isinstance(n, ast.ClassDef) and n.name == "Planner")
    plan = next(n for n in planner.body if isinstance(n, ast.FunctionDef) and n.name == "plan")
    assert sorted(a.arg for a in plan.args.kwonlyargs) == sorted(c2path.defaults())
    classes = {n.name for n in stub.body if isinstance(n, ast.ClassDef)}
    assert {"Error", "NoPathError", "OccupancyGrid", "Plan", "Planner"} <= classes
    assert set(c2path.__all__) <= {n.name for n in stub.body if hasattr(n, "name")} | {
        t.id for n in stub.body if isinstance(n, ast.AnnAssign) for t in [n.target]}
    assert c2path.methods() == ("raw", "regression", "reproduce", "safe")
