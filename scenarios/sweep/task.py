"""Run one sweep task: plan (and with ``simulate`` drive) one scenario with one seed.

:func:`run_task` is what a worker executes. It reads no file (the scenario arrives as text,
:class:`~antpath.scenarios.sweep.grid.ScenarioSource`) and returns plain numbers and strings:
the plan and tracking figures, the task's compute time and host, or the error it raised
(a failed task is a result, not an exception, so the sweep goes on).
"""

from __future__ import annotations

import math
import socket
import time
from dataclasses import fields
from typing import Any

from antpath.controller.metrics import TrackingMetrics
from antpath.scenarios.sweep.grid import ScenarioSource, Task

#: Plan figures of every task, in table order (``PlanResult`` fields and colony extras).
PLAN_COLUMNS: dict[str, str] = {
    "status": "string",
    "error": "string",
    "message": "string",
    "cost": "float64",
    "length": "float64",
    "threat_cost": "float64",
    "optimal_cost": "float64",
    "gap": "float64",
    "arrival_rate": "float64",
    "best_iteration": "int64",
    "path_nodes": "int64",
    "ant_steps": "int64",
    "walked_fraction": "float64",
}
#: Tracking figures of a ``--run`` task: ``track_`` + each ``TrackingMetrics`` field.
TRACK_COLUMNS: dict[str, str] = {
    f"track_{f.name}": {"int": "int64", "bool": "bool"}.get(str(f.type), "float64")
    for f in fields(TrackingMetrics)
}
#: Figures that depend on the machine, not on the task: left out when tables are compared.
TIMING_COLUMNS: dict[str, str] = {
    "compute_s": "float64",
    "cpu_s": "float64",
    "plan_s": "float64",
    "host": "string",
}
#: ``status`` of a task that raised.
ERROR = "error"


def _num(x: Any) -> float | None:
    """A finite float, or None (a missing figure: no path, no threat posts)."""
    x = float(x)
    return x if math.isfinite(x) else None


def empty_result(error: str, simulate: bool) -> dict[str, Any]:
    """The result of a task that failed with ``error``: every figure missing."""
    cols = {**PLAN_COLUMNS, **(TRACK_COLUMNS if simulate else {}), **TIMING_COLUMNS}
    out: dict[str, Any] = dict.fromkeys(cols)
    out.update(status=ERROR, error=error)
    return out


#: ``status`` values a task result may have.
STATUSES = ("solved", "no_path", ERROR)
_KINDS = {
    "string": lambda v: isinstance(v, str),
    "float64": lambda v: (
        (isinstance(v, float) and math.isfinite(v))
        or (isinstance(v, int) and not isinstance(v, bool) and abs(v) < 2**53)
    ),
    "int64": lambda v: isinstance(v, int) and not isinstance(v, bool) and -(2**63) <= v < 2**63,
    "bool": lambda v: isinstance(v, bool),
}


def result_problem(row: Any, simulate: bool) -> str | None:
    """What makes ``row`` (a journaled result) unlike one :func:`run_task` returns, or None.

    Every column of the task's kind is present with its type (or null), ``status`` is one of
    :data:`STATUSES`, figures that cannot be negative (gap, lengths, times) are not, fractions
    (arrival rate, walked fraction) are at most 1 and a solved task has its cost and length:
    a journal edited by hand or damaged is input like any other, never reused unchecked.
    """
    if not isinstance(row, dict):
        return "not an object"
    cols = {**PLAN_COLUMNS, **(TRACK_COLUMNS if simulate else {}), **TIMING_COLUMNS}
    for col, kind in cols.items():
        if col not in row:
            return f"{col}: missing"
        v = row[col]
        if v is not None and not _KINDS[kind](v):
            return f"{col}: not a {kind} value"
        if col in _UNSIGNED and v is not None and v < 0:
            return f"{col}: negative"
        if col in _FRACTIONS and v is not None and v > 1:
            return f"{col}: above 1 (a fraction)"
    if row["status"] not in STATUSES:
        return f"status: not one of {', '.join(STATUSES)}"
    if row["status"] == "solved" and (row["cost"] is None or row["length"] is None):
        return "cost, length: missing for a solved task"
    return None


#: Columns that are fractions, in [0, 1].
_FRACTIONS = frozenset({"arrival_rate", "walked_fraction"})
#: Columns that are never negative.
_UNSIGNED = frozenset(
    {"cost", "length", "threat_cost", "optimal_cost", "gap", "arrival_rate", "path_nodes",
     "ant_steps", "walked_fraction", "compute_s", "cpu_s", "plan_s"}
)  # fmt: skip


