"""The ``antpath`` command line on bundled scenarios: tables, JSON, exit codes, outputs."""

from __future__ import annotations

import json
import re
import textwrap
from pathlib import Path

import pytest

from antpath.scenarios.cli.main import main
from antpath.scenarios.config.keys import readme_with_reference, undocumented
from antpath.scenarios.config.loader import bundled, load_scenario

ROOT = Path(__file__).resolve().parents[2]


def test_list_shows_every_bundled_scenario(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    names = [p.stem for p in bundled()]
    assert len(names) >= 3
    for name in names:
        assert re.search(rf"^{name}\s+\S", out, re.M), name


def test_bundled_scenarios_load() -> None:
    for path in bundled():
        s = load_scenario(path)
        assert s.name == path.stem


def test_plan_json_has_the_contract_keys(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "plan.json"
    code = main(["plan", "paper_table1", "--set", "planner.iterations=20", "--json", str(out)])
    assert code == 0
    table = capsys.readouterr().out
    assert "aco-gf" in table and "optimum" in table
    plan = json.loads(out.read_text())["plan"]
    for key in (
        "algorithm",
        "waypoints",
        "cost",
        "length",
        "threat_cost",
        "optimal_cost",
        "gap",
        "arrival_rate",
        "best_iteration",
        "history",
        "time_s",
        "smoothed_length",
        "smoothed_cost",
    ):
        assert key in plan, key
    assert "smoothed: length" in table
    assert plan["smoothed_cost"] <= plan["cost"] * (1 + 1e-9)
    assert plan["smoothed_length"] <= plan["length"] + 1e-9
    assert plan["waypoints"][0] == [0.0, 0.0] and plan["waypoints"][-1] == [40.0, 40.0]
    assert plan["cost"] >= plan["optimal_cost"] * (1 - 1e-12)
    assert plan["gap"] == pytest.approx(plan["cost"] / plan["optimal_cost"] - 1)
    assert len(plan["history"]["best_cost"]) == 20


def test_plan_seed_and_set_change_the_run(tmp_path: Path) -> None:
    a, b, c = (tmp_path / f"{k}.json" for k in "abc")
    base = ["plan", "paper_table1", "--set", "planner.iterations=3", "--set", "cost.weight=0.99"]
    assert main([*base, "--seed", "5", "--json", str(a)]) == 0
    assert main([*base, "--seed", "5", "--json", str(b)]) == 0
    assert main([*base, "--seed", "6", "--json", str(c)]) == 0
    pa, pb, pc = (json.loads(p.read_text())["plan"] for p in (a, b, c))
    assert pa["waypoints"] == pb["waypoints"] and pa["history"] == pb["history"]
    assert pa["history"] != pc["history"]


def test_no_path_exits_3(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # the goal's cell is walled in by blocked cells (no diagonal corner cutting either)
    (tmp_path / "m.map").write_text(
        "type octile\nheight 5\nwidth 5\nmap\n.....\n.@@@.\n.@.@.\n.@@@.\n.....\n"
    )
    (tmp_path / "s.toml").write_text(
        textwrap.dedent("""
        [map]
        occupancy = "m.map"
        grid = 1.0
        start = [0, 0]
        goal = [2, 2]
        [planner]
        iterations = 3
        max_nodes = 0
    """)
    )
    out = tmp_path / "out"
    assert main(["run", str(tmp_path / "s.toml"), "--out", str(out)]) == 3
    err = capsys.readouterr().err
    assert "no path" in err
    assert not out.exists() or not any(out.iterdir())


def test_the_docs_document_every_key() -> None:
    assert undocumented() == []
    page = (ROOT / "docs" / "scenarios.md").read_text()
    assert "<!-- keys:begin -->" in page
    assert readme_with_reference(page) == page, (
        "run: python -m antpath.scenarios.config.keys --write docs/scenarios.md"
    )


def test_readme_commands_are_the_ci_commands() -> None:
    readme = (ROOT / "README.md").read_text()
    ci = (ROOT / ".ci" / "run").read_text().strip().splitlines()[-1]
    assert ci in readme


def test_run_writes_recording_and_json(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "paper_table1", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "cross-track RMS" in out and "rerun " in out
    rrd, js = tmp_path / "paper_table1.rrd", tmp_path / "paper_table1.json"
    assert rrd.stat().st_size > 0
    data = json.loads(js.read_text())
    for key in (
        "rms_m",
        "max_m",
        "steady_state_m",
        "final_error_m",
        "time_to_goal_s",
        "distance_m",
        "energy_j",
        "min_clearance_m",
        "contacts",
        "reached_goal",
        "speed_deviation",
        "plan_deviation_max_m",
        "corner_overshoot_m",
        "time_overhead",
    ):
        assert key in data["tracking"], key
    assert data["tracking"]["reached_goal"] is True
    assert data["scenario"]["corners"] == "smooth" and data["scenario"]["sensing"] == "ideal"
    assert "speed deviation from cruise" in out and "driving: corners smooth" in out
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []


def test_run_without_threats_writes_null_clearance(tmp_path: Path) -> None:
    # no threat posts: the clearance is infinite, which JSON cannot hold; it is written as null
    assert main(["run", "paper_table1", "--set", "map.threats=[]", "--set",
                 "planner.iterations=10", "--no-record", "--out", str(tmp_path)]) == 0  # fmt: skip
    data = json.loads((tmp_path / "paper_table1.json").read_text())
    assert data["tracking"]["min_clearance_m"] is None
    assert data["tracking"]["reached_goal"] is True


def test_tracking_table_prints_undefined_figures_as_a_dash() -> None:
    from antpath.scenarios.report.tables import tracking_rows

    text = tracking_rows(
        {"rms_m": 0.0015, "time_to_goal_s": float("nan"), "min_clearance_m": float("inf")}
    )
    lines = {line.split("  ")[0]: line.split() for line in text.splitlines()[2:]}
    assert lines["cross-track RMS"][-2:] == ["1.500", "mm"]
    assert lines["time to goal"][-2:] == ["-", "s"]
    assert lines["min clearance to a post"][-2:] == ["-", "m"]
    assert "nan" not in text and "inf" not in text


def test_a_bad_seed_option_is_named_as_the_option(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["plan", "paper_table1", "--seed", "-1"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == "antpath: error: --seed: must be an integer in [0, 2**63), got -1"


def test_run_serialises_its_json_before_writing_any_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from antpath.scenarios.loop.runner import RunResult

    to_dict = RunResult.to_dict
    monkeypatch.setattr(RunResult, "to_dict", lambda self: to_dict(self) | {"bad": object()})
    out = tmp_path / "out"
    with pytest.raises(TypeError):
        main(["run", "paper_table1", "--out", str(out), "--set", "planner.iterations=5"])
    assert not out.exists() or not any(out.iterdir())
