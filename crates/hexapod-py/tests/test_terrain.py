"""hexapod.Terrain and its types: heights against closed forms, gradients against finite
differences, heightmaps from arrays, CSV and PNG files, and the errors."""

from __future__ import annotations

import math
import struct
import zlib
from pathlib import Path
from typing import Callable

import numpy as np
import numpy.typing as npt
import pytest

import hexapod


def fd_gradient(t: hexapod.Terrain, x: npt.NDArray[np.float64], y: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    d = 1e-6
    gx = (np.asarray(t.height(x + d, y)) - np.asarray(t.height(x - d, y))) / (2 * d)
    gy = (np.asarray(t.height(x, y + d)) - np.asarray(t.height(x, y - d))) / (2 * d)
    return np.stack([gx, gy], axis=-1)


def png_gray16(path: Path, pixels: npt.NDArray[np.uint16]) -> None:
    """Writes a 16-bit grayscale PNG (a minimal encoder: one IDAT, filter 0)."""
    h, w = pixels.shape

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    raw = b"".join(b"\x00" + pixels[r].astype(">u2").tobytes() for r in range(h))
    header = struct.pack(">IIBBBBB", w, h, 16, 0, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def test_types_are_terrains() -> None:
    for t in [
        hexapod.Flat(),
        hexapod.Ramp(0.1),
        hexapod.Sine(),
        hexapod.Steps(0.02, 0.1, 3),
        hexapod.Boxes([]),
        hexapod.HeightGrid(np.zeros((2, 2)), 0.1),
    ]:
        assert isinstance(t, hexapod.Terrain)
        assert type(t).__module__ == "hexapod"
        assert repr(t).startswith(type(t).__name__ + "(")


def test_sine_is_the_papers_fig6_terrain(rng: np.random.Generator) -> None:
    x, y = rng.uniform(-1, 1, (2, 200))
    t = hexapod.Sine()
    np.testing.assert_allclose(t.height(x, y), 0.05 * (np.sin(x / 0.1) + np.cos(y / 0.1)), rtol=0, atol=1e-15)
    g = t.gradient(x, y)
    assert g.shape == (200, 2)
    np.testing.assert_allclose(g[:, 0], 0.5 * np.cos(x / 0.1), atol=1e-14)
    np.testing.assert_allclose(g[:, 1], -0.5 * np.sin(y / 0.1), atol=1e-14)
    np.testing.assert_allclose(g, fd_gradient(t, x, y), atol=1e-7)
    n = t.normal(x, y)
    np.testing.assert_allclose(np.linalg.norm(n, axis=-1), 1.0, atol=1e-15)
    np.testing.assert_allclose(n[:, :2] / n[:, 2:], -g, atol=1e-14)
    s = hexapod.Sine(amplitude=0.02, wavelength=0.3)
    assert s.height(0.3, 0.0) == pytest.approx(0.02 * (math.sin(1.0) + 1.0), abs=1e-16)


def test_scalars_give_floats_and_arrays_broadcast() -> None:
    t = hexapod.Flat(0.25)
    h = t.height(1.0, 2.0)
    assert type(h) is float and h == 0.25
    assert t.gradient(1.0, 2.0).shape == (2,)
    assert t.normal(1.0, 2.0).tolist() == [0.0, 0.0, 1.0]
    x = np.linspace(0, 1, 4)[:, None]
    y = np.linspace(0, 1, 5)[None, :]
    a = hexapod.Sine().height(x, y)
    assert isinstance(a, np.ndarray) and a.shape == (4, 5) and a.dtype == np.float64
    assert hexapod.Sine().gradient(x, y).shape == (4, 5, 2)
    assert hexapod.Sine().height([0.1, 0.2], 0.0).shape == (2,)  # type: ignore[union-attr]
    with pytest.raises(ValueError, match="broadcast"):
        t.height(np.zeros(3), np.zeros(4))
    with pytest.raises(ValueError, match=r"x = NaN is not finite"):
        t.height(math.nan, 0.0)
    with pytest.raises(ValueError, match=r"y = inf is not finite"):
        t.gradient(0.0, [0.0, math.inf])
    with pytest.raises(TypeError):
        t.height(np.array([1j]), 0.0)


def test_ramp_rises_past_its_start_line(rng: np.random.Generator) -> None:
    angle, start, direction = 0.2618, (0.3, -0.1), 0.5
    t = hexapod.Ramp(angle, start=start, direction=direction, base=0.01)
    x, y = rng.uniform(-1, 1.5, (2, 300))
    u = np.array([math.cos(direction), math.sin(direction)])
    s = (x - start[0]) * u[0] + (y - start[1]) * u[1]
    np.testing.assert_allclose(t.height(x, y), 0.01 + math.tan(angle) * np.maximum(s, 0), atol=1e-15)
    g = t.gradient(x, y)
    expected = np.where((s > 0)[:, None], math.tan(angle) * u, 0.0)
    np.testing.assert_allclose(g, expected, atol=1e-15)
    away = np.abs(s) > 1e-4
    np.testing.assert_allclose(g[away], fd_gradient(t, x, y)[away], atol=1e-8)


def test_steps_count_the_risers_passed() -> None:
    t = hexapod.Steps(rise=0.03, run=0.1, count=3, start=(0.2, 0.0), base=-0.01)
    x = np.array([0.0, 0.19, 0.2, 0.25, 0.35, 0.45, 0.5, 5.0])
    expected = -0.01 + 0.03 * np.array([0, 0, 1, 1, 2, 3, 3, 3])
    np.testing.assert_allclose(t.height(x, 0.0), expected, atol=1e-15)
    assert not np.any(t.gradient(x, 0.0))
    down = hexapod.Steps(rise=-0.02, run=0.1, count=2, direction=math.pi)
    assert down.height(-0.15, 0.0) == pytest.approx(-0.04, abs=1e-15)


def test_boxes_take_the_highest_block_containing_the_point() -> None:
    t = hexapod.Boxes(
        [
            {"center": (0.0, 0.0), "size": (0.2, 0.2), "top": 0.04},
            {"center": (0.05, 0.0), "size": (0.1, 0.4), "top": 0.06, "yaw": math.pi / 2},
            {"center": (1.0, 0.0), "size": (0.2, 0.2), "top": -0.03},
        ],
        base=0.005,
    )
    # The second block, turned by 90 degrees, spans x in [-0.15, 0.25], y in [-0.05, 0.05].
    pts = [(-0.08, 0.08), (0.2, 0.0), (0.2, 0.08), (1.0, 0.05), (0.5, 0.5)]
    x, y = np.array(pts).T
    np.testing.assert_allclose(t.height(x, y), [0.04, 0.06, 0.005, -0.03, 0.005], atol=1e-15)
    with pytest.raises(hexapod.TerrainError, match=r"block 1: parameter `size.y`") as e:
        hexapod.Boxes([{"center": (0, 0), "size": (1, 1), "top": 0}, {"center": (0, 0), "size": (1, -1), "top": 0}])
    assert e.value.parameter == "size.y" and e.value.value == -1.0
    with pytest.raises(ValueError, match=r'blocks\[0\]: unknown key "height"'):
        hexapod.Boxes([{"center": (0, 0), "size": (1, 1), "height": 0}])
    with pytest.raises(ValueError, match=r'blocks\[0\]: missing key "top"'):
        hexapod.Boxes([{"center": (0, 0), "size": (1, 1)}])
    with pytest.raises(ValueError, match=r'blocks\[0\]: expected a dict'):
        hexapod.Boxes([(0, 0)])  # type: ignore[list-item]


def test_height_grid_reproduces_a_plane_and_the_nodes(rng: np.random.Generator) -> None:
    res, origin = 0.05, (-0.3, 0.2)
    rows, cols = 7, 9
    xs = origin[0] + res * np.arange(cols)
    ys = origin[1] + res * np.arange(rows)
    plane = 0.1 + 0.2 * xs[None, :] - 0.3 * ys[:, None]
    t = hexapod.HeightGrid(plane, res, origin=origin)
    assert t.resolution == res and t.origin == origin
    np.testing.assert_array_equal(t.heights, plane)
    x = rng.uniform(xs[0], xs[-1], 100)
    y = rng.uniform(ys[0], ys[-1], 100)
    np.testing.assert_allclose(t.height(x, y), 0.1 + 0.2 * x - 0.3 * y, atol=1e-14)
    np.testing.assert_allclose(t.gradient(x, y), np.tile([0.2, -0.3], (100, 1)), atol=1e-12)
    # Bilinear between nodes, constant beyond the border.
    bumps = rng.uniform(-0.02, 0.02, (rows, cols))
    g = hexapod.HeightGrid(bumps, res, origin=origin)
    np.testing.assert_allclose(g.height(xs[None, :], ys[:, None]), bumps, atol=1e-15)
    mid = g.height(xs[2] + 0.5 * res, ys[3] + 0.25 * res)
    expected = 0.75 * 0.5 * (bumps[3, 2] + bumps[3, 3]) + 0.25 * 0.5 * (bumps[4, 2] + bumps[4, 3])
    assert mid == pytest.approx(expected, abs=1e-15)
    assert g.height(xs[-1] + 1.0, ys[0] - 1.0) == pytest.approx(bumps[0, -1], abs=1e-15)


def test_height_grid_errors() -> None:
    with pytest.raises(hexapod.TerrainError, match=r"resolution") as e:
        hexapod.HeightGrid(np.zeros((2, 2)), -0.1)
    assert e.value.parameter == "resolution" and e.value.value == -0.1
    assert isinstance(e.value, ValueError) and isinstance(e.value, hexapod.HexapodError)
    with pytest.raises(hexapod.TerrainError, match=r"1 x 3"):
        hexapod.HeightGrid(np.zeros((1, 3)), 0.1)
    with pytest.raises(hexapod.TerrainError, match=r"row 1, column 0\) = NaN"):
        hexapod.HeightGrid(np.array([[0, 0], [math.nan, 0]]), 0.1)
    with pytest.raises(ValueError, match=r"expected a 2-D array"):
        hexapod.HeightGrid(np.zeros(4), 0.1)
    with pytest.raises(TypeError):
        hexapod.HeightGrid(np.zeros((2, 2), dtype=bool), 0.1)


def test_csv_and_png_files_load_like_the_array(tmp_path: Path, rng: np.random.Generator) -> None:
    heights = np.round(rng.uniform(0, 0.05, (5, 6)), 6)
    csv = tmp_path / "map.csv"
    # The file reads like a map: its first line is the largest y (the default row order).
    np.savetxt(csv, heights[::-1], delimiter=",", fmt="%.6f")
    from_csv = hexapod.HeightGrid.from_csv(csv, 0.1, origin=(1.0, 2.0))
    np.testing.assert_allclose(from_csv.heights, heights, atol=1e-15)
    assert from_csv.origin == (1.0, 2.0)
    same = hexapod.HeightGrid(heights, 0.1, origin=(1.0, 2.0))
    x, y = rng.uniform(0.9, 1.7, (2, 50)) + np.array([[0.0], [1.0]])
    np.testing.assert_allclose(from_csv.height(x, y), same.height(x, y), atol=1e-15)
    flipped = hexapod.HeightGrid.from_csv(csv, 0.1, row_order="first_row_min_y", height_scale=2.0, height_offset=0.5)
    np.testing.assert_allclose(flipped.heights, 0.5 + 2.0 * heights[::-1], atol=1e-15)

    levels = rng.integers(0, 65536, (4, 3)).astype(np.uint16)
    png = tmp_path / "map.png"
    png_gray16(png, levels)
    g = hexapod.HeightGrid.from_png(str(png), 0.02, height_scale=1e-5, height_offset=-0.1)
    np.testing.assert_allclose(g.heights, -0.1 + 1e-5 * levels[::-1].astype(float), atol=1e-15)


def test_heightmap_file_errors(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError):
        hexapod.HeightGrid.from_csv(tmp_path / "missing.csv", 0.1)
    bad = tmp_path / "bad.csv"
    bad.write_text("0,1\n0,oops\n")
    with pytest.raises(hexapod.TerrainError, match=r"bad\.csv.*line 2, column 2") as e:
        hexapod.HeightGrid.from_csv(bad, 0.1)
    assert e.value.path == str(bad)
    with pytest.raises(hexapod.TerrainError, match=r"resolution") as e:
        hexapod.HeightGrid.from_csv(bad, 0.0)
    assert e.value.parameter == "resolution"
    with pytest.raises(ValueError, match=r'row_order="sideways"'):
        hexapod.HeightGrid.from_csv(bad, 0.1, row_order="sideways")  # type: ignore[arg-type]
    notpng = tmp_path / "x.png"
    notpng.write_bytes(b"not a png")
    with pytest.raises(hexapod.TerrainError, match=r"x\.png"):
        hexapod.HeightGrid.from_png(notpng, 0.1)


@pytest.mark.parametrize(
    "make, parameter",
    [
        (lambda: hexapod.Sine(wavelength=0.0), "wavelength"),
        (lambda: hexapod.Sine(amplitude=math.inf), "amplitude"),
        (lambda: hexapod.Ramp(2.0), "angle"),
        (lambda: hexapod.Ramp(0.1, start=(math.nan, 0.0)), "start.x"),
        (lambda: hexapod.Steps(0.02, run=-0.1, count=2), "run"),
        (lambda: hexapod.Steps(0.02, run=0.1, count=0), "count"),
        (lambda: hexapod.Flat(math.nan), "height"),
    ],
)
def test_bad_parameters_name_themselves(make: Callable[[], object], parameter: str) -> None:
    with pytest.raises(hexapod.TerrainError) as e:
        make()
    assert e.value.parameter == parameter
    assert parameter.split(".")[0] in str(e.value)
