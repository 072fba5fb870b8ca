"""The studies of ``docs/sweeps.md``, each one ``antpath sweep`` command.

Run ``python benchmarks/sweep_studies.py [--out studies] [--scheduler local] [--only NAME]``.
Each study writes its folder under ``--out`` (table, summary, figures; run it again to resume);
its figures are copied to ``docs/img/sweeps/`` and a few extra columns the summaries do not
carry (path length and threat cost for Fig. 1, iteration of the best path for Fig. 2) are
printed from the tables as markdown.

Studies: the ablation behind ``aco-gf``'s defaults (guidance, gamma, rho, explorer ants, dead
ends; each with and without the local search, on Table I and the two small bundled maps),
the same gamma ablation on the held-out ``berlin_threats`` (not used to choose the defaults),
the paper's Fig. 1 (weight coefficient, with the robot driving each plan) and Fig. 2 (the
three colonies with and without the node limit L_m).
"""

from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from antpath.scenarios.cli.main import main as antpath  # noqa: E402
from antpath.scenarios.sweep.study import RESULTS, write_outputs  # noqa: E402
from antpath.scenarios.sweep.summary import summarize  # noqa: E402
from antpath.scenarios.sweep.table import read_parquet  # noqa: E402

SMALL = ["paper_table1", "arena_threats", "random64_threats"]
LS = "planner.gf_local_search=true,false"
#: name -> arguments of ``antpath sweep`` (without --out and --scheduler).
STUDIES: dict[str, list[str]] = {
    "guidance": [*SMALL, "--grid", "planner.gf_guidance=field,progress,inverse,none", "--grid", LS],
    "gamma": [*SMALL, "--grid", "planner.gf_gamma=1,2,4,6,10", "--grid", LS],
    "rho": [*SMALL, "--grid", "planner.gf_rho=0.15,0.8,0.95,0.98", "--grid", LS],
    "explore": [*SMALL, "--grid", "planner.gf_explore_fraction=0,0.25,0.5", "--grid", LS],
    "dead_end": [*SMALL, "--grid", "planner.gf_dead_end=backtrack,die", "--grid", LS],
    "heldout_gamma": ["berlin_threats", "--grid", "planner.gf_gamma=1,2,4,6,10", "--seeds", "5"],
    "fig1_weight": [
        "paper_table1", "--grid", "cost.weight=0,0.25,0.5,0.75,0.9,0.99,1",
        "--run", "--seeds", "30",
    ],
    "fig2_algorithms": [
        "paper_table1", "--algorithms", "aco-gf,ant-system,paper",
        "--grid", "planner.max_nodes=30,0", "--grid", "cost.weight=0.5,0.99", "--seeds", "30",
    ],
}  # fmt: skip
SEEDS = "20"
#: The swept key whose figure docs/sweeps.md shows, when a study sweeps several.
DOC_FIGURE = {
    "guidance": "planner.gf_guidance",
    "gamma": "planner.gf_gamma",
    "rho": "planner.gf_rho",
    "explore": "planner.gf_explore_fraction",
    "dead_end": "planner.gf_dead_end",
    "fig2_algorithms": "planner.algorithm",
}


def _median_iqr(v: list[float | None], scale: float = 1.0, digits: int = 2) -> str:
    x = np.array([a for a in v if a is not None], float) * scale
    if x.size == 0:
        return "-"
    q25, q50, q75 = np.percentile(x, [25, 50, 75])
    return f"{q50:.{digits}f} [{q25:.{digits}f}, {q75:.{digits}f}]"


def extra_table(out: Path, name: str) -> str:
    """Columns the summary leaves out, per setting, as markdown."""
    rows = read_parquet(out / name / RESULTS).to_pylist()
    if name == "fig1_weight":
        head = "| weight k | length m | threat cost | tracking RMS mm | time to goal s |"
        keys, cols = ["cost.weight"], [
            ("length", 1, 2), ("threat_cost", 1, 3), ("track_rms_m", 1e3, 2),
            ("track_time_to_goal_s", 1, 1),
        ]  # fmt: skip
    elif name == "fig2_algorithms":
        head = "| algorithm | max_nodes | weight | solved | best iteration | ant steps |"
        keys = ["planner.algorithm", "planner.max_nodes", "cost.weight"]
        cols = [("best_iteration", 1, 0), ("ant_steps", 1, 0)]
    else:
        return ""
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        groups.setdefault(tuple(r[k] for k in keys), []).append(r)
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for key, rs in groups.items():
        cells = [str(k) for k in key]
        if name == "fig2_algorithms":
            cells.append(f"{sum(r['status'] == 'solved' for r in rs)}/{len(rs)}")
            solved = [r for r in rs if r["status"] == "solved"]
            cells += [_median_iqr([r[c] for r in solved], s, d) for c, s, d in cols]
        else:
            cells += [_median_iqr([r[c] for r in rs], s, d) for c, s, d in cols]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n\n(median [IQR] over seeds; figures of tasks that found a path)\n"


def pivot(out: Path, name: str) -> str:
    """The study's summary with one column per scenario (gap; arrival when not 100 %)."""
    table = read_parquet(out / name / RESULTS)
    cols = table.column_names
    keys = cols[cols.index("scenario") + 1 : cols.index("seed")]
    summaries = summarize(table.to_pylist(), keys)
    scenarios = list(dict.fromkeys(s.scenario for s in summaries))
    head = [*keys, *scenarios]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    settings = list(dict.fromkeys(s.settings for s in summaries))
    for setting in settings:
        cells = [str(v) for _, v in setting]
        for sc in scenarios:
            s = next(x for x in summaries if x.scenario == sc and x.settings == setting)
            g, a = s.figures["gap"], s.figures["arrival_rate"]
            cell = (
                "no path"
                if g.n == 0
                else f"{g.median:.2f} [{g.q25:.2f}, {g.q75:.2f}] / {g.worst:.2f}"
            )
            cell = cell.replace("-0.00", "0.00")
            if s.solved < s.tasks:
                cell += f" ({s.solved}/{s.tasks} solved)"
            if a.median < 99.995:
                cell += f", arrival {a.median:.1f} %"
            cells.append(cell)
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("studies"))
    ap.add_argument("--scheduler", default="local")
    ap.add_argument("--only", action="append", choices=sorted(STUDIES), default=None)
    ap.add_argument(
        "--redraw", action="store_true", help="rewrite summaries and figures from the tables"
    )
    args = ap.parse_args()
    img = ROOT / "docs" / "img" / "sweeps"
    img.mkdir(parents=True, exist_ok=True)
    for name in args.only or STUDIES:
        argv = ["sweep", *STUDIES[name], "--out", str(args.out / name)]
        if "--seeds" not in argv:
            argv += ["--seeds", SEEDS]
        print(f"\n## {name}: antpath {' '.join(argv)} --scheduler {args.scheduler}\n", flush=True)
        if args.redraw:
            table = read_parquet(args.out / name / RESULTS)
            cols = table.column_names
            keys = cols[cols.index("scenario") + 1 : cols.index("seed")]
            print(write_outputs(table, keys, args.out / name)[0])
        else:
            code = antpath([*argv, "--scheduler", args.scheduler])
            if code != 0:
                raise SystemExit(code)
        for png in sorted((args.out / name).glob("sweep_*.png")):
            key = png.stem.removeprefix("sweep_")
            if key == DOC_FIGURE.get(name, key):  # the figure the docs show
                shutil.copy(png, img / f"{name}_{key}.png")
        print(extra_table(args.out, name))
        print(pivot(args.out, name))


if __name__ == "__main__":
    main()
