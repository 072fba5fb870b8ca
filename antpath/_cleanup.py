"""Temporary files removed on every exit, and signals that end a run cleanly.

Only the standard library is imported, so the ``antpath`` command installs the handlers
(:func:`install_signal_handlers`) before numpy, numba or rerun are loaded: a Ctrl-C at any
moment, even while an import or numba's kernel cache is loading, ends the process with one
line and the conventional exit code (SIGINT 130, SIGTERM 143, SIGHUP 129), after removing
every temporary output file registered here. The handler exits with ``os._exit``: no
exception is unwound through numba, LLVM or rerun, which is what used to turn a Ctrl-C into a
``SystemError`` or a segmentation fault.

A short critical section (:func:`signals_held`: create and register a file, the renames of an
output set, rerun creating its file by name) is never cut: a signal that arrives inside one
ends the process when the last open section ends. Blocking the signals in the thread is not
enough: the process has other threads (rerun's, numba's), the kernel gives the signal to one
of them, and Python runs the handler in the main thread all the same.
"""

from __future__ import annotations

import atexit
import os
import shutil
import signal
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager

from antpath._exits import SIGNALS

_TEMPS: set[str] = set()
#: Folders this process created (outermost first): removed again, when still empty, at the end
#: of the command and on a signal (:func:`make_folder`, :func:`remove_empty_folders`).
_FOLDERS: list[str] = []
#: Files kept on purpose on a signal (the sweep's journal), with what they are for.
_KEPT: list[tuple[str, str]] = []
#: Set when a writer thread could not be stopped (rerun stuck on a full disk): the command
#: then ends with ``os._exit`` so that no exit hook waits on that thread.
#: ``complete`` is set once the command's output set is committed (a signal's line then says
#: the outputs are complete); ``finished`` holds the command's exit code once it has returned
#: (a signal then ends the process with that code, see :func:`finished`).
state: dict[str, object] = {"hard_exit": False, "complete": False, "finished": None}
#: How many :func:`signals_held` sections are open (any thread), and the signal that came
#: during them.
_held = [0]
_pending: list[int] = []
_held_lock = threading.Lock()


def register(path: str | os.PathLike[str]) -> None:
    """Remember a temporary file to remove on exit or on a signal."""
    _TEMPS.add(os.fspath(path))


def unregister(path: str | os.PathLike[str]) -> None:
    """Forget a temporary file (renamed into place, or removed)."""
    _TEMPS.discard(os.fspath(path))


def remove_all() -> None:
    """Remove every registered temporary file that still exists, then the empty folders."""
    for name in list(_TEMPS):
        try:
            if os.path.isdir(name) and not os.path.islink(name):  # a folder output's holder
                shutil.rmtree(name, ignore_errors=True)
            else:
                os.unlink(name)
        except OSError:
            pass
        _TEMPS.discard(name)
    remove_empty_folders()


def make_folder(path: str | os.PathLike[str]) -> None:
    """Create folder ``path`` and its missing parents, remembering each one created here.

    A folder that existed before is never remembered, so :func:`remove_empty_folders` cannot
    remove it. Raises ``OSError`` as :meth:`pathlib.Path.mkdir` does (a file in the way).
    """
    missing, p = [], os.path.abspath(path)
    while not os.path.isdir(p) and os.path.dirname(p) != p:
        missing.append(p)
        p = os.path.dirname(p)
    for p in reversed(missing):
        with signals_held():  # a signal between the two calls would leak the folder
            try:
                os.mkdir(p)
            except FileExistsError:
                if os.path.isdir(p):
                    continue  # made meanwhile by someone else: not ours to remove
                raise
            _FOLDERS.append(p)


def remove_empty_folders() -> None:
    """Remove the folders :func:`make_folder` created that are still empty (innermost first);
    a folder with anything in it is kept."""
    while _FOLDERS:
        try:
            os.rmdir(_FOLDERS.pop())
        except OSError:
            pass


def keep(path: str | os.PathLike[str], why: str) -> None:
    """Name a file a signal leaves on purpose (``why``: what it is for) in the signal's line."""
    if (os.fspath(path), why) not in _KEPT:
        _KEPT.append((os.fspath(path), why))


def registered() -> frozenset[str]:
    """The temporary files currently registered."""
    return frozenset(_TEMPS)


@contextmanager
def signals_held() -> Iterator[None]:
    """Defer the handled signals for a short critical section (e.g. create + register).

    Works from any thread and nested: a signal that arrives meanwhile is acted on (files
    removed, process ended) when the last open section ends; a second one acts at once.
    """
    sigs = {getattr(signal, name) for name in SIGNALS if hasattr(signal, name)}
    with _held_lock:
        _held[0] += 1
    masked = hasattr(signal, "pthread_sigmask")  # not on Windows
    old = signal.pthread_sigmask(signal.SIG_BLOCK, sigs) if masked else None
    try:
        yield
    finally:
        if old is not None:
            signal.pthread_sigmask(signal.SIG_SETMASK, old)
        with _held_lock:
            _held[0] -= 1
            pending = _pending[:1] if _held[0] == 0 else []
        if pending:
            _end(pending[0])


def _on_signal(signum: int, frame: object) -> None:
    if _held[0] and not _pending:  # in a critical section: acted on at its end
        _pending.append(signum)
        return
    _end(signum)


def _end(signum: int) -> None:
    """Remove the temporary files, say why on stderr and exit with 128 + ``signum``."""
    name = signal.Signals(signum).name
    code, word = SIGNALS.get(name, (128 + signum, "stopped"))
    remove_all()
    try:
        sys.stdout.flush()
    except Exception:  # a closed or broken stdout must not hide the exit
        pass
    if state["finished"] is not None:  # the command had ended: it ends as it would have
        os._exit(int(state["finished"]))  # type: ignore[call-overload]
    if state["complete"]:
        what = " after writing every output; they are complete"
    else:
        what = "; no partial output left"
        kept = [(p, why) for p, why in _KEPT if os.path.exists(p)]
        what += "".join(f"; {p} is kept ({why})" for p, why in kept)
    try:
        os.write(2, f"\nantpath: {word} ({name}){what}\n".encode())
    except OSError:
        pass
    os._exit(code)


def finished(code: int) -> None:
    """The command has returned ``code``: a signal from now on ends the process with it.

    Only the interpreter's teardown is left (its outputs are written, its lines printed). Python
    gives the default action back to the signals before it tears the modules down (rerun's
    recording streams, numba): :func:`_ignore_when_finished` ignores them then, so a late
    Ctrl-C cannot turn a finished command into a silent exit 130.
    """
    state["finished"] = code


def _ignore_when_finished() -> None:
    """At exit (the last exit hook), ignore the handled signals once the command finished."""
    if state["finished"] is None:
        return
    for name in SIGNALS:
        if hasattr(signal, name):
            signal.signal(getattr(signal, name), signal.SIG_IGN)


def install_signal_handlers() -> None:
    """Handle SIGINT, SIGTERM and SIGHUP as above; ignore SIGXFSZ.

    With SIGXFSZ ignored, a write beyond ``ulimit -f`` fails with ``EFBIG`` (reported as an
    error) instead of killing the process with a core dump. Installed first, the exit hook
    :func:`_ignore_when_finished` runs last.
    """
    atexit.register(_ignore_when_finished)
    for name in SIGNALS:
        if hasattr(signal, name):
            signal.signal(getattr(signal, name), _on_signal)
    if hasattr(signal, "SIGXFSZ"):
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
