"""A scenario's map file: read onto the node lattice, shipped to where the scenario runs.

``map.occupancy`` is read relative to the scenario file (or from the files shipped with a
task, :func:`materialise`) and sampled onto the ``map.grid`` lattice; bounds without a map
must be whole multiples of the grid (:func:`check_divides`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path

from antpath.inputs import rebased
from antpath.planner import ConfigError, MapFormatError
from antpath.planner.maps.occupancy import NodeGrid, OccupancyMap, load_occupancy, node_grid
from antpath.planner.problem import OutsideNodes, max_nodes
from antpath.scenarios.config.map_table import MapConfig
from antpath.scenarios.errors import ScenarioError, safe_text


def check_divides(bounds: tuple[float, float, float, float], grid: float, src: str) -> None:
    """Refuse bounds whose spans are not whole multiples of ``grid``: both bounds are nodes."""
    spans = (bounds[2] - bounds[0], bounds[3] - bounds[1])
    steps = [s / grid for s in spans]
    if not all(math.isfinite(k) for k in steps):
        raise ScenarioError(src, "map.grid", "bounds / grid is not finite")
    if all(
        abs(s - round(k) * grid) <= 1e-9 * max(1.0, s) for s, k in zip(spans, steps, strict=True)
    ):
        return
    fit = [
        bounds[0] + math.floor(steps[0] + 1e-9) * grid,
        bounds[1] + math.floor(steps[1] + 1e-9) * grid,
    ]
    raise ScenarioError(
        src,
        "map.grid",
        f"G = {grid:g} m does not divide map.bounds (spans {spans[0]:g} m and {spans[1]:g} m are "
        f"{steps[0]:.4g} and {steps[1]:.4g} steps), so the upper bounds would not be nodes; use "
        f"map.bounds = [{bounds[0]:g}, {bounds[1]:g}, {fit[0]:.6g}, {fit[1]:.6g}] or a grid "
        "that divides both spans",
    )


#: Folder below a task's temporary folder that stands for ``/``: absolute paths a scenario or
#: a map YAML names are written (and read) below it (:func:`antpath.inputs.rebased`).
SHIPPED_ROOT = "root"


def materialise(folder: Path, files: Mapping[str, bytes]) -> Path:
    """Write files given by paths relative to a scenario's folder (or absolute) below ``folder``.

    Parameters
    ----------
    folder : pathlib.Path
        An empty temporary folder.
    files : mapping of str to bytes
        File contents by path relative to the scenario's folder (``../maps/x.map`` too), or
        by absolute path: those go below ``folder / SHIPPED_ROOT``, which stands for ``/``.

    Returns
    -------
    pathlib.Path
        The folder that stands for the scenario's own: every relative path resolves below
        ``folder`` (and never into ``folder / SHIPPED_ROOT``).
    """
    relative = [rel for rel in files if not Path(rel).is_absolute()]
    ups = max((Path(rel).parts.count("..") for rel in relative), default=0)
    base = folder.joinpath(*(["s"] * (ups + 1)))
    for rel, content in files.items():
        if Path(rel).is_absolute():
            target = rebased(folder / SHIPPED_ROOT, rel).resolve()
        else:
            target = (base / rel).resolve()
        if folder.resolve() not in target.parents:
            raise ScenarioError(rel, "map.occupancy", "a shipped file must stay below its folder")
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(content)
    return base


def read_occupancy(
    m: MapConfig, path: Path, folder: Path, root: Path | None = None
) -> tuple[OccupancyMap, NodeGrid]:
    """Read ``map.occupancy`` (any format, relative to ``folder``) onto the ``map.grid`` lattice.

    With ``root`` (shipped files, :func:`materialise`), absolute paths are read below it.
    """
    src = safe_text(str(path))
    assert m.occupancy is not None
    map_path = folder / m.occupancy
    if root is not None and Path(m.occupancy).is_absolute():
        map_path = rebased(root, m.occupancy)
    from antpath.scenarios.bags.occupancy import is_bag, occupancy_from_bag

    if is_bag(map_path):
        occ = occupancy_from_bag(map_path, m.topic or "/map", src, max_cells=max_nodes())
    elif m.topic is not None:
        raise ScenarioError(src, "map.topic", "only with a ROS 2 bag as map.occupancy")
    else:
        try:
            occ = load_occupancy(map_path, max_cells=_max_cells(m), root=root)
        except (MapFormatError, ValueError) as exc:
            raise ScenarioError(src, "map.occupancy", safe_text(str(exc))) from None
    if occ.kind == "ros":
        for key in ("origin", "resolution"):
            if getattr(m, key) is not None:
                raise ScenarioError(
                    src, f"map.{key}", f"the map YAML {map_path.name} gives the {key}; omit it"
                )
    if occ.kind == "image" and m.resolution is None:
        raise ScenarioError(
            src, "map.resolution", "required with an image map: metres per pixel, e.g. 0.05"
        )
    _check_span(occ, m, src, map_path.name)
    try:
        lattice = node_grid(
            occ,
            m.grid,
            resolution=m.resolution,
            origin=m.origin,
            unknown_blocked=m.unknown == "blocked",
        )
    except ConfigError as exc:
        raise ScenarioError(src, exc.field, exc.message) from None
    return occ, lattice


def _max_cells(m: MapConfig) -> int:
    """Most cells of a Moving AI map: one node a cell without ``map.resolution``, else as many
    as an image may have (its nodes, at a coarser ``map.grid``, and its clearance field are
    counted by the budget)."""
    from antpath.planner.maps.image import MAX_PIXELS

    return max_nodes() if m.resolution is None else MAX_PIXELS


def _check_span(occ: OccupancyMap, m: MapConfig, src: str, name: str) -> None:
    """Refuse a map whose cells at their resolution (and origin) reach beyond +-1e9 m, the
    coordinates a scenario accepts (``resolution = 1e300`` overflowed the size message)."""
    from antpath.scenarios.config.map_table import MAX_COORDINATE

    ros = occ.kind == "ros"
    res = occ.resolution if ros else m.resolution
    res = m.grid if res is None else res  # a .map without map.resolution: one node per cell
    origin = (occ.origin if ros else m.origin) or (0.0, 0.0)
    h, w = occ.blocked.shape
    reach = max(abs(o) for o in origin) + res * max(h, w)
    if not reach <= MAX_COORDINATE:  # also inf and nan
        key, where = ("map.occupancy", f"{name}: resolution") if ros else ("map.resolution", "")
        raise ScenarioError(
            src,
            key,
            f"{where + ': ' if where else ''}{w} x {h} cells of {res:g} m"
            f"{' from the origin' if any(origin) else ''} reach {reach:.3g} m, beyond the "
            f"+-{MAX_COORDINATE:g} m a map may span; give the resolution in metres per cell",
        )


def outside_map(
    exc: OutsideNodes, extent: tuple[float, float, float, float], occupancy: str
) -> str:
    """The message of a start or goal outside a map file's nodes: both that extent and the
    map's own (the nodes are the centres of the whole ``map.grid`` squares inside the map)."""
    (x, y), (nx0, nx1, ny0, ny1) = exc.point, exc.nodes
    x0, y0, x1, y1 = extent
    return (
        f"({x:g}, {y:g}) lies outside the map: {safe_text(occupancy)} spans [{x0:g}, {x1:g}] x "
        f"[{y0:g}, {y1:g}] m, its nodes (the centres of whole map.grid squares inside it) "
        f"[{nx0:g}, {nx1:g}] x [{ny0:g}, {ny1:g}] m"
    )
