"""Grid steps shared by the compiled kernels: direction offsets, edge bits, the octile bound."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from antpath._numba import njit
from antpath.planner.graph.directions import DIRECTIONS

#: Column and row offset of each direction of :data:`planner.graph.directions.DIRECTIONS`.
DC = np.ascontiguousarray(DIRECTIONS[:, 0])
DR = np.ascontiguousarray(DIRECTIONS[:, 1])


def edge_bits(nbr: NDArray[np.int64]) -> NDArray[np.uint8]:
    """Bit ``k`` of entry ``v`` set when edge ``k`` of node ``v`` is usable (``nbr[v, k] >= 0``).

    Parameters
    ----------
    nbr : numpy.ndarray, shape (n, 8)
        Head node of each edge, -1 where there is none (``planner.graph.build.Graph.nbr``).

    Returns
    -------
    numpy.ndarray of uint8, shape (n,)
        The kernels step to ``v + DC[k] + DR[k] nx`` where the bit is set, without reading
        ``nbr``.
    """
    return np.packbits(nbr >= 0, axis=1, bitorder="little").reshape(-1)


@njit(cache=True, inline="always")
def octile(dc, dr, lb):  # pragma: no cover - compiled
    """``lb`` x the octile step distance of a cell offset ``(dc, dr)``."""
    dc = abs(dc)
    dr = abs(dr)
    return lb * (max(dc, dr) + 0.41421356237309503 * min(dc, dr))
