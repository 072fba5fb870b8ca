"""The one door for input files: scenarios, maps, images, run results.

Every file antpath reads on a user's behalf goes through :func:`read_input`, which refuses
what is not a regular file (a folder, a FIFO, a device) and what is larger than a limit
*before* reading a byte, so a typo pointing at ``/dev/zero`` or a 10 GB file fails at once
with one line instead of hanging or filling memory.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

#: Largest input file read by default, bytes (a 4096 x 4096 8-bit image is 16 MiB).
MAX_INPUT_BYTES = 64 * 1024**2


class InputFileError(ValueError):
    """An input file is missing, not a regular file, too large or unreadable.

    The message starts with the path and says what is wrong.
    """


def read_input(path: str | Path, *, limit: int = MAX_INPUT_BYTES, what: str = "file") -> bytes:
    """Read a whole input file after checking it is a regular file of at most ``limit`` bytes.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    limit : int
        Largest accepted size in bytes.
    what : str
        What the file is, for messages (``"map file"``, ``"image"``).

    Returns
    -------
    bytes
        The file's contents.

    Raises
    ------
    InputFileError
        Naming the path: not found, not a regular file, larger than ``limit``, unreadable.
    """
    path = Path(path)
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise InputFileError(f"{path}: {what} not found") from None
    except OSError as exc:
        raise InputFileError(f"{path}: cannot read {what} ({exc.strerror})") from None
    if not stat.S_ISREG(st.st_mode):
        kind = "a folder" if stat.S_ISDIR(st.st_mode) else "not a regular file"
        raise InputFileError(f"{path}: {what} is {kind}")
    if st.st_size > limit:
        raise InputFileError(
            f"{path}: {what} is {st.st_size:,} bytes, more than the limit of {limit:,}"
        )
    try:
        with open(path, "rb") as f:
            data = f.read(limit + 1)
    except OSError as exc:
        raise InputFileError(f"{path}: cannot read {what} ({exc.strerror})") from None
    if len(data) > limit:  # grew since the stat
        raise InputFileError(f"{path}: {what} is more than the limit of {limit:,} bytes")
    return data
