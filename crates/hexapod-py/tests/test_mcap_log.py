"""The MCAP log of `hexapod sim`, read back with the independent Python `mcap` reader.

Checks topics, schemas and encodings, message counts, monotonic log time per channel, the URDF
attachment, the run metadata, and the decoded content of a /tf message.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Callable

from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory
from support import sim_short_walk


EXPECTED = {
    ("/tf", "foxglove.FrameTransforms"),
    ("/joint_states", "foxglove.JointStates"),
    ("/terrain", "foxglove.Grid"),
    ("/markers", "foxglove.SceneUpdate"),
    ("/robot_description", "std_msgs/String"),
}


def run_sim(cli: Callable[..., list[dict[str, Any]]], tmp_path: Path) -> tuple[dict[str, Any], Path]:
    return sim_short_walk(cli, tmp_path)


def test_log_has_the_foxglove_topics_counts_and_monotonic_time(
    cli: Callable[..., list[dict[str, Any]]], tmp_path: Path
) -> None:
    report, log = run_sim(cli, tmp_path)
    ticks = round(1.2 * 50)
    assert abs(report["metrics"]["duration"] - 1.2) < 1e-9
    with log.open("rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None
        got = {
            (c.topic, summary.schemas[c.schema_id].name)
            for c in summary.channels.values()
        }
        assert EXPECTED <= got, EXPECTED - got
        legs = [name for topic, name in got if topic == "/legs"]
        assert len(legs) == 1 and legs[0].endswith("LegStates"), legs
        for c in summary.channels.values():
            # Protobuf for Rerun; the robot description is JSON, as Foxglove reads std_msgs/String.
            want = ("json", "jsonschema") if c.topic == "/robot_description" else ("protobuf", "protobuf")
            assert (c.message_encoding, summary.schemas[c.schema_id].encoding) == want, c.topic
        counts: dict[str, int] = {}
        last: dict[int, int] = {}
        for _schema, channel, message in reader.iter_messages(log_time_order=False):
            assert message.log_time >= last.get(channel.id, 0), channel.topic
            last[channel.id] = message.log_time
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
        for topic in ("/tf", "/joint_states", "/markers", "/legs"):
            assert counts[topic] == ticks, (topic, counts[topic])
        assert counts["/terrain"] == 1
        assert counts["/robot_description"] == 1
        assert summary.statistics.message_count == sum(counts.values())
        attachments = list(reader.iter_attachments())
        assert [a.name for a in attachments] == ["robot.urdf"]
        assert b'<robot name="phantomx_mk2">' in attachments[0].data
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
        assert metadata["run"]["scenario"] == "short_walk"
        assert metadata["run"]["seed"] == "3"
        assert "hidden_from_controller = true" in metadata["run"]["scenario_toml"]


def test_tf_messages_decode_to_the_urdf_frame_tree(
    cli: Callable[..., list[dict[str, Any]]], tmp_path: Path
) -> None:
    _report, log = run_sim(cli, tmp_path)
    with log.open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        first = None
        for _schema, _channel, _message, decoded in reader.iter_decoded_messages(topics=["/tf"]):
            first = decoded
            break
    assert first is not None
    pairs = {(t.parent_frame_id, t.child_frame_id) for t in first.transforms}
    assert ("world", "base_link") in pairs
    for leg in ("lf", "lm", "lr", "rf", "rm", "rr"):
        assert ("base_link", f"{leg}_coxa_link") in pairs
        assert (f"{leg}_coxa_link", f"{leg}_femur_link") in pairs
        assert (f"{leg}_femur_link", f"{leg}_tibia_link") in pairs
        assert (f"{leg}_tibia_link", f"{leg}_foot") in pairs
    assert len(first.transforms) == 25
    body = next(t for t in first.transforms if t.child_frame_id == "base_link")
    # The robot stands 100 mm above the ground plus the 8 mm foot sphere, within servo sag.
    assert 0.095 < body.translation.z < 0.112


def test_robot_description_topic_is_the_attached_urdf(
    cli: Callable[..., list[dict[str, Any]]], tmp_path: Path
) -> None:
    # Foxglove's 3D panel loads the robot from this topic when it opens the file.
    _report, log = run_sim(cli, tmp_path)
    with log.open("rb") as f:
        reader = make_reader(f)
        urdf = next(a.data for a in reader.iter_attachments() if a.name == "robot.urdf")
        found = [
            (message.log_time, json.loads(message.data))
            for _schema, _channel, message in reader.iter_messages(topics=["/robot_description"])
        ]
    assert len(found) == 1
    log_time, description = found[0]
    assert log_time == 0
    assert description["data"].encode() == urdf
