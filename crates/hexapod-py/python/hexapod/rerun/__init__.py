"""Rerun recordings of hexapod runs: ``convert`` turns a run's MCAP log into a ``.rrd`` file.

Rerun's own MCAP import reads only ``/tf`` of our log; this converter draws everything, on the
timeline ``sim_time`` (s since the start of the run):

| entity | what | from |
|---|---|---|
| ``/world/<robot>`` | the robot's links (URDF boxes and spheres; ``<robot>`` is its name, ``phantomx_mk2``), posed by the ``/tf`` frames | the ``robot.urdf`` attachment, ``/tf`` |
| ``/tf/<frame>`` | ``world → base_link → <leg>_coxa_link → … → <leg>_foot`` (named frames) | ``/tf`` |
| ``/world/terrain`` | the terrain as a triangle mesh | ``/terrain`` |
| ``/world/obstacles`` | boxes, red where hidden from the controller | ``/markers`` |
| ``/world/feet`` | foot points, green in contact, grey in swing | ``/markers`` |
| ``/world/support_polygon`` | the stance feet's polygon | ``/markers`` |
| ``/body/{tilt,roll,pitch}`` (rad), ``/body/height`` (m) | body attitude and height | ``/tf`` |
| ``/joints/<leg>/<joint>/{measured,commanded}`` | joint angles (rad) | ``/joint_states`` |
| ``/torque/<leg>/<joint>/{sensed,model}`` | sensed and dynamic-model torques (N·m) | ``/joint_states`` |
| ``/legs/<leg>/{contact,swing,touching}`` | 1 or 0 (``touching``: the controller's contact estimate) | ``/legs`` |
| ``/log`` | controller and run-loop events | ``/log`` |

The recording carries a default layout: the 3D scene beside the body, right-front joint and
torque plots. It needs the ``rerun`` extra (``pip install 'hexapod[rerun]'``: ``rerun-sdk``,
whose ``rerun`` command is also the viewer, and the ``mcap`` readers). From the shell::

    python -m hexapod.rerun out/flat_walk/flat_walk.mcap        # writes out/flat_walk/flat_walk.rrd
    rerun out/flat_walk/flat_walk.rrd
"""

from __future__ import annotations

import re
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any


def _require_extra() -> None:
    """Fails with the install command if the extra's packages (the Rerun SDK 0.41 with
    `rerun.urdf`, the MCAP readers) are missing."""
    try:
        import mcap_protobuf.decoder  # noqa: F401
        import rerun.urdf  # noqa: F401
    except ImportError as e:
        raise ImportError(
            f"hexapod.rerun needs the `rerun` extra ({e}): pip install 'hexapod[rerun]' "
            "(rerun-sdk 0.41, mcap, mcap-protobuf-support)"
        ) from e


_require_extra()

import numpy as np  # noqa: E402
import rerun as rr  # noqa: E402
import rerun.blueprint as rrb  # noqa: E402
from rerun.urdf import UrdfTree  # noqa: E402

from ._log import LogReader
from ._scene import body_angles, rgba, terrain_mesh

__all__ = ["ConvertSummary", "LogReader", "blueprint", "convert", "TIMELINE"]

#: The recording's timeline: run time in seconds.
TIMELINE = "sim_time"
LEGS = ("lf", "lm", "lr", "rf", "rm", "rr")
JOINTS = ("coxa", "femur", "tibia")
FOOT_RADIUS = 0.008


@dataclass(frozen=True)
class ConvertSummary:
    """What ``convert`` wrote: the file, the number of ticks (``/tf`` messages), the run's
    length (s) and every entity path logged."""

    rrd: Path
    ticks: int
    duration: float
    entities: tuple[str, ...]


def blueprint(robot: str = "phantomx_mk2", time_panel: rrb.TimePanel | None = None) -> rrb.Blueprint:
    """The recordings' default layout: the 3D scene (the camera following the body of the
    URDF robot named ``robot``; collision shapes hidden) beside the body and right-front leg
    plots, playing from the start unless ``time_panel`` says otherwise."""
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(
                origin="/world",
                contents=["$origin/**", f"- /world/{robot}/collision_geometries/**"],
                name="robot and terrain",
                spatial_information=rrb.SpatialInformation(target_frame="world"),
                eye_controls=rrb.EyeControls3D(
                    position=[-0.45, -0.55, 0.4],
                    look_target=[0.05, 0.0, 0.05],
                    eye_up=[0.0, 0.0, 1.0],
                    tracking_entity=f"/world/{robot}/visual_geometries/base_link/visual_0",
                ),
            ),
            rrb.Vertical(
                rrb.TimeSeriesView(origin="/body", name="body tilt, roll, pitch (rad), height (m)"),
                rrb.TimeSeriesView(origin="/joints/rf", name="right-front joints (rad)"),
                rrb.TimeSeriesView(origin="/torque/rf", name="right-front torques: sensed vs model (N·m)"),
            ),
            column_shares=[3, 2],
        ),
        time_panel if time_panel is not None else rrb.TimePanel(timeline=TIMELINE, state="collapsed"),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
    )


