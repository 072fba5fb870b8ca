"""Why no route joins start and goal once the robot's body is in the graph: the widest
passage between them, measured on the nodes' clearance (:class:`planner.body.footprint.BodyRules`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

#: How the no-path reason starts when a point robot would pass where the body does not.
DOES_NOT_FIT = "the robot does not fit through"
#: What it adds when the widest passage is wide enough for the body.
WIDE_ENOUGH = "wide enough, but no route of grid nodes runs straight through it"


def widest_passage(
    clearance: NDArray[np.float32],
    free: NDArray[np.bool_],
    shape: tuple[int, int],
    start: int,
    goal: int,
) -> float | None:
    """Clearance (m) of the best bottleneck between two nodes, or None when they are not
    joined even for a point robot.

    The largest ``c`` such that ``start`` and ``goal`` are joined through 8-connected
    ``free`` nodes of clearance at least ``c`` (bisection on connected components; the edges'
    own rules are not applied, so it is an upper estimate): a passage about ``2 c`` wide.
    """
    from scipy import ndimage

    grid = free.reshape(shape)
    eight = np.ones((3, 3), dtype=bool)

    def joined(c: float) -> bool:
        mask = grid & (clearance.reshape(shape) >= c)
        if not (mask.flat[start] and mask.flat[goal]):
            return False
        labels, _ = ndimage.label(mask, structure=eight)
        return bool(labels.flat[start] == labels.flat[goal])

    if not joined(0.0):
        return None
    lo, hi = 0.0, float(min(clearance[start], clearance[goal]))
    if joined(hi):
        return hi
    for _ in range(20):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if joined(mid) else (lo, mid)
        if hi - lo < 1e-3:
            break
    return lo


def unreachable_reason(graph: Any, plain: str) -> str:
    """Why no route joins start and goal when the body is in the graph: the robot does not fit
    (with the widest passage on the way) where a point robot would pass; else ``plain``."""
    p, body = graph.problem, graph.body
    fp = p.footprint
    if body is None or fp is None:
        return plain
    free = ~p.blocked.reshape(-1)
    c = widest_passage(body.clearance, free, (p.ny, p.nx), graph.start, graph.goal)
    if c is None:
        return plain
    out = (
        f"{DOES_NOT_FIT}: driving straight it needs passages at least "
        f"{2 * fp.inscribed:.2f} m wide (robot.width {fp.width:g} m + 2 x robot.clearance "
        f"{fp.margin:g} m) and {2 * fp.turning:.2f} m to turn in place, and the widest passage "
        f"between start and goal is about {2 * c:.2f} m"
    )
    if c >= fp.inscribed:
        out += f" ({WIDE_ENOUGH} at map.grid = {p.grid:g} m: a finer grid may find one)"
    if len(p.threats):
        out += "; the threats (map.safety_radius, planner.r_critical) may cut routes too"
    return out
