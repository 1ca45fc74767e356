"""The package's plans are the CLI's: the same JSON document, key for key and number for
number (only the measured time differs), for every method and for a ROS map."""

import json

import pytest

import c2path
from conftest import MAZE, ROS_YAML, maze_settings, radians, run_cli, without_time


@pytest.mark.parametrize("method", c2path.methods())
@pytest.mark.parametrize("setting", [0, 1])
def test_every_method_plans_what_the_cli_plans(maze_planner, method, setting):
    s = maze_settings()[setting]
    cli = run_cli(MAZE, s["start"], s["goal"], "--method", method)
    plan = maze_planner.plan(radians(s["start"]), radians(s["goal"]), method=method)
    assert plan.map == cli["map"] == str(MAZE)
    assert without_time(plan.to_dict()) == without_time(cli)
    # to_json is the same document as text, keys sorted as the CLI writes them.
    assert list(json.loads(plan.to_json()).keys()) == list(cli.keys())
    assert plan.to_dict()["time_ms"] == plan.time_ms > 0


def test_options_reach_the_core_as_the_cli_flags_do(maze_planner, setting1):
    s = maze_settings()[0]
    cli = run_cli(
        MAZE, s["start"], s["goal"],
        "--method", "reproduce", "--robot-radius", "0.25", "--spacing", "0.8",
        "--sample-step", "0.05", "--end-turns", "rotate", "--max-speed", "0.4",
    )
    plan = maze_planner.plan(
        *setting1, method="reproduce", robot_radius=0.25, spacing=0.8,
        sample_step=0.05, end_turns="rotate", profile={"max_speed": 0.4},
    )
    assert without_time(plan.to_dict()) == without_time(cli)


def test_a_ros_map_plans_what_the_cli_plans():
    grid = c2path.load_map(ROS_YAML)
    start, goal = (-2.0, -0.5, 0.0), (2.0, 0.5, 90.0)
    cli = run_cli(ROS_YAML, start, goal)
    plan = c2path.Planner(grid).plan(radians(start), radians(goal))
    assert without_time(plan.to_dict()) == without_time(cli)
    assert plan.clearance["certified"]
