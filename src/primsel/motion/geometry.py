"""Geometry of the planar arm (paper V.B: 4 links; here any n >= 2): constants, kinematics.

The plain numpy statement of the collision geometry is here too (:func:`link_collisions`,
:func:`segment_hits_np`); the compiled checks that planning and adaptation use are in
:mod:`primsel.motion.collision` and do the same arithmetic.

Conventions
-----------
* Configurations of an n-link arm are relative joint angles ``q = (q0, ..., q_{n-1})`` in
  radians, joint limits ``[-pi, pi]``; the absolute angle of link k is ``q0 + ... + qk``.
  The number of links is that of the link lengths; :data:`N_LINKS` = 4 is the paper's arm
  (the default; the adaptation has a kernel specialised to it).
* The base is at the origin; link k runs from joint k to joint k+1.
* A link collides with a circular obstacle when the distance from its segment to the
  centre is strictly below the radius (exact segment-circle geometry, no sampling).
* Sine and cosine are evaluated with :func:`sincos` (range reduction + Taylor polynomials,
  |error| < 1e-11), not ``np.sin``/``np.cos``: numpy's SIMD libm and the libm numba links
  may differ in the last bit, and the numba kernel and the numpy reference must agree
  *exactly*. The polynomial is also ~2x faster than libm inside the kernel.
"""

from __future__ import annotations

import math

import numba
import numpy as np

#: Links of the paper's arm (the default arm; the adaptation has a kernel specialised to it).
N_LINKS = 4
JOINT_LIMIT = math.pi

#: Default start: link 1 at +45 deg, links 2-4 horizontal, the arm reaching to the right
#: (end effector at (0.927, 0.177)).
DEFAULT_START = (math.pi / 4, -math.pi / 4, 0.0, 0.0)
#: Default goal: the mirror image of the start in the y axis (reaching to the left), so every
#: solution sweeps the arm over the upper half of the workspace; the joint-1 limits forbid
#: the way round below.
DEFAULT_GOAL = (3 * math.pi / 4, math.pi / 4, 0.0, 0.0)

# fdlibm's two-part pi/2 for Cody-Waite range reduction (k * PIO2_HI is exact for |k| < 2^20).
_PIO2_HI = 1.57079632673412561417e00
_PIO2_LO = 6.07710050650619224932e-11
_TWO_OVER_PI = 6.36619772367581382433e-01

# Taylor coefficients of sin (to r^11) and cos (to r^12) on |r| <= pi/4: truncation error
# < 1e-11 (sub-nanometre at the arm's 1 m reach), two Horner steps cheaper than full precision.
_S1 = -1.0 / 6.0
_S2 = 1.0 / 120.0
_S3 = -1.0 / 5040.0
_S4 = 1.0 / 362880.0
_S5 = -1.0 / 39916800.0
_C1 = -0.5
_C2 = 1.0 / 24.0
_C3 = -1.0 / 720.0
_C4 = 1.0 / 40320.0
_C5 = -1.0 / 3628800.0
_C6 = 1.0 / 479001600.0


def _sincos_impl(x):
    """sin(x), cos(x) with arithmetic only: works on floats (numba) and arrays (numpy).

    Quadrant selection is done by multiplying with 0/1 masks, so there is no branch and the
    numpy and compiled versions perform the same IEEE operations in the same order.

    Parameters
    ----------
    x : float or numpy.ndarray
        Angle(s) in radians, float64.

    Returns
    -------
    sin_x, cos_x : float or numpy.ndarray
        Of the type and shape of ``x``, |error| < 1e-11.
    """
    k = np.floor(x * _TWO_OVER_PI + 0.5)
    r = (x - k * _PIO2_HI) - k * _PIO2_LO
    r2 = r * r
    r4 = r2 * r2
    # Estrin-style grouping: shorter dependency chains than Horner (same ops in numpy).
    s = r + (r * r2) * ((_S1 + r2 * _S2) + r4 * ((_S3 + r2 * _S4) + r4 * _S5))
    c = 1.0 + r2 * ((_C1 + r2 * _C2) + r4 * ((_C3 + r2 * _C4) + r4 * (_C5 + r2 * _C6)))
    # quadrant q = k mod 4 = 2 * hi + odd: sin = sign * (odd ? c : s), cos = sign * (odd ? -s : c)
    half = np.floor(k * 0.5)
    odd = k - 2.0 * half
    sign = 1.0 - 2.0 * (half - 2.0 * np.floor(half * 0.5))
    even = 1.0 - odd
    sin_x = sign * (s * even + c * odd)
    cos_x = sign * (c * even - s * odd)
    return sin_x, cos_x


#: Compiled scalar version, for use inside numba kernels.
sincos = numba.njit(cache=True, inline="always")(_sincos_impl)


