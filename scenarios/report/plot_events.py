"""The ``[[events]]`` of a scenario drawn on its map (``antpath plot``).

The plan drawn by ``antpath plot`` is the one made before any event; the events show what
changes afterwards, each labelled with its time:

* an added threat: a purple cross with its safety circle dashed (and, with ``detect_range``,
  the range within which the robot learns of it, dotted), labelled ``new, t = 12 s``;
* a removed threat: a purple ring round the original threat, labelled ``removed, t = 80 s``;
* a block: its rectangle hatched in purple, labelled ``blocked, t = 3 s``.

Each kind present gets one legend entry.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib import patheffects
from matplotlib.patches import Circle, Rectangle

#: Colour of everything that happens during the run (not in the initial world).
EVENT_COLOUR = "#7b2cbf"
#: Legend labels of the event kinds.
LABELS = {
    "add_threat": "threat added at t (event)",
    "remove_threat": "threat removed at t (event)",
    "block": "blocked at t (event)",
    "detect_range": "sensed within detect_range",
}
_OUTLINE = patheffects.withStroke(linewidth=2.5, foreground="white")


def _time(t: float) -> str:
    return f"t = {t:g} s"


def _label(ax: Any, xy: tuple[float, float], text: str) -> None:
    ax.annotate(
        text,
        xy,
        xytext=(6, -10),
        textcoords="offset points",
        fontsize=7,
        color=EVENT_COLOUR,
        fontweight="bold",
        path_effects=[_OUTLINE],
        zorder=7,
    )


def draw_events(ax: Any, scenario: Any) -> list[str]:
    """Draw ``scenario.events`` on ``ax`` (module docstring) with one legend entry per kind.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes in metres (as :func:`scenarios.report.plot.draw_map` sets them up).
    scenario : Scenario
        Its ``events``, ``map.threats`` (for removed threats) and ``map.safety_radius``.

    Returns
    -------
    list of str
        The kinds drawn, in the order of :data:`LABELS` (empty without events).
    """
    events = tuple(getattr(scenario, "events", ()) or ())
    if not events:
        return []
    threats = np.asarray(scenario.map.threats, dtype=float).reshape(-1, 2)
    safety = float(scenario.map.safety_radius)
    seen: set[str] = set()

    def label(kind: str) -> str | None:  # the first of each kind carries the legend entry
        if kind in seen:
            return None
        seen.add(kind)
        return LABELS[kind]

    for ev in events:
        if ev.kind == "add_threat":
            x, y = ev.add_threat
            ax.add_patch(
                Circle((x, y), safety, fill=False, ls="--", lw=1.0, color=EVENT_COLOUR, zorder=6)
            )
            if ev.detect_range is not None:
                ax.add_patch(
                    Circle(
                        (x, y),
                        ev.detect_range,
                        fill=False,
                        ls=":",
                        lw=1.0,
                        color=EVENT_COLOUR,
                        zorder=6,
                        label=label("detect_range"),
                    )
                )
            ax.plot(
                x,
                y,
                "X",
                color=EVENT_COLOUR,
                mec="white",
                mew=0.8,
                ms=9,
                zorder=6.5,
                label=label("add_threat"),
            )
            _label(ax, (x, y), f"new, {_time(ev.time)}")
        elif ev.kind == "remove_threat":
            x, y = threats[ev.remove_threat]
            ax.plot(
                x,
                y,
                "o",
                mfc="none",
                mec=EVENT_COLOUR,
                mew=1.6,
                ms=11,
                zorder=6.5,
                label=label("remove_threat"),
            )
            _label(ax, (x, y), f"removed, {_time(ev.time)}")
        else:
            x0, y0, x1, y1 = ev.block
            ax.add_patch(
                Rectangle(
                    (x0, y0),
                    x1 - x0,
                    y1 - y0,
                    fill=False,
                    hatch="////",
                    ec=EVENT_COLOUR,
                    lw=1.2,
                    zorder=6,
                    label=label("block"),
                )
            )
            _label(ax, (x0, y1), f"blocked, {_time(ev.time)}")
    return [k for k in LABELS if k in seen]
