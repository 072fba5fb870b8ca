"""The outputs of ``antpath run``: JSON summary, ``.rrd`` recording, three CSVs and the
optional ROS 2 bag folder, as a set.

Every file is written under a temporary name in its folder and all are renamed onto their
names only once every one is complete (:func:`scenarios.outputs.files.output_set`): a failed
write, a full disk or a Ctrl-C midway leaves none of the new files (and any older ones untouched),
never a recording without its JSON or a JSON naming CSVs that are not there. ``--json -``
(standard output), a device or a FIFO cannot be taken back: it is written once every file is
complete and before any is renamed onto its name, so a device that fails (``/dev/full``, a
FIFO whose reader left) leaves none of the files either.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from antpath.scenarios.errors import ScenarioError
from antpath.scenarios.outputs.files import is_stdout, json_text, output_set

#: Key of the ``scenario`` block naming :func:`settings_digest` (``plot --run`` checks it).
SETTINGS_KEY = "settings_sha256"


def settings_digest(scenario: Any) -> str:
    """sha256 (first 16 hex digits) of every setting a run depends on besides name and seed.

    Over the bound tables (map, cost, planner, robot, controller, faults, sensing, replan),
    the events and the node occupancy: the same scenario with the same ``--set`` values gives
    the same digest wherever it is run from; any other value of any key, another.
    """
    import hashlib

    h = hashlib.sha256()
    s = scenario
    for part in (s.map, s.cost, s.planner, s.robot, s.controller, s.faults, s.sensing,
                 s.replan, s.events, s.node_origin):  # fmt: skip
        h.update(repr(part).encode("utf-8") + b"\0")
    if s.blocked is not None:
        h.update(repr(s.blocked.shape).encode() + s.blocked.tobytes())
    return h.hexdigest()[:16]


@dataclass(frozen=True)
class RunOutputs:
    """Where one run's outputs go.

    Attributes
    ----------
    summary : pathlib.Path
        ``<out>/<name>.json``.
    recording : pathlib.Path or None
        ``<out>/<name>.rrd``; None with ``--no-record``.
    csvs : dict of str to pathlib.Path
        ``waypoints_csv``, ``trajectory_csv`` and ``reference_csv`` (the JSON ``files`` keys).
    json : pathlib.Path or None
        The ``--json`` target (``-``: standard output).
    bag : pathlib.Path or None
        The ``--bag`` folder (a ROS 2 bag, :mod:`scenarios.bags.write`); None without it.
    bag_storage : str
        ``"mcap"`` or ``"sqlite3"``.
    """

    summary: Path
    recording: Path | None
    csvs: dict[str, Path]
    json: Path | None = None
    bag: Path | None = None
    bag_storage: str = "mcap"

    @classmethod
    def in_folder(cls, out: Path, name: str, record: bool, json: Path | None) -> RunOutputs:
        """The outputs of scenario ``name`` in folder ``out``."""
        csvs = {k: out / f"{name}_{k.removesuffix('_csv')}.csv"
                for k in ("waypoints_csv", "trajectory_csv", "reference_csv")}  # fmt: skip
        return cls(out / f"{name}.json", out / f"{name}.rrd" if record else None, csvs, json)

    def check_bag(self, inputs: list[tuple[str, Path]]) -> None:
        """Refuse an unusable ``--bag`` folder before any work (a file, a folder that is not
        a bag, one of the file outputs, or holding one of the run's ``inputs``)."""
        if self.bag is None:
            return
        from antpath.scenarios.outputs.folders import check_folder_output

        check_folder_output(self.bag, "--bag", "metadata.yaml")
        bag = Path(os.path.realpath(self.bag))
        for _, path, _ in self.checked():
            if str(path) != "-" and Path(os.path.realpath(path)) == bag:
                raise ScenarioError("--bag", "", f"{self.bag} is also a file output of this run")
        for what, path in inputs:
            real = Path(os.path.realpath(path))
            if real == bag or bag in real.parents:
                raise ScenarioError("--bag", "", f"{self.bag} holds this run's {what}")

    def checked(self) -> list[tuple[str, Path, bool]]:
        """``(option, path, special_ok)`` of every output
        (:func:`scenarios.outputs.files.check_outputs`)."""
        out = [("--out", self.recording, False)] if self.recording is not None else []
        out += [("--out", p, False) for p in (self.summary, *self.csvs.values())]
        if self.json is not None:
            out.append(("--json", self.json, True))
        return out


def write_run_outputs(run: Any, targets: RunOutputs) -> list[Path]:
    """Write a solved run's outputs as one set (module docstring).

    Parameters
    ----------
    run : RunResult
        A run whose plan has a path (and so a drive).
    targets : RunOutputs

    Returns
    -------
    list of pathlib.Path
        The outputs written: recording, CSVs, JSON summary, ``--json``.
    """
    from antpath.scenarios.outputs.exports import (
        write_reference_csv,
        write_trajectory_csv,
        write_waypoints_csv,
    )

    smoothed = run.smoothed is not None
    csvs = {k: v for k, v in targets.csvs.items() if k != "reference_csv" or smoothed}
    # the JSON texts first: a figure that cannot be serialised fails before any file is written
    data = run.to_dict()
    data["scenario"][SETTINGS_KEY] = settings_digest(run.scenario)
    texts = {}
    for target in (targets.summary, targets.json):
        if target is None:
            continue
        if is_stdout(target):
            files = {k: str(v) for k, v in csvs.items()}
        else:  # CSV paths relative to the JSON's own folder
            files = {k: os.path.relpath(v, Path(target).parent) for k, v in csvs.items()}
        texts[target] = json_text(data | {"files": files})
    with output_set() as outputs:
        if targets.recording is not None:
            from antpath.scenarios.outputs.recording import write_recording

            outputs.write(targets.recording, lambda tmp: write_recording(
                tmp, run.scenario, run.graph, run.plan, run.drive, smoothed=run.smoothed,
                replanner=run.replanner, shown_as=targets.recording))  # fmt: skip
        outputs.write(
            csvs["waypoints_csv"],
            lambda tmp: write_waypoints_csv(tmp, run.plan.waypoints, run.plan.nodes),
        )
        outputs.write(
            csvs["trajectory_csv"], lambda tmp: write_trajectory_csv(tmp, run.drive.trajectory)
        )
        if smoothed:
            outputs.write(
                csvs["reference_csv"], lambda tmp: write_reference_csv(tmp, run.smoothed.reference)
            )
        if targets.bag is not None:
            from antpath.scenarios.bags.write import write_bag

            outputs.folder(targets.bag, lambda tmp: write_bag(tmp, run, targets.bag_storage))
        for target, text in texts.items():
            outputs.text(target, text)
    return outputs.written
