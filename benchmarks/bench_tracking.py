"""Tracking benchmark (issue 9): constant speed on the smoothed reference, both sensing
profiles, against the issue's targets; the smoothing's length saving; the real-time factor.

Run ``python benchmarks/bench_tracking.py`` (``--faults`` adds the fault table of issue 5).
Every run goes through the runner (plan with the scenario's seed, smoothing, drive with the
simulation generator). Cases: Table I at two weights, every bundled scenario that is not a
fault or realistic variant, and two extra map scenarios on a 1 m grid written here.

Targets (issue 9), printed beside each figure:

* ideal sensing: time to goal <= 1.05 x driven length / cruise + the ramps' lost time
  (``cruise / (2 accel) + cruise / (2 decel)``); RMS <= 5 mm, max <= 30 mm; 0 contacts;
* realistic sensing, compensated: RMS <= 20 mm, max <= 60 mm, final <= 30 mm, 0 contacts,
  goal reached (the uncompensated run printed beside it);
* the closed loop >= 300x real time headless.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

from antpath.scenarios.config.loader import DATA_DIR, Scenario, bundled, load_scenario
from antpath.scenarios.loop.runner import RunResult, drive_plan, run_scenario

MAP_SCENARIOS = {
    # name: (map file, start, goal) on a 1 m grid
    "arena": ("arena.map", (3.0, 3.0), (45.0, 45.0)),
    "random-64-64-20": ("random-64-64-20.map", (1.0, 1.0), (62.0, 62.0)),
}
IDEAL = {"rms_m": 0.005, "max_m": 0.030}
REAL = {"rms_m": 0.020, "max_m": 0.060, "final_error_m": 0.030}
RTF_TARGET = 300.0


def map_scenario(folder: Path, name: str, extra: str = "") -> Scenario:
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
algorithm = "aco-gf"
ants = 32
iterations = 200
max_nodes = 0
{extra}
"""
    path = folder / f"{name}.toml"
    path.write_text(text, encoding="utf-8")
    return load_scenario(path)


def time_bound(sc: Scenario, distance: float) -> float:
    """The issue's time-to-goal target for a run that drove ``distance`` metres."""
    c = sc.controller
    ramps = c.cruise_speed / (2 * c.accel) + c.cruise_speed / (2 * c.decel)
    return 1.05 * distance / c.cruise_speed + ramps


def verdict(ok: bool) -> str:
    return "met" if ok else "MISSED"


def ideal_row(name: str, sc: Scenario, run: RunResult) -> tuple[str, bool]:
    m, sm = run.drive.metrics, run.smoothed
    bound = time_bound(sc, m.distance_m)
    ok = (m.reached_goal and m.contacts == 0 and m.time_to_goal_s <= bound
          and all(getattr(m, k) <= v for k, v in IDEAL.items()))  # fmt: skip
    return (
        f"| {name} | {run.plan.length:.1f} | {sm.length:.1f} | {sm.corners}/{sm.slowed}/{sm.sharp}"
        f" | {m.time_to_goal_s:.1f} (<= {bound:.1f}) | {100 * m.speed_deviation:.1f} | "
        f"{1e3 * m.rms_m:.2f} | {1e3 * m.max_m:.2f} | {1e3 * m.steady_state_m:.3f} | "
        f"{1e3 * m.final_error_m:.2f} | {1e3 * m.corner_overshoot_m:.1f} | "
        f"{m.plan_deviation_max_m:.2f} | {m.energy_j:.0f} | {m.contacts} | "
        f"{run.drive.real_time_factor:.0f} / {run.drive.cpu_real_time_factor:.0f} | {verdict(ok)} |"
    ), ok


IDEAL_HEADER = (
    "| run | plan m | smoothed m | corners/slowed/sharp | time s (target) | speed dev % | "
    "RMS mm | max mm | steady mm | final mm | overshoot mm | from plan m | energy J | "
    "contacts | x real time (wall / CPU) | targets |\n|" + "---|" * 16
)


def realistic_row(name: str, on: RunResult, off: RunResult) -> tuple[str, bool]:
    a, b = on.drive.metrics, off.drive.metrics
    ok = a.reached_goal and a.contacts == 0 and all(getattr(a, k) <= v for k, v in REAL.items())
    return (
        f"| {name} | {1e3 * a.rms_m:.2f} / {1e3 * b.rms_m:.2f} | {1e3 * a.max_m:.2f} / "
        f"{1e3 * b.max_m:.2f} | {1e3 * a.final_error_m:.2f} / {1e3 * b.final_error_m:.2f} | "
        f"{100 * a.speed_deviation:.1f} / {100 * b.speed_deviation:.1f} | {a.contacts} / "
        f"{b.contacts} | {a.reached_goal} / {b.reached_goal} | {on.drive.real_time_factor:.0f} / "
        f"{on.drive.cpu_real_time_factor:.0f} | {verdict(ok)} |"
    ), ok


REAL_HEADER = (
    "| run (compensated / uncompensated) | RMS mm (<= 20) | max mm (<= 60) | final mm (<= 30) | "
    "speed dev % | contacts | reached | x real time (wall / CPU) | targets |\n|" + "---|" * 9
)


