"""Reading a hexapod MCAP log: the decoded messages of each topic, in log-time order."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory


@dataclass
class Log:
    """A run's MCAP log, decoded (protobuf Foxglove messages; times in s since the start).

    Each topic's messages are ``(time, message)`` pairs in log-time order; a message is the
    decoded protobuf object (``foxglove.FrameTransforms`` for ``/tf``, ...).
    """

    path: Path
    urdf: bytes | None = None
    metadata: dict[str, dict[str, str]] = field(default_factory=dict)
    topics: dict[str, list[tuple[float, Any]]] = field(default_factory=dict)

    def messages(self, topic: str) -> list[tuple[float, Any]]:
        """The ``(time s, message)`` pairs of ``topic`` (empty if the log has none)."""
        return self.topics.get(topic, [])


def read_log(path: str | Path) -> Log:
    """Reads and decodes the hexapod MCAP log at ``path``.

    Raises ``FileNotFoundError`` for a missing file and ``ValueError`` naming the file for
    one that is not a readable MCAP log (no summary: recover it with ``hexapod log recover``).
    """
    path = Path(path)
    log = Log(path=path)
    with path.open("rb") as f:
        try:
            reader = make_reader(f, decoder_factories=[DecoderFactory()])
            for attachment in reader.iter_attachments():
                if attachment.name == "robot.urdf":
                    log.urdf = attachment.data
            log.metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
            for _schema, channel, message, decoded in reader.iter_decoded_messages(log_time_order=True):
                log.topics.setdefault(channel.topic, []).append((message.log_time * 1e-9, decoded))
        except Exception as e:  # the readers raise many kinds (struct, protobuf, OS) on a bad file
            raise ValueError(
                f"{path}: not a readable MCAP log ({type(e).__name__}: {e}); an unfinished log can be "
                "rewritten with "
                "`hexapod log recover`"
            ) from e
    if not log.messages("/tf"):
        raise ValueError(f"{path}: no /tf messages: not a hexapod run log")
    return log
