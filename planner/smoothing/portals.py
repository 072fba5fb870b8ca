"""Where a straight through a narrow passage may run: lines searched through a stretch's
points, ended where the body can turn in place.

Used by :mod:`planner.smoothing.passages`. Lines through a few *pivots* (points of the
stretch, each moved to the clearest point within ``G / sqrt(2)``: :func:`centred`) are
marched in :data:`RAY_DIRECTIONS` directions at the clearance field's lattice step, on its
cheap lower bound (within a lattice diagonal of the truth); a line is kept where its centre
line keeps ``inscribed`` from a point where the body can turn in place (``turning`` clear,
decided exactly) on one side of the pivot to one on the other (:func:`candidates`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from antpath.planner.body.clearance import ClearanceField
from antpath.planner.body.footprint import Footprint
from antpath.planner.graph.build import Graph

#: Directions of the lines searched through a pivot, over a half turn.
RAY_DIRECTIONS = 180
#: Most lines beside a pivot's, each side, searched per direction (a passage's band of centre
#: lines where the body's ends can turn may lie off its middle, where the pivot is).
MAX_OFFSETS = 8
#: Most points per side of a line where the end may be turning clear but the field's cheap
#: bound cannot tell, checked exactly.
EXACT_ENDS = 4


def evenly(points: NDArray[np.float64], most: int) -> NDArray[np.float64]:
    """At most ``most`` of ``points``, evenly spaced along them, the first and last kept."""
    pick = np.linspace(0, len(points) - 1, min(most, len(points))).round().astype(np.int64)
    return points[np.unique(pick)]


def centred(graph: Graph, pivots: NDArray[np.float64]) -> NDArray[np.float64]:
    """Each pivot moved to the clearest point within ``G / sqrt(2)`` of it (a node of a
    coarse grid may lie off a passage's middle), on the field's lower bound."""
    p = graph.problem
    field = p.field()
    step = max(field.lattice_step if field.lattice is not None else 0.0, p.grid / 8.0)
    r = p.grid / math.sqrt(2.0)
    k = math.ceil(r / step)
    off = np.arange(-k, k + 1) * step
    ox, oy = np.meshgrid(off, off)
    keep = np.hypot(ox, oy) <= r + 1e-12
    offsets = np.column_stack((ox[keep], oy[keep]))
    pts = pivots[:, None, :] + offsets[None, :, :]
    lb = field.bound(pts.reshape(-1, 2)).reshape(len(pivots), len(offsets))
    return pts[np.arange(len(pivots)), np.argmax(lb, axis=1)]


def _ends(
    lb: NDArray[np.float64], slack: float, inscribed: float, need: float
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Per row of ``lb`` (lower bounds along a half line from its pivot, index 0 the pivot):
    the index where the centre line first surely falls short of ``inscribed`` (the row's
    length if never), and up to :data:`EXACT_ENDS` + 1 indices before it where the point may
    be ``need`` clear, nearest first (-1 padded; the last is surely clear)."""
    n = lb.shape[1]
    low = lb + slack < inscribed
    first_low = np.where(low.any(axis=1), np.argmax(low, axis=1), n)
    before = np.arange(n)[None, :] < first_low[:, None]
    sure = (lb >= need) & before
    maybe = (lb + slack >= need) & before & ~sure
    first_sure = np.where(sure.any(axis=1), np.argmax(sure, axis=1), n)
    maybe &= np.arange(n)[None, :] < first_sure[:, None]
    k = EXACT_ENDS
    idx = np.full((len(lb), k + 1), -1, dtype=np.int64)
    order = np.argsort(~maybe, axis=1, kind="stable")[:, :k]
    got = np.take_along_axis(maybe, order, axis=1)
    idx[:, :k] = np.where(got, order, -1)
    idx[:, k] = np.where(first_sure < n, first_sure, -1)
    return first_low, idx


def _pick_ends(
    field: ClearanceField, pts: NDArray[np.float64], idx: NDArray[np.int64], need: float
) -> NDArray[np.int64]:
    """Per row, the first index of ``idx`` whose point of ``pts`` (rows, samples, 2) is
    exactly ``need`` clear; -1 where none is."""
    rows, cols = np.nonzero(idx[:, :-1] >= 0)
    ok = np.zeros(idx.shape, dtype=bool)
    ok[:, -1] = idx[:, -1] >= 0
    if len(rows):
        ok[rows, cols] = field.clear(pts[rows, idx[rows, cols]], need)
    first = np.argmax(ok, axis=1)
    return np.where(ok.any(axis=1), idx[np.arange(len(idx)), first], -1)


def _on_lines(
    field: ClearanceField,
    base: NDArray[np.float64],
    u: NDArray[np.float64],
    ts: NDArray[np.float64],
    slack: float,
    fp: Footprint,
) -> tuple[NDArray[np.int64], list[tuple[int, NDArray[np.float64], NDArray[np.float64]]]]:
    """The lines ``base[r] + t u[r]`` (``t`` in ``ts``, 0 in the middle): for each, how far
    (in samples) its centre line keeps ``inscribed`` the shorter way from ``base``, and the
    segments ``(r, P, Q)`` between the nearest exactly ``turning``-clear points either side
    with the centre line kept on the way."""
    mid = len(ts) // 2
    pts = base[:, None, :] + ts[None, :, None] * u[:, None, :]
    lb = field.bound(pts.reshape(-1, 2)).reshape(len(u), len(ts))
    fwd_low, fwd_idx = _ends(lb[:, mid:], slack, fp.inscribed, fp.turning)
    back_low, back_idx = _ends(lb[:, : mid + 1][:, ::-1], slack, fp.inscribed, fp.turning)
    sel = np.flatnonzero((fwd_idx.max(axis=1) >= 0) & (back_idx.max(axis=1) >= 0))
    out = []
    if len(sel):
        fwd = _pick_ends(field, pts[sel, mid:], fwd_idx[sel], fp.turning)
        back = _pick_ends(field, pts[sel, : mid + 1][:, ::-1], back_idx[sel], fp.turning)
        for r, f, b in zip(sel, fwd, back, strict=True):
            if f >= 0 and b >= 0:
                out.append((int(r), pts[r, mid - b], pts[r, mid + f]))
    return np.minimum(fwd_low, back_low), out


def candidates(
    graph: Graph, pivots: NDArray[np.float64], reach: float
) -> list[tuple[NDArray[np.float64], NDArray[np.float64]]]:
    """Segments ``(P, Q)`` through the pivots, or on lines beside them, whose samples keep
    ``inscribed`` and whose ends are ``turning`` clear (module docstring).

    A pivot sits where the passage is clearest, but the band of centre lines whose ends can
    turn may lie to one side of it (a passage beside a wall, opening wider on one side); so
    along each axis of the passage (no wall within ``G`` of the pivot's line) that found no
    segment, parallel lines to either side are searched too: evenly spaced out to the
    pivot's clearance less ``inscribed``, a lattice step apart or less (at most
    :data:`MAX_OFFSETS` each side). Ends are decided exactly where the cheap bound cannot."""
    p = graph.problem
    fp = p.footprint
    assert fp is not None
    field = p.field()
    step = field.lattice_step if field.lattice is not None else 0.25 * p.grid
    step = min(step, 0.25 * p.grid)
    slack = math.sqrt(2.0) * step if field.lattice is not None else 0.0  # bound's shortfall
    theta = math.pi * np.arange(RAY_DIRECTIONS) / RAY_DIRECTIONS
    u = np.column_stack((np.cos(theta), np.sin(theta)))
    normal = np.column_stack((-u[:, 1], u[:, 0]))
    ts = np.arange(-math.ceil(reach / step), math.ceil(reach / step) + 1) * step
    near = max(1, math.ceil(p.grid / step))
    out = []
    for c in pivots:
        keep, found = _on_lines(field, np.repeat(c[None, :], len(u), axis=0), u, ts, slack, fp)
        out.extend((a, b) for _, a, b in found)
        rows = np.flatnonzero(keep > near)  # the passage's axes through the pivot
        rows = np.setdiff1d(rows, [r for r, _, _ in found])
        spare = float(field.bound(c[None, :])[0]) + slack - fp.inscribed  # at most this
        k = min(MAX_OFFSETS, max(0, math.ceil(spare / step)))
        for o in spare / max(k, 1) * np.concatenate((np.arange(1, k + 1), -np.arange(1, k + 1))):
            if not len(rows):
                break
            _, found = _on_lines(field, c[None, :] + o * normal[rows], u[rows], ts, slack, fp)
            out.extend((a, b) for _, a, b in found)
            rows = np.delete(rows, [r for r, _, _ in found])
    return out
