"""Online re-planning in the loop: sudden threats met by the driving robot, 20 seeds per scenario.

For each bundled event scenario and seed the whole run is simulated (plan, smooth, drive,
events, re-plans). Printed per scenario:

* outcome: runs that reached the goal / stopped blocked / timed out, contacts, least clearance
  to a new threat's post (m);
* warm vs cold start of each re-plan (same graph, budget and seed): median and worst gap to the
  exact optimum on the new graph, median iterations to come within 1 % of it;
* compute time per re-plan (graph update + colony + smoothing; the colony part alone beside
  it), median and worst, against the scenario's configured ``replan.latency`` and the
  targets (Table I <= 10 ms, 256 x 256 <= 150 ms), and as a ratio to a full graph rebuild plus
  a cold full-budget plan measured in the same run (the baseline of a planner that starts
  over);
* extra distance over the informed plan (the reference the robot would have driven had it
  known the change from the start), per event, median and worst; and per run the extra
  distance and time of the driven run over a run of the informed scenario.

    python benchmarks/bench_replan.py [--seeds N] [--only NAME ...]
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from antpath.planner import build_graph, plan  # noqa: E402
from antpath.planner.warmup import warm_up  # noqa: E402
from antpath.scenarios.config.loader import Scenario, load_scenario  # noqa: E402
from antpath.scenarios.loop.runner import run_scenario  # noqa: E402

SCENARIOS = ("paper_table1_new_threat", "paper_table1_late_threat", "random64_threat_sequence",
             "berlin_threat_sequence", "corridor_blocked")  # fmt: skip
#: Compute-time targets of the issue per map, s.
TARGETS = {"paper_table1": 0.010, "berlin": 0.150}


def informed_scenario(sc: Scenario) -> Scenario | None:
    """The scenario with every event's change known from the start (None with blocks)."""
    if any(ev.block is not None for ev in sc.events):
        return None
    removed = {ev.remove_threat for ev in sc.events if ev.remove_threat is not None}
    threats = [t for i, t in enumerate(sc.map.threats) if i not in removed]
    threats += [ev.add_threat for ev in sc.events if ev.add_threat is not None]
    return replace(sc, map=replace(sc.map, threats=tuple(threats)), events=())


def to_within(history: np.ndarray, optimum: float, tol: float = 0.01) -> float:
    """1-based iteration at which the best cost first came within ``tol`` of the optimum."""
    ok = np.flatnonzero(np.asarray(history) <= optimum * (1.0 + tol) + 1e-12)
    return float(ok[0] + 1) if len(ok) else math.inf


def one(name: str, seed: int) -> dict:
    """One seeded run of an event scenario and its figures."""
    sc = load_scenario(name, seed=seed)
    run = run_scenario(sc, snapshots=False)
    out: dict = {"status": run.status, "reason": run.reason, "events": []}
    d = run.drive
    out["contacts"] = int(d.metrics.contacts) if d is not None else 0
    for rec in run.replanner.records if run.replanner is not None else []:
        e = rec.to_dict()
        e["smooth_s"] = rec.smooth_s
        e["colony_s"] = rec.plan.time_s if rec.plan is not None else math.nan
        if rec.plan is not None and rec.plan.solved and rec.cold_plan is not None:
            opt = rec.plan.optimal_cost
            e["warm_it"] = to_within(rec.plan.history.best_cost, opt)
            e["cold_it"] = to_within(rec.cold_plan.history.best_cost, opt)
            # baseline in the same run: rebuild the graph and plan cold with the full budget
            g = rec.plan_graph
            t0 = time.perf_counter()
            rebuilt = build_graph(g.problem, sc.planner.r_critical)
            t1 = time.perf_counter()
            full = plan(g.problem, sc.planner, np.random.default_rng(0), graph=rebuilt)
            e["restart_s"] = (t1 - t0) + full.time_s
        out["events"].append(e)
    inf = informed_scenario(sc)
    if inf is not None and run.status == "reached":
        base = run_scenario(inf, snapshots=False)
        if base.drive is not None and base.drive.metrics.reached_goal:
            m, b = run.drive.metrics, base.drive.metrics
            out["run_extra_m"] = m.distance_m - b.distance_m
            out["run_extra_s"] = m.time_to_goal_s - b.time_to_goal_s
    return out


