"""The journal of a sweep: finished task results, one JSON object per line.

Each result is appended (and flushed) as it arrives, so an interrupted sweep, or one whose
Dask cluster was lost, resumes where it stopped (:func:`scenarios.sweep.execute.execute`).
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from antpath.scenarios.errors import ScenarioError
from antpath.scenarios.outputs.files import naming


class Journal:
    """Finished task results, one JSON object per line, appended as they arrive.

    Parameters
    ----------
    path : pathlib.Path
        The journal file (created on the first append).
    """

    def __init__(self, path: Path) -> None:
        self.path = Path(path)

    def check(self) -> bool:
        """True when the journal exists as a regular file, False when it does not exist.

        Raises
        ------
        ScenarioError
            It is a symbolic link (it is appended to, never through a link), a folder, a
            FIFO or a device.
        """
        if self.path.is_symlink():  # appended to: never through a link to another file
            raise ScenarioError(
                "--out", "", f"{self.path}: the sweep journal is a symbolic link; remove it "
                "(the journal is appended to, and never through a link)",
            )  # fmt: skip
        if not self.path.is_file():
            if os.path.lexists(self.path):  # appended to after each task: refused before any
                raise ScenarioError(
                    "--out", "", f"{self.path}: the sweep journal is not a regular file; "
                    "remove it (a folder, FIFO, device or broken link)",
                )  # fmt: skip
            return False
        return True

    def read(self) -> dict[str, dict[str, Any]]:
        """Results by task key; a line cut short by an interruption, or otherwise not JSON
        (not even UTF-8: the journal is ASCII), is ignored (:meth:`check` first)."""
        out: dict[str, dict[str, Any]] = {}
        if not self.check():
            return out
        with self.path.open("rb") as fh:
            for line in fh:
                try:
                    row = json.loads(line)
                except ValueError:  # JSONDecodeError, UnicodeDecodeError
                    continue
                if isinstance(row, dict) and isinstance(row.get("key"), str):
                    out[row.pop("key")] = row
        return out

    def append(self, rows: Sequence[tuple[str, dict[str, Any]]]) -> None:
        """Append ``(key, result)`` pairs and flush them to the file."""
        if not rows:
            return
        text = "".join(json.dumps({"key": k, **r}, allow_nan=False) + "\n" for k, r in rows)
        flags = os.O_RDWR | os.O_APPEND | os.O_CREAT | getattr(os, "O_NOFOLLOW", 0)
        with naming(self.path), os.fdopen(os.open(self.path, flags, 0o666), "a+b") as fh:
            if fh.tell() > 0:  # end a line an interruption cut short, so this one stays whole
                fh.seek(-1, os.SEEK_END)
                if fh.read(1) != b"\n":
                    text = "\n" + text
            fh.write(text.encode("utf-8"))
            fh.flush()
