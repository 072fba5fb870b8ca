"""A new user's first hour (issue 25, "The first hour"): messages that point the way.

A key in the wrong table is pointed to the right one, a huge key is clipped, and the other
notes of that list; the CLI cases run in a bounded child (see :mod:`hostile`).
"""

from __future__ import annotations

from pathlib import Path

import pytest
from hostile import antpath, assert_clean, scenario_file
from test_bad_input import BASE

from antpath.scenarios.config.loader import load_scenario
from antpath.scenarios.errors import ScenarioError


@pytest.mark.parametrize(
    ("override", "hint"),
    [
        ("weight=0.9", "did you mean 'cost.weight'?"),
        ("planner.weight=0.9", "did you mean 'cost.weight'?"),
        ("mass=20", "did you mean 'robot.mass'?"),
    ],
)
def test_a_key_in_the_wrong_table_is_pointed_to_its_own(
    tmp_path: Path, override: str, hint: str
) -> None:
    with pytest.raises(ScenarioError, match="unknown key") as err:
        load_scenario(scenario_file(tmp_path), [override])
    assert hint in str(err.value)


@pytest.mark.parametrize("where", ["top", "table"])
def test_a_huge_unknown_key_is_clipped(tmp_path: Path, where: str) -> None:
    key = "b" * 3_000_000  # 3 MB of key in a scenario file (4 MiB allowed): echoed whole
    text = f"{key} = 1\n{BASE}" if where == "top" else BASE.replace("[cost]", f"[cost]\n{key} = 1")
    scenario_file(tmp_path, text)
    proc = antpath(tmp_path, "plan", "s.toml")
    assert_clean(proc, 2, "s.toml", "unknown key", "characters)")
    assert len(proc.stderr) < 1000 and "bbbbbbbbbb..." in proc.stderr


def test_dir_of_the_package_lists_its_api_not_its_imports() -> None:
    import antpath

    assert dir(antpath) == ["__version__", "load_scenario", "plan", "run"]


def test_plan_says_once_that_events_apply_in_run_only(tmp_path: Path) -> None:
    event = "\n[[events]]\ntime = 2.0\nadd_threat = [5, 15]\n"
    scenario_file(tmp_path, BASE + event + event.replace("2.0", "4.0"))
    proc = antpath(tmp_path, "plan", "s.toml")
    assert_clean(proc, 0, "s.toml: events: 2 events", "apply in `antpath run` only")
    assert len(proc.stderr.splitlines()) == 1
    assert "solved" in proc.stdout


