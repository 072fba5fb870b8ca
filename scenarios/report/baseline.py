"""Tracking-regression baselines: record each bundled scenario's figures, and check them.

A baseline is ``tests/baselines/<scenario>-seed<N>.json``: the plan (cost, length, node count,
sha256 of the waypoints as little-endian float64, and the smoothed path's length and cost)
and the tracking figures of one headless run
of a bundled scenario with its own seed, plus the numpy / numba / pymunk versions used.
:func:`check` runs the scenario again and compares; ``antpath baseline`` prints the result
and ``antpath baseline --update`` rewrites the files on purpose, so that a change of figures
is a reviewed ``git diff``.

Tolerances
----------
A run is deterministic on one machine (same seed -> bit-identical plan and trajectory, see
``tests/test_determinism.py``), so the tolerances are not for run-to-run noise. They cover
float differences between platforms and library versions (libm, SIMD, compiler contraction in
numba, pymunk's Chipmunk build): ulp-level, i.e. ~1e-16 relative. Measured on the bundled
scenarios, perturbing every waypoint by 1e-9 m -- seven orders of magnitude more than an ulp --
moves the cross-track figures by < 2e-6 relative and time to goal not at all; the closed loop is
well damped and does not amplify such differences. A figure fails when it is worse than ::

    baseline * (1 + rel) + floor

=================  =====  ========  ==========================================================
figure             rel    floor     why
=================  =====  ========  ==========================================================
rms_m              10 %   1e-5 m    errors are sub-millimetre; 10 % is a real change of the
max_m              10 %   1e-5 m    controller, far above float effects. The 10 um floor
steady_state_m     10 %   1e-5 m    covers figures that are float noise themselves (a straight
final_error_m      10 %   1e-5 m    path tracks to ~1e-17 m) and is 20x below the errors seen
time_to_goal_s     5 %    0.05 s    quantised to the 60 Hz control period: 3 periods of slack
speed_deviation    10 %   0.005     a fraction of cruise; 0.5 % covers the speed ripple
plan_deviation_    10 %   1e-4 m    set by the smoothed path's shape (metres on maps)
 max_m
contacts           0      0         any new contact with an obstacle is a regression
reached_goal       --     --        ``True`` -> ``False`` is a regression
=================  =====  ========  ==========================================================

Better figures pass and are reported (update the baseline to lock the gain in). The plan must
match exactly: the same waypoint hash and node count, and cost, length, smoothed length and
smoothed cost within 1e-9 relative (the planner's own pricing tolerance); anything else is
"plan changed". Since issue 9 the tracking figures are measured to the smoothed reference the
robot follows at constant speed (format 2).
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import json
import math
import platform
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from antpath import scenarios
from antpath.scenarios.config.loader import Scenario, bundled, load_scenario
from antpath.scenarios.errors import EXIT_BAD_INPUT, EXIT_REGRESSION, ScenarioError, shown
from antpath.scenarios.outputs.files import write_json
from antpath.scenarios.report.baseline_schema import describe, layout_error
from antpath.scenarios.report.tables import table

#: Tracking figure -> (relative tolerance, absolute floor in the figure's unit); see above.
TOLERANCES: dict[str, tuple[float, float]] = {
    "rms_m": (0.10, 1e-5),
    "max_m": (0.10, 1e-5),
    "steady_state_m": (0.10, 1e-5),
    "final_error_m": (0.10, 1e-5),
    "time_to_goal_s": (0.05, 0.05),
    "speed_deviation": (0.10, 0.005),
    "plan_deviation_max_m": (0.10, 1e-4),
}
#: Relative tolerance on the plan's cost and length.
PLAN_RTOL = 1e-9
#: Version of the file layout.
FORMAT = 2
_LIBRARIES = ("numpy", "numba", "pymunk")


class BaselineError(RuntimeError):
    """The baselines folder or a baseline file is missing or unreadable."""


@dataclass(frozen=True)
class Finding:
    """One difference between a baseline and a fresh run.

    Attributes
    ----------
    scenario : str
        ``<scenario>-seed<N>``.
    metric : str
        Figure name (``rms_m``, ``contacts``, ``plan.waypoints_sha256``, ...).
    baseline, new : Any
        The two values.
    tolerance : str
        The allowed change, in words.
    failed : bool
        True for a regression; False for an improvement or a note.
    kind : str
        ``"worse"``, ``"plan changed"``, ``"better"`` or ``"note"``.
    """

    scenario: str
    metric: str
    baseline: Any
    new: Any
    tolerance: str
    failed: bool
    kind: str

    def __str__(self) -> str:
        tag = "FAIL" if self.failed else self.kind
        mm = self.metric in _MM  # tracking errors are printed in millimetres, as by `run`
        unit = " mm" if mm else ""
        return (
            f"{tag}: {self.scenario}: {self.metric} {self.kind}: baseline "
            f"{_show(self.baseline, mm)}{unit} -> new {_show(self.new, mm)}{unit} "
            f"(tolerance {self.tolerance})"
        )


#: Tracking figures stored in metres and printed in millimetres.
_MM = ("rms_m", "max_m", "steady_state_m", "final_error_m", "plan_deviation_max_m")


def _show(v: Any, mm: bool = False) -> str:
    if isinstance(v, float):
        return f"{1000 * v:.6g}" if mm else f"{v:.6g}"
    if isinstance(v, str) and len(v) == 64:  # a sha256: the start is enough to tell them apart
        return v[:12]
    return str(v)


def baselines_dir() -> Path:
    """The repository's ``tests/baselines`` folder (raises :class:`BaselineError` if absent)."""
    d = Path(scenarios.__file__).resolve().parents[1] / "tests" / "baselines"
    if not d.is_dir():
        raise BaselineError(
            f"no baselines folder at {d}: baselines live in a source checkout of antpath "
            "(install it with `pip install -e .`), create them with `antpath baseline --update`"
        )
    return d


