"""The ``antpath`` command line.

Exit codes (also in ``antpath --help``): 0 success, 1 an output could not be written, 2 bad
input (one line naming file and key), 3 no path found, 4 a regression check failed, 130 / 143
/ 129 interrupted by SIGINT / SIGTERM / SIGHUP (see :mod:`antpath._cleanup`).
"""

from __future__ import annotations

import argparse
import importlib
import os
import re
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from antpath import _cleanup  # standard library only

# Only light modules at the top: `antpath --help` and `antpath list` must not pay for numpy,
# numba, pymunk, python-control or rerun; each command imports what it needs when it runs,
# and its module (cli/single.py, cli/batch.py, cli/track.py) when chosen (some 30 ms of --help).
from antpath.scenarios.cli.parser import EPILOG, build_parser
from antpath.scenarios.errors import EXIT_BAD_INPUT, ScenarioError, from_override, safe_text

__all__ = ["COMMANDS", "EPILOG", "main"]

#: The parser under its old name (tests and tools call it).
_parser = build_parser


def _load_kernels(*args: Any, **kwargs: Any) -> None:
    """:func:`antpath.scenarios.cli.common.load_kernels` (its old name, for tests and tools)."""
    from antpath.scenarios.cli.common import load_kernels

    load_kernels(*args, **kwargs)


def _cmd_list(args: argparse.Namespace) -> int:
    from antpath.scenarios.config.catalog import bundled_descriptions
    from antpath.scenarios.report.tables import table

    print(table(bundled_descriptions(), ("scenario", "description")))
    return 0


def _cmd_warmup(args: argparse.Namespace) -> int:
    from antpath.scenarios.loop.warmup import warm_up

    print("compiling the numba kernels (cached for later runs) ...", flush=True)
    times = warm_up()
    print(", ".join(f"{k} {v:.1f} s" for k, v in times.items()))
    return 0


def _write_failure(exc: OSError) -> str:
    """The one line for a failed write: the file and why
    (:func:`scenarios.outputs.files.naming`)."""
    from antpath.scenarios.cli.common import display

    if exc.filename is not None and exc.strerror is not None:
        where = display(Path(exc.filename))
        return safe_text(f"cannot write {where}: {exc.strerror} (errno {exc.errno})")
    return f"cannot write output: {safe_text(str(exc))}"


def _in(module: str, name: str) -> Any:
    """The command ``name`` of ``antpath.scenarios.<module>``, imported when it runs."""

    def command(args: argparse.Namespace) -> int:
        return getattr(importlib.import_module(f"antpath.scenarios.cli.{module}"), name)(args)

    command.__name__ = name
    return command


COMMANDS = {
    "list": _cmd_list,
    "warmup": _cmd_warmup,
    "plan": _in("single", "cmd_plan"),
    "run": _in("single", "cmd_run"),
    "tune": _in("single", "cmd_tune"),
    "plot": _in("single", "cmd_plot"),
    "track": _in("track", "cmd_track"),
    "figures": _in("batch", "cmd_figures"),
    "baseline": _in("batch", "cmd_baseline"),
    "sweep": _in("batch", "cmd_sweep"),
}


#: Commands whose positional argument is a list, and its attribute: its items may come before,
#: between and after the options (``antpath sweep a --seeds 2 b``), as one argument may.
_LISTS = {"sweep": "scenarios", "baseline": "names"}


#: A left-over argument that looks like an override (``planner.ants=4``).
_SETTING = re.compile(r"^[A-Za-z_][\w.\[\]-]*=")


def _parse(argv: Sequence[str] | None) -> argparse.Namespace:
    """The parsed command line; a list argument's items may stand among the options.

    argparse takes a list positional in one run, so the items after an option are left over
    (``unrecognized arguments``); they are appended to the list here. Anything else left
    over (an unknown option) is refused as argparse refuses it: usage, one line, exit 2.
    """
    ap = build_parser()
    args, extra = ap.parse_known_args(argv)
    settings = [e for e in extra if _SETTING.match(e) and not os.path.lexists(e)]
    if settings and hasattr(args, "overrides"):  # `--set a=1 b=2`: --set takes one KEY=VALUE
        again = " ".join(f"--set {e}" for e in settings)
        ap.error(f"unrecognized arguments: {' '.join(extra)} (one KEY=VALUE per --set: {again})")
    listed = _LISTS.get(args.command)
    if listed is not None and extra and not any(e.startswith("-") for e in extra):
        getattr(args, listed).extend(extra)
        extra = []
    if extra:
        ap.error(f"unrecognized arguments: {' '.join(extra)}")
    return args


def _quiet_stderr() -> None:
    """``antpath plan X 2>&-``: messages go nowhere, the exit codes stay (2 for bad input).

    Python leaves ``sys.stderr`` None when descriptor 2 is closed: ``print(file=None)`` then
    wrote the error line to standard output and the first ``sys.stderr.flush()`` was an
    AttributeError (exit 1). Descriptor 2 is held by the null device, so no output file
    opened later becomes descriptor 2 (where rerun's or numba's own stderr lines would land).
    """
    try:
        os.fstat(2)
    except OSError:  # closed: the next descriptor opened would be 2
        fd = os.open(os.devnull, os.O_WRONLY)
        if fd != 2:
            os.dup2(fd, 2)
            os.close(fd)
        sys.stderr = open(2, "w", closefd=False)
    else:  # descriptor 2 is open but sys.stderr was set to None in-process
        sys.stderr = open(os.devnull, "w")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``antpath`` command; returns the exit code."""
    if sys.stderr is None:
        _quiet_stderr()
    args = _parse(argv)
    if sys.stdout is None:  # `antpath plan X >&-`: the report (or --json -) has nowhere to go
        print("antpath: error: cannot write standard output: it is closed", file=sys.stderr)
        return 1
    _cleanup.state["complete"] = False  # set when this command's outputs are committed
    try:
        return _run(args)
    finally:  # a folder the command created and left empty (a failure, no path) goes again
        _cleanup.remove_empty_folders()


def _run(args: argparse.Namespace) -> int:
    """Run the command; an error becomes one line on stderr and its exit code."""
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
