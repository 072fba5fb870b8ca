"""The held-out floors' independent oracle (``benchmarks/bench_floors.py``): what antpath must
do with a query, and whether a driven body overlapped a blocked cell.

This is this benchmark's own code, not antpath's: it reads the PGM itself, measures the map
with its own distance transform and checks each trajectory row with an exact
separating-axis test between the rotated rectangle and each nearby cell square.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from floors import ROBOT_CLEARANCE, ROBOT_LENGTH, ROBOT_WIDTH
from numpy.typing import NDArray
from scipy import ndimage, signal

#: Slack of the geometric tests, m (a rectangle touching a cell does not overlap it).
EPS = 1e-9


def read_map(yaml_path: Path) -> tuple[NDArray[np.bool_], float, tuple[float, float]]:
    """Blocked cells (occupied or unknown; row 0 = bottom), resolution and lower-left corner,
    read from a map_server YAML and its P5 PGM by this file's own code."""
    meta = yaml.safe_load(yaml_path.read_text())
    raw = (yaml_path.parent / meta["image"]).read_bytes()
    fields: list[bytes] = []
    pos = 0
    while len(fields) < 4:  # magic, width, height, maxval (comments skipped)
        while raw[pos : pos + 1].isspace():
            pos += 1
        if raw[pos : pos + 1] == b"#":
            pos = raw.index(b"\n", pos) + 1
            continue
        end = pos
        while not raw[end : end + 1].isspace():
            end += 1
        fields.append(raw[pos:end])
        pos = end
    if fields[0] != b"P5" or int(fields[3]) > 255:
        raise ValueError(f"{yaml_path}: only 8-bit P5 images are read here")
    w, h = int(fields[1]), int(fields[2])
    img = np.frombuffer(raw[pos + 1 : pos + 1 + w * h], dtype=np.uint8).reshape(h, w)[::-1]
    p = img / 255.0 if int(meta.get("negate", 0)) else (255.0 - img) / 255.0
    free = p < float(meta["free_thresh"])
    origin = meta["origin"]
    return ~free, float(meta["resolution"]), (float(origin[0]), float(origin[1]))


def clearance(blocked: NDArray[np.bool_], res: float) -> NDArray[np.float64]:
    """Exact distance from each cell centre to the nearest blocked cell or the map's edge,
    minus half a cell, m (the map padded with one blocked cell all round)."""
    free = np.pad(~blocked, 1, constant_values=False)
    return ndimage.distance_transform_edt(free, sampling=res)[1:-1, 1:-1] - 0.5 * res


def cell_of(p: list[float], res: float, origin: tuple[float, float], shape: tuple[int, int]):
    """(row, col) of the cell holding point ``p`` (m), or None outside the map."""
    c = math.floor((p[0] - origin[0]) / res)
    r = math.floor((p[1] - origin[1]) / res)
    return (r, c) if 0 <= r < shape[0] and 0 <= c < shape[1] else None


def oracle(
    blocked: NDArray[np.bool_],
    res: float,
    origin: tuple[float, float],
    start: list[float],
    goal: list[float],
    length: float = ROBOT_LENGTH,
    width: float = ROBOT_WIDTH,
    margin: float = ROBOT_CLEARANCE,
    clear: NDArray[np.float64] | None = None,
) -> dict[str, Any]:
    """What antpath must do with a query: exit 2 (start or goal where the robot cannot turn),
    0 (the body can move from start to goal, :func:`body_connected` ``sure``), 3 (it cannot,
    not even ``maybe``), or -1: marginal, 0 or 3 both right. ``fits``: the weaker test of a
    disc of the body's half-width (8-connected cells of that clearance), a necessary one."""
    clear = clearance(blocked, res) if clear is None else clear
    inscribed, turning = 0.5 * width + margin, 0.5 * math.hypot(length, width) + margin
    out: dict[str, Any] = {}
    cells = {}
    for key, p in (("start", start), ("goal", goal)):
        rc = cell_of(p, res, origin, blocked.shape)
        cells[key] = rc
        out[f"{key}_clearance_m"] = None if rc is None else round(float(clear[rc]), 4)
        out[f"{key}_valid"] = rc is not None and bool(clear[rc] >= turning - EPS)
    mask = clear >= inscribed - EPS
    fits = False
    if all(rc is not None and mask[rc] for rc in cells.values()):
        labels, _ = ndimage.label(mask, structure=np.ones((3, 3), dtype=bool))
        fits = bool(labels[cells["start"]] == labels[cells["goal"]])
    out["fits"] = fits
    valid = out["start_valid"] and out["goal_valid"]
    body = (
        body_connected(blocked, res, origin, start, goal, length, width, margin)
        if valid and fits
        else {"sure": False, "maybe": False}
    )
    out["body_fits"] = "yes" if body["sure"] else ("marginal" if body["maybe"] else "no")
    out["expect"] = 2 if not valid else {"yes": 0, "marginal": -1, "no": 3}[out["body_fits"]]
    return out


