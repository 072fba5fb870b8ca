"""The tracking figures of a recorded run (``antpath track BAG``), by ``tracking_metrics``.

A bag holds poses and paths; what the run's figures also need comes from the bag's
``custom_data`` when ``antpath run --bag`` wrote it (:mod:`scenarios.bags.write`), else from the
options, else from these rules:

* lookahead (corners' reach, for the steady-state error): ``--lookahead``, else the
  controller's default lookahead at the cruise speed;
* the goal is reached at the stamp the bag names, else at the first pose within
  ``--goal-tolerance`` (default :data:`GOAL_TOLERANCE`, Nav2's) of the end of its path;
* speed deviation and time overhead need the cruise speed (``--cruise``, or the bag's); the
  cruise samples are the bag's, else the poses farther than one lookahead from every corner
  and from the goal of the last path.

Energy, contacts, post clearance and the body's wall clearance are not in a pose track and
are not reported.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import NDArray

from antpath.controller.config import ControllerConfig
from antpath.controller.metrics import (
    TrackingMetrics,
    cross_track,
    steady_state_mask,
    tracking_metrics,
)
from antpath.scenarios.bags.read import RecordedRun
from antpath.scenarios.bags.write import CRUISE_KEY, CRUISE_SAMPLES_KEY, GOAL_KEY, LOOKAHEAD_KEY

#: Distance (m) from the path's end within which a pose counts as at the goal (Nav2's default
#: ``xy_goal_tolerance``), for bags that do not name the goal stamp.
GOAL_TOLERANCE = 0.25
#: Figures of a run that a pose track cannot give: energy, contacts, post clearance, the body's
#: wall clearance (a bag has no robot size) and the distance from the grid plan (the track has
#: only the path it followed).
NOT_TRACKED = (
    "energy_j",
    "min_clearance_m",
    "contacts",
    "plan_deviation_max_m",
    "min_wall_clearance_m",
)
#: The figures a pose track gives (``TrackingMetrics`` keys), in the order printed.
TRACK_KEYS = tuple(f.name for f in fields(TrackingMetrics) if f.name not in NOT_TRACKED)


@dataclass(frozen=True)
class TrackSettings:
    """What ``antpath track`` was given (None: from the bag, else the default).

    Parameters
    ----------
    lookahead : float or None
        m.
    cruise : float or None
        m/s.
    goal_tolerance : float or None
        m.
    """

    lookahead: float | None = None
    cruise: float | None = None
    goal_tolerance: float | None = None


@dataclass(frozen=True, eq=False)
class TrackResult:
    """The figures of a recorded run and what they were taken with.

    Attributes
    ----------
    metrics : TrackingMetrics
    cross_track : numpy.ndarray, shape (T,)
        Distance of each pose from its path, m.
    lookahead, cruise : float
        m and m/s (NaN: no cruise speed known).
    sources : dict of str to str
        Where ``lookahead``, ``cruise``, ``goal`` and ``cruise_samples`` came from (``bag``,
        ``option`` or ``default``).
    """

    metrics: TrackingMetrics
    cross_track: NDArray[np.float64]
    lookahead: float
    cruise: float
    sources: dict[str, str]

    def figures(self) -> dict[str, Any]:
        """The :data:`TRACK_KEYS` figures."""
        d = self.metrics.to_dict()
        return {k: d[k] for k in TRACK_KEYS}


def _number(custom: dict[str, str], key: str) -> float | None:
    try:
        return float(custom[key])
    except (KeyError, ValueError):
        return None


def _goal(rec: RecordedRun, tol: float, goal_ns: int | None) -> int:
    """Index of the pose at which the goal was reached, -1 when it was not."""
    if goal_ns is not None:
        hit = np.flatnonzero(rec.ns == goal_ns)
        return int(hit[0]) if len(hit) else -1
    ends = np.array([p[-1] for p in rec.paths])[rec.path_index]
    near = np.flatnonzero(np.hypot(*(rec.xy - ends).T) <= tol)
    return int(near[0]) if len(near) else -1


def _cruise_samples(
    rec: RecordedRun, custom: dict[str, str], lookahead: float
) -> tuple[NDArray[np.bool_], str]:
    if CRUISE_SAMPLES_KEY in custom:
        try:
            spans = np.asarray(json.loads(custom[CRUISE_SAMPLES_KEY]), dtype=np.int64)
            mask = np.zeros(len(rec.ns), dtype=bool)
            for a, b in spans.reshape(-1, 2):
                mask |= (rec.ns >= a) & (rec.ns <= b)
            return mask, "bag"
        except (ValueError, TypeError):
            pass  # not antpath's: fall back to the rule
    last = rec.paths[-1]
    away = np.hypot(*(rec.xy - last[-1]).T) > lookahead
    return steady_state_mask(rec.xy, last, lookahead) & away, "default"


def measure(rec: RecordedRun, settings: TrackSettings = TrackSettings()) -> TrackResult:
    """The tracking figures of a recorded run (module docstring).

    Parameters
    ----------
    rec : RecordedRun
    settings : TrackSettings

    Returns
    -------
    TrackResult
    """
    custom, sources = rec.custom, {}
    cruise = settings.cruise
    sources["cruise"] = "option"
    if cruise is None:
        cruise = _number(custom, CRUISE_KEY)
        sources["cruise"] = "bag" if cruise is not None else "none"
    lookahead = settings.lookahead
    sources["lookahead"] = "option"
    if lookahead is None:
        lookahead = _number(custom, LOOKAHEAD_KEY)
        sources["lookahead"] = "bag"
        if lookahead is None:
            ctrl = ControllerConfig()
            lookahead = ctrl.lookahead(ctrl.cruise_speed if cruise is None else cruise)
            sources["lookahead"] = "default"
    goal_ns = None
    if settings.goal_tolerance is None and custom.get(GOAL_KEY, "").strip().isdigit():
        goal_ns, sources["goal"] = int(custom[GOAL_KEY]), "bag"
    elif settings.goal_tolerance is None and GOAL_KEY in custom:  # antpath: not reached
        goal_ns, sources["goal"] = -1, "bag"
    else:
        sources["goal"] = "option" if settings.goal_tolerance is not None else "default"
    tol = GOAL_TOLERANCE if settings.goal_tolerance is None else settings.goal_tolerance
    end = _goal(rec, tol, goal_ns)
    reached = end >= 0
    expected, sources["cruise_samples"] = _cruise_samples(rec, custom, lookahead)
    m = tracking_metrics(
        t=rec.t,
        xy=rec.xy,
        energy=np.zeros(len(rec.t)),
        polyline=rec.paths,
        lookahead=lookahead,
        end=end if reached else len(rec.t) - 1,
        reached_goal=reached,
        contacts=0,
        speed=rec.v,
        cruise_expected=expected,
        cruise=0.0 if cruise is None else cruise,
        path_index=rec.path_index,
    )
    e = np.empty(len(rec.t))
    for i in np.unique(rec.path_index):
        g = rec.path_index == i
        e[g] = cross_track(rec.xy[g], rec.paths[i])
    return TrackResult(
        m, e, float(lookahead), math.nan if cruise is None else float(cruise), sources
    )
