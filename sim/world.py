"""Static geometry of the simulated world: threat posts, merged occupancy boxes, walls.

A blocked occupancy cell is the square of side ``grid`` centred on its centre (a map cell, at
the map's own resolution); runs of
blocked cells are merged greedily into rectangles (each row into maximal runs, then a run
grows upwards while the row above holds the identical run), so a 256 x 256 map needs a few
thousand shapes instead of tens of thousands.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pymunk
from numpy.typing import NDArray

#: Collision types of the shapes in the space.
ROBOT, POST, BOX, WALL = 1, 2, 3, 4


@dataclass(frozen=True)
class WorldGeometry:
    """Static obstacles in metres.

    Attributes
    ----------
    posts : numpy.ndarray, shape (P, 2)
        Threat-post centres.
    post_radius : float
        Radius of every post, metres.
    boxes : numpy.ndarray, shape (K, 4)
        Merged blocked rectangles ``(x0, y0, x1, y1)``.
    extent : tuple of float
        ``(xmin, ymin, xmax, ymax)`` inside the walls.
    """

    posts: NDArray[np.float64]
    post_radius: float
    boxes: NDArray[np.float64]
    extent: tuple[float, float, float, float]


def merge_cells(blocked: NDArray[np.bool_]) -> NDArray[np.int64]:
    """Merge blocked cells into rectangles.

    Parameters
    ----------
    blocked : numpy.ndarray of bool, shape (ny, nx)
        Row 0 at the bottom.

    Returns
    -------
    numpy.ndarray of int, shape (K, 4)
        ``(c0, r0, c1, r1)`` inclusive cell ranges; together they cover exactly the blocked
        cells, without overlap.
    """
    b = np.asarray(blocked, dtype=bool)
    open_runs: dict[tuple[int, int], int] = {}  # (c0, c1) -> first row
    rects: list[tuple[int, int, int, int]] = []
    for r in range(b.shape[0] + 1):
        runs: set[tuple[int, int]] = set()
        if r < b.shape[0]:
            row = np.concatenate(([False], b[r], [False])).astype(np.int8)
            d = np.diff(row)
            starts, ends = np.flatnonzero(d == 1), np.flatnonzero(d == -1) - 1
            runs = {(int(s), int(e)) for s, e in zip(starts, ends, strict=True)}
        for key in [k for k in open_runs if k not in runs]:
            rects.append((key[0], open_runs.pop(key), key[1], r - 1))
        for key in runs:
            open_runs.setdefault(key, r)
    return np.array(sorted(rects), dtype=np.int64).reshape(-1, 4)


def world_geometry(
    grid: float,
    origin: tuple[float, float],
    shape: tuple[int, int],
    posts: NDArray[np.float64],
    post_radius: float,
    blocked: NDArray[np.bool_] | None,
    extent: tuple[float, float, float, float] | None = None,
) -> WorldGeometry:
    """The obstacles of a map.

    Parameters
    ----------
    grid : float
        Node spacing in metres.
    origin : tuple of float
        Coordinates of node (0, 0), metres.
    shape : tuple of int
        ``(ny, nx)`` nodes.
    posts : numpy.ndarray, shape (P, 2)
        Threat points, metres.
    post_radius : float
        Post radius, metres.
    blocked : numpy.ndarray of bool or None
        Occupancy mask ``(ny, nx)``.
    extent : tuple of float, optional
        ``(xmin, ymin, xmax, ymax)`` of the walls, m; default: enclosing every cell square,
        half a cell beyond the outer cell centres.

    Returns
    -------
    WorldGeometry
    """
    ny, nx = shape
    ox, oy = origin
    h = 0.5 * grid
    if extent is None:
        extent = (ox - h, oy - h, ox + (nx - 1) * grid + h, oy + (ny - 1) * grid + h)
    cells = merge_cells(blocked) if blocked is not None else np.zeros((0, 4), dtype=np.int64)
    boxes = np.column_stack(
        (
            ox + cells[:, 0] * grid - h,
            oy + cells[:, 1] * grid - h,
            ox + cells[:, 2] * grid + h,
            oy + cells[:, 3] * grid + h,
        )
    ).reshape(-1, 4)
    return WorldGeometry(
        posts=np.asarray(posts, dtype=float).reshape(-1, 2),
        post_radius=float(post_radius),
        boxes=boxes.astype(float),
        extent=extent,
    )


def add_static(space: pymunk.Space, geom: WorldGeometry, wall_thickness: float = 0.5) -> int:
    """Add posts, boxes and walls to ``space`` as static shapes; returns the shape count."""
    body = space.static_body
    shapes: list[pymunk.Shape] = []
    for x, y in geom.posts:
        s = pymunk.Circle(body, geom.post_radius, (float(x), float(y)))
        s.collision_type = POST
        shapes.append(s)
    for x0, y0, x1, y1 in geom.boxes:
        s = pymunk.Poly(body, [(x0, y0), (x1, y0), (x1, y1), (x0, y1)])
        s.collision_type = BOX
        shapes.append(s)
    x0, y0, x1, y1 = geom.extent
    t = wall_thickness
    for bx in (
        (x0 - t, y0 - t, x1 + t, y0),
        (x0 - t, y1, x1 + t, y1 + t),
        (x0 - t, y0, x0, y1),
        (x1, y0, x1 + t, y1),
    ):
        a0, b0, a1, b1 = bx
        s = pymunk.Poly(body, [(a0, b0), (a1, b0), (a1, b1), (a0, b1)])
        s.collision_type = WALL
        shapes.append(s)
    for s in shapes:
        s.friction = 0.5
        s.elasticity = 0.0
    space.add(*shapes)
    return len(shapes)
