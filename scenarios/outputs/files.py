"""File output that never leaves half a file, never replaces a device, never eats an input.

* ``-`` means standard output; a character device or a FIFO (``/dev/null``, ``/dev/stdout``,
  a named pipe) is opened and written directly; anything else is written to a temporary file
  beside the target and renamed onto it, so a failure leaves the old file untouched and no
  temporary file behind (the temporary files are registered with :mod:`antpath._cleanup`,
  which removes them on a signal too). A symbolic link at the target is never written
  through: the new file replaces the link itself (the file it named is left as it was); a
  link to a device or FIFO (``/dev/stdout``) is written in place where the caller allows
  that. Nothing is ever renamed onto a device, FIFO or socket.
* :func:`scenarios.outputs.checks.check_outputs` refuses, before any work, an output that is
  one of the run's inputs, the same file as another output, a folder, or in a folder that
  cannot be written.
* :func:`output_set` makes several outputs appear together: each is written under a temporary
  name beside its target, and all are renamed onto their targets only once every one is
  complete (a failure or a signal midway leaves none of them, and the older files untouched).
  An output to standard output, a device or a FIFO cannot be taken back: it is written once
  every file is complete and before any is renamed, so its failure leaves none of the files.
* A write that fails (disk full, read-only file system, permissions) raises ``OSError`` whose
  ``filename`` is the output as named (never its temporary file), see :func:`naming`.

Reading inputs is :func:`read_input` (re-exported from :mod:`antpath.inputs`).
"""

from __future__ import annotations

import errno
import json
import math
import os
import stat
import sys
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from antpath import _cleanup
from antpath.inputs import InputError, read_input, read_text_input
from antpath.scenarios.outputs.folders import discard_folder, place_folder, temporary_folder

__all__ = [
    "InputError",
    "OutputSet",
    "atomic_path",
    "is_stdout",
    "json_ready",
    "json_text",
    "naming",
    "output_set",
    "read_input",
    "read_text_input",
    "write_json",
    "write_text",
]


def is_stdout(target: str | Path | None) -> bool:
    """True for ``-`` (standard output)."""
    return target is not None and str(target) == "-"


@contextmanager
def naming(target: Path | str) -> Iterator[None]:
    """Re-raise an ``OSError`` of the block with ``target`` (as named, ``-``: standard output)
    as its file name.

    A failed write (``ENOSPC``, ``EROFS``, ``EACCES``) carries no file name, or that of the
    temporary file beside the target; the user gave the target. The error keeps its errno
    and so its class (``OSError(32, ...)`` is a ``BrokenPipeError``); one without an errno
    (a message of its own, e.g. :class:`~scenarios.outputs.recording.RecordingError`) is kept as is.
    """
    try:
        yield
    except OSError as exc:
        if exc.errno is None or exc.strerror is None:
            raise
        raise OSError(exc.errno, exc.strerror, str(target)) from exc


def _special(target: Path) -> bool:
    """True when ``target`` exists and is a character device or a FIFO (links followed)."""
    try:
        mode = os.stat(target).st_mode
    except (OSError, ValueError):
        return False
    return stat.S_ISCHR(mode) or stat.S_ISFIFO(mode)


def _renamable(target: Path) -> None:
    """Refuse (``OSError``) a ``target`` that exists and is neither a regular file nor a
    symbolic link: renaming onto a device, FIFO or socket would replace it (as root, even
    ``/dev/null``). A link is fine: the rename replaces the link, not what it names."""
    try:
        mode = os.lstat(target).st_mode
    except FileNotFoundError:
        return
    if not (stat.S_ISREG(mode) or stat.S_ISLNK(mode) or stat.S_ISDIR(mode)):  # a folder: EISDIR
        raise OSError(errno.EEXIST, "not a regular file; it is never replaced", str(target))


