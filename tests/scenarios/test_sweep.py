"""``antpath sweep`` in this process: grid parsing and validation, the table, failures, resume."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from antpath.scenarios.cli.main import main
from antpath.scenarios.config.loader import DATA_DIR
from antpath.scenarios.errors import ScenarioError
from antpath.scenarios.sweep.grid import parse_grid, split_values
from antpath.scenarios.sweep.study import JOURNAL, RESULTS, plan_sweep, run_sweep
from antpath.scenarios.sweep.summary import Spread, best, summarize
from antpath.scenarios.sweep.table import comparable
from antpath.scenarios.sweep.task import run_task

TINY = ("planner.iterations=6", "planner.ants=4")


def tiny_sweep(**kw):
    """12 planning tasks on Table I; the start [12, 20] is a threat point: those tasks fail."""
    grid = kw.pop("grid", ["map.start=[0, 0],[12, 20]", "planner.gf_gamma=3,6"])
    return plan_sweep(["paper_table1"], grid, 3, fixed=TINY, **kw)


def test_split_values_keeps_lists_and_quoted_commas() -> None:
    assert split_values("0.1, 0.25,1") == ["0.1", "0.25", "1"]
    assert split_values("[0, 0],[2, 4]") == ["[0, 0]", "[2, 4]"]
    assert split_values('"a,b",c') == ['"a,b"', "c"]


def test_parse_grid_reads_values_as_toml() -> None:
    (a, b) = parse_grid(["planner.gamma=0.5,1"], "aco-gf,paper")
    assert (a.key, a.values) == ("planner.gamma", (0.5, 1))
    assert (b.key, b.values) == ("planner.algorithm", ("aco-gf", "paper"))


@pytest.mark.parametrize(
    ("grid", "algorithms", "needle"),
    [
        (["planner.gamma"], None, "--grid: planner.gamma: expected KEY=v1,v2"),
        (["planner.gamma=1,,2"], None, "empty value"),
        (["planner.gamma=1,1"], None, "repeats a value"),
        (["planner.gamma=1", "planner.gamma=2"], None, "swept twice"),
        (["seed=1,2"], None, "--seeds"),
        (["planner.algorithm=paper"], "aco-gf", "--algorithms or --grid"),
    ],
)
def test_parse_grid_rejects_malformed_options(grid, algorithms, needle) -> None:
    with pytest.raises(ScenarioError, match=needle):
        parse_grid(grid, algorithms)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--grid", "planner.gamm=1,2"], "--grid: planner.gamm: unknown key (did you mean 'gam"),
        (["--grid", "plannr.gamma=1,2"], "--grid: plannr: unknown key"),
        (["--grid", "planner.gamma=1,-1"], "--grid: planner.gamma: must be >= 0, got -1"),
        (["--algorithms", "aco-gf,aco"], "--algorithms: planner.algorithm: must be one of"),
        (
            ["--grid", "map.safety_radius=0.1,1", "--grid", "map.threat_radius=0.3,0.5"],
            "(with map.threat_radius=0.3)",
        ),
        (["--set", "planner.antz=3"], "--set: planner.antz: unknown key"),
        (
            ["--grid", "map.threat_radius=0.3,2"],
            "--grid: map.threat_radius: conflicts with ",
        ),
        (["--seeds", "0"], "--seeds: must be >= 1"),
        # refused before the task list is built (10**9 seeds used to run out of time/memory)
        (["--seeds", "1000000000"], "--seeds: 1 scenario(s) x 1 setting(s) x 1,000,000,000 seed"),
        (
            ["--grid", f"planner.ants={','.join(map(str, range(1, 1101)))}", "--seeds", "1000"],
            "--grid: 1 scenario(s) x 1,100 setting(s) x 1,000 seed(s) = 1,100,000 tasks, more "
            "than the limit of 1,000,000",
        ),
        (["--scheduler", "udp://x"], "--scheduler: udp://x: expected in-process, local or"),
        (["--workers", "2"], "--workers: applies to --scheduler local only"),
    ],
)
def test_bad_grid_is_one_line_exit_2_before_any_task(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], needle: str
) -> None:
    out = tmp_path / "out"
    code = main(["sweep", "paper_table1", "--scheduler", "in-process", "--out", str(out), *args])
    err = capsys.readouterr().err
    assert code == 2
    assert needle in err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert not out.exists()  # nothing written, no task run


def test_missing_dask_says_how_to_install(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(__import__("sys").modules, "distributed", None)  # import fails
    args = ["sweep", "paper_table1", "--seeds", "1", "--out", str(tmp_path)]
    code = main([*args, "--set", "planner.iterations=2"])
    err = capsys.readouterr().err
    assert code == 2
    assert "pip install 'antpath[sweep]'" in err and "--scheduler in-process" in err


def test_rows_are_what_antpath_plan_computes_and_failures_are_recorded(tmp_path: Path) -> None:
    sweep = tiny_sweep()
    res = run_sweep(sweep, tmp_path, figures=False)
    rows = res.table.to_pylist()
    assert [r["task"] for r in rows] == list(range(12))
    assert [r["seed"] for r in rows] == [0, 1, 2] * 4
    assert [r["planner.gf_gamma"] for r in rows] == [3, 3, 3, 6, 6, 6] * 2
    # the start on threat T3 (12, 20): those 6 tasks raise, are recorded, the sweep goes on
    bad = [r for r in rows if r["map.start"] == "[12, 20]"]
    good = [r for r in rows if r["map.start"] == "[0, 0]"]
    assert len(bad) == 6 and res.failed == 6
    for r in bad:
        assert r["status"] == "error" and "map.start" in r["error"] and r["cost"] is None
    assert all(r["status"] == "solved" and r["error"] is None for r in good)
    # a row is exactly `antpath plan` with the same overrides and seed
    from antpath import plan
    from antpath.scenarios.config.loader import load_scenario

    r = good[4]
    sc = load_scenario("paper_table1", [*TINY, "planner.gf_gamma=6"], seed=r["seed"])
    ref = plan(sc)
    assert (r["cost"], r["gap"], r["best_iteration"]) == (ref.cost, ref.gap, ref.best_iteration)
    assert r["path_nodes"] == len(ref.nodes) and r["arrival_rate"] == ref.arrival_rate
    assert pq.read_table(tmp_path / RESULTS).equals(res.table)
    assert "best for paper_table1: map.start=[0, 0]" in res.summary


def test_an_interrupted_sweep_resumes_without_redoing_finished_tasks(tmp_path: Path) -> None:
    full = run_sweep(tiny_sweep(), tmp_path / "full", figures=False)
    out = tmp_path / "cut"
    out.mkdir()
    calls = []

    def stop_after_five(done: float, total: float) -> None:
        calls.append(done)
        if done == 5:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(tiny_sweep(), out, progress=stop_after_five, figures=False)
    lines = (out / JOURNAL).read_text().splitlines()
    assert len(lines) == 5 and not (out / RESULTS).exists()
    # a sixth result cut short mid-line by the interruption is ignored (and re-run)
    with (out / JOURNAL).open("a") as fh:
        fh.write(lines[0][: len(lines[0]) // 2])
    res = run_sweep(tiny_sweep(), out, figures=False)
    assert (res.reused, res.ran) == (5, 7)
    assert comparable(res.table).equals(comparable(full.table))
    journal = [json.loads(x) for x in (out / JOURNAL).read_text().splitlines()[-7:]]
    assert len({j["key"] for j in journal}) == 7
    # once complete, the same command re-runs nothing
    again = run_sweep(tiny_sweep(), out, figures=False)
    assert (again.reused, again.ran) == (12, 0)
    assert again.table.equals(res.table)


def test_a_user_scenario_runs_where_its_files_are_not(tmp_path: Path) -> None:
    folder = tmp_path / "study"
    (folder / "maps").mkdir(parents=True)
    shutil.copy(DATA_DIR / "maps" / "arena.map", folder / "maps" / "arena.map")
    text = (DATA_DIR / "arena_threats.toml").read_text()
    assert 'occupancy = "maps/arena.map"' in text
    (folder / "mine.toml").write_text(text.replace('name = "arena_threats"', 'name = "mine"'))
    sweep = plan_sweep([str(folder / "mine.toml")], ["cost.weight=0.5,0.9"], 1, fixed=TINY)
    here = [run_task(sweep.sources["mine"], t) for t in sweep.tasks]
    shutil.rmtree(folder)  # a remote worker has neither the scenario nor its map
    there = [run_task(sweep.sources["mine"], t) for t in sweep.tasks]
    assert [r["status"] for r in there] == ["solved", "solved"]
    for a, b in zip(here, there, strict=True):
        assert a["cost"] == b["cost"] and a["ant_steps"] == b["ant_steps"]


def test_a_map_yaml_and_its_image_travel_with_the_task(tmp_path: Path) -> None:
    folder = tmp_path / "study"
    shutil.copytree(DATA_DIR / "maps", folder / "maps")
    text = (DATA_DIR / "warehouse_threats.toml").read_text()
    assert ".yaml" in text
    (folder / "wh.toml").write_text(text.replace('name = "warehouse_threats"', 'name = "wh"'))
    sweep = plan_sweep([str(folder / "wh.toml")], ["cost.weight=0.5"], 1, fixed=TINY)
    assert sorted(rel for rel, _ in sweep.sources["wh"].maps) == [
        "maps/warehouse.pgm",
        "maps/warehouse.yaml",
    ]
    here = run_task(sweep.sources["wh"], sweep.tasks[0])
    shutil.rmtree(folder)
    there = run_task(sweep.sources["wh"], sweep.tasks[0])
    assert there["status"] == "solved" and there["cost"] == here["cost"]


def test_spread_and_best_worked_by_hand() -> None:
    s = Spread.of([0.0, 0.01, None, 0.02, 0.03], 100.0)
    assert (s.n, s.q25, s.median, s.q75, s.worst) == (4, 0.75, 1.5, 2.25, 3.0)
    assert Spread.of([1.0, 0.5], 100.0, low_worst=True).worst == 50.0
    rows = []
    for k, gaps in (("a", [0.0, 0.1]), ("b", [0.0, 0.0]), ("c", [0.0, None])):
        for g in gaps:
            rows.append(
                {"scenario": "s", "x": k, "gap": g, "arrival_rate": 1.0, "compute_s": 1.0,
                 "status": "solved" if g is not None else "no_path"}
            )  # fmt: skip
    summaries = summarize(rows, ["x"])
    assert [s.solved for s in summaries] == [2, 2, 1]
    top, ties = best(summaries)["s"]
    assert top.settings == (("x", "b"),) and ties == 0
    assert np.isclose(summaries[0].figures["gap"].median, 5.0)


def test_cli_sweep_writes_table_summary_and_figures(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    args = ["sweep", "paper_table1", "--grid", "cost.weight=0.5,0.99", "--seeds", "2"]
    args += ["--algorithms", "aco-gf,paper", "--set", "planner.iterations=4"]
    args += ["--scheduler", "in-process", "--out", str(tmp_path)]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "8 tasks: 4 settings x 2 seeds" in out and "best for paper_table1" in out
    names = {p.name for p in tmp_path.iterdir()}
    assert {RESULTS, JOURNAL, "summary.md", "summary.csv"} <= names
    assert {"sweep_cost.weight.png", "sweep_planner.algorithm.png"} <= names
    csv = (tmp_path / "summary.csv").read_text().splitlines()
    assert len(csv) == 5 and csv[0].startswith("scenario,cost.weight,planner.algorithm,tasks")


def test_batches_keep_one_scenario_and_a_bounded_size() -> None:
    from antpath.scenarios.sweep.execute import MAX_BATCH, _batches

    sweep = plan_sweep(["paper_table1", "arena_threats"], ["cost.weight=0.5,0.9"], 40)
    batches = _batches(sweep.tasks, workers=1)
    assert [t for b in batches for t in b] == list(sweep.tasks)  # every task once, in order
    assert all(len({t.scenario for t in b}) == 1 for b in batches)
    assert max(len(b) for b in batches) == 160 // 16 <= MAX_BATCH
    assert max(len(b) for b in _batches(sweep.tasks, workers=100)) == 1


def _ros_study(tmp_path: Path, image: str, occupancy: str = "maps/wh.yaml") -> Path:
    """A user's scenario on the warehouse map whose YAML names its image by ``image``."""
    folder = tmp_path / "study"
    (folder / "maps").mkdir(parents=True)
    yaml_text = (DATA_DIR / "maps" / "warehouse.yaml").read_text()
    assert yaml_text.startswith("image: warehouse.pgm\n")
    (folder / "maps" / "wh.yaml").write_text(yaml_text.replace("warehouse.pgm", image, 1))
    text = (DATA_DIR / "warehouse_threats.toml").read_text()
    text = text.replace('name = "warehouse_threats"', 'name = "wh"')
    (folder / "wh.toml").write_text(text.replace('"maps/warehouse.yaml"', f'"{occupancy}"'))
    return folder / "wh.toml"


