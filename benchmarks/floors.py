"""Seeded realistic floors in ROS map_server format, with queries, for the robot-body benchmark.

Run ``python benchmarks/floors.py OUT_DIR [--seeds 0-4 | --seeds 100,101]``: writes, for each
map seed, three floors (``office_<seed>``, ``warehouse_<seed>``, ``cluttered_<seed>``) as
``<name>.yaml`` + ``<name>.pgm`` and one ``manifest.json`` listing every map (its type, seed,
size, resolution, doors and gaps) and its queries (start, goal, kind).

**Seeds.** Map seeds 0-4 are the TUNING set: look at them, tune against them. Map seeds 100 and
up are the HELD-OUT set: they are never used to choose a parameter, a default or a threshold
of antpath (or of this generator); they are run once, to report. ``TUNING_SEEDS`` and
``HELD_OUT_SEEDS`` name them.

The maps (0.02-0.05 m per pixel, sizes 8 x 8 m to 30 x 20 m, whole metres so that every ``G``
in {resolution, 0.1, 0.2, 0.25} m divides them):

* **office** (:func:`office`): a corridor across the floor with rooms on both sides; walls
  0.1-0.2 m thick; one door per room from the corridor, 0.5-2.0 m wide, except one or two
  rooms whose only door is a slot 0.3-0.45 m wide (narrower than the robot needs:
  ``width + 2 * clearance`` = 0.5 m by default); some rooms joined by an inner door; a desk in
  most rooms.
* **warehouse** (:func:`warehouse`): a 3 m loading aisle along the west wall with building
  columns, rack rows (solid blocks 0.8-1.2 m deep) with aisles 0.45-3 m wide between them, a
  cross aisle through some rows, and a walled cage in the loading aisle whose gate is a slot
  0.3-0.45 m wide.
* **cluttered** (:func:`cluttered`): a room with furniture-like rectangles (some rotated),
  small posts (chair legs, plant pots), a patch of unknown cells and a closet whose opening
  is 0.3-0.45 m wide.

Pixels: 0 occupied, 254 free, 205 unknown (as map_server saves them); ``origin`` is the
lower-left corner of the lower-left pixel, ``[0, 0, 0]``. Queries (metres): ``free``
(start and goal where the robot turns in place, with room for the snapping of a 0.25 m grid),
``narrow`` (the goal in a room / cage / closet behind a slot), ``in_wall`` (the start inside a
wall or rack), ``near_wall`` (the start 0.1 m from a wall: the body overlaps it) and
``goal_narrow`` (the goal in an aisle too narrow to turn in). What antpath should do is for the
benchmark's oracle to decide from the map (``benchmarks/bench_floors.py``); the kinds only say
why a query is there. Everything is a function of the seed (a :class:`numpy.random.Generator`
seeded with ``[seed, type]``, no global state).
"""

from __future__ import annotations

import argparse
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

TUNING_SEEDS = tuple(range(5))
HELD_OUT_SEEDS = tuple(range(100, 120))
TYPES = ("office", "warehouse", "cluttered")
#: The default robot (antpath's ``robot.length``, ``robot.width``, ``robot.clearance``), m:
#: used only to place query points where the robot can (or cannot) turn.
ROBOT_LENGTH, ROBOT_WIDTH, ROBOT_CLEARANCE = 0.5, 0.4, 0.05
#: Clearance a turn in place needs, m (half-diagonal + margin).
TURNING = 0.5 * math.hypot(ROBOT_LENGTH, ROBOT_WIDTH) + ROBOT_CLEARANCE
#: Clearance a query point gets: the turning disc, the snap of a 0.25 m grid, a margin.
QUERY_CLEARANCE = TURNING + 0.25 * math.sqrt(0.5) + 0.06
#: Most cells of one map (so that planning at G = resolution stays quick).
MAX_CELLS = 250_000
FREE, OCCUPIED, UNKNOWN = 0, 1, 2
PIXEL = {FREE: 254, OCCUPIED: 0, UNKNOWN: 205}


@dataclass
class Floor:
    """A generated floor: ``cells[r, c]`` (row 0 = bottom) is FREE, OCCUPIED or UNKNOWN."""

    name: str
    kind: str
    seed: int
    resolution: float
    cells: NDArray[np.uint8]
    wall: float
    doors: list[dict[str, Any]] = field(default_factory=list)
    queries: list[dict[str, Any]] = field(default_factory=list)
    notes: dict[str, Any] = field(default_factory=dict)

    @property
    def size(self) -> tuple[float, float]:
        h, w = self.cells.shape
        return round(w * self.resolution, 6), round(h * self.resolution, 6)


