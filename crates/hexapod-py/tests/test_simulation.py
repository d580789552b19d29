"""hexapod.Simulation: scenario runs agree with `hexapod sim`, stepping is deterministic, the
state arrays are consistent with the metrics, bad scenarios name the field, the GIL is
released, and the MCAP log is finished on every way out."""

from __future__ import annotations

import _thread
import copy
import json
import gc
import signal
import threading
from pathlib import Path
from types import FrameType
from typing import Any

import numpy as np
import pytest
from mcap.reader import make_reader

import hexapod
from support import CliRunner, Spinner

#: A short walk (2 s: 0.5 s standing, then tripod at 50 mm/s), as TOML and as a dict.
TOML = """
name = "py_walk"
description = "short tripod walk for the Python tests"
duration = 2.0
seed = 7

[command]
gait = "tripod"
vx = 0.05
start = 0.5

[terrain]
type = "flat"

[controller]
control_rate = 50.0
terrain_fit = "full"
"""

SCENARIO: dict[str, Any] = {
    "name": "py_walk",
    "description": "short tripod walk for the Python tests",
    "duration": 2.0,
    "seed": 7,
    "command": {"gait": "tripod", "vx": 0.05, "start": 0.5},
    "terrain": {"type": "flat"},
    "controller": {"control_rate": 50.0, "terrain_fit": "full"},
}

TICKS = 100  # 2 s at 50 Hz


def scenario(**changes: Any) -> dict[str, Any]:
    s = copy.deepcopy(SCENARIO)
    s.update(changes)
    return s


def comparable(metrics: dict[str, Any]) -> dict[str, Any]:
    """The metrics without the wall-clock real-time factor."""
    return {k: v for k, v in metrics.items() if k != "real_time_factor"}


@pytest.fixture(scope="module")
def stepped() -> tuple[list[hexapod.SimState], hexapod.Metrics]:
    """The dict scenario stepped one tick at a time: every state, and the final metrics."""
    sim = hexapod.Simulation.from_scenario(SCENARIO)
    states = []
    while sim.step() == 1:
        state = sim.state
        assert state is not None
        states.append(state)
    sim.close()
    return states, sim.metrics


def test_metrics_equal_the_cli_for_the_same_scenario_and_seed(cli: CliRunner, tmp_path: Path) -> None:
    path = tmp_path / "py_walk.toml"
    path.write_text(TOML)
    report = cli("sim", str(path), "--json", "--out", str(tmp_path / "out"))[-1]
    from_file = hexapod.Simulation.from_scenario(path).run().to_dict()
    from_dict = hexapod.Simulation.from_scenario(SCENARIO).run().to_dict()
    assert set(from_file) == set(report["metrics"])
    assert comparable(from_file) == comparable(report["metrics"])
    assert comparable(from_dict) == comparable(report["metrics"])
    # A walk happened: the numbers are not trivially equal.
    assert report["metrics"]["distance"] > 0.03 and report["metrics"]["touchdowns"] > 10


def test_seed_argument_replaces_the_scenario_seed(cli: CliRunner, tmp_path: Path) -> None:
    path = tmp_path / "py_walk.toml"
    path.write_text(TOML.replace("seed = 7", "seed = 3"))
    report = cli("sim", str(path), "--json", "--out", str(tmp_path / "out"))[-1]
    sim = hexapod.Simulation.from_scenario(SCENARIO, seed=3)
    assert sim.seed == 3
    assert comparable(sim.run().to_dict()) == comparable(report["metrics"])


def test_stepping_tick_by_tick_equals_run_and_chunked_steps(
    stepped: tuple[list[hexapod.SimState], hexapod.Metrics],
) -> None:
    states, metrics = stepped
    assert len(states) == TICKS
    assert [s.ticks for s in states] == list(range(1, TICKS + 1))
    run = hexapod.Simulation.from_scenario(SCENARIO).run()
    assert comparable(run.to_dict()) == comparable(metrics.to_dict())
    chunked = hexapod.Simulation.from_scenario(SCENARIO)
    ran = [chunked.step(37) for _ in range(4)]
    assert ran == [37, 37, 26, 0] and chunked.finished and chunked.ticks == TICKS
    final = chunked.state
    assert final is not None
    for name in ("body", "commanded", "measured", "load", "feet", "contact", "motor_torque"):
        np.testing.assert_array_equal(getattr(final, name), getattr(states[-1], name), err_msg=name)
    chunked.close()
    assert comparable(chunked.metrics.to_dict()) == comparable(metrics.to_dict())


