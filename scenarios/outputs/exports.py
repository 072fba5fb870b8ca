"""CSV exports of a run: the planned waypoints, the smoothed reference and the driven
trajectory (SI units).

Each file has one header line whose names carry the unit (``x_m``, ``t_s``); values are
written in Python's shortest round-trip form, so a CSV value equals the JSON value exactly.
Files are written atomically (:func:`scenarios.outputs.files.atomic_path`).
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from antpath.inputs import input_lines
from antpath.scenarios.outputs.files import atomic_path

#: Header of the waypoints file.
WAYPOINT_COLUMNS = ("index", "x_m", "y_m", "node")
#: Header of the trajectory file and the :class:`Trajectory` array each column comes from.
TRAJECTORY_COLUMNS = {
    "t_s": "t",
    "x_m": "x",
    "y_m": "y",
    "heading_rad": "heading",
    "v_m_s": "v",
    "omega_rad_s": "omega",
    "cross_track_m": "cross_track",
    "energy_j": "energy",
}


def _write(path: Path, header: tuple[str, ...], rows: Any) -> Path:
    with atomic_path(path) as tmp, open(tmp, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        w.writerows(rows)
    return Path(path)


def write_waypoints_csv(path: Path, waypoints: NDArray[np.float64], nodes: Any) -> Path:
    """Write ``index,x_m,y_m,node``: one row per vertex of the plan."""
    rows = (
        (i, float(x), float(y), int(n))
        for i, ((x, y), n) in enumerate(zip(np.asarray(waypoints), nodes, strict=True))
    )
    return _write(path, WAYPOINT_COLUMNS, rows)


def write_trajectory_csv(path: Path, trajectory: Any) -> Path:
    """Write the driven trajectory (control-rate samples) with :data:`TRAJECTORY_COLUMNS`."""
    cols = [np.asarray(getattr(trajectory, a), dtype=np.float64).tolist()
            for a in TRAJECTORY_COLUMNS.values()]  # fmt: skip
    return _write(path, tuple(TRAJECTORY_COLUMNS), zip(*cols, strict=True))


#: Header of the smoothed-reference file and the :class:`~planner.Reference` array of each.
REFERENCE_COLUMNS = {
    "s_m": "s",
    "x_m": "x",
    "y_m": "y",
    "heading_rad": "heading",
    "curvature_1_m": "curvature",
}


def write_reference_csv(path: Path, reference: Any) -> Path:
    """Write the smoothed reference (one row per sample) with :data:`REFERENCE_COLUMNS`."""
    cols = [np.asarray(getattr(reference, a), dtype=np.float64).tolist()
            for a in REFERENCE_COLUMNS.values()]  # fmt: skip
    return _write(path, tuple(REFERENCE_COLUMNS), zip(*cols, strict=True))


#: Most trajectory rows a picture keeps (a longer CSV is thinned evenly, its last row kept).
MAX_DRAWN_ROWS = 200_000
#: Largest trajectory CSV read, bytes (5e7 physics steps at 240 Hz recorded at 60 Hz: 2 GB).
MAX_TRAJECTORY_BYTES = 4 * 1024**3


def _row_values(path: Path, line: bytes, n: int, lineno: int) -> list[float]:
    """The ``n`` finite numbers within +-``MAX_COORDINATE`` of one CSV row (else ValueError)."""
    from antpath.scenarios.config.map_table import MAX_COORDINATE

    try:
        values = [float(v) for v in line.split(b",")]
    except ValueError:
        raise ValueError(f"{path}: line {lineno}: a value is not a number") from None
    if len(values) != n:
        raise ValueError(f"{path}: line {lineno}: {len(values)} values, the header names {n}")
    if not all(abs(v) <= MAX_COORDINATE for v in values):  # False for nan too
        raise ValueError(
            f"{path}: line {lineno}: a value is not finite or beyond +-{MAX_COORDINATE:g}"
        )
    return values


def read_csv_columns(
    path: Path, required: tuple[str, ...], max_rows: int = MAX_DRAWN_ROWS
) -> dict[str, NDArray[np.float64]]:
    """Read a CSV written here back into float columns by header name, thinned to at most
    ``max_rows`` rows (every k-th row for the smallest power of two k, and the last row).

    The file is read line by line (a long run's CSV may be larger than memory allows to
    hold); every value must be a finite number within +-1e9.

    Raises
    ------
    ValueError
        ``"<file>: ..."`` when it is unreadable, lacks a required column or has a bad number
        (the file's contents are never shown).
    """
    lines = input_lines(path, MAX_TRAJECTORY_BYTES, what="CSV file")
    header = next(lines, b"").decode("utf-8", errors="replace").strip().split(",")
    if header == [""]:
        raise ValueError(f"{path}: empty CSV file")
    missing = [c for c in required if c not in header]
    if missing:
        raise ValueError(f"{path}: missing column {missing[0]!r}; not a CSV of 'antpath run'")
    columns = [header.index(name) for name in required]
    kept: list[list[float]] = []
    stride, last, last_kept = 1, None, False
    for i, line in enumerate(lines):
        if not line.strip():
            continue
        values = _row_values(path, line, len(header), i + 2)
        last, last_kept = [values[c] for c in columns], i % stride == 0
        if last_kept:
            kept.append(last)
            if len(kept) >= 2 * max_rows:  # thin what is kept, and keep half as many from now
                kept, stride = kept[::2], 2 * stride
    if last is not None and not last_kept:
        kept.append(last)
    data = np.array(kept, dtype=np.float64).reshape(-1, len(columns))
    if len(data) > max_rows:
        step = -(-(len(data) - 1) // (max_rows - 1))  # ceil: at most max_rows - 1, then the last
        data = np.concatenate([data[:-1][::step], data[-1:]])
    return {name: data[:, j] for j, name in enumerate(required)}