def with_sets(sc: Scenario, sets: list[str]) -> Scenario:
    return load_scenario(sc.source, overrides=sets)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--faults", action="store_true", help="also the fault table (issue 5)")
    args = ap.parse_args(argv)
    tmp = Path(tempfile.mkdtemp(prefix="antpath-bench-"))
    base = load_scenario("paper_table1")
    run_scenario(base, snapshots=False)  # load the compiled kernels, not timed
    skip = ("fault_", "_realistic")
    cases: list[tuple[str, Scenario]] = [
        ("Table I, weight 0.5", base),
        ("Table I, weight 0.99", load_scenario("paper_table1", overrides=["cost.weight=0.99"])),
    ]
    cases += [(f"bundled {p.stem}", load_scenario(p)) for p in bundled()
              if p.stem != base.name and not any(k in p.stem for k in skip)]  # fmt: skip
    cases += [(f"map {n}", map_scenario(tmp, n)) for n in MAP_SCENARIOS]
    print("## Ideal sensing, constant speed (cruise 1.0 m/s)\n")
    print(IDEAL_HEADER)
    runs: dict[str, tuple[Scenario, RunResult]] = {}
    missed = 0
    # Scenarios with [[events]] re-plan while driving: their rows follow in a table of their
    # own (the targets printed for reference, not counted: bench_replan.py measures them).
    events = [(n, sc) for n, sc in cases if sc.events]
    cases = [(n, sc) for n, sc in cases if not sc.events]
    for name, sc in cases:
        run = run_scenario(sc, snapshots=False)
        if not run.plan.solved:
            print(f"| {name} | no path: {run.plan.message} |")
            continue
        runs[name] = (sc, run)
        line, ok = ideal_row(name, sc, run)
        missed += not ok
        print(line)
    print("\n## Scenarios with events (re-planning in the loop; not counted above)\n")
    print(IDEAL_HEADER)
    for name, sc in events:
        run = run_scenario(sc, snapshots=False)
        status = run.status if run.plan.solved else "no path"
        line = ideal_row(name, sc, run)[0] if run.plan.solved else f"| {name} | no path |"
        print(line.replace(f"| {name} |", f"| {name} ({status}) |", 1))
    print("\n## Stop-and-turn on the same plans (before issue 9)\n")
    print("| run | time s | RMS mm | max mm | speed dev % |\n|---|---|---|---|---|")
    for name, (sc, run) in runs.items():
        st = with_sets(sc, ["controller.corners='stop-turn'"])
        m = drive_plan(st, run.plan, run.smoothed).metrics
        print(f"| {name} | {m.time_to_goal_s:.1f} | {1e3 * m.rms_m:.2f} | {1e3 * m.max_m:.2f} | "
              f"{100 * m.speed_deviation:.1f} |")  # fmt: skip
    print("\n## Realistic sensing (50 Hz, 1 cm, 0.5 deg, 0.1 s latency)\n")
    print(REAL_HEADER)
    for name, (sc, run) in runs.items():
        real = with_sets(sc, ["sensing.profile='realistic'"])
        raw = with_sets(sc, ["sensing.profile='realistic'", "sensing.compensate=false"])
        on = RunResult(real, run.graph, run.plan, drive_plan(real, run.plan, run.smoothed),
                       run.smoothed)  # fmt: skip
        off = RunResult(raw, run.graph, run.plan, drive_plan(raw, run.plan, run.smoothed),
                        run.smoothed)  # fmt: skip
        line, ok = realistic_row(name, on, off)
        missed += not ok
        print(line)
    print("\n## Length saved by the smoothing\n")
    for name in ("Table I, weight 0.99", "bundled berlin_threats"):
        if name in runs:
            run = runs[name][1]
            p, sm = run.plan, run.smoothed
            print(f"- {name}: plan {p.length:.2f} m -> smoothed {sm.length:.2f} m "
                  f"({p.length - sm.length:.2f} m, {100 * (1 - sm.length / p.length):.1f} %); "
                  f"cost {p.cost:.4f} -> {sm.cost:.4f}")  # fmt: skip
    sc, run = runs["Table I, weight 0.99"]
    wall, cpu = [], []
    for _ in range(5):
        d = drive_plan(sc, run.plan, run.smoothed)
        wall.append(d.real_time_factor)
        cpu.append(d.cpu_real_time_factor)
    rtf = statistics.median(wall)
    missed += rtf < RTF_TARGET
    print(f"\nreal-time factor, Table I w=0.99, smoothed, ideal sensing, 5 runs (physics 240 Hz, "
          f"pure pursuit 60 Hz): wall clock median {rtf:.0f}x (min {min(wall):.0f}, max "
          f"{max(wall):.0f}); per CPU second median {statistics.median(cpu):.0f}x "
          f"(target >= {RTF_TARGET:.0f}x: {verdict(rtf >= RTF_TARGET)})")  # fmt: skip
    fault_missed = 0
    if args.faults:
        print("\n## Faults (Table I weight 0.99; the ideal-sensing targets for reference)\n")
        print(IDEAL_HEADER)
        for f in ("low_grip", "pose_noise", "push", "weak_motor"):
            fsc = load_scenario(f"fault_{f}")
            line, ok = ideal_row(f"fault_{f}", fsc, run_scenario(fsc, snapshots=False))
            fault_missed += not ok
            print(line)
    faults = f" (faults: {fault_missed} of 4 miss the ideal targets)" if args.faults else ""
    print(f"\n{missed} target rows missed{faults}")
    return 0


if __name__ == "__main__":
    t0 = time.perf_counter()
    code = main()
    print(f"\n(benchmark took {time.perf_counter() - t0:.0f} s)", file=sys.stderr)
    sys.exit(code)
