"""Every package names its public API, and every public function documents its parameters."""

from __future__ import annotations

import importlib
import inspect

import pytest

PACKAGES = ("antpath", "antpath.planner", "antpath.sim", "antpath.controller", "antpath.scenarios")


@pytest.mark.parametrize("name", PACKAGES)
def test_public_api_is_named_and_documented(name: str) -> None:
    package = importlib.import_module(name)
    public = getattr(package, "__all__", None)
    assert public, f"{name}/__init__.py must name its public API in __all__"
    for attr in public:
        obj = getattr(package, attr)  # raises if __all__ names something missing
        if inspect.isclass(obj) or inspect.isfunction(obj):
            assert inspect.getdoc(obj), f"{name}.{attr} has no docstring"


@pytest.mark.parametrize("name", PACKAGES)
def test_public_functions_document_their_parameters(name: str) -> None:
    package = importlib.import_module(name)
    for attr in package.__all__:
        obj = getattr(package, attr)
        if not inspect.isfunction(obj):
            continue
        params = [p for p in inspect.signature(obj).parameters if p not in ("self", "cls")]
        doc = inspect.getdoc(obj) or ""
        if len(params) > 1:  # a one-argument helper may say it all in its summary line
            assert "Parameters\n----------" in doc, f"{name}.{attr}: no numpydoc Parameters"
            for p in params:
                assert p in doc, f"{name}.{attr}: parameter {p!r} undocumented"
