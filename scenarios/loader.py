"""Scenario files (TOML): locate, parse, validate and turn into a planning problem.

A scenario has top-level keys ``name``, ``description``, ``seed`` and the tables ``[map]``,
``[cost]``, ``[planner]``, ``[robot]``, ``[controller]``, ``[faults]``, ``[sensing]`` and
``[replan]``, and the array ``[[events]]`` (:mod:`scenarios.events`); every key is
documented in the README. Bundled scenarios live in ``scenarios/data`` and can be named
without their path or suffix.
"""

from __future__ import annotations

import math
import os
import tempfile
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from antpath.controller.config import ControllerConfig
from antpath.planner import ConfigError, MapFormatError, PlannerConfig, Problem
from antpath.planner.occupancy import NodeGrid, OccupancyMap, load_occupancy, node_grid
from antpath.planner.problem import max_nodes
from antpath.scenarios.catalog import DATA_DIR, bundled
from antpath.scenarios.errors import ScenarioError, from_override, safe_text
from antpath.scenarios.events import EventConfig, ReplanConfig, check_start_clear, parse_events
from antpath.scenarios.schema import bind, check_keys, convert, suggest
from antpath.sim.config import FaultConfig, RobotConfig
from antpath.sim.sensing import SensingConfig
from numpy.typing import NDArray

from antpath.inputs import MAX_SCENARIO_BYTES, InputError, read_text_input, rebased

#: ``map.unknown`` values: how map cells of unknown occupancy are planned.
UNKNOWN = ("blocked", "free")
#: Largest coordinate magnitude accepted in ``[map]``, metres (beyond it, sums of
#: coordinates, path lengths and time limits lose precision or overflow).
MAX_COORDINATE = 1e9


@dataclass(frozen=True)
class MapConfig:
    """The ``[map]`` table: grid, threats, occupancy, start and goal (metres).

    Parameters
    ----------
    grid : float
        Node spacing ``G`` in metres.
    start, goal : tuple of float
        Positions in metres (snapped to the nearest node).
    bounds : tuple of float or None
        ``(xmin, ymin, xmax, ymax)`` in metres; omit when ``occupancy`` is given.
    threats : tuple of (float, float)
        Threat points in metres; outside the bounds too (exposure reaches in from outside),
        but one farther out than the map's diagonal is warned of.
    threat_radius : float
        Physical radius of a threat post in the simulation, metres.
    safety_radius : float
        No node and no edge closer than this to a threat centre, metres.
    occupancy : str or None
        Map file, relative to the scenario file: a Moving AI ``.map``, a ROS map_server
        ``.yaml`` (with its PGM / PNG image), or a ``.png`` / ``.pgm`` image (needs
        ``resolution``). See "Your own maps" in the README.
    origin : tuple of float or None
        With a `.map` or an image: coordinates of the centre of map cell (col 0, bottom row),
        metres; none means (0, 0). A ROS YAML gives its own origin.
    resolution : float or None
        Map cell size in metres: required for a `.png` / `.pgm` image, optional for a `.map`
        (default: `grid`, one node per cell), given by a ROS YAML itself. A node is blocked
        when any map cell overlapping its `grid` square is.
    unknown : str
        Map cells of unknown occupancy (ROS / image maps): `"blocked"` (default) or `"free"`.
    """

    grid: float
    start: tuple[float, float]
    goal: tuple[float, float]
    bounds: tuple[float, float, float, float] | None = None
    threats: tuple[tuple[float, float], ...] = ()
    threat_radius: float = 0.3
    safety_radius: float = 1.0
    occupancy: str | None = None
    origin: tuple[float, float] | None = None
    resolution: float | None = None
    unknown: str = "blocked"

    def __post_init__(self) -> None:
        if self.grid <= 0:
            raise ConfigError("map.grid", f"must be > 0 metres, got {self.grid!r}")
        if self.threat_radius < 0:
            raise ConfigError(
                "map.threat_radius", f"must be >= 0 metres, got {self.threat_radius!r}"
            )
        if self.safety_radius < 0:
            raise ConfigError(
                "map.safety_radius", f"must be >= 0 metres, got {self.safety_radius!r}"
            )
        if self.threats and self.safety_radius < self.threat_radius:
            raise ConfigError(
                "map.safety_radius",
                f"must be >= map.threat_radius = {self.threat_radius:g} m (paths would cross the "
                f"posts), got {self.safety_radius:g}",
            )
        if self.bounds is None and self.occupancy is None:
            raise ConfigError(
                "map.bounds", "give map.bounds = [xmin, ymin, xmax, ymax] or map.occupancy"
            )
        if self.bounds is not None and self.occupancy is not None:
            raise ConfigError("map.bounds", "omit map.bounds when map.occupancy is given")
        if self.occupancy is None:
            for key in ("origin", "resolution"):
                if getattr(self, key) is not None:
                    raise ConfigError(f"map.{key}", "only with map.occupancy (a map file)")
        if self.resolution is not None and not self.resolution > 0:
            raise ConfigError("map.resolution", f"must be > 0 metres, got {self.resolution!r}")
        if self.unknown not in UNKNOWN:
            raise ConfigError(
                "map.unknown",
                f"must be one of {', '.join(map(repr, UNKNOWN))}, got {self.unknown!r}",
            )
        for key, values in (
            ("map.bounds", self.bounds or ()),
            ("map.start", self.start),
            ("map.goal", self.goal),
            ("map.origin", self.origin or ()),
            ("map.threats", [v for t in self.threats for v in t]),
        ):
            if any(abs(v) > MAX_COORDINATE for v in values):
                raise ConfigError(
                    key,
                    f"coordinates must lie within +-{MAX_COORDINATE:g} m, got {list(values)[:4]}",
                )
        if self.grid > MAX_COORDINATE:
            raise ConfigError("map.grid", f"must be <= {MAX_COORDINATE:g} m, got {self.grid!r}")
        if self.bounds is not None:
            xmin, ymin, xmax, ymax = self.bounds
            if not (xmax > xmin and ymax > ymin):
                raise ConfigError(
                    "map.bounds", f"need xmin < xmax and ymin < ymax, got {list(self.bounds)}"
                )