def test_state_arrays_have_the_documented_shapes_and_dtypes(
    stepped: tuple[list[hexapod.SimState], hexapod.Metrics],
) -> None:
    state = stepped[0][-1]
    shapes = {
        "body": (6,), "planned_body": (6,), "commanded": (18,), "measured": (18,),
        "velocity": (18,), "load": (18,), "motor_torque": (18,), "feet": (6, 3),
        "swing_progress": (6,),
    }
    for name, shape in shapes.items():
        a = getattr(state, name)
        assert a.shape == shape and a.dtype == np.float64, name
    assert state.contact.shape == (6,) and state.contact.dtype == np.bool_
    assert state.model_torque is None or state.model_torque.shape == (18,)
    assert set(state.phases) <= {"stance", "swing"} and len(state.phases) == 6
    swing = np.array([p == "swing" for p in state.phases])
    assert np.isnan(state.swing_progress[~swing]).all()
    assert ((state.swing_progress[swing] >= 0) & (state.swing_progress[swing] <= 1)).all()
    assert state.time == pytest.approx(2.0) and state.ticks == TICKS
    assert isinstance(state.body_contact, bool) and not state.body_contact


def test_state_is_consistent_with_the_metrics(
    stepped: tuple[list[hexapod.SimState], hexapod.Metrics],
) -> None:
    states, m = stepped
    body = np.array([s.body for s in states])
    # distance: planar travel of the true body from its pose after the first tick.
    assert np.hypot(*(body[-1, :2] - body[0, :2])) == pytest.approx(m.distance, abs=1e-12)
    # roll and pitch: the X_b angles of the same poses.
    assert np.abs(body[:, 3]).max() == pytest.approx(m.roll_max, abs=1e-12)
    assert np.abs(body[:, 4]).max() == pytest.approx(m.pitch_max, abs=1e-12)
    assert np.sqrt(np.mean(body[:, 3] ** 2)) == pytest.approx(m.roll_rms, rel=1e-9)
    assert np.sqrt(np.mean(body[:, 4] ** 2)) == pytest.approx(m.pitch_rms, rel=1e-9)
    # height error: true minus planned body height.
    planned = np.array([s.planned_body for s in states])
    assert np.abs(body[:, 2] - planned[:, 2]).max() == pytest.approx(m.height_error_max, abs=1e-12)
    # The robot walks forward (+x) and stands at its body height plus the foot sphere.
    assert body[-1, 0] - body[0, 0] > 0.03
    assert 0.095 < body[-1, 2] < 0.115
    assert m.duration == pytest.approx(2.0) and m.falls == 0


def test_state_follows_the_robot(stepped: tuple[list[hexapod.SimState], hexapod.Metrics]) -> None:
    states = stepped[0]
    robot = hexapod.Robot()
    standing = states[20]  # 0.42 s: still standing
    assert all(p == "stance" for p in standing.phases) and standing.contact.all()
    np.testing.assert_allclose(standing.commanded, robot.neutral_joints().ravel(), atol=1e-9)
    # The servos hold the stance within a few ticks of sag.
    assert np.abs(standing.measured - standing.commanded).max() < 0.05
    # The feet in contact rest on the ground (foot sphere centre ~8 mm up).
    assert np.all(np.abs(standing.feet[:, 2] - 0.008) < 0.004)
    # The measured feet through FK, placed with the true body pose, are the true feet.
    x, y, z, rx, ry, rz = standing.body
    cx, sx, cy, sy, cz, sz = np.cos(rx), np.sin(rx), np.cos(ry), np.sin(ry), np.cos(rz), np.sin(rz)
    rot = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]]) @ np.array(
        [[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]]
    ) @ np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    feet = robot.fk(standing.measured) @ rot.T + [x, y, z]
    np.testing.assert_allclose(feet, standing.feet, atol=0.006)
    # While walking, swing legs alternate in tripods.
    walking = [s for s in states if s.time > 0.8]
    assert any(s.phases.count("swing") == 3 for s in walking)
    # The servo model senses load: stance joints carry torque.
    assert np.abs(standing.load).max() > 0.05


