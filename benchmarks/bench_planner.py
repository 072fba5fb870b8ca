"""Planner benchmark: quality against the exact optimum, and speed.

Run ``python benchmarks/bench_planner.py [--quick]`` from the repository root. Prints:

1. quality on Table I (weights 0.5 / 0.9 / 0.99, paper budget) and on the shared maps: per
   algorithm the success rate, median and worst gap to the exact optimum, mean arrival rate;
2. speed: warm time per plan on Table I for each colony and for python-motion-planning
   1.1.1's ACO on the same map and budget (timed in this run), and ant-steps per second on a
   512 x 512 open map.

python-motion-planning is GPL-3.0: it is imported here only, never by ``planner``.
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np
from cases import MAPS, Case, map_case, table1

from antpath.planner import PlannerConfig, Problem, build_graph, plan
from antpath.planner.colony.run import run_colony

COLONIES = ("aco-gf", "paper", "ant-system")


def quality(cases: list[Case], seeds: int) -> None:
    print(f"\n## Quality ({seeds} seeds each; gap = cost / exact optimum - 1)\n")
    print("| case | algorithm | success | median gap | worst gap | mean arrival | ms/plan |")
    print("|---|---|---|---|---|---|---|")
    for case in cases:
        for algo in COLONIES:
            cfg = PlannerConfig(**{**case.config.__dict__, "algorithm": algo})
            res = [
                plan(case.problem, cfg, np.random.default_rng(s), graph=case.graph)
                for s in range(seeds)
            ]
            ok = [r for r in res if r.solved]
            gaps = np.array([r.gap for r in ok])
            med = f"{100 * np.median(gaps):.2f} %" if len(ok) else "-"
            worst = f"{100 * gaps.max():.2f} %" if len(ok) else "-"
            arr = np.mean([r.arrival_rate for r in res])
            ms = 1e3 * np.median([r.time_s for r in res])
            print(
                f"| {case.name} | {algo} | {len(ok)}/{seeds} | {med} | {worst} | "
                f"{100 * arr:.1f} % | {ms:.1f} |"
            )


def _pmp_aco(case: Case, ants: int, iterations: int) -> tuple[float, float]:
    """Time and path length of python-motion-planning's ACO on the case's usable grid."""
    import python_motion_planning as pmp

    g, p = case.graph, case.problem
    grid = pmp.Grid(p.nx + 2, p.ny + 2)  # pmp adds a wall round the border: shift by one
    obstacles = set(grid.obstacles)
    for v in np.flatnonzero(~g.usable):
        obstacles.add((int(v % p.nx) + 1, int(v // p.nx) + 1))
    grid.update(obstacles)
    s, t = g.start, g.goal
    planner = pmp.ACO(
        (s % p.nx + 1, s // p.nx + 1),
        (t % p.nx + 1, t // p.nx + 1),
        grid,
        n_ants=ants,
        max_iter=iterations,
    )
    t0 = time.perf_counter()
    cost, _path, _ = planner.plan()
    return time.perf_counter() - t0, float(cost) * p.grid if cost else float("nan")


def speed(runs: int, pmp_runs: int) -> None:
    case = table1(0.5)
    print(
        f"\n## Speed: Table I, paper budget (12 ants x 145 iterations), median of {runs} warm "
        "runs\n"
    )
    print("| planner | ms/plan (colony only) | ms/plan (incl. exact optimum) | vs pmp ACO |")
    print("|---|---|---|---|")
    times: dict[str, tuple[float, float]] = {}
    for algo in COLONIES:
        cfg = PlannerConfig(**{**case.config.__dict__, "algorithm": algo})
        plan(case.problem, cfg, np.random.default_rng(0), graph=case.graph)  # warm
        inner, outer = [], []
        for s in range(runs):
            t0 = time.perf_counter()
            r = plan(case.problem, cfg, np.random.default_rng(s), graph=case.graph)
            outer.append(time.perf_counter() - t0)
            inner.append(r.time_s)
        times[algo] = (float(np.median(inner)), float(np.median(outer)))
    pmp_t = [_pmp_aco(case, 12, 145) for _ in range(pmp_runs)]
    base = float(np.median([t for t, _ in pmp_t]))
    for algo, (inner, outer) in times.items():
        print(f"| {algo} | {1e3 * inner:.2f} | {1e3 * outer:.2f} | {base / inner:.0f}x faster |")
    opt = plan(
        case.problem,
        PlannerConfig("dijkstra", max_nodes=0),
        np.random.default_rng(0),
        graph=case.graph,
    )
    print(
        f"| python-motion-planning 1.1.1 ACO | {1e3 * base:.0f} | - | 1x (baseline, median of "
        f"{pmp_runs}; its path {pmp_t[0][1]:.1f} m vs shortest-cost path {opt.length:.1f} m) |"
    )

    print("\n## Ant-steps per second, 512 x 512 open map (aco-gf, 32 ants, no node limit)\n")
    lat = {mb: memory_latency_ns(mb) for mb in (1, 16)}
    print(
        f"This machine's dependent-load latency (pointer chase, median of 3): {lat[1]:.0f} ns "
        f"through 1 MB, {lat[16]:.0f} ns through 16 MB (the size of aco-gf's pheromone table "
        "here).\n"
    )
    p = Problem.from_bounds(
        (0, 0, 511, 511), 1.0, threats=np.zeros((0, 2)), start=(0, 0), goal=(511, 511)
    )
    g = build_graph(p, 0.0)
    print(
        "Warm: 5 plans (seeds 0-4) on one graph, its per-graph tables cached (as for re-plans "
        "with other seeds or budgets): the median, the slowest and the fastest rate of the five, "
        "each the plan's ant-steps over its whole call (the seeds walk 1.0-2.1 M steps; the "
        "window re-routing costs about the same per plan, so seeds with fewer steps rate "
        "lower); first: a new graph object each time (guidance "
        "field, weight tables and edge mask built inside the call), the best of 3.\n"
    )
    print(
        "| algorithm | iterations | ant-steps (median) | colony s (median) | kernel s (median) "
        "| M steps/s colony, median | slowest | fastest | M steps/s kernel, median "
        "| first plan: M steps/s |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for algo in COLONIES:
        cfg = PlannerConfig(algorithm=algo, ants=32, iterations=40, max_nodes=0, r_critical=0.0)
        run_colony(g, cfg, np.random.default_rng(0))  # warm
        warm = [run_colony(g, cfg, rng) for rng in _rngs(5)]
        rates = [o.ant_steps / o.time_s / 1e6 for o in warm]
        first = [run_colony(dataclasses.replace(g), cfg, rng) for rng in _rngs(3)]
        frate = max(o.ant_steps / o.time_s / 1e6 for o in first)
        print(
            f"| {algo} | 40 | {_med([o.ant_steps for o in warm]):,.0f} | "
            f"{_med([o.time_s for o in warm]):.3f} | {_med([o.kernel_s for o in warm]):.3f} | "
            f"{_med(rates):.1f} | {min(rates):.1f} | {max(rates):.1f} | "
            f"{_med([o.ant_steps / o.kernel_s / 1e6 for o in warm]):.1f} | {frate:.1f} |"
        )


def _rngs(k: int) -> list[np.random.Generator]:
    """Generators of seeds ``0 .. k - 1``."""
    return [np.random.default_rng(s) for s in range(k)]


def _med(xs: list[float] | list[int]) -> float:
    return float(np.median(xs))


def memory_latency_ns(mbytes: float, loads: int = 1_000_000) -> float:
    """Median time of one dependent load (a pointer chase) through ``mbytes`` MB, in ns.

    The ants' walk on a 512 x 512 map waits for such loads (each step's choice decides which
    rows it reads next), so this machine's figure is printed beside the walk's rate.
    """
    from antpath._numba import njit

    @njit(cache=False)
    def chase(nxt: np.ndarray, steps: int) -> int:  # pragma: no cover - compiled
        v = 0
        for _ in range(steps):
            v = nxt[v, 0]
        return v

    n = max(2, int(mbytes * 2**20) // 64)  # one 64-byte row per node: one cache line each
    order = np.random.default_rng(0).permutation(n)
    nxt = np.zeros((n, 8), np.int64)
    nxt[order, 0] = np.roll(order, 1)  # one cycle through every row, in random order
    chase(nxt, 10)
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        chase(nxt, loads)
        times.append((time.perf_counter() - t0) / loads * 1e9)
    return float(np.median(times))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer seeds and runs")
    args = ap.parse_args()
    t0 = time.perf_counter()
    from antpath.planner.warmup import warm_up

    print(f"JIT warm-up (compile or load cache): {warm_up():.2f} s")
    seeds = 5 if args.quick else 20
    cases = [table1(w) for w in (0.5, 0.9, 0.99)]
    quality(cases, seeds)
    maps = [map_case(m) for m in MAPS]
    for c in maps:
        print(
            f"\n{c.name}: {c.problem.nx} x {c.problem.ny}, start {c.problem.start}, goal "
            f"{c.problem.goal}, {len(c.problem.threats)} threats, weight {c.problem.weight}, "
            f"budget {c.config.ants} ants x {c.config.iterations} iterations, "
            "max_nodes 0"
        )
    quality(maps, 3 if args.quick else 10)
    speed(5 if args.quick else 21, 1 if args.quick else 3)
    print(f"\ntotal {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
