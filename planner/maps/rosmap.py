"""Reader for ROS map_server maps: a YAML file naming a PGM or PNG image.

Reference: wiki.ros.org/map_server ("Map format"). Keys: ``image`` (path, relative to the
YAML), ``resolution`` (m/pixel), ``origin`` ``[x, y, yaw]`` (the lower-left corner of the
lower-left pixel, metres; yaw must be 0 here), ``negate`` (0 or 1; ``true``/``false`` too, as
nav2's map_server reads it: an int, else a bool), ``occupied_thresh`` and ``free_thresh``
(in [0, 1]), optional ``mode``. Pixel grey ``x`` gives
``p = (255 - x) / 255`` (``p = x / 255`` with ``negate``), and by ``mode``:

* ``trinary`` (default): ``p > occupied_thresh`` occupied, ``p < free_thresh`` free, else
  unknown;
* ``scale``: as trinary, and any transparent pixel (alpha < 255) is unknown; the graded
  values map_server gives between the thresholds count as unknown here (the planner's cells
  are free or blocked);
* ``raw``: the grey level itself is the occupancy in percent: ``x / 100`` is compared with
  the thresholds as ``p`` is above, ``x > 100`` is unknown (``negate`` does not apply).

Other keys are ignored, as map_server does.
"""

from __future__ import annotations

import math
import os
import re
import reprlib
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from antpath.inputs import InputError, read_input, rebased
from antpath.planner.errors import MapFormatError
from antpath.planner.maps.image import occupancy_probability, read_grey
from antpath.planner.maps.occupancy import OccupancyMap

#: Largest YAML file read, bytes.
MAX_YAML_BYTES = 1024**2
MODES = ("trinary", "scale", "raw")
REQUIRED = ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh")
#: A number as YAML 1.2 (map_server's yaml-cpp) writes it; PyYAML's YAML 1.1 needs a dot.
_YAML12_NUMBER = re.compile(r"[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?")
#: Shows a YAML value in a message, clipped: aliases can make a 1 MiB file a value of 10^9
#: items (``origin: *a`` with nested anchors), whose full ``repr`` is gigabytes.
_SHOWN = reprlib.Repr()
_SHOWN.maxlevel, _SHOWN.maxlist, _SHOWN.maxdict = 2, 4, 4
_SHOWN.maxstring, _SHOWN.maxother, _SHOWN.maxlong = 60, 60, 40


class _DuplicateKey(Exception):
    """A mapping of the map YAML names a key twice (``key``, 1-based ``line``)."""

    def __init__(self, key: Any, line: int) -> None:
        super().__init__(key, line)
        self.key, self.line = key, line


def _strict_loader() -> type:
    """PyYAML's safe loader, read as map_server's yaml-cpp reads the file: a key given twice
    is refused (PyYAML keeps the last one silently), and ``1:30`` stays a string (YAML 1.1's
    base-60 numbers; PyYAML read it as 90), so the number check refuses it."""
    import yaml

    class Loader(yaml.SafeLoader):
        def construct_mapping(self, node: Any, deep: bool = False) -> dict:
            seen: set[Any] = set()
            for key_node, _ in node.value:
                key = self.construct_object(key_node, deep=deep)
                try:
                    if key in seen:
                        raise _DuplicateKey(key, key_node.start_mark.line + 1)
                    seen.add(key)
                except TypeError:  # an unhashable key: PyYAML's own error follows
                    pass
            return super().construct_mapping(node, deep=deep)

    def no_base60(base: Any) -> Any:
        def construct(loader: Any, node: Any) -> Any:
            value = loader.construct_scalar(node)
            return value if ":" in str(value) else base(loader, node)

        return construct

    for tag, base in (("int", yaml.SafeLoader.construct_yaml_int),
                      ("float", yaml.SafeLoader.construct_yaml_float)):  # fmt: skip
        Loader.add_constructor(f"tag:yaml.org,2002:{tag}", no_base60(base))
    return Loader


