"""The ``[map]`` and ``[cost]`` tables of a scenario (metres; checked on construction).

Each is a frozen dataclass bound from its TOML table by :func:`scenarios.config.schema.bind`; a
value out of range raises ``ConfigError`` naming the key and what is allowed.
"""

from __future__ import annotations

from dataclasses import dataclass

from antpath.planner import ConfigError
from antpath.planner.problem import check_weight

#: ``map.unknown`` values: how map cells of unknown occupancy are planned.
UNKNOWN = ("blocked", "free")
#: Largest coordinate magnitude accepted in ``[map]``, metres (beyond it, sums of
#: coordinates, path lengths and time limits lose precision or overflow).
MAX_COORDINATE = 1e9


@dataclass(frozen=True)
class MapConfig:
    """The ``[map]`` table: grid, threats, occupancy, start and goal (metres).

    Parameters
    ----------
    grid : float
        Node spacing ``G`` in metres.
    start, goal : tuple of float
        Positions in metres (snapped to the nearest node).
    bounds : tuple of float or None
        ``(xmin, ymin, xmax, ymax)`` in metres; omit when ``occupancy`` is given.
    threats : tuple of (float, float)
        Threat points in metres; outside the bounds too (exposure reaches in from outside),
        but one farther out than the map's diagonal is warned of.
    threat_radius : float
        Physical radius of a threat post in the simulation, metres.
    safety_radius : float
        No node and no edge closer than this to a threat centre, metres.
    occupancy : str or None
        Map file, relative to the scenario file: a Moving AI ``.map``, a ROS map_server
        ``.yaml`` (with its PGM / PNG image), a ``.png`` / ``.pgm`` image (needs
        ``resolution``), or a ROS 2 bag (folder, ``.mcap`` or ``.db3``) with a
        `nav_msgs/OccupancyGrid` on `topic`. See "Your own maps" in docs/scenarios.md.
    origin : tuple of float or None
        With a `.map` or an image: coordinates of the centre of map cell (col 0, bottom row),
        metres; none means (0, 0). A ROS YAML gives its own origin.
    resolution : float or None
        Map cell size in metres: required for a `.png` / `.pgm` image, optional for a `.map`
        (default: `grid`, one node per cell), given by a ROS YAML itself. A node is blocked
        when any map cell overlapping its `grid` square is.
    unknown : str
        Map cells of unknown occupancy (ROS / image maps): `"blocked"` (default) or `"free"`.
    topic : str or None
        With a bag `occupancy`: the topic of its `nav_msgs/OccupancyGrid` (the last one
        recorded is used); default `/map`.
    """

    grid: float
    start: tuple[float, float]
    goal: tuple[float, float]
    bounds: tuple[float, float, float, float] | None = None
    threats: tuple[tuple[float, float], ...] = ()
    threat_radius: float = 0.3
    safety_radius: float = 1.0
    occupancy: str | None = None
    origin: tuple[float, float] | None = None
    resolution: float | None = None
    unknown: str = "blocked"
    topic: str | None = None

    def __post_init__(self) -> None:
        if self.grid <= 0:
            raise ConfigError("map.grid", f"must be > 0 metres, got {self.grid!r}")
        if self.threat_radius < 0:
            raise ConfigError(
                "map.threat_radius", f"must be >= 0 metres, got {self.threat_radius!r}"
            )
        if self.safety_radius < 0:
            raise ConfigError(
                "map.safety_radius", f"must be >= 0 metres, got {self.safety_radius!r}"
            )
        if self.threats and self.safety_radius < self.threat_radius:
            raise ConfigError(
                "map.safety_radius",
                f"must be >= map.threat_radius = {self.threat_radius:g} m (paths would cross the "
                f"posts), got {self.safety_radius:g}",
            )
        if self.occupancy is not None and not self.occupancy.strip():
            raise ConfigError("map.occupancy", "must name a map file, got an empty string")
        if self.bounds is None and self.occupancy is None:
            raise ConfigError(
                "map.bounds", "give map.bounds = [xmin, ymin, xmax, ymax] or map.occupancy"
            )
        if self.bounds is not None and self.occupancy is not None:
            raise ConfigError("map.bounds", "omit map.bounds when map.occupancy is given")
        if self.occupancy is None:
            for key in ("origin", "resolution", "topic"):
                if getattr(self, key) is not None:
                    raise ConfigError(f"map.{key}", "only with map.occupancy (a map file)")
        if self.resolution is not None and not self.resolution > 0:
            raise ConfigError("map.resolution", f"must be > 0 metres, got {self.resolution!r}")
        if self.unknown not in UNKNOWN:
            raise ConfigError(
                "map.unknown",
                f"must be one of {', '.join(map(repr, UNKNOWN))}, got {self.unknown!r}",
            )
        for key, values in (
            ("map.bounds", self.bounds or ()),
            ("map.start", self.start),
            ("map.goal", self.goal),
            ("map.origin", self.origin or ()),
            ("map.threats", [v for t in self.threats for v in t]),
        ):
            if any(abs(v) > MAX_COORDINATE for v in values):
                raise ConfigError(
                    key,
                    f"coordinates must lie within +-{MAX_COORDINATE:g} m, got {list(values)[:4]}",
                )
        if self.grid > MAX_COORDINATE:
            raise ConfigError("map.grid", f"must be <= {MAX_COORDINATE:g} m, got {self.grid!r}")
        if self.bounds is not None:
            xmin, ymin, xmax, ymax = self.bounds
            if not (xmax > xmin and ymax > ymin):
                raise ConfigError(
                    "map.bounds", f"need xmin < xmax and ymin < ymax, got {list(self.bounds)}"
                )


@dataclass(frozen=True)
class CostConfig:
    """The ``[cost]`` table.

    Parameters
    ----------
    weight : float
        ``k`` of Eq. 1 in [0, 1]: ``k * threat + (1 - k) * length``.
    """

    weight: float = 0.5

    def __post_init__(self) -> None:
        check_weight(self.weight)
