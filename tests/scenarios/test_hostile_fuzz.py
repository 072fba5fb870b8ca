"""Fuzz every numeric scenario key (issue 25, "Done when"): no traceback, no crash, no hang.

Every key whose type is a number (int, float, optional or inside a fixed list of numbers),
enumerated from the configuration dataclasses as the key table of docs/scenarios.md is, gets each of
0, the smallest subnormal, 1e300, -1, inf, nan and 2**63 through ``--set`` (the ``[[events]]``
keys through a scenario file). The cases of one test run one after another in a single child
process bounded in time and address space (``RLIMIT_AS``, see :mod:`hostile`), through the
command's own entry point ``antpath.scenarios.cli.main.main``: each must end with an exit code of
the command (bad input 2, no path 3, for ``run`` also not reached 5 or contact 6), at most 3
lines on stderr and no traceback; the child itself must write nothing to stderr. The same
for ``plot --run`` with a damaged run JSON (every block, every value it reads) or trajectory
CSV, and for ``antpath baseline`` with every value of a baseline file damaged.
"""

from __future__ import annotations

import copy
import dataclasses
import json
import math
import subprocess
import sys
import tomllib
import types
import typing
from pathlib import Path

import pytest
from hostile import TIMEOUT, _env, _limits, probe_kernel
from test_bad_input import BASE

from antpath.scenarios.config.loader import ARRAYS, TABLES

#: The values each numeric key gets, as TOML.
VALUES = ("0", "5e-324", "1e300", "-1", "inf", "nan", str(2**63))
#: Exit codes a case may end with: success, bad input, no path; a drive may also miss the goal
#: or touch a wall (5, 6) when a value is accepted that makes the robot too slow or too weak.
CODES = {"plan": {0, 2, 3}, "run": {0, 2, 3, 5, 6}}
#: The other keys of the event a ``[[events]]`` key is fuzzed in (one action an event).
EVENT_BASE: dict[str, dict[str, typing.Any]] = {
    "time": {"add_threat": [5, 5]},
    "add_threat": {"time": 1},
    "remove_threat": {"time": 1},
    "detect_range": {"time": 1, "add_threat": [5, 5]},
    "block": {"time": 1},
}
#: Lists of numbers that have no value in BASE nor a default: a value of the right length.
LIST_BASE = {"map.origin": [0, 0], "events.add_threat": [5, 5], "events.block": [4, 4, 6, 6]}

_CHILD = """
import contextlib, io, json, sys, time, traceback
from pathlib import Path
from antpath.scenarios.cli.main import main

for argv, files in json.loads(Path(sys.argv[1]).read_text()):
    for name, text in files.items():
        Path(name).write_text(text)
    err, out = io.StringIO(), io.StringIO()
    t0 = time.perf_counter()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        try:
            code = main(argv)
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else repr(exc.code)
        except BaseException:
            code = "traceback"
            traceback.print_exc(file=err)
    last = out.getvalue().strip().splitlines()[-8:]
    print(json.dumps([argv, code, err.getvalue(), time.perf_counter() - t0, last]), flush=True)
"""


def _numeric(tp: typing.Any) -> int:
    """How many numbers a value of annotation ``tp`` holds before its first list (0: none)."""
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        return max(_numeric(a) for a in typing.get_args(tp) if a is not type(None))
    if tp in (int, float):
        return 1
    if origin is tuple:
        return 1 if all(_numeric(a) for a in typing.get_args(tp) if a is not Ellipsis) else 0
    return 0


def numeric_keys(tables: dict[str, type]) -> dict[str, typing.Any]:
    """Every numeric key of ``tables`` (dotted) and its base value: None for a scalar, else the
    list whose first number the fuzzed value replaces."""
    base = tomllib.loads(BASE)
    keys: dict[str, typing.Any] = {}
    for table, cls in tables.items():
        hints = typing.get_type_hints(cls)
        for f in dataclasses.fields(cls):
            if not f.init or not _numeric(hints[f.name]):
                continue
            key = f"{table}.{f.name}"
            if typing.get_origin(hints[f.name]) is tuple or (
                typing.get_origin(hints[f.name]) in (typing.Union, types.UnionType)
                and any(typing.get_origin(a) is tuple for a in typing.get_args(hints[f.name]))
            ):
                given = base.get(table, {}).get(f.name, f.default)
                keys[key] = list(given) if isinstance(given, tuple | list) else LIST_BASE[key]
            else:
                keys[key] = None
    return keys


