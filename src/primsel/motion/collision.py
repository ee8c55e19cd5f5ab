"""Compiled collision checks of the 4-link planar arm: configurations, motions, paths.

Everything the study decides about collisions lives here, once: the planner's motion
validator, the verification of stored paths and the adaptation kernel all call the same
compiled functions, so "this path is collision-free at resolution e" means the same thing
everywhere (a primitive adapted to its own problem costs exactly 0).  The geometry and
its conventions are those of :mod:`primsel.motion.geometry`.

Discretisation at joint-space resolution ``e``: a segment between two configurations is
split into ``k = max(1, ceil(max_j |b_j - a_j| / e))`` steps, points
``a + (t / k) (b - a)`` for ``t = 0..k-1`` (the end point belongs to the next segment),
so consecutive configurations differ by at most ``e`` on every joint (L-infinity).

A problem is handed to the compiled code as flat arrays: cx, cy, r2 (radius squared) of its
obstacles, and for each link the indices of the obstacles that link can reach
(``link_obs[k, :link_cnt[k]]``, :func:`obstacle_tables`). An obstacle with
|c| - r >= L0 + ... + Lk can never touch link k (every point of the link is within that
distance of the base), so dropping it is exact and saves most of the work for the inner
links.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from primsel.motion.geometry import N_LINKS, as_configs, sincos


@numba.njit(cache=True, inline="always")
def _segment_hits(ax, ay, bx, by, cx, cy, r2):
    dx = bx - ax
    dy = by - ay
    wx = cx - ax
    wy = cy - ay
    dd = dx * dx + dy * dy
    t = (wx * dx + wy * dy) / dd
    t = min(max(t, 0.0), 1.0)
    ex = cx - (ax + t * dx)
    ey = cy - (ay + t * dy)
    return ex * ex + ey * ey < r2


@numba.njit(cache=True)
def config_collides(q0, q1, q2, q3, lengths, cx, cy, r2, link_obs, link_cnt):
    """True when configuration (q0..q3) puts any link strictly inside an obstacle (exact).

    Parameters
    ----------
    q0, q1, q2, q3 : float
        Relative joint angles (rad).
    lengths : numpy.ndarray
        Link lengths, float64 (4,).
    cx, cy, r2, link_obs, link_cnt : numpy.ndarray
        One problem's tables, from :func:`obstacle_tables`.

    Returns
    -------
    bool
        Whether some link's segment is closer than the radius to an obstacle it can reach.
    """
    t = q0
    s, c = sincos(t)
    ax = 0.0
    ay = 0.0
    bx = lengths[0] * c
    by = lengths[0] * s
    for m in range(link_cnt[0]):
        o = link_obs[0, m]
        if _segment_hits(ax, ay, bx, by, cx[o], cy[o], r2[o]):
            return True
    for k in range(1, 4):
        if k == 1:
            t = t + q1
        elif k == 2:
            t = t + q2
        else:
            t = t + q3
        s, c = sincos(t)
        ax = bx
        ay = by
        bx = ax + lengths[k] * c
        by = ay + lengths[k] * s
        for m in range(link_cnt[k]):
            o = link_obs[k, m]
            if _segment_hits(ax, ay, bx, by, cx[o], cy[o], r2[o]):
                return True
    return False


@numba.njit(cache=True, inline="always")
def n_steps(a0, a1, a2, a3, b0, b1, b2, b3, resolution):
    """Number of interpolation steps k for the segment a->b at joint resolution ``resolution``.

    Parameters
    ----------
    a0, a1, a2, a3, b0, b1, b2, b3 : float
        Joint angles (rad) of the two end configurations.
    resolution : float
        Resolution e (rad), positive (not checked).

    Returns
    -------
    int
        ``max(1, ceil(max_j |b_j - a_j| / resolution))``.
    """
    d = max(max(abs(b0 - a0), abs(b1 - a1)), max(abs(b2 - a2), abs(b3 - a3)))
    k = math.ceil(d / resolution)
    return max(1, int(k))


@numba.njit(cache=True)
def motion_collides(
    a0, a1, a2, a3, b0, b1, b2, b3, resolution, lengths, cx, cy, r2, link_obs, link_cnt
):
    """True when the straight joint-space motion a->b collides at ``resolution``.

    Checks t = 0..k of the discretisation (both end points), with exactly the points the
    densification of a path through a and b produces, so a path made of motions accepted
    here passes :func:`path_collision_mask` verification. Each configuration is checked
    exactly (:func:`config_collides`); the motion between them is not checked.

    Parameters
    ----------
    a0, a1, a2, a3, b0, b1, b2, b3 : float
        Joint angles (rad) of the start and end configurations.
    resolution : float
        Resolution e (rad), positive (not checked).
    lengths, cx, cy, r2, link_obs, link_cnt : numpy.ndarray
        As for :func:`config_collides`.

    Returns
    -------
    bool
        Whether any of the k + 1 configurations collides.
    """
    k = n_steps(a0, a1, a2, a3, b0, b1, b2, b3, resolution)
    d0 = b0 - a0
    d1 = b1 - a1
    d2 = b2 - a2
    d3 = b3 - a3
    if config_collides(b0, b1, b2, b3, lengths, cx, cy, r2, link_obs, link_cnt):
        return True
    for t in range(k):
        f = t / k
        if config_collides(
            a0 + f * d0,
            a1 + f * d1,
            a2 + f * d2,
            a3 + f * d3,
            lengths,
            cx,
            cy,
            r2,
            link_obs,
            link_cnt,
        ):
            return True
    return False


@numba.njit(cache=True)
def _densify_count(path, resolution):
    total = 1
    for i in range(path.shape[0] - 1):
        total += n_steps(
            path[i, 0],
            path[i, 1],
            path[i, 2],
            path[i, 3],
            path[i + 1, 0],
            path[i + 1, 1],
            path[i + 1, 2],
            path[i + 1, 3],
            resolution,
        )
    return total


@numba.njit(cache=True)
def _densify_fill(path, resolution, out):
    j = 0
    for i in range(path.shape[0] - 1):
        a = path[i]
        b = path[i + 1]
        k = n_steps(a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3], resolution)
        d0 = b[0] - a[0]
        d1 = b[1] - a[1]
        d2 = b[2] - a[2]
        d3 = b[3] - a[3]
        for t in range(k):
            f = t / k
            out[j, 0] = a[0] + f * d0
            out[j, 1] = a[1] + f * d1
            out[j, 2] = a[2] + f * d2
            out[j, 3] = a[3] + f * d3
            j += 1
    n = path.shape[0] - 1
    out[j, 0] = path[n, 0]
    out[j, 1] = path[n, 1]
    out[j, 2] = path[n, 2]
    out[j, 3] = path[n, 3]


def check_path_array(path: np.ndarray, name: str = "path") -> np.ndarray:
    """Validate a joint-space path: float64 (m, 4), m >= 2, finite, C-contiguous.

    Parameters
    ----------
    path : array_like
        Waypoints (rad).
    name : str
        What to call the path in error messages.

    Returns
    -------
    numpy.ndarray
        The path as a C-contiguous float64 array (a copy only where a conversion is needed).

    Raises
    ------
    ValueError
        If the shape is not (m, 4) with m >= 2, or an angle is not finite.
    """
    path = np.ascontiguousarray(path, dtype=np.float64)
    if path.ndim != 2 or path.shape[1] != N_LINKS or path.shape[0] < 2:
        raise ValueError(f"{name} must have shape (m, {N_LINKS}) with m >= 2, got {path.shape}")
    if not np.all(np.isfinite(path)):
        raise ValueError(f"{name} contains non-finite joint angles")
    return path


def densify(path: np.ndarray, resolution: float) -> np.ndarray:
    """Discretise a waypoint path so consecutive configurations differ by <= resolution per joint.

    Parameters
    ----------
    path : array_like
        Waypoints (m, 4), m >= 2 (rad).
    resolution : float
        Resolution e (rad), positive.

    Returns
    -------
    numpy.ndarray
        float64 (1 + sum_i k_i, 4): each segment's points t = 0..k_i-1 (module docstring), the goal.

    Raises
    ------
    ValueError
        For an invalid path (:func:`check_path_array`) or a non-positive resolution.
    """
    path = check_path_array(path)
    if not resolution > 0:
        raise ValueError(f"resolution must be positive, got {resolution}")
    out = np.empty((_densify_count(path, float(resolution)), N_LINKS))
    _densify_fill(path, float(resolution), out)
    return out


@numba.njit(cache=True, parallel=False)
def _configs_collide(q, lengths, cx, cy, r2, link_obs, link_cnt, out):
    for i in range(q.shape[0]):
        out[i] = config_collides(
            q[i, 0], q[i, 1], q[i, 2], q[i, 3], lengths, cx, cy, r2, link_obs, link_cnt
        )


def obstacle_tables(lengths: np.ndarray, centres: np.ndarray, radii: np.ndarray):
    """Flat obstacle arrays for the compiled checker: (cx, cy, r2, link_obs, link_cnt).

    ``link_obs[k, :link_cnt[k]]`` lists, in increasing order, the obstacles link k can reach.

    Parameters
    ----------
    lengths : array_like
        Link lengths (4,).
    centres, radii : array_like
        Obstacle centres (m, 2) and radii (m,), m >= 0.

    Returns
    -------
    tuple of numpy.ndarray
        ``cx``, ``cy``, ``r2`` float64 (m,) (zeros (1,) when m = 0), ``link_obs`` int64
        (4, max(m, 1)) and ``link_cnt`` int64 (4,).

    Raises
    ------
    ValueError
        If the numbers of centres and radii differ.
    """
    centres = np.asarray(centres, dtype=np.float64).reshape(-1, 2)
    radii = np.asarray(radii, dtype=np.float64).reshape(-1)
    if centres.shape[0] != radii.shape[0]:
        raise ValueError(f"{centres.shape[0]} centres but {radii.shape[0]} radii")
    m = centres.shape[0]
    reach = np.cumsum(np.asarray(lengths, dtype=np.float64))
    gap = np.hypot(centres[:, 0], centres[:, 1]) - radii
    link_obs = np.zeros((N_LINKS, max(m, 1)), dtype=np.int64)
    link_cnt = np.zeros(N_LINKS, dtype=np.int64)
    for k in range(N_LINKS):
        idx = np.flatnonzero(gap < reach[k])
        link_obs[k, : idx.size] = idx
        link_cnt[k] = idx.size
    cx = np.ascontiguousarray(centres[:, 0])
    cy = np.ascontiguousarray(centres[:, 1])
    r2 = radii * radii
    if m == 0:  # keep arrays non-empty for numba's typing; counts are 0 anyway
        cx, cy, r2 = np.zeros(1), np.zeros(1), np.zeros(1)
    return cx, cy, r2, link_obs, link_cnt


def configs_collide(
    q: np.ndarray, lengths: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> np.ndarray:
    """Compiled batch collision check of configurations (exact, :func:`config_collides`).

    Parameters
    ----------
    q : array_like
        Joint angles (rad), (n, 4) or (4,).
    lengths : array_like
        Link lengths (4,).
    centres, radii : array_like
        Obstacle centres (m, 2) and radii (m,).

    Returns
    -------
    numpy.ndarray
        bool (n,), True where a configuration collides.

    Raises
    ------
    ValueError
        For a bad ``q`` shape or different numbers of centres and radii.
    """
    q = np.ascontiguousarray(as_configs(q))
    tables = obstacle_tables(lengths, centres, radii)
    out = np.zeros(q.shape[0], dtype=np.bool_)
    _configs_collide(q, np.asarray(lengths, dtype=np.float64), *tables, out)
    return out


def path_collision_mask(
    path: np.ndarray, resolution: float, lengths: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> np.ndarray:
    """Collision flags of the densified path (see :func:`densify`).

    Parameters
    ----------
    path : array_like
        Waypoints (m, 4), m >= 2 (rad).
    resolution : float
        Resolution e (rad) of the densification.
    lengths, centres, radii : array_like
        As for :func:`configs_collide`.

    Returns
    -------
    numpy.ndarray
        bool, one flag per densified configuration (exact checks, sampled at e).

    Raises
    ------
    ValueError
        As :func:`densify` and :func:`configs_collide`.
    """
    return configs_collide(densify(path, resolution), lengths, centres, radii)


def path_is_free(
    path: np.ndarray, resolution: float, lengths: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> bool:
    """True when no configuration of the path densified at ``resolution`` collides.

    Parameters
    ----------
    path : array_like
        Waypoints (m, 4), m >= 2 (rad).
    resolution : float
        Resolution e (rad).
    lengths, centres, radii : array_like
        As for :func:`configs_collide`.

    Returns
    -------
    bool
        ``not any(path_collision_mask(...))``.

    Raises
    ------
    ValueError
        As :func:`path_collision_mask`.
    """
    return not bool(np.any(path_collision_mask(path, resolution, lengths, centres, radii)))
