"""Compiled per-edge geometry for :func:`planner.graph.build.build_graph`.

The same closed form as :func:`planner.cost.segment_threat`, operation for operation, so the
two agree to rounding (tested to 1e-12 relative), plus the clearance of each segment from the
nearest threat.  One pass over (edge, threat) pairs instead of a dozen numpy temporaries per
threat: a 512 x 512 map with 30 threats builds in well under a second.
"""

from __future__ import annotations

import numpy as np

from antpath._numba import njit, prange
from antpath.planner.cost import ON_LINE  # the same on-line test as segment_threat


@njit(cache=True, inline="always", error_model="numpy")
def _pair(ax, ay, dx, dy, dd, length, ux, uy, tx, ty):  # pragma: no cover - compiled
    """Squared clearance and threat integral of one (segment, threat) pair."""
    # clearance (planner.cost.point_segment_distance)
    f = ((tx - ax) * dx + (ty - ay) * dy) / dd
    if np.isnan(f):
        f = 0.0
    f = min(max(f, 0.0), 1.0)
    ex = ax + f * dx - tx
    ey = ay + f * dy - ty
    dist2 = ex * ex + ey * ey
    if length <= 0.0:
        return dist2, 0.0
    # threat integral (planner.cost.segment_threat)
    rx = ax - tx
    ry = ay - ty
    s0 = rx * ux + ry * uy
    s1 = s0 + length
    aa = abs(rx * uy - ry * ux)
    a2 = aa * aa
    if a2 + s0 * s1 < 0.0:
        datan = np.arctan(s1 / aa) - np.arctan(s0 / aa)
    else:
        datan = np.arctan2((s1 - s0) * aa, a2 + s0 * s1)
    scale = max(abs(s0), abs(s1))
    if aa <= ON_LINE * max(scale, 1e-300):
        if s0 <= 0.0 and s1 >= 0.0:
            val = np.inf
        else:
            sg = np.sign(s1)
            val = abs(sg / (3.0 * abs(s0) ** 3) - sg / (3.0 * abs(s1) ** 3))
    else:
        val = (s1 / (s1 * s1 + a2) - s0 / (s0 * s0 + a2)) / (2.0 * a2) + datan / (2.0 * a2 * aa)
    return dist2, val


@njit(cache=True, inline="always", error_model="numpy")
def _segment(a, b, threats, i, out, clear):  # pragma: no cover - compiled
    """Fill ``out[i]`` and ``clear[i]`` for segment ``i`` (threats summed in order)."""
    ax = a[i, 0]
    ay = a[i, 1]
    dx = b[i, 0] - ax
    dy = b[i, 1] - ay
    length = np.hypot(dx, dy)
    safe_len = length if length > 0.0 else 1.0
    ux = dx / safe_len
    uy = dy / safe_len
    dd = dx * dx + dy * dy
    acc = 0.0
    best = np.inf
    for t in range(threats.shape[0]):
        dist2, val = _pair(ax, ay, dx, dy, dd, length, ux, uy, threats[t, 0], threats[t, 1])
        if dist2 < best:
            best = dist2
        acc += val
    out[i] = acc
    clear[i] = np.sqrt(best)


@njit(cache=True, parallel=True, error_model="numpy")
def edge_geometry(a, b, threats):  # pragma: no cover - compiled
    """Threat integral (m^-3) and clearance (m) of segments ``a[i] -> b[i]``.

    Parameters
    ----------
    a, b : (m, 2) float64 arrays of segment end points in metres.
    threats : (B, 2) float64 array of threat points in metres.

    Returns
    -------
    threat : (m,) sum over threats of the exact integral of 1/d^4 along the segment.
    clear : (m,) distance from the segment to the nearest threat (inf without threats).
    """
    m = a.shape[0]
    out = np.zeros(m)
    clear = np.full(m, np.inf)
    for i in prange(m):
        _segment(a, b, threats, i, out, clear)
    return out, clear


@njit(cache=True, error_model="numpy")
def edge_geometry_serial(a, b, threats):  # pragma: no cover - compiled
    """:func:`edge_geometry` on one thread, bit for bit the same results.

    For small or one-threat updates (:mod:`planner.replan`): on a loaded machine waking the
    parallel thread pool costs tens of milliseconds, more than the work itself.
    """
    m = a.shape[0]
    out = np.zeros(m)
    clear = np.full(m, np.inf)
    for i in range(m):
        _segment(a, b, threats, i, out, clear)
    return out, clear


@njit(cache=True, error_model="numpy")
def add_threat_inplace(
    xy, eps, usable, nbr, length, threat, cost, tx, ty, safety, r_critical, weight
):  # pragma: no cover - compiled
    """Add one threat at ``(tx, ty)`` to a graph's arrays in place (see ``planner.replan``).

    The node threat and each edge's integral gain the new threat's term with the operations
    of ``planner.cost.node_threat`` and :func:`edge_geometry` (so the arrays equal a rebuild
    bit for bit); nodes now inside ``safety`` or below ``r_critical`` become unusable, and
    edges touching them, passing within ``safety`` or through the threat are removed (both
    directions). Costs of the changed edges follow ``planner.cost.edge_cost``.
    """
    n = nbr.shape[0]
    for v in range(n):
        dx = xy[v, 0] - tx
        dy = xy[v, 1] - ty
        d2 = dx**2 + dy**2
        eps[v] += 1.0 / (d2 * d2)
        eta = 1.0 / eps[v] if eps[v] > 0.0 else np.inf
        if eta < r_critical:
            usable[v] = False
        if safety > 0.0 and np.hypot(dx, dy) < safety:
            usable[v] = False
    for v in range(n):
        for k in range(4):
            j = nbr[v, k]
            if j < 0:
                continue
            kr = k + 4
            keep = usable[v] and usable[j]
            if keep:
                ax = xy[v, 0]
                ay = xy[v, 1]
                ddx = xy[j, 0] - ax
                ddy = xy[j, 1] - ay
                seg = np.hypot(ddx, ddy)
                safe_len = seg if seg > 0.0 else 1.0
                dist2, val = _pair(
                    ax, ay, ddx, ddy, ddx * ddx + ddy * ddy, seg, ddx / safe_len,
                    ddy / safe_len, tx, ty,
                )  # fmt: skip
                if not np.isfinite(val) or (safety > 0.0 and np.sqrt(dist2) < safety):
                    keep = False
                else:
                    t = threat[v, k] + val
                    c = (weight * t if weight > 0.0 else 0.0) + (
                        (1.0 - weight) * length[v, k] if weight < 1.0 else 0.0
                    )
                    threat[v, k] = t
                    threat[j, kr] = t
                    cost[v, k] = c
                    cost[j, kr] = c
            if not keep:
                for side in range(2):
                    a = v if side == 0 else j
                    d = k if side == 0 else kr
                    nbr[a, d] = -1
                    length[a, d] = np.inf
                    threat[a, d] = np.inf
                    cost[a, d] = np.inf