def _toml(value: typing.Any, first: str) -> str:
    """``value`` as TOML with its first number replaced by the TOML text ``first``."""
    done = False

    def text(v: typing.Any) -> str:
        nonlocal done
        if isinstance(v, list):
            return "[" + ", ".join(text(x) for x in v) + "]"
        if done:
            return json.dumps(v)
        done = True
        return first

    return text(value)


def cases(command: str, tables: tuple[str, ...]) -> list[tuple[list[str], dict[str, str]]]:
    """(argv, files to write first) of every numeric key of ``tables`` and every value."""
    extra = ["--no-record", "--out", "o"] if command == "run" else []
    out = []
    chosen = {t: c for t, c in TABLES.items() if t in tables}
    keys = {"seed": None, **numeric_keys(chosen)} if "seed" in tables else numeric_keys(chosen)
    for key, base in keys.items():
        for v in VALUES:
            value = v if base is None else _toml(base, v)
            out.append(([command, "s.toml", "--set", f"{key}={value}", *extra], {"s.toml": BASE}))
    if "events" in tables:
        for key, base in numeric_keys(ARRAYS).items():
            name = key.split(".", 1)[1]
            for v in VALUES:
                entry = {k: json.dumps(x) for k, x in EVENT_BASE[name].items()}  # TOML too
                entry[name] = v if base is None else _toml(base, v)
                lines = [f"{k} = {x}" for k, x in entry.items()]
                text = BASE + "\n[[events]]\n" + "\n".join(lines) + "\n"
                out.append(([command, "e.toml", *extra], {"e.toml": text}))
    return out


def fuzz(tmp_path: Path, command: str, tables: tuple[str, ...], timeout: float) -> list:
    """Run the cases of ``command`` on ``tables`` in one bounded child (see :func:`run_cases`)."""
    return run_cases(tmp_path, cases(command, tables), CODES[command], timeout)


def run_cases(
    tmp_path: Path, todo: list, codes: set[int], timeout: float, setup: str = ""
) -> list[tuple[list[str], typing.Any, str, float, list[str]]]:
    """Run ``todo`` ((argv, files to write first) each) in one bounded child in ``tmp_path``,
    after the Python source ``setup``; assert each ended with one of ``codes``, at most 3
    stderr lines and no traceback. Returns the cases' ``[argv, exit code, stderr, seconds,
    [last 8 lines of stdout]]``."""
    (tmp_path / "cases.json").write_text(json.dumps(todo))
    try:
        proc = subprocess.run(
            [sys.executable, "-c", setup + _CHILD, "cases.json"],
            cwd=tmp_path, capture_output=True, text=True, timeout=timeout,
            preexec_fn=_limits(), env=_env(), check=False,
        )  # fmt: skip
        stdout, stderr, code = proc.stdout, proc.stderr, proc.returncode
    except subprocess.TimeoutExpired as exc:
        stdout = exc.stdout.decode() if isinstance(exc.stdout, bytes) else exc.stdout or ""
        stderr, code = "timed out", None
    done = [json.loads(line) for line in stdout.splitlines()]
    if len(done) < len(todo) or code != 0:
        pytest.fail(f"the child ended ({code}, {stderr[-1500:]}) in case {todo[len(done)][0]}")
    assert stderr == ""
    bad = [
        (argv[1:4], code, err[-400:])
        for argv, code, err, *_ in done
        if code not in codes or "Traceback" in err or len(err.strip().splitlines()) > 3
    ]
    assert not bad, bad
    return done


ALL = ("seed", *TABLES, "events")


