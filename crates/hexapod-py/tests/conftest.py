"""Shared fixtures of the hexapod test suite.

The suite tests the *installed* wheel (scripts/py-test.sh installs it into .venv); the
source tree's python/ directory is never on sys.path (test_package checks it).
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path
from typing import Any, Iterator

import numpy as np
import pytest

import hexapod

from support import REPO, CliRunner


@pytest.fixture(scope="session")
def robot() -> hexapod.Robot:
    """The built-in PhantomX Mark II."""
    return hexapod.Robot()


@pytest.fixture
def rng() -> np.random.Generator:
    """A seeded generator: every run draws the same numbers."""
    return np.random.default_rng(20211219)


def _find_cli() -> Path | None:
    """The `hexapod` CLI: $HEXAPOD_BIN, else the newest of target/{release,debug}/hexapod."""
    env = os.environ.get("HEXAPOD_BIN")
    if env:
        path = Path(env)
        if not (path.is_file() and os.access(path, os.X_OK)):
            raise pytest.UsageError(f"HEXAPOD_BIN={env} is not an executable file")
        return path
    candidates = [REPO / "target" / p / "hexapod" for p in ("release", "debug")]
    found = [c for c in candidates if c.is_file() and os.access(c, os.X_OK)]
    return max(found, key=lambda c: c.stat().st_mtime) if found else None


@pytest.fixture(scope="session")
def cli() -> Iterator[CliRunner]:
    """Runs the CLI with arguments and optional stdin lines; returns its JSON lines.

    Skips when no binary exists (set HEXAPOD_BIN or run `cargo build`; scripts/py-test.sh
    builds it and sets HEXAPOD_BIN, so there these tests always run).
    """
    path = _find_cli()
    if path is None:
        pytest.skip("hexapod CLI not built: run `cargo build` or set HEXAPOD_BIN")

    def run(*args: str, stdin: list[dict[str, Any]] | None = None, check: bool = True) -> list[dict[str, Any]]:
        text = "".join(json.dumps(line) + "\n" for line in stdin) if stdin is not None else None
        proc = subprocess.run(
            [str(path), *args], input=text, capture_output=True, text=True, timeout=120
        )
        if check and proc.returncode != 0:
            raise AssertionError(f"{path} {' '.join(args)} failed: {proc.stderr}{proc.stdout}")
        return [json.loads(line) for line in proc.stdout.splitlines() if line.strip()]

    yield run
