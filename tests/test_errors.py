"""One ConfigError: planner, sim and controller raise the same class, one except catches all."""

from __future__ import annotations

import subprocess
import sys

import pytest

from antpath.controller import ConfigError as ControllerConfigError
from antpath.controller import ControllerConfig
from antpath.errors import ConfigError
from antpath.planner import ConfigError as PlannerConfigError
from antpath.planner import PlannerConfig
from antpath.sim import ConfigError as SimConfigError
from antpath.sim import RobotConfig


def test_every_package_re_exports_the_one_class() -> None:
    assert PlannerConfigError is SimConfigError is ControllerConfigError is ConfigError
    assert issubclass(ConfigError, ValueError)


@pytest.mark.parametrize(
    ("make", "field"),
    [
        (lambda: PlannerConfig(ants=0), "planner.ants"),
        (lambda: RobotConfig(mass=-1.0), "robot.mass"),
        (lambda: ControllerConfig(lookahead_time=-1.0), "controller.lookahead_time"),
    ],
)
def test_one_except_catches_each_package(make, field: str) -> None:
    try:
        make()
    except ConfigError as exc:
        assert exc.field == field and exc.message and str(exc).startswith(f"{field}: ")
    else:
        pytest.fail(f"no ConfigError for {field}")


def test_the_errors_module_imports_nothing() -> None:
    # beyond what the package root itself imports (its version module)
    code = (
        "import sys, antpath; root = set(sys.modules); import antpath.errors; "
        "print(sorted(m for m in set(sys.modules) - root if 'antpath' in m))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "['antpath.errors']"
