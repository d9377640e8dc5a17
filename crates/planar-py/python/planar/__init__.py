"""planar: planar serial manipulators from Python.

Forward and inverse kinematics over NumPy batches, polar workspaces, and
timed, collision-free plans, with pictures for notebooks. Radians and the
robot file's length unit everywhere (files give degrees; the loaders
convert). See docs/python.md in the repository.

>>> import planar, numpy as np
>>> robot = planar.Robot.paper()
>>> robot.fk(np.zeros(5)).shape
(3,)
"""

from ._planar import (
    FAILED,
    OK,
    UNREACHABLE,
    IkResult,
    IkSolver,
    InvalidInputError,
    NoPathError,
    Plan,
    Robot,
    Scene,
    WorkspaceResult,
    __version__,
    plan,
    workspace,
)

__all__ = [
    "FAILED",
    "OK",
    "UNREACHABLE",
    "IkResult",
    "IkSolver",
    "InvalidInputError",
    "NoPathError",
    "Plan",
    "Robot",
    "Scene",
    "WorkspaceResult",
    "__version__",
    "plan",
    "workspace",
]
