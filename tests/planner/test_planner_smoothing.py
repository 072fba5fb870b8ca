"""The smoothing stage: clothoid geometry, the reference type, shortcut and corner rounding.

Hand-worked values: the tangent length of a clothoid pair from the Fresnel integrals
(scipy's, an independent implementation), the length of a rounded L-shaped path, curvature
bounds and tangent continuity of the samples; and the Eq. 1 cost of a smoothed path never
above the grid plan's on random small maps (hypothesis).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.special import fresnel

from antpath.planner import Problem, build_graph, path_cost, solve_exact
from antpath.planner.smoothing.clothoid import (
    RAMP_TURN,
    clothoid_pair,
    unit_length,
    unit_tangent_length,
)
from antpath.planner.smoothing.reference import Reference
from antpath.planner.smoothing.smooth import SmoothingConfig, simplify, smooth


def fresnel_tangent_length(theta: float) -> float:
    """``X + Y tan(theta / 2)`` of the unit curve's midpoint, from the Fresnel integrals.

    The clothoid (length ``lc = min(theta, RAMP_TURN)`` at kappa = 1) has heading
    ``u^2 / (2 lc)``; substituting ``u = sqrt(pi lc) t`` gives ``X = sqrt(pi lc) C(z)``,
    ``Y = sqrt(pi lc) S(z)``, ``z = sqrt(lc / pi)`` (scipy's ``fresnel`` uses
    ``cos(pi t^2 / 2)``); then a unit arc from heading ``lc / 2`` to ``theta / 2``.
    """
    lc = min(theta, RAMP_TURN)
    scale = math.sqrt(math.pi * lc)
    s, c = fresnel(math.sqrt(lc / math.pi))
    x, y = scale * c, scale * s
    a0, a1 = 0.5 * lc, 0.5 * theta
    x += math.sin(a1) - math.sin(a0)
    y += math.cos(a0) - math.cos(a1)
    return x + y * math.tan(0.5 * theta)


@pytest.mark.parametrize("theta", [0.1, 0.5, math.pi / 4, math.pi / 2, 2.0, 2.6])
def test_tangent_length_matches_the_fresnel_integrals(theta: float) -> None:
    assert unit_tangent_length(theta) == pytest.approx(fresnel_tangent_length(theta), rel=1e-9)


def test_clothoid_pair_ends_on_the_outgoing_line_with_its_heading() -> None:
    theta, kappa = math.pi / 2, 2.0
    x, y, h, k = clothoid_pair(theta, kappa, 0.01)
    t = unit_tangent_length(theta) / kappa  # vertex at (t, 0), outgoing line x = t
    assert (x[-1], y[-1]) == pytest.approx((t, t), abs=1e-9)
    assert h[-1] == pytest.approx(theta, abs=1e-12)
    assert k.max() == pytest.approx(kappa, rel=1e-12) and k[0] == k[-1] == pytest.approx(0.0)
    chords = np.hypot(np.diff(x), np.diff(y)).sum()
    # arc length: (theta + RAMP_TURN) / kappa (clothoids turning RAMP_TURN, arc the rest)
    assert unit_length(theta) == pytest.approx(theta + RAMP_TURN)
    assert chords == pytest.approx((theta + RAMP_TURN) / kappa, rel=1e-4)
    arc = np.isclose(k, kappa)
    assert h[arc].min() == pytest.approx(RAMP_TURN / 2, abs=0.02)  # the arc starts there


def l_shape_graph(blocked: np.ndarray | None = None, threat=(5.0, 5.0)) -> tuple:
    """11 x 11 nodes at 1 m, a threat inside the L (0,0)-(10,0)-(10,10) bars the diagonal."""
    b = np.zeros((11, 11), dtype=bool) if blocked is None else blocked
    problem = Problem(xmin=0.0, ymin=0.0, grid=1.0, blocked=b, threats=np.array([threat]),
                      start=(0.0, 0.0), goal=(10.0, 10.0), weight=0.5,
                      safety_radius=1.0)  # fmt: skip
    plan = np.array([[0, 0], [10, 0], [10, 10]], dtype=float)
    return build_graph(problem, 0.0), plan


def test_an_l_corner_is_rounded_at_the_turn_radius_with_the_hand_worked_length() -> None:
    graph, plan = l_shape_graph()
    sm = smooth(graph, plan, SmoothingConfig(min_turn_radius=1.0, spacing=0.05))
    ref = sm.reference
    t = fresnel_tangent_length(math.pi / 2)  # 1.2599 m at kappa = 1
    assert (sm.corners, sm.slowed, sm.sharp) == (1, 0, 0)
    # two straights of 10 - T and the curve, pi / 2 + RAMP_TURN long; chords a little shorter
    assert ref.length == pytest.approx(20.0 - 2.0 * t + math.pi / 2 + RAMP_TURN, abs=5e-4)
    assert np.abs(ref.curvature).max() == pytest.approx(1.0, rel=1e-12)
    ds = np.diff(ref.s)
    assert ds.max() <= 0.05 + 1e-12
    assert np.all(np.abs(np.diff(ref.heading)) <= 1.001 * ds)  # tangent continuous
    # and curvature (arc steps are chords + ~1e-4 relative)
    assert np.all(np.abs(np.diff(ref.curvature)) <= 1.001 * ds / RAMP_TURN)
    assert ref.heading[-1] == pytest.approx(math.pi / 2)
    chords = np.hypot(np.diff(ref.x), np.diff(ref.y))
    np.testing.assert_allclose(np.diff(ref.s), chords, rtol=1e-12)
    # the sample headings follow the chords (a chord's direction is its end headings' mean)
    mid = 0.5 * (ref.heading[1:] + ref.heading[:-1])
    chord_h = np.arctan2(np.diff(ref.y), np.diff(ref.x))
    assert np.abs(np.angle(np.exp(1j * (mid - chord_h)))).max() < 1e-3
    assert sm.cost <= sm.plan_cost
    assert len(ref.stops) == 0


def test_a_narrow_corner_is_rounded_tighter_and_counted_as_slowed() -> None:
    blocked = np.zeros((11, 11), dtype=bool)
    blocked[1:, :10] = True  # a one-cell corridor along y = 0 and x = 10
    graph, plan = l_shape_graph(blocked, threat=(3.0, 8.0))
    sm = smooth(graph, plan, SmoothingConfig(min_turn_radius=1.0, footprint_radius=0.3))
    assert (sm.corners, sm.slowed, sm.sharp) == (1, 1, 0)
    # plain ints: the counts go into the run's JSON (a numpy int64 crashed json.dumps)
    assert all(type(n) is int for n in (sm.corners, sm.slowed, sm.sharp))
    kmax = np.abs(sm.reference.curvature).max()
    assert kmax > 1.0
    # and still clear: every sample at least 0.3 m from the blocked squares and walls
    from antpath.planner.smoothing.free_space import FreeSpace

    space = FreeSpace(graph, 0.3, plan)
    assert space.wall_clearance(sm.reference.points).min() >= 0.3


def test_a_start_heading_off_the_path_without_budget_is_a_turn_in_place() -> None:
    # the plan's own first segment is its cheapest start: a departure curve would cost more
    # and no shortcut saved anything to pay for it
    graph, plan = l_shape_graph()
    sm = smooth(graph, plan, start_heading=math.pi / 2)
    assert sm.reference.stops.tolist() == [0]
    assert sm.reference.heading[0] == pytest.approx(math.pi / 2)
    assert sm.reference.heading[1] == pytest.approx(0.0)
    assert sm.cost <= sm.plan_cost


def test_a_start_heading_off_the_path_becomes_a_departure_curve() -> None:
    # a shortcut saves cost (no threat near the diagonal), which pays for a curve that
    # starts on the robot's heading (+y) and turns onto the straight to the goal
    graph, plan = l_shape_graph(threat=(9.0, 1.5))
    sm = smooth(graph, plan, start_heading=math.pi / 2)
    ref = sm.reference
    assert ref.stops.tolist() == []
    assert ref.heading[0] == pytest.approx(math.pi / 2)
    ds = np.diff(ref.s)
    assert np.all(np.abs(np.diff(ref.heading)) <= 1.001 * ds)  # curvature 1: tangent continuous
    assert np.abs(ref.curvature).max() == pytest.approx(1.0)
    x, y, h, _ = ref.pose_at(ref.length)
    assert (x, y) == pytest.approx((10.0, 10.0))
    chord = math.atan2(ref.y[-1] - ref.y[-2], ref.x[-1] - ref.x[-2])
    assert h == pytest.approx(chord)
    assert sm.cost <= sm.plan_cost


def test_simplify_drops_collinear_and_repeated_vertices() -> None:
    pts = [[0, 0], [1, 0], [1, 0], [2, 0], [2, 1], [2, 2], [1, 1]]
    assert simplify(pts).tolist() == [[0, 0], [2, 0], [2, 2], [1, 1]]


def test_reference_pose_head_and_splice_by_hand() -> None:
    ref = Reference.from_polyline([[0, 0], [2, 0], [2, 2]], stop_angle=1.0)
    assert ref.length == 4.0 and ref.stops.tolist() == [1]
    assert ref.pose_at(1.0) == pytest.approx((1.0, 0.0, 0.0, 0.0))
    assert ref.pose_at(3.0) == pytest.approx((2.0, 1.0, math.pi / 2, 0.0))
    head = ref.head(1.5)
    assert head.length == 1.5 and head.points.tolist() == [[0, 0], [1.5, 0]]
    # join a straight towards +x at s = 1.5: no jump, arc length continues
    new = Reference.from_polyline([[1.5, 0], [5, 0]])
    joined = ref.splice(1.5, new)
    assert joined.length == pytest.approx(5.0)
    assert joined.points.tolist() == [[0, 0], [1.5, 0], [5, 0]]
    assert joined.stops.tolist() == []
    with pytest.raises(ValueError, match="from the join point"):
        ref.splice(1.0, new)
    with pytest.raises(ValueError, match="off the heading"):
        ref.splice(1.5, Reference.from_polyline([[1.5, 0], [1.5, 3]]))
    with pytest.raises(ValueError, match="strictly increase"):
        Reference([0, 1], [0, 0], [0, 0], [0, 0], [0, 0], [])


def test_splice_of_a_smoothed_tail_keeps_heading_continuous() -> None:
    graph, plan = l_shape_graph()
    ref = smooth(graph, plan).reference
    x, y, h, _ = ref.pose_at(4.0)
    tail = smooth(graph, np.array([[x, y], [10, 0], [10, 10]]), start_heading=h).reference
    joined = ref.splice(4.0, tail)
    assert joined.length == pytest.approx(4.0 + tail.length, abs=1e-12)
    # the tail's shortcut leaves (4, 0) diagonally: it starts with a departure curve from
    # the current heading, so position and heading are continuous through the join
    assert len(joined.stops) == 0
    ds = np.diff(joined.s)
    assert np.all(np.abs(np.diff(joined.heading)) <= 1.001 * np.abs(joined.curvature).max() * ds)
    assert np.hypot(*np.diff(joined.points, axis=0).T).max() <= 0.05 + 1e-12


# --- property: smoothing never costs more than the plan -------------------------------------


@st.composite
def small_maps(draw: st.DrawFn):
    nx, ny = draw(st.integers(3, 9)), draw(st.integers(3, 9))
    grid = draw(st.sampled_from([0.5, 1.0, 2.0]))
    bits = draw(st.lists(st.booleans(), min_size=nx * ny, max_size=nx * ny))
    blocked = np.array(bits).reshape(ny, nx) & (draw(st.floats(0, 1)) < 0.7)
    blocked &= np.random.default_rng(draw(st.integers(0, 99))).random((ny, nx)) < 0.35
    blocked[0, 0] = blocked[-1, -1] = False
    threats = draw(st.lists(st.tuples(st.floats(0, (nx - 1) * grid), st.floats(0, (ny - 1) * grid)),
                            max_size=4))  # fmt: skip
    problem = Problem(xmin=0.0, ymin=0.0, grid=grid, blocked=blocked,
                      threats=np.array(threats, dtype=float).reshape(-1, 2),
                      start=(0.0, 0.0), goal=((nx - 1) * grid, (ny - 1) * grid),
                      weight=draw(st.sampled_from([0.0, 0.5, 0.9, 0.99, 1.0])),
                      safety_radius=draw(st.sampled_from([0.0, 0.3, 1.0])))  # fmt: skip
    heading = draw(st.one_of(st.none(), st.floats(-math.pi, math.pi)))
    return (problem, draw(st.sampled_from([0.0, 0.0, 0.5, 4.0])),
            draw(st.sampled_from([0.3, 1.0])), heading)  # fmt: skip


@settings(max_examples=120, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])  # fmt: skip
@given(small_maps())
def test_smoothed_cost_is_never_above_the_plan(case) -> None:
    problem, r_critical, radius, heading = case
    try:
        graph = build_graph(problem, r_critical)
    except ValueError:  # start or goal not usable
        return
    exact = solve_exact(graph)
    if exact.status != "solved":
        return
    plan = graph.path_xy(exact.nodes)
    cfg = SmoothingConfig(min_turn_radius=radius, footprint_radius=0.2)
    sm = smooth(graph, plan, cfg, start_heading=heading)
    cost = path_cost(plan, problem.threats, problem.weight)[0]
    assert sm.plan_cost == cost
    assert sm.cost <= cost * (1.0 + 1e-9) + 1e-12
    assert sm.length <= path_cost(plan, problem.threats, 0.0)[0] + 1e-9 or problem.weight > 0
    ref = sm.reference
    assert np.hypot(ref.x[0] - plan[0, 0], ref.y[0] - plan[0, 1]) < 1e-12
    assert np.hypot(ref.x[-1] - plan[-1, 0], ref.y[-1] - plan[-1, 1]) < 1e-9
    if radius > 0 and heading is None:
        k = np.abs(ref.curvature)
        assert sm.slowed or k.max() <= 1.0 / radius + 1e-9
    if heading is not None:  # starts on the given heading: a turn in place or a curve from it
        assert (
            ref.stops[:1].tolist() == [0]
            or abs(ref.heading[0] - heading) < 1e-6
            or (abs(np.angle(np.exp(1j * (ref.heading[0] - heading)))) < 1e-6)
        )


@pytest.mark.parametrize("weight", [0.5, 1.0])
def test_a_shortcut_is_taken_only_when_it_costs_no_more(weight: float) -> None:
    # threat at (6, 4.5): the diagonal passes 1.06 m from it (outside the 1 m safety radius),
    # the L-shaped plan 4 m and more
    graph, plan = l_shape_graph(threat=(6.0, 4.5))
    problem = Problem(xmin=0.0, ymin=0.0, grid=1.0, blocked=np.zeros((11, 11), bool),
                      threats=np.array([[6.0, 4.5]]), start=(0.0, 0.0), goal=(10.0, 10.0),
                      weight=weight, safety_radius=1.0)  # fmt: skip
    graph = build_graph(problem, 0.0)
    diagonal = path_cost([[0, 0], [10, 10]], problem.threats, weight)[0]
    l_cost = path_cost(plan, problem.threats, weight)[0]
    sm = smooth(graph, plan)
    if diagonal <= l_cost:  # weight 0.5: 14.1 m instead of 20 m wins
        assert sm.waypoints.tolist() == [[0, 0], [10, 10]]
    else:  # weight 1: only the threat counts, and the diagonal passes closer
        assert sm.waypoints.tolist() == plan.tolist()
    assert (weight == 0.5) == (diagonal <= l_cost)
    assert sm.cost <= l_cost


def test_wall_clearance_by_hand() -> None:
    from antpath.planner.smoothing.free_space import FreeSpace

    blocked = np.zeros((5, 5), dtype=bool)
    blocked[0, 2] = True  # the square [1.5, 2.5] x [-0.5, 0.5]
    problem = Problem(xmin=0.0, ymin=0.0, grid=1.0, blocked=blocked, threats=np.zeros((0, 2)),
                      start=(0.0, 2.0), goal=(4.0, 4.0))  # fmt: skip
    space = FreeSpace(build_graph(problem), 1.0, None)
    pts = np.array([[0.5, 0.0], [2.0, 1.2], [3.0, 1.0], [2.0, 3.0]])
    # the wall y = -0.5, the square, its corner (2.5, 0.5), the wall y = 4.5
    np.testing.assert_allclose(space.wall_clearance(pts), [0.5, 0.7, math.hypot(0.5, 0.5), 1.5])


def test_room_a_corner_cannot_use_goes_to_its_neighbour() -> None:
    from antpath.planner.smoothing.smooth import allocate

    t90 = unit_tangent_length(math.pi / 2)  # 1.26 m at kappa = 1
    seg = np.array([0.5, 2.0, 10.0])
    # proportional split: A gets 0.5 (its first segment is short), B 2.0 / 2 = 1.0; B then
    # takes what A leaves on the middle segment, up to what it wants at kappa = 1
    t = allocate(seg, np.array([t90, t90]), 1.0)
    np.testing.assert_allclose(t, [0.5, t90])
    assert t[0] + t[1] <= seg[1]
    # without a turn radius (kappa 0) a corner takes all the room there is
    np.testing.assert_allclose(allocate(seg, np.array([t90, t90]), 0.0), [0.5, 1.5])


def test_a_plan_starting_on_a_threat_point_smooths_without_numpy_warnings() -> None:
    # A re-plan's head starts where the robot is; a threat dropped there (an [[events]]
    # add_threat at the robot) makes the first segment's threat integral infinite, and
    # inf - inf in the shortcut's cost budget printed a RuntimeWarning on the terminal.
    import warnings

    from antpath.planner.smoothing.free_space import FreeSpace
    from antpath.planner.smoothing.smooth import shortcut

    blocked = np.zeros((11, 11), bool)
    blocked[0:9, 5] = True  # a wall at x = 5 from y = 0 to 8: the path goes over it
    problem = Problem(xmin=0.0, ymin=0.0, grid=1.0, blocked=blocked,
                      threats=np.array([[0.0, 0.0]]), start=(0.0, 0.0), goal=(10.0, 0.0),
                      weight=0.5, safety_radius=0.0)  # fmt: skip
    graph = build_graph(problem, 0.0)
    pts = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 10.0], [6.0, 10.0], [6.0, 0.0], [10.0, 0.0]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = shortcut(pts, graph, FreeSpace(graph, 0.3, None))
    assert out[0].tolist() == [0.0, 0.0] and out[-1].tolist() == [10.0, 0.0]
    space = FreeSpace(graph, 0.3, None)
    assert all(space.segment_ok(a, b) for a, b in itertools.pairwise(out))
