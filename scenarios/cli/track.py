"""``antpath track BAG``: the tracking table of a recorded run, with JSON, CSV and a picture.

The bag is read and measured before any output is touched (:mod:`scenarios.bags.read`,
:mod:`scenarios.bags.track`); bad input is one :class:`~scenarios.errors.ScenarioError` line
(exit 2) and nothing is written. The outputs then appear together
(:func:`scenarios.outputs.files.output_set`).
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from pathlib import Path
from typing import Any

from antpath.scenarios.cli.common import display, say_to
from antpath.scenarios.errors import ScenarioError, safe_text
from antpath.scenarios.outputs.checks import check_outputs
from antpath.scenarios.outputs.files import json_text, output_set

#: Columns of ``--csv``.
CSV_COLUMNS = ("t_s", "x_m", "y_m", "v_m_s", "cross_track_m", "path")


def _positive(option: str, value: float | None) -> None:
    if value is not None and not (math.isfinite(value) and value > 0.0):
        raise ScenarioError(option, "", f"must be a number > 0, got {value!r}")


def write_track_csv(path: Path, rec: Any, cross: Any) -> None:
    """Write one row per measured pose (:data:`CSV_COLUMNS`, SI units)."""
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(CSV_COLUMNS)
        w.writerows(
            zip(
                rec.t.tolist(),
                rec.xy[:, 0].tolist(),
                rec.xy[:, 1].tolist(),
                rec.v.tolist(),
                cross.tolist(),
                rec.path_index.tolist(),
                strict=True,
            )
        )


def track_figure(rec: Any, result: Any, title: str) -> Any:
    """The map (occupied black, unknown grey), every path and the poses, metric axes."""
    import numpy as np
    from matplotlib.colors import ListedColormap
    from matplotlib.figure import Figure

    from antpath.scenarios.report.plot import DRIVEN_COLOUR, REFERENCE_COLOUR

    fig = Figure(figsize=(8.0, 7.0), layout="constrained")
    ax = fig.subplots()
    if rec.grid is not None:
        g = rec.grid
        x0, y0, x1, y1 = g.extent
        shade = np.where(g.cells >= 50, 2, np.where(g.cells < 0, 1, 0))
        ax.imshow(
            shade,
            origin="lower",
            extent=(x0, x1, y0, y1),
            interpolation="nearest",
            cmap=ListedColormap(["white", "#9c9cb0", "black"]),
            vmin=0,
            vmax=2,
        )
    for i, p in enumerate(rec.paths):
        ax.plot(
            p[:, 0],
            p[:, 1],
            "-",
            color=REFERENCE_COLOUR,
            lw=1.2,
            alpha=0.5 + 0.5 * (i == len(rec.paths) - 1),
            label="path" if i == len(rec.paths) - 1 else None,
        )
    ax.plot(rec.xy[:, 0], rec.xy[:, 1], "-", color=DRIVEN_COLOUR, lw=1.0, label="poses")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    m = result.metrics
    ax.set_title(
        f"{title}\ncross-track RMS {1000 * m.rms_m:.2f} mm, max {1000 * m.max_m:.2f} mm, "
        + ("goal reached" if m.reached_goal else "goal NOT reached"),
        fontsize=9,
    )
    ax.legend(fontsize=7, loc="best")
    return fig


def cmd_track(args: argparse.Namespace) -> int:
    from antpath.scenarios.bags.read import read_recorded
    from antpath.scenarios.bags.track import TrackSettings, measure
    from antpath.scenarios.report.plot import DPI
    from antpath.scenarios.report.tables import tracking_rows

    for option, value in (
        ("--lookahead", args.lookahead),
        ("--cruise", args.cruise),
        ("--goal-tolerance", args.goal_tolerance),
    ):
        _positive(option, value)
    if args.plot is not None and args.plot.suffix.lower() != ".png":
        raise ScenarioError("--plot", "", f"{args.plot}: give a .png file name")
    outputs = [
        (o, p, o != "--plot")
        for o, p in (("--json", args.json), ("--csv", args.csv), ("--plot", args.plot))
        if p is not None
    ]
    check_outputs(outputs, [("bag", args.bag)])
    rec = read_recorded(
        args.bag,
        pose_topic=args.pose_topic,
        plan_topic=args.plan_topic,
        map_topic=args.map_topic or "/map",
        map_required=args.map_topic is not None,
    )
    settings = TrackSettings(args.lookahead, args.cruise, args.goal_tolerance)
    result = measure(rec, settings)
    say = say_to(args)
    print(
        f"bag {display(args.bag)}: {len(rec.t):,} poses on {safe_text(args.pose_topic)} "
        f"over {rec.t[-1] - rec.t[0]:.2f} s, {len(rec.paths)} path(s) on "
        f"{safe_text(args.plan_topic)}",
        file=say,
    )
    if rec.skipped:
        print(f"note: {rec.skipped} pose(s) before the first path not measured", file=sys.stderr)
    src = result.sources
    print(
        f"lookahead {result.lookahead:g} m ({src['lookahead']}), cruise "
        + ("-" if math.isnan(result.cruise) else f"{result.cruise:g} m/s")
        + f" ({src['cruise']}), goal ({src['goal']}), cruise samples ({src['cruise_samples']})",
        file=say,
    )
    figures = result.figures()
    print(tracking_rows(figures), file=say)
    data = {
        "bag": str(args.bag),
        "pose_topic": args.pose_topic,
        "plan_topic": args.plan_topic,
        "poses": len(rec.t),
        "paths": len(rec.paths),
        "lookahead_m": result.lookahead,
        "cruise_m_s": result.cruise,
        "sources": src,
        "tracking": figures,
    }
    with output_set() as out:
        if args.csv is not None:
            out.write(args.csv, lambda tmp: write_track_csv(tmp, rec, result.cross_track))
        if args.plot is not None:
            fig = track_figure(rec, result, safe_text(str(args.bag)))
            out.write(args.plot, lambda tmp: fig.savefig(tmp, dpi=DPI, format="png"))
        if args.json is not None:
            out.text(args.json, json_text(data))
    for path in out.written:
        print(f"wrote {display(path)}", file=say)
    return 0
