"""The seeded maze and room generators of ``benchmarks/synthetic_maps.py``."""

from __future__ import annotations

import importlib.util
from itertools import pairwise
from pathlib import Path

import numpy as np
import pytest
from scipy import ndimage

from antpath.planner import load_map

_SPEC = importlib.util.spec_from_file_location(
    "synthetic_maps", Path(__file__).resolve().parents[1] / "benchmarks" / "synthetic_maps.py"
)
sm = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(sm)

CASES = [("maze", 64, 1), ("maze", 64, 2), ("maze", 40, 4), ("braid", 64, 2)]
CASES += [("room", 64, 8), ("room", 50, 16)]


def _components(blocked: np.ndarray) -> int:
    return int(ndimage.label(~blocked)[1])  # 4-connected components of the free cells


def _links(blocked: np.ndarray) -> int:
    free = ~blocked
    return int((free[1:] & free[:-1]).sum() + (free[:, 1:] & free[:, :-1]).sum())


@pytest.mark.parametrize(("kind", "size", "param"), CASES)
def test_same_seed_same_map_other_seed_other_map(kind: str, size: int, param: int) -> None:
    a = sm.generate(kind, size, param, 3)
    assert np.array_equal(a, sm.generate(kind, size, param, 3))
    assert not np.array_equal(a, sm.generate(kind, size, param, 4))


@pytest.mark.parametrize(("kind", "size", "param"), CASES)
def test_free_space_is_one_connected_region(kind: str, size: int, param: int) -> None:
    for seed in range(3):
        blocked = sm.generate(kind, size, param, seed)
        assert blocked.shape == (size, size)
        assert 0.2 < (~blocked).mean() < 0.95
        assert _components(blocked) == 1


def test_perfect_maze_of_width_1_is_a_tree_and_braiding_adds_loops() -> None:
    perfect = sm.maze(64, 1, 0)
    assert _links(perfect) == int((~perfect).sum()) - 1  # a spanning tree of the free cells
    braided = sm.maze(64, 1, 0, braid=0.1)
    assert (braided <= perfect).all()  # braiding only opens walls
    assert _links(braided) > int((~braided).sum()) - 1 + 20  # 0.1 of ~900 walls: loops


def test_maze_corridors_are_width_cells_wide() -> None:
    blocked = sm.maze(64, 4, 0)  # pitch 5: wall rows and columns at 0, 5, 10, ...
    cells = blocked[1:61, 1:61].reshape(12, 5, 12, 5)[:, :4, :, :4]
    assert not cells.any()  # every 4 x 4 maze cell is free
    assert blocked[::5, ::5][:13, :13].all()  # wall crossings stay blocked
    assert blocked[61:].all() and blocked[:, 61:].all()  # rows past 12 * 5 + 1 are blocked


def test_rooms_have_one_or_two_doors_per_wall_segment() -> None:
    pitch, door = 8, 1
    blocked = sm.rooms(64, pitch, 5, door=door)
    lines = list(range(pitch - 1, 63, pitch))
    assert blocked[np.ix_(lines, lines)].all()  # crossings are wall
    bounds = [-1, *lines, 64]
    for line in lines:
        for lo, hi in pairwise(bounds):
            for seg in (blocked[line, lo + 1 : hi], blocked[lo + 1 : hi, line]):
                assert door <= (~seg).sum() <= 2 * door
    rooms_free = np.delete(np.delete(blocked, lines, axis=0), lines, axis=1)
    assert not rooms_free.any()  # room interiors are free


def test_written_files_load_with_the_right_header_and_size(tmp_path: Path) -> None:
    paths = sm.write_set(tmp_path, seed=2, spec=(("maze", 64, 2), ("room", 64, 8)))
    assert [p.name for p in paths] == ["maze64-2-2.map", "room64-8-2.map"]
    for path, (kind, size, param) in zip(paths, [("maze", 64, 2), ("room", 64, 8)], strict=True):
        text = path.read_text()
        assert text.splitlines()[:4] == ["type octile", "height 64", "width 64", "map"]
        assert set("".join(text.splitlines()[4:])) == {".", "@"}
        # the loader counts rows from the bottom; the generator writes row 0 first (top)
        assert np.array_equal(load_map(path), sm.generate(kind, size, param, 2)[::-1])


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: sm.maze(64, 0, 0), "width must be >= 1"),
        (lambda: sm.maze(2, 1, 0), "holds no corridor"),
        (lambda: sm.maze(64, 1, 0, braid=1.5), "braid must be in"),
        (lambda: sm.rooms(64, 2, 0), "pitch >= door"),
        (lambda: sm.generate("cave", 64, 1, 0), "kind must be"),
    ],
)
def test_bad_arguments_are_refused(call, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        call()
