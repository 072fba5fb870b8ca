"""The one budget check: memory and work a scenario asks for, estimated before any work.

:func:`estimate` counts, from the scenario alone (nothing is allocated):

* grid nodes ``n`` (from ``map.bounds`` / ``map.grid`` or the occupancy map's cells) and their
  planner state, :data:`~antpath.planner.problem.BYTES_PER_NODE` each (graph tables of the 8
  edges per node, pheromone, colony buffers);
* threat work: every threat is evaluated at every node and along the 4 edge directions of
  every node (``5 n B`` node-threat pairs), plus a fixed cost per threat;
* the colony: ``ants x iterations`` walks of about ``min(cap, 2 (nx + ny))`` steps each,
  the per-iteration history and the path buffers of ``max_nodes`` (or ``n``) entries;
* pheromone snapshots for a recording (at most :data:`MAX_SNAPSHOTS` float32 grids);
* the simulated drive: its time limit (``closed_loop.time_limit``, from the path length, at
  least the straight start-goal distance before planning) times the physics rate is the
  number of physics steps, and times the control rate the samples recorded.

:func:`check_budget` refuses the scenario with :class:`ScenarioError` (exit 2) when the
memory or one kind of work is over its limit, naming the key to change, the estimate and the
limit. It is called by the runner before it builds the graph and again, with the planned
path's length, before smoothing (and the drive). Smoothing, events and the clearance field
of a raster map are counted by :mod:`scenarios.config.budget_parts`. A check is made once per
scenario: when a check that asks for at least as much (snapshots, a drive, a path at least
as long) has already passed for the same :class:`Scenario` object, its estimate is
returned without estimating again (the command line, the graph, the plan and the run each
ask before their own work).
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass, field

from antpath.planner.problem import BYTES_PER_NODE, MAX_MEMORY_BYTES
from antpath.scenarios.config import budget_parts
from antpath.scenarios.config.scenario import Scenario
from antpath.scenarios.errors import ScenarioError

#: Pheromone snapshots a run keeps for its recording, at most.
MAX_SNAPSHOTS = 100
#: Largest number of threat points.
MAX_THREATS = 20_000
#: Largest number of node-threat evaluations (``5 n B``).
MAX_THREAT_PAIRS = 2e9
#: Largest number of ant steps (``ants x iterations x steps per walk``).
MAX_ANT_STEPS = 2e10
#: Largest number of physics steps of one drive.
MAX_PHYSICS_STEPS = 5e7
#: Bytes per recorded drive sample (15 float64 channels plus the derived arrays).
BYTES_PER_SAMPLE = 17 * 8
#: Bytes per colony iteration (best-cost, iteration-cost, arrival history; improvement log).
BYTES_PER_ITERATION = 6 * 8
#: Bytes per path-buffer entry (walk, directions, best path, window buffers, improvements).
BYTES_PER_PATH_ENTRY = 11 * 8
#: Settling time after the goal, s (``closed_loop.SETTLE_TIME``).
SETTLE_S = 2.0


@dataclass(frozen=True)
class Estimate:
    """What a scenario asks for.

    Attributes
    ----------
    nx, ny : float
        Grid columns and rows (floats: they may be astronomically large).
    threats : int
    memory : dict of str to float
        Bytes per part (``grid``, ``iterations``, ``path buffers``, ``snapshots``,
        ``drive record``).
    threat_pairs, ant_steps, physics_steps : float
        Work counts (see the module docstring), of all the plans together.
    smooth_points : float
        Check points and reference samples of smoothing the path once
        (:mod:`scenarios.config.budget_parts`).
    plans : float
        How many times the plan and its smoothing are computed (1 + events).
    drive_s : float
        Simulated seconds the drive may last (its time limit); 0 without a drive.
    path_m : float
        Path length the smoothing and drive estimates assume, m.
    """

    nx: float
    ny: float
    threats: int
    memory: dict[str, float] = field(default_factory=dict)
    threat_pairs: float = 0.0
    ant_steps: float = 0.0
    physics_steps: float = 0.0
    drive_s: float = 0.0
    path_m: float = 0.0
    smooth_points: float = 0.0
    plans: float = 1.0

    @property
    def nodes(self) -> float:
        """Grid nodes ``nx * ny``."""
        return self.nx * self.ny

    @property
    def total_bytes(self) -> float:
        """All the memory parts together, bytes."""
        return sum(self.memory.values())


def _lattice(scenario: Scenario) -> tuple[float, float]:
    m = scenario.map
    if scenario.blocked is not None:
        ny, nx = scenario.blocked.shape
        return float(nx), float(ny)
    assert m.bounds is not None  # MapConfig guarantees bounds or occupancy
    xmin, ymin, xmax, ymax = m.bounds
    return (
        math.floor((xmax - xmin) / m.grid + 1e-9) + 1.0,
        math.floor((ymax - ymin) / m.grid + 1e-9) + 1.0,
    )


def estimate(
    scenario: Scenario,
    *,
    snapshots: bool = False,
    simulate: bool = False,
    path_length: float | None = None,
) -> Estimate:
    """Estimate the memory and work of planning (and driving) ``scenario``.

    Parameters
    ----------
    scenario : Scenario
        A validated scenario.
    snapshots : bool
        Pheromone snapshots are kept (a recording is written).
    simulate : bool
        The robot is driven along the plan.
    path_length : float, optional
        Length of the planned path, m; before planning the straight start-goal distance
        (a lower bound) is used.

    Returns
    -------
    Estimate
    """
    m, p, c, r = scenario.map, scenario.planner, scenario.controller, scenario.robot
    nx, ny = _lattice(scenario)
    n = nx * ny
    b = len(m.threats)
    cap = (p.max_nodes if p.max_nodes > 0 else n) + 1.0
    length = budget_parts.straight_length(scenario) if path_length is None else float(path_length)
    points = budget_parts.smooth_points(scenario, length)
    plans = budget_parts.plans(scenario)
    memory = {
        "grid": n * BYTES_PER_NODE,
        "iterations": float(p.iterations) * BYTES_PER_ITERATION,
        "path buffers": cap * BYTES_PER_PATH_ENTRY,
        "smoothing": points * budget_parts.BYTES_PER_SMOOTH_POINT,
    }
    if scenario.occupancy is not None:
        memory["clearance field"] = budget_parts.clearance_bytes(scenario)
    colony = p.algorithm != "dijkstra"
    if snapshots and colony:
        memory["snapshots"] = min(MAX_SNAPSHOTS, p.iterations) * n * 4.0
    walk = min(cap, 2.0 * (nx + ny))
    ant_steps = plans * float(p.ants) * float(p.iterations) * walk if colony else 0.0
    drive_s = physics = 0.0
    if simulate:
        drive_s = c.time_limit_factor * (length / c.cruise_speed + 2.0) + 10.0
        physics = (drive_s + SETTLE_S) * r.physics_rate
        memory["drive record"] = (drive_s + SETTLE_S) * c.control_rate * BYTES_PER_SAMPLE
    return Estimate(
        nx=nx,
        ny=ny,
        threats=b,
        memory=memory,
        threat_pairs=plans * (5.0 * n + points) * b,
        ant_steps=ant_steps,
        physics_steps=physics,
        drive_s=drive_s,
        path_m=length,
        smooth_points=points,
        plans=plans,
    )


def _count(v: float) -> str:
    """A count for a message: ``12,345``, or ``4.3e+07`` from a hundred million on."""
    return f"{v:,.0f}" if v < 1e8 else f"{v:.2g}"


def _gib(v: float) -> str:
    return f"{v / 1024**3:.1f} GiB" if v < 1e6 * 1024**3 else f"{v / 1024**3:.2g} GiB"


def _cells(scenario: Scenario) -> str:
    occ = scenario.occupancy
    return "" if occ is None else " x ".join(f"{v:,}" for v in occ.blocked.shape)


def _grid_advice(scenario: Scenario) -> tuple[str, str]:
    if scenario.blocked is not None:
        return "map.occupancy", (
            "crop or downsample the occupancy map (each cell is a node; map.grid only scales "
            "the cells, it does not change their number)"
        )
    return "map.grid", "use a larger map.grid or smaller map.bounds"


#: Per scenario, the checks that passed: ``(snapshots, simulate, path m) -> Estimate``.
_PASSED: weakref.WeakKeyDictionary[Scenario, dict[tuple[bool, bool, float], Estimate]] = (
    weakref.WeakKeyDictionary()
)


def _path_length(scenario: Scenario, path_length: float | None) -> float:
    """The path length a check assumes (smoothing, drive), m."""
    return budget_parts.straight_length(scenario) if path_length is None else float(path_length)


def _passed(scenario: Scenario, snapshots: bool, simulate: bool, length: float) -> Estimate | None:
    """The estimate of a passed check of ``scenario`` that asked for at least as much."""
    for (snap, sim, path_m), est in _PASSED.get(scenario, {}).items():
        if snap >= snapshots and sim >= simulate and path_m >= length:
            return est
    return None


def check_budget(
    scenario: Scenario,
    *,
    snapshots: bool = False,
    simulate: bool = False,
    path_length: float | None = None,
) -> Estimate:
    """Refuse a scenario whose memory or work is over the limits (module docstring).

    Parameters are those of :func:`estimate`.

    Returns
    -------
    Estimate
        The estimate, when within the limits (that of an earlier passed check of the same
        scenario asking for at least as much, when there is one: the module docstring).

    Raises
    ------
    ScenarioError
        Naming the key to change, the estimate and the limit (one line).
    """
    length = _path_length(scenario, path_length)
    known = _passed(scenario, snapshots, simulate, length)
    if known is not None:
        return known
    est = _check(scenario, snapshots, simulate, path_length)
    _PASSED.setdefault(scenario, {})[(snapshots, simulate, length)] = est
    return est


def _memory_error(scenario: Scenario, est: Estimate) -> ScenarioError:
    """The error for a scenario over the memory limit: the three largest parts, and the key
    that shrinks the largest one."""
    p = scenario.planner
    grid_key, grid_advice = _grid_advice(scenario)
    part = max(est.memory, key=lambda k: est.memory[k])
    parts = ", ".join(
        f"{k} {_gib(v)}" for k, v in sorted(est.memory.items(), key=lambda kv: -kv[1])[:3]
    )
    nodes = f"{est.nx:,.0f} x {est.ny:,.0f} nodes"
    key, advice = {
        "grid": (grid_key, f"{nodes}: {grid_advice}"),
        "iterations": ("planner.iterations", "lower planner.iterations"),
        "path buffers": (
            ("planner.max_nodes", f"lower planner.max_nodes (the grid has {est.nodes:,.0f})")
            if p.max_nodes > 0
            else (grid_key, f"{nodes}: {grid_advice}")
        ),
        "snapshots": (
            grid_key,
            f"pheromone snapshots of {nodes} for the recording: run with --no-record, or "
            + grid_advice,
        ),
        "smoothing": (
            "map.goal",
            f"smoothing a path of {est.path_m:.3g} m takes {est.smooth_points:.3g} points: "
            "bring map.start and map.goal closer",
        ),
        "clearance field": (
            "map.occupancy",
            f"the clearance field of the {_cells(scenario)} map cells: crop or downsample the map",
        ),
        "drive record": (
            "map.goal",
            f"the drive may last {est.drive_s:.3g} s simulated (path of {est.path_m:.3g} m "
            f"at controller.cruise_speed = {scenario.controller.cruise_speed:g} m/s): bring "
            "map.start and map.goal closer, raise controller.cruise_speed or lower "
            "controller.control_rate",
        ),
    }[part]
    return ScenarioError(
        str(scenario.source),
        key,
        f"would need about {_gib(est.total_bytes)} of memory ({parts}), more than the "
        f"limit of {_gib(MAX_MEMORY_BYTES)}; {advice}",
    )


def _check(
    scenario: Scenario, snapshots: bool, simulate: bool, path_length: float | None
) -> Estimate:
    """The estimate of :func:`check_budget`, refused when over a limit."""
    est = estimate(scenario, snapshots=snapshots, simulate=simulate, path_length=path_length)
    if simulate:  # a robot that cannot drive at the cruise speed: refused before any work
        from antpath.scenarios.config.drive_reach import check_drive

        check_drive(scenario)
    src = str(scenario.source)
    p = scenario.planner
    grid_key, grid_advice = _grid_advice(scenario)
    if est.threats > MAX_THREATS:
        raise ScenarioError(
            src, "map.threats", f"{est.threats:,} threats; at most {MAX_THREATS:,} are accepted"
        )
    budget_parts.check_events(scenario)
    if not est.nodes <= MAX_MEMORY_BYTES:  # each node takes bytes: far over any limit
        fit = MAX_MEMORY_BYTES / BYTES_PER_NODE
        raise ScenarioError(
            src,
            grid_key,
            f"the grid is too fine: about {_count(est.nx)} x {_count(est.ny)} nodes, while "
            f"{_gib(MAX_MEMORY_BYTES)} of memory hold about {_count(fit)}; {grid_advice}",
        )
    if est.total_bytes > MAX_MEMORY_BYTES:
        raise _memory_error(scenario, est)
    if est.threat_pairs > MAX_THREAT_PAIRS:
        raise ScenarioError(
            src,
            "map.threats",
            f"{est.threats:,} threats x ({est.nodes:,.0f} nodes x 5 + {est.smooth_points:.3g} "
            f"smoothing points)"
            + (f" x {est.plans:.0f} plans (events)" if est.plans > 1 else "")
            + f" = {est.threat_pairs:.3g} threat evaluations, more than the limit of "
            f"{MAX_THREAT_PAIRS:.3g}; use fewer "
            "threats" + ("" if scenario.blocked is not None else " or a larger map.grid"),
        )
    if est.ant_steps > MAX_ANT_STEPS:
        walk = min(est.nodes, 2 * (est.nx + est.ny))
        raise ScenarioError(
            src,
            "planner.ants",
            f"{p.ants:,} ants x {p.iterations:,} iterations x ~{walk:,.0f} steps a walk"
            + (f" x {est.plans:.0f} plans (events)" if est.plans > 1 else "")
            + f" = {est.ant_steps:.3g} ant steps, more than the limit of "
            f"{MAX_ANT_STEPS:.3g}; lower planner.ants or planner.iterations",
        )
    if est.physics_steps > MAX_PHYSICS_STEPS:
        raise ScenarioError(
            src,
            "map.goal",
            f"the drive may last {est.drive_s:.3g} s simulated (path of {est.path_m:.3g} m at "
            f"{scenario.controller.cruise_speed:g} m/s) = {est.physics_steps:.3g} physics steps "
            f"at robot.physics_rate = {scenario.robot.physics_rate:g} Hz, more than the limit "
            f"of {MAX_PHYSICS_STEPS:.3g}; bring map.start and map.goal closer or raise "
            "controller.cruise_speed",
        )
    budget_parts.check_smoothing(scenario, est.path_m, est.smooth_points)
    return est