@dataclass(frozen=True)
class CostConfig:
    """The ``[cost]`` table.

    Parameters
    ----------
    weight : float
        ``k`` of Eq. 1 in [0, 1]: ``k * threat + (1 - k) * length``.
    """

    weight: float = 0.5

    def __post_init__(self) -> None:
        if not 0.0 <= self.weight <= 1.0:
            raise ConfigError("cost.weight", f"must be in [0, 1], got {self.weight!r}")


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
        (the map sampled onto the grid, see :func:`planner.occupancy.node_grid`).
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

    def problem(self) -> Problem:
        """The planning problem of this scenario (raises :class:`ScenarioError`)."""
        m = self.map
        kwargs: dict[str, Any] = {
            "threats": np.array(m.threats, dtype=float).reshape(-1, 2),
            "start": m.start,
            "goal": m.goal,
            "weight": self.cost.weight,
            "safety_radius": m.safety_radius,
        }
        try:
            if self.blocked is not None:
                x0, y0 = self.node_origin or (0.0, 0.0)
                return Problem(xmin=x0, ymin=y0, grid=m.grid, blocked=self.blocked, **kwargs)
            assert m.bounds is not None  # guaranteed by MapConfig
            return Problem.from_bounds(m.bounds, m.grid, **kwargs)
        except ConfigError as exc:
            raise ScenarioError(str(self.source), exc.field, exc.message) from None


def resolve(name_or_path: str | Path) -> Path:
    """Find a scenario file by path, or by the name of a bundled scenario.

    A bundled name is looked up only when the argument has no folder part
    (``/nonexistent/paper_table1`` is a missing file, never the bundled scenario).
    """
    text = str(name_or_path)
    if "\0" in text:
        raise ScenarioError(safe_text(text), "", "the path contains a NUL character")
    p = Path(name_or_path)
    if p.exists() or os.path.islink(p):
        return p  # read_input says what is wrong with it, if anything
    if os.sep in text or "/" in text:
        raise ScenarioError(safe_text(text), "", "no such file")
    for cand in (DATA_DIR / f"{p.name}.toml", DATA_DIR / p.name):
        if cand.is_file():
            return cand
    names = [b.stem for b in bundled()]
    raise ScenarioError(
        safe_text(text),
        "",
        f"no such file or bundled scenario{suggest(p.stem, names)}; bundled: {', '.join(names)}",
    )


