"""antpath plot, the CSV exports of a run, the grid report, and figures through the runner."""

from __future__ import annotations

import csv
import json
import math
import textwrap
from pathlib import Path

import numpy as np
import pytest

from antpath.scenarios.cli.main import main
from antpath.scenarios.config.lattice import grid_report
from antpath.scenarios.config.loader import load_scenario
from antpath.scenarios.loop.runner import plan_scenario
from antpath.scenarios.report.figures import fig1_runs

PNG = b"\x89PNG\r\n\x1a\n"
QUICK = ["--set", "planner.iterations=10"]


def _rows(path: Path) -> list[list[str]]:
    with open(path, newline="") as f:
        return list(csv.reader(f))


def test_run_writes_csvs_that_match_the_json(tmp_path: Path, capsys) -> None:
    other = tmp_path / "elsewhere" / "r.json"
    assert main(["run", "paper_table1", *QUICK, "--no-record", "--out", str(tmp_path),
                 "--json", str(other)]) == 0  # fmt: skip
    data = json.loads((tmp_path / "paper_table1.json").read_text())
    assert data["files"] == {
        "waypoints_csv": "paper_table1_waypoints.csv",
        "trajectory_csv": "paper_table1_trajectory.csv",
        "reference_csv": "paper_table1_reference.csv",
    }
    ref = _rows(tmp_path / "paper_table1_reference.csv")
    assert ref[0] == ["s_m", "x_m", "y_m", "heading_rad", "curvature_1_m"]
    ref_arr = np.array(ref[1:], dtype=float)
    assert ref_arr[-1, 0] == pytest.approx(data["plan"]["smoothed_length"])
    assert (ref_arr[0, 1], ref_arr[0, 2]) == tuple(data["plan"]["waypoints"][0])
    # the copy elsewhere names the same files, relative to its own folder
    files = json.loads(other.read_text())["files"]
    assert (other.parent / files["trajectory_csv"]).resolve() == (
        tmp_path / "paper_table1_trajectory.csv"
    ).resolve()
    wp = _rows(tmp_path / "paper_table1_waypoints.csv")
    assert wp[0] == ["index", "x_m", "y_m", "node"]
    assert [[float(x), float(y)] for _, x, y, _ in wp[1:]] == data["plan"]["waypoints"]
    assert [int(n) for *_, n in wp[1:]] == data["plan"]["nodes"]
    tr = _rows(tmp_path / "paper_table1_trajectory.csv")
    assert tr[0][:3] == ["t_s", "x_m", "y_m"] and "cross_track_m" in tr[0]
    arr = np.array(tr[1:], dtype=float)
    t, x, y = arr[:, 0], arr[:, 1], arr[:, 2]
    assert np.all(np.diff(t) > 0) and (x[0], y[0]) == tuple(data["plan"]["waypoints"][0])
    # the robot drove the distance the JSON reports (within the last sample's step)
    driven = np.hypot(np.diff(x), np.diff(y)).sum()
    assert driven == pytest.approx(data["tracking"]["distance_m"], abs=0.02)
    err = arr[:, tr[0].index("cross_track_m")]
    assert err.max() <= data["tracking"]["max_m"] + 1e-12
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []


def test_plot_writes_a_png_and_draws_the_run(tmp_path: Path, capsys) -> None:
    out = tmp_path / "p.png"
    assert main(["plot", "warehouse_threats", *QUICK, "--out", str(out)]) == 0
    assert out.read_bytes().startswith(PNG) and out.stat().st_size > 20_000
    assert main(["run", "paper_table1", *QUICK, "--no-record", "--out", str(tmp_path)]) == 0
    js = tmp_path / "paper_table1.json"
    withrun = tmp_path / "r.png"
    assert main(["plot", "paper_table1", *QUICK, "--run", str(js), "--out", str(withrun)]) == 0
    assert withrun.read_bytes().startswith(PNG)
    capsys.readouterr()
    # another seed is another plan: refused with one line, nothing written
    bad = tmp_path / "bad.png"
    code = main(["plot", "paper_table1", *QUICK, "--seed", "5", "--run", str(js),
                 "--out", str(bad)])  # fmt: skip
    err = capsys.readouterr().err.strip()
    assert code == 2 and "--run" in err and "seed 1" in err and len(err.splitlines()) == 1
    assert not bad.exists()
    assert main(["plot", "paper_table1", "--out", str(tmp_path / "p.jpg")]) == 2


