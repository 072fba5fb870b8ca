"""What one run produced (:class:`RunResult`): its status, why it did not simply reach the
goal, and its JSON summary."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from antpath.planner import Graph, PlanResult, Smoothed
from antpath.scenarios.config.loader import Scenario


@dataclass(frozen=True, eq=False)
class RunResult:
    """Everything one run produced.

    Attributes
    ----------
    scenario : Scenario
    graph : Graph
    plan : PlanResult
    drive : DriveResult or None
        The closed-loop simulation (None when the plan has no path or simulation was off).
    smoothed : Smoothed or None
        The smoothed plan (None without a path).
    """

    scenario: Scenario
    graph: Graph
    plan: PlanResult
    drive: Any = None
    smoothed: Smoothed | None = None
    replanner: Any = None

    @property
    def status(self) -> str:
        """``"reached"``, ``"blocked"`` (a safe stop: no path remained), ``"contact"`` (the
        body touched a post, a blocked cell or the wall: a failure, goal reached or not),
        ``"timeout"``, or ``"no_path"`` / ``"not_driven"`` when there was no drive (no plan,
        or planning only)."""
        if self.replanner is not None and self.replanner.stopped_short:
            return "blocked"
        if self.drive is None:
            return "not_driven" if self.plan.solved else "no_path"
        if self.drive.contact_list:
            return "contact"
        return "reached" if self.drive.metrics.reached_goal else "timeout"

    @property
    def reason(self) -> str:
        """Why the run did not simply reach the goal (empty when it did): the safe stop, the
        first contact, or where the robot was when the time ran out."""
        status = self.status
        if status == "blocked":
            return self.replanner.reason
        if status == "contact":
            return contact_reason(self.drive)
        if status == "timeout":
            return timeout_reason(self.drive)
        return ""

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary: scenario identification, the grid (snapped start and goal),
        plan, tracking figures and events."""
        from antpath.scenarios.config.lattice import grid_report

        s = self.scenario
        plan = self.plan.to_dict()
        sm = self.smoothed
        if sm is not None:
            plan["smoothed_length"] = float(sm.length)
            plan["smoothed_cost"] = float(sm.cost)
            plan["smoothing"] = {"corners": sm.corners, "slowed": sm.slowed, "sharp": sm.sharp}
        out: dict[str, Any] = {
            "scenario": {"name": s.name, "seed": s.seed, "source": str(s.source),
                         "corners": s.controller.corners, "sensing": s.sensing.profile},
            "grid": grid_report(s, self.graph.problem).to_dict(),
            "plan": plan,
        }  # fmt: skip
        if self.drive is not None:
            out["tracking"] = {
                **self.drive.metrics.to_dict(),
                "status": self.status,
                "reason": self.reason,
                "contact_list": [c.to_dict() for c in self.drive.contact_list],
            }
        if self.replanner is not None:
            out["events"] = [r.to_dict() for r in self.replanner.records]
            out["replan_warnings"] = list(self.replanner.warnings)
        return out


#: How far (m) the robot must move to count as moving, for the "stuck since" of a timeout.
STUCK_DISTANCE = 0.05


def contact_reason(drive: Any) -> str:
    """The first contact of a drive (time, where, what) and how many there were."""
    c = drive.contact_list[0]
    what = {"post": "a threat post", "box": "a blocked map cell", "wall": "the map's edge"}
    n = len(drive.contact_list)
    reached = "the goal was reached" if drive.metrics.reached_goal else "the goal was not reached"
    return (
        f"the robot touched {what.get(c.what, c.what)} at t = {c.t:.2f} s at ({c.x:.2f}, "
        f"{c.y:.2f}) m (robot centre ({c.robot_x:.2f}, {c.robot_y:.2f}) m); {n} contact(s) in "
        f"all; {reached}"
    )


def timeout_reason(drive: Any) -> str:
    """Where the robot was when the time limit ran out, and since when it had not moved."""
    traj, m = drive.trajectory, drive.metrics
    xy = np.column_stack((traj.x, traj.y))
    far = np.flatnonzero(np.hypot(*(xy - xy[-1]).T) > STUCK_DISTANCE)
    since = float(traj.t[far[-1] + 1]) if len(far) and far[-1] + 1 < len(xy) else float(traj.t[0])
    text = (
        f"time limit {drive.time_limit_s:.1f} s; the robot ended {m.final_error_m:.2f} m from "
        "the goal"
    )
    if traj.t[-1] - since > 1.0:
        text += f", stuck (moved less than {STUCK_DISTANCE * 100:g} cm) since t = {since:.1f} s"
    return text
