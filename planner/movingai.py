"""Reader for grid maps in the Moving AI Lab benchmark format.

Reference: N. Sturtevant, "Benchmarks for Grid-Based Pathfinding", IEEE TCIAIG 4(2), 2012.
The file has four header lines (``type octile``, ``height H``, ``width W``, ``map``) and then
``H`` lines of ``W`` characters; the first map line is the top of the map (largest y).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from antpath.planner.errors import MapFormatError

from antpath._input import InputFileError, read_input

#: Characters that count as passable; every other character is blocked.
FREE_CHARS = frozenset(".GS")


def parse_map(text: str, source: str = "<map>") -> np.ndarray:
    """Parse Moving AI map text into a blocked mask.

    Parameters
    ----------
    text : str
        Contents of a ``.map`` file.
    source : str
        Name used in error messages.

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
    lines = text.splitlines()
    header: dict[str, str] = {}
    i = 0
    while i < len(lines) and lines[i].strip().lower() != "map":
        parts = lines[i].split()
        if len(parts) != 2:
            raise MapFormatError(f"{source}: line {i + 1}: expected 'key value' header line")
        header[parts[0].lower()] = parts[1]
        i += 1
    if i == len(lines):
        raise MapFormatError(f"{source}: no 'map' line after the header")
    try:
        height = int(header["height"])
        width = int(header["width"])
    except KeyError as exc:
        raise MapFormatError(f"{source}: header lacks '{exc.args[0]}'") from None
    except ValueError:
        raise MapFormatError(f"{source}: height and width must be integers") from None
    if height < 1 or width < 1:
        raise MapFormatError(f"{source}: height and width must be >= 1")
    rows = [ln.rstrip("\r\n") for ln in lines[i + 1 :]]
    while rows and not rows[-1].strip():
        rows.pop()
    if len(rows) != height:
        raise MapFormatError(f"{source}: header says height {height}, found {len(rows)} rows")
    blocked = np.empty((height, width), dtype=bool)
    for k, row in enumerate(rows):
        if len(row) != width:
            raise MapFormatError(
                f"{source}: line {i + 2 + k}: expected {width} characters, found {len(row)}"
            )
        blocked[height - 1 - k] = [ch not in FREE_CHARS for ch in row]
    return blocked


def load_map(path: str | Path) -> np.ndarray:
    """Read a ``.map`` file; see :func:`parse_map` for the returned mask."""
    path = Path(path)
    try:
        text = read_input(path, what="map file").decode("utf-8")
    except InputFileError as exc:
        raise MapFormatError(str(exc)) from None
    except UnicodeDecodeError as exc:
        raise MapFormatError(f"{path}: cannot read map file ({exc})") from None
    return parse_map(text, str(path))
