# Stubs of the native module hexapod._hexapod (crates/hexapod-py/src/). Checked against the
# built module by `python -m mypy.stubtest hexapod._hexapod` (scripts/py-test.sh).
# One section per area, in the order of src/lib.rs; keep each in step with its Rust file.

from os import PathLike
from pathlib import Path
from collections.abc import Iterable, Mapping, Sequence
from typing import Any, ClassVar, Final, Literal, final, overload

from typing_extensions import disjoint_base

import numpy as np
import numpy.typing as npt

__all__ = [
    "__version__",
    "HexapodError",
    "IkError",
    "OutOfReachError",
    "JointLimitError",
    "SingularError",
    "NonFiniteError",
    "ModelError",
    "TerrainError",
    "DynamicsError",
    "ControllerError",
    "ScenarioError",
    "SimulationError",
    "SweepError",
    "ServoError",
    "ServoTimeoutError",
    "ServoChecksumError",
    "ServoStatusError",
    "InternalError",
    "_debug_panic",
    "Robot",
    "LEGS",
    "JOINTS",
    "Terrain",
    "Flat",
    "Ramp",
    "Sine",
    "Steps",
    "Boxes",
    "HeightGrid",
    "TerrainFit",
    "FitReport",
    "Controller",
    "Simulation",
    "SimState",
    "Metrics",
    "SweepPlan",
    "sweep_run",
    "Bus",
    "Emulator",
]

__version__: Final[str]

_Array = npt.NDArray[np.float64]
_Leg = str | int
_OnError = Literal["raise", "nan"]

# --- errors (src/errors.rs) -------------------------------------------------------------

class HexapodError(Exception):
    """Base class of the errors raised when the robot cannot do what was asked."""

class IkError(HexapodError, ValueError):
    """A foot target has no joint solution (eqs (2)-(7))."""

    leg: str
    """The leg, "lf" .. "rr"."""
    target: tuple[float, float, float]
    """The foot target (body frame, m)."""
    index: int | None
    """The row of a batched call, else None."""

class OutOfReachError(IkError):
    """The target is outside the reachable shell of femur and tibia."""

    distance: float
    """Femur joint to target, im of eq (4) (m)."""
    min: float
    """Smallest reachable distance |l_f - l_t| (m)."""
    max: float
    """Largest reachable distance l_f + l_t (m)."""

class JointLimitError(IkError):
    """The solution exists but a joint would leave its limits."""

    joint: str
    """"coxa", "femur" or "tibia"."""
    value: float
    """The angle the solution needs (rad)."""
    lower: float
    """Lower limit (rad)."""
    upper: float
    """Upper limit (rad)."""

class SingularError(IkError):
    """The target lies on the coxa axis, where the coxa angle is undefined."""

    radius: float
    """Horizontal distance of the target from the coxa axis (m)."""

class NonFiniteError(IkError):
    """The target has a NaN or infinite coordinate."""

class ModelError(HexapodError, ValueError):
    """A robot description (URDF, stance) was rejected."""

class TerrainError(HexapodError, ValueError):
    """A terrain parameter or heightmap file was rejected."""

    parameter: str | None
    """The offending parameter's name, or None."""
    value: float | None
    """Its value, or None."""
    path: str | None
    """The heightmap file, or None."""

class DynamicsError(HexapodError, ValueError):
    """The dynamic model cannot evaluate eq (53) for this state or stance."""

    kind: str
    """As in the CLI's JSON: "non_finite", "too_few_stance_legs", "degenerate_support", ..."""
    # The numbers of the failure, present for the kinds named.
    field: str
    """non_finite, overflow: the state field ("joints.qd", ...); invalid_compliance: the input
    ("stiffness", "deflection.<leg>", "commanded"); missing_input: the missing input."""
    index: int
    """non_finite: the index in that field."""
    value: float
    """non_finite: the offending value."""
    stance_legs: int
    """too_few_stance_legs: how many legs were in stance."""
    pivot: float
    """degenerate_support: the relative pivot of A_c^T A_c."""
    tolerance: float
    """degenerate_support: the pivot tolerance."""
    leg: str
    """singular_leg: the leg."""
    det: float
    """singular_leg: |det B_c,l| (m^3)."""
    model: str
    """missing_input: the stance-force model that needs the input ("deflection")."""
    rot_y: float
    """gimbal_lock: the body pitch (rad)."""

