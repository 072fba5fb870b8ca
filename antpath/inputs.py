"""Bounded reads of input files: regular files only, size checked before reading.

Every file antpath reads on a user's behalf (scenario TOML, occupancy maps of any format) goes
through :func:`read_input`, so a FIFO cannot hang a run, ``/dev/zero`` cannot fill the memory
and a 2 GB file is refused from its size before a byte is read. The module imports nothing
beyond the standard library, so the planner, the scenarios and any map reader can share it.
"""

from __future__ import annotations

import errno
import os
import stat
from collections.abc import Iterator
from pathlib import Path

#: Largest scenario file read, bytes (scenario files are a few kB).
MAX_SCENARIO_BYTES = 4 * 1024**2
#: Largest map file read, bytes (the biggest Moving AI benchmark maps are about 1.6 MB).
MAX_MAP_BYTES = 64 * 1024**2


class InputError(ValueError):
    """An input file cannot be read safely; the message names the file and why."""


def _kind(mode: int) -> str:
    for test, name in (
        (stat.S_ISDIR, "a folder"),
        (stat.S_ISFIFO, "a FIFO (named pipe)"),
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
        (stat.S_ISSOCK, "a socket"),
    ):
        if test(mode):
            return name
    return "not a regular file"


def _size(n: int) -> str:
    return f"{n / 1024**2:.1f} MiB" if n >= 1024**2 else f"{n:,} bytes"


def _open_checked(path: Path, limit: int, what: str) -> int:
    """A read-only descriptor of ``path`` once it is known to be a regular file of at most
    ``limit`` bytes (checked by ``stat`` before the open and ``fstat`` after it)."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise InputError(f"{path}: {what} not found") from None
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            raise InputError(f"{path}: {what} is a loop of symbolic links") from None
        raise InputError(f"{path}: cannot read the {what} ({exc.strerror})") from None
    except ValueError as exc:  # embedded NUL in the path
        raise InputError(f"{path!r}: invalid {what} path ({exc})") from None
    if not stat.S_ISREG(st.st_mode):
        raise InputError(f"{path}: the {what} is {_kind(st.st_mode)}; give a regular file")
    if st.st_size > limit:
        raise InputError(
            f"{path}: the {what} is {_size(st.st_size)}, more than the limit of {_size(limit)}"
        )
    try:
        # O_NONBLOCK: a FIFO swapped in after the stat cannot block the open
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        raise InputError(f"{path}: cannot read the {what} ({exc.strerror})") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise InputError(f"{path}: the {what} is {_kind(st.st_mode)}; give a regular file")
    except BaseException:
        os.close(fd)
        raise
    return fd


def read_input(path: str | Path, limit: int = MAX_MAP_BYTES, what: str = "input file") -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes.

    Parameters
    ----------
    path : str or pathlib.Path
        The file (symbolic links are followed; a loop is an error).
    limit : int
        Largest accepted size in bytes (default :data:`MAX_MAP_BYTES`), checked with ``stat``
        before reading; at most
        ``limit + 1`` bytes are ever read (a file growing while read is refused too).
    what : str
        What the file is, for messages (``"scenario file"``, ``"map file"``).

    Returns
    -------
    bytes

    Raises
    ------
    InputError
        If the file is missing, not a regular file (folder, FIFO, device, socket), a
        symbolic-link loop, larger than ``limit`` or unreadable. The message is one line.
    """
    path = Path(path)
    fd = _open_checked(path, limit, what)
    try:
        chunks, total = [], 0
        while total <= limit:
            chunk = os.read(fd, min(1024**2, limit + 1 - total))
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
    except OSError as exc:
        raise InputError(f"{path}: cannot read the {what} ({exc.strerror})") from None
    finally:
        os.close(fd)
    if total > limit:
        raise InputError(f"{path}: the {what} is more than the limit of {_size(limit)}")
    return b"".join(chunks)


def input_lines(path: str | Path, limit: int, what: str = "input file") -> Iterator[bytes]:
    """The lines of a regular file of at most ``limit`` bytes, read as they are needed.

    The same checks as :func:`read_input`, for files too large to hold in memory at once (a
    long run's trajectory CSV); a line longer than 1 MiB ends the file with an error.

    Raises
    ------
    InputError
        As :func:`read_input`, or on a line longer than 1 MiB.
    """
    path = Path(path)
    fd = _open_checked(path, limit, what)
    with os.fdopen(fd, "rb") as fh:
        total = 0
        try:
            while line := fh.readline(1024**2 + 1):
                total += len(line)
                if len(line) > 1024**2:
                    raise InputError(f"{path}: the {what} has a line longer than 1 MiB")
                if total > limit:  # grew while read
                    raise InputError(f"{path}: the {what} is more than the limit of {_size(limit)}")
                yield line
        except OSError as exc:
            raise InputError(f"{path}: cannot read the {what} ({exc.strerror})") from None


def read_text_input(path: str | Path, limit: int, what: str = "input file") -> str:
    """:func:`read_input` decoded as UTF-8 (a leading byte-order mark is dropped)."""
    data = read_input(path, limit, what)
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(
            f"{path}: the {what} is not UTF-8 text (byte {exc.start} is 0x{data[exc.start]:02x})"
        ) from None


def rebased(root: str | Path, name: str | Path) -> Path:
    """Where the absolute path ``name`` lies when the folder ``root`` stands for ``/``.

    Files shipped to a machine that does not share this one's (a sweep's remote worker, see
    :func:`scenarios.config.map_files.materialise`) are written there below a temporary folder; an
    absolute path a scenario or a map YAML names is then read below it. ``name`` is
    normalised first (``/a/../b`` is ``/b``), so the result never leaves ``root``.
    """
    return Path(root).joinpath(*Path(os.path.normpath(name)).parts[1:])
