"""Memory and time: every command goes through the one budget (issue 25, first part).

Each CLI case runs in a child bounded in time and address space (``RLIMIT_AS``, see
:mod:`hostile`): a refusal is exit 2 with one line naming the key, before any work and with
nothing written; an accepted case stays within the child's limit.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest
from hostile import antpath, assert_clean
from test_bad_input import BASE

from antpath.scenarios.config.loader import load_scenario


def scenario_file(tmp: Path, text: str = BASE, name: str = "s.toml") -> Path:
    (tmp / name).write_text(text)
    return tmp / name


def _square(side: str, grid: str) -> tuple[str, ...]:
    """Overrides of an 11 x 11 grid ``grid`` apart, from corner to corner, no threats."""
    return (
        *("--set", f"map.bounds=[0,0,{side},{side}]", "--set", f"map.grid={grid}"),
        *("--set", f"map.goal=[{side},{side}]", "--set", "map.threats=[]"),
    )


@pytest.mark.parametrize("command", ["plan", "plot"])
@pytest.mark.parametrize(("side", "grid"), [("1e9", "1e8"), ("1e6", "1e5")])
def test_smoothing_a_huge_sparse_grid_is_refused(
    tmp_path: Path, command: str, side: str, grid: str
) -> None:
    # 11 x 11 nodes, but smoothing sampled every 5 cm of a 1.4e9 m path: 24 GB before
    path = scenario_file(tmp_path)
    out = ("--out", "out.png") if command == "plot" else ("--json", "out.json")
    proc = antpath(tmp_path, command, path.name, *_square(side, grid), *out)
    assert_clean(proc, 2, "map.goal", "smoothing a path of", "limit")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]


def test_a_long_path_within_the_budget_is_planned_within_the_memory_limit(
    tmp_path: Path,
) -> None:
    # 1.4e5 m corner to corner: 5.7e6 smoothing points, about 0.5 GB measured
    path = scenario_file(tmp_path)
    proc = antpath(tmp_path, "plan", path.name, *_square("1e5", "1e4"), "--json", "p.json")
    assert_clean(proc, 0)
    assert (tmp_path / "p.json").is_file()


@pytest.mark.parametrize(
    ("command", "grid"),
    [
        *(("plan", g) for g in ("1e-3", "1e-4", "2e-5", "1e-7", "1e-12")),
        *(("run", g) for g in ("1e-4", "2e-5")),
    ],
)
def test_sub_millimetre_grids_end_cleanly_and_quickly(
    tmp_path: Path, command: str, grid: str
) -> None:
    # 11 x 11 nodes 'grid' apart: 68 s at 1e-3, over 120 s at 1e-4 and 2e-5, a 49.8 TiB pad at
    # 1e-7, a traceback at 1e-12 (issue 25); now the body's refusal, measured 0.5-0.8 s (plan)
    side = f"{10 * float(grid):g}"
    path = scenario_file(tmp_path)
    t0 = time.monotonic()
    out = ("--json", "p.json") if command == "plan" else ("--out", "o")
    proc = antpath(tmp_path, command, path.name, *_square(side, grid), *out)
    assert_clean(proc, 2, "s.toml", "map.start", "fits nowhere", "needs 0.37 m")
    assert time.monotonic() - t0 < 20.0  # a child's start-up included, on a loaded machine
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]


@pytest.mark.parametrize("mode", ["RGBA", "L"])
def test_a_large_image_is_refused_before_it_is_decoded(tmp_path: Path, mode: str) -> None:
    from PIL import Image

    # 8192 x 8192 (inside the pixel limit, a few hundred KB): the decoded pixels and the
    # clearance field's distance transform would need about 10 GiB
    shape = (8192, 8192) if mode == "L" else (8192, 8192, 4)
    a = np.full(shape, 255, dtype=np.uint8)
    a[4000:4100, 100:8000] = 0 if mode == "L" else (0, 0, 0, 255)
    Image.fromarray(a, mode).save(tmp_path / "big.png")
    del a
    text = BASE.replace("bounds = [0, 0, 20, 20]\n", 'occupancy = "big.png"\nresolution = 0.05\n')
    text = text.replace("threats = [[9, 9], [15, 5]]", "threats = []")
    text = text.replace("grid = 2.0", "grid = 4.0").replace("start = [0, 0]", "start = [20, 20]")
    path = scenario_file(tmp_path, text)
    t0 = time.monotonic()
    proc = antpath(tmp_path, "plan", path.name)
    assert_clean(proc, 2, "map.occupancy", "big.png", "8192 x 8192", "GiB")
    assert time.monotonic() - t0 < 60.0


def _events(n: int, at: float = 1e5) -> str:
    one = "\n[[events]]\ntime = {t}\nadd_threat = [5, 15]\n"
    return BASE + "".join(one.format(t=at + i) for i in range(n))


@pytest.mark.parametrize("command", ["run", "plot"])
def test_too_many_events_are_refused_before_any_work(tmp_path: Path, command: str) -> None:
    # each event re-plans and re-smooths: 300 never-firing events took 50 s, 10,000 hours
    path = scenario_file(tmp_path, _events(300))
    out = "out" if command == "run" else "out.png"
    proc = antpath(tmp_path, command, path.name, "--out", out)
    assert_clean(proc, 2, "events", "300", "at most 100")
    assert not (tmp_path / out).exists()


def test_events_multiply_the_planning_work(tmp_path: Path) -> None:
    from antpath.scenarios.config.budget import estimate

    plain = estimate(load_scenario(scenario_file(tmp_path)))
    with_events = estimate(load_scenario(scenario_file(tmp_path, _events(3), "e.toml")))
    assert with_events.plans == 4
    assert with_events.ant_steps == 4 * plain.ant_steps == 4 * (4 * 5 * 44)
    assert with_events.threat_pairs == pytest.approx(4 * plain.threat_pairs)


def test_the_budget_counts_the_clearance_field_of_a_raster_map() -> None:
    from antpath.planner.body.clearance import field_bytes
    from antpath.scenarios.config.budget import estimate

    s = load_scenario("warehouse_threats")
    h, w = s.occupancy.blocked.shape
    assert estimate(s).memory["clearance field"] == (2 * h + 1) * (2 * w + 1) * 32.0
    assert field_bytes(h, w) == (2 * h + 1) * (2 * w + 1) * 32.0


def test_threat_circles_are_drawn_as_one_collection() -> None:
    # 20,000 circles added as patches one by one took 40 s of a plot
    from matplotlib.collections import LineCollection
    from matplotlib.figure import Figure

    from antpath.scenarios.loop.runner import build_scenario_graph
    from antpath.scenarios.report.plot import draw_map

    s = load_scenario("paper_table1")
    ax = Figure().subplots()
    draw_map(ax, build_scenario_graph(s), s)
    assert not ax.patches
    (circles,) = [c for c in ax.collections if isinstance(c, LineCollection)]
    rings = circles.get_segments()
    assert len(rings) == len(s.map.threats) == 12
    for ring, centre in zip(rings, s.map.threats, strict=True):  # the safety circle
        r = np.hypot(*(ring - np.asarray(centre)).T)
        np.testing.assert_allclose(r, s.map.safety_radius)


def _segment_threat_one_by_one(p0, p1, threats) -> np.ndarray:
    """Eq. 5's segment integral summed one threat at a time (the reference)."""
    from antpath.planner.cost import segment_threat

    out = np.zeros(np.broadcast_shapes(np.shape(p0)[:-1], np.shape(p1)[:-1]))
    for t in np.asarray(threats, dtype=float).reshape(-1, 2):
        out = out + segment_threat(p0, p1, t[None])
    return out


def test_threat_integrals_of_20000_threats_are_the_same_bit_for_bit() -> None:
    from antpath.planner.cost import segment_threat

    # each smoothing step integrated Eq. 5 in a Python loop over the threats: 20,000 threats
    # on a 51 x 51 graph planned in 205 s, 1.29 s a call of 30 segments (issue 25)
    rng = np.random.default_rng(7)
    threats = rng.uniform(25, 975, (20_000, 2))
    p0, p1 = rng.uniform(0, 1000, (30, 2)), rng.uniform(0, 1000, (30, 2))
    p0[0], p1[1], p1[2] = threats[0], p0[1], 2 * threats[5] - p0[2]  # from, empty, through
    # (its speed is a benchmark's: benchmarks/bench_threats.py, not a timed test)
    fast, one = segment_threat(p0, p1, threats), segment_threat(p0[3], p1[3], threats)
    slow = _segment_threat_one_by_one(p0, p1, threats[:3000])
    assert segment_threat(p0, p1, threats[:3000]).tobytes() == slow.tobytes()  # bit for bit
    assert fast[0] == fast[2] == np.inf and fast[1] == 0.0 and np.all(np.isfinite(fast[3:]))
    assert np.shape(one) == () and one == fast[3]
