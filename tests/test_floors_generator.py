"""The realistic floors of ``benchmarks/floors.py`` and the oracle of ``floors_oracle.py``."""

from __future__ import annotations

import importlib.util
import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from antpath.planner.maps.occupancy import load_occupancy

BENCH = Path(__file__).resolve().parents[1] / "benchmarks"


def _module(name: str):
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, BENCH / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod  # floors_oracle imports floors by name
    spec.loader.exec_module(mod)
    return mod


fl = _module("floors")
bf = _module("floors_oracle")


@pytest.mark.parametrize("kind", fl.TYPES)
def test_deterministic_per_seed(kind: str) -> None:
    a, b, c = fl.generate(kind, 3), fl.generate(kind, 3), fl.generate(kind, 4)
    assert np.array_equal(a.cells, b.cells)
    assert a.queries == b.queries and a.doors == b.doors
    assert a.cells.shape != c.cells.shape or not np.array_equal(a.cells, c.cells)


@pytest.mark.parametrize("kind", fl.TYPES)
def test_sizes_resolution_walls(kind: str) -> None:
    f = fl.generate(kind, 1)
    w, h = f.size
    assert 0.02 <= f.resolution <= 0.05
    assert 8 <= w <= 30 and 8 <= h <= 20
    assert w == int(w) and h == int(h)  # every G in {res, 0.1, 0.2, 0.25} divides it
    assert 0.1 - 1e-9 <= f.wall <= 0.2 + 1e-9
    kinds = [q["kind"] for q in f.queries]
    assert "in_wall" in kinds and "narrow" in kinds and kinds.count("free") >= 2
    r, c = (int(v / f.resolution) for v in reversed(f.queries[kinds.index("in_wall")]["start"]))
    assert f.cells[r, c] == fl.OCCUPIED


def test_door_widths() -> None:
    for seed in (0, 1, 2):
        doors = fl.generate("office", seed).doors
        widths = [d["width"] for d in doors if d["wall"] == "corridor"]
        assert all(0.3 - 1e-9 <= x <= 2.0 + 1e-9 for x in widths)
        narrow = [d["width"] for d in doors if d["narrow"]]
        assert narrow and all(0.3 - 1e-9 <= x <= 0.45 + 1e-9 for x in narrow)
        wide = [d["width"] for d in doors if not d["narrow"]]
        assert wide and min(wide) >= 0.5 - 1e-9
    for kind in ("warehouse", "cluttered"):
        gates = [d["width"] for d in fl.generate(kind, 0).doors if d["room"] in ("cage", "closet")]
        assert len(gates) == 1 and 0.3 - 1e-9 <= gates[0] <= 0.45 + 1e-9
    aisles = fl.generate("warehouse", 0).notes["aisles"]
    assert min(aisles) <= 0.5 + 1e-9 and max(aisles) > 1.0 and max(aisles) <= 3.0 + 1e-9


def test_narrow_door_is_a_real_gap() -> None:
    """The slot of the narrow room is open for its width and closed round it."""
    f = fl.generate("office", 0)
    d = next(d for d in f.doors if d["narrow"])
    res = f.resolution
    c0, n = round(d["x"] / res), round(d["width"] / res)
    row = f.cells[round(d["y"] / res)]
    assert (row[c0 : c0 + n] == fl.FREE).all()
    assert row[c0 - 1] == fl.OCCUPIED and row[c0 + n] == fl.OCCUPIED


def test_yaml_loads_with_antpath(tmp_path: Path) -> None:
    path = fl.write_set(tmp_path, [0], ("office", "cluttered"))
    manifest = json.loads(path.read_text())
    assert [m["seed"] for m in manifest["maps"]] == [0, 0]
    for m in manifest["maps"]:
        f = fl.generate(m["type"], 0)
        occ = load_occupancy(tmp_path / m["yaml"])
        assert occ.kind == "ros" and occ.resolution == pytest.approx(f.resolution)
        assert np.array_equal(occ.blocked, f.cells == fl.OCCUPIED)
        assert np.array_equal(occ.unknown, f.cells == fl.UNKNOWN)
        blocked, res, origin = bf.read_map(tmp_path / m["yaml"])  # the oracle's own reader
        assert np.array_equal(blocked, occ.blocked | occ.unknown) and origin == (0.0, 0.0)
        assert res == f.resolution
    assert (f.cells == fl.UNKNOWN).any()  # the cluttered room has its unknown patch


