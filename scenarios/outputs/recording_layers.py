"""The layers of a recording: static map and colony history (``iteration``).

Helpers of :mod:`scenarios.outputs.recording` (the drive on ``sim_time`` is
:mod:`scenarios.outputs.recording_drive`); each function sends one group of fixed entities to an
open :class:`rerun.RecordingStream` with ``send_columns`` (static data with ``log``).
Images are placed in metres by a ``Transform3D`` on their entity: pixel ``(c, r)`` covers
node ``(c, r)``, row 0 at the bottom; the static y-flip on ``world`` turns the map upright.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import rerun as rr
from numpy.typing import NDArray

#: Draw order of the layers (higher on top).
ORDER = {
    "threat_field": -30.0,
    "pheromone": -25.0,
    "occupancy": -20.0,
    "safety": 10.0,
    "plan": 20.0,
    "reference": 22.0,
    "best_path": 25.0,
    "trail": 30.0,
    "threats": 40.0,
    "ends": 50.0,
    "robot": 60.0,
    "lookahead": 70.0,
}
#: Colour of blocked cells (RGBA): light grey, about 12:1 luminance contrast against the
#: viewer's dark background (WCAG ratio; the tests check >= 7:1) and distinct from the
#: inferno threat field and the white plan.
BLOCKED_RGBA = (200, 200, 210, 255)
#: Decades of the threat field shown below its largest value on a usable node.
FIELD_DECADES = 6.0


def node_image_transform(grid: float, xmin: float, ymin: float, factor: int = 1) -> rr.Transform3D:
    """Transform putting pixel (c, r) of a ``factor``-downsampled node image on its nodes."""
    step = grid * factor
    return rr.Transform3D(
        translation=[xmin - 0.5 * grid, ymin - 0.5 * grid, 0.0], scale=[step, step, 1.0]
    )


def circle_points(center: NDArray[np.float64], radius: float, n: int = 48) -> NDArray[np.float64]:
    """The closed circle of ``radius`` (m) round ``center`` (m): ``n + 1`` points, (n + 1, 2)."""
    a = np.linspace(0.0, 2.0 * np.pi, n + 1)
    return np.c_[center[0] + radius * np.cos(a), center[1] + radius * np.sin(a)]


def threat_field_image(
    eps: NDArray[np.float64], usable: NDArray[np.bool_], shape: tuple[int, int]
) -> tuple[NDArray[np.float32], tuple[float, float]]:
    """log10 of the Eq. 5 field as a ``(ny, nx)`` image and its display range.

    Parameters
    ----------
    eps : numpy.ndarray, shape (n,)
        Node threat cost in m^-4 (``inf`` on a threat, 0 without threats).
    usable : numpy.ndarray of bool, shape (n,)
        Usable nodes; the top of the range is the largest field on one of them, so the
        excluded rings around the threats saturate.
    shape : tuple of int
        ``(ny, nx)``.

    Returns
    -------
    image : numpy.ndarray of float32, shape (ny, nx)
        ``log10(eps)``, clipped to the range.
    range : tuple of float
        ``(lo, hi)`` in decades; ``hi - lo <= FIELD_DECADES``.
    """
    with np.errstate(divide="ignore"):
        log_eps = np.log10(eps)
    finite = np.isfinite(log_eps)
    if not finite.any():
        return np.zeros(shape, np.float32), (0.0, 1.0)
    pick = finite & usable
    hi = float(log_eps[pick].max() if pick.any() else log_eps[finite].max())
    lo = max(float(log_eps[finite].min()), hi - FIELD_DECADES)
    if hi <= lo:
        lo = hi - 1.0
    img = np.clip(np.nan_to_num(log_eps, nan=lo, posinf=hi, neginf=lo), lo, hi)
    return img.reshape(shape).astype(np.float32), (lo, hi)


def quantise_pheromone(
    values: NDArray[Any], max_bytes: int
) -> tuple[NDArray[np.uint8], int, NDArray[np.float64]]:
    """Block-max downsample and quantise pheromone snapshots to uint8.

    Evaporation shrinks all pheromone over the iterations, so each snapshot is scaled by its
    own largest value: the picture shows where the colony concentrates, not the decay.

    Parameters
    ----------
    values : numpy.ndarray, shape (K, ny, nx)
        Per-node pheromone at ``K`` iterations.
    max_bytes : int
        Budget of the result; the block size grows until ``K * ny' * nx'`` fits.

    Returns
    -------
    levels : numpy.ndarray of uint8, shape (K, ny', nx')
        ``round(255 tau / tau_max[k])``; 0 only where there is no pheromone (any positive
        value gets at least level 1).
    factor : int
        Block size (1 = full resolution).
    tau_max : numpy.ndarray, shape (K,)
        Pheromone of level 255 in each snapshot.
    """
    v = np.nan_to_num(np.asarray(values, dtype=np.float32), nan=0.0, posinf=0.0, neginf=0.0)
    v = np.clip(v, 0.0, None)
    k, ny, nx = v.shape
    f = 1
    while k * (-(-ny // f)) * (-(-nx // f)) > max_bytes and (f < ny or f < nx):
        f += 1
    if f > 1:
        pad = np.zeros((k, -(-ny // f) * f, -(-nx // f) * f), np.float32)
        pad[:, :ny, :nx] = v
        v = pad.reshape(k, pad.shape[1] // f, f, pad.shape[2] // f, f).max(axis=(2, 4))
    tau_max = v.reshape(k, -1).max(axis=1).astype(np.float64) if v.size else np.zeros(k)
    scale = np.divide(255.0, tau_max, out=np.zeros(k), where=tau_max > 0)[:, None, None]
    levels = np.where(v > 0.0, np.maximum(np.rint(v * scale), 1.0), 0.0)
    return levels.astype(np.uint8), f, tau_max


def depth_format(img: NDArray[Any]) -> rr.components.ImageFormat:
    """rerun's image format of a one-channel ``img`` (uint8 kept as U8, anything else F32)."""
    dtype = "U8" if img.dtype == np.uint8 else "F32"
    return rr.components.ImageFormat(
        width=img.shape[-1], height=img.shape[-2], channel_datatype=dtype
    )


