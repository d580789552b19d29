"""hexapod.Robot: the model's geometry, limits, inertia and stance, and URDF loading."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import hexapod
from support import URDF

ARRAY_PROPERTIES = {
    "shoulders": (6, 3),
    "mount_angles": (6,),
    "link_lengths": (6, 3),
    "reach": (6, 2),
    "lower_limits": (6, 3),
    "upper_limits": (6, 3),
    "velocity_limits": (6, 3),
    "effort_limits": (6, 3),
    "body_com": (3,),
    "body_inertia": (3, 3),
    "link_masses": (6, 3),
    "link_coms": (6, 3, 3),
    "link_inertias": (6, 3, 3, 3),
}


@pytest.mark.parametrize("name, shape", ARRAY_PROPERTIES.items())
def test_array_properties_are_fresh_float64_arrays(
    robot: hexapod.Robot, name: str, shape: tuple[int, ...]
) -> None:
    a = getattr(robot, name)
    assert a.dtype == np.float64 and a.shape == shape
    assert np.isfinite(a).all()
    a[...] = 0.0  # a copy: the model is immutable
    assert np.any(getattr(robot, name) != 0.0)


def test_phantomx_geometry(robot: hexapod.Robot) -> None:
    # KurtE Phoenix V2 link lengths and coxa mounts (KurtE/Arduino_Phoenix_Parts, PhantomX V2 Hex_Cfg.h).
    np.testing.assert_array_equal(robot.link_lengths, np.tile([0.052, 0.066, 0.133], (6, 1)))
    np.testing.assert_array_equal(
        robot.shoulders,
        [[0.12, 0.06, 0], [0, 0.1, 0], [-0.12, 0.06, 0],
         [0.12, -0.06, 0], [0, -0.1, 0], [-0.12, -0.06, 0]],
    )
    np.testing.assert_allclose(
        np.degrees(robot.mount_angles), [45, 90, 135, -45, -90, -135], rtol=0, atol=1e-12
    )
    np.testing.assert_allclose(robot.reach, np.tile([0.133 - 0.066, 0.066 + 0.133], (6, 1)))


def test_phantomx_limits(robot: hexapod.Robot) -> None:
    # hase111111's Mark II limits; AX-12A 59 rpm and 1.5 N·m (hase111111/gait-generation-by-graph-search,
    # DesignLab/phantomx_mk2_const.h; ROBOTIS e-Manual, AX-12A).
    deg = np.radians
    np.testing.assert_allclose(robot.lower_limits, np.tile(deg([-81, -99, -25.5]), (6, 1)))
    np.testing.assert_allclose(robot.upper_limits, np.tile(deg([81, 105, 145]), (6, 1)))
    np.testing.assert_allclose(robot.velocity_limits, 59 * 2 * math.pi / 60)
    np.testing.assert_allclose(robot.effort_limits, 1.5)


def test_masses_add_up(robot: hexapod.Robot) -> None:
    assert robot.total_mass == pytest.approx(robot.body_mass + robot.link_masses.sum(), abs=1e-12)
    assert robot.total_mass == pytest.approx(1.935, abs=5e-4)  # the URDF's mass budget
    for inertia in [robot.body_inertia, *robot.link_inertias.reshape(-1, 3, 3)]:
        np.testing.assert_allclose(inertia, inertia.T, atol=0)
        assert np.all(np.linalg.eigvalsh(inertia) > 0)


def test_neutral_stance_geometry(robot: hexapod.Robot) -> None:
    feet = robot.neutral_feet()
    assert feet.shape == (6, 3)
    radial = feet[:, :2] - robot.shoulders[:, :2]
    np.testing.assert_allclose(np.hypot(radial[:, 0], radial[:, 1]), robot.foot_radius)
    np.testing.assert_allclose(np.arctan2(radial[:, 1], radial[:, 0]), robot.mount_angles, atol=1e-12)
    np.testing.assert_allclose(feet[:, 2], robot.shoulders[:, 2] - robot.body_height)
    assert (robot.foot_radius, robot.body_height) == (0.14, 0.1)


def test_neutral_joints_reach_the_neutral_feet_within_limits(robot: hexapod.Robot) -> None:
    q = robot.neutral_joints()
    assert q.shape == (6, 3)
    np.testing.assert_allclose(robot.fk(q), robot.neutral_feet(), rtol=0, atol=1e-12)
    assert np.all(q >= robot.lower_limits) and np.all(q <= robot.upper_limits)
    # The default stance: femur 27° up, tibia 104° down (model/mod.rs, Stance::default).
    np.testing.assert_allclose(np.degrees(q[:, 1:]), np.tile([-26.82, 104.18], (6, 1)), atol=0.01)


def test_with_stance_changes_only_the_stance(robot: hexapod.Robot) -> None:
    low = robot.with_stance(body_height=0.06)
    assert (low.foot_radius, low.body_height) == (robot.foot_radius, 0.06)
    np.testing.assert_array_equal(low.link_lengths, robot.link_lengths)
    np.testing.assert_allclose(low.neutral_feet()[:, 2], -0.06)
    assert low != robot and robot.with_stance() == robot
    wide = robot.with_stance(foot_radius=0.16, body_height=0.08)
    np.testing.assert_allclose(wide.fk(wide.neutral_joints()), wide.neutral_feet(), atol=1e-12)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"body_height": -0.1}, "must be positive and finite"),
        ({"foot_radius": math.nan}, "must be positive and finite"),
        ({"foot_radius": 0.5}, "out of reach"),
    ],
)
def test_with_stance_rejects_bad_stances(robot: hexapod.Robot, kwargs: dict[str, float], message: str) -> None:
    with pytest.raises(hexapod.ModelError, match=message):
        robot.with_stance(**kwargs)


def assert_same_robot(a: hexapod.Robot, b: hexapod.Robot) -> None:
    """Equal to rounding (the URDF's decimal values against the built-in constants)."""
    for name in ARRAY_PROPERTIES:
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=1e-12, atol=1e-15, err_msg=name)
    for name in ["body_mass", "total_mass", "foot_radius", "body_height"]:
        assert getattr(a, name) == pytest.approx(getattr(b, name), rel=1e-12), name
    np.testing.assert_allclose(a.neutral_joints(), b.neutral_joints(), rtol=0, atol=1e-12)


