"""Write one run (map, colony history, robot drive) to a rerun ``.rrd`` file, and read it back.

The recording is a result viewer: it takes the scenario, the planning graph, the
:class:`~planner.result.PlanResult` and optionally the closed-loop drive as input, and never
runs anything. Entity paths are fixed (:data:`ENTITIES`) so that recordings stay comparable.
Everything is sent in bulk with ``send_columns`` and the file is written atomically: a temp
file in the target folder, renamed on success and removed on any failure.

Open a recording with ``rerun recordings/<name>.rrd`` (see ``docs/recording.md``).
"""

from __future__ import annotations

import uuid
from pathlib import Path
from typing import Any

import numpy as np
import rerun as rr
import rerun.blueprint as rrb
from antpath.scenarios.io import atomic_path
from antpath.scenarios.recording_events import EVENT_ENTITIES, log_events
from antpath.scenarios.recording_layers import log_colony, log_drive, log_reference, log_world
from numpy.typing import NDArray
from rerun.error_utils import catch_and_log_exceptions

#: Every entity a recording may hold, with what it shows. ``world/occupancy`` only appears
#: for maps with an occupancy grid, ``world/threat_field`` only with threats, and the
#: ``sim_time`` entities only when a drive is recorded.
ENTITIES: dict[str, str] = {
    "world": "static y-flip so the map reads with y up (rerun's 2-D views point y down)",
    "world/threats": "threat points (m) drawn with their physical radius, labelled T1..",
    "world/safety": "circles of the safety radius around each threat (m)",
    "world/threat_field": "log10 of the Eq. 5 threat field eps (m^-4) per node, colour-mapped",
    "world/occupancy": "blocked cells of the occupancy grid",
    "world/start": "start node (m)",
    "world/goal": "goal node (m)",
    "world/plan": "final planned path (m), the grid plan of record",
    "world/reference": "smoothed reference the robot follows (m; shortcut, rounded corners)",
    "world/aco/pheromone": "per-node pheromone, uint8 levels of its largest value (iteration)",
    "world/aco/best_path": "best-so-far path (iteration)",
    "plots/aco/best_cost": "best-so-far Eq. 1 cost (iteration)",
    "plots/aco/iteration_best_cost": "cost of each iteration's best ant (iteration)",
    "plots/aco/arrival_rate": "fraction of the ants that reached the goal (iteration)",
    "world/robot": "robot pose: footprint box and heading arrow (sim_time)",
    "world/robot/trail": "path driven so far (sim_time)",
    "world/robot/lookahead": "pure-pursuit lookahead point (sim_time)",
    "plots/cross_track_error": "distance from the robot to the path it follows, m (sim_time)",
    "plots/plan_deviation": "distance from the robot to the grid plan, m (sim_time)",
    "plots/speed": "robot forward speed, m/s (sim_time)",
    "plots/wheel_speed": "wheel speeds and their set-points (sim_time)",
    "plots/motor_torque": "motor torques, N m (sim_time)",
    **EVENT_ENTITIES,  # only in runs with [[events]]
}

#: Timelines of a recording.
TIMELINES = ("iteration", "sim_time")


#: Names of the two groups of plots (tabs of the blueprint when a drive is recorded).
TRACKING_TAB, COLONY_TAB = "Tracking (sim_time)", "Colony (iteration)"