class _Canvas:
    """Metric drawing on a cell grid (row 0 = bottom); boxes snap to cell edges."""

    def __init__(self, width: float, height: float, res: float) -> None:
        self.res = res
        self.cells = np.zeros((round(height / res), round(width / res)), dtype=np.uint8)

    def q(self, v: float) -> float:
        """``v`` rounded to a whole number of cells (at least one), m."""
        return max(1, round(v / self.res)) * self.res

    def between(self, rng: np.random.Generator, lo: float, hi: float) -> float:
        """A random whole number of cells whose width is in ``[lo, hi]`` (m)."""
        k0, k1 = math.ceil(lo / self.res - 1e-9), math.floor(hi / self.res + 1e-9)
        return int(rng.integers(k0, max(k0, k1) + 1)) * self.res

    def box(self, x0: float, y0: float, x1: float, y1: float, val: int = OCCUPIED) -> None:
        h, w = self.cells.shape
        c0, c1 = sorted((round(x0 / self.res), round(x1 / self.res)))
        r0, r1 = sorted((round(y0 / self.res), round(y1 / self.res)))
        self.cells[max(r0, 0) : min(r1, h), max(c0, 0) : min(c1, w)] = val

    def rotated_mask(
        self, cx: float, cy: float, length: float, width: float, ang: float, cells: int = 1
    ) -> tuple[tuple[slice, slice], NDArray[np.bool_]]:
        """The window round a rectangle rotated by ``ang`` (rad) about its centre (m), its
        half-diagonal plus ``cells`` cells wide, and the mask of the window's cells whose
        centres are inside the rectangle."""
        h, w = self.cells.shape
        reach = 0.5 * math.hypot(length, width) + cells * self.res
        c0, c1 = max(0, int((cx - reach) / self.res)), min(w, int((cx + reach) / self.res) + 1)
        r0, r1 = max(0, int((cy - reach) / self.res)), min(h, int((cy + reach) / self.res) + 1)
        xs = (np.arange(c0, c1) + 0.5) * self.res - cx
        ys = (np.arange(r0, r1) + 0.5) * self.res - cy
        gx, gy = np.meshgrid(xs, ys)
        u = gx * math.cos(ang) + gy * math.sin(ang)
        v = -gx * math.sin(ang) + gy * math.cos(ang)
        inside = (np.abs(u) <= 0.5 * length) & (np.abs(v) <= 0.5 * width)
        return (slice(r0, r1), slice(c0, c1)), inside

    def rotated(self, cx: float, cy: float, length: float, width: float, ang: float) -> None:
        """Cells whose centres are inside a rectangle rotated by ``ang`` (rad) about its centre."""
        window, inside = self.rotated_mask(cx, cy, length, width, ang)
        self.cells[window][inside] = OCCUPIED

    def disc(self, cx: float, cy: float, radius: float) -> None:
        """Cells whose centres are within ``radius`` of the point (at least the cell under it)."""
        h, w = self.cells.shape
        r = radius + self.res
        c0, c1 = max(0, int((cx - r) / self.res)), min(w, int((cx + r) / self.res) + 1)
        r0, r1 = max(0, int((cy - r) / self.res)), min(h, int((cy + r) / self.res) + 1)
        xs = (np.arange(c0, c1) + 0.5) * self.res - cx
        ys = (np.arange(r0, r1) + 0.5) * self.res - cy
        gx, gy = np.meshgrid(xs, ys)
        self.cells[r0:r1, c0:c1][np.hypot(gx, gy) <= radius] = OCCUPIED
        self.cells[min(int(cy / self.res), h - 1), min(int(cx / self.res), w - 1)] = OCCUPIED

    def perimeter(self, t: float) -> None:
        h, w = self.cells.shape
        width, height = w * self.res, h * self.res
        self.box(0, 0, width, t)
        self.box(0, height - t, width, height)
        self.box(0, 0, t, height)
        self.box(width - t, 0, width, height)


