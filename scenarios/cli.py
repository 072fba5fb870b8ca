"""The ``antpath`` command line.

Exit codes (also in ``antpath --help``): 0 success, 1 an output could not be written, 2 bad
input (one line naming file and key), 3 no path found, 4 a regression check failed, 130 / 143
/ 129 interrupted by SIGINT / SIGTERM / SIGHUP (see :mod:`antpath._cleanup`).
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

# Only light modules at the top: `antpath --help` and `antpath list` must not pay for numpy,
# numba, pymunk, python-control or rerun; each command imports what it needs when it runs.
from antpath.scenarios.errors import (
    EXIT_BAD_INPUT,
    EXIT_NO_PATH,
    EXIT_NOT_REACHED,
    EXIT_REGRESSION,
    ScenarioError,
    from_override,
    safe_text,
)
from antpath.scenarios.io import check_outputs, is_stdout, write_json
from antpath.scenarios.progress import Progress

if TYPE_CHECKING:  # pragma: no cover
    from antpath.scenarios.loader import Scenario

_EXIT_CODES = (
    (0, "success"),
    (1, "an output could not be written (disk full, permissions)"),
    (EXIT_BAD_INPUT, "bad input: one line names the file, the key and what is allowed"),
    (EXIT_NO_PATH, "no path found (plan, run; figures: Fig. 3 not drawn)"),
    (EXIT_REGRESSION, "a regression baseline failed (baseline)"),
    (EXIT_NOT_REACHED, "the goal was not reached in the time allowed (run; outputs written)"),
    (130, "interrupted (Ctrl-C, SIGINT)"),
    (143, "terminated (SIGTERM)"),
    (129, "hung up (SIGHUP)"),
    (141, "the reader of standard output went away (e.g. | head)"),
)
EPILOG = "exit codes:\n" + "".join(f"  {code:<4} {text}\n" for code, text in _EXIT_CODES)


def _add_set(p: argparse.ArgumentParser, what: str = "override one scenario key") -> None:
    p.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help=f"{what}, e.g. --set planner.ants=64 (repeatable)",
    )


def _add_out(p: argparse.ArgumentParser, default: str) -> None:
    p.add_argument(
        "--out",
        type=Path,
        default=Path(default),
        metavar="DIR",
        help=f"output folder (default: {default})",
    )


def _add_scenario_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", help="scenario file or bundled name (see 'antpath list')")
    p.add_argument("--seed", type=int, default=None, help="override the scenario's seed")
    _add_set(p)


def _parser() -> argparse.ArgumentParser:
    from antpath import __version__

    ap = argparse.ArgumentParser(
        prog="antpath",
        description="ACO path planning with a guidance factor, tracked by a simulated robot.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("--version", action="version", version=f"antpath {__version__}")
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")

    sub.add_parser("list", help="list the bundled scenarios")
    sub.add_parser(
        "warmup",
        help="optional: compile the numba kernels now (else the first run compiles them, once)",
    )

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
    _add_out(p, "recordings")
    p.add_argument(
        "--json",
        type=Path,
        default=None,
        metavar="PATH",
        help="also write the JSON summary here ('-': stdout)",
    )
    p.add_argument("--no-record", action="store_true", help="do not write the .rrd recording")

    p = sub.add_parser("tune", help="print the wheel-PI design and its measured step response")
    p.add_argument("scenario", help="scenario file or bundled name")
    _add_set(p, "override one scenario key")

    p = sub.add_parser("plot", help="draw a scenario's map, threat field, plan and optimum (PNG)")
    _add_scenario_args(p)
    p.add_argument(
        "--run",
        type=Path,
        default=None,
        metavar="RESULT.json",
        help="also draw the trajectory driven in this 'antpath run' result",
    )
    p.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="FILE.png",
        help="output image (default: figures/<name>.png)",
    )

    p = sub.add_parser("figures", help="write the paper's figures as PNG files")
    p.add_argument(
        "scenario",
        nargs="?",
        default="paper_table1",
        help="scenario file or bundled name (default: paper_table1)",
    )
    _add_set(p, "override one scenario key")
    _add_out(p, "figures")
    p.add_argument(
        "--seeds", type=int, default=10, help="seeds per curve (default 10, at most 1000)"
    )

    p = sub.add_parser(
        "sweep",
        help="run every combination of settings and seeds as a task (in-process or on Dask)",
        description="Plan (with --run: plan and drive) every combination of the --grid values "
        "and seeds; write DIR/results.parquet (one row per task), summary.md / summary.csv and "
        "one figure per swept key. Run the same command again to resume an interrupted sweep.",
    )
    p.add_argument("scenarios", nargs="+", metavar="SCENARIO", help="files or bundled names")
    p.add_argument(
        "--grid",
        action="append",
        default=[],
        metavar="KEY=v1,v2,...",
        help="sweep one key over values, e.g. --grid planner.gamma=0.25,1 (repeatable)",
    )
    _add_set(p, "override one key in every task")
    p.add_argument("--seeds", type=int, default=10, help="seeds per setting (default 10)")
    p.add_argument("--first-seed", type=int, default=0, help="first seed (default 0)")
    p.add_argument(
        "--algorithms", default=None, metavar="a,b,c", help="sweep planner.algorithm over these"
    )
    p.add_argument("--run", action="store_true", help="also drive the robot along each plan")
    _add_out(p, "sweep")
    p.add_argument(
        "--scheduler",
        default="local",
        metavar="in-process|local|tcp://HOST:PORT",
        help="where tasks run: this process, a local Dask cluster (default, one worker per "
        "core) or a running Dask scheduler",
    )
    p.add_argument("--workers", type=int, default=None, help="workers of the local cluster")
    p.add_argument("--no-figures", action="store_true", help="do not write the PNG figures")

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
    image = None if scenario.occupancy is None else scenario.occupancy.image
    if image is not None and scenario.map_file is not None:  # a map_server YAML's image
        out.append(("map image", Path(image)))
    return out


def _say(args: argparse.Namespace) -> Any:
    """Where the human-readable report goes: stderr when the JSON goes to stdout."""
    return sys.stderr if is_stdout(getattr(args, "json", None)) else sys.stdout


def _load(args: argparse.Namespace) -> Scenario:
    from antpath.scenarios.loader import load_scenario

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
    from antpath.scenarios.catalog import bundled_descriptions
    from antpath.scenarios.report import table

    print(table(bundled_descriptions(), ("scenario", "description")))
    return 0


def _cmd_warmup(args: argparse.Namespace) -> int:
    from antpath.scenarios.warmup import warm_up

    print("compiling the numba kernels (cached for later runs) ...", flush=True)
    times = warm_up()
    print(", ".join(f"{k} {v:.1f} s" for k, v in times.items()))
    return 0


def _load_kernels(scenario: Scenario) -> None:
    """Load (or compile) the planner kernels before the plan's timer starts; say if compiled."""
    from antpath.scenarios.runner import load_kernels

    from antpath import _numba

    before = _numba.compiles()
    seconds = load_kernels(scenario)
    if _numba.compiles() > before:
        print(
            f"antpath: kernels compiled in {seconds:.1f} s (once per version; not in time_ms)",
            file=sys.stderr,
        )