class ControllerError(HexapodError, ValueError):
    """The controller rejected a tick or its setup (time step, command, start, stance)."""

class ScenarioError(HexapodError, ValueError):
    """A scenario (TOML file or dict) was rejected; the message names the field."""

    kind: Literal["parse", "invalid", "terrain"]
    field: str | None
    """The dotted field path, e.g. "command.vx" (a file's parse errors: the key alone, or None)."""
    value: str | None
    """The offending value as text."""
    path: str
    """The scenario file, or "<dict>"."""

class SimulationError(HexapodError):
    """A simulated run failed (controller, physics or log); the log has been finished."""

    part: Literal["controller", "platform", "sim", "log"]
    time: float | None
    """Run time of the failure (s)."""

class SweepError(HexapodError, ValueError):
    """A sweep spec or its rows file was rejected, naming the field."""

    kind: Literal["spec", "scenario", "rows"]

class ServoError(HexapodError, OSError):
    """A Dynamixel bus transaction failed, naming the servo."""

    id: int
    """The servo addressed (254 for broadcast)."""
    kind: Literal["timeout", "checksum", "status", "wrong_id", "reply_length", "no_reply_expected", "io"]

class ServoTimeoutError(ServoError, TimeoutError):
    """No (complete) reply within the reply timeout, on every attempt."""

    timeout: float
    """The per-attempt timeout (s)."""
    attempts: int

class ServoChecksumError(ServoError):
    """Replies failed their checksum (noise, or two servos with one ID)."""

class ServoStatusError(ServoError):
    """The servo refused the instruction (range, checksum or instruction bit)."""

    refusals: tuple[str, ...]
    alarms: tuple[str, ...]

class InternalError(RuntimeError):
    """A bug in hexapod: the native code panicked."""

def _debug_panic(message: str, *, detached: bool = False) -> None: ...

# --- robot (src/robot.rs) ---------------------------------------------------------------

LEGS: Final[tuple[str, str, str, str, str, str]]
JOINTS: Final[tuple[str, str, str]]