def clearance(cells: NDArray[np.uint8], res: float) -> NDArray[np.float64]:
    """Distance from each cell centre to the nearest occupied or unknown cell, or to the map's
    edge, minus half a cell (m; <= 0 on blocked cells): the exact Euclidean distance transform
    (:func:`scipy.ndimage.distance_transform_edt`) at the map's resolution."""
    free = np.pad(cells == FREE, 1, constant_values=False)
    return ndimage.distance_transform_edt(free, sampling=res)[1:-1, 1:-1] - 0.5 * res


def _pick(
    rng: np.random.Generator,
    clear: NDArray[np.float64],
    res: float,
    region: tuple[float, float, float, float],
    need: float = QUERY_CLEARANCE,
) -> list[float] | None:
    """A random cell centre in ``region`` (x0, y0, x1, y1, m) at least ``need`` clear."""
    h, w = clear.shape
    x0, y0, x1, y1 = region
    c0, c1 = max(0, math.ceil(x0 / res)), min(w, math.floor(x1 / res))
    r0, r1 = max(0, math.ceil(y0 / res)), min(h, math.floor(y1 / res))
    if c1 <= c0 or r1 <= r0:
        return None
    rr, cc = np.nonzero(clear[r0:r1, c0:c1] >= need)
    if not len(rr):
        return None
    k = int(rng.integers(len(rr)))
    return [round((c0 + cc[k] + 0.5) * res, 4), round((r0 + rr[k] + 0.5) * res, 4)]


def _along_wall(
    rng: np.random.Generator,
    cells: NDArray[np.uint8],
    res: float,
    y: float,
    reach: float,
    x0: float,
    x1: float,
) -> list[float] | None:
    """A random cell centre on the row at ``y`` (m) between ``x0`` and ``x1`` whose cells
    within ``reach`` (m) along the row are all occupied (a wall, not a door)."""
    row = cells[int(y / res)] == OCCUPIED
    k = round(reach / res)
    cols = [
        c for c in range(math.ceil(x0 / res) + k, int(x1 / res) - k) if row[c - k : c + k + 1].all()
    ]
    if not cols:
        return None
    c = cols[int(rng.integers(len(cols)))]
    return [round((c + 0.5) * res, 4), round(y, 4)]


def _resolution(rng: np.random.Generator, choices: tuple[float, ...], area: float) -> float:
    """A resolution from ``choices`` (finest first allowed), coarser while the map is too big."""
    i = int(rng.integers(len(choices)))
    while i < len(choices) - 1 and area / choices[i] ** 2 > MAX_CELLS:
        i += 1
    return choices[i]


def _query(kind: str, start: list[float] | None, goal: list[float] | None) -> dict[str, Any]:
    if start is None or goal is None:
        raise RuntimeError(f"no room for a {kind} query")  # the layouts always leave room
    return {"kind": kind, "start": start, "goal": goal}


