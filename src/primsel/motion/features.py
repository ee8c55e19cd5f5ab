"""Grid features of disc problems: each grid vertex's distance to the nearest obstacle.

The feature vector of a problem (paper V.B, Fig. 2 right) is the distance from every vertex
of an n x n grid over the task-space box (:func:`feature_grid`; 10 x 10 in the paper) to the
nearest obstacle boundary, 0 inside an obstacle (:func:`features`). Both motion domains use
these features.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from primsel.motion.problems import Problem


def feature_grid(box: float = 1.2, n: int = 10) -> np.ndarray:
    """n x n grid vertices spanning [-box, box]^2 (corners included), shape (n*n, 2).

    Vertex ``i * n + j`` is at ``(x_j, y_i)``, so ``features.reshape(n, n)`` is an image with
    rows along y (for a heat map use ``origin='lower'``).

    Parameters
    ----------
    box : float
        Half-width of the square (task-space units, m for the arm).
    n : int
        Vertices per side, with the ticks ``numpy.linspace(-box, box, n)``.

    Returns
    -------
    numpy.ndarray
        The vertices, float64 (n*n, 2).

    Raises
    ------
    ValueError
        If ``n < 2``.
    """
    if n < 2:
        raise ValueError(f"the grid needs n >= 2 vertices per side, got {n}")
    ticks = np.linspace(-box, box, n)
    gx, gy = np.meshgrid(ticks, ticks)
    return np.column_stack([gx.ravel(), gy.ravel()])


def features(problems: Problem | Sequence[Problem], grid: np.ndarray | None = None) -> np.ndarray:
    """Distance from each grid vertex to the nearest obstacle boundary, 0 inside an obstacle.

    A problem without obstacles has no nearest boundary: its features are +inf (the
    default sampler draws >= 1 obstacle).

    Parameters
    ----------
    problems : Problem or sequence of Problem
        One problem or several.
    grid : numpy.ndarray, optional
        Grid vertices (d, 2); None means :func:`feature_grid` with its defaults (box 1.2,
        10 x 10, d = 100).

    Returns
    -------
    numpy.ndarray
        float64 (d,) for one problem or (n_problems, d) for a sequence: the distance
        ``|vertex - centre| - radius`` to the nearest obstacle, clipped at 0.

    Raises
    ------
    ValueError
        If ``grid`` is not of shape (d, 2).
    """
    if grid is None:
        grid = feature_grid()
    grid = np.asarray(grid, dtype=np.float64)
    if grid.ndim != 2 or grid.shape[1] != 2:
        raise ValueError(f"grid must have shape (d, 2), got {grid.shape}")
    single = isinstance(problems, Problem)
    probs = [problems] if single else list(problems)
    out = np.full((len(probs), grid.shape[0]), np.inf)
    for i, p in enumerate(probs):
        if p.n_obstacles:
            diff = grid[:, None, :] - p.centres[None, :, :]
            dist = np.sqrt(np.sum(diff * diff, axis=2)) - p.radii[None, :]
            out[i] = np.maximum(dist.min(axis=1), 0.0)
    return out[0] if single else out
