"""Tracking-regression tests: every bundled scenario against its committed baseline.

A failure names the scenario and the metric with the baseline value, the new value and the
tolerance. If the change is intended, run ``antpath baseline --update`` and commit the diff of
``tests/baselines/`` (see docs/development.md, "Regression baselines").
"""

from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest

from antpath import scenarios
from antpath.scenarios.config.loader import bundled, load_scenario
from antpath.scenarios.report import baseline as bl

BASELINES = Path(__file__).parent / "baselines"
FILES = sorted(BASELINES.glob("*.json"))


def _read(path: Path) -> dict:
    return json.loads(path.read_text(encoding="utf-8"))


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_scenario_matches_its_baseline(path: Path) -> None:
    data = _read(path)
    found = bl.check(data["scenario"], data["seed"])
    bad = [f for f in found if f.failed]
    assert not bad, "\n".join(str(f) for f in bad)


def test_every_bundled_scenario_has_a_baseline() -> None:
    assert bl.baselines_dir() == BASELINES.resolve()
    missing = []
    for p in bundled():
        s = load_scenario(p)
        if not bl.baseline_path(s.name, s.seed).is_file():
            missing.append(f"{s.name}-seed{s.seed}")
    assert not missing, f"no baseline for {missing}; run `antpath baseline --update`"


def test_no_stale_baseline() -> None:
    wanted = {f"{s.name}-seed{s.seed}" for s in map(load_scenario, bundled())}
    stale = [p.name for p in FILES if p.stem not in wanted]
    assert not stale, f"baselines of no bundled scenario (or of an old seed): {stale}"


def test_baseline_files_are_sorted_and_indented() -> None:
    for path in FILES:
        data = _read(path)
        assert path.read_text(encoding="utf-8") == json.dumps(data, indent=2, sort_keys=True) + "\n"
        assert path.stem == f"{data['scenario']}-seed{data['seed']}"
        assert set(data["versions"]) >= {"numpy", "numba", "pymunk"}


# --- the comparison itself: a regression must be detectable -----------------------------------


@pytest.fixture
def old() -> dict:
    return _read(BASELINES / "arena_threats-seed1.json")


def _failed(found: list[bl.Finding]) -> dict[str, bl.Finding]:
    return {f.metric: f for f in found if f.failed}


def test_identical_run_gives_no_finding(old: dict) -> None:
    assert bl.compare(old, copy.deepcopy(old)) == []


def _moved(old: dict, metric: str, sign: int, floors: float) -> tuple[float, list[bl.Finding]]:
    """Compare ``old`` with a copy whose ``metric`` moved by the relative tolerance and
    ``floors`` absolute floors, up (``sign = 1``) or down (``-1``); returns the old value too."""
    rel, floor = bl.TOLERANCES[metric]
    a = old["tracking"][metric]
    new = copy.deepcopy(old)
    new["tracking"][metric] = a * (1 + sign * rel) + sign * floor * floors
    return a, bl.compare(old, new)


@pytest.mark.parametrize("metric", list(bl.TOLERANCES))
def test_worse_figure_beyond_tolerance_fails(old: dict, metric: str) -> None:
    a, (f,) = _moved(old, metric, 1, 1.01)
    assert f.failed and f.kind == "worse" and f.metric == metric
    text = str(f)
    shown = f"{1000 * a:.6g} mm" if metric.endswith("_m") else f"{a:.6g}"  # errors print in mm
    assert "arena_threats-seed1" in text and metric in text and shown in text
    assert f"+{bl.TOLERANCES[metric][0]:.0%}" in text


@pytest.mark.parametrize("metric", list(bl.TOLERANCES))
def test_within_tolerance_passes_and_better_is_reported(old: dict, metric: str) -> None:
    assert _moved(old, metric, 1, 0.99)[1] == []
    (f,) = _moved(old, metric, -1, 1.01)[1]
    assert not f.failed and f.kind == "better"


