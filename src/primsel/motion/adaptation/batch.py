"""The compiled batch collision check of the adaptation kernel (numba).

:func:`batch_collide` decides, for a batch of configurations, exactly what
:func:`primsel.motion.collision.config_collides` decides for each, faster:

* forward kinematics and the link-obstacle tests run in single precision, vectorised
  (loops index with unsigned integers, so numba omits the negative-index wraparound that
  otherwise keeps LLVM from vectorising them); the link angles are summed in a pass of
  their own, so the trigonometry reads only float32 and vectorises twice as wide;
* the segment test is division-free (the link's length is a constant of the arm);
* the tests run over chunks of :data:`CHUNK` configurations with a constant trip count.
  Every reachable obstacle is tested against every link: culling obstacles by the bounding
  box of a chunk or of the whole batch was measured slower than testing them all;
* a configuration whose least squared gap lies within :data:`CONTACT_BAND` of contact, where
  single-precision rounding could decide differently, is checked again with the double
  precision arithmetic of the reference. Outside the band both agree, so the flags, and with
  them every trial's outcome, rounds and checks, equal the numpy reference's.

:func:`batch_collide` is the paper's 4-link arm's; :func:`batch_collide_n` is the same check
for any number of links (with :func:`primsel.motion.collision.config_collides_q` as the
exact check). The trial loop calls them through the arm's robot
(:mod:`primsel.motion.adaptation.arm_robot`).
"""

from __future__ import annotations

import numba
import numpy as np

from primsel.motion.collision import config_collides, config_collides_q

#: Half-width (m^2) of the band around the contact threshold |centre - link|^2 = r^2 inside
#: which the fast single-precision test is not trusted; such a configuration is decided
#: again by :func:`primsel.motion.collision.config_collides` (double precision, the
#: reference's arithmetic). The fast test's error is below 1e-6 m in a position, so below
#: ~5e-6 m^2 in a squared distance within the 1.2 m box: outside the band both tests agree.
CONTACT_BAND = 3e-5

#: Larger than any squared gap in the workspace (m^2).
FAR_SQ = 1e6

#: Configurations per chunk of the link-obstacle tests (a constant trip count: full chunks
#: compile to straight vector code; the last, partial chunk runs a variable-length loop).
CHUNK = 16

_F = np.float32
_PIO2_HI32 = _F(1.5703125)  # pi/2 = HI + MID + LO, HI and MID with few mantissa bits
_PIO2_MID32 = _F(4.837512969970703125e-4)
_PIO2_LO32 = _F(7.54978995489188216e-8)
_TWO_OVER_PI32 = _F(0.6366197723675814)
_S1_32 = _F(-1.0 / 6.0)
_S2_32 = _F(1.0 / 120.0)
_S3_32 = _F(-1.0 / 5040.0)
_C1_32 = _F(-0.5)
_C2_32 = _F(1.0 / 24.0)
_C3_32 = _F(-1.0 / 720.0)
_C4_32 = _F(1.0 / 40320.0)
_HALF32 = _F(0.5)
_ONE32 = _F(1.0)
_TWO32 = _F(2.0)


@numba.njit(cache=True, fastmath=True, inline="always")
def _sincos32(x):
    """sin, cos in single precision, branch-free (vectorises): |error| < 1e-6 for |x| < 20."""
    k = np.floor(x * _TWO_OVER_PI32 + _HALF32)
    r = ((x - k * _PIO2_HI32) - k * _PIO2_MID32) - k * _PIO2_LO32
    r2 = r * r
    s = r + r * r2 * (_S1_32 + r2 * (_S2_32 + r2 * _S3_32))
    c = _ONE32 + r2 * (_C1_32 + r2 * (_C2_32 + r2 * (_C3_32 + r2 * _C4_32)))
    half = np.floor(k * _HALF32)
    odd = k - _TWO32 * half
    sign = _ONE32 - _TWO32 * (half - _TWO32 * np.floor(half * _HALF32))
    even = _ONE32 - odd
    return sign * (s * even + c * odd), sign * (c * even - s * odd)


@numba.njit(cache=True, fastmath=True, inline="always")
def _angles32(Q, m, T):
    """Absolute link angles, single precision: T[k, i] = q0 + .. + qk of configuration i.

    A pass of its own, so that :func:`_forward32` reads only float32 and LLVM vectorises it
    twice as wide as a loop that also reads the float64 angles.
    """
    q0 = Q[0]
    q1 = Q[1]
    q2 = Q[2]
    q3 = Q[3]
    t0 = T[0]
    t1 = T[1]
    t2 = T[2]
    t3 = T[3]
    for j in range(m):
        i = np.uint64(j)
        t = _F(q0[i])
        t0[i] = t
        t = t + _F(q1[i])
        t1[i] = t
        t = t + _F(q2[i])
        t2[i] = t
        t = t + _F(q3[i])
        t3[i] = t