def _print_grid(scenario: Scenario, problem: object, say: Any) -> None:
    """The lattice and where start and goal went (to ``say``); a warning line for each change."""
    from antpath.scenarios.lattice import grid_report

    report = grid_report(scenario, problem)  # type: ignore[arg-type]  (None: built here)
    for line in report.warnings():
        print(f"antpath: warning: {line}", file=sys.stderr)
    print("\n".join(report.summary()), file=say)


def _cmd_plan(args: argparse.Namespace) -> int:
    from antpath import _startup

    _startup.state["exit_now"] = True  # no thread, no recording: nothing to wait for at exit
    with _startup.gc_paused():  # start-up: numpy, numba, the scenario, the kernels
        from antpath.scenarios.report import plan_rows, smoothing_line
        from antpath.scenarios.runner import (
            RunResult,
            build_scenario_graph,
            plan_scenario,
            smooth_plan,
        )

        scenario = _load(args)
        if args.json is not None:
            check_outputs([("--json", args.json, True)], _inputs(scenario))
        graph = build_scenario_graph(scenario)  # budget and start/goal checks, before output
        _load_kernels(scenario)
    bar = Progress("planning")
    graph, result = plan_scenario(scenario, graph=graph, progress=bar)
    bar.close()
    smoothed = smooth_plan(scenario, graph, result)
    say = _say(args)
    print(f"scenario {safe_text(scenario.name)} (seed {scenario.seed})", file=say)
    _print_grid(scenario, graph.problem, say)
    print(plan_rows([result]), file=say)
    if smoothed is not None:
        print(smoothing_line(result, smoothed), file=say)
    if not result.solved:
        print(f"no path: {result.message}", file=sys.stderr)
    if args.json is not None:
        write_json(args.json, RunResult(scenario, graph, result, smoothed=smoothed).to_dict())
        print(f"wrote {_display(args.json)}", file=say)
    return 0 if result.solved else EXIT_NO_PATH


