"""Bind TOML tables to frozen configuration dataclasses, with messages a user can act on.

Each table of a scenario maps onto one dataclass whose field names are the table's keys. This
module checks unknown keys (suggesting the near miss), types (int, float, bool, str, optional
values, fixed-length and variable-length tuples of numbers) and non-finite numbers; range
checks stay with the dataclass, which raises ``ValueError`` (``ConfigError``) on construction.
"""

from __future__ import annotations

import dataclasses
import difflib
import functools
import math
import types
import typing
from typing import Any, TypeVar

from antpath.scenarios.errors import ScenarioError, counted, shown

T = TypeVar("T")


#: Longest key a near miss is looked for (longer ones are no misspelling).
SUGGEST_CHARS = 100


def suggest(key: str, allowed: typing.Iterable[str], elsewhere: typing.Iterable[str] = ()) -> str:
    """A ``" (did you mean 'x'?)"`` hint for a misspelt or misplaced key, or an empty string.

    Parameters
    ----------
    key : str
        The unknown key (without its table's prefix).
    allowed : iterable of str
        The keys allowed where ``key`` was found.
    elsewhere : iterable of str
        Dotted keys of other tables (``cost.weight``): a key that is one of them without its
        table (``weight``) is pointed there before any near miss of ``allowed``.
    """
    if len(key) > SUGGEST_CHARS:
        return ""
    elsewhere = list(elsewhere)
    moved = [k for k in elsewhere if k.rsplit(".", 1)[-1] == key]
    if moved:
        return f" (did you mean '{moved[0]}'?)"
    close = difflib.get_close_matches(key, list(allowed), n=1, cutoff=0.6)
    if close:
        return f" (did you mean '{close[0]}'?)"
    leaves = {k.rsplit(".", 1)[-1]: k for k in elsewhere}
    close = difflib.get_close_matches(key, list(leaves), n=1, cutoff=0.8)
    return f" (did you mean '{leaves[close[0]]}'?)" if close else ""


def check_keys(
    table: dict[str, Any],
    allowed: typing.Iterable[str],
    prefix: str,
    source: str,
    elsewhere: typing.Iterable[str] = (),
) -> None:
    """Reject keys of ``table`` not in ``allowed``; ``elsewhere`` are the dotted keys of
    other tables, suggested for a key put in the wrong table (see :func:`suggest`)."""
    allowed = list(allowed)
    for key in table:
        if key not in allowed:
            others = [k for k in elsewhere if not k.startswith(prefix)] if prefix else elsewhere
            raise ScenarioError(
                source,
                f"{prefix}{key}",
                f"unknown key{suggest(key, allowed, others)}; allowed keys: {', '.join(allowed)}",
            )


def _describe(tp: Any) -> str:
    origin = typing.get_origin(tp)
    if tp is float:
        return "a number"
    if tp is int:
        return "an integer"
    if tp is bool:
        return "true or false"
    if tp is str:
        return "a string"
    if origin in (typing.Union, types.UnionType):
        parts = [_describe(a) for a in typing.get_args(tp) if a is not type(None)]
        return " or ".join(parts)
    if origin is tuple:
        args = typing.get_args(tp)
        if len(args) == 2 and args[1] is Ellipsis:
            return f"a list of ({_describe(args[0])})"
        return f"a list of {len(args)} numbers" if all(a is float for a in args) else "a list"
    return str(tp)


def _bad(value: Any, tp: Any, key: str, source: str) -> ScenarioError:
    """The "must be <type>, got <value>" error of :func:`convert` (worded only when raised)."""
    return ScenarioError(source, key, f"must be {_describe(tp)}, got {shown(value)}")


def convert(value: Any, tp: Any, key: str, source: str) -> Any:
    """Convert a TOML value to the annotated type ``tp`` or raise :class:`ScenarioError`.

    A boolean is never a number (``true`` is refused where a float or an integer is read);
    an element of a list is named with its index, e.g. ``map.start[0]``.
    """
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        for a in args:
            try:
                return convert(value, a, key, source)
            except ScenarioError as exc:
                if len(args) == 1:
                    raise exc from None
        raise _bad(value, tp, key, source)
    if tp is bool:
        if isinstance(value, bool):
            return value
        raise _bad(value, tp, key, source)
    if tp is int:
        if isinstance(value, float) and value.is_integer() and math.isfinite(value):
            value = int(value)
        if not isinstance(value, int) or isinstance(value, bool):
            raise _bad(value, tp, key, source)
        if not -(2**63) <= value < 2**63:
            raise ScenarioError(
                source, key, f"must be an integer in [-2**63, 2**63) (64 bits), got {shown(value)}"
            )
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise _bad(value, tp, key, source)
        if not math.isfinite(value):
            raise ScenarioError(source, key, f"must be a finite number, got {shown(value)}")
        return float(value)
    if tp is str:
        if isinstance(value, str):
            return value
        raise _bad(value, tp, key, source)
    if origin is tuple:
        args = typing.get_args(tp)
        if not isinstance(value, list | tuple):
            raise _bad(value, tp, key, source)
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(convert(v, args[0], f"{key}[{i}]", source) for i, v in enumerate(value))
        if len(value) != len(args):
            raise ScenarioError(
                source,
                key,
                f"must be {_describe(tp)}, got {counted(len(value), 'value')}: {shown(value)}",
            )
        return tuple(
            convert(v, a, f"{key}[{i}]", source)
            for i, (v, a) in enumerate(zip(value, args, strict=True))
        )
    raise TypeError(f"unsupported annotation {tp!r} for {key}")


@functools.cache
def _fields(cls: type) -> tuple[dict[str, Any], tuple[str, ...]]:
    """The resolved annotations of dataclass ``cls`` and its ``init`` field names, once per
    class: resolving the string annotations took 60 % of validating a scenario (a sweep
    validates every combination)."""
    names = tuple(f.name for f in dataclasses.fields(cls) if f.init)  # type: ignore[arg-type]
    return typing.get_type_hints(cls), names


def bind(
    cls: type[T], table: Any, prefix: str, source: str, elsewhere: typing.Iterable[str] = ()
) -> T:
    """Build dataclass ``cls`` from a TOML table.

    Parameters
    ----------
    cls : type
        A dataclass whose fields (those with ``init=True``) are the allowed keys.
    table : dict
        The parsed TOML table (a non-dict is an error).
    prefix : str
        Dotted table name with its trailing dot, e.g. ``"planner."``.
    source : str
        File name for messages.
    elsewhere : iterable of str
        Dotted keys of the other tables, suggested for a key put in the wrong table.

    Raises
    ------
    ScenarioError
        Naming the file and the dotted key.
    """
    if not isinstance(table, dict):
        raise ScenarioError(source, prefix.rstrip("."), f"must be a table, got {table!r}")
    hints, names = _fields(cls)
    check_keys(table, names, prefix, source, elsewhere)
    kwargs = {k: convert(v, hints[k], f"{prefix}{k}", source) for k, v in table.items()}
    try:
        return cls(**kwargs)
    except ValueError as exc:
        field = getattr(exc, "field", "")
        message = getattr(exc, "message", str(exc))
        raise ScenarioError(source, field or prefix.rstrip("."), message) from None
