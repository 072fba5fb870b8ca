"""The seam between the closed loop and what changes the world while the robot drives.

:func:`scenarios.loop.closed_loop.drive` calls a :class:`Supervisor` once per control tick; the
re-planner of :mod:`scenarios.loop.online` is one. A :class:`Swap` it returns replaces the
reference the controller follows.
"""

from __future__ import annotations

from typing import Any, NamedTuple, Protocol

import numpy as np
from numpy.typing import NDArray

from antpath.controller.pursuit import ReferencePath


class Swap(NamedTuple):
    """A reference swapped in while driving (:class:`Supervisor`).

    ``full`` is the joined reference from the run's start (for the metrics), ``tail`` the
    part from the robot on that the controller follows, ``offset`` the arc length (m) of
    ``tail``'s start on ``full``.
    """

    full: ReferencePath
    tail: ReferencePath
    offset: float


class Supervisor(Protocol):
    """Changes the world and the reference while the robot drives (``scenarios.loop.online``)."""

    def tick(self, t: float, pose: tuple[float, float, float], v: float, s_ref: float,
             ref: ReferencePath, sim: Any) -> Swap | None:  # fmt: skip
        """Once per control tick (``s_ref``: the robot's arc length on ``ref``, the full
        reference); a :class:`Swap` or None."""

    @property
    def stopped_short(self) -> bool:
        """True when the last reference ends at a safe stop, not at the goal."""

    @property
    def holding(self) -> bool:
        """True while the reference ends at a stop from which a plan in flight goes on (an
        escape): reaching its end is not the end of the run."""

    def grid_plan(self) -> NDArray[np.float64]:
        """The grid plans actually followed, joined (for ``plan_deviation_max_m``)."""
