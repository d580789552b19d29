"""hexapod: terrain-aware control for 18-DOF hexapod robots.

An implementation of Zangrandi, Arrigoni and Braghin, *Control of a Hexapod Robot
Considering Terrain Interaction* (arXiv:2112.10206) on the PhantomX AX Metal Hexapod
Mark II, with a Rust core and numpy in and out.

Conventions (the same in every function):

- SI units: metres, radians, seconds, N·m; arrays are float64.
- Body frame: x forward, y left, z up. World z up, gravity -9.81 m/s² along z.
- Legs in the order ``LEGS = ("lf", "lm", "lr", "rf", "rm", "rr")`` (indices 0..5); a leg
  argument is a name (any case) or an index. Joints per leg ``JOINTS = ("coxa", "femur",
  "tibia")`` with angles (θ, φ, ψ); 18-vectors are leg-major, the same numbers as a
  (6, 3) array.
- Joint zero and sign as in the paper's FK (38)-(40): femur horizontal and tibia in line at
  zero, positive φ and ψ turn the leg down.
- Vectorised functions take one item or a batch along a leading axis: ``leg_fk`` takes
  joints of shape (3,) or (N, 3) and returns feet of the same shape.

Errors: bad arguments (shape, dtype, unknown leg, non-finite angle) raise ``ValueError`` or
``TypeError``; failures of the robot to do what was asked raise a ``HexapodError``
(``IkError`` and its subclasses, ``ModelError``, ``ScenarioError``, ``SimulationError``,
``ServoError``, ...); a bug in the native code raises ``InternalError`` (a ``RuntimeError``,
deliberately outside ``HexapodError``).

The simulator is ``Simulation.from_scenario(path_or_dict)`` (``step``, ``run``, ``state``,
``metrics``, MCAP ``log=``); parameter sweeps are ``sweep(spec, out, backend="local"|"ray")``
(one row of metrics per run, resumable); the Dynamixel bus and its emulator are in
``hexapod.dxl``.

Example::

    >>> import hexapod
    >>> robot = hexapod.Robot()                     # the PhantomX Mark II
    >>> q = robot.neutral_joints()                  # (6, 3) rad
    >>> feet = robot.fk(q)                          # (6, 3) m, body frame
    >>> bool(abs(feet - robot.neutral_feet()).max() < 1e-12)
    True
"""

from __future__ import annotations

from typing import Literal, Optional

import numpy as np
import numpy.typing as npt

from . import dxl
from ._hexapod import (
    JOINTS,
    LEGS,
    Boxes,
    Controller,
    ControllerError,
    DynamicsError,
    FitReport,
    Flat,
    HeightGrid,
    HexapodError,
    IkError,
    InternalError,
    JointLimitError,
    Metrics,
    ModelError,
    NonFiniteError,
    OutOfReachError,
    Ramp,
    Robot,
    ScenarioError,
    ServoChecksumError,
    ServoError,
    ServoStatusError,
    ServoTimeoutError,
    SimState,
    Simulation,
    SimulationError,
    Sine,
    SingularError,
    Steps,
    SweepError,
    SweepPlan,
    Terrain,
    TerrainError,
    TerrainFit,
    __version__,
    sweep_run,
)
from ._sweep import sweep

__all__ = [
    "JOINTS",
    "LEGS",
    "Boxes",
    "Controller",
    "ControllerError",
    "DynamicsError",
    "FitReport",
    "Flat",
    "HeightGrid",
    "HexapodError",
    "IkError",
    "InternalError",
    "JointLimitError",
    "Metrics",
    "ModelError",
    "NonFiniteError",
    "OutOfReachError",
    "Ramp",
    "Robot",
    "ScenarioError",
    "ServoChecksumError",
    "ServoError",
    "ServoStatusError",
    "ServoTimeoutError",
    "SimState",
    "Simulation",
    "SimulationError",
    "Sine",
    "SingularError",
    "Steps",
    "SweepError",
    "SweepPlan",
    "Terrain",
    "TerrainError",
    "TerrainFit",
    "__version__",
    "dxl",
    "fk",
    "ik",
    "leg_fk",
    "leg_ik",
    "leg_jacobian",
    "sweep",
    "sweep_run",
]

#: The robot the module-level functions use when none is given: the PhantomX Mark II.
_PHANTOMX = Robot()


def _robot(robot: Optional[Robot]) -> Robot:
    return _PHANTOMX if robot is None else robot


def leg_fk(
    leg: str | int, joints: npt.ArrayLike, *, robot: Optional[Robot] = None
) -> npt.NDArray[np.float64]:
    """Foot position (body frame, m) of ``leg`` for joints (3,) or (N, 3) (rad).

    ``robot`` defaults to the PhantomX Mark II. See :meth:`Robot.leg_fk`.
    """
    return _robot(robot).leg_fk(leg, joints)


def leg_ik(
    leg: str | int,
    foot: npt.ArrayLike,
    *,
    errors: Literal["raise", "nan"] = "raise",
    robot: Optional[Robot] = None,
) -> npt.NDArray[np.float64]:
    """Joint angles (rad) putting the foot of ``leg`` at ``foot`` (3,) or (N, 3) (m).

    ``robot`` defaults to the PhantomX Mark II. See :meth:`Robot.leg_ik`.
    """
    return _robot(robot).leg_ik(leg, foot, errors=errors)


def leg_jacobian(
    leg: str | int, joints: npt.ArrayLike, *, robot: Optional[Robot] = None
) -> npt.NDArray[np.float64]:
    """Body-frame foot Jacobian (3, 3) or (N, 3, 3) (m/rad) of ``leg`` at ``joints``.

    ``robot`` defaults to the PhantomX Mark II. See :meth:`Robot.leg_jacobian`.
    """
    return _robot(robot).leg_jacobian(leg, joints)


def fk(joints: npt.ArrayLike, *, robot: Optional[Robot] = None) -> npt.NDArray[np.float64]:
    """The six feet (6, 3) or (N, 6, 3) (body frame, m) for 18 joint angles (rad).

    ``robot`` defaults to the PhantomX Mark II. See :meth:`Robot.fk`.
    """
    return _robot(robot).fk(joints)


def ik(
    feet: npt.ArrayLike,
    *,
    errors: Literal["raise", "nan"] = "raise",
    robot: Optional[Robot] = None,
) -> npt.NDArray[np.float64]:
    """Joint angles (6, 3) or (N, 6, 3) (rad) for the six feet (body frame, m).

    ``robot`` defaults to the PhantomX Mark II. See :meth:`Robot.ik`.
    """
    return _robot(robot).ik(feet, errors=errors)