def office(seed: int) -> Floor:
    """Rooms on both sides of a corridor (module docstring)."""
    rng = np.random.default_rng([seed, 0])
    width, height = int(rng.integers(12, 21)), int(rng.integers(8, 12))
    res = _resolution(rng, (0.025, 0.04, 0.05), width * height)
    cv = _Canvas(width, height, res)
    t = cv.between(rng, 0.1, 0.2)
    cv.perimeter(t)
    cw = cv.q(rng.uniform(1.6, 2.4))
    ylo = cv.q(0.5 * (height - cw) + rng.uniform(-0.4, 0.4))
    yhi = ylo + cw
    cv.box(0, ylo - t, width, ylo)  # corridor walls
    cv.box(0, yhi, width, yhi + t)
    rooms: list[dict[str, Any]] = []
    for side, (ry0, ry1) in (("south", (t, ylo - t)), ("north", (yhi + t, height - t))):
        x = t
        while x < width - t - 1e-9:
            rw = cv.q(rng.uniform(2.6, 5.0))
            if width - t - (x + rw + t) < 2.4:
                rw = width - t - x  # the last room takes the rest
            rooms.append({"side": side, "x0": x, "x1": x + rw, "y0": ry0, "y1": ry1})
            x += rw
            if x < width - t - 1e-9:
                cv.box(x, ry0, x + t, ry1)  # partition
                x += t
    narrow = set(
        rng.choice(len(rooms), size=min(len(rooms), int(rng.integers(1, 3))), replace=False)
    )
    doors: list[dict[str, Any]] = []
    for i, rm in enumerate(rooms):
        room_w = rm["x1"] - rm["x0"]
        if i in narrow:
            dw = cv.between(rng, 0.3, 0.45)
        else:
            dw = cv.between(rng, 0.5, min(2.0, room_w - 0.5))
        dx = cv.q(rng.uniform(rm["x0"] + 0.2, rm["x1"] - 0.2 - dw))
        wy0, wy1 = (ylo - t, ylo) if rm["side"] == "south" else (yhi, yhi + t)
        cv.box(dx, wy0, dx + dw, wy1, FREE)
        rm["door"] = round(dw, 6)
        rm["narrow"] = i in narrow
        doors.append({"room": i, "width": round(dw, 6), "x": round(dx, 6), "y": round(wy0, 6),
                      "wall": "corridor", "narrow": i in narrow})  # fmt: skip
        if rng.random() < 0.75:  # a desk against the back wall
            dlen, ddep = rng.uniform(1.0, 1.6), rng.uniform(0.6, 0.8)
            if room_w - 0.6 > dlen:
                x0 = rng.uniform(rm["x0"] + 0.3, rm["x1"] - 0.3 - dlen)
                back = rm["y0"] if rm["side"] == "south" else rm["y1"] - ddep
                cv.box(x0, back, x0 + dlen, back + ddep)
    for i in range(len(rooms) - 1):  # inner doors between neighbours (never a narrow room)
        a, b = rooms[i], rooms[i + 1]
        if a["side"] != b["side"] or a["narrow"] or b["narrow"] or rng.random() > 0.35:
            continue
        dw = cv.between(rng, 0.8, 1.0)
        dy = cv.q(rng.uniform(a["y0"] + 0.3, a["y1"] - 0.3 - dw))
        cv.box(a["x1"], dy, b["x0"], dy + dw, FREE)
        doors.append({"room": i, "width": round(dw, 6), "x": round(a["x1"], 6),
                      "y": round(dy, 6), "wall": "partition", "narrow": False})  # fmt: skip
    floor = Floor(f"office_{seed}", "office", seed, res, cv.cells, t, doors)
    clear = clearance(cv.cells, res)
    wide = [i for i, rm in enumerate(rooms) if not rm["narrow"]]
    corridor = (t, ylo, width - t, yhi)

    def in_room(i: int) -> list[float] | None:
        rm = rooms[i]
        return _pick(rng, clear, res, (rm["x0"], rm["y0"], rm["x1"], rm["y1"]))

    a, b = rng.choice(wide, size=2, replace=len(wide) < 2)
    floor.queries.append(_query("free", _pick(rng, clear, res, corridor), in_room(int(a))))
    floor.queries.append(_query("free", in_room(int(a)), in_room(int(b))))
    goal = in_room(int(rng.choice(sorted(narrow))))
    floor.queries.append(_query("narrow", _pick(rng, clear, res, corridor), goal))
    # the start inside the corridor's south wall; then 0.1 m from its north wall
    in_wall = _along_wall(rng, cv.cells, res, ylo - 0.5 * t, 0.0, t, width - t)
    floor.queries.append(_query("in_wall", in_wall, _pick(rng, clear, res, corridor)))
    near = _along_wall(rng, cv.cells, res, yhi + 0.5 * res, 0.5, t + 1.0, width - t - 1.0)
    if near is not None:
        near[1] = round(yhi - 0.1, 4)
    floor.queries.append(_query("near_wall", near, in_room(int(b))))
    floor.notes = {"corridor_width": round(cw, 6), "rooms": len(rooms),
                   "narrow_rooms": sorted(int(i) for i in narrow)}  # fmt: skip
    return floor