@numba.njit(cache=True, fastmath=True, inline="always")
def _forward32(T, m, lengths, P):
    """Joint positions, single precision, from absolute link angles T (4, m) into P (10, m).

    Rows 2j + 2 and 2j + 3 are the x and y of the end of link j; rows 0 and 1 (the base) are
    zero from :func:`batch_workspace`."""
    l0 = _F(lengths[0])
    l1 = _F(lengths[1])
    l2 = _F(lengths[2])
    l3 = _F(lengths[3])
    t0 = T[0]
    t1 = T[1]
    t2 = T[2]
    t3 = T[3]
    x1 = P[2]
    y1 = P[3]
    x2 = P[4]
    y2 = P[5]
    x3 = P[6]
    y3 = P[7]
    x4 = P[8]
    y4 = P[9]
    for j in range(m):
        i = np.uint64(j)
        s, c = _sincos32(t0[i])
        x = l0 * c
        y = l0 * s
        x1[i] = x
        y1[i] = y
        s, c = _sincos32(t1[i])
        x = x + l1 * c
        y = y + l1 * s
        x2[i] = x
        y2[i] = y
        s, c = _sincos32(t2[i])
        x = x + l2 * c
        y = y + l2 * s
        x3[i] = x
        y3[i] = y
        s, c = _sincos32(t3[i])
        x = x + l3 * c
        y = y + l3 * s
        x4[i] = x
        y4[i] = y


@numba.njit(cache=True, fastmath=True, inline="always")
def _link_gap(P, ka, i0, n, cx, cy, r2, link_sq, gap):
    """Lower gap[i0:i0+n] to |centre - link ka|^2 - r^2 of circle (cx, cy, r2), approximately.

    Division-free form: with w = centre - a, d = b - a, u = w.d clamped to [0, |d|^2] as u_c,
    |centre - segment|^2 = |w|^2 - u_c (2u - u_c) / |d|^2, and |d|^2 is the link's length
    squared (``link_sq``). Unsigned indices: numba then omits the negative-index wraparound
    and LLVM vectorises the loop.
    """
    zero = _F(0.0)
    two = _F(2.0)
    inv_sq = _ONE32 / link_sq
    ra = np.uint64(2 * ka)
    base = np.uint64(i0)
    for j in range(n):
        i = base + np.uint64(j)
        ax = P[ra, i]
        ay = P[ra + np.uint64(1), i]
        dx = P[ra + np.uint64(2), i] - ax
        dy = P[ra + np.uint64(3), i] - ay
        wx = cx - ax
        wy = cy - ay
        u = wx * dx + wy * dy
        uc = min(max(u, zero), link_sq)
        g = (wx * wx + wy * wy - r2) - uc * (two * u - uc) * inv_sq
        gap[i] = min(gap[i], g)


@numba.njit(cache=True, fastmath=True, inline="always")
def _chunk_gaps(P, i0, n, lengths, cx, cy, r2, link_obs, link_cnt, gap):
    """Least squared gaps gap[i0:i0+n] of configurations i0..i0+n-1 (approximate)."""
    base = np.uint64(i0)
    for j in range(n):
        gap[base + np.uint64(j)] = _F(FAR_SQ)
    for k in range(4):
        link_sq = _F(lengths[k] * lengths[k])
        for j in range(link_cnt[k]):
            o = link_obs[k, j]
            _link_gap(P, k, i0, n, _F(cx[o]), _F(cy[o]), _F(r2[o]), link_sq, gap)


@numba.njit(cache=True)
def batch_workspace(width):
    """Workspace of :func:`batch_collide` for up to ``width`` configurations.

    Parameters
    ----------
    width : int
        The most configurations one call will check.

    Returns
    -------
    P : numpy.ndarray
        float32 (14, width), zero: positions (rows 0-9) and link angles (rows 10-13).
    gap : numpy.ndarray
        float32 (width,): the least squared gaps.
    """
    return np.zeros((14, width), dtype=np.float32), np.empty(width, dtype=np.float32)


