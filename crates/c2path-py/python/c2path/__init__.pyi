"""Type stubs of c2path (the extension module c2path._c2path)."""

import os
from typing import Any, Iterable, Literal, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str
DEFAULT_RESOLUTION: float

Pose = Sequence[float]
"""(x, y, heading): metres, metres, radians."""

MethodName = Literal["raw", "regression", "reproduce", "safe"]

class Error(ValueError):
    """A c2path error. ``kind`` is the core's stable name of it (``Error::kind()``:
    ``"non-finite"``, ``"out-of-range"``, ``"outside-map"``, ``"start-equals-goal"``,
    ``"map-too-large"``, ``"empty-map"``, ``"bad-map"``, ``"unknown-method"``, …) or
    ``"input"`` for a malformed argument; ``end`` is ``"start"`` / ``"goal"`` when the error
    is about one end of the query."""

    kind: str
    end: Optional[Literal["start", "goal"]]
    index: int
    """Only on errors of ``Planner.plan_many``: the position of the failed query."""

class NoPathError(Error):
    """No path for a valid query: ``kind`` is ``"blocked"``, ``"in-collision"``,
    ``"no-path"`` or ``"curvature-bound"``."""

class OccupancyGrid:
    """Cells free, occupied or unknown (unknown counts as blocked), square cells of
    ``resolution`` metres, the map's bottom-left corner at world ``origin``."""

    @staticmethod
    def from_array(
        occupied: npt.NDArray[Union[np.bool_, np.uint8]],
        resolution: float,
        origin: Tuple[float, float] = (0.0, 0.0),
        *,
        bottom_up: bool = False,
        name: Optional[str] = None,
    ) -> "OccupancyGrid":
        """A grid from a C-contiguous 2-D array: bool (True occupied) or uint8 codes (0 free,
        1 occupied, 2 unknown). Row 0 is the top row of the map (image order) unless
        ``bottom_up=True`` (row 0 at world y = origin y, as in a ROS OccupancyGrid message)."""
    def to_array(self, *, bottom_up: bool = False) -> npt.NDArray[np.uint8]:
        """The cells as a (height, width) uint8 array of codes, in ``from_array``'s order."""
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def resolution(self) -> float: ...
    @property
    def origin(self) -> Tuple[float, float]: ...
    @property
    def name(self) -> str: ...
    def __eq__(self, other: object) -> bool: ...

def load_map(
    path: Union[str, "os.PathLike[str]"],
    resolution: Optional[float] = None,
    origin: Tuple[float, float] = (0.0, 0.0),
) -> OccupancyGrid:
    """A PNG / PGM image (``resolution`` m/px, default ``DEFAULT_RESOLUTION``), a ROS
    map_server ``.yaml`` or a MovingAI ``.map`` file, chosen by the extension."""

def defaults() -> dict[str, Any]:
    """The core's ``PlanOptions::default()``: the keywords of ``Planner.plan`` and their values."""

def methods() -> Tuple[str, ...]:
    """The smoothing methods, in the core's order."""

class Plan:
    """A planned path; arrays are float64 numpy arrays."""

    @property
    def length(self) -> float: ...
    @property
    def max_abs_curvature(self) -> float: ...
    @property
    def method(self) -> MethodName: ...
    @property
    def robot_radius(self) -> float: ...
    @property
    def spacing(self) -> float: ...
    @property
    def start(self) -> list[float]: ...
    @property
    def goal(self) -> list[float]: ...
    @property
    def waypoints(self) -> npt.NDArray[np.float64]:
        """Shape (n, 2)."""
    @property
    def anchors(self) -> npt.NDArray[np.float64]:
        """Shape (n, 2)."""
    @property
    def segments(self) -> npt.NDArray[np.float64]:
        """Shape (n, 4, 2): the control points of each cubic Bezier segment."""
    @property
    def samples(self) -> npt.NDArray[np.float64]:
        """Shape (n, 5): s, x, y, heading, curvature."""
    @property
    def clearance(self) -> dict[str, Any]: ...
    @property
    def safe(self) -> Optional[dict[str, Any]]: ...
    @property
    def turns(self) -> list[dict[str, Any]]: ...
    @property
    def profile(self) -> dict[str, Any]: ...
    @property
    def search(self) -> dict[str, Any]: ...
    @property
    def time_ms(self) -> float:
        """The core's planning time (ms)."""
    @property
    def map(self) -> str: ...
    def to_json(self) -> str:
        """The CLI's ``--json`` document."""
    def to_dict(self) -> dict[str, Any]:
        """``json.loads(self.to_json())``."""
    def sample(self, step: float) -> npt.NDArray[np.float64]:
        """Shape (n, 5), every ``step`` metres of arc length."""
    @overload
    def at(self, s: float) -> npt.NDArray[np.float64]: ...
    @overload
    def at(self, s: Union[Sequence[float], npt.NDArray[np.float64]]) -> npt.NDArray[np.float64]: ...

class Planner:
    """A map prepared for planning; thread-safe, planning releases the GIL."""

    def __init__(self, grid: OccupancyGrid) -> None: ...
    @property
    def grid(self) -> OccupancyGrid: ...
    def plan(
        self,
        start: Pose,
        goal: Pose,
        *,
        method: Optional[MethodName] = None,
        robot_radius: Optional[float] = None,
        cell_size: Optional[float] = None,
        spacing: Optional[float] = None,
        search: Optional[Literal["astar", "jps"]] = None,
        sample_step: Optional[float] = None,
        accuracy: Optional[float] = None,
        safety_margin: Optional[float] = None,
        max_refinements: Optional[int] = None,
        front_end: Optional[Literal["taut", "lattice"]] = None,
        end_turns: Optional[Literal["auto", "curve", "rotate"]] = None,
        max_curvature: Optional[float] = None,
        clearance: Optional[dict[str, Any]] = None,
        profile: Optional[dict[str, Any]] = None,
    ) -> Plan:
        """Plans from ``start`` to ``goal``; ``None`` is the core's default (``defaults()``)."""
    def check_curve(
        self,
        segments: npt.NDArray[np.float64],
        robot_radius: Optional[float] = None,
    ) -> dict[str, Any]:
        """Any curve as (n, 4, 2) Bezier control points, measured by the core: ``length``,
        ``max_abs_curvature`` (exact) and ``clearance`` (the certified check)."""
    def plan_many(
        self,
        queries: Iterable[Tuple[Pose, Pose]],
        *,
        threads: Optional[int] = None,
        return_errors: bool = False,
        **options: Any,
    ) -> list[Any]:
        """Plans every (start, goal) with the same options on ``threads`` threads."""
