"""Occupancy maps of any supported format, and their conservative sampling onto the node grid.

One dispatch (:func:`load_occupancy`) picks the reader by the file's suffix:

* ``.map``: Moving AI benchmark map (:mod:`planner.maps.movingai`), no resolution of its own;
* ``.yaml`` / ``.yml``: ROS map_server pair (:mod:`planner.maps.rosmap`), resolution and origin
  from the YAML;
* ``.png`` / ``.pgm``: a plain image (:mod:`planner.maps.image`), resolution from the scenario.

:func:`node_grid` then puts the planner's lattice of spacing ``G`` over the map: the nodes
are the centres of ``G x G`` squares tiling the map from its lower-left corner, and a node is
blocked when ANY map cell overlapping its square (by more than a boundary) is blocked. With
``G`` equal to the map's resolution each node is one map cell; coarser, a node covers several
cells (conservative downsampling); finer, a cell is covered by several nodes, and a node whose
square straddles the edge of a blocked cell is blocked too, so the blocked area grows by less
than one ``G`` where cell edges do not fall on node-square edges (none when ``resolution / G``
is an integer).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from antpath.inputs import InputError, read_input
from antpath.planner.errors import ConfigError, MapFormatError
from antpath.planner.problem import _check_memory

#: File suffixes by format.
FORMATS = {".map": "movingai", ".yaml": "ros", ".yml": "ros", ".png": "image", ".pgm": "image"}
#: Tolerance, in map cells, under which a node square's edge counts as on a cell edge.
_EDGE_TOL = 1e-9


@dataclass(frozen=True, eq=False)
class OccupancyMap:
    """A map as its file gives it, at its own resolution.

    Attributes
    ----------
    blocked : numpy.ndarray of bool, shape (H, W)
        Occupied cells; row 0 is the bottom of the map (the file's last line or image row).
    unknown : numpy.ndarray of bool, shape (H, W)
        Cells of unknown occupancy (never also ``blocked``); all False for Moving AI maps.
    kind : str
        ``"movingai"``, ``"ros"`` or ``"image"``.
    resolution : float or None
        Metres per cell when the file says (ROS YAML); None otherwise.
    origin : tuple of float or None
        Centre of cell (col 0, bottom row) in metres when the file says (ROS YAML); None
        otherwise.
    source : str
        The file, for messages.
    image : str or None
        The image file a map_server YAML names (an input no output may overwrite); None for
        other formats.
    """

    blocked: NDArray[np.bool_]
    unknown: NDArray[np.bool_]
    kind: str
    resolution: float | None = None
    origin: tuple[float, float] | None = None
    source: str = "<map>"
    image: str | None = None

    @property
    def shape(self) -> tuple[int, int]:
        """``(H, W)`` in cells."""
        return self.blocked.shape  # type: ignore[return-value]


@dataclass(frozen=True, eq=False)
class NodeGrid:
    """The planner's lattice over an occupancy map.

    Attributes
    ----------
    blocked : numpy.ndarray of bool, shape (ny, nx)
        Per node, row 0 at the bottom.
    xmin, ymin : float
        Coordinates of node (0, 0) in metres.
    map_extent : tuple of float
        ``(x0, y0, x1, y1)``: the map's outer edges in metres.
    """

    blocked: NDArray[np.bool_]
    xmin: float
    ymin: float
    map_extent: tuple[float, float, float, float]


def map_format(path: str | Path) -> str:
    """The format of a map file by its suffix (raises :class:`MapFormatError`)."""
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        if Path(path).exists() and not Path(path).is_file():
            try:  # a device, a FIFO or a folder is named as such, whatever its name
                read_input(path, limit=0, what="map file")
            except InputError as exc:
                raise MapFormatError(str(exc)) from None
        raise MapFormatError(
            f"{path}: unsupported map format {suffix or '(no suffix)'!r}; use a Moving AI .map, "
            "a ROS map_server .yaml, or a .png / .pgm image with map.resolution"
        )
    return FORMATS[suffix]


def load_occupancy(
    path: str | Path, max_cells: int | None = None, root: str | Path | None = None
) -> OccupancyMap:
    """Read a map file of any supported format (see the module docstring).

    Parameters
    ----------
    path : str or pathlib.Path
        The map file (``.map``, ``.yaml`` / ``.yml``, ``.png`` / ``.pgm``).
    max_cells : int, optional
        Largest number of cells of a Moving AI map, checked from its header before the rows
        are parsed (images have their own pixel limit, checked before decoding).
    root : str or pathlib.Path, optional
        A folder that stands for ``/``: an absolute image path in a map YAML is read below it
        (maps shipped to a machine without this one's files; :func:`antpath.inputs.rebased`).

    Raises
    ------
    MapFormatError
        One line naming the file (and the key or line) and what is wrong.
    """
    kind = map_format(path)
    if kind == "movingai":
        from antpath.planner.maps.movingai import load_map

        blocked = load_map(path, max_cells=max_cells)
        return OccupancyMap(blocked, np.zeros_like(blocked), "movingai", source=str(path))
    if kind == "ros":
        from antpath.planner.maps.rosmap import load_ros_map

        return load_ros_map(path, root=root)
    from antpath.planner.maps.image import load_image_map

    return load_image_map(path)


def _spans(n_nodes: int, grid: float, resolution: float, n_cells: int) -> tuple[NDArray, NDArray]:
    """First and one-past-last map cell overlapped by each node square along one axis."""
    k = np.arange(n_nodes, dtype=np.float64)
    lo = np.floor(k * grid / resolution + _EDGE_TOL).astype(np.int64)
    hi = np.ceil((k + 1) * grid / resolution - _EDGE_TOL).astype(np.int64)
    hi = np.clip(np.maximum(hi, lo + 1), 1, n_cells)
    return np.clip(lo, 0, n_cells - 1), hi


def downsample_any(blocked: NDArray[np.bool_], grid: float, resolution: float) -> NDArray[np.bool_]:
    """Node mask: a node is blocked when any cell overlapping its ``grid`` square is.

    Parameters
    ----------
    blocked : numpy.ndarray of bool, shape (H, W)
        Map cells, row 0 at the bottom.
    grid : float
        Node spacing ``G`` in metres.
    resolution : float
        Map cell size in metres.

    Returns
    -------
    numpy.ndarray of bool, shape (ny, nx)
        ``nx = floor(W * resolution / G)`` (likewise ``ny``): only whole node squares inside
        the map; a strip narrower than ``G`` at the right and top edges is left out.
    """
    h, w = blocked.shape
    nx = math.floor(w * resolution / grid + _EDGE_TOL)
    ny = math.floor(h * resolution / grid + _EDGE_TOL)
    if nx < 1 or ny < 1:
        raise ConfigError(
            "map.grid",
            f"G = {grid:g} m is larger than the map ({w * resolution:g} m x {h * resolution:g} m)",
        )
    _check_memory(nx, ny)  # before allocating the node mask
    ratio = grid / resolution
    k = round(ratio)
    if k >= 1 and abs(ratio - k) <= _EDGE_TOL * k:  # k x k whole cells per node
        return blocked[: ny * k, : nx * k].reshape(ny, k, nx, k).any(axis=(1, 3))
    inv = round(1.0 / ratio)
    if inv >= 2 and abs(1.0 / ratio - inv) <= _EDGE_TOL * inv:  # each cell = inv x inv nodes
        return np.repeat(np.repeat(blocked, inv, axis=0), inv, axis=1)[:ny, :nx]
    # summed-area table: blocked cells in any rectangle in O(1), overlapping spans allowed
    sat = np.zeros((h + 1, w + 1), dtype=np.int32)
    sat[1:, 1:] = np.cumsum(np.cumsum(blocked, axis=0, dtype=np.int32), axis=1)
    c0, c1 = _spans(nx, grid, resolution, w)
    r0, r1 = _spans(ny, grid, resolution, h)
    r0, r1 = r0[:, None], r1[:, None]
    count = sat[r1, c1] - sat[r0, c1] - sat[r1, c0] + sat[r0, c0]
    return count > 0


def map_cells(
    occ: OccupancyMap,
    grid: float,
    *,
    resolution: float | None = None,
    origin: tuple[float, float] | None = None,
    unknown_blocked: bool = True,
) -> tuple[NDArray[np.bool_], float, tuple[float, float]]:
    """The map's blocked cells as planned (unknown ones too, by default), their size (m) and
    the map's lower-left corner (m); the same resolution and origin rules as :func:`node_grid`."""
    res = occ.resolution if occ.resolution is not None else (resolution or grid)
    ox, oy = occ.origin if occ.origin is not None else (origin or (0.0, 0.0))
    cells = occ.blocked | occ.unknown if unknown_blocked else occ.blocked
    return cells, float(res), (ox - 0.5 * res, oy - 0.5 * res)


def node_grid(
    occ: OccupancyMap,
    grid: float,
    *,
    resolution: float | None = None,
    origin: tuple[float, float] | None = None,
    unknown_blocked: bool = True,
) -> NodeGrid:
    """Lay the node lattice of spacing ``grid`` over a map (module docstring).

    Parameters
    ----------
    occ : OccupancyMap
        The map.
    grid : float
        Node spacing ``G`` in metres.
    resolution : float, optional
        Cell size in metres when the file gives none; default: ``grid`` (one node per cell).
    origin : tuple of float, optional
        Centre of cell (col 0, bottom row) in metres when the file gives none; default (0, 0).
    unknown_blocked : bool
        Count unknown cells as blocked (default) or as free.

    Returns
    -------
    NodeGrid
    """
    cells, res, (x0, y0) = map_cells(occ, grid, resolution=resolution, origin=origin,
                                     unknown_blocked=unknown_blocked)  # fmt: skip
    if res == grid:
        nodes = np.array(cells, dtype=bool)  # one node per cell, exactly
    else:
        nodes = downsample_any(cells, grid, res)
    h, w = occ.shape
    return NodeGrid(
        blocked=nodes,
        xmin=x0 + 0.5 * grid,
        ymin=y0 + 0.5 * grid,
        map_extent=(x0, y0, x0 + w * res, y0 + h * res),
    )
