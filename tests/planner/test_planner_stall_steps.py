"""``planner.gf_stall_steps``: the stall stop of ``aco-gf`` counted in ant steps."""

from __future__ import annotations

import numpy as np
import pytest

from antpath.planner import ConfigError, PlannerConfig, Problem, build_graph, plan
from antpath.planner.colony.warm_start import STALL_RTOL, steps_stall

TABLE1 = np.array(
    [[2, 25], [11, 29], [12, 20], [13, 30], [16, 32], [16, 39],
     [20, 38], [21, 27], [22, 32], [24, 19], [28, 37], [37, 34]], dtype=float,
)  # fmt: skip


@pytest.fixture(scope="module")
def table1():
    p = Problem.from_bounds(
        (0, 0, 40, 40), 2.0, threats=TABLE1, start=(0, 0), goal=(40, 40), weight=0.99,
        safety_radius=1.0,
    )  # fmt: skip
    return build_graph(p, 4.0)


def _same(a, b) -> None:
    np.testing.assert_array_equal(a.nodes, b.nodes)
    np.testing.assert_array_equal(a.history.best_cost, b.history.best_cost)
    np.testing.assert_array_equal(a.history.iteration_best_cost, b.history.iteration_best_cost)
    np.testing.assert_array_equal(a.final_pheromone.tau, b.final_pheromone.tau)
    assert a.extra["ant_steps"] == b.extra["ant_steps"]


def test_steps_stall_is_the_iterations_of_that_many_steps() -> None:
    assert steps_stall(0, 1000, 10) == 0  # off
    assert steps_stall(1000, 0, 0) == 0  # nothing walked yet
    assert steps_stall(1000, 1000, 10) == 10  # 100 steps per iteration
    assert steps_stall(1001, 1000, 10) == 11  # rounded up
    assert steps_stall(5, 1000, 10) == 1  # at least one iteration


@pytest.mark.parametrize("kw", [{}, {"snapshot_every": 5}, {"stall": 20}])
def test_a_stall_that_cannot_fire_changes_nothing(table1, kw) -> None:
    # 12 ants x ~30 steps per iteration: 10^7 steps are far more than the 145 iterations
    calls: list[list[int]] = [[], []]
    cfg = PlannerConfig(max_nodes=30)
    runs = []
    for i, steps in enumerate((0, 10**7)):
        c = PlannerConfig(max_nodes=30, gf_stall_steps=steps)
        r = plan(table1.problem, c, np.random.default_rng(3), graph=table1,
                 progress=lambda d, t, i=i: calls[i].append(d), **kw)  # fmt: skip
        runs.append(r)
    _same(*runs)
    if "stall" not in kw:
        assert len(runs[0].history.best_cost) == cfg.iterations
    if "snapshot_every" in kw:
        a, b = runs[0].pheromone, runs[1].pheromone
        np.testing.assert_array_equal(a.iterations, b.iterations)
        np.testing.assert_array_equal(a.values, b.values)
    # the same chunk ends after the first iteration (which the step count is read from)
    assert [d for d in calls[1] if d != 1] == calls[0]


def test_it_stops_after_that_many_steps_without_improvement(table1) -> None:
    cfg = PlannerConfig(max_nodes=30, gf_stall_steps=2000)
    a = plan(table1.problem, cfg, np.random.default_rng(7), graph=table1)
    b = plan(table1.problem, cfg, np.random.default_rng(7), graph=table1)
    full = plan(table1.problem, PlannerConfig(max_nodes=30), np.random.default_rng(7),
                graph=table1)  # fmt: skip
    _same(a, b)
    n = len(a.history.best_cost)
    assert n < 145 and len(full.history.best_cost) == 145
    # the stopped run is the full run's prefix; its best path is the one found by then
    np.testing.assert_array_equal(a.history.best_cost, full.history.best_cost[:n])
    s = steps_stall(2000, a.extra["ant_steps"], n)
    assert 1 <= s < n
    h = a.history.best_cost
    assert h[-1] >= h[-1 - s] * (1 - STALL_RTOL)
    assert a.solved and a.cost == pytest.approx(h[-1])


@pytest.mark.parametrize("algorithm", ["paper", "ant-system"])
def test_other_colonies_ignore_it(table1, algorithm) -> None:
    on = PlannerConfig(algorithm=algorithm, max_nodes=30, gf_stall_steps=1)
    off = PlannerConfig(algorithm=algorithm, max_nodes=30)
    a = plan(table1.problem, on, np.random.default_rng(2), graph=table1)
    b = plan(table1.problem, off, np.random.default_rng(2), graph=table1)
    assert len(a.history.best_cost) == 145
    np.testing.assert_array_equal(a.history.iteration_best_cost, b.history.iteration_best_cost)


@pytest.mark.parametrize("bad", [-1, 2.5, True, "10"])
def test_gf_stall_steps_is_checked(bad: object) -> None:
    with pytest.raises(ConfigError, match=r"planner\.gf_stall_steps.*integer >= 0"):
        PlannerConfig(gf_stall_steps=bad)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("rule", "values"), [("gf_stall_steps", (2000, 20000)), ("stall", (40, 60))]
)
def test_where_a_stall_stops_does_not_depend_on_snapshots_or_progress(table1, rule, values):
    # Each stall rule is checked on its own iterations. They were checked at every chunk end,
    # and snapshots and a progress bar cut chunks of their own: with gf_stall_steps = 2000,
    # seeds 0-5 stopped after 13, 16, 9, 11, 8, 13 iterations plainly and after 15, 20, 10,
    # 15, 10, 15 with a snapshot every 5 (so `antpath run` and `antpath plan` disagreed).
    for value in values:
        for seed in range(6):
            cfg = PlannerConfig(max_nodes=30, **({rule: value} if rule != "stall" else {}))
            kw = {"stall": value} if rule == "stall" else {}
            runs = [
                plan(table1.problem, cfg, np.random.default_rng(seed), graph=table1, **kw, **extra)
                for extra in ({}, {"snapshot_every": 5}, {"progress": lambda d, t: None})
            ]
            ran = [len(r.history.best_cost) for r in runs]
            assert ran[0] == ran[1] == ran[2], (rule, value, seed, ran)
            _same(runs[0], runs[1])
            _same(runs[0], runs[2])
