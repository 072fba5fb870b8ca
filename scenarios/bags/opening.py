"""Open a ROS 2 bag with ``rosbags`` and take one topic's messages, refusing bad input.

Every refusal is one :class:`~scenarios.errors.ScenarioError` naming the bag, the topic and
what is allowed (no such bag, not a bag, no messages, no such topic, wrong type, a message
that cannot be decoded).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from antpath.scenarios.bags.messages import typestore
from antpath.scenarios.errors import ScenarioError, safe_text


def open_bag(path: Path) -> Any:
    """An open ``rosbags`` reader of the bag folder (or ``.mcap`` / ``.db3`` file) ``path``."""
    from rosbags.rosbag2 import Reader, ReaderError

    src = safe_text(str(path))
    if not path.exists():
        raise ScenarioError(src, "", "no such bag (give a bag folder, .mcap or .db3 file)")
    try:
        reader = Reader(path)
        reader.open()
    except (ReaderError, OSError, ValueError, KeyError, TypeError) as exc:
        raise ScenarioError(src, "", f"not a readable ROS 2 bag: {safe_text(str(exc))}") from None
    if reader.message_count == 0:
        reader.close()
        raise ScenarioError(src, "", "the bag holds no messages")
    return reader


def connections(reader: Any, src: str, topic: str, allowed: tuple[str, ...]) -> list[Any]:
    conns = [c for c in reader.connections if c.topic == topic]
    if not conns:
        have = ", ".join(sorted({c.topic for c in reader.connections}))
        raise ScenarioError(src, topic, f"no such topic in the bag (topics: {have})")
    bad = sorted({c.msgtype for c in conns} - set(allowed))
    if bad:
        raise ScenarioError(src, topic, f"has type {bad[0]}; allowed: {', '.join(allowed)}")
    return conns


def raw_messages(reader: Any, conns: list[Any], src: str, topic: str) -> list[tuple[int, str, Any]]:
    """``(bag time ns, type, serialised message)`` of ``conns``, in bag order."""
    out = [(int(t), c.msgtype, raw) for c, t, raw in reader.messages(connections=conns)]
    if not out:
        raise ScenarioError(src, topic, "the topic has no messages")
    return out


def decode(raw: list[tuple[int, str, Any]], src: str, topic: str) -> list[tuple[int, Any]]:
    """``(bag time ns, message)``; an undecodable message is bad input."""
    de = typestore().deserialize_cdr
    try:
        return [(t, de(data, msgtype)) for t, msgtype, data in raw]
    except Exception as exc:  # a corrupt message: rosbags raises its own and struct errors
        raise ScenarioError(
            src, topic, f"a message cannot be decoded: {safe_text(str(exc))}"
        ) from None


def messages(reader: Any, conns: list[Any], src: str, topic: str) -> list[tuple[int, Any]]:
    """``(bag time ns, message)`` of ``conns``."""
    return decode(raw_messages(reader, conns, src, topic), src, topic)


def custom_data(reader: Any) -> dict[str, str]:
    """The bag's ``custom_data`` (rosbags keeps it on the directory reader's metadata)."""
    meta = getattr(getattr(reader, "storage", None), "metadata", None)
    return dict(getattr(meta, "custom", None) or {}) if meta is not None else {}
