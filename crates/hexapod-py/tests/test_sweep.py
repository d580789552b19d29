"""hexapod.sweep: a spec (dict or file) expands to its runs, bad specs name the field, the
local backend's rows do not depend on the thread count and equal the CLI's, a stopped sweep
resumes, and the Ray backend (one task per run, on a local Ray instance) gives the same rows."""

from __future__ import annotations

import copy
import importlib.util
import json
from pathlib import Path
from typing import Any, Iterator

import pytest

import hexapod
from support import CliRunner

#: A short walk (0.6 s: 0.1 s standing, then tripod) into a hidden 20 mm block.
BASE: dict[str, Any] = {
    "name": "py_sweep",
    "duration": 0.6,
    "seed": 1,
    "command": {"gait": "tripod", "vx": 0.05, "start": 0.1},
    "obstacles": [{"center": [0.16, 0.0, 0.01], "size": [0.1, 0.3, 0.02], "hidden_from_controller": True}],
}

#: Both controllers x two block heights x two seeds: 8 short runs.
SPEC: dict[str, Any] = {
    "name": "py_sweep",
    "scenario": BASE,
    "axis": [
        {"field": "controller.mode", "values": ["stock", "closed_loop"]},
        {
            "field": "obstacles[0].size[2]",
            "values": [0.02, 0.04],
            "with": {"obstacles[0].center[2]": [0.01, 0.02]},
        },
        {"field": "seed", "range": [1, 2]},
    ],
}


def spec(**changes: Any) -> dict[str, Any]:
    s = copy.deepcopy(SPEC)
    s.update(changes)
    return s


def rows(out: Path) -> str:
    return (out / "rows.csv").read_text()


def row_lines(out: Path) -> list[str]:
    """The JSON lines in run order (they are appended as the runs finish)."""
    return sorted((out / "rows.jsonl").read_text().splitlines(), key=lambda l: json.loads(l)["run"])


def test_a_spec_expands_into_its_runs() -> None:
    plan = hexapod.SweepPlan(SPEC)
    assert len(plan) == 8
    assert plan.name == "py_sweep"
    assert plan.fields == ["controller.mode", "obstacles[0].size[2]", "seed"]
    runs = plan.runs()
    assert runs[0]["params"] == {
        "controller.mode": "stock",
        "obstacles[0].size[2]": 0.02,
        "obstacles[0].center[2]": 0.01,
        "seed": 1,
    }
    assert [r["seed"] for r in runs] == [1, 2] * 4
    assert runs[7]["params"]["controller.mode"] == "closed_loop"
    assert len({r["key"] for r in runs}) == 8
    assert json.loads(plan.payload(3))["index"] == 3
    with pytest.raises(ValueError, match="run 8: the sweep has 8 runs"):
        plan.payload(8)


@pytest.mark.parametrize(
    "axis, needle",
    [
        ({"field": "obstacles[0].hieght", "values": [0.01]}, "unknown field `hieght`"),
        ({"field": "obstacles[1].size[2]", "values": [0.01]}, "index 1 out of range: `obstacles` has 1 element"),
        ({"field": "command.vx", "values": ["fast"]}, 'command.vx = "fast"'),
        ({"field": "seed", "values": []}, "(field `seed`): has no values"),
    ],
)
def test_bad_specs_raise_sweep_error_naming_the_field(axis: dict[str, Any], needle: str) -> None:
    with pytest.raises(hexapod.SweepError) as info:
        hexapod.SweepPlan(spec(axis=[axis]))
    assert needle in str(info.value)
    assert info.value.kind == "spec"
    assert isinstance(info.value, ValueError)