def default_blueprint(drive: bool = True) -> rrb.Blueprint:
    """The layout saved in every recording: the map beside the time-series plots.

    Parameters
    ----------
    drive : bool
        A drive is recorded: the recording opens on the ``sim_time`` timeline with the
        tracking plots in front (the colony's plots on a second tab, ``iteration``).
        Without a drive it opens on ``iteration`` with the colony's plots.

    Returns
    -------
    rerun.blueprint.Blueprint
    """

    def plot(origin: str, name: str, contents: Any = "$origin/**") -> rrb.TimeSeriesView:
        return rrb.TimeSeriesView(origin=origin, name=name, contents=contents)

    colony = rrb.Vertical(
        plot(
            "plots/aco",
            "ACO cost per iteration",
            ["$origin/best_cost", "$origin/iteration_best_cost"],
        ),
        plot("plots/aco/arrival_rate", "Arrival rate"),
        name=COLONY_TAB,
    )
    world = rrb.Spatial2DView(origin="/", contents="world/**", name="Map (m)")
    if not drive:
        return rrb.Blueprint(
            rrb.Horizontal(world, colony, column_shares=[3, 2]),
            rrb.TimePanel(timeline="iteration"),
            collapse_panels=False,
        )
    tracking = rrb.Vertical(
        rrb.Horizontal(
            plot("plots/cross_track_error", "Cross-track error to the reference (m)"),
            plot("plots/plan_deviation", "Distance from the grid plan (m)"),
        ),
        rrb.Horizontal(
            plot("plots/speed", "Speed (m/s)"), plot("plots/wheel_speed", "Wheel speed")
        ),
        plot("plots/motor_torque", "Motor torque (N m)"),
        name=TRACKING_TAB,
    )
    return rrb.Blueprint(
        rrb.Horizontal(world, rrb.Tabs(tracking, colony, active_tab=0), column_shares=[3, 2]),
        rrb.TimePanel(timeline="sim_time"),
        collapse_panels=False,
    )


def write_recording(
    path: Path | str,
    scenario: Any,
    graph: Any,
    plan: Any,
    drive: Any = None,
    *,
    smoothed: Any = None,
    replanner: Any = None,
    app_id: str = "antpath",
    max_pheromone_bytes: int = 24 * 1024**2,
) -> Path:
    """Write a run to one ``.rrd`` file, atomically.

    Parameters
    ----------
    path : pathlib.Path or str
        Target file; its folder is created when missing. An existing file is replaced only
        once the new one is complete.
    scenario : Scenario
        The scenario (``name``, ``seed``, ``map`` with ``threat_radius``/``safety_radius``,
        ``blocked``).
    graph : Graph
        The planning graph (``problem`` with the grid, ``eps`` of Eq. 5 in m^-4, ``usable``).
    plan : PlanResult
        Planner output: ``waypoints`` (m), ``history``, ``pheromone`` snapshots (optional),
        ``best_iteration`` and ``extra`` (``extra["best_paths"]``: optional list of
        ``(iteration, waypoints)`` at each improvement).
    drive : DriveResult, optional
        Closed-loop drive with a ``trajectory`` at the control rate; omitted -> no
        ``sim_time`` entities.
    smoothed : Smoothed, optional
        The smoothed plan; its reference is drawn beside the grid plan.
    replanner : Replanner, optional
        The run's re-planner (scenarios with ``[[events]]``): world changes, re-plans,
        references and pheromone before/after on ``sim_time``.
    app_id : str
        Rerun application id (the viewer groups recordings by it).
    max_pheromone_bytes : int
        Budget of the pheromone heatmaps (uint8); larger grids are block-max downsampled.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    Exception
        Whatever failed while writing; no file is left behind (an older file at ``path`` is
        kept).
    """
    path = Path(path)
    with atomic_path(path) as tmp:
        rec = rr.RecordingStream(app_id, recording_id=str(uuid.uuid4()), send_properties=False)
        try:
            rec.save(tmp, default_blueprint=default_blueprint(drive is not None))
            with catch_and_log_exceptions("antpath recording", strict=True):
                rec.send_recording_name(f"{scenario.name} (seed {scenario.seed})")
                log_world(rec, scenario, graph, plan)
                if smoothed is not None:
                    log_reference(rec, smoothed)
                log_colony(rec, graph, plan, max_pheromone_bytes)
                if drive is not None:
                    log_drive(rec, scenario, drive)
                if drive is not None and replanner is not None:
                    log_events(rec, replanner, plan.waypoints)
        finally:
            rec.disconnect()  # writes the footer; atomic_path renames only on success
    return path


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
