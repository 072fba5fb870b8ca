"""Held-out check of the robot's body on realistic floors: does every query end as it should?

Run ``python benchmarks/bench_floors.py [--maps held-out|tuning|SEEDS] [--seeds N|A-B]
[--grids res,0.1,0.2,0.25] [--quick] [--out PATH]``.

The floors are those of ``benchmarks/floors.py`` (offices, warehouses, cluttered rooms; ROS
YAML + PGM). Map seeds 0-4 are the tuning set (``--maps tuning``), 100 and up the held-out set
(``--maps held-out``, the default: map seed 100; ``--maps 100-102`` for more): never tune on
those. For each map, query, ``G`` (``res`` = the map's own resolution) and planner seed, a
scenario TOML is written to a temporary folder and
``antpath run SCEN --out DIR --no-record --json DIR/r.json`` is run as a child process (at most
two at a time, with a timeout); its exit code, ``tracking.status``, reason, contacts,
``tracking.min_wall_clearance_m`` and wall time are kept.

**The oracle** is this file's own code, not antpath's (it reads the PGM itself):

* *start / goal valid*: the map clearance there (exact Euclidean distance transform of the
  free cells, :func:`scipy.ndimage.distance_transform_edt` at the map's resolution, minus half
  a cell; unknown cells and the map's edge count as blocked) is at least the turning radius
  ``hypot(L, W) / 2 + clearance``; else antpath must exit 2.
* *the body fits*: the robot's free configuration space ``(x, y, heading)`` joins start and
  goal (:func:`floors_oracle.body_connected`: cell centres, 36 headings over 180 degrees, the
  rectangle with its clearance inflated by the discretisation's slack); then antpath must
  reach the goal with 0 contacts (exit 0). When even the configuration space inflated only by
  half a cell does not join them, it must exit 3; in between (*marginal*) either is right.
  The weaker *fits driving straight* (8-connected cells of clearance ``W / 2 + clearance``, a
  disc of the half-width) is reported beside it.
* *body overlap*: for every row of ``<name>_trajectory.csv`` the ``L x W`` rectangle at
  ``(x_m, y_m, heading_rad)`` must not overlap any occupied or unknown cell square (an exact
  separating-axis test, touching allowed) and must stay inside the map.

``--quick``: one map per type, ``G`` in {res, 0.25}, planner seeds 0-1. A run that fails with
a Python traceback is run once more ``--retry-delay`` seconds after the others end.
Prints a progress line per map on stderr, a summary table per map type and ``G`` and every
failure; writes everything to ``--out`` (default ``/tmp/floors_results.json``).
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import json
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

from floors import (
    HELD_OUT_SEEDS,
    TUNING_SEEDS,
    TYPES,
    parse_seeds,
    write_set,
)
from floors_oracle import body_overlaps, clearance, oracle, read_map

#: The antpath command of the Python running this benchmark (the project's own venv).
ANTPATH = str(Path(sys.executable).parent / "antpath")


# ---------------------------------------------------------------------------------- the runs
def scenario_text(name: str, yaml_path: Path, grid: float, seed: int, q: dict, algo: str) -> str:
    return (
        f'name = "{name}"\nseed = {seed}\n\n[map]\noccupancy = "{yaml_path.as_posix()}"\n'
        f"grid = {grid!r}\nstart = [{q['start'][0]!r}, {q['start'][1]!r}]\n"
        f'goal = [{q["goal"][0]!r}, {q["goal"][1]!r}]\n\n[planner]\nalgorithm = "{algo}"\n'
    )


def _reason_from_stderr(err: str) -> str:
    lines = [ln.strip() for ln in err.splitlines() if ln.strip()]
    lines = [ln for ln in lines if "warning:" not in ln]
    return lines[-1][:400] if lines else ""


def run_one(task: dict[str, Any], timeout: float, keep_all: bool) -> dict[str, Any]:
    """Write the scenario, run antpath on it, read its JSON and check its trajectory."""
    d = Path(task["dir"])
    d.mkdir(parents=True, exist_ok=True)
    scen = d / "scenario.toml"
    scen.write_text(task["toml"])
    out = d / "out"
    cmd = [
        ANTPATH,
        "run",
        str(scen),
        "--out",
        str(out),
        "--no-record",
        "--json",
        str(out / "r.json"),
    ]
    t0 = time.perf_counter()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        rc, err = p.returncode, p.stderr
    except subprocess.TimeoutExpired as e:
        err = e.stderr.decode(errors="replace") if isinstance(e.stderr, bytes) else e.stderr
        rc, err = None, err or ""
    res: dict[str, Any] = {k: task[k] for k in ("map", "type", "query", "kind", "grid", "seed")}
    res.update(exit=rc, time_s=round(time.perf_counter() - t0, 3), traceback="Traceback" in err)
    res["stderr_tail"] = err[-1500:] if res["traceback"] or rc not in (0, 2, 3, 5, 6) else ""
    res["reason"] = _reason_from_stderr(err) if rc not in (0, None) else ""
    js = out / "r.json"
    if js.is_file():
        data = json.loads(js.read_text())
        tr = data.get("tracking") or {}
        res["status"] = tr.get("status")
        if tr.get("reason"):
            res["reason"] = tr["reason"]
        res["contacts"] = tr.get("contacts")
        res["first_contact"] = (tr.get("contact_list") or [None])[0]
        res["min_wall_clearance_m"] = tr.get("min_wall_clearance_m")
        res["reached_goal"] = tr.get("reached_goal")
        traj = Path(str((data.get("files") or {}).get("trajectory_csv", "")))
        if not traj.is_absolute():
            traj = out / traj.name
        if not traj.is_file():
            cands = sorted(out.glob("*_trajectory.csv"))
            traj = cands[0] if cands else traj
        if traj.is_file():
            blocked, r, origin = task["map_data"]
            res["body"] = body_overlaps(traj, blocked, r, origin)
    elif rc == 3:
        res["status"] = "no path"
    failed = judge(res, task["oracle"]) != "pass"
    if not (keep_all or failed):
        shutil.rmtree(d, ignore_errors=True)
    else:
        res["folder"] = str(d)
    return res


def judge(res: dict[str, Any], orc: dict[str, Any]) -> str:
    """``pass`` or what went wrong, against the oracle's expected exit code."""
    overlap = (res.get("body") or {}).get("overlap_rows", 0)
    rc = res["exit"]
    if overlap:
        return "body overlap"
    if rc is None:
        return "harness timeout"
    if orc["expect"] == 0:
        if rc == 0 and not res.get("contacts"):
            return "pass"
        return f"expected to reach (exit 0), got exit {rc}"
    if rc == orc["expect"] or (orc["expect"] == -1 and rc in (0, 3) and not res.get("contacts")):
        return "pass"
    return f"expected exit {orc['expect']}, got exit {rc}"


