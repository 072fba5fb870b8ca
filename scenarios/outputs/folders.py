"""Folder outputs (a ROS 2 bag is a folder) that appear whole or not at all.

A folder output is written under a temporary folder beside its target
(:func:`temporary_folder`) and moved onto the target by :func:`place_folder` with the other
outputs of its set (:class:`scenarios.outputs.files.OutputSet`); an older folder of the same name is
moved aside first and removed once the new one is in place. :func:`check_folder_output`
refuses, before any work, a target that is a file, or an existing folder that is not an
earlier output of the same kind (it would be deleted).
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

from antpath import _cleanup
from antpath.scenarios.errors import ScenarioError


def check_folder(path: Path, option: str) -> None:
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


def check_folder_output(path: Path, option: str, marker: str) -> None:
    """Refuse an unusable output folder ``path`` before any work; nothing is created.

    Parameters
    ----------
    path : pathlib.Path
        The folder to write.
    option : str
        The option that named it, for the message.
    marker : str
        A file every earlier output of this kind holds (``metadata.yaml`` for a bag): an
        existing folder without it (and not empty) is refused rather than replaced.
    """
    check_folder(path, option)  # not a file, and its place writable
    if path.is_dir() and any(path.iterdir()) and not (path / marker).is_file():
        raise ScenarioError(
            option,
            "",
            f"{path} is a folder without {marker}, not an earlier output; give a new folder name",
        )


def temporary_folder(target: Path) -> tuple[Path, Path]:
    """``(holder, inside)``: a new registered folder beside ``target`` and the path inside it
    (not yet existing, named as ``target``) where the output is to be written."""
    _cleanup.make_folder(target.parent)
    with _cleanup.signals_held():
        holder = tempfile.mkdtemp(prefix=f".{target.name[:40]}.", suffix=".tmp", dir=target.parent)
        _cleanup.register(holder)
    return Path(holder), Path(holder) / target.name


def place_folder(holder: Path, inside: Path, final: Path) -> None:
    """Move the written folder ``inside`` onto ``final`` (an older one there is replaced);
    call with the handled signals held."""
    if os.path.lexists(final) and not final.is_dir():
        raise FileExistsError(17, "a file is in the way", str(final))
    if final.is_dir():
        os.replace(final, holder / ".replaced")
    os.replace(inside, final)
    discard_folder(holder)


def discard_folder(holder: Path) -> None:
    """Remove a temporary folder (and what is in it) and forget it."""
    shutil.rmtree(holder, ignore_errors=True)
    _cleanup.unregister(holder)
