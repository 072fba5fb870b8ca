"""The paper's tracking claim: the guided colony's path is shorter and tracked with less
steady-state error than the classical ant system's.

For Table I at two weights, each planner plans with the scenario's budget (the literal
``paper`` colony and ``ant-system`` with L_m lifted, since with L_m = 30 none of their ants
arrive), and the simulated robot drives every plan. Printed per planner: plans found, median
path length, median corners, and the median tracking figures over the seeds.

    python benchmarks/bench_claims.py [--quick]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from antpath.scenarios.closed_loop import drive  # noqa: E402
from antpath.scenarios.loader import load_scenario  # noqa: E402
from antpath.scenarios.runner import plan_scenario  # noqa: E402

PLANNERS = [
    ("aco-gf", ["planner.algorithm=aco-gf"]),
    ("paper, no L_m", ["planner.algorithm=paper", "planner.max_nodes=0"]),
    ("ant-system, no L_m", ["planner.algorithm=ant-system", "planner.max_nodes=0"]),
    ("dijkstra (optimum)", ["planner.algorithm=dijkstra"]),
]


def corners(waypoints: np.ndarray) -> int:
    """Vertices where the heading changes."""
    d = np.diff(waypoints, axis=0)
    h = np.arctan2(d[:, 1], d[:, 0])
    turn = np.abs(np.angle(np.exp(1j * np.diff(h))))
    return int((turn > 1e-9).sum())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="3 seeds instead of 10")
    args = ap.parse_args()
    seeds = range(1, 4 if args.quick else 11)
    print("| weight | planner | plans | length m | corners | RMS mm | max mm | steady mm | "
          "final mm | time to goal s | energy J | contacts |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for weight in (0.5, 0.99):
        for label, sets in PLANNERS:
            rows = []
            for seed in seeds:
                sc = load_scenario("paper_table1", [*sets, f"cost.weight={weight}"], seed=seed)
                _, plan = plan_scenario(sc)
                if not plan.solved:
                    continue
                m = drive(sc, plan.waypoints, np.random.default_rng(seed)).metrics
                rows.append((plan.length, corners(plan.waypoints), 1000 * m.rms_m,
                             1000 * m.max_m, 1000 * m.steady_state_m, 1000 * m.final_error_m,
                             m.time_to_goal_s, m.energy_j, m.contacts))  # fmt: skip
            if not rows:
                print(f"| {weight} | {label} | 0/{len(seeds)} |" + " - |" * 9)
                continue
            med = np.median(np.array(rows, dtype=float), axis=0)
            print(
                f"| {weight} | {label} | {len(rows)}/{len(seeds)} | {med[0]:.1f} | {med[1]:.0f} | "
                f"{med[2]:.2f} | {med[3]:.2f} | {med[4]:.3f} | {med[5]:.2f} | {med[6]:.1f} | "
                f"{med[7]:.0f} | {max(r[8] for r in rows)} |"
            )


if __name__ == "__main__":
    main()