def _shown(v: Any) -> str:
    """``repr(v)``, clipped to a few items and characters."""
    return _SHOWN.repr(v)


def _number(v: Any, key: str, src: str, what: str = "a finite number") -> float:
    """``v`` as a float; a bool, a non-number or a non-finite number is refused (a string
    that YAML 1.2 reads as a number, such as ``5e-2``, is that number)."""
    if isinstance(v, str) and _YAML12_NUMBER.fullmatch(v):
        v = float(v)  # PyYAML reads YAML 1.1: 5e-2 and 1.0e2 are strings there, numbers for ROS
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
        raise MapFormatError(f"{src}: {key}: must be {what}, got {_shown(v)}")
    return float(v)


def parse_meta(meta: Any, src: str) -> dict[str, Any]:
    """Check a parsed map_server YAML and return its values (typed, defaults filled).

    Raises
    ------
    MapFormatError
        ``"<file>: <key>: <what is wrong>"``.
    """
    if not isinstance(meta, dict):
        raise MapFormatError(f"{src}: expected a YAML mapping with keys {', '.join(REQUIRED)}")
    for key in REQUIRED:
        if key not in meta:
            raise MapFormatError(f"{src}: {key}: missing required key")
    image = meta["image"]
    if not isinstance(image, str) or not image.strip():
        raise MapFormatError(f"{src}: image: must be a file name, got {_shown(image)}")
    resolution = _number(meta["resolution"], "resolution", src)
    if resolution <= 0:
        raise MapFormatError(f"{src}: resolution: must be > 0 metres per pixel, got {resolution}")
    origin = meta["origin"]
    if not isinstance(origin, list) or len(origin) not in (2, 3):
        raise MapFormatError(f"{src}: origin: must be [x, y, yaw] in metres, got {_shown(origin)}")
    unit = ("metres", "metres", "radians")
    x, y, *yaw = (
        _number(v, f"origin[{i}]", src, f"a finite number of {unit[i]}")
        for i, v in enumerate(origin)
    )
    if yaw and yaw[0] != 0:
        raise MapFormatError(
            f"{src}: origin[2]: yaw {_shown(origin[2])} rad is not supported (the grid is "
            "axis-aligned); rotate the image and set yaw to 0"
        )
    negate = meta["negate"]
    # nav2's map_server reads an int, else a bool; 0 and 1 only here (2 is likelier a typo)
    if type(negate) not in (int, bool) or negate not in (0, 1):
        raise MapFormatError(f"{src}: negate: must be 0 or 1 (or false/true), got {_shown(negate)}")
    occ = _number(meta["occupied_thresh"], "occupied_thresh", src)
    free = _number(meta["free_thresh"], "free_thresh", src)
    for key, v in (("occupied_thresh", occ), ("free_thresh", free)):
        if not 0.0 <= v <= 1.0:
            raise MapFormatError(f"{src}: {key}: must be in [0, 1], got {_shown(v)}")
    if free > occ:
        raise MapFormatError(
            f"{src}: free_thresh: must be <= occupied_thresh = {occ:g}, got {free:g}"
        )
    mode = meta.get("mode", "trinary")
    if mode not in MODES:
        raise MapFormatError(f"{src}: mode: must be one of {', '.join(MODES)}, got {_shown(mode)}")
    return {
        "image": image,
        "resolution": resolution,
        "origin": (x, y),
        "negate": bool(negate),
        "occupied_thresh": occ,
        "free_thresh": free,
        "mode": mode,
    }


