"""The package version, in a module of its own so that foundations can read it without
importing the package root (``antpath/__init__.py``)."""

__version__ = "0.2.0"