def parse_override(text: str) -> tuple[list[str], Any]:
    """Split ``--set key=value``; the value is read as TOML, else taken as a string."""
    if "=" not in text:
        raise ScenarioError("--set", text, "expected key=value, e.g. planner.ants=64")
    key, raw = text.split("=", 1)
    key = key.strip()
    parts = key.split(".")
    if not key or any(not s for s in parts):
        raise ScenarioError("--set", key, "expected a dotted key such as planner.ants")
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw.strip()
    except RecursionError:
        raise ScenarioError(
            "--set", key, f"the value is nested more than {MAX_DEPTH} deep"
        ) from None
    if _depth(value) > MAX_DEPTH:
        raise ScenarioError("--set", key, f"the value is nested more than {MAX_DEPTH} deep")
    return parts, value


#: Deepest nesting of tables and arrays accepted in a scenario (the schema needs 3).
MAX_DEPTH = 8
#: Longest scenario name, characters (it names the output files).
MAX_NAME = 100


def _depth(value: Any, level: int = 0) -> int:
    """Nesting depth of a parsed TOML value, stopping early beyond :data:`MAX_DEPTH`."""
    if level > MAX_DEPTH:
        return level
    if isinstance(value, dict):
        return max((_depth(v, level + 1) for v in value.values()), default=level + 1)
    if isinstance(value, list):
        return max((_depth(v, level + 1) for v in value), default=level + 1)
    return level


def check_name(name: str, src: str) -> str:
    """The scenario name, checked: it names files and is printed.

    Allowed: 1 to :data:`MAX_NAME` printable characters, none of ``/ \\ : * ? " < > |``,
    not starting with a dot or a space and not ending with a space or a dot.
    """
    bad = sorted({c for c in name if not c.isprintable() or c in '/\\:*?"<>|'})
    if not name or len(name) > MAX_NAME or len(name.encode("utf-8")) > 2 * MAX_NAME:
        raise ScenarioError(
            src,
            "name",
            f"must be 1 to {MAX_NAME} characters (it names the output files), got {len(name)}",
        )
    if bad or name[0] in ". " or name[-1] in ". ":
        shown = ", ".join(repr(c) for c in bad) if bad else "a leading or trailing dot or space"
        raise ScenarioError(
            src,
            "name",
            f"must be a plain file-name stem of printable characters; {shown} "
            f"not allowed, got {name!r}",
        )
    return name


def load_scenario(
    name_or_path: str | Path,
    overrides: list[str] | tuple[str, ...] = (),
    seed: int | None = None,
) -> Scenario:
    """Read, override and validate a scenario.

    Parameters
    ----------
    name_or_path : str or pathlib.Path
        A file, or the name of a bundled scenario (``antpath list``).
    overrides : list of str
        ``key=value`` strings (``--set``), applied before validation.
    seed : int, optional
        Replaces the scenario's ``seed``.

    Returns
    -------
    Scenario

    Raises
    ------
    ScenarioError
        For anything invalid, naming the file and the key.
    """
    _check_call(overrides, seed)
    path = resolve(name_or_path)
    src = safe_text(str(path))
    try:
        text = read_text_input(path, MAX_SCENARIO_BYTES, "scenario file")
    except InputError as exc:
        raise ScenarioError(src, "", str(exc).removeprefix(f"{path}: ")) from None
    return scenario_from_text(text, path, overrides, seed)


def _check_call(overrides: Any, seed: Any) -> None:
    """Refuse an ``overrides`` that is not a sequence of ``key=value`` strings (a lone string
    would be read character by character) and a ``seed`` that is not an integer, naming the
    argument, not the scenario file."""
    if not isinstance(overrides, list | tuple) or not all(isinstance(o, str) for o in overrides):
        raise ScenarioError(
            "load_scenario", "overrides",
            f"must be a list of 'key=value' strings, got {overrides!r}",
        )  # fmt: skip
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int | np.integer)):
        raise ScenarioError("load_scenario", "seed", f"must be an integer, got {seed!r}")


