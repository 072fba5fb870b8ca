"""Write one run (map, colony history, robot drive) to a rerun ``.rrd`` file, and read it back.

The layers are sent by :mod:`scenarios.outputs.recording_layers` (map, colony),
:mod:`scenarios.outputs.recording_drive` and :mod:`scenarios.outputs.recording_events`; the
reader is :mod:`scenarios.outputs.recording_read` (:func:`read_recording_summary`,
re-exported here).

The recording is a result viewer: it takes the scenario, the planning graph, the
:class:`~planner.result.PlanResult` and optionally the closed-loop drive as input, and never
runs anything. Entity paths are fixed (:data:`ENTITIES`) so that recordings stay comparable.
Everything is sent in bulk with ``send_columns`` and the file is written atomically: a temp
file in the target folder, renamed on success and removed on any failure.

Open a recording with ``rerun recordings/<name>.rrd`` (see ``docs/recording.md``).
"""

from __future__ import annotations

import os
import resource
import threading
import time
import uuid
import warnings
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import rerun as rr
import rerun.blueprint as rrb
from rerun.error_utils import catch_and_log_exceptions

from antpath import _cleanup
from antpath.scenarios.outputs.files import atomic_path
from antpath.scenarios.outputs.recording_drive import log_drive
from antpath.scenarios.outputs.recording_events import EVENT_ENTITIES, log_events
from antpath.scenarios.outputs.recording_layers import log_colony, log_reference, log_world
from antpath.scenarios.outputs.recording_read import read_recording_summary