def log_world(rec: rr.RecordingStream, scenario: Any, graph: Any, plan: Any) -> None:
    """Static map entities: threats, safety circles, threat field, occupancy, ends, plan."""
    p = graph.problem
    m = scenario.map
    rec.log("world", rr.Transform3D(scale=[1.0, -1.0, 1.0]), static=True)
    threats = np.asarray(p.threats, dtype=np.float64).reshape(-1, 2)
    if len(threats):
        rec.log(
            "world/threats",
            rr.Points2D(
                threats,
                radii=float(m.threat_radius),
                colors=[220, 40, 40],
                labels=[f"T{i}" for i in range(len(threats))],
                show_labels=True,
                draw_order=ORDER["threats"],
            ),
            static=True,
        )
        rec.log(
            "world/safety",
            rr.LineStrips2D(
                [circle_points(t, float(p.safety_radius)) for t in threats],
                radii=0.04,
                colors=[255, 150, 60],
                draw_order=ORDER["safety"],
            ),
            static=True,
        )
        img, (lo, hi) = threat_field_image(graph.eps, graph.usable, (p.ny, p.nx))
        rec.log(
            "world/threat_field",
            rr.DepthImage(
                img, colormap="inferno", depth_range=[lo, hi], draw_order=ORDER["threat_field"]
            ),
            node_image_transform(p.grid, p.xmin, p.ymin),
            static=True,
        )
    blocked = getattr(scenario, "blocked", None)
    if blocked is not None:
        rgba = np.zeros((*np.asarray(blocked).shape, 4), np.uint8)
        rgba[np.asarray(blocked, dtype=bool)] = BLOCKED_RGBA
        rec.log(
            "world/occupancy",
            rr.Image(rgba, draw_order=ORDER["occupancy"]),
            node_image_transform(p.grid, p.xmin, p.ymin),
            static=True,
        )
    for name, node, color in (
        ("start", graph.start, [40, 200, 60]),
        ("goal", graph.goal, [60, 120, 255]),
    ):
        rec.log(
            f"world/{name}",
            rr.Points2D(
                p.node_xy(node).reshape(1, 2),
                radii=0.5,
                colors=color,
                labels=name,
                show_labels=True,
                draw_order=ORDER["ends"],
            ),
            static=True,
        )
    wp = np.asarray(plan.waypoints, dtype=np.float64).reshape(-1, 2)
    if len(wp) >= 2:
        rec.log(
            "world/plan",
            rr.LineStrips2D(
                [wp],
                radii=0.12,
                colors=[255, 255, 255],
                labels=f"plan ({plan.algorithm})",
                draw_order=ORDER["plan"],
            ),
            static=True,
        )


