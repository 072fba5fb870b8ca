"""Hostile files antpath reads back: run JSONs and CSVs for ``plot --run``, damaged kernel
caches and baselines.

Only the run's own files are read and nothing of a file is shown; a damaged file is one line
naming it and its key, or (the kernel cache) is removed and rebuilt (see hostile.py).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hostile import antpath, assert_clean, child, probe_kernel, scenario_file

# ---- plot --run: only the run's own files, its own settings ----------------------------


@pytest.fixture(scope="module")
def a_run(tmp_path_factory) -> Path:
    """A run of BASE (``r/t.json`` and its CSVs) in a folder of its own."""
    tmp = tmp_path_factory.mktemp("run")
    scenario_file(tmp)
    assert_clean(antpath(tmp, "run", "s.toml", "--no-record", "--out", "r"), 0)
    return tmp


def _crafted(tmp: Path, a_run: Path, csv: str | None = None, rows: str | None = None) -> Path:
    """A copy of the run's JSON in ``tmp/r`` naming ``csv`` (or the CSV rewritten to ``rows``)."""
    data = json.loads((a_run / "r" / "t.json").read_text())
    (tmp / "r").mkdir()
    scenario_file(tmp)
    if csv is not None:
        data["files"]["trajectory_csv"] = csv
    else:
        (tmp / "r" / "t_trajectory.csv").write_text(rows)
    (tmp / "r" / "t.json").write_text(json.dumps(data))
    return tmp / "r" / "t.json"


SECRET = "root:x:0:0:a secret first line\n"


@pytest.mark.parametrize("csv", ["../secret", "../elsewhere/t_trajectory.csv", "/etc/passwd"])
def test_plot_run_reads_only_the_run_s_own_csv_and_echoes_nothing(
    tmp_path: Path, a_run: Path, csv: str
) -> None:
    (tmp_path / "secret").write_text(SECRET)
    (tmp_path / "elsewhere").mkdir()
    (tmp_path / "elsewhere" / "t_trajectory.csv").write_text(SECRET)
    _crafted(tmp_path, a_run, csv=csv)
    proc = antpath(tmp_path, "plot", "s.toml", "--run", "r/t.json", "--out", "p.png")
    assert_clean(proc, 2, "--run")  # the JSON, or the CSV named like the run's own: no column
    assert "root:" not in proc.stderr and "secret" not in proc.stderr.replace("../secret", "")
    assert not (tmp_path / "p.png").exists()


def test_plot_run_of_a_run_with_other_overrides_is_refused(tmp_path: Path, a_run: Path) -> None:
    # the plan is the same at another cruise speed: the waypoint check alone let it through
    args = ("--set", "controller.cruise_speed=0.8", "--run", str(a_run / "r" / "t.json"))
    proc = antpath(a_run, "plot", "s.toml", *args, "--out", str(tmp_path / "p.png"))
    assert_clean(proc, 2, "--run", "other settings")
    assert not (tmp_path / "p.png").exists()


def test_plot_run_with_huge_coordinates_is_one_line(tmp_path: Path, a_run: Path) -> None:
    rows = "t_s,x_m,y_m\n0,0,0\n0.1,1e300,0\n"  # a matplotlib OverflowError traceback before
    _crafted(tmp_path, a_run, rows=rows)
    proc = antpath(tmp_path, "plot", "s.toml", "--run", "r/t.json", "--out", "p.png")
    assert_clean(proc, 2, "t_trajectory.csv", "line 3", "not finite or beyond")


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("rms_m", -1.0),
        ("final_error_m", float("nan")),
        ("rms_m", float("inf")),
        ("final_error_m", 1e300),
    ],
)
def test_plot_run_with_an_impossible_tracking_figure_is_one_line(
    tmp_path: Path, a_run: Path, key: str, value: float
) -> None:
    # drawn in the title as 'cross-track RMS -1000.00 mm', 'final error nan mm', 'inf mm'
    data = json.loads((a_run / "r" / "t.json").read_text())
    data["tracking"][key] = value
    (tmp_path / "r").mkdir()
    scenario_file(tmp_path)
    (tmp_path / "r" / "t.json").write_text(json.dumps(data))
    (tmp_path / "r" / "t_trajectory.csv").write_text((a_run / "r" / "t_trajectory.csv").read_text())
    proc = antpath(tmp_path, "plot", "s.toml", "--run", "r/t.json", "--out", "p.png")
    assert_clean(proc, 2, "r/t.json", "rms_m, final_error_m must be null or metres in [0, 1e+09]")
    assert not (tmp_path / "p.png").exists()


