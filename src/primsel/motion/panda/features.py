"""Problem features of the Panda: obstacle distances on a 3-D grid, then the end points.

The paper's feature is the distance from each vertex of a 10 x 10 grid over the planar
arm's workspace to the nearest obstacle. Here the grid is 3-D over the Panda's reach
(:func:`feature_grid`; by default 5 x 5 x 4 = 100 points over x, y in [-0.8, 0.8] m and
z in [0, 1.2] m about the base), each point's feature its distance to the nearest
obstacle surface (0 inside one), followed by the goal configuration and, in a scenario
whose starts vary, the start configuration: every problem's features come from the
problem alone.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from primsel.motion.panda.scenes import PandaProblem, obstacle_distances

#: Default grid: vertices per axis, and the box they span (m, about the robot's base).
GRID_SHAPE = (5, 5, 4)
GRID_LOW = (-0.8, -0.8, 0.0)
GRID_HIGH = (0.8, 0.8, 1.2)


def feature_grid(
    shape: Sequence[int] = GRID_SHAPE,
    low: Sequence[float] = GRID_LOW,
    high: Sequence[float] = GRID_HIGH,
) -> np.ndarray:
    """The grid's vertices (nx * ny * nz, 3), x varying fastest, corners included.

    Parameters
    ----------
    shape : sequence of int
        Vertices per axis, each >= 2.
    low, high : sequence of float
        The box's corners (m), low < high on every axis.

    Returns
    -------
    numpy.ndarray
        float64 (d, 3).

    Raises
    ------
    ValueError
        For a shape or box that is not three axes, fewer than 2 vertices on an axis, or an
        empty box.
    """
    shape, low, high = tuple(shape), np.asarray(low, float), np.asarray(high, float)
    if len(shape) != 3 or low.shape != (3,) or high.shape != (3,):
        raise ValueError(f"the grid needs 3 axes, got shape {shape}, low {low}, high {high}")
    if min(shape) < 2 or not np.all(low < high):
        raise ValueError(f"the grid needs >= 2 vertices per axis and low < high, got {shape}")
    ticks = [np.linspace(lo, hi, n) for lo, hi, n in zip(low, high, shape, strict=True)]
    z, y, x = np.meshgrid(ticks[2], ticks[1], ticks[0], indexing="ij")
    return np.column_stack([x.ravel(), y.ravel(), z.ravel()])


def distance_features(problems: Sequence[PandaProblem], grid: np.ndarray) -> np.ndarray:
    """Distance (n, d) from each grid vertex to the nearest obstacle surface, 0 inside one.

    Parameters
    ----------
    problems : sequence of PandaProblem
        The problems.
    grid : numpy.ndarray
        Vertices (d, 3).

    Returns
    -------
    numpy.ndarray
        float64 (n, d); +inf for a problem without obstacles.
    """
    out = np.empty((len(problems), grid.shape[0]))
    for i, p in enumerate(problems):
        d = obstacle_distances(p, grid)
        out[i] = np.maximum(np.min(d, axis=1, initial=np.inf), 0.0)
    return out


def features(problems: Sequence[PandaProblem], grid: np.ndarray, include_start: bool) -> np.ndarray:
    """The feature vectors: grid distances, the goal, and the start if ``include_start``.

    Parameters
    ----------
    problems : sequence of PandaProblem
        The problems.
    grid : numpy.ndarray
        Vertices (d, 3).
    include_start : bool
        Append the start configuration (a scenario whose starts vary).

    Returns
    -------
    numpy.ndarray
        float64 (n, d + 7) or (n, d + 14).
    """
    width = grid.shape[0] + 7 * (2 if include_start else 1)
    if not len(problems):
        return np.empty((0, width))
    parts = [distance_features(problems, grid), np.array([p.goal for p in problems])]
    if include_start:
        parts.append(np.array([p.start for p in problems]))
    return np.hstack([np.reshape(a, (len(problems), -1)) for a in parts])


__all__ = ["GRID_HIGH", "GRID_LOW", "GRID_SHAPE", "distance_features", "feature_grid", "features"]
