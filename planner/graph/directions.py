"""The eight grid directions shared by the graph and the compiled kernels (constants only).

Kept apart from :mod:`planner.graph.build` so that the kernels, which freeze these arrays into
their machine code, depend on this file alone (:func:`antpath._numba.kernel_key`).
"""

from __future__ import annotations

import numpy as np

#: Neighbour offsets (dc, dr) in the order E, NE, N, NW, W, SW, S, SE; ``OPPOSITE[k]`` is the
#: reverse direction of ``k``.
DIRECTIONS = np.array(
    [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)], dtype=np.int64
)
OPPOSITE = np.array([4, 5, 6, 7, 0, 1, 2, 3], dtype=np.int64)
