"""Type stubs of the `planar` package (the extension module `planar._planar`).

Units: radians and the robot file's length unit everywhere; arrays are
float64 (ints and bools are converted, any strides accepted).
"""

from os import PathLike
from typing import Final, List, Literal, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

OK: Final[int]
"""Status code of a solved target (0)."""
UNREACHABLE: Final[int]
"""Status code of a target proven out of reach (1)."""
FAILED: Final[int]
"""Status code of a target not solved, or with a NaN or infinite value (2)."""

_Path = Union[str, "PathLike[str]"]
_Floats = npt.ArrayLike
_F64 = npt.NDArray[np.float64]

class InvalidInputError(ValueError):
    """Invalid input: a file, field, argument or array that planar refuses;
    the message names it, as the command line's does."""

class NoPathError(Exception):
    """A valid scene without a plan; the message says why and what to try."""

class Robot:
    """A planar serial manipulator (a robot file, docs/formats.md).

    Joint values are radians (revolute) or lengths (prismatic). Pickles;
    shows as SVG in a notebook."""

    @staticmethod
    def load(path: _Path) -> Robot:
        """Loads and validates a robot file (TOML); ``InvalidInputError``
        with the command line's message otherwise."""
    @staticmethod
    def from_toml(text: str) -> Robot:
        """A robot from the text of a robot file."""
    @staticmethod
    def paper() -> Robot:
        """The paper's five-joint robot (Table 1)."""
    @staticmethod
    def from_json(text: str, title: Optional[str] = None) -> Robot:
        """A robot from ``to_json``'s text (what pickles carry)."""
    @property
    def name(self) -> str: ...
    @property
    def n_joints(self) -> int:
        """The number of joints, n."""
    @property
    def max_reach(self) -> float:
        """The largest distance of the end point from the base."""
    @property
    def limits(self) -> _F64:
        """(n, 2) joint limits [min, max], internal units."""
    @property
    def revolute(self) -> npt.NDArray[np.bool_]:
        """(n,) which joints are revolute."""
    def mid_configuration(self) -> _F64:
        """(n,) the midpoints of the joint limits."""
    def fk(self, q: _Floats) -> _F64:
        """End pose [x, y, phi] of q (n,) -> (3,), or (N, n) -> (N, 3);
        phi in radians, wrapped into (-pi, pi]."""
    def joint_centres(self, q: _Floats) -> _F64:
        """(n + 1, 2) joint centres of one joint vector (n,)."""
    def svg(self, q: Optional[_Floats] = None) -> str:
        """The picture of ``planar render ROBOT [--q]``."""
    def _repr_svg_(self) -> str: ...
    def to_json(self) -> str:
        """The model as JSON, internal units (exact)."""

class IkResult:
    """Answers of ``IkSolver.solve``."""

    status: npt.NDArray[np.uint8]
    """(N,) codes: OK, UNREACHABLE or FAILED (0-d for a single target)."""
    q: _F64
    """(N, n) joint vectors, internal units; NaN where not OK."""
    @property
    def ok(self) -> npt.NDArray[np.bool_]:
        """``status == OK``."""
    def __len__(self) -> int: ...

class IkSolver:
    """The inverse kinematics of one robot (the paper's vector-projection
    method); batches run with the GIL released on all cores, answers in
    input order."""

    def __init__(self, robot: Robot) -> None: ...
    @property
    def robot(self) -> Robot: ...
    def solve(
        self,
        targets: _Floats,
        position_only: bool = False,
        seed: Optional[_Floats] = None,
    ) -> IkResult:
        """Solves (N, 3) poses [x, y, phi] or (N, 2) positions [x, y]; seed
        (n,) or (N, n) prefers the solution nearest it. NaN targets are
        FAILED; wrong shapes raise ``InvalidInputError``."""

class WorkspaceResult:
    """The polar workspace on equally spaced rays."""

    alpha: _F64
    """(rays,) ray angles, radians."""
    intervals: List[_F64]
    """Per ray, a (k, 2) array of reachable radii [r_min, r_max]."""
    witnesses: List[_F64]
    """Per ray, a (k, 2, n) array of joint vectors reaching the ends."""
    area: float
    orientation: Optional[float]

def workspace(robot: Robot, rays: int = 360, orientation: Optional[float] = None) -> WorkspaceResult:
    """The polar workspace (Section 3); ``orientation`` (radians) fixes the
    end orientation."""

class Scene:
    """A planning task: a robot, obstacles with a safety distance, a start and
    a goal (a scene file). Pickles with its robot embedded; shows as SVG."""

    @staticmethod
    def load(path: _Path) -> Scene: ...
    @staticmethod
    def from_toml(text: str, base_dir: Optional[_Path] = None) -> Scene: ...
    @staticmethod
    def from_json(text: str, title: Optional[str] = None) -> Scene: ...
    @property
    def robot(self) -> Robot: ...
    @property
    def start(self) -> _F64: ...
    @property
    def goal(self) -> Tuple[Literal["pose", "position", "q"], _F64]: ...
    @property
    def safety_distance(self) -> float: ...
    @property
    def obstacles(self) -> List[_F64]: ...
    def svg(self) -> str: ...
    def _repr_svg_(self) -> str: ...
    def to_json(self) -> str: ...

class Plan:
    """A timed, collision-free motion: waypoints, trajectory and path."""

    @property
    def duration(self) -> float:
        """Seconds."""
    @property
    def t(self) -> _F64:
        """(N,) waypoint times, seconds."""
    @property
    def q(self) -> _F64:
        """(N, n) waypoint joint vectors."""
    @property
    def qd(self) -> _F64:
        """(N, n) waypoint joint velocities, per second."""
    @property
    def path(self) -> _F64:
        """(m, n) the geometric path's vertices."""
    @property
    def stage(self) -> str: ...
    @property
    def elapsed(self) -> float: ...
    def sample(self, dt: float) -> Tuple[_F64, _F64, _F64, _F64]:
        """(t, q, qd, qdd) of the continuous trajectory every dt seconds."""
    def svg(self) -> str:
        """The picture of ``planar render SCENE --plan``."""
    def _repr_svg_(self) -> str: ...
    def animate(self, path: Optional[_Path] = None) -> str:
        """The animated SVG of ``planar render SCENE --plan --animate``."""
    def to_json(self) -> str:
        """The plan as ``planar plan`` writes it (file units)."""
    def __len__(self) -> int: ...

def plan(
    scene: Scene,
    seed: int = 1,
    timeout: float = 5.0,
    method: Literal["full", "paper", "rrt", "astar"] = "full",
) -> Plan:
    """Plans a timed motion from the scene's start to its goal;
    ``NoPathError`` when there is none, ``InvalidInputError`` for a bad
    argument, ``RuntimeError`` for an internal error (a bug)."""
