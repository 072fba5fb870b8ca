"""The clearance field of a map: distance from any point to the nearest blocked cell or wall.

A map is a raster of square cells of side ``res``; the robot must keep its body away from the
blocked cells (closed squares), from the map's outer edge and from rectangles blocked later
(scenario events). :class:`ClearanceField` answers "how far is this point from all of them"
for any point, once per map:

* **The raster part** is an exact Euclidean distance transform
  (:func:`scipy.ndimage.distance_transform_edt`) on the *half-cell lattice*: the cell centres,
  cell corners and edge midpoints, ``(2H + 1) x (2W + 1)`` points ``res / 2`` apart, seeded with
  every lattice point on a closed blocked square. From a lattice point the nearest point of a
  union of lattice-aligned squares is always a lattice point (a perpendicular foot on an edge
  lands on a corner or a midpoint), so the field is exact there (in float32, rounded down).
* **Off the lattice** the field is 1-Lipschitz: ``d(p) >= d(l) - |p - l|`` for each of the four
  lattice points ``l`` round ``p`` (a lower bound within ``res / sqrt(2)`` of the truth). Where
  that bound is not decisive for a threshold (:meth:`ClearanceField.clear`) the exact
  distance to the blocked squares in a window round ``p`` is computed.
* **Walls and boxes** (the map's extent from inside, rectangles added by events) are exact in
  closed form.

The field is computed once per map and shared, through the planning problem, by the graph,
smoothing, start/goal checks, re-planning and pictures.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

#: Largest window half-width, in cells, of the exact fallback (beyond it the lower bound is
#: kept: conservative by at most ``res / sqrt(2)``).
MAX_EXACT_CELLS = 24
#: Points per pass of a look-up (:meth:`ClearanceField.check`, :meth:`~ClearanceField.distance`):
#: each point is decided alone, so passes of this many give the same values as one pass while
#: the temporaries stay a few MB (a pass over 4.8 M edge samples held about 0.5 GB).
LOOKUP_CHUNK = 1 << 16


#: Bytes per half-cell lattice point while the field is computed: the float32 result and the
#: distance transform's working set (about three float64 arrays; 30 B a point were measured
#: on a 2048 x 2048 map).
FIELD_BYTES_PER_POINT = 32.0


def field_bytes(h: int, w: int) -> float:
    """Peak memory of :func:`clearance_field` for a raster of ``h x w`` cells, bytes."""
    return (2.0 * h + 1.0) * (2.0 * w + 1.0) * FIELD_BYTES_PER_POINT


def lattice_seeds(blocked: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """The half-cell lattice points on a closed blocked square, shape ``(2H + 1, 2W + 1)``.

    Lattice point ``(i, j)`` is at ``(j * res / 2, i * res / 2)`` from the map's lower-left
    corner; cell ``(r, c)`` has its centre at ``(2r + 1, 2c + 1)``.
    """
    b = np.asarray(blocked, dtype=bool)
    h, w = b.shape
    p = np.zeros((h + 2, w + 2), dtype=bool)
    p[1:-1, 1:-1] = b
    out = np.zeros((2 * h + 1, 2 * w + 1), dtype=bool)
    out[1::2, 1::2] = b
    out[0::2, 1::2] = p[:-1, 1:-1] | p[1:, 1:-1]  # horizontal edge midpoints
    out[1::2, 0::2] = p[1:-1, :-1] | p[1:-1, 1:]  # vertical edge midpoints
    out[0::2, 0::2] = p[:-1, :-1] | p[:-1, 1:] | p[1:, :-1] | p[1:, 1:]  # corners
    return out


def _box_distance(pts: NDArray[np.float64], boxes: NDArray[np.float64]) -> NDArray[np.float64]:
    """Distance from each point to the nearest rectangle ``(x0, y0, x1, y1)`` (0 inside), m."""
    best = np.full(len(pts), np.inf)
    for x0, y0, x1, y1 in boxes:
        dx = np.maximum(np.maximum(x0 - pts[:, 0], pts[:, 0] - x1), 0.0)
        dy = np.maximum(np.maximum(y0 - pts[:, 1], pts[:, 1] - y1), 0.0)
        best = np.minimum(best, np.hypot(dx, dy))
    return best


def _point_segment(pts: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]):
    """Distance from each point to the segment ``a -> b``."""
    d = b - a
    dd = float(d @ d)
    t = np.zeros(len(pts)) if dd == 0.0 else np.clip(((pts - a) @ d) / dd, 0.0, 1.0)
    q = a + t[:, None] * d
    return np.hypot(*(pts - q).T)


def _segment_box_distance(
    a: NDArray[np.float64], b: NDArray[np.float64], boxes: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Exact distance from the segment ``a -> b`` to each rectangle ``(x0, y0, x1, y1)`` (0 when
    they meet): for disjoint convex sets it is attained at a vertex of one of them."""
    ends = _box_distance(a[None, :], boxes)
    ends = np.minimum(ends, _box_distance(b[None, :], boxes))
    corners = (boxes[:, [0, 1]], boxes[:, [2, 1]], boxes[:, [2, 3]], boxes[:, [0, 3]])
    best = ends
    for c in corners:
        best = np.minimum(best, _point_segment(c, a, b))
    # do they meet? the segment's box overlaps and the corners are not all on one side
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    overlap = (boxes[:, 0] <= hi[0]) & (boxes[:, 2] >= lo[0]) & (boxes[:, 1] <= hi[1])
    overlap &= boxes[:, 3] >= lo[1]
    d = b - a
    side = [d[0] * (c[:, 1] - a[1]) - d[1] * (c[:, 0] - a[0]) for c in corners]
    s = np.stack(side)
    split = (s.min(axis=0) <= 0.0) & (s.max(axis=0) >= 0.0)
    return np.where(overlap & split, 0.0, best)


