"""Sweep throughput: a 1,000-task planning sweep on Table I, in-process and on a local cluster.

Run ``python benchmarks/bench_sweep.py [--seeds 100] [--workers N]``. The sweep is Table I
(paper budget, 12 ants x 145 iterations, L_m = 30) over ``cost.weight = 0.5, 0.9`` x
``planner.gf_gamma = 1, 3, 6, 10, 20`` x 100 seeds = 1,000 tasks. It runs twice, each time into
a fresh folder: ``--scheduler in-process`` (one core) and ``--scheduler local`` (a Dask
cluster of one single-threaded worker process per core), alternating, ``--rounds`` times.
Printed: tasks per second of each and their ratio per round (measured in the same run, so
machine load affects both), how busy the workers were (sum of the tasks' wall times / (wall
time x workers)), which share of that busy time the tasks' threads got on a CPU (the rest went
to other processes on the machine), the median CPU time of a task, and whether the tables
are identical (timing columns left out). ``--run --seeds 4``: 40 run tasks (plan and the
closed-loop drive, as ``antpath sweep --run``), against issue 22's 1.6x for two workers.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from antpath.scenarios.sweep.study import plan_sweep, run_sweep  # noqa: E402
from antpath.scenarios.sweep.table import comparable  # noqa: E402

GRID = ["cost.weight=0.5,0.9", "planner.gf_gamma=1,3,6,10,20"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=100, help="seeds per setting (default 100)")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--rounds", type=int, default=2, help="alternating rounds (default 2)")
    ap.add_argument(
        "--run", action="store_true",
        help="run tasks (plan + closed-loop drive, as sweep --run); --seeds 4 gives 40 tasks",
    )  # fmt: skip
    args = ap.parse_args()
    from antpath.scenarios.loop.warmup import warm_up

    warm_up()
    sweep = plan_sweep(["paper_table1"], GRID, args.seeds, simulate=args.run)
    n = len(sweep.tasks)
    kind = "run (plan + drive)" if args.run else "planning"
    print(f"{n} {kind} tasks on Table I ({' x '.join(GRID)} x {args.seeds} seeds)")
    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}\n")
    print("| round | scheduler | workers | wall s (with cluster start-up) | tasks/s | "
          "workers busy | CPU share of the busy time | CPU ms/task (median) |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|")
    tables, rates = {}, {"in-process": [], "local": []}
    with tempfile.TemporaryDirectory() as tmp:
        for rnd in range(args.rounds):
            for scheduler, workers in (("in-process", 1), ("local", args.workers)):
                t0 = time.perf_counter()
                out = Path(tmp) / f"{scheduler}-{rnd}"
                res = run_sweep(sweep, out, scheduler=scheduler, workers=workers, figures=False)
                total = time.perf_counter() - t0
                compute = sum(res.table.column("compute_s").to_pylist())
                cpus = res.table.column("cpu_s").to_pylist()
                cpu = sum(cpus)
                rates[scheduler].append(n / res.wall_s)
                tables[scheduler] = comparable(res.table)
                print(
                    f"| {rnd + 1} | {scheduler} | {workers} | {res.wall_s:.1f} ({total:.1f}) | "
                    f"{n / res.wall_s:.1f} | {100 * compute / (res.wall_s * workers):.0f} % | "
                    f"{100 * cpu / compute:.0f} % | {1e3 * float(np.median(cpus)):.1f} |"
                )
    ratios = [b / a for a, b in zip(rates["in-process"], rates["local"], strict=True)]
    print(f"\nlocal / in-process tasks/s per round: {', '.join(f'{r:.2f}' for r in ratios)}")
    if args.run:  # issue 22: >= 1.6x on >= 40 run tasks, 2 workers on 2 cores at low load
        print(f"target (run tasks, 2 workers): >= 1.6x; median {float(np.median(ratios)):.2f}x")
    same = tables["local"].equals(tables["in-process"])
    print(f"tables identical (timing columns left out): {same}")
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
