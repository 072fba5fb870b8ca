"""Grid steps shared by the compiled kernels: direction offsets, the octile bound, and the
step filter of the window searches (:mod:`planner.local_search`, :mod:`planner.hop_route`).
"""

from __future__ import annotations

import numpy as np
from antpath.planner.graph import DIRECTIONS

from antpath._numba import njit

#: Column and row offset of each direction of :data:`planner.graph.DIRECTIONS`.
DC = np.ascontiguousarray(DIRECTIONS[:, 0])
DR = np.ascontiguousarray(DIRECTIONS[:, 1])


@njit(cache=True, inline="always")
def octile(dc, dr, lb):  # pragma: no cover - compiled
    """``lb`` x the octile step distance of a cell offset ``(dc, dr)``."""
    dc = abs(dc)
    dr = abs(dr)
    return lb * (max(dc, dr) + 0.41421356237309503 * min(dc, dr))


@njit(cache=True, inline="always")
def open_step(v, k, c, r, box, nbr, seen, onpath, stamp, dst):  # pragma: no cover - compiled
    """The node one step from ``v`` in direction ``k`` (cell ``(c, r)``) when a window search
    may enter it, else -1: inside ``box = (c0, c1, r0, r1)``, across a usable edge, walked by
    some ant (``seen``) and not elsewhere on the path (``onpath != stamp``, ``dst`` excepted).
    """
    c0, c1, r0, r1 = box
    if c < c0 or c > c1 or r < r0 or r > r1:
        return -1
    w = nbr[v, k]
    if w < 0 or seen[w] == 0 or (onpath[w] == stamp and w != dst):
        return -1
    return w
