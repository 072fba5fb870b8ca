"""What compiles at first use: one specialisation per kernel and argument types.

Checked by the overloads the dispatchers hold and by numba's cache hit and miss counts, never
by time.
"""

from __future__ import annotations

import sys
import types

import numpy as np
from numba.core import types as nbtypes

from antpath import _numba


def _module(name: str, source: str) -> types.ModuleType:
    """A module named ``antpath.<name>`` (an antpath kernel module) made from ``source``."""
    mod = types.ModuleType(f"antpath.{name}")
    mod.__dict__["njit"] = _numba.njit
    exec(compile(source, f"<{name}>", "exec"), mod.__dict__)
    sys.modules[mod.__name__] = mod
    return mod


CALLS = """
@njit
def callee(a, k):
    return a[k] * 2.0

@njit
def caller(a):
    s = callee(a, 0) + callee(a, 1)   # constants
    i = 0
    while i < a.shape[0]:            # a loop counter, first typed as its literal 0
        s += callee(a, i)
        i += 1
    return s
"""


def test_a_kernel_called_with_constants_and_a_loop_counter_compiles_once() -> None:
    mod = _module("_test_plain_calls", CALLS)
    try:
        assert mod.caller(np.arange(3.0)) == 2.0 * (0 + 1 + 0 + 1 + 2)
        sigs = mod.callee.signatures
        assert len(sigs) == 1, sigs  # numba's own typing compiled three: 0, 1 and int64
        assert not any(isinstance(t, nbtypes.Literal) for t in sigs[0])
    finally:
        del sys.modules[mod.__name__]
