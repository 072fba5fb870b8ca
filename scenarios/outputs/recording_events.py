"""The events layer of a recording: world changes and re-plans on the ``sim_time`` timeline.

Takes the :class:`~scenarios.loop.online.Replanner` of a finished run as input and logs

* ``world/events/changes``: each added threat (its post and safety circle) or block from its
  ``time`` on, each removed threat crossed out from its ``time`` on;
* ``world/events/log``: one text line per detection, re-plan and swap;
* ``world/events/reference``: the reference being followed (the initial plan, then each joined
  reference from its swap on), and ``world/events/old_reference`` the one it replaced;
* ``world/events/pheromone``: per-node pheromone before each re-plan (at detection) and after
  it (at the swap), uint8 levels of the largest value, with ``stage`` = before / after.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import rerun as rr

from antpath.scenarios.outputs.recording_layers import (
    circle_points,
    depth_format,
    node_image_transform,
    quantise_pheromone,
)

#: Entities of this layer (merged into ``scenarios.outputs.recording.ENTITIES``).
EVENT_ENTITIES: dict[str, str] = {
    "world/events/changes": "added threats and blocks (removed threats crossed) from their time",
    "world/events/log": "detections, re-plans and swaps as text (sim_time)",
    "world/events/reference": "the reference being followed: the plan, then each joined re-plan",
    "world/events/old_reference": "the reference a re-plan replaced (sim_time)",
    "world/events/pheromone": "per-node pheromone before (detection) and after (swap) a re-plan",
}


def _pheromone_image(replanner: Any, plan: Any) -> np.ndarray | None:
    ph = getattr(plan, "final_pheromone", None)
    if ph is None:
        return None
    p = replanner.world.problem
    return ph.tau.sum(axis=1).reshape(p.ny, p.nx).astype(np.float32)


def log_events(rec: rr.RecordingStream, replanner: Any, first_reference: np.ndarray) -> None:
    """Log a run's events (module docstring); ``first_reference`` (m) is the fallback for the
    reference at t = 0 when the re-planner did not record one."""
    sc = replanner.scenario
    m = sc.map
    red = [230, 40, 40]
    shown: list[np.ndarray] = []  # every change so far (the entity shows the latest list)
    for i in sorted(range(len(replanner.records)), key=lambda k: replanner.records[k].event.time):
        r = replanner.records[i]
        ev = r.event
        rec.set_time("sim_time", duration=float(ev.time))
        strips: list[np.ndarray] = []
        if ev.add_threat is not None:
            c = np.asarray(ev.add_threat, dtype=float)
            strips = [circle_points(c, m.threat_radius), circle_points(c, m.safety_radius)]
        elif ev.block is not None:
            for x0, y0, x1, y1 in replanner.block_boxes(ev.block):
                strips.append(np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]))
        elif ev.remove_threat is not None:
            x, y = m.threats[ev.remove_threat]
            d = m.safety_radius
            strips = [np.array([[x - d, y - d], [x + d, y + d]]),
                      np.array([[x - d, y + d], [x + d, y - d]])]  # fmt: skip
        shown += strips
        rec.log("world/events/changes", rr.LineStrips2D(shown, colors=red, radii=0.08))
        rec.log("world/events/log", rr.TextLog(f"event {i}: {ev.kind} (t = {ev.time:g} s)"))
        if np.isfinite(r.detected_s):
            rec.set_time("sim_time", duration=float(r.detected_s))
            ms = 1000 * r.compute_s if np.isfinite(r.compute_s) else float("nan")
            rec.log(
                "world/events/log",
                rr.TextLog(f"event {i} detected; re-plan {ms:.1f} ms, {r.iterations} iterations"),
            )
    p = replanner.world.problem
    stages: list[tuple[float, str, np.ndarray]] = []
    for r in replanner.records:
        if r.pheromone_before is not None and np.isfinite(r.detected_s):
            stages.append((float(r.detected_s), "before", r.pheromone_before))
        after = _pheromone_image(replanner, r.plan) if r.plan is not None else None
        if after is not None and np.isfinite(r.swap_s):
            stages.append((float(r.swap_s), "after", after))
    if stages:
        stages.sort(key=lambda s: s[0])
        levels, f, tau_max = quantise_pheromone(np.stack([s[2] for s in stages]), 16 * 1024**2)
        rec.log(
            "world/events/pheromone",
            rr.DepthImage.from_fields(
                format=depth_format(levels), colormap="viridis", depth_range=[0.0, 255.0]
            ),
            node_image_transform(p.grid, p.xmin, p.ymin, f),
            static=True,
        )
        rec.send_columns(
            "world/events/pheromone",
            indexes=[rr.TimeColumn("sim_time", duration=[s[0] for s in stages])],
            columns=[
                *rr.DepthImage.columns(buffer=levels.reshape(len(levels), -1)),
                *rr.AnyValues.columns(tau_max=tau_max, stage=[s[1] for s in stages]),
            ],
        )
    rec.set_time("sim_time", duration=0.0)
    blue = [0, 200, 255]
    if replanner.first_reference is not None:
        first_reference = replanner.first_reference  # what the robot followed at t = 0
    rec.log("world/events/reference", rr.LineStrips2D([first_reference], colors=blue, radii=0.1))
    old = first_reference
    for t, new in replanner.swaps:
        rec.set_time("sim_time", duration=float(t))
        rec.log("world/events/old_reference", rr.LineStrips2D([old], colors=[120, 120, 120]))
        rec.log("world/events/reference", rr.LineStrips2D([new], colors=blue, radii=0.1))
        rec.log("world/events/log", rr.TextLog(f"new reference swapped in at t = {t:.2f} s"))
        old = new
    if replanner.stopped_short:
        rec.log("world/events/log", rr.TextLog(f"blocked: {replanner.reason}"))
    rec.reset_time()
