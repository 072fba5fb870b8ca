"""The paper's tracking claim (C3): the guided colony's path is shorter and tracked with less
steady-state error than the classical ant system's, re-measured at constant speed (issue 9).

For Table I at two weights, each planner plans with the scenario's budget (the literal
``paper`` colony and ``ant-system`` with L_m lifted, since with L_m = 30 none of their ants
arrive), the runner smooths the plan, and the simulated robot drives it at constant speed
with each sensing profile (realistic: compensated). Two smoothings: the runner's (shortcut +
corner rounding) and the plan's own corners rounded without shortcuts (its shape kept, so
that the planners' paths stay distinct). Printed per planner, smoothing and profile: plans
found, median plan and smoothed length and Eq. 1 cost, median corners of the smoothed path,
and the median tracking figures over the seeds (steady-state and max error to the smoothed
reference, time to goal, motor energy, largest distance from the grid plan).

    python benchmarks/bench_claims.py [--quick] [--seeds N]
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from antpath.planner import smooth  # noqa: E402
from antpath.scenarios.config.loader import load_scenario  # noqa: E402
from antpath.scenarios.loop.runner import drive_plan, plan_scenario, smoothing_config  # noqa: E402

PLANNERS = [
    ("aco-gf", ["planner.algorithm=aco-gf"]),
    ("paper, no L_m", ["planner.algorithm=paper", "planner.max_nodes=0"]),
    ("ant-system, no L_m", ["planner.algorithm=ant-system", "planner.max_nodes=0"]),
    ("dijkstra (optimum)", ["planner.algorithm=dijkstra"]),
]


PROFILES = {"ideal": [], "realistic": ["sensing.profile='realistic'"]}
#: Smoothing variants: the runner's (shortcut + rounding) and the plan's own corners rounded.
VARIANTS = {"shortcut+round": True, "round only": False}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="3 seeds")
    ap.add_argument("--seeds", type=int, default=20, help="seeds per case (default 20)")
    args = ap.parse_args()
    seeds = range(1, 4 if args.quick else args.seeds + 1)
    print("| weight | planner | smoothing | sensing | plans | plan m | smoothed m | smoothed "
          "cost | corners | steady mm | max mm | RMS mm | time to goal s | energy J | from "
          "plan m | contacts |")  # fmt: skip
    print("|" + "---|" * 16)
    for weight in (0.5, 0.99):
        for label, sets in PLANNERS:
            n = 1 if "dijkstra" in label else len(seeds)
            plans = []
            for seed in list(seeds)[:n]:
                sc = load_scenario("paper_table1", [*sets, f"cost.weight={weight}"], seed=seed)
                graph, plan = plan_scenario(sc)
                if plan.solved:
                    cfg = smoothing_config(sc)
                    sms = {v: smooth(graph, plan.waypoints, replace(cfg, shortcut=cut))
                           for v, cut in VARIANTS.items()}  # fmt: skip
                    plans.append((seed, plan, sms))
            for variant in VARIANTS:
                for profile, extra in PROFILES.items():
                    rows = []
                    for seed, plan, sms in plans:
                        sm = sms[variant]
                        sc = load_scenario(
                            "paper_table1", [*sets, f"cost.weight={weight}", *extra], seed=seed
                        )
                        m = drive_plan(sc, plan, sm).metrics
                        rows.append((plan.length, sm.length, sm.cost, sm.corners,
                                     1000 * m.steady_state_m, 1000 * m.max_m, 1000 * m.rms_m,
                                     m.time_to_goal_s, m.energy_j, m.plan_deviation_max_m,
                                     m.contacts))  # fmt: skip
                    head = f"| {weight} | {label} | {variant} | {profile} |"
                    if not rows:
                        print(f"{head} 0/{n} |" + " - |" * 11)
                        continue
                    md = np.median(np.array(rows, dtype=float), axis=0)
                    print(
                        f"{head} {len(rows)}/{n} | {md[0]:.1f} | {md[1]:.1f} | {md[2]:.4f} | "
                        f"{md[3]:.0f} | {md[4]:.3f} | {md[5]:.2f} | {md[6]:.2f} | {md[7]:.1f} | "
                        f"{md[8]:.0f} | {md[9]:.2f} | {max(r[10] for r in rows)} |",
                        flush=True,
                    )


if __name__ == "__main__":
    main()
