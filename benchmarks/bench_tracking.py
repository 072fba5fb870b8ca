"""Tracking benchmark: figures on the Table I plans and on map scenarios, the real-time
factor of the closed loop, a lookahead x cruise-speed sweep and the faults of issue 5.

Run ``python benchmarks/bench_tracking.py`` (``--quick`` skips the sweep and the faults).
The plans come from ``planner.plan`` with each scenario's own seed (the runner's generators);
the cases are Table I at two weights, every other bundled scenario, and two extra map
scenarios on a 1 m grid written here.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from antpath.scenarios.closed_loop import drive
from antpath.scenarios.loader import DATA_DIR, Scenario, bundled, load_scenario
from antpath.scenarios.runner import plan_scenario, rngs

TARGETS = {"rms_m": 0.030, "max_m": 0.150, "steady_state_m": 0.002, "final_error_m": 0.010}

MAP_SCENARIOS = {
    # name: (map file, start, goal) on a 1 m grid
    "arena": ("arena.map", (3.0, 3.0), (45.0, 45.0)),
    "random-64-64-20": ("random-64-64-20.map", (1.0, 1.0), (62.0, 62.0)),
}


def map_scenario(folder: Path, name: str, algorithm: str = "aco-gf") -> Scenario:
    """A map scenario written to ``folder`` (occupancy from the bundled maps)."""
    file, start, goal = MAP_SCENARIOS[name]
    text = f"""
