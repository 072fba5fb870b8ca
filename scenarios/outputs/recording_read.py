"""Read a recording back with rerun's own reader (no viewer): what it holds, in a summary.

The reader of :mod:`scenarios.outputs.recording` (which re-exports :func:`read_recording_summary`);
the tests and ``docs/recording.md`` check recordings with it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray


def read_recording_summary(path: Path | str) -> dict[str, Any]:
    """Read a recording back with rerun's own reader (no viewer).

    Parameters
    ----------
    path : pathlib.Path or str
        An ``.rrd`` file written by :func:`write_recording`.

    Returns
    -------
    dict
        ``application_id``, ``recording_id``; ``entities`` (sorted entity paths, without the
        leading ``/``); ``timelines`` (sorted names); ``blueprints`` (number of blueprint
        stores); ``timeline`` (the one the time panel opens on), ``views`` (names of the
        blueprint's views and named containers) and ``active_tabs`` (the names of the tabs
        shown first); ``static`` (entities with static data); ``rows`` (entity -> number of
        temporal rows); ``cross_track_error`` (``(t, e)`` arrays in s and m, empty without a
        drive); ``best_cost`` (``(iteration, cost)`` arrays).
    """
    from rerun.chunk import RrdReader

    reader = RrdReader(Path(path))
    recs = reader.recordings()
    if not recs:
        raise ValueError(f"{path}: no recording store in the file")
    schema = reader.store().schema()
    entities = sorted(str(e).lstrip("/") for e in schema.entity_paths())
    timelines = sorted(str(c).split("timeline:")[-1].rstrip(")") for c in schema.index_columns())
    static: set[str] = set()
    rows: dict[str, int] = {}
    series: dict[str, tuple[list[NDArray[Any]], list[NDArray[Any]]]] = {
        "plots/cross_track_error": ([], []),
        "plots/aco/best_cost": ([], []),
    }
    for chunk in reader.stream():
        name = chunk.entity_path.lstrip("/")
        if chunk.is_static:
            static.add(name)
            continue
        rows[name] = rows.get(name, 0) + chunk.num_rows
        if name in series:
            batch = chunk.to_record_batch()
            index = "sim_time" if name.startswith("plots/cross") else "iteration"
            t = batch.column(index).cast("int64").to_numpy()
            v = np.array([x[0] for x in batch.column("Scalars:scalars").to_pylist()])
            series[name][0].append(t)
            series[name][1].append(v)

    def joined(name: str, scale: float) -> tuple[NDArray[Any], NDArray[Any]]:
        ts, vs = series[name]
        if not ts:
            return np.zeros(0), np.zeros(0)
        t, v = np.concatenate(ts), np.concatenate(vs)
        order = np.argsort(t, kind="stable")
        return t[order] * scale, v[order]

    return {
        **_blueprint_summary(reader),
        "application_id": recs[0].application_id,
        "recording_id": recs[0].recording_id,
        "entities": entities,
        "timelines": timelines,
        "blueprints": len(reader.blueprints()),
        "static": sorted(static),
        "rows": rows,
        "cross_track_error": joined("plots/cross_track_error", 1e-9),
        "best_cost": joined("plots/aco/best_cost", 1.0),
    }


def _blueprint_summary(reader: Any) -> dict[str, Any]:
    """The saved blueprint's time-panel timeline, view and container names and active tabs."""
    timeline, names, active = None, {}, []
    for bp in reader.blueprints()[:1]:
        for chunk in reader.stream(store=bp):
            batch = chunk.to_record_batch()
            cols = batch.schema.names
            path = chunk.entity_path.lstrip("/")
            if "TimePanelBlueprint:timeline" in cols:
                timeline = batch.column("TimePanelBlueprint:timeline").to_pylist()[-1][0]
            for col in ("ViewBlueprint:display_name", "ContainerBlueprint:display_name"):
                if col in cols:
                    names[path] = batch.column(col).to_pylist()[-1][0]
            if "ContainerBlueprint:active_tab" in cols:
                active += [v[0] for v in batch.column("ContainerBlueprint:active_tab").to_pylist()]
    return {
        "timeline": timeline,
        "views": sorted(names.values()),
        "active_tabs": sorted(names.get(str(a).lstrip("/"), str(a)) for a in active),
    }