def test_from_urdf_equals_the_built_in_model(robot: hexapod.Robot) -> None:
    from_file = hexapod.Robot.from_urdf(URDF)
    assert_same_robot(from_file, robot)
    assert hexapod.Robot.from_urdf(str(URDF)) == from_file
    assert hexapod.Robot.from_urdf_string(URDF.read_text()) == from_file


def test_from_urdf_missing_file_is_file_not_found(tmp_path: Path) -> None:
    missing = tmp_path / "nope.urdf"
    with pytest.raises(FileNotFoundError) as e:
        hexapod.Robot.from_urdf(missing)
    assert e.value.filename == str(missing)


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda t: t.replace('name="rr_coxa_joint"', 'name="rr_hip_joint"'), "rr_coxa_joint` is missing"),
        (lambda t: "<robot", "URDF parse error"),
        (lambda t: t.replace('<mass value="0.0746"/>', '<mass value="-1"/>', 1), "mass -1 kg is not positive"),
    ],
)
def test_invalid_urdf_is_a_model_error_naming_the_element(tmp_path: Path, edit, message: str) -> None:  # type: ignore[no-untyped-def]
    text = edit(URDF.read_text())
    with pytest.raises(hexapod.ModelError, match=message):
        hexapod.Robot.from_urdf_string(text)
    path = tmp_path / "bad.urdf"
    path.write_text(text)
    with pytest.raises(hexapod.ModelError, match=rf"^{path}: .*{message}"):
        hexapod.Robot.from_urdf(path)


def test_urdf_limits_can_be_set_and_name_themselves(tmp_path: Path) -> None:
    text = URDF.read_text()
    size = len(text.encode())
    # The shipped URDF nests 4 levels (robot/link/visual/geometry; <box/> closes itself).
    assert hexapod.Robot.from_urdf_string(text, max_depth=4, max_bytes=size) == hexapod.Robot.from_urdf(URDF)
    with pytest.raises(hexapod.ModelError, match=r"nested deeper than the limit of 3 levels \(UrdfLimits::max_depth\)"):
        hexapod.Robot.from_urdf_string(text, max_depth=3)
    with pytest.raises(hexapod.ModelError, match=rf"URDF is {size} bytes, over the limit of {size - 1} bytes"):
        hexapod.Robot.from_urdf_string(text, max_bytes=size - 1)
    with pytest.raises(OSError, match=rf"larger than {size - 1} bytes"):
        hexapod.Robot.from_urdf(URDF, max_bytes=size - 1)
    with pytest.raises(hexapod.ModelError, match=rf"^{URDF}: URDF line \d+: elements nested deeper"):
        hexapod.Robot.from_urdf(URDF, max_depth=3)
    with pytest.raises(OverflowError):
        hexapod.Robot.from_urdf_string(text, max_depth=-1)


def test_robot_is_immutable_and_comparable(robot: hexapod.Robot) -> None:
    with pytest.raises(AttributeError):
        robot.total_mass = 3.0  # type: ignore[misc]
    assert hexapod.Robot() == robot
    with pytest.raises(TypeError, match="unhashable"):
        hash(robot)
    assert robot != "robot"  # type: ignore[comparison-overlap]
    assert repr(robot) == "Robot(total_mass=1.9352 kg, foot_radius=0.14 m, body_height=0.1 m)"
