"""A bad ``--set key=value`` is reported against ``--set``, not against the scenario file.

The scenario's values are checked after the overrides are applied; the message must say the
value came from the command line (option and key, what is allowed), exit 2, no traceback.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from hostile import assert_clean, scenario_file
from test_bad_input import BASE

from antpath import load_scenario as api_load
from antpath.scenarios.cli.main import main
from antpath.scenarios.config.loader import load_scenario
from antpath.scenarios.errors import ScenarioError


@pytest.mark.parametrize(
    ("item", "line"),
    [
        ("planner.ants=abc", "--set: planner.ants: must be an integer, got 'abc'"),
        ("cost.weight=2", "--set: cost.weight: must be in [0, 1], got 2.0"),
        ("planner.ants=0", "--set: planner.ants: must be an integer >= 1, got 0"),
        ("planner.nope=1", "--set: planner.nope: unknown key; allowed keys: algorithm, ants"),
        ("foo.bar=1", "--set: foo: unknown key"),
        ("events=3", "--set: events: must be an array of tables"),
        ("map.grid=0.7", "--set: map.grid: G = 0.7 m does not divide map.bounds"),
        # a boolean is no coordinate; the element at fault is named with its index
        ("map.start=[true, 0]", "--set: map.start[0]: must be a number, got true"),
        ("map.bounds=[0, 0, 20, false]", "--set: map.bounds[3]: must be a number, got false"),
        ("map.threats=[[9, 9], [true, 5]]", "--set: map.threats[1][0]: must be a number, got true"),
        (
            "events=[{time = 1, add_threat = [4, true]}]",
            "--set: events[0].add_threat[1]: must be a number, got true",
        ),
        ("planner.ants=true", "--set: planner.ants: must be an integer, got true"),
        # checked after loading: the budget, before any work
        ("planner.iterations=2000000000", "--set: planner.iterations: would need about"),
        ("planner.ants=1000000000", "--set: planner.ants: 1,000,000,000 ants x 5 iterations"),
    ],
)
def test_a_bad_set_value_names_the_option_and_key(tmp_path: Path, capsys, item, line) -> None:
    path = scenario_file(tmp_path)
    code = main(["plan", str(path), "--set", item])
    err = capsys.readouterr().err.strip()
    assert code == 2 and "Traceback" not in err
    assert len(err.splitlines()) == 1 and err.startswith(f"antpath: error: {line}"), err
    assert str(path) not in err


def test_a_bad_value_in_the_file_still_names_the_file(tmp_path: Path, capsys) -> None:
    path = scenario_file(tmp_path, BASE.replace("weight = 0.5", "weight = 3"))
    assert main(["plan", str(path), "--set", "planner.ants=8"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"antpath: error: {path}: cost.weight: must be in [0, 1], got 3.0"


@pytest.mark.parametrize(
    ("old", "new", "line"),
    [
        ("start = [0, 0]", "start = [0, true]", "map.start[1]: must be a number, got true"),
        ("goal = [20, 20]", "goal = [false, 20]", "map.goal[0]: must be a number, got false"),
    ],
)
def test_a_boolean_coordinate_in_the_file_names_its_index(
    tmp_path: Path, capsys, old: str, new: str, line: str
) -> None:
    path = scenario_file(tmp_path, BASE.replace(old, new))
    assert main(["plan", str(path)]) == 2
    assert capsys.readouterr().err.strip() == f"antpath: error: {path}: {line}"


def test_the_api_and_the_loader_name_their_arguments_not_the_options() -> None:
    with pytest.raises(ScenarioError, match=r"^overrides: cost\.weight: must be in \[0, 1\]") as e:
        api_load("paper_table1", overrides=["cost.weight=2"])
    assert (e.value.source, e.value.key) == ("overrides", "cost.weight")
    with pytest.raises(ScenarioError, match=r"^overrides: events\[0\]\.time: must be >= 0 s"):
        load_scenario("paper_table1_new_threat", ["events=[{time = -1, remove_threat = 0}]"])
    with pytest.raises(ScenarioError, match=r"^overrides: planner\.ants: expected key=value"):
        api_load("paper_table1", overrides=["planner.ants"])
    with pytest.raises(
        ScenarioError, match=r"^load_scenario: seed: must be an integer in \[0, 2\*\*63\)"
    ):
        api_load("paper_table1", seed=-1)
    with pytest.raises(ScenarioError, match=r"^--set: events\[0\]\.time: must be >= 0 s"):
        load_scenario("paper_table1_new_threat", ["events=[{time = -1}]"], cli=True)


def test_run_names_set_in_a_child_process(tmp_path: Path) -> None:
    from hostile import antpath

    path = scenario_file(tmp_path)
    proc = antpath(tmp_path, "run", path.name, "--out", "out", "--set", "planner.ants=abc")
    assert_clean(proc, 2, "antpath: error: --set: planner.ants: must be an integer, got 'abc'")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    ("item", "line"),
    [
        (
            "map.threat_radius=5",
            "--set: map.threat_radius: conflicts with {path}: map.safety_radius = 1.0: "
            "must be >= map.threat_radius = 5 m",
        ),
        (
            "map.bounds=[0, 0, 21, 20]",
            "--set: map.bounds: conflicts with {path}: map.grid = 2.0: G = 2 m does not divide "
            "map.bounds",
        ),
        (  # checked when the graph is built, after loading: the file's start quoted
            "map.safety_radius=13",
            "--set: map.safety_radius: conflicts with {path}: map.start = [0, 0]: the start node "
            "(0, 0) is 12.7 m from map.threats[0] at (9, 9), inside map.safety_radius = 13 m",
        ),
        (  # the start from --set, within R of the file's threat (eta = 1 / eps < R)
            "map.start=[10, 10]",
            "--set: map.start: conflicts with {path}: map.threats[0] = [9, 9], "
            "planner.r_critical = 4.0 (the default): the start node (10, 10) has heuristic eta "
            "= 3.99 < planner.r_critical = 4 (nearest is map.threats[0] at (9, 9), 1.41 m away)",
        ),
        (  # the file's start, on a threat from --set
            "map.threats=[[0, 0]]",
            "--set: map.threats[0]: conflicts with {path}: map.start = [0, 0]: "
            "map.threats[0] at (0, 0) "
            "lies on the start node (0, 0)",
        ),
        (  # the file's start, within the R given by --set
            "planner.r_critical=1e9",
            "--set: planner.r_critical: conflicts with {path}: map.start = [0, 0]: the start node "
            "(0, 0) has heuristic eta",
        ),
        (  # the start from --set on the file's goal node
            "map.start=[20, 20]",
            "--set: map.start: conflicts with {path}: map.goal = [20, 20]: start and goal snap",
        ),
    ],
    ids=[
        "threat-radius",
        "bounds",
        "safety-radius",
        "start-in-R",
        "threat-on-start",
        "R-at-start",
        "start-on-goal",
    ],
)
def test_a_set_value_that_conflicts_with_the_file_names_both(
    tmp_path: Path, capsys, item: str, line: str
) -> None:
    path = scenario_file(tmp_path)
    assert main(["plan", str(path), "--set", item]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert err.startswith("antpath: error: " + line.format(path=path)), err


def test_an_unusable_start_names_its_source(tmp_path: Path, capsys) -> None:
    # the start in the file: the file is named, whatever else --set changes
    path = scenario_file(tmp_path, BASE.replace("start = [0, 0]", "start = [10, 10]"))
    for extra in ([], ["--set", "map.goal=[18, 18]"]):
        assert main(["plan", str(path), *extra]) == 2
        err = capsys.readouterr().err.strip()
        assert err == (
            f"antpath: error: {path}: map.start: the start node (10, 10) has heuristic eta = "
            "3.99 < planner.r_critical = 4 (nearest is map.threats[0] at (9, 9), 1.41 m away)"
        )
    # both inputs from --set: --set alone is named
    path = scenario_file(tmp_path)
    items = ["--set", "map.start=[10, 10]", "--set", "map.threats=[[9.2, 9.2]]",
             "--set", "planner.r_critical=4"]  # fmt: skip
    assert main(["plan", str(path), *items]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("antpath: error: --set: map.start: the start node (10, 10)"), err
    assert str(path) not in err


def test_a_conflict_with_a_default_says_it_is_the_default(tmp_path: Path) -> None:
    path = scenario_file(tmp_path, BASE.replace("safety_radius = 1.0\n", ""))
    with pytest.raises(ScenarioError) as e:
        load_scenario(path, ["map.threat_radius=1.5"])
    assert str(e.value).startswith(
        f"overrides: map.threat_radius: conflicts with {path}: map.safety_radius = 1.0 (the "
        "default): must be >= map.threat_radius = 1.5 m"
    ), e.value


def test_a_bad_algorithms_value_names_the_option(tmp_path: Path, capsys) -> None:
    path = scenario_file(tmp_path)
    args = ["sweep", str(path), "--algorithms", "aco-gf,foo", "--seeds", "1"]
    assert main([*args, "--scheduler", "in-process", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("antpath: error: --algorithms: planner.algorithm: must be one of aco")
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("command", ["plan", "sweep"])
def test_two_values_after_one_set_say_to_repeat_set(tmp_path: Path, capsys, command: str) -> None:
    path = scenario_file(tmp_path)
    with pytest.raises(SystemExit) as e:
        main([command, str(path), "--set", "planner.ants=4", "planner.iterations=2"])
    err = capsys.readouterr().err.strip().splitlines()
    assert e.value.code == 2 and err[-1] == (
        "antpath: error: unrecognized arguments: planner.iterations=2 "
        "(one KEY=VALUE per --set: --set planner.iterations=2)"
    )


def test_the_readme_and_the_help_say_set_is_repeated(capsys) -> None:
    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    assert "[--set key=value ...]" not in readme and "[--set ...]" not in readme
    assert readme.count("[--set KEY=VALUE]...") >= 6
    with pytest.raises(SystemExit):
        main(["plan", "--help"])
    assert "repeat --set for each key" in " ".join(capsys.readouterr().out.split())
