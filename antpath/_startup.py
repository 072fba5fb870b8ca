"""A short command's start and end in the ``antpath`` process: no cyclic garbage collection
while it starts, no interpreter teardown after it ends (``antpath plan``, whose wall time is
mostly start-up).

Starting ``antpath plan`` creates some 110 000 objects (numba's typing and lowering
registries, the loaded kernels) that all live until the process ends, and next to no garbage:
Python's collector still walks them all, 0.2 to 0.4 s of a one-second command. At the end,
tearing the interpreter down (clearing every module, destroying numba's and LLVM's objects)
costs as much again, and nothing reads the result. :func:`gc_paused` holds the collector off
while the command starts and then freezes what it made; :func:`exit_now` ends the process once
its output is written. Both act only in the console script's own process (``antpath._entry``
sets ``state["console"]``): a command run in-process (tests, notebooks) leaves the caller's
collector alone. Only the standard library is imported.
"""

from __future__ import annotations

import atexit
import gc
import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager

#: ``console``: this is the ``antpath`` command's process (set by ``antpath._entry``).
#: ``paused``: the collector was switched off by :func:`gc_paused` and is still off.
#: ``exit_now``: set by a command whose output is complete when it returns; the console
#: script then ends with :func:`exit_now` (read and reset by ``antpath._entry``).
state = {"console": False, "paused": False, "exit_now": False}


@contextmanager
def gc_paused() -> Iterator[None]:
    """In the console script's process, switch the cyclic garbage collector off for the block.

    The collector comes back on at the end of the block, or earlier from :func:`resume_gc`
    (``antpath._numba`` calls it when a kernel compile starts: a compile makes many reference
    cycles). Elsewhere, or when the collector is already off, nothing changes.
    """
    if not state["console"] or not gc.isenabled():
        yield
        return
    gc.disable()
    state["paused"] = True
    try:
        yield
    finally:
        resume_gc()


def resume_gc() -> None:
    """Switch the collector back on if :func:`gc_paused` switched it off.

    Every object made so far is frozen first (``gc.freeze``): they live until the process
    ends, and would otherwise all be young and walked by the very next collection.
    """
    if state["paused"]:
        state["paused"] = False
        gc.freeze()
        gc.enable()


def exit_now(code: int) -> None:
    """End the process with ``code`` now: exit hooks run and the standard streams are
    flushed, but the interpreter is not torn down.

    Parameters
    ----------
    code : int
        The exit code; 141 instead when standard output cannot be flushed because its reader
        has gone (as ``antpath.scenarios.cli.main.main`` answers a broken pipe).
    """
    atexit._run_exitfuncs()
    try:
        sys.stdout.flush()
    except BrokenPipeError:
        code = 141
    except (OSError, ValueError):
        pass
    try:
        sys.stderr.flush()
    except (OSError, ValueError):
        pass
    os._exit(code)
