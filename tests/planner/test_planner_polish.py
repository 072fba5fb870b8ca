"""``planner.colony.polish``: the last, wide re-routing pass of ``aco-gf`` (``gf_final_window``)."""

from __future__ import annotations

import dataclasses
import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

from antpath.planner import ConfigError, PlannerConfig, plan

BENCH = Path(__file__).resolve().parents[2] / "benchmarks"


def _bench(name: str):
    spec = importlib.util.spec_from_file_location(f"_bench_{name}", BENCH / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod  # (its dataclasses look their module up)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def braid_query(tmp_path_factory: pytest.TempPathFactory):
    # a braided maze (loops in 2-cell corridors) with the benchmark's 15 threats: its longest
    # quick query, where the run's 64-node windows cannot reach the detour round a loop
    sm = _bench("synthetic_maps")
    path = tmp_path_factory.mktemp("maps") / "braid64-2-0.map"
    path.write_text(sm.to_movingai(sm.generate("braid", 64, 2, 0)))
    return _bench("bench_longqueries").long_queries(path, "threats", True)[0]


def test_the_last_pass_repairs_a_loop_detour_and_changes_nothing_before_it(braid_query) -> None:
    g = dataclasses.replace(braid_query.graph)
    off = plan(g.problem, PlannerConfig(gf_final_window=0), np.random.default_rng(1), graph=g)
    on = plan(g.problem, PlannerConfig(), np.random.default_rng(1), graph=g)
    assert off.solved and on.solved
    assert off.gap > 0.02  # the failure found on the held-out braided mazes (3.46 % here)
    assert on.gap < 1e-9  # the exact optimum, found over the cells the ants walked
    # the iterations are the same run; only the best cost after the last one moves
    h0, h1 = off.history, on.history
    assert np.array_equal(h0.iteration_best_cost, h1.iteration_best_cost)
    assert np.array_equal(h0.best_cost[:-1], h1.best_cost[:-1])
    assert h1.best_cost[-1] == pytest.approx(on.cost) and h1.best_cost[-1] < h0.best_cost[-1]
    assert on.best_iteration == len(h1.best_cost)  # counted as found in the last iteration
    assert on.extra["best_paths"][-1][1].shape == on.waypoints.shape


@pytest.mark.parametrize("seed", [0, 2])
def test_the_last_pass_never_makes_a_plan_worse(braid_query, seed: int) -> None:
    g = dataclasses.replace(braid_query.graph)
    for cfg in (PlannerConfig(iterations=20), PlannerConfig(iterations=20, max_nodes=120)):
        off = plan(g.problem, dataclasses.replace(cfg, gf_final_window=0),
                   np.random.default_rng(seed), graph=g)  # fmt: skip
        on = plan(g.problem, cfg, np.random.default_rng(seed), graph=g)
        assert on.solved == off.solved
        if on.solved:
            assert on.cost <= off.cost
            assert g.check_path(on.nodes, cfg.max_nodes) is None


@pytest.mark.parametrize("bad", [1, -3, 2.5, True, "256"])
def test_gf_final_window_is_checked(bad: object) -> None:
    with pytest.raises(ConfigError, match=r"planner\.gf_final_window"):
        PlannerConfig(gf_final_window=bad)  # type: ignore[arg-type]