@pytest.mark.slow
def test_a_large_map_file_with_a_resolution_is_planned_like_the_same_image(
    tmp_path: Path,
) -> None:
    import json

    import numpy as np
    from PIL import Image

    # 3,000 x 3,000 cells (the case), over the one-node-a-cell limit (max_nodes(), 8.4 M
    # since the budget counts 512 bytes a node), at 0.05 m on a 1 m grid: 150 x 150 nodes. The
    # .map was refused from its header; the same PNG was accepted.
    from antpath.planner.problem import max_nodes

    n = 3000
    assert n * n > max_nodes()  # else this test would not test the limit
    free = np.ones((n, n), dtype=bool)
    free[n // 2, 100 : n - 100] = False  # a wall across the middle, open at both ends
    rows = ["".join(".@"[int(not f)] for f in row) for row in free]
    (tmp_path / "m.map").write_text(f"type octile\nheight {n}\nwidth {n}\nmap\n" + "\n".join(rows))
    Image.fromarray(np.where(free, 255, 0).astype(np.uint8), "L").save(tmp_path / "m.png")
    costs = []
    for name in ("m.map", "m.png"):
        text = f'[map]\noccupancy = "{name}"\nresolution = 0.05\ngrid = 1.0\n'
        text += "start = [2, 2]\ngoal = [100, 100]\n[planner]\nants = 4\niterations = 5\n"
        scenario_file(tmp_path, text, "big.toml")
        proc = antpath(tmp_path, "plan", "big.toml", "--json", f"{name}.json")
        assert_clean(proc, 0)
        costs.append(json.loads((tmp_path / f"{name}.json").read_text())["plan"]["cost"])
    assert costs[0] == costs[1]


@pytest.mark.parametrize(
    ("grid", "needle"),
    [
        (".....\n.....\n.....\n", "header says height 4, found 3 rows"),  # was '18 characters'
        (".....\n.....\n.....\n...\n", "line 8: expected 5 characters, found 3"),  # '22 char.'
        (".....\r\n.....\r\n.....\r\n", "header says height 4, found 3 rows"),
    ],
)
def test_a_map_file_short_of_rows_counts_rows(grid: str, needle: str) -> None:
    from antpath.planner import MapFormatError
    from antpath.planner.maps.movingai import parse_map

    with pytest.raises(MapFormatError, match=needle):
        parse_map(f"type octile\nheight 4\nwidth 5\nmap\n{grid}", "m.map", max_cells=10**6)


def _sweep_rows(weights: tuple[float, ...], gap: float = 0.0) -> list[dict]:
    """Sweep table rows of one scenario over ``cost.weight``, two seeds each, all solved."""
    return [
        {"scenario": "t", "cost.weight": w, "seed": seed, "status": "solved", "compute_s": 0.1,
         "gap": gap * i, "arrival_rate": 1.0, "cost": 30 * (1 - w), "length": 30.0 + seed,
         "threat_cost": 0.07, "track_rms_m": 4e-4}
        for i, w in enumerate(weights)
        for seed in (1, 2)
    ]  # fmt: skip


def test_a_sweep_where_every_setting_ties_names_no_best_setting() -> None:
    from antpath.scenarios.sweep.summary import markdown, summarize

    # each weight has its own optimum (gap 0 everywhere): 0.3 was called the best of three
    tied = markdown(summarize(_sweep_rows((0.3, 0.5, 0.9)), ["cost.weight"]), ["cost.weight"])
    assert "no best setting for t: all 3 tie" in tied and "best for t" not in tied
    ranked = markdown(summarize(_sweep_rows((0.3, 0.5), 0.01), ["cost.weight"]), ["cost.weight"])
    assert "best for t: cost.weight=0.3: solved 2/2" in ranked


def test_sweep_summary_columns_and_figure_name_their_units() -> None:
    from antpath.scenarios.sweep.figures import plot_key
    from antpath.scenarios.sweep.summary import csv_text, summarize

    rows = _sweep_rows((0.3, 0.9))
    head = csv_text(summarize(rows, ["cost.weight"]), ["cost.weight"]).splitlines()[0].split(",")
    assert "track_rms_median_mm" in head and "track_rms_m_median_mm" not in head
    assert {"cost_median_eq1", "length_median_m", "threat_cost_median_per_m3"} <= set(head)
    labels = [ax.get_ylabel() for ax in plot_key(rows, "cost.weight", []).axes]
    for label in ("cost (Eq. 1)", "length (m)", "threat (m^-3)", "tracking RMS (mm)"):
        assert label in labels, labels


def test_plan_and_event_tables_name_their_units() -> None:
    from antpath import load_scenario as load
    from antpath import plan
    from antpath.scenarios.report.tables import event_rows, plan_rows

    head = plan_rows([plan(load("paper_table1", ["planner.iterations=2"]))]).splitlines()[0]
    assert head.split()[2:6] == ["cost_eq1", "length_m", "threat_m^-3", "optimum_eq1"]
    event = {"kind": "add_threat", "time_s": 1.0, "detected_s": 1.0, "compute_s": 0.01,
             "iterations": 3, "cost": 2.0, "optimal_cost": 2.0, "gap": 0.0, "cold_gap": 0.0,
             "extra_distance_m": 0.1, "min_clearance_m": 1.0}  # fmt: skip
    head = event_rows([event]).splitlines()[0].split()
    assert head[6:8] == ["cost_eq1_from_replan", "optimum_eq1_from_replan"]


def test_threats_are_numbered_from_0_as_their_keys_everywhere(tmp_path: Path) -> None:
    from matplotlib.figure import Figure

    from antpath.scenarios.loop.runner import build_scenario_graph
    from antpath.scenarios.report.plot import draw_map

    # the key said map.threats[1], the message 'threat 2', the plot 'T2'
    with pytest.raises(ScenarioError) as err:
        build_scenario_graph(load_scenario(scenario_file(tmp_path), ["map.goal=[16, 6]"]))
    assert "map.threats[1] at (15, 5)" in str(err.value) and "threat 2" not in str(err.value)
    s = load_scenario("paper_table1")
    ax = Figure().subplots()
    draw_map(ax, build_scenario_graph(s), s)
    labels = [t.get_text() for t in ax.texts if t.get_text().startswith("T")]
    assert labels == [f"T{i}" for i in range(len(s.map.threats))]


def test_a_start_outside_a_map_files_nodes_names_both_extents(tmp_path: Path) -> None:
    import numpy as np
    from PIL import Image

    # 103 x 103 px at 0.05 m (cell centres from the origin): the map spans 5.15 m, its 1 m
    # squares' centres 0.475 to 4.475 m. A start at x = 5.1 m lies on the map, beyond its
    # nodes: the message gave the nodes' extent as "the map", which the user's map contradicts.
    Image.fromarray(np.full((103, 103), 255, dtype=np.uint8), "L").save(tmp_path / "m.png")
    text = '[map]\noccupancy = "m.png"\nresolution = 0.05\ngrid = 1.0\n'
    scenario_file(tmp_path, text + "start = [5.1, 2]\ngoal = [1, 1]\n")
    with pytest.raises(ScenarioError, match=r"map\.start") as err:
        load_scenario(tmp_path / "s.toml").problem()
    message = str(err.value)
    assert "m.png spans [-0.025, 5.125] x [-0.025, 5.125] m" in message, message
    assert "its nodes" in message and "[0.475, 4.475] x [0.475, 4.475] m" in message, message


def test_a_sweep_reports_the_validation_of_each_combination(tmp_path: Path) -> None:
    from antpath.scenarios.sweep.study import plan_sweep

    # 10^6 combinations validated for about 40 minutes with no progress bar (issue 25)
    path = scenario_file(tmp_path)
    calls: list[tuple[float, float]] = []
    grid = ["cost.weight=0.1,0.5,0.9", "planner.ants=2,3"]
    sweep = plan_sweep([str(path)], grid, 2, progress=lambda d, t: calls.append((d, t)))
    assert calls == [(k, 6) for k in range(1, 7)] and len(sweep.tasks) == 12


def test_a_sweep_draws_its_validation_on_a_terminal_and_ends_the_line(tmp_path: Path) -> None:
    import os
    import pty
    import subprocess
    import sys

    from hostile import _env, _limits

    scenario_file(tmp_path)
    master, slave = pty.openpty()
    args = ("sweep", "s.toml", "--grid", "planner.ants=2,3,0", "--scheduler", "in-process")
    proc = subprocess.run(
        [sys.executable, "-m", "antpath", *args, "--out", "o"],
        cwd=tmp_path, stdout=subprocess.PIPE, stderr=slave, stdin=subprocess.DEVNULL,
        timeout=120, preexec_fn=_limits(), env=_env(), check=False,
    )  # fmt: skip
    os.close(slave)
    chunks = []
    while True:
        try:
            chunk = os.read(master, 65536)
        except OSError:  # EIO: the child's side is closed
            break
        if not chunk:
            break
        chunks.append(chunk)
    os.close(master)
    err = b"".join(chunks).decode()
    assert proc.returncode == 2, err
    assert "Traceback" not in err and "validating" in err and "100.0%" not in err
    # the bar's line is ended before the error: the error starts a line of its own
    assert "\nantpath: error: --grid: planner.ants" in err.replace("\r\n", "\n"), err
    assert not (tmp_path / "o").exists()


def test_annotations_of_a_table_are_resolved_once(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import typing

    # resolving the dataclasses' string annotations was 60 % of validating a scenario
    path = scenario_file(tmp_path)
    load_scenario(path)
    calls = []
    real = typing.get_type_hints
    monkeypatch.setattr(typing, "get_type_hints", lambda *a, **k: calls.append(a) or real(*a, **k))
    load_scenario(path, ["cost.weight=0.9"])
    assert calls == []


def test_a_final_error_of_metres_is_printed_in_metres() -> None:
    from antpath.scenarios.report.tables import tracking_rows

    # a 7.8 m final error printed as '7843.624 mm' (issue 25); millimetres stay millimetres
    rows = {r.split()[0] + " " + r.split()[1]: r.split()[-2:] for r in tracking_rows(
        {"final_error_m": 7.843624, "rms_m": 5.96e-4, "max_m": 1.0}).splitlines()[2:]}  # fmt: skip
    assert rows["final position"] == ["7.844", "m"]
    assert rows["cross-track RMS"] == ["0.596", "mm"] and rows["cross-track max"] == ["1.000", "m"]
