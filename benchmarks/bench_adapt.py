"""The paper's adaptivity claim: a new threat needs no roadmap rebuild, only a re-plan.

For each trial a new threat appears on the current plan (at a random interior waypoint,
nudged off the lattice); the graph is rebuilt (the only "map" the colony has) and the colony
re-plans from scratch. Printed per case: graph rebuild time, colony time, the gap of the new
plan against the new exact optimum, and whether the new plan avoids the new threat's safety
zone. Ratios are against the original plan's time measured in the same run.

    python benchmarks/bench_adapt.py [--quick]
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from antpath.planner import build_graph, plan  # noqa: E402
from antpath.planner.cost import point_segment_distance  # noqa: E402
from antpath.planner.warmup import warm_up  # noqa: E402
from antpath.scenarios.config.loader import load_scenario  # noqa: E402


def trial(name: str, weight: float | None, seed: int) -> dict[str, float]:
    """One new-threat trial on bundled scenario ``name``."""
    sc = load_scenario(name)
    rng = np.random.default_rng(seed)
    problem = sc.problem()
    if weight is not None:
        problem = replace(problem, weight=weight)
    t0 = time.perf_counter()
    graph = build_graph(problem, sc.planner.r_critical)
    t1 = time.perf_counter()
    first = plan(problem, sc.planner, rng, graph=graph)
    wp = first.waypoints
    i = int(rng.integers(2, len(wp) - 2))
    new = wp[i] + rng.uniform(-0.3, 0.3, 2) * problem.grid
    problem2 = replace(problem, threats=np.vstack([problem.threats, new]))
    t2 = time.perf_counter()
    graph2 = build_graph(problem2, sc.planner.r_critical)
    t3 = time.perf_counter()
    second = plan(problem2, sc.planner, rng, graph=graph2)
    clear = (
        float(point_segment_distance(new, second.waypoints[:-1], second.waypoints[1:]).min())
        if second.solved
        else float("nan")
    )
    return {
        "graph0_s": t1 - t0,
        "plan0_s": first.time_s,
        "graph_s": t3 - t2,
        "plan_s": second.time_s,
        "gap": second.gap if second.solved else float("nan"),
        "solved": float(second.solved),
        "clearance_m": clear,
        "safety_m": problem.safety_radius,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="5 trials per case instead of 20")
    args = ap.parse_args()
    warm_up()
    trials = 5 if args.quick else 20
    cases = [("paper_table1", 0.5), ("paper_table1", 0.99), ("arena_threats", None),
             ("random64_threats", None)]  # fmt: skip
    print(f"new threat on the current plan, {trials} trials per case, re-planned from scratch")
    header = ("case", "solved", "median gap %", "worst gap %", "min clearance m",
              "rebuild ms", "re-plan ms", "re-plan / first plan")  # fmt: skip
    print(" | ".join(header))
    for name, w in cases:
        rows = [trial(name, w, s) for s in range(trials)]
        gaps = np.array([r["gap"] for r in rows if r["solved"]])
        label = name + (f" w={w}" if w is not None else "")
        ratio = np.median([r["plan_s"] / r["plan0_s"] for r in rows])
        print(
            f"{label} | {sum(r['solved'] for r in rows):.0f}/{trials} | "
            f"{100 * np.median(gaps):.2f} | {100 * gaps.max():.2f} | "
            f"{min(r['clearance_m'] for r in rows):.2f} (safety {rows[0]['safety_m']:g}) | "
            f"{1000 * np.median([r['graph_s'] for r in rows]):.1f} | "
            f"{1000 * np.median([r['plan_s'] for r in rows]):.1f} | {ratio:.2f}"
        )


if __name__ == "__main__":
    main()
