"""hexapod.Controller: standing still holds the neutral stance, the tripod gait swings
its two leg triples in turn with lifted feet, the velocity is rate-limited, and errors."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

import hexapod

TRIPLES = ({"rf", "lm", "rr"}, {"lf", "rm", "lr"})


def test_standing_still_holds_the_neutral_stance(robot: hexapod.Robot) -> None:
    ctl = hexapod.Controller(robot)
    for _ in range(50):
        targets = ctl.tick({}, 0.02)
    assert targets.shape == (18,) and targets.dtype == np.float64
    np.testing.assert_allclose(targets.reshape(6, 3), robot.neutral_joints(), atol=1e-9)
    np.testing.assert_array_equal(ctl.joints.ravel(), targets)
    assert ctl.phases == ("stance",) * 6 and np.isnan(ctl.swing_progress).all()
    assert ctl.time == pytest.approx(1.0) and ctl.twist == (0.0, 0.0, 0.0) and ctl.ik_errors == {}


def test_tripod_walking_swings_each_triple_with_the_feet_lifted(robot: hexapod.Robot) -> None:
    ctl = hexapod.Controller(robot, hexapod.Flat())
    walk = {"vx": 0.05, "gait": "tripod", "lift_height": 0.03}
    seen: set[frozenset[str]] = set()
    lifted = 0
    for _ in range(300):
        targets = ctl.tick(walk, 0.02)
        swing = {leg for leg, p in zip(hexapod.LEGS, ctl.phases) if p == "swing"}
        assert any(swing <= t for t in TRIPLES), swing
        if swing:
            seen.add(frozenset(swing))
        feet = robot.fk(targets.reshape(6, 3))
        progress = ctl.swing_progress
        stance_z = feet[np.isnan(progress), 2]
        mid = (progress > 0.3) & (progress < 0.7)
        if mid.any() and stance_z.size:
            assert (feet[mid, 2] > stance_z.min() + 0.005).all()
            lifted += 1
    assert {frozenset(t) for t in TRIPLES} <= seen
    assert lifted > 10
    # The velocity ramps up under the acceleration limit and reaches the command.
    assert ctl.twist[0] == pytest.approx(0.05) and ctl.twist[1:] == (0.0, 0.0)
    assert ctl.ik_errors == {}


def test_the_step_time_sets_the_cadence(robot: hexapod.Robot) -> None:
    def cycle_ticks(command: dict[str, object]) -> int:
        ctl = hexapod.Controller(robot, hexapod.Flat())
        lift_offs: list[int] = []
        swinging = False
        for k in range(200):
            ctl.tick(command, 0.02)
            now = ctl.phases[hexapod.LEGS.index("rf")] == "swing"
            if now and not swinging:
                lift_offs.append(k)
            swinging = now
        return lift_offs[2] - lift_offs[1]

    # Tripod: a cycle is four steps, 392 ms at NUKE's 98 ms and 600 ms at 150 ms.
    assert cycle_ticks({"vx": 0.05}) in (19, 20)
    assert cycle_ticks({"vx": 0.05, "step_time": 0.15}) == 30


def test_the_body_pose_command_moves_the_feet_in_the_body_frame(robot: hexapod.Robot) -> None:
    ctl = hexapod.Controller(robot)
    for _ in range(200):
        targets = ctl.tick({"pose": (0.0, 0.0, 0.01, 0.0, 0.0, 0.0)}, 0.02)
    feet = robot.fk(targets.reshape(6, 3))
    # Raising the body 10 mm lowers the feet 10 mm in the body frame.
    np.testing.assert_allclose(feet[:, 2], robot.neutral_feet()[:, 2] - 0.01, atol=1e-6)


def test_errors(robot: hexapod.Robot) -> None:
    ctl = hexapod.Controller(robot)
    with pytest.raises(hexapod.ControllerError, match=r"time step dt = 1 s"):
        ctl.tick({}, 1.0)
    with pytest.raises(hexapod.ControllerError, match=r"time step dt = NaN"):
        ctl.tick({}, math.nan)
    with pytest.raises(ValueError, match=r"^command: unknown field `speed`, expected one of `vx`"):
        ctl.tick({"speed": 1.0}, 0.02)
    with pytest.raises(ValueError, match=r"^command.gait: unknown variant `gallop`, expected one of"):
        ctl.tick({"gait": "gallop"}, 0.02)
    with pytest.raises(ValueError, match=r"^command.gait: unknown variant `ripple_smooth`"):
        ctl.tick({"gait": "ripple_smooth"}, 0.02)  # one spelling: ripple-smooth
    with pytest.raises(ValueError, match=r'^command.vx: invalid type: string "fast", expected f64'):
        ctl.tick({"vx": "fast"}, 0.02)
    with pytest.raises(ValueError, match=r"^command.step_time: -0.1 s must be finite and positive"):
        ctl.tick({"step_time": -0.1}, 0.02)
    with pytest.raises(hexapod.ControllerError, match=r"time step dt = 0.02 s"):
        ctl.tick({"vx": 0.05, "step_time": 0.005}, 0.02)  # 10 ms swings: under two ticks
    with pytest.raises(ValueError, match=r"^command.pose: invalid length 2"):
        ctl.tick({"pose": (0.0, 0.0)}, 0.02)
    with pytest.raises(hexapod.ControllerError, match=r"start position"):
        hexapod.Controller(start=(math.nan, 0.0))
    assert ctl.time == 0.0  # rejected ticks leave the state unchanged


def test_the_controller_fits_q_ter_itself_as_terrain_fit_does(robot: hexapod.Robot) -> None:
    """The controller runs the terrain fit (eqs 19-34) inside its tick: at the start its
    report is what a TerrainFit solves at the start pose, and on a ramp the fitted Q_ter
    tilts the body (the feet's joints differ from a controller with the fit off)."""
    ramp = hexapod.Ramp(0.15, start=(0.0, 0.0))
    report = hexapod.TerrainFit(robot).solve(ramp, 0.0, 0.0, 0.0, robot.body_height)
    assert abs(report.alpha) > 0.05  # a real tilt
    fitted = hexapod.Controller(robot, ramp)
    np.testing.assert_allclose(fitted.fit_report.q_ter, report.q_ter, atol=1e-9)
    off = hexapod.Controller(robot, ramp, terrain_fit="off")
    np.testing.assert_allclose(off.fit_report.q_ter, np.eye(4), atol=1e-15)
    assert np.abs(fitted.tick({}, 0.02) - off.tick({}, 0.02)).max() > 0.01
    assert fitted.fit_report.status == "converged"
    # A TerrainFit gives its mode and solver: height only keeps the body level (eq 58).
    level = hexapod.Controller(robot, ramp, terrain_fit=hexapod.TerrainFit(robot, mode="height_only"))
    level.tick({}, 0.02)
    assert level.fit_report.alpha == 0.0 and level.fit_report.beta == 0.0
    assert level.fit_report.dz != 0.0


@pytest.mark.parametrize(
    "terrain_fit, match",
    [("tilted", "tilted"), (3, "terrain_fit must be")],
)
def test_a_bad_terrain_fit_is_a_value_error(robot: hexapod.Robot, terrain_fit: object, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        hexapod.Controller(robot, terrain_fit=terrain_fit)  # type: ignore[arg-type]


def test_feedback_is_accepted_as_the_tick_input_has_it(robot: hexapod.Robot) -> None:
    q = robot.neutral_joints()
    feedback = {
        "time": 0.02,
        "position": q,
        "velocity": np.zeros(18),
        "load": np.full((6, 3), 0.1),
        "valid": [True] * 18,
    }
    a, b = hexapod.Controller(robot), hexapod.Controller(robot)
    # The stock controller's targets do not depend on the feedback; the model torques do.
    np.testing.assert_array_equal(a.tick({}, 0.02, feedback=feedback), b.tick({}, 0.02))
    assert b.model_torques is None  # no valid feedback
    tau = a.model_torques
    assert tau is not None and tau.shape == (18,)
    # Standing on six feet: the femurs (index 1 of each leg) hold the body up.
    assert np.all(tau.reshape(6, 3)[:, 1] > 0.05)
    assert a.touchdown_states == ("stance",) * 6


def test_the_closed_loop_lowers_a_leg_that_finds_no_ground(robot: hexapod.Robot) -> None:
    # Feedback that tracks the targets exactly and never shows any load: every lowering leg
    # of the closed loop searches below its planned touchdown while the gait waits; the
    # stock controller walks on. Without the seat test: a leg at rest showing no load at all
    # reads a quarter of the way from its swing torques to its contact torques (its weight
    # carried), which on the believed ground the seat test takes for contact.
    walk = {"vx": 0.04, "gait": "tripod"}
    closed = hexapod.Controller(robot, touchdown={"max_depth": 0.02, "seat_threshold": False})
    stock = hexapod.Controller(robot)
    states: set[str] = set()
    waited = 0
    behind = [0.0, 0.0]
    for i, ctl in enumerate((closed, stock)):
        targets = robot.neutral_joints().reshape(18)
        for k in range(100):
            feedback = {
                "time": 0.02 * k,
                "position": targets,
                "velocity": np.zeros(18),
                "load": np.zeros(18),
                "valid": [True] * 18,
            }
            targets = ctl.tick(walk, 0.02, feedback=feedback)
            behind[i] = max(behind[i], ctl.time_behind)
            if ctl is closed:
                states.update(ctl.touchdown_states)
                waited += ctl.waiting
                # No load anywhere: only stance and held feet are estimated touching.
                assert ctl.touching == tuple(s in ("stance", "held") for s in ctl.touchdown_states)
            else:
                assert sum(ctl.touching) in (3, 6)
    counts = closed.touchdown_counts
    assert {"lowering", "searching"} <= states
    assert waited > 0 and counts["steps"] >= 2 and counts["not_found"] >= 1
    assert stock.touchdown_counts == dict.fromkeys(counts, 0)
    assert stock.time == closed.time
    # The time the closed loop stood still is owed, at most a gait cycle (well under 1 s).
    assert 0.0 < behind[0] < 1.0 and behind[1] == 0.0
    # Flat believed terrain: nothing to learn a misplacement from.
    assert closed.ground_shift.shape == (2,)
    assert np.array_equal(closed.ground_shift, np.zeros(2))
    assert closed.ground_yaw == 0.0


@pytest.mark.parametrize(
    "touchdown, error, match",
    [
        ({"threshold": -1.0}, hexapod.ControllerError, "threshold"),
        ({"min_ticks": 0}, hexapod.ControllerError, "min_ticks"),
        ({"catch_up": -1.0}, hexapod.ControllerError, r"touchdown.catch_up = -1 must be ≥ 0"),
        ({"vertical_speed": 0.0}, hexapod.ControllerError, r"touchdown.vertical_speed = 0 must be > 0 m/s"),
        ({"vertical_speed": True}, ValueError, r"^touchdown.vertical_speed: .*false to switch it off"),
        ({"snap_above": -0.001}, hexapod.ControllerError, r"touchdown.snap_above = -0.001 must be ≥ 0 m"),
        ({"snap_above": True}, ValueError, r"^touchdown.snap_above: .*false to switch it off"),
        ({"seat_band": -0.001}, hexapod.ControllerError, r"touchdown.seat_band = -0.001 must be ≥ 0 m"),
        ({"seat_threshold": float("nan")}, hexapod.ControllerError, r"touchdown.seat_threshold = NaN must be a finite"),
        ({"impact_threshold": 0.0}, hexapod.ControllerError, r"touchdown.impact_threshold = 0 must be > 0"),
        ({"arrival_band": -0.003}, hexapod.ControllerError, r"touchdown.arrival_band = -0.003 must be ≥ 0 m"),
        ({"side_force": 0.0}, hexapod.ControllerError, r"touchdown.side_force = 0 must be > 0 N"),
        ({"treshold": 8.0}, ValueError, r"^touchdown: unknown field `treshold`, expected one of"),
        ({"step": "far"}, ValueError, r'^touchdown.step: invalid type: string "far", expected f64'),
        ({"search_speed": None}, TypeError, r"^touchdown.search_speed: None has no value"),
        ({"min_ticks": -1}, ValueError, r"^touchdown.min_ticks: invalid value: integer `-1`"),
        ({"min_ticks": 2.5}, ValueError, r"^touchdown.min_ticks: invalid type: floating point"),
        ({"ground_threshold": True}, ValueError, r"^touchdown.ground_threshold: .*false to switch it off"),
        ("yes", ValueError, "touchdown must be"),
    ],
)
def test_bad_touchdown_settings_are_named(
    robot: hexapod.Robot, touchdown: object, error: type[Exception], match: str
) -> None:
    with pytest.raises(error, match=match):
        hexapod.Controller(robot, touchdown=touchdown)  # type: ignore[arg-type]


def test_an_optional_touchdown_setting_is_switched_off_by_false(robot: hexapod.Robot) -> None:
    # As in a scenario file (`ground_threshold = false`); the default is a number.
    walk = {"vx": 0.04, "gait": "tripod"}
    ctls = [hexapod.Controller(robot, touchdown=t) for t in ({}, {"ground_threshold": 1.0}, {"ground_threshold": False})]
    feedback = {
        "position": robot.neutral_joints().reshape(18),
        "velocity": np.zeros(18),
        "load": np.zeros(18),
        "valid": [True] * 18,
    }
    targets = [ctl.tick(walk, 0.02, feedback=feedback) for ctl in ctls]
    np.testing.assert_array_equal(targets[0], targets[1])
    np.testing.assert_array_equal(targets[0], targets[2])


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"feedback": {"position": np.zeros(17)}}, "position"),
        ({"feedback": {"load": [math.inf] * 18}}, "load"),
        ({"feedback": {"valid": [True] * 3}}, "valid"),
        ({"feedback": {"torque": np.zeros(18)}}, "unknown key"),
        ({"feedback": {"time": math.nan}}, "time"),
    ],
)
def test_bad_feedback_is_a_value_error(robot: hexapod.Robot, kwargs: dict[str, object], match: str) -> None:
    ctl = hexapod.Controller(robot)
    with pytest.raises(ValueError, match=match):
        ctl.tick({}, 0.02, **kwargs)  # type: ignore[arg-type]
    assert ctl.time == 0.0  # the rejected tick did not run


