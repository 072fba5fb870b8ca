"""Scaling on big floors: ``antpath plan`` from 0.1 M to 4 M cells, stage by stage (issue 21).

Floors: :mod:`benchmarks.big_floors` (held-out seed 100 by default) of about 0.1, 0.4, 1,
1.7 and 4 M cells at 0.03 m per pixel, planned at the map's resolution, and the bundled
warehouse drawn at 0.03 m (1.6 M cells, :mod:`benchmarks.bench_footprint`'s scenario). Each
measurement is a child process (``benchmarks/plan_stages.py``), so its peak RSS is its own.
Printed, in one run on one machine:

* per size, with the exact solver: the CPU time of each stage (start-up imports, scenario +
  map, clearance field, the graph's wall time split into point graph, body rules and edge
  weights, kernel load, the plan, the smoothing), the whole process's wall and CPU seconds
  and peak RSS, CPU microseconds per node (start-up imports and the kernel load, fixed
  costs, left out) and its growth against the smallest floor (1.0: linear; the fixed part of
  the rest, e.g. importing scipy for the field, makes small floors dearer per node), and the
  budget's estimate of the planner's memory (``scenarios.config.budget.estimate``; the RSS also
  holds the interpreter, numpy, numba and the loaded kernels, about 200 MB, so on small
  floors it is above the estimate; on big ones the estimate must stay above it, else a command the
  budget accepts could outgrow the limit);
* per size, with ``aco-gf``: the colony's time, iterations, ant steps, its gap to the exact
  optimum, the process's wall, CPU and peak RSS and the budget's estimate;
* the end-to-end commands as a user runs them: ``antpath plan`` (both algorithms) on the
  1.7 M floor and ``antpath run`` to its first physics step, each against its target (ratio
  > 1: not met), and the 4 M floor against 2.5 x the 1.7 M figures and 1.3 GB;
* the gap of ``aco-gf`` over ``--gap-seeds`` held-out 1.7 M floors: median and worst against
  1 % and 3 %;
* the baseline measured in the same run: ``antpath plan paper_table1`` (wall, CPU), whose
  ratio to its own quiet-machine figure shows how loaded the machine was, and the load
  average before and after.

On a loaded machine wall times include waiting for a core; CPU times do not (numba's threads
count in CPU time, so CPU can exceed wall on 2 free cores).

    python benchmarks/bench_scaling.py [--sizes 0.1,0.4,1,1.7,4] [--gap-seeds 3] [--quick]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

import big_floors  # noqa: E402

STAGES = sys.executable, str(ROOT / "benchmarks" / "plan_stages.py")
#: Issue 21's targets at 1.7 M nodes (s, MB) and at 4 M (a factor of the 1.7 M figures, MB).
EXACT_S, ACO_S, RSS_MB, RUN_S = 2.0, 6.0, 600.0, 8.0
BIG_FACTOR, BIG_RSS_MB = 2.5, 1300.0
GAP_MEDIAN, GAP_WORST = 0.01, 0.03
RES = 0.03
SHOWN = ("import", "load scenario + map", "clearance field", "load kernels",
         "plan (exact + colony)", "smoothing")  # fmt: skip


def child(cmd: list[str]) -> tuple[str, float, float, float, int, str]:
    """Run ``cmd``; its stdout, wall s, CPU s (user + system), peak RSS MB, exit code and the
    last line of its stderr (what to print when it fails)."""
    import time

    t0 = time.perf_counter()
    with tempfile.TemporaryFile("w+") as err:
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=err, text=True)
        out = proc.stdout.read() if proc.stdout else ""
        _, status, ru = os.wait4(proc.pid, 0)
        err.seek(0)
        last = (err.read().strip().splitlines() or [""])[-1][:400]
    proc.returncode = os.waitstatus_to_exitcode(status)
    wall = time.perf_counter() - t0
    return out, wall, ru.ru_utime + ru.ru_stime, ru.ru_maxrss / 1024.0, proc.returncode, last


def stages(scen: Path, algo: str, run: bool = False) -> dict:
    cmd = [*STAGES, str(scen), "--set", f"planner.algorithm={algo}", *(["--run"] if run else [])]
    out, wall, cpu, rss, code, last = child(cmd)
    lines = [ln for ln in out.splitlines() if ln.startswith("{")]
    if code != 0 or not lines:
        print(f"{scen.name} {algo}: exit {code}: {last}", file=sys.stderr)
        return None
    d = json.loads(lines[-1])
    d.update(proc_wall_s=wall, proc_cpu_s=cpu, proc_rss_mb=rss)
    return d


def antpath(args: list[str]) -> tuple[float, float, float, int]:
    exe = Path(sys.executable).parent / "antpath"
    _, wall, cpu, rss, code, _ = child([str(exe), *args])
    return wall, cpu, rss, code


def verdict(value: float, target: float) -> str:
    return f"{value / target:5.2f} x target {'met' if value <= target else 'NOT met'}"


def floor(folder: Path, cells: float, seed: int) -> Path:
    return big_floors.scenario(folder, f"big_{cells / 1e6:g}M_{seed}", cells, seed, RES)


def warehouse(folder: Path) -> Path:
    import bench_footprint

    return bench_footprint._write_map(folder, RES)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", default="0.1,0.4,1,1.7,4", help="M cells, comma-separated")
    ap.add_argument("--seed", type=int, default=100, help="held-out floor seed of the sizes")
    ap.add_argument("--gap-seeds", type=int, default=3, help="1.7 M floors for the gap")
    ap.add_argument("--quick", action="store_true", help="no aco-gf per size, no gap set")
    args = ap.parse_args()
    sizes = [float(s) * 1e6 for s in args.sizes.split(",")]
    load0 = os.getloadavg()
    base = antpath(["plan", "paper_table1"])
    rows, aco = [], []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        scens = [(f"{c / 1e6:g} M", floor(folder, c, args.seed)) for c in sizes]
        scens.append(("warehouse", warehouse(folder)))
        for label, scen in scens:  # a failed child is reported on stderr and left out
            if (d := stages(scen, "dijkstra")) is not None:
                rows.append((label, d))
            if not args.quick and (d := stages(scen, "aco-gf")) is not None:
                aco.append((label, d))
        big = next((s for lab, s in scens if lab == "1.7 M"), None)
        ends = {}
        if big is not None:
            for algo in ("dijkstra", "aco-gf"):
                ends[algo] = antpath(["plan", str(big), "--set", f"planner.algorithm={algo}"])
            if (d := stages(big, "dijkstra", run=True)) is not None:
                ends["run"] = d
        gaps = []
        for s in range(args.seed, args.seed + (0 if args.quick else args.gap_seeds)):
            if (d := stages(floor(folder, 1.7e6, s), "aco-gf")) is not None:
                gaps.append(d["gap"])
    load1 = os.getloadavg()
    _print(rows, aco, ends, gaps, base, load0, load1)
    return 0


def _line(name: str, wall: float, cpu: float, target: float, rss: float | None = None) -> str:
    text = f"{name}: {wall:.2f} s wall ({cpu:.2f} s CPU): {verdict(wall, target)}"
    text += f"; CPU {verdict(cpu, target)}"
    return text + ("" if rss is None else f"; RSS {rss:.0f} MB {verdict(rss, RSS_MB)}")


def _exact_table(rows: list) -> None:
    head = ["floor", "nodes", "import", "load", "field", "point", "body", "weights", "kernels",
            "plan", "smooth", "wall", "CPU", "RSS MB", "est MB", "us/node", "growth"]  # fmt: skip
    print("\nexact solver (planner.algorithm = dijkstra), stage CPU s (graph split: wall s):")
    print("  ".join(f"{h:>8}" for h in head))
    first = None
    for label, d in rows:
        st, sp = d["stages"], d["graph_split_s"]
        cpu = d["proc_cpu_s"] - st["import"]["cpu_s"] - st["load kernels"]["cpu_s"]
        per = 1e6 * cpu / d["nodes"]
        first = first or per
        vals = [st[s]["cpu_s"] for s in SHOWN[:3]]
        vals += [sp["point graph"], sp["body rules"], sp["edge weights"]]
        vals += [st[s]["cpu_s"] for s in SHOWN[3:]]
        cells = [label, f"{d['nodes']:,}"] + [f"{v:.2f}" for v in vals]
        cells += [f"{d['proc_wall_s']:.2f}", f"{d['proc_cpu_s']:.2f}", f"{d['proc_rss_mb']:.0f}"]
        cells += [f"{d['estimate_mb']:.0f}", f"{per:.2f}", f"{per / first:.2f}"]
        print("  ".join(f"{c:>8}" for c in cells))


def _aco_table(aco: list) -> None:
    print("\naco-gf (defaults):")
    head = ("floor", "colony s", "iters", "best it", "ant steps", "gap %", "wall", "CPU", "RSS MB",
            "est MB")  # fmt: skip
    print("  ".join(f"{h:>10}" for h in head))
    for label, d in aco:
        cells = [label, f"{d['time_s']:.2f}", d["iterations"], d["best_iteration"],
                 f"{d['ant_steps']:,}", f"{100 * d['gap']:.3f}", f"{d['proc_wall_s']:.2f}",
                 f"{d['proc_cpu_s']:.2f}", f"{d['proc_rss_mb']:.0f}",
                 f"{d['estimate_mb']:.0f}"]  # fmt: skip
        print("  ".join(f"{c!s:>10}" for c in cells))


def _print(rows, aco, ends, gaps, base, load0, load1) -> None:
    print(f"load average {load0[0]:.2f} before, {load1[0]:.2f} after (2 cores shared); baseline "
          f"antpath plan paper_table1: {base[0]:.2f} s wall, {base[1]:.2f} s CPU")  # fmt: skip
    _exact_table(rows)
    if aco:
        _aco_table(aco)
    if ends:
        print()
        w, c, r, _ = ends["dijkstra"]
        print(_line("antpath plan, 1.7 M floor, dijkstra", w, c, EXACT_S, r))
        w, c, r, _ = ends["aco-gf"]
        print(_line("antpath plan, 1.7 M floor, aco-gf", w, c, ACO_S, r))
        if "run" in ends:
            d = ends["run"]
            w, c = d["first_step_wall_s"], d["first_step_cpu_s"]
            print(_line("antpath run to the first physics step, 1.7 M floor", w, c, RUN_S))
    by = dict(rows)
    if "1.7 M" in by and "4 M" in by:
        a, b = by["1.7 M"], by["4 M"]
        wr, cr = b["proc_wall_s"] / a["proc_wall_s"], b["proc_cpu_s"] / a["proc_cpu_s"]
        print(f"4 M against 1.7 M (target <= {BIG_FACTOR} x): wall {wr:.2f} x, CPU {cr:.2f} x "
              f"(nodes {b['nodes'] / a['nodes']:.2f} x); RSS {b['proc_rss_mb']:.0f} MB "
              f"{verdict(b['proc_rss_mb'], BIG_RSS_MB)}")  # fmt: skip
    if gaps:
        med, worst = statistics.median(gaps), max(gaps)
        ok_m, ok_w = ("met" if med <= GAP_MEDIAN else "NOT met"), (
            "met" if worst <= GAP_WORST else "NOT met")  # fmt: skip
        print(f"aco-gf gap over {len(gaps)} held-out 1.7 M floors: median {100 * med:.3f} % "
              f"({ok_m}, target 1 %), worst {100 * worst:.3f} % ({ok_w}, target 3 %)")  # fmt: skip


if __name__ == "__main__":
    raise SystemExit(main())
