"""The bundled scenarios: where they are and what they say, read without validating them.

Light on purpose (the standard library only): ``antpath list`` reads each file's
``description`` with :mod:`tomllib` instead of loading and validating the whole scenario,
which would import numpy and the packages' configuration modules.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

#: Folder of the bundled scenarios.
DATA_DIR = Path(__file__).resolve().parents[1] / "data"


def bundled() -> list[Path]:
    """Paths of the bundled scenario files, sorted by name."""
    return sorted(DATA_DIR.glob("*.toml"))


def bundled_descriptions() -> list[tuple[str, str]]:
    """``(name, description)`` of every bundled scenario, sorted by name.

    Returns
    -------
    list of (str, str)
        The file stem (what ``antpath run NAME`` takes) and the file's ``description`` (empty
        when absent; ``"(unreadable: ...)"`` when the file is not valid TOML).
    """
    rows = []
    for path in bundled():
        try:
            description = str(
                tomllib.loads(path.read_text(encoding="utf-8")).get("description", "")
            )
        except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
            description = f"(unreadable: {exc})"
        rows.append((path.stem, description))
    return rows
