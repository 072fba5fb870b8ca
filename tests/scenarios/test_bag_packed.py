"""Pose streams serialised and parsed with numpy equal ``rosbags``' own, message by message."""

from __future__ import annotations

import numpy as np
import pytest
from bags import pose_message

from antpath.scenarios.bags import messages as bm
from antpath.scenarios.bags.packed import PackedStream

NS = np.array([0, 1, 999_999_999, 10**9, 16_666_667, 3_600 * 10**9 + 7, 2**40])


def _values(seed: int = 5):
    rng = np.random.default_rng(seed)
    return tuple(rng.uniform(-50, 50, len(NS)) for _ in range(5))


@pytest.mark.parametrize("msgtype", ["nav_msgs/msg/Odometry", "tf2_msgs/msg/TFMessage"])
def test_rows_are_rosbags_own_serialisation(msgtype: str) -> None:
    x, y, h, v, w = _values()
    odom = msgtype.startswith("nav_msgs")
    stream = PackedStream(msgtype)
    rows = stream.rows(NS, x, y, h, v, w) if odom else stream.rows(NS, x, y, h)
    ser = bm.typestore().serialize_cdr
    for k in range(len(NS)):
        msg = (bm.odometry(int(NS[k]), x[k], y[k], h[k], v[k], w[k]) if odom
               else bm.transform(int(NS[k]), x[k], y[k], h[k]))  # fmt: skip
        assert rows[k].tobytes() == bytes(ser(msg, msgtype)), k


@pytest.mark.parametrize("frame", ["map", "odom_frame_x"])
@pytest.mark.parametrize("msgtype", ["nav_msgs/msg/Odometry", "geometry_msgs/msg/PoseStamped",
                                     "geometry_msgs/msg/PoseWithCovarianceStamped"])  # fmt: skip
def test_parse_reads_what_rosbags_reads(msgtype: str, frame: str) -> None:
    x, y, h, v, _ = _values(7)
    ts = bm.typestore()
    rows = zip(NS.tolist(), x, y, h, v, strict=True)
    msgs = [pose_message(msgtype, n, xk, yk, hk, vk, frame) for n, xk, yk, hk, vk in rows]
    raw = [bytes(ts.serialize_cdr(m, msgtype)) for m in msgs]
    first = ts.deserialize_cdr(raw[0], msgtype)
    got = PackedStream(msgtype, frame, getattr(first, "child_frame_id", "")).parse(raw)
    assert got is not None
    assert np.array_equal(got["ns"], NS)
    assert np.array_equal(got["x"], x) and np.array_equal(got["y"], y)
    if msgtype.endswith("Odometry"):
        assert np.array_equal(got["v"], v)
    else:
        assert "v" not in got


def test_parse_refuses_another_layout() -> None:
    ts, t = bm.typestore(), "nav_msgs/msg/Odometry"
    same_length = [pose_message(t, 0, 1.0, 2.0, 0.0), pose_message(t, 1, 1.0, 2.0, 0.0)]
    same_length[1].header.frame_id, same_length[1].child_frame_id = "mab", "base_lin"
    raw = [bytes(ts.serialize_cdr(m, t)) for m in same_length]
    assert len(raw[0]) == len(raw[1])  # the same size, the fields elsewhere
    assert PackedStream(t, "map", "base_link").parse(raw) is None
