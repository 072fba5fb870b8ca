"""Importing numba without the packages antpath's kernels never need at start-up.

numba is imported by :func:`import_numba` with its scipy probes deferred: numba imports
scipy when it starts and, through ``numba.np.arraymath``, all of ``scipy.linalg`` (0.2 to
0.4 s, mostly numpy.f2py and numpy.testing pulled in by scipy's array-API layer) to learn
whether BLAS is there. No antpath kernel calls BLAS or LAPACK; numba's ``np.dot``,
``np.linalg.*`` and the rest import ``scipy.linalg`` themselves when a kernel using them is
compiled, so only the moment scipy is imported changes. In the ``antpath`` command's own
process, where only antpath's kernels run, two more are left out: PyYAML (numba reads it for
a ``.numba_config.yaml`` in the working folder; not left out when there is one) and cffi with
pycparser (for kernels calling cffi functions, which antpath's do not), some 50 ms of each
start.
"""

from __future__ import annotations

import importlib.util
import os
import sys
import threading
from typing import Any

from antpath import _startup


class _Hidden:
    """A ``sys.meta_path`` finder under which some top-level packages cannot be imported by
    the thread that made it (other threads import them as usual)."""

    def __init__(self, *packages: str) -> None:
        self.packages = frozenset(packages)
        self.thread = threading.get_ident()

    def find_spec(self, name: str, path: Any = None, target: Any = None) -> None:
        if name.partition(".")[0] in self.packages and threading.get_ident() == self.thread:
            raise ModuleNotFoundError(f"{name} deferred by antpath._numba_import", name=name)


def _deferred() -> list[str]:
    """The packages :func:`import_numba` hides: scipy when installed and not yet imported;
    in the console script's process also cffi and PyYAML (this one only when the working
    folder has no ``.numba_config.yaml``, the file numba would read with it)."""
    out = []
    if "scipy" not in sys.modules and importlib.util.find_spec("scipy"):
        out.append("scipy")
    if _startup.state["console"]:
        out += [p for p in ("cffi", "yaml") if p not in sys.modules]
        if os.path.isfile(".numba_config.yaml") and "yaml" in out:
            out.remove("yaml")
    return out


def import_numba() -> None:
    """Import numba, its array-math registry and its cffi typing with :func:`_deferred`
    hidden, then give numba the answer its BLAS probe would have found.

    ``import numba`` checks scipy's version (antpath requires scipy >= 1.11 itself) and
    ``numba.np.arraymath`` sets ``_HAVE_BLAS`` by importing ``scipy.linalg.cython_blas``.
    ``_HAVE_BLAS`` only selects how ``np.correlate`` and ``np.convolve`` take inner products
    (through ``np.dot``, whose own typing imports scipy, or a loop); it is set to True when
    scipy is installed, as numba's probe finds. ``numba.core.config`` imports PyYAML and
    ``numba.core.typing.cffi_utils`` (imported by the first kernel load) cffi, whose
    ``FFI()`` imports pycparser; hidden, numba reads no config file and types no cffi
    function in this process. Nothing is hidden when numba is already imported.
    """
    if "numba" in sys.modules:
        return
    hide = _deferred()
    hidden = _Hidden(*hide)
    sys.meta_path.insert(0, hidden)
    try:
        import numba.core.typing.cffi_utils  # noqa: F401 - imported now with cffi hidden
        import numba.np.arraymath as arraymath
    finally:
        sys.meta_path.remove(hidden)
    if "scipy" in hide and getattr(arraymath, "_HAVE_BLAS", None) is False:
        arraymath._HAVE_BLAS = True
