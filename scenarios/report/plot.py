"""A picture of any scenario: map, threat field, plan, exact optimum and the driven trajectory.

``antpath plot SCENARIO [--run RESULT.json] [--out FILE.png]`` plans the scenario through the
runner (the same path ``antpath plan`` prints for the same seed and overrides), solves the
exact optimum on the same graph, and draws both over the map with metric axes. Given the JSON
of ``antpath run``, it also draws the trajectory the robot drove (from the trajectory CSV the
JSON names, read by :mod:`scenarios.report.run_result`), after checking the run is of the
same scenario, seed and plan.

Plotting functions take results as input; :func:`write_plot` is the composition step.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib import patheffects
from matplotlib.collections import LineCollection
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from numpy.typing import NDArray

from antpath.scenarios.report.run_result import check_run_plan, read_run

#: Matplotlib resolution of the PNGs, dots per inch.
DPI = 150
#: Colour of blocked nodes: dark slate, opaque, so walls read at a glance over the field; the
#: map's own occupied and unknown cells (when its resolution is not G) are drawn over them.
BLOCKED_COLOUR, OCCUPIED_COLOUR, UNKNOWN_COLOUR = "#4a4a5e", "black", "#9c9cb0"
#: Colours of the plan, the exact optimum and the driven trajectory.
PLAN_COLOUR, OPTIMUM_COLOUR, DRIVEN_COLOUR = "tab:blue", "black", "tab:green"
#: Colour of the smoothed reference the robot follows.
REFERENCE_COLOUR = "tab:orange"
#: Colours of the free nodes where the robot's body does not fit, and where it cannot turn.
NO_FIT_COLOUR, NARROW_COLOUR = "#f4c7c3", "#fbe9d0"
_OUTLINE = patheffects.withStroke(linewidth=2, foreground="white")


def _extent(p: Any) -> tuple[float, float, float, float]:
    g = p.grid
    return (p.xmin - g / 2, p.xmin + (p.nx - 0.5) * g, p.ymin - g / 2, p.ymin + (p.ny - 0.5) * g)


def _draw_cells(ax: Any, mask: Any, extent: Any, colour: str, label: str) -> None:
    """Paint the True cells of ``mask`` (row 0 at the bottom) opaque in ``colour``."""
    if not np.any(mask):
        return
    ax.imshow(
        np.ma.masked_where(~np.asarray(mask), np.ones(np.shape(mask))),
        origin="lower",
        extent=extent,
        cmap=ListedColormap([colour]),
        vmin=0,
        vmax=1,
        interpolation="nearest",
    )
    ax.fill([], [], color=colour, label=label)  # legend entry only


def _default_rules(graph: Any) -> Any:
    """The body's rules to shade: the graph's own, or for a guide graph with narrow turns
    (:mod:`antpath.planner.smoothing.passages`) the default ones it relaxes."""
    body = getattr(graph, "body", None)
    fp = graph.problem.footprint if body is not None else None
    if fp is None or not fp.narrow_turns:
        return body
    from dataclasses import replace

    from antpath.planner.body.footprint import node_rules

    p = graph.problem
    xy = p.node_xy(np.arange(p.n, dtype=np.int64))
    return node_rules(p.field(), replace(fp, narrow_turns=False), xy, p.grid, (p.ny, p.nx))


def draw_map(ax: Any, graph: Any, scenario: Any = None, label_threats: bool = True) -> Any:
    """Draw the threat field (log10 of Eq. 5), blocked cells, threats, start and goal on ``ax``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    graph : Graph
        The planning graph (its problem, ``eps`` in m^-4 and ``usable``).
    scenario : Scenario, optional
        With an occupancy map at another resolution than ``G``, its occupied and unknown
        cells are drawn over the blocked nodes.
    label_threats : bool
        Write ``T1``, ``T2``, ... beside the threats (skipped beyond 30 threats).

    Returns
    -------
    matplotlib.image.AxesImage or None
        The field image (for a colour bar); None without threats.
    """
    from antpath.scenarios.outputs.recording_layers import threat_field_image

    p = graph.problem
    extent = _extent(p)
    im = None
    if len(p.threats):
        img, (lo, hi) = threat_field_image(graph.eps, graph.usable, (p.ny, p.nx))
        im = ax.imshow(
            img,
            origin="lower",
            extent=extent,
            cmap="YlOrRd",
            vmin=lo,
            vmax=hi,
            interpolation="bilinear",
            alpha=0.9,
        )
    body = _default_rules(graph)
    if body is not None:  # where the body does not fit, and where it cannot turn in place
        free = ~p.blocked
        _draw_cells(ax, free & ~body.usable.reshape(p.ny, p.nx), extent, NO_FIT_COLOUR,
                    "robot does not fit (body + robot.clearance)")  # fmt: skip
        _draw_cells(ax, free & body.usable.reshape(p.ny, p.nx) & ~body.wide.reshape(p.ny, p.nx),
                    extent, NARROW_COLOUR, "no turning in place (straight runs only)")  # fmt: skip
    _draw_cells(ax, p.blocked, extent, BLOCKED_COLOUR, "blocked node")
    occ = getattr(scenario, "occupancy", None)
    ext = getattr(scenario, "map_extent", None)
    if occ is not None and ext is not None and not np.array_equal(occ.blocked, p.blocked):
        # the map at its own resolution over the nodes, to show the conservative sampling
        box = (ext[0], ext[2], ext[1], ext[3])
        _draw_cells(ax, occ.unknown, box, UNKNOWN_COLOUR, "unknown in the map")
        _draw_cells(ax, occ.blocked, box, OCCUPIED_COLOUR, "occupied in the map")
    threats = np.asarray(p.threats).reshape(-1, 2)
    turn = np.linspace(0.0, 2.0 * np.pi, 65)  # safety circles as one collection of 64-gons:
    ring = p.safety_radius * np.stack((np.cos(turn), np.sin(turn)), axis=1)  # 20,000 patches
    circles = LineCollection(threats[:, None, :] + ring[None], colors="tab:red", lw=0.8)
    ax.add_collection(circles, autolim=False)  # added one by one took 40 s
    labels = threats if label_threats and len(threats) <= 30 else threats[:0]
    for i, (tx, ty) in enumerate(labels):
        ax.annotate(
            f"T{i}", (tx, ty), xytext=(4, 4), textcoords="offset points", fontsize=7,
            path_effects=[_OUTLINE],
        )  # fmt: skip
    if len(threats):
        ax.plot(*threats.T, "o", color="darkred", ms=3.5, label="threat (safety circle)")
    ax.plot(*p.start, "s", color="limegreen", mec="black", ms=7, label="start", zorder=6)
    ax.plot(*p.goal, "*", color="gold", mec="black", ms=12, label="goal", zorder=6)
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    return im


def _draw_body(ax: Any, scenario: Any, xy: Any, heading: float, label: str, colour: str) -> None:
    """The robot's outline (``robot.length x robot.width``) at a pose."""
    r = scenario.robot
    hl, hw = 0.5 * r.length, 0.5 * r.width
    c, s = math.cos(heading), math.sin(heading)
    corners = np.array([(-hl, -hw), (hl, -hw), (hl, hw), (-hl, hw), (-hl, -hw)])
    pts = np.asarray(xy, dtype=float) + corners @ np.array([[c, s], [-s, c]])
    ax.plot(*pts.T, "-", color=colour, lw=1.2, zorder=7, label=label)


