"""Many fixed-layout messages at once: pose streams serialised and parsed with numpy.

A pose stream (``nav_msgs/Odometry``, ``tf2_msgs/TFMessage``, ``geometry_msgs/PoseStamped``,
``PoseWithCovarianceStamped``) differs from message to message only in its stamp, position,
orientation and speeds; with the same frame names every message has the same CDR layout.
``rosbags`` serialises one template message; the byte offset of each varying field is found by
serialising it again with that field changed. Writing patches the rows of a numpy array of the
template's bytes (:meth:`PackedStream.rows`); reading takes the fields out of rows of the same
length whose bytes before the position (CDR header aside: frame names, their lengths)
equal the template's (:meth:`PackedStream.parse`), so the layout is known to be the same.
Tests compare both with ``rosbags``' own serialisation and parsing.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from antpath.scenarios.bags import messages as bm

#: The varying fields: (name, dtype).
FIELDS = (("sec", "<i4"), ("nanosec", "<u4"), ("x", "<f8"), ("y", "<f8"), ("qz", "<f8"),
          ("qw", "<f8"), ("v", "<f8"), ("omega", "<f8"))  # fmt: skip
#: Byte at which a message's header stamp starts (after the 4-byte CDR encapsulation).
_STAMP_AT = 4


def _template(msgtype: str, frame: str, child: str) -> Callable[[dict[str, float]], Any]:
    """A builder of ``msgtype`` messages from the :data:`FIELDS` values (0 when not given)."""
    ty = bm.typestore().types

    def build(values: dict[str, float]) -> Any:
        f = {name: values.get(name, 0) for name, _ in FIELDS}
        if msgtype == "nav_msgs/msg/Odometry":
            msg = bm.odometry(0, f["x"], f["y"], 0.0, f["v"], f["omega"])
            msg.child_frame_id = child
            h, q = msg.header, msg.pose.pose.orientation
        elif msgtype == "tf2_msgs/msg/TFMessage":
            msg = bm.transform(0, f["x"], f["y"], 0.0)
            msg.transforms[0].child_frame_id = child
            h, q = msg.transforms[0].header, msg.transforms[0].transform.rotation
        else:
            p = bm.pose(f["x"], f["y"], 0.0)
            if msgtype == "geometry_msgs/msg/PoseWithCovarianceStamped":
                p = ty["geometry_msgs/msg/PoseWithCovariance"](pose=p, covariance=np.zeros(36))
            msg = ty[msgtype](header=bm.header(0), pose=p)
            h, q = msg.header, (p.pose if hasattr(p, "pose") else p).orientation
        h.frame_id = frame
        h.stamp.sec, h.stamp.nanosec = int(f["sec"]), int(f["nanosec"])
        q.z, q.w = float(f["qz"]), float(f["qw"])
        return msg

    return build


class PackedStream:
    """Serialise or parse many messages of one type and frames (module docstring).

    Parameters
    ----------
    msgtype : str
        ``nav_msgs/msg/Odometry``, ``tf2_msgs/msg/TFMessage``,
        ``geometry_msgs/msg/PoseStamped`` or ``geometry_msgs/msg/PoseWithCovarianceStamped``.
    frame, child : str
        Header frame and (odometry, tf) child frame.
    """

    def __init__(
        self, msgtype: str, frame: str = bm.MAP_FRAME, child: str = bm.ROBOT_FRAME
    ) -> None:
        self.msgtype = msgtype
        build = _template(msgtype, frame, child)
        ser = bm.typestore().serialize_cdr
        base = np.frombuffer(bytes(ser(build({}), msgtype)), dtype=np.uint8)
        self.base, self.offsets = base, {}
        for name, dt in FIELDS:
            size = np.dtype(dt).itemsize
            mark = 0x5A3C1E0F if size == 4 else 1.2345678901234567e300
            changed = np.flatnonzero(
                np.frombuffer(bytes(ser(build({name: mark}), msgtype)), dtype=np.uint8) != base
            )
            if len(changed) == 0:
                continue  # not in this message (tf and poses have no speeds)
            if len(changed) != size or changed[-1] - changed[0] != size - 1:
                raise RuntimeError(f"{msgtype}: field {name} is not at one fixed offset")
            self.offsets[name] = (int(changed[0]), dt)

    def rows(
        self, ns: NDArray[np.int64], x: ArrayLike, y: ArrayLike, heading: ArrayLike,
        v: ArrayLike | None = None, omega: ArrayLike | None = None,
    ) -> NDArray[np.uint8]:  # fmt: skip
        """One serialised message per sample, shape (T, bytes).

        Parameters
        ----------
        ns : numpy.ndarray of int64
            Stamps, ns.
        x, y : array_like
            Positions, m.
        heading : array_like
            Headings, rad.
        v, omega : array_like, optional
            Forward speed (m/s) and yaw rate (rad/s), for odometry.
        """
        h = 0.5 * np.asarray(heading, dtype=float)
        values = {"sec": ns // bm.NS, "nanosec": ns % bm.NS, "x": x, "y": y, "qz": np.sin(h),
                  "qw": np.cos(h), "v": v, "omega": omega}  # fmt: skip
        out = np.tile(self.base, (len(ns), 1))
        for name, (off, dt) in self.offsets.items():
            col = np.ascontiguousarray(values[name], dtype=dt)
            out[:, off : off + col.itemsize] = col.view(np.uint8).reshape(len(ns), -1)
        return out

    def parse(self, raw: list[bytes]) -> dict[str, NDArray[Any]] | None:
        """The fields of serialised messages, or None when any has another layout.

        Returns
        -------
        dict of str to numpy.ndarray, or None
            ``ns`` (stamps, ns), ``x``, ``y`` (m), ``qz``, ``qw`` and, for odometry, ``v``
            (m/s) and ``omega`` (rad/s).
        """
        n, size = len(raw), len(self.base)
        if n == 0 or any(len(r) != size for r in raw):
            return None
        rows = np.frombuffer(b"".join(raw), dtype=np.uint8).reshape(n, size)
        # the CDR header and the frame names (lengths, text, padding) up to the position
        fixed = np.r_[0:_STAMP_AT, _STAMP_AT + 8 : self.offsets["x"][0]]
        if not (rows[:, fixed] == self.base[fixed]).all():
            return None
        out: dict[str, NDArray[Any]] = {}
        for name, (off, dt) in self.offsets.items():
            out[name] = rows[:, off : off + np.dtype(dt).itemsize].copy().view(dt).reshape(n)
        out["ns"] = out.pop("sec").astype(np.int64) * bm.NS + out.pop("nanosec")
        return out
