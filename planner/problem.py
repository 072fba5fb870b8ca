"""The planning problem: the grid of Sec. II-A / III-A, the threats, start, goal and weight."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from antpath.planner.errors import ConfigError

if TYPE_CHECKING:
    from antpath.planner.body.clearance import ClearanceField
    from antpath.planner.body.footprint import Footprint

#: Bytes of planner state per grid node (graph tables, pheromone, colony buffers), used to
#: refuse grids that will not fit in memory before any work is done. Measured, not derived:
#: the peak RSS of ``antpath plan`` with ``aco-gf`` over the bare interpreter (106 MB) was
#: 421-518 bytes per node on 1.7 M and 4 M-node floors, with and without 20 threats, the
#: clearance field included (``benchmarks/bench_scaling.py`` prints it against this
#: estimate); the clearance field, path buffers and iterations are counted apart on top.
BYTES_PER_NODE = 512
#: Largest estimated planner memory accepted, in bytes.
MAX_MEMORY_BYTES = 4 * 1024**3


class OutsideNodes(ConfigError):
    """A start or goal outside the nodes' extent (more than ``G / 2`` beyond it).

    Parameters
    ----------
    field : str
        ``map.start`` or ``map.goal``.
    point : tuple of float
        The position, metres.
    nodes : tuple of float
        ``(xmin, xmax, ymin, ymax)`` of the nodes, metres.
    """

    def __init__(
        self, field: str, point: tuple[float, float], nodes: tuple[float, float, float, float]
    ) -> None:
        x0, x1, y0, y1 = nodes
        super().__init__(
            field,
            f"({point[0]:g}, {point[1]:g}) lies outside the map [{x0:g}, {x1:g}] x "
            f"[{y0:g}, {y1:g}] m",
        )
        self.point, self.nodes = point, nodes


def max_nodes() -> int:
    """Most grid nodes whose planner state fits :data:`MAX_MEMORY_BYTES`."""
    return MAX_MEMORY_BYTES // BYTES_PER_NODE


def _finite(name: str, value: float) -> float:
    v = float(value)
    if not math.isfinite(v):
        raise ConfigError(name, f"must be a finite number, got {value!r}")
    return v


def check_weight(value: float) -> float:
    """``cost.weight`` (``k`` of Eq. 1), checked: finite and in [0, 1]; the scenario's
    ``[cost]`` table and :class:`Problem` both use this one rule.

    Raises
    ------
    ConfigError
        For ``cost.weight``, naming the allowed range.
    """
    weight = _finite("cost.weight", value)
    if not 0.0 <= weight <= 1.0:
        raise ConfigError("cost.weight", f"must be in [0, 1], got {value!r}")
    return weight


def _grid(value: float) -> float:
    """The node spacing, checked: finite and > 0 metres."""
    g = _finite("map.grid", value)
    if g <= 0.0:
        raise ConfigError("map.grid", f"must be > 0 metres, got {value!r}")
    return g


def _check_memory(nx: int, ny: int, advice: str = "use a larger grid spacing") -> None:
    """Refuse a lattice whose planner state would not fit (estimate in the message)."""
    need = BYTES_PER_NODE * nx * ny
    if need > MAX_MEMORY_BYTES:
        raise ConfigError(
            "map.grid",
            f"{nx} x {ny} = {nx * ny:,} nodes would need about {need / 1024**3:.1f} GiB "
            f"(limit {MAX_MEMORY_BYTES / 1024**3:.0f} GiB); {advice}",
        )


@dataclass(frozen=True, eq=False)
class Problem:
    """A grid path-planning problem over a field of point threats.

    Nodes sit at ``x = xmin + c * grid``, ``y = ymin + r * grid`` for ``c < nx``, ``r < ny``;
    node number ``c + r * nx`` (Eq. 3 of the paper, counted from 0).

    Parameters
    ----------
    xmin, ymin : float
        Coordinates of node (0, 0) in metres.
    grid : float
        Node spacing ``G`` in metres.
    blocked : numpy.ndarray of bool, shape (ny, nx)
        Occupancy; ``blocked[r, c]`` for the node in row ``r`` (from the bottom), column ``c``.
    threats : numpy.ndarray, shape (B, 2)
        Threat points in metres.
    start, goal : tuple of float
        Positions in metres; each is snapped to its nearest node.
    weight : float
        ``k`` of Eq. 1 in [0, 1]: ``k * threat + (1 - k) * length``.
    safety_radius : float
        No node and no edge closer than this to a threat centre, in metres.
    footprint : Footprint, optional
        The robot's body (:mod:`planner.body.footprint`): nodes and edges where it does not fit are
        not usable. None (default): a point robot, only ``blocked`` counts.
    clearance : ClearanceField, optional
        The map's clearance field the body is checked on (:mod:`planner.body.clearance`); default
        with a footprint: the blocked node squares and the walls half a cell beyond the outer
        nodes.
    """

    xmin: float
    ymin: float
    grid: float
    blocked: NDArray[np.bool_]
    threats: NDArray[np.float64]
    start: tuple[float, float]
    goal: tuple[float, float]
    weight: float = 0.5
    safety_radius: float = 0.0
    footprint: Footprint | None = field(default=None, repr=False)
    clearance: ClearanceField | None = field(default=None, repr=False)
    nx: int = field(init=False)
    ny: int = field(init=False)

    def __post_init__(self) -> None:
        grid = _grid(self.grid)
        weight = check_weight(self.weight)
        safety = _finite("map.safety_radius", self.safety_radius)
        if safety < 0.0:
            raise ConfigError("map.safety_radius", f"must be >= 0 metres, got {safety!r}")
        blocked = np.asarray(self.blocked, dtype=bool)
        if blocked.ndim != 2 or min(blocked.shape) < 1:
            raise ConfigError("map", "the grid must have at least one row and one column")
        ny, nx = blocked.shape
        _check_memory(nx, ny, "crop or downsample the occupancy grid (one node per cell)")
        threats = np.asarray(self.threats, dtype=np.float64).reshape(-1, 2)
        if not np.all(np.isfinite(threats)):
            raise ConfigError("map.threats", "every threat coordinate must be finite")
        xmin = _finite("map.bounds", self.xmin)
        ymin = _finite("map.bounds", self.ymin)
        for name in ("start", "goal"):
            p = getattr(self, name)
            if len(p) != 2:
                raise ConfigError(f"map.{name}", f"must be [x, y], got {p!r}")
            x, y = (_finite(f"map.{name}", v) for v in p)
            xmax = xmin + (nx - 1) * grid
            ymax = ymin + (ny - 1) * grid
            tol = 0.5 * grid
            if not (xmin - tol <= x <= xmax + tol and ymin - tol <= y <= ymax + tol):
                raise OutsideNodes(f"map.{name}", (x, y), (xmin, xmax, ymin, ymax))
            object.__setattr__(self, name, (x, y))
        blocked.setflags(write=False)
        threats.setflags(write=False)
        for k, v in (
            ("grid", grid),
            ("weight", weight),
            ("safety_radius", safety),
            ("xmin", xmin),
            ("ymin", ymin),
            ("blocked", blocked),
            ("threats", threats),
            ("nx", nx),
            ("ny", ny),
        ):
            object.__setattr__(self, k, v)

    def field(self) -> ClearanceField:
        """The clearance field the body is checked on: ``clearance`` when given, else (made
        once) the blocked node squares and the walls half a cell beyond the outer nodes."""
        if self.clearance is None:
            from antpath.planner.body.clearance import clearance_field

            corner = (self.xmin - 0.5 * self.grid, self.ymin - 0.5 * self.grid)
            object.__setattr__(self, "clearance", clearance_field(self.blocked, self.grid, corner))
        assert self.clearance is not None
        return self.clearance

    @classmethod
    def from_bounds(
        cls,
        bounds: tuple[float, float, float, float],
        grid: float,
        **kwargs: object,
    ) -> Problem:
        """Build an obstacle-free problem over ``bounds = (xmin, ymin, xmax, ymax)`` in metres.

        Both bounds are nodes when the span is a multiple of ``grid``; otherwise the grid stops
        at the last node inside the bounds.
        """
        xmin, ymin, xmax, ymax = (_finite("map.bounds", b) for b in bounds)
        g = _grid(grid)
        if xmax <= xmin or ymax <= ymin:
            raise ConfigError("map.bounds", f"need xmin < xmax and ymin < ymax, got {bounds!r}")
        nx = math.floor((xmax - xmin) / g + 1e-9) + 1
        ny = math.floor((ymax - ymin) / g + 1e-9) + 1
        _check_memory(nx, ny)  # before allocating the (ny, nx) mask
        return cls(xmin=xmin, ymin=ymin, grid=g, blocked=np.zeros((ny, nx), bool), **kwargs)

    @property
    def n(self) -> int:
        """Number of grid nodes."""
        return self.nx * self.ny

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` of the node lattice in metres."""
        return (
            self.xmin,
            self.ymin,
            self.xmin + (self.nx - 1) * self.grid,
            self.ymin + (self.ny - 1) * self.grid,
        )

    def node_of(self, point: tuple[float, float]) -> int:
        """Number of the node nearest to ``point`` (metres)."""
        c = int(np.clip(round((point[0] - self.xmin) / self.grid), 0, self.nx - 1))
        r = int(np.clip(round((point[1] - self.ymin) / self.grid), 0, self.ny - 1))
        return c + r * self.nx

    def end_node(self, point: tuple[float, float]) -> int:
        """The node a start or goal at ``point`` (m) snaps to: the nearest one, or with the
        robot's body, when the body can turn in place at ``point`` but not at that node, the
        nearest node within ``G`` where it can (a coarse grid's nearest node may lie nearer
        a wall than the point itself).
        """
        near = self.node_of(point)
        fp = self.footprint
        if fp is None:
            return near
        field = self.field()
        xy = np.asarray(point, dtype=np.float64).reshape(1, 2)
        here = self.node_xy(near).reshape(1, 2)
        if field.clear(here, fp.turning)[0] or not field.clear(xy, fp.turning)[0]:
            return near
        c0, r0 = near % self.nx, near // self.nx
        cand = [c + r * self.nx for r in range(max(r0 - 1, 0), min(r0 + 2, self.ny))
                for c in range(max(c0 - 1, 0), min(c0 + 2, self.nx))]  # fmt: skip
        nodes = np.array(cand, dtype=np.int64)
        pts = self.node_xy(nodes)
        d = np.hypot(*(pts - xy).T)
        ok = (d <= self.grid * (1.0 + 1e-9)) & ~self.blocked.reshape(-1)[nodes]
        ok &= field.clear(pts, fp.turning)
        if not ok.any():
            return near
        return int(nodes[ok][np.argmin(np.where(ok, d, np.inf)[ok])])

    def node_xy(self, nodes: NDArray[np.int64] | list[int] | int) -> NDArray[np.float64]:
        """Coordinates in metres of node numbers, shape ``(..., 2)``."""
        nodes = np.asarray(nodes, dtype=np.int64)
        c = nodes % self.nx
        r = nodes // self.nx
        return np.stack([self.xmin + c * self.grid, self.ymin + r * self.grid], axis=-1)