def _stat(values: list[float], scale: float = 1.0, fmt: str = ".2f") -> str:
    v = np.array([x for x in values if x is not None and math.isfinite(x)], dtype=float)
    if len(v) == 0:
        return "-"
    return f"{format(scale * np.median(v), fmt)} / {format(scale * v.max(), fmt)}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=20, help="seeds per scenario (default 20)")
    ap.add_argument("--only", nargs="*", default=None, help="scenario names to run")
    args = ap.parse_args()
    warm_up()
    names = args.only or list(SCENARIOS)
    print(f"online re-planning, {args.seeds} seeds per scenario (seed 0..{args.seeds - 1})")
    print("figures: median / worst over all events (or runs) of the scenario\n")
    for name in names:
        t0 = time.perf_counter()
        runs = [one(name, s) for s in range(args.seeds)]
        evs = [e for r in runs for e in r["events"]]
        replans = [e for e in evs if e["gap"] is not None]
        n = len(runs)
        count = {k: sum(r["status"] == k for r in runs) for k in ("reached", "blocked", "timeout")}
        sc = load_scenario(name)
        target = next((v for k, v in TARGETS.items() if name.startswith(k)), None)
        comp = [e["compute_s"] for e in replans]
        over = sum(c > sc.replan.latency for c in comp)
        print(f"== {name}: {sc.description}")
        clear = [e["min_clearance_m"] for e in evs if e["min_clearance_m"] is not None]
        print(
            f"  runs: reached {count['reached']}/{n}, blocked {count['blocked']}/{n}, timeout "
            f"{count['timeout']}/{n}; contacts {sum(r['contacts'] for r in runs)}; "
            f"clearance to a new threat/block (m) min {min(clear, default=math.nan):.2f}"
        )
        if count["blocked"]:
            reasons = {r["reason"] for r in runs if r["status"] == "blocked"}
            print(f"  blocked because: {sorted(reasons)[0]}")
        if replans:
            print(
                f"  re-plans {len(replans)}: gap to the new optimum % warm "
                f"{_stat([e['gap'] for e in replans], 100)}, cold "
                f"{_stat([e['cold_gap'] for e in replans], 100)}; iterations to within 1 %: "
                f"warm {_stat([e['warm_it'] for e in replans], 1, '.0f')}, cold "
                f"{_stat([e['cold_it'] for e in replans], 1, '.0f')}"
            )
            tgt = f" (target {1000 * target:.0f} ms)" if target else ""
            planning = [e["compute_s"] - e["smooth_s"] for e in replans]
            ratio = [p / e["restart_s"] for p, e in zip(planning, replans, strict=True)
                     if e.get("restart_s")]  # fmt: skip
            print(
                f"  compute per re-plan ms: planning (graph update + snap + colony) "
                f"{_stat(planning, 1000, '.1f')}{tgt}, of it the colony "
                f"{_stat([e['colony_s'] for e in replans], 1000, '.1f')}; smoothing "
                f"{_stat([e['smooth_s'] for e in replans], 1000, '.1f')}; total "
                f"{_stat(comp, 1000, '.1f')}, above the configured latency "
                f"{1000 * sc.replan.latency:.0f} ms: {over}/{len(comp)}"
            )
            print(
                "  planning / (graph rebuild + cold full-budget plan, same run): "
                f"{_stat(ratio, 1, '.2f')}"
            )
            print(
                f"  extra distance over the informed plan m (per event): "
                f"{_stat([e['extra_distance_m'] for e in replans])}; per run: distance m "
                f"{_stat([r.get('run_extra_m') for r in runs])}, time s "
                f"{_stat([r.get('run_extra_s') for r in runs])}"
            )
        print(f"  ({time.perf_counter() - t0:.0f} s)\n", flush=True)


if __name__ == "__main__":
    main()
