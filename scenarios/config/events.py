"""World changes while the robot drives: the ``[[events]]`` tables and the ``[replan]`` table.

An event changes the world at ``time`` (s of simulated time): a threat appears
(``add_threat``), an original threat disappears (``remove_threat``, an index into
``map.threats``) or a rectangle of the map becomes blocked (``block``). With ``detect_range``
the robot learns of an added threat or block only once it comes within that distance of it;
otherwise at ``time``. The physical world changes at ``time`` either way.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from antpath.planner import ConfigError
from antpath.scenarios.config.schema import bind
from antpath.scenarios.errors import ScenarioError

#: Event kinds, as written in the run JSON (``events[i].kind``).
KINDS = ("add_threat", "remove_threat", "block")


@dataclass(frozen=True)
class EventConfig:
    """One ``[[events]]`` table: a change of the world at a time.

    Parameters
    ----------
    time : float
        Simulated time of the change, s (>= 0); after the drive's time limit it never fires
        (``antpath run`` warns).
    add_threat : tuple of float or None
        ``[x, y]`` of a new threat point (and post), metres, inside the map.
    remove_threat : int or None
        Index (from 0) into ``map.threats`` of a threat that disappears.
    detect_range : float or None
        The robot learns of the added threat or block only within this distance of it, m
        (> 0); omitted: at ``time``.
    block : tuple of float or None
        ``[xmin, ymin, xmax, ymax]`` in metres: the grid cells inside become blocked (and a
        box appears in the simulation).

    Exactly one of ``add_threat``, ``remove_threat`` and ``block`` is given.
    """

    time: float
    add_threat: tuple[float, float] | None = None
    remove_threat: int | None = None
    detect_range: float | None = None
    block: tuple[float, float, float, float] | None = None

    def __post_init__(self) -> None:
        if self.time < 0.0:
            raise ConfigError("time", f"must be >= 0 s, got {self.time!r}")
        given = [k for k in KINDS if getattr(self, k) is not None]
        if len(given) != 1:
            raise ConfigError(
                "",
                "give exactly one of add_threat = [x, y], remove_threat = index or "
                f"block = [xmin, ymin, xmax, ymax]; got {', '.join(given) or 'none'}",
            )
        if self.detect_range is not None:
            if self.detect_range <= 0.0:
                raise ConfigError("detect_range", f"must be > 0 metres, got {self.detect_range!r}")
            if self.remove_threat is not None:
                raise ConfigError(
                    "detect_range", "applies to add_threat and block, not to remove_threat"
                )
        if self.remove_threat is not None and self.remove_threat < 0:
            raise ConfigError(
                "remove_threat", f"must be an index >= 0 into map.threats, got {self.remove_threat}"
            )
        if self.block is not None:
            x0, y0, x1, y1 = self.block
            if not (x1 > x0 and y1 > y0):
                raise ConfigError(
                    "block", f"need xmin < xmax and ymin < ymax, got {list(self.block)}"
                )

    @property
    def kind(self) -> str:
        """``"add_threat"``, ``"remove_threat"`` or ``"block"``."""
        return next(k for k in KINDS if getattr(self, k) is not None)


@dataclass(frozen=True)
class ReplanConfig:
    """The ``[replan]`` table: how the robot re-plans when the world changes.

    Parameters
    ----------
    latency : float
        Planning latency charged in simulated time, s (>= 0): the new plan takes over this
        long after the change is detected, the robot following the old reference meanwhile.
        A configured value keeps runs deterministic; the measured compute time is reported
        beside it (with a warning when it is larger).
    warm_start : bool
        Start the new colony from the current pheromone mapped onto the updated graph
        (``false``: a cold start with the scenario's budget).
    stall_iterations : int
        A re-plan stops when its best path is less than 0.01 % cheaper than this many
        iterations earlier (within the scenario's ``planner.iterations``); 0 runs the whole
        budget.
    """

    latency: float = 0.2
    warm_start: bool = True
    stall_iterations: int = 30

    def __post_init__(self) -> None:
        if not 0.0 <= self.latency <= 60.0:
            raise ConfigError("replan.latency", f"must be in [0, 60] s, got {self.latency!r}")
        if not isinstance(self.warm_start, bool):
            raise ConfigError(
                "replan.warm_start", f"must be true or false, got {self.warm_start!r}"
            )
        if self.stall_iterations < 0:
            raise ConfigError(
                "replan.stall_iterations", f"must be an integer >= 0, got {self.stall_iterations}"
            )


def parse_events(
    value: Any,
    source: str,
    bounds: tuple[float, float, float, float],
    n_threats: int,
) -> tuple[EventConfig, ...]:
    """Bind and check the ``[[events]]`` array.

    Parameters
    ----------
    value : list of dict
        The parsed TOML array of tables.
    source : str
        The scenario file, for messages.
    bounds : tuple of float
        ``(xmin, ymin, xmax, ymax)`` of the node lattice, metres.
    n_threats : int
        Number of entries of ``map.threats``.

    Returns
    -------
    tuple of EventConfig
        In file order.

    Raises
    ------
    ScenarioError
        Naming the file and the key, e.g. ``events[2].add_threat``.
    """
    if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
        raise ScenarioError(
            source, "events", "must be an array of tables ([[events]] with time = ...)"
        )
    out: list[EventConfig] = []
    removed: dict[int, int] = {}
    xmin, ymin, xmax, ymax = bounds
    for i, table in enumerate(value):
        key = f"events[{i}]"
        if "time" not in table:
            raise ScenarioError(source, f"{key}.time", "missing required key (seconds)")
        ev = _bind_event(table, f"{key}.", source)
        if ev.add_threat is not None:
            x, y = ev.add_threat
            if not (xmin <= x <= xmax and ymin <= y <= ymax):
                raise ScenarioError(
                    source,
                    f"{key}.add_threat",
                    f"({x:g}, {y:g}) lies outside the map [{xmin:g}, {xmax:g}] x "
                    f"[{ymin:g}, {ymax:g}] m",
                )
        if ev.remove_threat is not None:
            j = ev.remove_threat
            if j >= n_threats:
                raise ScenarioError(
                    source,
                    f"{key}.remove_threat",
                    f"must be an index into map.threats (0 to {n_threats - 1}), got {j}"
                    if n_threats
                    else "map.threats is empty: there is no threat to remove",
                )
            if j in removed:
                raise ScenarioError(
                    source, f"{key}.remove_threat", f"map.threats[{j}] is already removed by "
                    f"events[{removed[j]}]"
                )  # fmt: skip
            removed[j] = i
        if ev.block is not None:
            x0, y0, x1, y1 = ev.block
            if x1 < xmin or x0 > xmax or y1 < ymin or y0 > ymax:
                raise ScenarioError(
                    source,
                    f"{key}.block",
                    f"{list(ev.block)} does not overlap the map [{xmin:g}, {xmax:g}] x "
                    f"[{ymin:g}, {ymax:g}] m",
                )
        out.append(ev)
    return tuple(out)


def check_start_clear(
    events: tuple[EventConfig, ...],
    source: str,
    start: tuple[float, float],
    grid: float,
    clearance: float,
) -> None:
    """Refuse an event at time 0 that puts a threat or a block on the robot at its start.

    At time 0 the robot stands on the start node, so such an event is the same bad input as
    a threat or a blocked cell on the start in the static map (the post or box would appear
    around the robot). Later events meet the robot wherever it has driven to.

    Parameters
    ----------
    events : tuple of EventConfig
    source : str
        The scenario file, for messages.
    start : tuple of float
        The start node, metres.
    grid : float
        Node spacing ``G``, metres (a block blocks every cell its interior overlaps).
    clearance : float
        Least distance from the start node to an added threat, metres
        (``max(map.safety_radius, map.threat_radius)``).
    """
    sx, sy = start
    h = 0.5 * grid
    for i, ev in enumerate(events):
        if ev.time > 0.0:
            continue
        if ev.add_threat is not None:
            d = math.hypot(ev.add_threat[0] - sx, ev.add_threat[1] - sy)
            if d < clearance or d <= 1e-9 * grid:
                raise ScenarioError(
                    source,
                    f"events[{i}].add_threat",
                    f"at time 0 the robot is on the start node ({sx:g}, {sy:g}), {d:.3g} m from "
                    f"this threat, closer than {clearance:g} m (map.safety_radius, "
                    "map.threat_radius); move the threat or give a time > 0",
                )
        if ev.block is not None:
            x0, y0, x1, y1 = ev.block
            if sx + h > x0 and sx - h < x1 and sy + h > y0 and sy - h < y1:
                raise ScenarioError(
                    source,
                    f"events[{i}].block",
                    f"{list(ev.block)} covers the start node ({sx:g}, {sy:g}), where the robot "
                    "is at time 0; move the block or give a time > 0",
                )


def _bind_event(table: dict[str, Any], prefix: str, source: str) -> EventConfig:
    """One event table bound to :class:`EventConfig`, field errors named by ``prefix``."""
    try:
        return bind(EventConfig, table, prefix, source)
    except ScenarioError as exc:
        if not exc.key.startswith(prefix.rstrip(".")):  # a field name from __post_init__
            raise ScenarioError(source, prefix + exc.key, exc.message) from None
        raise


def detection_distance(ev: EventConfig, x: float, y: float) -> float:
    """Distance (m) from ``(x, y)`` to what event ``ev`` adds (0 inside a block)."""
    if ev.add_threat is not None:
        return math.hypot(x - ev.add_threat[0], y - ev.add_threat[1])
    if ev.block is not None:
        x0, y0, x1, y1 = ev.block
        dx = max(x0 - x, 0.0, x - x1)
        dy = max(y0 - y, 0.0, y - y1)
        return math.hypot(dx, dy)
    return 0.0
