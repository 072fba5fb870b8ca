"""Hand-worked costs (Eq. 1, 4, 5) and the graph rules."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from antpath.planner import (
    ConfigError,
    Problem,
    build_graph,
    edge_cost,
    node_threat,
    path_cost,
    segment_threat,
)
from antpath.planner import cost as cost_mod
from antpath.planner.graph import kernels as graph_kernels
from antpath.planner.graph.build import OPPOSITE

NO_THREATS = np.zeros((0, 2))


def test_straight_edge_without_threats() -> None:
    cost, length, threat = path_cost([[0, 0], [2, 0]], NO_THREATS, 0.5)
    assert (length, threat) == (2.0, 0.0)
    assert cost == pytest.approx(0.5 * 2.0)


def test_diagonal_edge_without_threats() -> None:
    cost, length, _ = path_cost([[0, 0], [2, 2], [4, 4]], NO_THREATS, 0.25)
    assert length == pytest.approx(4.0 * math.sqrt(2.0), rel=1e-15)
    assert cost == pytest.approx(0.75 * 4.0 * math.sqrt(2.0), rel=1e-15)


def test_node_threat_eq5_by_hand() -> None:
    # distances 2 and 1: 1/2^4 + 1/1^4
    eps = node_threat([0.0, 0.0], [[2.0, 0.0], [0.0, -1.0]])
    assert eps == pytest.approx(1.0 / 16.0 + 1.0)


def test_threat_beside_a_segment_by_hand() -> None:
    # threat at distance a = 1 from the midpoint of a segment from s = -1 to s = 1:
    # 2 * (1 / (2 * 1 * 2) + atan(1) / 2) = 1/2 + pi/4
    got = segment_threat([-1.0, 1.0], [1.0, 1.0], [[0.0, 0.0]])
    assert got == pytest.approx(0.5 + math.pi / 4.0, rel=1e-14)


@pytest.mark.parametrize(
    ("p0", "p1", "t"),
    [
        ((0, 0), (2, 0), (1, 1)),
        ((0, 0), (2, 2), (3, 0.5)),
        ((0, 0), (2, 2), (-1, -1.5)),
        ((5, 5), (7, 5), (-20, 4.9)),  # far, nearly on the line: cancellation-prone
        ((0, 0), (2, 0), (4, 0)),  # on the line, outside the segment
    ],
)
def test_closed_form_against_quadrature(p0, p1, t) -> None:
    a, b, th = np.array(p0, float), np.array(p1, float), np.array(t, float)
    length = np.hypot(*(b - a))

    def density(s: float) -> float:
        x = a + (b - a) * s / length
        return 1.0 / np.sum((x - th) ** 2) ** 2

    want, _ = quad(density, 0.0, length, epsabs=0.0, epsrel=1e-13, limit=200)
    assert segment_threat(a, b, th[None]) == pytest.approx(want, rel=1e-9)


def test_threat_on_the_segment_is_infinite() -> None:
    assert segment_threat([0.0, 0.0], [2.0, 0.0], [[1.0, 0.0]]) == np.inf
    assert np.isinf(path_cost([[0, 0], [2, 0]], [[1.0, 0.0]], 0.5)[0])


def test_edge_cost_weights() -> None:
    assert edge_cost(2.0, 3.0, 0.9) == pytest.approx(0.9 * 3.0 + 0.1 * 2.0)


def test_compiled_threat_matches_cost_module() -> None:
    rng = np.random.default_rng(5)
    a = rng.uniform(-50, 50, (4000, 2))
    b = a + rng.choice([-2.0, 0.0, 2.0], size=(4000, 2))
    threats = rng.uniform(-60, 60, (25, 2))
    threats[0] = a[7] + 0.5 * (b[7] - a[7]) + [1e-3, 0.0]  # very close to one segment
    want = segment_threat(a, b, threats)
    got, clear = graph_kernels.edge_geometry(a, b, threats)
    ok = np.isfinite(want)
    assert np.array_equal(np.isfinite(got), ok)
    assert np.max(np.abs(got[ok] - want[ok]) / np.abs(want[ok]).clip(1e-300)) <= 1e-12
    want_clear = np.min([cost_mod.point_segment_distance(t, a, b) for t in threats], axis=0)
    assert np.allclose(clear, want_clear, rtol=1e-12, atol=1e-12)


def small(**kw) -> Problem:
    args = dict(xmin=0.0, ymin=0.0, grid=1.0, blocked=np.zeros((3, 3), bool),
                threats=NO_THREATS, start=(0.0, 0.0), goal=(2.0, 2.0))  # fmt: skip
    args.update(kw)
    return Problem(**args)


def test_graph_edges_are_symmetric_with_costs() -> None:
    p = Problem.from_bounds((0, 0, 10, 8), 2.0, threats=[[3.0, 3.3], [7.0, 1.0]],
                            start=(0, 0), goal=(10, 8), weight=0.7, safety_radius=0.5)  # fmt: skip
    g = build_graph(p)
    for v in range(g.n):
        for k in range(8):
            u = g.nbr[v, k]
            if u >= 0:
                assert g.nbr[u, OPPOSITE[k]] == v
                assert g.cost[u, OPPOSITE[k]] == g.cost[v, k]
                want = path_cost(p.node_xy([v, u]), p.threats, p.weight)[0]
                assert g.cost[v, k] == pytest.approx(want, rel=1e-12)
            else:
                assert g.cost[v, k] == np.inf


def test_corner_cutting_is_forbidden() -> None:
    blocked = np.zeros((3, 3), bool)
    blocked[0, 1] = True  # the cell east of the start
    g = build_graph(small(blocked=blocked))
    assert g.edge_index(0, 4) == -1  # (0,0) -> (1,1) would cut the blocked corner
    assert g.edge_index(3, 7) >= 0  # (0,1) -> (1,2) does not


def test_r_critical_excludes_nodes() -> None:
    # node (1, 1) is 0.5 m from the threat: eps = 1 / 0.5^4 = 16, eta = 1/16
    p = small(threats=np.array([[1.0, 1.5]]))
    g = build_graph(p, r_critical=1.0)
    assert g.eps[4] == pytest.approx(16.0)
    assert not g.usable[4] and "planner.r_critical" in g.node_issue(4)
    assert np.all(g.nbr[4] == -1) and not np.any(g.nbr == 4)
    assert build_graph(p, r_critical=0.05).usable[4]


def test_safety_radius_on_nodes_and_segments() -> None:
    # a threat halfway along the edge (0,0)-(1,0): both nodes are 0.5 away
    p = small(threats=np.array([[0.5, 0.02]]), safety_radius=0.4, goal=(2.0, 2.0))
    g = build_graph(p)
    assert g.usable[0] and g.usable[1]
    assert g.edge_index(0, 1) == -1  # the segment passes 0.02 m from the threat
    p2 = small(threats=np.array([[1.0, 1.1]]), safety_radius=0.5)
    assert not build_graph(p2).usable[4]  # node (1, 1) is 0.1 m from the threat


def test_start_or_goal_errors() -> None:
    blocked = np.zeros((3, 3), bool)
    blocked[2, 2] = True
    with pytest.raises(ConfigError, match=r"map\.goal.*blocked"):
        build_graph(small(blocked=blocked))
    with pytest.raises(ConfigError, match=r"map\.start.*safety_radius"):
        build_graph(small(threats=np.array([[0.1, 0.0]]), safety_radius=0.5))
    with pytest.raises(ConfigError, match="same grid node"):
        build_graph(small(goal=(0.2, 0.1)))
