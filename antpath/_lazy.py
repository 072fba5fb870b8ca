"""Lazy re-exports for package ``__init__`` files (PEP 562), so that imports stay light.

A package names its public API in ``__all__`` and says which submodule defines each name;
the submodule (with its numba, pymunk or python-control import) is imported on first access
of the name, not when the package is imported. ``antpath --help`` and ``antpath list`` so
never load a heavy library.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable
from typing import Any


def lazy_exports(
    package: str, where: dict[str, str]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``__getattr__`` and ``__dir__`` for a package whose names live in its submodules.

    Parameters
    ----------
    package : str
        The package's ``__name__``, e.g. ``"antpath.planner"``.
    where : dict of str to str
        Public name -> submodule (relative to ``package``) that defines it.

    Returns
    -------
    getattr, dir : callable
        Assign them to the package's ``__getattr__`` and ``__dir__``.
    """

    def __getattr__(name: str) -> Any:
        module = where.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f"{package}.{module}"), name)
        setattr(sys.modules[package], name, value)  # later look-ups skip __getattr__
        return value

    def __dir__() -> list[str]:
        return sorted(set(vars(sys.modules[package])) | set(where))

    return __getattr__, __dir__
