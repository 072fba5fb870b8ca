"""Defects a fresh-eyes pass over the README and hostile inputs found (one test each).

Each case failed on the code before its fix: a traceback, a message that contradicts itself
or a valid input refused.
"""

from __future__ import annotations

from pathlib import Path

from antpath.scenarios.cli import main
from hostile import scenario_file
from test_bad_input import BASE


def _one_line(capsys) -> str:
    err = capsys.readouterr().err.strip()
    assert "Traceback" not in err and len(err.splitlines()) == 1, err[:2000]
    assert len(err) < 400, err[:400]
    return err


def test_a_name_of_100_wide_characters_says_it_is_too_many_bytes(tmp_path: Path, capsys) -> None:
    # 100 characters are allowed, 300 bytes are not: the message said "1 to 100 ..., got 100"
    path = scenario_file(tmp_path, BASE.replace('name = "t"', 'name = "' + "\u8def" * 100 + '"'))
    assert main(["plan", str(path)]) == 2
    err = _one_line(capsys)
    assert "name" in err and "200 bytes" in err and "100 characters (300 bytes)" in err
