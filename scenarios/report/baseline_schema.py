"""The layout of a tracking-regression baseline file, checked when it is read.

A baseline is input like any other: a hand edit, a merge conflict or a truncated write must
end in one line naming the file and the key (exit 2), never a ``KeyError`` or ``TypeError``
from the comparison. :func:`check_layout` checks every value the comparison reads.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

#: Plan figures: key -> (check, what is allowed).
_NUMBER_OR_NULL = (
    lambda v: v is None or (_is_number(v) and math.isfinite(v)),
    "a finite number or null",
)
_PLAN: dict[str, tuple[Callable[[Any], bool], str]] = {
    "status": (lambda v: isinstance(v, str), "a string"),
    "nodes": (lambda v: isinstance(v, int) and not isinstance(v, bool) and v >= 0, "a count"),
    "waypoints_sha256": (lambda v: isinstance(v, str), "a string"),
    "cost": _NUMBER_OR_NULL,
    "length": _NUMBER_OR_NULL,
}
_OPTIONAL_PLAN = ("smoothed_length", "smoothed_cost")


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def layout_error(data: Any, tracked: tuple[str, ...]) -> str | None:
    """What is wrong with the parsed baseline ``data`` (``"key: must be ..."``), or None.

    Parameters
    ----------
    data : any
        The parsed JSON.
    tracked : tuple of str
        The tracking figures compared (numbers or null).
    """
    if not isinstance(data, dict):
        return f"must be a JSON object, got a {type(data).__name__}"
    if not isinstance(data.get("scenario"), str):
        return "scenario: must be a string"
    if not (isinstance(data.get("seed"), int) and not isinstance(data.get("seed"), bool)):
        return "seed: must be an integer"
    plan = data.get("plan")
    if not isinstance(plan, dict):
        return "plan: must be an object"
    for key, (ok, allowed) in _PLAN.items():
        if key not in plan or not ok(plan[key]):
            return f"plan.{key}: must be {allowed}"
    for key in _OPTIONAL_PLAN:
        if key in plan and not _NUMBER_OR_NULL[0](plan[key]):
            return f"plan.{key}: must be {_NUMBER_OR_NULL[1]}"
    if "tracking" not in data:
        return "tracking: missing (null for a scenario without a drive)"
    tracking = data["tracking"]
    if tracking is None:
        return None
    if not isinstance(tracking, dict):
        return "tracking: must be an object or null"
    for key in tracked:
        if key not in tracking or not _NUMBER_OR_NULL[0](tracking[key]):
            return f"tracking.{key}: must be {_NUMBER_OR_NULL[1]}"
    c = tracking.get("contacts")
    if not (isinstance(c, int) and not isinstance(c, bool) and c >= 0):
        return "tracking.contacts: must be a count"
    if not isinstance(tracking.get("reached_goal"), bool):
        return "tracking.reached_goal: must be true or false"
    versions = data.get("versions", {})
    if not isinstance(versions, dict):
        return "versions: must be an object"
    return None


def describe(path: Path, problem: str) -> str:
    """The one-line message of a damaged baseline."""
    return f"{path}: {problem}; fix the file or rewrite it with `antpath baseline --update`"