@final
class Robot:
    """The robot: six legs, the body inertia and the neutral stance (SI units)."""

    __hash__: ClassVar[None]  # type: ignore[assignment]  # compared by value, immutable, unhashable
    def __init__(self) -> None: ...
    @staticmethod
    def from_urdf(
        path: str | PathLike[str], *, max_bytes: int | None = None, max_depth: int | None = None
    ) -> Robot: ...
    @staticmethod
    def from_urdf_string(text: str, *, max_bytes: int | None = None, max_depth: int | None = None) -> Robot: ...
    def with_stance(
        self, *, foot_radius: float | None = None, body_height: float | None = None
    ) -> Robot: ...
    @property
    def legs(self) -> tuple[str, ...]: ...
    @property
    def shoulders(self) -> _Array: ...
    @property
    def mount_angles(self) -> _Array: ...
    @property
    def link_lengths(self) -> _Array: ...
    @property
    def reach(self) -> _Array: ...
    @property
    def lower_limits(self) -> _Array: ...
    @property
    def upper_limits(self) -> _Array: ...
    @property
    def velocity_limits(self) -> _Array: ...
    @property
    def effort_limits(self) -> _Array: ...
    @property
    def body_mass(self) -> float: ...
    @property
    def body_com(self) -> _Array: ...
    @property
    def body_inertia(self) -> _Array: ...
    @property
    def link_masses(self) -> _Array: ...
    @property
    def link_coms(self) -> _Array: ...
    @property
    def link_inertias(self) -> _Array: ...
    @property
    def total_mass(self) -> float: ...
    @property
    def foot_radius(self) -> float: ...
    @property
    def body_height(self) -> float: ...
    def neutral_feet(self) -> _Array: ...
    def neutral_joints(self) -> _Array: ...

    # --- kinematics (src/kinematics.rs) ---------------------------------------------------

    def leg_fk(self, leg: _Leg, joints: npt.ArrayLike) -> _Array: ...
    def leg_ik(self, leg: _Leg, foot: npt.ArrayLike, *, errors: _OnError = "raise") -> _Array: ...
    def leg_jacobian(self, leg: _Leg, joints: npt.ArrayLike) -> _Array: ...
    def leg_frames(self, leg: _Leg, joints: npt.ArrayLike) -> _Array: ...
    def fk(self, joints: npt.ArrayLike) -> _Array: ...
    def ik(self, feet: npt.ArrayLike, *, errors: _OnError = "raise") -> _Array: ...

    # --- dynamics (src/dynamics.rs) -------------------------------------------------------

    def torques(
        self,
        body_q: npt.ArrayLike,
        body_qd: npt.ArrayLike,
        body_qdd: npt.ArrayLike,
        q: npt.ArrayLike,
        qd: npt.ArrayLike,
        qdd: npt.ArrayLike,
        stance: Iterable[bool | np.bool_],
        *,
        stance_forces: Literal["paper", "compliant", "deflection"] = "paper",
        commanded: npt.ArrayLike | None = None,
        touchdown: Sequence[npt.ArrayLike | None] | None = None,
        stiffness: npt.ArrayLike | None = None,
    ) -> dict[str, _Array]: ...
    def touchdown(
        self,
        body_q: npt.ArrayLike,
        body_qd: npt.ArrayLike,
        body_qdd: npt.ArrayLike,
        q: npt.ArrayLike,
        qd: npt.ArrayLike,
        qdd: npt.ArrayLike,
        stance: Iterable[bool | np.bool_],
        leg: _Leg,
        *,
        stance_forces: Literal["paper", "compliant", "deflection"] = "paper",
        commanded: npt.ArrayLike | None = None,
        touchdown: Sequence[npt.ArrayLike | None] | None = None,
        stiffness: npt.ArrayLike | None = None,
    ) -> dict[str, _Array]: ...

# --- terrain (src/terrain.rs) -----------------------------------------------------------

_RowOrder = Literal["first_row_max_y", "first_row_min_y"]

@disjoint_base
class Terrain:
    """A terrain: the ground height h(x, y) over the world plane (z up), in metres."""

    @overload
    def height(self, x: float, y: float) -> float: ...
    @overload
    def height(self, x: npt.ArrayLike, y: npt.ArrayLike) -> float | _Array: ...
    def gradient(self, x: npt.ArrayLike, y: npt.ArrayLike) -> _Array: ...
    def normal(self, x: npt.ArrayLike, y: npt.ArrayLike) -> _Array: ...

@final
class Flat(Terrain):
    """Flat ground at ``height`` (m)."""

    def __new__(cls, height: float = 0.0) -> Flat: ...

@final
class Ramp(Terrain):
    """Flat at ``base`` up to a start line, then rising at ``angle`` along ``direction``."""

    def __new__(
        cls,
        angle: float,
        start: tuple[float, float] = ...,
        direction: float = 0.0,
        base: float = 0.0,
    ) -> Ramp: ...

@final
class Sine(Terrain):
    """h = A·(sin(x/λ) + cos(y/λ)), the paper's Fig. 6 terrain."""

    def __new__(cls, amplitude: float = 0.05, wavelength: float = 0.1) -> Sine: ...

@final
class Steps(Terrain):
    """A staircase of ``count`` risers of ``rise`` and treads of ``run`` (m)."""

    def __new__(
        cls,
        rise: float,
        run: float,
        count: int,
        start: tuple[float, float] = ...,
        direction: float = 0.0,
        base: float = 0.0,
    ) -> Steps: ...