def scenario_from_text(
    text: str,
    path: Path,
    overrides: list[str] | tuple[str, ...] = (),
    seed: int | None = None,
    files: Mapping[str, bytes] | None = None,
) -> Scenario:
    """Validate a scenario given as TOML text (what :func:`load_scenario` does after reading).

    Parameters
    ----------
    text : str
        The scenario file's contents.
    path : pathlib.Path
        Where the text came from: names the scenario in messages, and ``map.occupancy`` is
        read relative to its folder unless ``files`` has it.
    overrides : list of str
        ``key=value`` strings (``--set``), applied before validation.
    seed : int, optional
        Replaces the scenario's ``seed``.
    files : mapping of str to bytes, optional
        Contents of the files the scenario references (``map.occupancy`` and, for a map
        YAML, its image) by path relative to the scenario's folder, so a scenario can be
        validated where its files are not (a remote worker). No file is then read.

    Returns
    -------
    Scenario
    """
    src = safe_text(str(path))
    try:
        data = tomllib.loads(text.removeprefix("\ufeff"))
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(src, "", f"invalid TOML: {exc}") from None
    except RecursionError:
        raise ScenarioError(src, "", f"invalid TOML: nested more than {MAX_DEPTH} deep") from None
    if _depth(data) > MAX_DEPTH:
        raise ScenarioError(src, "", f"tables or arrays nested more than {MAX_DEPTH} deep")
    for item in overrides:
        parts, value = parse_override(item)
        node = data
        for part in parts[:-1]:
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise ScenarioError("--set", ".".join(parts), f"'{part}' is not a table")
        node[parts[-1]] = value
    if seed is not None:
        if isinstance(seed, int | np.integer) and not 0 <= seed < 2**63:
            raise ScenarioError("--seed", "", f"must be an integer in [0, 2**63), got {seed!r}")
        data["seed"] = seed
    try:
        return _validated(data, path, files)
    except ScenarioError as exc:  # a value typed after --set is named against --set
        named = from_override(exc, overrides)
        if named is exc:
            raise
        raise named from None


def _validated(data: dict[str, Any], path: Path, files: Mapping[str, bytes] | None) -> Scenario:
    """The scenario of parsed (and overridden) TOML ``data`` (see :func:`scenario_from_text`)."""
    src = safe_text(str(path))
    check_keys(data, TOP_LEVEL, "", src)
    if "map" not in data:
        raise ScenarioError(
            src, "map", "missing [map] table (grid, start, goal, bounds or occupancy)"
        )
    for req in ("grid", "start", "goal"):
        if isinstance(data["map"], dict) and req not in data["map"]:
            raise ScenarioError(src, f"map.{req}", "missing required key")
    name = check_name(convert(data.get("name", path.stem), str, "name", src), src)
    seed_v = convert(data.get("seed", 0), int, "seed", src)
    if not 0 <= seed_v < 2**63:
        raise ScenarioError(src, "seed", f"must be an integer in [0, 2**63), got {seed_v}")
    tables = {k: bind(cls, data.get(k, {}), f"{k}.", src) for k, cls in TABLES.items()}
    m: MapConfig = tables["map"]
    occ, lattice, map_path = None, None, None
    if m.occupancy is not None and files is not None:
        with tempfile.TemporaryDirectory(prefix="antpath-task-") as tmp:
            base = materialise(Path(tmp), files)
            occ, lattice = _occupancy(m, path, base, root=Path(tmp) / SHIPPED_ROOT)
    elif m.occupancy is not None:
        map_path = path.parent / m.occupancy
        occ, lattice = _occupancy(m, path, path.parent)
    if m.bounds is not None:
        _check_divides(m.bounds, m.grid, src)
    scenario = Scenario(
        name=name,
        description=convert(data.get("description", ""), str, "description", src),
        seed=seed_v,
        source=path,
        blocked=None if lattice is None else lattice.blocked,
        node_origin=None if lattice is None else (lattice.xmin, lattice.ymin),
        map_extent=None if lattice is None else lattice.map_extent,
        occupancy=occ,
        map_file=map_path,
        **tables,
    )
    if "events" in data:
        problem = scenario.problem()
        events = parse_events(data["events"], src, problem.bounds, len(m.threats))
        start = tuple(problem.node_xy(problem.node_of(problem.start)).tolist())
        clearance = max(m.safety_radius, m.threat_radius)
        check_start_clear(events, src, start, m.grid, clearance)  # type: ignore[arg-type]
        scenario = replace(scenario, events=events)
    return scenario


