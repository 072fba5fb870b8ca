"""First use on two cores: the colony kernels compile in a second process meanwhile.

A plan calls two groups of kernels that share no compiled code: the graph's
(:data:`GRAPH`: edge geometry, the exact solver, the guidance field, the edge weights) and the
colony's (:data:`COLONY`: the iterations with the walk and the window re-routing, the final
pass, the pheromone snapshots). Compiled one after the other they took 9 and 16 s of CPU for
``antpath plan paper_table1`` (``docs/startup.md``). When the kernel cache has no colony
kernel yet, :func:`compiling_colony` starts ``python -m antpath._compile_jobs``, which runs
the same 5 x 5 warm-up plan with the graph kernels as plain Python (a millisecond on 5 x 5;
only the colony kernels compile there, into the shared cache), while this process compiles
the graph kernels. When this process first calls a colony kernel it waits for the other to
end and then loads that kernel from the cache. If the other process fails in any way, the
kernel is compiled here as before: the worst case is the serial compile.

Not used when the cache is in memory only, on one core, when ``ANTPATH_COMPILE_JOBS=1``, for
the exact solver alone, or when the colony's iterations kernel is cached (its index file
exists).
"""

from __future__ import annotations

import importlib
import os
import pickle
import subprocess
import sys
import threading
import time
import types
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

#: (module, name) of the kernels Python calls to build and price the graph.
GRAPH = (
    ("antpath.planner.graph.kernels", "edge_geometry_serial"),
    ("antpath.planner.exact.dijkstra", "_dijkstra"),
    ("antpath.planner.colony.guidance", "_field"),
    ("antpath.planner.colony.weight_kernels", "edge_weights32"),
)
#: (module, name) of the kernels Python calls to run the colony (none calls a GRAPH one).
COLONY = (
    ("antpath.planner.colony.kernel", "run_iterations"),
    ("antpath.planner.colony.polish", "_final_pass"),
    ("antpath.planner.colony.kernel", "true_pheromone"),
)


def _kernel(module: str, name: str) -> Any:
    return getattr(importlib.import_module(module), name)


def _cpus() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def _cached(disp: Any) -> bool:
    """Whether ``disp`` has an index file in the kernel cache (some overload was saved)."""
    cache_file = getattr(getattr(disp, "_cache", None), "_cache_file", None)
    index = getattr(cache_file, "_index_path", None)
    return index is None or Path(index).exists()


def wanted(config: Any) -> bool:
    """Whether to compile the colony kernels in a second process now (module docstring):
    ``config`` runs a colony and the cache has no colony iterations kernel yet (a later
    first use of the snapshot kernel alone, 0.4 s of CPU, is not worth a process)."""
    from antpath import _numba

    if os.environ.get("ANTPATH_COMPILE_JOBS") == "1" or _cpus() < 2:
        return False
    if config.algorithm == "dijkstra" or _numba.cache_dir() is None:
        return False
    return not _cached(_kernel(*COLONY[0]))


def plain_python(disp: Any, memo: dict[int, types.FunctionType] | None = None) -> Any:
    """``disp``'s Python function, calling the Python functions of the kernels it calls.

    Parameters
    ----------
    disp : numba dispatcher
        An antpath kernel.
    memo : dict, optional
        Functions made so far (by ``id`` of the dispatcher), for kernels calling each other.

    Returns
    -------
    function
        The kernel's code with its own copy of its module's globals, in which every antpath
        kernel is replaced by its plain Python function too (nothing compiles when it runs).
    """
    from numba.core.dispatcher import Dispatcher

    memo = {} if memo is None else memo
    if id(disp) in memo:
        return memo[id(disp)]
    f = disp.py_func
    scope = dict(f.__globals__)
    out = types.FunctionType(f.__code__, scope, f.__name__, f.__defaults__, f.__closure__)
    memo[id(disp)] = out
    for key, value in f.__globals__.items():
        if isinstance(value, Dispatcher) and (value.py_func.__module__ or "").startswith(
            "antpath."
        ):
            scope[key] = plain_python(value, memo)
    return out


@contextmanager
def replaced(kernels: dict[Any, Callable[..., Any]]) -> Iterator[None]:
    """Replace each dispatcher (key) by its value wherever an antpath module holds it."""
    changes = []
    for name, module in list(sys.modules.items()):
        if not name.startswith("antpath.") or module is None:
            continue
        for key, value in list(vars(module).items()):
            if any(value is k for k in kernels):
                changes.append((module, key, value))
                setattr(module, key, next(v for k, v in kernels.items() if k is value))
    try:
        yield
    finally:
        for module, key, value in changes:
            setattr(module, key, value)


def _waiting(proc: subprocess.Popen[bytes], disp: Any, done: list[bool]) -> Callable[..., Any]:
    def call(*args: Any) -> Any:
        if not done[0]:
            done[0] = True
            proc.wait()
        return disp(*args)

    return call


@contextmanager
def compiling_colony(config: Any, snapshots: bool) -> Iterator[bool]:
    """While the block runs, the colony kernels compile in a second process when
    :func:`wanted`; the block's first call of one waits for it. Yields whether it started.

    Parameters
    ----------
    config : PlannerConfig
        The warm-up plan's configuration (as :func:`planner.warmup.load_kernels` runs it).
    snapshots : bool
        Also the snapshot kernel (a second warm-up plan keeping snapshots).
    """
    if not wanted(config):
        yield False
        return
    env = {**os.environ, "ANTPATH_QUIET_COMPILE": "1", "ANTPATH_COMPILE_JOBS": "1"}
    try:
        proc = subprocess.Popen(
            [sys.executable, "-m", "antpath._compile_jobs"],
            stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env,
        )  # fmt: skip
        assert proc.stdin is not None
        proc.stdin.write(pickle.dumps((config, snapshots)))
        proc.stdin.close()
    except (OSError, pickle.PicklingError):  # no second process: compile here as before
        yield False
        return
    done = [False]
    try:
        with replaced({k: _waiting(proc, k, done) for k in (_kernel(m, n) for m, n in COLONY)}):
            yield True
    finally:
        if proc.poll() is None:  # the block ended early (an error): stop the other process
            proc.kill()
        proc.wait()


def _watch_parent() -> None:
    """End this process when the one that started it has gone (killed, interrupted)."""
    parent = os.getppid()

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(0.2)
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()


def main() -> int:
    """The second process: the warm-up plan with the graph kernels as plain Python."""
    _watch_parent()
    config, snapshots = pickle.loads(sys.stdin.buffer.read())
    from antpath.planner.warmup import load_kernels

    graph = [_kernel(m, n) for m, n in GRAPH]
    memo: dict[int, types.FunctionType] = {}
    with replaced({k: plain_python(k, memo) for k in graph}):
        load_kernels(config, snapshots, parallel=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
