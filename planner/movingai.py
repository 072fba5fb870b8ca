"""Reader for grid maps in the Moving AI Lab benchmark format.

Reference: N. Sturtevant, "Benchmarks for Grid-Based Pathfinding", IEEE TCIAIG 4(2), 2012.
The file has four header lines (``type octile``, ``height H``, ``width W``, ``map``) and then
``H`` lines of ``W`` characters; the first map line is the top of the map (largest y).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from antpath.planner.errors import MapFormatError

from antpath.inputs import MAX_MAP_BYTES, InputError, read_text_input

#: Most header lines before the ``map`` line (the format has three).
MAX_HEADER_LINES = 16
#: Characters that count as passable; every other character is blocked.
FREE_CHARS = frozenset(".GS")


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
    header: dict[str, str] = {}
    pos, i = 0, 0
    while True:  # the header only: the grid is not split before its size is checked
        end = text.find("\n", pos)
        if end < 0 or i >= MAX_HEADER_LINES:
            raise MapFormatError(f"{source}: no 'map' line after the header")
        line = text[pos:end]
        pos, i = end + 1, i + 1
        if line.strip().lower() == "map":
            break
        parts = line.split()
        if len(parts) != 2:
            raise MapFormatError(f"{source}: line {i}: expected 'key value' header line")
        header[parts[0].lower()] = parts[1]
    try:
        height = int(header["height"])
        width = int(header["width"])
    except KeyError as exc:
        raise MapFormatError(f"{source}: header lacks '{exc.args[0]}'") from None
    except ValueError:
        raise MapFormatError(f"{source}: height and width must be integers") from None
    if height < 1 or width < 1:
        raise MapFormatError(f"{source}: height and width must be >= 1")
    if max_cells is not None and height * width > max_cells:
        raise MapFormatError(
            f"{source}: the header declares {height:,} x {width:,} = {height * width:,} cells, "
            f"more than the {max_cells:,} the planner can hold (each cell is a grid node); "
            "crop or downsample the map"
        )
    if height * (width + 1) > len(text) - pos + 1:
        raise MapFormatError(
            f"{source}: header says height {height:,}, width {width:,}, but the file holds "
            f"only {len(text) - pos:,} characters after the header"
        )
    rows = [ln.rstrip("\r\n") for ln in text[pos:].splitlines()]
    while rows and not rows[-1].strip():
        rows.pop()
    if len(rows) != height:
        raise MapFormatError(f"{source}: header says height {height}, found {len(rows)} rows")
    blocked = np.empty((height, width), dtype=bool)
    for k, row in enumerate(rows):
        if len(row) != width:
            raise MapFormatError(
                f"{source}: line {i + 1 + k}: expected {width} characters, found {len(row)}"
            )
        blocked[height - 1 - k] = [ch not in FREE_CHARS for ch in row]
    return blocked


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
