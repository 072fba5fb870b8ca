"""The ``antpath`` console script: signal handlers first, then the (heavy) command line."""

from __future__ import annotations

import os
import sys


def main() -> int:
    """Install the signal handlers before any heavy import, then run the command."""
    from antpath import _cleanup, _startup

    _cleanup.install_signal_handlers()
    # rerun's Rust log lines (e.g. three for one failed write) would bury the one-line error
    # antpath prints itself after checking the file; RUST_LOG set by the user still wins
    os.environ.setdefault("RUST_LOG", "off")
    from antpath.scenarios.cli import main as cli_main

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
