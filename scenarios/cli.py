"""The ``antpath`` command line.

Exit codes: 0 success, 1 an output could not be written, 2 bad input (one line naming file
and key), 3 no path found, 4 a regression check failed, 130 / 143 / 129 interrupted by
SIGINT / SIGTERM / SIGHUP (see :mod:`antpath._cleanup`).
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from antpath.scenarios.budget import check_budget
from antpath.scenarios.errors import EXIT_BAD_INPUT, EXIT_NO_PATH, ScenarioError, safe_text
from antpath.scenarios.errors import (
    EXIT_REGRESSION as EXIT_REGRESSION,  # re-exported: antpath baseline
)
from antpath.scenarios.io import check_outputs, is_stdout, write_json
from antpath.scenarios.loader import Scenario, bundled, load_scenario
from antpath.scenarios.progress import Progress


def _add_scenario_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", help="scenario file or bundled name (see 'antpath list')")
    p.add_argument("--seed", type=int, default=None, help="override the scenario's seed")
    p.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override one key, e.g. --set planner.ants=64 (repeatable)",
    )


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="antpath",
        description="ACO path planning with a guidance factor, tracked by a simulated robot.",
    )
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")

    sub.add_parser("list", help="list the bundled scenarios")
    sub.add_parser("warmup", help="compile the numba kernels once (the last installation step)")

    p = sub.add_parser("plan", help="plan a scenario and print the plan figures")
    _add_scenario_args(p)
    p.add_argument(
        "--json",
        type=Path,
        default=None,
        metavar="PATH",
        help="write the plan as JSON ('-' = stdout)",
    )

    p = sub.add_parser("run", help="plan, simulate headless, write recording and JSON")
    _add_scenario_args(p)
    p.add_argument(
        "--out",
        type=Path,
        default=Path("recordings"),
        metavar="DIR",
        help="output folder (default: recordings)",
    )
    p.add_argument(
        "--json",
        type=Path,
        default=None,
        metavar="PATH",
        help="also write the JSON summary here ('-': stdout)",
    )
    p.add_argument("--no-record", action="store_true", help="do not write the .rrd recording")

    p = sub.add_parser("tune", help="print the wheel-PID design and its measured step response")
    p.add_argument("scenario", help="scenario file or bundled name")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")

    p = sub.add_parser("figures", help="write the paper's figures as PNG files")
    p.add_argument("--out", type=Path, default=Path("figures"), metavar="DIR")
    p.add_argument("--seeds", type=int, default=10, help="seeds per curve (default 10)")

    p = sub.add_parser("baseline", help="check (or --update) the tracking-regression baselines")
    p.add_argument("--update", action="store_true", help="rewrite the baselines on purpose")
    p.add_argument("names", nargs="*", help="bundled scenarios (default: all)")
    return ap


def _check_folder(path: Path, option: str) -> None:
    """Refuse an output folder that is a file or cannot be created; nothing is created."""
    if path.exists() and not path.is_dir():
        raise ScenarioError(option, "", f"{path} is a file, not a folder")
    probe = path
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    if not probe.is_dir():
        raise ScenarioError(option, "", f"{probe} is a file, so {path} cannot be created")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise ScenarioError(option, "", f"cannot write to {probe} (permission denied)")


def _inputs(scenario: Scenario) -> list[tuple[str, Path]]:
    """The run's input files, which no output may overwrite."""
    out = [("scenario file", scenario.source)]
    if scenario.map_file is not None:
        out.append(("occupancy map", scenario.map_file))
    return out


def _say(args: argparse.Namespace) -> Any:
    """Where the human-readable report goes: stderr when the JSON goes to stdout."""
    return sys.stderr if is_stdout(getattr(args, "json", None)) else sys.stdout


def _load(args: argparse.Namespace) -> Scenario:
    return load_scenario(args.scenario, args.overrides, seed=getattr(args, "seed", None))


def _display(path: Path) -> str:
    if is_stdout(path):
        return "standard output"
    try:
        return safe_text(str(path.resolve().relative_to(Path.cwd())))
    except ValueError:
        return safe_text(str(path))


def _rerun_command() -> str:
    """How to call the rerun viewer: ``rerun`` when on PATH, else the one beside Python."""
    if shutil.which("rerun"):
        return "rerun"
    beside = Path(sys.executable).parent / "rerun"
    return _display(beside) if beside.exists() else "rerun"


def _cmd_list(args: argparse.Namespace) -> int:
    from antpath.scenarios.report import table

    rows = []
    for path in bundled():
        s = load_scenario(path)
        rows.append((path.stem, safe_text(s.description)))
    print(table(rows, ("scenario", "description")))
    return 0


def _cmd_warmup(args: argparse.Namespace) -> int:
    from antpath.scenarios.warmup import warm_up

    print("compiling the numba kernels (cached for later runs) ...", flush=True)
    times = warm_up()
    print(", ".join(f"{k} {v:.1f} s" for k, v in times.items()))
    return 0