@numba.njit(cache=True, fastmath=True)
def batch_collide(Q, m, lengths, tables, P, gap, hit):
    """Collision flags of a batch of configurations laid out per joint.

    The flags are those of :func:`primsel.motion.collision.config_collides`, configuration
    by configuration. The work is organised in chunks of :data:`CHUNK` consecutive
    configurations: per chunk, every link is tested against every obstacle it can reach
    with the single-precision test of :func:`_link_gap`; a configuration whose least gap
    lies inside the band of :data:`CONTACT_BAND` is checked again exactly.

    Parameters
    ----------
    Q : numpy.ndarray
        (4, >= m) joint angles, configuration i in column i.
    m : int
        Number of configurations to check.
    lengths : numpy.ndarray
        Link lengths (4,).
    tables : ObstacleTables
        The obstacle tables of one problem.
    P : numpy.ndarray
        float32 (14, >= m) workspace (:func:`batch_workspace`): rows 0-9 the joint positions
        (rows 0 and 1, the base, zero), rows 10-13 the absolute link angles.
    gap : numpy.ndarray
        float32 (>= m,) workspace: the least squared gap of each configuration.
    hit : numpy.ndarray
        bool (>= m,) output: ``hit[i]`` is set to whether configuration i collides.
    """
    T = P[10:14]
    _angles32(Q, m, T)
    _forward32(T, m, lengths, P)
    cx = tables.cx
    cy = tables.cy
    r2 = tables.r2
    link_obs = tables.link_obs
    link_cnt = tables.link_cnt
    band = _F(CONTACT_BAND)
    full = m - m % CHUNK
    for i0 in range(0, full, CHUNK):
        _chunk_gaps(P, i0, CHUNK, lengths, cx, cy, r2, link_obs, link_cnt, gap)
    if full < m:
        _chunk_gaps(P, full, m - full, lengths, cx, cy, r2, link_obs, link_cnt, gap)
    unsure = False
    for j in range(m):
        i = np.uint64(j)
        g = gap[i]
        hit[i] = g < -band
        unsure |= (g >= -band) & (g <= band)
    if unsure:
        for i in range(m):
            g = gap[i]
            if -band <= g <= band:
                hit[i] = config_collides(
                    Q[0, i], Q[1, i], Q[2, i], Q[3, i], lengths, cx, cy, r2, link_obs, link_cnt
                )


# ------------------------------------------------------------------ any number of links
#
# The same check for an arm of n links (the robot ``PlanarArmKernel`` of
# :mod:`primsel.motion.adaptation.arm_robot`); the 4-link functions above stay the paper's
# arm's fast path. Differences: the absolute link angles are summed in double precision (in
# the reference's order) and reduced to [-pi, pi] before the conversion to single precision,
# so the angles' error (below 2e-7 rad) does not grow with the number of links, and the
# trigonometry's argument stays within the range of :func:`_sincos32`. A joint position is
# then off by about 1.5e-6 x the reach (the trigonometry's error) plus the rounding of n
# single-precision products and sums (about 6e-8 m per link within a reach of 1): below
# 3e-6 m for 20 links, which moves a squared gap near contact by far less than the band;
# configurations inside the band are decided again exactly by
# :func:`primsel.motion.collision.config_collides_q`.

_TWO_PI64 = 6.283185307179586
_INV_TWO_PI64 = 1.0 / 6.283185307179586


@numba.njit(cache=True, fastmath=True, inline="always")
def _angles32_n(Q, m, acc, P, row0):
    """Absolute link angles of configurations 0..m-1 into P[row0 + k], single precision.

    ``acc`` (float64, >= m) holds the running sums q0 + .. + qk (double precision, the
    reference's order); each is reduced to [-pi, pi] and then rounded to single precision.
    """
    q = Q[0]
    t = P[row0]
    for j in range(m):
        i = np.uint64(j)
        a = q[i]
        acc[i] = a
        t[i] = _F(a - _TWO_PI64 * np.floor(a * _INV_TWO_PI64 + 0.5))
    for k in range(1, Q.shape[0]):
        q = Q[k]
        t = P[row0 + k]
        for j in range(m):
            i = np.uint64(j)
            a = acc[i] + q[i]
            acc[i] = a
            t[i] = _F(a - _TWO_PI64 * np.floor(a * _INV_TWO_PI64 + 0.5))


@numba.njit(cache=True, fastmath=True, inline="always")
def _forward32_n(P, m, lengths, row0):
    """Joint positions, single precision: rows 2k + 2, 2k + 3 the end of link k.

    The angles are in rows ``row0 + k``; rows 0 and 1 (the base) are zero from
    :func:`batch_workspace_n`."""
    for k in range(lengths.shape[0]):
        lk = _F(lengths[k])
        t = P[row0 + k]
        xa = P[2 * k]
        ya = P[2 * k + 1]
        xb = P[2 * k + 2]
        yb = P[2 * k + 3]
        for j in range(m):
            i = np.uint64(j)
            s, c = _sincos32(t[i])
            xb[i] = xa[i] + lk * c
            yb[i] = ya[i] + lk * s


