"""The one configuration error of antpath, shared by every package (imports nothing).

:class:`ConfigError` lives here, in the root package, so that ``antpath.planner``,
``antpath.sim`` and ``antpath.controller`` raise the same class (each re-exports it under its
old name) and one ``except antpath.errors.ConfigError`` catches them all.
"""

from __future__ import annotations

__all__ = ["ConfigError"]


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
