"""Errors raised by the planner package."""

from __future__ import annotations


class ConfigError(ValueError):
    """A configuration or problem value is out of range.

    Parameters
    ----------
    field : str
        Name of the offending field, as it is spelt in the scenario file.
    message : str
        What is wrong and what is allowed.
    """

    def __init__(self, field: str, message: str) -> None:
        super().__init__(f"{field}: {message}")
        self.field = field
        self.message = message


class MapFormatError(ValueError):
    """A map file (Moving AI ``.map``, ROS YAML, PGM / PNG image) is missing or malformed.

    The message is one line naming the file and the line or key.
    """