def _cmd_run(args: argparse.Namespace) -> int:
    from antpath.scenarios.report import plan_rows, smoothing_line, tracking_rows
    from antpath.scenarios.run_outputs import RunOutputs, write_run_outputs
    from antpath.scenarios.runner import build_scenario_graph, run_scenario

    scenario = _load(args)
    record = not args.no_record
    from antpath.scenarios.budget import check_budget

    check_budget(scenario, snapshots=record, simulate=True)
    _check_folder(args.out, "--out")
    targets = RunOutputs.in_folder(args.out, scenario.name, record, args.json)
    check_outputs(targets.checked(), _inputs(scenario))
    graph = build_scenario_graph(scenario)  # start/goal checks before any output exists
    _load_kernels(scenario)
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
    print(f"scenario {safe_text(scenario.name)} (seed {scenario.seed})", file=say)
    _print_grid(scenario, run.graph.problem, say)
    print(plan_rows([run.plan]), file=say)
    if not run.plan.solved:
        print(f"no path: {run.plan.message}; nothing written", file=sys.stderr)
        return EXIT_NO_PATH
    if run.smoothed is not None:
        print(smoothing_line(run.plan, run.smoothed), file=say)
    c, sens = scenario.controller, scenario.sensing
    print(f"\ndriving: corners {c.corners}, sensing {sens.profile}"
          + ("" if sens.ideal else f" (compensated: {str(sens.compensate).lower()})"),
          file=say)  # fmt: skip
    print(tracking_rows(run.drive.metrics.to_dict()), file=say)
    if run.replanner is not None:
        from antpath.scenarios.report import event_rows

        print(file=say)
        print(event_rows([r.to_dict() for r in run.replanner.records]), file=say)
        for warning in run.replanner.warnings:
            print(f"warning: {warning}", file=sys.stderr)
    written = write_run_outputs(run, targets)  # all of them, or none
    print(file=say)
    for path in written:
        print(f"wrote {_display(path)}", file=say)
    if targets.recording is not None:
        print(f"open the recording with: {_rerun_command()} {_display(targets.recording)}",
              file=say)  # fmt: skip
    if run.status == "blocked":
        print(f"blocked: {run.reason}", file=sys.stderr)
        return EXIT_NO_PATH
    if run.status == "timeout":
        m = run.drive.metrics
        print(f"goal not reached in the time allowed: {m.final_error_m:.2f} m short at the end,"
              f" {m.contacts} contact(s)", file=sys.stderr)  # fmt: skip
        return EXIT_NOT_REACHED
    return 0


def _cmd_tune(args: argparse.Namespace) -> int:
    from antpath.scenarios.loader import load_scenario
    from antpath.scenarios.tuning import format_tune, tune_report

    scenario = load_scenario(args.scenario, args.overrides)
    print(format_tune(tune_report(scenario)))
    return 0


def _cmd_plot(args: argparse.Namespace) -> int:
    from antpath.scenarios.plot import write_plot

    scenario = _load(args)
    out = args.out if args.out is not None else Path("figures") / f"{scenario.name}.png"
    if out.suffix.lower() != ".png":
        raise ScenarioError("--out", "", f"{out}: give a .png file name")
    check_outputs([("--out", out, False)], _inputs(scenario))
    path, plan = write_plot(scenario, out, args.run)
    print(f"scenario {safe_text(scenario.name)} (seed {scenario.seed})")
    _print_grid(scenario, None, sys.stdout)
    print(f"wrote {_display(path)}")
    return 0 if plan.solved else EXIT_NO_PATH


def _cmd_figures(args: argparse.Namespace) -> int:
    from antpath.scenarios.figures import FIGURE_FILES, MAX_SEEDS, write_figures
    from antpath.scenarios.loader import load_scenario

    if not 1 <= args.seeds <= MAX_SEEDS:
        raise ScenarioError(
            "--seeds", "", f"must be an integer from 1 to {MAX_SEEDS:,} (seeds per Fig. 2 "
            f"curve; each plans the scenario once), got {args.seeds:,}",
        )  # fmt: skip
    scenario = load_scenario(args.scenario, args.overrides)
    _check_folder(args.out, "--out")  # then every file, before any work (as `antpath run`)
    check_outputs([("--out", args.out / n, False) for n in FIGURE_FILES], _inputs(scenario))
    bar = Progress("figures")
    try:
        paths = write_figures(args.out, seeds=args.seeds, progress=bar, scenario=scenario)
    finally:
        bar.close()
    for path in paths:
        print(f"wrote {_display(path)}")
    return 0 if "fig3_tracking.png" in {p.name for p in paths} else EXIT_NO_PATH