def test_every_numeric_key_with_plan(tmp_path: Path) -> None:
    # 588 cases in a few seconds: most are refused before any work, the rest plan BASE
    done = fuzz(tmp_path, "plan", ALL, TIMEOUT)
    assert len(done) >= 7 * 80
    # BASE is valid: a refusal of a --set case is the override's, and says so (a check across
    # keys named 's.toml: planner.tau0' for --set planner.tau_min=0, and 'controller.wheel_kp'
    # for --set controller.wheel_ki=5e-324)
    misnamed = [
        (argv[3], err)
        for argv, code, err, *_ in done
        if "--set" in argv and code == 2 and not err.startswith("antpath: error: --set: ")
    ]
    assert not misnamed, misnamed


def test_the_robot_s_keys_with_run(tmp_path: Path) -> None:
    assert len(fuzz(tmp_path, "run", ("robot",), TIMEOUT)) >= 7 * 15


@pytest.mark.slow
def test_every_numeric_key_with_run(tmp_path: Path) -> None:
    assert len(fuzz(tmp_path, "run", ALL, 5 * TIMEOUT)) >= 7 * 80


def test_every_numeric_key_is_fuzzed() -> None:
    keys = {"seed", *numeric_keys(TABLES), *numeric_keys(ARRAYS)}
    # a new numeric key joins by itself; these are a sample the enumeration must find
    for key in ("map.grid", "map.start", "map.threats", "planner.ants", "robot.mass",
                "sensing.latency", "faults.push_force", "events.time", "events.block"):  # fmt: skip
        assert key in keys
    assert {k.split(".", 1)[1] for k in numeric_keys(ARRAYS)} <= set(EVENT_BASE)
    assert "map.occupancy" not in keys and "controller.corners" not in keys


# ---- plot --run: a damaged run JSON or trajectory CSV --------------------------------

#: What a damaged JSON value or CSV cell becomes (JSON; NaN and Infinity as Python writes them).
JUNK = (0, 5e-324, 1e300, -1, math.inf, math.nan, 2**63, "abc", None, {}, [], True)
#: Where in the run JSON: every block, and every value ``plot --run`` reads.
JSON_PATHS = (
    (), ("scenario",), ("files",), ("tracking",), ("plan",), ("grid",),
    ("scenario", "name"), ("scenario", "seed"), ("scenario", "settings_sha256"),
    ("files", "trajectory_csv"), ("tracking", "rms_m"), ("tracking", "final_error_m"),
    ("tracking", "reached_goal"), ("plan", "waypoints"), ("plan", "waypoints", 0),
    ("plan", "waypoints", 0, 0),
)  # fmt: skip


def _damaged(data: typing.Any, where: tuple, value: typing.Any) -> typing.Any:
    """A copy of JSON ``data`` with the value at path ``where`` replaced by ``value``."""
    if not where:
        return value
    out = copy.deepcopy(data)
    node = out
    for step in where[:-1]:
        node = node[step]
    node[where[-1]] = value
    return out


@pytest.mark.slow
def test_plot_run_of_a_damaged_run_json_or_csv(tmp_path: Path) -> None:
    from hostile import antpath, assert_clean, scenario_file

    scenario_file(tmp_path)
    assert_clean(antpath(tmp_path, "run", "s.toml", "--no-record", "--out", "r"), 0)
    data = json.loads((tmp_path / "r" / "t.json").read_text())
    rows = (tmp_path / "r" / "t_trajectory.csv").read_text().splitlines()
    argv = ["plot", "s.toml", "--run", "r/t.json", "--out", "p.png"]
    todo = [
        (argv, {"r/t.json": json.dumps(_damaged(data, where, v))})
        for where in JSON_PATHS
        for v in JUNK
    ]
    own = {"r/t.json": json.dumps(data)}
    for v in JUNK:  # a cell of the second row, the whole second row, every row after it
        cell = json.dumps(v) if not isinstance(v, str) else v
        second = rows[1].split(",")
        for changed in ([second[0], cell, *second[2:]], [cell] * len(second)):
            csv = "\n".join([rows[0], ",".join(changed), *rows[2:]]) + "\n"
            todo.append((argv, {**own, "r/t_trajectory.csv": csv}))
    todo += [(argv, {**own, "r/t_trajectory.csv": text}) for text in ("", rows[0] + "\n", "\n")]
    # 219 cases: a refusal is quick, an accepted one draws the figure (about 1 s)
    done = run_cases(tmp_path, todo, {0, 2}, 5 * TIMEOUT)
    assert sum(code == 2 for _, code, *_ in done) > len(done) // 2
    # a tracking figure the title shows is a distance: -1, inf, nan, 1e300 were drawn as
    # 'cross-track RMS -1000.00 mm', 'inf mm', 'nan mm'
    for key in ("rms_m", "final_error_m"):
        for v in (-1, math.inf, math.nan, 1e300, 2**63, "abc", {}, [], True):
            code, err = next(
                (c, e) for (_, f), (_, c, e, *_) in zip(todo, done, strict=True)
                if f["r/t.json"] == json.dumps(_damaged(data, ("tracking", key), v))
            )  # fmt: skip
            assert code == 2 and "must be null or metres in [0, 1e+09]" in err, (key, v, err)


