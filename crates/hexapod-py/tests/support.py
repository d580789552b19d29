"""Paths and types shared by the tests (importable because pytest puts tests/ on sys.path)."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable

#: crates/hexapod-py/tests -> the repository root.
REPO = Path(__file__).resolve().parents[3]
#: The robot description the built-in model must equal.
URDF = REPO / "robots" / "phantomx_mk2.urdf"
#: The example scripts the tests run.
EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

#: `cli(*args, stdin=[...], check=True)` -> the JSON lines the CLI printed.
CliRunner = Callable[..., "list[dict[str, Any]]"]
