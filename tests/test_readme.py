"""The README's set-up commands and its Python API example, as written."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")


def _fenced(language: str) -> list[str]:
    return re.findall(rf"^```{language}\n(.*?)^```", README, re.S | re.M)


def test_main_job_needs_no_warmup_and_runs_the_paper_scenario() -> None:
    (main_job,) = [b for b in _fenced("bash") if "the main job" in b]
    command = [ln for ln in main_job.splitlines() if not ln.startswith("#")][-1]
    assert "warmup" not in command
    assert command.endswith(".venv/bin/antpath run paper_table1")
    assert "pip install" in command


def test_tests_command_is_the_ci_script() -> None:
    (tests,) = [b for b in _fenced("bash") if "the tests" in b]
    assert tests.strip().splitlines()[-1] == "bash .ci/run"
    assert (ROOT / ".ci" / "run").is_file()


def test_the_python_api_example_runs_as_written(tmp_path: Path) -> None:
    (example,) = [b for b in _fenced("python") if "antpath.load_scenario" in b]
    for name in ("antpath.load_scenario", "antpath.plan", "antpath.run"):
        assert name in example
    script = tmp_path / "example.py"
    script.write_text(example, encoding="utf-8")
    out = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, cwd=tmp_path, timeout=600
    )
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[0].startswith("solved cost ") and re.search(
        r"cross-track RMS \d+\.\d+ mm", out.stdout
    )
    assert "goal reached True" in out.stdout
