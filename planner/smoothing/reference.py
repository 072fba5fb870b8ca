"""The dense reference a controller follows: position, heading, curvature and arc length.

A :class:`Reference` is a polyline sampled densely enough (a few centimetres) that its chords
stand for the curve; each sample carries the curve's own tangent heading and curvature, so a
controller can feed the curvature forward instead of estimating it from the chords. Sharp
corners that could not be rounded, and a start heading that differs from the path, are
``stops``: the robot stops there and turns in place.

The type is made to be cut and joined (re-planning while driving): :meth:`Reference.pose_at`
interpolates a pose at any arc length, :meth:`Reference.head` keeps the part up to an arc
length, and :meth:`Reference.splice` joins a new reference at a point of the current one,
refusing a jump in position or heading.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from antpath._polyline import distinct_points

#: Largest position (m) and heading (rad) jump :meth:`Reference.splice` accepts by default.
SPLICE_POSITION_TOL = 1e-6
SPLICE_HEADING_TOL = 1e-6


def wrap(angle: ArrayLike) -> NDArray[np.float64]:
    """Angles wrapped into ``[-pi, pi)``."""
    return (np.asarray(angle, dtype=np.float64) + np.pi) % (2.0 * np.pi) - np.pi


@dataclass(frozen=True, eq=False)
class Reference:
    """A dense reference path (SI units, world frame).

    Attributes
    ----------
    x, y : numpy.ndarray, shape (M,)
        Sample positions, m (M >= 2, consecutive samples distinct).
    heading : numpy.ndarray, shape (M,)
        Tangent heading of the curve at each sample, rad (unwrapped along the path). At a stop
        sample it is the heading of arrival; the departure heading is ``heading[i + 1]``.
    curvature : numpy.ndarray, shape (M,)
        Signed curvature at each sample, 1/m (positive turning left).
    s : numpy.ndarray, shape (M,)
        Arc length along the chords from the first sample, m (strictly increasing, s[0] = 0).
    stops : numpy.ndarray of int, shape (K,)
        Sample indices where the robot stops and turns in place (sharp corners; 0 for a start
        heading to turn to), sorted; the goal (last sample) is not listed.
    """

    x: NDArray[np.float64]
    y: NDArray[np.float64]
    heading: NDArray[np.float64]
    curvature: NDArray[np.float64]
    s: NDArray[np.float64]
    stops: NDArray[np.int64]

    def __post_init__(self) -> None:
        arrays = {}
        for name in ("x", "y", "heading", "curvature", "s"):
            a = np.array(getattr(self, name), dtype=np.float64).reshape(-1)
            arrays[name] = a
        m = len(arrays["x"])
        if m < 2 or any(len(a) != m for a in arrays.values()):
            raise ValueError("a reference needs at least two samples, all arrays of one length")
        if not all(np.all(np.isfinite(a)) for a in arrays.values()):
            raise ValueError("reference samples must be finite")
        if arrays["s"][0] != 0.0 or np.any(np.diff(arrays["s"]) <= 0.0):
            raise ValueError("reference arc length must start at 0 and strictly increase")
        stops = np.unique(np.asarray(self.stops, dtype=np.int64).reshape(-1))
        if len(stops) and (stops[0] < 0 or stops[-1] >= m - 1):
            raise ValueError("stop indices must lie in [0, M - 1)")
        arrays["stops"] = stops
        for name, a in arrays.items():
            a.setflags(write=False)
            object.__setattr__(self, name, a)

    # -- construction --------------------------------------------------------------------
    @classmethod
    def from_polyline(cls, points: ArrayLike, stop_angle: float = math.inf) -> Reference:
        """A reference along a polyline's straight chords (curvature 0).

        Parameters
        ----------
        points : array_like, shape (N, 2)
            Vertices, m (consecutive duplicates are dropped; two distinct points needed).
        stop_angle : float
            Vertices turning by at least this much (rad) become stops; ``inf`` means none.
        """
        p = distinct_points(points)
        d = np.diff(p, axis=0)
        h = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
        heading = np.concatenate((h[:1], h))  # the heading of arrival at each vertex
        turn = np.zeros(len(p))
        turn[1:-1] = wrap(np.diff(h))
        stops = np.flatnonzero(np.abs(turn) >= stop_angle)
        s = np.concatenate(([0.0], np.cumsum(np.hypot(d[:, 0], d[:, 1]))))
        return cls(p[:, 0], p[:, 1], heading, np.zeros(len(p)), s, stops)

    # -- queries -------------------------------------------------------------------------
    @property
    def length(self) -> float:
        """Arc length along the chords, m."""
        return float(self.s[-1])

    @property
    def points(self) -> NDArray[np.float64]:
        """Sample positions, shape (M, 2), m."""
        return np.column_stack((self.x, self.y))

    def index_at(self, s: float) -> int:
        """Index ``i`` of the chord holding arc length ``s`` (``s[i] <= s < s[i + 1]``)."""
        i = int(np.searchsorted(self.s, s, side="right")) - 1
        return min(max(i, 0), len(self.s) - 2)

    def pose_at(self, s: float) -> tuple[float, float, float, float]:
        """``(x, y, heading, curvature)`` interpolated at arc length ``s`` (clamped), SI."""
        s = min(max(float(s), 0.0), self.length)
        i = self.index_at(s)
        f = (s - self.s[i]) / (self.s[i + 1] - self.s[i])
        x = self.x[i] + f * (self.x[i + 1] - self.x[i])
        y = self.y[i] + f * (self.y[i + 1] - self.y[i])
        k0, k1 = self.curvature[i], self.curvature[i + 1]
        if k0 == 0.0 and k1 == 0.0:  # a straight chord: its own direction
            dx, dy = self.x[i + 1] - self.x[i], self.y[i + 1] - self.y[i]
            ref = self.heading[i + 1]
            h = ref + float(wrap(math.atan2(dy, dx) - ref))
            if f == 0.0 and i in set(self.stops.tolist()):
                h = self.heading[i]  # on a stop vertex: the heading of arrival
            return float(x), float(y), float(h), 0.0
        h = self.heading[i] + f * (self.heading[i + 1] - self.heading[i])
        k = k0 + f * (k1 - k0)
        return float(x), float(y), float(h), float(k)

    # -- cutting and joining ---------------------------------------------------------------
    def head(self, s: float) -> Reference:
        """The part of this reference from its start to arc length ``s`` (0 < s <= length)."""
        if not 0.0 < s <= self.length:
            raise ValueError(f"cut point {s!r} m outside (0, {self.length:g}]")
        i = self.index_at(s)
        x, y, h, k = self.pose_at(s)
        keep = slice(0, i + 1)
        if s - self.s[i] <= 1e-9 and i > 0:  # the cut falls on sample i itself
            keep = slice(0, i)
        xs = np.append(self.x[keep], x)
        ys = np.append(self.y[keep], y)
        hs = np.append(self.heading[keep], h)
        ks = np.append(self.curvature[keep], k)
        ss = np.append(self.s[keep], s)
        stops = self.stops[self.stops < len(xs) - 1]
        return Reference(xs, ys, hs, ks, ss, stops)

    def splice(
        self,
        at: float,
        other: Reference,
        position_tol: float = SPLICE_POSITION_TOL,
        heading_tol: float = SPLICE_HEADING_TOL,
    ) -> Reference:
        """This reference up to arc length ``at``, then ``other``.

        ``other`` must start at :meth:`pose_at` ``(at)``: within ``position_tol`` metres and
        ``heading_tol`` rad (unless ``other`` starts with a stop, i.e. a turn in place, where
        only the position must match). Its arc length and heading continue this one's.

        Raises
        ------
        ValueError
            On a jump in position or heading at the join.
        """
        x, y, h, _ = self.pose_at(at)
        jump = math.hypot(other.x[0] - x, other.y[0] - y)
        if jump > position_tol:
            raise ValueError(f"the new reference starts {jump:.3g} m from the join point")
        turn = float(wrap(other.heading[0] - h))
        starts_with_turn = len(other.stops) and other.stops[0] == 0
        if abs(turn) > heading_tol and not starts_with_turn:
            raise ValueError(f"the new reference starts {turn:.3g} rad off the heading at the join")
        base = self.head(at) if at > 0.0 else None
        dh = h + turn - other.heading[0]  # continue the unwrapped heading
        if base is None:
            return Reference(other.x, other.y, other.heading + dh, other.curvature, other.s,
                             other.stops)  # fmt: skip
        n = len(base.s) - 1  # the join sample is base's last and other's first
        stops = np.concatenate((base.stops, other.stops + n))
        return Reference(
            np.concatenate((base.x[:n], other.x)),
            np.concatenate((base.y[:n], other.y)),
            np.concatenate((base.heading[:n], other.heading + dh)),
            np.concatenate((base.curvature[:n], other.curvature)),
            np.concatenate((base.s[:n], other.s + base.s[n])),
            stops,
        )
