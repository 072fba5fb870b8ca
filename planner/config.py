"""Planner configuration: the ``[planner]`` table of a scenario file."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from antpath.planner.errors import ConfigError

#: Algorithms :func:`planner.plan` knows.
ALGORITHMS = ("aco-gf", "paper", "ant-system", "dijkstra")
#: Guidance formulations of ``aco-gf`` (``planner.gf_guidance``).
GUIDANCES = ("field", "progress", "inverse", "none")
#: Largest ``planner.q``: beyond it the pheromone deposits (``q / cost``, summed over the ants
#: and a node's edges) overflow the float32 snapshots and then float64 (numpy warnings).
MAX_Q = 1e15
#: Heuristics of ``aco-gf`` (``planner.gf_heuristic``).
HEURISTICS = ("edge", "node")
#: Dead-end handling of ``aco-gf`` (``planner.gf_dead_end``).
DEAD_ENDS = ("backtrack", "die")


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
        Deposit intensity ``Q`` of Eq. 8, in (0, 1e15].
    r_critical : float
        Critical value ``R`` (m^4): nodes whose heuristic ``1 / eps`` is below it are excluded.
    max_nodes : int
        ``L_m``: most nodes a track may have, start and goal included; 0 = no limit (the
        default: a node limit only makes sense for a given map; the paper uses 30 on
        Table I, which ``paper_table1`` sets).
    max_length : float
        Eq. 2 cap on the track length in metres; 0 = none.
    tau0 : float
        Initial pheromone ``h`` of ``paper`` and ``ant-system`` (the paper gives no value).
    tau_min, tau_max : float
        The interval ``paper`` clips its pheromone to (the paper gives no values; the default
        keeps a 10^4 ratio around ``tau0``).  ``ant-system`` has no bounds; ``aco-gf`` derives
        its own from the best cost.

    The keys below are read by ``aco-gf`` only (see ``docs/planner.md`` for the ablation that
    chose their defaults; none is tuned to one map):

    gf_heuristic : str
        ``"edge"``: ``eta = 1 / c_e``, the Eq. 1 cost of the candidate edge (default);
        ``"node"``: the paper's ``eta = 1 / eps_j`` of the candidate node.
    gf_beta : float
        Exponent of that heuristic.
    gf_guidance : str
        ``"field"``: ``delta = exp(cos theta)`` with ``cos theta = (D_i - D_j) / |ij|``, the
        step's progress per metre along the obstacle-aware distance ``D`` to the goal over the
        free cells (threats and weight ignored; computed once per graph), default;
        ``"progress"``: the same with the straight-line distance ``d_jD`` (points through
        walls); ``"inverse"``: the paper's ``delta = 1 / d_jD``; ``"none"``.
    gf_gamma : float
        Exponent of the guidance factor (with ``"progress"``: ``exp(gf_gamma cos theta)``).
    gf_rho : float
        Kept fraction of pheromone per iteration in (0, 1): ``tau <- rho tau + (1 - rho) dtau``.
    gf_tau_ratio : float
        ``tau_min / tau_max`` in (0, 1]; ``tau_max = q / best cost`` (MAX-MIN ant system).
    gf_dead_end : str
        ``"backtrack"``: an ant with no admissible neighbour steps back, the dead node staying
        tabu (default); ``"die"``: as the paper.
    gf_lookahead : bool
        Refuse a step after which the goal cannot be reached within ``max_nodes`` (grid
        Chebyshev hop bound) or ``max_length`` (straight-line bound).
    gf_local_search : bool
        Improve each iteration-best path before it deposits: shortcuts, one-node re-routes,
        then windowed re-routing (each 64-node window replaced by its cheapest route over
        the cells the ants of this run have walked; never the exact solver, never a
        cost-to-go from the goal). ``false`` runs the bare guided colony.
    gf_explore_fraction : float
        Share in [0, 1] of each iteration's ants (rounded, at least one when > 0) that walk
        with the weaker guidance exponent ``gf_explore_gamma``: they walk other corridors,
        which the window re-routing may then use. 0 = every ant uses ``gf_gamma``.
    gf_explore_gamma : float
        Guidance exponent of those explorer ants (>= 0).
    gf_final_window : int
        Path nodes per window of one last re-routing pass over the best path when the
        iterations end, over every cell the run's ants walked (`planner/colony/polish.py`; with
        ``gf_local_search`` only). It reaches detours longer than the run's 64-node windows
        and cells walked after the best path was last refined; it takes strictly cheaper
        routes only. 0 = no last pass; otherwise an integer >= 2 (default 256).
    gf_stall_steps : int
        Stop once the ants (all of them) have walked about this many steps since the best
        path last got 0.01 % cheaper: a stall of ``ceil(gf_stall_steps / s)`` iterations,
        ``s`` the mean ant steps per iteration so far (checked every quarter of it). It
        scales with the length of the walks: a 512 x 512 maze route of 30,000 nodes stops
        after about 28 idle iterations of 12 ants; a run that walks fewer steps than this in
        all never stops early (Table I walks about 43,000). 0 = always the whole budget;
        otherwise an integer >= 1 (default 10^7; see ``docs/planner.md``).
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
    max_nodes: int = 0
    max_length: float = 0.0
    tau0: float = 1.0
    tau_min: float = 0.01
    tau_max: float = 100.0
    gf_heuristic: str = "edge"
    gf_beta: float = 1.0
    gf_guidance: str = "field"
    gf_gamma: float = 4.0
    gf_rho: float = 0.95
    gf_tau_ratio: float = 0.05
    gf_dead_end: str = "backtrack"
    gf_lookahead: bool = True
    gf_local_search: bool = True
    gf_explore_fraction: float = 0.25
    gf_explore_gamma: float = 1.0
    gf_final_window: int = 256
    gf_stall_steps: int = 10_000_000

    def __post_init__(self) -> None:
        if self.algorithm not in ALGORITHMS:
            raise ConfigError(
                "planner.algorithm",
                f"must be one of {', '.join(ALGORITHMS)}; got {self.algorithm!r}",
            )
        for name, lo in (("ants", 1), ("iterations", 1)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < lo:
                raise ConfigError(f"planner.{name}", f"must be an integer >= {lo}, got {v!r}")
        if (
            isinstance(self.max_nodes, bool)
            or not isinstance(self.max_nodes, int)
            or (self.max_nodes != 0 and self.max_nodes < 2)
        ):
            raise ConfigError(
                "planner.max_nodes",
                f"must be 0 (no limit) or an integer >= 2, got {self.max_nodes!r}",
            )
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, float) and not math.isfinite(v):
                raise ConfigError(f"planner.{f.name}", f"must be finite, got {v!r}")
        for name in (
            "alpha",
            "beta",
            "gamma",
            "r_critical",
            "max_length",
            "gf_beta",
            "gf_gamma",
            "gf_explore_gamma",
        ):
            if getattr(self, name) < 0:
                raise ConfigError(f"planner.{name}", f"must be >= 0, got {getattr(self, name)!r}")
        if not 0.0 < self.rho < 1.0:
            raise ConfigError("planner.rho", f"must be in (0, 1), got {self.rho!r}")
        if not 0.0 < self.q <= MAX_Q:
            raise ConfigError("planner.q", f"must be in (0, {MAX_Q:g}], got {self.q!r}")
        for name, allowed in (
            ("gf_heuristic", HEURISTICS),
            ("gf_guidance", GUIDANCES),
            ("gf_dead_end", DEAD_ENDS),
        ):
            if getattr(self, name) not in allowed:
                raise ConfigError(
                    f"planner.{name}",
                    f"must be one of {', '.join(allowed)}; got {getattr(self, name)!r}",
                )
        for name in ("gf_lookahead", "gf_local_search"):
            if not isinstance(getattr(self, name), bool):
                raise ConfigError(
                    f"planner.{name}", f"must be true or false, got {getattr(self, name)!r}"
                )
        w = self.gf_final_window
        if isinstance(w, bool) or not isinstance(w, int) or (w != 0 and w < 2):
            raise ConfigError(
                "planner.gf_final_window",
                f"must be 0 (no last pass) or an integer >= 2, got {w!r}",
            )
        v = self.gf_stall_steps
        if isinstance(v, bool) or not isinstance(v, int) or v < 0:
            raise ConfigError(
                "planner.gf_stall_steps", f"must be an integer >= 0 (0: off), got {v!r}"
            )
        if not 0.0 <= self.gf_explore_fraction <= 1.0:
            raise ConfigError(
                "planner.gf_explore_fraction",
                f"must be in [0, 1], got {self.gf_explore_fraction!r}",
            )
        if not 0.0 < self.gf_rho < 1.0:
            raise ConfigError("planner.gf_rho", f"must be in (0, 1), got {self.gf_rho!r}")
        if not 0.0 < self.gf_tau_ratio <= 1.0:
            raise ConfigError(
                "planner.gf_tau_ratio", f"must be in (0, 1], got {self.gf_tau_ratio!r}"
            )
        if not 0.0 < self.tau_min <= self.tau0 <= self.tau_max:
            raise ConfigError(  # the keys dotted: an override of any of them is named
                "planner.tau_min" if not self.tau_min > 0.0 else "planner.tau0",
                f"need 0 < planner.tau_min <= planner.tau0 <= planner.tau_max, got "
                f"tau_min={self.tau_min!r}, tau0={self.tau0!r}, tau_max={self.tau_max!r}",
            )
