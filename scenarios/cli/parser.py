"""The ``antpath`` argument parser: the commands, their options and the exit-code epilog.

Only light modules are imported here: ``antpath --help`` must not pay for numpy or numba.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from antpath.scenarios.errors import (
    EXIT_BAD_INPUT,
    EXIT_CONTACT,
    EXIT_NO_PATH,
    EXIT_NOT_REACHED,
    EXIT_REGRESSION,
)

_EXIT_CODES = (
    (0, "success"),
    (1, "an output could not be written (disk full, permissions)"),
    (EXIT_BAD_INPUT, "bad input: one line names the file, the key and what is allowed"),
    (EXIT_NO_PATH, "no path found (plan, run; figures: Fig. 3 not drawn)"),
    (EXIT_REGRESSION, "a regression baseline failed (baseline)"),
    (EXIT_NOT_REACHED, "the goal was not reached in the time allowed (run; outputs written)"),
    (EXIT_CONTACT, "the robot touched a wall, a blocked cell or a post (run; outputs written)"),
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
        help=f"{what}, e.g. --set planner.ants=64; repeat --set for each key",
    )


def _add_out(p: argparse.ArgumentParser, default: str) -> None:
    p.add_argument(
        "--out",
        type=Path,
        default=Path(default),
        metavar="DIR",
        help=f"output folder (default: {default})",
    )


def _add_json(p: argparse.ArgumentParser, text: str) -> None:
    p.add_argument("--json", type=Path, default=None, metavar="PATH", help=text)


def _add_scenario_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", help="scenario file or bundled name (see 'antpath list')")
    p.add_argument("--seed", type=int, default=None, help="override the scenario's seed")
    _add_set(p)


def _add_run_options(p: argparse.ArgumentParser) -> None:
    """The options of ``antpath run``: outputs, the recording and the ROS 2 bag."""
    _add_scenario_args(p)
    _add_out(p, "recordings")
    _add_json(p, "also write the JSON summary here ('-': stdout)")
    p.add_argument("--no-record", action="store_true", help="do not write the .rrd recording")
    p.add_argument(
        "--bag",
        nargs="?",
        const="",
        default=None,
        metavar="DIR",
        help="also write the run as a ROS 2 bag folder (default DIR: <out>/<name>_bag)",
    )
    p.add_argument(
        "--bag-storage",
        choices=("mcap", "sqlite3"),
        default="mcap",
        help="storage of the bag (default mcap)",
    )


def _add_track_options(p: argparse.ArgumentParser) -> None:
    """The options of ``antpath track``: the bag's topics, the figures' settings, the outputs."""
    p.add_argument("bag", type=Path, help="bag folder (or its .mcap / .db3 file)")
    p.add_argument(
        "--pose-topic",
        default="/odom",
        help="Odometry, PoseStamped or PoseWithCovarianceStamped (default /odom)",
    )
    p.add_argument(
        "--plan-topic",
        default="/plan",
        help="nav_msgs/Path followed; each pose uses the last path before it "
        "(default /plan; antpath's own bags: /reference is what the robot followed)",
    )
    p.add_argument(
        "--map-topic",
        default=None,
        help="nav_msgs/OccupancyGrid the poses must lie in (default /map if present)",
    )
    p.add_argument(
        "--lookahead",
        type=float,
        default=None,
        metavar="M",
        help="corner reach for the steady-state error (default: the bag's, else "
        "the controller's default)",
    )
    p.add_argument(
        "--cruise",
        type=float,
        default=None,
        metavar="M/S",
        help="cruise speed, for the speed deviation (default: the bag's)",
    )
    p.add_argument(
        "--goal-tolerance",
        type=float,
        default=None,
        metavar="M",
        help="goal reached within this distance of the path's end (default: the "
        "bag's goal stamp, else 0.25 m)",
    )
    _add_json(p, "write the figures as JSON ('-': stdout)")
    p.add_argument(
        "--csv",
        type=Path,
        default=None,
        metavar="PATH",
        help="write the measured poses and their cross-track error as CSV",
    )
    p.add_argument(
        "--plot",
        type=Path,
        default=None,
        metavar="FILE.png",
        help="draw the map, the paths and the poses (PNG)",
    )


def _add_plot_options(p: argparse.ArgumentParser) -> None:
    """The options of ``antpath plot``: the scenario, a run's trajectory, the image."""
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


def _add_figures_options(p: argparse.ArgumentParser) -> None:
    """The options of ``antpath figures``: the scenario, the output folder, the seeds."""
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


def _add_sweep_options(p: argparse.ArgumentParser) -> None:
    """The options of ``antpath sweep``: the scenarios, the grid, the seeds, the scheduler."""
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


def build_parser() -> argparse.ArgumentParser:
    """The ``antpath`` parser: its commands in the order ``antpath --help`` lists them.

    Returns
    -------
    argparse.ArgumentParser
        The parser; the chosen command is ``args.command``.
    """
    from antpath._version import __version__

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
    _add_json(p, "write the plan as JSON ('-' = stdout)")

    _add_run_options(
        sub.add_parser("run", help="plan, simulate headless, write recording and JSON")
    )

    _add_track_options(
        sub.add_parser(
            "track",
            help="measure the tracking of a recorded run (ROS 2 bag): the table of 'antpath run'",
        )
    )

    p = sub.add_parser("tune", help="print the wheel-PI design and its measured step response")
    p.add_argument("scenario", help="scenario file or bundled name")
    _add_set(p, "override one scenario key")

    _add_plot_options(
        sub.add_parser("plot", help="draw a scenario's map, threat field, plan and optimum (PNG)")
    )

    _add_figures_options(sub.add_parser("figures", help="write the paper's figures as PNG files"))

    _add_sweep_options(
        sub.add_parser(
            "sweep",
            help="run every combination of settings and seeds as a task (in-process or on Dask)",
            description="Plan (with --run: plan and drive) every combination of the --grid values "
            "and seeds; write DIR/results.parquet (one row per task), summary.md / summary.csv and "
            "one figure per swept key. Run the same command again to resume an interrupted sweep.",
        )
    )

    p = sub.add_parser("baseline", help="check (or --update) the tracking-regression baselines")
    p.add_argument("--update", action="store_true", help="rewrite the baselines on purpose")
    p.add_argument("names", nargs="*", help="bundled scenarios (default: all)")
    return ap
