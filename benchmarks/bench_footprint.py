"""Footprint on a big floor: the bundled warehouse drawn at 0.03 m per pixel (1.6 M cells),
planned at the map's resolution (issue 20's targets).

Prints, on one machine and in one run:

* the clearance field (the exact distance transform on the half-cell lattice), the graph
  build with the body's rules, the exact solver, and the smoothing of the exact plan, each
  against the exact solver's own time in the same run (a ratio that does not depend on the
  machine's speed) and smoothing against its target of 0.5 s;
* the body's smallest clearance to a wall along the smoothed reference (must be >= the
  margin, ``robot.clearance``);
* the wall time of the end-to-end ``antpath run --set planner.algorithm=dijkstra
  --no-record`` (a child process, kernels cached), against ``antpath run`` of the bundled
  warehouse at its own 0.1 m resolution in the same run.

Run: ``.venv/bin/python benchmarks/bench_footprint.py [--resolution 0.03] [--no-run]``.
"""

from __future__ import annotations

import argparse
import importlib.util
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
MAPS = ROOT / "scenarios" / "data" / "maps"
#: Smoothing target of issue 20 on the 1.7 M-node warehouse, s.
SMOOTH_TARGET_S = 0.5

SCENARIO = """name = "warehouse_fine"
seed = 1
[map]
occupancy = "warehouse.yaml"
grid = {grid}
unknown = "blocked"
start = [3.5, 27.5]
goal = [45.5, 2.5]
[planner]
algorithm = "dijkstra"
"""


def _write_map(folder: Path, resolution: float) -> Path:
    spec = importlib.util.spec_from_file_location("make_warehouse", MAPS / "make_warehouse.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    mod.write(folder, resolution)
    path = folder / "warehouse_fine.toml"
    path.write_text(SCENARIO.format(grid=resolution), encoding="utf-8")
    return path


def _timed(fn, *args, **kwargs):
    t0 = time.perf_counter()
    out = fn(*args, **kwargs)
    return out, time.perf_counter() - t0


def _run_wall(args: list[str]) -> tuple[float, int]:
    exe = Path(sys.executable).parent / "antpath"
    t0 = time.perf_counter()
    proc = subprocess.run([str(exe), *args], capture_output=True, text=True, check=False)
    return time.perf_counter() - t0, proc.returncode


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--resolution", type=float, default=0.03, help="m per pixel (and G)")
    ap.add_argument("--no-run", action="store_true", help="skip the end-to-end antpath runs")
    args = ap.parse_args()

    import antpath
    from antpath.planner import build_graph, smooth
    from antpath.planner.body.footprint import closest_pose
    from antpath.planner.exact.dijkstra import solve_exact
    from antpath.scenarios.loop.runner import load_kernels, smoothing_config

    with tempfile.TemporaryDirectory() as tmp:
        scen_path = _write_map(Path(tmp), args.resolution)
        sc = antpath.load_scenario(str(scen_path))
        load_kernels(sc)
        field, t_field = _timed(lambda: sc.clearance)
        problem = sc.problem()
        graph, t_graph = _timed(build_graph, problem, sc.planner.r_critical)
        exact, t_exact = _timed(solve_exact, graph)
        assert exact.solved, exact.message
        waypoints = graph.path_xy(exact.nodes)
        cfg = smoothing_config(sc)
        sm, t_smooth = _timed(smooth, graph, waypoints, cfg)
        ref = sm.reference
        clear = closest_pose(field, sc.robot.length, sc.robot.width, ref.points, ref.heading)[1]
        n = problem.n
        print(f"warehouse at {args.resolution:g} m/pixel: {field.blocked.shape[1]} x "
              f"{field.blocked.shape[0]} cells, {n:,} nodes, path {len(waypoints)} nodes, "
              f"{sm.length:.1f} m smoothed ({sm.corners} corners, {sm.sharp} sharp)")  # fmt: skip
        print(f"{'stage':<30} {'s':>8} {'x exact solver':>15}")
        for name, t in (("clearance field", t_field), ("graph with body rules", t_graph),
                        ("exact solver", t_exact), ("smoothing", t_smooth)):  # fmt: skip
            print(f"{name:<30} {t:8.3f} {t / t_exact:15.2f}")
        verdict = "met" if t_smooth <= SMOOTH_TARGET_S else "NOT met"
        print(f"smoothing {t_smooth:.3f} s against the target {SMOOTH_TARGET_S} s: {verdict} "
              f"({t_smooth / SMOOTH_TARGET_S:.2f} x target)")  # fmt: skip
        print(f"body clearance to walls along the reference: {clear:.3f} m "
              f"(robot.clearance {sc.robot.clearance:g} m)")  # fmt: skip
        if not args.no_run:
            bundled, rc0 = _run_wall(["run", "warehouse_threats", "--no-record", "--out",
                                      str(Path(tmp) / "o0"),
                                      "--set", "planner.algorithm=dijkstra"])  # fmt: skip
            fine, rc1 = _run_wall(["run", str(scen_path), "--no-record", "--out",
                                   str(Path(tmp) / "o1")])  # fmt: skip
            print(f"antpath run (dijkstra, no recording): bundled warehouse 0.1 m / G 1 m "
                  f"{bundled:.2f} s (exit {rc0}); {args.resolution:g} m at its resolution "
                  f"{fine:.2f} s (exit {rc1}), {fine / bundled:.1f} x")  # fmt: skip
    return 0 if np.isfinite(clear) else 1


if __name__ == "__main__":
    raise SystemExit(main())
