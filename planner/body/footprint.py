"""The robot's body in the plan: where a ``length x width`` rectangle fits, and turns.

The planning graph stays a graph of points; the body enters through the map's clearance
field (:mod:`planner.body.clearance`) and two radii of a :class:`Footprint`:

* ``inscribed = width / 2 + margin``: a node is usable only this far from every blocked cell,
  wall and box, and so is every point of an edge (its straight, checked exactly). Driving
  straight, the body then keeps ``margin`` sideways.
* ``turning = hypot(length, width) / 2 + margin``: the disc the body sweeps turning in place.
  A node this clear is *wide*: paths may turn there, and the body's ends overhanging a straight
  run are inside it. A usable node that is not wide is *narrow*: it keeps only the edges along
  one axis (E-W, NE-SW, N-S or NW-SE, the one along which the clearance stays highest, i.e.
  along the passage), so a path through narrow nodes runs straight from a wide node to a wide
  node and never turns where the body cannot.

The start and the goal must be wide (the robot turns there onto and off its path).
Smoothed paths check the rectangle itself at each sample's heading, through a cover of
discs (:meth:`Footprint.cover`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from antpath.planner.body.clearance import ClearanceField
from antpath.planner.errors import ConfigError

#: The four axes (E, NE, N, NW) as unit-cell offsets; an edge in direction k lies on axis k % 4.
AXES = np.array([(1, 0), (1, 1), (0, 1), (-1, 1)], dtype=np.float64)
#: Lateral excess of the disc cover over the half-width, as a fraction of ``max(L, W)``.
COVER_TOL = 0.01
#: Segments per pass of :func:`edges_clear` (its temporaries: a few MB a pass).
EDGE_CHUNK = 1 << 14


@dataclass(frozen=True)
class Footprint:
    """A rectangular robot body and the clearance it keeps from walls.

    Parameters
    ----------
    length, width : float
        Body size along and across the heading, m (> 0).
    margin : float
        Clearance kept beyond the body, m (>= 0): room for the tracking error.
    narrow_turns : bool
        A guide graph: a narrow node keeps the edges of every axis (not only one) and nodes a
        little closer to walls are usable (:meth:`usable_clearance`), so that a plan may
        change direction inside a passage narrower than the turning disc, or pass one that no
        node lies in the middle of. Drivable only once its passages are replaced by straights
        along them (:mod:`planner.smoothing.passages`) and checked
        (:mod:`planner.smoothing.drivable`). Default False.
    """

    length: float
    width: float
    margin: float = 0.0
    narrow_turns: bool = False

    def __post_init__(self) -> None:
        for name in ("length", "width"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0.0):
                raise ConfigError(f"robot.{name}", f"must be a finite number > 0 m, got {v!r}")
        if not (math.isfinite(self.margin) and self.margin >= 0.0):
            raise ConfigError(
                "robot.clearance", f"must be a finite number >= 0 m, got {self.margin!r}"
            )

    @property
    def inscribed(self) -> float:
        """Clearance a straight run needs at the body's centre line, m."""
        return 0.5 * self.width + self.margin

    def usable_clearance(self, grid: float) -> float:
        """Clearance a node and every point of its edges need to be usable, m.

        ``inscribed``; with :attr:`narrow_turns` (a guide graph) that less ``G / sqrt(2)``
        (whatever the grid, some node lies that close to a point where the body fits), but
        at least ``inscribed / 2``.
        """
        if not self.narrow_turns:
            return self.inscribed
        return max(self.inscribed - grid / math.sqrt(2.0), 0.5 * self.inscribed)

    @property
    def turning(self) -> float:
        """Clearance a turn in place needs at the centre, m (half-diagonal + margin)."""
        return 0.5 * math.hypot(self.length, self.width) + self.margin

    def cover(self) -> tuple[NDArray[np.float64], float]:
        """Discs covering the rectangle: centres in the body frame (m, x forward) and radius.

        An ``n x m`` grid of equal sub-rectangles, each inside a disc through its corners;
        the smallest grid whose discs stick out sideways by at most ``COVER_TOL * max(L, W)``
        and at the ends by at most a quarter of the half-length.
        """
        hl, hw = 0.5 * self.length, 0.5 * self.width
        tol = COVER_TOL * max(self.length, self.width)
        for count in range(1, 400):
            best = None
            for m in range(1, count + 1):
                if count % m:
                    continue
                n = count // m
                a, b = hl / n, hw / m
                r = math.hypot(a, b)
                if r - b <= tol and r - a <= 0.25 * hl + tol:
                    best = (n, m, r)
                    break
            if best is not None:
                n, m, r = best
                xs = -hl + (2 * np.arange(n) + 1) * hl / n
                ys = -hw + (2 * np.arange(m) + 1) * hw / m
                gx, gy = np.meshgrid(xs, ys, indexing="ij")
                return np.column_stack((gx.ravel(), gy.ravel())), r
        raise AssertionError("unreachable: a fine enough cover always exists")  # pragma: no cover

    def body_clear(
        self,
        field: ClearanceField,
        xy: NDArray[np.float64],
        heading: NDArray[np.float64],
        slack: float = 0.0,
    ) -> NDArray[np.bool_]:
        """Whether the body (with its margin) at each pose is clear of every blocked cell.

        Checked on the disc cover (:meth:`cover`): never clear when the body is not, and
        conservative by at most ``COVER_TOL * max(L, W)`` sideways and about a quarter of the
        half-length at the front and back (0.046 m for the default 0.5 x 0.4 m robot).

        Parameters
        ----------
        field : ClearanceField
        xy : numpy.ndarray, shape (K, 2)
            Body centres, m.
        heading : numpy.ndarray, shape (K,)
            Headings, rad.
        slack : float
            Extra clearance asked of every disc, m (half the spacing of poses sampled along a
            path, so that nothing hides between them).
        """
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        th = np.asarray(heading, dtype=np.float64).reshape(-1)
        centres, r = self.cover()
        reach = float(np.max(np.hypot(*centres.T))) + r + self.margin + slack
        ok = np.ones(len(xy), dtype=bool)
        near = np.flatnonzero(field.bound(xy) < reach)  # the others clear at any heading
        if not len(near):
            return ok
        p0, c, s = xy[near], np.cos(th[near]), np.sin(th[near])
        bx, by = centres[:, 0][None, :], centres[:, 1][None, :]  # all discs in one look-up
        px = p0[:, :1] + c[:, None] * bx - s[:, None] * by
        py = p0[:, 1:] + s[:, None] * bx + c[:, None] * by
        hit = field.clear(np.column_stack((px.ravel(), py.ravel())), r + self.margin + slack)
        ok[near] = hit.reshape(len(near), len(centres)).all(axis=1)
        return ok