@final
class Boxes(Terrain):
    """Rectangular blocks (or pits) on a base plane at ``base`` (m)."""

    def __new__(cls, blocks: Iterable[Mapping[str, Any]], base: float = 0.0) -> Boxes: ...

@final
class HeightGrid(Terrain):
    """Heights on a regular grid (rows along y, columns along x), interpolated bilinearly."""

    def __new__(
        cls, heights: npt.ArrayLike, resolution: float, origin: tuple[float, float] = ...
    ) -> HeightGrid: ...
    @staticmethod
    def from_csv(
        path: str | PathLike[str],
        resolution: float,
        *,
        origin: tuple[float, float] = ...,
        height_scale: float = 1.0,
        height_offset: float = 0.0,
        row_order: _RowOrder = "first_row_max_y",
    ) -> HeightGrid: ...
    @staticmethod
    def from_png(
        path: str | PathLike[str],
        resolution: float,
        *,
        origin: tuple[float, float] = ...,
        height_scale: float = 1.0,
        height_offset: float = 0.0,
        row_order: _RowOrder = "first_row_max_y",
    ) -> HeightGrid: ...
    @property
    def heights(self) -> _Array: ...
    @property
    def resolution(self) -> float: ...
    @property
    def origin(self) -> tuple[float, float]: ...

# --- terrain fit (src/terrain_fit.rs) ---------------------------------------------------

_FitMode = Literal["full", "height_only", "off"]
_Solver = Literal["fast", "paper"]

@final
class FitReport:
    """The result of one TerrainFit.solve: the Q_ter to use and how the solve went."""

    @property
    def dz(self) -> float: ...
    @property
    def alpha(self) -> float: ...
    @property
    def beta(self) -> float: ...
    @property
    def pose(self) -> tuple[float, float, float]: ...
    @property
    def solved(self) -> tuple[float, float, float]: ...
    @property
    def q_ter(self) -> _Array: ...
    @property
    def tilt(self) -> float: ...
    @property
    def iterations(self) -> int: ...
    @property
    def cost(self) -> float: ...
    @property
    def start_cost(self) -> float: ...
    @property
    def status(self) -> Literal["converged", "max_iterations", "non_finite", "cost_increased"]: ...
    @property
    def converged(self) -> bool: ...

@final
class TerrainFit:
    """The terrain fit of a robot: Q_ter (dz, alpha, beta) over a terrain, warm-started."""

    def __new__(
        cls,
        robot: Robot | None = None,
        *,
        mode: _FitMode = "full",
        solver: _Solver = "fast",
        params: dict[str, float | int | bool] | None = None,
    ) -> TerrainFit: ...
    def solve(self, terrain: Terrain, x: float, y: float, yaw: float, height: float) -> FitReport: ...
    def solve_path(self, terrain: Terrain, poses: npt.ArrayLike) -> dict[str, _Array]: ...
    def cost(
        self,
        terrain: Terrain,
        x: float,
        y: float,
        yaw: float,
        height: float,
        dz: float,
        alpha: float,
        beta: float,
    ) -> float: ...
    def reset(self, dz: float = 0.0, alpha: float = 0.0, beta: float = 0.0) -> None: ...
    @property
    def pose(self) -> tuple[float, float, float]: ...
    @property
    def mode(self) -> _FitMode: ...
    @mode.setter
    def mode(self, mode: _FitMode) -> None: ...
    @property
    def solver(self) -> _Solver: ...

# --- controller (src/controller.rs) -----------------------------------------------------

