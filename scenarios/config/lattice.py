"""What the grid did to the scenario's coordinates: snapped start and goal, the grid's extent.

Nodes sit every ``G`` metres, so a start or goal between nodes is moved to the nearest node,
and bounds (or a map) whose span is not a multiple of ``G`` are covered only up to the last
whole step. Both are reported, never silent: :func:`grid_report` returns the figures for the
plan summary and the JSON, and a warning line for each change.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from antpath.planner import Problem
from antpath.scenarios.config.scenario import Scenario

#: Moves and uncovered strips below this (metres) count as none (float round-off).
TOLERANCE = 1e-9


def _xy(p: tuple[float, float]) -> str:
    return f"({p[0]:.6g}, {p[1]:.6g})"


@dataclass(frozen=True)
class Snap:
    """Where a requested point went.

    Attributes
    ----------
    requested, node : tuple of float
        Requested position and the node it was snapped to, metres.
    moved_m : float
        Distance between them, metres.
    """

    requested: tuple[float, float]
    node: tuple[float, float]
    moved_m: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready figures."""
        return {"requested": list(self.requested), "node": list(self.node), "moved_m": self.moved_m}


@dataclass(frozen=True)
class GridReport:
    """The lattice of a scenario and what it changed.

    Attributes
    ----------
    grid : float
        Node spacing ``G``, metres.
    nx, ny : int
        Nodes per row and column.
    bounds : tuple of float
        ``(xmin, ymin, xmax, ymax)`` of the nodes, metres.
    requested : tuple of float
        ``map.bounds``, or the map's outer edges for an occupancy map, metres.
    uncovered : tuple of float
        Width of the strip beyond the last node (bounds) or the last node square (a map) at
        the right and at the top, metres; 0 when ``G`` divides the span.
    start, goal : Snap
    far_threats : tuple of (int, (float, float), float)
        ``(index into map.threats, position, distance outside the node bounds)`` of each
        threat farther outside than the bounds' diagonal, metres (see :func:`far_threats`).
    """

    grid: float
    nx: int
    ny: int
    bounds: tuple[float, float, float, float]
    requested: tuple[float, float, float, float]
    uncovered: tuple[float, float]
    start: Snap
    goal: Snap
    far_threats: tuple[tuple[int, tuple[float, float], float], ...] = ()

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready figures (``grid`` block of the run JSON)."""
        return {
            "grid_m": self.grid,
            "nodes": [self.nx, self.ny],
            "node_bounds_m": list(self.bounds),
            "requested_bounds_m": list(self.requested),
            "uncovered_m": list(self.uncovered),
            "start": self.start.to_dict(),
            "goal": self.goal.to_dict(),
        }

    def summary(self) -> list[str]:
        """Lines for the plan summary: the lattice, and where start and goal went."""
        b = self.bounds
        lines = [
            f"grid {self.grid:g} m: {self.nx} x {self.ny} nodes, x {b[0]:.6g} to {b[2]:.6g} m, "
            f"y {b[1]:.6g} to {b[3]:.6g} m"
        ]
        for name, s in (("start", self.start), ("goal", self.goal)):
            moved = f", moved {s.moved_m:.3g} m" if s.moved_m > TOLERANCE else ""
            lines.append(f"{name} {_xy(s.requested)} -> node {_xy(s.node)}{moved}")
        return lines

    def warnings(self) -> list[str]:
        """One line per silent-looking change: a snapped point, an uncovered strip, a threat
        far outside the map."""
        out = []
        for name, s in (("start", self.start), ("goal", self.goal)):
            if s.moved_m > TOLERANCE:
                out.append(
                    f"map.{name} {_xy(s.requested)} is not on a node at G = {self.grid:g} m; "
                    f"snapped to {_xy(s.node)}, {s.moved_m:.3g} m away"
                )
        ux, uy = self.uncovered
        if ux > TOLERANCE or uy > TOLERANCE:
            r, b = self.requested, self.bounds
            out.append(
                f"map.grid {self.grid:g} m does not divide the map "
                f"({r[2] - r[0]:.6g} m x {r[3] - r[1]:.6g} m): the nodes end at x = {b[2]:.6g}, "
                f"y = {b[3]:.6g} m, leaving {ux:.3g} m at the right and {uy:.3g} m at the top "
                "unplanned; pick a grid that divides the span to plan all of it"
            )
        b = self.bounds
        for i, xy, d in self.far_threats[:MAX_LISTED]:
            out.append(
                f"map.threats[{i}] {_xy(xy)} lies {d:.3g} m outside the map [{b[0]:.6g}, "
                f"{b[2]:.6g}] x [{b[1]:.6g}, {b[3]:.6g}] m, more than its diagonal: its "
                "exposure (1/d^4) is almost alike on every path; check its coordinates"
            )
        if len(self.far_threats) > MAX_LISTED:  # one line, not one per threat (20,000 of them)
            rest = self.far_threats[MAX_LISTED:]
            out.append(
                f"and {len(rest):,} more threats as far out (map.threats[{rest[0][0]}] to "
                f"map.threats[{rest[-1][0]}], up to {max(d for _, _, d in rest):.3g} m)"
            )
        return out


#: Far threats warned of one by one; the others are counted on one line.
MAX_LISTED = 3


def far_threats(
    threats: tuple[tuple[float, float], ...], bounds: tuple[float, float, float, float]
) -> tuple[tuple[int, tuple[float, float], float], ...]:
    """Threats farther outside ``bounds`` than the bounds' diagonal (likely a typo).

    A threat outside the map still prices every path (exposure falls as ``1 / d^4``, from
    outside too), so one near the map is legitimate. One farther out than the map's diagonal
    is farther from every node than any two nodes are apart: it weighs almost alike (and
    little) on every path, which is more likely a typo than an intent, and is reported.

    Parameters
    ----------
    threats : tuple of (float, float)
        ``map.threats``, metres.
    bounds : tuple of float
        ``(xmin, ymin, xmax, ymax)`` of the nodes, metres.

    Returns
    -------
    tuple of (int, (float, float), float)
        Index, position and distance outside ``bounds`` (metres) of each such threat.
    """
    x0, y0, x1, y1 = bounds
    diagonal = math.hypot(x1 - x0, y1 - y0)
    out = []
    for i, (x, y) in enumerate(threats):
        d = math.hypot(max(x0 - x, 0.0, x - x1), max(y0 - y, 0.0, y - y1))
        if d > diagonal:
            out.append((i, (float(x), float(y)), d))
    return tuple(out)


def _snap(problem: Problem, point: tuple[float, float]) -> Snap:
    xy = problem.node_xy(problem.end_node(point))
    node = (float(xy[0]), float(xy[1]))
    return Snap(tuple(map(float, point)), node, math.dist(point, node))  # type: ignore[arg-type]


def grid_report(scenario: Scenario, problem: Problem | None = None) -> GridReport:
    """The :class:`GridReport` of a scenario (its problem is built when not given)."""
    p = problem if problem is not None else scenario.problem()
    b = p.bounds
    if scenario.map_extent is not None:  # a map: node squares reach G/2 beyond the nodes
        ext = scenario.map_extent
        reach = (b[2] + 0.5 * p.grid, b[3] + 0.5 * p.grid)
    else:
        ext = scenario.map.bounds or b
        reach = (b[2], b[3])
    tol = TOLERANCE * max(1.0, abs(ext[2]), abs(ext[3]))
    ux, uy = (u if u > tol else 0.0 for u in (ext[2] - reach[0], ext[3] - reach[1]))
    return GridReport(
        grid=p.grid,
        nx=p.nx,
        ny=p.ny,
        bounds=b,
        requested=tuple(float(v) for v in ext),  # type: ignore[arg-type]
        uncovered=(ux, uy),
        start=_snap(p, p.start),
        goal=_snap(p, p.goal),
        far_threats=far_threats(scenario.map.threats, b),
    )
