"""Where the wall time, CPU time and memory of ``antpath plan`` go, stage by stage.

Runs the stages of ``antpath plan SCENARIO`` (:func:`antpath.scenarios.cli.single.cmd_plan`)
in this process, one after the other as the command does, and prints one JSON object: per
stage its wall and CPU seconds (user + system of the whole process, numba's threads
included), the resident set size after it and the highest one sampled during it (every
2 ms, by a thread reading ``psutil``), in MB. The graph build is split into the point
robot's graph, the body's rules (``planner.graph.build.apply_body``) and the edge weights
(``planner.cost.edge_cost``) by timing those calls where the graph builds them.

With ``--run`` it instead runs ``antpath run SCENARIO --no-record`` in this process and
prints, at the first physics step of the drive, the seconds since the process started (wall
and CPU) and the RSS so far, then exits (the drive itself is not waited for).

Run it in a fresh process per measurement (it is the child of ``bench_scaling.py``)::

    python benchmarks/plan_stages.py SCENARIO [--set KEY=VALUE ...] [--run]
"""

from __future__ import annotations

import argparse
import json
import resource
import threading
import time
from contextlib import contextmanager

T_START = time.perf_counter()

import psutil  # noqa: E402

MB = 1024.0 * 1024.0


class Sampler:
    """The peak resident set size of this process since the last :meth:`reset`, sampled."""

    def __init__(self, every: float = 0.002) -> None:
        self.proc = psutil.Process()
        self.peak = self.proc.memory_info().rss
        self.every = every
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self) -> None:
        while not self.stop.is_set():
            self.peak = max(self.peak, self.proc.memory_info().rss)
            time.sleep(self.every)

    def reset(self) -> int:
        """Start a new stage; returns the current RSS in bytes."""
        rss = self.proc.memory_info().rss
        self.peak = rss
        return rss

    def now(self) -> int:
        rss = self.proc.memory_info().rss
        self.peak = max(self.peak, rss)
        return rss


def _cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


class Stages:
    """Collects ``{stage: {wall_s, cpu_s, rss_mb, peak_mb}}`` in order."""

    def __init__(self) -> None:
        self.sampler = Sampler()
        self.rows: dict[str, dict[str, float]] = {}

    @contextmanager
    def stage(self, name: str):
        self.sampler.reset()
        w0, c0 = time.perf_counter(), _cpu()
        yield
        w, c = time.perf_counter() - w0, _cpu() - c0
        rss = self.sampler.now()
        row = self.rows.setdefault(name, {"wall_s": 0.0, "cpu_s": 0.0, "rss_mb": 0, "peak_mb": 0})
        row["wall_s"] += w
        row["cpu_s"] += c
        row["rss_mb"] = rss / MB
        row["peak_mb"] = max(row["peak_mb"], self.sampler.peak / MB)


def _timed_inside(stages: Stages, module, name: str, stage: str, inner: dict) -> None:
    """Replace ``module.name`` by a wrapper adding its time to ``inner[stage]``."""
    fn = getattr(module, name)

    def wrapper(*args, **kwargs):
        t0 = time.perf_counter()
        try:
            return fn(*args, **kwargs)
        finally:
            inner[stage] = inner.get(stage, 0.0) + time.perf_counter() - t0

    setattr(module, name, wrapper)


def measure(scenario: str, overrides: list[str]) -> dict:
    """The stage table of ``antpath plan scenario --set overrides`` (see the module doc)."""
    st = Stages()
    with st.stage("import"):
        from antpath.planner.graph import build as graph_mod
        from antpath.scenarios.cli.common import load_kernels
        from antpath.scenarios.config.loader import load_scenario
        from antpath.scenarios.loop.runner import build_scenario_graph, plan_scenario, smooth_plan
        from antpath.scenarios.report.tables import plan_rows, smoothing_line
    inner: dict[str, float] = {}
    _timed_inside(st, graph_mod, "apply_body", "body rules", inner)
    _timed_inside(st, graph_mod, "edge_cost_table", "edge weights", inner)
    with st.stage("load scenario + map"):
        sc = load_scenario(scenario, overrides, cli=True)
    with st.stage("clearance field"):
        _ = sc.clearance
    with st.stage("graph"):
        graph = build_scenario_graph(sc)
    with st.stage("load kernels"):
        load_kernels(sc, snapshots=False)
    with st.stage("plan (exact + colony)"):
        graph, result = plan_scenario(sc, graph=graph)
    with st.stage("smoothing"):
        smoothed = smooth_plan(sc, graph, result)
    with st.stage("output"):
        text = plan_rows([result]) + (smoothing_line(result, smoothed) if smoothed else "")
    rows = st.rows
    g = rows["graph"]
    body, weights = inner.get("body rules", 0.0), inner.get("edge weights", 0.0)
    split = {"point graph": g["wall_s"] - body - weights, "body rules": body,
             "edge weights": weights}  # fmt: skip
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    from antpath.scenarios.config.budget import estimate

    return {
        "nodes": graph.problem.n,
        "estimate_mb": estimate(sc).total_bytes / MB,
        "nx": graph.problem.nx,
        "ny": graph.problem.ny,
        "algorithm": sc.planner.algorithm,
        "stages": rows,
        "graph_split_s": split,
        "exact_s": float(result.extra.get("exact_s", result.time_s))
        if sc.planner.algorithm == "dijkstra"
        else None,
        "time_s": result.time_s,
        "cost": result.cost,
        "optimum": result.optimal_cost,
        "gap": result.gap,
        "iterations": int(result.history.best_cost.size),
        "best_iteration": result.best_iteration,
        "ant_steps": result.extra.get("ant_steps"),
        "total_wall_s": time.perf_counter() - T_START,
        "total_cpu_s": _cpu(),
        "peak_rss_mb": peak,
        "plan_text_chars": len(text),
    }


def to_first_step(scenario: str, overrides: list[str]) -> None:
    """``antpath run scenario --no-record``, stopped at its first physics step (module doc)."""
    import os
    import tempfile

    from antpath.scenarios.cli.main import main as cli_main
    from antpath.sim import Simulator

    sampler = Sampler()

    def first(self, *args, **kwargs):
        out = {"first_step_wall_s": time.perf_counter() - T_START, "first_step_cpu_s": _cpu(),
               "peak_rss_mb": max(sampler.peak, sampler.now()) / MB}  # fmt: skip
        print(json.dumps(out), flush=True)
        os._exit(0)

    Simulator.run_kernel = first  # type: ignore[method-assign]
    with tempfile.TemporaryDirectory() as tmp:
        sets = [a for kv in overrides for a in ("--set", kv)]
        code = cli_main(["run", scenario, "--no-record", "--out", tmp, *sets])
    print(json.dumps({"exit": code, "first_step_wall_s": None}))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scenario")
    ap.add_argument("--set", dest="overrides", action="append", default=[])
    ap.add_argument("--run", action="store_true", help="time antpath run to its first step")
    args = ap.parse_args()
    if args.run:
        to_first_step(args.scenario, args.overrides)
        return 0
    print(json.dumps(measure(args.scenario, args.overrides)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
