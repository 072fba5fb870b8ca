"""Errors raised by the planner package (:class:`ConfigError` is the shared one)."""

from __future__ import annotations

from antpath.errors import ConfigError

__all__ = ["ConfigError", "MapFormatError"]


class MapFormatError(ValueError):
    """A map file (Moving AI ``.map``, ROS YAML, PGM / PNG image) is missing or malformed.

    The message is one line naming the file and the line or key.
    """
