"""Edge cases of inputs and standard streams: names, map YAML, headers, journals, run JSON
for ``plot --run``, output sets, overrides, far threats, closed stdout and stderr.

Each case failed on the code before its fix: a traceback, a message that contradicts itself
or a valid input refused.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from hostile import map_scenario, scenario_file
from test_bad_input import BASE

import antpath
from antpath.scenarios.cli.main import main
from antpath.scenarios.errors import ScenarioError


def _one_line(capsys) -> str:
    err = capsys.readouterr().err.strip()
    # a cold kernel cache announces the compile on its own lines (once per process)
    notice = ("antpath: compiling kernels", "antpath: kernels compiled")
    err = "\n".join(ln for ln in err.splitlines() if not ln.startswith(notice))
    assert "Traceback" not in err and len(err.splitlines()) == 1, err[:2000]
    assert len(err) < 400, err[:400]
    return err


def test_a_name_of_100_wide_characters_says_it_is_too_many_bytes(tmp_path: Path, capsys) -> None:
    # 100 characters are allowed, 300 bytes are not: the message said "1 to 100 ..., got 100"
    path = scenario_file(tmp_path, BASE.replace('name = "t"', 'name = "' + "\u8def" * 100 + '"'))
    assert main(["plan", str(path)]) == 2
    err = _one_line(capsys)
    assert "name" in err and "200 bytes" in err and "100 characters (300 bytes)" in err


LAUGHS = "".join(
    f"{k}: &{k} [{', '.join([f'*{p}' if p else '1'] * 9)}]\n"
    for p, k in zip(["", *"abcdefgh"], "abcdefghi", strict=True)
)  # i is a list of 9**9 ones, by reference: a few hundred bytes of YAML
YAML = "image: m.pgm\nresolution: 1.0\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
YAML += "occupied_thresh: 0.65\nfree_thresh: 0.196\n"


@pytest.mark.parametrize(
    ("old", "new", "key"),
    [
        ("origin: [0.0, 0.0, 0.0]", "origin: *i", "origin"),
        ("origin: [0.0, 0.0, 0.0]", "origin: [*i, 0.0, 0.0]", "origin[0]"),
        ("image: m.pgm", "image: *i", "image"),
        ("negate: 0", "negate: *i", "negate"),
    ],
)
def test_a_map_yaml_with_nested_aliases_is_refused_in_one_short_line(
    tmp_path: Path, capsys, old: str, new: str, key: str
) -> None:
    # the message printed the whole expanded value: 1.2 GB on one line, 5 GB of memory
    (tmp_path / "m.yaml").write_text(LAUGHS + YAML.replace(old, new))
    path = map_scenario(tmp_path, "m.yaml")
    assert main(["plan", str(path)]) == 2
    err = _one_line(capsys)
    assert f"m.yaml: {key}: must be" in err and "..." in err


def test_a_map_yaml_with_yaml_1_2_exponents_is_read_as_map_server_reads_it(tmp_path: Path) -> None:
    # PyYAML (YAML 1.1) reads 5e-2 and 1.0e1 as strings; they were refused as "not a number"
    from antpath.planner.maps.rosmap import load_ros_map

    (tmp_path / "m.pgm").write_bytes(b"P5\n4 2\n255\n" + bytes([254] * 8))
    text = YAML.replace("resolution: 1.0", "resolution: 5e-2")
    text = text.replace("origin: [0.0, 0.0, 0.0]", "origin: [-1.0e1, 2E+0, 0]")
    (tmp_path / "m.yaml").write_text(text)
    grid = load_ros_map(tmp_path / "m.yaml")
    assert grid.resolution == 0.05
    assert grid.origin == pytest.approx((-10.0 + 0.025, 2.0 + 0.025))


@pytest.mark.parametrize("arg", [123, None, b"paper_table1"])
def test_load_scenario_of_a_non_path_names_the_argument(arg) -> None:
    # was a bare TypeError from pathlib ("expected str, bytes or os.PathLike object, not int")
    with pytest.raises(ScenarioError, match="load_scenario: name_or_path: must be a scenario"):
        antpath.load_scenario(arg)


def test_load_scenario_takes_a_numpy_integer_seed() -> None:
    # the call check let np.int64 through, then the file check refused it, naming the file
    scenario = antpath.load_scenario("paper_table1", seed=np.int64(7))
    assert scenario.seed == 7 and type(scenario.seed) is int


def test_a_journal_line_that_is_not_utf8_is_ignored(tmp_path: Path) -> None:
    # the journal was read as text: a damaged line that is not UTF-8 (the journal itself
    # is ASCII) raised UnicodeDecodeError with a traceback instead of being skipped
    from antpath.scenarios.sweep.study import JOURNAL, plan_sweep, run_sweep

    sweep = plan_sweep(
        ["paper_table1"], ["cost.weight=0.5"], 1, fixed=("planner.iterations=6", "planner.ants=4")
    )
    out = tmp_path / "out"
    out.mkdir()
    (out / JOURNAL).write_bytes(b"\xff\xfe damaged\n")
    res = run_sweep(sweep, out, figures=False)
    assert (res.reused, res.ran, res.failed) == (0, 1, 0)


def test_plot_run_of_a_deeply_nested_json_is_one_line(tmp_path: Path, capsys) -> None:
    # json.loads raised RecursionError: a 30-line traceback, exit 1
    (tmp_path / "r.json").write_text("[" * 100_000 + "]" * 100_000)
    assert main(["plot", "paper_table1", "--run", str(tmp_path / "r.json")]) == 2
    assert "r.json: not a JSON file" in _one_line(capsys)
    assert list(tmp_path.iterdir()) == [tmp_path / "r.json"]


@pytest.fixture(scope="module")
def run_json(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("run")
    assert main(["run", "paper_table1", "--no-record", "--out", str(out)]) == 0
    return out / "paper_table1.json"


@pytest.mark.parametrize(
    ("block", "value", "needle"),
    [
        ("files", [1], "names no trajectory_csv"),
        ("plan", [1], "its plan differs"),
        ("plan.waypoints", [[0, 0], [1]], "its plan differs"),
        ("plan.waypoints", "abc", "its plan differs"),
        ("tracking", [1], "tracking: rms_m, final_error_m"),
        ("tracking.rms_m", "x", "tracking: rms_m, final_error_m"),
    ],
)
def test_plot_run_of_a_json_with_blocks_of_the_wrong_type_is_one_line(
    tmp_path: Path, capsys, run_json: Path, block: str, value, needle: str
) -> None:
    # AttributeError / ValueError tracebacks ('list' object has no attribute 'get', ...)
    data = json.loads(run_json.read_text())
    *parents, key = block.split(".")
    node = data
    for p in parents:
        node = node[p]
    node[key] = value
    path = run_json.parent / f"bad_{abs(hash(block + repr(value)))}.json"
    path.write_text(json.dumps(data))
    out = tmp_path / "p.png"
    assert main(["plot", "paper_table1", "--run", str(path), "--out", str(out)]) == 2
    assert needle in _one_line(capsys)
    assert not out.exists()


@pytest.mark.parametrize(
    ("key", "value", "needle"),
    [("seed", "1", "seed '1', not of 'paper_table1' seed 1"), ("name", "x" * 5000, "(5,002 ch")],
)
def test_plot_run_of_another_scenario_shows_the_run_s_values_as_they_are(
    tmp_path: Path, capsys, run_json: Path, key: str, value: str, needle: str
) -> None:
    # seed "1" was printed as 'is a run of 'paper_table1' seed 1, not of 'paper_table1' seed 1'
    # and a long name in full
    data = json.loads(run_json.read_text())
    data["scenario"][key] = value
    path = run_json.parent / f"other_{key}.json"
    path.write_text(json.dumps(data))
    assert main(["plot", "paper_table1", "--run", str(path), "--out", str(tmp_path / "p.png")]) == 2
    assert needle in _one_line(capsys)


def test_an_output_set_with_a_folder_as_one_target_writes_none_of_them(tmp_path: Path) -> None:
    # os.replace onto the folder failed after the files before it had been renamed
    from antpath.scenarios.outputs.files import output_set

    (tmp_path / "b.txt").mkdir()
    with pytest.raises(IsADirectoryError, match=r"b\.txt"), output_set() as outputs:
        outputs.text(tmp_path / "a.txt", "a")
        outputs.text(tmp_path / "b.txt", "b")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["b.txt"]


def test_a_sweep_whose_figure_is_a_folder_leaves_no_table(tmp_path: Path, capsys) -> None:
    # results.parquet, summary.md and summary.csv appeared, then the figure's rename failed;
    # since the outputs are checked before any task: exit 2 and no task run
    path = scenario_file(tmp_path)
    (tmp_path / "o" / "sweep_cost.weight.png").mkdir(parents=True)
    args = ["sweep", str(path), "--grid", "cost.weight=0.5,0.6", "--scheduler", "in-process"]
    assert main([*args, "--out", str(tmp_path / "o")]) == 2
    assert "sweep_cost.weight.png" in capsys.readouterr().err
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == ["sweep_cost.weight.png"]


@pytest.mark.parametrize("kind", ["fifo", "folder"])
def test_a_journal_that_is_not_a_file_is_refused_before_any_task(
    tmp_path: Path, capsys, kind: str
) -> None:
    # a FIFO failed after the tasks with 'cannot write output: File or stream is not
    # seekable.' (no file named), a folder with 'Is a directory', both exit 1
    import os

    path = scenario_file(tmp_path)
    journal = tmp_path / "o" / "results.journal.jsonl"
    journal.parent.mkdir()
    os.mkfifo(journal) if kind == "fifo" else journal.mkdir()
    args = ["sweep", str(path), "--grid", "cost.weight=0.5", "--scheduler", "in-process"]
    assert main([*args, "--out", str(tmp_path / "o")]) == 2
    err = _one_line(capsys)
    assert "results.journal.jsonl: the sweep journal is not a regular file" in err
    assert [p.name for p in journal.parent.iterdir()] == [journal.name]


@pytest.mark.parametrize(
    "item", ["planner.ants=4\nplanner.iterations=3", "cost.weight=0.2\n[planner]\nants=3"]
)
def test_an_override_with_a_second_key_after_a_newline_is_refused(item: str) -> None:
    # the value was read as a TOML document and everything after the first key dropped
    with pytest.raises(ScenarioError, match="expected one value, got more after it"):
        antpath.load_scenario("paper_table1", overrides=[item])


def test_an_empty_scenario_or_map_path_is_called_empty(tmp_path: Path, capsys) -> None:
    # both were '.: the ... file is a folder; give a regular file'
    assert main(["plan", ""]) == 2
    assert "'': empty; give a scenario file" in _one_line(capsys)
    assert main(["plan", str(map_scenario(tmp_path, ""))]) == 2
    assert "map.occupancy: must name a map file, got an empty string" in _one_line(capsys)


def test_a_map_header_with_a_5000_digit_height_names_the_file_and_line(
    tmp_path: Path, capsys
) -> None:
    # int() refused it: 'map.occupancy: Exceeds the limit (4300 digits) for integer string
    # conversion ...; use sys.set_int_max_str_digits()', no file, no line
    (tmp_path / "m.map").write_text(f"type octile\nheight {'9' * 5000}\nwidth 5\nmap\n.....\n")
    assert main(["plan", str(map_scenario(tmp_path, "m.map"))]) == 2
    err = _one_line(capsys)
    assert "m.map: line 2: height 99999999999999999999... (5,000 digits)" in err
    assert "set_int_max_str_digits" not in err


@pytest.mark.parametrize(
    ("old", "new"),
    [
        ("negate: 0", "negate: " + "9" * 5000),
        ("resolution: 1.0", "resolution: 2001-13-45"),
        ("resolution: 1.0", "resolution: !!int 'x'"),
        ("resolution: 1.0", "resolution: !!timestamp 'x'"),
        ("origin: [0.0, 0.0, 0.0]", "origin: " + "[" * 5000 + "]" * 5000),
    ],
    ids=["5000-digits", "bad-date", "bad-int-tag", "bad-timestamp-tag", "deep"],
)
def test_a_map_yaml_pyyaml_cannot_construct_is_one_line_naming_it(
    tmp_path: Path, capsys, old: str, new: str
) -> None:
    # ValueError / AttributeError / RecursionError from PyYAML: tracebacks, or a line
    # without the file ('map.occupancy: month must be in 1..12')
    (tmp_path / "m.yaml").write_text(YAML.replace(old, new))
    assert main(["plan", str(map_scenario(tmp_path, "m.yaml"))]) == 2
    assert "m.yaml: invalid YAML" in _one_line(capsys)


def test_many_far_threats_are_warned_of_in_a_few_lines(tmp_path: Path) -> None:
    # 20,000 threats far outside the map printed 20,000 warning lines
    from antpath.scenarios.config.lattice import grid_report
    from antpath.scenarios.config.loader import load_scenario

    far = ", ".join(f"[{-100 - i}, -100]" for i in range(500))
    path = scenario_file(tmp_path, BASE.replace("[[9, 9], [15, 5]]", f"[[9, 9], {far}]"))
    lines = grid_report(load_scenario(path)).warnings()
    assert len(lines) == 4 and lines[0].startswith("map.threats[1] (-100, -100) lies")
    assert lines[3].startswith(
        "and 497 more threats as far out (map.threats[4] to map.threats[500]"
    )


def test_an_excluded_start_shows_eta_below_r_critical(tmp_path: Path, capsys) -> None:
    # eta = 3.99... was shown as 'eta = 4 < planner.r_critical = 4'
    path = scenario_file(tmp_path)
    assert main(["plan", str(path), "--set", "map.start=[8, 8]"]) == 2
    err = _one_line(capsys)
    assert "eta = 3.99" in err and "< planner.r_critical = 4 " in err


@pytest.mark.parametrize(
    "args", [["plan", "paper_table1"], ["plan", "paper_table1", "--json", "-"]]
)
def test_a_closed_standard_output_is_one_line_exit_1(tmp_path: Path, args: list[str]) -> None:
    # `antpath plan X >&-`: sys.stdout is None; the report's flush (or the JSON's write) was
    # an AttributeError traceback after the work
    import os
    import subprocess
    import sys

    proc = subprocess.run(
        [sys.executable, "-m", "antpath", *args],
        cwd=tmp_path,
        stderr=subprocess.PIPE,
        text=True,
        timeout=120,
        preexec_fn=lambda: os.close(1),
        env={**os.environ, "ANTPATH_QUIET_COMPILE": "1"},
        check=False,
    )
    assert proc.returncode == 1 and "Traceback" not in proc.stderr, proc.stderr[-2000:]
    assert proc.stderr.strip() == "antpath: error: cannot write standard output: it is closed"
    assert list(tmp_path.iterdir()) == []


def _closed_stderr(tmp_path: Path, args: list[str]):
    import os
    import subprocess
    import sys

    return subprocess.run(
        [sys.executable, "-m", "antpath", *args],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        text=True,
        timeout=120,
        preexec_fn=lambda: os.close(2),  # `2>&-`: not /dev/null, no descriptor 2 at all
        env={**os.environ, "ANTPATH_QUIET_COMPILE": "1"},
        check=False,
    )


@pytest.mark.parametrize("json_to", [None, "-", "out/r.json"])
def test_bad_input_with_a_closed_standard_error_exits_2_writing_nothing(
    tmp_path: Path, json_to: str | None
) -> None:
    # `antpath plan bad 2>&-`: sys.stderr is None; the error line went to standard output
    # (print(file=None)) and the exit was 1 (an AttributeError at the closing flush)
    path = scenario_file(tmp_path, BASE.replace("grid = 2.0\n", ""))
    args = ["plan", str(path)] + ([] if json_to is None else ["--json", json_to])
    proc = _closed_stderr(tmp_path, args)
    assert proc.returncode == 2, proc.stdout[-2000:]
    assert proc.stdout == ""
    assert list(tmp_path.iterdir()) == [path]


def test_a_plan_with_a_closed_standard_error_writes_its_json_and_exits_0(tmp_path: Path) -> None:
    # the same closed stderr on a good plan: the progress bar's isatty() on None was exit 1
    # and no JSON; the kernel notices went to standard output
    proc = _closed_stderr(tmp_path, ["plan", "paper_table1", "--json", "r.json"])
    assert proc.returncode == 0, proc.stdout[-2000:]
    assert proc.stdout.startswith("scenario paper_table1"), proc.stdout[:200]
    assert json.loads((tmp_path / "r.json").read_text())["scenario"]["name"] == "paper_table1"


@pytest.mark.parametrize(
    ("old", "new", "want"),
    [
        ("negate: 0", "negate: 0\nnegate: 1", "m.yaml: 'negate' is given twice (line 5)"),
        ("resolution: 1.0", "resolution: 1:30", "m.yaml: resolution: must be"),
        ("resolution: 1.0", "resolution: 1:30.5", "m.yaml: resolution: must be"),
    ],
    ids=["duplicate-key", "base-60-int", "base-60-float"],
)
def test_a_map_yaml_duplicate_key_or_base_60_number_is_refused_as_map_server_would(
    tmp_path: Path, capsys, old: str, new: str, want: str
) -> None:
    # PyYAML (YAML 1.1) kept the last of two keys silently and read 1:30 as 90; map_server's
    # yaml-cpp refuses both
    (tmp_path / "m.yaml").write_text(YAML.replace(old, new))
    assert main(["plan", str(map_scenario(tmp_path, "m.yaml"))]) == 2
    assert want in _one_line(capsys)
