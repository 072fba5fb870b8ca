"""Seeded maze and room maps in the Moving AI format, for held-out tests of the planner.

Run ``python benchmarks/synthetic_maps.py OUT_DIR [--seed N] [--large]``: writes the standard
set (:data:`STANDARD`; ``--large``: :data:`LARGE`) into ``OUT_DIR`` as ``.map`` files.

Two structures like the public Moving AI sets (N. Sturtevant, "Benchmarks for Grid-Based
Pathfinding", IEEE TCIAIG 4(2), 2012) that the ``aco-gf`` defaults were never tuned on:

* **mazes** (:func:`maze`): perfect mazes (one route between any two cells: a spanning tree)
  carved by a randomised depth-first search, the recursive backtracker, with corridors ``w``
  cells wide and walls 1 cell wide. Named ``maze<size>-<w>-<seed>.map``.
* **rooms** (:func:`rooms`): a grid of square rooms with a pitch of ``s`` cells (``s - 1``
  free cells and one wall cell), each wall between two neighbouring rooms pierced by one or
  two door gaps at random places. Named ``room<size>-<s>-<seed>.map``.
* **braided mazes**: the same mazes with a share :data:`BRAID` of the inner walls left
  standing removed, so that routes compete (a perfect maze has one simple route between
  two cells, so only arrival and time are tested there). Named ``braid<size>-<w>-<seed>.map``.

Both are deterministic for a seed (a :class:`numpy.random.Generator` from it, no global RNG)
and every free cell is 4-connected to every other. In the returned masks row 0 is the first
map line (the top); :func:`to_movingai` writes them as they are.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

#: The standard set written by :func:`main`: (kind, size in cells, width or pitch in cells).
#: Mazes of corridor width 1, 2, 4 and 8 and rooms of pitch 8 and 16, at 64 x 64 and 128 x 128,
#: and braided mazes.
STANDARD: tuple[tuple[str, int, int], ...] = (
    ("maze", 64, 1),
    ("maze", 64, 2),
    ("maze", 64, 4),
    ("maze", 128, 1),
    ("maze", 128, 2),
    ("maze", 128, 4),
    ("maze", 64, 8),
    ("maze", 128, 8),
    ("room", 64, 8),
    ("room", 128, 8),
    ("room", 128, 16),
    ("braid", 64, 1),
    ("braid", 64, 2),
    ("braid", 64, 4),
    ("braid", 128, 2),
    ("braid", 128, 8),
)
#: The larger set of ``--large``: mazes of the size of Moving AI's ``maze512-*`` maps.
LARGE: tuple[tuple[str, int, int], ...] = (("maze", 256, 1), ("maze", 512, 1), ("maze", 512, 4))
#: Share of the inner walls a ``braid`` map removes from its perfect maze.
BRAID = 0.1


def maze(size: int, width: int, seed: int, braid: float = 0.0) -> np.ndarray:
    """A perfect maze by the recursive backtracker (randomised depth-first search).

    The maze has ``n = (size - 1) // (width + 1)`` cells per side, each ``width x width`` free
    grid cells, separated by walls one grid cell wide; the outer border is wall. Grid rows and
    columns beyond ``n * (width + 1) + 1`` (when ``size - 1`` is not a multiple of the pitch)
    stay blocked. With ``braid > 0`` each wall between two neighbouring maze cells that the
    search left standing is then removed with that probability: the maze gets loops, so
    routes compete (a "braided" maze; ``braid = 0`` keeps it perfect).

    Parameters
    ----------
    size : int
        Side of the square map, in grid cells (>= ``width + 2``).
    width : int
        Corridor width, in grid cells (>= 1).
    seed : int
        Seed of the generator; the same seed gives the same maze.
    braid : float
        Probability in ``[0, 1]`` of removing each remaining inner wall (0: a perfect maze).

    Returns
    -------
    numpy.ndarray
        Boolean ``(size, size)`` array, True where blocked; row 0 is the top map line.

    Raises
    ------
    ValueError
        If ``width < 1``, ``braid`` is outside ``[0, 1]`` or the map holds fewer than one
        maze cell per side.
    """
    if width < 1:
        raise ValueError(f"maze: width must be >= 1 cell, got {width}")
    if not 0.0 <= braid <= 1.0:
        raise ValueError(f"maze: braid must be in [0, 1], got {braid}")
    pitch = width + 1
    n = (size - 1) // pitch
    if n < 1:
        raise ValueError(f"maze: size {size} holds no corridor of width {width}")
    rng = np.random.default_rng(seed)
    blocked = np.ones((size, size), dtype=bool)

    def open_box(r: int, c: int, h: int, w: int) -> None:
        blocked[r : r + h, c : c + w] = False

    seen = np.zeros((n, n), dtype=bool)
    stack = [(int(rng.integers(n)), int(rng.integers(n)))]
    seen[stack[0]] = True
    open_box(1 + stack[0][0] * pitch, 1 + stack[0][1] * pitch, width, width)
    steps = ((-1, 0), (1, 0), (0, -1), (0, 1))
    while stack:
        i, j = stack[-1]
        nbrs = [
            (i + di, j + dj)
            for di, dj in steps
            if 0 <= i + di < n and 0 <= j + dj < n and not seen[i + di, j + dj]
        ]
        if not nbrs:
            stack.pop()
            continue
        a, b = nbrs[int(rng.integers(len(nbrs)))]
        seen[a, b] = True
        r0, c0 = 1 + min(i, a) * pitch, 1 + min(j, b) * pitch
        # the two cells and the wall between them: a (2w + 1) x w or w x (2w + 1) box
        open_box(r0, c0, width + (a != i) * pitch, width + (b != j) * pitch)
        stack.append((a, b))
    if braid > 0.0:
        for i in range(n):
            for j in range(n):
                r0, c0 = 1 + i * pitch, 1 + j * pitch
                for wall in (
                    blocked[r0 + width, c0 : c0 + width] if i + 1 < n else None,
                    blocked[r0 : r0 + width, c0 + width] if j + 1 < n else None,
                ):
                    if wall is not None and wall.all() and rng.random() < braid:
                        wall[:] = False  # a view: opens the wall in ``blocked``
    return blocked


def rooms(size: int, pitch: int, seed: int, door: int = 1) -> np.ndarray:
    """A grid of square rooms, one or two door gaps in each wall between two rooms.

    Wall lines run along every grid row and column ``k * pitch - 1`` (``k = 1, 2, ...``)
    below ``size - 1``, so rooms hold ``pitch - 1`` free cells per side (the last row and
    column of rooms keeps whatever is left up to the map's edge). The map's edge itself is
    not walled. Each wall segment between two neighbouring rooms (between two wall crossings)
    gets one or two gaps of ``door`` cells, drawn uniformly; crossings stay blocked.

    Parameters
    ----------
    size : int
        Side of the square map, in grid cells (>= ``pitch + 1``).
    pitch : int
        Room pitch, in grid cells: ``pitch - 1`` free cells and one wall (>= ``door + 2``).
    seed : int
        Seed of the generator; the same seed gives the same map.
    door : int
        Width of a door gap, in grid cells (>= 1).

    Returns
    -------
    numpy.ndarray
        Boolean ``(size, size)`` array, True where blocked; row 0 is the top map line.

    Raises
    ------
    ValueError
        If ``door < 1``, ``pitch < door + 2`` or ``size < pitch + 1``.
    """
    if door < 1 or pitch < door + 2 or size < pitch + 1:
        raise ValueError(
            f"rooms: need door >= 1, pitch >= door + 2 and size >= pitch + 1; got size "
            f"{size}, pitch {pitch}, door {door}"
        )
    rng = np.random.default_rng(seed)
    lines = list(range(pitch - 1, size - 1, pitch))
    blocked = np.zeros((size, size), dtype=bool)
    blocked[lines, :] = True
    blocked[:, lines] = True
    bounds = [-1, *lines, size]  # room k spans (bounds[k], bounds[k + 1]) exclusive
    for line in lines:
        for k in range(len(bounds) - 1):
            lo, hi = bounds[k] + 1, bounds[k + 1]  # free span of the segment [lo, hi)
            for axis in (0, 1):
                for start in _doors(rng, lo, hi, door):
                    if axis == 0:  # a horizontal wall (grid row ``line``)
                        blocked[line, start : start + door] = False
                    else:  # a vertical wall (grid column ``line``)
                        blocked[start : start + door, line] = False
    return blocked


def _doors(rng: np.random.Generator, lo: int, hi: int, door: int) -> list[int]:
    """First cells of one or two door gaps of ``door`` cells inside ``[lo, hi)``."""
    room = hi - lo - door + 1  # choices of a first cell
    count = 1 + int(rng.integers(2)) if room >= 2 else 1
    picks = rng.choice(room, size=min(count, room), replace=False)
    return sorted(lo + int(p) for p in picks)


def to_movingai(blocked: np.ndarray) -> str:
    """Moving AI map text: the four header lines, then one line per row (``.`` free, ``@``).

    Parameters
    ----------
    blocked : numpy.ndarray
        Boolean ``(H, W)`` array, True where blocked; row 0 is written first (the top).

    Returns
    -------
    str
        The file's text, ending with a newline.
    """
    h, w = blocked.shape
    rows = ["".join("@" if b else "." for b in row) for row in blocked]
    return "\n".join(["type octile", f"height {h}", f"width {w}", "map", *rows]) + "\n"


def map_name(kind: str, size: int, param: int, seed: int) -> str:
    """File name in the Moving AI style: ``maze64-1-0.map``, ``room64-8-0.map``."""
    return f"{kind}{size}-{param}-{seed}.map"


def generate(kind: str, size: int, param: int, seed: int) -> np.ndarray:
    """The map of ``kind``: ``"maze"`` or ``"braid"`` (``param``: width), ``"room"`` (pitch)."""
    if kind == "maze":
        return maze(size, param, seed)
    if kind == "braid":
        return maze(size, param, seed, braid=BRAID)
    if kind == "room":
        return rooms(size, param, seed)
    raise ValueError(f"kind must be 'maze', 'braid' or 'room', got {kind!r}")


def write_set(
    out: Path, seed: int = 0, spec: tuple[tuple[str, int, int], ...] = STANDARD
) -> list[Path]:
    """Write the maps of ``spec`` for ``seed`` into ``out`` (created if missing).

    Parameters
    ----------
    out : pathlib.Path
        Target folder.
    seed : int
        Seed of every map (the name carries it).
    spec : tuple of (str, int, int)
        ``(kind, size, width or pitch)`` per map: :data:`STANDARD` or :data:`LARGE`.

    Returns
    -------
    list of pathlib.Path
        The files written, in the order of ``spec``.
    """
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for kind, size, param in spec:
        path = out / map_name(kind, size, param, seed)
        path.write_text(to_movingai(generate(kind, size, param, seed)))
        paths.append(path)
    return paths


def main(argv: list[str] | None = None) -> None:
    """Command line: ``synthetic_maps.py OUT_DIR [--seed N] [--large]``."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path, help="folder to write the .map files into")
    ap.add_argument("--seed", type=int, default=0, help="seed of every map (default 0)")
    ap.add_argument("--large", action="store_true", help="the 256 and 512 mazes instead")
    args = ap.parse_args(argv)
    if args.seed < 0:
        ap.error("--seed must be >= 0")
    for path in write_set(args.out, args.seed, LARGE if args.large else STANDARD):
        print(path)


if __name__ == "__main__":
    main()
