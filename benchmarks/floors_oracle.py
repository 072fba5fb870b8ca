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
from scipy import ndimage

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
    0 (it fits driving straight from start to goal) or 3 (it does not)."""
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
    out["expect"] = 2 if not (out["start_valid"] and out["goal_valid"]) else (0 if fits else 3)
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
