"""A sweep's tasks: the grid of settings, the scenarios shipped as text, one task per seed.

A task is a pure function of (scenario text, overrides, seed): the scenario travels as its TOML
text plus the contents of every occupancy map it may reference (:class:`ScenarioSource`), so a
worker on another machine, which does not share this one's files, computes exactly what this
machine would. Every grid value is validated here, through the scenario loader, before any
task runs.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import tomllib
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from antpath.inputs import (
    MAX_MAP_BYTES,
    MAX_SCENARIO_BYTES,
    InputError,
    read_input,
    read_text_input,
)
from antpath.scenarios.config.loader import Scenario, load_scenario, resolve, scenario_from_text
from antpath.scenarios.config.toml_text import read_toml
from antpath.scenarios.errors import ScenarioError

#: Scenario keys a grid may not sweep: the seed is swept by ``--seeds``.
RESERVED = ("seed",)
#: Most tasks one sweep may list (each is validated, journalled and stored as a row; a
#: million plans of even the smallest scenario take days on one machine).
MAX_TASKS = 1_000_000


@dataclass(frozen=True)
class GridAxis:
    """One ``--grid KEY=v1,v2,...``.

    Attributes
    ----------
    key : str
        Dotted scenario key, e.g. ``planner.gamma``.
    raw : tuple of str
        Each value as typed (TOML, as for ``--set``).
    values : tuple
        Each value as the loader reads it (number, bool, string, list).
    option : str
        The option that gave it (``--grid``, or ``--algorithms`` for ``planner.algorithm``),
        named by errors about its values.
    """

    key: str
    raw: tuple[str, ...]
    values: tuple[Any, ...]
    option: str = "--grid"


@dataclass(frozen=True)
class ScenarioSource:
    """A scenario as a worker needs it: its text and the maps it references.

    Attributes
    ----------
    name : str
        The scenario's ``name`` (the table's ``scenario`` column).
    path : str
        The file on the submitting machine (names the scenario in messages only).
    text : str
        The TOML text.
    maps : tuple of (str, bytes)
        ``(path relative to the scenario's folder, file contents)`` for every occupancy file
        any task uses (a map YAML and its image both).
    digest : str
        sha256 of the text and the maps (part of every task key).
    """

    name: str
    path: str
    text: str
    maps: tuple[tuple[str, bytes], ...]
    digest: str

    def load(self, overrides: Sequence[str], seed: int) -> Scenario:
        """The validated scenario of one task (no file is read)."""
        return scenario_from_text(
            self.text, Path(self.path), tuple(overrides), seed, files=dict(self.maps), cli=True
        )


@dataclass(frozen=True)
class Task:
    """One task of a sweep.

    Attributes
    ----------
    index : int
        Position in the sweep (scenario, grid combination, seed); the table is sorted by it.
    key : str
        Content hash of (scenario, overrides, seed, ``simulate``, antpath sources): a finished
        task with this key is not run again when a sweep resumes.
    scenario : str
        Name of its :class:`ScenarioSource`.
    settings : tuple of (str, object)
        The swept keys and this task's values.
    overrides : tuple of str
        ``key=value`` strings handed to the loader.
    seed : int
        The scenario seed of this task.
    simulate : bool
        Drive the robot along the plan (``--run``) as well as plan.
    """

    index: int
    key: str
    scenario: str
    settings: tuple[tuple[str, Any], ...]
    overrides: tuple[str, ...]
    seed: int
    simulate: bool


def split_values(text: str) -> list[str]:
    """Split ``v1,v2,...`` at the commas outside brackets and quotes (``[0, 0],[2, 4]``)."""
    out, depth, quote, cur = [], 0, "", []
    for ch in text:
        if quote:
            quote = "" if ch == quote else quote
        elif ch in "\"'":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        elif ch == "," and depth == 0:
            out.append("".join(cur).strip())
            cur = []
            continue
        cur.append(ch)
    out.append("".join(cur).strip())
    return out


def _value(raw: str, option: str, key: str) -> Any:
    """A value as ``--set`` reads it: TOML, else the text itself."""
    try:
        return read_toml(f"v = {raw}", option, key)["v"]
    except tomllib.TOMLDecodeError:
        return raw


def parse_grid(items: Sequence[str], algorithms: str | None = None) -> tuple[GridAxis, ...]:
    """The axes of ``--grid KEY=v1,v2`` options (and ``--algorithms a,b``), checked for form.

    Raises
    ------
    ScenarioError
        Naming ``--grid`` and the key: no ``=``, an empty value, a repeated key or value, or a
        reserved key. Whether keys and values are valid is checked by :func:`build_tasks`.
    """
    axes: list[GridAxis] = []
    pairs = [("--grid", item) for item in items]
    if algorithms is not None:
        pairs.append(("--algorithms", f"planner.algorithm={algorithms}"))
    for option, item in pairs:
        if "=" not in item:
            raise ScenarioError(option, item, "expected KEY=v1,v2,... e.g. planner.gamma=0.25,1")
        key, text = (s.strip() for s in item.split("=", 1))
        if not key or any(not part for part in key.split(".")):
            raise ScenarioError(option, key, "expected a dotted key such as planner.gamma")
        if key in RESERVED:
            raise ScenarioError(option, key, "is swept by --seeds N, not by --grid")
        if any(a.key == key for a in axes):
            what = "give it once" if option == "--grid" else "use --algorithms or --grid, not both"
            raise ScenarioError(option, key, f"is swept twice; {what}")
        raw = split_values(text)
        if any(not r for r in raw):
            raise ScenarioError(option, key, f"has an empty value in {text!r}")
        values = tuple(_value(r, option, key) for r in raw)
        canon = [json.dumps(v, sort_keys=True) for v in values]
        if len(set(canon)) != len(canon):
            raise ScenarioError(option, key, f"repeats a value in {text!r}")
        axes.append(GridAxis(key, tuple(raw), values, option))
    return tuple(axes)


def combinations(axes: Sequence[GridAxis]) -> list[tuple[int, ...]]:
    """Index tuples of every combination of the axes' values (the first axis varies slowest)."""
    return list(itertools.product(*(range(len(a.raw)) for a in axes)))


def _validate(
    path: Path, axes: Sequence[GridAxis], combo: tuple[int, ...], fixed: Sequence[str]
) -> Scenario:
    """Load one combination; an error about a swept key is reported against ``--grid``."""
    overrides = [f"{a.key}={a.raw[i]}" for a, i in zip(axes, combo, strict=True)]
    try:
        return load_scenario(path, [*fixed, *overrides], cli=True)
    except ScenarioError as exc:
        axis = next((a for a in axes if _names(exc.key, a.key)), None)
        if axis is None:
            if any(_names(exc.key, f.split("=", 1)[0].strip()) for f in fixed):
                raise ScenarioError("--set", exc.key, exc.message) from None
            if not overrides:
                raise
            # the scenario loads without the grid (checked first): this combination is at fault
            raise ScenarioError(
                "--grid", exc.key, f"{exc.message} (with {', '.join(overrides)})"
            ) from None
        others = [o for o in overrides if not o.startswith(f"{axis.key}=")]
        where = f" (with {', '.join(others)})" if others else ""
        raise ScenarioError(axis.option, exc.key, f"{exc.message}{where}") from None


def _names(error_key: str, key: str) -> bool:
    """True when an error about ``error_key`` is about the override of ``key``."""
    if not error_key:
        return False
    return error_key == key or key.startswith(error_key + ".") or error_key.startswith(key + ".")


def read_source(name: str, path: Path, occupancies: Sequence[str]) -> ScenarioSource:
    """Read a scenario file and the occupancy maps its tasks use, as a :class:`ScenarioSource`."""
    try:  # the bounded reader, as the loader's (the file may have changed since)
        text = read_text_input(path, MAX_SCENARIO_BYTES, "scenario file")
    except InputError as exc:
        raise ScenarioError(str(path), "", str(exc)) from None
    maps: dict[str, bytes] = {}
    for occ in sorted(set(occupancies)):
        try:
            for rel in referenced_files(path.parent, occ):
                maps[rel] = read_input(path.parent / rel, limit=MAX_MAP_BYTES, what="map file")
        except (OSError, InputError) as exc:  # pragma: no cover - the loader read it
            raise ScenarioError(str(path), "map.occupancy", f"cannot read {occ} ({exc})") from None
    h = hashlib.sha256(text.encode())
    for rel, content in sorted(maps.items()):
        h.update(b"\0" + rel.encode() + b"\0" + content)
    return ScenarioSource(name, str(path), text, tuple(sorted(maps.items())), h.hexdigest())


def referenced_files(folder: Path, occupancy: str) -> list[str]:
    """The files a ``map.occupancy`` value needs, relative to the scenario's ``folder``.

    Parameters
    ----------
    folder : pathlib.Path
        The scenario's folder.
    occupancy : str
        The ``map.occupancy`` value.

    Returns
    -------
    list of str
        The occupancy file and, for a map_server YAML, the image it names (an absolute path
        as it is: it is shipped too, and read below the worker's stand-in for ``/``).
    """
    out = [occupancy]
    if Path(occupancy).suffix.lower() in (".yaml", ".yml"):
        import yaml

        meta = yaml.safe_load(read_input(folder / occupancy, limit=MAX_MAP_BYTES, what="map"))
        if isinstance(meta, dict) and isinstance(meta.get("image"), str):
            image = Path(meta["image"])
            out.append(str(image if image.is_absolute() else Path(occupancy).parent / image))
    return out


def task_key(
    source: ScenarioSource, overrides: Sequence[str], seed: int, simulate: bool, code: str
) -> str:
    """The content hash that identifies a task's result (see :class:`Task`).

    ``code`` is :func:`antpath._numba.source_key` (version and source hash): results of other
    code are never reused.
    """
    blob = json.dumps([source.digest, list(overrides), seed, simulate, code])
    return hashlib.sha256(blob.encode()).hexdigest()[:20]


def build_tasks(
    scenarios: Sequence[str],
    axes: Sequence[GridAxis],
    seeds: int,
    *,
    first_seed: int = 0,
    simulate: bool = False,
    fixed: Sequence[str] = (),
    progress: Callable[[float, float], None] | None = None,
) -> tuple[dict[str, ScenarioSource], list[Task]]:
    """Validate every combination through the loader and list the tasks.

    Parameters
    ----------
    scenarios : sequence of str
        Scenario files or bundled names.
    axes : sequence of GridAxis
        The swept keys.
    seeds : int
        Seeds per combination: ``first_seed, ..., first_seed + seeds - 1``.
    first_seed : int
        The first seed.
    simulate : bool
        Drive the robot as well as plan.
    fixed : sequence of str
        ``key=value`` overrides of every task (``--set``), applied before the grid's.
    progress : callable, optional
        ``progress(validated, combinations)``: combinations (of every scenario) validated so
        far, after each one (about 0.6 ms each: 10 minutes for a million).

    Returns
    -------
    sources : dict of str to ScenarioSource
        By scenario name.
    tasks : list of Task
        Ordered by scenario, combination (first axis slowest), seed.

    Raises
    ------
    ScenarioError
        Bad key or value (named against ``--grid``), a bad scenario, or bad ``--seeds``.
    """
    if seeds < 1:
        raise ScenarioError("--seeds", "", f"must be >= 1, got {seeds}")
    if not 0 <= first_seed or first_seed + seeds > 2**63:
        raise ScenarioError("--first-seed", "", f"seeds must lie in [0, 2**63), got {first_seed}")
    settings = math.prod(len(a.raw) for a in axes)
    n_tasks = len(scenarios) * settings * seeds
    if n_tasks > MAX_TASKS:
        raise ScenarioError(
            "--seeds" if len(scenarios) * seeds > MAX_TASKS else "--grid",
            "",
            f"{len(scenarios)} scenario(s) x {settings:,} setting(s) x {seeds:,} seed(s) = "
            f"{n_tasks:,} tasks, more than the limit of {MAX_TASKS:,}; lower --seeds, sweep "
            "fewer values or split the sweep",
        )
    from antpath._numba import source_key

    code = source_key()
    combos = combinations(axes)
    sources: dict[str, ScenarioSource] = {}
    tasks: list[Task] = []
    total, done = len(scenarios) * len(combos), 0
    for name in scenarios:
        path = resolve(name)
        base = _validate(path, (), (), fixed)  # the scenario itself, before any grid value
        occupancies = []
        for combo in combos:
            occ = _validate(path, axes, combo, fixed).map.occupancy
            if occ is not None:
                occupancies.append(occ)
            done += 1
            if progress is not None:
                progress(done, total)
        source = read_source(base.name, path, occupancies)
        if source.name in sources:
            raise ScenarioError(name, "name", f"two scenarios are named {source.name!r}")
        sources[source.name] = source
        for combo in combos:
            settings = tuple((a.key, a.values[i]) for a, i in zip(axes, combo, strict=True))
            grid = [f"{a.key}={a.raw[i]}" for a, i in zip(axes, combo, strict=True)]
            overrides = (*fixed, *grid)
            for seed in range(first_seed, first_seed + seeds):
                key = task_key(source, overrides, seed, simulate, code)
                tasks.append(
                    Task(len(tasks), key, source.name, settings, overrides, seed, simulate)
                )
    return sources, tasks
