"""Warm starts and the stall stop of a colony run (:func:`planner.colony.run.run_colony`).

A re-plan continues from the pheromone of the last run on the same lattice (mapped by
:func:`planner.replan.map_pheromone`) and may stop early once it has converged.
"""

from __future__ import annotations

from functools import partial

import numpy as np
from numpy.typing import NDArray

from antpath.planner.colony import kernel as ck
from antpath.planner.colony.kernel_args import F_BASE, F_SCALE, F_TMAX, F_TMIN, I_INIT, WARM
from antpath.planner.graph.build import Graph
from antpath.planner.result import Pheromone

#: Relative improvement over ``stall`` iterations below which a colony with ``stall > 0``
#: stops (rounding-level improvements of a converged colony do not keep it running).
STALL_RTOL = 1e-4


def initial_state(
    n: int, tau0: float, tau_min: float, tau_max: float, mmas: bool, warm: Pheromone | None
) -> tuple[NDArray[np.float64], NDArray[np.uint8], NDArray[np.float64], NDArray[np.int64]]:
    """The colony kernel's pheromone and state vectors at the start of a run.

    Parameters
    ----------
    n : int
        Graph nodes.
    tau0, tau_min, tau_max : float
        The colony's initial pheromone and bounds.
    mmas : bool
        MAX-MIN bounds from the best cost (``aco-gf``).
    warm : Pheromone or None
        Pheromone to start from instead of ``tau0`` (with its bounds; with MAX-MIN bounds it
        is rescaled to the new ``tau_max`` at the first improvement, ``colony.kernel_args.WARM``).

    Returns
    -------
    tau : numpy.ndarray, shape (n, 8)
        The stored pheromone; rows of nodes with ``dep`` 0 are not set (a cold start sets
        none).
    dep : numpy.ndarray of uint8, shape (n,)
        0 where a node's edges all hold the common stored value ``fstate[F_BASE]`` (every
        node of a cold start), 1 where they may not (every node of a warm start).
    fstate, istate : numpy.ndarray
        The kernel's float and integer state vectors.
    """
    tau = np.empty((n, 8))  # a node's row is written at its first deposit (see ``dep``)
    fstate = np.array([1.0, tau_min, tau_max, np.inf, -1.0, tau0])
    dep = np.zeros(n, np.uint8)
    istate = np.zeros(11, dtype=np.int64)
    if warm is not None:
        if warm.tau.shape != (n, 8):
            raise ValueError(f"warm pheromone has shape {warm.tau.shape}, the graph ({n}, 8)")
        tau = np.array(warm.tau, dtype=np.float64)
        dep[:] = 1
        if mmas:
            fstate[F_TMIN], fstate[F_TMAX] = warm.tau_min, warm.tau_max
            istate[I_INIT] = WARM if np.isfinite(warm.tau_max) else 0
    return tau, dep, fstate, istate


def stalled(best_cost: NDArray[np.float64], done: int, stall: int) -> bool:
    """True when ``stall > 0`` and the best cost after ``done`` iterations is less than
    :data:`STALL_RTOL` below the one ``stall`` iterations earlier; never before the first
    arrival (the best cost still ``inf``)."""
    if stall <= 0 or done <= stall or not np.isfinite(best_cost[done - 1]):
        return False
    return bool(best_cost[done - 1] >= best_cost[done - 1 - stall] * (1.0 - STALL_RTOL))


def steps_stall(stall_steps: int, steps: int, done: int) -> int:
    """The stall, in iterations, of a budget of ``stall_steps`` ant steps without improvement.

    ``ceil(stall_steps / (steps / done))``: the iterations in which the colony walks
    ``stall_steps`` steps (all ants) at its mean rate so far, so it scales with the length of
    the walks (a long maze route stops after a few iterations without improvement, a short
    query never). 0 when ``stall_steps`` is 0 (off) or nothing was walked yet.
    """
    if stall_steps <= 0 or done <= 0 or steps <= 0:
        return 0
    return max(1, -(-stall_steps * done // steps))


def final_pheromone(
    graph: Graph, tau: NDArray[np.float64], dep: NDArray[np.uint8], fstate: NDArray[np.float64]
) -> Pheromone:
    """The true (scaled back and clipped) pheromone of a run's state, 0 off the graph."""
    lo, hi = float(fstate[F_TMIN]), float(fstate[F_TMAX])
    base, scale = float(fstate[F_BASE]), float(fstate[F_SCALE])
    # built at the first read of ``tau`` (the run's state is no longer written); a partial of
    # a module function, so that a result still pickles
    return Pheromone(partial(_true_table, tau, dep, graph.nbr, base, scale, lo, hi), lo, hi)


def _true_table(
    tau: NDArray[np.float64], dep: NDArray[np.uint8], nbr: NDArray[np.int64], base: float,
    scale: float, lo: float, hi: float,
) -> NDArray[np.float64]:  # fmt: skip
    return ck.true_pheromone(tau, dep, nbr, base, scale, lo, hi)