def describe(exc: BaseException) -> str:
    """One line naming an exception: its type and message."""
    text = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def _figures(source: ScenarioSource, task: Task) -> dict[str, Any]:
    from antpath.scenarios.loop.runner import run_scenario

    scenario = source.load(task.overrides, task.seed)
    run = run_scenario(scenario, simulate=task.simulate, snapshots=False)
    plan = run.plan
    extra = plan.extra
    out: dict[str, Any] = {
        "status": plan.status,
        "error": None,
        "message": plan.message or None,
        "cost": _num(plan.cost),
        "length": _num(plan.length),
        "threat_cost": _num(plan.threat_cost),
        "optimal_cost": _num(plan.optimal_cost),
        "gap": _num(plan.gap),
        "arrival_rate": _num(plan.arrival_rate),
        "best_iteration": int(plan.best_iteration),
        "path_nodes": len(plan.nodes),
        "ant_steps": int(extra["ant_steps"]) if "ant_steps" in extra else None,
        "walked_fraction": _num(extra["walked_fraction"]) if "walked_fraction" in extra else None,
    }
    if task.simulate:
        metrics = run.drive.metrics.to_dict() if run.drive is not None else {}
        for col, kind in TRACK_COLUMNS.items():
            v = metrics.get(col.removeprefix("track_"))
            if v is None or kind == "float64":
                out[col] = None if v is None else _num(v)
            else:
                out[col] = bool(v) if kind == "bool" else int(v)
    out["plan_s"] = float(plan.time_s)
    return out


def run_task(source: ScenarioSource, task: Task) -> dict[str, Any]:
    """Plan (and drive) one task; never raises for what the task itself does wrong.

    Parameters
    ----------
    source : ScenarioSource
        The task's scenario.
    task : Task
        Overrides, seed and whether to drive.

    Returns
    -------
    dict
        The keys of :data:`PLAN_COLUMNS`, of :data:`TRACK_COLUMNS` when ``task.simulate``, and
        of :data:`TIMING_COLUMNS`: ``compute_s`` (wall time of the task, s), ``cpu_s`` (CPU
        time of its thread, s: less than ``compute_s`` when other work shares the core),
        ``plan_s`` (the planner's own wall time, s) and ``host``. A task that raised has
        ``status = "error"``, the exception in ``error`` and no figures.

    Notes
    -----
    The kernels run on one thread here (``numba.set_num_threads(1)`` for the task, restored
    after): a sweep runs many small tasks side by side, and on Table I the graph kernel's
    thread pool cost about ten times the task's own compute on this 2-core machine (measured
    65 ms against 5 ms of CPU per task under load). Results do not depend on the thread count.
    """
    import numba

    t0, c0 = time.perf_counter(), time.thread_time()
    threads = numba.get_num_threads()
    numba.set_num_threads(1)  # the sweep's parallelism is its workers, not the kernels' threads
    try:
        out = _figures(source, task)
    except Exception as exc:  # the task's failure is its result: the sweep goes on
        out = empty_result(describe(exc), task.simulate)
    finally:
        numba.set_num_threads(threads)
    out["compute_s"] = time.perf_counter() - t0
    out["cpu_s"] = time.thread_time() - c0
    out["host"] = socket.gethostname()
    return out


def run_batch(source: ScenarioSource, tasks: list[Task]) -> list[dict[str, Any]]:
    """:func:`run_task` over several tasks of one scenario (one Dask task, less overhead)."""
    return [run_task(source, t) for t in tasks]


def load_task_kernels(simulate: bool) -> float:
    """Load (or, on a version's first use, compile) every kernel a task may call, so that no
    task's ``compute_s`` includes it: the set-up step of a sweep (in this process, or on each
    Dask worker through :class:`~antpath.scenarios.sweep.workers.KernelLoader`).

    Parameters
    ----------
    simulate : bool
        The tasks also drive their plans: load the controller and simulator kernels too.

    Returns
    -------
    float
        Wall time spent, s (tens of seconds when compiling, about a second from the cache).
    """
    t0 = time.perf_counter()
    if simulate:
        from antpath.scenarios.loop.warmup import warm_up

        warm_up()
    else:
        from antpath.planner.warmup import warm_up as warm_up_planner

        warm_up_planner()
    return time.perf_counter() - t0