def _cmd_plan(args: argparse.Namespace) -> int:
    from antpath.scenarios.report import plan_rows
    from antpath.scenarios.runner import RunResult, build_scenario_graph, plan_scenario

    scenario = _load(args)
    if args.json is not None:
        check_outputs([("--json", args.json, True)], _inputs(scenario))
    graph = build_scenario_graph(scenario)  # budget and start/goal checks, before any output
    bar = Progress("planning")
    graph, result = plan_scenario(scenario, graph=graph, progress=bar)
    bar.close()
    say = _say(args)
    print(f"scenario {scenario.name} (seed {scenario.seed})", file=say)
    print(plan_rows([result]), file=say)
    if not result.solved:
        print(f"no path: {result.message}", file=sys.stderr)
    if args.json is not None:
        write_json(args.json, RunResult(scenario, graph, result).to_dict())
        print(f"wrote {_display(args.json)}", file=say)
    return 0 if result.solved else EXIT_NO_PATH


def _cmd_run(args: argparse.Namespace) -> int:
    from antpath.scenarios.report import plan_rows, tracking_rows
    from antpath.scenarios.runner import build_scenario_graph, run_scenario

    scenario = _load(args)
    record = not args.no_record
    check_budget(scenario, snapshots=record, simulate=True)
    _check_folder(args.out, "--out")
    rrd = args.out / f"{scenario.name}.rrd"
    summary = args.out / f"{scenario.name}.json"
    outputs = [("--out", rrd, False)] if record else []
    outputs.append(("--out", summary, False))
    if args.json is not None:
        outputs.append(("--json", args.json, True))
    check_outputs(outputs, _inputs(scenario))
    graph = build_scenario_graph(scenario)  # start/goal checks before any output exists
    plan_bar, drive_bar = Progress("planning"), Progress("driving")
    try:
        run = run_scenario(
            scenario,
            graph=graph,
            snapshots=record,
            plan_progress=plan_bar,
            drive_progress=drive_bar,
        )
    finally:
        plan_bar.close()
        drive_bar.close()
    say = _say(args)
    print(f"scenario {scenario.name} (seed {scenario.seed})", file=say)
    print(plan_rows([run.plan]), file=say)
    if not run.plan.solved:
        print(f"no path: {run.plan.message}; nothing written", file=sys.stderr)
        return EXIT_NO_PATH
    print(file=say)
    print(tracking_rows(run.drive.metrics.to_dict()), file=say)
    written = []
    if record:
        from antpath.scenarios.recording import write_recording

        write_recording(rrd, scenario, run.graph, run.plan, run.drive)
        written.append(rrd)
    data = run.to_dict()
    written.append(write_json(summary, data))
    if args.json is not None:
        written.append(write_json(args.json, data))
    print(file=say)
    for path in written:
        print(f"wrote {_display(path)}", file=say)
    if record:
        print(f"open the recording with: {_rerun_command()} {_display(rrd)}", file=say)
    return 0


def _cmd_tune(args: argparse.Namespace) -> int:
    from antpath.scenarios.tuning import format_tune, tune_report

    scenario = load_scenario(args.scenario, args.overrides)
    print(format_tune(tune_report(scenario)))
    return 0


def _cmd_figures(args: argparse.Namespace) -> int:
    from antpath.scenarios.figures import write_figures

    if args.seeds < 1:
        raise ScenarioError("--seeds", "", f"must be >= 1, got {args.seeds}")
    _check_folder(args.out, "--out")
    bar = Progress("figures")
    try:
        paths = write_figures(args.out, seeds=args.seeds, progress=bar)
    finally:
        bar.close()
    for path in paths:
        print(f"wrote {_display(path)}")
    return 0


def _cmd_baseline(args: argparse.Namespace) -> int:
    from antpath.scenarios.baseline import run_baseline_command

    return run_baseline_command(args.names, update=args.update)


COMMANDS = {
    "list": _cmd_list,
    "warmup": _cmd_warmup,
    "plan": _cmd_plan,
    "run": _cmd_run,
    "tune": _cmd_tune,
    "figures": _cmd_figures,
    "baseline": _cmd_baseline,
}


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``antpath`` command; returns the exit code."""
    args = _parser().parse_args(argv)
    try:
        return COMMANDS[args.command](args)
    except ScenarioError as exc:
        print(f"antpath: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:  # e.g. `antpath plan x | head -1`: the reader left
        try:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except (OSError, ValueError):
            pass
        return 141
    except OSError as exc:  # the disk, not the input: say what failed, no traceback
        print(f"antpath: error: cannot write output: {safe_text(str(exc))}", file=sys.stderr)
        return 1
    except MemoryError:
        print("antpath: error: out of memory", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("antpath: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
