"""Where antpath's compiled kernels are cached: a per-user folder keyed by version and sources.

Numba's own ``cache=True`` writes beside the sources (``__pycache__``), which fails on a
read-only install, is ignored by other users and outlives ``pip uninstall``; and it keys a
cached function on its own file only, although a kernel embeds the compiled code of the
kernels it calls in other modules. Here every antpath kernel is cached under

    <root>/<version>-<sha256 of the kernel sources, first 12 hex digits>/

The kernel sources (:func:`kernel_sources`) are the modules that compile kernels (they import
``njit`` from here) and the modules they import upper-case constants from (numba freezes
global arrays and numbers into the machine code; functions a kernel calls are kernels
themselves, and classes never enter compiled code). Editing any other file compiles nothing.

where ``<root>`` is ``$NUMBA_CACHE_DIR/antpath`` when that variable is set, else the user's
cache folder (``platformdirs.user_cache_dir("antpath")``, e.g. ``~/.cache/antpath``), else a
folder of the user's own in the system's temporary directory (``antpath-cache-<uid>``, mode
0700; skipped when it exists but belongs to someone else or is open to others). A new
version or any edited kernel source means a new folder, so nothing is ever deleted at import and no
stale kernel is loaded.
When no folder is writable at all, kernels are compiled in memory on every run (slow, but
working). The first compile of a process prints one line on stderr (where to, and that it
happens once); loading cached kernels prints nothing. ``ANTPATH_QUIET_COMPILE=1`` silences it.
Kernel modules use :func:`njit` (and :data:`prange`) from here instead of numba's own.

numba is imported through :func:`antpath._numba_import.import_numba`, which defers the
packages (scipy, and in the ``antpath`` command also PyYAML and cffi) that only slow its start.
"""

from __future__ import annotations

import functools
import glob
import hashlib
import importlib.util
import os
import re
import stat
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

from antpath import _startup
from antpath._numba_import import import_numba

import_numba()

import numba  # noqa: E402
from numba.core import caching, event  # noqa: E402

from antpath import _plain_calls  # noqa: E402 - imports numba

#: ``numba.prange``, for kernel modules (so that numba is always imported through here).
prange = numba.prange

_ROOT: Path | None = None
_RESOLVED = False
_NOTICE_SHOWN = False
_COMPILES = 0


def compiles() -> int:
    """How many antpath kernel overloads this process has compiled (not loaded from cache)."""
    return _COMPILES


@functools.cache
def _source_dirs() -> list[Path]:
    """The folders of the installed ``antpath`` packages (wheel or editable layout)."""
    import antpath

    dirs = [Path(antpath.__file__).resolve().parent]
    for name in ("planner", "sim", "controller", "scenarios"):
        spec = importlib.util.find_spec(f"antpath.{name}")
        if spec is not None and spec.submodule_search_locations:
            dirs.append(Path(next(iter(spec.submodule_search_locations))).resolve())
    return dirs


def _module_files() -> dict[str, Path]:
    """Every antpath module's dotted name and file: the root package's own files and each
    subpackage's, its own subpackages included (``scenarios/loop/``, ...), data folders not."""
    out: dict[str, Path] = {}
    for folder in _source_dirs():
        if folder.name == "antpath":  # the root package: its own files (the others below)
            out.update({f"antpath.{src.stem}": src for src in sorted(folder.glob("*.py"))})
            continue
        for src in sorted(folder.rglob("*.py")):
            rel = src.relative_to(folder).with_suffix("").parts
            if "data" in rel[:-1]:
                continue
            out["antpath." + ".".join((folder.name, *rel))] = src
    return out


def _label(src: Path) -> str:
    """A source file's name in the hashes: its path from its package's folder."""
    for folder in _source_dirs():
        if folder.name != "antpath" and src.is_relative_to(folder):
            return f"{folder.name}/{src.relative_to(folder).as_posix()}"
    return f"antpath/{src.name}"


def source_key() -> str:
    """``<version>-<hash>``: the version of this installation's code, every source counted
    (a sweep's results are reused only by the same code; the kernel cache uses
    :func:`kernel_key`).

    Returns
    -------
    str
        The package version and the first 12 hex digits of a sha256 over the names and
        bytes of every ``*.py`` file of the antpath packages.
    """
    from antpath._version import __version__

    h = hashlib.sha256()
    for src in _module_files().values():
        h.update(_label(src).encode())
        h.update(src.read_bytes())
    return f"{__version__}-{h.hexdigest()[:12]}"


#: ``from antpath.X import a, b`` or ``from antpath.X import (a, b)``, at any indentation.
_IMPORT = re.compile(r"^[ \t]*from[ \t]+(antpath\.[\w.]+)[ \t]+import[ \t]+(\([^)]*\)|[^\n#]+)",
                     re.MULTILINE)  # fmt: skip


