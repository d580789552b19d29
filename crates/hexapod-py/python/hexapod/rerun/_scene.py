"""Geometry from the log's messages, as numpy arrays: the terrain mesh, body angles, colours."""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[np.float64]

#: The most terrain vertices a recording gets: a larger grid is subsampled evenly.
MAX_TERRAIN_VERTICES = 250_000


def terrain_mesh(grid: Any) -> tuple[Array, npt.NDArray[np.uint32], Array, npt.NDArray[np.uint8]]:
    """A ``foxglove.Grid`` with a FLOAT32 ``elevation`` field as a triangle mesh.

    Returns vertex positions (N, 3) at the cell centres (world frame, m), triangle indices
    (M, 3), vertex normals (N, 3) and RGBA vertex colours (N, 4) shaded by height.
    Raises ``ValueError`` if the grid has no ``elevation`` field of FLOAT32 cells.
    """
    field = next((f for f in grid.fields if f.name == "elevation"), None)
    if field is None or field.type != 7:  # foxglove.PackedElementField.NumericType.FLOAT32
        raise ValueError("/terrain: the grid has no FLOAT32 `elevation` field")
    cols = int(grid.column_count)
    row_stride, cell_stride = int(grid.row_stride), int(grid.cell_stride)
    rows = len(grid.data) // row_stride
    at = np.arange(rows)[:, None] * row_stride + np.arange(cols)[None, :] * cell_stride + field.offset
    cells = np.frombuffer(grid.data, dtype=np.uint8)[at[..., None] + np.arange(4)]
    height = np.ascontiguousarray(cells).view("<f4")[..., 0].astype(np.float64)
    step = max(1, int(np.ceil(np.sqrt(rows * cols / MAX_TERRAIN_VERTICES))))
    height = height[::step, ::step]
    r, c = height.shape
    cell = np.array([grid.cell_size.x, grid.cell_size.y]) * step
    origin = np.array([grid.pose.position.x, grid.pose.position.y, grid.pose.position.z])
    x = origin[0] + (np.arange(c) + 0.5) * cell[0]
    y = origin[1] + (np.arange(r) + 0.5) * cell[1]
    xx, yy = np.meshgrid(x, y)
    vertices = np.stack([xx, yy, height + origin[2]], axis=-1).reshape(-1, 3)
    k = np.arange(r * c, dtype=np.uint32).reshape(r, c)
    a, b, d, e = k[:-1, :-1], k[:-1, 1:], k[1:, :-1], k[1:, 1:]
    triangles = np.concatenate([np.stack([a, b, e], -1).reshape(-1, 3), np.stack([a, e, d], -1).reshape(-1, 3)])
    dz_dy, dz_dx = np.gradient(height, cell[1], cell[0]) if r > 1 and c > 1 else (np.zeros_like(height),) * 2
    normals = np.stack([-dz_dx, -dz_dy, np.ones_like(height)], axis=-1).reshape(-1, 3)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    span = float(np.ptp(height))
    shade = (height - height.min()) / span if span > 1e-9 else np.zeros_like(height)
    low, high = np.array([150.0, 140.0, 120.0]), np.array([210.0, 190.0, 150.0])
    rgb = low + shade.reshape(-1, 1) * (high - low)
    colors = np.concatenate([rgb, np.full((rgb.shape[0], 1), 255.0)], axis=1).astype(np.uint8)
    return vertices, triangles, normals, colors


def body_angles(q: Any) -> tuple[float, float, float]:
    """Tilt (angle between the body's z axis and the world's), roll and pitch (rad) of the
    body rotation quaternion ``q`` (R = Rz(yaw)·Ry(pitch)·Rx(roll))."""
    x, y, z, w = q.x, q.y, q.z, q.w
    r20 = 2.0 * (x * z - w * y)
    r21 = 2.0 * (y * z + w * x)
    r22 = 1.0 - 2.0 * (x * x + y * y)
    tilt = float(np.arccos(np.clip(r22, -1.0, 1.0)))
    return tilt, float(np.arctan2(r21, r22)), float(np.arcsin(np.clip(-r20, -1.0, 1.0)))


def rgba(color: Any) -> list[int]:
    """A Foxglove colour (components in [0, 1]) as 8-bit RGBA."""
    return [round(255 * min(max(float(v), 0.0), 1.0)) for v in (color.r, color.g, color.b, color.a)]
