"""Paths and types shared by the tests (importable because pytest puts tests/ on sys.path)."""

from __future__ import annotations

import threading
from pathlib import Path
from types import TracebackType
from typing import Any, Callable, Optional, Type

#: crates/hexapod-py/tests -> the repository root.
REPO = Path(__file__).resolve().parents[3]
#: The robot description the built-in model must equal.
URDF = REPO / "robots" / "phantomx_mk2.urdf"
#: The example scripts the tests run.
EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

#: `cli(*args, stdin=[...], check=True)` -> the JSON lines the CLI printed.
CliRunner = Callable[..., "list[dict[str, Any]]"]

#: A 1.2 s tripod walk (50 Hz, seed 3) towards a hidden block: the logs the log tests read.
SHORT_WALK = """
name = "short_walk"
description = "short walk towards a hidden block for the log tests"
duration = 1.2
seed = 3

[command]
gait = "tripod"
vx = 0.05
start = 0.2

[terrain]
type = "flat"

[[obstacles]]
center = [0.5, 0.0, 0.015]
size = [0.1, 0.3, 0.03]
hidden_from_controller = true
"""


def sim_short_walk(cli: CliRunner, tmp_path: Path) -> "tuple[dict[str, Any], Path]":
    """Runs SHORT_WALK with the CLI into tmp_path/out: its JSON report and its MCAP log."""
    scenario = tmp_path / "short_walk.toml"
    scenario.write_text(SHORT_WALK)
    report = cli("sim", str(scenario), "--json", "--out", str(tmp_path / "out"))[-1]
    return report, Path(report["log"])


class Spinner:
    """A thread counting as fast as the GIL lets it: `count` grows only while the GIL is free.

    The GIL-release tests: a native call that held the GIL would let it count (next to)
    nothing while the call runs. Used as a context manager (started on entry, joined on exit).
    """

    def __init__(self) -> None:
        self.count = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._spin)

    def _spin(self) -> None:
        while not self._stop.is_set():
            self.count += 1

    def __enter__(self) -> "Spinner":
        self._thread.start()
        return self

    def __exit__(
        self,
        kind: Optional[Type[BaseException]],
        value: Optional[BaseException],
        traceback: Optional[TracebackType],
    ) -> None:
        self._stop.set()
        self._thread.join()
