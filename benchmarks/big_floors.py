"""Seeded big floors (0.1-4 M cells) in ROS map_server format, for the scaling benchmark.

``big_floor(cells, seed, res)`` draws a floor of about ``cells`` pixels at ``res`` m per pixel
(aspect 1.6 : 1): outer walls 0.2 m thick; a grid of main aisles 2.0-3.2 m wide (along all
four walls too) between blocks 6-12 m x 5-9 m; each block one of

* **racks**: solid rack rows 1.0-1.4 m deep with aisles 0.8-2.5 m wide between them (one in
  ten 0.45 m: too narrow for the default robot), some rows broken by a 1.5-2.5 m cross gap;
* **rooms**: two rooms behind 0.15 m walls, each with a door 0.9-1.8 m wide onto an aisle and
  a 0.9-1.2 m door between them, a desk in each;
* **clutter**: furniture-like boxes 0.3-1.5 m, 0.3 m or more inside the block's edge;
* **unscanned**: unknown cells (blocked with ``map.unknown = "blocked"``);

plus 0.4 m pillars at block corners. The query runs from the lower-left crossing of main
aisles to the upper-right one (both wide enough to turn in place). Everything is a function
of the seed (a :class:`numpy.random.Generator` seeded with ``[seed, 21]``) and of the size
in metres; seeds 0-4 tune, 100 and up are held out (as :mod:`benchmarks.floors`).

    python benchmarks/big_floors.py OUT_DIR --cells 1.7e6 --seed 100 [--res 0.03]
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

FREE, OCCUPIED, UNKNOWN = 0, 1, 2
PIXEL = np.array([254, 0, 205], dtype=np.uint8)
ASPECT = 1.6
WALL = 0.2


class _Canvas:
    """Metric boxes on a cell grid (row 0 = bottom), snapped to cell edges."""

    def __init__(self, w: int, h: int, res: float) -> None:
        self.res = res
        self.cells = np.zeros((h, w), dtype=np.uint8)

    def box(self, x0: float, y0: float, x1: float, y1: float, val: int = OCCUPIED) -> None:
        h, w = self.cells.shape
        c0, c1 = sorted((round(x0 / self.res), round(x1 / self.res)))
        r0, r1 = sorted((round(y0 / self.res), round(y1 / self.res)))
        self.cells[max(r0, 0) : min(r1, h), max(c0, 0) : min(c1, w)] = val


def _splits(rng: np.random.Generator, size: float, lo: float, hi: float) -> list[tuple]:
    """Aisle / block / aisle ... / aisle spans from the wall to ``size - WALL`` (m); the last
    block stretches (or shrinks to at least 3 m) so the last aisle is 2.0-3.2 m too."""
    spans, x, last = [], WALL, size - WALL
    while True:
        a = rng.uniform(2.0, 3.2)
        b = rng.uniform(lo, hi)
        end = rng.uniform(2.0, 3.2)
        rest = last - (x + a) - end  # room for the block when it is the last
        if rest < 3.0:  # no room for a block: one aisle to the wall
            spans.append(("aisle", x, last))
            return spans
        spans.append(("aisle", x, x + a))
        if rest < b + lo + 2.0:
            spans.append(("block", x + a, x + a + rest))
            spans.append(("aisle", x + a + rest, last))
            return spans
        spans.append(("block", x + a, x + a + b))
        x += a + b


def _racks(cv: _Canvas, rng: np.random.Generator, x0, y0, x1, y1) -> None:
    y = y0
    while True:
        d = rng.uniform(1.0, 1.4)
        if y + d > y1:
            return
        cv.box(x0, y, x1, y + d)
        if rng.random() < 0.5 and x1 - x0 > 5.0:
            g = rng.uniform(1.5, 2.5)
            gx = rng.uniform(x0 + 1.0, x1 - 1.0 - g)
            cv.box(gx, y, gx + g, y + d, FREE)
        y += d + (0.45 if rng.random() < 0.1 else rng.uniform(0.8, 2.5))


def _rooms(cv: _Canvas, rng: np.random.Generator, x0, y0, x1, y1) -> None:
    t = 0.15
    for xa, xb, ya, yb in ((x0, x1, y0, y0 + t), (x0, x1, y1 - t, y1), (x0, x0 + t, y0, y1),
                           (x1 - t, x1, y0, y1)):  # fmt: skip
        cv.box(xa, ya, xb, yb)
    xm = rng.uniform(x0 + 0.4 * (x1 - x0), x0 + 0.6 * (x1 - x0))
    cv.box(xm, y0, xm + t, y1)  # partition
    dy = rng.uniform(0.9, 1.2)
    yd = rng.uniform(y0 + 0.5, y1 - 0.5 - dy)
    cv.box(xm, yd, xm + t, yd + dy, FREE)
    for ra, rb in ((x0 + t, xm), (xm + t, x1 - t)):
        w = rng.uniform(0.9, 1.8)
        side = y0 if rng.random() < 0.5 else y1 - t
        xd = rng.uniform(ra + 0.3, rb - 0.3 - w)
        cv.box(xd, side, xd + w, side + t, FREE)
        dx, dyy = rng.uniform(ra + 0.8, rb - 2.0), rng.uniform(y0 + 1.2, y1 - 2.0)
        cv.box(dx, dyy, dx + 1.2, dyy + 0.6)  # desk


def _clutter(cv: _Canvas, rng: np.random.Generator, x0, y0, x1, y1) -> None:
    for _ in range(int((x1 - x0) * (y1 - y0) / 6.0)):
        w, h = rng.uniform(0.3, 1.5, size=2)
        bx = rng.uniform(x0 + 0.3, x1 - 0.3 - w)
        by = rng.uniform(y0 + 0.3, y1 - 0.3 - h)
        cv.box(bx, by, bx + w, by + h)


def big_floor(cells: float, seed: int, res: float = 0.03) -> tuple[NDArray[np.uint8], dict]:
    """A floor of about ``cells`` pixels at ``res`` m per pixel, and its query.

    Returns
    -------
    cells : numpy.ndarray of uint8, shape (H, W)
        FREE, OCCUPIED or UNKNOWN, row 0 at the bottom.
    info : dict
        ``size_m``, ``start``, ``goal`` (m) and the block kinds drawn.
    """
    rng = np.random.default_rng([seed, 21])
    h = max(1, round(math.sqrt(cells / ASPECT)))
    w = max(1, round(cells / h))
    width, height = w * res, h * res
    cv = _Canvas(w, h, res)
    cv.box(0, 0, width, WALL)
    cv.box(0, height - WALL, width, height)
    cv.box(0, 0, WALL, height)
    cv.box(width - WALL, 0, width, height)
    xs, ys = _splits(rng, width, 6.0, 12.0), _splits(rng, height, 5.0, 9.0)
    kinds: dict[str, int] = {}
    for kx, bx0, bx1 in xs:
        for ky, by0, by1 in ys:
            if kx != "block" or ky != "block":
                continue
            kind = rng.choice(["racks", "rooms", "clutter", "unscanned"], p=[0.4, 0.3, 0.2, 0.1])
            kinds[str(kind)] = kinds.get(str(kind), 0) + 1
            if kind == "racks":
                _racks(cv, rng, bx0, by0, bx1, by1)
            elif kind == "rooms":
                _rooms(cv, rng, bx0, by0, bx1, by1)
            elif kind == "clutter":
                _clutter(cv, rng, bx0, by0, bx1, by1)
            else:
                cv.box(bx0, by0, bx1, by1, UNKNOWN)
            for px, py in ((bx0, by0), (bx1 - 0.4, by0), (bx0, by1 - 0.4), (bx1 - 0.4, by1 - 0.4)):
                cv.box(px, py, px + 0.4, py + 0.4)  # pillars
    (_, ax0, ax1), (_, ay0, ay1) = xs[0], ys[0]
    (_, bx0, bx1), (_, by0, by1) = xs[-1], ys[-1]
    info = {
        "size_m": [round(width, 6), round(height, 6)],
        "start": [round(0.5 * (ax0 + ax1), 2), round(0.5 * (ay0 + ay1), 2)],
        "goal": [round(0.5 * (bx0 + bx1), 2), round(0.5 * (by0 + by1), 2)],
        "blocks": kinds,
    }
    return cv.cells, info


def write(out: Path, name: str, cells: NDArray[np.uint8], res: float) -> Path:
    """Write ``<name>.pgm`` (P5, first row = top) and ``<name>.yaml``; the YAML's path."""
    out.mkdir(parents=True, exist_ok=True)
    img = np.ascontiguousarray(PIXEL[cells][::-1])
    h, w = img.shape
    pgm, yml = out / f"{name}.pgm", out / f"{name}.yaml"
    pgm.write_bytes(b"P5\n%d %d\n255\n" % (w, h) + img.tobytes())
    yml.write_text(
        f"image: {pgm.name}\nresolution: {res}\norigin: [0.0, 0.0, 0.0]\n"
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n"
    )
    return yml


def scenario(out: Path, name: str, cells: float, seed: int, res: float) -> Path:
    """Write the floor and a scenario planning it at its resolution; the scenario's path."""
    grid, info = big_floor(cells, seed, res)
    yml = write(out, name, grid, res)
    path = out / f"{name}.toml"
    path.write_text(
        f'name = "{name}"\nseed = 1\n[map]\noccupancy = "{yml.name}"\ngrid = {res}\n'
        f'unknown = "blocked"\nstart = {info["start"]}\ngoal = {info["goal"]}\n',
        encoding="utf-8",
    )
    return path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("--cells", type=float, default=1.7e6)
    ap.add_argument("--seed", type=int, default=100)
    ap.add_argument("--res", type=float, default=0.03)
    args = ap.parse_args()
    name = f"big_{args.cells / 1e6:g}M_{args.seed}"
    print(scenario(args.out, name, args.cells, args.seed, args.res))


if __name__ == "__main__":
    main()
