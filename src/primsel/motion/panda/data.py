"""Where the vendored MotionBenchMaker files are, checked against their recorded SHA-256.

The files live in ``data/motionbenchmaker/`` at the top of the repository (their origin,
version and licences: its ``README.md``; ``scripts/fetch_motionbenchmaker.py`` regenerates
them from the registry's sdist). ``SHA256SUMS`` there is the manifest: every read through
:func:`data_file` checks the file against it, so a changed file is an error, not a silent
change of the problems. ``PRIMSEL_MBM_DATA`` names another directory with the same files
(an installed, non-editable package has no repository around it).
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

#: The repository's copy: <repo>/data/motionbenchmaker (the package is installed editable).
REPO_DATA_DIR = Path(__file__).resolve().parents[4] / "data" / "motionbenchmaker"


def data_dir() -> Path:
    """The directory of the vendored files: ``PRIMSEL_MBM_DATA`` if set, else the repo's.

    Returns
    -------
    pathlib.Path
    """
    return Path(os.environ.get("PRIMSEL_MBM_DATA", REPO_DATA_DIR))


def manifest(directory: Path) -> dict[str, str]:
    """File name -> SHA-256 hex digest, read from ``directory/SHA256SUMS``.

    Parameters
    ----------
    directory : pathlib.Path
        A directory with a ``SHA256SUMS`` file in ``sha256sum``'s format.

    Returns
    -------
    dict
    """
    sums = {}
    for line in (directory / "SHA256SUMS").read_text().splitlines():
        if line.strip():
            digest, name = line.split(maxsplit=1)
            sums[name.lstrip("*")] = digest
    return sums


def _checked_bytes(path: Path, digest: str) -> bytes:
    data = path.read_bytes()
    got = hashlib.sha256(data).hexdigest()
    if got != digest:
        raise ValueError(f"{path}: SHA-256 {got} differs from SHA256SUMS ({digest})")
    return data


def data_file(name: str, directory: Path | None = None) -> bytes:
    """The bytes of vendored file ``name``, after checking them against ``SHA256SUMS``.

    Parameters
    ----------
    name : str
        A file listed in the manifest, e.g. ``"problems.tar.bz2"``.
    directory : pathlib.Path, optional
        Default :func:`data_dir`.

    Returns
    -------
    bytes

    Raises
    ------
    FileNotFoundError
        If the directory has no such file or no manifest.
    KeyError
        If the manifest does not list ``name``.
    ValueError
        If the file's SHA-256 differs from the manifest's.
    """
    directory = Path(directory) if directory is not None else data_dir()
    digest = manifest(directory)[name]
    return _checked_bytes((directory / name).resolve(), digest)


__all__ = ["REPO_DATA_DIR", "data_dir", "data_file", "manifest"]
