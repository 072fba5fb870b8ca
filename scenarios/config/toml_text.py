"""Scenario text before binding: ``--set key=value`` overrides, nesting depth, the name.

TOML values are read as they are; the checks here are those no table's dataclass can make
(a value nested too deep to walk, a name that cannot name a file).
"""

from __future__ import annotations

import re
import sys
import tomllib
from typing import Any

from antpath.scenarios.errors import SHOWN_HEAD, ScenarioError, shown

#: Stands in for an integer too long to read, to find where it is (:func:`read_toml`).
_STAND_IN = 7_340_991_256_077_413_905_318_562_264_093_117_802_615


def _where(value: Any, path: str, count: int) -> tuple[str, int] | None:
    """Path (dotted, with list indices) and number of the first stand-in in parsed ``value``:
    an integer ``_STAND_IN + i``, ``0 <= i < count``."""
    if type(value) is int and 0 <= abs(value) - _STAND_IN < count:
        return path, abs(value) - _STAND_IN
    items: Any = value.items() if isinstance(value, dict) else ()
    if isinstance(value, list):
        items = ((f"[{i}]", v) for i, v in enumerate(value))
    for k, v in items:
        found = _where(v, f"{path}{k}" if k.startswith("[") or not path else f"{path}.{k}", count)
        if found is not None:
            return found
    return None


def read_toml(text: str, source: str, key: str = "") -> dict[str, Any]:
    """``tomllib.loads(text)``, refusing an integer too long to read by its key.

    Python converts at most ``sys.get_int_max_str_digits()`` (4,300) decimal digits; tomllib
    then raises a bare ``ValueError``. The integer is found (the text parsed again with
    stand-ins for the long digit runs) and refused, naming ``source`` and the key.

    Parameters
    ----------
    text : str
        TOML text.
    source : str
        The file (or option) the text came from, for messages.
    key : str
        For a ``--set`` value parsed as ``v = VALUE``: the key, which names ``v`` in messages.

    Raises
    ------
    tomllib.TOMLDecodeError
        As ``tomllib.loads``.
    ScenarioError
        For an integer of more digits than Python reads.
    """
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError:
        raise
    except ValueError:  # int() refused an integer of more than 4,300 digits
        pass
    most = sys.get_int_max_str_digits() or 4300
    runs = list(re.finditer(rf"[0-9](?:_?[0-9]){{{most},}}", text))
    parts, end = [], 0
    for i, m in enumerate(runs):
        parts += [text[end : m.start()], str(_STAND_IN + i)]
        end = m.end()
    try:
        found = _where(tomllib.loads("".join(parts) + text[end:]), "", len(runs))
    except (ValueError, RecursionError):
        found = None
    path, i = found or ("", 0)
    where = key + path.removeprefix("v") if key else path
    digits = runs[i].group().replace("_", "") if runs else ""
    sign = "-" if runs and text[runs[i].start() - 1 : runs[i].start()] == "-" else ""
    line = "" if found or not runs else f" (line {text.count(chr(10), 0, runs[0].start()) + 1})"
    raise ScenarioError(
        source,
        where or key,
        f"must be an integer in [-2**63, 2**63) (64 bits) or a finite number, got "
        f"{sign}{digits[:SHOWN_HEAD]}... ({len(digits):,} digits){line}",
    )


def parse_override(text: str, label: str = "--set") -> tuple[list[str], Any]:
    """Split ``--set key=value``; the value is read as TOML, else taken as a string.

    ``label`` names the overrides in messages (``--set``, or the API's ``overrides``).
    """
    if "=" not in text:
        raise ScenarioError(label, text, "expected key=value, e.g. planner.ants=64")
    key, raw = text.split("=", 1)
    key = key.strip()
    parts = key.split(".")
    if not key or any(not s for s in parts):
        raise ScenarioError(label, key, "expected a dotted key such as planner.ants")
    try:
        doc = read_toml(f"v = {raw}", label, key)
        if len(doc) != 1:  # 'a=1\nb=2' is a document of two keys: the second was dropped
            raise ScenarioError(
                label, key, f"expected one value, got more after it: {shown(raw.strip())}"
            )
        value = doc["v"]
    except tomllib.TOMLDecodeError:
        value = raw.strip()
    except RecursionError:
        raise ScenarioError(label, key, f"the value is nested more than {MAX_DEPTH} deep") from None
    if nesting_depth(value) > MAX_DEPTH:
        raise ScenarioError(label, key, f"the value is nested more than {MAX_DEPTH} deep")
    return parts, value


#: Deepest nesting of tables and arrays accepted in a scenario (the schema needs 3).
MAX_DEPTH = 8
#: Longest scenario name, characters (it names the output files).
MAX_NAME = 100


def nesting_depth(value: Any, level: int = 0) -> int:
    """Nesting depth of a parsed TOML value, stopping early beyond :data:`MAX_DEPTH`."""
    if level > MAX_DEPTH:
        return level
    if isinstance(value, dict):
        return max((nesting_depth(v, level + 1) for v in value.values()), default=level + 1)
    if isinstance(value, list):
        return max((nesting_depth(v, level + 1) for v in value), default=level + 1)
    return level


def check_name(name: str, src: str) -> str:
    """The scenario name, checked: it names files and is printed.

    Allowed: 1 to :data:`MAX_NAME` printable characters (at most twice as many bytes in
    UTF-8: a file name holds 255 bytes with the suffixes), none of ``/ \\ : * ? " < > |``,
    not starting with a dot or a space and not ending with a space or a dot.
    """
    bad = sorted({c for c in name if not c.isprintable() or c in '/\\:*?"<>|'})
    size = len(name.encode("utf-8", "surrogatepass"))
    if not name or len(name) > MAX_NAME or size > 2 * MAX_NAME:
        raise ScenarioError(
            src,
            "name",
            f"must be 1 to {MAX_NAME} characters and at most {2 * MAX_NAME} bytes in UTF-8 "
            f"(it names the output files), got {len(name)} characters ({size} bytes)",
        )
    if bad or name[0] in ". " or name[-1] in ". ":
        shown = ", ".join(repr(c) for c in bad) if bad else "a leading or trailing dot or space"
        raise ScenarioError(
            src,
            "name",
            f"must be a plain file-name stem of printable characters; {shown} "
            f"not allowed, got {name!r}",
        )
    return name