@pytest.mark.slow
def test_plot_run_of_millions_of_rows_is_thinned_not_refused(tmp_path: Path, a_run: Path) -> None:
    n = 1_600_000  # about 75 MB of CSV: beyond the 64 MiB whole-file read that refused it
    lines = "".join(f"{i / 60:.9f},{20 * i / n:.12f},{20 * i / n:.12f}\n" for i in range(n))
    _crafted(tmp_path, a_run, rows="t_s,x_m,y_m\n" + lines)
    proc = antpath(tmp_path, "plot", "s.toml", "--run", "r/t.json", "--out", "p.png")
    assert_clean(proc, 0)
    assert (tmp_path / "p.png").read_bytes()[:4] == b"\x89PNG"


# ---- a damaged kernel cache ------------------------------------------------------------


@pytest.mark.parametrize("damage", ["truncated-nbc", "empty-nbi"])
def test_a_damaged_kernel_cache_is_removed_and_compiled_again(tmp_path: Path, damage: str) -> None:
    # an antpath kernel (a module named antpath.*) cached into a folder of the test's own
    first = probe_kernel(tmp_path, tmp_path / "cache")
    assert_clean(first, 0)
    (nbi,) = (tmp_path / "cache").rglob("*.nbi")
    (nbc,) = (tmp_path / "cache").rglob("*.nbc")
    if damage == "truncated-nbc":
        nbc.write_bytes(nbc.read_bytes()[:40])  # a crash or a full disk midway
    else:
        nbi.write_bytes(b"")
    again = probe_kernel(tmp_path, tmp_path / "cache")
    assert_clean(again, 0, "damaged kernel cache file", "compiling that kernel again")
    assert again.stdout.strip() == "42.0" and len(again.stderr.strip().splitlines()) == 1
    third = probe_kernel(tmp_path, tmp_path / "cache")
    assert_clean(third, 0)  # the cache is whole again: loaded, nothing said
    assert third.stderr == "" and not [p for p in nbi.parent.iterdir() if ".tmp." in p.name]


# ---- damaged baselines -----------------------------------------------------------------

_BASELINE = """
import json, sys
from pathlib import Path
from antpath.scenarios.report import baseline
good = json.loads((baseline.baselines_dir() / "paper_table1-seed1.json").read_text())
folder = Path("baselines")
folder.mkdir()
damage = sys.argv[1]
if damage == "string-rms":
    good["tracking"]["rms_m"] = "abc"
elif damage == "no-tracking":
    del good["tracking"]
elif damage == "top-level-list":
    good = [good]
(folder / "paper_table1-seed1.json").write_text(json.dumps(good))
baseline.baselines_dir = lambda: folder
from antpath.scenarios.cli.main import main
sys.exit(main(["baseline", "paper_table1"]))
"""


@pytest.mark.parametrize(
    ("damage", "needle"),
    [
        ("string-rms", "tracking.rms_m: must be a finite number or null"),
        ("no-tracking", "tracking: missing"),
        ("top-level-list", "must be a JSON object, got a list"),
    ],
)
def test_a_damaged_baseline_names_the_file_and_key(
    tmp_path: Path, damage: str, needle: str
) -> None:
    proc = child(tmp_path, _BASELINE, damage)
    assert_clean(proc, 2, "paper_table1-seed1.json", needle)
