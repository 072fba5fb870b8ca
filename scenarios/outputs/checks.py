"""The outputs of a command checked before any work: nothing is created, and a bad one is
refused with a :class:`~antpath.scenarios.errors.ScenarioError` naming its option.

:func:`check_outputs` refuses an output that is one of the run's inputs, the same file as
another output, a folder, something other than a regular file (``-``, a character device or
a FIFO only where the caller allows them: :mod:`scenarios.outputs.files` writes those in
place), or in a folder that cannot be written.
"""

from __future__ import annotations

import os
import stat
from collections.abc import Sequence
from pathlib import Path

from antpath.scenarios.errors import ScenarioError
from antpath.scenarios.outputs.files import is_stdout

__all__ = ["check_outputs"]


def _same(a: Path, b: Path) -> bool:
    try:
        return os.path.samefile(a, b)
    except (OSError, ValueError):
        return os.path.realpath(a) == os.path.realpath(b)


def _writable_place(path: Path, option: str) -> None:
    """Refuse a path whose nearest existing ancestor is not a writable folder."""
    parent = path.parent
    while not parent.exists():
        if parent == parent.parent:
            break
        parent = parent.parent
    if not parent.is_dir():
        raise ScenarioError(option, "", f"{parent} is a file, so {path} cannot be created")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ScenarioError(option, "", f"cannot write to {parent} (permission denied)")


def check_outputs(
    outputs: Sequence[tuple[str, Path | str, bool]], inputs: Sequence[tuple[str, Path]]
) -> None:
    """Refuse unusable outputs before any work; nothing is created.

    Parameters
    ----------
    outputs : sequence of (option, path, special_ok)
        Each output with the option that named it; ``special_ok`` allows ``-``, a character
        device or a FIFO (written in place), else the output must be a regular file.
    inputs : sequence of (what, path)
        The run's input files (scenario, map), which no output may be.

    Raises
    ------
    ScenarioError
        Naming the option, the path and what is wrong.
    """
    seen: list[tuple[str, Path]] = []
    for option, raw, special_ok in outputs:
        if is_stdout(raw):
            if not special_ok:
                raise ScenarioError(option, "", "cannot be '-' (standard output)")
            continue
        path = Path(raw)
        if path.is_dir():
            raise ScenarioError(option, "", f"{path} is a folder; give a file name")
        if path.exists():
            mode = os.stat(path).st_mode
            if stat.S_ISCHR(mode) or stat.S_ISFIFO(mode):
                if not special_ok:
                    raise ScenarioError(option, "", f"{path} is a device or FIFO, not a file")
                continue  # written in place; several outputs may share /dev/null
            if not stat.S_ISREG(mode):
                raise ScenarioError(option, "", f"{path} is not a regular file")
            for what, source in inputs:
                if _same(path, source):
                    raise ScenarioError(
                        option, "", f"{path} is this run's {what}; it would be overwritten"
                    )
        for other_option, other in seen:
            if os.path.realpath(path) == os.path.realpath(other) or (
                path.exists() and _same(path, other)
            ):
                raise ScenarioError(
                    option, "", f"{path} is also the output of {other_option} of this run"
                )
        _writable_place(path, option)
        seen.append((option, path))
