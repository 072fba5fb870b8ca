"""Re-planning on big floors after an added threat (issue 21): warm against cold, priced exactly.

For each held-out floor of about ``--cells`` cells (``benchmarks/big_floors.py``, seeds from
``--seed``, planned at its 0.03 m resolution), the scenario's ``aco-gf`` plan is made, then a
threat is dropped on it (at ``--at`` of its waypoints, 1 m beside the path so that the path's
own nodes stay usable where it passes) and the goal is re-planned from the start, as
``antpath run``'s online re-planning does (``scenarios/loop/online.py``):

* the graph update (``planner.replan.add_threats``), wall seconds;
* the warm re-plan: the colony from the last run's pheromone (``planner.replan.map_pheromone``),
  stopped after ``replan.stall_iterations`` iterations without a gain; its colony seconds
  (``PlanResult.time_s``), iterations until it was within 1 % of the new optimum, and its gap;
* the cold re-plan: the same budget and seed from fresh pheromone;
* the exact optimum of the updated graph (``planner.exact.dijkstra.solve_exact``), seconds.

Printed per floor and as median / worst over the floors, against issue 21's target (median
re-plan, graph update plus colony, <= 1 s at 1.7 M nodes). The same run's first plan's colony
time is the baseline (the ratio shows what the warm start saves).

    python benchmarks/bench_replan_big.py [--cells 1.7e6] [--floors 3] [--seed 100]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

import big_floors  # noqa: E402
from bench_replan import to_within  # noqa: E402

from antpath.planner.api import plan  # noqa: E402
from antpath.planner.exact.dijkstra import solve_exact  # noqa: E402
from antpath.planner.replan import add_threats, map_pheromone  # noqa: E402
from antpath.planner.warmup import warm_up_replan  # noqa: E402
from antpath.scenarios.config.loader import load_scenario  # noqa: E402
from antpath.scenarios.loop.runner import build_scenario_graph  # noqa: E402

TARGET_S = 1.0


def one_floor(folder: Path, cells: float, seed: int, at: float) -> dict:
    path = big_floors.scenario(folder, f"replan_{seed}", cells, seed, 0.03)
    sc = load_scenario(path)
    graph = build_scenario_graph(sc)
    cfg, stall = sc.planner, sc.replan.stall_iterations
    first = plan(graph.problem, cfg, np.random.default_rng(1), graph=graph)
    wp = np.asarray(first.waypoints)
    i = int(at * (len(wp) - 1))
    d = wp[min(i + 1, len(wp) - 1)] - wp[max(i - 1, 0)]
    side = np.array([-d[1], d[0]]) / max(float(np.hypot(*d)), 1e-9)
    threat = wp[i] + 1.0 * side
    t0 = time.perf_counter()
    new = add_threats(graph, [threat])
    update_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    warm_ph = map_pheromone(first.final_pheromone, new)
    map_s = time.perf_counter() - t0
    warm = plan(new.problem, cfg, np.random.default_rng(2), graph=new, warm=warm_ph, stall=stall)
    cold = plan(new.problem, cfg, np.random.default_rng(2), graph=new, stall=stall)
    t0 = time.perf_counter()
    solve_exact(new)
    exact_s = time.perf_counter() - t0
    row = {"seed": seed, "nodes": graph.problem.n, "first_s": first.time_s,
           "update_s": update_s, "map_s": map_s, "exact_s": exact_s,
           "replan_s": update_s + map_s + warm.time_s}  # fmt: skip
    for name, res in (("warm", warm), ("cold", cold)):
        best = np.asarray(res.history.best_cost)
        row |= {f"{name}_s": res.time_s, f"{name}_it": to_within(best, res.optimal_cost),
                f"{name}_iters": best.size, f"{name}_gap": res.gap}  # fmt: skip
    return row


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cells", type=float, default=1.7e6)
    ap.add_argument("--floors", type=int, default=3)
    ap.add_argument("--seed", type=int, default=100, help="first held-out floor seed")
    ap.add_argument("--at", type=float, default=0.4, help="where on the plan the threat drops")
    args = ap.parse_args()
    warm_up_replan()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for seed in range(args.seed, args.seed + args.floors):
            rows.append(one_floor(Path(tmp), args.cells, seed, args.at))
            r = rows[-1]
            print(f"floor {r['seed']} ({r['nodes']:,} nodes): first plan {r['first_s']:.2f} s; "
                  f"update {r['update_s']:.2f} s + pheromone {r['map_s']:.2f} s; warm "
                  f"{r['warm_s']:.2f} s, {r['warm_iters']} iterations, within 1 % at "
                  f"{r['warm_it']:g}, gap {100 * r['warm_gap']:.3f} %; cold {r['cold_s']:.2f} s, "
                  f"{r['cold_iters']} iterations, within 1 % at {r['cold_it']:g}, gap "
                  f"{100 * r['cold_gap']:.3f} %; exact {r['exact_s']:.2f} s",
                  flush=True)  # fmt: skip
    re = [r["replan_s"] for r in rows]
    med, worst = statistics.median(re), max(re)
    verdict = "met" if med <= TARGET_S else "NOT met"
    vs_cold = statistics.median(r["warm_s"] / r["cold_s"] for r in rows)
    vs_first = statistics.median(r["warm_s"] / r["first_s"] for r in rows)
    print(f"re-plan (update + pheromone + warm colony) over {len(rows)} floors: median {med:.2f} s "
          f"({verdict}, target {TARGET_S:g} s), worst {worst:.2f} s; warm / cold colony time "
          f"{vs_cold:.2f} (median), warm / first plan {vs_first:.2f}")  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
