"""Planner configuration: the ``[planner]`` table of a scenario file."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from planner.errors import ConfigError

#: Algorithms :func:`planner.plan` knows.
ALGORITHMS = ("aco-gf", "paper", "ant-system", "dijkstra")


@dataclass(frozen=True)
class PlannerConfig:
    """Parameters of the planners (defaults: the paper's Sec. IV values).

    Parameters
    ----------
    algorithm : str
        ``"aco-gf"`` (the guided colony, default), ``"paper"`` (Eq. 6-8 as written),
        ``"ant-system"`` (classical ant system) or ``"dijkstra"`` (exact optimum).
    ants : int
        Colony size ``m``.
    iterations : int
        Iterations ``n_max``.
    alpha, beta, gamma : float
        Exponents of pheromone, heuristic and guidance in Eq. 6.
    rho : float
        Eq. 7 coefficient in (0, 1): ``tau <- rho * tau + (1 - rho) * dtau``.
    q : float
        Deposit intensity ``Q`` of Eq. 8.
    r_critical : float
        Critical value ``R`` (m^4): nodes whose heuristic ``1 / eps`` is below it are excluded.
    max_nodes : int
        ``L_m``: most nodes a track may have, start and goal included; 0 = no limit.
    max_length : float
        Eq. 2 cap on the track length in metres; 0 = none.
    """

    algorithm: str = "aco-gf"
    ants: int = 12
    iterations: int = 145
    alpha: float = 1.0
    beta: float = 0.525
    gamma: float = 0.25
    rho: float = 0.15
    q: float = 50.0
    r_critical: float = 4.0
    max_nodes: int = 30
    max_length: float = 0.0

    def __post_init__(self) -> None:
        if self.algorithm not in ALGORITHMS:
            raise ConfigError(
                "planner.algorithm", f"must be one of {', '.join(ALGORITHMS)}; got {self.algorithm!r}"
            )
        for name, lo in (("ants", 1), ("iterations", 1)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < lo:
                raise ConfigError(f"planner.{name}", f"must be an integer >= {lo}, got {v!r}")
        if isinstance(self.max_nodes, bool) or not isinstance(self.max_nodes, int) or (
            self.max_nodes != 0 and self.max_nodes < 2
        ):
            raise ConfigError(
                "planner.max_nodes", f"must be 0 (no limit) or an integer >= 2, got {self.max_nodes!r}"
            )
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, float) and not math.isfinite(v):
                raise ConfigError(f"planner.{f.name}", f"must be finite, got {v!r}")
        for name in ("alpha", "beta", "gamma", "r_critical", "max_length"):
            if getattr(self, name) < 0:
                raise ConfigError(f"planner.{name}", f"must be >= 0, got {getattr(self, name)!r}")
        if not 0.0 < self.rho < 1.0:
            raise ConfigError("planner.rho", f"must be in (0, 1), got {self.rho!r}")
        if self.q <= 0:
            raise ConfigError("planner.q", f"must be > 0, got {self.q!r}")