def baseline_path(name: str, seed: int) -> Path:
    """Path of the baseline of scenario ``name`` with ``seed``."""
    return baselines_dir() / f"{name}-seed{seed}.json"


def waypoints_sha256(waypoints: np.ndarray) -> str:
    """sha256 of the waypoints as C-ordered little-endian float64 bytes."""
    return hashlib.sha256(np.ascontiguousarray(waypoints, dtype="<f8").tobytes()).hexdigest()


def _num(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def versions() -> dict[str, str]:
    """Versions of Python and of the numerical libraries, and the machine."""
    out = {lib: importlib.metadata.version(lib) for lib in _LIBRARIES}
    out["python"] = platform.python_version()
    out["machine"] = f"{platform.system()} {platform.machine()}"
    return out


def measure(scenario: Scenario) -> dict[str, Any]:
    """Run ``scenario`` headless (no recording, no snapshots) and collect its baseline figures."""
    from antpath.scenarios.loop.runner import run_scenario

    run = run_scenario(scenario, simulate=True, snapshots=False)
    p = run.plan
    out: dict[str, Any] = {
        "format": FORMAT,
        "scenario": scenario.name,
        "seed": scenario.seed,
        "scenario_sha256": hashlib.sha256(Path(scenario.source).read_bytes()).hexdigest(),
        "plan": {
            "status": p.status,
            "cost": _num(p.cost),
            "length": _num(p.length),
            "nodes": len(p.nodes),
            "waypoints_sha256": waypoints_sha256(p.waypoints),
            "smoothed_length": None if run.smoothed is None else _num(run.smoothed.length),
            "smoothed_cost": None if run.smoothed is None else _num(run.smoothed.cost),
        },
        "tracking": None,
        "versions": versions(),
    }
    if run.drive is not None:
        m = run.drive.metrics.to_dict()
        out["tracking"] = {k: m[k] for k in (*TOLERANCES, "contacts", "reached_goal")}
    return out


def _plan_findings(label: str, old: dict[str, Any], new: dict[str, Any]) -> list[Finding]:
    out = []
    for key in ("status", "nodes", "waypoints_sha256"):
        if old[key] != new[key]:
            out.append(
                Finding(label, f"plan.{key}", old[key], new[key], "exact", True, "plan changed")
            )
    for key in ("cost", "length", "smoothed_length", "smoothed_cost"):
        a, b = old.get(key), new.get(key)
        same = a == b or (
            a is not None and b is not None and math.isclose(a, b, rel_tol=PLAN_RTOL, abs_tol=0)
        )
        if not same:
            tol = f"{PLAN_RTOL:g} relative"
            out.append(Finding(label, f"plan.{key}", a, b, tol, True, "plan changed"))
    return out


def _tracking_findings(label: str, old: dict[str, Any], new: dict[str, Any]) -> list[Finding]:
    out = []
    for key, (rel, floor) in TOLERANCES.items():
        # null = undefined (time to goal of a run that stopped short): equal when both are
        a, b = (math.nan if v is None else float(v) for v in (old[key], new[key]))
        unit = " s" if key.endswith("_s") else ""
        tol = f"+{rel:.0%} + {1000 * floor:g} mm" if key in _MM else f"+{rel:.0%} + {floor:g}{unit}"
        if math.isnan(a) and math.isnan(b):
            continue
        if not b <= a * (1.0 + rel) + floor:  # also catches NaN
            out.append(Finding(label, key, a, b, tol, True, "worse"))
        elif b < a * (1.0 - rel) - floor:
            out.append(Finding(label, key, a, b, tol, False, "better"))
    a, b = int(old["contacts"]), int(new["contacts"])
    if b != a:
        out.append(
            Finding(label, "contacts", a, b, "no increase", b > a, "worse" if b > a else "better")
        )
    a, b = bool(old["reached_goal"]), bool(new["reached_goal"])
    if a != b:
        out.append(
            Finding(label, "reached_goal", a, b, "must stay true", a, "worse" if a else "better")
        )
    return out


def compare(old: dict[str, Any], new: dict[str, Any]) -> list[Finding]:
    """Findings of a fresh run ``new`` against baseline ``old`` (both as :func:`measure` gives)."""
    label = f"{old['scenario']}-seed{old['seed']}"
    out = _plan_findings(label, old["plan"], new["plan"])
    if old["tracking"] is not None and new["tracking"] is not None:
        out += _tracking_findings(label, old["tracking"], new["tracking"])
    elif old["tracking"] is not None:
        out.append(
            Finding(
                label, "reached_goal", True, "no run (no path)", "must stay true", True, "worse"
            )
        )
    if old.get("scenario_sha256") != new.get("scenario_sha256"):
        out.append(Finding(label, "scenario file", "recorded", "edited", "-", False, "note"))
    changed = {
        k: f"{v} -> {new['versions'].get(k)}"
        for k, v in old.get("versions", {}).items()
        if new["versions"].get(k) != v
    }
    if changed:
        text = ", ".join(f"{k} {v}" for k, v in changed.items())
        out.append(Finding(label, "versions", "baseline", text, "-", False, "note"))
    return out


def load_baseline(name: str, seed: int) -> dict[str, Any]:
    """Read a baseline file (raises :class:`BaselineError` when missing or unreadable)."""
    path = baseline_path(name, seed)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise BaselineError(
            f"no baseline {path.name} in {path.parent}; create it with "
            f"`antpath baseline --update {name}`"
        ) from None
    except (OSError, ValueError, RecursionError) as exc:
        raise BaselineError(f"cannot read {path}: {exc}") from None
    if isinstance(data, dict) and data.get("format") != FORMAT:
        raise BaselineError(f"{path}: format {shown(data.get('format'))}, expected {FORMAT}")
    problem = layout_error(data, tuple(TOLERANCES))
    if problem is not None:
        raise BaselineError(describe(path, problem))
    return data


def bundled_scenario(name: str, seed: int | None = None) -> Scenario:
    """Load a bundled scenario by name, with its own seed unless ``seed`` is given."""
    names = [p.stem for p in bundled()]
    if name not in names:
        raise ScenarioError(
            "antpath baseline", name, f"not a bundled scenario; bundled: {', '.join(names)}"
        )
    return load_scenario(name, seed=seed)


def check(name: str, seed: int | None = None) -> list[Finding]:
    """Run bundled scenario ``name`` (with its own seed by default) against its baseline."""
    scenario = bundled_scenario(name, seed)
    return compare(load_baseline(scenario.name, scenario.seed), measure(scenario))


def update_baseline(name: str) -> tuple[Path, dict[str, Any]]:
    """Run bundled scenario ``name`` and (re)write its baseline; returns the path and figures."""
    scenario = bundled_scenario(name)
    fresh = measure(scenario)
    path = baseline_path(scenario.name, scenario.seed)
    with_sorted = json.loads(json.dumps(fresh, sort_keys=True))
    write_json(path, with_sorted)
    return path, fresh


def _row(fig: dict[str, Any], status: str) -> list[str]:
    p, t = fig["plan"], fig["tracking"] or {}

    def f(key: str, fmt: str, scale: float = 1.0) -> str:
        v = t.get(key)
        return "-" if v is None else format(scale * v, fmt)

    return [
        f"{fig['scenario']}-seed{fig['seed']}",
        "-" if p["cost"] is None else f"{p['cost']:.6g}",
        str(p["nodes"]),
        p["waypoints_sha256"][:10],
        f("rms_m", ".3g", 1000),
        f("max_m", ".3g", 1000),
        f("steady_state_m", ".3g", 1000),
        f("final_error_m", ".3g", 1000),
        f("time_to_goal_s", ".2f"),
        f("speed_deviation", ".3f"),
        str(t.get("contacts", "-")),
        str(t.get("reached_goal", "-")),
        status,
    ]


_HEADER = (
    "scenario", "cost", "nodes", "wp sha256", "rms mm", "max mm", "steady mm", "final mm",
    "t goal s", "v dev", "contacts", "reached", "status",
)  # fmt: skip


def run_baseline_command(names: list[str] | tuple[str, ...], update: bool = False) -> int:
    """``antpath baseline [--update] [NAMES...]``: print a table; 0 when all pass, else 4.

    With ``update`` the baseline files are rewritten from fresh runs and the exit code is 0.
    A missing baselines folder or file prints one error line and gives exit code 2.
    """
    chosen = list(names) or [p.stem for p in bundled()]
    rows, lines, failed = [], [], 0
    try:
        for name in chosen:
            if update:
                path, fresh = update_baseline(name)
                rows.append(_row(fresh, "updated"))
                lines.append(f"wrote {path}")
                continue
            scenario = bundled_scenario(name)
            old = load_baseline(scenario.name, scenario.seed)
            fresh = measure(scenario)
            found = compare(old, fresh)
            bad = [f for f in found if f.failed]
            failed += bool(bad)
            status = f"FAIL ({len(bad)})" if bad else "ok"
            if any(f.kind == "better" for f in found):
                status += ", better"
            rows.append(_row(fresh, status))
            lines += [str(f) for f in found]
    except BaselineError as exc:
        print(f"antpath: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    print(table(rows, _HEADER))
    for line in lines:
        print(line)
    if failed:
        print(
            f"{failed} of {len(chosen)} scenarios regressed; if the change is intended, run "
            "`antpath baseline --update` and commit the diff of tests/baselines/"
        )
        return EXIT_REGRESSION
    return 0