@pytest.mark.parametrize(
    "change, field, kind",
    [
        ({"duration": -1.0}, "duration", "invalid"),
        ({"command": {"vx": 0.05, "lift_height": 0.0}}, "command.lift_height", "invalid"),
        ({"controller": {"control_rate": 7.0}}, "controller.control_rate", "invalid"),
        ({"obstacles": [{"center": [0.4, 0, 0.01], "size": [-0.1, 0.3, 0.02]}]}, "obstacles[0]", "invalid"),
        ({"command": {"vx": None}}, "command.vx", "parse"),
    ],
)
def test_bad_scenario_dict_raises_scenario_error_naming_the_field(
    change: dict[str, Any], field: str, kind: str
) -> None:
    with pytest.raises(hexapod.ScenarioError) as info:
        hexapod.Simulation.from_scenario(scenario(**change))
    e = info.value
    assert e.field == field and e.kind == kind and e.path == "<dict>"
    assert field.split(".")[-1].split("[")[0] in str(e)
    assert isinstance(e, ValueError) and isinstance(e, hexapod.HexapodError)


@pytest.mark.parametrize(
    "change, field, words",
    [
        ({"command": {"vxx": 0.05}}, "command.vxx", ["vxx", "command", "expected one of `gait`"]),
        ({"duration": "long"}, "duration", ["duration", "long", "f64"]),
        ({"terrain": {"type": "lava"}}, "terrain.type", ["terrain", "lava", "`sine`"]),
        ({"bogus": 1}, "bogus", ["bogus"]),
    ],
)
def test_malformed_scenario_dict_names_the_key(change: dict[str, Any], field: str, words: list[str]) -> None:
    with pytest.raises(hexapod.ScenarioError) as info:
        hexapod.Simulation.from_scenario(scenario(**change))
    assert info.value.kind == "parse" and info.value.field == field
    for word in words:
        assert word in str(info.value), (word, str(info.value))