def warehouse(seed: int) -> Floor:
    """Rack rows and aisles beside a loading aisle (module docstring)."""
    rng = np.random.default_rng([seed, 1])
    width, height = int(rng.integers(16, 31)), int(rng.integers(12, 21))
    res = _resolution(rng, (0.04, 0.05), width * height)
    cv = _Canvas(width, height, res)
    t = cv.between(rng, 0.1, 0.2)
    cv.perimeter(t)
    dock = 3.0
    xa, xb = t + dock, width - t - cv.q(rng.uniform(1.5, 3.0))
    aisles: list[dict[str, Any]] = []
    racks: list[tuple[float, float, float, float]] = []
    y = t + cv.q(rng.uniform(1.0, 2.0))
    k_narrow = int(rng.integers(0, 3))  # this aisle is narrower than the robot needs
    while True:
        depth = cv.q(rng.uniform(0.8, 1.2))
        if y + depth > height - t - 1.0:
            break
        cut = None
        if rng.random() < 0.5:  # a cross aisle through this row
            cw = cv.q(rng.uniform(1.2, 2.5))
            cx = cv.q(rng.uniform(xa + 2.0, xb - 2.0 - cw))
            cut = (cx, cx + cw)
        parts = [(xa, xb)] if cut is None else [(xa, cut[0]), (cut[1], xb)]
        for x0, x1 in parts:
            cv.box(x0, y, x1, y + depth)
            racks.append((x0, y, x1, y + depth))
        y += depth
        if len(aisles) == k_narrow:
            aw = cv.between(rng, 0.45, 0.5)
        else:
            aw = cv.between(rng, *((0.45, 1.0) if rng.random() < 0.3 else (1.0, 3.0)))
        if y + aw > height - t:
            break
        aisles.append({"y0": round(y, 6), "y1": round(y + aw, 6), "width": round(aw, 6)})
        y += aw
    # the cage: a 0.1 m fence round the dock's north end, its gate a slot
    cage_w, cage_h, ft = 2.2, cv.q(rng.uniform(2.0, 2.6)), cv.q(0.1)
    cy0 = height - t - cage_h
    for yc in np.arange(t + 3.0, cy0 - ft - 1.0, 6.0):  # building columns in the dock
        cv.box(t + 0.5 * dock - 0.15, yc, t + 0.5 * dock + 0.15, yc + 0.3)
    cv.box(t + cage_w, cy0, t + cage_w + ft, height - t)
    cv.box(t, cy0 - ft, t + cage_w + ft, cy0)
    gate = cv.between(rng, 0.3, 0.45)
    gx = cv.q(rng.uniform(t + 0.3, t + cage_w - 0.3 - gate))
    cv.box(gx, cy0 - ft, gx + gate, cy0, FREE)
    doors = [{"room": "cage", "width": round(gate, 6), "x": round(gx, 6), "y": round(cy0 - ft, 6),
              "wall": "fence", "narrow": True}]  # fmt: skip
    for a in aisles:
        doors.append({"room": "aisle", "width": a["width"], "x": round(xa, 6), "y": a["y0"],
                      "wall": "rack", "narrow": a["width"] < 0.5})  # fmt: skip
    floor = Floor(f"warehouse_{seed}", "warehouse", seed, res, cv.cells, t, doors)
    clear = clearance(cv.cells, res)
    dock_region = (t, t, t + dock, cy0 - ft - 0.5)
    roomy = [a for a in aisles if a["width"] >= 2 * QUERY_CLEARANCE + 0.05]
    east = (xb, t, width - t, height - t)

    def in_aisle(a: dict[str, Any]) -> list[float] | None:
        return _pick(rng, clear, res, (xa, a["y0"], xb, a["y1"]))

    g1 = in_aisle(roomy[int(rng.integers(len(roomy)))]) if roomy else None
    floor.queries.append(_query("free", _pick(rng, clear, res, dock_region), g1 or
                                _pick(rng, clear, res, east)))  # fmt: skip
    g2 = in_aisle(roomy[int(rng.integers(len(roomy)))]) if roomy else None
    floor.queries.append(_query("free", _pick(rng, clear, res, east), g2 or
                                _pick(rng, clear, res, dock_region)))  # fmt: skip
    cage = (t, cy0, t + cage_w, height - t)
    floor.queries.append(_query("narrow", _pick(rng, clear, res, dock_region),
                                _pick(rng, clear, res, cage)))  # fmt: skip
    r = racks[int(rng.integers(len(racks)))]
    in_rack = [round(0.5 * (r[0] + r[2]), 4), round(0.5 * (r[1] + r[3]), 4)]
    floor.queries.append(_query("in_wall", in_rack, _pick(rng, clear, res, dock_region)))
    tight = [a for a in aisles if a["width"] < 2 * TURNING]
    if tight:
        a = tight[int(rng.integers(len(tight)))]
        row = int(0.5 * (a["y0"] + a["y1"]) / res)
        cols = np.arange(math.ceil((xa + 1.0) / res), int((xb - 1.0) / res))
        c = clear[row, cols]
        cols = cols[(c > 0) & (c < TURNING - 0.05)]
        if len(cols):
            col = int(cols[int(rng.integers(len(cols)))])
            goal = [round((col + 0.5) * res, 4), round((row + 0.5) * res, 4)]
            floor.queries.append(_query("goal_narrow", _pick(rng, clear, res, dock_region), goal))
    floor.notes = {"aisles": [a["width"] for a in aisles], "racks": len(racks),
                   "cage_gate": round(gate, 6)}  # fmt: skip
    return floor