def _check_divides(bounds: tuple[float, float, float, float], grid: float, src: str) -> None:
    """Refuse bounds whose spans are not whole multiples of ``grid``: both bounds are nodes."""
    spans = (bounds[2] - bounds[0], bounds[3] - bounds[1])
    steps = [s / grid for s in spans]
    if not all(math.isfinite(k) for k in steps):
        raise ScenarioError(src, "map.grid", "bounds / grid is not finite")
    if all(
        abs(s - round(k) * grid) <= 1e-9 * max(1.0, s) for s, k in zip(spans, steps, strict=True)
    ):
        return
    fit = [
        bounds[0] + math.floor(steps[0] + 1e-9) * grid,
        bounds[1] + math.floor(steps[1] + 1e-9) * grid,
    ]
    raise ScenarioError(
        src,
        "map.grid",
        f"G = {grid:g} m does not divide map.bounds (spans {spans[0]:g} m and {spans[1]:g} m are "
        f"{steps[0]:.4g} and {steps[1]:.4g} steps), so the upper bounds would not be nodes; use "
        f"map.bounds = [{bounds[0]:g}, {bounds[1]:g}, {fit[0]:.6g}, {fit[1]:.6g}] or a grid "
        "that divides both spans",
    )


#: Folder below a task's temporary folder that stands for ``/``: absolute paths a scenario or
#: a map YAML names are written (and read) below it (:func:`antpath.inputs.rebased`).
SHIPPED_ROOT = "root"


def materialise(folder: Path, files: Mapping[str, bytes]) -> Path:
    """Write files given by paths relative to a scenario's folder (or absolute) below ``folder``.

    Parameters
    ----------
    folder : pathlib.Path
        An empty temporary folder.
    files : mapping of str to bytes
        File contents by path relative to the scenario's folder (``../maps/x.map`` too), or
        by absolute path: those go below ``folder / SHIPPED_ROOT``, which stands for ``/``.

    Returns
    -------
    pathlib.Path
        The folder that stands for the scenario's own: every relative path resolves below
        ``folder`` (and never into ``folder / SHIPPED_ROOT``).
    """
    relative = [rel for rel in files if not Path(rel).is_absolute()]
    ups = max((Path(rel).parts.count("..") for rel in relative), default=0)
    base = folder.joinpath(*(["s"] * (ups + 1)))
    for rel, content in files.items():
        if Path(rel).is_absolute():
            target = rebased(folder / SHIPPED_ROOT, rel).resolve()
        else:
            target = (base / rel).resolve()
        if folder.resolve() not in target.parents:
            raise ScenarioError(rel, "map.occupancy", "a shipped file must stay below its folder")
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(content)
    return base


def _occupancy(
    m: MapConfig, path: Path, folder: Path, root: Path | None = None
) -> tuple[OccupancyMap, NodeGrid]:
    """Read ``map.occupancy`` (any format, relative to ``folder``) onto the ``map.grid`` lattice.

    With ``root`` (shipped files, :func:`materialise`), absolute paths are read below it.
    """
    src = safe_text(str(path))
    assert m.occupancy is not None
    map_path = folder / m.occupancy
    if root is not None and Path(m.occupancy).is_absolute():
        map_path = rebased(root, m.occupancy)
    try:
        occ = load_occupancy(map_path, max_cells=max_nodes(), root=root)
    except (MapFormatError, ValueError) as exc:
        raise ScenarioError(src, "map.occupancy", safe_text(str(exc))) from None
    if occ.kind == "ros":
        for key in ("origin", "resolution"):
            if getattr(m, key) is not None:
                raise ScenarioError(
                    src, f"map.{key}", f"the map YAML {map_path.name} gives the {key}; omit it"
                )
    if occ.kind == "image" and m.resolution is None:
        raise ScenarioError(
            src, "map.resolution", "required with an image map: metres per pixel, e.g. 0.05"
        )
    try:
        lattice = node_grid(
            occ,
            m.grid,
            resolution=m.resolution,
            origin=m.origin,
            unknown_blocked=m.unknown == "blocked",
        )
    except ConfigError as exc:
        raise ScenarioError(src, exc.field, exc.message) from None
    return occ, lattice


def with_planner(scenario: Scenario, **changes: Any) -> Scenario:
    """A copy of ``scenario`` with planner fields replaced (validated)."""
    try:
        return replace(scenario, planner=replace(scenario.planner, **changes))
    except ConfigError as exc:
        raise ScenarioError(str(scenario.source), exc.field, exc.message) from None
