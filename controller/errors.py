"""Errors raised by the controller package: the shared :class:`antpath.errors.ConfigError`."""

from __future__ import annotations

from antpath.errors import ConfigError

__all__ = ["ConfigError"]
