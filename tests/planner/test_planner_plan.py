"""``planner.plan``: every algorithm's path is valid, priced by ``path_cost``, reproducible."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from antpath.planner import NO_PATH, SOLVED, PlannerConfig, Problem, build_graph, path_cost, plan
from antpath.planner.colony.run import explorers

TABLE1 = np.array(
    [[2, 25], [11, 29], [12, 20], [13, 30], [16, 32], [16, 39],
     [20, 38], [21, 27], [22, 32], [24, 19], [28, 37], [37, 34]], dtype=float,
)  # fmt: skip
COLONIES = ("aco-gf", "paper", "ant-system")


def table1(weight: float = 0.5) -> Problem:
    return Problem.from_bounds(
        (0, 0, 40, 40), 2.0, threats=TABLE1, start=(0, 0), goal=(40, 40), weight=weight,
        safety_radius=1.0,
    )  # fmt: skip


@pytest.fixture(scope="module")
def t1_graph():
    p = table1(0.99)
    return p, build_graph(p, 4.0)


@pytest.mark.parametrize("algorithm", [*COLONIES, "dijkstra"])
def test_paths_are_valid_and_priced(algorithm: str, t1_graph) -> None:
    p, g = t1_graph
    # no node limit so that the paper's and the ant system's ants can arrive too
    cfg = PlannerConfig(algorithm=algorithm, max_nodes=0, iterations=30)
    res = plan(p, cfg, np.random.default_rng(3), graph=g)
    assert res.status == SOLVED, res.message
    assert g.check_path(res.nodes) is None
    cost, length, threat = path_cost(res.waypoints, p.threats, p.weight)
    assert (res.cost, res.length, res.threat_cost) == (cost, length, threat)
    assert res.optimal_cost == pytest.approx(
        plan(p, PlannerConfig("dijkstra", max_nodes=0), np.random.default_rng(0), graph=g).cost
    )
    assert res.gap == pytest.approx(res.cost / res.optimal_cost - 1.0)
    assert res.gap >= 0.0  # nothing beats the exact optimum; rounding residues read 0.0
    if algorithm != "dijkstra":
        assert res.history.best_cost.shape == (30,)
        assert 1 <= res.best_iteration <= 30
        assert res.history.best_cost[-1] == pytest.approx(res.cost)
        best = res.history.best_cost[res.best_iteration - 1 :]
        assert np.all(np.isfinite(best)) and np.all(np.diff(best) <= 0)
        assert np.all(
            np.isinf(res.history.best_cost[: res.best_iteration - 1])
            | (res.history.best_cost[: res.best_iteration - 1] > res.cost)
        )
        assert 0.0 < res.arrival_rate <= 1.0


def test_gap_clamps_rounding_residues_and_refuses_real_negatives() -> None:
    from antpath.planner.api import _PRICE_RTOL, _gap

    assert _gap(28.4055 * (1 - 3e-16), 28.4055) == 0.0  # the -3.3e-16 of the issue
    assert _gap(1.0 - 0.5 * _PRICE_RTOL, 1.0) == 0.0
    assert _gap(1.25, 1.0) == 0.25 and _gap(2.0, 0.0) == math.inf
    with pytest.raises(RuntimeError, match="beats the exact optimum"):
        _gap(0.99, 1.0)


def test_aco_gf_meets_the_node_limit_and_is_near_optimal(t1_graph) -> None:
    p, g = t1_graph
    res = plan(p, PlannerConfig(max_nodes=30), np.random.default_rng(7), graph=g)
    assert res.solved and len(res.nodes) <= 30
    assert res.arrival_rate > 0.9
    assert res.gap < 0.05


@pytest.mark.parametrize("algorithm", COLONIES)
def test_same_seed_same_path(algorithm: str, t1_graph) -> None:
    p, g = t1_graph
    cfg = PlannerConfig(algorithm=algorithm, max_nodes=0, iterations=20)
    a = plan(p, cfg, np.random.default_rng(11), graph=g)
    b = plan(
        p, cfg, np.random.default_rng(11), graph=g, snapshot_every=3, progress=lambda i, n: None
    )
    assert np.array_equal(a.nodes, b.nodes)
    assert np.array_equal(a.history.iteration_best_cost, b.history.iteration_best_cost)
    assert np.array_equal(a.history.arrival_rate, b.history.arrival_rate)


def test_different_seeds_different_colonies(t1_graph) -> None:
    p, g = t1_graph
    cfg = PlannerConfig(iterations=5, gf_local_search=False)
    runs = [plan(p, cfg, np.random.default_rng(s), graph=g) for s in range(4)]
    histories = {tuple(r.history.iteration_best_cost) for r in runs}
    assert len(histories) > 1


def test_pheromone_snapshots_and_progress(t1_graph) -> None:
    p, g = t1_graph
    calls = []
    res = plan(p, PlannerConfig(iterations=20), np.random.default_rng(0), graph=g,
               snapshot_every=4, progress=lambda i, n: calls.append((i, n)))  # fmt: skip
    snaps = res.pheromone
    assert snaps is not None
    assert snaps.values.shape == (5, p.ny, p.nx) and snaps.values.dtype == np.float32
    assert snaps.iterations.tolist() == [4, 8, 12, 16, 20]
    assert calls[-1] == (20, 20) and all(n == 20 for _, n in calls)
    # unusable nodes carry no pheromone, the path's nodes carry the most
    assert np.all(snaps.values[-1].reshape(-1)[~g.usable] == 0.0)
    last = snaps.values[-1].reshape(-1)
    assert last[res.nodes[:-1]].mean() > 1.1 * last[g.usable].mean()
    assert plan(p, PlannerConfig(iterations=3), np.random.default_rng(0), graph=g).pheromone is None


def test_snapshots_stay_on_their_grid_when_the_improvement_log_grows(t1_graph) -> None:
    # At the paper budget with L_m = 30 (the paper_table1 scenario) the best path improves
    # often enough on these seeds that the kernel's log of improved paths fills and the
    # kernel stops early to grow it. The run must resume on the chunk grid: it resumed from
    # where it stopped, so 1 of the 72 snapshots of a recording (every 2nd iteration) was kept.
    p, g = t1_graph
    cfg = PlannerConfig(max_nodes=30)
    for seed in (0, 1):
        res = plan(p, cfg, np.random.default_rng(seed), graph=g, snapshot_every=2)
        assert res.pheromone is not None
        assert res.pheromone.iterations.tolist() == list(range(2, cfg.iterations + 1, 2))
        plain = plan(p, cfg, np.random.default_rng(seed), graph=g)  # chunks change no plan
        np.testing.assert_array_equal(res.nodes, plain.nodes)
        np.testing.assert_array_equal(res.history.best_cost, plain.history.best_cost)


@pytest.mark.parametrize("algorithm", ["aco-gf", "paper", "ant-system"])
def test_the_largest_q_keeps_pheromone_finite_without_warnings(algorithm: str) -> None:
    # planner.q = 1e40 overflowed the float32 snapshots (1e308 also float64 sums), printing
    # numpy RuntimeWarnings; the config now stops at MAX_Q, where nothing overflows even on a
    # short, cheap path (weight 0: the cost is the length, 2 m steps)
    import warnings

    from antpath.planner.config import MAX_Q

    with pytest.raises(ValueError, match=r"planner\.q"):
        PlannerConfig(q=MAX_Q * 10)
    p = Problem(xmin=0.0, ymin=0.0, grid=2.0, blocked=np.zeros((3, 3), bool),
                threats=np.zeros((0, 2)), start=(0.0, 0.0), goal=(4.0, 4.0),
                weight=0.0)  # fmt: skip
    cfg = PlannerConfig(algorithm=algorithm, q=MAX_Q, iterations=20, ants=32, tau_max=1e300)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res = plan(p, cfg, np.random.default_rng(0), snapshot_every=1)
    assert res.pheromone is not None and np.all(np.isfinite(res.pheromone.values))


def test_no_path_is_a_status() -> None:
    blocked = np.zeros((6, 6), bool)
    blocked[:, 3] = True
    p = Problem(
        xmin=0.0, ymin=0.0, grid=1.0, blocked=blocked, threats=np.zeros((0, 2)),
        start=(0.0, 0.0), goal=(5.0, 5.0),
    )  # fmt: skip
    for algorithm in (*COLONIES, "dijkstra"):
        res = plan(p, PlannerConfig(algorithm=algorithm, iterations=3), np.random.default_rng(0))
        assert res.status == NO_PATH
        assert "cannot be reached" in res.message
        assert len(res.waypoints) == 0 and math.isinf(res.cost)


def test_max_nodes_too_small_is_explained() -> None:
    p = table1()
    res = plan(p, PlannerConfig(max_nodes=15, iterations=3), np.random.default_rng(0))
    assert res.status == NO_PATH
    assert "planner.max_nodes = 15" in res.message and "21" in res.message


def test_paper_as_written_reports_its_arrival_rate(t1_graph) -> None:
    p, g = t1_graph
    res = plan(
        p, PlannerConfig(algorithm="paper", iterations=20), np.random.default_rng(0), graph=g
    )
    # the honest figure, whatever it is, is reported
    assert res.arrival_rate == pytest.approx(res.history.arrival_rate.mean())
    if not res.solved:
        assert "no ant reached the goal" in res.message


def test_aco_gf_finds_the_optimum_corridor_on_a_cluttered_map() -> None:
    """On random-64-64-20 the greedy colony settled in a corridor 1.8-2.3 % worse.

    Before the window re-routing every seed ended 1.81-2.33 % above the optimum (12 ants x 80
    iterations); with it they end within 0.7 %.
    """
    from pathlib import Path

    from antpath.planner import load_map

    blocked = load_map(
        Path(__file__).resolve().parents[2] / "scenarios/data/maps/random-64-64-20.map"
    )
    threats = np.array(
        [[60.625, 53.125], [51.875, 56.875], [21.875, 69.375], [49.375, 61.875],
         [13.125, 25.625], [49.375, 10.625], [4.375, 31.875], [33.125, 30.625],
         [49.375, 66.875], [38.125, 3.125]],
    )  # fmt: skip
    p = Problem(
        xmin=0.0, ymin=0.0, grid=1.25, blocked=blocked, threats=threats, start=(6.25, 6.25),
        goal=(73.75, 73.75), weight=0.9, safety_radius=1.0,
    )  # fmt: skip
    g = build_graph(p, 4.0)
    cfg = PlannerConfig(ants=12, iterations=80, max_nodes=0)
    gaps = [plan(p, cfg, np.random.default_rng(s), graph=g).gap for s in range(4)]
    assert max(gaps) < 0.01, gaps


def test_best_paths_record_every_improvement(t1_graph) -> None:
    p, g = t1_graph
    res = plan(p, PlannerConfig(max_nodes=30), np.random.default_rng(5), graph=g)
    paths = res.extra["best_paths"]
    assert len(paths) >= 2  # enough to grow the improvement log (L_m = 30: 62 entries)
    its = [it for it, _ in paths]
    costs = [path_cost(w, p.threats, p.weight)[0] for _, w in paths]
    assert its == sorted(set(its)) and its[-1] == res.best_iteration
    assert all(b < a for a, b in itertools.pairwise(costs))
    assert all(w.ndim == 2 and w.shape[1] == 2 for _, w in paths)
    np.testing.assert_array_equal(paths[-1][1], res.waypoints)
    chunked = plan(
        p, PlannerConfig(max_nodes=30), np.random.default_rng(5), graph=g, progress=lambda *_: 0
    )
    assert [it for it, _ in chunked.extra["best_paths"]] == its


@pytest.mark.parametrize("threat", [(35.63, 39.62), (32.12, 33.43)])
def test_aco_gf_replans_around_a_new_threat_near_the_goal(threat) -> None:
    # a threat dropped on the Table I plan near the goal (bench_adapt): the optimum (27 nodes)
    # passes it on the side the greedy guidance does not lead to first; without explorer ants
    # (gf_explore_fraction = 0) 3 of these 8 seeds ended 1.8-6.2 % above it
    p = Problem.from_bounds(
        (0, 0, 40, 40), 2.0, threats=np.vstack([TABLE1, threat]), start=(0, 0),
        goal=(40, 40), weight=0.99, safety_radius=1.0,
    )  # fmt: skip
    g = build_graph(p, 4.0)
    gaps = [
        plan(p, PlannerConfig(max_nodes=30), np.random.default_rng(s), graph=g).gap
        for s in range(8)
    ]
    assert max(gaps) < 0.005, gaps


def test_explorer_ants() -> None:
    assert explorers(PlannerConfig(max_nodes=30)) == 3  # 25 % of 12 ants
    assert explorers(PlannerConfig(gf_explore_fraction=0.0)) == 0
    assert explorers(PlannerConfig(gf_explore_fraction=0.01)) == 1
    assert explorers(PlannerConfig(gf_explore_fraction=1.0)) == 12
    assert explorers(PlannerConfig(algorithm="paper")) == 0
    for bad in ({"gf_explore_fraction": -0.1}, {"gf_explore_fraction": 1.5},
                {"gf_explore_gamma": -1.0}):  # fmt: skip
        with pytest.raises(ValueError, match=f"planner.{next(iter(bad))}"):
            PlannerConfig(**bad)