@numba.njit(cache=True, fastmath=True, inline="always")
def _chunk_gaps_n(P, i0, n, lengths, cx, cy, r2, link_obs, link_cnt, gap):
    """Least squared gaps gap[i0:i0+n] over every link of an n-link arm (approximate)."""
    base = np.uint64(i0)
    for j in range(n):
        gap[base + np.uint64(j)] = _F(FAR_SQ)
    for k in range(lengths.shape[0]):
        link_sq = _F(lengths[k] * lengths[k])
        for j in range(link_cnt[k]):
            o = link_obs[k, j]
            _link_gap(P, k, i0, n, _F(cx[o]), _F(cy[o]), _F(r2[o]), link_sq, gap)


@numba.njit(cache=True)
def batch_workspace_n(n_links, width):
    """Workspace of :func:`batch_collide_n` for up to ``width`` configurations of n links.

    Parameters
    ----------
    n_links : int
        The arm's number of links n.
    width : int
        The most configurations one call will check.

    Returns
    -------
    P : numpy.ndarray
        float32 (3n + 2, width), zero: positions (rows 0 .. 2n + 1) and link angles (rows
        2n + 2 .. 3n + 1).
    acc : numpy.ndarray
        float64 (width,): running angle sums.
    gap : numpy.ndarray
        float32 (width,): the least squared gaps.
    """
    return (
        np.zeros((3 * n_links + 2, width), dtype=np.float32),
        np.empty(width),
        np.empty(width, dtype=np.float32),
    )


@numba.njit(cache=True, fastmath=True)
def _approximate_flags_n(Q, m, lengths, tables, P, acc, gap, hit):
    """The single-precision part of :func:`batch_collide_n`: gaps and flags; whether any
    configuration lies inside the band (a function of its own, so that the exact check is
    not compiled with this function's fast-math flags, which numba passes on to callees)."""
    # the angles are P's last n rows; taking their first row from the shapes (not as
    # 2 n + 2 from the lengths) was measured to let LLVM vectorise the kinematics, 7x faster
    row0 = P.shape[0] - Q.shape[0]
    _angles32_n(Q, m, acc, P, row0)
    _forward32_n(P, m, lengths, row0)
    cx = tables.cx
    cy = tables.cy
    r2 = tables.r2
    link_obs = tables.link_obs
    link_cnt = tables.link_cnt
    band = _F(CONTACT_BAND)
    full = m - m % CHUNK
    for i0 in range(0, full, CHUNK):
        _chunk_gaps_n(P, i0, CHUNK, lengths, cx, cy, r2, link_obs, link_cnt, gap)
    if full < m:
        _chunk_gaps_n(P, full, m - full, lengths, cx, cy, r2, link_obs, link_cnt, gap)
    unsure = False
    for j in range(m):
        i = np.uint64(j)
        g = gap[i]
        hit[i] = g < -band
        unsure |= (g >= -band) & (g <= band)
    return unsure


@numba.njit(cache=True)
def batch_collide_n(Q, m, lengths, tables, P, acc, gap, hit):
    """Collision flags of a batch of configurations of an n-link arm, laid out per joint.

    The flags are those of :func:`primsel.motion.collision.config_collides_q`,
    configuration by configuration; the organisation is that of :func:`batch_collide`
    (chunks of :data:`CHUNK`, every reachable obstacle against every link, the exact check
    inside the band of :data:`CONTACT_BAND`). The exact check runs in this function, which
    is compiled without fast-math, on a contiguous copy of the configuration: the
    arithmetic of :func:`~primsel.motion.collision.config_collides_q` called anywhere else
    (numba passes a caller's fast-math flags on to the functions it calls, which would let
    LLVM fuse multiply-adds and round differently at a grazing contact).

    Parameters
    ----------
    Q : numpy.ndarray
        (n, >= m) joint angles, configuration i in column i.
    m : int
        Number of configurations to check.
    lengths : numpy.ndarray
        Link lengths (n,).
    tables : ObstacleTables
        The obstacle tables of one problem (``link_obs`` (n, M), ``link_cnt`` (n,)).
    P, acc, gap : numpy.ndarray
        Workspace from :func:`batch_workspace_n` (width >= m).
    hit : numpy.ndarray
        bool (>= m,) output: ``hit[i]`` is set to whether configuration i collides.
    """
    if _approximate_flags_n(Q, m, lengths, tables, P, acc, gap, hit):
        band = _F(CONTACT_BAND)
        nj = lengths.shape[0]
        q = np.empty(nj)
        for i in range(m):
            g = gap[i]
            if -band <= g <= band:
                for k in range(nj):
                    q[k] = Q[k, i]
                hit[i] = config_collides_q(
                    q, lengths, tables.cx, tables.cy, tables.r2, tables.link_obs, tables.link_cnt
                )
