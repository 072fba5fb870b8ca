"""Threat integrals at the 20,000-threat maximum: ``segment_threat`` against one threat at a time.

``planner.cost.segment_threat`` integrates Eq. 5 along straight segments (the cost of every
smoothing step). It works on blocks of threats; this benchmark times it on 30 random segments
against the same integral summed one threat at a time (the loop it replaced), measured in the
same run, and checks the two agree bit for bit. Printed: CPU seconds of each (median of
``--repeat``) and their ratio.

    python benchmarks/bench_threats.py [--threats 20000] [--repeat 5]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from antpath.planner.cost import segment_threat


def one_by_one(p0: np.ndarray, p1: np.ndarray, threats: np.ndarray) -> np.ndarray:
    """Eq. 5's segment integral summed one threat at a time (the baseline)."""
    out = np.zeros(np.broadcast_shapes(p0.shape[:-1], p1.shape[:-1]))
    for t in threats:
        out = out + segment_threat(p0, p1, t[None])
    return out


def cpu(f, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.process_time()
        f()
        times.append(time.process_time() - t0)
    return statistics.median(times)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--threats", type=int, default=20_000)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    rng = np.random.default_rng(7)
    threats = rng.uniform(25, 975, (args.threats, 2))
    p0, p1 = rng.uniform(0, 1000, (30, 2)), rng.uniform(0, 1000, (30, 2))
    blocks = cpu(lambda: segment_threat(p0, p1, threats), args.repeat)
    loop = cpu(lambda: one_by_one(p0, p1, threats), max(1, args.repeat // 2))
    same = segment_threat(p0, p1, threats).tobytes() == one_by_one(p0, p1, threats).tobytes()
    print(f"{args.threats:,} threats, 30 segments: segment_threat {blocks:.3f} s CPU, one threat "
          f"at a time {loop:.3f} s CPU (same run): {loop / blocks:.1f}x; bit for bit equal: "
          f"{same}")  # fmt: skip
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
