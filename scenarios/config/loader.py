"""Scenario files (TOML): locate, parse and validate them into a
:class:`~scenarios.config.scenario.Scenario`.

A scenario has top-level keys ``name``, ``description``, ``seed`` and the tables ``[map]``,
``[cost]``, ``[planner]``, ``[robot]``, ``[controller]``, ``[faults]``, ``[sensing]`` and
``[replan]``, and the array ``[[events]]`` (:mod:`scenarios.config.events`); every key is
documented in docs/scenarios.md. Bundled scenarios live in ``scenarios/data`` and can be named
without their path or suffix.

The ``[map]`` and ``[cost]`` tables are :mod:`scenarios.config.map_table`, the text checks before
binding (``--set``, nesting, the name) :mod:`scenarios.config.toml_text`, and the map file read onto
the lattice :mod:`scenarios.config.map_files`; this module puts them together.
"""

from __future__ import annotations

import copy
import os
import tempfile
import tomllib
from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from antpath.inputs import MAX_SCENARIO_BYTES, InputError, read_text_input
from antpath.scenarios.config.catalog import DATA_DIR, bundled
from antpath.scenarios.config.events import check_start_clear, parse_events
from antpath.scenarios.config.map_files import (
    SHIPPED_ROOT,
    check_divides,
    materialise,
    read_occupancy,
)
from antpath.scenarios.config.map_table import MapConfig
from antpath.scenarios.config.scenario import (
    ARRAYS,
    TABLE_KEYS,
    TABLES,
    TOP_LEVEL,
    Scenario,
    file_value,
    toml_value,
    with_planner,
)
from antpath.scenarios.config.schema import bind, check_keys, convert, suggest
from antpath.scenarios.config.toml_text import (
    MAX_DEPTH,
    check_name,
    nesting_depth,
    parse_override,
    read_toml,
)
from antpath.scenarios.errors import ScenarioError, from_override, safe_text, shown

# The scenario and its tables live in scenarios.config.scenario; they are importable from
# here too, with the functions that read a scenario.
__all__ = [
    "ARRAYS",
    "TABLES",
    "Scenario",
    "bundled",
    "file_value",
    "load_scenario",
    "resolve",
    "scenario_from_text",
    "with_planner",
]


def resolve(name_or_path: str | Path) -> Path:
    """Find a scenario file by path, or by the name of a bundled scenario.

    A bundled name is looked up only when the argument has no folder part
    (``/nonexistent/paper_table1`` is a missing file, never the bundled scenario).
    """
    text = str(name_or_path)
    if not text.strip():  # Path("") is ".", reported as a folder
        raise ScenarioError(repr(text), "", "empty; give a scenario file or a bundled name")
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


