"""Where a smoothed path may go: the graph's usability rules, applied to any point or segment.

A grid path is usable node by node and edge by edge (:mod:`planner.graph`). A shortcut or a
rounded corner leaves the lattice, so the same rules are checked on the continuous path:

* no blocked cell, and the robot's footprint (a disc of ``footprint_radius``) clear of every
  blocked cell square and of the walls (half a cell beyond the outer nodes);
* at least ``safety_radius`` from every threat (exact for segments);
* the heuristic ``eta = 1 / eps`` (Eq. 5) not below the critical value ``R`` of the graph.

The footprint clearance asked for is ``min(footprint_radius, clearance of the grid plan)``:
a plan that itself passes closer to a wall (a grid finer than the robot) is not made
unusable, and no smoothed path passes closer than it does. Points are checked at a spacing
``h``; the clearance test adds ``h / 2`` (distance is 1-Lipschitz, so no obstacle hides
between samples), the ``eta`` test is on the samples.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from antpath.planner.cost import node_threat, point_segment_distance
from antpath.planner.graph import Graph
from numpy.typing import NDArray


class FreeSpace:
    """The usability rules of a graph, for points and straight segments off the lattice.

    Parameters
    ----------
    graph : Graph
        The planning graph (problem, occupancy, threats, ``r_critical``).
    footprint_radius : float
        Radius of the disc that must stay clear of blocked cells and walls, m.
    plan : numpy.ndarray, shape (N, 2), optional
        The grid plan; its own wall clearance caps the one asked of a smoothed path.
    """

    def __init__(self, graph: Graph, footprint_radius: float, plan: NDArray[np.float64] | None):
        p = graph.problem
        self.grid, self.x0, self.y0 = p.grid, p.xmin, p.ymin
        self.threats = np.asarray(p.threats, dtype=np.float64).reshape(-1, 2)
        self.safety = p.safety_radius
        self.eps_max = 1.0 / graph.r_critical if graph.r_critical > 0.0 else math.inf
        self.h = min(0.25 * p.grid, 0.05)
        self.reach = max(footprint_radius, 0.0) + self.h
        self.pad = math.ceil(self.reach / p.grid) + 1
        self.blocked = np.pad(np.asarray(p.blocked, dtype=bool), self.pad, constant_values=True)
        need = max(footprint_radius, 0.0)
        if plan is not None and len(plan) >= 2:
            need = min(need, float(np.min(self.wall_clearance(self.sample(plan)))))
        self.need = need + 0.5 * self.h

    def sample(self, polyline: NDArray[np.float64]) -> NDArray[np.float64]:
        """Points along a polyline at most ``h`` apart, vertices included, shape (K, 2)."""
        v = np.asarray(polyline, dtype=np.float64).reshape(-1, 2)
        out = [v[:1]]
        for a, b in itertools.pairwise(v):
            n = max(1, math.ceil(math.hypot(*(b - a)) / self.h))
            t = np.arange(1, n + 1)[:, None] / n
            out.append(a + t * (b - a))
        return np.concatenate(out)

    def wall_clearance(self, pts: NDArray[np.float64]) -> NDArray[np.float64]:
        """Distance from each point to the nearest blocked cell square or wall, m.

        Exact up to ``reach`` (footprint + ``h``); beyond it the value is at least ``reach``.
        """
        g = self.grid
        c = np.rint((pts[:, 0] - self.x0) / g).astype(np.int64)
        r = np.rint((pts[:, 1] - self.y0) / g).astype(np.int64)
        best = np.full(len(pts), self.reach + g)
        k = self.pad
        ny, nx = self.blocked.shape
        for dr in range(-k + 1, k):
            for dc in range(-k + 1, k):
                cc = np.clip(c + dc + k, 0, nx - 1)
                rr = np.clip(r + dr + k, 0, ny - 1)
                hit = self.blocked[rr, cc]
                if not hit.any():
                    continue
                cx = self.x0 + (c + dc) * g
                cy = self.y0 + (r + dr) * g
                dx = np.maximum(np.abs(pts[:, 0] - cx) - 0.5 * g, 0.0)
                dy = np.maximum(np.abs(pts[:, 1] - cy) - 0.5 * g, 0.0)
                best = np.where(hit, np.minimum(best, np.hypot(dx, dy)), best)
        return best

    def points_ok(self, pts: NDArray[np.float64], threat_margin: float | None = None) -> bool:
        """True when every point keeps the wall clearance, the safety radius and ``eta >= R``.

        ``threat_margin`` is added to the safety radius (default ``h / 2``, for curve samples
        ``h`` apart; 0 when the caller has checked the segment exactly).
        """
        margin = 0.5 * self.h if threat_margin is None else threat_margin
        if np.any(self.wall_clearance(pts) < self.need):
            return False
        if len(self.threats):
            for tx, ty in self.threats:
                if np.any(np.hypot(pts[:, 0] - tx, pts[:, 1] - ty) < self.safety + margin):
                    return False
            if math.isfinite(self.eps_max) and np.any(
                node_threat(pts, self.threats) > self.eps_max
            ):
                return False
        return True

    def segment_ok(self, a: NDArray[np.float64], b: NDArray[np.float64]) -> bool:
        """True when the straight segment ``a -> b`` is usable."""
        if len(self.threats):
            d = point_segment_distance(self.threats, a[None, :], b[None, :])
            if np.any(d < self.safety):
                return False
        return self.points_ok(self.sample(np.stack((a, b))), threat_margin=0.0)
