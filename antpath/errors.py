"""The one configuration error of antpath and its range check, shared by every package.

:class:`ConfigError` lives here, in the root package, so that ``antpath.planner``,
``antpath.sim`` and ``antpath.controller`` raise the same class (each re-exports it under its
old name) and one ``except antpath.errors.ConfigError`` catches them all.
"""

from __future__ import annotations

import math

__all__ = ["ConfigError", "check_range"]


class ConfigError(ValueError):
    """A configuration or problem value is out of range.

    Parameters
    ----------
    field : str
        Dotted scenario key of the offending value, e.g. ``planner.ants`` or ``robot.mass``.
    message : str
        What is wrong and what is allowed.
    """

    def __init__(self, field: str, message: str) -> None:
        super().__init__(f"{field}: {message}")
        self.field = field
        self.message = message


def check_range(
    field: str,
    value: float | None,
    lo: float,
    hi: float,
    *,
    lo_open: bool = False,
    zero_ok: bool = False,
) -> None:
    """Raise :class:`ConfigError` unless ``value`` is finite and in ``[lo, hi]``.

    Parameters
    ----------
    field : str
        Dotted scenario key, e.g. ``robot.mass``.
    value : float or None
        The value, in the key's unit; None (an optional key left out) passes.
    lo, hi : float
        The allowed range, same unit.
    lo_open : bool
        ``(lo, hi]`` instead of ``[lo, hi]``.
    zero_ok : bool
        The caller also accepts 0 (checked before): the message says "0 or in ...".
    """
    if value is None:
        return
    ok = math.isfinite(value) and (value > lo if lo_open else value >= lo) and value <= hi
    if not ok:
        zero = "0 or " if zero_ok else ""
        if math.isinf(hi):  # no upper bound: say so, not "in [lo, inf]"
            op = ">" if lo_open else ">="
            raise ConfigError(field, f"must be {zero}a finite number {op} {lo:g}, got {value!r}")
        left = "(" if lo_open else "["
        raise ConfigError(field, f"must be {zero}in {left}{lo:g}, {hi:g}], got {value!r}")
