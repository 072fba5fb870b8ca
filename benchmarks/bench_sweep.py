"""Sweep throughput: a 1,000-task planning sweep on Table I, in-process and on a local cluster.

Run ``python benchmarks/bench_sweep.py [--seeds 100] [--workers N]``. The sweep is Table I
(paper budget, 12 ants x 145 iterations, L_m = 30) over ``cost.weight = 0.5, 0.9`` x
``planner.gf_gamma = 1, 3, 6, 10, 20`` x 100 seeds = 1,000 tasks. It runs twice, each time into
a fresh folder: ``--scheduler in-process`` (one core) and ``--scheduler local`` (a Dask
cluster of one single-threaded worker process per core). Printed: tasks per second of each,
their ratio (measured in the same run, so machine load affects both), how busy the workers
were (sum of the tasks' compute times / (wall time x workers)) and whether the two tables are
identical (timing columns left out).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from antpath.scenarios.sweep import plan_sweep, run_sweep  # noqa: E402
from antpath.scenarios.sweep_table import comparable  # noqa: E402

GRID = ["cost.weight=0.5,0.9", "planner.gf_gamma=1,3,6,10,20"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=100, help="seeds per setting (default 100)")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    args = ap.parse_args()
    from antpath.scenarios.warmup import warm_up

    warm_up()
    sweep = plan_sweep(["paper_table1"], GRID, args.seeds)
    n = len(sweep.tasks)
    print(f"{n} planning tasks on Table I ({' x '.join(GRID)} x {args.seeds} seeds)")
    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}\n")
    print("| scheduler | workers | wall s | tasks/s | workers busy | speed-up |")
    print("|---|---|---|---|---|---|")
    tables, rates = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        for scheduler, workers in (("in-process", 1), ("local", args.workers)):
            t0 = time.perf_counter()
            res = run_sweep(
                sweep, Path(tmp) / scheduler, scheduler=scheduler, workers=workers, figures=False
            )
            total = time.perf_counter() - t0  # includes starting the cluster
            busy = sum(res.table.column("compute_s").to_pylist()) / (res.wall_s * workers)
            rates[scheduler] = n / res.wall_s
            tables[scheduler] = comparable(res.table)
            up = rates[scheduler] / rates["in-process"]
            print(
                f"| {scheduler} | {workers} | {res.wall_s:.1f} (with start-up {total:.1f}) | "
                f"{rates[scheduler]:.1f} | {100 * busy:.0f} % | {up:.2f}x |"
            )
    same = tables["local"].equals(tables["in-process"])
    print(f"\nlocal / in-process tasks/s: {rates['local'] / rates['in-process']:.2f}")
    print(f"tables identical (timing columns left out): {same}")
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