def test_local_rows_do_not_depend_on_jobs_and_a_sweep_resumes(tmp_path: Path) -> None:
    one = hexapod.sweep(SPEC, tmp_path / "one", jobs=1)
    assert (one["runs"], one["ran"]) == (8, 8)
    assert [r["run"] for r in one["rows"]] == list(range(8))
    assert all(r["error"] is None and r["metrics"]["distance"] > 0 for r in one["rows"])
    assert "real_time_factor" not in one["rows"][0]["metrics"]
    two = hexapod.sweep(SPEC, tmp_path / "two", jobs=2)
    assert rows(tmp_path / "one") == rows(tmp_path / "two")
    assert one["rows"] == two["rows"]
    assert {Path(f).name for f in one["files"]} == {"rows.csv", "summary.md", "summary.json"}
    assert "## By `obstacles[0].size[2]`" in (tmp_path / "one" / "summary.md").read_text()
    # Stopped after three rows (the fourth torn): the next start makes the other five.
    part = tmp_path / "part"
    part.mkdir()
    lines = (tmp_path / "one" / "rows.jsonl").read_text().splitlines(keepends=True)
    (part / "rows.jsonl").write_text("".join(lines[:3]) + lines[3][:20])
    again = hexapod.sweep(SPEC, part, jobs=2)
    assert again["ran"] == 5
    assert rows(part) == rows(tmp_path / "one")
    # Another spec on these rows is refused.
    with pytest.raises(hexapod.SweepError, match="changed since these rows were written") as info:
        hexapod.sweep(spec(axis=SPEC["axis"][:1] + SPEC["axis"][2:]), part)
    assert info.value.kind == "rows"
    with pytest.raises(ValueError, match="backend = 'dask'"):
        hexapod.sweep(SPEC, part, backend="dask")  # type: ignore[arg-type]


def test_python_rows_equal_the_cli_rows(tmp_path: Path, cli: CliRunner) -> None:
    base = tmp_path / "base.toml"
    base.write_text(
        'name = "py_sweep"\nduration = 0.6\n[command]\nvx = 0.05\nstart = 0.1\n'
    )
    spec_file = tmp_path / "spec.toml"
    spec_file.write_text(
        'scenario = "base.toml"\n[[axis]]\nfield = "controller.mode"\nvalues = ["stock", "closed_loop"]\n'
    )
    py = hexapod.sweep(spec_file, tmp_path / "py")
    (out,) = cli("sweep", str(spec_file), "--json", "--out", str(tmp_path / "cli"))
    assert out["ran"] == 2
    assert rows(tmp_path / "py") == rows(tmp_path / "cli")
    # The CLI on the Python sweep's directory runs nothing and adds the figures.
    (again,) = cli("sweep", str(spec_file), "--json", "--out", str(tmp_path / "py"))
    assert (again["ran"], again["resumed"]) == (0, 2)
    assert py["ran"] == 2


def test_the_ray_backend_starts_no_ray_servers_itself(tmp_path: Path) -> None:
    if importlib.util.find_spec("ray") is None:
        pytest.skip("ray is not installed (pip install 'hexapod[ray]'; scripts/py-test.sh installs it)")
    import ray

    assert not ray.is_initialized()
    with pytest.raises(RuntimeError, match=r"ray\.init"):
        hexapod.sweep(SPEC, tmp_path / "ray", backend="ray")
    assert not ray.is_initialized()
    assert not (tmp_path / "ray" / "rows.jsonl").exists()


@pytest.fixture(scope="module")
def local_ray() -> Iterator[Any]:
    """A local Ray instance of 2 CPUs (skipped only where Ray is not installed)."""
    if importlib.util.find_spec("ray") is None:
        pytest.skip("ray is not installed (pip install 'hexapod[ray]'; scripts/py-test.sh installs it)")
    import ray

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        yield ray
    finally:
        ray.shutdown()


def test_ray_rows_equal_the_local_rows(tmp_path: Path, local_ray: Any) -> None:
    local = hexapod.sweep(SPEC, tmp_path / "local")
    remote = hexapod.sweep(SPEC, tmp_path / "ray", backend="ray")
    assert remote["ran"] == 8
    assert remote["rows"] == local["rows"]
    assert rows(tmp_path / "ray") == rows(tmp_path / "local")
    # Every metric to the last bit, not just as the CSV rounds it.
    assert row_lines(tmp_path / "ray") == row_lines(tmp_path / "local")
    # Ray resumes a sweep the local backend started.
    part = tmp_path / "part"
    part.mkdir()
    lines = (tmp_path / "local" / "rows.jsonl").read_text().splitlines(keepends=True)
    (part / "rows.jsonl").write_text("".join(lines[:5]))
    assert hexapod.sweep(SPEC, part, backend="ray")["ran"] == 3
    assert rows(part) == rows(tmp_path / "local")
    assert row_lines(part) == row_lines(tmp_path / "local")
