"""Every kind of bad input is rejected before any work with one clear message.

Each case names the key the message must contain; the CLI cases check the exit code (2), a
single line on stderr, no traceback and no output file.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from antpath.scenarios.cli.main import main
from antpath.scenarios.config.loader import load_scenario
from antpath.scenarios.errors import ScenarioError
from antpath.scenarios.loop.runner import build_scenario_graph

BASE = textwrap.dedent(
    """
    name = "t"
    seed = 3
    [map]
    bounds = [0, 0, 20, 20]
    grid = 2.0
    threats = [[9, 9], [15, 5]]
    threat_radius = 0.3
    safety_radius = 1.0
    start = [0, 0]
    goal = [20, 20]
    [cost]
    weight = 0.5
    [planner]
    ants = 4
    iterations = 5
    """
)

MAP_TEXT = "type octile\nheight 4\nwidth 5\nmap\n.....\n.@@..\n.....\n.....\n"


def _validate(path: Path, overrides: tuple[str, ...] = ()) -> None:
    scenario = load_scenario(path, overrides)
    build_scenario_graph(scenario)


# (case id, scenario text or None for BASE, overrides, key the message must name)
CASES: list[tuple[str, str | None, tuple[str, ...], str]] = [
    ("toml-syntax", BASE + "\n[planner\n", (), "invalid TOML"),
    ("unknown-top-key", BASE.replace('name = "t"', 'nmae = "t"'), (), "nmae"),
    ("unknown-table-key", None, ("planner.antz=3",), "planner.antz"),
    ("q-overflows", None, ("planner.q=1e40",), "planner.q"),  # printed numpy overflow warnings
    ("unknown-table", BASE + "\n[planer]\nants = 3\n", (), "planer"),
    ("missing-map", 'name = "t"\n', (), "map"),
    ("missing-grid", BASE.replace("grid = 2.0\n", ""), (), "map.grid"),
    ("missing-start", BASE.replace("start = [0, 0]\n", ""), (), "map.start"),
    ("ants-zero", None, ("planner.ants=0",), "planner.ants"),
    ("ants-float", None, ("planner.ants=1.5",), "planner.ants"),
    ("ants-string", None, ('planner.ants="12"',), "planner.ants"),
    ("iterations-zero", None, ("planner.iterations=0",), "planner.iterations"),
    ("rho-zero", None, ("planner.rho=0",), "planner.rho"),
    ("rho-one", None, ("planner.rho=1.0",), "planner.rho"),
    ("rho-nan", None, ("planner.rho=nan",), "planner.rho"),
    ("alpha-negative", None, ("planner.alpha=-1",), "planner.alpha"),
    ("alpha-bool", None, ("planner.alpha=true",), "planner.alpha"),
    ("q-zero", None, ("planner.q=0",), "planner.q"),
    ("q-inf", None, ("planner.q=inf",), "planner.q"),
    ("max-nodes-one", None, ("planner.max_nodes=1",), "planner.max_nodes"),
    ("stall-steps-negative", None, ("planner.gf_stall_steps=-1",), "planner.gf_stall_steps"),
    ("stall-steps-float", None, ("planner.gf_stall_steps=2.5",), "planner.gf_stall_steps"),
    ("r-critical-negative", None, ("planner.r_critical=-1",), "planner.r_critical"),
    ("algorithm-unknown", None, ("planner.algorithm=foo",), "planner.algorithm"),
    ("weight-above-one", None, ("cost.weight=1.5",), "cost.weight"),
    ("weight-negative", None, ("cost.weight=-0.1",), "cost.weight"),
    ("grid-zero", None, ("map.grid=0",), "map.grid"),
    ("grid-negative", None, ("map.grid=-2",), "map.grid"),
    ("grid-inf", None, ("map.grid=inf",), "map.grid"),
    ("bounds-inverted", None, ("map.bounds=[20, 0, 0, 20]",), "map.bounds"),
    ("bounds-short", None, ("map.bounds=[0, 0, 20]",), "map.bounds"),
    ("bounds-not-numbers", None, ('map.bounds=["a", 0, 20, 20]',), "map.bounds"),
    ("bounds-and-occupancy", None, ('map.occupancy="m.map"',), "map.bounds"),
    ("no-bounds-no-occupancy", BASE.replace("bounds = [0, 0, 20, 20]\n", ""), (), "map.bounds"),
    ("start-outside", None, ("map.start=[50, 0]",), "map.start"),
    ("goal-outside", None, ("map.goal=[-9, 3]",), "map.goal"),
    ("start-wrong-length", None, ("map.start=[1, 2, 3]",), "map.start"),
    ("start-in-threat-zone", None, ("map.start=[8, 8]",), "map.threats[0] at"),
    ("goal-too-close-for-R", None, ("map.goal=[16, 6]",), "map.threats[1] at"),
    ("start-equals-goal", None, ("map.goal=[0.4, 0.4]",), "map.goal"),
    ("grid-too-large", None, ("map.bounds=[0, 0, 100000, 100000]", "map.grid=1.0"), "GiB"),
    ("threat-three-values", None, ("map.threats=[[1, 2, 3]]",), "map.threats"),
    ("threat-nan", None, ("map.threats=[[nan, 2]]",), "map.threats"),
    ("threats-not-list", None, ("map.threats=5",), "map.threats"),
    ("safety-negative", None, ("map.safety_radius=-1",), "map.safety_radius"),
    ("threat-radius-above-safety", None, ("map.threat_radius=2.0",), "map.safety_radius"),
    ("seed-negative", None, ("seed=-1",), "seed"),
    ("seed-float", None, ("seed=1.5",), "seed"),
    ("name-with-slash", None, ('name="a/b"',), "name"),
    ("table-not-table", BASE.replace("[cost]\nweight = 0.5\n", "cost = 3\n"), (), "cost"),
    ("robot-mass-zero", None, ("robot.mass=0",), "robot.mass"),
    ("controller-speed-negative", None, ("controller.cruise_speed=-1",), "controller.cruise_speed"),
    ("fault-grip-negative", None, ("faults.grip_scale=-0.5",), "faults.grip_scale"),
    ("corners-unknown", None, ("controller.corners='round'",), "controller.corners"),
    ("sensing-profile-unknown", None, ("sensing.profile='perfect'",), "sensing.profile"),
    ("sensing-latency-negative", None, ("sensing.latency=-0.1",), "sensing.latency"),
    ("sensing-rate-too-low", None, ("sensing.rate=0.5",), "sensing.rate"),
    ("sensing-unknown-key", None, ("sensing.delay=0.1",), "sensing.delay"),
    ("override-without-equals", None, ("planner.ants",), "planner.ants"),
]


@pytest.mark.parametrize(
    ("text", "overrides", "key"), [c[1:] for c in CASES], ids=[c[0] for c in CASES]
)
def test_bad_scenario_names_key(tmp_path: Path, text: str | None, overrides, key: str) -> None:
    path = tmp_path / "s.toml"
    path.write_text(text if text is not None else BASE)
    with pytest.raises(ScenarioError) as info:
        _validate(path, overrides)
    message = str(info.value)
    assert key in message
    assert "\n" not in message


def test_at_least_thirty_kinds() -> None:
    assert len({c[0] for c in CASES}) >= 30


@pytest.mark.parametrize(
    ("rows", "what"),
    [
        (".....\n.@@..\n.....\n", "height"),  # one row short
        (".....\n.@@.\n.....\n.....\n", "expected 5 characters"),
    ],
)
def test_malformed_map_file(tmp_path: Path, rows: str, what: str) -> None:
    (tmp_path / "m.map").write_text("type octile\nheight 4\nwidth 5\nmap\n" + rows)
    text = BASE.replace("bounds = [0, 0, 20, 20]\n", 'occupancy = "m.map"\n').replace(
        "goal = [20, 20]", "goal = [8, 6]"
    )
    (tmp_path / "s.toml").write_text(text.replace("threats = [[9, 9], [15, 5]]", "threats = []"))
    with pytest.raises(ScenarioError) as info:
        _validate(tmp_path / "s.toml")
    assert "map.occupancy" in str(info.value) and what in str(info.value)


def test_a_map_header_without_its_type_line_is_one_line_exit_2(tmp_path: Path, capsys) -> None:
    (tmp_path / "m.map").write_text(MAP_TEXT.removeprefix("type octile\n"))
    text = BASE.replace("bounds = [0, 0, 20, 20]\n", 'occupancy = "m.map"\n')
    text = text.replace("threats = [[9, 9], [15, 5]]", "threats = []")
    (tmp_path / "s.toml").write_text(text.replace("goal = [20, 20]", "goal = [8, 6]"))
    assert main(["plan", str(tmp_path / "s.toml")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(
        f"antpath: error: {tmp_path / 's.toml'}: map.occupancy: {tmp_path / 'm.map'}: line 1: "
        "expected 'type octile', found 'height 4'"
    ), err
    assert len(err.splitlines()) == 1


def _map_scenario(tmp_path: Path, goal: str, map_name: str = "m.map") -> Path:
    text = BASE.replace("bounds = [0, 0, 20, 20]\n", f'occupancy = "{map_name}"\n')
    text = text.replace("threats = [[9, 9], [15, 5]]", "threats = []").replace(
        "goal = [20, 20]", f"goal = {goal}"
    )
    (tmp_path / "m.map").write_text(MAP_TEXT)
    (tmp_path / "s.toml").write_text(text)
    return tmp_path / "s.toml"


def test_goal_on_blocked_cell(tmp_path: Path) -> None:
    # map line 2 (".@@..") is row 2 from the bottom: cell (col 1, row 2) -> (2 m, 4 m) at G = 2
    with pytest.raises(ScenarioError, match=r"map\.goal.*blocked"):
        _validate(_map_scenario(tmp_path, "[2, 4]"))


def test_missing_map_file(tmp_path: Path) -> None:
    path = _map_scenario(tmp_path, "[8, 6]", map_name="nowhere.map")
    with pytest.raises(ScenarioError, match=r"map\.occupancy.*not found"):
        _validate(path)


def test_near_miss_is_suggested(tmp_path: Path) -> None:
    path = tmp_path / "s.toml"
    path.write_text(BASE)
    with pytest.raises(ScenarioError, match="did you mean 'iterations'"):
        load_scenario(path, ["planner.iteratons=3"])


def test_toml_error_names_line(tmp_path: Path) -> None:
    path = tmp_path / "s.toml"
    path.write_text(BASE + "\nants = = 3\n")
    with pytest.raises(ScenarioError, match="line"):
        load_scenario(path)


@pytest.mark.parametrize("command", ["plan", "run"])
def test_cli_bad_input_exit_code_and_no_output(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], command: str
) -> None:
    path = tmp_path / "s.toml"
    path.write_text(BASE)
    out = tmp_path / "out"
    argv = [command, str(path), "--set", "planner.rho=2"]
    argv += ["--out", str(out)] if command == "run" else ["--json", str(out / "p.json")]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert err[0].startswith("antpath: error: --set: planner.rho: must be in (0, 1)")
    assert "Traceback" not in err[0]
    assert not out.exists() or not any(out.iterdir())


def test_cli_unknown_scenario(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["plan", "paper_tabel1"]) == 2
    assert "did you mean 'paper_table1'" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("argv", "what"),
    [
        (["run", "paper_table1", "--out", "{file}"], "--out: "),
        (["plan", "paper_table1", "--json", "{dir}"], "--json: "),
        (["figures", "--out", "{file}"], "--out: "),
    ],
    ids=["out-is-a-file", "json-is-a-folder", "figures-out-is-a-file"],
)
def test_unusable_output_paths_are_refused_before_work(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str], what: str
) -> None:
    a_file = tmp_path / "a_file"
    a_file.write_text("keep me")
    argv = [a.format(file=a_file, dir=tmp_path) for a in argv]
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == ""  # refused before planning: no table printed
    err = captured.err.strip().splitlines()
    assert len(err) == 1 and what in err[0]
    assert a_file.read_text() == "keep me"


@pytest.mark.parametrize(("row", "column"), [(".Z...", 2), (".. ..", 3)])
def test_a_map_row_with_a_character_outside_the_terrain_set_is_refused(
    tmp_path: Path, capsys, row: str, column: int
) -> None:
    path = _map_scenario(tmp_path, "[8, 6]")
    (tmp_path / "m.map").write_text(MAP_TEXT.replace(".@@..\n", row + "\n"))
    assert main(["plan", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"antpath: error: {path}: map.occupancy: {tmp_path / 'm.map'}: line 6")
    assert f"column {column}:" in err and "allowed: . G S @ O T W" in err
    assert len(err.splitlines()) == 1
