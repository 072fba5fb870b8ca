"""Shared fixtures of the test suite.

The numba kernels are loaded (or, on a version's first use, compiled into the kernel cache)
once, before the first test: otherwise the first test that touches a kernel pays the whole
compile (20-60 s on 2 cores) and ``--durations`` blames it on that test. With this
fixture a test's own time is what ``--durations`` reports for its call; the warm-up shows
as the set-up of the first test.
"""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session", autouse=True)
def kernels() -> float:
    """Load (or compile) the planner, controller and simulator kernels once per session.

    Returns
    -------
    float
        Wall time of the warm-up, s (tens of seconds when it compiled, under a few seconds
        when the kernels came from the cache).
    """
    from antpath.scenarios.loop.warmup import warm_up

    return warm_up()["total"]
