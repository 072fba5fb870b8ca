"""Long queries on every bundled map: ``aco-gf`` against the exact optimum, split tuning / held-out.

Run ``python benchmarks/bench_longqueries.py [--quick] [--maps DIR] [--compare]``.

Queries. Per map, 500 random pairs of usable nodes (generator seeded by the map's name, so the
set is fixed) that the exact solver connects; the **5 % longest by exact cost** (25) are the
long queries. Two conditions: ``plain`` (no threats, ``cost.weight = 0``: the issue's setting,
where the guidance field of ``aco-gf`` is the exact cost-to-go, so it tests that the colony
follows it) and ``threats`` (15 threats on free cells, safety radius 1 m, ``R = 4``, weight
0.99: the field ignores threats, so the optimum is not the field's route and the colony has
to find it). The issue's named bad case (den520d, Moving AI cell (145, 30) to (16, 146)) is
added to the plain set of den520d.

Split (fixed rule, decided before any run): the long queries of a map ranked by exact cost,
rank 0 the longest; **even ranks are the tuning set, odd ranks the held-out set**. Defaults
were looked at on the tuning queries of den520d and Berlin_1_256 only; the held-out queries,
every query of the other maps and every ``--maps`` folder were never used while choosing.

Budget: the ``PlannerConfig`` defaults (12 ants x 145 iterations, no node limit), ``>= 3``
seeds per query. Each plan gets a freshly built graph object, so its time includes the
per-graph set-up (guidance field, weight tables). Gap = cost / exact optimum - 1; times are
medians, the colony's beside the exact solver's on the same graph; arrival is the mean share of
ants that reach the goal. ``--compare`` adds the
previous defaults (straight-line ``progress`` guidance, gamma 6, explorer gamma 2) as "before".
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
import zlib
from pathlib import Path

import numpy as np

from antpath.planner import PlannerConfig, Problem, build_graph, load_map, plan, solve_exact
from antpath.planner.graph.build import Graph
from antpath.planner.warmup import warm_up
from antpath.scenarios.progress import Progress

ROOT = Path(__file__).resolve().parents[1]
MAP_DIR = ROOT / "scenarios/data/maps"
PAIRS, LONG_SHARE = 500, 0.05
#: The issue's named case (map, start, goal in Moving AI (column, row from the top)).
NAMED = [("den520d.map", (145, 30), (16, 146))]


@dataclasses.dataclass(frozen=True)
class Query:
    """One long query: its graph (start and goal set), exact optimum and split."""

    label: str
    graph: Graph
    optimum: float
    exact_s: float
    held_out: bool


def base_graph(blocked: np.ndarray, condition: str, seed: int) -> Graph:
    """The map's graph for ``condition``; start and goal are set per query (:func:`retarget`)."""
    nx = blocked.shape[1]
    free = np.flatnonzero(~blocked.reshape(-1))
    threats = np.zeros((0, 2))
    weight, safety = 0.0, 0.0
    if condition == "threats":
        pick = np.random.default_rng(seed).choice(free, size=15, replace=False)
        threats = np.stack([pick % nx, pick // nx], axis=1).astype(float)
        weight, safety = 0.99, 1.0
    xy = np.stack([free % nx, free // nx], axis=1).astype(float)
    far = np.ones(len(free), bool)
    for t in threats:
        far &= np.hypot(*(xy - t).T) >= 3.0  # placeholders well clear of every threat
    a, b = xy[far][0], xy[far][-1]
    p = Problem(xmin=0.0, ymin=0.0, grid=1.0, blocked=blocked, threats=threats,
                start=tuple(a), goal=tuple(b), weight=weight, safety_radius=safety)  # fmt: skip
    return build_graph(p, 4.0)


def retarget(graph: Graph, start: int, goal: int) -> Graph:
    """The same graph with another start and goal (edges do not depend on them)."""
    p = graph.problem
    xy = p.node_xy(np.array([start, goal]))
    p2 = dataclasses.replace(p, start=tuple(xy[0]), goal=tuple(xy[1]))
    return dataclasses.replace(graph, problem=p2, start=start, goal=goal)


def long_queries(path: Path, condition: str, quick: bool) -> list[Query]:
    """The long queries of one map (see the module notes)."""
    blocked = load_map(path)
    ny = blocked.shape[0]
    seed = zlib.crc32(f"{path.name}:{condition}".encode())
    base = base_graph(blocked, condition, seed)
    usable = np.flatnonzero(base.usable)
    rng = np.random.default_rng(seed)
    pairs = PAIRS // 5 if quick else PAIRS
    found: list[tuple[float, int, int]] = []
    tries = 0
    while len(found) < pairs and tries < 20 * pairs:
        tries += 1
        s, g = (int(v) for v in rng.choice(usable, size=2, replace=False))
        ex = solve_exact(retarget(base, s, g))
        if ex.solved:
            found.append((ex.cost, s, g))
    found.sort(key=lambda t: -t[0])
    keep = found[: max(1, round(LONG_SHARE * len(found)))]
    named = []
    if condition == "plain":
        for name, a, b in NAMED:
            if name == path.name:
                s = a[0] + (ny - 1 - a[1]) * blocked.shape[1]
                g = b[0] + (ny - 1 - b[1]) * blocked.shape[1]
                named.append((f"named {a}->{b}", s, g))
    out = []
    for rank, (_, s, g) in enumerate(keep):
        out.append(_query(base, f"rank {rank}", s, g, held_out=rank % 2 == 1))
    out += [_query(base, label, s, g, held_out=False) for label, s, g in named]
    return out


def _query(base: Graph, label: str, s: int, g: int, held_out: bool) -> Query:
    graph = retarget(base, s, g)
    t0 = time.perf_counter()
    ex = solve_exact(graph)
    return Query(label, graph, ex.cost, time.perf_counter() - t0, held_out)


def run(queries: list[Query], cfg: PlannerConfig, seeds: int, bar: Progress) -> list[dict]:
    """Gap and colony time of every (query, seed); a fresh graph object per plan."""
    rows = []
    with bar:
        for qi, q in enumerate(queries):
            for s in range(seeds):
                g = dataclasses.replace(q.graph)  # new object: nothing cached from earlier plans
                r = plan(g.problem, cfg, np.random.default_rng(s), graph=g)
                gap = r.gap if r.solved else np.inf
                rows.append(
                    {"q": q, "seed": s, "gap": gap, "time": r.time_s, "arr": r.arrival_rate}
                )
            bar(qi + 1, len(queries))
    return rows


def summary(rows: list[dict]) -> str:
    if not rows:
        return "- | - | - | - | - | -"
    gaps = 100 * np.array([r["gap"] for r in rows])
    t = 1e3 * np.median([r["time"] for r in rows])
    te = 1e3 * np.median([r["q"].exact_s for r in rows])
    n_q = len({id(r["q"]) for r in rows})
    arr = 100 * np.mean([r["arr"] for r in rows])
    return (
        f"{n_q} x {len(rows) // max(n_q, 1)} | {np.median(gaps):.2f} % | "
        f"{np.percentile(gaps, 90):.2f} % | {gaps.max():.2f} % | {t:.0f} / {te:.1f} | {arr:.0f} %"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="100 pairs per map (5 long), 3 seeds")
    ap.add_argument("--maps", type=Path, default=MAP_DIR, help="folder of Moving AI .map files")
    ap.add_argument("--seeds", type=int, default=3, help="colony seeds per query (>= 3)")
    ap.add_argument("--only", default="", help="comma-separated map names (default: all)")
    ap.add_argument("--conditions", default="plain,threats", help="plain and/or threats")
    ap.add_argument("--compare", action="store_true", help="also the previous default")
    ap.add_argument("--set", action="append", default=[], help="planner key=value (tuning)")
    ap.add_argument(
        "--split",
        choices=("all", "tuning"),
        default="all",
        help="tuning: run the tuning queries only (what tuning may look at)",
    )
    args = ap.parse_args()
    if args.seeds < 3:
        sys.exit("bench_longqueries: --seeds must be >= 3")
    t0 = time.perf_counter()
    print(f"JIT warm-up (compile or load cache): {warm_up():.2f} s")
    change = {k: type(getattr(PlannerConfig(), k))(v) if not isinstance(
        getattr(PlannerConfig(), k), bool) else v.lower() == "true"
        for k, v in (kv.split("=", 1) for kv in args.set)}  # fmt: skip
    configs = [("aco-gf", PlannerConfig(**change))]
    if args.compare:
        old = {"gf_guidance": "progress", "gf_gamma": 6.0, "gf_explore_gamma": 2.0}
        configs.append(("before", PlannerConfig(**{**change, **old})))
    maps = sorted(args.maps.glob("*.map"))
    if args.only:
        maps = [m for m in maps if m.name.removesuffix(".map") in args.only.split(",")]
    print(
        f"\nmaps from {args.maps}; budget {configs[0][1].ants} ants x "
        f"{configs[0][1].iterations} iterations; {args.seeds} seeds per query; "
        "cells: queries x seeds | median | 90th pct | worst gap | ms colony / exact | "
        "mean arrival (share of ants that reach the goal)\n"
    )
    print("| map | condition | split | planner | runs | median | 90th pct | worst | ms | arrival |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for path in maps:
        for cond in args.conditions.split(","):
            queries = long_queries(path, cond, args.quick)
            if args.split == "tuning":
                queries = [q for q in queries if not q.held_out]
            name = path.name.removesuffix(".map")
            for label, cfg in configs:
                rows = run(queries, cfg, args.seeds, Progress(f"{name} {cond} {label}"))
                parts = [
                    ("tuning", [r for r in rows if not r["q"].held_out and "named" not in
                                r["q"].label]),
                    ("held-out", [r for r in rows if r["q"].held_out]),
                    ("all", [r for r in rows if "named" not in r["q"].label]),
                ]  # fmt: skip
                parts += [(r["q"].label, [x for x in rows if x["q"] is r["q"]])
                          for r in rows if "named" in r["q"].label and r["seed"] == 0]  # fmt: skip
                for split, sel in parts:
                    print(f"| {name} | {cond} | {split} | {label} | {summary(sel)} |", flush=True)
    print(f"\ntotal {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
