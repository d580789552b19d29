"""`hexapod.rerun`: a short simulated run's MCAP log converted to a Rerun recording, read back
with Rerun's own reader: every entity is there with one row per tick, and the values are the
log's (foot points, body height, torques)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any, Callable

import pytest
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory
from support import sim_short_walk

rr_chunk = pytest.importorskip("rerun.chunk")
import hexapod.rerun as hrr  # noqa: E402 (after the skip: needs the rerun extra)

TICKS = round(1.2 * 50)
FRAMES = ["base_link"] + [
    f"{leg}_{part}" for leg in hrr.LEGS for part in ("coxa_link", "femur_link", "tibia_link", "foot")
]


def run_sim(cli: Callable[..., list[dict[str, Any]]], tmp_path: Path) -> Path:
    return sim_short_walk(cli, tmp_path)[1]


def read_rrd(path: Path) -> dict[str, list[Any]]:
    """Each entity path's chunks (static and temporal), by Rerun's reader."""
    chunks: dict[str, list[Any]] = {}
    for chunk in rr_chunk.RrdReader(path).stream():
        chunks.setdefault(chunk.entity_path, []).append(chunk)
    return chunks


def column(chunks: list[Any], name: str) -> list[Any]:
    """The values of component column `name` over `chunks`, in time order."""
    rows: list[tuple[int, Any]] = []
    for c in chunks:
        batch = c.to_record_batch()
        if name not in batch.schema.names:
            continue
        times = batch.column(hrr.TIMELINE).cast("int64").to_pylist() if not c.is_static else [0] * c.num_rows
        rows.extend(zip(times, batch.column(name).to_pylist()))
    return [v for _t, v in sorted(rows, key=lambda r: r[0])]


def markers_feet(log: Path) -> list[list[list[float]]]:
    """The foot spheres' centres of every /markers message, decoded from the MCAP."""
    feet = []
    with log.open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for _s, _c, _m, update in reader.iter_decoded_messages(topics=["/markers"]):
            spheres = next(e for e in update.entities if e.id == "feet").spheres
            feet.append([[s.pose.position.x, s.pose.position.y, s.pose.position.z] for s in spheres])
    return feet


def joint_efforts(log: Path, joint: str) -> list[tuple[float, float]]:
    """The sensed and the model torque of `joint` in every /joint_states message."""
    out = []
    with log.open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for _s, _c, _m, states in reader.iter_decoded_messages(topics=["/joint_states"]):
            by_name = {j.name: j.effort for j in states.joints}
            out.append((by_name[joint], by_name[f"{joint}/command"]))
    return out


def test_recording_has_every_entity_with_the_logs_values(
    cli: Callable[..., list[dict[str, Any]]], tmp_path: Path
) -> None:
    log = run_sim(cli, tmp_path)
    summary = hrr.convert(log, tmp_path / "run.rrd")
    assert summary.rrd == tmp_path / "run.rrd" and summary.ticks == TICKS
    assert abs(summary.duration - 1.2) < 1e-9
    chunks = read_rrd(summary.rrd)
    assert set(summary.entities) <= set(chunks)

    # The robot: every link's URDF geometry, and every /tf frame once per tick.
    for link in ["base_link"] + [f"{leg}_{j}_link" for leg in hrr.LEGS for j in hrr.JOINTS]:
        assert f"/world/phantomx_mk2/visual_geometries/{link}/visual_0" in chunks, link
    for frame in FRAMES:
        assert len(column(chunks[f"/tf/{frame}"], "Transform3D:translation")) == TICKS, frame
        assert {c[0] for c in column(chunks[f"/tf/{frame}"], "Transform3D:child_frame")} == {frame}

    # Terrain mesh, obstacle box (half sizes, red: hidden), feet, polygon, series.
    (vertices,) = column(chunks["/world/terrain"], "Mesh3D:vertex_positions")
    assert len(vertices) > 1000 and all(abs(v[2]) < 1e-6 for v in vertices)
    (half,) = column(chunks["/world/obstacles"], "Boxes3D:half_sizes")
    assert half == [pytest.approx([0.05, 0.15, 0.015])]
    (colors,) = column(chunks["/world/obstacles"], "Boxes3D:colors")
    assert colors[0] >> 24 > 200  # RGBA packed: red
    feet = column(chunks["/world/feet"], "Points3D:positions")
    assert len(feet) == TICKS
    for got, want in zip(feet, markers_feet(log)):
        assert got == [pytest.approx(p, abs=1e-6) for p in want]
    polygons = column(chunks["/world/support_polygon"], "LineStrips3D:strips")
    assert len(polygons) == TICKS
    assert len(polygons[0][0]) == 7 and polygons[0][0][0] == polygons[0][0][-1]  # six feet, closed
    height = column(chunks["/body/height"], "Scalars:scalars")
    z = column(chunks["/tf/base_link"], "Transform3D:translation")
    assert [h[0] for h in height] == pytest.approx([t[0][2] for t in z])
    tilt = column(chunks["/body/tilt"], "Scalars:scalars")
    assert len(tilt) == TICKS and max(t[0] for t in tilt) < 0.05
    for leg in hrr.LEGS:
        for joint in hrr.JOINTS:
            for path in (f"/joints/{leg}/{joint}/measured", f"/joints/{leg}/{joint}/commanded",
                         f"/torque/{leg}/{joint}/sensed", f"/torque/{leg}/{joint}/model"):
                assert len(column(chunks[path], "Scalars:scalars")) == TICKS, path
        for series in ("contact", "touching"):
            values = column(chunks[f"/legs/{leg}/{series}"], "Scalars:scalars")
            assert {c[0] for c in values} <= {0.0, 1.0} and len(values) == TICKS, series
    # Sensed and model torques are the /joint_states efforts of the joint and its command.
    efforts = joint_efforts(log, "rf_femur_joint")
    sensed = [v[0] for v in column(chunks["/torque/rf/femur/sensed"], "Scalars:scalars")]
    model = [v[0] for v in column(chunks["/torque/rf/femur/model"], "Scalars:scalars")]
    assert sensed == pytest.approx([e[0] for e in efforts]) and model == pytest.approx([e[1] for e in efforts])
    assert any(abs(m) > 0.05 for m in model)


def test_cli_writes_beside_the_log_and_names_a_bad_file(
    cli: Callable[..., list[dict[str, Any]]], tmp_path: Path
) -> None:
    log = run_sim(cli, tmp_path)
    done = subprocess.run([sys.executable, "-m", "hexapod.rerun", str(log)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)
    assert report["rrd"] == str(log.with_suffix(".rrd")) and report["ticks"] == TICKS
    assert log.with_suffix(".rrd").stat().st_size > 10_000

    # Not an MCAP, only its magic, a truncated log: an error naming the file, no traceback.
    truncated = log.read_bytes()[:5000]
    for name, content in [("text.mcap", b"hello"), ("magic.mcap", b"\x89MCAP0\r\n"), ("cut.mcap", truncated)]:
        bad = tmp_path / name
        bad.write_bytes(content)
        done = subprocess.run([sys.executable, "-m", "hexapod.rerun", str(bad)], capture_output=True, text=True)
        assert done.returncode == 1, (name, done.stderr)
        assert str(bad) in json.loads(done.stdout)["error"]["message"], name
        assert "Traceback" not in done.stderr, done.stderr
        with pytest.raises(ValueError, match="not a readable MCAP log"):
            hrr.convert(bad)
    with pytest.raises(FileNotFoundError):
        hrr.convert(tmp_path / "missing.mcap")
