"""Hostile output locations: links in the output folder, the sweep's inputs among its outputs.

A link where an output goes is replaced by the new file, never written through (the file it
names stays as it was); a sweep refuses, before any task, an output that is a folder or one
of its own inputs (see hostile.py for the checks of every case).
"""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path

import pytest
from hostile import antpath, assert_clean, char_device, map_scenario, no_temp_files, scenario_file


def _links_to_outside(folder: Path, names: list[str], outside: Path) -> dict[Path, bytes]:
    """A link in ``folder`` for each name, to a file of its own in ``outside``."""
    folder.mkdir(exist_ok=True)
    outside.mkdir(exist_ok=True)
    kept = {}
    for name in names:
        victim = outside / f"victim-{name}"
        victim.write_bytes(f"not antpath's: {name}\n".encode())
        os.symlink(victim, folder / name)
        kept[victim] = victim.read_bytes()
    return kept


def _replaced(folder: Path, names: list[str]) -> bool:
    return all(not (folder / n).is_symlink() and (folder / n).is_file() for n in names)


def test_links_among_the_run_outputs_are_replaced_never_written_through(tmp_path: Path) -> None:
    path = scenario_file(tmp_path)
    names = ["t.json", "t.rrd", "t_waypoints.csv", "t_trajectory.csv", "t_reference.csv"]
    kept = _links_to_outside(tmp_path / "r", names, tmp_path / "outside")
    kept |= _links_to_outside(tmp_path, ["j.json"], tmp_path / "outside")
    assert_clean(antpath(tmp_path, "run", path.name, "--out", "r", "--json", "j.json"), 0)
    assert {p: p.read_bytes() for p in kept} == kept  # nothing outside the output touched
    assert _replaced(tmp_path / "r", names) and _replaced(tmp_path, ["j.json"])
    assert json.loads((tmp_path / "r" / "t.json").read_text())["scenario"]["name"] == "t"
    assert no_temp_files(tmp_path)


def test_a_link_named_by_plot_out_is_replaced(tmp_path: Path) -> None:
    path = scenario_file(tmp_path)
    kept = _links_to_outside(tmp_path / "f", ["p.png"], tmp_path / "outside")
    assert_clean(antpath(tmp_path, "plot", path.name, "--out", "f/p.png"), 0)
    assert {p: p.read_bytes() for p in kept} == kept
    assert _replaced(tmp_path / "f", ["p.png"])
    assert (tmp_path / "f" / "p.png").read_bytes()[:4] == b"\x89PNG"


def test_json_through_a_link_to_a_device_is_written_in_place(tmp_path: Path) -> None:
    # as `--json /dev/stdout` (a link): the device is written, neither it nor the link replaced
    dev = char_device(tmp_path / "null")
    os.symlink(dev, tmp_path / "out.json")
    path = scenario_file(tmp_path)
    assert_clean(antpath(tmp_path, "plan", path.name, "--json", "out.json"), 0)
    assert (tmp_path / "out.json").is_symlink() and stat.S_ISCHR(os.stat(dev).st_mode)


def test_nothing_is_ever_renamed_onto_a_fifo(tmp_path: Path) -> None:
    from antpath.scenarios.outputs.files import atomic_path

    os.mkfifo(tmp_path / "pipe")
    with pytest.raises(OSError, match="never replaced"), atomic_path(tmp_path / "pipe") as tmp:
        tmp.write_text("x")
    assert stat.S_ISFIFO(os.lstat(tmp_path / "pipe").st_mode) and no_temp_files(tmp_path)


_SWEEP = ("sweep", "--grid", "cost.weight=0.1,0.5", "--set", "planner.iterations=2", "--out", "o")


def test_a_sweep_journal_link_is_refused_and_never_appended_through(tmp_path: Path) -> None:
    scenario_file(tmp_path)
    kept = _links_to_outside(tmp_path / "o", ["results.journal.jsonl"], tmp_path / "outside")
    proc = antpath(tmp_path, _SWEEP[0], "s.toml", *_SWEEP[1:])
    assert_clean(proc, 2, "results.journal.jsonl", "symbolic link")
    assert {p: p.read_bytes() for p in kept} == kept
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == ["results.journal.jsonl"]


@pytest.mark.slow
def test_sweep_summary_links_are_replaced(tmp_path: Path) -> None:
    scenario_file(tmp_path)
    names = ["summary.md", "summary.csv", "results.parquet", "sweep_cost.weight.png"]
    kept = _links_to_outside(tmp_path / "o", names, tmp_path / "outside")
    assert_clean(antpath(tmp_path, _SWEEP[0], "s.toml", *_SWEEP[1:]), 0)
    assert {p: p.read_bytes() for p in kept} == kept
    assert _replaced(tmp_path / "o", names) and no_temp_files(tmp_path)


@pytest.mark.parametrize(
    ("name", "needle"),
    [
        ("summary.md", "scenario file"),
        ("results.journal.jsonl", "scenario file"),
        ("sweep_cost.weight.png", "map file"),
    ],
)
def test_sweep_never_overwrites_its_own_inputs(tmp_path: Path, name: str, needle: str) -> None:
    out = tmp_path / "o"
    out.mkdir()
    if name.endswith(".png"):  # a map image in the output folder, named as a sweep figure
        from PIL import Image

        Image.new("L", (5, 4), 255).save(out / name)
        (out / "m.yaml").write_text(
            f"image: {name}\nresolution: 1.0\norigin: [0, 0, 0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
        )
        scenario = map_scenario(out, "m.yaml")
        scenario = scenario.rename(out / "s.toml")
        text = scenario.read_text().replace("goal = [8, 6]", "goal = [4, 2]")
        scenario.write_text(text.replace("grid = 2.0", "grid = 1.0"))
    else:
        scenario = scenario_file(out, name=name)
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    proc = antpath(tmp_path, _SWEEP[0], str(scenario.relative_to(tmp_path)), *_SWEEP[1:])
    assert_clean(proc, 2, "--out", name, needle)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


@pytest.mark.parametrize("name", ["results.parquet", "summary.md", "summary.csv"])
def test_a_sweep_output_that_is_a_folder_is_refused_before_any_work(
    tmp_path: Path, name: str
) -> None:
    scenario_file(tmp_path)
    (tmp_path / "o" / name).mkdir(parents=True)
    proc = antpath(tmp_path, _SWEEP[0], "s.toml", *_SWEEP[1:])
    assert_clean(proc, 2, name, "folder")
    assert "task" not in proc.stdout  # refused before the scheduler started, nothing ran
    assert not (tmp_path / "o" / "results.journal.jsonl").exists()
