"""Compiled per-edge geometry for :func:`planner.graph.build_graph`.

The same closed form as :func:`planner.cost.segment_threat`, operation for operation, so the
two agree to rounding (tested to 1e-12 relative), plus the clearance of each segment from the
nearest threat.  One pass over (edge, threat) pairs instead of a dozen numpy temporaries per
threat: a 512 x 512 map with 30 threats builds in well under a second.
"""

from __future__ import annotations

import numpy as np
from antpath.planner.cost import ON_LINE  # the same on-line test as segment_threat
from numba import prange

from antpath._numba import njit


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
            tx = threats[t, 0]
            ty = threats[t, 1]
            # clearance (planner.cost.point_segment_distance)
            f = ((tx - ax) * dx + (ty - ay) * dy) / dd
            if np.isnan(f):
                f = 0.0
            f = min(max(f, 0.0), 1.0)
            ex = ax + f * dx - tx
            ey = ay + f * dy - ty
            dist2 = ex * ex + ey * ey
            if dist2 < best:
                best = dist2
            if length <= 0.0:
                continue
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
                val = (s1 / (s1 * s1 + a2) - s0 / (s0 * s0 + a2)) / (2.0 * a2) + datan / (
                    2.0 * a2 * aa
                )
            acc += val
        out[i] = acc
        clear[i] = np.sqrt(best)
    return out, clear
