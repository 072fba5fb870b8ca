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
from antpath.scenarios.loader import Scenario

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
    """

    grid: float
    nx: int
    ny: int
    bounds: tuple[float, float, float, float]
    requested: tuple[float, float, float, float]
    uncovered: tuple[float, float]
    start: Snap
    goal: Snap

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
        """One line per silent-looking change: a snapped point, an uncovered strip."""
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
        return out


def _snap(problem: Problem, point: tuple[float, float]) -> Snap:
    xy = problem.node_xy(problem.node_of(point))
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
    )
