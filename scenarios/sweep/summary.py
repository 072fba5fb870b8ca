"""The sweep's summary: per setting the median and spread of each figure, and the best setting.

Spread is the inter-quartile range ``[25th, 75th percentile]`` over the seeds and the worst
value. Gaps are summarised over the tasks that found a path (the ``solved`` count says how
many); the best setting of a scenario is the one that solved most often, then the lowest
median gap, then the lowest 75th percentile, then the lowest worst gap, then the highest
median arrival rate.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from antpath.scenarios.sweep.task import ERROR

#: Figures summarised: column, label, scale to the unit shown, unit. ``Eq. 1`` is the
#: paper's mix ``k * threat (m^-3) + (1 - k) * length (m)``.
FIGURES = (
    ("gap", "gap", 100.0, "%"),
    ("arrival_rate", "arrival", 100.0, "%"),
    ("cost", "cost", 1.0, "Eq. 1"),
    ("length", "length", 1.0, "m"),
    ("threat_cost", "threat", 1.0, "m^-3"),
    ("track_rms_m", "tracking RMS", 1000.0, "mm"),
)
#: Each unit as a CSV column's suffix says it.
CSV_UNITS = {"%": "pct", "Eq. 1": "eq1", "m": "m", "m^-3": "per_m3", "mm": "mm"}
#: Figures whose worst value is the lowest.
HIGHER_IS_BETTER = ("arrival_rate",)


@dataclass(frozen=True)
class Spread:
    """Quartiles and worst value of one figure over a setting's seeds (in the shown unit)."""

    n: int
    q25: float
    median: float
    q75: float
    worst: float

    @classmethod
    def of(cls, values: Sequence[float | None], scale: float, low_worst: bool = False) -> Spread:
        """The spread of the values that are present (missing: no path, or failed).

        ``low_worst``: the worst value is the lowest (an arrival rate), else the highest.
        """
        v = np.array([x for x in values if x is not None], dtype=float) * scale
        if v.size == 0:
            return cls(0, *(np.nan,) * 4)
        q25, med, q75 = np.percentile(v, [25, 50, 75])
        worst = v.min() if low_worst else v.max()
        return cls(int(v.size), float(q25), float(med), float(q75), float(worst))


@dataclass(frozen=True)
class SettingSummary:
    """One setting (scenario and swept values) over its seeds."""

    scenario: str
    settings: tuple[tuple[str, Any], ...]
    tasks: int
    solved: int
    failed: int
    figures: dict[str, Spread]
    compute_s: float

    def label(self) -> str:
        """``key=value, ...`` of the swept keys."""
        return ", ".join(f"{k}={v}" for k, v in self.settings) or "(scenario as written)"

    def rank(self) -> tuple[float, ...]:
        """Sort key of the best setting: most solved, then lowest median / q75 / worst gap
        (to 0.0001 %: rounding-level differences do not decide), then highest median arrival."""
        g, a = self.figures["gap"], self.figures["arrival_rate"]
        gaps = (round(x, 4) if np.isfinite(x) else float("inf") for x in (g.median, g.q75, g.worst))
        arrival = -a.median if np.isfinite(a.median) else 0.0
        return (-self.solved / max(self.tasks, 1), *gaps, round(arrival, 4))


def summarize(rows: Sequence[dict[str, Any]], keys: Sequence[str]) -> list[SettingSummary]:
    """Group the table's rows by scenario and swept keys, in the order they first appear."""
    groups: dict[tuple[Any, ...], list[dict[str, Any]]] = {}
    for r in rows:
        groups.setdefault((r["scenario"], *(r[k] for k in keys)), []).append(r)
    out = []
    for (scenario, *values), rs in groups.items():
        figs = {
            col: Spread.of([r.get(col) for r in rs], scale, col in HIGHER_IS_BETTER)
            for col, _, scale, _ in FIGURES
            if col in rs[0]
        }
        out.append(
            SettingSummary(
                scenario=scenario,
                settings=tuple(zip(keys, values, strict=True)),
                tasks=len(rs),
                solved=sum(r["status"] == "solved" for r in rs),
                failed=sum(r["status"] == ERROR for r in rs),
                figures=figs,
                compute_s=float(np.median([r["compute_s"] or 0.0 for r in rs])),
            )
        )
    return out


