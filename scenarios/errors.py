"""The one error a user sees for bad input: file, key, what is wrong and what is allowed."""

from __future__ import annotations

#: Exit codes of the ``antpath`` command: bad input, no path found, a baseline regressed.
EXIT_BAD_INPUT = 2
EXIT_NO_PATH = 3
EXIT_REGRESSION = 4


def safe_text(text: str) -> str:
    """``text`` with control characters escaped (``\\n``, ``\\x1b``), safe to print on one line.

    User text (names, descriptions, paths, values) may hold newlines or terminal escape
    sequences; printed raw, they would break the one-line message or drive the terminal.
    """
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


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
    """

    def __init__(self, source: str, key: str, message: str) -> None:
        self.source = source
        self.key = key
        self.message = message
        where = f"{source}: {key}" if key else source
        super().__init__(safe_text(f"{where}: {message}"))
