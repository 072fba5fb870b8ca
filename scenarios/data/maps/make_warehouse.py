"""Regenerate ``warehouse.pgm`` and ``warehouse.yaml``: a small warehouse floor (ROS format).

48 m x 30 m at 0.1 m per pixel (480 x 300 pixels), drawn from rectangles, deterministic (no
randomness): run ``python scenarios/data/maps/make_warehouse.py`` and the files are
byte-identical. Pixel values follow map_saver: 254 free, 0 occupied, 205 unknown.

Layout (metres, origin at the lower-left corner of the image):

* outer walls 0.3 m thick, with a 0.5 m unknown margin outside them (unscanned);
* an office block at the top left (y > 18, x < 14): two rooms, 3 m doors;
* a closed storage room at the bottom left, never scanned: its inside is unknown;
* four storage racks (1.2 m deep, 22 m long) with 3.8 m aisles and a 3 m cross-aisle;
* five 0.5 m pillars.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

RESOLUTION = 0.1  # [m/pixel]
WIDTH, HEIGHT = 48.0, 30.0  # [m]
FREE, OCCUPIED, UNKNOWN = 254, 0, 205


def warehouse(resolution: float = RESOLUTION) -> np.ndarray:
    """The floor as uint8 pixels, first row = top, at ``resolution`` m/pixel."""
    img = np.full((round(HEIGHT / resolution), round(WIDTH / resolution)), UNKNOWN, np.uint8)

    def _box(img: np.ndarray, x0: float, y0: float, x1: float, y1: float, value: int) -> None:
        """Paint the rectangle [x0, x1] x [y0, y1] (metres, y up) with ``value``."""
        h = img.shape[0]
        c0, c1 = round(x0 / resolution), round(x1 / resolution)
        r0, r1 = round(y0 / resolution), round(y1 / resolution)
        img[h - r1 : h - r0, c0:c1] = value

    _box(img, 0.5, 0.5, 47.5, 29.5, OCCUPIED)  # outer walls ...
    _box(img, 0.8, 0.8, 47.2, 29.2, FREE)  # ... 0.3 m thick
    # office block: wall along y = 18 with two doors, wall along x = 14 with one door
    _box(img, 0.8, 17.9, 14.1, 18.1, OCCUPIED)
    _box(img, 2.5, 17.9, 5.5, 18.1, FREE)
    _box(img, 9.0, 17.9, 12.0, 18.1, FREE)
    _box(img, 13.9, 17.9, 14.1, 29.2, OCCUPIED)
    _box(img, 13.9, 23.0, 14.1, 26.0, FREE)
    _box(img, 7.15, 18.1, 7.35, 29.2, OCCUPIED)  # between the two offices
    # closed storage room, bottom left: walls, unscanned inside
    _box(img, 0.8, 7.9, 10.1, 8.1, OCCUPIED)
    _box(img, 9.9, 0.8, 10.1, 8.1, OCCUPIED)
    _box(img, 0.8, 0.8, 9.9, 7.9, UNKNOWN)
    # racks along x with a cross-aisle at x in [28, 31]
    for y in (6.0, 11.0, 16.0, 21.0):
        _box(img, 18.0, y, 28.0, y + 1.2, OCCUPIED)
        _box(img, 31.0, y, 41.0, y + 1.2, OCCUPIED)
    for x, y in ((16.0, 5.0), (16.0, 14.0), (24.0, 26.5), (36.0, 26.5), (44.0, 14.0)):
        _box(img, x - 0.25, y - 0.25, x + 0.25, y + 0.25, OCCUPIED)
    return img


YAML = """image: warehouse.pgm
resolution: {res}
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
"""


def write(folder: Path, resolution: float = RESOLUTION) -> tuple[Path, Path]:
    """Write ``warehouse.pgm`` (binary P5) and ``warehouse.yaml`` into ``folder`` (the
    bundled files at the default resolution; other resolutions for benchmarks)."""
    img = warehouse(resolution)
    pgm = folder / "warehouse.pgm"
    header = (
        f"P5\n# antpath warehouse floor, {resolution} m/pixel\n{img.shape[1]} {img.shape[0]}\n255\n"
    )
    pgm.write_bytes(header.encode("ascii") + img.tobytes())
    yaml = folder / "warehouse.yaml"
    yaml.write_text(YAML.format(res=resolution), encoding="utf-8")
    return pgm, yaml


if __name__ == "__main__":
    for path in write(Path(__file__).resolve().parent):
        print(f"wrote {path}")
