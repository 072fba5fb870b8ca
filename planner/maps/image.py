"""Occupancy images (PGM P5 / P2, PNG): pixels to grey levels, and plain images to maps.

A pixel's grey level ``x`` in [0, 255] is the mean of its colour channels (alpha apart; 16-bit
images are scaled to 8 bits). The first image row is the top of the map. A plain image (no
YAML beside it) is read as ROS map_server reads one with its usual settings: ``trinary``,
``negate = 0``, ``occupied_thresh = 0.65``, ``free_thresh = 0.196`` (dark is occupied, white
is free, mid grey such as map_saver's 205 is unknown); its resolution comes from the scenario
(``map.resolution``).
"""

from __future__ import annotations

import io
import warnings
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from antpath.inputs import InputError, read_input
from antpath.planner.body.clearance import field_bytes
from antpath.planner.errors import MapFormatError
from antpath.planner.maps.occupancy import OccupancyMap
from antpath.planner.problem import MAX_MEMORY_BYTES

#: Largest image accepted, in pixels (checked from the header, before decoding).
MAX_PIXELS = 64 * 1024**2
#: Thresholds of a plain image: ROS map_server's usual values.
PLAIN_OCCUPIED = 0.65
PLAIN_FREE = 0.196


def read_grey(path: str | Path) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
    """Grey levels and alpha of a PGM or PNG image, first row = top.

    Parameters
    ----------
    path : str or pathlib.Path
        A ``.pgm`` (P5 binary or P2 plain) or ``.png`` file.

    Returns
    -------
    grey : numpy.ndarray, shape (H, W)
        Mean of the colour channels, in [0, 255].
    alpha : numpy.ndarray, shape (H, W), or None
        Alpha in [0, 255] for images that have it.

    Raises
    ------
    MapFormatError
        Missing, unreadable, not a PGM / PNG, too many pixels, or a decoding error.
    """
    from PIL import Image, UnidentifiedImageError

    try:
        data = read_input(path, what="image")
    except InputError as exc:
        raise MapFormatError(str(exc)) from None
    try:
        with warnings.catch_warnings():  # the size is checked below, against MAX_PIXELS
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            im = Image.open(io.BytesIO(data))
    except Image.DecompressionBombError:
        raise MapFormatError(f"{path}: image has too many pixels (over {MAX_PIXELS:,})") from None
    except (UnidentifiedImageError, OSError, ValueError):
        raise MapFormatError(f"{path}: not a PGM or PNG image (cannot decode it)") from None
    if im.format not in ("PNG", "PPM"):
        raise MapFormatError(f"{path}: a {im.format} image; use PGM (P5 or P2) or PNG")
    w, h = im.size
    if w < 1 or h < 1 or w * h > MAX_PIXELS:
        raise MapFormatError(
            f"{path}: image is {w} x {h} pixels; allowed 1 to {MAX_PIXELS:,} pixels"
        )
    need = decoded_bytes(im.mode, h, w) + field_bytes(h, w)
    if need > MAX_MEMORY_BYTES:
        raise MapFormatError(
            f"{path}: image is {w} x {h} pixels: decoding it and its clearance field would need "
            f"about {need / 1024**3:.1f} GiB, more than the limit of "
            f"{MAX_MEMORY_BYTES / 1024**3:.0f} GiB; crop or downsample the image"
        )
    try:
        im.load()
        return _grey_alpha(im)
    except (OSError, ValueError, SyntaxError) as exc:
        why = " ".join(str(exc).split())
        raise MapFormatError(f"{path}: cannot decode the image ({why})") from None


def decoded_bytes(mode: str, h: int, w: int) -> float:
    """Memory of decoding an image of ``mode`` and ``h x w`` pixels, bytes: the decoded
    pixels (at most 4 bytes a pixel), the float64 grey levels and alpha, and the occupancy
    probability and masks made from them."""
    return float(h) * float(w) * (4 + 8 + (8 if "A" in mode or mode == "P" else 0) + 8 + 3)


def _grey_alpha(im: object) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
    from PIL import Image

    assert isinstance(im, Image.Image)
    if im.mode in ("I", "I;16", "I;16B", "I;16L"):
        a = np.asarray(im, dtype=np.float64)
        return a * (255.0 / 65535.0), None
    if im.mode == "P":
        im = im.convert("RGBA" if "transparency" in im.info else "RGB")
    elif im.mode in ("1", "F", "CMYK", "YCbCr", "HSV", "LAB"):
        im = im.convert("L" if im.mode in ("1", "F") else "RGB")
    a = np.asarray(im)  # as decoded (8 bits a channel): no float64 copy of every channel
    if a.ndim == 2:
        return a.astype(np.float64), None
    has_alpha = im.mode in ("LA", "RGBA", "La", "RGBa", "PA")
    colour = a[..., :-1] if has_alpha else a
    grey = colour.mean(axis=-1, dtype=np.float64)  # exact sums of integers, as before
    return grey, (a[..., -1].astype(np.float64) if has_alpha else None)


def occupancy_probability(grey: NDArray[np.float64], negate: bool) -> NDArray[np.float64]:
    """ROS map_server's ``p``: ``(255 - x) / 255``, or ``x / 255`` with ``negate``."""
    return grey / 255.0 if negate else (255.0 - grey) / 255.0


def load_image_map(path: str | Path) -> OccupancyMap:
    """Read a plain PGM / PNG occupancy image (module docstring); resolution not set.

    Returns
    -------
    OccupancyMap
        ``blocked`` and ``unknown`` with row 0 at the bottom (the image's last row).
    """
    grey, _ = read_grey(path)
    p = occupancy_probability(grey, negate=False)[::-1]
    blocked = p > PLAIN_OCCUPIED
    unknown = ~blocked & ~(p < PLAIN_FREE)
    return OccupancyMap(blocked, unknown, "image", source=str(path))
