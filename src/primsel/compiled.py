"""Where numba keeps the package's compiled functions: a cache keyed by their sources.

numba's on-disk cache (``cache=True``) is keyed by the file of each compiled function
only. A kernel inlines functions of other modules (the batch check, the collision and
certification routines), and editing one of those leaves the kernel's cache valid in
numba's eyes: the next run would execute the old code. So the package points numba at a
cache directory named by a hash of every package module that uses numba; a change to any
of them starts a fresh cache, and an unchanged package reuses the compiled code.

:func:`use_source_keyed_cache` runs when :mod:`primsel` is imported, before any compiled
module is; a ``NUMBA_CACHE_DIR`` set by the user stays the base directory.
"""

from __future__ import annotations

import hashlib
import os
import sys
from pathlib import Path

#: The package's source directory.
PACKAGE_DIR = Path(__file__).resolve().parent


def compiled_sources(package_dir: Path = PACKAGE_DIR) -> list[Path]:
    """The package modules that use numba, sorted by path.

    Parameters
    ----------
    package_dir : pathlib.Path
        The package's source directory.

    Returns
    -------
    list of pathlib.Path
        Every ``*.py`` below ``package_dir`` whose text mentions ``numba``.
    """
    return sorted(p for p in package_dir.rglob("*.py") if b"numba" in p.read_bytes())


def source_key(files: list[Path], package_dir: Path = PACKAGE_DIR) -> str:
    """A short hash of the files' relative paths and contents.

    Parameters
    ----------
    files : list of pathlib.Path
        The files, e.g. :func:`compiled_sources`.
    package_dir : pathlib.Path
        The directory the paths are taken relative to.

    Returns
    -------
    str
        16 hex digits of a SHA-256; equal for equal sources anywhere on disk.
    """
    h = hashlib.sha256()
    for f in files:
        h.update(f.relative_to(package_dir).as_posix().encode())
        h.update(b"\0")
        h.update(f.read_bytes())
        h.update(b"\0")
    return h.hexdigest()[:16]


def compiled_cache_dir(package_dir: Path = PACKAGE_DIR, base: str | None = None) -> Path:
    """The cache directory of the package's current sources.

    Parameters
    ----------
    package_dir : pathlib.Path
        The package's source directory.
    base : str, optional
        The base directory; default the one :func:`use_source_keyed_cache` remembered
        (``PRIMSEL_NUMBA_BASE``), else ``NUMBA_CACHE_DIR`` when the user set one; an empty
        base means ``<package_dir>/__pycache__/numba``.

    Returns
    -------
    pathlib.Path
        ``<base>/primsel-<source key>``.
    """
    if base is None:  # once set, NUMBA_CACHE_DIR is ours: the user's base is remembered
        base = os.environ.get("PRIMSEL_NUMBA_BASE", os.environ.get("NUMBA_CACHE_DIR", ""))
    root = Path(base) if base else package_dir / "__pycache__" / "numba"
    return root / f"primsel-{source_key(compiled_sources(package_dir), package_dir)}"


def use_source_keyed_cache() -> Path:
    """Point numba's cache at :func:`compiled_cache_dir` (before numba compiles anything).

    The base is remembered in ``PRIMSEL_NUMBA_BASE``, so a subprocess that inherits the
    environment derives its directory from the same base, not from this one.

    Returns
    -------
    pathlib.Path
        The directory numba now caches in.
    """
    if "PRIMSEL_NUMBA_BASE" not in os.environ:
        os.environ["PRIMSEL_NUMBA_BASE"] = os.environ.get("NUMBA_CACHE_DIR", "")
    path = compiled_cache_dir()
    os.environ["NUMBA_CACHE_DIR"] = str(path)
    numba = sys.modules.get("numba")
    if numba is not None:  # imported before primsel: its config has read the environment
        numba.config.CACHE_DIR = str(path)
    return path


__all__ = ["compiled_cache_dir", "compiled_sources", "source_key", "use_source_keyed_cache"]
