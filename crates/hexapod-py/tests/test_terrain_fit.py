"""hexapod.TerrainFit: Q_ter (eq 19) against planes solved by hand, the cost of eq (24)
recomputed in numpy, the modes, the two solvers, warm starts and the errors."""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
import numpy.typing as npt
import pytest

import hexapod


def tr_matrix(x: float, y: float, yaw: float, height: float) -> npt.NDArray[np.float64]:
    """T_tr (eqs 9-12) as a 4x4 matrix."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0, x], [s, c, 0, y], [0, 0, 1, height], [0, 0, 0, 1.0]])


def residuals(
    robot: hexapod.Robot, terrain: hexapod.Terrain, tr: tuple[float, float, float, float], q_ter: npt.NDArray[np.float64]
) -> npt.NDArray[np.float64]:
    """ε_j of eq (24): shoulder world height minus ground minus the neutral clearance."""
    p = np.c_[robot.shoulders, np.ones(6)]
    w = (tr_matrix(*tr) @ q_ter @ p.T).T
    h = np.asarray(terrain.height(w[:, 0], w[:, 1]))
    return np.asarray(w[:, 2] - h - (tr[3] + robot.shoulders[:, 2]))


def fit_cost(
    robot: hexapod.Robot, terrain: hexapod.Terrain, tr: tuple[float, float, float, float], pose: tuple[float, float, float]
) -> float:
    return hexapod.TerrainFit(robot).cost(terrain, *tr, *pose)


def test_flat_ground_raises_the_body_by_its_height(robot: hexapod.Robot) -> None:
    fit = hexapod.TerrainFit(robot)
    r = fit.solve(hexapod.Flat(0.03), 0.2, -0.1, 0.4, robot.body_height)
    assert r.converged and r.status == "converged"
    assert r.dz == pytest.approx(0.03, abs=1e-9)
    assert abs(r.alpha) < 1e-9 and abs(r.beta) < 1e-9 and r.tilt < 1e-9
    assert r.cost < 1e-18 and r.iterations >= 1
    assert fit.pose == r.pose
    np.testing.assert_allclose(r.q_ter, np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.03], [0, 0, 0, 1.0]]), atol=1e-9)


@pytest.mark.parametrize("solver", ["fast", "paper"])
def test_an_inclined_plane_is_matched_exactly(robot: hexapod.Robot, solver: Literal["fast", "paper"]) -> None:
    a = 0.2
    # h = tan(a)·x for x > -1: a plane under the whole robot (uphill along +x).
    plane = hexapod.Ramp(a, start=(-1.0, 0.0), base=-math.tan(a))
    tr = (0.0, 0.0, 0.0, robot.body_height)
    fit = hexapod.TerrainFit(robot, solver=solver)
    r = fit.solve(plane, *tr)
    assert r.converged and fit.solver == solver
    # The paper's steepest descent stops at its step tolerances (eq 34), well before the
    # exact minimum; the fast solver reaches it.
    tol = 1e-6 if solver == "fast" else 1e-2
    # Nose up by a (positive α turns the nose down), no roll, no lift at the body origin.
    assert r.alpha == pytest.approx(-a, abs=tol)
    assert r.beta == pytest.approx(0.0, abs=tol)
    assert r.dz == pytest.approx(0.0, abs=tol)
    assert r.tilt == pytest.approx(a, abs=tol)
    assert r.cost < r.start_cost
    if solver == "fast":
        np.testing.assert_allclose(residuals(robot, plane, tr, r.q_ter), 0.0, atol=1e-6)


def test_the_reported_cost_is_eq24_at_a_minimum(robot: hexapod.Robot) -> None:
    terrain = hexapod.Sine()
    tr = (0.13, -0.07, 0.3, robot.body_height)
    fit = hexapod.TerrainFit(robot)
    r = fit.solve(terrain, *tr)
    assert r.converged
    eps = residuals(robot, terrain, tr, r.q_ter)
    assert r.cost == pytest.approx(float(eps @ eps), rel=1e-9, abs=1e-18)
    assert fit.cost(terrain, *tr, *r.pose) == pytest.approx(r.cost, rel=1e-12)
    assert r.start_cost == pytest.approx(fit.cost(terrain, *tr, 0.0, 0.0, 0.0), rel=1e-12)
    assert r.cost < r.start_cost
    for k in range(3):
        for step in (-1e-3, 1e-3):
            p = list(r.pose)
            p[k] += step
            assert fit.cost(terrain, *tr, *p) > r.cost


def test_height_only_keeps_the_body_level_at_the_mean_clearance(robot: hexapod.Robot) -> None:
    terrain = hexapod.Sine()
    tr = (0.05, 0.02, -0.2, robot.body_height)
    fit = hexapod.TerrainFit(robot, mode="height_only")
    r = fit.solve(terrain, *tr)
    assert r.converged and (r.alpha, r.beta) == (0.0, 0.0)
    # Σ(δz − h_j)² is least at the mean ground height under the shoulders.
    w = (tr_matrix(*tr) @ np.c_[robot.shoulders, np.ones(6)].T).T
    assert r.dz == pytest.approx(float(np.mean(np.asarray(terrain.height(w[:, 0], w[:, 1])))), abs=1e-9)
    off = hexapod.TerrainFit(robot, mode="off").solve(terrain, *tr)
    assert off.pose == (0.0, 0.0, 0.0)
    fit.mode = "full"
    assert fit.mode == "full"
    full = fit.solve(terrain, *tr)
    assert full.cost <= r.cost


def test_the_fast_solver_finds_a_lower_cost_than_the_papers(robot: hexapod.Robot) -> None:
    terrain = hexapod.Sine()
    tr = (0.3, 0.1, 0.0, robot.body_height)
    fast = hexapod.TerrainFit(robot, solver="fast").solve(terrain, *tr)
    paper = hexapod.TerrainFit(robot, solver="paper").solve(terrain, *tr)
    assert fast.converged and paper.converged
    # Both descend from the identity; the paper's steepest descent (Weight 1e-5 on δz)
    # barely moves δz, so its cost stays above the fast solver's minimum.
    assert paper.cost < paper.start_cost and fast.cost < fast.start_cost
    assert fast.cost <= paper.cost * (1 + 1e-9)
    assert fit_cost(robot, terrain, tr, paper.pose) == pytest.approx(paper.cost, rel=1e-12)


def test_solve_path_equals_solving_tick_by_tick(robot: hexapod.Robot) -> None:
    terrain = hexapod.Sine()
    t = np.linspace(0, 2, 101)
    poses = np.c_[0.05 * t, 0.01 * t, 0.02 * t, np.full_like(t, robot.body_height)]
    batch = hexapod.TerrainFit(robot).solve_path(terrain, poses)
    assert batch["pose"].shape == (101, 3) and batch["cost"].shape == (101,)
    assert batch["converged"].dtype == np.bool_ and batch["converged"].all()
    one = hexapod.TerrainFit(robot)
    reports = [one.solve(terrain, *row) for row in poses]
    np.testing.assert_array_equal(batch["pose"], [r.pose for r in reports])
    np.testing.assert_array_equal(batch["iterations"], [r.iterations for r in reports])
    # Warm starts: after the first tick the fit needs few iterations.
    assert max(batch["iterations"][1:]) <= 5
    one.reset()
    assert one.pose == (0.0, 0.0, 0.0)


def test_errors(robot: hexapod.Robot) -> None:
    with pytest.raises(ValueError, match=r"^mode: unknown variant `tilted`, expected one of `full`, `height_only`, `off`"):
        hexapod.TerrainFit(robot, mode="tilted")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"^solver: unknown variant `newton`, expected `paper` or `fast`"):
        hexapod.TerrainFit(robot, solver="newton")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"^params: unknown field `tol_trig`, expected one of `tol_height`"):
        hexapod.TerrainFit(robot, params={"tol_trig": 0.1})
    with pytest.raises(ValueError, match=r"tol_height"):
        hexapod.TerrainFit(robot, params={"tol_height": -1.0})
    with pytest.raises(ValueError, match=r"max_iterations"):
        hexapod.TerrainFit(robot, solver="paper", params={"max_iterations": 0})
    fit = hexapod.TerrainFit()
    with pytest.raises(ValueError, match=r"yaw = NaN is not finite"):
        fit.solve(hexapod.Flat(), 0.0, 0.0, math.nan, 0.1)
    with pytest.raises(TypeError):
        fit.solve(robot, 0.0, 0.0, 0.0, 0.1)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"poses: expected shape"):
        fit.solve_path(hexapod.Flat(), np.zeros((3, 5)))
    with pytest.raises(ValueError, match=r"poses\[1\]"):
        fit.solve_path(hexapod.Flat(), [[0, 0, 0, 0.1], [0, math.inf, 0, 0.1]])
    capped = hexapod.TerrainFit(robot, params={"max_iterations": 1})
    r = capped.solve(hexapod.Sine(), 0.3, 0.1, 0.0, robot.body_height)
    assert r.status == "max_iterations" and not r.converged and r.pose == (0.0, 0.0, 0.0)