@dataclass(frozen=True, eq=False)
class BodyRules:
    """Per node of a lattice, what the body allows.

    Attributes
    ----------
    clearance : numpy.ndarray of float32, shape (n,)
        Distance from the node to the nearest blocked cell, wall or box, m (exact up to the
        turning radius; beyond it a lower bound at least that large).
    usable : numpy.ndarray of bool
        At least ``inscribed`` clear.
    wide : numpy.ndarray of bool
        At least ``turning`` clear.
    axis : numpy.ndarray of int8
        For narrow nodes, the one axis (0-3, :data:`AXES`) their edges may lie on; -1 for
        wide or unusable nodes.
    axes : numpy.ndarray of uint8
        For narrow nodes, the axes their edges may lie on, bit ``k`` for axis ``k``: the one
        of ``axis``, or with :attr:`Footprint.narrow_turns` all four; 0 for wide or unusable
        nodes.
    """

    clearance: NDArray[np.float32]
    usable: NDArray[np.bool_]
    wide: NDArray[np.bool_]
    axis: NDArray[np.int8]
    axes: NDArray[np.uint8]


def _runs_to_wide(
    narrow: NDArray[np.bool_],
    wide: NDArray[np.bool_],
    shape: tuple[int, int],
    step: tuple[int, int],
) -> NDArray[np.bool_]:
    """For each node: moving by ``step = (dc, dr)`` over narrow nodes, is the first node that
    is not narrow a wide one? (A node that is not narrow: whether it is wide itself.)

    Pointer jumping over the narrow nodes alone (each round doubles the run followed), the
    ends of the runs being two terminals, "wide" and "not wide or off the map".
    """
    ny, nx = shape
    n = ny * nx
    idx = np.flatnonzero(narrow)
    m = len(idx)
    out = wide & ~narrow
    if not m:
        return out
    c, r = idx % nx + step[0], idx // nx + step[1]
    inside = (c >= 0) & (c < nx) & (r >= 0) & (r < ny)
    nxt = np.where(inside, c + r * nx, n)  # n: off the map, neither narrow nor wide
    pos = np.full(n + 1, -1, dtype=np.int64)
    pos[idx] = np.arange(m)
    at = pos[nxt]
    end_wide = np.append(out, False)[nxt]  # the run ends at nxt when it is not narrow
    ptr = np.append(np.where(at >= 0, at, m + end_wide), (m, m + 1))  # terminals m, m + 1
    for _ in range(max(ny, nx).bit_length() + 1):
        jumped = ptr[ptr]
        if np.array_equal(jumped, ptr):
            break
        ptr = jumped
    out[idx] = ptr[:m] == m + 1
    return out