def best(summaries: Sequence[SettingSummary]) -> dict[str, tuple[SettingSummary, int]]:
    """Per scenario the best setting and how many others tie with it."""
    out: dict[str, tuple[SettingSummary, int]] = {}
    for scenario in dict.fromkeys(s.scenario for s in summaries):
        mine = [s for s in summaries if s.scenario == scenario]
        top = min(mine, key=SettingSummary.rank)
        out[scenario] = (top, sum(s.rank() == top.rank() for s in mine) - 1)
    return out


def _fmt(x: float, digits: int) -> str:
    text = f"{x:.{digits}f}"
    return text.removeprefix("-") if float(text) == 0 else text  # no "-0.00"


def _cell(s: Spread, digits: int) -> str:
    if s.n == 0:
        return "-"
    q = [_fmt(x, digits) for x in (s.median, s.q25, s.q75, s.worst)]
    return f"{q[0]} [{q[1]}, {q[2]}], worst {q[3]}"


def markdown(summaries: Sequence[SettingSummary], keys: Sequence[str]) -> str:
    """The summary as a markdown table and one line per scenario naming the best setting."""
    figs = [f for f in FIGURES if summaries and f[0] in summaries[0].figures]
    head = ["scenario", *keys, "tasks", "solved", "failed"]
    head += [f"{label} {unit}: median [IQR], worst" for _, label, _, unit in figs]
    head.append("s/task")
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for s in summaries:
        cells = [s.scenario, *(str(v) for _, v in s.settings), str(s.tasks), str(s.solved)]
        cells.append(str(s.failed))
        cells += [_cell(s.figures[col], 2) for col, *_ in figs]
        cells.append(f"{s.compute_s:.3f}")
        lines.append("| " + " | ".join(cells) + " |")
    lines.append("")
    for scenario, (top, ties) in best(summaries).items():
        g = top.figures["gap"]
        figures = f"solved {top.solved}/{top.tasks}, median gap {_cell(g, 2)} %"
        if ties and ties + 1 == sum(s.scenario == scenario for s in summaries):
            lines.append(  # a gap of 0 everywhere ranks nothing: say so, name no setting
                f"no best setting for {scenario}: all {ties + 1} tie ({figures}); the gap is "
                "to each setting's own optimum, and Eq. 1 costs of other settings are not "
                "compared"
            )
            continue
        tie = f" (tied with {ties} other setting{'s' * (ties > 1)})" if ties else ""
        lines.append(f"best for {scenario}: {top.label()}{tie}: {figures}")
        if "track_rms_m" in top.figures:
            mine = [s for s in summaries if s.scenario == scenario]
            t = min(mine, key=lambda s: _nan_last(s.figures["track_rms_m"].median))
            lines.append(
                f"lowest tracking RMS for {scenario}: {t.label()}: "
                f"{_cell(t.figures['track_rms_m'], 2)} mm"
            )
    return "\n".join(lines) + "\n"


def _nan_last(x: float) -> float:
    return x if np.isfinite(x) else float("inf")


def csv_text(summaries: Sequence[SettingSummary], keys: Sequence[str]) -> str:
    """The summary as CSV: one row per setting, quartiles and worst value of each figure."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    figs = [f for f in FIGURES if summaries and f[0] in summaries[0].figures]
    head = ["scenario", *keys, "tasks", "solved", "failed"]
    for col, _, _, unit in figs:
        stem = col.removesuffix("_m") if unit != "m" else col  # track_rms (mm), not _m_..._mm
        head += [f"{stem}_{q}_{CSV_UNITS[unit]}" for q in ("q25", "median", "q75", "worst")]
    w.writerow([*head, "compute_s_median"])
    for s in summaries:
        row: list[Any] = [s.scenario, *(v for _, v in s.settings), s.tasks, s.solved, s.failed]
        for col, *_ in figs:
            f = s.figures[col]
            row += [f"{x:.6g}" if np.isfinite(x) else "" for x in (f.q25, f.median, f.q75, f.worst)]
        w.writerow([*row, f"{s.compute_s:.6g}"])
    return buf.getvalue()