def sincos_np(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Vectorised numpy version of :func:`sincos` (bit-identical results).

    Parameters
    ----------
    x : array_like of float
        Angles (rad).

    Returns
    -------
    sin_x, cos_x : numpy.ndarray
        float64 of the shape of ``x``, |error| < 1e-11.
    """
    x = np.asarray(x, dtype=np.float64)
    return _sincos_impl(x)


def as_configs(q: np.ndarray, n_links: int = N_LINKS) -> np.ndarray:
    """Configurations as a float64 array (m, n_links).

    Parameters
    ----------
    q : array_like
        Joint angles (rad), (m, n_links) or (n_links,).
    n_links : int
        Number of joints of a configuration (4, the paper's arm, by default).

    Returns
    -------
    numpy.ndarray
        float64 (m, n_links); a single configuration becomes (1, n_links).

    Raises
    ------
    ValueError
        If ``q`` is not of shape (m, n_links) or (n_links,).
    """
    q = np.asarray(q, dtype=np.float64)
    if q.ndim == 1:
        q = q[None, :]
    if q.ndim != 2 or q.shape[1] != n_links:
        raise ValueError(
            f"configurations must have shape (m, {n_links}) or ({n_links},), got {q.shape}"
        )
    return q


def joint_positions(q: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """Positions of the base and the n joint/tip points (same arithmetic as the compiled checker).

    Parameters
    ----------
    q : array_like
        Joint angles (rad), (m, n) or (n,), n the number of links.
    lengths : array_like
        Link lengths (n,).

    Returns
    -------
    numpy.ndarray
        float64 (m, n + 1, 2), or (n + 1, 2) for q (n,): point 0 the base, point k+1 the end
        of link k.

    Raises
    ------
    ValueError
        If ``q`` is not of shape (m, n) or (n,).
    """
    single = np.asarray(q).ndim == 1
    lengths = np.asarray(lengths, dtype=np.float64).reshape(-1)
    n = lengths.shape[0]
    q = as_configs(q, n)
    pts = np.zeros((q.shape[0], n + 1, 2))
    theta = np.zeros(q.shape[0])
    x = np.zeros(q.shape[0])
    y = np.zeros(q.shape[0])
    for k in range(n):
        theta = theta + q[:, k] if k else q[:, 0].copy()
        s, c = sincos_np(theta)
        x = x + lengths[k] * c
        y = y + lengths[k] * s
        pts[:, k + 1, 0] = x
        pts[:, k + 1, 1] = y
    return pts[0] if single else pts


def segment_point_distance(a: np.ndarray, b: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Euclidean distance from point(s) ``p`` to segment(s) ``a``-``b`` (exact, broadcasting).

    Parameters
    ----------
    a, b : array_like
        Segment end points (..., 2); ``a == b`` gives the distance to ``a``.
    p : array_like
        Points (..., 2).

    Returns
    -------
    numpy.ndarray
        float64 distances of the broadcast shape without the last axis.
    """
    a, b, p = (np.asarray(v, dtype=np.float64) for v in (a, b, p))
    d = b - a
    w = p - a
    dd = d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1]
    safe = np.where(dd > 0, dd, 1.0)
    t = np.clip((w[..., 0] * d[..., 0] + w[..., 1] * d[..., 1]) / safe, 0.0, 1.0)
    t = np.where(dd > 0, t, 0.0)
    ex = p[..., 0] - (a[..., 0] + t * d[..., 0])
    ey = p[..., 1] - (a[..., 1] + t * d[..., 1])
    return np.sqrt(ex * ex + ey * ey)


def link_collisions(
    q: np.ndarray, lengths: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> np.ndarray:
    """Per-link collision flags for configurations ``q`` against circles (numpy version).

    Exact: a link collides when its segment's distance to a centre is strictly below the
    radius. Used by tests and problem sampling; planning and adaptation use the compiled
    checker of :mod:`primsel.motion.collision`.

    Parameters
    ----------
    q : array_like
        Joint angles (rad), (p, n) or (n,), n the number of links.
    lengths : array_like
        Link lengths (n,).
    centres, radii : array_like
        Obstacle centres (m, 2) and radii (m,), m >= 0.

    Returns
    -------
    numpy.ndarray
        bool (p, n) (p = 1 for q (n,)): True where link k of configuration i collides.

    Raises
    ------
    ValueError
        For a bad ``q`` shape or different numbers of centres and radii.
    """
    lengths = np.asarray(lengths, dtype=np.float64).reshape(-1)
    pts = joint_positions(as_configs(q, lengths.shape[0]), lengths)
    centres = np.asarray(centres, dtype=np.float64).reshape(-1, 2)
    radii = np.asarray(radii, dtype=np.float64).reshape(-1)
    if centres.shape[0] != radii.shape[0]:
        raise ValueError(f"{centres.shape[0]} centres but {radii.shape[0]} radii")
    if centres.shape[0] == 0:
        return np.zeros((pts.shape[0], lengths.shape[0]), dtype=bool)
    a = pts[:, :-1, None, :]
    b = pts[:, 1:, None, :]
    c = centres[None, None, :, :]
    return np.any(segment_hits_np(a, b, c, (radii * radii)[None, None, :]), axis=2)


def segment_hits_np(a: np.ndarray, b: np.ndarray, c: np.ndarray, r2: np.ndarray) -> np.ndarray:
    """Broadcasting segment-circle test, the exact arithmetic of the compiled checker.

    The same operations in the same order as the per-link segment test of
    :func:`primsel.motion.collision.config_collides`.

    Parameters
    ----------
    a, b : numpy.ndarray
        Segment end points (..., 2), segments of positive length.
    c : numpy.ndarray
        Circle centres (..., 2).
    r2 : numpy.ndarray
        Radii squared (...).

    Returns
    -------
    numpy.ndarray
        bool, True where the squared segment-centre distance is strictly below ``r2``.
    """
    ax, ay = a[..., 0], a[..., 1]
    dx = b[..., 0] - ax
    dy = b[..., 1] - ay
    wx = c[..., 0] - ax
    wy = c[..., 1] - ay
    dd = dx * dx + dy * dy
    t = (wx * dx + wy * dy) / dd
    t = np.minimum(np.maximum(t, 0.0), 1.0)
    ex = c[..., 0] - (ax + t * dx)
    ey = c[..., 1] - (ay + t * dy)
    return ex * ex + ey * ey < r2
