"""Keep numba's on-disk cache coherent across modules.

Numba keys a cached function on its own source file only. A compiled kernel that calls
compiled functions of another module (``colony_kernel.run_iterations`` calls
``local_search``; the closed-loop step calls ``sim`` and ``controller`` kernels) embeds their
code, so editing the callee alone leaves a stale kernel in the cache - one that once wrote
past a buffer after a fix had landed. :func:`ensure_fresh_cache` hashes every source of the
packages involved and drops their cache files when the hash changed.
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from pathlib import Path


def ensure_fresh_cache(folders: Sequence[Path], stamp_name: str) -> bool:
    """Delete the numba cache files of ``folders`` if any of their ``*.py`` sources changed.

    Parameters
    ----------
    folders : sequence of pathlib.Path
        Package folders whose compiled functions call each other.
    stamp_name : str
        File name of the stamp (the sources' sha256) kept in the first folder's
        ``__pycache__``.

    Returns
    -------
    bool
        True when cache files were dropped (or the stamp was first written).
    """
    h = hashlib.sha256()
    for folder in folders:
        for src in sorted(Path(folder).glob("*.py")):
            h.update(src.name.encode())
            h.update(src.read_bytes())
    digest = h.hexdigest()
    stamp = Path(folders[0]) / "__pycache__" / stamp_name
    try:
        if stamp.read_text() == digest:
            return False
    except OSError:
        pass
    try:
        for folder in folders:
            for cached in (Path(folder) / "__pycache__").glob("*.nb[ic]"):
                cached.unlink(missing_ok=True)
        stamp.parent.mkdir(parents=True, exist_ok=True)
        stamp.write_text(digest)
    except OSError:  # a read-only install: numba then uses its own cache location
        pass
    return True