def log_reference(rec: rr.RecordingStream, smoothed: Any) -> None:
    """Static: the smoothed reference (shortcut and rounded corners) beside the grid plan."""
    ref = smoothed.reference
    rec.log(
        "world/reference",
        rr.LineStrips2D(
            [np.column_stack((ref.x, ref.y))],
            radii=0.08,
            colors=[80, 255, 120],
            labels=f"smoothed ({smoothed.length:.1f} m, {smoothed.slowed} slowed, "
            f"{smoothed.sharp} sharp)",
            draw_order=ORDER["reference"],
        ),
        static=True,
    )


def log_scalars(
    rec: rr.RecordingStream,
    entity: str,
    index: rr.TimeColumn,
    values: NDArray[np.float64],
    names: Sequence[str],
) -> None:
    """Log ``values`` (rows on ``index``, one column per name) as named series at ``entity``."""
    rec.log(entity, rr.SeriesLines(names=list(names)), static=True)
    rec.send_columns(entity, indexes=[index], columns=rr.Scalars.columns(scalars=values))


def log_colony(rec: rr.RecordingStream, graph: Any, plan: Any, max_pheromone_bytes: int) -> None:
    """Timeline ``iteration``: cost and arrival curves, pheromone, best-so-far path."""
    h = plan.history
    for name, label in (
        ("best_cost", "best so far"),
        ("iteration_best_cost", "iteration best"),
        ("arrival_rate", "arrival rate"),
    ):
        y = np.asarray(getattr(h, name), dtype=np.float64)
        it = np.arange(1, len(y) + 1)
        ok = np.isfinite(y)
        if ok.any():
            log_scalars(
                rec,
                f"plots/aco/{name}",
                rr.TimeColumn("iteration", sequence=it[ok]),
                y[ok],
                [label],
            )
    snaps = plan.pheromone
    if snaps is not None and len(snaps.iterations):
        p = graph.problem
        levels, f, tau_max = quantise_pheromone(snaps.values, max_pheromone_bytes)
        rec.log(
            "world/aco/pheromone",
            rr.DepthImage.from_fields(
                format=depth_format(levels),
                colormap="viridis",
                depth_range=[0.0, 255.0],
                draw_order=ORDER["pheromone"],
            ),
            node_image_transform(p.grid, p.xmin, p.ymin, f),
            rr.AnyValues(block=f),
            static=True,
        )
        rec.send_columns(
            "world/aco/pheromone",
            indexes=[rr.TimeColumn("iteration", sequence=np.asarray(snaps.iterations))],
            columns=[
                *rr.DepthImage.columns(buffer=levels.reshape(len(levels), -1)),
                *rr.AnyValues.columns(tau_max=tau_max),
            ],
        )
    paths = plan.extra.get("best_paths") if isinstance(plan.extra, dict) else None
    if not paths and plan.best_iteration > 0 and len(plan.waypoints) >= 2:
        paths = [(plan.best_iteration, plan.waypoints)]
    if paths:
        its = np.array([int(i) for i, _ in paths])
        strips = [np.asarray(w, dtype=np.float64).reshape(-1, 2) for _, w in paths]
        rec.log(
            "world/aco/best_path",
            rr.LineStrips2D.from_fields(
                radii=0.15, colors=[255, 220, 0], draw_order=ORDER["best_path"]
            ),
            static=True,
        )
        rec.send_columns(
            "world/aco/best_path",
            indexes=[rr.TimeColumn("iteration", sequence=its)],
            columns=rr.LineStrips2D.columns(strips=strips).partition([1] * len(strips)),
        )
