"""The many-run commands: ``antpath figures``, ``sweep`` and ``baseline``.

Each returns its exit code (see :mod:`scenarios.cli.main`) and refuses bad options with
:class:`~scenarios.errors.ScenarioError` before any work.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

from antpath.scenarios.cli.common import display, inputs_of
from antpath.scenarios.errors import EXIT_NO_PATH, ScenarioError, counted
from antpath.scenarios.outputs.checks import check_outputs
from antpath.scenarios.outputs.folders import check_folder
from antpath.scenarios.progress import Progress


def cmd_figures(args: argparse.Namespace) -> int:
    from antpath.scenarios.config.loader import load_scenario
    from antpath.scenarios.report.figures import FIGURE_FILES, MAX_SEEDS, write_figures

    if not 1 <= args.seeds <= MAX_SEEDS:
        raise ScenarioError(
            "--seeds", "", f"must be an integer from 1 to {MAX_SEEDS:,} (seeds per Fig. 2 "
            f"curve; each plans the scenario once), got {args.seeds:,}",
        )  # fmt: skip
    scenario = load_scenario(args.scenario, args.overrides, cli=True)
    check_folder(args.out, "--out")  # then every file, before any work (as `antpath run`)
    check_outputs([("--out", args.out / n, False) for n in FIGURE_FILES], inputs_of(scenario))
    with Progress("figures") as bar:
        paths = write_figures(args.out, seeds=args.seeds, progress=bar, scenario=scenario)
    for path in paths:
        print(f"wrote {display(path)}")
    return 0 if "fig3_tracking.png" in {p.name for p in paths} else EXIT_NO_PATH


def cmd_sweep(args: argparse.Namespace) -> int:
    t0 = time.perf_counter()  # tasks/s is over the command's wall time, set-up included
    from antpath.scenarios.sweep.execute import ClusterLost
    from antpath.scenarios.sweep.study import JOURNAL, plan_sweep, run_sweep

    if args.workers is not None and args.scheduler != "local":
        raise ScenarioError("--workers", "", "applies to --scheduler local only")
    cores = os.cpu_count() or 1
    if args.workers is not None and not 1 <= args.workers <= cores:
        raise ScenarioError(
            "--workers", "", f"must be from 1 to {cores} (the cores of this machine), got "
            f"{args.workers:,}",
        )  # fmt: skip
    # 0.6 ms a combination: 10 minutes for a million
    with Progress("validating") as checked:  # an error goes on a line of its own
        sweep = plan_sweep(
            args.scenarios,
            args.grid,
            args.seeds,
            algorithms=args.algorithms,
            simulate=args.run,
            first_seed=args.first_seed,
            scheduler=args.scheduler,
            fixed=args.overrides,
            progress=checked,
        )
    check_folder(args.out, "--out")
    n = len(sweep.tasks)
    try:
        with Progress("sweep") as bar:  # closed before a message below
            res = run_sweep(
                sweep,
                args.out,
                scheduler=args.scheduler,
                workers=args.workers,
                progress=bar,
                figures=not args.no_figures,
                started=lambda: print(  # once the scheduler is reached: a refusal is one line
                    f"{counted(n, 'task')}: {counted(n // args.seeds, 'setting')} x "
                    f"{counted(args.seeds, 'seed')}, on {args.scheduler}",
                    flush=True,
                ),
            )
    except KeyboardInterrupt:
        print(
            f"antpath: sweep interrupted; finished tasks are kept in "
            f"{display(args.out / JOURNAL)}: run the same command again to resume",
            file=sys.stderr,
        )
        raise
    except ClusterLost as exc:  # no summary from partial data; the journal resumes it
        print(
            f"antpath: error: {exc}; finished tasks are kept in {display(args.out / JOURNAL)}: "
            "run the same command again to resume",
            file=sys.stderr,
        )
        return 1
    print()
    print(res.summary)
    wall = time.perf_counter() - t0
    rate = f", {res.ran / wall:.2f} tasks/s" if res.ran else ""
    print(
        f"{counted(n, 'task')}: {res.ran:,} run now in {wall:.1f} s ({res.wall_s:.1f} s of "
        f"tasks){rate}, "
        f"{res.reused:,} from the journal, {res.failed:,} failed"
        + (" (see the error column)" if res.failed else "")
    )
    for path in res.written:
        print(f"wrote {display(path)}")
    return 0


def cmd_baseline(args: argparse.Namespace) -> int:
    from antpath.scenarios.report.baseline import run_baseline_command

    return run_baseline_command(args.names, update=args.update)
