"""The paper's figures as PNG files for any scenario, planned and driven through the runner.

* Fig. 1 -- optimal tracks of the scenario's planner (``aco-gf`` on Table I) under several
  weight coefficients ``k`` of Eq. 1, with the exact (Dijkstra) optimum dashed, over the
  threat field and the map.
* Fig. 2 -- best-so-far cost against iteration, ``aco-gf`` against ``ant-system`` (and
  ``paper``, Eq. 6-8 as written), median and inter-quartile range over seeds, with the
  optimum as a horizontal line.
* Fig. 3 -- the robot's cross-track error over time while it drives the scenario's plan.

Every plan comes from :func:`scenarios.loop.runner.plan_scenario` (no generators are made here), so
a panel is the path ``antpath plan`` gives for the same scenario, seed and weight; the plots
take results as input. Plotting functions take results as input (``plot_*``); nothing
here is imported by the planner, controller or simulator. Figures are built on
:class:`matplotlib.figure.Figure` directly (Agg canvas, no pyplot state), so no display is
needed.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from numpy.typing import NDArray

from antpath.scenarios.errors import counted

ProgressFn = Callable[[float, float], None]

#: Weight coefficients of Fig. 1.
WEIGHTS = (0.5, 0.9, 0.99)
#: Algorithms compared in Fig. 2, with their legend labels.
CONVERGENCE = {
    "aco-gf": "ACO-GF (guided)",
    "ant-system": "ant system",
    "paper": "paper, Eq. 6 literal",
    "ant-system/no-limit": "ant system, no L_m",
    "paper/no-limit": "paper, Eq. 6 literal, no L_m",
}
#: Planner overrides of the Fig. 2 variants (``name/variant``): the same colony with the track
#: node limit L_m lifted, to show whether ants that cannot arrive within L_m arrive at all.
VARIANTS: dict[str, dict[str, Any]] = {"no-limit": {"max_nodes": 0}}
#: Most seeds per Fig. 2 curve (``antpath figures --seeds``): each seed plans the scenario once
#: per curve, so 1,000 seeds are 5,000 plans (minutes on Table I, hours on a large map), and
#: the median and inter-quartile band drawn no longer move visibly long before that.
MAX_SEEDS = 1000
#: Matplotlib resolution of the PNGs, dots per inch.
DPI = 150
#: The files :func:`write_figures` writes into its folder (Fig. 3 only with ``tracking``).
FIGURE_FILES = ("fig1_tracks.png", "fig2_convergence.png", "fig3_tracking.png")


def _percent(gap: float) -> str:
    return "0 %" if abs(gap) < 1e-9 else f"{100 * gap:.2g} %"


def plot_tracks(scenario: Any, runs: Sequence[tuple[float, Any, Any, Any]]) -> Figure:
    """Fig. 1: one panel per weight with the colony's track and the exact optimum.

    Parameters
    ----------
    scenario : Scenario
        For the occupancy and the title.
    runs : sequence of (weight, graph, aco, exact)
        Per weight ``k``: the graph it was planned on, the colony's and Dijkstra's
        :class:`~planner.result.PlanResult`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = Figure(figsize=(4.6 * len(runs), 4.9), layout="constrained")
    axes = fig.subplots(1, len(runs), squeeze=False)
    from antpath.scenarios.report.plot import draw_map, draw_paths

    im = None
    draw_count = []
    for ax, (k, graph, aco, exact) in zip(axes[0], runs, strict=True):
        im = draw_map(ax, graph, scenario)
        label = f"{aco.algorithm}, cost {aco.cost:.4g} (gap {_percent(aco.gap)})"
        n_paths = draw_paths(ax, aco, exact, label)
        draw_count.append(n_paths)
        ax.set_title(f"weight k = {k:g}")
        handles, labels = ax.get_legend_handles_labels()
        ax.legend(handles[-n_paths:], labels[-n_paths:], loc="best", fontsize=7,
                  framealpha=0.85)  # fmt: skip
    handles, labels = axes[0][0].get_legend_handles_labels()
    shared = len(handles) - draw_count[0]
    fig.legend(handles[:shared], labels[:shared], loc="outside lower center", ncols=6, fontsize=7,
               frameon=False)  # fmt: skip
    if im is not None:
        fig.colorbar(
            im,
            ax=axes[0].tolist(),
            shrink=0.8,
            label=r"threat field $\log_{10}\,\varepsilon$ (m$^{-4}$), Eq. 5",
        )
    fig.suptitle(f"Fig. 1 - optimal tracks under different weight coefficients ({scenario.name})")
    return fig


