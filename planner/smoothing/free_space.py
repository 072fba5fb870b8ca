"""Where a smoothed path may go: the graph's usability rules, applied to any point or segment.

A grid path is usable node by node and edge by edge (:mod:`planner.graph.build`). A shortcut or a
rounded corner leaves the lattice, so the same rules are checked on the continuous path, on
the map's clearance field (:mod:`planner.body.clearance`, one look-up per point):

* the robot's body clear of every blocked cell, wall and box by its margin. With the body in
  the problem (``problem.footprint``) that is the rectangle at each sample's heading
  (:meth:`planner.body.footprint.Footprint.body_clear`); for a point-robot problem, a disc of
  ``footprint_radius``, capped at the grid plan's own clearance (a plan on a grid finer than
  the robot is not made unusable, and no smoothed path passes closer than it does);
* at least ``safety_radius`` from every threat (exact for segments);
* the heuristic ``eta = 1 / eps`` (Eq. 5) not below the critical value ``R`` of the graph.

Points are checked at a spacing ``h``; the wall test adds ``h / 2`` (distance is 1-Lipschitz,
so no obstacle hides between samples), the ``eta`` test is on the samples. A straight segment
with the body is checked without samples (:meth:`FreeSpace.segment_ok`). Sharp corners need
no check here: a simplified grid plan turns only at wide nodes, where the body can turn in
place (:mod:`planner.body.footprint`).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from numpy.typing import NDArray

from antpath.planner.body.footprint import edges_clear
from antpath.planner.cost import node_threat, point_segment_distance
from antpath.planner.graph.build import Graph

#: Largest spacing of the points checked along a path, m (finer on a fine grid or raster).
MAX_CHECK_SPACING = 0.05


class FreeSpace:
    """The usability rules of a graph, for points and straight segments off the lattice.

    Parameters
    ----------
    graph : Graph
        The planning graph (problem, its clearance field and footprint, threats,
        ``r_critical``).
    footprint_radius : float
        For a point-robot problem: radius of the disc that must stay clear of blocked cells
        and walls, m. Unused when the problem has the robot's body.
    plan : numpy.ndarray, shape (N, 2), optional
        The grid plan; for a point-robot problem its own wall clearance caps the one asked.
    """

    def __init__(
        self, graph: Graph, footprint_radius: float = 0.0, plan: NDArray[np.float64] | None = None
    ):
        p = graph.problem
        self.field = p.field()
        self.body = p.footprint
        self.threats = np.asarray(p.threats, dtype=np.float64).reshape(-1, 2)
        self.safety = p.safety_radius
        self.eps_max = 1.0 / graph.r_critical if graph.r_critical > 0.0 else math.inf
        step = self.field.lattice_step if self.field.lattice is not None else math.inf
        self.h = min(0.25 * p.grid, MAX_CHECK_SPACING, step)
        self.reach = max(footprint_radius, 0.0) + self.h
        need = max(footprint_radius, 0.0)
        if self.body is None and plan is not None and len(plan) >= 2:
            need = min(need, float(np.min(self.wall_clearance(self.sample(plan)))))
        self.need = need + 0.5 * self.h

    def sample(self, polyline: NDArray[np.float64]) -> NDArray[np.float64]:
        """Points along a polyline at most ``h`` apart, vertices included, shape (K, 2)."""
        return self.sample_poses(polyline)[0]

    def sample_poses(
        self, polyline: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Points along a polyline at most ``h`` apart and the heading there (rad): each
        segment's own, the first vertex's that of the first segment."""
        v = np.asarray(polyline, dtype=np.float64).reshape(-1, 2)
        out, hs = [v[:1]], []
        for a, b in itertools.pairwise(v):
            n = max(1, math.ceil(math.hypot(*(b - a)) / self.h))
            t = np.arange(1, n + 1)[:, None] / n
            out.append(a + t * (b - a))
            hs.append(np.full(n, math.atan2(b[1] - a[1], b[0] - a[0])))
        head = np.concatenate(hs) if hs else np.zeros(0)
        return np.concatenate(out), np.concatenate((head[:1], head)) if len(head) else head

    def wall_clearance(self, pts: NDArray[np.float64]) -> NDArray[np.float64]:
        """Distance from each point to the nearest blocked cell square or wall, m.

        Exact up to ``reach`` (footprint + ``h``); beyond it the value is at least ``reach``.
        """
        return self.field.distance(np.asarray(pts, dtype=np.float64).reshape(-1, 2), self.reach)

    def _walls_ok(self, pts: NDArray[np.float64], heading: NDArray[np.float64] | None) -> bool:
        if self.body is None:
            return bool(np.all(self.field.clear(pts, self.need)))
        if heading is None:  # a turn in place: the whole disc
            return bool(np.all(self.field.clear(pts, self.body.turning)))
        return bool(np.all(self.body.body_clear(self.field, pts, heading, 0.5 * self.h)))

    def points_ok(
        self,
        pts: NDArray[np.float64],
        threat_margin: float | None = None,
        heading: NDArray[np.float64] | None = None,
    ) -> bool:
        """True when every point keeps the wall clearance, the safety radius and ``eta >= R``.

        ``threat_margin`` is added to the safety radius (default ``h / 2``, for curve samples
        ``h`` apart; 0 when the caller has checked the segment exactly). ``heading`` (rad, one
        per point) places the robot's body where the problem has one; without it the body
        must be able to turn in place at every point.
        """
        margin = 0.5 * self.h if threat_margin is None else threat_margin
        if not self._walls_ok(pts, heading):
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
        """True when the straight segment ``a -> b`` is usable (the body along its heading).

        With the robot's body: the centre line at least ``inscribed`` clear (exactly,
        :func:`planner.body.footprint.edges_clear`) and the body clear at both ends. The body
        sweeps a rectangle along the segment, inside the band ``width / 2`` round the centre
        line and the body at the two ends, so this is exact and needs no samples.
        """
        if len(self.threats):
            d = point_segment_distance(self.threats, a[None, :], b[None, :])
            if np.any(d < self.safety):
                return False
        if self.body is None:
            pts = self.sample(np.stack((a, b)))
            return self.points_ok(pts, threat_margin=0.0)
        ends = np.stack((a, b))
        heading = math.atan2(b[1] - a[1], b[0] - a[0])
        if not np.all(self.body.body_clear(self.field, ends, np.full(2, heading))):
            return False
        if not edges_clear(self.field, self.body.inscribed, a[None, :], b[None, :])[0]:
            return False
        if len(self.threats) and math.isfinite(self.eps_max):
            pts = self.sample(ends)
            return not np.any(node_threat(pts, self.threats) > self.eps_max)
        return True
