"""``antpath plot`` draws a scenario's ``[[events]]``: added and removed threats, blocks."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from matplotlib.colors import same_color
from matplotlib.patches import Rectangle

from antpath.scenarios.cli.main import main
from antpath.scenarios.config.loader import load_scenario, with_planner
from antpath.scenarios.loop.runner import plan_scenario
from antpath.scenarios.report.plot import plot_plan
from antpath.scenarios.report.plot_events import EVENT_COLOUR, LABELS

QUICK = ["planner.iterations=5"]


def _figure(name: str):
    scenario = load_scenario(name, QUICK)
    graph, plan = plan_scenario(scenario)
    _, exact = plan_scenario(with_planner(scenario, algorithm="dijkstra"), graph=graph)
    fig = plot_plan(scenario, graph, plan, exact)
    fig.canvas.draw()
    (ax,) = fig.axes[:1]
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    texts = [t.get_text() for t in ax.texts]
    return scenario, ax, legend, texts


def test_added_and_removed_threats_are_drawn_with_their_times() -> None:
    scenario, ax, legend, texts = _figure("random64_threat_sequence")
    for kind in ("add_threat", "remove_threat", "detect_range"):
        assert LABELS[kind] in legend
    assert LABELS["block"] not in legend
    assert "plan before the events (aco-gf), " in " ".join(legend)
    added = [e for e in scenario.events if e.kind == "add_threat"]
    marks = [ln for ln in ax.lines if ln.get_marker() == "X"]
    got = sorted((float(ln.get_xdata()[0]), float(ln.get_ydata()[0])) for ln in marks)
    assert got == sorted(e.add_threat for e in added)
    assert all(same_color(ln.get_color(), EVENT_COLOUR) for ln in marks)
    for e in scenario.events:
        word = "removed" if e.kind == "remove_threat" else "new"
        assert f"{word}, t = {e.time:g} s" in texts
    (removed,) = [e for e in scenario.events if e.kind == "remove_threat"]
    ring = [ln for ln in ax.lines if ln.get_marker() == "o" and ln.get_markerfacecolor() == "none"]
    assert len(ring) == 1
    xy = (ring[0].get_xdata()[0], ring[0].get_ydata()[0])
    np.testing.assert_allclose(xy, scenario.map.threats[removed.remove_threat])


def test_a_block_is_hatched_with_its_time() -> None:
    scenario, ax, legend, texts = _figure("corridor_blocked")
    (event,) = scenario.events
    hatched = [p for p in ax.patches if isinstance(p, Rectangle) and p.get_hatch()]
    assert len(hatched) == 1
    x0, y0, x1, y1 = event.block
    assert hatched[0].get_xy() == (x0, y0)
    assert np.isclose(hatched[0].get_width(), x1 - x0) and np.isclose(
        hatched[0].get_height(), y1 - y0
    )
    assert LABELS["block"] in legend and "blocked, t = 3 s" in texts


def test_a_scenario_without_events_draws_none() -> None:
    _, _, legend, texts = _figure("paper_table1")
    assert not set(LABELS.values()) & set(legend)
    assert not any(t.startswith(("new,", "removed,", "blocked,")) for t in texts)


@pytest.mark.parametrize("name", ["corridor_blocked", "paper_table1_late_threat"])
def test_cli_plot_of_an_event_scenario(tmp_path: Path, name: str) -> None:
    out = tmp_path / f"{name}.png"
    assert main(["plot", name, "--set", *QUICK, "--out", str(out)]) == 0
    assert out.read_bytes().startswith(b"\x89PNG\r\n\x1a\n")
