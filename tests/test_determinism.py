"""Determinism: same scenario and seed -> same plan and trajectory, in-process and across processes.

Runs use a cheap budget (few colony iterations) and sensor noise on, so both generators of
:func:`scenarios.loop.runner.rngs` (planner and simulation) are exercised.
"""

from __future__ import annotations

import inspect
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from antpath.scenarios.config.loader import load_scenario
from antpath.scenarios.loop.runner import plan_scenario

CHEAP = ["planner.iterations=10"]
NOISY = [*CHEAP, "faults.position_noise=0.01", "faults.heading_noise=0.01"]


def fingerprint(name: str, overrides: list[str], seed: int | None = None) -> dict[str, str]:
    """sha256 of every array of a headless run (self-contained: also run in a subprocess)."""
    import hashlib

    import numpy as np

    from antpath.scenarios.config.loader import load_scenario
    from antpath.scenarios.loop.runner import run_scenario

    def sha(a: object) -> str:
        a = np.asarray(a)
        return hashlib.sha256(str(a.dtype).encode() + np.ascontiguousarray(a).tobytes()).hexdigest()

    run = run_scenario(load_scenario(name, overrides, seed), snapshots=True)
    p = run.plan
    out = {
        "plan.nodes": sha(p.nodes),
        "plan.waypoints": sha(p.waypoints),
        "plan.cost": repr(p.cost),
        "plan.best_cost": sha(p.history.best_cost),
        "plan.iteration_best_cost": sha(p.history.iteration_best_cost),
        "plan.arrival_rate": sha(p.history.arrival_rate),
        "plan.pheromone": sha(p.pheromone.values),
    }
    for key, arr in run.drive.trajectory.arrays().items():
        out[f"trajectory.{key}"] = sha(arr)
    out["metrics"] = repr(sorted(run.drive.metrics.to_dict().items()))
    return out


CASES = [("paper_table1", CHEAP), ("random64_threats", NOISY)]
IDS = ["paper_table1", "random64_threats-noise"]


@pytest.mark.parametrize(("name", "overrides"), CASES, ids=IDS)
def test_same_seed_same_run_in_process(name: str, overrides: list[str]) -> None:
    assert fingerprint(name, overrides) == fingerprint(name, overrides)


@pytest.mark.parametrize(("name", "overrides"), CASES, ids=IDS)
def test_same_seed_same_run_across_processes(name: str, overrides: list[str]) -> None:
    code = (
        inspect.getsource(fingerprint)
        + f"\nimport json\nprint(json.dumps(fingerprint({name!r}, {overrides!r})))\n"
    )
    env = {**os.environ, "PYTHONHASHSEED": "12345"}  # no dependence on str hash order either
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=300, env=env
    )
    assert done.returncode == 0, done.stderr
    other = json.loads(done.stdout.strip().splitlines()[-1])
    here = fingerprint(name, overrides)
    differ = sorted(k for k in here if here[k] != other.get(k))
    assert not differ, f"{name}: differs between processes: {differ}"
    assert other.keys() == here.keys()


def test_different_seeds_give_different_colonies() -> None:
    runs = [plan_scenario(load_scenario("paper_table1", CHEAP, seed), snapshots=True)[1]
            for seed in (1, 2)]  # fmt: skip
    a, b = runs
    assert not np.array_equal(a.history.iteration_best_cost, b.history.iteration_best_cost) or (
        not np.array_equal(a.history.arrival_rate, b.history.arrival_rate)
    )
    assert not np.array_equal(a.pheromone.values, b.pheromone.values)