def _temporary_beside(target: Path) -> tuple[Path, Path]:
    """``(temporary file, final target)``: a new registered file beside ``target``.

    A symbolic link at ``target`` is not followed: the final target is the link itself, which
    the rename replaces (the file it names is never written). The temporary file has the
    usual permissions (``0666`` less the umask) and is registered with
    :mod:`antpath._cleanup`, so a signal removes it.
    """
    target = Path(target)
    _renamable(target)
    _cleanup.make_folder(target.parent)  # removed again if the command leaves it empty
    with _cleanup.signals_held():  # a signal between the two calls would leak the file
        fd, tmp_name = tempfile.mkstemp(
            prefix=f".{target.name[:40]}.", suffix=".tmp", dir=target.parent
        )
        _cleanup.register(tmp_name)
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; give the file the usual permissions
    except BaseException:
        _discard(tmp)
        raise
    return tmp, target


def _discard(tmp: Path) -> None:
    """Remove a temporary file (if it is still there) and forget it."""
    try:
        tmp.unlink()
    except FileNotFoundError:
        pass
    finally:
        _cleanup.unregister(tmp)


@contextmanager
def atomic_path(target: Path) -> Iterator[Path]:
    """Yield a temporary path next to ``target``; rename it onto ``target`` on success.

    A symbolic link at ``target`` is replaced by the new file (what it names is untouched).
    On any exception the temporary file is removed and the exception propagates, so no
    half-written output is ever left under the target's name.
    """
    with naming(target):
        tmp, final = _temporary_beside(Path(target))
        try:
            yield tmp
            os.replace(tmp, final)
        finally:
            _discard(tmp)


class OutputSet:
    """Outputs that appear together, or not at all (see :func:`output_set`).

    Regular files are written to temporary files beside their targets (:meth:`path`,
    :meth:`text`); standard output, character devices and FIFOs cannot be replaced atomically
    (nor what reached them taken back), so their texts are kept and written in place once
    every file is complete, before the files are renamed: a device that fails (a full disk
    behind it, a FIFO without a reader) leaves none of the files.
    """

    def __init__(self) -> None:
        self._files: list[tuple[Path, Path, Path]] = []  # (temporary, final, as named)
        self._special: list[tuple[Path | str, str]] = []
        self._folders: list[tuple[Path, Path, Path]] = []  # (holder, inside, final)
        #: The targets written by :meth:`commit`, as named.
        self.written: list[Path] = []

    def path(self, target: Path | str) -> Path:
        """A temporary file to write ``target``'s contents to (renamed onto it by
        :meth:`commit`); write it with :meth:`write` for errors that name ``target``."""
        with naming(target):
            tmp, final = _temporary_beside(Path(target))
        self._files.append((tmp, final, Path(target)))
        return tmp

    def write(self, target: Path | str, writer: Callable[[Path], object]) -> None:
        """Call ``writer(temporary file)`` for ``target``; an ``OSError`` names ``target``."""
        with naming(target):
            writer(self.path(target))

    def folder(self, target: Path, writer: Callable[[Path], object]) -> None:
        """Call ``writer(new folder path)`` for the folder ``target``, moved onto it (an older
        folder there replaced) by :meth:`commit` (:mod:`scenarios.outputs.folders`)."""
        with naming(target):
            holder, inside = temporary_folder(Path(target))
            self._folders.append((holder, inside, Path(target)))
            writer(inside)

    def text(self, target: Path | str, text: str) -> None:
        """Write ``text`` (UTF-8) to ``target``: ``-``, a device or FIFO at :meth:`commit`
        (before the renames), else to a temporary file now."""
        if is_stdout(target) or _special(Path(target)):
            self._special.append((target, text))
            return
        self.write(target, lambda tmp: tmp.write_text(text, encoding="utf-8"))

    def commit(self) -> list[Path]:
        """Write the in-place outputs, then rename every temporary file onto its target.

        Should an in-place output fail, no file is renamed (the error propagates; the
        temporary files are removed by :meth:`discard`). The renames run with the handled
        signals held, so a Ctrl-C cannot stop them midway.
        A target that is a folder (made after the checks before the work, or never checked)
        is refused before the first rename. Should a rename itself fail (it stays within one
        folder, so only a broken file system makes it fail), the files not yet renamed are
        removed and the error propagates.

        Returns
        -------
        list of pathlib.Path
            The targets as named, files first, in the order they were added.
        """
        for _, final, named in self._files:  # os.replace onto a folder fails: not midway
            if os.path.isdir(final):
                raise OSError(errno.EISDIR, os.strerror(errno.EISDIR), str(named))
            with naming(named):
                _renamable(final)  # a device or FIFO made there since: never replaced
        special = [write_text(target, text) for target, text in self._special]
        self._special = []
        with _cleanup.signals_held():
            while self._folders:
                holder, inside, final = self._folders[0]
                with naming(final):
                    place_folder(holder, inside, final)
                self.written.append(final)
                self._folders.pop(0)
            while self._files:
                tmp, final, named = self._files[0]
                with naming(named):
                    os.replace(tmp, final)
                _cleanup.unregister(tmp)
                self.written.append(named)
                self._files.pop(0)
        self.written += special
        _cleanup.state["complete"] = True  # a signal now: the outputs are complete, it says
        return list(self.written)

    def discard(self) -> None:
        """Remove every temporary file not yet renamed (nothing reaches a target)."""
        for tmp, _, _ in self._files:
            _discard(tmp)
        for holder, _, _ in self._folders:
            discard_folder(holder)
        self._files, self._folders = [], []
        self._special = []