def plot_convergence(
    curves: dict[str, NDArray[np.float64]],
    optimum: float,
    title: str = "",
    arrival: dict[str, NDArray[np.float64]] | None = None,
) -> Figure:
    """Fig. 2: best-so-far cost against iteration, median and inter-quartile range over seeds.

    Parameters
    ----------
    curves : dict of str to numpy.ndarray, shape (seeds, iterations)
        Best-so-far cost per algorithm (``inf`` before the first arrival).
    optimum : float
        Exact optimum (Dijkstra) on the same graph.
    title : str
        Suffix of the title.
    arrival : dict of str to numpy.ndarray, shape (seeds, iterations), optional
        Fraction of the ants that arrived per iteration; drawn as a lower panel (mean over
        seeds) when given.

    Returns
    -------
    matplotlib.figure.Figure
    """
    if arrival:
        fig = Figure(figsize=(7.5, 6.4), layout="constrained")
        ax, ax2 = fig.subplots(2, 1, sharex=True, height_ratios=[3, 1.3])
    else:
        fig = Figure(figsize=(7.5, 4.6), layout="constrained")
        ax = fig.subplots()
        ax2 = None
    colors = {"aco-gf": "tab:blue", "ant-system": "tab:orange", "paper": "tab:green"}
    colors |= {f"{k}/{v}": c for k, c in list(colors.items()) for v in VARIANTS}
    finite = [np.asarray(c)[np.isfinite(c)] for c in curves.values()]
    top = max((float(f.max()) for f in finite if f.size), default=optimum)
    if top > 3 * optimum > 0:  # costs spanning more than 3x read better on a log axis
        ax.set_yscale("log")
    for name, c in curves.items():
        c = np.asarray(c, dtype=np.float64)
        it = np.arange(1, c.shape[1] + 1)
        label = CONVERGENCE.get(name, name)
        found = np.isfinite(c)
        if not found.any():
            ax.plot([], [], color=colors.get(name), label=f"{label}: no ant arrived")
            continue
        # quantiles over the seeds that have a path; drawn where at least half have one
        masked = np.where(found, c, np.nan)
        show = found.mean(axis=0) >= 0.5
        with np.errstate(all="ignore"):
            q25, q50, q75 = np.nanpercentile(masked[:, show], [25, 50, 75], axis=0)
        col = colors.get(name)
        ls = "--" if "/" in name else "-"
        median = f"{label}, median of {counted(len(c), 'seed')}"
        ax.plot(it[show], q50, color=col, ls=ls, lw=1.8, label=median)
        ax.fill_between(
            it[show], q25, q75, color=col, alpha=0.25, lw=0, label=f"{label}, inter-quartile range"
        )
    ax.axhline(optimum, color="black", ls="--", lw=1.2, label=f"exact optimum {optimum:.4g}")
    ax.set_ylabel("best-so-far track cost, Eq. 1")
    ax.set_xlim(left=1)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    if ax2 is not None and arrival:
        for name, a in arrival.items():
            a = np.asarray(a, dtype=np.float64)
            ax2.plot(
                np.arange(1, a.shape[1] + 1),
                100 * a.mean(axis=0),
                color=colors.get(name),
                ls="--" if "/" in name else "-",
                lw=1.2,
                label=CONVERGENCE.get(name, name),
            )
        ax2.set_ylabel("ants arrived (%)\nmean over seeds")
        ax2.set_ylim(-5, 105)
        ax2.grid(alpha=0.3)
        ax2.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    (ax2 if ax2 is not None else ax).set_xlabel("iteration")
    ax.set_title("Fig. 2 - best cost against iteration" + (f" ({title})" if title else ""))
    return fig