@pytest.mark.parametrize("absolute", ["image", "image-and-yaml"])
def test_absolute_map_paths_travel_with_the_task(tmp_path: Path, absolute: str) -> None:
    elsewhere = tmp_path / "images" / "store"
    elsewhere.mkdir(parents=True)
    shutil.copy(DATA_DIR / "maps" / "warehouse.pgm", elsewhere / "w.pgm")
    occupancy = "maps/wh.yaml"
    if absolute == "image-and-yaml":
        occupancy = str(tmp_path / "study" / "maps" / "wh.yaml")
    path = _ros_study(tmp_path, str(elsewhere / "w.pgm"), occupancy)
    sweep = plan_sweep([str(path)], ["cost.weight=0.5"], 1, fixed=TINY)
    assert str(elsewhere / "w.pgm") in dict(sweep.sources["wh"].maps)
    here = run_task(sweep.sources["wh"], sweep.tasks[0])
    assert here["status"] == "solved", here["error"]
    shutil.rmtree(tmp_path / "study")  # a remote worker has neither the scenario,
    shutil.rmtree(tmp_path / "images")  # nor the map, nor the image at its absolute path
    there = run_task(sweep.sources["wh"], sweep.tasks[0])
    assert there["status"] == "solved", there["error"]
    assert there["cost"] == here["cost"] and there["ant_steps"] == here["ant_steps"]


