"""The progress bar draws only on a terminal and ends at 100 %."""

from __future__ import annotations

import io

import pytest

from antpath.scenarios.progress import Progress


class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_silent_when_not_a_terminal() -> None:
    out = io.StringIO()
    bar = Progress("planning", stream=out)
    bar(5, 10)
    bar.close()
    assert out.getvalue() == ""


def test_draws_on_a_terminal_and_finishes_at_100_percent() -> None:
    out = _Tty()
    bar = Progress("driving", stream=out)
    bar(3, 10)  # the work ends early (goal reached before the time limit)
    bar.close()
    text = out.getvalue()
    assert "driving" in text and " 30.0%" in text
    assert text.rstrip("\n").endswith("100.0%") and text.endswith("\n")


def test_a_with_block_closes_the_bar_also_on_an_error() -> None:
    out = _Tty()
    with pytest.raises(ValueError), Progress("planning", stream=out) as bar:
        bar(3, 10)
        raise ValueError("stopped")
    text = out.getvalue()
    assert text.endswith(" 30.0%\n")  # the line ended where the work stopped, not at 100 %
    done = _Tty()
    with Progress("driving", stream=done) as bar:
        bar(3, 10)
    assert done.getvalue().endswith("100.0%\n")
