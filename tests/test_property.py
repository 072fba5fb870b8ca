"""Property-based tests (hypothesis) over random small problems and malformed scenarios.

* Planner: on random small grids (blocked cells, threats, start, goal, node limit) the exact
  solver says "no path" exactly when a breadth-first search over the finite-cost edges finds the
  goal unreachable within the node limit, and prices its path as a brute-force Dijkstra does;
  no colony ever returns a path the exact solver says cannot exist, and every returned path is
  valid and costs at least the optimum. (A colony with a tiny budget may miss an existing path;
  that is allowed.)
* Scenarios: random junk under random keys, written as TOML, gives a
  :class:`~scenarios.errors.ScenarioError` (or a valid scenario), never another exception; junk
  that is certainly invalid always gives the error, naming the key.

Examples are derandomized (a fixed, reproducible set) and kept few so the file runs in well
under a minute.
"""

from __future__ import annotations

import dataclasses
import heapq
import json
import math
import tempfile
import tomllib
from collections import deque
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from antpath.planner import ALGORITHMS, ConfigError, PlannerConfig, Problem, build_graph, plan
from antpath.scenarios.config.loader import TABLES, load_scenario
from antpath.scenarios.errors import ScenarioError
from antpath.scenarios.loop.runner import build_scenario_graph

