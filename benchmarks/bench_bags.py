"""ROS 2 bags: the cost of ``antpath run --bag`` and of ``antpath track`` on a 10-minute run.

The run is ``paper_table1`` (56.6 m) at a cruise speed that makes the drive last about
10 minutes of simulated time at the 60 Hz control rate (36,000 poses). Printed:

* write overhead: wall time of ``antpath run`` (a child process, as a user runs it, with the
  .rrd, JSON and CSVs) with ``--bag`` over the same command without it, median of ``--reps``
  runs each, alternated; target <= 1.10;
* read + measure: wall time of ``antpath track`` reading that bag and computing the figures
  in process (:func:`read_recorded` + :func:`measure`), median of ``--reps``, beside the same
  measurement of the run's own trajectory (:func:`tracking_metrics` on the arrays, the
  baseline); target <= 2 s.

    python benchmarks/bench_bags.py [--reps N]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from antpath.scenarios.bags.read import read_recorded  # noqa: E402
from antpath.scenarios.bags.track import measure  # noqa: E402

CRUISE = 0.0943  # [m/s]: 56.6 m in about 600 s
SETTINGS = ["--set", f"controller.cruise_speed={CRUISE}"]


def _run(out: Path, bag: bool) -> float:
    cmd = [sys.executable, "-m", "antpath", "run", "paper_table1", *SETTINGS, "--out", str(out)]
    cmd += ["--bag"] if bag else []
    t0 = time.perf_counter()
    env = {**os.environ, "ANTPATH_QUIET_COMPILE": "1"}
    subprocess.run(cmd, check=True, capture_output=True, env=env)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=3, help="runs of each kind (default 3)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="bench-bags-") as tmp:
        out = Path(tmp)
        _run(out / "warm", True)  # kernels loaded or compiled, files cached
        plain, bagged = [], []
        for _ in range(args.reps):
            plain.append(_run(out / "a", False))
            bagged.append(_run(out / "b", True))
        bag = out / "b" / "paper_table1_bag"
        size = sum(f.stat().st_size for f in bag.iterdir())
        data = json.loads((out / "b" / "paper_table1.json").read_text())
        reads = []
        for _ in range(args.reps):
            t0 = time.perf_counter()
            rec = read_recorded(bag, plan_topic="/reference")
            res = measure(rec)
            reads.append(time.perf_counter() - t0)
        base = []
        from antpath.controller.metrics import tracking_metrics
        from antpath.scenarios.outputs.exports import read_csv_columns

        cols = read_csv_columns(out / "b" / "paper_table1_trajectory.csv", ("t_s", "x_m", "y_m"))
        ref = read_csv_columns(out / "b" / "paper_table1_reference.csv", ("x_m", "y_m"))
        xy = list(zip(cols["x_m"], cols["y_m"], strict=True))
        path = list(zip(ref["x_m"], ref["y_m"], strict=True))
        for _ in range(args.reps):
            t0 = time.perf_counter()
            tracking_metrics(cols["t_s"], xy, cols["t_s"] * 0, path, 0.5, len(xy) - 1, True, 0)
            base.append(time.perf_counter() - t0)
    p, b = statistics.median(plain), statistics.median(bagged)
    r, m0 = statistics.median(reads), statistics.median(base)
    print(
        f"10-minute run: {len(rec.t):,} poses over {rec.t[-1] - rec.t[0]:.1f} s "
        f"({size / 1e6:.1f} MB bag)"
    )
    print(
        f"antpath run:            {p:.2f} s without --bag, {b:.2f} s with it "
        f"(median of {args.reps}): ratio {b / p:.3f} (target <= 1.10)"
    )
    print(
        f"antpath track (read + measure): {r:.3f} s (median of {args.reps}; target <= 2 s); "
        f"the metrics alone on the run's arrays {m0:.3f} s: ratio {r / m0:.1f}"
    )
    same = all(res.figures()[k] == data["tracking"][k] for k in ("rms_m", "max_m",
                                                                   "steady_state_m"))  # fmt: skip
    print(f"figures equal to the run's (RMS, max, steady state): {same}")


if __name__ == "__main__":
    main()
