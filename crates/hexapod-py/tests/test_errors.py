"""The exception hierarchy, its attributes, and the panic guard."""

from __future__ import annotations

import pickle
import subprocess
import sys

import numpy as np
import pytest

import hexapod
import hexapod._hexapod as native

HIERARCHY = {
    hexapod.HexapodError: (Exception,),
    hexapod.IkError: (hexapod.HexapodError, ValueError),
    hexapod.OutOfReachError: (hexapod.IkError,),
    hexapod.JointLimitError: (hexapod.IkError,),
    hexapod.SingularError: (hexapod.IkError,),
    hexapod.NonFiniteError: (hexapod.IkError,),
    hexapod.ModelError: (hexapod.HexapodError, ValueError),
    hexapod.TerrainError: (hexapod.HexapodError, ValueError),
    hexapod.DynamicsError: (hexapod.HexapodError, ValueError),
    hexapod.ControllerError: (hexapod.HexapodError, ValueError),
    hexapod.SweepError: (hexapod.HexapodError, ValueError),
    hexapod.InternalError: (RuntimeError,),
}


@pytest.mark.parametrize("cls, bases", HIERARCHY.items(), ids=lambda c: getattr(c, "__name__", ""))
def test_hierarchy(cls: type[BaseException], bases: tuple[type, ...]) -> None:
    assert cls.__bases__ == bases
    assert cls.__module__ == "hexapod"
    assert cls.__doc__ and len(cls.__doc__) > 30


def test_bugs_are_not_hexapod_errors() -> None:
    assert not issubclass(hexapod.InternalError, hexapod.HexapodError)
    assert issubclass(hexapod.InternalError, Exception)


def test_every_error_class_is_exported() -> None:
    classes = {getattr(hexapod, n) for n in hexapod.__all__}
    for cls in HIERARCHY:
        assert cls in classes


def test_ik_errors_pickle_with_their_attributes(robot: hexapod.Robot) -> None:
    with pytest.raises(hexapod.JointLimitError) as e:
        robot.leg_ik("lf", np.tile(robot.leg_fk("lf", np.radians([85.0, 10.0, 60.0])), (2, 1)))
    copy = pickle.loads(pickle.dumps(e.value))
    assert type(copy) is hexapod.JointLimitError and str(copy) == str(e.value)
    assert copy.__dict__ == e.value.__dict__
    assert set(copy.__dict__) == {"leg", "target", "index", "joint", "value", "lower", "upper"}


@pytest.mark.parametrize("detached", [False, True])
def test_a_panic_becomes_internal_error(detached: bool) -> None:
    with pytest.raises(hexapod.InternalError, match=r"^hexapod internal error \(a bug, please report it\): boom$"):
        native._debug_panic("boom", detached=detached)
    # The interpreter and the module still work afterwards.
    assert hexapod.leg_fk("lf", [0, 0, 0]).shape == (3,)


def test_a_panic_does_not_kill_a_fresh_interpreter() -> None:
    code = (
        "import hexapod, hexapod._hexapod as n\n"
        "try:\n    n._debug_panic('x')\nexcept hexapod.InternalError as e:\n    print('caught', type(e).__name__)\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == "caught InternalError\n"
    assert "panicked" in proc.stderr  # Rust's panic hook still reports where
