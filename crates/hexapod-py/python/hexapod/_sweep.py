"""``hexapod.sweep``: a parameter sweep on this machine's cores or as Ray tasks.

Both backends make the same runs of the same :class:`SweepPlan` and append the same row
lines to ``out/rows.jsonl`` (a run is deterministic for its scenario), then write
``rows.csv``, ``summary.md`` and ``summary.json``. A sweep started again on the same
directory makes only the runs without a row, whichever backend wrote the others.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Literal, Mapping, Optional, Union

from ._hexapod import SweepPlan, sweep_run

Spec = Union[str, "os.PathLike[str]", Mapping[str, Any]]


def _plan(spec: Spec | SweepPlan) -> SweepPlan:
    if isinstance(spec, SweepPlan):
        return spec
    if isinstance(spec, Mapping):
        return SweepPlan(dict(spec))
    return SweepPlan(spec)


def _run_payload(payload: str) -> str:
    """The Ray task: one run of a sweep (a plain function, so Ray can ship it by name)."""
    return sweep_run(payload)


def _run_on_ray(plan: SweepPlan, out: Path) -> int:
    """Makes each pending run of ``plan`` as one Ray task; appends each row as it arrives."""
    try:
        import ray
    except ImportError as e:  # pragma: no cover - the message is the point
        raise ImportError(
            "backend='ray' needs Ray: pip install 'hexapod[ray]' (or ray==2.60.0)"
        ) from e
    if not ray.is_initialized():
        # Ray's own servers listen on every interface, so starting them is the caller's call.
        raise RuntimeError(
            "backend='ray' needs a Ray connection: call ray.init(address=...) for a cluster, "
            "or ray.init() for a local instance (its servers listen on all interfaces), "
            "before hexapod.sweep"
        )
    task = ray.remote(_run_payload)
    pending = [task.remote(plan.payload(k)) for k in plan.pending(out)]
    ran = 0
    while pending:
        done, pending = ray.wait(pending, num_returns=1)
        for ref in done:
            plan.append(out, ray.get(ref))
            ran += 1
    return ran


def sweep(
    spec: Spec | SweepPlan,
    out: str | os.PathLike[str],
    *,
    backend: Literal["local", "ray"] = "local",
    jobs: Optional[int] = None,
) -> dict[str, Any]:
    """Runs the sweep ``spec`` (a sweep TOML path, a dict of the same keys, or a
    :class:`SweepPlan`), writing its rows and summary into the directory ``out``.

    ``backend="local"`` makes the runs on ``jobs`` threads (None: one per core);
    ``backend="ray"`` makes each run a Ray task on the Ray instance the caller connected to
    with ``ray.init(...)`` (a cluster, or a local instance); without one it raises
    ``RuntimeError``, since Ray's servers listen on every interface. Runs that already
    have a row in ``out/rows.jsonl`` are skipped (a stopped sweep resumes); rows of another
    spec raise :class:`SweepError`.

    Returns ``{"runs", "ran", "rows", "summary", "files"}``: the plan's run count, the runs
    made now, every row as a dict in run order (``run``, ``key``, ``seed``, ``params``,
    ``metrics``, ``error``), the summary's numbers and the files written.
    """
    plan = _plan(spec)
    target = Path(out)
    if backend == "local":
        if jobs is not None and jobs < 1:
            raise ValueError(f"jobs = {jobs}: expected at least 1 (or None: one per core)")
        ran = int(plan.run_local(target, jobs)["ran"])
    elif backend == "ray":
        if jobs is not None:
            raise ValueError("jobs: the Ray backend uses the cluster's CPUs (leave jobs=None)")
        ran = _run_on_ray(plan, target)
    else:
        raise ValueError(f"backend = {backend!r}: expected 'local' or 'ray'")
    finished: dict[str, Any] = plan.finish(target)
    return {"runs": len(plan), "ran": ran, **finished}