def node_rules(
    field: ClearanceField,
    fp: Footprint,
    xy: NDArray[np.float64],
    grid: float,
    shape: tuple[int, int] | None = None,
) -> BodyRules:
    """The body's rules at each node (module docstring).

    A narrow node's axis is one whose straight runs of narrow nodes reach a wide node both
    ways (a door between two rooms, an aisle between its ends), the one along which the
    clearance stays highest when several do (or none: such a node cannot be on a path).

    Parameters
    ----------
    field : ClearanceField
    fp : Footprint
    xy : numpy.ndarray, shape (n, 2)
        Node positions, m (node ``c + r nx`` at column ``c``, row ``r``).
    grid : float
        Node spacing ``G``, m (the neighbours the axis is chosen from).
    shape : tuple of int, optional
        ``(ny, nx)`` of the lattice, for the runs; without it the clearance alone decides.
    """
    d = field.distance(xy, fp.turning)
    usable = d >= fp.usable_clearance(grid)
    wide = d >= fp.turning
    axis = np.full(len(xy), -1, dtype=np.int8)
    narrow_mask = usable & ~wide
    narrow = np.flatnonzero(narrow_mask)
    if len(narrow):
        p = xy[narrow]
        score = np.empty((len(narrow), 4))
        for k, u in enumerate(AXES):
            off = grid * u
            score[:, k] = np.minimum(
                field.distance(p + off, fp.turning), field.distance(p - off, fp.turning)
            )
            if shape is not None:  # an axis whose runs end at wide nodes both ways first
                dc, dr = int(u[0]), int(u[1])
                both = _runs_to_wide(narrow_mask, wide, shape, (dc, dr))
                both &= _runs_to_wide(narrow_mask, wide, shape, (-dc, -dr))
                score[:, k] += np.where(both[narrow], 1e6, 0.0)
        axis[narrow] = np.argmax(score, axis=1).astype(np.int8)
    axes = np.where(axis >= 0, np.left_shift(1, np.maximum(axis, 0)), 0).astype(np.uint8)
    if fp.narrow_turns:
        axes[narrow] = 0xF
    return BodyRules(clearance=d.astype(np.float32), usable=usable, wide=wide, axis=axis, axes=axes)


def edges_clear(
    field: ClearanceField, need: float, a: NDArray[np.float64], b: NDArray[np.float64]
) -> NDArray[np.bool_]:
    """Whether every point of each segment ``a[i] -> b[i]`` (m; one length and direction for
    all, or a single segment) is at least ``need`` (m) clear.

    The segments are sampled on the half-cell lattice where their ends are lattice points
    (exact values there; an axis-aligned segment between lattice points is nearest to every
    square at one of them, so those samples decide it exactly). A segment whose lower bounds
    clear ``need`` plus half the sample spacing is accepted, one with a sample closer than
    ``need`` refused; the few left are sampled 16 times more densely and decided by exact
    distances (conservative by a 32nd of the lattice step).
    """
    a = np.asarray(a, dtype=np.float64).reshape(-1, 2)
    b = np.asarray(b, dtype=np.float64).reshape(-1, 2)
    ok = np.ones(len(a), dtype=bool)
    if not len(a):
        return ok
    if field.lattice is None:  # the map's edge is concave along a segment: its ends decide
        if len(field.boxes):
            for i in range(len(a)):
                ok[i] = field.segment_clear(a[i], b[i], need)
        return ok
    d = b - a
    length = float(np.hypot(*d[0]))
    step = field.lattice_step
    span = float(np.max(np.abs(d[0])))  # per axis: a multiple of the step lands on lattice
    n = round(span / step)
    if n < 1 or abs(span / step - n) > 1e-9:
        n = max(1, math.ceil(length / step))
    axis = bool(np.all(np.min(np.abs(d), axis=1) == 0.0))
    for i in range(0, len(a), EDGE_CHUNK):  # each segment alone: the same as in one pass
        sl = slice(i, i + EDGE_CHUNK)
        ok[sl] = _edges_clear_part(field, need, a[sl], d[sl], n, length, axis)
    return ok


