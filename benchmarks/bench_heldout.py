"""Held-out check of ``aco-gf``: maps and threat layouts the defaults were not chosen on.

Run ``python benchmarks/bench_heldout.py [--seeds N] [--window W]``. Cases: the Moving AI maps
``den520d`` (256 x 257) and ``lak103d`` (49 x 49), which no benchmark used while the planner
was designed, and the three shared maps with other threat seeds and the other diagonal (see
``cases.map_case``); 32 ants x 300 iterations, no node limit. ``--window 0`` runs the colony
without its window re-routing (the design before it, for a before/after table).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from cases import map_case

from antpath.planner import plan
from antpath.planner.colony import run as colony

HELD_OUT = [
    ("den520d.map", 20, 11, 0),
    ("den520d.map", 20, 12, 1),
    ("lak103d.map", 8, 11, 0),
    ("lak103d.map", 5, 12, 1),
    ("arena.map", 10, 7, 1),
    ("random-64-64-20.map", 10, 7, 1),
    ("Berlin_1_256.map", 20, 7, 1),
]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=5, help="colony seeds per case")
    ap.add_argument("--window", type=int, default=None, help="override the window (0 = off)")
    args = ap.parse_args()
    if args.window is not None:
        colony.WINDOW = args.window
    t0 = time.perf_counter()
    print(f"window {colony.WINDOW}, {args.seeds} seeds, 32 ants x 300 iterations\n")
    print("| case | size | optimum nodes | success | median gap | worst gap | s/plan |")
    print("|---|---|---|---|---|---|---|")
    for name, n_threats, seed, corner in HELD_OUT:
        case = map_case(name, n_threats=n_threats, seed=seed, corner=corner)
        res = [
            plan(case.problem, case.config, np.random.default_rng(s), graph=case.graph)
            for s in range(args.seeds)
        ]
        gaps = 100 * np.array([r.gap for r in res if r.solved])
        ok = len(gaps)
        med = f"{np.median(gaps):.2f} %" if ok else "-"
        worst = f"{gaps.max():.2f} %" if ok else "-"
        p = case.problem
        print(
            f"| {case.name} | {p.nx} x {p.ny} | {res[0].extra['exact_nodes']} | {ok}/{args.seeds} "
            f"| {med} | {worst} | {np.median([r.time_s for r in res]):.2f} |",
            flush=True,
        )
    print(f"\ntotal {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
