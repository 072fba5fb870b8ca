"""Benchmark cases shared by ``bench_planner.py`` and ``bench_ablation.py``.

Table I is read from ``scenarios/data/paper_table1.toml`` with :mod:`tomllib` directly. The map
cases put threats on free cells of the shared Moving AI maps with a seeded generator, and
start/goal on free cells near opposite corners (the pair whose optimum exists).
"""

from __future__ import annotations

import sys
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from antpath.planner import PlannerConfig, Problem, build_graph, load_map, solve_exact  # noqa: E402
from antpath.planner.graph.build import Graph  # noqa: E402

MAPS = ("arena.map", "random-64-64-20.map", "Berlin_1_256.map")


@dataclass(frozen=True, eq=False)
class Case:
    """A problem, its graph and the planner budget to run on it."""

    name: str
    problem: Problem
    graph: Graph
    config: PlannerConfig


def table1(weight: float) -> Case:
    """Table I at ``weight`` with the paper's budget (12 ants x 145 iterations, L_m = 30)."""
    data = tomllib.loads((ROOT / "scenarios/data/paper_table1.toml").read_text())
    m, pl = data["map"], data["planner"]
    p = Problem.from_bounds(
        tuple(m["bounds"]), m["grid"], threats=np.array(m["threats"], float),
        start=tuple(m["start"]), goal=tuple(m["goal"]), weight=weight,
        safety_radius=m["safety_radius"],
    )  # fmt: skip
    keys = ("ants", "iterations", "alpha", "beta", "gamma", "rho", "q", "r_critical",
            "max_nodes", "max_length")  # fmt: skip
    cfg = PlannerConfig(**{k: pl[k] for k in keys})
    return Case(f"table1 w={weight}", p, build_graph(p, cfg.r_critical), cfg)


def map_case(
    name: str, n_threats: int = 15, weight: float = 0.9, seed: int = 2026, corner: int = 0
) -> Case:
    """A shared map with ``n_threats`` threats on free cells (seeded), grid 1 m.

    Start and goal: free cells nearest opposite corners, the diagonal ``corner`` (0: bottom
    left to top right, 1: top left to bottom right) tried first.  Budget: 32 ants x 300
    iterations, no node limit (``max_nodes = 0``), R = 4, safety 1 m.
    """
    blocked = load_map(ROOT / "scenarios/data/maps" / name)
    ny, nx = blocked.shape
    rng = np.random.default_rng(seed)
    free = np.flatnonzero(~blocked.reshape(-1))
    pick = rng.choice(free, size=n_threats, replace=False)
    threats = np.stack([pick % nx, pick // nx], axis=1).astype(float)
    cfg = PlannerConfig(ants=32, iterations=300, max_nodes=0, r_critical=4.0)
    cols, rows = free % nx, free // nx
    corners = [((0, 0), (nx - 1, ny - 1)), ((0, ny - 1), (nx - 1, 0))]
    for a, b in corners[corner:] + corners[:corner]:
        s = free[np.argmin(np.hypot(cols - a[0], rows - a[1]) + 1e9 * _near(cols, rows, threats))]
        g = free[np.argmin(np.hypot(cols - b[0], rows - b[1]) + 1e9 * _near(cols, rows, threats))]
        p = Problem(
            xmin=0.0, ymin=0.0, grid=1.0, blocked=blocked, threats=threats,
            start=(float(s % nx), float(s // nx)), goal=(float(g % nx), float(g // nx)),
            weight=weight, safety_radius=1.0,
        )  # fmt: skip
        graph = build_graph(p, cfg.r_critical)
        if solve_exact(graph).solved:
            label = name.removesuffix(".map")
            if seed != 2026 or corner:
                label += f" (threats {seed}, corner {corner})"
            return Case(label, p, graph, cfg)
    raise RuntimeError(f"{name}: no reachable corner pair")


def _near(cols: np.ndarray, rows: np.ndarray, threats: np.ndarray) -> np.ndarray:
    """Free cells too close to a threat to be a start or goal (within 3 m)."""
    d = np.min(np.hypot(cols[:, None] - threats[:, 0], rows[:, None] - threats[:, 1]), axis=1)
    return d < 3.0
