"""Atomic file output: write under a temporary name in the same folder, then rename.

A job killed mid-write never leaves a half-written file under its final name.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from contextlib import contextmanager
from pathlib import Path

import numpy as np


@contextmanager
def atomic_path(path, suffix: str | None = None):
    """Yield a temporary path beside ``path``; rename it to ``path`` on success.

    Parameters
    ----------
    path : str or path-like
        Final file name; its folder is created if missing.
    suffix : str, optional
        Suffix of the temporary name (default: that of ``path``, so libraries that
        dispatch on the extension write the right format).

    Yields
    ------
    pathlib.Path
        The temporary file (created empty); it is renamed to ``path`` when the block
        exits normally and deleted when it raises.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(
        dir=path.parent, prefix=f".{path.name}.", suffix=suffix or path.suffix
    )
    os.close(fd)
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def save_npz(path, **arrays) -> None:
    """Write ``arrays`` to a compressed ``.npz`` file, atomically.

    Parameters
    ----------
    path : str or path-like
        Target file.
    **arrays : array_like
        The arrays, stored under their keyword names.
    """
    with atomic_path(path) as tmp, open(tmp, "wb") as fh:
        np.savez_compressed(fh, **arrays)


def load_npz(path) -> dict[str, np.ndarray]:
    """Read every array of an ``.npz`` file into memory (no pickled objects allowed).

    Parameters
    ----------
    path : str or path-like
        An ``.npz`` file.

    Returns
    -------
    dict of str to ndarray
        The arrays by name.
    """
    with np.load(path, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


def write_json(path, obj) -> None:
    """Write ``obj`` as indented JSON with sorted keys and a final newline, atomically.

    Parameters
    ----------
    path : str or path-like
        Target file.
    obj : object
        JSON-serialisable data; numpy scalars and arrays are converted by
        :func:`json_default`.
    """
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(obj, indent=2, sort_keys=True, default=json_default) + "\n")


def read_json(path):
    """Parse a JSON file.

    Parameters
    ----------
    path : str or path-like
        A JSON file.

    Returns
    -------
    object
        The decoded value.
    """
    return json.loads(Path(path).read_text())


def write_text(path, text: str) -> None:
    """Write ``text`` to ``path`` atomically.

    Parameters
    ----------
    path : str or path-like
        Target file.
    text : str
        The content, written as is.
    """
    with atomic_path(path) as tmp:
        tmp.write_text(text)


def write_csv(path, df, float_format: str = "%.6g") -> None:
    """Write a data frame as CSV without its index, atomically.

    Parameters
    ----------
    path : str or path-like
        Target file.
    df : pandas.DataFrame
        The table.
    float_format : str
        printf-style format of floats (default six significant digits).
    """
    with atomic_path(path) as tmp:
        df.to_csv(tmp, index=False, float_format=float_format)


def write_manifest(path, files) -> None:
    """Write a tab-separated manifest of ``files``: path, size in bytes, SHA-256.

    The record of what a study target built, so a reader can check that the files they
    recompute from are the ones the run wrote.

    Parameters
    ----------
    path : str or path-like
        Target file.
    files : iterable of str or path-like
        The files, listed in this order with the paths as given.
    """
    lines = ["path\tbytes\tsha256"]
    for f in files:
        data = Path(f).read_bytes()
        lines.append(f"{f}\t{len(data)}\t{hashlib.sha256(data).hexdigest()}")
    write_text(path, "\n".join(lines) + "\n")


def json_default(o):
    """JSON encoding of numpy scalars and arrays (the ``default=`` hook of ``json.dumps``).

    Parameters
    ----------
    o : object
        A value ``json`` cannot encode itself.

    Returns
    -------
    int, float, bool or list
        The Python equivalent of a numpy integer, float, bool or array.

    Raises
    ------
    TypeError
        For any other type.
    """
    if isinstance(o, np.integer):
        return int(o)
    if isinstance(o, np.floating):
        return float(o)
    if isinstance(o, np.bool_):
        return bool(o)
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")