# ---- antpath baseline: a damaged baseline file ----------------------------------------

#: The baseline command with its folder in the child's cwd and the run measured only once
#: (what is fuzzed is the file: it is read and checked before every run).
_BASELINE_SETUP = """
import copy
from pathlib import Path
from antpath.scenarios.report import baseline
folder = Path("baselines").resolve()
baseline.baselines_dir = lambda: folder
measured = {}
def measure(scenario, real=baseline.measure):
    if "m" not in measured:
        measured["m"] = real(scenario)
    return copy.deepcopy(measured["m"])
baseline.measure = measure
"""


def _leaves(data: typing.Any, where: tuple = ()) -> list[tuple]:
    """Paths of every value of JSON ``data``, blocks included (a list: its first item)."""
    out = [where]
    if isinstance(data, dict):
        for k, v in data.items():
            out += _leaves(v, (*where, k))
    elif isinstance(data, list) and data:
        out += _leaves(data[0], (*where, 0))
    return out


def test_baseline_of_a_damaged_file(tmp_path: Path) -> None:
    from antpath.scenarios.report.baseline import baselines_dir

    name = "paper_table1-seed1.json"
    good = json.loads((baselines_dir() / name).read_text())
    (tmp_path / "baselines").mkdir()
    todo = [
        (["baseline", "paper_table1"], {f"baselines/{name}": json.dumps(_damaged(good, w, v))})
        for w in _leaves(good)
        for v in JUNK
    ]
    todo.append((["baseline", "paper_table1"], {f"baselines/{name}": json.dumps(good)}))
    # 349 cases in about 9 s, one run of paper_table1; a regression is exit 4
    done = run_cases(tmp_path, todo, {0, 2, 4}, 5 * TIMEOUT, setup=_BASELINE_SETUP)
    assert done[-1][1] == 0  # the file itself passes


# ---- antpath sweep: a damaged journal -------------------------------------------------