@pytest.mark.parametrize(
    "order",
    [
        ["paper_table1", "--seeds", "1", "arena_threats"],  # split around an option
        ["--seeds", "1", "--grid", "planner.ants=4,8", "paper_table1", "arena_threats"],
    ],
    ids=["between-options", "after-options"],
)
def test_sweep_scenarios_may_stand_among_the_options(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], order: list[str]
) -> None:
    args = ["sweep", *order, "--set", "planner.iterations=2", "--scheduler", "in-process"]
    args += ["--no-figures", "--out", str(tmp_path)]
    assert main(args) == 0, capsys.readouterr().err
    rows = pq.read_table(tmp_path / RESULTS).to_pylist()
    assert {r["scenario"] for r in rows} == {"paper_table1", "arena_threats"}


def test_an_unknown_option_among_sweep_scenarios_is_still_refused(capsys) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["sweep", "paper_table1", "--bogus", "arena_threats"])
    assert exc.value.code == 2
    assert "unrecognized arguments: --bogus arena_threats" in capsys.readouterr().err


def test_baseline_names_may_stand_among_the_options(monkeypatch: pytest.MonkeyPatch) -> None:
    import antpath.scenarios.report.baseline as baseline

    seen = []
    monkeypatch.setattr(
        baseline, "run_baseline_command", lambda names, update: seen.append((names, update)) or 0
    )
    assert main(["baseline", "paper_table1", "--update", "fault_push"]) == 0
    assert seen == [(["paper_table1", "fault_push"], True)]