def draw_paths(ax: Any, plan: Any, exact: Any, label: str) -> int:
    """Draw the exact optimum (dashed) and the plan (a wide translucent band) on ``ax``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    plan, exact : PlanResult
        The planner's result (not drawn when it is ``exact`` itself) and Dijkstra's.
    label : str
        Legend label of the plan.

    Returns
    -------
    int
        Legend entries added (the last ones of ``ax``).
    """
    n = 0
    if exact.solved:
        n += 1
        ax.plot(*exact.waypoints.T, "--", color=OPTIMUM_COLOUR, lw=1.6, zorder=4,
                label=f"exact optimum, cost {exact.cost:.4g}")  # fmt: skip
    if plan.solved and plan is not exact:
        n += 1
        ax.plot(*plan.waypoints.T, "-", color=PLAN_COLOUR, lw=4.0, alpha=0.5, zorder=3,
                label=label)  # fmt: skip
    elif not plan.solved:
        n += 1
        ax.plot([], [], "-", color=PLAN_COLOUR, label=f"{plan.algorithm}: no path")
    return n


def _gap(gap: float) -> str:
    return "0 %" if abs(gap) < 1e-9 else f"{100 * gap:.2g} %"


def plot_plan(
    scenario: Any,
    graph: Any,
    plan: Any,
    exact: Any,
    driven: NDArray[np.float64] | None = None,
    tracking: dict[str, Any] | None = None,
    smoothed: Any = None,
) -> Figure:
    """The map with the plan, the exact optimum, the smoothed reference and the driven path.

    Parameters
    ----------
    scenario : Scenario
        For the title, and its ``[[events]]`` (:func:`scenarios.report.plot_events.draw_events`).
    graph : Graph
    plan, exact : PlanResult
        The planner's result and Dijkstra's on the same graph.
    driven : numpy.ndarray, shape (T, 2) or (T, 3), optional
        Driven robot positions in metres (and headings in radians: the body is then drawn
        where it came closest to a wall).
    tracking : dict, optional
        Tracking metrics (``rms_m``, ``final_error_m``, ... in metres) for the title.
    smoothed : Smoothed, optional
        The smoothed plan; its reference is drawn over the plan.

    Returns
    -------
    matplotlib.figure.Figure
    """
    p = graph.problem
    w, h = p.nx * p.grid, p.ny * p.grid
    width = 8.0
    height = min(12.0, max(4.5, 0.7 * width * h / w + 2.0))
    fig = Figure(figsize=(width, height), layout="constrained")
    ax = fig.subplots()
    im = draw_map(ax, graph, scenario)
    from antpath.scenarios.report.plot_events import draw_events

    before = " before the events" if draw_events(ax, scenario) else ""
    draw_paths(ax, plan, exact, f"plan{before} ({plan.algorithm}), {len(plan.waypoints)} waypoints")
    if smoothed is not None:
        ref = smoothed.reference
        ax.plot(ref.x, ref.y, "-", color=REFERENCE_COLOUR, lw=1.4, zorder=4.5,
                label=f"smoothed ({smoothed.length:.1f} m, {smoothed.corners} corners, "
                f"{smoothed.slowed} slowed)")  # fmt: skip
    if plan.solved:
        start = plan.waypoints[0]
        d = plan.waypoints[1] - start
        _draw_body(ax, scenario, start, math.atan2(d[1], d[0]), "body at the start", "black")
    if driven is not None and len(driven):
        driven = np.asarray(driven)
        ax.plot(
            *driven[:, :2].T,
            "-",
            color=DRIVEN_COLOUR,
            lw=1.1,
            zorder=5,
            label="driven trajectory",
        )
        if driven.shape[1] >= 3:
            from antpath.planner.body.footprint import closest_pose

            r = scenario.robot
            i, d = closest_pose(scenario.clearance, r.length, r.width, driven[:, :2], driven[:, 2])
            if i >= 0:
                _draw_body(ax, scenario, driven[i, :2], float(driven[i, 2]),
                           f"body at its closest to a wall ({d:.3f} m)", "tab:red")  # fmt: skip
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncols=3, fontsize=7, frameon=False)
    if im is not None:
        fig.colorbar(
            im, ax=ax, shrink=0.8, label=r"threat field $\log_{10}\,\varepsilon$ (m$^{-4}$)"
        )
    title = f"{scenario.name} (seed {scenario.seed}, G = {p.grid:g} m, k = {p.weight:g})"
    if plan.solved:
        title += (
            f"\n{plan.algorithm}: cost {plan.cost:.4g}, length {plan.length:.1f} m, "
            f"optimum {plan.optimal_cost:.4g}, gap {_gap(plan.gap)}"
        )
    else:
        title += f"\n{plan.algorithm}: no path"
    if tracking:
        rms, fin = tracking.get("rms_m"), tracking.get("final_error_m")
        parts = [
            f"cross-track RMS {1000 * rms:.2f} mm" if rms is not None else "",
            f"final error {1000 * fin:.2f} mm" if fin is not None else "",
            "goal reached" if tracking.get("reached_goal") else "goal NOT reached",
        ]
        title += "\ndriven: " + ", ".join(x for x in parts if x)
    ax.set_title(title, fontsize=9)
    return fig