def test_sweep_resumed_from_a_damaged_journal(tmp_path: Path) -> None:
    from hostile import antpath, assert_clean, scenario_file

    scenario_file(tmp_path)
    argv = ["sweep", "s.toml", "--grid", "cost.weight=0.1,0.5", "--seeds", "1"]
    argv += ["--set", "planner.iterations=2", "--scheduler", "in-process", "--out", "o"]
    argv += ["--no-figures"]
    assert_clean(antpath(tmp_path, *argv), 0)
    name = "o/results.journal.jsonl"
    first, *rest = (tmp_path / name).read_text().splitlines()
    row = json.loads(first)
    lines = [json.dumps(_damaged(row, (k,), v)) for k in row for v in JUNK]
    lines += [json.dumps(v) for v in JUNK] + [first[: len(first) // 2], "\0" * 10, "{", first]
    todo = [(argv, {name: "\n".join([line, *rest]) + "\n"}) for line in lines]
    # 232 cases in a few seconds: a row that is not a result is run again, never reused
    done = run_cases(tmp_path, todo, {0}, TIMEOUT)
    assert not [err for _, _, err, *_ in done if err]  # the sweep says nothing on stderr
    ran = {line: "\n".join(last) for line, (*_, last) in zip(lines, done, strict=True)}
    reused = {
        k: [v for v in JUNK if "0 run now in " in ran[json.dumps(_damaged(row, (k,), v))]]
        for k in row
    }
    # what a task can give: 0 and nulls for most figures, a tiny or huge cost, a -1 iteration;
    # a solved row without its cost or length and a fraction above 1 were reused
    figure, fraction = (0, 5e-324, 1e300), (0, 5e-324, None)
    expected = {"key": (), "status": (), "best_iteration": (0, -1, None)}
    for keys, values in (
        (("error", "message", "host"), ("abc", None)),
        (("cost", "length"), figure),
        (("threat_cost", "optimal_cost", "gap", "plan_s", "compute_s", "cpu_s"), (*figure, None)),
        (("arrival_rate", "walked_fraction"), fraction),
        (("path_nodes", "ant_steps"), (0, None)),
    ):
        expected.update({k: values for k in keys})
    assert {k: tuple(v) for k, v in reused.items()} == expected
    assert ": 1 run now in " in ran["{"] and ": 1 run now in " in ran["\0" * 10]
    assert "0 run now in " in ran[first] and "2 from the journal" in ran[first]


# ---- damaged kernel caches -------------------------------------------------------------

#: Ways a crash, a full disk, another program or a hand edit leaves a kernel's cache files.
CACHE_DAMAGE = (
    "nbc-empty", "nbc-1-byte", "nbc-40-bytes", "nbc-half", "nbc-random", "nbc-other-pickle",
    "nbc-folder", "nbi-empty", "nbi-half", "nbi-random", "nbi-other-pickle", "nbi-folder",
    "nbi-gone", "nbc-gone", "both-random",
)  # fmt: skip


def _damage(path: Path, how: str) -> None:
    import os
    import pickle
    import shutil

    data = path.read_bytes()
    if how == "empty":
        path.write_bytes(b"")
    elif how == "1-byte":
        path.write_bytes(data[:1])
    elif how == "40-bytes":
        path.write_bytes(data[:40])
    elif how == "half":
        path.write_bytes(data[: len(data) // 2])
    elif how == "random":
        path.write_bytes(os.urandom(max(64, len(data))))
    elif how == "other-pickle":
        path.write_bytes(pickle.dumps({"not": "a kernel"}))
    elif how == "folder":
        path.unlink()
        path.mkdir()
        (path / "x").write_text("x")
    elif how == "gone":
        path.unlink()
    else:  # pragma: no cover - a new kind without its damage
        shutil.rmtree(path)
        raise AssertionError(how)


@pytest.mark.slow
@pytest.mark.parametrize("damage", CACHE_DAMAGE)
def test_a_kernel_cache_damaged_in_any_way_is_compiled_again(tmp_path: Path, damage: str) -> None:
    """Every damage: the kernel still answers, at most a line on stderr, no traceback, and the
    run after it finds the cache whole (loaded, silent) with no temporary file left."""
    cache = tmp_path / "cache"
    first = probe_kernel(tmp_path, cache)
    assert first.returncode == 0 and first.stdout.strip() == "42.0", first.stderr[-2000:]
    (nbi,) = cache.rglob("*.nbi")
    (nbc,) = cache.rglob("*.nbc")
    which, how = damage.split("-", 1)
    for path in {"nbi": [nbi], "nbc": [nbc], "both": [nbi, nbc]}[which]:
        _damage(path, how)
    again = probe_kernel(tmp_path, cache)
    assert again.returncode == 0 and again.stdout.strip() == "42.0", again.stderr[-2000:]
    assert "Traceback" not in again.stderr and len(again.stderr.strip().splitlines()) <= 1
    third = probe_kernel(tmp_path, cache)
    assert third.returncode == 0 and third.stdout.strip() == "42.0", third.stderr[-2000:]
    assert third.stderr == "", third.stderr
    assert not [p for p in cache.rglob("*") if ".tmp." in p.name]