def test_plot_of_the_run_reads_the_trajectory_csv(tmp_path: Path) -> None:
    from antpath.scenarios.report.run_result import load_run

    assert main(["run", "paper_table1", *QUICK, "--no-record", "--out", str(tmp_path)]) == 0
    sc = load_scenario("paper_table1", ["planner.iterations=10"])
    _, plan = plan_scenario(sc)
    driven, tracking = load_run(tmp_path / "paper_table1.json", sc, plan)
    tr = np.array(_rows(tmp_path / "paper_table1_trajectory.csv")[1:], dtype=float)
    np.testing.assert_array_equal(driven, tr[:, 1:4])  # x, y and heading
    assert tracking["reached_goal"] is True


def _far_scenario(
    tmp_path: Path, grid: float, bounds: str, start: str, goal: str = "[20, 20]"
) -> Path:
    path = tmp_path / "far.toml"
    path.write_text(textwrap.dedent(f"""
        name = "far"
        [map]
        bounds = {bounds}
        grid = {grid}
        start = {start}
        goal = {goal}
        [planner]
        algorithm = "dijkstra"
        """))  # fmt: skip
    return path


def test_snapped_start_is_printed_warned_and_in_the_json(tmp_path: Path, capsys) -> None:
    sc = _far_scenario(tmp_path, 2.0, "[0, 0, 120, 60]", "[101.4, 51.4]")
    js = tmp_path / "plan.json"
    assert main(["plan", str(sc), "--json", str(js)]) == 0
    out, err = capsys.readouterr()
    assert "start (101.4, 51.4) -> node (102, 52), moved 0.849 m" in out
    assert "warning: map.start (101.4, 51.4) is not on a node" in err
    assert "goal (20, 20) -> node (20, 20)\n" in out and "map.goal" not in err
    grid = json.loads(js.read_text())["grid"]
    assert grid["start"]["node"] == [102.0, 52.0]
    assert grid["start"]["moved_m"] == pytest.approx(math.hypot(0.6, 0.6))
    assert grid["goal"]["moved_m"] == 0.0 and grid["uncovered_m"] == [0.0, 0.0]


def test_bounds_not_a_multiple_of_g_are_rejected(tmp_path: Path, capsys) -> None:
    # 20 m at G = 0.7 is 28.57 steps: the grid would end at 19.6 m, not at the bound
    sc = _far_scenario(tmp_path, 0.7, "[0, 0, 20, 20]", "[0, 0]")
    js = tmp_path / "plan.json"
    assert main(["plan", str(sc), "--json", str(js)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "far.toml: map.grid: G = 0.7 m does not divide" in err
    assert "use map.bounds = [0, 0, 19.6, 19.6]" in err and not js.exists()
    # a multiple within float round-off is accepted: 0.1 x 200 = 20 (start and goal 1 m in
    # from the walls, where the robot's body can turn)
    sc = _far_scenario(tmp_path, 0.1, "[0, 0, 20, 20]", "[1, 1]", "[19, 19]")
    assert main(["plan", str(sc)]) == 0
    assert "x 0 to 20 m" in capsys.readouterr().out


def test_a_map_the_grid_does_not_divide_is_reported() -> None:
    r = grid_report(load_scenario("warehouse_threats", ["map.grid=0.7"]))
    # 48 m / 0.7 = 68 squares = 47.6 m (0.4 m left), 30 m / 0.7 = 42 squares = 29.4 m
    assert (r.nx, r.ny) == (68, 42)
    assert r.uncovered == pytest.approx((0.4, 0.6))
    assert r.requested == (0.0, 0.0, 48.0, 30.0)
    assert grid_report(load_scenario("warehouse_threats")).uncovered == (0.0, 0.0)


def test_figure_1_is_the_path_antpath_plan_gives() -> None:
    sc = load_scenario("paper_table1", ["planner.iterations=20", "cost.weight=0.99"])
    ((k, _, aco, exact),) = fig1_runs(sc, [0.99])
    _, plan = plan_scenario(sc)
    assert k == 0.99 and aco.cost == plan.cost
    np.testing.assert_array_equal(aco.waypoints, plan.waypoints)
    assert exact.algorithm == "dijkstra" and exact.cost == pytest.approx(plan.optimal_cost)


def test_figures_make_no_generators_of_their_own() -> None:
    src = (Path(__file__).resolve().parents[2] / "scenarios" / "report" / "figures.py").read_text()
    for name in ("default_rng", "SeedSequence", "planner.plan(", "build_graph("):
        assert name not in src, name


def test_figures_take_a_scenario(tmp_path: Path, capsys) -> None:
    out = tmp_path / "figs"
    code = main(["figures", "warehouse_threats", "--set", "planner.iterations=5",
                 "--seeds", "1", "--out", str(out)])  # fmt: skip
    assert code == 0
    names = sorted(p.name for p in out.iterdir())
    assert names == ["fig1_tracks.png", "fig2_convergence.png", "fig3_tracking.png"]
