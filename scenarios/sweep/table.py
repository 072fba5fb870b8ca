"""The sweep's tidy table: one row per task, settings, seed, figures; written as Parquet.

Rows are sorted by task index, and every column has a type fixed by the sweep (not by which
tasks happened to succeed), so the same sweep gives the same table however it ran: only the
:data:`~antpath.scenarios.sweep.task.TIMING_COLUMNS` (compute time, planner time, host)
differ, and :func:`comparable` drops them.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from antpath.scenarios.outputs.files import atomic_path
from antpath.scenarios.sweep.grid import GridAxis, Task
from antpath.scenarios.sweep.task import PLAN_COLUMNS, TIMING_COLUMNS, TRACK_COLUMNS

#: Columns that identify a task, before its settings.
TASK_COLUMNS = ("task", "task_key", "scenario")
_TYPES = {"string": pa.string(), "float64": pa.float64(), "int64": pa.int64(), "bool": pa.bool_()}


def setting_type(values: Sequence[Any]) -> pa.DataType:
    """Column type of a swept key: bool, int64, float64 (ints and floats) or string."""
    if all(isinstance(v, bool) for v in values):
        return pa.bool_()
    if any(isinstance(v, bool) for v in values):
        return pa.string()
    if all(isinstance(v, int) for v in values):
        return pa.int64()
    if all(isinstance(v, int | float) for v in values):
        return pa.float64()
    return pa.string()


def setting_value(value: Any, kind: pa.DataType) -> Any:
    """``value`` as stored in a column of type ``kind`` (lists and tables as JSON text)."""
    if kind == pa.string():
        return value if isinstance(value, str) else json.dumps(value)
    if kind == pa.float64():
        return float(value)
    return value


def schema(axes: Sequence[GridAxis], simulate: bool) -> pa.Schema:
    """The table's columns: task, settings, seed, plan [and tracking] figures, timing."""
    cols = [("task", pa.int64()), ("task_key", pa.string()), ("scenario", pa.string())]
    cols += [(a.key, setting_type(a.values)) for a in axes]
    cols.append(("seed", pa.int64()))
    figures = {**PLAN_COLUMNS, **(TRACK_COLUMNS if simulate else {}), **TIMING_COLUMNS}
    cols += [(name, _TYPES[kind]) for name, kind in figures.items()]
    return pa.schema(cols)


def build_table(
    axes: Sequence[GridAxis],
    tasks: Sequence[Task],
    results: dict[str, dict[str, Any]],
    simulate: bool,
) -> pa.Table:
    """The table of the tasks that have a result, sorted by task index."""
    sch = schema(axes, simulate)
    kinds = {a.key: sch.field(a.key).type for a in axes}
    rows = []
    for t in sorted(tasks, key=lambda t: t.index):
        r = results.get(t.key)
        if r is None:
            continue
        row: dict[str, Any] = {"task": t.index, "task_key": t.key, "scenario": t.scenario}
        row.update({k: setting_value(v, kinds[k]) for k, v in t.settings})
        row["seed"] = t.seed
        row.update({name: r.get(name) for name in sch.names if name not in row})
        rows.append(row)
    return pa.Table.from_pylist(rows, schema=sch)


def comparable(table: pa.Table) -> pa.Table:
    """``table`` without the timing columns: what must not depend on how the sweep ran."""
    return table.drop_columns([c for c in TIMING_COLUMNS if c in table.column_names])


def write_parquet(table: pa.Table, path: Path) -> Path:
    """Write ``table`` to ``path`` atomically (a failure leaves no half-written file)."""
    with atomic_path(Path(path)) as tmp:
        pq.write_table(table, tmp)
    return Path(path)


def read_parquet(path: Path) -> pa.Table:
    """Read a sweep table written by :func:`write_parquet`."""
    return pq.read_table(path)