def rect_overlaps(
    cx: float,
    cy: float,
    heading: float,
    length: float,
    width: float,
    x0: NDArray[np.float64],
    y0: NDArray[np.float64],
    res: float,
) -> NDArray[np.bool_]:
    """Whether the ``length x width`` rectangle centred at ``(cx, cy)`` with its length along
    ``heading`` overlaps (with positive area) each square ``[x0, x0 + res] x [y0, y0 + res]``:
    the separating-axis test on the four axes (world x, y and the rectangle's two)."""
    c, s = math.cos(heading), math.sin(heading)
    a, b, h = 0.5 * length, 0.5 * width, 0.5 * res
    dx = np.asarray(x0, dtype=np.float64) + h - cx
    dy = np.asarray(y0, dtype=np.float64) + h - cy
    ok = np.abs(dx) < a * abs(c) + b * abs(s) + h - EPS  # world x
    ok &= np.abs(dy) < a * abs(s) + b * abs(c) + h - EPS  # world y
    sq = h * (abs(c) + abs(s))  # the square's half-extent on either rectangle axis
    ok &= np.abs(dx * c + dy * s) < a + sq - EPS  # along the heading
    ok &= np.abs(-dx * s + dy * c) < b + sq - EPS  # across it
    return ok


def rect_inside(cx, cy, heading, length, width, bounds) -> bool:
    """Whether the rectangle's four corners are inside ``bounds`` (xmin, ymin, xmax, ymax)."""
    c, s = math.cos(heading), math.sin(heading)
    a, b = 0.5 * length, 0.5 * width
    for u, v in ((a, b), (a, -b), (-a, b), (-a, -b)):
        x, y = cx + u * c - v * s, cy + u * s + v * c
        if not (
            bounds[0] - EPS <= x <= bounds[2] + EPS and bounds[1] - EPS <= y <= bounds[3] + EPS
        ):
            return False
    return True