__all__ = [
    "ENTITIES",
    "FOOTER_MAGIC",
    "TIMELINES",
    "RecordingError",
    "default_blueprint",
    "read_recording_summary",
    "verify_recording",
    "write_recording",
]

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
    "world/contacts": "where the body touched a wall, a blocked cell or a post (static)",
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
    stall_s: float = 20.0,
    shown_as: Path | str | None = None,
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
    stall_s : float
        Seconds without the file growing after which the write is abandoned (rerun's sink
        does not report a full disk; see :func:`_run_with_stall_limit`).
    shown_as : pathlib.Path or str, optional
        The file name messages give (``path`` is then a temporary file of an output set,
        :func:`scenarios.outputs.files.output_set`); default ``path``.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    RecordingError
        When rerun did not write a complete file (checked: footer and read-back).
    Exception
        Whatever else failed while writing; no file is left behind (an older file at
        ``path`` is kept).
    """
    path = Path(path)
    shown = Path(shown_as) if shown_as is not None else path

    def log(rec: rr.RecordingStream) -> None:
        rec.send_recording_name(f"{scenario.name} (seed {scenario.seed})")
        log_world(rec, scenario, graph, plan)
        if smoothed is not None:
            log_reference(rec, smoothed)
        log_colony(rec, graph, plan, max_pheromone_bytes)
        if drive is not None:
            log_drive(rec, scenario, drive)
        if drive is not None and replanner is not None:
            log_events(rec, replanner, plan.waypoints)

    with atomic_path(path) as tmp:
        error: list[BaseException] = []
        sink_error: list[BaseException] = []
        work = partial(
            _write_stream, tmp, app_id, drive is not None, log, stall_s, error, sink_error
        )
        _run_with_stall_limit(work, tmp, stall_s, shown)
        if error:
            raise error[0]
        if sink_error:
            raise RecordingError(
                f"{shown}: rerun could not write the recording ({sink_error[0]}); nothing was "
                "written"
            ) from None
        verify_recording(tmp, shown)
    return path


def _write_stream(
    tmp: Path,
    app_id: str,
    with_drive: bool,
    log: Callable[[rr.RecordingStream], None],
    stall_s: float,
    error: list[BaseException],
    sink_error: list[BaseException],
) -> None:
    """Open a rerun recording stream saved to ``tmp``, send the layers (``log(rec)``), flush
    and disconnect (which writes the footer); run by the thread :func:`_run_with_stall_limit`
    watches. Each failure is sorted into ``error`` (the data's: raised as is by the waiting
    thread) or ``sink_error`` (rerun's file sink: no space, a dead writer thread)."""
    rec = rr.RecordingStream(app_id, recording_id=str(uuid.uuid4()), send_properties=False)
    try:  # rerun creates the file by name: a signal's clean-up must not come first
        with _cleanup.signals_held():
            rec.save(tmp, default_blueprint=default_blueprint(with_drive))
    except RuntimeError as exc:  # e.g. "No space left on device" from the start
        sink_error.append(exc)
        rec.disconnect()
        return
    try:
        with catch_and_log_exceptions("antpath recording", strict=True):
            log(rec)
    except RuntimeError as exc:  # rerun's sink failing mid-write is not the data's fault
        (sink_error if "os error" in str(exc) else error).append(exc)
    except BaseException as exc:  # reported by the waiting thread
        error.append(exc)
    try:
        rec.flush(timeout_sec=stall_s)
    except BaseException as exc:  # rerun's sink failed (e.g. its writer thread died)
        sink_error.append(exc)
    finally:
        rec.disconnect()  # writes the footer


class RecordingError(OSError):
    """Rerun did not write a complete recording (full disk, file-size limit, stuck writer)."""


#: Trailer of a complete ``.rrd`` file: the footer magic and its version (rerun 0.41).
FOOTER_MAGIC = b"RRF2FOOT"


def _run_with_stall_limit(work: Any, tmp: Path, stall_s: float, path: Path) -> None:
    """Run ``work`` in a thread; give up when the file has not grown for ``stall_s`` seconds.

    rerun's file sink does not raise in Python when a write fails (full disk, ``ulimit -f``)
    and its ``disconnect()`` can then block for good, so the writer runs in a daemon thread
    watched from here. A stuck thread is abandoned and :mod:`antpath._cleanup` is told that
    the process must end without exit hooks (they would wait on it).
    """
    thread = threading.Thread(target=work, name="antpath-recording", daemon=True)
    thread.start()
    last_size, last_change = -1, time.monotonic()
    while thread.is_alive():
        thread.join(0.05)
        try:
            size = tmp.stat().st_size
        except OSError:
            size = -1
        now = time.monotonic()
        if size != last_size:
            last_size, last_change = size, now
        elif now - last_change > stall_s or (
            now - last_change > QUICK_STALL_S and _out_of_room(tmp, size)
        ):
            _cleanup.state["hard_exit"] = True
            raise RecordingError(
                f"{path}: rerun stopped writing the recording ({last_size:,} bytes, no progress "
                f"for {now - last_change:.0f} s: disk full or a file-size limit?); nothing was "
                "written"
            )


#: Seconds without progress after which a writer is abandoned when the disk is full or the
#: file has reached ``ulimit -f`` (no hope of progress; other stalls wait ``stall_s``).
QUICK_STALL_S = 1.0


def _out_of_room(tmp: Path, size: int) -> bool:
    """True when the file system of ``tmp`` is full or ``size`` is at the file-size limit."""
    limit = resource.getrlimit(resource.RLIMIT_FSIZE)[0]
    if limit != resource.RLIM_INFINITY and size >= limit:
        return True
    try:
        st = os.statvfs(tmp.parent)
    except OSError:
        return False
    return st.f_bavail * st.f_frsize < 64 * 1024


def verify_recording(tmp: Path, path: Path | None = None) -> None:
    """Check that ``tmp`` is a complete recording: non-empty, with rerun's footer, readable.

    Raises
    ------
    RecordingError
        Naming ``path`` (the final name) and what is missing.
    """
    name = path if path is not None else tmp
    try:
        size = tmp.stat().st_size
        with open(tmp, "rb") as fh:
            fh.seek(max(0, size - 64))
            tail = fh.read()
    except OSError as exc:
        raise RecordingError(f"{name}: cannot check the recording ({exc.strerror})") from None
    if size == 0 or FOOTER_MAGIC not in tail[-16:]:
        raise RecordingError(
            f"{name}: rerun wrote an incomplete recording ({size:,} bytes, no footer: disk full "
            f"or a file-size limit?); nothing was written"
        )
    from rerun.chunk import RrdReader

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            if not RrdReader(tmp).recordings():
                raise RecordingError(f"{name}: the recording holds no data; nothing was written")
    except RuntimeError as exc:
        raise RecordingError(f"{name}: the recording does not read back ({exc})") from None
