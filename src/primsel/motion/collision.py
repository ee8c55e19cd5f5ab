"""Compiled collision checks of the planar arm: configurations, motions, paths.

Two families of the same checks: the scalar 4-link functions (:func:`config_collides`,
:func:`n_steps`, :func:`motion_collides`: the paper's arm, with the joint angles as separate
arguments, called by the compiled adaptation kernel) and their n-link counterparts of
arrays (:func:`config_collides_q`, :func:`n_steps_q`, :func:`motion_collides_q`, any
number of links n >= 1, the number of link lengths), which do the same operations in the
same order, so on a 4-link arm both give the same answers bit for bit. The array functions
(:func:`obstacle_tables`, :func:`densify`, :func:`configs_collide`,
:func:`path_collision_mask`, :func:`path_is_free`) take (m, n) paths of any n.

Everything the study decides about collisions lives here, once: the planner's motion
validator, the verification of stored paths and the adaptation kernel all call the same
compiled functions, so "this path is collision-free at resolution e" means the same thing
everywhere (a primitive adapted to its own problem costs exactly 0).  The geometry and
its conventions are those of :mod:`primsel.motion.geometry`.

Discretisation at joint-space resolution ``e``: a segment between two configurations is
split into ``k = max(1, ceil(max_j |b_j - a_j| / e))`` steps (j over the n joints), points
``a + (t / k) (b - a)`` for ``t = 0..k-1`` (the end point belongs to the next segment),
so consecutive configurations differ by at most ``e`` on every joint (L-infinity).

A problem is handed to the compiled code as flat arrays: cx, cy, r2 (radius squared) of its
obstacles, and for each link the indices of the obstacles that link can reach
(``link_obs[k, :link_cnt[k]]``, k = 0..n-1, :func:`obstacle_tables`). An obstacle with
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


# fastmath=False stated: a callee compiled for a fast-math caller (the batch check) would
# otherwise take the caller's flags, and the exact check must stay exact everywhere
@numba.njit(cache=True, fastmath=False)
def config_collides(q0, q1, q2, q3, lengths, cx, cy, r2, link_obs, link_cnt):
    """True when configuration (q0..q3) of a 4-link arm puts a link inside an obstacle (exact).

    The 4-link scalar form (the adaptation kernel's); :func:`config_collides_q` is the
    n-link form of arrays, with the same arithmetic.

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


@numba.njit(cache=True, fastmath=False)
def config_collides_q(q, lengths, cx, cy, r2, link_obs, link_cnt):
    """True when configuration ``q`` of an n-link arm puts a link inside an obstacle (exact).

    The operations of :func:`config_collides` in the same order, for any number of links.

    Parameters
    ----------
    q : numpy.ndarray
        Relative joint angles (rad), float64 (n,) (a row of a 2-D array is fine).
    lengths : numpy.ndarray
        Link lengths, float64 (n,), n >= 1.
    cx, cy, r2, link_obs, link_cnt : numpy.ndarray
        One problem's tables, from :func:`obstacle_tables` (for these ``lengths``).

    Returns
    -------
    bool
        Whether some link's segment is closer than the radius to an obstacle it can reach.
    """
    t = q[0]
    s, c = sincos(t)
    ax = 0.0
    ay = 0.0
    bx = lengths[0] * c
    by = lengths[0] * s
    for m in range(link_cnt[0]):
        o = link_obs[0, m]
        if _segment_hits(ax, ay, bx, by, cx[o], cy[o], r2[o]):
            return True
    for k in range(1, lengths.shape[0]):
        t = t + q[k]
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
    """Interpolation steps k of the 4-link segment a->b at joint resolution ``resolution``.

    The 4-link scalar form (the adaptation kernel's); :func:`n_steps_q` is the n-link form.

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


@numba.njit(cache=True, inline="always")
def n_steps_q(a, b, resolution):
    """Interpolation steps k of the segment a->b of any number of joints (see :func:`n_steps`).

    Parameters
    ----------
    a, b : numpy.ndarray
        Joint angles (rad) of the two end configurations, float64 (n,) each.
    resolution : float
        Resolution e (rad), positive (not checked).

    Returns
    -------
    int
        ``max(1, ceil(max_j |b_j - a_j| / resolution))``.
    """
    d = 0.0
    for j in range(a.shape[0]):
        d = max(d, abs(b[j] - a[j]))
    k = math.ceil(d / resolution)
    return max(1, int(k))


@numba.njit(cache=True)
def motion_collides(
    a0, a1, a2, a3, b0, b1, b2, b3, resolution, lengths, cx, cy, r2, link_obs, link_cnt
):
    """True when the straight motion a->b of a 4-link arm collides at ``resolution``.

    The 4-link scalar form (the adaptation kernel's); :func:`motion_collides_q` is the
    n-link form.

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
def motion_collides_q(a, b, resolution, lengths, cx, cy, r2, link_obs, link_cnt):
    """True when the straight motion a->b of an n-link arm collides at ``resolution``.

    The configurations of :func:`motion_collides` (t = 0..k, both end points, the points of
    :func:`densify`), checked in the same order with :func:`config_collides_q`; sampled, not
    certified (:func:`primsel.motion.certify.motion_certified` certifies).

    Parameters
    ----------
    a, b : numpy.ndarray
        Start and end configurations (rad), float64 (n,) each.
    resolution : float
        Resolution e (rad), positive (not checked).
    lengths, cx, cy, r2, link_obs, link_cnt : numpy.ndarray
        As for :func:`config_collides_q`.

    Returns
    -------
    bool
        Whether any of the k + 1 configurations collides.
    """
    k = n_steps_q(a, b, resolution)
    if config_collides_q(b, lengths, cx, cy, r2, link_obs, link_cnt):
        return True
    q = np.empty(a.shape[0])
    for t in range(k):
        f = t / k
        for j in range(a.shape[0]):
            q[j] = a[j] + f * (b[j] - a[j])
        if config_collides_q(q, lengths, cx, cy, r2, link_obs, link_cnt):
            return True
    return False


@numba.njit(cache=True)
def _densify_count(path, resolution):
    total = 1
    for i in range(path.shape[0] - 1):
        total += n_steps_q(path[i], path[i + 1], resolution)
    return total


@numba.njit(cache=True)
def _densify_fill(path, resolution, out):
    j = 0
    n = path.shape[1]
    for i in range(path.shape[0] - 1):
        a = path[i]
        b = path[i + 1]
        k = n_steps_q(a, b, resolution)
        for t in range(k):
            f = t / k
            for c in range(n):
                out[j, c] = a[c] + f * (b[c] - a[c])
            j += 1
    last = path.shape[0] - 1
    for c in range(n):
        out[j, c] = path[last, c]


def check_path_array(
    path: np.ndarray, name: str = "path", n_links: int | None = N_LINKS
) -> np.ndarray:
    """Validate a joint-space path: float64 (m, n_links), m >= 2, finite, C-contiguous.

    Parameters
    ----------
    path : array_like
        Waypoints (rad).
    name : str
        What to call the path in error messages.
    n_links : int or None
        The number of joints a waypoint must have: 4 (the paper's arm, what the adaptation
        kernel takes) by default; None accepts any number >= 1 (the n-link checks).

    Returns
    -------
    numpy.ndarray
        The path as a C-contiguous float64 array (a copy only where a conversion is needed).

    Raises
    ------
    ValueError
        If the shape is not (m, n_links) with m >= 2, or an angle is not finite.
    """
    path = np.ascontiguousarray(path, dtype=np.float64)
    cols = "n" if n_links is None else n_links
    if (
        path.ndim != 2
        or path.shape[0] < 2
        or path.shape[1] < 1
        or (n_links is not None and path.shape[1] != n_links)
    ):
        raise ValueError(f"{name} must have shape (m, {cols}) with m >= 2, got {path.shape}")
    if not np.all(np.isfinite(path)):
        raise ValueError(f"{name} contains non-finite joint angles")
    return path


def densify(path: np.ndarray, resolution: float) -> np.ndarray:
    """Discretise a waypoint path so consecutive configurations differ by <= resolution per joint.

    Parameters
    ----------
    path : array_like
        Waypoints (m, n), m >= 2 (rad), any number n of joints.
    resolution : float
        Resolution e (rad), positive.

    Returns
    -------
    numpy.ndarray
        float64 (1 + sum_i k_i, n): each segment's points t = 0..k_i-1 (module docstring), the goal.

    Raises
    ------
    ValueError
        For an invalid path (:func:`check_path_array` with ``n_links=None``) or a
        non-positive resolution.
    """
    path = check_path_array(path, n_links=None)
    if not resolution > 0:
        raise ValueError(f"resolution must be positive, got {resolution}")
    out = np.empty((_densify_count(path, float(resolution)), path.shape[1]))
    _densify_fill(path, float(resolution), out)
    return out


@numba.njit(cache=True, parallel=False)
def _configs_collide(q, lengths, cx, cy, r2, link_obs, link_cnt, out):
    for i in range(q.shape[0]):
        out[i] = config_collides_q(q[i], lengths, cx, cy, r2, link_obs, link_cnt)


def obstacle_tables(lengths: np.ndarray, centres: np.ndarray, radii: np.ndarray):
    """Flat obstacle arrays for the compiled checker: (cx, cy, r2, link_obs, link_cnt).

    ``link_obs[k, :link_cnt[k]]`` lists, in increasing order, the obstacles link k can reach.

    Parameters
    ----------
    lengths : array_like
        Link lengths (n,), one per link.
    centres, radii : array_like
        Obstacle centres (m, 2) and radii (m,), m >= 0.

    Returns
    -------
    tuple of numpy.ndarray
        ``cx``, ``cy``, ``r2`` float64 (m,) (zeros (1,) when m = 0), ``link_obs`` int64
        (n, max(m, 1)) and ``link_cnt`` int64 (n,).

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
    reach = np.cumsum(np.asarray(lengths, dtype=np.float64).reshape(-1))
    n = reach.shape[0]
    gap = np.hypot(centres[:, 0], centres[:, 1]) - radii
    link_obs = np.zeros((n, max(m, 1)), dtype=np.int64)
    link_cnt = np.zeros(n, dtype=np.int64)
    for k in range(n):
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
    """Compiled batch collision check of configurations (exact, :func:`config_collides_q`).

    Parameters
    ----------
    q : array_like
        Joint angles (rad), (p, n) or (n,), n the number of links.
    lengths : array_like
        Link lengths (n,).
    centres, radii : array_like
        Obstacle centres (m, 2) and radii (m,).

    Returns
    -------
    numpy.ndarray
        bool (p,), True where a configuration collides.

    Raises
    ------
    ValueError
        For a bad ``q`` shape or different numbers of centres and radii.
    """
    lengths = np.ascontiguousarray(lengths, dtype=np.float64).reshape(-1)
    q = np.ascontiguousarray(as_configs(q, lengths.shape[0]))
    tables = obstacle_tables(lengths, centres, radii)
    out = np.zeros(q.shape[0], dtype=np.bool_)
    _configs_collide(q, lengths, *tables, out)
    return out


def path_collision_mask(
    path: np.ndarray, resolution: float, lengths: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> np.ndarray:
    """Collision flags of the densified path (see :func:`densify`).

    Parameters
    ----------
    path : array_like
        Waypoints (m, n), m >= 2 (rad), n the number of links.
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
        Waypoints (m, n), m >= 2 (rad), n the number of links.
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
