"""Reading a hexapod MCAP log: its URDF and metadata, then its decoded messages in one pass."""

from __future__ import annotations

import json
from pathlib import Path
from types import TracebackType
from typing import Any, BinaryIO, Callable, Iterator

from mcap.decoder import DecoderFactory as McapDecoderFactory
from mcap.reader import McapReader, make_reader
from mcap.records import Schema
from mcap_protobuf.decoder import DecoderFactory


class _JsonDecoderFactory(McapDecoderFactory):
    """Decodes JSON channels (``/robot_description``, ``std_msgs/String``) into dicts."""

    def decoder_for(self, message_encoding: str, schema: Schema | None) -> Callable[[bytes], Any] | None:
        return json.loads if message_encoding == "json" else None


class LogReader:
    """An open hexapod MCAP log (protobuf Foxglove messages), a context manager.

    ``urdf`` is the attached robot description (``None`` if the log has none), ``metadata``
    the metadata records by name; ``messages()`` yields ``(topic, time s, message)`` in log
    time order, each message decoded (``foxglove.FrameTransforms`` for ``/tf``, ..., a dict
    for the JSON ``/robot_description``), without holding the log in memory.

    Raises ``FileNotFoundError`` for a missing file, and ``ValueError`` naming the file for one
    that is not a finished hexapod log (an unfinished one: ``hexapod log recover`` first).
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self._file: BinaryIO = self.path.open("rb")
        try:
            self._reader: McapReader = make_reader(self._file, decoder_factories=[DecoderFactory(), _JsonDecoderFactory()])
            summary = self._reader.get_summary()
            if summary is None:
                raise ValueError("no summary")
            topics = {c.topic for c in summary.channels.values()}
            self.urdf: bytes | None = next(
                (a.data for a in self._reader.iter_attachments() if a.name == "robot.urdf"), None
            )
            self.metadata: dict[str, dict[str, str]] = {
                m.name: dict(m.metadata) for m in self._reader.iter_metadata()
            }
        except Exception as e:  # the readers raise many kinds (struct, protobuf, OS) on a bad file
            self._file.close()
            raise self._unreadable(e) from e
        if "/tf" not in topics:
            self._file.close()
            raise ValueError(f"{self.path}: no /tf channel: not a hexapod run log")

    def _unreadable(self, e: Exception) -> ValueError:
        return ValueError(
            f"{self.path}: not a readable MCAP log ({type(e).__name__}: {e}); an unfinished log "
            "can be rewritten with `hexapod log recover`"
        )

    def messages(self) -> Iterator[tuple[str, float, Any]]:
        """``(topic, time s since the start, decoded message)`` in log-time order."""
        try:
            for _schema, channel, message, decoded in self._reader.iter_decoded_messages(log_time_order=True):
                yield channel.topic, message.log_time * 1e-9, decoded
        except Exception as e:
            raise self._unreadable(e) from e

    def close(self) -> None:
        """Closes the file."""
        self._file.close()

    def __enter__(self) -> LogReader:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        value: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        self.close()