def body_overlaps(
    csv_path: Path,
    blocked: NDArray[np.bool_],
    res: float,
    origin: tuple[float, float],
    length: float = ROBOT_LENGTH,
    width: float = ROBOT_WIDTH,
) -> dict[str, Any]:
    """Rows of a trajectory CSV where the body overlaps a blocked cell or leaves the map: how
    many, and the first (its fields and what it hit)."""
    with open(csv_path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(csv_path, delimiter=",", skiprows=1, ndmin=2)
    ix, iy, ih = header.index("x_m"), header.index("y_m"), header.index("heading_rad")
    h, w = blocked.shape
    bounds = (origin[0], origin[1], origin[0] + w * res, origin[1] + h * res)
    reach = 0.5 * math.hypot(length, width)
    bad, first = 0, None
    for k, row in enumerate(data):
        cx, cy, th = float(row[ix]), float(row[iy]), float(row[ih])
        what = None
        if not rect_inside(cx, cy, th, length, width, bounds):
            what = "outside the map"
        c0 = max(0, math.floor((cx - reach - origin[0]) / res))
        c1 = min(w, math.floor((cx + reach - origin[0]) / res) + 1)
        r0 = max(0, math.floor((cy - reach - origin[1]) / res))
        r1 = min(h, math.floor((cy + reach - origin[1]) / res) + 1)
        rr, cc = np.nonzero(blocked[r0:r1, c0:c1])
        if what is None and len(rr):
            x0 = origin[0] + (cc + c0) * res
            y0 = origin[1] + (rr + r0) * res
            hit = rect_overlaps(cx, cy, th, length, width, x0, y0, res)
            if hit.any():
                j = int(np.argmax(hit))
                what = (
                    f"blocked cell (row {rr[j] + r0}, col {cc[j] + c0}) "
                    f"at ({x0[j]:.3f}, {y0[j]:.3f})"
                )
        if what is not None:
            bad += 1
            if first is None:
                first = {"row": k + 1, "what": what}
                first.update({name: float(v) for name, v in zip(header, row, strict=False)})
    return {"rows": len(data), "overlap_rows": bad, "first": first}


def _rect_kernel(
    length: float, width: float, inflate: float, heading: float, res: float
) -> NDArray[np.bool_]:
    """Cell offsets ``(dr, dc)`` whose centre lies within ``inflate`` (m) of the ``length x
    width`` rectangle centred at the origin with its length along ``heading``: the body's
    shape, rounded, on the cell lattice (odd sides, centre at the middle)."""
    reach = 0.5 * math.hypot(length, width) + inflate
    k = math.ceil(reach / res)
    off = np.arange(-k, k + 1) * res
    y, x = np.meshgrid(off, off, indexing="ij")
    c, s = math.cos(heading), math.sin(heading)
    u = np.abs(x * c + y * s) - 0.5 * length  # body frame, beyond the sides
    v = np.abs(-x * s + y * c) - 0.5 * width
    dist = np.hypot(np.maximum(u, 0.0), np.maximum(v, 0.0))
    return dist <= inflate + EPS


def body_connected(
    blocked: NDArray[np.bool_],
    res: float,
    origin: tuple[float, float],
    start: list[float],
    goal: list[float],
    length: float = ROBOT_LENGTH,
    width: float = ROBOT_WIDTH,
    margin: float = ROBOT_CLEARANCE,
    headings: int = 36,
) -> dict[str, bool]:
    """Whether the robot's body (``length x width`` with ``margin`` round it) can move from
    ``start`` to ``goal``: connectivity of its free configuration space ``(x, y, heading)``.

    Positions are the cell centres, headings ``headings`` steps over 180 degrees (the body is
    symmetric under a half turn); neighbours are the four cells beside a cell at one heading
    (driving, and for a differential drive any path in an open free set can be followed) and
    the next heading at one cell (turning in place). A configuration is free when no blocked
    cell's centre (the map's edge padded as blocked) lies within ``margin + extra`` of the
    rectangle, for two values of ``extra``:

    * ``sure``: ``res / sqrt(2)`` (a cell square lies within that of its centre) plus what
      the body moves between neighbouring configurations (half a cell, or the corner's arc
      over half a heading step): every configuration on the way is free, so the body fits;
    * ``maybe``: ``res / 2`` (a cell square holds the disc of that radius round its centre):
      when even this is not connected, the body does not fit (up to the heading steps).

    Returns
    -------
    dict
        ``{"sure": bool, "maybe": bool}``.
    """
    pad = np.pad(blocked, 1, constant_values=True)
    pad_f = pad.astype(np.float32)
    rc = []
    for p in (start, goal):
        cell = cell_of(p, res, origin, blocked.shape)
        if cell is None:
            return {"sure": False, "maybe": False}
        rc.append((cell[0] + 1, cell[1] + 1))
    step = math.pi / headings
    move = max(0.5 * res, 0.5 * math.hypot(length, width) * 2.0 * math.sin(0.25 * step))
    out = {}
    for key, extra in (("maybe", 0.5 * res), ("sure", res / math.sqrt(2.0) + move)):
        free = np.empty((headings, *pad.shape), dtype=bool)
        for k in range(headings):
            kern = _rect_kernel(length, width, margin + extra, k * step, res)
            free[k] = signal.fftconvolve(pad_f, kern.astype(np.float32), mode="same") < 0.5
        struct = ndimage.generate_binary_structure(3, 1)
        labels, n = ndimage.label(free, structure=struct)
        parent = np.arange(n + 1)

        def find(a: int, parent: NDArray[np.int64] = parent) -> int:
            while parent[a] != a:
                parent[a] = parent[parent[a]]
                a = int(parent[a])
            return a

        both = free[0] & free[-1]  # heading 0 and heading 180 - step are neighbours
        for a, b in set(zip(labels[0][both].tolist(), labels[-1][both].tolist(), strict=True)):
            ra, rb = find(a), find(b)
            if ra != rb:
                parent[ra] = rb
        ends = []
        for r, c in rc:
            ids = {find(int(i)) for i in labels[:, r, c] if i}
            ends.append(ids)
        out[key] = bool(ends[0] & ends[1])
    return out
