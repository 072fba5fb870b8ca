"""Errors raised by the simulator package."""

from __future__ import annotations


class ConfigError(ValueError):
    """A robot or fault parameter is out of range.

    Parameters
    ----------
    field : str
        Dotted scenario key, e.g. ``robot.mass``.
    message : str
        What is wrong and what is allowed.
    """

    def __init__(self, field: str, message: str) -> None:
        super().__init__(f"{field}: {message}")
        self.field = field
        self.message = message
