"""Certified collision checks of the planar arm's straight joint-space motions.

:mod:`primsel.motion.collision` checks a motion a->b at the configurations sampled at
joint resolution e; between two samples a point of the arm can move by up to e times the
sum of the distances from the joints to it (2.5 e = 12.5 cm for the study's arm at the tip,
more than the smallest obstacle's diameter), so a sampled check can pass through a small
disc. The functions here prove instead that the whole motion is free, by clearance-based
conservative advancement (design and rationale: ``docs/certification.md``).

The bound. Along ``q(s) = a + s (b - a)``, ``s`` in [0, 1], with relative joint angles, a
point of link k moves with speed at most ``W_k = sum_{i <= k} |b_i - a_i| R_{i,k}`` where
``R_{i,k} = L_i + ... + L_k`` bounds the distance from joint i to any point of link k
(joint i turns everything beyond it). The clearance of link k (distance from its segment
to a disc centre minus the radius, minimised over the discs it can reach) is 1-Lipschitz
in the positions of the segment's points, so it drops by at most ``W_k ds`` over a step
``ds``. From ``s`` with per-link clearances ``d_k > 0`` the step
``ds = min_k d_k / W_k`` therefore cannot reach an obstacle. The last link has the largest
rate, ``W_{n-1} = sum_i |b_i - a_i| R_i`` with ``R_i = L_i + ... + L_{n-1}``; using it for
every link would be sound too, the per-link rates only take longer steps.

Minimum clearance :data:`MIN_CLEARANCE` (``d_min``): a motion is certified only when the
clearance at every evaluated configuration (a, b and each advancement point) exceeds
``d_min``. Each step is then at least ``d_min / W`` long, so the advancement ends after at
most ``W / d_min + 1`` steps (:data:`MAX_STEPS` is a second guard), and between two
evaluated points, both with clearance above ``d_min``, the two Lipschitz bounds keep the
clearance above ``d_min / 2``: a certified motion stays at least 50 micrometres from every
disc. Motions that pass closer than ``d_min`` are rejected (a false negative, never a false
positive).

The check is symmetric: a motion is advanced from its lexicographically smaller end, so
``motion_certified(a, b) == motion_certified(b, a)``; a planner may check an edge in one
direction and the stored path may run it in the other.

The functions loop over ``lengths.shape[0]`` links (any number of links); they take the
obstacle tables of :func:`primsel.motion.collision.obstacle_tables` (``cx``, ``cy``,
``r2``, ``link_obs``, ``link_cnt``), which list per link only the discs it can reach
(dropping the others is exact). The compiled functions are plain ``numba.njit`` functions
of arrays and floats, callable from other compiled kernels.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from primsel.motion.collision import check_path_array, obstacle_tables
from primsel.motion.geometry import sincos

#: Minimum clearance d_min (m) of a certified motion: a configuration closer than this to a
#: disc stops the certification (the motion is rejected). It bounds the number of
#: advancement steps by W / d_min + 1 and keeps a certified motion >= d_min / 2 from every
#: disc (module docstring).
MIN_CLEARANCE = 1e-4

#: Guard on the advancement steps of one motion (the d_min bound already limits them):
#: a motion that needs more is rejected.
MAX_STEPS = 1 << 20

#: The clearance reported when no link can reach any obstacle.
NO_OBSTACLE = 1e300


@numba.njit(cache=True, inline="always")
def _segment_clearance(ax, ay, bx, by, cx, cy, r2):
    """Distance from the centre (cx, cy) to segment a-b, minus the radius sqrt(r2)."""
    dx = bx - ax
    dy = by - ay
    wx = cx - ax
    wy = cy - ay
    dd = dx * dx + dy * dy
    t = 0.0
    if dd > 0.0:
        t = (wx * dx + wy * dy) / dd
        t = min(max(t, 0.0), 1.0)
    ex = cx - (ax + t * dx)
    ey = cy - (ay + t * dy)
    return math.sqrt(ex * ex + ey * ey) - math.sqrt(r2)


@numba.njit(cache=True)
def link_clearances(q, lengths, cx, cy, r2, link_obs, link_cnt, out):
    """Per-link clearances of configuration ``q``, written into ``out``.

    Parameters
    ----------
    q : numpy.ndarray
        Relative joint angles (rad), float64 (n,) (a row of a 2-D array is fine).
    lengths : numpy.ndarray
        Link lengths, float64 (n,).
    cx, cy, r2, link_obs, link_cnt : numpy.ndarray
        One problem's tables, from :func:`primsel.motion.collision.obstacle_tables`.
    out : numpy.ndarray
        float64 (n,), overwritten: ``out[k]`` is the minimum over the discs link k can
        reach of (distance from the centre to the link's segment) - radius, or
        :data:`NO_OBSTACLE` when it can reach none.

    Returns
    -------
    float
        ``min(out)``, the configuration's clearance.
    """
    theta = 0.0
    ax = 0.0
    ay = 0.0
    best = NO_OBSTACLE
    for k in range(lengths.shape[0]):
        theta += q[k]
        s, c = sincos(theta)
        bx = ax + lengths[k] * c
        by = ay + lengths[k] * s
        dk = NO_OBSTACLE
        for m in range(link_cnt[k]):
            o = link_obs[k, m]
            d = _segment_clearance(ax, ay, bx, by, cx[o], cy[o], r2[o])
            if d < dk:
                dk = d
        out[k] = dk
        if dk < best:
            best = dk
        ax = bx
        ay = by
    return best


@numba.njit(cache=True)
def config_clearance(q, lengths, cx, cy, r2, link_obs, link_cnt):
    """Clearance of configuration ``q``: how far the arm is from the nearest reachable disc.

    Parameters
    ----------
    q : numpy.ndarray
        Relative joint angles (rad), float64 (n,).
    lengths : numpy.ndarray
        Link lengths, float64 (n,).
    cx, cy, r2, link_obs, link_cnt : numpy.ndarray
        One problem's tables, from :func:`primsel.motion.collision.obstacle_tables`.

    Returns
    -------
    float
        Minimum over links k and the discs o link k can reach of (distance from o's centre
        to link k's segment) - o's radius: positive when free, zero when touching, negative
        when colliding; :data:`NO_OBSTACLE` (1e300) when no link can reach any disc.
    """
    work = np.empty(lengths.shape[0])
    return link_clearances(q, lengths, cx, cy, r2, link_obs, link_cnt, work)


@numba.njit(cache=True)
def _advance(a, b, da, lengths, cx, cy, r2, link_obs, link_cnt, rate, dk, q):
    """Conservative advancement from a to b (see the module docstring), once both ends'
    clearances are known to exceed :data:`MIN_CLEARANCE`; ``da`` holds a's per-link
    clearances (the advancement's first point, s = 0, is a itself). Work arrays ``rate``,
    ``dk``, ``q`` of length n (``dk`` may be ``da``). Returns the number of steps, or -1
    when the motion is not certified."""
    n = lengths.shape[0]
    # rate[k] = W_k = sum_{i <= k} |b_i - a_i| (L_i + ... + L_k)
    for k in range(n):
        w = 0.0
        reach = 0.0
        for i in range(k, -1, -1):
            reach += lengths[i]
            w += abs(b[i] - a[i]) * reach
        rate[k] = w
    s = 0.0
    steps = 0
    d = da
    while True:
        if steps > 0:
            for i in range(n):
                q[i] = a[i] + s * (b[i] - a[i])
            if not link_clearances(q, lengths, cx, cy, r2, link_obs, link_cnt, dk) > MIN_CLEARANCE:
                return -1
            d = dk
        ds = math.inf
        for k in range(n):
            if rate[k] > 0.0 and d[k] < NO_OBSTACLE:
                ds = min(ds, d[k] / rate[k])
        s += ds
        steps += 1
        if s >= 1.0:  # [s_prev, 1] is covered by the last step; the caller checked b
            return steps
        if steps >= MAX_STEPS:
            return -1


@numba.njit(cache=True)
def _ordered(a, b):
    """True when a <= b lexicographically (the direction the advancement runs)."""
    for i in range(a.shape[0]):
        if a[i] < b[i]:
            return True
        if a[i] > b[i]:
            return False
    return True


@numba.njit(cache=True)
def motion_steps(a, b, lengths, cx, cy, r2, link_obs, link_cnt):
    """Advancement steps of the certification of a->b, or -1 when it is not certified.

    Parameters
    ----------
    a, b : numpy.ndarray
        Start and end configurations (rad), float64 (n,) (rows of a 2-D array are fine).
    lengths : numpy.ndarray
        Link lengths, float64 (n,).
    cx, cy, r2, link_obs, link_cnt : numpy.ndarray
        One problem's tables, from :func:`primsel.motion.collision.obstacle_tables`.

    Returns
    -------
    int
        The number of clearance evaluations between the two ends (>= 1), or -1 when the
        motion is not certified.
    """
    n = lengths.shape[0]
    rate = np.empty(n)
    dk = np.empty(n)
    q = np.empty(n)
    if not _ordered(a, b):
        a, b = b, a
    if not link_clearances(b, lengths, cx, cy, r2, link_obs, link_cnt, dk) > MIN_CLEARANCE:
        return -1
    if not link_clearances(a, lengths, cx, cy, r2, link_obs, link_cnt, dk) > MIN_CLEARANCE:
        return -1
    return _advance(a, b, dk, lengths, cx, cy, r2, link_obs, link_cnt, rate, dk, q)


# nogil: the other side of a race (primsel.online.race) runs meanwhile
@numba.njit(cache=True, nogil=True)
def motion_certified(a, b, lengths, cx, cy, r2, link_obs, link_cnt):
    """True when the straight joint-space motion a->b provably collides with no disc.

    Conservative advancement along ``q(s) = a + s (b - a)`` with per-link steps
    ``ds = min_k d_k / W_k`` (module docstring). Not certified when the clearance at an
    evaluated configuration (a, b or an advancement point) is at most
    :data:`MIN_CLEARANCE`, or after :data:`MAX_STEPS` steps. ``a == b``: certified iff
    the clearance at a exceeds :data:`MIN_CLEARANCE`. Symmetric in a and b.

    Parameters
    ----------
    a, b : numpy.ndarray
        Start and end configurations (rad), float64 (n,) (rows of a 2-D array are fine).
    lengths : numpy.ndarray
        Link lengths, float64 (n,).
    cx, cy, r2, link_obs, link_cnt : numpy.ndarray
        One problem's tables, from :func:`primsel.motion.collision.obstacle_tables`.

    Returns
    -------
    bool
        True when every configuration of the motion is at least ``MIN_CLEARANCE / 2``
        from every disc (hence collision-free).
    """
    return motion_steps(a, b, lengths, cx, cy, r2, link_obs, link_cnt) >= 0


# nogil: the other side of a race (primsel.online.race) runs meanwhile
@numba.njit(cache=True, nogil=True)
def path_certified(path, lengths, cx, cy, r2, link_obs, link_cnt):
    """True when every segment of the waypoint path is certified (:func:`motion_certified`).

    The answer of :func:`motion_certified` segment by segment, computed once per waypoint:
    each waypoint's clearance is evaluated once (not once for each of its two segments),
    and the advancement of a segment starts from its end's stored clearances (the
    advancement's first point is that end itself, so the steps are the same).

    Parameters
    ----------
    path : numpy.ndarray
        Waypoints (rad), float64 (m, n), m >= 1 (a single waypoint: its clearance).
    lengths : numpy.ndarray
        Link lengths, float64 (n,).
    cx, cy, r2, link_obs, link_cnt : numpy.ndarray
        One problem's tables, from :func:`primsel.motion.collision.obstacle_tables`.

    Returns
    -------
    bool
        Whether all m - 1 segments are certified.
    """
    n = lengths.shape[0]
    d_prev = np.empty(n)
    d_next = np.empty(n)
    rate = np.empty(n)
    dk = np.empty(n)
    q = np.empty(n)
    if (
        not link_clearances(path[0], lengths, cx, cy, r2, link_obs, link_cnt, d_prev)
        > MIN_CLEARANCE
    ):
        return False
    for i in range(path.shape[0] - 1):
        a = path[i]
        b = path[i + 1]
        if not link_clearances(b, lengths, cx, cy, r2, link_obs, link_cnt, d_next) > MIN_CLEARANCE:
            return False
        if _ordered(a, b):
            steps = _advance(a, b, d_prev, lengths, cx, cy, r2, link_obs, link_cnt, rate, dk, q)
        else:
            steps = _advance(b, a, d_next, lengths, cx, cy, r2, link_obs, link_cnt, rate, dk, q)
        if steps < 0:
            return False
        d_prev, d_next = d_next, d_prev
    return True


@numba.njit(cache=True)
def _segment_report(path, lengths, cx, cy, r2, link_obs, link_cnt, steps, clearance):
    for i in range(path.shape[0] - 1):
        steps[i] = motion_steps(path[i], path[i + 1], lengths, cx, cy, r2, link_obs, link_cnt)
    for i in range(path.shape[0]):
        clearance[i] = config_clearance(path[i], lengths, cx, cy, r2, link_obs, link_cnt)


def _inputs(path, lengths, centres, radii):
    path = check_path_array(path, n_links=None)
    lengths = np.ascontiguousarray(lengths, dtype=np.float64)
    if lengths.shape != (path.shape[1],):
        raise ValueError(f"lengths must have shape ({path.shape[1]},), got {lengths.shape}")
    return path, lengths, obstacle_tables(lengths, centres, radii)


def path_is_certified(
    path: np.ndarray, lengths: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> bool:
    """True when every straight segment of ``path`` is certified collision-free.

    Parameters
    ----------
    path : array_like
        Waypoints (m, n), m >= 2 (rad), n the number of links.
    lengths : array_like
        Link lengths (n,).
    centres, radii : array_like
        Obstacle centres (m, 2) and radii (m,).

    Returns
    -------
    bool
        :func:`path_certified` of the path.

    Raises
    ------
    ValueError
        For an invalid path (:func:`primsel.motion.collision.check_path_array`), lengths
        not of shape (n,) for a path (m, n), or different numbers of centres and radii.
    """
    path, lengths, tables = _inputs(path, lengths, centres, radii)
    return bool(path_certified(path, lengths, *tables))


def certify_path_report(
    path: np.ndarray, lengths: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> dict:
    """Per-segment certification of ``path``: which segments fail and how close it comes.

    Parameters
    ----------
    path : array_like
        Waypoints (m, n), m >= 2 (rad), n the number of links.
    lengths : array_like
        Link lengths (n,).
    centres, radii : array_like
        Obstacle centres (m, 2) and radii (m,).

    Returns
    -------
    dict
        ``certified`` (bool), ``segment_certified`` bool (m - 1,), ``segment_steps`` int
        (m - 1,) (advancement steps, -1 where not certified), ``waypoint_clearance``
        float (m,) (:func:`config_clearance`, :data:`NO_OBSTACLE` without reachable discs)
        and ``min_waypoint_clearance``.

    Raises
    ------
    ValueError
        As :func:`path_is_certified`.
    """
    path, lengths, tables = _inputs(path, lengths, centres, radii)
    steps = np.zeros(path.shape[0] - 1, dtype=np.int64)
    clearance = np.zeros(path.shape[0])
    _segment_report(path, lengths, *tables, steps, clearance)
    ok = steps >= 0
    return {
        "certified": bool(ok.all()),
        "segment_certified": ok,
        "segment_steps": steps,
        "waypoint_clearance": clearance,
        "min_waypoint_clearance": float(clearance.min()),
    }


__all__ = [
    "MAX_STEPS",
    "MIN_CLEARANCE",
    "NO_OBSTACLE",
    "certify_path_report",
    "config_clearance",
    "link_clearances",
    "motion_certified",
    "motion_steps",
    "path_certified",
    "path_is_certified",
]
