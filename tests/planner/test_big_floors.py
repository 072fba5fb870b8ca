"""Big floors: the look-ups and tables computed in passes give the values of one pass, bit for
bit, and the runs of narrow nodes agree with walking them one node at a time."""

from __future__ import annotations

import numpy as np
import pytest

from antpath.planner.body import clearance as clearance_mod
from antpath.planner.body import footprint as footprint_mod
from antpath.planner.body.clearance import clearance_field
from antpath.planner.body.footprint import _runs_to_wide, edges_clear
from antpath.planner.cost import edge_cost, edge_cost_table

RES = 0.05


@pytest.fixture(scope="module")
def field():
    rng = np.random.default_rng(7)
    blocked = rng.random((60, 80)) < 0.04
    return clearance_field(blocked, RES, (0.0, 0.0))


def _walk(narrow: np.ndarray, wide: np.ndarray, shape: tuple[int, int], step) -> np.ndarray:
    """:func:`_runs_to_wide` by walking every run node by node."""
    ny, nx = shape
    out = np.zeros(ny * nx, dtype=bool)
    for v in range(ny * nx):
        c, r = v % nx, v // nx
        while 0 <= c < nx and 0 <= r < ny and narrow[c + r * nx]:
            c, r = c + step[0], r + step[1]
        inside = 0 <= c < nx and 0 <= r < ny
        out[v] = inside and bool(wide[c + r * nx]) and not narrow[c + r * nx]
    return out


@pytest.mark.parametrize("step", [(1, 0), (-1, 0), (0, 1), (1, 1), (-1, 1), (1, -1)])
def test_runs_to_wide_match_a_walk(step) -> None:
    rng = np.random.default_rng(3)
    shape = (17, 23)
    n = shape[0] * shape[1]
    for density in (0.0, 0.3, 0.8, 1.0):
        narrow = rng.random(n) < density
        wide = ~narrow & (rng.random(n) < 0.5)
        got = _runs_to_wide(narrow, wide, shape, step)
        np.testing.assert_array_equal(got, _walk(narrow, wide, shape, step))


def test_lookups_in_passes_equal_one_pass(field, monkeypatch) -> None:
    rng = np.random.default_rng(4)
    pts = rng.uniform((0, 0), (4, 3), size=(5000, 2))
    pts[::3] = np.round(pts[::3] / (RES / 2)) * (RES / 2)  # some on the lattice
    need = rng.uniform(0.0, 0.4, size=len(pts))
    whole = field.check(pts, need), field.distance(pts, 0.3)
    monkeypatch.setattr(clearance_mod, "LOOKUP_CHUNK", 97)
    parts = field.check(pts, need), field.distance(pts, 0.3)
    for a, b in zip(whole[0], parts[0], strict=True):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(whole[1], parts[1])
    assert whole[0][0].any() and not whole[0][0].all()  # both decisions occur


@pytest.mark.parametrize("step", [(0.05, 0.0), (0.05, 0.05), (0.0, 0.1), (-0.15, 0.15)])
def test_edges_in_passes_equal_one_pass(field, monkeypatch, step) -> None:
    rng = np.random.default_rng(5)
    a = np.round(rng.uniform((0.3, 0.3), (3.6, 2.6), size=(3000, 2)) / RES) * RES + RES / 2
    b = a + np.asarray(step)
    whole = edges_clear(field, 0.25, a, b)
    monkeypatch.setattr(footprint_mod, "EDGE_CHUNK", 101)
    monkeypatch.setattr(clearance_mod, "LOOKUP_CHUNK", 250)
    np.testing.assert_array_equal(edges_clear(field, 0.25, a, b), whole)
    assert whole.any() and not whole.all()


@pytest.mark.parametrize("weight", [0.0, 0.3, 0.9, 1.0])
def test_edge_cost_table_is_the_elementwise_cost(weight) -> None:
    rng = np.random.default_rng(6)
    length = rng.uniform(0.0, 2.0, size=(1000, 8))
    threat = rng.exponential(3.0, size=(1000, 8))
    usable = rng.random((1000, 8)) < 0.7
    length[~usable] = np.inf
    threat[~usable] = np.inf
    want = np.where(usable, edge_cost(length, threat, weight), np.inf)
    got = edge_cost_table(length, threat, weight, usable, rows=37)
    assert got.dtype == np.float64
    np.testing.assert_array_equal(got, want)
    zero = np.where(usable, 0.0, np.inf)  # a map without threats: no table
    np.testing.assert_array_equal(
        edge_cost_table(length, None, weight, usable, rows=37),
        np.where(usable, edge_cost(length, zero, weight), np.inf),
    )


def test_a_map_without_threats_keeps_no_threat_table() -> None:
    from antpath.planner import Problem, build_graph

    blocked = np.zeros((6, 9), dtype=bool)
    blocked[2:4, 4] = True
    kw = {"start": (0.0, 0.0), "goal": (8.0, 5.0), "weight": 0.5}
    g = build_graph(Problem(xmin=0.0, ymin=0.0, grid=1.0, blocked=blocked,
                            threats=np.zeros((0, 2)), **kw))  # fmt: skip
    assert g.threat_table is None
    np.testing.assert_array_equal(g.threat, np.where(g.nbr >= 0, 0.0, np.inf))
    assert not g.threat.flags.writeable
    # the same graph with a threat far away keeps its table, finite on the same edges
    far = build_graph(Problem(xmin=0.0, ymin=0.0, grid=1.0, blocked=blocked,
                              threats=np.array([[500.0, 500.0]]), **kw))  # fmt: skip
    assert far.threat_table is not None
    np.testing.assert_array_equal(np.isfinite(far.threat), g.nbr >= 0)