def _antpath_imports(text: str) -> list[tuple[str, list[str]]]:
    """``(module, names)`` of each ``from antpath.X import names`` in a module's source (a
    text scan: parsing every source with ``ast`` cost about a second at each start)."""
    out = []
    for module, names in _IMPORT.findall(text):
        items = names.strip("()").replace("\n", " ").split(",")
        out.append((module, [n.split(" as ")[0].strip() for n in items if n.strip()]))
    return out


@functools.cache
def kernel_sources() -> tuple[Path, ...]:
    """The files whose contents the compiled kernels depend on (module docstring).

    Returns
    -------
    tuple of pathlib.Path
        Every antpath module that imports ``njit`` from :mod:`antpath._numba`, with the
        antpath modules it imports upper-case names (constants) from, sorted.
    """
    by_module = _module_files()
    out: set[Path] = set()
    for src in by_module.values():
        imports = _antpath_imports(src.read_text(encoding="utf-8", errors="replace"))
        if not any(m == "antpath._numba" and "njit" in names for m, names in imports):
            continue
        out.add(src)
        for module, names in imports:
            if module in by_module and any(n.isupper() for n in names):
                out.add(by_module[module])
    return tuple(sorted(out))


def kernel_key() -> str:
    """``<version>-<hash>``: the cache folder's key, over the :func:`kernel_sources` only.

    Returns
    -------
    str
        The package version and the first 12 hex digits of a sha256 over the folder names,
        file names and bytes of the kernel sources.
    """
    from antpath._version import __version__

    h = hashlib.sha256()
    for src in kernel_sources():
        h.update(_label(src).encode())
        h.update(src.read_bytes())
    return f"{__version__}-{h.hexdigest()[:12]}"


def _candidates() -> list[Path]:
    env = os.environ.get("NUMBA_CACHE_DIR")
    if env:
        return [Path(env) / "antpath"]
    out: list[Path] = []
    try:
        import platformdirs

        out.append(Path(platformdirs.user_cache_dir("antpath", appauthor=False)))
    except Exception:  # pragma: no cover - platformdirs is a dependency
        pass
    uid = os.getuid() if hasattr(os, "getuid") else os.getpid()
    out.append(Path(tempfile.gettempdir()) / f"antpath-cache-{uid}")
    return out


def _private(root: Path) -> bool:
    """Create ``root`` (mode 0700) or check it is this user's own folder, closed to others.

    The temporary directory is shared: a folder planted there by another user could hold
    machine code this process would load, so it is used only when it is a real directory
    (no symlink), owned by this user and not writable by group or others.
    """
    try:
        root.mkdir(mode=0o700, exist_ok=True)
        st = os.lstat(root)
    except OSError:
        return False
    owner = os.getuid() if hasattr(os, "getuid") else st.st_uid
    return stat.S_ISDIR(st.st_mode) and st.st_uid == owner and not st.st_mode & 0o022


def _writable(folder: Path) -> bool:
    try:
        folder.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=folder).close()
    except OSError:
        return False
    return True


def cache_dir() -> Path | None:
    """The folder this process caches compiled kernels in, or None when none is writable.

    Returns
    -------
    pathlib.Path or None
        ``<root>/<version>-<hash>`` (:func:`kernel_key`, see the module docstring); created on
        first call.
    """
    global _ROOT, _RESOLVED
    if not _RESOLVED:
        _RESOLVED = True
        key = kernel_key()
        for root in _candidates():
            folder = root / key
            if root.name.startswith("antpath-cache-") and not _private(root):
                continue  # a shared temporary folder someone else made: never load from it
            if _writable(folder):
                _ROOT = folder
                break
    return _ROOT


def _notice() -> None:
    """One line on stderr, once per process, when an antpath kernel is about to compile."""
    global _NOTICE_SHOWN
    if _NOTICE_SHOWN or os.environ.get("ANTPATH_QUIET_COMPILE") == "1":
        return
    _NOTICE_SHOWN = True
    folder = cache_dir()
    where = (
        f"into {folder} (20-60 s on 2 cores, once per version)"
        if folder is not None
        else "in memory: no writable cache folder, so every run compiles (set NUMBA_CACHE_DIR)"
    )
    print(f"antpath: compiling kernels {where}", file=sys.stderr, flush=True)