def test_oracle_on_a_door() -> None:
    """A wall with one door: 0.55 m fits a disc of the half-width and margin (0.25 m) and the
    body only marginally (within the configuration space's discretisation), 0.7 m surely,
    0.45 m neither."""
    res = 0.05
    for door, fits, body, expect in ((0.7, True, "yes", 0), (0.55, True, "marginal", -1),
                                     (0.45, False, "no", 3)):  # fmt: skip
        b = np.zeros((60, 60), dtype=bool)
        b[:, 29:31] = True
        b[20 : 20 + round(door / res), 29:31] = False
        o = bf.oracle(b, res, (0.0, 0.0), [0.75, 1.5], [2.25, 1.5])
        assert (o["fits"], o["body_fits"], o["expect"]) == (fits, body, expect), door
        assert o["start_valid"] and o["goal_valid"]
    o = bf.oracle(b, res, (0.0, 0.0), [1.5, 1.5], [2.25, 1.5])  # start in the wall
    assert o["expect"] == 2 and not o["start_valid"]


def test_sat_overlap_hand_made() -> None:
    res = 0.1
    # a 0.5 x 0.4 rectangle at heading 0 centred at (0, 0): x in [-0.25, 0.25], y in [-0.2, 0.2]
    over = bf.rect_overlaps(0.0, 0.0, 0.0, 0.5, 0.4, np.array([0.2]), np.array([0.0]), res)
    assert over.tolist() == [True]  # cell [0.2, 0.3] x [0, 0.1] overlaps by 0.05 m
    clear = bf.rect_overlaps(0.0, 0.0, 0.0, 0.5, 0.4, np.array([0.26, 0.25]), np.zeros(2), res)
    assert clear.tolist() == [False, False]  # just clear; touching the edge is not an overlap
    # rotated 45 degrees: the corner reaches hypot(0.25, 0.2) = 0.32 m along a diagonal, but a
    # cell at (0.2, 0.2) (lower-left corner) is beyond the rectangle's side along (1, 1)
    d = math.pi / 4
    near = bf.rect_overlaps(0.0, 0.0, d, 0.5, 0.4, np.array([0.2]), np.array([0.2]), res)
    assert near.tolist() == [False]  # the axis-aligned boxes overlap, the SAT separates them
    assert bf.rect_overlaps(0.0, 0.0, d, 0.5, 0.4, np.array([0.15]), np.array([0.15]), res)[0]
    # at heading 45 deg the corner (0.25, 0.2) rotates to (0.0354, 0.318): a cell below it
    tip = bf.rect_overlaps(0.0, 0.0, d, 0.5, 0.4, np.array([0.0]), np.array([0.3]), res)
    assert tip.tolist() == [True]
    assert not bf.rect_overlaps(0.0, 0.0, d, 0.5, 0.4, np.array([0.0]), np.array([0.32]), res)[0]


def test_body_overlaps_from_csv(tmp_path: Path) -> None:
    res = 0.05
    b = np.zeros((40, 40), dtype=bool)  # 2 x 2 m
    b[20, 30] = True  # the cell [1.5, 1.55] x [1.0, 1.05]
    csv = tmp_path / "t_trajectory.csv"
    csv.write_text(
        "t_s,x_m,y_m,heading_rad,v_m_s\n"
        "0.0,1.0,1.0,0.0,0\n"  # front at x = 1.25: clear
        "0.1,1.26,1.0,0.0,0\n"  # front at x = 1.51: over the cell
        "0.2,1.9,1.0,0.0,0\n"  # sticks out of the map
    )
    out = bf.body_overlaps(csv, b, res, (0.0, 0.0))
    assert out["rows"] == 3 and out["overlap_rows"] == 2
    assert out["first"]["row"] == 2 and out["first"]["x_m"] == pytest.approx(1.26)
    assert "blocked cell (row 20, col 30)" in out["first"]["what"]
