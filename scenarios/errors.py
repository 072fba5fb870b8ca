"""The one error a user sees for bad input: file, key, what is wrong and what is allowed."""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from typing import Any

#: Exit codes of the ``antpath`` command: bad input, no path found, a baseline regressed, the
#: robot did not reach the goal in the time allowed (``run``; the outputs are written).
EXIT_BAD_INPUT = 2
EXIT_NO_PATH = 3
EXIT_REGRESSION = 4
EXIT_NOT_REACHED = 5
EXIT_CONTACT = 6


def safe_text(text: str) -> str:
    """``text`` with control characters escaped (``\\n``, ``\\x1b``), safe to print on one line.

    User text (names, descriptions, paths, values) may hold newlines or terminal escape
    sequences; printed raw, they would break the one-line message or drive the terminal.
    """
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


#: Sources of errors about the Python API's arguments, not a scenario file.
API_SOURCES = ("load_scenario", "overrides", "seed")
#: Characters of a value shown in a message before it is clipped (see :func:`shown`).
SHOWN_HEAD = 20
#: Characters of a key shown in a message before it is clipped (a 3 MB unknown key of a
#: scenario file was echoed whole).
KEY_HEAD = 60


def _digits(value: int) -> int:
    """Decimal digits of ``abs(value)``, without converting it to text (which Python refuses
    beyond ``sys.get_int_max_str_digits()`` digits)."""
    v = abs(value)
    n = max(1, int((v.bit_length() - 1) * 0.30102999566398120) + 1)
    return n + 1 if v >= 10**n else n


def shown(value: Any) -> str:
    """``value`` as a message shows it: booleans as TOML writes them (``true``), else ``repr``;
    a long value is clipped to its first :data:`SHOWN_HEAD` characters and its length,
    e.g. ``99999999999999999999... (5,000 digits)``.
    """
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, int) and _digits(value) > 2 * SHOWN_HEAD:
        n = _digits(value)
        head = abs(value) // 10 ** (n - SHOWN_HEAD)
        return f"{'-' if value < 0 else ''}{head}... ({n:,} digits)"
    return _clipped(repr(value))


def _clipped(text: str) -> str:
    if len(text) > 2 * SHOWN_HEAD:
        return f"{text[:SHOWN_HEAD]}... ({len(text):,} characters)"
    return text


def written(value: Any) -> str:
    """``value`` as TOML writes it (``[0, 0]``, ``true``, ``"x"``), clipped as by :func:`shown`."""
    try:
        text = json.dumps(value, allow_nan=True)
    except (TypeError, ValueError):
        return shown(value)
    return (
        text
        if len(text) <= 2 * SHOWN_HEAD
        else f"{text[:SHOWN_HEAD]}... ({len(text):,} characters)"
    )


class ScenarioError(ValueError):
    """A scenario (or a command-line override) is invalid.

    Parameters
    ----------
    source : str
        The scenario file (or ``--set``) the value came from.
    key : str
        Dotted key, e.g. ``planner.ants``; empty when the whole file is at fault.
    message : str
        What is wrong and what is allowed.
    value : str, optional
        The key's value as the scenario gives it (TOML text), for a message that names the
        override it conflicts with (:func:`from_override`).
    against : sequence of (str, str), optional
        The other keys the value was checked against and their values as the scenario gives
        them (``("planner.r_critical", "4.0")`` for a start too close to a threat), so that a
        ``--set`` of ``key`` is said to conflict with the file's values (:func:`from_override`).
    """

    def __init__(
        self,
        source: str,
        key: str,
        message: str,
        value: str | None = None,
        against: Sequence[tuple[str, str]] = (),
    ) -> None:
        self.source = source
        self.key = key
        self.message = message
        self.value = value
        self.against = tuple(against)
        shown_key = (
            key if len(key) <= 2 * KEY_HEAD else f"{key[:KEY_HEAD]}... ({len(key):,} characters)"
        )
        where = f"{source}: {shown_key}" if key else source
        super().__init__(safe_text(f"{where}: {message}"))


def _covers(set_key: str, error_key: str) -> bool:
    """True when an error about ``error_key`` is about the value ``--set set_key=...`` gave:
    the key itself, a key or entry inside it (``events[0].time`` for ``events``), or the
    table it would create (``foo`` for ``foo.bar``)."""
    return (
        error_key == set_key
        or error_key.startswith((set_key + ".", set_key + "["))
        or set_key.startswith(error_key + ".")
    )


def _mentions(message: str, key: str) -> bool:
    """True when ``message`` names ``key`` (a check across keys: ``must be >= map.grid``)."""
    return re.search(rf"(?<![\w.]){re.escape(key)}(?![\w])", message) is not None


def from_override(
    exc: ScenarioError, overrides: Sequence[str], label: str = "--set"
) -> ScenarioError:
    """``exc`` named against ``--set`` when a key at fault is one an override gave.

    A scenario's values are checked after the ``--set key=value`` overrides are applied, so
    an error naming the scenario file may really be about a value typed on the command
    line. When the key at fault is an override's, it is reported as
    ``--set: <key>: <what is allowed>``; when the check is across keys and the message names
    an overridden key, both inputs are named: ``--set: map.threat_radius: conflicts with
    base.toml: map.safety_radius = 1: must be >= map.threat_radius = 5 m ...``; likewise when
    the key at fault is an override's and the keys it was checked against (``exc.against``)
    are the file's: ``--set: map.start: conflicts with base.toml: map.threats[3] = [13, 30],
    planner.r_critical = 4.0: the start node (12, 30) has heuristic eta ...``.

    Parameters
    ----------
    exc : ScenarioError
        An error naming a scenario file (errors naming an option are returned as they are).
    overrides : sequence of str
        The ``key=value`` strings applied.
    label : str
        What the overrides are called: ``--set``, or ``overrides`` (the Python API's argument).

    Returns
    -------
    ScenarioError
        ``exc`` itself, or a new error with source ``label``.
    """
    if not exc.key or exc.source.startswith("--") or exc.source in API_SOURCES:
        return exc
    keys = [k for k in (item.split("=", 1)[0].strip() for item in overrides) if k]
    if any(_covers(key, exc.key) for key in keys):
        given = [(k, v) for k, v in exc.against if not any(_covers(o, k) for o in keys)]
        if not given:
            return ScenarioError(label, exc.key, exc.message)
        text = ", ".join(f"{k} = {v}" for k, v in given)
        return ScenarioError(label, exc.key, f"conflicts with {exc.source}: {text}: {exc.message}")
    named = [
        key
        for key in dict.fromkeys(keys)
        if _mentions(exc.message, key) or any(_covers(key, k) for k, _ in exc.against)
    ]
    if not named:
        return exc
    given = f" = {exc.value}" if exc.value is not None else ""
    return ScenarioError(
        label, ", ".join(named), f"conflicts with {exc.source}: {exc.key}{given}: {exc.message}"
    )


def counted(n: int, noun: str) -> str:
    """``n`` and ``noun``, in the plural unless ``n`` is 1: ``1 task``, ``2 tasks``, ``0 tasks``."""
    return f"{n:,} {noun}" if n == 1 else f"{n:,} {noun}s"