class _CompileListener(event.Listener):
    """Numba's ``numba:compile`` event fires on a cache miss only, just before compiling."""

    def on_start(self, ev: event.Event) -> None:
        dispatcher = ev.data.get("dispatcher") if isinstance(ev.data, dict) else None
        module = getattr(getattr(dispatcher, "py_func", None), "__module__", "")
        if module.startswith("antpath."):
            global _COMPILES
            _COMPILES += 1
            _startup.resume_gc()  # a compile makes garbage cycles: collect them again
            _notice()

    def on_end(self, ev: event.Event) -> None:
        pass


class AntpathCacheLocator(caching._SourceFileBackedLocatorMixin, caching._CacheLocator):
    """Numba cache locator for antpath's own kernels (see the module docstring)."""

    def __init__(self, py_func: Any, py_file: str) -> None:
        self._py_file = py_file
        self._lineno = py_func.__code__.co_firstlineno
        root = cache_dir()
        assert root is not None  # from_function checks first
        self._cache_path = str(root / self.get_suitable_cache_subpath(py_file))

    def get_cache_path(self) -> str:
        """The folder of this function's cache files."""
        return self._cache_path

    @classmethod
    def from_function(cls, py_func: Any, py_file: str) -> AntpathCacheLocator | None:
        """A locator for ``py_func`` when it is an antpath kernel and a folder is writable.

        An antpath kernel is one of an ``antpath.*`` module or one whose file lies in the
        antpath sources (also when imported by mistake under another name): numba's own
        locators would write beside the sources.
        """
        module = getattr(py_func, "__module__", "") or ""
        folder = Path(py_file).resolve().parent
        inside = any(folder.is_relative_to(d) for d in _source_dirs())
        ours = module.startswith("antpath.") or inside
        if not ours or cache_dir() is None:
            return None
        return super().from_function(py_func, py_file)


_plain_calls.install()  # one compile per kernel and argument types (see that module)

if AntpathCacheLocator not in caching.CacheImpl._locator_classes:
    caching.CacheImpl._locator_classes.insert(0, AntpathCacheLocator)
    event.register("numba:compile", _CompileListener())

_numba_load_overload = caching.Cache.load_overload
_DAMAGE_SHOWN = False


def _remove_damaged(cache_file: Any) -> None:
    """Remove one function's cache files (index, data, numba's leftover temporary files); a
    folder found under one of their names (inside antpath's own cache folder) goes too."""
    import shutil

    index = Path(cache_file._index_path)
    stem = index.name.removesuffix(".nbi")
    for path in index.parent.glob(f"{glob.escape(stem)}.*"):
        if path.suffix in (".nbi", ".nbc") or ".tmp." in path.name:
            try:
                if path.is_dir() and not path.is_symlink():
                    shutil.rmtree(path)
                else:
                    path.unlink()
            except OSError:
                pass


def _load_overload_or_recompile(self: Any, sig: Any, target_context: Any) -> Any:
    """Numba's cache load, where a damaged cache file (cut short by a crash or a full disk
    during a compile: an empty ``.nbi``, a truncated ``.nbc``) is removed and the kernel
    compiled again, with one line on stderr per process (instead of an ``EOFError`` or
    ``UnpicklingError`` on every later command)."""
    global _DAMAGE_SHOWN
    try:
        return _numba_load_overload(self, sig, target_context)
    except Exception:  # any unreadable entry: compile again
        cache_file = getattr(self, "_cache_file", None)
        if cache_file is None or not isinstance(self._impl.locator, AntpathCacheLocator):
            raise
        _remove_damaged(cache_file)
        if not _DAMAGE_SHOWN:
            _DAMAGE_SHOWN = True
            print(
                f"antpath: a damaged kernel cache file in {Path(cache_file._index_path).parent}"
                " was removed; compiling that kernel again",
                file=sys.stderr,
                flush=True,
            )
        return None


if caching.Cache.load_overload is _numba_load_overload:
    caching.Cache.load_overload = _load_overload_or_recompile

_numba_save_overload = caching.Cache.save_overload


def _save_overload_or_skip(self: Any, sig: Any, data: Any) -> None:
    """Numba's cache save, where a full disk or ``ulimit -f`` skips caching, not the run."""
    try:
        _numba_save_overload(self, sig, data)
    except OSError:  # the kernel is compiled and works; it is only not cached this time
        pass


if caching.Cache.save_overload is _numba_save_overload:
    caching.Cache.save_overload = _save_overload_or_skip


def njit(*args: Any, **kwargs: Any) -> Callable[..., Any]:
    """``numba.njit``, caching into :func:`cache_dir` (or not at all when none is writable).

    Parameters
    ----------
    *args, **kwargs
        As for ``numba.njit``.

    Returns
    -------
    callable
        The decorator, or the compiled dispatcher when called on a function.
    """
    if kwargs.get("cache") and cache_dir() is None:
        kwargs["cache"] = False
    return numba.njit(*args, **kwargs)