def test_a_one_task_sweep_says_task_setting_and_seed_in_the_singular(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    args = ["sweep", "paper_table1", "--seeds", "1", "--set", "planner.iterations=2"]
    args += ["--scheduler", "in-process", "--no-figures", "--out", str(tmp_path)]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "1 task: 1 setting x 1 seed, on in-process" in out
    assert "\n1 task: 1 run now in " in out and "0 from the journal, 0 failed" in out


def test_the_sweep_reports_tasks_per_second_over_the_commands_wall_time(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import re
    import time

    import antpath.scenarios.sweep.study as sweep_module

    real = sweep_module.run_sweep

    def slow_set_up(*args, **kwargs):  # a cluster start-up before the tasks, 0.5 s
        time.sleep(0.5)
        return real(*args, **kwargs)

    monkeypatch.setattr(sweep_module, "run_sweep", slow_set_up)
    args = ["sweep", "paper_table1", "--seeds", "2", "--set", "planner.iterations=2"]
    args += ["--scheduler", "in-process", "--no-figures", "--out", str(tmp_path)]
    assert main(args) == 0
    out = capsys.readouterr().out
    m = re.search(r"2 run now in ([\d.]+) s \(([\d.]+) s of tasks\), ([\d.]+) tasks/s", out)
    assert m is not None, out
    wall, tasks, rate = map(float, m.groups())
    assert wall >= tasks + 0.5 - 0.1  # printed to 0.1 s
    assert rate == pytest.approx(2 / wall, rel=0.1, abs=0.01)
