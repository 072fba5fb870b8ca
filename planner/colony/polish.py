"""The last re-routing pass of ``aco-gf``: wide windows over the best path, once the ants stop.

During the run the colony kernel re-routes each iteration's best path in windows of
``colony.run.WINDOW`` path nodes over the nodes walked so far
(:mod:`planner.colony.window_reroute`). Two things are out of its reach, both measured on
braided mazes with threats (loops in the corridors; ``docs/planner.md``, "Held-out structures"):

* a detour longer than a window: leaving the wrong side of a loop took 56-131 path nodes;
* a route whose cells were walked only after the overall best path was refined for the last
  time (each iteration refines its own best path, not the overall one).

So when the iterations end, the overall best path gets one more window re-routing with
windows of ``PlannerConfig.gf_final_window`` nodes (default 256, four times the run's;
chosen on the braided mazes of map seed 1, see ``docs/planner.md``), over every node the run
walked. It takes strictly
cheaper routes only, under the same node and length limits, so it never makes a plan worse;
it uses no exact solver. The literal ``paper`` mode and ``ant-system`` do not re-route at all.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from antpath._numba import njit
from antpath.planner.colony.kernel_args import RerouteScratch
from antpath.planner.colony.local_search import dir_to as _dir_to
from antpath.planner.colony.local_search import edge_sum as _edge_sum
from antpath.planner.colony.window_reroute import heap_entries, new_memo
from antpath.planner.colony.window_reroute import window_search as _window_search


@njit(cache=True)
def _final_pass(
    p, m, g, seen, onpath, stamp, window, cap, max_length, ws, memo
):  # pragma: no cover - compiled
    """Window re-routing of the node path ``p[:m]`` in place; returns ``(m, cost)``."""
    cost, nbr, nx = g[0], g[2], g[3]
    d = np.zeros(p.shape[0], np.int64)
    for t in range(1, m):
        d[t] = _dir_to(p[t - 1], p[t], nx, nbr)
    for t in range(m):
        onpath[p[t]] = stamp
    m = _window_search(p, d, m, g, seen, onpath, stamp, window, cap, max_length, ws, memo, 1)
    return m, _edge_sum(p, d, 0, m - 1, cost)


def final_pass(
    best: NDArray[np.int64],
    m: int,
    g: tuple,
    seen: NDArray[np.uint8],
    onpath: NDArray[np.int32],
    stamp: int,
    cap: int,
    max_length: float,
    ws: RerouteScratch,
    shape: tuple[int, int],
    window: int,
) -> tuple[int, float]:
    """Re-route the best path ``best[:m]`` in windows of ``window`` nodes, in place.

    Parameters
    ----------
    best : numpy.ndarray of int64, shape (cap,)
        The best path's nodes in its first ``m`` entries; the rest is room for a longer route.
    m : int
        Its node count.
    g : tuple
        ``(cost, length, nbr, nx, lb, emask)`` as for
        :func:`planner.colony.window_reroute.window_search`.
    seen : numpy.ndarray of uint8, shape (n,)
        The nodes the run's ants walked (the only nodes a route may use).
    onpath : numpy.ndarray of int32, shape (n,)
        Path-membership stamps, every entry below ``stamp``.
    stamp : int
        A fresh stamp for this pass.
    cap : int
        Largest node count of a path (the node limit, or the graph's node count); ``best``
        holds at least ``cap + 1`` entries.
    max_length : float
        Largest path length, m (0: none).
    ws : RerouteScratch
        The re-routing scratch of the run; its statistics count this pass's searches too.
    shape : tuple of int
        ``(nx, ny)`` of the grid.
    window : int
        Path nodes per window (``PlannerConfig.gf_final_window``, >= 2).

    Returns
    -------
    tuple
        The new node count and the path's cost (sum of its edge costs, in path order).
    """
    nx, ny = shape
    heap = heap_entries(window, nx, ny)  # (its pages are used only as needed)
    if len(ws.heap_keys) < heap:
        ws = ws._replace(heap_keys=np.empty(heap), heap_nodes=np.empty(heap, np.int64))
    memo = new_memo(nx, ny)  # entries of the run's smaller windows do not carry over
    return _final_pass(best, m, g, seen, onpath, stamp, window, cap, max_length, ws, memo)