@dataclass(frozen=True, eq=False)
class ClearanceField:
    """Distance to the nearest blocked map cell, the map's edge or an added box (m).

    Build it with :func:`clearance_field` (a raster map) or :func:`walls_only` (a map given by
    its bounds alone).

    Attributes
    ----------
    extent : tuple of float
        ``(x0, y0, x1, y1)``: the map's outer edges in metres; outside them the clearance is 0.
    res : float
        Cell size of the raster, m (0 without a raster).
    blocked : numpy.ndarray of bool or None
        The raster's blocked cells ``(H, W)``, row 0 at the bottom, cell ``(r, c)`` covering
        ``[x0 + c res, x0 + (c + 1) res] x [y0 + r res, ...]``; None without one.
    lattice : numpy.ndarray of float32 or None
        Exact distance (m) at the half-cell lattice points to the blocked cells,
        ``(2H + 1, 2W + 1)``; ``inf`` everywhere when no cell is blocked.
    boxes : numpy.ndarray, shape (K, 2)
        Rectangles ``(x0, y0, x1, y1)`` blocked after the map was read (m).
    """

    extent: tuple[float, float, float, float]
    res: float = 0.0
    blocked: NDArray[np.bool_] | None = field(default=None, repr=False)
    lattice: NDArray[np.float32] | None = field(default=None, repr=False)
    boxes: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 4)))

    # -- exact and bounded look-ups ------------------------------------------------------------

    def _walls(self, pts: NDArray[np.float64]) -> NDArray[np.float64]:
        """Exact distance to the map's edge (from inside; 0 outside) and to the added boxes."""
        x0, y0, x1, y1 = self.extent
        d = np.minimum(
            np.minimum(pts[:, 0] - x0, x1 - pts[:, 0]), np.minimum(pts[:, 1] - y0, y1 - pts[:, 1])
        )
        d = np.maximum(d, 0.0)
        if len(self.boxes):
            d = np.minimum(d, _box_distance(pts, self.boxes))
        return d

    def segment_clear(self, a: ArrayLike, b: ArrayLike, need: float) -> bool:
        """Whether every point of the segment ``a -> b`` (m) is at least ``need`` (m) clear.

        Exact: the map's edge at the ends (its distance is concave along a segment), the boxes
        and the blocked cells near the segment by the closed-form segment-to-square distance
        (after a cheap pass over lattice bounds that accepts most segments outright).
        """
        pa = np.asarray(a, dtype=np.float64).reshape(2)
        pb = np.asarray(b, dtype=np.float64).reshape(2)
        x0, y0, x1, y1 = self.extent
        ends = np.stack((pa, pb))
        edge = np.minimum(np.minimum(ends[:, 0] - x0, x1 - ends[:, 0]),
                          np.minimum(ends[:, 1] - y0, y1 - ends[:, 1]))  # fmt: skip
        if np.any(edge < need):
            return False
        if len(self.boxes) and np.any(_segment_box_distance(pa, pb, self.boxes) < need):
            return False
        if self.lattice is None:
            return True
        length = float(np.hypot(*(pb - pa)))
        step = 0.5 * self.res
        n = max(1, math.ceil(length / step))
        t = np.arange(n + 1)[:, None] / n
        pts = pa + t * (pb - pa)
        if np.all(self._raster_bound(pts) >= need + 0.5 * length / n):
            return True
        b = self.blocked
        assert b is not None
        res = self.res
        lo = np.minimum(pa, pb) - need
        hi = np.maximum(pa, pb) + need
        c0 = max(math.floor((lo[0] - self.extent[0]) / res), 0)
        r0 = max(math.floor((lo[1] - self.extent[1]) / res), 0)
        c1 = min(math.floor((hi[0] - self.extent[0]) / res), b.shape[1] - 1)
        r1 = min(math.floor((hi[1] - self.extent[1]) / res), b.shape[0] - 1)
        if c1 < c0 or r1 < r0:
            return True
        rr, cc = np.nonzero(b[r0 : r1 + 1, c0 : c1 + 1])
        if not len(rr):
            return True
        bx0 = self.extent[0] + (cc + c0) * res
        by0 = self.extent[1] + (rr + r0) * res
        boxes = np.column_stack((bx0, by0, bx0 + res, by0 + res))
        return bool(np.all(_segment_box_distance(pa, pb, boxes) >= need))

    def _raster_bound(self, pts: NDArray[np.float64]) -> NDArray[np.float64]:
        """A lower bound of the distance to the blocked cells (exact on lattice points)."""
        return self._raster_bound_exact(pts)[0]

    def _raster_bound_exact(
        self, pts: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
        """The lower bound of :meth:`_raster_bound` and where it is exact (on a lattice
        point, to 1e-9 of the spacing)."""
        lat = self.lattice
        assert lat is not None
        half = 0.5 * self.res
        fx = (pts[:, 0] - self.extent[0]) / half
        fy = (pts[:, 1] - self.extent[1]) / half
        ni, nj = lat.shape
        ri, rj = np.rint(fy), np.rint(fx)
        on = (np.abs(fy - ri) < 1e-9) & (np.abs(fx - rj) < 1e-9)
        on &= (ri >= 0) & (ri < ni) & (rj >= 0) & (rj < nj)
        best = np.empty(len(pts))
        if on.any():
            best[on] = lat[ri[on].astype(np.int64), rj[on].astype(np.int64)]
        off = ~on
        if off.any():
            fxo, fyo = fx[off], fy[off]
            i0 = np.floor(fyo).astype(np.int64)
            j0 = np.floor(fxo).astype(np.int64)
            b = np.full(len(fxo), -np.inf)
            for di in (0, 1):
                for dj in (0, 1):
                    i = np.clip(i0 + di, 0, ni - 1)
                    j = np.clip(j0 + dj, 0, nj - 1)
                    gap = half * np.hypot(fxo - j, fyo - i)
                    b = np.maximum(b, lat[i, j].astype(np.float64) - gap)
            best[off] = b
        return best, on

    def _padded(self) -> NDArray[np.bool_]:
        """The blocked cells with :data:`MAX_EXACT_CELLS` free cells round them (made once)."""
        pad = getattr(self, "_pad_cache", None)
        if pad is None:
            assert self.blocked is not None
            pad = np.pad(self.blocked, MAX_EXACT_CELLS, constant_values=False)
            object.__setattr__(self, "_pad_cache", pad)
        return pad

    def _raster_exact(self, pts: NDArray[np.float64], reach: float) -> NDArray[np.float64]:
        """Exact distance to the blocked cells up to ``reach`` (beyond it a lower bound that is
        at least ``reach``, unless the window is clipped at :data:`MAX_EXACT_CELLS`)."""
        res = self.res
        k = min(math.ceil(reach / res) + 1, MAX_EXACT_CELLS)
        dr, dc = np.meshgrid(np.arange(-k, k + 1), np.arange(-k, k + 1), indexing="ij")
        near = np.hypot(np.maximum(np.abs(dr) - 1, 0), np.maximum(np.abs(dc) - 1, 0)) * res
        keep = near < k * res  # cells that can be closer than the window's promise
        dr, dc = dr[keep], dc[keep]
        bp = self._padded()
        m = MAX_EXACT_CELLS
        h, w = bp.shape
        c = np.clip(np.floor((pts[:, 0] - self.extent[0]) / res).astype(np.int64), -m, w - 2 * m)
        r = np.clip(np.floor((pts[:, 1] - self.extent[1]) / res).astype(np.int64), -m, h - 2 * m)
        best = np.full(len(pts), np.inf)
        step = max(1, 4_000_000 // len(dr))
        for i in range(0, len(pts), step):
            sl = slice(i, i + step)
            rr = r[sl, None] + dr[None, :]
            cc = c[sl, None] + dc[None, :]
            hit = bp[rr + m, cc + m]
            if not hit.any():
                continue
            px, py = pts[sl, 0:1], pts[sl, 1:2]
            cx0 = self.extent[0] + cc * res
            cy0 = self.extent[1] + rr * res
            dx = np.maximum(np.maximum(cx0 - px, px - cx0 - res), 0.0)
            dy = np.maximum(np.maximum(cy0 - py, py - cy0 - res), 0.0)
            d = np.where(hit, np.hypot(dx, dy), np.inf)
            best[sl] = d.min(axis=1)
        # exact below k res (every cell outside the window is at least that far); beyond it a
        # lower bound, raised to the lattice's where that is higher (a clipped window)
        return np.maximum(np.minimum(best, k * res), self._raster_bound(pts))

    def bound(self, points: ArrayLike) -> NDArray[np.float64]:
        """A lower bound of the clearance at each point, m (exact on the half-cell lattice).

        Parameters
        ----------
        points : array_like, shape (K, 2)
            Positions in metres.
        """
        pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        d = self._walls(pts)
        if self.lattice is not None:
            d = np.minimum(d, np.maximum(self._raster_bound(pts), 0.0))
        return d

    def clear(self, points: ArrayLike, need: float | ArrayLike) -> NDArray[np.bool_]:
        """Whether each point is at least ``need`` (m) from every blocked cell, wall and box.

        Decided exactly: where the lower bound of :meth:`bound` falls short, the distance to
        the cells round the point is computed.
        """
        return self.check(points, need)[0]

    def check(
        self, points: ArrayLike, need: float | ArrayLike
    ) -> tuple[NDArray[np.bool_], NDArray[np.float64], NDArray[np.bool_]]:
        """:meth:`clear`, with the lower bound of :meth:`bound` it was decided from and where
        that bound is exact (a half-cell lattice point, or no raster), in one pass."""
        pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        need_a = np.broadcast_to(np.asarray(need, dtype=np.float64), (len(pts),))
        if len(pts) > LOOKUP_CHUNK:
            parts = [self.check(pts[i : i + LOOKUP_CHUNK], need_a[i : i + LOOKUP_CHUNK])
                     for i in range(0, len(pts), LOOKUP_CHUNK)]  # fmt: skip
            return tuple(np.concatenate(col) for col in zip(*parts, strict=True))  # type: ignore[return-value]
        walls = self._walls(pts)
        ok = walls >= need_a
        if self.lattice is None:
            return ok, walls, np.ones(len(pts), dtype=bool)
        lb, exact = self._raster_bound_exact(pts)
        ok[exact] &= lb[exact] >= need_a[exact]
        unsure = ok & ~exact & (lb < need_a)
        if unsure.any():
            reach = float(np.max(need_a[unsure]))
            ok[unsure] = self._raster_exact(pts[unsure], reach) >= need_a[unsure]
        return ok, np.minimum(walls, np.maximum(lb, 0.0)), exact

    def distance(self, points: ArrayLike, reach: float) -> NDArray[np.float64]:
        """The clearance at each point, exact up to ``reach`` (m; beyond it ``>= reach``)."""
        pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        if len(pts) > LOOKUP_CHUNK:
            return np.concatenate([self.distance(pts[i : i + LOOKUP_CHUNK], reach)
                                   for i in range(0, len(pts), LOOKUP_CHUNK)])  # fmt: skip
        d = self._walls(pts)
        if self.lattice is None:
            return d
        lb, exact = self._raster_bound_exact(pts)
        lb = np.maximum(lb, 0.0)
        unsure = ~exact & (lb < np.minimum(d, reach))
        out = np.minimum(d, lb)
        if unsure.any():
            out[unsure] = np.minimum(d[unsure], self._raster_exact(pts[unsure], reach))
        return out

    # -- changes ----------------------------------------------------------------------------------

    def with_box(self, rect: tuple[float, float, float, float]) -> ClearanceField:
        """The field with the rectangle ``(x0, y0, x1, y1)`` (m) blocked too."""
        boxes = np.vstack([self.boxes, np.asarray(rect, dtype=np.float64).reshape(1, 4)])
        return replace(self, boxes=boxes)

    @property
    def lattice_step(self) -> float:
        """Spacing of the exact lattice, m (``res / 2``; 0 without a raster)."""
        return 0.5 * self.res


def walls_only(extent: tuple[float, float, float, float]) -> ClearanceField:
    """The field of a map with no blocked cells: its outer edges only."""
    return ClearanceField(extent=tuple(float(v) for v in extent))  # type: ignore[arg-type]


def clearance_field(
    blocked: NDArray[np.bool_], res: float, corner: tuple[float, float]
) -> ClearanceField:
    """The clearance field of a raster map.

    Parameters
    ----------
    blocked : numpy.ndarray of bool, shape (H, W)
        Blocked cells, row 0 at the bottom.
    res : float
        Cell size, m.
    corner : tuple of float
        The map's lower-left corner (the outer corner of cell (0, 0)), m.

    Returns
    -------
    ClearanceField
    """
    b = np.ascontiguousarray(blocked, dtype=bool)
    h, w = b.shape
    x0, y0 = float(corner[0]), float(corner[1])
    extent = (x0, y0, x0 + w * res, y0 + h * res)
    if not b.any():
        return ClearanceField(extent=extent)
    from scipy import ndimage  # here: loading a scenario needs numpy only

    seeds = lattice_seeds(b)
    exact = ndimage.distance_transform_edt(~seeds, sampling=0.5 * res)
    lat = exact.astype(np.float32)
    up = lat > exact  # rounded up by float32: take the next float32 below, a lower bound still
    lat[up] = np.nextafter(lat[up], np.float32(0.0))
    del exact
    b.setflags(write=False)
    lat.setflags(write=False)
    return ClearanceField(extent=extent, res=float(res), blocked=b, lattice=lat)
