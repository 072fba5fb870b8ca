"""The validated scenario: its tables, what it derives (the planning problem, the robot's
footprint, the map's clearance field), and a key's value as the scenario file writes it.

:mod:`scenarios.config.loader` reads and validates a file into a :class:`Scenario`.
"""

from __future__ import annotations

import dataclasses
import functools
import re
import tomllib
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from antpath.controller.config import ControllerConfig
from antpath.planner import ConfigError, PlannerConfig, Problem
from antpath.planner.body.clearance import ClearanceField, clearance_field, walls_only
from antpath.planner.body.footprint import Footprint
from antpath.planner.maps.occupancy import OccupancyMap, map_cells
from antpath.planner.problem import OutsideNodes
from antpath.scenarios.config.events import EventConfig, ReplanConfig
from antpath.scenarios.config.map_files import outside_map
from antpath.scenarios.config.map_table import CostConfig, MapConfig
from antpath.scenarios.errors import ScenarioError, written
from antpath.sim.config import FaultConfig, RobotConfig
from antpath.sim.sensing import SensingConfig

__all__ = [
    "ARRAYS",
    "TABLES",
    "TABLE_KEYS",
    "TOP_LEVEL",
    "Scenario",
    "file_value",
    "toml_value",
    "value_at",
    "with_planner",
]

#: Scenario tables and the dataclass each binds to.
TABLES: dict[str, type] = {
    "map": MapConfig,
    "cost": CostConfig,
    "planner": PlannerConfig,
    "robot": RobotConfig,
    "controller": ControllerConfig,
    "faults": FaultConfig,
    "sensing": SensingConfig,
    "replan": ReplanConfig,
}
#: Arrays of tables (``[[events]]``) and the dataclass each entry binds to.
ARRAYS: dict[str, type] = {"events": EventConfig}
TOP_LEVEL = ("name", "description", "seed", *TABLES, *ARRAYS)
#: Every dotted key of the tables (``cost.weight``), suggested for a key in the wrong place.
TABLE_KEYS = tuple(
    f"{table}.{f.name}" for table, cls in TABLES.items() for f in fields(cls) if f.init
)


@dataclass(frozen=True, eq=False)
class Scenario:
    """A validated scenario.

    Attributes
    ----------
    name, description : str
        Identification; ``name`` names the output files.
    seed : int
        Seed of the run's ``numpy.random.Generator``.
    source : pathlib.Path
        The scenario file.
    map, cost, planner, robot, controller, faults, sensing, replan
        The bound tables.
    events : tuple of EventConfig
        The ``[[events]]`` tables in file order (empty: a static world).
    blocked : numpy.ndarray of bool or None
        Node occupancy mask ``(ny, nx)``, row 0 at the bottom, when ``map.occupancy`` is given
        (the map sampled onto the grid, see :func:`planner.maps.occupancy.node_grid`).
    node_origin : tuple of float or None
        With ``blocked``: coordinates of node (0, 0) in metres.
    map_extent : tuple of float or None
        With ``blocked``: ``(x0, y0, x1, y1)``, the map's outer edges in metres.
    occupancy : OccupancyMap or None
        The map as read, at its own resolution (for pictures).
    map_file : pathlib.Path or None
        The occupancy map file read (an input no output may overwrite).
    """

    name: str
    description: str
    seed: int
    source: Path
    map: MapConfig
    cost: CostConfig
    planner: PlannerConfig
    robot: RobotConfig
    controller: ControllerConfig
    faults: FaultConfig
    sensing: SensingConfig
    replan: ReplanConfig = field(default_factory=ReplanConfig)
    events: tuple[EventConfig, ...] = ()
    blocked: NDArray[np.bool_] | None = field(default=None, repr=False)
    node_origin: tuple[float, float] | None = None
    map_extent: tuple[float, float, float, float] | None = None
    occupancy: OccupancyMap | None = field(default=None, repr=False)
    map_file: Path | None = None

    @functools.cached_property
    def clearance(self) -> ClearanceField:
        """The map's clearance field (:mod:`planner.body.clearance`), computed once per scenario:
        the map's blocked cells at its own resolution and its outer edges; without a map, the
        walls half a cell beyond the outer nodes."""
        m = self.map
        if self.occupancy is not None:
            blocked = m.unknown == "blocked"
            cells, res, corner = map_cells(self.occupancy, m.grid, resolution=m.resolution,
                                           origin=m.origin, unknown_blocked=blocked)  # fmt: skip
            return clearance_field(cells, res, corner)
        assert m.bounds is not None
        x0, y0, x1, y1 = m.bounds
        h = 0.5 * m.grid
        return walls_only((x0 - h, y0 - h, x1 + h, y1 + h))

    @property
    def footprint(self) -> Footprint:
        """The robot's body as the plan sees it: ``robot.length x robot.width`` and
        ``robot.clearance``."""
        r = self.robot
        return Footprint(r.length, r.width, r.clearance)

    def problem(self) -> Problem:
        """The planning problem of this scenario (raises :class:`ScenarioError`)."""
        m = self.map
        kwargs: dict[str, Any] = {
            "threats": np.array(m.threats, dtype=float).reshape(-1, 2),
            "start": m.start,
            "goal": m.goal,
            "weight": self.cost.weight,
            "safety_radius": m.safety_radius,
            "footprint": self.footprint,
            "clearance": self.clearance,
        }
        try:
            if self.blocked is not None:
                x0, y0 = self.node_origin or (0.0, 0.0)
                return Problem(xmin=x0, ymin=y0, grid=m.grid, blocked=self.blocked, **kwargs)
            assert m.bounds is not None  # guaranteed by MapConfig
            return Problem.from_bounds(m.bounds, m.grid, **kwargs)
        except ConfigError as exc:
            value = value_at(self, exc.field)
            message = exc.message
            if isinstance(exc, OutsideNodes) and self.map_extent is not None:
                message = outside_map(exc, self.map_extent, str(m.occupancy))
            raise ScenarioError(str(self.source), exc.field, message, value) from None


