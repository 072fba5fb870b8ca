"""Per-kernel compile and load cost of one ``antpath`` command, measured in-process.

Every ``Dispatcher.compile`` call (numba's entry for one kernel and one type signature, also
when a kernel is typed as the callee of another) is timed, wall and CPU, and its own time is
the time without the kernels compiled inside it. A call answered from the kernel cache
counts as a load. Printed: one row per kernel and signature, sorted by own CPU time, and the
totals. Use an empty cache folder to see compile costs, a filled one to see load costs::

    NUMBA_CACHE_DIR=$(mktemp -d) python benchmarks/kernel_costs.py plan paper_table1
    python benchmarks/kernel_costs.py --json costs.json run paper_table1 --no-record

The command's own arguments follow this script's options (``--out`` is added for ``run``).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any


@dataclass
class Row:
    """One kernel and signature: ``kind`` is ``compile`` or ``load``; times in seconds;
    ``parent`` the kernel whose compile asked for it, ``owner`` the nearest antpath one."""

    kernel: str
    signature: str
    kind: str
    wall_s: float
    cpu_s: float
    own_wall_s: float
    own_cpu_s: float
    parent: str
    owner: str


def _short(args: Any) -> str:
    text = ", ".join(str(a) for a in args)
    return text if len(text) <= 90 else text[:87] + "..."


def instrument() -> list[Row]:
    """Wrap ``numba``'s ``Dispatcher.compile``; returns the list the rows are appended to."""
    from numba.core import dispatcher, sigutils

    rows: list[Row] = []
    stack: list[list[float]] = []  # [child wall, child cpu] of the calls in progress
    names: list[str] = []  # their kernels
    original = dispatcher.Dispatcher.compile

    def timed(self: Any, sig: Any) -> Any:
        args, _ = sigutils.normalize_signature(sig)
        if tuple(args) in self.overloads:
            return original(self, sig)
        hits = sum(self._cache_hits.values())
        name = f"{self.py_func.__module__.removeprefix('antpath.')}.{self.py_func.__name__}"
        parent = names[-1] if names else ""
        owner = next((n for n in reversed(names) if not n.startswith("numba.")), "")
        stack.append([0.0, 0.0])
        names.append(name)
        w0, c0 = time.perf_counter(), time.process_time()
        try:
            return original(self, sig)
        finally:
            w, c = time.perf_counter() - w0, time.process_time() - c0
            child_w, child_c = stack.pop()
            names.pop()
            if stack:
                stack[-1][0] += w
                stack[-1][1] += c
            kind = "load" if sum(self._cache_hits.values()) > hits else "compile"
            sig = ", ".join(str(a) for a in args)
            rows.append(Row(name, sig, kind, w, c, w - child_w, c - child_c, parent, owner))

    dispatcher.Dispatcher.compile = timed
    return rows


def table(rows: list[Row]) -> str:
    """The rows sorted by own CPU time, then the totals per kind."""
    out = [f"{'kernel':<44}{'kind':>8}{'own cpu':>9}{'own wall':>9}{'incl cpu':>9}  signature"]
    for r in sorted(rows, key=lambda r: -r.own_cpu_s):
        out.append(
            f"{r.kernel:<44}{r.kind:>8}{r.own_cpu_s:>9.2f}{r.own_wall_s:>9.2f}{r.cpu_s:>9.2f}"
            f"  {_short([r.signature])}"
        )
    for kind in ("compile", "load"):
        sel = [r for r in rows if r.kind == kind]
        cpu = sum(r.own_cpu_s for r in sel)
        wall = sum(r.own_wall_s for r in sel)
        kernels = len({r.kernel for r in sel})
        out.append(f"{kind}: {len(sel)} signatures of {kernels} kernels, "
                   f"{cpu:.2f} s CPU, {wall:.2f} s wall")  # fmt: skip
    return "\n".join(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--json", type=Path, help="also write the rows to this file")
    ap.add_argument("command", nargs=argparse.REMAINDER, help="the antpath command line")
    args = ap.parse_args()
    os.environ.setdefault("ANTPATH_QUIET_COMPILE", "1")
    import antpath._numba  # noqa: F401 - numba imported the antpath way first

    rows = instrument()
    argv = list(args.command)
    tmp = tempfile.mkdtemp()
    if argv and argv[0] == "run" and "--out" not in argv:
        argv += ["--out", tmp]
    from antpath.scenarios.cli.main import main as cli_main

    load = os.getloadavg()[0]
    w0, c0 = time.perf_counter(), time.process_time()
    code = cli_main(argv)
    w, c = time.perf_counter() - w0, time.process_time() - c0
    print(table(rows))
    print(f"command {' '.join(argv[:2])}: exit {code}, {w:.2f} s wall, {c:.2f} s CPU, "
          f"load average {load:.2f} at the start")  # fmt: skip
    if args.json is not None:
        args.json.write_text(json.dumps([asdict(r) for r in rows], indent=1))
    sys.exit(0)


if __name__ == "__main__":
    main()
