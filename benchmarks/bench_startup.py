"""Start-up figures of the ``antpath`` command, warm and from an empty kernel cache.

Each command runs ``--repeat`` times in a fresh process; printed are the median and the best
wall time, the median CPU time (user + system: what the command costs without waiting for a
core on a loaded machine), the target, and the ratio to ``python -c pass`` measured in the
same run (the cost of starting Python at all on this machine, at its current load). The last
row compares the
``time_s`` one ``antpath plan`` reports (read from its ``--json``) with a warm in-process plan
of the same scenario and seed (the median over ``--repeat`` plans after a first one).

With ``--fresh`` it first times the first use of an installation: ``antpath plan
paper_table1`` and ``antpath run paper_table1`` each in an empty kernel cache of its own
(``NUMBA_CACHE_DIR`` a new temporary folder, so the compile is included), then ``antpath run``
after that ``antpath plan`` (the planner kernels cached, the rest compiled). Each takes tens of
seconds of CPU; the folders are removed afterwards.

Targets (issue 22): fresh ``antpath plan paper_table1`` <= 15 s and ``antpath run
paper_table1`` <= 25 s of wall time, compile included; warm ``antpath --help`` <= 0.1 s and
``antpath plan paper_table1`` <= 0.4 s; ``antpath list`` <= 0.3 s (issue 8); CLI plan
``time_s`` <= 2x the warm in-process plan.

    python benchmarks/bench_startup.py [--repeat N] [--fresh]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def _antpath() -> list[str]:
    """The installed console script beside this Python, else ``python -m``."""
    script = Path(sys.executable).parent / "antpath"
    return (
        [str(script)] if script.exists() else [sys.executable, "-m", "antpath.scenarios.cli.main"]
    )


def wall(cmd: list[str], repeat: int) -> tuple[list[float], list[float]]:
    """Wall and CPU (user + system) seconds of ``repeat`` runs of ``cmd`` (each must exit 0).

    On a loaded machine the wall time includes waiting for a core; the CPU time does not.
    """
    walls, cpus = [], []
    for _ in range(repeat):
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        walls.append(time.perf_counter() - t0)
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)
    return walls, cpus


def fresh(cli: list[str]) -> None:
    """Print the wall and CPU times of the first ``plan`` and ``run`` in empty kernel caches."""
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"first use, empty kernel cache; load average {load:.2f}, {os.cpu_count()} CPUs")
    print(f"{'figure':<44}{'wall s':>8}{'cpu s':>7}{'target s':>9}  verdict")
    with tempfile.TemporaryDirectory() as tmp:
        env = {**os.environ, "ANTPATH_QUIET_COMPILE": "1"}
        rows = (
            ("antpath plan paper_table1 (empty cache)", "a", ["plan", "paper_table1"], 15.0),
            ("antpath run paper_table1 (empty cache)", "b", ["run", "paper_table1"], 25.0),
            ("antpath run paper_table1 (after that plan)", "a", ["run", "paper_table1"], None),
        )
        for label, cache, argv, target in rows:
            env["NUMBA_CACHE_DIR"] = str(Path(tmp) / cache)
            out = ["--out", str(Path(tmp) / "out")] if argv[0] == "run" else []
            r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            subprocess.run([*cli, *argv, *out], check=True, env=env, stdout=subprocess.DEVNULL)
            w = time.perf_counter() - t0
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime
            verdict = "" if target is None else ("ok" if w <= target else "OVER")
            tgt = "-" if target is None else f"{target:.1f}"
            print(f"{label:<44}{w:>8.1f}{cpu:>7.1f}{tgt:>9}  {verdict}")
    print()


def cli_plan_time_s(repeat: int) -> list[float]:
    """The ``time_s`` reported by ``repeat`` separate ``antpath plan paper_table1`` runs."""
    out = []
    with tempfile.TemporaryDirectory() as tmp:
        js = Path(tmp) / "plan.json"
        for _ in range(repeat):
            cmd = [*_antpath(), "plan", "paper_table1", "--json", str(js)]
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
            out.append(json.loads(js.read_text())["plan"]["time_s"])
    return out


def in_process_plan_time_s(repeat: int) -> list[float]:
    """``time_s`` of ``repeat`` warm plans of paper_table1 in this process (after a first)."""
    import antpath

    scenario = antpath.load_scenario("paper_table1")
    antpath.plan(scenario)
    return [antpath.plan(scenario).time_s for _ in range(repeat)]


def bytecode_cached() -> tuple[int, int]:
    """How many of antpath's modules have cached bytecode, of how many (``.pyc`` files).

    The others are compiled from source by every run: with ``PYTHONDONTWRITEBYTECODE`` set
    and an editable install, all of them (some 0.1 s of ``antpath plan``).
    """
    import importlib.util

    files = []
    for name in ("antpath", "antpath.planner", "antpath.sim", "antpath.controller",
                 "antpath.scenarios"):  # fmt: skip
        spec = importlib.util.find_spec(name)
        if spec is not None and spec.submodule_search_locations:
            files += Path(next(iter(spec.submodule_search_locations))).rglob("*.py")
    cached = sum(Path(importlib.util.cache_from_source(str(f))).exists() for f in files)
    return cached, len(files)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=7, help="runs per figure (default 7)")
    ap.add_argument(
        "--fresh", action="store_true", help="also time the first plan and run (empty caches)"
    )
    args = ap.parse_args()
    n = args.repeat
    cli = _antpath()
    if args.fresh:
        fresh(cli)
    subprocess.run([*cli, "plan", "paper_table1"], check=True, stdout=subprocess.DEVNULL)  # warm
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    cached, modules = bytecode_cached()
    flag = " (PYTHONDONTWRITEBYTECODE is set)" if sys.flags.dont_write_bytecode else ""
    print(f"antpath start-up, warm kernel cache; {n} runs each; load average {load:.2f}, "
          f"{os.cpu_count()} CPUs; bytecode cached for {cached} of {modules} antpath "
          f"modules{flag}")  # fmt: skip
    base = statistics.median(wall([sys.executable, "-c", "pass"], n)[0])
    rows = [("python -c pass (baseline)", wall([sys.executable, "-c", "pass"], n), None)]
    for label, argv, target in (
        ("antpath --help", ["--help"], 0.1),
        ("antpath list", ["list"], 0.3),
        ("antpath plan paper_table1", ["plan", "paper_table1"], 0.4),
    ):
        rows.append((label, wall([*cli, *argv], n), target))
    print(
        f"{'figure':<28}{'median s':>9}{'best s':>8}{'cpu s':>7}{'target s':>9}{'x python':>9}"
        "  verdict (median wall)"
    )
    for label, (times, cpus), target in rows:
        med, best, cpu = statistics.median(times), min(times), statistics.median(cpus)
        verdict = "" if target is None else ("ok" if med <= target else "OVER")
        tgt = "-" if target is None else f"{target:.2f}"
        print(f"{label:<28}{med:>9.3f}{best:>8.3f}{cpu:>7.3f}{tgt:>9}{med / base:>9.1f}  {verdict}")
    cli_ts, warm_ts = cli_plan_time_s(n), in_process_plan_time_s(n)
    print()
    for how, pick in (("median", statistics.median), ("best", min)):
        cli_t, warm_t = pick(cli_ts), pick(warm_ts)
        ratio = cli_t / warm_t
        print(
            f"plan time_s ({how} of {n}): one CLI plan {1000 * cli_t:.2f} ms, warm in-process "
            f"{1000 * warm_t:.2f} ms: ratio {ratio:.2f} (target <= 2) "
            f"{'ok' if ratio <= 2.0 else 'OVER'}"
        )


if __name__ == "__main__":
    main()
