"""Errors raised by the planner package (:class:`ConfigError` is the shared one)."""

from __future__ import annotations

from antpath.errors import ConfigError

__all__ = ["ConfigError", "MapFormatError"]


class MapFormatError(ValueError):
    """A Moving AI ``.map`` file is malformed (the message names the line)."""
