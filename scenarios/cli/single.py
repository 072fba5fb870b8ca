"""The one-scenario commands: ``antpath plan``, ``run``, ``tune`` and ``plot``.

Each returns its exit code (see :mod:`scenarios.cli.main`) and raises
:class:`~scenarios.errors.ScenarioError` for bad input, before any output exists.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path
from typing import Any

from antpath.scenarios.cli.common import (
    display,
    inputs_of,
    load_kernels,
    print_grid,
    rerun_command,
    say_to,
    scenario_of,
)
from antpath.scenarios.errors import (
    EXIT_CONTACT,
    EXIT_NO_PATH,
    EXIT_NOT_REACHED,
    ScenarioError,
    counted,
    safe_text,
)
from antpath.scenarios.outputs.checks import check_outputs
from antpath.scenarios.outputs.files import write_json
from antpath.scenarios.outputs.folders import check_folder
from antpath.scenarios.progress import Progress


def plan_note(result: Any) -> None:
    """Say on stderr when the plan turns inside a narrow passage (its second try)."""
    from antpath.scenarios.loop.narrow_turns import note

    line = note(result)
    if line is not None:
        print(f"note: {line}", file=sys.stderr)


def cmd_plan(args: argparse.Namespace) -> int:
    from antpath import _startup

    _startup.state["exit_now"] = True  # no thread, no recording: nothing to wait for at exit
    with _startup.gc_paused():  # start-up: numpy, numba, the scenario, the kernels
        from antpath.scenarios.loop.runner import (
            RunResult,
            build_scenario_graph,
            plan_scenario,
            smooth_plan,
        )
        from antpath.scenarios.report.tables import plan_rows, smoothing_line

        scenario = scenario_of(args)
        if args.json is not None:
            check_outputs([("--json", args.json, True)], inputs_of(scenario))
        graph = build_scenario_graph(scenario)  # budget and start/goal checks, before output
        load_kernels(scenario, snapshots=False)  # a plan without a recording keeps none
    if scenario.events:
        n = counted(len(scenario.events), "event")
        print(
            f"note: {safe_text(str(scenario.source))}: events: {n}; events apply in"
            " `antpath run` only, this is the plan on the map at time 0",
            file=sys.stderr,
        )
    with Progress("planning") as bar:
        graph, result = plan_scenario(scenario, graph=graph, progress=bar)
    smoothed = smooth_plan(scenario, graph, result)
    plan_note(result)
    say = say_to(args)
    print(f"scenario {safe_text(scenario.name)} (seed {scenario.seed})", file=say)
    print_grid(scenario, graph.problem, say)
    print(plan_rows([result]), file=say)
    if smoothed is not None:
        print(smoothing_line(result, smoothed), file=say)
    if not result.solved:
        print(f"no path: {result.message}", file=sys.stderr)
    if args.json is not None:
        write_json(args.json, RunResult(scenario, graph, result, smoothed=smoothed).to_dict())
        print(f"wrote {display(args.json)}", file=say)
    return 0 if result.solved else EXIT_NO_PATH


def cmd_run(args: argparse.Namespace) -> int:
    from antpath.scenarios.loop.runner import build_scenario_graph, run_scenario
    from antpath.scenarios.outputs.run_outputs import RunOutputs, write_run_outputs
    from antpath.scenarios.report.tables import plan_rows, smoothing_line, tracking_rows

    scenario = scenario_of(args)
    record = not args.no_record
    from antpath.scenarios.config.budget import check_budget

    check_budget(scenario, snapshots=record, simulate=True)
    check_folder(args.out, "--out")
    targets = RunOutputs.in_folder(args.out, scenario.name, record, args.json)
    if args.bag is not None:
        bag = args.out / f"{scenario.name}_bag" if args.bag == "" else Path(args.bag)
        targets = replace(targets, bag=bag, bag_storage=args.bag_storage)
    check_outputs(targets.checked(), inputs_of(scenario))
    targets.check_bag(inputs_of(scenario))
    graph = build_scenario_graph(scenario)  # start/goal checks before any output exists
    load_kernels(scenario, drive=True)
    # the planning bar (inner) is closed first: its line is drawn first
    with Progress("driving") as drive_bar, Progress("planning") as plan_bar:
        run = run_scenario(
            scenario,
            graph=graph,
            snapshots=record,
            plan_progress=plan_bar,
            drive_progress=drive_bar,
        )
    plan_note(run.plan)
    say = say_to(args)
    print(f"scenario {safe_text(scenario.name)} (seed {scenario.seed})", file=say)
    print_grid(scenario, run.graph.problem, say)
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
        from antpath.scenarios.report.tables import event_rows

        print(file=say)
        print(event_rows([r.to_dict() for r in run.replanner.records]), file=say)
        for warning in run.replanner.warnings:
            print(f"warning: {warning}", file=sys.stderr)
        for note in run.replanner.notes:
            print(f"note: {note}", file=sys.stderr)
    written = write_run_outputs(run, targets)  # all of them, or none
    print(file=say)
    for path in written:
        print(f"wrote {display(path)}", file=say)
    if targets.recording is not None:
        print(f"open the recording with: {rerun_command()} {display(targets.recording)}",
              file=say)  # fmt: skip
    if run.status == "blocked":
        print(f"blocked: {run.reason}", file=sys.stderr)
        return EXIT_NO_PATH
    if run.status == "contact":
        print(f"contact: {run.reason}", file=sys.stderr)
        return EXIT_CONTACT
    if run.status == "timeout":
        print(f"goal not reached in the time allowed: {run.reason}", file=sys.stderr)
        return EXIT_NOT_REACHED
    return 0


def cmd_tune(args: argparse.Namespace) -> int:
    from antpath.scenarios.config.loader import load_scenario
    from antpath.scenarios.loop.tuning import format_tune, tune_report

    scenario = load_scenario(args.scenario, args.overrides, cli=True)
    print(format_tune(tune_report(scenario)))
    return 0


def cmd_plot(args: argparse.Namespace) -> int:
    from antpath.scenarios.report.plot import write_plot

    scenario = scenario_of(args)
    out = args.out if args.out is not None else Path("figures") / f"{scenario.name}.png"
    if out.suffix.lower() != ".png":
        raise ScenarioError("--out", "", f"{out}: give a .png file name")
    check_outputs([("--out", out, False)], inputs_of(scenario))
    path, plan = write_plot(scenario, out, args.run)
    print(f"scenario {safe_text(scenario.name)} (seed {scenario.seed})")
    print_grid(scenario, None, sys.stdout)
    print(f"wrote {display(path)}")
    return 0 if plan.solved else EXIT_NO_PATH
