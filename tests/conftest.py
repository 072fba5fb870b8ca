"""Shared fixtures of the test suite.

The numba kernels are loaded (or, on a version's first use, compiled into the kernel cache)
once, before the first test: otherwise the first test that touches a kernel pays the whole
compile (20-60 s on 2 cores) and ``--durations`` blames it on that test. With this
fixture a test's own time is what ``--durations`` reports for its call; the warm-up shows
as the set-up of the first test.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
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


# -- drawn floors with narrow passages (0.02 m cells, row 0 at the bottom) -------------------

FLOOR_RES = 0.02


def _slanted_door(angle_deg: float, door: float) -> np.ndarray:
    """8 x 5 m at 0.02 m: a wall 0.6 m thick across x = 3.7-4.3 m with one straight channel
    ``door`` m wide through (4, 2.5) at ``angle_deg`` from the x axis; blocked cells."""
    ny, nx = round(5.0 / FLOOR_RES), round(8.0 / FLOOR_RES)
    yy, xx = (np.mgrid[0:ny, 0:nx] + 0.5) * FLOOR_RES
    a = math.radians(angle_deg)
    across = -(xx - 4.0) * math.sin(a) + (yy - 2.5) * math.cos(a)
    b = (np.abs(xx - 4.0) <= 0.3) & (np.abs(across) > door / 2)
    b[:2], b[-2:], b[:, :2], b[:, -2:] = True, True, True, True
    return b


def _bend(width: float) -> np.ndarray:
    """8 x 5 m at 0.02 m: a wall across x = 3-6 m with one corridor ``width`` m wide through it
    that turns twice at right angles (east at y = 1 m to x = 4.5 m, north to y = 3.5 m, east
    again); blocked cells."""
    ny, nx = round(5.0 / FLOOR_RES), round(8.0 / FLOOR_RES)
    yy, xx = (np.mgrid[0:ny, 0:nx] + 0.5) * FLOOR_RES
    h = width / 2
    leg1 = (np.abs(yy - 1.0) <= h) & (xx <= 4.5 + h)
    leg2 = (np.abs(xx - 4.5) <= h) & (yy >= 1.0 - h) & (yy <= 3.5 + h)
    leg3 = (np.abs(yy - 3.5) <= h) & (xx >= 4.5 - h)
    b = (xx > 3.0) & (xx < 6.0) & ~(leg1 | leg2 | leg3)
    b[:2], b[-2:], b[:, :2], b[:, -2:] = True, True, True, True
    return b


def _wall_gap(gap: float) -> np.ndarray:
    """8 x 5 m at 0.02 m: a wall 1 m thick across x = 3.5-4.5 m, leaving one gap ``gap`` m
    wide beside the outer wall at the top (y from 4.96 - gap to 4.96 m); blocked cells. The
    body turns in place only near the gap's lower side, off its middle."""
    ny, nx = round(5.0 / FLOOR_RES), round(8.0 / FLOOR_RES)
    yy, xx = (np.mgrid[0:ny, 0:nx] + 0.5) * FLOOR_RES
    b = (xx >= 3.5) & (xx <= 4.5) & (yy < 4.96 - gap)
    b[:2], b[-2:], b[:, :2], b[:, -2:] = True, True, True, True
    return b


@pytest.fixture
def wall_gap() -> Callable[[float], np.ndarray]:
    """``wall_gap(gap)``: the blocked cells of that floor."""
    return _wall_gap


@pytest.fixture
def slanted_door() -> Callable[[float, float], np.ndarray]:
    """``slanted_door(angle_deg, door)``: the blocked cells of that floor."""
    return _slanted_door


@pytest.fixture
def bend() -> Callable[[float], np.ndarray]:
    """``bend(width)``: the blocked cells of that floor."""
    return _bend
