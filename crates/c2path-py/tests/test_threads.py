"""Thread safety: a batch on several threads, and Python threads sharing one planner, give the
sequential plans exactly."""

from concurrent.futures import ThreadPoolExecutor

import pytest

import c2path
from conftest import maze_settings, radians, without_time

QUERIES = [
    ((0.55, 7.925, 0.0), (9.5, 0.575, -90.0)),
    ((0.55, 0.575, 0.0), (9.5, 7.925, 0.0)),
    ((0.55, 0.575, 90.0), (0.55, 7.925, 0.0)),
    ((9.5, 0.575, 180.0), (0.55, 7.925, -90.0)),
    ((4.5, 4.0, 0.0), (7.5, 6.0, 45.0)),
    ((0.55, 7.925, 0.0), (9.5, 0.575, -90.0)),  # a repeat: the lattice cache is shared
]


def queries():
    return [(radians(s), radians(g)) for s, g in QUERIES]


def same(a, b):
    return [without_time(p.to_dict()) for p in a] == [without_time(p.to_dict()) for p in b]


@pytest.mark.parametrize("method", ["safe", "reproduce"])
def test_plan_many_equals_sequential_plans(maze, method):
    qs = queries()
    sequential = [c2path.Planner(maze).plan(s, g, method=method) for s, g in qs]
    batch = c2path.Planner(maze).plan_many(qs, threads=3, method=method)
    assert len(batch) == len(qs) and same(batch, sequential)
    assert same(c2path.Planner(maze).plan_many(qs, method=method), sequential)
    assert c2path.Planner(maze).plan_many([], threads=2) == []


def test_python_threads_share_one_planner(maze_planner):
    qs = queries() * 2
    sequential = [maze_planner.plan(s, g) for s, g in qs]
    with ThreadPoolExecutor(max_workers=4) as pool:
        threaded = list(pool.map(lambda q: maze_planner.plan(*q), qs))
    assert same(threaded, sequential)


def test_a_failed_query_in_a_batch(maze_planner):
    qs = queries()[:2] + [((0.55, 7.925, 0.0), (0.0, 0.0, 0.0))] + queries()[2:3]
    with pytest.raises(c2path.Error) as e:
        maze_planner.plan_many(qs, threads=2)
    assert e.value.index == 2 and e.value.kind == "in-collision"
    mixed = maze_planner.plan_many(qs, threads=2, return_errors=True)
    assert [type(x).__name__ for x in mixed] == ["Plan", "Plan", "NoPathError", "Plan"]
    assert without_time(mixed[3].to_dict()) == without_time(maze_planner.plan(*qs[3]).to_dict())
    with pytest.raises(c2path.Error) as e:
        maze_planner.plan_many(qs, threads=0)
    assert e.value.kind == "input"
    settings = maze_settings()
    assert len(settings) == 2


def test_planning_releases_the_gil(maze_planner):
    """While a worker thread is inside plan_many, the main thread keeps running Python code:
    with the GIL held it could not run a single bytecode until the call returned."""
    import threading
    import time

    span = {}

    def work():
        span["t0"] = time.perf_counter()
        maze_planner.plan_many(queries() * 4, threads=1)
        span["t1"] = time.perf_counter()

    worker = threading.Thread(target=work)
    ticks = []
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
    worker.join()
    t0, t1 = span["t0"], span["t1"]
    inside = [t for t in ticks if t0 < t < t1]
    assert t1 - t0 > 0.005
    # Ticks cover the call: no gap longer than a few switch intervals.
    gaps = [b - a for a, b in zip(inside, inside[1:])]
    assert len(inside) > 100 and max(gaps) < 0.5 * (t1 - t0), (len(inside), max(gaps), t1 - t0)
