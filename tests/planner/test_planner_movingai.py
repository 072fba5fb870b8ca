"""Moving AI ``.map`` files: the four header lines in their order, then the grid."""

from __future__ import annotations

from pathlib import Path

import pytest

from antpath.planner.errors import MapFormatError
from antpath.planner.maps.movingai import load_map, parse_map

ROOT = Path(__file__).resolve().parents[2]
GRID = "..@\n...\n"
GOOD = "type octile\nheight 2\nwidth 3\nmap\n" + GRID

# (case id, header text, line named, what the message says is expected there)
BAD_HEADERS = [
    ("no-type-line", "height 2\nwidth 3\nmap\n", 1, "'type octile'"),
    ("other-type", "type grid\nheight 2\nwidth 3\nmap\n", 1, "'type octile'"),
    ("width-before-height", "type octile\nwidth 3\nheight 2\nmap\n", 2, "'height H'"),
    ("no-width", "type octile\nheight 2\nmap\n", 3, "'width W'"),
    ("height-not-whole", "type octile\nheight 2.0\nwidth 3\nmap\n", 2, "'height H'"),
    ("height-zero", "type octile\nheight 0\nwidth 3\nmap\n", 2, "'height H' (H rows, a whole"),
    ("extra-header-line", "type octile\nheight 2\nwidth 3\nversion 1\nmap\n", 4, "'map'"),
    ("map-with-a-word", "type octile\nheight 2\nwidth 3\nmap now\n", 4, "'map'"),
    ("stops-after-width", "type octile\nheight 2\nwidth 3\n", 4, "'map'"),
]


@pytest.mark.parametrize(
    ("header", "line", "expected"), [c[1:] for c in BAD_HEADERS], ids=[c[0] for c in BAD_HEADERS]
)
def test_a_malformed_header_names_file_line_and_what_is_expected(
    tmp_path: Path, header: str, line: int, expected: str
) -> None:
    path = tmp_path / "m.map"
    path.write_text(header + (GRID if header.endswith("map\n") else ""))
    with pytest.raises(MapFormatError) as exc:
        load_map(path)
    msg = str(exc.value)
    assert msg.startswith(f"{path}: line {line}: expected {expected}"), msg
    assert "'type octile', 'height H', 'width W' and 'map', in that order" in msg
    assert "\n" not in msg


@pytest.mark.parametrize(
    "text",
    [GOOD, GOOD.replace("\n", "\r\n"), "\ufeff" + GOOD, GOOD.upper().replace("..@", "..@")],
    ids=["plain", "windows-line-ends", "byte-order-mark", "upper-case-words"],
)
def test_a_well_formed_header_is_read(text: str) -> None:
    blocked = parse_map(text, "m.map")
    assert blocked.tolist() == [[False, False, False], [False, False, True]]  # row 0 at bottom


def test_every_bundled_and_shared_map_still_loads() -> None:
    maps = sorted((ROOT / "scenarios" / "data" / "maps").glob("*.map"))
    shared = Path("/work/shared/maps")
    maps += sorted(shared.glob("*.map")) if shared.is_dir() else []
    assert len(maps) >= 6
    for path in maps:
        assert load_map(path).size > 0, path


@pytest.mark.parametrize(
    ("row", "column", "char"),
    [(".Z.", 2, "'Z'"), (". .", 2, "' '"), ("..\t", 3, "'\\t'"), ("g..", 1, "'g'")],
    ids=["unknown-letter", "space", "tab", "lower-case-ground"],
)
def test_a_character_outside_the_terrain_set_names_line_and_column(
    row: str, column: int, char: str
) -> None:
    text = GOOD.replace("...\n", row + "\n")
    with pytest.raises(MapFormatError) as exc:
        parse_map(text, "m.map")
    assert str(exc.value) == (
        f"m.map: line 6, column {column}: {char} is not a terrain character; "
        "allowed: . G S @ O T W (. G S passable, @ O T W blocked)"
    )


def test_every_terrain_character_is_read() -> None:
    blocked = parse_map("type octile\nheight 1\nwidth 7\nmap\n.GS@OTW\n", "m.map")
    assert blocked.tolist() == [[False, False, False, True, True, True, True]]
