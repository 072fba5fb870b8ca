"""The closed loop's compiled physics step: wheel PI (controller) feeding the drive (sim).

A module of its own so that the kernel's cache depends on its callees alone
(:func:`antpath._numba.kernel_key`), not on the closed loop's Python.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from antpath._numba import njit
from antpath.controller.pid import pi_step
from antpath.sim.drive import encoder, wheel_forces


@njit(cache=True)
def pi_drive_step(
    heading: float,
    vx: float,
    vy: float,
    omega: float,
    p: NDArray[np.float64],
    cbuf: NDArray[np.float64],
) -> tuple[float, float, float]:
    """One physics step of wheel PI + drive (cacheable, for :meth:`Simulator.run_kernel`)."""
    wl, wr = encoder(heading, vx, vy, omega, p)
    dl, dr = pi_step(cbuf, wl, wr)
    return wheel_forces(heading, vx, vy, omega, dl, dr, p)
