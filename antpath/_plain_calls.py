"""One compile per antpath kernel and argument types: calls between kernels drop literal types.

When a numba kernel calls another with a constant (``edge_sum(p, d, 0, m - 1, w)``,
``_wheel(0, ...)``), numba types that argument as ``Literal[int](0)`` and compiles the callee
for it: a specialisation of its own, next to the ``int64`` one other callers need. Worse,
type inference asks for the callee while a loop variable is still only its first value
(``i = 0`` before the loop's ``i += step`` is typed), so a callee called with a loop counter
is compiled once for ``Literal[int](0)``, thrown away, and again for ``int64``. Measured on
``antpath run paper_table1`` from an empty cache (``benchmarks/kernel_costs.py``): the
window re-route ``_reroute`` was compiled four times (3.7 to 5.3 s of CPU each, 18 s in all,
a third of the whole compile), the wheel model and the wheel PI twice each.

:func:`install` makes a call from one kernel to an antpath kernel compile (and look up) the
callee for the arguments' plain types (``types.unliteral``): a constant ``0`` is an
``int64`` there, as it is when Python calls the kernel. The numbers computed are the same
(a literal only lets numba fold the constant into the callee, which LLVM does anyway when it
inlines it). Should a callee fail to type without its literals, numba's own way is taken
(none of antpath's does). Dispatchers of other packages are left alone.
"""

from __future__ import annotations

from typing import Any

from numba.core import dispatcher, errors, types, typing

_numba_get_call_template = dispatcher.Dispatcher.get_call_template


def _ours(disp: Any) -> bool:
    """An antpath kernel (its Python function lives in an ``antpath.*`` module)."""
    return (getattr(disp.py_func, "__module__", "") or "").startswith("antpath.")


def _plain_call_template(self: Any, args: tuple, kws: dict) -> tuple:
    """``Dispatcher.get_call_template`` for the arguments' plain (non-literal) types."""
    if not _ours(self):
        return _numba_get_call_template(self, args, kws)
    plain = tuple(types.unliteral(a) for a in args)
    plain_kws = {k: types.unliteral(v) for k, v in kws.items()}
    pysig, folded = self._compiler.fold_argument_types(plain, plain_kws)
    if self._can_compile:
        try:
            self.compile(tuple(folded))
        except errors.TypingError:
            return _numba_get_call_template(self, args, kws)
    template = typing.make_concrete_template(
        f"CallTemplate({self.py_func.__name__})",
        key=self.py_func.__name__,
        signatures=self.nopython_signatures,
    )
    return template, pysig, folded, {}


def install() -> None:
    """Route calls between kernels through :func:`_plain_call_template` (once)."""
    if dispatcher.Dispatcher.get_call_template is _numba_get_call_template:
        dispatcher.Dispatcher.get_call_template = _plain_call_template