def write_plot(scenario: Any, out: Path, run_json: Path | None = None) -> tuple[Path, Any]:
    """Plan ``scenario`` through the runner, solve the optimum, draw and write ``out`` (PNG).

    Returns
    -------
    path : pathlib.Path
    plan : PlanResult
    """
    from antpath.scenarios.config.scenario import with_planner
    from antpath.scenarios.loop.runner import plan_scenario, smooth_plan
    from antpath.scenarios.outputs.files import atomic_path

    run = read_run(run_json, scenario) if run_json is not None else None  # fail before work
    graph, plan = plan_scenario(scenario)
    smoothed = smooth_plan(scenario, graph, plan)
    exact = plan
    if plan.algorithm != "dijkstra":
        _, exact = plan_scenario(with_planner(scenario, algorithm="dijkstra"), graph=graph)
    driven, tracking = (None, None)
    if run is not None:
        assert run_json is not None
        check_run_plan(run_json, run[0], plan)
        driven, tracking = run[1], run[0].get("tracking") or {}
    fig = plot_plan(scenario, graph, plan, exact, driven, tracking, smoothed)
    with atomic_path(out) as tmp:
        fig.savefig(tmp, dpi=DPI, format="png", bbox_inches="tight", pad_inches=0.15)
    return Path(out), plan
