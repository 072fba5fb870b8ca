"""Polyline helpers shared by the planner and the controller (numpy only).

Both packages prepare waypoint lists the same way; they may not import each other
(tests/test_architecture.py), so the shared step lives in the root package.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray


def distinct_points(points: ArrayLike) -> NDArray[np.float64]:
    """Vertices ``(N, 2)`` in metres with consecutive duplicates (within 1 nm) removed.

    Parameters
    ----------
    points : array_like, shape (N, 2)
        Polyline vertices, m.

    Returns
    -------
    numpy.ndarray, shape (K, 2)
        The distinct vertices, K >= 2.

    Raises
    ------
    ValueError
        When fewer than two distinct vertices remain.
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    keep = np.ones(len(p), dtype=bool)
    keep[1:] = np.hypot(*np.diff(p, axis=0).T) > 1e-9
    p = p[keep]
    if len(p) < 2:
        raise ValueError("the path needs at least two distinct waypoints")
    return p