class _Writer:
    """One recording being written: logs, buffers the time series and sends them as columns
    every ``FLUSH_TICKS`` ticks (so a long log is converted in bounded memory), and remembers
    each entity path."""

    def __init__(self, rec: rr.RecordingStream) -> None:
        self.rec = rec
        self.entities: set[str] = set()
        self.scalars: dict[str, tuple[list[float], list[float]]] = {}
        self.transforms: dict[str, tuple[str, list[float], list[list[float]], list[list[float]]]] = {}

    def log(self, path: str, *what: Any, static: bool = False) -> None:
        self.entities.add(path)
        self.rec.log(path, *what, static=static)

    def scalar(self, path: str, t: float, value: float) -> None:
        times, values = self.scalars.setdefault(path, ([], []))
        times.append(t)
        values.append(value)

    def transform(self, t: float, tf: Any) -> None:
        entry = self.transforms.setdefault(tf.child_frame_id, (tf.parent_frame_id, [], [], []))
        entry[1].append(t)
        entry[2].append([tf.translation.x, tf.translation.y, tf.translation.z])
        entry[3].append([tf.rotation.x, tf.rotation.y, tf.rotation.z, tf.rotation.w])

    def flush(self) -> None:
        """Sends the buffered columns."""
        for path, (times, values) in self.scalars.items():
            if times:
                self.entities.add(path)
                self.rec.send_columns(
                    path,
                    indexes=[rr.TimeColumn(TIMELINE, duration=np.asarray(times))],
                    columns=rr.Scalars.columns(scalars=np.asarray(values)),
                )
        for child, (parent, times, translation, quaternion) in self.transforms.items():
            if times:
                path = f"/tf/{child}"
                self.entities.add(path)
                self.rec.send_columns(
                    path,
                    indexes=[rr.TimeColumn(TIMELINE, duration=np.asarray(times))],
                    columns=rr.Transform3D.columns(
                        translation=np.asarray(translation),
                        quaternion=np.asarray(quaternion),
                        parent_frame=[parent] * len(times),
                        child_frame=[child] * len(times),
                    ),
                )
        self.scalars.clear()
        self.transforms.clear()


#: Ticks of time series buffered before they are sent.
FLUSH_TICKS = 1000


def _robot_name(urdf: bytes | None) -> str:
    """The `<robot name=...>` of the attached URDF (the URDF loader's entity name)."""
    if urdf is not None:
        m = re.search(rb'<robot[^>]*\sname="([^"]+)"', urdf)
        if m:
            return m.group(1).decode()
    return "robot"


def _robot(w: _Writer, urdf: bytes | None) -> None:
    """The URDF's links: static geometry in the link frames, which `/tf` poses."""
    if urdf is None:
        return
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "robot.urdf"
        path.write_bytes(urdf)
        tree = UrdfTree.from_file_path(path, entity_path_prefix="world")
        tree.log_urdf_to_recording(w.rec)
    w.entities.add(f"/world/{tree.name}")


def _frames(w: _Writer, t: float, msg: Any) -> None:
    """`/tf` as named-frame transforms, one entity per child frame, and the body series."""
    for tf in msg.transforms:
        w.transform(t, tf)
        if tf.child_frame_id == "base_link":
            for name, value in zip(("tilt", "roll", "pitch"), body_angles(tf.rotation)):
                w.scalar(f"/body/{name}", t, value)
            w.scalar("/body/height", t, tf.translation.z)


def _terrain(w: _Writer, _t: float, grid: Any) -> None:
    vertices, triangles, normals, colors = terrain_mesh(grid)
    mesh = rr.Mesh3D(vertex_positions=vertices, triangle_indices=triangles, vertex_normals=normals, vertex_colors=colors)
    w.log("/world/terrain", mesh, static=True)