def value_at(root: Any, key: str) -> str | None:
    """The value of the dotted ``key`` (``map.start``, ``map.threats[1]``) in a scenario or
    its parsed TOML, as TOML writes it.

    Parameters
    ----------
    root : Scenario or dict
        A scenario, or a scenario file's parsed TOML.
    key : str
        A dotted key with optional list indices.

    Returns
    -------
    str or None
        The value as TOML writes it; None when there is none (or it is a table).
    """
    node = root
    for part in re.findall(r"[^.\[\]]+|\[\d+\]", key):
        try:
            if part.startswith("["):
                node = node[int(part[1:-1])]
            else:
                node = node[part] if isinstance(node, dict) else getattr(node, part)
        except (KeyError, IndexError, TypeError, AttributeError):
            return None
    return None if isinstance(node, dict) else written(node)


def toml_value(data: dict[str, Any], key: str) -> str | None:
    """The value of ``key`` in a scenario file's parsed TOML, or its default (marked so).

    Parameters
    ----------
    data : dict
        The file's parsed TOML.
    key : str
        A dotted key (``planner.ants``).

    Returns
    -------
    str or None
        The value as TOML writes it, ``"<default> (the default)"`` for a table key the file
        leaves out, or None (no such key).
    """
    value = value_at(data, key)
    table, _, name = key.partition(".")
    if value is not None or table not in TABLES:
        return value
    fields = {f.name: f for f in dataclasses.fields(TABLES[table])}
    if name in fields and fields[name].default is not dataclasses.MISSING:
        return f"{written(fields[name].default)} (the default)"
    return None


def file_value(scenario: Scenario, key: str) -> str | None:
    """The value of the dotted ``key`` as the scenario's file writes it (its default, marked
    so, when the file has none), for an error found after loading; the scenario's own value
    when the file cannot be read again or lacks the key."""
    try:
        text = Path(scenario.source).read_text(encoding="utf-8")
        data = tomllib.loads(text.removeprefix("\ufeff"))
    except (OSError, ValueError):
        data = {}
    value = toml_value(data, key) if data else None
    return value if value is not None else value_at(scenario, key)


def with_planner(scenario: Scenario, **changes: Any) -> Scenario:
    """A copy of ``scenario`` with planner fields replaced (validated)."""
    try:
        return replace(scenario, planner=replace(scenario.planner, **changes))
    except ConfigError as exc:
        raise ScenarioError(str(scenario.source), exc.field, exc.message) from None