def _near(
    cv: _Canvas, cx: float, cy: float, length: float, width: float, ang: float, gap: float
) -> bool:
    """Whether a rotated rectangle, grown by ``gap`` (m, in steps of one cell), would touch an
    occupied cell of ``cv`` (computed in a window round it)."""
    k = round(gap / cv.res)
    window, piece = cv.rotated_mask(cx, cy, length, width, ang, cells=k + 2)
    grown = ndimage.binary_dilation(piece, iterations=k)
    return bool(np.any(grown & (cv.cells[window] == OCCUPIED)))


def cluttered(seed: int) -> Floor:
    """A furnished room with posts, unknown cells and a closet (module docstring)."""
    rng = np.random.default_rng([seed, 2])
    width, height = int(rng.integers(8, 13)), int(rng.integers(8, 11))
    res = _resolution(rng, (0.02, 0.025, 0.04), width * height)
    cv = _Canvas(width, height, res)
    t = cv.between(rng, 0.1, 0.2)
    cv.perimeter(t)
    # closet in the north-east corner, opening on its west side
    cl_w, cl_h, ft = cv.q(rng.uniform(1.4, 1.8)), cv.q(rng.uniform(1.4, 1.8)), cv.q(0.1)
    cx0, cy0 = width - t - cl_w, height - t - cl_h
    cv.box(cx0 - ft, cy0 - ft, width - t, cy0)
    cv.box(cx0 - ft, cy0, cx0, height - t)
    gap = cv.between(rng, 0.3, 0.45)
    gy = cv.q(rng.uniform(cy0 + 0.3, height - t - 0.3 - gap))
    cv.box(cx0 - ft, gy, cx0, gy + gap, FREE)
    keep = (cx0 - ft - 0.8, cy0 - ft - 0.8, width, height)  # no furniture at the closet
    # unknown patch against the south wall (unexplored), 1-2 m
    ux = rng.uniform(1.0, width - 3.0)
    cv.box(ux, t, ux + rng.uniform(1.0, 2.0), t + rng.uniform(0.5, 1.0), UNKNOWN)
    n_furn, placed = int(rng.integers(12, 21)), 0
    for _ in range(400):
        if placed >= n_furn:
            break
        fl, fw = rng.uniform(0.5, 2.0), rng.uniform(0.4, 1.0)
        ang = 0.0 if rng.random() < 0.7 else rng.uniform(0, math.pi)
        fx, fy = rng.uniform(t + 0.3, width - t - 0.3), rng.uniform(t + 0.3, height - t - 0.3)
        if keep[0] - 1.0 < fx and keep[1] - 1.0 < fy:
            continue
        if _near(cv, fx, fy, fl, fw, ang, 0.6) and rng.random() < 0.8:
            continue  # mostly keep 0.6 m between pieces; some stand closer
        cv.rotated(fx, fy, fl, fw, ang)
        placed += 1
    n_posts = int(rng.integers(6, 16))
    for _ in range(n_posts):
        px, py = rng.uniform(t + 0.3, width - t - 0.3), rng.uniform(t + 0.3, height - t - 0.3)
        if keep[0] - 0.5 < px and keep[1] - 0.5 < py:
            continue
        cv.disc(px, py, rng.uniform(0.02, 0.08))
    doors = [{"room": "closet", "width": round(gap, 6), "x": round(cx0 - ft, 6), "y": round(gy, 6),
              "wall": "closet", "narrow": True}]  # fmt: skip
    floor = Floor(f"cluttered_{seed}", "cluttered", seed, res, cv.cells, t, doors)
    clear = clearance(cv.cells, res)
    room = (t, t, width - t, height - t)
    # the first free query: two points joined through room the robot fits, far apart
    need = 0.5 * ROBOT_WIDTH + ROBOT_CLEARANCE
    labels, _ = ndimage.label(clear >= need, structure=np.ones((3, 3), dtype=bool))
    s = g = None
    for _ in range(200):
        s, g = _pick(rng, clear, res, room), _pick(rng, clear, res, room)
        if s is None or g is None:
            continue
        ls = labels[int(s[1] / res), int(s[0] / res)]
        lg = labels[int(g[1] / res), int(g[0] / res)]
        if ls == lg and math.dist(s, g) >= 3.0:
            break
    floor.queries.append(_query("free", s, g))
    floor.queries.append(_query("free", _pick(rng, clear, res, room), _pick(rng, clear, res, room)))
    closet = (cx0, cy0, width - t, height - t)
    floor.queries.append(_query("narrow", _pick(rng, clear, res, room),
                                _pick(rng, clear, res, closet, TURNING + 0.02)))  # fmt: skip
    # the start inside a piece of furniture (cells 0.3 m from the outer walls)
    inner = ndimage.binary_erosion(cv.cells == OCCUPIED, iterations=2)
    m = round((t + 0.3) / res)
    inner[:m], inner[-m:], inner[:, :m], inner[:, -m:] = False, False, False, False
    rr, cc = np.nonzero(inner)
    k = int(rng.integers(len(rr)))
    in_wall = [round((cc[k] + 0.5) * res, 4), round((rr[k] + 0.5) * res, 4)]
    floor.queries.append(_query("in_wall", in_wall, _pick(rng, clear, res, room)))
    floor.notes = {"furniture": placed, "posts": n_posts, "closet_gap": round(gap, 6)}
    return floor