def test_missing_required_field_and_file_errors(tmp_path: Path) -> None:
    s = scenario()
    del s["name"]
    with pytest.raises(hexapod.ScenarioError, match="missing field `name`") as missing:
        hexapod.Simulation.from_scenario(s)
    assert missing.value.field == "name"
    with pytest.raises(FileNotFoundError):
        hexapod.Simulation.from_scenario(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text(TOML.replace("duration = 2.0", "duration = 0.0"))
    with pytest.raises(hexapod.ScenarioError) as info:
        hexapod.Simulation.from_scenario(bad)
    assert info.value.field == "duration" and info.value.path == str(bad)
    bad.write_text(TOML.replace("vx = 0.05", "vxx = 0.05"))
    with pytest.raises(hexapod.ScenarioError) as info:
        hexapod.Simulation.from_scenario(bad)
    # A file's parse error points at the line (as `hexapod sim` reports it) and names the key.
    assert info.value.kind == "parse" and info.value.field == "vxx" and "line 9" in str(info.value)
    with pytest.raises(TypeError):
        hexapod.Simulation.from_scenario(42)  # type: ignore[arg-type]
    with pytest.raises(ValueError):
        hexapod.Simulation.from_scenario(SCENARIO).step(-1)


def test_numpy_values_and_paths_are_accepted_in_a_dict() -> None:
    s = scenario(duration=np.float64(0.2), seed=np.int64(7))
    s["command"]["vx"] = np.float32(0.05)
    sim = hexapod.Simulation.from_scenario(s)
    assert sim.total_ticks == 10 and sim.seed == 7
    assert sim.run().duration == pytest.approx(0.2)


def test_the_gil_is_released_while_it_runs() -> None:
    sim = hexapod.Simulation.from_scenario(scenario(duration=3.0))
    with Spinner() as spinner:
        before = spinner.count
        sim.step(50)
        during_step = spinner.count - before
        before = spinner.count
        metrics = sim.run()
        during_run = spinner.count - before
    assert metrics.duration == pytest.approx(3.0)
    # Holding the GIL in native code would freeze the other thread (no bytecode runs there).
    assert during_step > 10_000 and during_run > 10_000, (during_step, during_run)


def log_summary(path: Path) -> dict[str, int]:
    """Messages per topic of a finished MCAP log (fails on an unfinished file)."""
    with path.open("rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None
        counts = {c.topic: summary.statistics.channel_message_counts.get(c.id, 0) for c in summary.channels.values()}
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
    assert metadata["run"]["scenario"] == "py_walk"
    return counts


def test_log_is_written_and_finished_on_run(tmp_path: Path) -> None:
    log = tmp_path / "run.mcap"
    sim = hexapod.Simulation.from_scenario(SCENARIO, log=log)
    sim.run()
    assert sim.closed and sim.log == log
    counts = log_summary(log)
    assert counts["/tf"] == TICKS and counts["/joint_states"] == TICKS and counts["/terrain"] == 1
    with log.open("rb") as f:
        meta = {m.name: m.metadata for m in make_reader(f).iter_metadata()}
    assert meta["run"]["seed"] == "7" and 'name = "py_walk"' in meta["run"]["scenario_toml"]


def test_log_is_finished_on_exit_close_and_garbage_collection(tmp_path: Path) -> None:
    with hexapod.Simulation.from_scenario(SCENARIO, log=tmp_path / "with.mcap") as sim:
        sim.step(7)
    assert sim.closed and sim.step() == 0
    assert log_summary(tmp_path / "with.mcap")["/tf"] == 7

    with pytest.raises(KeyError):
        with hexapod.Simulation.from_scenario(SCENARIO, log=tmp_path / "raise.mcap") as sim:
            sim.step(4)
            raise KeyError("user error inside the block")
    assert log_summary(tmp_path / "raise.mcap")["/tf"] == 4

    sim = hexapod.Simulation.from_scenario(SCENARIO, log=tmp_path / "gc.mcap")
    sim.step(5)
    del sim
    gc.collect()
    assert log_summary(tmp_path / "gc.mcap")["/tf"] == 5


def test_unwritable_log_is_a_simulation_error(tmp_path: Path) -> None:
    with pytest.raises(hexapod.SimulationError) as info:
        hexapod.Simulation.from_scenario(SCENARIO, log=tmp_path / "no" / "such" / "dir" / "x.mcap")
    assert info.value.part == "log" and "x.mcap" in str(info.value)


def test_properties_before_and_after_the_run() -> None:
    sim = hexapod.Simulation.from_scenario(SCENARIO)
    assert sim.state is None and sim.ticks == 0 and sim.time == 0.0 and not sim.finished
    assert sim.name == "py_walk" and sim.dt == pytest.approx(0.02) and sim.total_ticks == TICKS
    assert sim.metrics.duration == 0.0 and sim.log is None
    sim.step(10)
    assert sim.time == pytest.approx(0.2) and sim.metrics.duration == pytest.approx(0.2)
    assert "py_walk" in repr(sim)
    m = sim.run()
    assert sim.finished and sim.closed and m.duration == pytest.approx(2.0)
    assert sim.run().to_dict() == m.to_dict()  # idempotent once finished
    assert m.real_time_factor > 0


def test_a_command_beyond_the_limits_is_reported_as_saturated() -> None:
    sim = hexapod.Simulation.from_scenario(scenario(command={"gait": "tripod", "vx": 0.5, "start": 0.5}))
    sim.step(20)  # standing until 0.5 s: nothing saturated yet
    assert sim.saturated == []
    sim.run()
    assert sim.saturated == ["speed"]
    # Executed at the 0.12 m/s limit (after the acceleration ramp), not at 0.5 m/s.
    assert 0.1 < sim.metrics.commanded_distance < 0.12 * 1.5
    within = hexapod.Simulation.from_scenario(SCENARIO)
    within.run()
    assert within.saturated == []


def test_a_failing_run_raises_simulation_error_and_finishes_the_log(cli: CliRunner, tmp_path: Path) -> None:
    # 2 Hz control: a 0.5 s tick is longer than the gait's shortest push, refused on tick 1.
    s = scenario(controller={"control_rate": 2.0})
    sim = hexapod.Simulation.from_scenario(s, log=tmp_path / "fail.mcap")
    with pytest.raises(hexapod.SimulationError) as info:
        sim.step(3)
    e = info.value
    assert e.part == "controller" and e.time == 0.0 and "dt = 0.5" in str(e)
    assert sim.finished and sim.closed and sim.step() == 0
    assert log_summary(tmp_path / "fail.mcap").get("/tf", 0) == 0
    # The CLI refuses the same scenario the same way.
    path = tmp_path / "fail.toml"
    path.write_text(TOML.replace("control_rate = 50.0", "control_rate = 2.0"))
    out = cli("sim", str(path), "--json", "--out", str(tmp_path / "out"), check=False)
    assert out and "dt = 0.5" in json.dumps(out[-1])


def test_ctrl_c_interrupts_run_and_leaves_the_simulation_usable() -> None:
    """Ctrl-C while run() works raises KeyboardInterrupt there and leaves the run usable.

    Decided by progress, not by a clock: another thread keeps sending the interrupt until one
    arrives inside run() (the run's object is busy then); earlier ones are ignored. The handler
    is installed explicitly: a process started in the background by a shell inherits SIGINT
    ignored, and Python then neither installs its own handler nor delivers `interrupt_main`.
    """
    sim = hexapod.Simulation.from_scenario(scenario(duration=60.0))
    delivered = threading.Event()

    def on_sigint(signum: int, frame: FrameType | None) -> None:
        try:
            sim.ticks  # readable only while run() is not executing
        except RuntimeError:
            delivered.set()
            raise KeyboardInterrupt from None

    def press_ctrl_c() -> None:
        while not delivered.wait(0.01):
            _thread.interrupt_main()

    previous = signal.signal(signal.SIGINT, on_sigint)
    presser = threading.Thread(target=press_ctrl_c)
    try:
        presser.start()
        with pytest.raises(KeyboardInterrupt):
            sim.run()
    finally:
        delivered.set()
        presser.join()
        signal.signal(signal.SIGINT, previous)
    assert 0 < sim.ticks < sim.total_ticks and not sim.finished and not sim.closed
    assert sim.step(5) == 5
    sim.close()
    assert sim.closed and sim.metrics.duration == pytest.approx(sim.time)


def test_metrics_fields_come_from_the_rust_struct_and_the_stub_lists_them() -> None:
    import ast

    import hexapod._hexapod as native

    stub = Path(native.__file__).with_name("_hexapod.pyi")
    if not stub.exists():  # an uninstalled build: the source tree's stub
        stub = Path(__file__).resolve().parents[1] / "python" / "hexapod" / "_hexapod.pyi"
    tree = ast.parse(stub.read_text())
    (cls,) = [n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "Metrics"]
    properties = [
        n.name
        for n in cls.body
        if isinstance(n, ast.FunctionDef)
        and any(isinstance(d, ast.Name) and d.id == "property" for d in n.decorator_list)
    ]
    metrics = hexapod.Simulation.from_scenario(scenario(duration=0.1)).run()
    fields = metrics.to_dict()
    assert sorted(properties) == sorted(fields)  # the same names
    for name, value in fields.items():
        assert getattr(metrics, name) == value, name
    assert isinstance(metrics.falls, int) and isinstance(metrics.duration, float)
    assert metrics.duration == pytest.approx(0.1)
    with pytest.raises(AttributeError):
        metrics.duration = 1.0  # type: ignore[misc]
