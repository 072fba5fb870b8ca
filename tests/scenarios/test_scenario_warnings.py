"""Legitimate but suspicious scenarios: warned of on stderr (one line each), never refused.

A threat outside the map still prices every path (exposure 1/d^4 from outside too), so it is
accepted; one farther outside than the map's diagonal is warned of. An event timed after the
run's time limit never fires: the run says so.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from test_bad_input import BASE

from antpath.scenarios.cli.main import main
from antpath.scenarios.config.catalog import bundled
from antpath.scenarios.config.lattice import far_threats, grid_report
from antpath.scenarios.config.loader import load_scenario
from antpath.scenarios.loop.runner import never_fired


def test_far_threats_worked_by_hand() -> None:
    # bounds 20 x 20 m: the diagonal is 28.28 m
    threats = ((10.0, 10.0), (-28.0, 10.0), (-29.0, 10.0), (40.0, 40.0), (41.0, 41.0))
    far = far_threats(threats, (0.0, 0.0, 20.0, 20.0))
    assert [i for i, _, _ in far] == [2, 4]  # 28 m out: kept quiet; 29 m and 29.7 m: warned
    assert math.isclose(far[1][2], math.hypot(21.0, 21.0))


@pytest.mark.parametrize(
    ("threats", "warned"),
    [("[[9, 9], [-5, 30]]", []), ("[[9, 9], [1000, 10], [15, 5], [-40, -40]]", [1, 3])],
    ids=["near-outside-is-quiet", "far-outside-is-warned"],
)
def test_plan_warns_of_far_threats_and_still_plans(
    tmp_path: Path, capsys, threats: str, warned: list[int]
) -> None:
    path = tmp_path / "s.toml"
    path.write_text(BASE.replace("threats = [[9, 9], [15, 5]]", f"threats = {threats}"))
    assert main(["plan", str(path)]) == 0
    lines = [ln for ln in capsys.readouterr().err.splitlines() if "warning" in ln]
    assert [ln.split()[2] for ln in lines] == [f"map.threats[{i}]" for i in warned], lines
    for line in lines:
        assert line.startswith("antpath: warning: map.threats[") and "outside the map" in line


def test_never_fired_names_each_late_event() -> None:
    sc = load_scenario("paper_table1_new_threat")
    (ev,) = sc.events
    assert never_fired(sc.events, ev.time) == []
    (line,) = never_fired(sc.events, ev.time - 0.5)
    assert line.startswith(f"events[0].time = {ev.time:g} s is after the run's time limit of")
    assert line.endswith("the event never fired")


def test_run_warns_of_an_event_after_the_time_limit(tmp_path: Path, capsys) -> None:
    path = tmp_path / "s.toml"
    path.write_text(BASE + "[[events]]\ntime = 1e5\nremove_threat = 1\n")
    assert main(["run", str(path), "--no-record", "--out", str(tmp_path / "out")]) == 0
    err = capsys.readouterr().err.splitlines()
    late = [ln for ln in err if "never fired" in ln]
    assert len(late) == 1 and late[0].startswith("warning: events[0].time = 100000 s is after")


@pytest.mark.parametrize("path", bundled(), ids=lambda p: p.stem)
def test_bundled_scenarios_give_no_such_warning(path: Path) -> None:
    sc = load_scenario(path)
    assert grid_report(sc).far_threats == ()
    # the drive's time limit is at least factor * (start-goal distance / cruise + 2 s) + 10 s
    c = sc.controller
    least = c.time_limit_factor * (math.dist(sc.map.start, sc.map.goal) / c.cruise_speed + 2) + 10
    assert never_fired(sc.events, least) == []
