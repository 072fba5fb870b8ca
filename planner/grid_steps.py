"""Grid steps shared by the compiled kernels: direction offsets and the octile bound."""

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
