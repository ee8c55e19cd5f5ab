"""Retargeting a stored path to a new start and goal (not from the paper).

The paper's arm has one start and one goal, so a primitive's path already ends where every
problem's does. Where problems have their own start and goal (MotionBenchMaker's Panda
problems), a stored path is first moved onto the new end points before the paper's
perturbation rounds adapt it to the new obstacles. The move is the start displacement
blended into the goal displacement along the path's arc length: waypoint i, at arc-length
fraction t_i, moves by

    (1 - t_i) (start - path[0]) + t_i (goal - path[-1]),

so the ends land exactly on the new start and goal and a path retargeted to its own ends is
unchanged. The shape between the ends is kept up to that linear blend. Waypoints are clamped
to the joint limits when given (the end points are inside them in every valid problem).
"""

from __future__ import annotations

import numpy as np


def arc_fractions(path: np.ndarray) -> np.ndarray:
    """Arc-length fraction (m,) of each waypoint: 0 at the first, 1 at the last.

    Parameters
    ----------
    path : numpy.ndarray
        Waypoints (m, n), m >= 2.

    Returns
    -------
    numpy.ndarray
        Non-decreasing float64 fractions; a path of zero length gets ``linspace(0, 1, m)``.
    """
    steps = np.sqrt(np.sum(np.diff(path, axis=0) ** 2, axis=1))
    total = steps.sum()
    if total <= 0.0:
        return np.linspace(0.0, 1.0, path.shape[0])
    t = np.concatenate([[0.0], np.cumsum(steps) / total])
    t[-1] = 1.0
    return t


def retarget(
    path: np.ndarray,
    start: np.ndarray,
    goal: np.ndarray,
    lower: np.ndarray | None = None,
    upper: np.ndarray | None = None,
) -> np.ndarray:
    """``path`` moved onto ``start`` and ``goal`` by a displacement blended along its arc length.

    Parameters
    ----------
    path : numpy.ndarray
        Waypoints (m, n), m >= 2, from its own start to its own goal.
    start, goal : numpy.ndarray
        The new end points (n,).
    lower, upper : numpy.ndarray, optional
        Joint limits (n,) the interior waypoints are clamped to.

    Returns
    -------
    numpy.ndarray
        float64 (m, n): first row exactly ``start``, last exactly ``goal``.

    Raises
    ------
    ValueError
        If ``path`` is not (m >= 2, n) or the end points are not (n,).
    """
    path = np.asarray(path, dtype=np.float64)
    start = np.asarray(start, dtype=np.float64)
    goal = np.asarray(goal, dtype=np.float64)
    if path.ndim != 2 or path.shape[0] < 2:
        raise ValueError(f"path must be (m >= 2, n), got shape {path.shape}")
    n = path.shape[1]
    if start.shape != (n,) or goal.shape != (n,):
        raise ValueError(f"start and goal must be ({n},), got {start.shape} and {goal.shape}")
    t = arc_fractions(path)[:, None]
    out = path + (1.0 - t) * (start - path[0]) + t * (goal - path[-1])
    if lower is not None or upper is not None:
        out = np.clip(out, lower, upper)
    out[0], out[-1] = start, goal
    return out


__all__ = ["arc_fractions", "retarget"]