@final
class Controller:
    """The kinematic controller of a robot on a terrain, with its per-tick state."""

    def __new__(
        cls,
        robot: Robot | None = None,
        terrain: Terrain | None = None,
        *,
        start: tuple[float, float] = ...,
        command: dict[str, Any] | None = None,
        terrain_fit: _FitMode | TerrainFit | None = None,
        touchdown: bool | Mapping[str, float | bool | str] | None = None,
    ) -> Controller: ...
    def tick(
        self,
        command: dict[str, Any],
        dt: float,
        *,
        feedback: dict[str, Any] | None = None,
    ) -> _Array: ...
    @property
    def time(self) -> float: ...
    @property
    def joints(self) -> _Array: ...
    @property
    def phases(self) -> tuple[str, ...]: ...
    @property
    def swing_progress(self) -> _Array: ...
    @property
    def twist(self) -> tuple[float, float, float]: ...
    @property
    def model_torques(self) -> _Array | None: ...
    @property
    def fit_report(self) -> FitReport: ...
    @property
    def touchdown_states(self) -> tuple[str, ...]: ...
    @property
    def touching(self) -> tuple[bool, ...]: ...
    @property
    def touchdown_counts(self) -> dict[str, int]: ...
    @property
    def ground_offset(self) -> float: ...
    @property
    def ground_shift(self) -> _Array: ...
    @property
    def ground_yaw(self) -> float: ...
    @property
    def waiting(self) -> bool: ...
    @property
    def time_behind(self) -> float: ...
    @property
    def ik_errors(self) -> dict[str, str]: ...

# --- simulation (src/simulation.rs) -----------------------------------------------------

@final
class Metrics:
    """The summary of a run (the metrics of `hexapod sim --json`), SI units."""

    @property
    def duration(self) -> float: ...
    @property
    def distance(self) -> float: ...
    @property
    def commanded_distance(self) -> float: ...
    @property
    def distance_ratio(self) -> float: ...
    @property
    def roll_rms(self) -> float: ...
    @property
    def roll_max(self) -> float: ...
    @property
    def pitch_rms(self) -> float: ...
    @property
    def pitch_max(self) -> float: ...
    @property
    def tilt_max(self) -> float: ...
    @property
    def height_error_rms(self) -> float: ...
    @property
    def height_error_max(self) -> float: ...
    @property
    def foot_slip(self) -> float: ...
    @property
    def falls(self) -> int: ...
    @property
    def hanging_legs(self) -> int: ...
    @property
    def oversteps(self) -> int: ...
    @property
    def touchdowns(self) -> int: ...
    @property
    def ik_failures(self) -> int: ...
    @property
    def fit_failures(self) -> int: ...
    @property
    def real_time_factor(self) -> float: ...
    def to_dict(self) -> dict[str, float | int]: ...

@final
class SimState:
    """The state of the simulated robot after a control tick (world frame, SI units)."""

    @property
    def time(self) -> float: ...
    @property
    def ticks(self) -> int: ...
    @property
    def body(self) -> _Array: ...
    @property
    def planned_body(self) -> _Array: ...
    @property
    def commanded(self) -> _Array: ...
    @property
    def measured(self) -> _Array: ...
    @property
    def velocity(self) -> _Array: ...
    @property
    def load(self) -> _Array: ...
    @property
    def model_torque(self) -> _Array | None: ...
    @property
    def motor_torque(self) -> _Array: ...
    @property
    def feet(self) -> _Array: ...
    @property
    def contact(self) -> npt.NDArray[np.bool_]: ...
    @property
    def body_contact(self) -> bool: ...
    @property
    def phases(self) -> tuple[str, ...]: ...
    @property
    def swing_progress(self) -> _Array: ...

