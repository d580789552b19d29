"""Robot.torques and Robot.touchdown (eq (53), Algorithm 1): agreement with the CLI's
`hexapod dynamics torques`, statics balance, the touchdown what-if, and the errors."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

import hexapod
from support import CliRunner

BODY_Q = [0.1, -0.2, 0.1, 0.05, -0.1, 0.7]
BODY_QD = [0.1, 0.0, 0.0, 0.2, 0.0, 0.3]
BODY_QDD = [0.0, 1.0, 0.0, 0.0, 0.5, 0.0]


def document(robot: hexapod.Robot, stance: list[bool]) -> dict[str, Any]:
    return {
        "body": {"q": BODY_Q, "qd": BODY_QD, "qdd": BODY_QDD},
        "joints": {"q": robot.neutral_joints().ravel().tolist(), "qd": [0.3] * 18, "qdd": [-1.0] * 18},
        "stance": stance,
    }


def args(robot: hexapod.Robot) -> tuple[Any, Any, Any, Any, Any, Any]:
    return (BODY_Q, BODY_QD, BODY_QDD, robot.neutral_joints(), np.full(18, 0.3), np.full((6, 3), -1.0))


@pytest.mark.parametrize("stance", [[True, False, True, False, True, False], [True] * 6, [False] * 6])
def test_torques_agree_with_the_cli(robot: hexapod.Robot, cli: CliRunner, stance: list[bool]) -> None:
    [expected] = cli("dynamics", "torques", "--batch", stdin=[document(robot, stance)])
    out = robot.torques(*args(robot), stance)
    assert set(out) == {"tau", "tau_a", "tau_b", "contact_forces"}
    assert out["tau"].shape == (18,) and out["tau_b"].shape == (6,) and out["contact_forces"].shape == (6, 3)
    for key in ("tau", "tau_a", "tau_b"):
        np.testing.assert_allclose(out[key], expected[key], rtol=1e-14, atol=1e-14)
    swing = ~np.array(stance)
    assert not out["contact_forces"][swing].any()
    if not any(stance):
        np.testing.assert_array_equal(out["tau"], out["tau_a"])


def test_standing_still_the_feet_carry_the_weight(robot: hexapod.Robot) -> None:
    q = robot.neutral_joints()
    body = [0.0, 0.0, robot.body_height, 0.0, 0.0, 0.0]
    zero6, zero18 = np.zeros(6), np.zeros(18)
    out = robot.torques(body, zero6, zero6, q, zero18, zero18, [True] * 6)
    total = out["contact_forces"].sum(axis=0)
    np.testing.assert_allclose(total, [0.0, 0.0, robot.total_mass * 9.81], atol=1e-9)
    # Symmetric stance: mirrored legs carry the same vertical load.
    fz = out["contact_forces"][:, 2]
    np.testing.assert_allclose(fz[:3], fz[3:], rtol=1e-9)
    assert (fz > 0).all()


def test_touchdown_is_torques_with_the_leg_grounded(robot: hexapod.Robot) -> None:
    tripod = [True, False, True, False, True, False]
    for leg in (1, "rf", "RR"):
        what_if = robot.touchdown(*args(robot), tripod, leg)
        index = leg if isinstance(leg, int) else hexapod.LEGS.index(leg.lower())
        grounded = list(tripod)
        grounded[index] = True
        direct = robot.torques(*args(robot), grounded)
        for key in direct:
            np.testing.assert_array_equal(what_if[key], direct[key])
        assert what_if["contact_forces"][index].any()


def test_errors(robot: hexapod.Robot) -> None:
    a = args(robot)
    with pytest.raises(hexapod.DynamicsError, match="2 stance leg") as e:
        robot.torques(*a, [True, True, False, False, False, False])
    assert e.value.kind == "too_few_stance_legs" and e.value.stance_legs == 2
    assert isinstance(e.value, ValueError) and isinstance(e.value, hexapod.HexapodError)
    qd = np.full(18, 0.3)
    qd[4] = math.nan
    with pytest.raises(hexapod.DynamicsError) as e:
        robot.torques(a[0], a[1], a[2], a[3], qd, a[5], [True] * 6)
    assert e.value.kind == "non_finite" and e.value.index == 4
    with pytest.raises(ValueError, match=r"qdd: expected shape"):
        robot.torques(*a[:5], np.zeros(17), [True] * 6)
    with pytest.raises(ValueError, match=r"body_q: expected one state"):
        robot.torques(np.zeros((2, 6)), *a[1:], [True] * 6)
    with pytest.raises(ValueError, match=r"stance: expected 6 booleans"):
        robot.torques(*a, [True] * 5)
    with pytest.raises(ValueError, match=r"stance\[1\] \(lm\): 0 is not a boolean"):
        robot.torques(*a, [True, 0, True, True, True, True])  # type: ignore[list-item]
    assert robot.torques(*a, np.ones(6, dtype=bool))["tau"].shape == (18,)
    with pytest.raises(ValueError, match=r"leg"):
        robot.touchdown(*a, [True] * 6, "xx")


def test_compliant_stance_forces_agree_with_the_cli(robot: hexapod.Robot, cli: CliRunner) -> None:
    tripod = [True, False, True, False, True, False]
    commanded = robot.neutral_joints().copy()
    commanded[:, 1] += 0.05
    touchdown = [[0.2, 0.1, 0.0], None, [-0.2, 0.1, 0.0], None, [0.0, -0.2, 0.0], None]
    doc = document(robot, tripod)
    doc.update(commanded=commanded.ravel().tolist(), touchdown=touchdown, stiffness=[5.0, 9.0, 12.0])
    [expected] = cli("dynamics", "torques", "--batch", "--stance-forces", "compliant", stdin=[doc])
    out = robot.torques(
        *args(robot), tripod, stance_forces="compliant", commanded=commanded, touchdown=touchdown, stiffness=[5.0, 9.0, 12.0]
    )
    np.testing.assert_allclose(out["tau"], expected["tau"], rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(out["contact_forces"], expected["contact_forces"], rtol=1e-13, atol=1e-13)
    assert expected["stance_forces"] == "compliant"
    paper = robot.torques(*args(robot), tripod)
    assert np.abs(out["tau"] - paper["tau"]).max() > 1e-3
    # Both carry the same body: equal total force.
    np.testing.assert_allclose(out["contact_forces"].sum(axis=0), paper["contact_forces"].sum(axis=0), atol=1e-9)
    # The what-if selects the model too.
    what_if = robot.touchdown(*args(robot), [True, False, True, False, False, False], "rm", stance_forces="compliant")
    direct = robot.torques(*args(robot), tripod, stance_forces="compliant")
    np.testing.assert_array_equal(what_if["tau"], direct["tau"])


def test_compliant_errors(robot: hexapod.Robot) -> None:
    a = args(robot)
    with pytest.raises(ValueError, match=r"stance_forces: unknown model"):
        robot.torques(*a, [True] * 6, stance_forces="min-norm")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"touchdown: expected 6 points"):
        robot.torques(*a, [True] * 6, stance_forces="compliant", touchdown=[None] * 5)
    with pytest.raises(hexapod.DynamicsError) as e:
        robot.torques(*a, [True] * 6, stance_forces="compliant", stiffness=[9.0, -1.0, 9.0])
    assert e.value.kind == "invalid_compliance" and e.value.field == "stiffness" and e.value.index == 1


def test_deflection_is_the_servo_law_and_agrees_with_the_cli(robot: hexapod.Robot, cli: CliRunner) -> None:
    """Hand-solved AX-12A law: every servo on its goal brakes its 0.3 rad/s by 1.5/ω₀ N·m·s/rad;
    one goal 11 ticks ahead of its joint adds 1.5 (punch 32/1023 + 10 ticks / slope 32)."""
    tick = math.radians(300 / 1024)
    w0 = 59 * 2 * math.pi / 60
    tripod = [True, False, True, False, True, False]
    # On the tick grid, as the servos read them.
    q = np.round(robot.neutral_joints() / tick) * tick
    commanded = q.copy()
    commanded[3, 1] += 11 * tick  # rf femur
    a = (BODY_Q, BODY_QD, BODY_QDD, q, np.full(18, 0.3), np.full((6, 3), -1.0))
    out = robot.torques(*a, tripod, stance_forces="deflection", commanded=commanded)
    expected = np.full(18, -1.5 / w0 * 0.3)
    expected[10] += 1.5 * (32 / 1023 + 10 / 32)
    np.testing.assert_allclose(out["tau"], expected, rtol=0, atol=1e-12)
    assert not out["contact_forces"][[1, 3, 5]].any() and out["contact_forces"][[0, 2, 4]].any()
    doc = document(robot, tripod)
    doc["joints"]["q"] = q.ravel().tolist()
    doc["commanded"] = commanded.ravel().tolist()
    [cli_out] = cli("dynamics", "torques", "--batch", "--stance-forces", "deflection", stdin=[doc])
    assert cli_out["stance_forces"] == "deflection"
    np.testing.assert_allclose(out["tau"], cli_out["tau"], rtol=0, atol=1e-13)
    np.testing.assert_allclose(out["contact_forces"], cli_out["contact_forces"], rtol=1e-12, atol=1e-12)
    # The what-if: rf carries what the tripod's servos leave of the body's load, its own
    # torques are tau_a − Jᵀ f of that force, not its servo's.
    what_if = robot.touchdown(*a, tripod, "rf", stance_forces="deflection", commanded=commanded)
    np.testing.assert_array_equal(what_if["tau"][[0, 1, 2, 6, 7, 8]], out["tau"][[0, 1, 2, 6, 7, 8]])
    assert what_if["contact_forces"][3].any()
    assert np.abs(what_if["tau"][9:12] - out["tau"][9:12]).max() > 1e-3


def test_deflection_needs_the_goals(robot: hexapod.Robot) -> None:
    with pytest.raises(hexapod.DynamicsError, match="commanded is required") as e:
        robot.torques(*args(robot), [True] * 6, stance_forces="deflection")
    assert e.value.kind == "missing_input" and e.value.field == "commanded" and e.value.model == "deflection"
