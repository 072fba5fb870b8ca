"""The ``antpath`` console script: signal handlers first, then the (heavy) command line."""

from __future__ import annotations

import _signal  # the C module: already loaded, unlike `signal` (enum) and `threading`
import os
import sys

from antpath._exits import SIGNALS

#: Signals handled before :mod:`antpath._cleanup` is imported: number -> (exit code, line).
_EARLY = {
    getattr(_signal, name): (code, f"\nantpath: {word} ({name}); no partial output left\n")
    for name, (code, word) in SIGNALS.items()
    if hasattr(_signal, name)
}


def _early_signal(signum: int, frame: object) -> None:
    """A signal while the real handlers are being imported: nothing is written yet, so say
    so in the same line :mod:`antpath._cleanup` would and exit with 128 + ``signum``."""
    code, line = _EARLY[signum]
    try:
        os.write(2, line.encode())
    except OSError:
        pass
    os._exit(code)


def main() -> int:
    """Install the signal handlers before any heavy import, then run the command.

    The builtin ``_signal`` module (loaded with the interpreter) takes the signals first:
    importing ``signal`` and ``threading`` for the real handlers takes tens of milliseconds on
    a loaded machine, and a Ctrl-C then was a ``KeyboardInterrupt`` traceback.
    """
    for signum in _EARLY:
        _signal.signal(signum, _early_signal)
    from antpath import _cleanup, _startup

    _cleanup.install_signal_handlers()
    # rerun's Rust log lines (e.g. three for one failed write) would bury the one-line error
    # antpath prints itself after checking the file; RUST_LOG set by the user still wins
    os.environ.setdefault("RUST_LOG", "off")
    from antpath.scenarios.cli.main import main as cli_main

    _startup.state.update(console=True, exit_now=False)
    code = cli_main()
    _cleanup.finished(code)  # a signal from now on ends the process with this code
    if _startup.state["exit_now"] and not _cleanup.state["hard_exit"]:
        _startup.exit_now(code)  # `antpath plan`: its output is written, skip the teardown
    if _cleanup.state["hard_exit"]:  # a rerun writer thread is stuck: no exit hook may wait
        _cleanup.remove_all()
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except Exception:
                pass
        os._exit(code)
    return code