def classify(
    grey: NDArray[np.float64],
    alpha: NDArray[np.float64] | None,
    *,
    negate: bool,
    occupied_thresh: float,
    free_thresh: float,
    mode: str = "trinary",
) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """Occupied and unknown masks of an image by map_server's rules (module docstring).

    Parameters
    ----------
    grey : numpy.ndarray, shape (H, W)
        Grey levels in [0, 255].
    alpha : numpy.ndarray or None
        Alpha in [0, 255] (``scale`` mode only).
    negate : bool
    occupied_thresh, free_thresh : float
        In [0, 1].
    mode : str
        ``"trinary"``, ``"scale"`` or ``"raw"``.

    Returns
    -------
    blocked, unknown : numpy.ndarray of bool, shape (H, W)
        In image order (row 0 = top); never both True.
    """
    if mode == "raw":
        x = np.rint(grey)
        p = x / 100.0
        over = x > 100
    else:
        p = occupancy_probability(grey, negate)
        over = np.zeros(grey.shape, dtype=bool)
    blocked = (p > occupied_thresh) & ~over
    free = (p < free_thresh) & ~over
    if mode == "scale" and alpha is not None:
        transparent = alpha < 255
        blocked &= ~transparent
        free &= ~transparent
    return blocked, ~blocked & ~free


def load_ros_map(path: str | Path, root: str | Path | None = None) -> OccupancyMap:
    """Read a map_server YAML and its image.

    Parameters
    ----------
    path : str or pathlib.Path
        The YAML; a relative ``image`` is read from its folder.
    root : str or pathlib.Path, optional
        A folder that stands for ``/``: an absolute ``image`` is read below it
        (:func:`antpath.inputs.rebased`; maps shipped to a machine without this one's files).

    Returns
    -------
    OccupancyMap
        Row 0 at the bottom, ``resolution`` from the YAML and ``origin`` at the centre of the
        lower-left pixel (the YAML's corner plus half a pixel).

    Raises
    ------
    MapFormatError
        One line naming the YAML (or the image) and the key.
    """
    import yaml

    path = Path(path)
    src = str(path)
    try:
        text = read_input(path, limit=MAX_YAML_BYTES, what="map YAML").decode("utf-8")
    except InputError as exc:
        raise MapFormatError(str(exc)) from None
    except UnicodeDecodeError:
        raise MapFormatError(f"{src}: not UTF-8 text") from None
    try:
        meta = yaml.load(text, Loader=_strict_loader())  # a SafeLoader subclass
    except _DuplicateKey as exc:
        raise MapFormatError(
            f"{src}: {_shown(exc.key)} is given twice (line {exc.line}); give each key once"
        ) from None
    except yaml.YAMLError as exc:
        line = getattr(getattr(exc, "problem_mark", None), "line", None)
        where = f" at line {line + 1}" if line is not None else ""
        raise MapFormatError(f"{src}: invalid YAML{where}") from None
    except (ValueError, TypeError, AttributeError, RecursionError) as exc:
        # PyYAML's constructors raise these for !!int 'x', a 2001-13-45 date, a 5,000-digit
        # integer, !!timestamp 'x'; its parser recurses once per level of [[[...
        raise MapFormatError(f"{src}: invalid YAML ({_shown(str(exc))})") from None
    m = parse_meta(meta, src)
    name = Path(m["image"])
    image = path.parent / name
    if root is not None and name.is_absolute():
        image = rebased(root, name)
    # not resolve()d: the suffix is the one the YAML names (a link's target may have none),
    # and read_input reports a device, FIFO or link loop (resolve() raised on a loop)
    image = Path(os.path.abspath(image))
    if image.suffix.lower() not in (".pgm", ".png"):
        raise MapFormatError(f"{src}: image: {_shown(m['image'])} must be a .pgm or .png file")
    try:
        grey, alpha = read_grey(image)
    except MapFormatError as exc:
        raise MapFormatError(f"{src}: image: {exc}") from None
    blocked, unknown = classify(
        grey,
        alpha,
        negate=m["negate"],
        occupied_thresh=m["occupied_thresh"],
        free_thresh=m["free_thresh"],
        mode=m["mode"],
    )
    res = m["resolution"]
    ox, oy = m["origin"]
    return OccupancyMap(
        blocked=blocked[::-1].copy(),
        unknown=unknown[::-1].copy(),
        kind="ros",
        resolution=res,
        origin=(ox + 0.5 * res, oy + 0.5 * res),
        source=src,
        image=str(image),
    )
