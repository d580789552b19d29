"""hexapod.Controller: standing still holds the neutral stance, the tripod gait swings
its two leg triples in turn with lifted feet, the velocity is rate-limited, and errors."""

from __future__ import annotations

import math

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
    with pytest.raises(ValueError, match=r'unknown key "speed"'):
        ctl.tick({"speed": 1.0}, 0.02)
    with pytest.raises(ValueError, match=r"unknown gait"):
        ctl.tick({"gait": "gallop"}, 0.02)
    with pytest.raises(ValueError, match=r'command\["vx"\]: expected a number'):
        ctl.tick({"vx": "fast"}, 0.02)
    with pytest.raises(ValueError, match=r"pose"):
        ctl.tick({"pose": (0.0, 0.0)}, 0.02)
    with pytest.raises(hexapod.ControllerError, match=r"start position"):
        hexapod.Controller(start=(math.nan, 0.0))
    assert ctl.time == 0.0  # rejected ticks leave the state unchanged
