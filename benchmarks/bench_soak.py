"""Soak run: thousands of plans and hundreds of runs in one process, memory stays flat.

Through the Python API (``antpath.load_scenario``, ``antpath.plan``, ``antpath.run``), one
process plans ``--plans`` times and runs (plan + closed-loop drive) ``--runs`` times, each with
a fresh seed, and samples the resident set size (RSS, from ``/proc/self/statm``) as it goes.
The first 10 % of each phase is warm-up (numba kernels load, caches fill); after it, the RSS
must stay within ``--tolerance`` (default 10 %) of its value at the end of the warm-up.

    python benchmarks/bench_soak.py                  # 2000 plans, 200 runs
    python benchmarks/bench_soak.py --plans 200 --runs 20   # a quick look

Prints the RSS at warm-up end, its largest value afterwards, the drift (ratio), the time per
plan and per run, and exits 1 when the drift exceeds the tolerance.
"""

from __future__ import annotations

import argparse
import gc
import os
import sys
import time

import antpath

SCENARIO = "paper_table1"


def rss_mib() -> float:
    """Resident set size of this process, MiB."""
    with open("/proc/self/statm") as fh:
        pages = int(fh.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE") / 1024**2


def soak(kind: str, count: int, tolerance: float) -> tuple[bool, str]:
    """Do ``count`` plans or runs; return (within tolerance, report line)."""
    warm = max(1, count // 10)
    every = max(1, count // 20)
    base = peak = 0.0
    t0 = time.perf_counter()
    t_warm = t0
    for i in range(count):
        scenario = antpath.load_scenario(SCENARIO, seed=1000 + i)
        if kind == "plan":
            result = antpath.plan(scenario)
            assert result.solved
        else:
            run = antpath.run(scenario)
            assert run.drive is not None
        if i + 1 == warm:
            gc.collect()
            base = peak = rss_mib()
            t_warm = time.perf_counter()
        elif i + 1 > warm and ((i + 1) % every == 0 or i + 1 == count):
            gc.collect()
            peak = max(peak, rss_mib())
    per = (time.perf_counter() - t_warm) / max(1, count - warm)
    drift = peak / base - 1.0
    ok = drift <= tolerance
    line = (
        f"{count:5d} {kind}s: RSS after warm-up ({warm}) {base:7.1f} MiB, largest after "
        f"{peak:7.1f} MiB, drift {100 * drift:+5.1f} % (limit {100 * tolerance:.0f} %), "
        f"{1000 * per:7.1f} ms per {kind}  {'ok' if ok else 'GROWS'}"
    )
    return ok, line


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plans", type=int, default=2000)
    ap.add_argument("--runs", type=int, default=200)
    ap.add_argument("--tolerance", type=float, default=0.10)
    args = ap.parse_args()
    print(f"soak of {SCENARIO} through the Python API, pid {os.getpid()}, load {os.getloadavg()}")
    results = [soak("plan", args.plans, args.tolerance), soak("run", args.runs, args.tolerance)]
    for _, line in results:
        print(line)
    return 0 if all(ok for ok, _ in results) else 1


if __name__ == "__main__":
    sys.exit(main())