def _grid_values(spec: str, res: float) -> list[float]:
    out = []
    for g in spec.split(","):
        v = res if g.strip() == "res" else float(g)
        if v not in out:
            out.append(v)
    return out


def _divides(g: float, size: float) -> bool:
    n = round(size / g)
    return abs(n * g - size) < 1e-6


def summarise(runs: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per map type and G label (``res`` or the value)."""
    rows = []
    keys = sorted(
        {(r["type"], r["grid_label"]) for r in runs}, key=lambda k: (TYPES.index(k[0]), k[1])
    )
    for typ, gl in keys:
        rs = [r for r in runs if r["type"] == typ and r["grid_label"] == gl]
        clear = [r["min_wall_clearance_m"] for r in rs if r.get("min_wall_clearance_m") is not None]
        reached = [r for r in rs if r["exit"] == 0 and not r.get("contacts")]
        rows.append({
            "type": typ, "G": gl,
            "queries": len({(r["map"], r["query"]) for r in rs}), "runs": len(rs),
            "fits": sum(r["oracle"]["expect"] == 0 for r in rs),
            "marginal": sum(r["oracle"]["expect"] == -1 for r in rs),
            "reached_0_contacts": len(reached),
            "reached_fits": sum(r["oracle"]["expect"] == 0 for r in reached),
            "exit3_fits": sum(r["exit"] == 3 and r["oracle"]["expect"] == 0 for r in rs),
            "exit3_no_fit": sum(r["exit"] == 3 and r["oracle"]["expect"] != 0 for r in rs),
            "exit3_says_fit": sum(r["exit"] == 3 and "not fit" in (r.get("reason") or "")
                                  for r in rs),
            "exit2": sum(r["exit"] == 2 for r in rs),
            "expect2": sum(r["oracle"]["expect"] == 2 for r in rs),
            "exit5": sum(r["exit"] == 5 for r in rs),
            "exit6": sum(r["exit"] == 6 for r in rs),
            "other": sum(r["exit"] not in (0, 2, 3, 5, 6) for r in rs),
            "overlap_runs": sum(bool((r.get("body") or {}).get("overlap_rows")) for r in rs),
            "median_clear_m": round(statistics.median(clear), 4) if clear else None,
            "min_clear_m": round(min(clear), 4) if clear else None,
            "median_time_s": round(statistics.median(r["time_s"] for r in rs), 2),
            "failures": sum(r["verdict"] != "pass" for r in rs),
        })  # fmt: skip
    return rows


COLUMNS = [
    ("type", "type"), ("G", "G"), ("queries", "queries"), ("runs", "runs"), ("fits", "fits"),
    ("marginal", "marginal"), ("reached_0_contacts", "reached 0c"), ("exit3_fits", "x3 fits"),
    ("exit3_no_fit", "x3 no-fit"), ("exit3_says_fit", "x3 'not fit'"), ("exit2", "x2"),
    ("expect2", "exp x2"), ("exit5", "x5"), ("exit6", "x6"), ("other", "other"),
    ("overlap_runs", "overlap"), ("median_clear_m", "med clr m"), ("min_clear_m", "min clr m"),
    ("median_time_s", "med t s"), ("failures", "FAIL"),
]  # fmt: skip


def print_table(rows: list[dict[str, Any]]) -> None:
    heads = [h for _, h in COLUMNS]
    cells = [["-" if r[k] is None else str(r[k]) for k, _ in COLUMNS] for r in rows]
    widths = (
        [max(len(h), *(len(c[i]) for c in cells)) for i, h in enumerate(heads)] if cells else []
    )
    print("| " + " | ".join(h.ljust(w) for h, w in zip(heads, widths, strict=True)) + " |")
    print("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for c in cells:
        print("| " + " | ".join(v.ljust(w) for v, w in zip(c, widths, strict=True)) + " |")


def failure_line(r: dict[str, Any]) -> str:
    s = (f"{r['map']} {r['query']} ({r['kind']}) G={r['grid_label']} seed={r['seed']}: "
         f"{r['verdict']}; exit {r['exit']}, status {r.get('status')}, "
         f"contacts {r.get('contacts')}, body fits {r['oracle']['body_fits']}")  # fmt: skip
    if r.get("reason"):
        s += f", reason: {r['reason'][:300]}"
    first = (r.get("body") or {}).get("first")
    if first:
        s += (f"; first overlap: CSV row {first['row']} t={first.get('t_s', 0):.3f} "
              f"x={first.get('x_m', 0):.4f} y={first.get('y_m', 0):.4f} "
              f"heading={first.get('heading_rad', 0):.4f} ({first['what']}), "
              f"{r['body']['overlap_rows']} of {r['body']['rows']} rows")  # fmt: skip
    if r.get("first_contact"):
        s += f"; first contact: {json.dumps(r['first_contact'])[:200]}"
    return s


def report(
    results: list[dict[str, Any]], manifest: dict[str, Any], map_seeds: list[int], mins: float
) -> list[dict[str, Any]]:
    """Print the oracle's verdict per query, the summary table and every failure."""
    rows = summarise(results)
    which = "tuning" if set(map_seeds) <= set(TUNING_SEEDS) else "held-out"
    print(f"\n{len(results)} runs in {mins:.1f} min; maps {map_seeds} ({which})\n")
    print("oracle per query:")
    oracles = {(r["map"], r["query"]): r["oracle"] for r in results}
    for m in manifest["maps"]:
        for q in m["queries"]:
            o = oracles.get((m["name"], q["id"]))
            if o is None:
                continue
            print(
                f"  {m['name']} {q['id']} {q['kind']:<11} start {q['start']} "
                f"({o['start_clearance_m']} m) goal {q['goal']} ({o['goal_clearance_m']} m): "
                f"disc fits {o['fits']}, body fits {o['body_fits']}, expect exit {o['expect']}"
            )
    print()
    print_table(rows)
    fails = [r for r in results if r["verdict"] != "pass"]
    print(f"\nfailures: {len(fails)}")
    for r in fails:
        print("  " + failure_line(r))
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--maps",
        default="held-out",
        help="held-out (map seed 100), tuning (0-4) or seeds, e.g. 100-102",
    )
    ap.add_argument("--types", default=",".join(TYPES))
    ap.add_argument("--seeds", default="20", help="planner seeds: N (0..N-1) or A-B")
    ap.add_argument(
        "--grids", default="res,0.1,0.2,0.25", help="G values; res = the map's resolution"
    )
    ap.add_argument("--algorithm", default="aco-gf")
    ap.add_argument(
        "--quick", action="store_true", help="1 map per type, G in {res, 0.25}, 2 seeds"
    )
    ap.add_argument("--jobs", type=int, default=2, help="parallel antpath runs (at most 2)")
    ap.add_argument("--timeout", type=float, default=900.0, help="per run, s")
    ap.add_argument("--retry-delay", type=float, default=180.0)
    ap.add_argument(
        "--work",
        type=Path,
        default=None,
        help="folder for maps and scenarios (default: a new temp folder)",
    )
    ap.add_argument("--keep-all", action="store_true", help="keep the output of passing runs too")
    ap.add_argument("--out", type=Path, default=Path("/tmp/floors_results.json"))
    ap.add_argument(
        "--from-json",
        type=Path,
        nargs="+",
        default=None,
        help="only print the tables of results files this script wrote (merged)",
    )
    args = ap.parse_args()
    if args.from_json is not None:
        olds = [json.loads(p.read_text()) for p in args.from_json]
        runs = [r for o in olds for r in o["runs"]]
        mins = sum(o.get("minutes", 0.0) for o in olds)
        report(runs, olds[0]["manifest"], olds[0]["config"]["maps"], mins)
        return

    if args.maps == "held-out":
        map_seeds = [HELD_OUT_SEEDS[0]]
    elif args.maps == "tuning":
        map_seeds = list(TUNING_SEEDS)
    else:
        map_seeds = parse_seeds(args.maps)
    grids_spec = args.grids
    if "-" in args.seeds:
        seeds = parse_seeds(args.seeds)
    else:
        seeds = list(range(int(args.seeds)))
    if args.quick:
        map_seeds, grids_spec, seeds = map_seeds[:1], "res,0.25", seeds[:2]
    types = tuple(args.types.split(","))
    jobs = max(1, min(2, args.jobs))
    work = args.work or Path(tempfile.mkdtemp(prefix="floors_bench_"))
    manifest_path = write_set(work / "maps", map_seeds, types)
    manifest = json.loads(manifest_path.read_text())
    print(
        f"maps {map_seeds} ({', '.join(types)}), planner seeds {seeds[0]}-{seeds[-1]}, "
        f"G {grids_spec}, {args.algorithm}, {jobs} jobs, work {work}",
        file=sys.stderr,
    )

    tasks: list[dict[str, Any]] = []
    oracles: dict[tuple[str, str], dict[str, Any]] = {}
    for m in manifest["maps"]:
        yml = (manifest_path.parent / m["yaml"]).resolve()
        blocked, res, origin = read_map(yml)
        clear = clearance(blocked, res)
        for q in m["queries"]:
            orc = oracle(blocked, res, origin, q["start"], q["goal"], clear=clear)
            oracles[(m["name"], q["id"])] = orc
            for g in _grid_values(grids_spec, res):
                if not all(_divides(g, s) for s in m["size_m"]):
                    print(f"skip {m['name']} G={g}: does not divide {m['size_m']}", file=sys.stderr)
                    continue
                label = "res" if g == res else f"{g:g}"
                for s in seeds:
                    name = f"{m['name']}_{q['id']}_g{g:g}_s{s}"
                    tasks.append({
                        "map": m["name"], "type": m["type"], "query": q["id"], "kind": q["kind"],
                        "grid": g, "grid_label": label, "seed": s, "oracle": orc,
                        "dir": str(work / "runs" / name), "map_data": (blocked, res, origin),
                        "toml": scenario_text(name, yml, g, s, q, args.algorithm),
                    })  # fmt: skip
    # seed-major: every finished seed covers every map, query and G (a run cut short still
    # reports whole seeds); progress is reported per map within each seed
    tasks.sort(key=lambda t: t["seed"])
    per_map_total: dict[tuple[int, str], int] = {}
    for t in tasks:
        key = (t["seed"], t["map"])
        per_map_total[key] = per_map_total.get(key, 0) + 1
    done: dict[tuple[int, str], list[dict[str, Any]]] = {k: [] for k in per_map_total}
    lock = threading.Lock()
    t_start = time.perf_counter()
    n_done = 0
    partial = args.out.with_suffix(".partial.jsonl")
    partial.parent.mkdir(parents=True, exist_ok=True)
    partial.write_text("")

    def finish(task: dict[str, Any], res: dict[str, Any]) -> dict[str, Any]:
        nonlocal n_done
        res["grid_label"] = task["grid_label"]
        res["oracle"] = task["oracle"]
        res["verdict"] = judge(res, task["oracle"])
        with lock:
            n_done += 1
            key = (task["seed"], task["map"])
            done[key].append(res)
            with open(partial, "a") as f:
                f.write(json.dumps(res, default=str) + "\n")
            if len(done[key]) == per_map_total[key]:
                rs = done[key]
                bad = sum(r["verdict"] != "pass" for r in rs)
                el = time.perf_counter() - t_start
                eta = el / n_done * (len(tasks) - n_done)
                med = statistics.median(r["time_s"] for r in rs)
                print(
                    f"[{n_done}/{len(tasks)}] seed {task['seed']} {task['map']}: {len(rs)} runs, "
                    f"{bad} failed, "
                    f"median {med:.1f} s/run; elapsed {el / 60:.1f} min, ~{eta / 60:.1f} min left",
                    file=sys.stderr,
                )
        return res

    results: list[dict[str, Any]] = []
    with cf.ThreadPoolExecutor(max_workers=jobs) as pool:
        futs = {pool.submit(run_one, t, args.timeout, args.keep_all): t for t in tasks}
        for f in cf.as_completed(futs):
            results.append(finish(futs[f], f.result()))
    retry = [i for i, r in enumerate(results) if r["traceback"]]
    if retry:
        print(f"{len(retry)} runs ended in a traceback; retrying once in {args.retry_delay:g} s",
              file=sys.stderr)  # fmt: skip
        time.sleep(args.retry_delay)
        by_key = {(t["map"], t["query"], t["grid"], t["seed"]): t for t in tasks}
        for i in retry:
            r = results[i]
            t = by_key[(r["map"], r["query"], r["grid"], r["seed"])]
            shutil.rmtree(t["dir"], ignore_errors=True)
            new = run_one(t, args.timeout, args.keep_all)
            new["grid_label"], new["oracle"] = t["grid_label"], t["oracle"]
            new["verdict"] = judge(new, t["oracle"])
            new["first_attempt"] = {"exit": r["exit"], "stderr_tail": r["stderr_tail"]}
            results[i] = new
    order = {(t["map"], t["query"], t["grid"], t["seed"]): i for i, t in enumerate(tasks)}
    results.sort(key=lambda r: order[(r["map"], r["query"], r["grid"], r["seed"])])

    rows = report(results, manifest, map_seeds, (time.perf_counter() - t_start) / 60)
    fails = [r for r in results if r["verdict"] != "pass"]
    for r in results:
        r.pop("map_data", None)
    out = {
        "config": {"maps": map_seeds, "types": list(types), "seeds": seeds, "grids": grids_spec,
                   "algorithm": args.algorithm, "work": str(work), "quick": args.quick},
        "minutes": round((time.perf_counter() - t_start) / 60, 2),
        "manifest": manifest, "summary": rows, "failures": [failure_line(r) for r in fails],
        "runs": results,
    }  # fmt: skip
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(out, indent=1, default=str))
    print(f"\nwrote {args.out}")


if __name__ == "__main__":
    main()