def load_scenario(
    name_or_path: str | Path,
    overrides: list[str] | tuple[str, ...] = (),
    seed: int | None = None,
    *,
    cli: bool = False,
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
    cli : bool
        Messages name the command's options ``--set`` and ``--seed``; by default they name
        this function's arguments ``overrides`` and ``seed``.

    Returns
    -------
    Scenario

    Raises
    ------
    ScenarioError
        For anything invalid, naming the file and the key.
    """
    if not isinstance(name_or_path, str | os.PathLike):
        raise ScenarioError(
            "load_scenario", "name_or_path",
            f"must be a scenario file (str or path) or a bundled scenario's name, "
            f"got {shown(name_or_path)}",
        )  # fmt: skip
    _check_call(overrides, seed)
    path = resolve(name_or_path)
    src = safe_text(str(path))
    try:
        text = read_text_input(path, MAX_SCENARIO_BYTES, "scenario file")
    except InputError as exc:
        raise ScenarioError(src, "", str(exc).removeprefix(f"{path}: ")) from None
    return scenario_from_text(text, path, overrides, seed, cli=cli)


def _check_call(overrides: Any, seed: Any) -> None:
    """Refuse an ``overrides`` that is not a sequence of ``key=value`` strings (a lone string
    would be read character by character) and a ``seed`` that is not an integer, naming the
    argument, not the scenario file."""
    if not isinstance(overrides, list | tuple) or not all(isinstance(o, str) for o in overrides):
        raise ScenarioError(
            "load_scenario", "overrides",
            f"must be a list of 'key=value' strings, got {shown(overrides)}",
        )  # fmt: skip
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int | np.integer)):
        raise ScenarioError("load_scenario", "seed", f"must be an integer, got {shown(seed)}")


def scenario_from_text(
    text: str,
    path: Path,
    overrides: list[str] | tuple[str, ...] = (),
    seed: int | None = None,
    files: Mapping[str, bytes] | None = None,
    *,
    cli: bool = False,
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
    cli : bool
        Name ``--set`` and ``--seed`` in messages, not ``overrides`` and ``seed``.

    Returns
    -------
    Scenario
    """
    src = safe_text(str(path))
    try:
        data = read_toml(text.removeprefix("\ufeff"), src)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(src, "", f"invalid TOML: {exc}") from None
    except RecursionError:
        raise ScenarioError(src, "", f"invalid TOML: nested more than {MAX_DEPTH} deep") from None
    if nesting_depth(data) > MAX_DEPTH:
        raise ScenarioError(src, "", f"tables or arrays nested more than {MAX_DEPTH} deep")
    set_label, (seed_src, seed_key) = (
        ("--set", ("--seed", "")) if cli else ("overrides", ("load_scenario", "seed"))
    )
    in_file = copy.deepcopy(data) if overrides else data
    for item in overrides:
        parts, value = parse_override(item, set_label)
        node = data
        for part in parts[:-1]:
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise ScenarioError(set_label, ".".join(parts), f"'{part}' is not a table")
        node[parts[-1]] = value
    if seed is not None:
        if isinstance(seed, int | np.integer) and not 0 <= seed < 2**63:
            raise ScenarioError(
                seed_src, seed_key, f"must be an integer in [0, 2**63), got {shown(seed)}"
            )
        data["seed"] = int(seed) if isinstance(seed, np.integer) else seed  # TOML has int
    try:
        return _validated(data, path, files)
    except ScenarioError as exc:  # a value typed after --set is named against --set
        if exc.value is None and exc.key:
            exc.value = toml_value(in_file, exc.key)
        named = from_override(exc, overrides, set_label)
        if named is exc:
            raise
        raise named from None


def _validated(data: dict[str, Any], path: Path, files: Mapping[str, bytes] | None) -> Scenario:
    """The scenario of parsed (and overridden) TOML ``data`` (see :func:`scenario_from_text`)."""
    src = safe_text(str(path))
    check_keys(data, TOP_LEVEL, "", src, TABLE_KEYS)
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
        raise ScenarioError(src, "seed", f"must be an integer in [0, 2**63), got {shown(seed_v)}")
    tables = {k: bind(cls, data.get(k, {}), f"{k}.", src, TABLE_KEYS) for k, cls in TABLES.items()}
    m: MapConfig = tables["map"]
    occ, lattice, map_path = None, None, None
    if m.occupancy is not None and files is not None:
        with tempfile.TemporaryDirectory(prefix="antpath-task-") as tmp:
            base = materialise(Path(tmp), files)
            occ, lattice = read_occupancy(m, path, base, root=Path(tmp) / SHIPPED_ROOT)
    elif m.occupancy is not None:
        map_path = path.parent / m.occupancy
        occ, lattice = read_occupancy(m, path, path.parent)
    if m.bounds is not None:
        check_divides(m.bounds, m.grid, src)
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
        start = tuple(problem.node_xy(problem.end_node(problem.start)).tolist())
        clearance = max(m.safety_radius, m.threat_radius)
        check_start_clear(events, src, start, m.grid, clearance)  # type: ignore[arg-type]
        scenario = replace(scenario, events=events)
    return scenario
