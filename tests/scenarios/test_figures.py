"""The paper's figures: non-empty PNGs from small runs (few seeds and iterations)."""

from __future__ import annotations

import numpy as np
import pytest

from antpath.scenarios.report.figures import (
    CONVERGENCE,
    plot_convergence,
    plot_tracking,
    write_figures,
)

PNG = b"\x89PNG\r\n\x1a\n"


def _is_png(path) -> bool:
    data = path.read_bytes()
    return data.startswith(PNG) and len(data) > 10_000


def test_figures_1_and_2_from_small_runs(tmp_path):
    calls = []
    paths = write_figures(
        tmp_path / "figs",
        seeds=2,
        iterations=8,
        weights=(0.5, 0.99),
        tracking=False,
        progress=lambda d, t: calls.append((d, t)),
    )
    assert [p.name for p in paths] == ["fig1_tracks.png", "fig2_convergence.png"]
    assert all(_is_png(p) for p in paths)
    total = 2 * 2 + len(CONVERGENCE) * 2  # (fig. 1 runs) + (fig. 2 curves x seeds)
    assert calls[-1] == (total, total) and len(calls) == total


def test_figure_3_with_the_closed_loop(tmp_path):
    pytest.importorskip("scenarios.loop.closed_loop")
    paths = write_figures(tmp_path, seeds=1, iterations=8, weights=(0.5,), algorithms=("aco-gf",))
    assert [p.name for p in paths][-1] == "fig3_tracking.png"
    assert all(_is_png(p) for p in paths)


def test_plot_functions_take_results(tmp_path):
    curves = {
        "aco-gf": np.array([[np.inf, 3.0, 2.0], [4.0, 2.5, 2.0]]),
        "paper": np.full((2, 3), np.inf),
    }
    fig = plot_convergence(curves, 2.0, "synthetic", {k: np.ones((2, 3)) for k in curves})
    fig.savefig(tmp_path / "c.png")
    t = np.linspace(0, 10, 200)
    fig = plot_tracking(t, 0.01 * np.sin(t), {"rms_m": 0.007, "max_m": 0.01})
    fig.savefig(tmp_path / "t.png")
    assert _is_png(tmp_path / "c.png") and _is_png(tmp_path / "t.png")
    with pytest.raises(ValueError, match="seeds"):
        write_figures(tmp_path, seeds=0)


def test_figures_without_a_path_say_fig3_is_missing_and_exit_3(tmp_path, capsys):
    # a wall cuts the map: Fig. 3 has no drive to show; it was left out silently (exit 0)
    from antpath.scenarios.cli.main import main

    (tmp_path / "wall.map").write_text("type octile\nheight 3\nwidth 5\nmap\n" + "..@..\n" * 3)
    (tmp_path / "wall.toml").write_text(
        'name = "wall"\n[map]\noccupancy = "wall.map"\ngrid = 1.0\nstart = [0, 1]\n'
        "goal = [4, 1]\n[planner]\niterations = 3\nants = 2\n"
    )
    out = tmp_path / "figs"
    assert main(["figures", str(tmp_path / "wall.toml"), "--seeds", "1", "--out", str(out)]) == 3
    err = capsys.readouterr().err
    assert "fig3_tracking.png not drawn" in err and "no path" in err and "Traceback" not in err
    assert sorted(p.name for p in out.iterdir()) == ["fig1_tracks.png", "fig2_convergence.png"]


@pytest.mark.parametrize("seeds", ["0", "1001", "100000000000"])
def test_figures_seeds_are_bounded(tmp_path, capsys, monkeypatch, seeds):
    import antpath.scenarios.loop.runner as runner
    from antpath.scenarios.cli.main import main
    from antpath.scenarios.report.figures import MAX_SEEDS

    def plan(*args, **kwargs):
        raise AssertionError("planned before --seeds was checked")

    monkeypatch.setattr(runner, "plan_scenario", plan)
    out = tmp_path / "figs"
    assert main(["figures", "--seeds", seeds, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"antpath: error: --seeds: must be an integer from 1 to {MAX_SEEDS:,}")
    assert len(err.splitlines()) == 1 and not out.exists()
    with pytest.raises(ValueError, match="seeds must be from 1 to"):
        write_figures(tmp_path, seeds=MAX_SEEDS + 1)


def test_figures_help_states_the_seed_bound(capsys):
    from antpath.scenarios.cli.main import main
    from antpath.scenarios.report.figures import MAX_SEEDS

    with pytest.raises(SystemExit):
        main(["figures", "--help"])
    assert f"at most {MAX_SEEDS})" in " ".join(capsys.readouterr().out.split())
