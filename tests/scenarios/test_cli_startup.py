"""The command line's light start and its help: --version, exit codes, help on every option,
heavy libraries imported only by the commands that use them, kernels loaded before timing."""

from __future__ import annotations

import argparse
import importlib.metadata
import json
import os
import subprocess
import sys

import pytest

import antpath
from antpath.scenarios.cli import main as cli
from antpath.scenarios.errors import EXIT_BAD_INPUT, EXIT_NO_PATH, EXIT_REGRESSION
from antpath.scenarios.loop import runner

HEAVY = ("numba", "pymunk", "control", "scipy", "matplotlib", "rerun", "pandas", "pyarrow")


def _modules_after(code: str) -> dict[str, bool]:
    """Run ``code`` in a fresh interpreter; which heavy libraries (and numpy) it imported."""
    probe = f"{code}\nimport sys, json\nprint(json.dumps(sorted(sys.modules)))"
    out = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True
    ).stdout
    loaded = {m.split(".")[0] for m in json.loads(out.strip().splitlines()[-1])}
    return {lib: lib in loaded for lib in (*HEAVY, "numpy")}


def test_packages_and_cli_import_nothing_heavy() -> None:
    code = (
        "import antpath, antpath.planner, antpath.sim, antpath.controller, antpath.scenarios\n"
        "import antpath.scenarios.cli.main, antpath.errors"
    )
    assert not any(_modules_after(code).values())


def test_help_and_list_import_nothing_heavy() -> None:
    code = (
        "import contextlib, io\nfrom antpath.scenarios.cli.main import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    assert main(['list']) == 0\n"
        "    try:\n        main(['--help'])\n    except SystemExit:\n        pass"
    )
    assert not any(_modules_after(code).values())


def test_loading_a_scenario_needs_numpy_only() -> None:
    loaded = _modules_after("import antpath\nantpath.load_scenario('paper_table1')")
    assert loaded.pop("numpy") and not any(loaded.values())


def test_planning_loads_no_scipy_simulator_controller_design_plotting_or_rerun() -> None:
    # numba's own scipy imports (version check, BLAS probe) are deferred by antpath._numba
    loaded = _modules_after("import antpath\nantpath.plan('paper_table1')")
    assert loaded.pop("numba") and loaded.pop("numpy")
    assert not any(loaded.values()), loaded


# the console script's process: its last exit hook prints what it imported and how many
# overloads of the snapshot kernel it loaded (the command ends with os._exit after running
# the exit hooks, see antpath._startup.exit_now)
_COMMAND = """
import atexit, json, sys
def report():
    ck = sys.modules.get("antpath.planner.colony.kernel")
    snapshot = len(ck.true_pheromone.overloads) if ck is not None else None
    print(json.dumps({"modules": sorted(sys.modules), "snapshot_kernel": snapshot}))
atexit.register(report)
sys.argv = ["antpath", "plan", "paper_table1"]
from antpath._entry import main
sys.exit(main())
"""


def test_the_plan_command_imports_no_heavy_library_and_runs_the_exit_hooks() -> None:
    out = subprocess.run(
        [sys.executable, "-c", _COMMAND], capture_output=True, text=True, check=True
    ).stdout
    assert "aco-gf     solved" in out  # the plan table came first, complete
    got = json.loads(out.strip().splitlines()[-1])
    loaded = {m.split(".")[0] for m in got["modules"]}
    assert {"numba", "numpy"} <= loaded
    assert not loaded & {"scipy", "pymunk", "control", "matplotlib", "rerun", "pandas", "pyarrow"}
    # numba's optional PyYAML and cffi imports are left out in the command's process, and a
    # plan keeping no snapshots loads no snapshot kernel
    assert not loaded & {"yaml", "cffi", "pycparser"}
    assert got["snapshot_kernel"] == 0


