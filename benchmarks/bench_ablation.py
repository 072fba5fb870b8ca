"""Ablation of the ``aco-gf`` design choices: why the defaults are what they are.

Run ``python benchmarks/bench_ablation.py [--quick] [--field]``. ``--field`` runs the guidance
field's table instead: what the colony adds on top of the obstacle-aware field, on long maze
queries with threats at weight 0.99 where following the field is not optimal (see
``FIELD_VARIANTS``). Each row changes one key of the
default ``aco-gf`` configuration and reports, per case, the success rate, median / worst gap
to the exact optimum and the mean arrival rate. Cases: Table I at weights 0.5 / 0.9 / 0.99
with the paper budget, and two shared maps (see ``cases.py``) with 32 ants x 300 iterations.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from cases import map_case, table1

from antpath.planner import PlannerConfig, plan

VARIANTS: list[tuple[str, dict]] = [
    ("default", {}),
    ("guidance = inverse 1/d (gamma 1)", {"gf_guidance": "inverse", "gf_gamma": 1.0}),
    ("guidance = inverse 1/d (gamma 0.25)", {"gf_guidance": "inverse", "gf_gamma": 0.25}),
    ("guidance = none", {"gf_guidance": "none"}),
    ("progress gamma = 1", {"gf_gamma": 1.0}),
    ("progress gamma = 3", {"gf_gamma": 3.0}),
    ("progress gamma = 10", {"gf_gamma": 10.0}),
    ("heuristic = node 1/eps_j", {"gf_heuristic": "node"}),
    ("heuristic beta = 0", {"gf_beta": 0.0}),
    ("dead end = die", {"gf_dead_end": "die"}),
    ("no lookahead", {"gf_lookahead": False}),
    ("no local search", {"gf_local_search": False}),
    ("rho = 0.15 (as written)", {"gf_rho": 0.15}),
    ("rho = 0.8", {"gf_rho": 0.8}),
    ("rho = 0.98", {"gf_rho": 0.98}),
    ("tau ratio = 0.005", {"gf_tau_ratio": 0.005}),
    ("tau ratio = 0.5", {"gf_tau_ratio": 0.5}),
    ("no local search, rho = 0.98", {"gf_local_search": False, "gf_rho": 0.98}),
    # the bare colony: without the local search, which otherwise masks the other choices
    (
        "bare: guidance = inverse 1/d (gamma 0.25)",
        {"gf_local_search": False, "gf_guidance": "inverse", "gf_gamma": 0.25},
    ),
    ("bare: guidance = none", {"gf_local_search": False, "gf_guidance": "none"}),
    ("bare: progress gamma = 3", {"gf_local_search": False, "gf_gamma": 3.0}),
    ("bare: dead end = die", {"gf_local_search": False, "gf_dead_end": "die"}),
]


#: ``--field``: the field alone (one nearly greedy ant, one iteration, no local search), the
#: colony without its local search, the default, and the straight-line guidance it replaced.
FIELD_VARIANTS: list[tuple[str, dict]] = [
    ("field alone: 1 ant, gamma 50, 1 iteration, no local search",
     {"ants": 1, "iterations": 1, "gf_gamma": 50.0, "gf_local_search": False,
      "gf_explore_fraction": 0.0}),
    ("colony on the field, no local search", {"gf_local_search": False}),
    ("default (field, gamma 4, explorer gamma 1)", {}),
    ("field, gamma 6, explorer gamma 2", {"gf_gamma": 6.0, "gf_explore_gamma": 2.0}),
    ("before: straight-line progress, gamma 6, explorer gamma 2",
     {"gf_guidance": "progress", "gf_gamma": 6.0, "gf_explore_gamma": 2.0}),
    ("straight-line progress, gamma 4, explorer gamma 1", {"gf_guidance": "progress"}),
]  # fmt: skip


def field_cases(quick: bool) -> list[tuple[str, object]]:
    """Long maze queries (``bench_longqueries``, threats, w = 0.99): rank 0, 2 (tuning set)."""
    import bench_longqueries as blq

    out = []
    for name in ("den520d.map", "Berlin_1_256.map"):
        qs = blq.long_queries(blq.MAP_DIR / name, "threats", quick)
        out += [(f"{name.removesuffix('.map')} {q.label}", q.graph) for q in qs[:3:2]]
    return out


def field_table(quick: bool) -> None:
    seeds = 3
    cases = field_cases(quick)
    t1 = table1(0.99)
    print(f"cell = median / worst gap over {seeds} seeds, ms/plan; budget 12 ants x 145 "
          "iterations (Table I: its own, L_m = 30)\n")  # fmt: skip
    print("| variant | table1 w=0.99 | " + " | ".join(n for n, _ in cases) + " |")
    print("|---|---|" + "---|" * len(cases))
    for label, change in FIELD_VARIANTS:
        cells = []
        runs = [(t1.problem, t1.graph, {**t1.config.__dict__})]
        runs += [(g.problem, g, {}) for _, g in cases]
        for prob, graph, base in runs:
            cfg = PlannerConfig(**{**base, "algorithm": "aco-gf", **change})
            res = [plan(prob, cfg, np.random.default_rng(s), graph=graph) for s in range(seeds)]
            gaps = 100 * np.array([r.gap if r.solved else np.inf for r in res])
            ms = 1e3 * np.median([r.time_s for r in res])
            cells.append(f"{np.median(gaps):.2f} / {gaps.max():.2f} %, {ms:.0f} ms")
        print(f"| {label} | " + " | ".join(cells) + " |", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer seeds")
    ap.add_argument("--field", action="store_true", help="the guidance field's table")
    args = ap.parse_args()
    t0 = time.perf_counter()
    if args.field:
        field_table(args.quick)
        print(f"\ntotal {time.perf_counter() - t0:.0f} s")
        return
    seeds_t1, seeds_map = (5, 2) if args.quick else (20, 5)
    cases = [(table1(w), seeds_t1) for w in (0.5, 0.9, 0.99)]
    cases += [(map_case(m), seeds_map) for m in ("arena.map", "random-64-64-20.map")]
    head = " | ".join(c.name for c, _ in cases)
    print(
        f"cell = success, median gap / worst gap, mean arrival, share of usable nodes walked; "
        f"seeds: Table I {seeds_t1}, "
        f"maps {seeds_map}\n"
    )
    print(f"| variant | {head} |")
    print("|---|" + "---|" * len(cases))
    for label, change in VARIANTS:
        cells = []
        for case, seeds in cases:
            cfg = PlannerConfig(**{**case.config.__dict__, "algorithm": "aco-gf", **change})
            res = [
                plan(case.problem, cfg, np.random.default_rng(s), graph=case.graph)
                for s in range(seeds)
            ]
            gaps = np.array([r.gap for r in res if r.solved])
            arr = 100 * np.mean([r.arrival_rate for r in res])
            walked = 100 * np.mean([r.extra["walked_fraction"] for r in res])
            if len(gaps):
                cells.append(
                    f"{len(gaps)}/{seeds}, {100 * np.median(gaps):.2f} / "
                    f"{100 * gaps.max():.2f} %, {arr:.0f} %, walked {walked:.0f} %"
                )
            else:
                cells.append(f"0/{seeds}, -, {arr:.0f} %")
        print(f"| {label} | " + " | ".join(cells) + " |")
    print(f"\ntotal {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
