"""Integers longer than Python reads from text (4,300 digits) and long values in messages.

tomllib hands such an integer to ``int()``, which raises a bare ``ValueError``; it must be
refused like any other bad value (one line naming the source and the key, exit 2), and a
long value is shown clipped, never in full.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from hostile import scenario_file
from test_bad_input import BASE

import antpath
from antpath.scenarios.cli.main import main
from antpath.scenarios.errors import ScenarioError, shown

HUGE = "9" * 5000
CLIPPED = "99999999999999999999... (5,000 digits)"


def _one_line(capsys) -> str:
    err = capsys.readouterr().err.strip()
    assert "Traceback" not in err and len(err.splitlines()) == 1, err[:2000]
    assert len(err) < 300, err[:300]
    return err


@pytest.mark.parametrize(
    ("item", "key"),
    [
        (f"planner.ants={HUGE}", "planner.ants"),
        (f"map.start=[0, {HUGE}]", "map.start[1]"),
        (f"map.threats=[[1, 1], [2, -{HUGE}]]", "map.threats[1][1]"),
    ],
)
def test_a_huge_integer_after_set_names_set_and_the_key(
    tmp_path: Path, capsys, item: str, key: str
) -> None:
    assert main(["plan", str(scenario_file(tmp_path)), "--set", item]) == 2
    err = _one_line(capsys)
    assert err.startswith(f"antpath: error: --set: {key}: must be an integer in"), err
    assert CLIPPED in err


def test_a_huge_integer_in_the_file_names_the_file_and_the_key(tmp_path: Path, capsys) -> None:
    path = scenario_file(tmp_path, BASE.replace("ants = 4", f"ants = -{HUGE}"))
    assert main(["plan", str(path)]) == 2
    err = _one_line(capsys)
    assert err.startswith(f"antpath: error: {path}: planner.ants: must be an integer in"), err
    assert f"-{CLIPPED}" in err


def test_a_huge_integer_in_a_sweep_grid_names_the_grid(tmp_path: Path, capsys) -> None:
    path = scenario_file(tmp_path)
    args = ["sweep", str(path), "--grid", f"planner.ants=2,{HUGE}", "--out", str(tmp_path / "o")]
    assert main([*args, "--seeds", "1", "--scheduler", "in-process"]) == 2
    assert _one_line(capsys).startswith("antpath: error: --grid: planner.ants: must be")
    assert not (tmp_path / "o").exists()


def test_the_api_raises_the_scenario_error(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError, match=r"planner\.ants: must be an integer") as e:
        antpath.load_scenario(scenario_file(tmp_path), overrides=[f"planner.ants={HUGE}"])
    assert e.value.key == "planner.ants" and CLIPPED in str(e.value)
    with pytest.raises(ScenarioError, match=r"seed: must be an integer in \[0, 2\*\*63\)") as e:
        antpath.load_scenario(scenario_file(tmp_path), seed=10**5000)
    assert "10000000000000000000... (5,001 digits)" in str(e.value)


def test_a_long_value_within_the_limit_is_clipped_in_the_message(tmp_path: Path, capsys) -> None:
    path = scenario_file(tmp_path)
    assert main(["plan", str(path), "--set", "planner.ants=" + "9" * 4000]) == 2
    assert "99999999999999999999... (4,000 digits)" in _one_line(capsys)
    assert main(["plan", str(path), "--set", "planner.ants=" + "x" * 4000]) == 2
    assert "'xxxxxxxxxxxxxxxxxxx... (4,002 characters)" in _one_line(capsys)


@pytest.mark.parametrize(
    ("value", "text"),
    [
        (10**40 - 1, "9" * 40),
        (-(10**40), "-10000000000000000000... (41 digits)"),
        ("a" * 38, repr("a" * 38)),
        (True, "true"),
    ],
)
def test_shown_clips_only_long_values(value: object, text: str) -> None:
    assert shown(value) == text


def test_a_list_of_the_wrong_length_counts_its_values(tmp_path: Path, capsys) -> None:
    assert main(["plan", str(scenario_file(tmp_path)), "--set", "map.start=[1]"]) == 2
    assert "must be a list of 2 numbers, got 1 value: [1]" in _one_line(capsys)


@pytest.mark.parametrize(
    ("grid", "nodes"), [("1e-300", "about 2e+301 x 2e+301 nodes"), ("1e-4", "200,001 x 200,001")]
)
def test_a_grid_far_too_fine_is_refused_with_sane_numbers(
    tmp_path: Path, capsys, grid: str, nodes: str
) -> None:
    assert main(["plan", str(scenario_file(tmp_path)), "--set", f"map.grid={grid}"]) == 2
    err = _one_line(capsys)
    assert err.startswith("antpath: error: --set: map.grid: the grid is too fine: "), err
    assert nodes in err and "of memory hold about" in err
    assert "inf" not in err and not any(len(w) > 20 for w in err.split())