settings.register_profile(
    "antpath-property",
    deadline=None,
    derandomize=True,
    database=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
PROFILE = settings.get_profile("antpath-property")  # used per test; nothing loaded globally

# --- random small planning problems -----------------------------------------------------------


@st.composite
def problems(draw: st.DrawFn) -> tuple[Problem, float, int]:
    """A small grid problem, its critical value ``R`` and a node limit (0 = none)."""
    nx = draw(st.integers(2, 7))
    ny = draw(st.integers(2, 7))
    p_block = draw(st.sampled_from([0.0, 0.2, 0.4, 0.6]))
    bits = draw(st.lists(st.floats(0, 1), min_size=nx * ny, max_size=nx * ny))
    blocked = (np.array(bits) < p_block).reshape(ny, nx)
    coord = st.tuples(st.integers(0, nx - 1), st.integers(0, ny - 1))
    start = draw(coord)
    goal = draw(coord.filter(lambda g: g != start))
    blocked[start[1], start[0]] = blocked[goal[1], goal[0]] = False  # threats may still bar them
    weight = draw(st.sampled_from([0.0, 0.5, 0.9, 1.0]))
    # weight 1 without threats makes every path cost 0 (test_zero_cost_paths_... below)
    threats = draw(
        st.lists(
            st.tuples(st.floats(-0.5, nx - 0.5), st.floats(-0.5, ny - 0.5)),
            min_size=0,
            max_size=3,
        )
    )
    problem = Problem(
        xmin=0.0,
        ymin=0.0,
        grid=1.0,
        blocked=blocked,
        threats=np.array(threats, dtype=float).reshape(-1, 2),
        start=(float(start[0]), float(start[1])),
        goal=(float(goal[0]), float(goal[1])),
        weight=weight,
        safety_radius=draw(st.sampled_from([0.0, 0.3, 0.8])),
    )
    r_critical = draw(st.sampled_from([0.0, 0.0, 0.05, 0.5]))
    max_nodes = draw(st.one_of(st.just(0), st.integers(2, nx * ny)))
    return problem, r_critical, max_nodes


def bfs_nodes(nbr: np.ndarray, start: int, goal: int) -> int:
    """Fewest nodes (start and goal included) of a path on the adjacency ``nbr``; 0 if none."""
    hops = {start: 1}
    queue = deque([start])
    while queue:
        v = queue.popleft()
        if v == goal:
            return hops[v]
        for w in nbr[v]:
            if w >= 0 and int(w) not in hops:
                hops[int(w)] = hops[v] + 1
                queue.append(int(w))
    return 0


def brute_dijkstra(nbr: np.ndarray, cost: np.ndarray, start: int, goal: int) -> float:
    """Textbook heap Dijkstra over the graph's edge costs."""
    dist = {start: 0.0}
    heap = [(0.0, start)]
    while heap:
        d, v = heapq.heappop(heap)
        if v == goal:
            return d
        if d > dist[v]:
            continue
        for k, w in enumerate(nbr[v]):
            nd = d + float(cost[v, k])
            if w >= 0 and nd < dist.get(int(w), math.inf):
                dist[int(w)] = nd
                heapq.heappush(heap, (nd, int(w)))
    return math.inf


def assert_edges_obey_the_rules(graph) -> None:
    """Every usable edge joins free, clear 8-neighbours without cutting a blocked corner."""
    p = graph.problem
    for a, k in zip(*np.nonzero(graph.nbr >= 0), strict=True):
        b = int(graph.nbr[a, k])
        (ca, ra), (cb, rb) = (a % p.nx, a // p.nx), (b % p.nx, b // p.nx)
        assert max(abs(ca - cb), abs(ra - rb)) == 1
        assert not p.blocked[ra, ca] and not p.blocked[rb, cb]
        if ca != cb and ra != rb:
            assert not p.blocked[ra, cb] and not p.blocked[rb, ca]
        pa, pb = p.node_xy(a), p.node_xy(int(b))
        for t in p.threats:  # clearance of the segment from each threat centre
            u = np.clip(np.dot(t - pa, pb - pa) / np.dot(pb - pa, pb - pa), 0.0, 1.0)
            assert np.hypot(*(pa + u * (pb - pa) - t)) >= p.safety_radius - 1e-9


@settings(PROFILE, max_examples=300)
@given(problems())
def test_exact_solver_matches_reachability_and_colonies_never_fake_a_path(case) -> None:
    problem, r_critical, max_nodes = case
    try:
        graph = build_graph(problem, r_critical)
    except ConfigError as exc:  # start or goal unusable: a clean error naming it
        assert exc.field in ("map.start", "map.goal")
        return
    assert_edges_obey_the_rules(graph)
    # An edge through a threat centre is never usable (its threat integral is infinite); the
    # BFS still skips non-finite costs so that a regression shows as a disagreement.
    finite = np.where(np.isfinite(graph.cost), graph.nbr, -1)
    need = bfs_nodes(finite, graph.start, graph.goal)
    reachable = need > 0 and (max_nodes == 0 or need <= max_nodes)
    budget = dict(ants=3, iterations=3, max_nodes=max_nodes, r_critical=r_critical)

    exact = plan(
        problem,
        PlannerConfig(algorithm="dijkstra", **budget),
        np.random.default_rng(0),
        graph=graph,
    )
    assert exact.solved == reachable, exact.message
    if exact.solved:
        assert graph.check_path(exact.nodes, max_nodes) is None
        if max_nodes == 0:
            brute = brute_dijkstra(graph.nbr, graph.cost, graph.start, graph.goal)
            assert math.isclose(exact.cost, brute, rel_tol=1e-9, abs_tol=1e-12)
    else:
        assert exact.message

    for seed, algorithm in enumerate(a for a in ALGORITHMS if a != "dijkstra"):
        cfg = PlannerConfig(algorithm=algorithm, **budget)
        res = plan(problem, cfg, np.random.default_rng(seed), graph=graph)
        if not exact.solved:
            assert not res.solved, f"{algorithm} returned a path the exact solver rules out"
        elif algorithm == "aco-gf" and max_nodes == 0:
            # backtracking out of dead ends (dead nodes stay tabu) is a depth-first search, so
            # without a node limit every aco-gf ant reaches a reachable goal
            assert res.solved and res.arrival_rate == 1.0, res.message
        if res.solved:
            assert graph.check_path(res.nodes, max_nodes) is None
            assert res.cost >= exact.cost * (1 - 1e-9)
            assert res.gap >= 0.0 and res.to_dict()["gap"] >= 0.0  # never -3e-16 in the JSON
            assert np.array_equal(res.waypoints, graph.path_xy(res.nodes))
        else:
            assert res.status == "no_path" and res.message and not len(res.nodes)


# --- malformed scenarios ----------------------------------------------------------------------

BASE: dict[str, Any] = {
    "name": "prop",
    "seed": 3,
    "map": {"bounds": [0, 0, 10, 10], "grid": 1.0, "threats": [[4.5, 4.5]], "start": [0, 0],
            "goal": [10, 10], "safety_radius": 1.0},
    "cost": {"weight": 0.5},
    "planner": {"ants": 4, "iterations": 5},
}  # fmt: skip


def _fields(cls: type) -> list[dataclasses.Field]:  # type: ignore[type-arg]
    return [f for f in dataclasses.fields(cls) if f.init]


KEYS = ["name", "description", "seed"] + [
    f"{t}.{f.name}" for t, cls in TABLES.items() for f in _fields(cls)
]
#: Keys whose value is one number (int or float, not bool).
NUMERIC = [
    f"{t}.{f.name}"
    for t, cls in TABLES.items()
    for f in _fields(cls)
    if f.type in ("float", "int")
] + ["seed"]  # fmt: skip


def toml_string(s: str) -> str:
    """A TOML basic string (control characters escaped, everything else literal)."""
    body = "".join(
        f"\\u{ord(c):04x}" if ord(c) < 0x20 or ord(c) == 0x7F else "\\" + c if c in '"\\' else c
        for c in s
    )
    return f'"{body}"'


def toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return "nan" if v != v else ("inf" if v > 0 else "-inf") if math.isinf(v) else repr(v)
    if isinstance(v, str):
        return toml_string(v)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return "{" + ", ".join(f"{toml_string(k)} = {toml_value(x)}" for k, x in v.items()) + "}"


def to_toml(data: dict[str, Any]) -> str:
    lines = [
        f"{toml_string(k)} = {toml_value(v)}" for k, v in data.items() if not isinstance(v, dict)
    ]
    for k, table in data.items():
        if isinstance(table, dict):
            lines.append(f"[{toml_string(k)}]")
            lines += [f"{toml_string(kk)} = {toml_value(v)}" for kk, v in table.items()]
    return "\n".join(lines) + "\n"


def mutated(changes: list[tuple[str, Any]]) -> dict[str, Any]:
    data = json.loads(json.dumps(BASE))
    for key, value in changes:
        *tables, last = key.split(".")
        node = data
        for t in tables:
            if not isinstance(node.get(t, {}), dict):
                break
            node = node.setdefault(t, {})
        else:
            node[last] = value
    return data


def load_and_build(text: str) -> None:
    """Load a scenario text and build its graph (skipping huge-but-valid grids)."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "prop.toml"
        path.write_text(text, encoding="utf-8")
        scenario = load_scenario(path)
        if scenario.problem().n <= 100_000:  # the memory estimate itself is checked above that
            build_scenario_graph(scenario)


chars = st.characters(codec="utf-8")  # any Unicode scalar value (no lone surrogates)
scalars = st.one_of(
    st.integers(-(2**70), 2**70),
    st.sampled_from([0, -1, 1, 2, 2**63, 0.5, -0.0, 1e-300, 1e300]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.booleans(),
    st.text(chars, max_size=8),
    st.sampled_from(["aco-gf", "dijkstra", "maps/none.map", "", "."]),
)
junk = st.recursive(
    scalars,
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(chars, max_size=4), inner, max_size=2)
    ),
    max_leaves=6,
)
MISSPELT = ["nmae", "planner.antz", "map.gird", "robot.mass.x", "Map.grid", "faults.push"]
keys = st.sampled_from(KEYS + list(TABLES) + MISSPELT)


@settings(PROFILE, max_examples=100)
@given(st.dictionaries(st.text(chars, max_size=6), junk, max_size=4))
def test_toml_writer_round_trips(data) -> None:
    text = to_toml({"t": data, **data})
    same = json.dumps(tomllib.loads(text), sort_keys=True) == json.dumps(
        {"t": data, **data}, sort_keys=True
    )
    assert same, text


@settings(PROFILE, max_examples=400)
@given(st.lists(st.tuples(keys, junk), min_size=1, max_size=3))
def test_random_junk_gives_a_scenario_error_or_a_valid_scenario(changes) -> None:
    try:
        load_and_build(to_toml(mutated(changes)))
    except ScenarioError:
        pass


@settings(PROFILE, max_examples=100)
@given(st.text(chars, max_size=200))
def test_random_text_gives_a_scenario_error_or_a_valid_scenario(text) -> None:
    try:
        load_and_build(text)
    except ScenarioError:
        pass


CERTAINLY_BAD = [math.nan, math.inf, -math.inf, {"x": 1}, "text", [1, "a"]]


def test_certainly_invalid_number_gives_a_scenario_error_naming_the_key() -> None:
    """Every numeric key x every certainly-invalid value (exhaustive, not sampled)."""
    accepted, unnamed = [], []
    for key in NUMERIC:
        for value in CERTAINLY_BAD:
            try:
                load_and_build(to_toml(mutated([(key, value)])))
            except ScenarioError as exc:
                if key not in str(exc):
                    unnamed.append(f"{key} = {toml_value(value)}: {exc}")
            else:
                accepted.append(f"{key} = {toml_value(value)}")
    assert not accepted, f"accepted: {accepted}"
    assert not unnamed, "\n".join(unnamed)
    assert len(NUMERIC) > 50  # the key list really comes from the dataclasses


def test_usable_edges_have_a_finite_cost() -> None:
    # with cost.weight = 0 an edge into a threat centre used to cost 0 * inf = NaN
    # (safety_radius 0, r_critical 0) and Dijkstra silently skipped it
    problem = Problem(
        xmin=0.0, ymin=0.0, grid=1.0, blocked=np.zeros((3, 3), bool),
        threats=np.array([[1.0, 1.0]]), start=(0.0, 0.0), goal=(2.0, 2.0), weight=0.0,
        safety_radius=0.0,
    )  # fmt: skip
    with np.errstate(invalid="ignore"):
        graph = build_graph(problem, 0.0)
    assert np.isfinite(graph.cost[graph.nbr >= 0]).all()
    assert graph.nbr[graph.start].max() >= 0  # the start still has usable edges


@pytest.mark.parametrize("algorithm", [a for a in ALGORITHMS if a != "dijkstra"])
def test_zero_cost_paths_do_not_crash_the_colonies(algorithm: str) -> None:
    # with cost.weight = 1 and no threats every path costs 0; the colonies used to divide by
    # the path cost (ZeroDivisionError instead of a plan)
    problem = Problem.from_bounds(
        (0.0, 0.0, 3.0, 3.0), 1.0, threats=np.zeros((0, 2)), start=(0.0, 0.0), goal=(3.0, 3.0),
        weight=1.0,
    )  # fmt: skip
    cfg = PlannerConfig(algorithm=algorithm, ants=3, iterations=3, max_nodes=0, r_critical=0.0)
    with np.errstate(invalid="ignore"):
        result = plan(problem, cfg, np.random.default_rng(0))
    assert result.solved and result.cost == 0.0
