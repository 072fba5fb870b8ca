"""The budget check runs once per run (and once more with the planned path's length)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest
from hostile import scenario_file
from test_bad_input import BASE

from antpath.scenarios.cli.main import main
from antpath.scenarios.config import budget
from antpath.scenarios.config.loader import load_scenario


@pytest.fixture
def estimates(monkeypatch: pytest.MonkeyPatch) -> list[dict]:
    """The arguments of every budget estimate made."""
    calls: list[dict] = []
    real = budget.estimate

    def spy(scenario, **kwargs):
        calls.append(kwargs)
        return real(scenario, **kwargs)

    monkeypatch.setattr(budget, "estimate", spy)
    return calls


def test_run_checks_the_budget_once_before_and_once_after_planning(
    tmp_path: Path, estimates: list[dict]
) -> None:
    path = scenario_file(tmp_path)
    assert main(["run", str(path), "--out", str(tmp_path / "out"), "--no-record"]) == 0
    assert len(estimates) == 2, estimates
    before, after = estimates
    assert before == {"snapshots": False, "simulate": True, "path_length": None}
    assert after["simulate"] and after["path_length"] > 0  # the planned path's own length


def test_plan_checks_the_budget_before_planning_and_before_smoothing(
    tmp_path: Path, estimates: list[dict]
) -> None:
    path = scenario_file(tmp_path)
    assert main(["plan", str(path)]) == 0
    assert len(estimates) == 2, estimates
    before, after = estimates
    assert before == {"snapshots": False, "simulate": False, "path_length": None}
    assert not after["simulate"] and after["path_length"] > 0  # smoothing the planned path


def test_a_check_asking_for_more_or_another_scenario_is_made(estimates: list[dict]) -> None:
    sc = load_scenario("paper_table1")
    first = budget.check_budget(sc, snapshots=True, simulate=True)
    assert budget.check_budget(sc) is first  # asks for less: already passed
    assert budget.check_budget(sc, snapshots=True, simulate=True, path_length=1.0) is first
    assert len(estimates) == 1
    budget.check_budget(sc, snapshots=True, simulate=True, path_length=1e3)  # a longer drive
    budget.check_budget(replace(sc, seed=2))  # another scenario object
    assert len(estimates) == 3


def test_the_messages_are_those_of_the_first_check(tmp_path: Path, capsys) -> None:
    path = scenario_file(tmp_path, BASE.replace("iterations = 5", "iterations = 2000000000"))
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"antpath: error: {path}: planner.iterations: would need about")
    assert len(err.splitlines()) == 1