def test_nan_figure_fails(old: dict) -> None:
    new = copy.deepcopy(old)
    new["tracking"]["rms_m"] = float("nan")
    assert "rms_m" in _failed(bl.compare(old, new))


def test_new_contact_and_missed_goal_fail(old: dict) -> None:
    new = copy.deepcopy(old)
    new["tracking"]["contacts"] += 1
    new["tracking"]["reached_goal"] = False
    assert set(_failed(bl.compare(old, new))) == {"contacts", "reached_goal"}
    # fewer contacts / reaching the goal again is an improvement, not a failure
    found = bl.compare(new, old)
    assert [f.kind for f in found] == ["better", "better"] and not _failed(found)


def test_changed_plan_fails(old: dict) -> None:
    new = copy.deepcopy(old)
    new["plan"]["waypoints_sha256"] = "0" * 64
    new["plan"]["cost"] *= 1 + 1e-8
    bad = _failed(bl.compare(old, new))
    assert set(bad) == {"plan.waypoints_sha256", "plan.cost"}
    assert all(f.kind == "plan changed" for f in bad.values())
    assert "plan changed" in str(bad["plan.cost"])
    # float noise far below the tolerance is not a change
    new = copy.deepcopy(old)
    new["plan"]["cost"] *= 1 + 1e-12
    assert bl.compare(old, new) == []


def test_lost_path_fails(old: dict) -> None:
    new = copy.deepcopy(old)
    new["plan"].update(status="no_path", cost=None, length=None, nodes=0)
    new["tracking"] = None
    bad = _failed(bl.compare(old, new))
    assert {"plan.status", "plan.cost", "reached_goal"} <= set(bad)


def test_version_and_scenario_changes_are_notes(old: dict) -> None:
    new = copy.deepcopy(old)
    new["versions"]["numpy"] = "0.0"
    new["scenario_sha256"] = "edited"
    found = bl.compare(old, new)
    assert [f.kind for f in found] == ["note", "note"] and not _failed(found)


def test_command_exit_codes(old: dict, monkeypatch, capsys) -> None:
    worse = copy.deepcopy(old)
    worse["tracking"]["max_m"] *= 2
    monkeypatch.setattr(bl, "measure", lambda scenario: copy.deepcopy(worse))
    assert bl.run_baseline_command(["arena_threats"]) == bl.EXIT_REGRESSION
    out = capsys.readouterr().out
    assert "FAIL (1)" in out and "FAIL: arena_threats-seed1: max_m worse" in out
    monkeypatch.setattr(bl, "measure", lambda scenario: copy.deepcopy(old))
    assert bl.run_baseline_command(["arena_threats"]) == 0
    assert "FAIL" not in capsys.readouterr().out


def test_missing_baselines_folder_is_a_clear_error(tmp_path, monkeypatch, capsys) -> None:
    monkeypatch.setattr(scenarios, "__file__", str(tmp_path / "scenarios" / "__init__.py"))
    with pytest.raises(bl.BaselineError, match="no baselines folder"):
        bl.baselines_dir()
    assert bl.run_baseline_command(["arena_threats"]) == 2
    assert "no baselines folder" in capsys.readouterr().err


def test_cli_baseline_exits_4_on_a_regression(old: dict, monkeypatch, capsys) -> None:
    # Through the real command line: a regression must give the documented exit code 4, and
    # the table prints tracking errors in millimetres (as `antpath run` does).
    from antpath.scenarios.cli.main import main

    worse = copy.deepcopy(old)
    worse["tracking"]["rms_m"] *= 2
    monkeypatch.setattr(bl, "measure", lambda scenario: copy.deepcopy(worse))
    assert main(["baseline", "arena_threats"]) == 4
    out = capsys.readouterr().out
    assert "rms mm" in out and "rms m " not in out
    assert f"{1000 * worse['tracking']['rms_m']:.3g}" in out
    monkeypatch.setattr(bl, "measure", lambda scenario: copy.deepcopy(old))
    assert main(["baseline", "arena_threats"]) == 0
