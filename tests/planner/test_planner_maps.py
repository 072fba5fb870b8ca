"""Occupancy maps: PGM / PNG / ROS YAML readers, cell by cell, and the conservative sampling."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest

from antpath.inputs import InputError, read_input
from antpath.planner.errors import ConfigError, MapFormatError
from antpath.planner.maps.occupancy import OccupancyMap, downsample_any, load_occupancy, node_grid
from antpath.planner.maps.rosmap import classify

# 3 x 2 image, first row = top: black, white, 205 grey / white, black, white
PIXELS = [[0, 255, 205], [255, 0, 255]]
YAML = """image: {image}
resolution: 0.5
origin: [1.0, 2.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
"""


def _p5(path: Path, rows: list[list[int]]) -> Path:
    h, w = len(rows), len(rows[0])
    path.write_bytes(f"P5\n{w} {h}\n255\n".encode() + bytes(v for r in rows for v in r))
    return path


def _p2(path: Path, rows: list[list[int]]) -> Path:
    h, w = len(rows), len(rows[0])
    body = "\n".join(" ".join(map(str, r)) for r in rows)
    path.write_text(f"P2\n# plain\n{w} {h}\n255\n{body}\n")
    return path


def _png(path: Path, rgba: np.ndarray) -> Path:
    from PIL import Image

    Image.fromarray(rgba.astype(np.uint8)).save(path)
    return path


# the 2 x 3 masks expected from PIXELS, row 0 at the BOTTOM (the image's last row)
BLOCKED = [[False, True, False], [True, False, False]]
UNKNOWN = [[False, False, False], [False, False, True]]


@pytest.mark.parametrize("writer", [_p5, _p2], ids=["P5", "P2"])
def test_pgm_cell_by_cell(tmp_path: Path, writer) -> None:
    occ = load_occupancy(writer(tmp_path / "m.pgm", PIXELS))
    assert occ.kind == "image" and occ.resolution is None
    assert occ.blocked.tolist() == BLOCKED
    assert occ.unknown.tolist() == UNKNOWN


def test_png_averages_the_colour_channels(tmp_path: Path) -> None:
    # (255 - mean) / 255: mean 30 -> p = 0.88 occupied; mean 240 -> 0.06 free;
    # mean 180 -> 0.29 unknown (between 0.196 and 0.65)
    rgb = np.array([[[90, 0, 0], [240, 240, 240], [180, 200, 160]]])
    occ = load_occupancy(_png(tmp_path / "m.png", rgb))
    assert occ.blocked.tolist() == [[True, False, False]]
    assert occ.unknown.tolist() == [[False, False, True]]


def test_ros_yaml_origin_resolution_and_nodes(tmp_path: Path) -> None:
    _p5(tmp_path / "m.pgm", PIXELS)
    (tmp_path / "m.yaml").write_text(YAML.format(image="m.pgm"))
    occ = load_occupancy(tmp_path / "m.yaml")
    assert occ.kind == "ros" and occ.resolution == 0.5
    assert occ.origin == (1.25, 2.25)  # the YAML's corner plus half a pixel
    assert occ.blocked.tolist() == BLOCKED and occ.unknown.tolist() == UNKNOWN
    g = node_grid(occ, 0.5)  # G = resolution: one node per pixel, nodes at pixel centres
    assert (g.xmin, g.ymin) == (1.25, 2.25)
    assert g.blocked.tolist() == [[False, True, False], [True, False, True]]  # unknown blocked
    assert g.map_extent == (1.0, 2.0, 2.5, 3.0)
    free = node_grid(occ, 0.5, unknown_blocked=False)
    assert free.blocked.tolist() == BLOCKED


def test_negate_and_the_modes_worked_by_hand() -> None:
    grey = np.array([[0.0, 45.0, 100.0, 101.0, 200.0, 255.0]])
    alpha = np.array([[255.0, 255.0, 255.0, 255.0, 100.0, 255.0]])
    kw = {"occupied_thresh": 0.65, "free_thresh": 0.196}
    # trinary: p = (255 - x) / 255 = 1, .82, .61, .60, .22, 0
    b, u = classify(grey, None, negate=False, **kw)
    assert b.tolist() == [[True, True, False, False, False, False]]
    assert u.tolist() == [[False, False, True, True, True, False]]
    # negate: p = x / 255 = 0, .18, .39, .40, .78, 1
    b, u = classify(grey, None, negate=True, **kw)
    assert b.tolist() == [[False, False, False, False, True, True]]
    assert u.tolist() == [[False, False, True, True, False, False]]
    # scale: as trinary, and the transparent pixel (alpha 100) is unknown
    b, u = classify(grey, alpha, negate=True, mode="scale", **kw)
    assert b.tolist() == [[False, False, False, False, False, True]]
    assert u.tolist() == [[False, False, True, True, True, False]]
    # raw: x / 100 is the occupancy (0 free, 0.45 between the thresholds, 1 occupied);
    # above 100 unknown
    b, u = classify(grey, None, negate=False, mode="raw", **kw)
    assert b.tolist() == [[False, False, True, False, False, False]]
    assert u.tolist() == [[False, True, False, True, True, True]]


def _reference(blocked: np.ndarray, grid: float, res: float) -> np.ndarray:
    """Brute force: node blocked iff a blocked cell overlaps its square by more than an edge."""
    h, w = blocked.shape
    nx, ny = math.floor(w * res / grid + 1e-9), math.floor(h * res / grid + 1e-9)
    out = np.zeros((ny, nx), dtype=bool)
    tol = 1e-9 * res
    for r in range(ny):
        for c in range(nx):
            for i in range(h):
                for j in range(w):
                    if (blocked[i, j] and j * res < (c + 1) * grid - tol
                            and (j + 1) * res > c * grid + tol
                            and i * res < (r + 1) * grid - tol
                            and (i + 1) * res > r * grid + tol):  # fmt: skip
                        out[r, c] = True
    return out


@pytest.mark.parametrize("grid", [0.3, 0.25, 0.1, 0.05, 0.04, 0.7])
def test_sampling_is_conservative_cell_by_cell(grid: float) -> None:
    rng = np.random.default_rng(7)
    cells = rng.random((9, 12)) < 0.15
    got = downsample_any(cells, grid, 0.1)
    np.testing.assert_array_equal(got, _reference(cells, grid, 0.1))


def test_integer_ratios_are_block_any_and_kron() -> None:
    cells = np.zeros((6, 9), dtype=bool)
    cells[4, 7] = True  # one blocked cell
    coarse = downsample_any(cells, 0.3, 0.1)  # 3 x 3 cells per node
    assert coarse.shape == (2, 3) and coarse.sum() == 1 and coarse[1, 2]
    fine = downsample_any(cells, 0.05, 0.1)  # 2 x 2 nodes per cell: exactly the cell
    np.testing.assert_array_equal(fine, np.kron(cells, np.ones((2, 2), dtype=bool)))


def test_finer_grid_with_a_non_integer_ratio_grows_the_wall_by_less_than_g() -> None:
    cells = np.zeros((1, 5), dtype=bool)
    cells[0, 2] = True  # x in [0.2, 0.3)
    row = downsample_any(cells, 0.04, 0.1)[0]  # nodes squares [0.04 k, 0.04 (k + 1))
    assert len(row) == 12  # floor(0.5 / 0.04)
    # squares 5 [0.20, 0.24), 6 [0.24, 0.28) inside, 7 [0.28, 0.32) straddles the edge
    assert np.flatnonzero(row).tolist() == [5, 6, 7]


def test_grid_larger_than_the_map_is_refused() -> None:
    with pytest.raises(ConfigError, match=r"map\.grid.*larger than the map"):
        downsample_any(np.zeros((3, 3), dtype=bool), 1.0, 0.1)


def test_moving_ai_map_keeps_one_node_per_cell() -> None:
    cells = np.array([[False, True], [False, False]])
    occ = OccupancyMap(cells, np.zeros_like(cells), "movingai")
    g = node_grid(occ, 2.0, origin=(3.0, 4.0))
    assert g.blocked.tolist() == cells.tolist() and (g.xmin, g.ymin) == (3.0, 4.0)


BAD_YAML = [
    ("missing-image", "image: m.pgm\n", "", "image: missing required key"),
    ("missing-origin", "origin: [1.0, 2.0, 0.0]\n", "", "origin: missing required key"),
    ("missing-negate", "negate: 0\n", "", "negate: missing"),
    ("resolution-string", "resolution: 0.5", 'resolution: "fine"', "resolution: must be a finite"),
    ("resolution-zero", "resolution: 0.5", "resolution: 0", "resolution: must be > 0"),
    ("origin-short", "origin: [1.0, 2.0, 0.0]", "origin: [1.0]", "origin: must be [x, y, yaw]"),
    ("origin-yaw", "origin: [1.0, 2.0, 0.0]", "origin: [1.0, 2.0, 0.5]", "origin[2]: yaw"),
    ("origin-y-text", "origin: [1.0, 2.0, 0.0]", "origin: [1.0, a, 0.0]", "origin[1]: must be a"),
    ("origin-x-bool", "origin: [1.0, 2.0, 0.0]", "origin: [true, 2.0]", "origin[0]: must be"),
    ("origin-yaw-nan", "origin: [1.0, 2.0, 0.0]", "origin: [1, 2, .nan]", "origin[2]: must be"),
    ("occupied-above-one", "occupied_thresh: 0.65", "occupied_thresh: 1.5", "occupied_thresh"),
    ("free-negative", "free_thresh: 0.196", "free_thresh: -0.1", "free_thresh: must be in"),
    ("free-above-occupied", "free_thresh: 0.196", "free_thresh: 0.9", "free_thresh: must be <="),
    ("negate-two", "negate: 0", "negate: 2", "negate: must be 0 or 1 (or false/true), got 2"),
    ("negate-float", "negate: 0", "negate: 1.0", "negate: must be 0 or 1"),
    ("negate-text", "negate: 0", 'negate: "1"', "negate: must be 0 or 1"),
    ("mode-unknown", "free_thresh: 0.196", "free_thresh: 0.196\nmode: fancy", "mode: must be"),
    ("image-missing", "image: m.pgm", "image: none.pgm", "none.pgm: image not found"),
    ("image-suffix", "image: m.pgm", "image: m.jpg", "must be a .pgm or .png"),
    ("image-folder", "image: m.pgm", "image: sub.png", "is a folder"),
    ("image-truncated", "image: m.pgm", "image: junk.pgm", "junk.pgm: cannot decode"),
    ("not-a-mapping", YAML.format(image="m.pgm"), "- 1\n- 2\n", "expected a YAML mapping"),
    ("yaml-syntax", "negate: 0", "negate: [0", "invalid YAML"),
]


@pytest.mark.parametrize(("old", "new", "match"), [c[1:] for c in BAD_YAML],
                         ids=[c[0] for c in BAD_YAML])  # fmt: skip
def test_bad_yaml_is_one_line_naming_file_and_key(tmp_path: Path, old, new, match) -> None:
    _p5(tmp_path / "m.pgm", PIXELS)
    (tmp_path / "junk.pgm").write_bytes(b"P5\n3 2\n255\n\x00")  # truncated
    (tmp_path / "sub.png").mkdir()
    text = YAML.format(image="m.pgm")
    (tmp_path / "m.yaml").write_text(text.replace(old, new) if old in text else new)
    with pytest.raises(MapFormatError) as exc:
        load_occupancy(tmp_path / "m.yaml")
    msg = str(exc.value)
    assert "\n" not in msg and match in msg and "m.yaml" in msg


@pytest.mark.parametrize(("word", "negate"), [("true", 1), ("false", 0), ("yes", 1)])
def test_negate_true_and_false_read_as_nav2_reads_them(tmp_path: Path, word, negate) -> None:
    # nav2's map_server reads negate as an int, else as a bool (yaml-cpp: true/false, yes/no)
    _p5(tmp_path / "m.pgm", PIXELS)
    for name, value in (("w.yaml", word), ("n.yaml", negate)):
        text = YAML.format(image="m.pgm").replace("negate: 0\n", f"negate: {value}\n")
        (tmp_path / name).write_text(text)
    got, want = load_occupancy(tmp_path / "w.yaml"), load_occupancy(tmp_path / "n.yaml")
    assert got.blocked.tolist() == want.blocked.tolist()
    assert got.unknown.tolist() == want.unknown.tolist()
    assert (got.blocked.tolist() == BLOCKED) == (negate == 0)


def test_unsupported_suffix_and_bad_images(tmp_path: Path) -> None:
    with pytest.raises(MapFormatError, match=r"unsupported map format '\.bmp'"):
        load_occupancy(tmp_path / "m.bmp")
    (tmp_path / "x.png").write_bytes(b"not an image")
    with pytest.raises(MapFormatError, match=r"x\.png: not a PGM or PNG"):
        load_occupancy(tmp_path / "x.png")
    with pytest.raises(MapFormatError, match="image not found"):
        load_occupancy(tmp_path / "none.pgm")


def test_read_input_refuses_special_and_large_files(tmp_path: Path) -> None:
    fifo = tmp_path / "fifo.pgm"
    os.mkfifo(fifo)  # reading would block forever: refused before opening
    with pytest.raises(InputError, match="is a FIFO"):
        read_input(fifo)
    with pytest.raises(MapFormatError, match="is a FIFO"):
        load_occupancy(fifo)
    with pytest.raises(InputError, match="is a folder"):
        read_input(tmp_path)
    big = tmp_path / "big.map"
    big.write_bytes(b"x" * 101)
    with pytest.raises(InputError, match="101 bytes, more than the limit of 100 bytes"):
        read_input(big, limit=100)
    assert read_input(big, limit=101) == b"x" * 101


def test_image_with_too_many_pixels_is_refused_before_decoding(tmp_path: Path, monkeypatch) -> None:
    import antpath.planner.maps.image as imagemap

    path = _png(tmp_path / "m.png", np.full((10, 10, 3), 255))
    monkeypatch.setattr(imagemap, "MAX_PIXELS", 50)
    with pytest.raises(MapFormatError, match=r"m\.png: image is 10 x 10 pixels; allowed 1 to 50"):
        load_occupancy(path)
