"""Figures of a sweep: gap, arrival and (with ``--run``) tracking error against each swept key.

One PNG per swept key, one panel per figure. Each series is a scenario and a combination of
the other swept keys (pooled over them when that would make more than :data:`MAX_SERIES`
series); each point is the median over the seeds with its inter-quartile range as an error
bar, and every seed is drawn as a faint dot. Built on :class:`matplotlib.figure.Figure` (no
pyplot state, no display).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from antpath.scenarios.outputs.files import OutputSet, atomic_path
from antpath.scenarios.sweep.summary import FIGURES

#: Most series in one panel before the other swept keys are pooled.
MAX_SERIES = 8
DPI = 130


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def _series(
    rows: Sequence[dict[str, Any]], key: str, others: Sequence[str]
) -> tuple[dict[str, list[dict[str, Any]]], bool]:
    """Rows by series label; True when the other keys had to be pooled."""

    many = len({r["scenario"] for r in rows}) > 1  # name the scenario only when there are several

    def group(keys: Sequence[str]) -> dict[str, list[dict[str, Any]]]:
        out: dict[str, list[dict[str, Any]]] = {}
        for r in rows:
            parts = [r["scenario"]] if key != "scenario" and many else []
            parts += [f"{k}={r[k]}" for k in keys]
            out.setdefault(", ".join(parts) or "all", []).append(r)
        return out

    full = group(others)
    if len(full) <= MAX_SERIES:
        return full, False
    return group(()), True


def plot_key(
    rows: Sequence[dict[str, Any]], key: str, others: Sequence[str], title: str = ""
) -> Figure:
    """Figures against one swept key.

    Parameters
    ----------
    rows : sequence of dict
        The sweep table's rows (``pyarrow.Table.to_pylist()``).
    key : str
        The swept key on the x axis (a column of ``rows``).
    others : sequence of str
        The other swept keys (they split the series).
    title : str
        Suffix of the title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    figs = [f for f in FIGURES if rows and f[0] in rows[0]]
    fig = Figure(figsize=(4.2 * len(figs) + 1.0, 4.8), layout="constrained")
    axes = fig.subplots(1, len(figs), squeeze=False)[0]
    values = list(dict.fromkeys(r[key] for r in rows))
    numeric = all(_is_number(v) for v in values)
    pos = {v: (float(v) if numeric else float(i)) for i, v in enumerate(values)}
    span = (max(pos.values()) - min(pos.values())) or 1.0
    series, pooled = _series(rows, key, others)
    step = 0.012 * span if numeric else 0.08
    colors = [f"C{i % 10}" for i in range(len(series))]
    handles: dict[str, Any] = {}
    for ax, (col, label, scale, unit) in zip(axes, figs, strict=True):
        for j, ((name, rs), color) in enumerate(zip(series.items(), colors, strict=True)):
            off = (j - (len(series) - 1) / 2) * step
            xs, med, lo, hi = [], [], [], []
            for v in values:
                y = np.array([r[col] for r in rs if r[key] == v and r[col] is not None], float)
                if y.size == 0:
                    continue
                y = y * scale
                x = pos[v] + off
                ax.scatter(x + _spread(y.size) * step, y, s=5, color=color, alpha=0.2, lw=0)
                q25, q50, q75 = np.percentile(y, [25, 50, 75])
                xs.append(x), med.append(q50), lo.append(q50 - q25), hi.append(q75 - q50)
            if xs:
                handles.setdefault(name, ax.errorbar(
                    xs, med, yerr=[lo, hi], color=color, marker="o", ms=4, lw=1.2, capsize=3,
                    ls="-" if numeric else "none",
                ))  # fmt: skip
        ax.set_xlabel(key)
        ax.set_ylabel(f"{label} ({unit})" + (", tasks with a path" if col == "gap" else ""))
        if not numeric:
            ax.set_xticks([pos[v] for v in values], [str(v) for v in values])
        ax.grid(alpha=0.3)
    names = [n for n in series if n in handles]
    fig.legend(
        [handles[n] for n in names], names, loc="outside lower center", fontsize=7,
        ncols=max(1, min(3, len(names), 120 // max(len(n) for n in [*names, "x"]))),
    )  # fmt: skip
    note = f", pooled over {', '.join(others)}" if pooled else ""
    fig.suptitle(
        f"{title}median and inter-quartile range over seeds (dots: each seed){note}", fontsize=10
    )
    return fig


def figure_name(key: str) -> str:
    """File name of the figure against ``key``: ``sweep_<key>.png`` with a safe stem."""
    return "sweep_" + re.sub(r"[^A-Za-z0-9._-]+", "_", key) + ".png"


def write_sweep_figures(
    rows: Sequence[dict[str, Any]],
    keys: Sequence[str],
    out: Path,
    title: str = "",
    outputs: OutputSet | None = None,
) -> list[Path]:
    """One PNG per swept key with more than one value (``scenario`` when only that varies).

    With ``outputs`` the figures join that set (they appear with its other files), else each
    is written atomically on its own.
    """
    swept = [k for k in keys if len({repr(r[k]) for r in rows}) > 1]
    if not swept and len({r["scenario"] for r in rows}) > 1:
        swept = ["scenario"]
    paths = []
    for key in swept:
        fig = plot_key(rows, key, [k for k in swept if k != key], title)
        path = Path(out) / figure_name(key)
        if outputs is not None:
            outputs.write(path, lambda tmp, fig=fig: fig.savefig(tmp, dpi=DPI, format="png"))
        else:
            with atomic_path(path) as tmp:  # a failure names the file and leaves no half PNG
                fig.savefig(tmp, dpi=DPI, format="png")
        paths.append(path)
    return paths


def _spread(n: int) -> np.ndarray:
    """Evenly spaced horizontal offsets in [-0.3, 0.3] for ``n`` seed dots (no randomness)."""
    return np.linspace(-0.3, 0.3, n) if n > 1 else np.zeros(n)