@pytest.mark.parametrize("unbuffered", [False, True])
def test_plan_into_a_closed_pipe_exits_141_without_a_traceback(unbuffered: bool) -> None:
    # block-buffered, the table reaches the pipe only at the final flush (after main returns)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"}
    if unbuffered:
        env["PYTHONUNBUFFERED"] = "1"
    proc = subprocess.Popen(
        [sys.executable, "-m", "antpath", "plan", "paper_table1"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=env,
    )
    proc.stdout.close()  # the reader leaves before the table is written (cf. `| head -0`)
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=300) == 141
    assert "Traceback" not in err and "Exception ignored" not in err


def test_the_hygiene_probe_can_fail() -> None:
    assert _modules_after("import pymunk")["pymunk"]


def test_version(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        cli.main(["--version"])
    assert exc.value.code == 0
    out = capsys.readouterr().out.strip()
    assert out == f"antpath {antpath.__version__}"
    assert antpath.__version__ == importlib.metadata.version("antpath")


def test_help_lists_the_exit_codes(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        cli.main(["--help"])
    out = capsys.readouterr().out
    assert "exit codes:" in out
    for code, words in (
        (0, "success"),
        (1, "could not be written"),
        (EXIT_BAD_INPUT, "bad input"),
        (EXIT_NO_PATH, "no path"),
        (EXIT_REGRESSION, "regression"),
        (130, "interrupted"),
        (143, "SIGTERM"),
        (129, "SIGHUP"),
        (141, "standard output"),
    ):
        assert any(line.split()[:1] == [str(code)] and words in line for line in out.splitlines())
    assert (EXIT_BAD_INPUT, EXIT_NO_PATH, EXIT_REGRESSION) == (2, 3, 4)  # the documented codes


def _subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    (action,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return dict(action.choices)


def test_every_option_of_every_command_has_help() -> None:
    missing = []
    for name, sub in _subparsers(cli._parser()).items():
        for action in sub._actions:
            if not isinstance(action, argparse._HelpAction) and not action.help:
                missing.append(f"{name} {'/'.join(action.option_strings) or action.dest}")
    assert not missing, missing


def test_tune_help_says_pi(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        cli.main(["--help"])
    line = next(ln for ln in capsys.readouterr().out.splitlines() if ln.strip().startswith("tune"))
    assert "PI " in line and "PID" not in line


def test_kernels_are_loaded_before_the_plan_is_timed(monkeypatch) -> None:
    calls: list[str] = []
    real_plan = antpath.planner.plan

    def plan(*args, **kwargs):
        calls.append("plan")
        return real_plan(*args, **kwargs)

    monkeypatch.setattr(runner, "load_kernels", lambda scenario, snapshots: calls.append("load"))
    monkeypatch.setattr(antpath.planner, "plan", plan)
    scenario = antpath.load_scenario("paper_table1", ["planner.iterations=3"])
    runner.plan_scenario(scenario)
    assert calls == ["load", "plan"]


def test_load_kernels_runs_once_per_configuration() -> None:
    scenario = antpath.load_scenario("paper_table1", ["planner.iterations=7"])
    runner.load_kernels(scenario)
    # other ants, iterations or r_critical need no other kernels
    again = antpath.load_scenario("paper_table1", ["planner.ants=3", "planner.r_critical=0"])
    assert runner.load_kernels(again) == 0.0


def test_a_kernel_compile_is_reported_apart_from_time_ms(monkeypatch, capsys) -> None:
    from antpath import _numba

    def compiling(scenario, snapshots, drive=False):
        monkeypatch.setattr(_numba, "_COMPILES", _numba.compiles() + 1)
        return 17.5

    monkeypatch.setattr(runner, "load_kernels", compiling)
    cli._load_kernels(antpath.load_scenario("paper_table1"))
    assert "kernels compiled in 17.5 s" in capsys.readouterr().err
    monkeypatch.setattr(
        runner, "load_kernels", lambda scenario, snapshots, drive=False: 1.7
    )  # slow, no compile
    cli._load_kernels(antpath.load_scenario("paper_table1"))
    assert capsys.readouterr() == ("", "")