name = "{name}"
seed = 3
[map]
occupancy = "{(DATA_DIR / "maps" / file).as_posix()}"
grid = 1.0
start = [{start[0]}, {start[1]}]
goal = [{goal[0]}, {goal[1]}]
[planner]
algorithm = "{algorithm}"
ants = 32
iterations = 200
max_nodes = 0
"""
    path = folder / f"{name}.toml"
    path.write_text(text, encoding="utf-8")
    return load_scenario(path)


def run(scenario: Scenario, waypoints: np.ndarray | None = None) -> tuple[dict, float, int]:
    """Plan (unless given) and drive; returns figures, real-time factor and waypoint count."""
    if waypoints is None:
        _, plan = plan_scenario(scenario)
        if not plan.solved:
            fallback = load_scenario(scenario.source, overrides=["planner.algorithm='dijkstra'"])
            _, plan = plan_scenario(fallback)
        waypoints = plan.waypoints
    _, sim_rng = rngs(scenario.seed)
    res = drive(scenario, waypoints, sim_rng)
    return res.metrics.to_dict(), res.real_time_factor, len(waypoints)


def row(name: str, m: dict, rtf: float, n: int) -> str:
    """One line of the figures table."""
    miss = [k for k, lim in TARGETS.items() if not m[k] <= lim]
    if m["contacts"] or not m["reached_goal"]:
        miss.append("contacts/goal")
    return (
        f"| {name} | {n} | {1e3 * m['rms_m']:.2f} | {1e3 * m['max_m']:.2f} | "
        f"{1e3 * m['steady_state_m']:.3f} | {1e3 * m['final_error_m']:.2f} | "
        f"{m['time_to_goal_s']:.1f} | {m['distance_m']:.1f} | {m['energy_j']:.0f} | "
        f"{m['min_clearance_m']:.2f} | {m['contacts']} | {m['reached_goal']} | {rtf:.0f} | "
        f"{', '.join(miss) or 'all met'} |"
    )


HEADER = (
    "| run | waypoints | RMS mm | max mm | steady mm | final mm | time s | dist m | energy J | "
    "clearance m | contacts | reached | x real time | targets |\n"
    "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="skip the sweep and the faults")
    args = ap.parse_args(argv)
    base = load_scenario("paper_table1")
    run(base, np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]]))  # compile once, not timed
    tmp = Path(tempfile.mkdtemp(prefix="antpath-bench-"))
    cases: list[tuple[str, Scenario]] = [
        ("Table I, weight 0.5", base),
        ("Table I, weight 0.99", load_scenario("paper_table1", overrides=["cost.weight=0.99"])),
    ]
    cases += [(f"bundled {p.stem}", load_scenario(p)) for p in bundled() if p.stem != base.name]
    cases += [(f"map {n}", map_scenario(tmp, n)) for n in MAP_SCENARIOS]
    print("## Figures (cruise 1.0 m/s, defaults)\n")
    print(HEADER)
    plans: dict[str, np.ndarray] = {}
    for name, sc in cases:
        _, plan = plan_scenario(sc)
        if not plan.solved:
            sc = load_scenario(sc.source, overrides=["planner.algorithm='dijkstra'"])
            _, plan = plan_scenario(sc)
            name += " (dijkstra)"
        plans[name] = plan.waypoints
        m, rtf, n = run(sc, plan.waypoints)
        print(row(name, m, rtf, n))
    wall, cpu = [], []
    _, sim_rng = rngs(base.seed)
    wp = plans["Table I, weight 0.99"]
    for _ in range(5):
        res = drive(base, wp, sim_rng)
        wall.append(res.real_time_factor)
        cpu.append(res.cpu_real_time_factor)
    print(
        f"\nreal-time factor, Table I w=0.99 plan, 5 runs (physics 240 Hz, pure pursuit 60 Hz): "
        f"wall clock median {statistics.median(wall):.0f}x (min {min(wall):.0f}, max "
        f"{max(wall):.0f}); per CPU second median {statistics.median(cpu):.0f}x "
        f"(min {min(cpu):.0f}, max {max(cpu):.0f})"
    )
    if args.quick:
        return 0
    sweep_name = next(k for k in plans if k.startswith("map arena"))
    sweep_sc = next(sc for n, sc in cases if n.startswith("map arena"))
    print(f"\n## Lookahead x cruise speed ({sweep_name})\n")
    print(HEADER)
    for cruise in (0.5, 1.0, 1.3):
        for lmin, lmax in ((0.15, 0.5), (0.25, 0.8), (0.5, 1.5)):
            sc = load_scenario(
                sweep_sc.source,
                overrides=[
                    f"controller.cruise_speed={cruise}",
                    f"controller.lookahead_min={lmin}",
                    f"controller.lookahead_max={lmax}",
                ],
            )
            m, rtf, n = run(sc, plans[sweep_name])
            print(row(f"cruise {cruise}, L {lmin}-{lmax} m", m, rtf, n))
    print("\n## Faults (Table I weight 0.99 plan)\n")
    print(HEADER)
    fault_plan = plans["Table I, weight 0.99"]
    faults = {
        "none": [],
        "pose noise 5 mm / 0.005 rad": [
            "faults.position_noise=0.005",
            "faults.heading_noise=0.005",
        ],
        "pose noise 20 mm / 0.02 rad": ["faults.position_noise=0.02", "faults.heading_noise=0.02"],
        "grip x0.3": ["faults.grip_scale=0.3"],
        "grip x0.1": ["faults.grip_scale=0.1"],
        "torque x0.5": ["faults.torque_scale=0.5"],
        "torque x0.2": ["faults.torque_scale=0.2"],
        "sideways push 100 N x 0.3 s at 20 s": [
            "faults.push_time=20.0",
            "faults.push_force=[70.7, -70.7]",
            "faults.push_duration=0.3",
        ],
        "sideways push 250 N x 0.3 s at 20 s": [
            "faults.push_time=20.0",
            "faults.push_force=[176.8, -176.8]",
            "faults.push_duration=0.3",
        ],
    }
    for name, ov in faults.items():
        sc = load_scenario("paper_table1", overrides=["cost.weight=0.99", *ov])
        m, rtf, n = run(sc, fault_plan)
        print(row(name, m, rtf, n))
    return 0


if __name__ == "__main__":
    t0 = time.perf_counter()
    code = main()
    print(f"\n(benchmark took {time.perf_counter() - t0:.0f} s)", file=sys.stderr)
    sys.exit(code)
