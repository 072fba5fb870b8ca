"""Plain-text summaries of plans and tracking runs, for the terminal."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    from antpath.planner import PlanResult


def table(rows: Sequence[Sequence[Any]], header: Sequence[str]) -> str:
    """Left-aligned text table with a rule under the header."""
    cells = [[str(h) for h in header]] + [[str(c) for c in r] for r in rows]
    widths = [max(len(r[i]) for r in cells) for i in range(len(header))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip() for r in cells]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def _f(x: float | None, fmt: str) -> str:
    return "-" if x is None or x != x or x in (float("inf"), float("-inf")) else format(x, fmt)


def plan_rows(plans: Sequence[PlanResult]) -> str:
    """Table of plans: algorithm, cost, length, threat cost, optimum, gap, arrival, time.

    Each column names its unit: ``cost_eq1`` and ``optimum_eq1`` are Eq. 1's mix of the two
    (``k * threat + (1 - k) * length``), ``threat_m^-3`` the threat integral of Eq. 4-5.
    """
    rows = [
        (
            p.algorithm,
            p.status,
            _f(p.cost, ".4f"),
            _f(p.length, ".2f"),
            _f(p.threat_cost, ".4g"),
            _f(p.optimal_cost, ".4f"),
            _f(100 * p.gap, ".2f") if p.solved else "-",
            f"{100 * p.arrival_rate:.1f}",
            p.best_iteration,
            f"{1000 * p.time_s:.1f}",
        )
        for p in plans
    ]
    header = (
        "algorithm",
        "status",
        "cost_eq1",  # Eq. 1: k * threat (m^-3) + (1 - k) * length (m)
        "length_m",
        "threat_m^-3",  # the integral of sum 1 / d^4 along the path
        "optimum_eq1",
        "gap_%",
        "arrival_%",
        "best_iter",
        "time_ms",
    )
    return table(rows, header)


def smoothing_line(plan: PlanResult, smoothed: Any) -> str:
    """One line on the smoothed path: length and cost beside the plan's, corner counts."""
    saved = plan.length - smoothed.length
    return (
        f"smoothed: length {smoothed.length:.2f} m ({saved:.2f} m shorter than the plan), "
        f"cost {smoothed.cost:.4f} (plan {plan.cost:.4f}); {smoothed.corners} corners rounded, "
        f"{smoothed.slowed} tighter than the turn radius (slowed), {smoothed.sharp} kept sharp"
    )


def tracking_rows(metrics: dict[str, Any]) -> str:
    """Two-column table of the tracking figures (``TrackingMetrics.to_dict()``)."""
    labels = {
        "rms_m": ("cross-track RMS", 1000, "mm"),
        "max_m": ("cross-track max", 1000, "mm"),
        "steady_state_m": ("steady-state error", 1000, "mm"),
        "final_error_m": ("final position error", 1000, "mm"),
        "time_to_goal_s": ("time to goal", 1, "s"),
        "distance_m": ("distance driven", 1, "m"),
        "energy_j": ("motor energy", 1, "J"),
        "min_clearance_m": ("min clearance to a post", 1, "m"),
        "contacts": ("contacts", 1, ""),
        "reached_goal": ("goal reached", 1, ""),
        "speed_deviation": ("speed deviation from cruise", 100, "%"),
        "plan_deviation_max_m": ("max distance from the grid plan", 1, "m"),
        "corner_overshoot_m": ("corner overshoot", 1000, "mm"),
        "time_overhead": ("time over length / cruise", 100, "%"),
        "min_wall_clearance_m": ("min clearance of the body to walls", 1, "m"),
    }
    rows = []
    for key, value in metrics.items():
        label, scale, unit = labels.get(key, (key, 1, ""))
        if isinstance(value, bool) or value is None:
            text = str(value).lower() if value is not None else "-"
        elif not math.isfinite(value):  # undefined (no goal reached) or none (no posts)
            text = "-"
        elif isinstance(value, int):
            text = str(value)
        elif unit == "mm" and abs(value) >= 1.0:  # a stuck robot metres away: say metres
            text, unit = f"{value:.3f}", "m"
        else:
            text = f"{value * scale:.3f}"
        rows.append((label, text, unit))
    return table(rows, ("tracking", "value", "unit"))


def event_rows(events: Sequence[dict[str, Any]]) -> str:
    """Table of the run's events (the run JSON's ``events`` entries); cost and optimum are
    Eq. 1 of the route from the re-plan point to the goal."""

    def pct(x: float | None) -> str:
        return _f(None if x is None else 100 * (x if abs(x) > 1e-9 else 0.0), ".2f")

    rows = [
        (
            i,
            e["kind"],
            _f(e["time_s"], ".2f"),
            _f(e["detected_s"], ".2f"),
            _f(None if e["compute_s"] is None else 1000 * e["compute_s"], ".1f"),
            e["iterations"],
            _f(e["cost"], ".4f"),
            _f(e["optimal_cost"], ".4f"),
            pct(e["gap"]),
            pct(e["cold_gap"]),
            _f(e["extra_distance_m"], ".2f"),
            _f(e["min_clearance_m"], ".2f"),
        )
        for i, e in enumerate(events)
    ]
    header = ("event", "kind", "time_s", "detected_s", "compute_ms", "iters",
              "cost_eq1_from_replan", "optimum_eq1_from_replan",  # the route left to drive
              "gap_%", "cold_gap_%", "extra_m", "clearance_m")  # fmt: skip
    return table(rows, header)
