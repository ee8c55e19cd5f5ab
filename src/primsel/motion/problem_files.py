"""Disc problems and waypoint paths as arrays, for ``.npz`` files.

Problems become padded arrays with their obstacle counts (:func:`pack_problems`), ragged
paths one array of points with offsets (:func:`pack_paths`); the inverses give back equal
problems and paths. The study's files (``problems.npz``, ``library.npz``, ``data.npz``)
hold these arrays.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from primsel.motion.problems import Problem


def pack_problems(problems: Sequence[Problem]) -> dict[str, np.ndarray]:
    """Problems as padded arrays for .npz storage: centres (n, M, 2), radii (n, M), counts (n,).

    Parameters
    ----------
    problems : sequence of Problem
        The problems, in order.

    Returns
    -------
    dict
        ``centres`` float64 (n, M, 2) and ``radii`` float64 (n, M), M the largest obstacle
        count, padded with NaN; ``counts`` int64 (n,) obstacles per problem; ``n_rejected``
        int64 (n,) the sampler's rejection counts.
    """
    n = len(problems)
    m = max((p.n_obstacles for p in problems), default=0)
    centres = np.full((n, m, 2), np.nan)
    radii = np.full((n, m), np.nan)
    counts = np.zeros(n, dtype=np.int64)
    rejected = np.zeros(n, dtype=np.int64)
    for i, p in enumerate(problems):
        k = p.n_obstacles
        centres[i, :k] = p.centres
        radii[i, :k] = p.radii
        counts[i] = k
        rejected[i] = p.n_rejected
    return {"centres": centres, "radii": radii, "counts": counts, "n_rejected": rejected}


def unpack_problems(
    centres: np.ndarray, radii: np.ndarray, counts: np.ndarray, n_rejected: np.ndarray | None = None
) -> list[Problem]:
    """Inverse of :func:`pack_problems`.

    Parameters
    ----------
    centres : numpy.ndarray
        Padded centres (n, M, 2).
    radii : numpy.ndarray
        Padded radii (n, M).
    counts : numpy.ndarray
        Obstacles per problem (n,), ``0 <= counts[i] <= M``; padding beyond them is ignored.
    n_rejected : numpy.ndarray, optional
        Rejection counts (n,); None means 0 for every problem.

    Returns
    -------
    list of Problem
        Problem i has the first ``counts[i]`` obstacles of row i (copies).

    Raises
    ------
    ValueError
        If the shapes do not match or a count is out of range; ``Problem`` raises it too for
        non-finite or non-positive obstacle values.
    """
    centres = np.asarray(centres, dtype=np.float64)
    radii = np.asarray(radii, dtype=np.float64)
    counts = np.asarray(counts, dtype=np.int64)
    n = counts.shape[0]
    if centres.ndim != 3 or centres.shape[0] != n or centres.shape[2] != 2:
        raise ValueError(f"centres must have shape ({n}, M, 2), got {centres.shape}")
    if radii.shape != centres.shape[:2]:
        raise ValueError(f"radii must have shape {centres.shape[:2]}, got {radii.shape}")
    if np.any(counts < 0) or np.any(counts > centres.shape[1]):
        raise ValueError("obstacle counts out of range of the padded arrays")
    rej = np.zeros(n, dtype=np.int64) if n_rejected is None else np.asarray(n_rejected)
    return [
        Problem(
            centres[i, : counts[i]].copy(), radii[i, : counts[i]].copy(), n_rejected=int(rej[i])
        )
        for i in range(n)
    ]


def pack_paths(paths: Sequence[np.ndarray | None], dim: int = 4) -> dict[str, np.ndarray]:
    """Ragged (m_i, dim) paths as ``path_points`` (sum m_i, dim) + ``path_offsets`` (n+1,).

    Parameters
    ----------
    paths : sequence of numpy.ndarray or None
        Waypoint paths of ``dim``-dimensional states; ``None`` (an unsolved problem) is
        stored as an empty path.
    dim : int
        State dimension (the number of links for the planar arm; 4 by default).

    Returns
    -------
    dict
        ``path_points`` (float64) and ``path_offsets`` (int64): path i is
        ``path_points[path_offsets[i]:path_offsets[i + 1]]``.

    Raises
    ------
    ValueError
        If a path is not of shape (m, dim).
    """
    arrays = [np.zeros((0, dim)) if p is None else np.asarray(p, dtype=np.float64) for p in paths]
    for i, a in enumerate(arrays):
        if a.ndim != 2 or a.shape[1] != dim:
            raise ValueError(f"path {i} must have shape (m, {dim}), got {a.shape}")
    offsets = np.zeros(len(arrays) + 1, dtype=np.int64)
    offsets[1:] = np.cumsum([a.shape[0] for a in arrays])
    points = np.concatenate(arrays) if arrays else np.zeros((0, dim))
    return {"path_points": points, "path_offsets": offsets}


def unpack_paths(path_points: np.ndarray, path_offsets: np.ndarray) -> list[np.ndarray | None]:
    """Inverse of :func:`pack_paths` (empty paths come back as ``None``).

    Parameters
    ----------
    path_points : numpy.ndarray
        All waypoints, concatenated (sum m_i, dim).
    path_offsets : numpy.ndarray
        Start of every path in ``path_points`` and the total, int (n+1,).

    Returns
    -------
    list of numpy.ndarray or None
        Path i as a float64 copy (m_i, dim), or None where ``m_i == 0`` (an unsolved problem).
    """
    offsets = np.asarray(path_offsets, dtype=np.int64)
    out: list[np.ndarray | None] = []
    for a, b in zip(offsets[:-1], offsets[1:], strict=True):
        out.append(np.array(path_points[a:b], dtype=np.float64) if b > a else None)
    return out