@final
class Simulation:
    """A simulated run of a scenario (the run of `hexapod sim`), tick by tick or to the end."""

    @staticmethod
    def from_scenario(
        scenario: str | PathLike[str] | dict[str, Any],
        *,
        seed: int | None = None,
        log: str | PathLike[str] | None = None,
    ) -> Simulation: ...
    def step(self, n: int = 1) -> int: ...
    def run(self) -> Metrics: ...
    def close(self) -> None: ...
    def __enter__(self) -> Simulation: ...
    def __exit__(self, *_exc: object) -> bool: ...
    @property
    def name(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def dt(self) -> float: ...
    @property
    def time(self) -> float: ...
    @property
    def ticks(self) -> int: ...
    @property
    def total_ticks(self) -> int: ...
    @property
    def finished(self) -> bool: ...
    @property
    def closed(self) -> bool: ...
    @property
    def state(self) -> SimState | None: ...
    @property
    def metrics(self) -> Metrics: ...
    @property
    def saturated(self) -> list[str]: ...
    @property
    def log(self) -> Path | None: ...

# --- sweeps (src/sweep.rs; joined by hexapod.sweep in _sweep.py) ---------------------------

@final
class SweepPlan:
    """A sweep spec (TOML path or dict) expanded into its runs."""

    def __new__(cls, spec: str | PathLike[str] | Mapping[str, Any]) -> SweepPlan: ...
    @property
    def name(self) -> str: ...
    @property
    def fields(self) -> list[str]: ...
    def __len__(self) -> int: ...
    def runs(self) -> list[dict[str, Any]]: ...
    def payload(self, index: int) -> str: ...
    def pending(self, out: str | PathLike[str]) -> list[int]: ...
    def append(self, out: str | PathLike[str], line: str) -> None: ...
    def run_local(self, out: str | PathLike[str], jobs: int | None = None) -> dict[str, int]: ...
    def finish(self, out: str | PathLike[str]) -> dict[str, Any]: ...

def sweep_run(payload: str) -> str:
    """Makes the run of a SweepPlan payload; returns its row as a JSON line."""

# --- Dynamixel bus (src/dxl.rs; re-exported by hexapod.dxl) ------------------------------

@final
class Bus:
    """A Dynamixel Protocol 1.0 bus on a serial port."""

    def __new__(
        cls, port: str, *, baud: int = 1000000, timeout: float = 0.01, retries: int = 2
    ) -> Bus: ...
    @property
    def port(self) -> str: ...
    @property
    def baud(self) -> int: ...
    def ping(self, id: int) -> tuple[str, ...]: ...
    def model_number(self, id: int) -> int: ...
    def scan(self, ids: Iterable[int] | None = None) -> dict[int, int]: ...
    def read(self, id: int, address: int, length: int) -> bytes: ...
    def write(self, id: int, address: int, data: bytes) -> tuple[str, ...]: ...
    def sync_write(self, address: int, data: dict[int, bytes]) -> None: ...
    def read_register(self, id: int, name: str) -> int: ...
    def write_register(self, id: int, name: str, value: int) -> tuple[str, ...]: ...
    def present_position(self, id: int) -> float: ...
    def present_speed(self, id: int) -> float: ...
    def present_load(self, id: int) -> float: ...
    def present_voltage(self, id: int) -> float: ...
    def present_temperature(self, id: int) -> int: ...
    def feedback(self, id: int) -> tuple[float, float, float]: ...
    def set_goal_position(self, id: int, angle: float) -> tuple[str, ...]: ...
    def set_moving_speed(self, id: int, speed: float) -> tuple[str, ...]: ...
    def set_torque_enable(self, id: int, enabled: bool) -> tuple[str, ...]: ...
    def stats(self) -> dict[str, int]: ...
    def close(self) -> None: ...
    def __enter__(self) -> Bus: ...
    def __exit__(self, *_exc: object) -> bool: ...

@final
class Emulator:
    """Emulated AX-12A servos answering Protocol 1.0 on a pseudo-terminal."""

    def __new__(
        cls, ids: Iterable[int] | None = None, *, baud: int = 1000000, model_bus_time: bool = True
    ) -> Emulator: ...
    @property
    def port(self) -> str: ...
    @property
    def ids(self) -> list[int]: ...
    def position(self, id: int) -> float | None: ...
    def unplug(self, id: int) -> bool: ...
    def close(self) -> None: ...
    def __enter__(self) -> Emulator: ...
    def __exit__(self, *_exc: object) -> bool: ...
