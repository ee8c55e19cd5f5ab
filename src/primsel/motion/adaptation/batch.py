"""The compiled batch collision check of the adaptation kernel (numba).

:func:`batch_collide` decides, for a batch of configurations, exactly what
:func:`primsel.motion.collision.config_collides` decides for each, faster:

* forward kinematics and the link-obstacle tests run in single precision, vectorised
  (loops index with unsigned integers, so numba omits the negative-index wraparound that
  otherwise keeps LLVM from vectorising them);
* the segment test is division-free (the link's length is a constant of the arm);
* per chunk of consecutive configurations and per link, only the obstacles whose disc
  reaches the bounding box of the link's end points are tested (exact: a link lies inside
  the box of its end points);
* a configuration whose least squared gap lies within :data:`CONTACT_BAND` of contact, where
  single-precision rounding could decide differently, is checked again with the double
  precision arithmetic of the reference. Outside the band both agree, so the flags, and with
  them every trial's outcome, rounds and checks, equal the numpy reference's.
"""

from __future__ import annotations

import numba
import numpy as np

from primsel.motion.collision import config_collides

#: Half-width (m^2) of the band around the contact threshold |centre - link|^2 = r^2 inside
#: which the fast single-precision test is not trusted; such a configuration is decided
#: again by :func:`primsel.motion.collision.config_collides` (double precision, the
#: reference's arithmetic). The fast test's error is below 1e-6 m in a position, so below
#: ~5e-6 m^2 in a squared distance within the 1.2 m box: outside the band both tests agree.
CONTACT_BAND = 3e-5

#: Larger than any squared gap in the workspace (m^2).
FAR_SQ = 1e6

#: Configurations per culling chunk: an obstacle is tested against a link only where its
#: disc reaches the bounding box of that link's positions over the chunk.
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
def _forward32(Q, m, lengths, P):
    """Joint positions, single precision, of configurations Q (4, m) into P (10, m).

    Rows 2j + 2 and 2j + 3 are the x and y of the end of link j; rows 0 and 1 (the base) are
    zero from :func:`_workspace`.
    """
    l0 = _F(lengths[0])
    l1 = _F(lengths[1])
    l2 = _F(lengths[2])
    l3 = _F(lengths[3])
    q0 = Q[0]
    q1 = Q[1]
    q2 = Q[2]
    q3 = Q[3]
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
        t = _F(q0[i])
        s, c = _sincos32(t)
        x = l0 * c
        y = l0 * s
        x1[i] = x
        y1[i] = y
        t = t + _F(q1[i])
        s, c = _sincos32(t)
        x = x + l1 * c
        y = y + l1 * s
        x2[i] = x
        y2[i] = y
        t = t + _F(q2[i])
        s, c = _sincos32(t)
        x = x + l2 * c
        y = y + l2 * s
        x3[i] = x
        y3[i] = y
        t = t + _F(q3[i])
        s, c = _sincos32(t)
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
def _chunk_box(P, ka, i0, n):
    """Bounding box (x_lo, x_hi, y_lo, y_hi) of link ka's end points over configs i0..i0+n-1."""
    ra = np.uint64(2 * ka)
    base = np.uint64(i0)
    xlo = P[ra, base]
    xhi = xlo
    ylo = P[ra + np.uint64(1), base]
    yhi = ylo
    for j in range(n):
        i = base + np.uint64(j)
        xa = P[ra, i]
        ya = P[ra + np.uint64(1), i]
        xb = P[ra + np.uint64(2), i]
        yb = P[ra + np.uint64(3), i]
        xlo = min(xlo, min(xa, xb))
        xhi = max(xhi, max(xa, xb))
        ylo = min(ylo, min(ya, yb))
        yhi = max(yhi, max(ya, yb))
    return xlo, xhi, ylo, yhi


@numba.njit(cache=True, fastmath=True)
def batch_collide(Q, m, lengths, tables, P, gap, hit):
    """Collision flags of a batch of configurations laid out per joint.

    The flags are those of :func:`primsel.motion.collision.config_collides`, configuration
    by configuration. The work is organised in chunks of :data:`CHUNK` consecutive
    configurations: per chunk and link, an obstacle is tested only when its disc reaches the
    bounding box of the link's end points over the chunk (a link lies inside the box of its
    end points, so skipping is exact), with the single-precision test of :func:`_link_gap`;
    a configuration whose least gap lies inside the band of :data:`CONTACT_BAND` is checked
    again exactly.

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
        float32 (10, >= m) workspace for the joint positions (rows 0 and 1 zero).
    gap : numpy.ndarray
        float32 (>= m,) workspace: the least squared gap of each configuration.
    hit : numpy.ndarray
        bool (>= m,) output: ``hit[i]`` is set to whether configuration i collides.
    """
    _forward32(Q, m, lengths, P)
    cx = tables.cx
    cy = tables.cy
    r2 = tables.r2
    link_obs = tables.link_obs
    link_cnt = tables.link_cnt
    zero = _F(0.0)
    band = _F(CONTACT_BAND)
    for i in range(m):
        gap[i] = _F(FAR_SQ)
    for i0 in range(0, m, CHUNK):
        n = min(CHUNK, m - i0)
        for k in range(4):
            cnt = link_cnt[k]
            if cnt == 0:
                continue
            xlo, xhi, ylo, yhi = _chunk_box(P, k, i0, n)
            link_sq = _F(lengths[k] * lengths[k])
            for j in range(cnt):
                o = link_obs[k, j]
                ox = _F(cx[o])
                oy = _F(cy[o])
                gx = max(max(xlo - ox, ox - xhi), zero)
                gy = max(max(ylo - oy, oy - yhi), zero)
                # the box has the fast test's error too: cull only outside the band
                if gx * gx + gy * gy - _F(r2[o]) > band:
                    continue
                _link_gap(P, k, i0, n, ox, oy, _F(r2[o]), link_sq, gap)
    for i in range(m):
        g = gap[i]
        if g < -band:
            hit[i] = True
        elif g > band:
            hit[i] = False
        else:
            hit[i] = config_collides(
                Q[0, i], Q[1, i], Q[2, i], Q[3, i], lengths, cx, cy, r2, link_obs, link_cnt
            )
