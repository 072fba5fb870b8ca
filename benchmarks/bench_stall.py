"""Stop rules of ``aco-gf`` on large synthetic maps: gap and time of each candidate.

Run ``python benchmarks/bench_stall.py MAP [MAP ...] [--seed N] [--conditions plain,threats]
[--candidates off,stall30,steps10M] [--json OUT]``, each ``MAP`` a synthetic map
``<kind><size>-<param>`` (``maze512-1``, ``braid512-4``, ``room512-16``; see
``synthetic_maps.py``) generated for ``--seed``, or a path to a ``.map`` file; ``MAP:plain``
runs that map in the named conditions only.

Queries are those of ``bench_longqueries.py --quick`` (100 random connected pairs, the 5
longest by exact cost; conditions ``plain`` and ``threats``), 3 colony seeds each, the
``PlannerConfig`` defaults except the stop rule. Candidates: ``off`` (the whole budget,
``gf_stall_steps = 0``), ``stallK`` (``plan(..., stall=K)``: K idle iterations, with
``gf_stall_steps = 0``) and ``stepsNM`` / ``stepsNk``
(``gf_stall_steps = N x 10^6`` / ``10^3``: a stall of ``ceil(N / mean ant steps per
iteration)`` iterations). Every candidate runs on the same queries and seeds, one after the
other for each (query, seed), on a fresh graph object. Prints per (map, condition,
candidate) the median / 90th percentile / worst gap, the median colony time (``time_s``,
the exact solver excluded) and the median number of iterations run.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import re
import tempfile
import time
from pathlib import Path

import numpy as np
from bench_longqueries import long_queries
from synthetic_maps import generate, to_movingai

from antpath.planner import PlannerConfig, plan
from antpath.planner.warmup import warm_up

SEEDS = 3
MAP_DIR = Path(__file__).resolve().parents[1] / "scenarios/data/maps"


def candidate(name: str) -> tuple[PlannerConfig, int]:
    """The config and ``plan(stall=...)`` argument of a candidate name."""
    if name == "off":
        return PlannerConfig(gf_stall_steps=0), 0
    if m := re.fullmatch(r"stall(\d+)", name):
        return PlannerConfig(gf_stall_steps=0), int(m[1])
    if m := re.fullmatch(r"steps(\d+)([Mk])", name):
        return PlannerConfig(gf_stall_steps=int(m[1]) * (10**6 if m[2] == "M" else 10**3)), 0
    raise SystemExit(f"bench_stall: unknown candidate {name!r} (off, stallK, stepsNM, stepsNk)")


def map_file(spec: str, seed: int, tmp: Path) -> Path:
    """``spec`` as a ``.map`` file: a path as it is, else a synthetic map written to ``tmp``."""
    if spec.endswith(".map"):
        return Path(spec)
    m = re.fullmatch(r"(maze|braid|room)(\d+)-(\d+)", spec)
    if m is None:
        raise SystemExit(f"bench_stall: {spec!r} is neither a .map file nor e.g. maze512-1")
    path = tmp / f"{spec}-{seed}.map"
    path.write_text(to_movingai(generate(m[1], int(m[2]), int(m[3]), seed)))
    return path


def fmt(rows: list[dict]) -> str:
    gaps = 100 * np.array([r["gap"] for r in rows])
    t = 1e3 * np.median([r["time"] for r in rows])
    its = np.median([r["iters"] for r in rows])
    return (
        f"{np.median(gaps):.2f} % | {np.percentile(gaps, 90):.2f} % | {gaps.max():.2f} % | "
        f"{t:.0f} | {its:.0f}"
    )


def bundled(cand: str, quick: bool) -> None:
    """``--bundled``: every bundled map's long queries, ``cand`` against ``off``, plan for plan.

    Prints per (map, condition) the gap summary of both, how many plans are identical (nodes
    and best-cost history) and the most ant steps per iteration seen (``gf_stall_steps`` fires
    within the 145 iterations only above ``gf_stall_steps / 145`` steps per iteration).
    """
    cfg, stall = candidate(cand)
    print(f"\n{cand} against off; most ant steps per iteration: of any plan of the cell\n")
    print("| map | condition | plans | identical | off: median / 90th / worst | "
          f"{cand}: median / 90th / worst | most steps per iteration |")  # fmt: skip
    print("|---|---|---|---|---|---|---|")
    for path in sorted(MAP_DIR.glob("*.map")):
        for cond in ("plain", "threats"):
            same, n, most = 0, 0, 0.0
            gaps: dict[str, list[float]] = {"off": [], cand: []}
            for q in long_queries(path, cond, quick):
                for s in range(SEEDS):
                    res = {}
                    for name, (c, st) in (("off", candidate("off")), (cand, (cfg, stall))):
                        g = dataclasses.replace(q.graph)
                        res[name] = r = plan(g.problem, c, np.random.default_rng(s), graph=g,
                                             stall=st)  # fmt: skip
                        gaps[name].append(100 * (r.gap if r.solved else np.inf))
                    a, b = res["off"], res[cand]
                    n += 1
                    same += bool(np.array_equal(a.nodes, b.nodes) and np.array_equal(
                        a.history.best_cost, b.history.best_cost))  # fmt: skip
                    most = max(most, a.extra["ant_steps"] / len(a.history.best_cost))
            cells = [f"{np.median(v):.2f} / {np.percentile(v, 90):.2f} / {max(v):.2f} %"
                     for v in gaps.values()]  # fmt: skip
            print(
                f"| {path.stem} | {cond} | {n} | {same} | {cells[0]} | {cells[1]} | {most:.0f} |",
                flush=True,
            )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("maps", nargs="*")
    ap.add_argument("--bundled", metavar="CAND", help="bundled maps: CAND against off")
    ap.add_argument("--quick", action="store_true", help="with --bundled: 5 long queries")
    ap.add_argument("--seed", type=int, default=0, help="seed of the synthetic maps")
    ap.add_argument("--conditions", default="plain,threats")
    ap.add_argument("--candidates", default="off,stall20,stall30,stall50,steps5M,steps10M")
    ap.add_argument("--queries", type=int, default=0, help="only the N longest queries")
    ap.add_argument("--json", type=Path, help="append the raw rows (JSON lines) here")
    args = ap.parse_args()
    names = args.candidates.split(",")
    cands = {n: candidate(n) for n in names}
    print(f"JIT warm-up (compile or load cache): {warm_up():.2f} s")
    if args.bundled:
        t0 = time.perf_counter()
        bundled(args.bundled, args.quick)
        print(f"\ntotal {time.perf_counter() - t0:.0f} s")
        return
    print("\n| map | condition | candidate | median | 90th pct | worst | ms colony | iters |")
    print("|---|---|---|---|---|---|---|---|")
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        for item in args.maps:
            spec, _, conds = item.partition(":")
            path = map_file(spec, args.seed, Path(tmp))
            for cond in (conds or args.conditions).split(","):
                queries = long_queries(path, cond, quick=True)
                queries = queries[: args.queries] if args.queries > 0 else queries
                rows: dict[str, list[dict]] = {n: [] for n in names}
                for q in queries:
                    for s in range(SEEDS):
                        for n, (cfg, stall) in cands.items():
                            g = dataclasses.replace(q.graph)
                            r = plan(g.problem, cfg, np.random.default_rng(s), graph=g,
                                     stall=stall)  # fmt: skip
                            row = {"map": path.stem, "cond": cond, "cand": n, "query": q.label,
                                   "seed": s, "gap": r.gap if r.solved else float("inf"),
                                   "time": r.time_s, "iters": len(r.history.best_cost),
                                   "best_it": r.best_iteration,
                                   "steps": r.extra.get("ant_steps", 0),
                                   "exact_s": q.exact_s}  # fmt: skip
                            rows[n].append(row)
                            if args.json:
                                with args.json.open("a") as fh:
                                    fh.write(json.dumps(row) + "\n")
                for n in names:
                    print(f"| {path.stem} | {cond} | {n} | {fmt(rows[n])} |", flush=True)
    print(f"\ntotal {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