@pytest.mark.parametrize(
    "kwargs, error, match",
    [
        ({"command": {"vx": 0.05, "yaw": 0.1}}, ValueError, r"^command: unknown field `yaw`, expected one of"),
        ({"command": {"lift_height": [0.03]}}, ValueError, r"^command.lift_height: invalid type: sequence, expected f64"),
        ({"command": {"pose": (0.0, 0.0, 0.0, 0.0, 0.0, "up")}}, ValueError, r'^command.pose: invalid type: string "up"'),
        ({"command": {1: 0.05}}, TypeError, r"^command: key 1 is not a str"),
        ({"command": {"vx": object()}}, TypeError, r"^command.vx: expected a number, str, bool, list or dict, got object"),
        ({"touchdown": {"threshold": 8.0, "max_dpeth": 0.02}}, ValueError, r"^touchdown: unknown field `max_dpeth`"),
        ({"touchdown": {"stop_speed": "slow"}}, ValueError, r'^touchdown.stop_speed: invalid type: string "slow", expected f64'),
    ],
)
def test_config_dicts_are_read_by_the_toml_types_naming_the_field(
    robot: hexapod.Robot, kwargs: dict[str, Any], error: type[Exception], match: str
) -> None:
    with pytest.raises(error, match=match) as info:
        hexapod.Controller(robot, **kwargs)
    assert type(info.value) is error  # a plain ValueError/TypeError, not a HexapodError


def test_config_dicts_accept_numpy_numbers_and_ints_for_floats(robot: hexapod.Robot) -> None:
    a = hexapod.Controller(robot, command={"vx": np.float64(0.05), "yaw_rate": 0}, touchdown={"min_ticks": np.int64(3)})  # type: ignore[dict-item]
    b = hexapod.Controller(robot, command={"vx": 0.05, "yaw_rate": 0.0}, touchdown={"min_ticks": 3})
    np.testing.assert_array_equal(a.tick({"vx": 0.05}, 0.02), b.tick({"vx": 0.05}, 0.02))