def plot_tracking(
    t: NDArray[np.float64], error: NDArray[np.float64], metrics: dict[str, Any], title: str = ""
) -> Figure:
    """Fig. 3: the robot's cross-track error over time.

    Parameters
    ----------
    t : numpy.ndarray
        Time in seconds.
    error : numpy.ndarray
        Cross-track error in metres (signed or not).
    metrics : dict
        Tracking metrics (``rms_m``, ``max_m``, ... in metres), shown in the legend.
    title : str
        Suffix of the title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = Figure(figsize=(7.5, 3.8), layout="constrained")
    ax = fig.subplots()
    ax.plot(t, 1000 * np.asarray(error), color="tab:blue", lw=1.0, label="cross-track error")
    if metrics.get("rms_m") is not None:
        ax.axhline(
            1000 * metrics["rms_m"],
            color="tab:red",
            ls="--",
            lw=1,
            label=f"RMS {1000 * metrics['rms_m']:.1f} mm",
        )
    if metrics.get("max_m") is not None:
        ax.axhline(
            1000 * metrics["max_m"],
            color="gray",
            ls=":",
            lw=1,
            label=f"max {1000 * metrics['max_m']:.1f} mm",
        )
    ax.set_xlabel("time (s)")
    ax.set_ylabel("cross-track error (mm)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Fig. 3 - path-tracking error" + (f" ({title})" if title else ""))
    return fig


def _save(fig: Figure, path: Path) -> Path:
    """Write ``fig`` as PNG to ``path`` (a temporary file of an output set)."""
    fig.savefig(path, dpi=DPI, format="png")
    return path


def fig1_runs(
    sc: Any, weights: Sequence[float], tick: Callable[[], None] = lambda: None
) -> list[tuple[float, Any, Any, Any]]:
    """Fig. 1's plans: per weight ``k``, the scenario's planner and the exact optimum.

    Both go through the runner with the scenario's seed and ``cost.weight = k``, so each
    panel shows what ``antpath plan SCENARIO --set cost.weight=k`` gives.

    Returns
    -------
    list of (weight, graph, plan, exact)
    """
    from antpath.scenarios.config.scenario import with_planner
    from antpath.scenarios.loop.runner import plan_scenario

    runs = []
    for k in weights:
        sc_k = replace(sc, cost=replace(sc.cost, weight=float(k)))
        graph, aco = plan_scenario(sc_k)
        tick()
        _, exact = plan_scenario(with_planner(sc_k, algorithm="dijkstra"), graph=graph)
        tick()
        runs.append((float(k), graph, aco, exact))
    return runs


def write_figures(
    out_dir: Path | str,
    *,
    seeds: int = 10,
    progress: ProgressFn | None = None,
    scenario: Any = "paper_table1",
    iterations: int | None = None,
    weights: Sequence[float] = WEIGHTS,
    algorithms: Sequence[str] = tuple(CONVERGENCE),
    tracking: bool = True,
) -> list[Path]:
    """Compute and write the paper's figures as PNG files.

    Parameters
    ----------
    out_dir : pathlib.Path or str
        Folder of the PNGs (created when missing).
    seeds : int
        Colony runs per algorithm in Fig. 2 (seeds ``scenario.seed + i``), 1 to
        :data:`MAX_SEEDS`.
    progress : callable, optional
        ``progress(done, total)`` over the planner runs and the drive.
    scenario : Scenario, str or pathlib.Path
        A loaded scenario, or a scenario name or file (default: the paper's Table I). Every
        plan goes through the runner (:func:`scenarios.loop.runner.plan_scenario`), so Fig. 1 at the
        scenario's weight is the path ``antpath plan`` gives for the same seed.
    iterations : int, optional
        Replaces ``planner.iterations`` (e.g. fewer for quick checks).
    weights : sequence of float
        Weight coefficients ``k`` of Fig. 1.
    algorithms : sequence of str
        Colonies of Fig. 2.
    tracking : bool
        Also drive the robot along the scenario's plan and write Fig. 3.

    Returns
    -------
    list of pathlib.Path
        ``fig1_tracks.png``, ``fig2_convergence.png`` and, with ``tracking``,
        ``fig3_tracking.png`` (not when the scenario has no path: a line on stderr says so)
        (:data:`FIGURE_FILES`). They appear together, once all are drawn
        (:func:`scenarios.outputs.files.output_set`): a failure leaves none of them.
    """
    from antpath import _cleanup
    from antpath.scenarios.config.loader import Scenario, load_scenario, with_planner
    from antpath.scenarios.outputs.files import output_set

    if not 1 <= seeds <= MAX_SEEDS:
        raise ValueError(f"seeds must be from 1 to {MAX_SEEDS:,}, got {seeds!r}")
    out = Path(out_dir)
    _cleanup.make_folder(out)  # removed again if the command ends with nothing in it
    sc = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    if iterations is not None:
        sc = with_planner(sc, iterations=int(iterations))
    total = len(weights) * 2 + len(algorithms) * seeds + (1 if tracking else 0)
    done = 0

    def tick() -> None:
        nonlocal done
        done += 1
        if progress is not None:
            progress(done, total)

    with output_set() as outputs:
        _write_all(outputs, out, sc, seeds, weights, algorithms, tracking, tick)
    return outputs.written


def _write_all(
    outputs: Any,
    out: Path,
    sc: Any,
    seeds: int,
    weights: Sequence[float],
    algorithms: Sequence[str],
    tracking: bool,
    tick: Callable[[], None],
) -> None:
    """Draw the figures of :func:`write_figures` into temporary files of ``outputs``."""
    from antpath.scenarios.config.scenario import with_planner
    from antpath.scenarios.loop.runner import build_scenario_graph, plan_scenario

    fig1, fig2, fig3 = (out / name for name in FIGURE_FILES)
    runs = fig1_runs(sc, weights, tick)
    fig = plot_tracks(sc, runs)
    outputs.write(fig1, lambda tmp: _save(fig, tmp))

    graph = build_scenario_graph(sc)
    curves: dict[str, NDArray[np.float64]] = {}
    arrival: dict[str, NDArray[np.float64]] = {}
    optimum = np.inf
    for name in algorithms:
        rows, arr = [], []
        algorithm, _, variant = name.partition("/")
        config = with_planner(sc, algorithm=algorithm, **VARIANTS.get(variant, {}))
        for i in range(seeds):
            _, res = plan_scenario(replace(config, seed=sc.seed + i), graph=graph)
            rows.append(res.history.best_cost)
            arr.append(res.history.arrival_rate)
            optimum = res.optimal_cost
            tick()
        curves[name], arrival[name] = np.vstack(rows), np.vstack(arr)
    title = f"{sc.name}, k = {sc.cost.weight:g}, {sc.planner.ants} ants"
    fig = plot_convergence(curves, optimum, title, arrival)
    outputs.write(fig2, lambda tmp: _save(fig, tmp))

    if tracking:
        from antpath.scenarios.loop.runner import run_scenario

        run = run_scenario(sc)
        tick()
        if run.drive is not None:
            tr = run.drive.trajectory
            fig = plot_tracking(
                np.asarray(tr.t),
                np.asarray(tr.cross_track),
                run.drive.metrics.to_dict(),
                f"{sc.name}, {run.plan.algorithm} plan",
            )
            outputs.write(fig3, lambda tmp: _save(fig, tmp))
        else:
            import sys

            print(
                f"antpath: fig3_tracking.png not drawn: no path to drive ({run.plan.message})",
                file=sys.stderr,
            )