def _markers(w: _Writer, t: float, update: Any) -> None:
    """Feet and support polygon; the obstacles once, static (they do not move)."""
    w.rec.set_time(TIMELINE, duration=t)
    for entity in update.entities:
        if entity.id == "feet":
            spheres = entity.spheres
            w.log(
                "/world/feet",
                rr.Points3D(
                    [[s.pose.position.x, s.pose.position.y, s.pose.position.z] for s in spheres],
                    radii=[s.size.x / 2 for s in spheres],
                    colors=[rgba(s.color) for s in spheres],
                    labels=list(LEGS[: len(spheres)]),
                    show_labels=False,
                ),
            )
        elif entity.id == "support_polygon":
            lines = entity.lines
            strips = [[[p.x, p.y, p.z] for p in line.points] for line in lines]
            w.log(
                "/world/support_polygon",
                rr.LineStrips3D(
                    [s + s[:1] for s in strips],
                    radii=[line.thickness / 2 for line in lines],
                    colors=[rgba(line.color) for line in lines],
                ),
            )
        elif entity.id == "obstacles" and entity.cubes and "/world/obstacles" not in w.entities:
            cubes = entity.cubes
            w.log(
                "/world/obstacles",
                rr.Boxes3D(
                    centers=[[c.pose.position.x, c.pose.position.y, c.pose.position.z] for c in cubes],
                    half_sizes=[[c.size.x / 2, c.size.y / 2, c.size.z / 2] for c in cubes],
                    quaternions=[
                        rr.Quaternion(xyzw=[c.pose.orientation.x, c.pose.orientation.y, c.pose.orientation.z, c.pose.orientation.w])
                        for c in cubes
                    ],
                    colors=[rgba(c.color) for c in cubes],
                    fill_mode="solid",
                ),
                static=True,
            )


def _joints(w: _Writer, t: float, msg: Any) -> None:
    """`/joint_states`: `<leg>_<joint>_joint` measured, `.../command` commanded; their efforts
    are the sensed and the model torques."""
    for j in msg.joints:
        name, _, command = j.name.partition("/")
        leg, _, rest = name.partition("_")
        joint = rest.removesuffix("_joint")
        angle, torque = ("commanded", "model") if command else ("measured", "sensed")
        w.scalar(f"/joints/{leg}/{joint}/{angle}", t, j.position)
        if j.HasField("effort"):
            w.scalar(f"/torque/{leg}/{joint}/{torque}", t, j.effort)


def _legs(w: _Writer, t: float, msg: Any) -> None:
    for leg in msg.legs:
        w.scalar(f"/legs/{leg.name}/contact", t, float(leg.contact))
        w.scalar(f"/legs/{leg.name}/swing", t, float(leg.swing))
        w.scalar(f"/legs/{leg.name}/touching", t, float(leg.touching))


_LEVELS = {1: "DEBUG", 2: "INFO", 3: "WARN", 4: "ERROR", 5: "CRITICAL"}


def _event(w: _Writer, t: float, msg: Any) -> None:
    w.rec.set_time(TIMELINE, duration=t)
    w.log("/log", rr.TextLog(msg.message, level=_LEVELS.get(msg.level, "INFO")))


_HANDLERS = {
    "/tf": _frames,
    "/terrain": _terrain,
    "/markers": _markers,
    "/joint_states": _joints,
    "/legs": _legs,
    "/log": _event,
}


def convert(mcap: str | Path, rrd: str | Path | None = None) -> ConvertSummary:
    """Converts the hexapod MCAP log ``mcap`` into the Rerun recording ``rrd`` (default: the
    log's path with ``.rrd``), with the robot, terrain, feet, support polygon, obstacles and
    time series described in the module documentation. One pass over the log: memory does not
    grow with its length.

    Raises ``FileNotFoundError`` for a missing log, ``ValueError`` naming the file for one
    that is not a finished hexapod log.
    """
    mcap = Path(mcap)
    rrd = Path(rrd) if rrd is not None else mcap.with_suffix(".rrd")
    with LogReader(mcap) as log:
        scenario = log.metadata.get("run", {}).get("scenario", mcap.stem)
        rec = rr.RecordingStream("hexapod", recording_id=f"{scenario}-{mcap.stem}")
        rec.save(rrd, default_blueprint=blueprint(_robot_name(log.urdf)))
        w = _Writer(rec)
        ticks, duration = 0, 0.0
        try:
            w.log("/world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, rr.CoordinateFrame("world"), static=True)
            for path in ("/world/terrain", "/world/obstacles", "/world/feet", "/world/support_polygon"):
                w.rec.log(path, rr.CoordinateFrame("world"), static=True)
            _robot(w, log.urdf)
            for topic, t, msg in log.messages():
                handler = _HANDLERS.get(topic)
                if handler is not None:
                    handler(w, t, msg)
                if topic == "/tf":
                    ticks, duration = ticks + 1, t
                    if ticks % FLUSH_TICKS == 0:
                        w.flush()
            w.flush()
        finally:
            rec.flush()
            rec.disconnect()
    return ConvertSummary(rrd=rrd, ticks=ticks, duration=duration, entities=tuple(sorted(w.entities)))
