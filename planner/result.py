"""What a planner returns: the path, its price against the exact optimum, and the history."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

#: ``PlanResult.status`` values.
SOLVED = "solved"
NO_PATH = "no_path"


@dataclass(frozen=True, eq=False)
class History:
    """Per-iteration record of a colony (empty arrays for ``dijkstra``).

    Attributes
    ----------
    best_cost : numpy.ndarray, shape (iterations,)
        Best-so-far path cost after each iteration (``inf`` before the first arrival).
    iteration_best_cost : numpy.ndarray, shape (iterations,)
        Cost of the best ant of each iteration (``inf`` when no ant arrived).
    arrival_rate : numpy.ndarray, shape (iterations,)
        Fraction of the ants of each iteration that reached the goal.
    """

    best_cost: NDArray[np.float64]
    iteration_best_cost: NDArray[np.float64]
    arrival_rate: NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class PheromoneSnapshots:
    """Pheromone per node at chosen iterations (for recordings).

    Attributes
    ----------
    iterations : numpy.ndarray of int, shape (K,)
        Iteration numbers (1-based: after that many iterations).
    values : numpy.ndarray of float32, shape (K, ny, nx)
        Per-node pheromone: the sum of the pheromone on the node's outgoing edges.
    """

    iterations: NDArray[np.int64]
    values: NDArray[np.float32]


@dataclass(frozen=True, eq=False)
class Pheromone:
    """The pheromone of every directed edge at the end of a colony run (for a warm start).

    Parameters
    ----------
    source : numpy.ndarray, shape (n, 8), or a function of no arguments returning one
        The table of ``tau``, or what builds it: a colony run hands over its kernel state and
        the table (16 MB on a 512 x 512 map) is built at the first read of ``tau``, so a
        plan whose pheromone nobody reads does not pay for it.
    tau_min, tau_max : float
        The bounds in force at the end of the run (``0`` and ``inf`` without bounds).

    Attributes
    ----------
    tau : numpy.ndarray, shape (n, 8)
        True pheromone per edge ``(node, direction)``, clipped to the bounds; 0 where the graph
        has no edge.
    """

    source: NDArray[np.float64] | Callable[[], NDArray[np.float64]] = field(repr=False)
    tau_min: float
    tau_max: float

    @cached_property
    def tau(self) -> NDArray[np.float64]:
        """The table (built once, at the first read, when ``source`` is a function)."""
        src = self.source
        return src() if callable(src) else src


@dataclass(frozen=True, eq=False)
class PlanResult:
    """Outcome of one planning run.

    Attributes
    ----------
    algorithm : str
        Name of the planner that ran.
    status : str
        :data:`SOLVED` or :data:`NO_PATH`.
    nodes : numpy.ndarray of int, shape (N,)
        Node numbers of the path (empty without a path).
    waypoints : numpy.ndarray, shape (N, 2)
        Path vertices in metres.
    cost, length, threat_cost : float
        Eq. 1 cost, length (m) and threat integral (m^-3) of the path; ``inf`` without one.
    optimal_cost : float
        Cost of the exact optimum on the same graph (:mod:`planner.exact.dijkstra`).
    gap : float
        ``cost / optimal_cost - 1``, >= 0: a rounding residue in ``[-1e-9, 0)`` (the relative
        pricing tolerance) is reported as 0.0.
    arrival_rate : float
        Fraction of all ants, over all iterations, that reached the goal (1 for dijkstra).
    best_iteration : int
        1-based iteration where the returned path was first found (0 for dijkstra).
    history : History
        Per-iteration costs and arrival rates.
    time_s : float
        Wall time of the planner itself in seconds (graph building and optimum excluded).
    message : str
        Why there is no path, or an empty string.
    pheromone : PheromoneSnapshots or None
        Snapshots when requested.
    final_pheromone : Pheromone or None
        The colony's pheromone at the end of the run (colonies only; a warm start's input).
    extra : dict
        Algorithm-specific figures. Colonies: ``ant_steps`` (steps taken by all ants),
        ``walked_fraction`` (share of usable nodes any ant stepped on), ``exact_status``,
        ``exact_nodes`` and ``best_paths`` (``(iteration, waypoints)`` at each improvement).
    """

    algorithm: str
    status: str
    nodes: NDArray[np.int64]
    waypoints: NDArray[np.float64]
    cost: float
    length: float
    threat_cost: float
    optimal_cost: float
    gap: float
    arrival_rate: float
    best_iteration: int
    history: History
    time_s: float
    message: str = ""
    pheromone: PheromoneSnapshots | None = None
    final_pheromone: Pheromone | None = field(default=None, repr=False)
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def solved(self) -> bool:
        """True when a path was found."""
        return self.status == SOLVED

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (no pheromone snapshots)."""

        def num(x: float) -> float | None:
            return float(x) if np.isfinite(x) else None

        return {
            "algorithm": self.algorithm,
            "status": self.status,
            "message": self.message,
            "waypoints": self.waypoints.tolist(),
            "nodes": [int(v) for v in self.nodes],
            "cost": num(self.cost),
            "length": num(self.length),
            "threat_cost": num(self.threat_cost),
            "optimal_cost": num(self.optimal_cost),
            "gap": num(self.gap),
            "arrival_rate": float(self.arrival_rate),
            "best_iteration": int(self.best_iteration),
            "history": {
                "best_cost": [num(v) for v in self.history.best_cost],
                "iteration_best_cost": [num(v) for v in self.history.iteration_best_cost],
                "arrival_rate": [float(v) for v in self.history.arrival_rate],
            },
            "time_s": float(self.time_s),
            "extra": {k: _plain(v) for k, v in self.extra.items()},
        }


def _plain(v: Any) -> Any:
    """``v`` with arrays and tuples turned into (nested) lists, for JSON."""
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    if isinstance(v, np.generic):
        return v.item()
    return v
