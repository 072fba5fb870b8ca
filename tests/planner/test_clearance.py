"""The clearance field: exact on the half-cell lattice, a lower bound off it, exact decisions."""

from __future__ import annotations

import numpy as np
import pytest

from antpath.planner.body.clearance import clearance_field, lattice_seeds, walls_only

RES = 0.05
CORNER = (1.0, 2.0)


def _brute(blocked: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Distance from each point to the nearest blocked square or the map's edge, by hand."""
    rr, cc = np.nonzero(blocked)
    x0 = CORNER[0] + cc * RES
    y0 = CORNER[1] + rr * RES
    h, w = blocked.shape
    out = []
    for px, py in pts:
        dx = np.maximum(np.maximum(x0 - px, px - x0 - RES), 0.0)
        dy = np.maximum(np.maximum(y0 - py, py - y0 - RES), 0.0)
        edge = min(px - CORNER[0], CORNER[0] + w * RES - px, py - CORNER[1],
                   CORNER[1] + h * RES - py)  # fmt: skip
        out.append(min(float(np.hypot(dx, dy).min()) if len(rr) else np.inf, max(edge, 0.0)))
    return np.array(out)


@pytest.fixture(scope="module")
def case() -> tuple[np.ndarray, object]:
    rng = np.random.default_rng(1)
    blocked = rng.random((30, 40)) < 0.05
    return blocked, clearance_field(blocked, RES, CORNER)


def test_seeds_are_the_lattice_points_of_closed_blocked_squares() -> None:
    b = np.zeros((2, 3), dtype=bool)
    b[0, 1] = True
    seeds = lattice_seeds(b)
    assert seeds.shape == (5, 7)
    # cell (0, 1) covers lattice rows 0-2, columns 2-4 (corners, midpoints and its centre)
    expect = np.zeros((5, 7), dtype=bool)
    expect[0:3, 2:5] = True
    np.testing.assert_array_equal(seeds, expect)


def test_exact_on_lattice_points(case) -> None:
    blocked, field = case
    i, j = np.meshgrid(np.arange(61), np.arange(81), indexing="ij")
    pts = np.column_stack((CORNER[0] + j.ravel() * RES / 2, CORNER[1] + i.ravel() * RES / 2))
    pts = pts[::5]
    got = field.bound(pts)
    want = _brute(blocked, pts)
    np.testing.assert_allclose(got, want, atol=1e-7)
    assert np.all(got <= want + 1e-12)  # float32, rounded down: never above the truth


def test_bound_off_the_lattice_and_exact_decisions(case) -> None:
    blocked, field = case
    rng = np.random.default_rng(2)
    pts = np.column_stack((rng.uniform(1.0, 3.0, 1500), rng.uniform(2.0, 3.5, 1500)))
    want = _brute(blocked, pts)
    lb = field.bound(pts)
    assert np.all(lb <= want + 1e-9)
    assert np.max(want - lb) <= RES / np.sqrt(2) + 1e-9  # twice the half-diagonal of res / 2
    assert np.max(want - lb) > 1e-3  # and a bound, not the exact value everywhere
    np.testing.assert_allclose(np.minimum(field.distance(pts, 0.4), 0.4),
                               np.minimum(want, 0.4), atol=1e-9)  # fmt: skip
    for need in (0.04, 0.1, 0.25):
        ok = field.clear(pts, need)
        margin = np.abs(want - need) > 1e-9  # ties decided either way by round-off
        np.testing.assert_array_equal(ok[margin], (want >= need)[margin])


def test_segments_are_decided_exactly(case) -> None:
    blocked, field = case
    rng = np.random.default_rng(3)
    t = np.linspace(0.0, 1.0, 2001)[:, None]
    for _ in range(60):
        a = rng.uniform((1.1, 2.1), (2.9, 3.4))
        b = np.clip(a + rng.normal(0.0, 0.3, 2), (1.01, 2.01), (2.99, 3.49))
        dmin = _brute(blocked, a + t * (b - a)).min()
        for need in (0.03, 0.08):
            if abs(dmin - need) > 2e-4:  # the dense brute force is within that of the truth
                assert field.segment_clear(a, b, need) == (dmin >= need), (a, b, need, dmin)


def test_walls_only_and_added_boxes() -> None:
    field = walls_only((0.0, 0.0, 10.0, 5.0))
    pts = np.array([[1.0, 1.0], [5.0, 2.5], [-1.0, 1.0]])
    np.testing.assert_allclose(field.distance(pts, 10.0), [1.0, 2.5, 0.0])
    boxed = field.with_box((4.0, 0.0, 6.0, 2.0))
    np.testing.assert_allclose(boxed.distance(pts, 10.0), [1.0, 0.5, 0.0])
    assert field.segment_clear((1.0, 2.5), (9.0, 2.5), 0.9)  # its ends are 1 m from walls
    assert not field.segment_clear((1.0, 2.5), (9.0, 2.5), 1.1)
    assert not boxed.segment_clear((1.0, 2.5), (9.0, 2.5), 0.6)
    assert boxed.segment_clear((1.0, 2.5), (9.0, 2.5), 0.5)