GENERATORS = {"office": office, "warehouse": warehouse, "cluttered": cluttered}


def generate(kind: str, seed: int) -> Floor:
    """The floor of one type and seed; queries numbered ``q0``, ``q1``, ..."""
    floor = GENERATORS[kind](seed)
    for i, q in enumerate(floor.queries):
        q["id"] = f"q{i}"
    return floor


def write_floor(floor: Floor, out: Path) -> dict[str, Any]:
    """Write ``<name>.pgm`` (P5) and ``<name>.yaml``; the manifest entry."""
    out.mkdir(parents=True, exist_ok=True)
    lut = np.array([PIXEL[FREE], PIXEL[OCCUPIED], PIXEL[UNKNOWN]], dtype=np.uint8)
    img = lut[floor.cells][::-1]  # first row = top
    h, w = img.shape
    pgm, yml = out / f"{floor.name}.pgm", out / f"{floor.name}.yaml"
    pgm.write_bytes(b"P5\n%d %d\n255\n" % (w, h) + np.ascontiguousarray(img).tobytes())
    yml.write_text(
        f"image: {pgm.name}\nresolution: {floor.resolution}\norigin: [0.0, 0.0, 0.0]\n"
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n"
    )
    return {
        "name": floor.name,
        "type": floor.kind,
        "seed": floor.seed,
        "set": "tuning" if floor.seed in TUNING_SEEDS else "held-out",
        "yaml": yml.name,
        "pgm": pgm.name,
        "resolution": floor.resolution,
        "size_m": list(floor.size),
        "cells": [w, h],
        "wall_m": round(floor.wall, 6),
        "doors": floor.doors,
        "queries": floor.queries,
        "notes": floor.notes,
    }


def write_set(out: Path, seeds: list[int], types: tuple[str, ...] = TYPES) -> Path:
    """Write every floor of ``seeds`` x ``types`` into ``out`` and ``out/manifest.json``."""
    maps = [write_floor(generate(k, s), out) for s in seeds for k in types]
    manifest = {
        "generator": "benchmarks/floors.py",
        "robot": {"length": ROBOT_LENGTH, "width": ROBOT_WIDTH, "clearance": ROBOT_CLEARANCE},
        "tuning_seeds": list(TUNING_SEEDS),
        "held_out_seeds_from": HELD_OUT_SEEDS[0],
        "maps": maps,
    }
    path = out / "manifest.json"
    path.write_text(json.dumps(manifest, indent=1))
    return path


def parse_seeds(text: str) -> list[int]:
    """``"0-4"``, ``"100,101"`` or ``"3"`` as a list of seeds."""
    seeds: list[int] = []
    for part in text.split(","):
        a, _, b = part.strip().partition("-")
        seeds += list(range(int(a), int(b) + 1)) if b else [int(a)]
    return seeds


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path, help="folder for the maps and manifest.json")
    ap.add_argument("--seeds", default="0-4", help="map seeds: 0-4 tuning, 100+ held-out")
    ap.add_argument("--types", default=",".join(TYPES), help="comma-separated map types")
    args = ap.parse_args()
    path = write_set(args.out, parse_seeds(args.seeds), tuple(args.types.split(",")))
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
