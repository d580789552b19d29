"""The package as installed: where it comes from, what it exports, its typing files."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import hexapod
import hexapod._hexapod as native

from support import REPO


def test_imported_from_the_installed_wheel_not_the_source_tree() -> None:
    source = REPO / "crates" / "hexapod-py" / "python"
    package = Path(hexapod.__file__).resolve()
    assert not package.is_relative_to(source), package
    assert "site-packages" in package.parts, package
    assert Path(native.__file__).parent == package.parent


def test_version_is_the_workspace_version() -> None:
    cargo = (REPO / "Cargo.toml").read_text()
    m = re.search(r'\[workspace\.package\][^\[]*?version = "([^"]+)"', cargo)
    assert m is not None
    assert hexapod.__version__ == m.group(1)


def test_typing_files_are_installed() -> None:
    here = Path(hexapod.__file__).parent
    assert (here / "py.typed").is_file()
    stub = (here / "_hexapod.pyi").read_text()
    for name in native.__all__:
        assert re.search(rf"^\s*(class |def )?{re.escape(name)}\b", stub, re.M), name


def test_public_names_are_exported_and_documented() -> None:
    assert sorted(hexapod.__all__) == sorted(set(hexapod.__all__))
    for name in hexapod.__all__:
        obj = getattr(hexapod, name)
        if name.startswith("__") or isinstance(obj, tuple):
            continue
        assert obj.__doc__ and len(obj.__doc__) > 20, name
    for name in hexapod.dxl.__all__:
        obj = getattr(hexapod.dxl, name)
        assert obj.__doc__ and len(obj.__doc__) > 20, name
    public_native = {n for n in native.__all__ if not n.startswith("_")}
    assert public_native <= set(hexapod.__all__) | set(hexapod.dxl.__all__)
    assert hexapod.dxl.Bus.__module__ == "hexapod.dxl"


def test_leg_and_joint_order_follow_the_conventions() -> None:
    assert hexapod.LEGS == ("lf", "lm", "lr", "rf", "rm", "rr")
    assert hexapod.JOINTS == ("coxa", "femur", "tibia")
    assert hexapod.Robot().legs == hexapod.LEGS


def test_readme_examples_run(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    readme = (REPO / "crates" / "hexapod-py" / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", readme, re.S)
    assert len(blocks) >= 2
    monkeypatch.chdir(REPO)  # the examples name robots/phantomx_mk2.urdf relative to the root
    namespace: dict[str, object] = {}
    for block in blocks:
        exec(compile(block, "README.md", "exec"), namespace)
    printed = capsys.readouterr().out.split()
    assert printed[0] == "lf" and [float(v) for v in printed[2:]] == [0.067, 0.199]
    assert float(printed[1]) == pytest.approx(np.hypot(0.5 - 0.12, 0.4 - 0.06) - 0.052)
