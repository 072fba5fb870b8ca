"""Reader for grid maps in the Moving AI Lab benchmark format.

Reference: N. Sturtevant, "Benchmarks for Grid-Based Pathfinding", IEEE TCIAIG 4(2), 2012.
The file has four header lines (``type octile``, ``height H``, ``width W``, ``map``) and then
``H`` lines of ``W`` characters; the first map line is the top of the map (largest y).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from antpath.inputs import MAX_MAP_BYTES, InputError, read_text_input
from antpath.planner.errors import MapFormatError

#: The header, line by line, in this order (Sturtevant 2012): each line's key and what is
#: expected of it, as the error message says it.
HEADER = (
    ("type", "'type octile'"),
    ("height", "'height H' (H rows, a whole number >= 1)"),
    ("width", "'width W' (W columns, a whole number >= 1)"),
    ("map", "'map'"),
)
#: The terrain characters of the format (Sturtevant 2012): ``.`` and ``G`` ground, ``S``
#: swamp, ``@`` and ``O`` out of bounds, ``T`` trees, ``W`` water. Any other is refused.
TERRAIN_CHARS = ".GS@OTW"
#: Characters that count as passable; the other terrain characters are blocked.
FREE_CHARS = frozenset(".GS")
_TERRAIN = frozenset(TERRAIN_CHARS)


def parse_map(text: str, source: str = "<map>", max_cells: int | None = None) -> np.ndarray:
    """Parse Moving AI map text into a blocked mask.

    Parameters
    ----------
    text : str
        Contents of a ``.map`` file.
    source : str
        Name used in error messages.
    max_cells : int, optional
        Most cells (``height * width``) accepted; checked from the header, before the rows
        are split or any array is allocated.

    Returns
    -------
    numpy.ndarray
        Boolean array of shape ``(H, W)``; ``blocked[r, c]`` is True when the cell in grid row
        ``r`` (counted from the bottom, ``r = H - 1 - line``) and column ``c`` is blocked.

    Raises
    ------
    MapFormatError
        If the header or the grid is malformed; the message names the line.
    """
    height, width, pos = _header(text, source)
    i = len(HEADER)
    if max_cells is not None and height * width > max_cells:
        raise MapFormatError(
            f"{source}: the header declares {height:,} x {width:,} = {height * width:,} cells, "
            f"more than the {max_cells:,} the planner can hold (each cell is a grid node); "
            "crop or downsample the map, or give map.resolution and a coarser map.grid"
        )
    rows = [ln.rstrip("\r\n") for ln in text[pos:].splitlines()]  # at most the file's size
    while rows and not rows[-1].strip():
        rows.pop()
    if len(rows) != height:
        found = f"{len(rows):,} row" + ("" if len(rows) == 1 else "s")
        raise MapFormatError(f"{source}: header says height {height:,}, found {found}")
    for k, row in enumerate(rows):  # every row checked before the mask is allocated
        if len(row) != width:
            raise MapFormatError(
                f"{source}: line {i + 1 + k}: expected {width:,} characters, found {len(row):,}"
            )
    blocked = np.empty((height, width), dtype=bool)
    for k, row in enumerate(rows):
        if not _TERRAIN.issuperset(row):
            col, ch = next((c, ch) for c, ch in enumerate(row, start=1) if ch not in _TERRAIN)
            raise MapFormatError(
                f"{source}: line {i + 1 + k}, column {col}: {ch!r} is not a terrain character; "
                f"allowed: {' '.join(TERRAIN_CHARS)} (. G S passable, @ O T W blocked)"
            )
        blocked[height - 1 - k] = [ch not in FREE_CHARS for ch in row]
    return blocked


def _header(text: str, source: str) -> tuple[int, int, int]:
    """Check the four header lines; ``(height, width, offset of the first grid line)``.

    Keys and ``octile`` are read in any case and the words may be spaced freely (a Windows
    line end's carriage return too); the order and the words themselves are fixed. The grid
    is not split here: its size is checked from the header first.
    """
    pos, sizes = (1 if text.startswith("\ufeff") else 0), {}
    for n, (key, expected) in enumerate(HEADER, start=1):
        end = text.find("\n", pos)
        line = text[pos:] if end < 0 else text[pos:end]
        pos = len(text) if end < 0 else end + 1
        words = [w.lower() for w in line.split()]
        if key in ("height", "width"):
            value = words[1] if len(words) == 2 else ""
            if value.isascii() and value.isdigit() and len(value) > 18:  # int() stops at 4,300
                raise MapFormatError(
                    f"{source}: line {n}: {key} {value[:20]}... ({len(value):,} digits) is far "
                    "more cells than the planner can hold; crop or downsample the map"
                )
            ok = words[:1] == [key] and value.isascii() and value.isdigit() and int(value) >= 1
            sizes[key] = int(value) if ok else 0
        else:
            ok = words == (["type", "octile"] if key == "type" else ["map"])
        if not ok:
            found = repr(line[:60]) if line.strip() else "an empty line"
            found = "the end of the file" if end < 0 and not line.strip() else found
            raise MapFormatError(
                f"{source}: line {n}: expected {expected}, found {found} (a Moving AI header is "
                "'type octile', 'height H', 'width W' and 'map', in that order)"
            )
    return sizes["height"], sizes["width"], pos


def load_map(path: str | Path, max_cells: int | None = None) -> np.ndarray:
    """Read a ``.map`` file; see :func:`parse_map` for the returned mask.

    Parameters
    ----------
    path : str or pathlib.Path
        The map file, read with :func:`antpath.inputs.read_input`: a regular file of at most
        :data:`antpath.inputs.MAX_MAP_BYTES` (a FIFO, device, folder or link loop is refused).
    max_cells : int, optional
        Most cells accepted, checked from the header before allocating.

    Returns
    -------
    numpy.ndarray
        The blocked mask of :func:`parse_map`.
    """
    path = Path(path)
    try:
        text = read_text_input(path, MAX_MAP_BYTES, "map file")
    except InputError as exc:
        raise MapFormatError(str(exc)) from None
    return parse_map(text, str(path), max_cells)
