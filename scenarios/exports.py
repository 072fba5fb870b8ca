"""CSV exports of a run: the planned waypoints, the smoothed reference and the driven
trajectory (SI units).

Each file has one header line whose names carry the unit (``x_m``, ``t_s``); values are
written in Python's shortest round-trip form, so a CSV value equals the JSON value exactly.
Files are written atomically (:func:`scenarios.io.atomic_path`).
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import numpy as np
from antpath.scenarios.io import atomic_path
from numpy.typing import NDArray

from antpath._input import read_input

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


def read_csv_columns(path: Path, required: tuple[str, ...]) -> dict[str, NDArray[np.float64]]:
    """Read a CSV written here back into float columns by header name.

    Raises
    ------
    ValueError
        ``"<file>: ..."`` when it is unreadable, lacks a required column or has a bad number.
    """
    text = read_input(path, what="CSV file").decode("utf-8", errors="replace")
    lines = list(csv.reader(text.splitlines()))
    if not lines:
        raise ValueError(f"{path}: empty CSV file")
    header = lines[0]
    missing = [c for c in required if c not in header]
    if missing:
        raise ValueError(f"{path}: missing column {missing[0]!r} (header: {','.join(header)})")
    try:
        data = np.array([[float(v) for v in row] for row in lines[1:] if row], dtype=np.float64)
    except ValueError:
        raise ValueError(f"{path}: a value is not a number") from None
    data = data.reshape(-1, len(header))
    return {name: data[:, header.index(name)] for name in required}