def _cmd_sweep(args: argparse.Namespace) -> int:
    from antpath.scenarios.sweep import JOURNAL, plan_sweep, run_sweep

    if args.workers is not None and args.workers < 1:
        raise ScenarioError("--workers", "", f"must be >= 1, got {args.workers}")
    if args.workers is not None and args.scheduler != "local":
        raise ScenarioError("--workers", "", "applies to --scheduler local only")
    sweep = plan_sweep(
        args.scenarios,
        args.grid,
        args.seeds,
        algorithms=args.algorithms,
        simulate=args.run,
        first_seed=args.first_seed,
        scheduler=args.scheduler,
        fixed=args.overrides,
    )
    _check_folder(args.out, "--out")
    n = len(sweep.tasks)
    print(f"{n} tasks: {n // args.seeds} settings x {args.seeds} seeds, on {args.scheduler}")
    bar = Progress("sweep")
    try:
        res = run_sweep(
            sweep,
            args.out,
            scheduler=args.scheduler,
            workers=args.workers,
            progress=bar,
            figures=not args.no_figures,
        )
    except KeyboardInterrupt:
        bar.close()
        print(
            f"antpath: sweep interrupted; finished tasks are kept in "
            f"{_display(args.out / JOURNAL)}: run the same command again to resume",
            file=sys.stderr,
        )
        raise
    finally:
        bar.close()
    print()
    print(res.summary)
    rate = f", {res.ran / res.wall_s:.1f} tasks/s" if res.ran and res.wall_s > 0 else ""
    print(
        f"{n} tasks: {res.ran} run now in {res.wall_s:.1f} s{rate}, {res.reused} from the "
        f"journal, {res.failed} failed" + (" (see the error column)" if res.failed else "")
    )
    for path in res.written:
        print(f"wrote {_display(path)}")
    return 0


def _cmd_baseline(args: argparse.Namespace) -> int:
    from antpath.scenarios.baseline import run_baseline_command

    return run_baseline_command(args.names, update=args.update)


def _write_failure(exc: OSError) -> str:
    """The one line for a failed write: the file (:func:`scenarios.io.naming`) and why."""
    if exc.filename is not None and exc.strerror is not None:
        where = _display(Path(exc.filename))
        return safe_text(f"cannot write {where}: {exc.strerror} (errno {exc.errno})")
    return f"cannot write output: {safe_text(str(exc))}"


COMMANDS = {
    "list": _cmd_list,
    "warmup": _cmd_warmup,
    "plan": _cmd_plan,
    "run": _cmd_run,
    "tune": _cmd_tune,
    "plot": _cmd_plot,
    "figures": _cmd_figures,
    "baseline": _cmd_baseline,
    "sweep": _cmd_sweep,
}


#: Commands whose positional argument is a list, and its attribute: its items may come before,
#: between and after the options (``antpath sweep a --seeds 2 b``), as one argument may.
_LISTS = {"sweep": "scenarios", "baseline": "names"}


def _parse(argv: Sequence[str] | None) -> argparse.Namespace:
    """The parsed command line; a list argument's items may stand among the options.

    argparse takes a list positional in one run, so the items after an option are left over
    (``unrecognized arguments``); they are appended to the list here. Anything else left
    over (an unknown option) is refused as argparse refuses it: usage, one line, exit 2.
    """
    ap = _parser()
    args, extra = ap.parse_known_args(argv)
    listed = _LISTS.get(args.command)
    if listed is not None and extra and not any(e.startswith("-") for e in extra):
        getattr(args, listed).extend(extra)
        extra = []
    if extra:
        ap.error(f"unrecognized arguments: {' '.join(extra)}")
    return args


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``antpath`` command; returns the exit code."""
    args = _parse(argv)
    try:
        return COMMANDS[args.command](args)
    except ScenarioError as exc:  # checks after loading (budget, start, goal) may be --set's
        exc = from_override(exc, getattr(args, "overrides", ()))
        print(f"antpath: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:  # e.g. `antpath plan x | head -1`: the reader left
        try:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except (OSError, ValueError):
            pass
        return 141
    except OSError as exc:  # the disk, not the input: say which file failed, no traceback
        print(f"antpath: error: {_write_failure(exc)}", file=sys.stderr)
        return 1
    except MemoryError:
        print("antpath: error: out of memory", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("antpath: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
