"""What compiles at first use: one specialisation per kernel, colony kernels in a second process.

Checked by the overloads the dispatchers hold and by numba's cache hit and miss counts, never
by time.
"""

from __future__ import annotations

import os
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pytest
from numba.core import types as nbtypes

from antpath import _compile_jobs, _numba


def _module(name: str, source: str) -> types.ModuleType:
    """A module named ``antpath.<name>`` (an antpath kernel module) made from ``source``."""
    mod = types.ModuleType(f"antpath.{name}")
    mod.__dict__["njit"] = _numba.njit
    exec(compile(source, f"<{name}>", "exec"), mod.__dict__)
    sys.modules[mod.__name__] = mod
    return mod


CALLS = """
@njit
def callee(a, k):
    return a[k] * 2.0

@njit
def caller(a):
    s = callee(a, 0) + callee(a, 1)   # constants
    i = 0
    while i < a.shape[0]:            # a loop counter, first typed as its literal 0
        s += callee(a, i)
        i += 1
    return s
"""


def test_a_kernel_called_with_constants_and_a_loop_counter_compiles_once() -> None:
    mod = _module("_test_plain_calls", CALLS)
    try:
        assert mod.caller(np.arange(3.0)) == 2.0 * (0 + 1 + 0 + 1 + 2)
        sigs = mod.callee.signatures
        assert len(sigs) == 1, sigs  # numba's own typing compiled three: 0, 1 and int64
        assert not any(isinstance(t, nbtypes.Literal) for t in sigs[0])
    finally:
        del sys.modules[mod.__name__]


def test_plain_python_runs_a_kernel_and_its_callees_without_compiling() -> None:
    mod = _module("_test_plain_python", CALLS)
    try:
        f = _compile_jobs.plain_python(mod.caller)
        assert f(np.arange(3.0)) == 8.0
        assert mod.caller.signatures == [] and mod.callee.signatures == []
    finally:
        del sys.modules[mod.__name__]


CHILD_REPORT = """
import json
from antpath import _compile_jobs
from antpath.planner.config import PlannerConfig
from antpath.planner.warmup import load_kernels
load_kernels(PlannerConfig(), snapshots=True)
out = {}
for group in ("GRAPH", "COLONY"):
    for module, name in getattr(_compile_jobs, group):
        d = _compile_jobs._kernel(module, name)
        out[name] = [group, sum(d._cache_hits.values()), sum(d._cache_misses.values())]
print(json.dumps(out))
"""


@pytest.mark.slow
def test_first_use_compiles_the_colony_kernels_in_a_second_process(tmp_path: Path) -> None:
    """Empty cache: this process compiles the graph's kernels and loads the colony's."""
    import json

    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path), "ANTPATH_QUIET_COMPILE": "1"}
    env.pop("ANTPATH_COMPILE_JOBS", None)
    if _compile_jobs._cpus() < 2:
        pytest.skip("one core: no second process")
    out = subprocess.run(
        [sys.executable, "-c", CHILD_REPORT], env=env, capture_output=True, text=True, check=True
    )
    counts = json.loads(out.stdout.splitlines()[-1])
    for name, (group, hits, misses) in counts.items():
        if group == "GRAPH":
            assert (hits, misses) == (0, 1), (name, hits, misses)
        else:
            assert (hits, misses) == (1, 0), (name, hits, misses)  # the other process's