@contextmanager
def output_set() -> Iterator[OutputSet]:
    """An :class:`OutputSet` whose outputs are all committed when the block succeeds.

    On any exception (a failed write, ``KeyboardInterrupt``) every temporary file is removed
    and no target is touched; the exception propagates.
    """
    outputs = OutputSet()
    try:
        yield outputs
        outputs.commit()
    finally:
        outputs.discard()  # nothing left after a commit


def _write_special(target: Path, data: bytes) -> None:
    """Write to a character device or FIFO in place (a FIFO needs a reader already)."""
    try:
        fd = os.open(target, os.O_WRONLY | os.O_NONBLOCK)
    except OSError as exc:
        if exc.errno == 6:  # ENXIO: a FIFO without a reader
            raise OSError(exc.errno, "no process is reading this FIFO", str(target)) from None
        raise
    try:
        os.set_blocking(fd, True)
        view = memoryview(data)
        while view:
            view = view[os.write(fd, view) :]
    finally:
        os.close(fd)


def write_text(target: Path | str, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``-``, a device or FIFO, or atomically to a file; returns it."""
    if is_stdout(target):
        with naming(target):
            sys.stdout.write(text)
            sys.stdout.flush()
        return Path("-")
    target = Path(target)
    if _special(target):
        with naming(target):
            _write_special(target, text.encode("utf-8"))
        return target
    with atomic_path(target) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return target


def json_ready(data: Any) -> Any:
    """``data`` with every non-finite float (inf, nan) replaced by None (JSON null).

    JSON has no infinity: a figure that is infinite or undefined (the clearance to threat posts
    on a map without any, the cost of a missing path) is written as null. A numpy scalar
    becomes the Python number it holds (``json`` refuses ``numpy.int64``).
    """
    if type(data).__module__ == "numpy" and getattr(data, "shape", None) == ():
        data = data.item()  # a numpy scalar (checked without importing numpy: light start)
    if isinstance(data, float):
        return data if math.isfinite(data) else None
    if isinstance(data, dict):
        return {k: json_ready(v) for k, v in data.items()}
    if isinstance(data, list | tuple):
        return [json_ready(v) for v in data]
    return data


def json_text(data: Any) -> str:
    """``data`` as the indented JSON text :func:`write_json` writes (non-finite floats null)."""
    return json.dumps(json_ready(data), indent=2, allow_nan=False) + "\n"


def write_json(target: Path | str, data: Any) -> Path:
    """Write ``data`` as indented JSON (non-finite floats as null) with :func:`write_text`."""
    return write_text(target, json_text(data))
