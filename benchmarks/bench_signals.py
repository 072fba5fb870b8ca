"""Ctrl-C at spread moments of ``antpath plan paper_table1``: how many trials end cleanly.

Trial ``i`` of ``N`` sends the signal ``0.05 + 2.5 i / N`` seconds after the start, which
covers the imports, numba's kernel-cache load and the planning itself. A trial is clean when
the exit code is 130 / 143 / 129, stderr has at most one line and no traceback.

    python benchmarks/bench_signals.py [N] [SIGINT|SIGTERM|SIGHUP]   # default 45 SIGINT
"""

from __future__ import annotations

import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path


def main() -> int:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 45
    sig = getattr(signal, sys.argv[2]) if len(sys.argv) > 2 else signal.SIGINT
    exe = shutil.which("antpath") or str(Path(sys.executable).parent / "antpath")
    outcomes: dict[str, int] = {}
    for i in range(n):
        child = subprocess.Popen(
            [exe, "plan", "paper_table1"],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
        )
        time.sleep(0.05 + 2.5 * i / n)
        child.send_signal(sig)
        try:
            _, err = child.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            child.kill()
            _, err = child.communicate()
            kind = "hang"
        else:
            lines = err.strip().splitlines()
            if child.returncode == 0:
                kind = "finished before the signal"
            elif child.returncode in (130, 143, 129) and "Traceback" not in err and len(lines) <= 1:
                kind = "clean"
            elif "Traceback" in err:
                kind = "traceback: " + (lines[-1][:60] if lines else "")
            else:
                kind = f"exit {child.returncode}"
        outcomes[kind] = outcomes.get(kind, 0) + 1
    signalled = n - outcomes.get("finished before the signal", 0)
    print(f"{signal.Signals(sig).name}, {n} trials: {outcomes}")
    print(f"clean: {outcomes.get('clean', 0)} of {signalled} signalled runs")
    return 0 if outcomes.get("clean", 0) == signalled else 1


if __name__ == "__main__":
    sys.exit(main())
