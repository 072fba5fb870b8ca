"""Scenario text before binding: ``--set key=value`` overrides, nesting depth, the name.

TOML values are read as they are; the checks here are those no table's dataclass can make
(a value nested too deep to walk, a name that cannot name a file).
"""

from __future__ import annotations

import tomllib
from typing import Any

from antpath.scenarios.errors import ScenarioError


def parse_override(text: str) -> tuple[list[str], Any]:
    """Split ``--set key=value``; the value is read as TOML, else taken as a string."""
    if "=" not in text:
        raise ScenarioError("--set", text, "expected key=value, e.g. planner.ants=64")
    key, raw = text.split("=", 1)
    key = key.strip()
    parts = key.split(".")
    if not key or any(not s for s in parts):
        raise ScenarioError("--set", key, "expected a dotted key such as planner.ants")
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw.strip()
    except RecursionError:
        raise ScenarioError(
            "--set", key, f"the value is nested more than {MAX_DEPTH} deep"
        ) from None
    if nesting_depth(value) > MAX_DEPTH:
        raise ScenarioError("--set", key, f"the value is nested more than {MAX_DEPTH} deep")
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

    Allowed: 1 to :data:`MAX_NAME` printable characters, none of ``/ \\ : * ? " < > |``,
    not starting with a dot or a space and not ending with a space or a dot.
    """
    bad = sorted({c for c in name if not c.isprintable() or c in '/\\:*?"<>|'})
    if not name or len(name) > MAX_NAME or len(name.encode("utf-8")) > 2 * MAX_NAME:
        raise ScenarioError(
            src,
            "name",
            f"must be 1 to {MAX_NAME} characters (it names the output files), got {len(name)}",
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
