"""Where a straight through a narrow passage may run: lines searched through a stretch's
points, ended where the body can turn in place.

Used by :mod:`planner.smoothing.passages`. Lines through a few *pivots* (points of the
stretch, each moved to the clearest point within ``G / sqrt(2)``: :func:`centred`) are
marched in :data:`RAY_DIRECTIONS` directions at the clearance field's lattice step (at most
``G / 4``), on its cheap lower bound (within a lattice diagonal of the truth); a line is a
candidate where, on that bound, its centre line is not surely short of ``inscribed`` between
a point where the body can turn in place (``turning`` clear) on one side of the pivot and
one on the other (:func:`candidates`). The caller checks candidates exactly
(:meth:`planner.smoothing.free_space.FreeSpace.segment_ok`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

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
#: Samples per line marched at once (most lines meet a wall within a few).
CHUNK = 32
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


@dataclass(frozen=True)
class _Search:
    """What every line of one search is marched with: the field and the body, the marching
    ``step`` (m), the samples ``n`` each way (the reach), ``near`` (samples within ``G``) and
    the bound's ``slack`` (m)."""

    field: ClearanceField
    fp: Footprint
    step: float
    n: int
    near: int
    slack: float


def _march(
    search: _Search, base: NDArray[np.float64], u: NDArray[np.float64]
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Half lines ``base[r] + k step u[r]`` (``k = 0 .. n``), marched outward in chunks of
    :data:`CHUNK` samples on the field's lower bound, each only until it is decided.

    Per line: the first ``k`` where the centre line surely falls short of ``inscribed``
    (``n + 1`` if none is), known at least up to ``near``; and up to :data:`EXACT_ENDS` + 1
    ``k`` before it where the point may be ``turning`` clear, nearest first (-1 padded; the
    last is surely clear, the others need the exact check).
    """
    field, fp, step, n, near, slack = (search.field, search.fp, search.step, search.n,
                                       search.near, search.slack)  # fmt: skip
    lines = len(u)
    first_low = np.full(lines, n + 1, dtype=np.int64)
    idx = np.full((lines, EXACT_ENDS + 1), -1, dtype=np.int64)
    maybes = np.zeros(lines, dtype=np.int64)
    alive = np.arange(lines)
    for k0 in range(0, n + 1, CHUNK):
        if not len(alive):
            break
        ks = np.arange(k0, min(k0 + CHUNK, n + 1))
        pts = base[alive, None, :] + (ks * step)[None, :, None] * u[alive, None, :]
        lb = field.bound(pts.reshape(-1, 2)).reshape(len(alive), len(ks))
        low = lb + slack < fp.inscribed
        ended = idx[alive, -1] >= 0  # an end found earlier: only looking for low up to near
        sure = (lb >= fp.turning) & ~ended[:, None]
        maybe = (lb + slack >= fp.turning) & ~sure & ~ended[:, None]
        big = len(ks)
        at_low = np.where(low.any(axis=1), np.argmax(low, axis=1), big)
        at_sure = np.where(sure.any(axis=1), np.argmax(sure, axis=1), big)
        maybe &= np.arange(big)[None, :] < np.minimum(at_low, at_sure)[:, None]
        for i in np.flatnonzero(maybe.any(axis=1)):
            r = alive[i]
            got = ks[np.flatnonzero(maybe[i])][: EXACT_ENDS - maybes[r]]
            idx[r, maybes[r] : maybes[r] + len(got)] = got
            maybes[r] += len(got)
        hit_sure = at_sure < at_low
        idx[alive[hit_sure], -1] = ks[at_sure[hit_sure]]
        hit_low = at_low < big
        first_low[alive[hit_low]] = ks[at_low[hit_low]]
        done = hit_low | ((idx[alive, -1] >= 0) & (ks[-1] >= near))
        alive = alive[~done]
    return first_low, idx


def _pick_ends(
    search: _Search, base: NDArray[np.float64], u: NDArray[np.float64], idx: NDArray[np.int64]
) -> NDArray[np.int64]:
    """Per row, the first ``k`` of ``idx`` whose point ``base + k step u`` (m) is exactly
    ``turning`` clear; -1 where none is."""
    rows, cols = np.nonzero(idx[:, :-1] >= 0)
    ok = np.zeros(idx.shape, dtype=bool)
    ok[:, -1] = idx[:, -1] >= 0
    if len(rows):
        k = idx[rows, cols]
        pts = base[rows] + (k * search.step)[:, None] * u[rows]
        ok[rows, cols] = search.field.clear(pts, search.fp.turning)
    first = np.argmax(ok, axis=1)
    return np.where(ok.any(axis=1), idx[np.arange(len(idx)), first], -1)


def _on_lines(
    search: _Search, base: NDArray[np.float64], u: NDArray[np.float64]
) -> tuple[NDArray[np.int64], list[tuple[int, NDArray[np.float64], NDArray[np.float64]]]]:
    """The lines ``base[r] + k step u[r]`` (``|k| <= n``): for each, how far (in samples)
    its centre line keeps ``inscribed`` the shorter way from ``base`` (exact up to
    ``near``), and the segments ``(r, P, Q)`` between the nearest exactly ``turning``-clear
    points either side with the centre line kept on the way."""
    step = search.step
    fwd_low, fwd_idx = _march(search, base, u)
    back_low, back_idx = _march(search, base, -u)
    sel = np.flatnonzero((fwd_idx.max(axis=1) >= 0) & (back_idx.max(axis=1) >= 0))
    out = []
    if len(sel):
        fwd = _pick_ends(search, base[sel], u[sel], fwd_idx[sel])
        back = _pick_ends(search, base[sel], -u[sel], back_idx[sel])
        for i, f, b in zip(sel, fwd, back, strict=True):
            if f >= 0 and b >= 0:
                out.append((int(i), base[i] + (b * step) * -u[i], base[i] + (f * step) * u[i]))
    return np.minimum(fwd_low, back_low), out


def candidates(
    graph: Graph, pivots: NDArray[np.float64], reach: float
) -> list[tuple[NDArray[np.float64], NDArray[np.float64]]]:
    """Candidate segments ``(P, Q)`` (m) through the pivots (m), or on lines beside them, at
    most ``reach`` m from a pivot either way (module docstring).

    A pivot sits where the passage is clearest, but the band of centre lines whose ends can
    turn may lie to one side of it (a passage beside a wall, opening wider on one side); so
    along each axis of the passage (a direction whose line through the pivot is not surely
    short of ``inscribed`` within ``G`` either way) that found no segment, parallel lines to
    either side are searched too: evenly spaced out to the pivot's clearance less
    ``inscribed``, at most :data:`MAX_OFFSETS` each side (a lattice step apart, or more where
    that cap applies). An end is the nearest sample that is ``turning`` clear, decided exactly
    for the :data:`EXACT_ENDS` nearest samples the cheap bound cannot decide."""
    p = graph.problem
    fp = p.footprint
    assert fp is not None
    field = p.field()
    step = field.lattice_step if field.lattice is not None else 0.25 * p.grid
    step = min(step, 0.25 * p.grid)
    # the bound's shortfall: up to a lattice diagonal (not the marching step's)
    slack = math.sqrt(2.0) * field.lattice_step if field.lattice is not None else 0.0
    theta = math.pi * np.arange(RAY_DIRECTIONS) / RAY_DIRECTIONS
    u = np.column_stack((np.cos(theta), np.sin(theta)))
    normal = np.column_stack((-u[:, 1], u[:, 0]))
    search = _Search(field, fp, step, math.ceil(reach / step), max(1, math.ceil(p.grid / step)),
                     slack)  # fmt: skip
    out = []
    for c in pivots:
        keep, found = _on_lines(search, np.repeat(c[None, :], len(u), axis=0), u)
        out.extend((a, b) for _, a, b in found)
        rows = np.flatnonzero(keep > search.near)  # the passage's axes through the pivot
        rows = np.setdiff1d(rows, [r for r, _, _ in found])
        spare = float(field.bound(c[None, :])[0]) + slack - fp.inscribed  # at most this
        k = min(MAX_OFFSETS, max(0, math.ceil(spare / step)))
        for o in spare / max(k, 1) * np.concatenate((np.arange(1, k + 1), -np.arange(1, k + 1))):
            if not len(rows):
                break
            base = c[None, :] + o * normal[rows]
            _, found = _on_lines(search, base, u[rows])
            out.extend((a, b) for _, a, b in found)
            rows = np.delete(rows, [r for r, _, _ in found])
    return out