def _edges_clear_part(
    field: ClearanceField,
    need: float,
    a: NDArray[np.float64],
    d: NDArray[np.float64],
    n: int,
    length: float,
    axis: bool,
) -> NDArray[np.bool_]:
    """:func:`edges_clear` of segments ``a -> a + d`` sampled ``n + 1`` times (their common
    ``length``, m; ``axis``: all axis-aligned)."""
    t = np.arange(n + 1) / n
    pts = (a[None, :, :] + t[:, None, None] * d[None, :, :]).reshape(-1, 2)
    hit, lb, on = field.check(pts, need)
    ok = hit.reshape(n + 1, -1).all(axis=0)
    sure = (lb >= need + 0.5 * length / n).reshape(n + 1, -1).all(axis=0)
    if axis and not len(field.boxes):
        sure |= on.reshape(n + 1, -1).all(axis=0)  # the lattice samples decide it (ok holds it)
    todo = np.flatnonzero(ok & ~sure)
    if len(todo):
        fine = 16 * n
        t = np.array([j / fine for j in range(1, fine) if j % 16])
        sub = (a[todo][None, :, :] + t[:, None, None] * d[todo][None, :, :]).reshape(-1, 2)
        ok[todo] = field.clear(sub, need + 0.5 * length / fine).reshape(len(t), -1).all(axis=0)
    return ok


def closest_pose(
    field: ClearanceField,
    length: float,
    width: float,
    xy: NDArray[np.float64],
    heading: NDArray[np.float64],
    spacing: float = 0.005,
) -> tuple[int, float]:
    """The pose at which the body comes closest to a blocked cell, wall or box, and that
    distance (m; 0 when it overlaps one); ``(-1, nan)`` without poses.

    Each pose's body clearance lies between its centre clearance minus the half-diagonal and
    minus the half-width. Poses are measured in the order of the lower bound, until it
    reaches the best found: on the rectangle's outline ``spacing`` apart (within
    ``spacing / 2`` of the truth) and, where the centre is closer than the half-diagonal, on
    an interior grid (an overlap).
    """
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    th = np.asarray(heading, dtype=np.float64).reshape(-1)
    if not len(xy):
        return -1, math.nan
    hl, hw = 0.5 * length, 0.5 * width
    diag = math.hypot(hl, hw)
    centre = field.distance(xy, diag + 1.0)
    at = int(np.argmin(centre))
    best = float(centre[at]) - hw  # an upper bound: the body's side is that close
    nx = max(2, math.ceil(length / spacing) + 1)
    ny = max(2, math.ceil(width / spacing) + 1)
    u = np.linspace(-hl, hl, nx)
    v = np.linspace(-hw, hw, ny)
    outline = np.vstack([
        np.column_stack((u, np.full(nx, -hw))), np.column_stack((u, np.full(nx, hw))),
        np.column_stack((np.full(ny, -hl), v)), np.column_stack((np.full(ny, hl), v)),
    ])  # fmt: skip
    step = max(spacing, 0.02)
    gu, gv = np.meshgrid(np.linspace(-hl, hl, max(2, math.ceil(length / step) + 1)),
                         np.linspace(-hw, hw, max(2, math.ceil(width / step) + 1)))  # fmt: skip
    inside = np.column_stack((gu.ravel(), gv.ravel()))
    lower = centre - diag
    for i in np.argsort(lower, kind="stable"):
        if lower[i] >= best:
            break
        c, s = math.cos(th[i]), math.sin(th[i])
        rot = np.array([[c, -s], [s, c]])
        if centre[i] < diag and np.any(field.distance(xy[i] + inside @ rot.T, 0.0) <= 0.0):
            return int(i), 0.0
        d = float(np.min(field.distance(xy[i] + outline @ rot.T, max(best, 0.0))))
        if d < best:
            at, best = int(i), d
    return at, max(best, 0.0)
