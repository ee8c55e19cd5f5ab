"""The Panda's exact configuration check and clearances, compiled.

A configuration q collides when

* a joint is outside its URDF limits, or
* a sphere touches an obstacle: the distance from its centre to a box is <= its radius
  (the box's squared distance ``sum_i max(|a_i . (x - c)| - h_i, 0)^2`` against r^2), or
  the distance from its centre to a capsule's segment is <= its radius plus the capsule's,
  or
* two spheres of a link pair the SRDF leaves enabled touch (centre distance <= the sum of
  the radii).

Touching counts as a collision. The test runs per link: a link's bounding sphere is tested
first, and its spheres only when that one touches the obstacle (or the other link's
bounding sphere). The bounding sphere contains the link's spheres, so the pruning changes
no decision: the check is exact (up to floating-point rounding of the distances, which the
tests bound), and stops at the first contact.

:func:`clearances` gives, per link and per enabled pair, the clearance (distance minus
radii, <= 0 in contact) or a lower bound on it that is exact for the nearest obstacles; the
certificate (:mod:`primsel.motion.panda.certify`) steps by them.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from primsel.motion.panda.kinematics import joint_frames, link_bound, link_spheres

#: The clearance reported for a link with no obstacle.
NO_OBSTACLE = 1e300

#: Self pairs whose bounding spheres are farther apart than this (m) report the bounding
#: spheres' gap as their clearance (a lower bound); nearer ones are computed sphere by
#: sphere.
SELF_REFINE = 0.1


@numba.njit(cache=True, inline="always")
def _box_sq(x, y, z, scene, o):
    """Squared distance from (x, y, z) to box o of ``scene`` (0 inside)."""
    dx = x - scene.box_centre[o, 0]
    dy = y - scene.box_centre[o, 1]
    dz = z - scene.box_centre[o, 2]
    acc = 0.0
    for i in range(3):
        u = (
            abs(
                scene.box_axes[o, i, 0] * dx
                + scene.box_axes[o, i, 1] * dy
                + scene.box_axes[o, i, 2] * dz
            )
            - scene.box_half[o, i]
        )
        if u > 0.0:
            acc += u * u
    return acc


@numba.njit(cache=True, inline="always")
def _capsule_sq(x, y, z, scene, o):
    """Squared distance from (x, y, z) to the segment of capsule o of ``scene``."""
    wx = x - scene.capsule_a[o, 0]
    wy = y - scene.capsule_a[o, 1]
    wz = z - scene.capsule_a[o, 2]
    dx = scene.capsule_d[o, 0]
    dy = scene.capsule_d[o, 1]
    dz = scene.capsule_d[o, 2]
    t = (wx * dx + wy * dy + wz * dz) * scene.capsule_inv[o]
    t = min(max(t, 0.0), 1.0)
    ex = wx - t * dx
    ey = wy - t * dy
    ez = wz - t * dz
    return ex * ex + ey * ey + ez * ez


@numba.njit(cache=True, inline="always")
def _link_obstacle(kernel, scene, W, k, o):
    """Clearance of link k's spheres (centres W) to obstacle o (boxes first, then capsules)."""
    rad = kernel.sphere_radius
    nb = scene.n_boxes
    best = NO_OBSTACLE
    for s in range(kernel.link_start[k], kernel.link_start[k + 1]):
        if o < nb:
            g = math.sqrt(_box_sq(W[s, 0], W[s, 1], W[s, 2], scene, o)) - rad[s]
        else:
            c = o - nb
            g = math.sqrt(_capsule_sq(W[s, 0], W[s, 1], W[s, 2], scene, c)) - rad[s]
            g -= scene.capsule_radius[c]
        if g < best:
            best = g
    return best


@numba.njit(cache=True)
def workspace(kernel):
    """Scratch arrays of one check: ``(R, p, W, B, done, q)``.

    Frames R (n + 1, 3, 3) and p (n + 1, 3), sphere centres W (S, 3), bounding-sphere
    centres B (L, 3), per-link flags (L,) and a configuration (n,).
    """
    n = kernel.joint_rot.shape[0]
    return (
        np.empty((n + 1, 3, 3)),
        np.empty((n + 1, 3)),
        np.empty((kernel.sphere_radius.shape[0], 3)),
        np.empty((kernel.link_frame.shape[0], 3)),
        np.zeros(kernel.link_frame.shape[0], dtype=np.bool_),
        np.empty(n),
    )


@numba.njit(cache=True, inline="always")
def within_limits(kernel, q):
    """Whether every joint of q is within its limits (inclusive)."""
    for j in range(kernel.lower.shape[0]):
        if not (kernel.lower[j] <= q[j] <= kernel.upper[j]):
            return False
    return True


@numba.njit(cache=True)
def collides_ws(kernel, scene, q, ws):
    """Whether configuration q (n,) collides in ``scene``, with scratch ``ws``.

    Parameters
    ----------
    kernel : PandaKernel
    scene : PandaScene
        One problem's obstacles.
    q : numpy.ndarray
        float64 (n,).
    ws : tuple
        :func:`workspace` of the kernel.

    Returns
    -------
    bool
    """
    if not within_limits(kernel, q):
        return True
    R, p, W, B, done, _q = ws
    joint_frames(kernel, q, R, p)
    rad = kernel.sphere_radius
    start = kernel.link_start
    nl = kernel.link_frame.shape[0]
    for k in range(nl):
        link_bound(kernel, R, p, k, B)
        done[k] = False
    for k in range(nl):
        bx = B[k, 0]
        by = B[k, 1]
        bz = B[k, 2]
        br = kernel.link_radius[k]
        for o in range(scene.n_boxes):
            if _box_sq(bx, by, bz, scene, o) <= br * br:
                if not done[k]:
                    link_spheres(kernel, R, p, k, W)
                    done[k] = True
                for s in range(start[k], start[k + 1]):
                    if _box_sq(W[s, 0], W[s, 1], W[s, 2], scene, o) <= rad[s] * rad[s]:
                        return True
        for o in range(scene.n_capsules):
            rc = scene.capsule_radius[o]
            if _capsule_sq(bx, by, bz, scene, o) <= (br + rc) * (br + rc):
                if not done[k]:
                    link_spheres(kernel, R, p, k, W)
                    done[k] = True
                for s in range(start[k], start[k + 1]):
                    lim = rad[s] + rc
                    if _capsule_sq(W[s, 0], W[s, 1], W[s, 2], scene, o) <= lim * lim:
                        return True
    pairs = kernel.self_pairs
    for i in range(pairs.shape[0]):
        k1 = pairs[i, 0]
        k2 = pairs[i, 1]
        dx = B[k1, 0] - B[k2, 0]
        dy = B[k1, 1] - B[k2, 1]
        dz = B[k1, 2] - B[k2, 2]
        lim = kernel.link_radius[k1] + kernel.link_radius[k2]
        if dx * dx + dy * dy + dz * dz > lim * lim:
            continue
        for k in (k1, k2):
            if not done[k]:
                link_spheres(kernel, R, p, k, W)
                done[k] = True
        for s1 in range(start[k1], start[k1 + 1]):
            for s2 in range(start[k2], start[k2 + 1]):
                dx = W[s1, 0] - W[s2, 0]
                dy = W[s1, 1] - W[s2, 1]
                dz = W[s1, 2] - W[s2, 2]
                lim = rad[s1] + rad[s2]
                if dx * dx + dy * dy + dz * dz <= lim * lim:
                    return True
    return False


@numba.njit(cache=True)
def config_collides(kernel, scene, q):
    """Whether configuration q (n,) collides in ``scene`` (the module docstring's check).

    Parameters
    ----------
    kernel : PandaKernel
    scene : PandaScene
        One problem's obstacles.
    q : numpy.ndarray
        float64 (n,).

    Returns
    -------
    bool
    """
    return collides_ws(kernel, scene, q, workspace(kernel))


@numba.njit(cache=True)
def configs_collide(kernel, scene, Q, out):
    """``out[i]`` = whether configuration ``Q[i]`` collides, for Q (m, n).

    Parameters
    ----------
    kernel : PandaKernel
    scene : PandaScene
    Q : numpy.ndarray
        float64 (m, n).
    out : numpy.ndarray
        bool (m,), overwritten.
    """
    ws = workspace(kernel)
    for i in range(Q.shape[0]):
        out[i] = collides_ws(kernel, scene, Q[i], ws)


# nogil: the other side of a race (primsel.online.race) runs meanwhile
@numba.njit(cache=True, nogil=True)
def motion_sampled_collides(kernel, scene, a, b, per_unit):
    """Whether a configuration of a -> b sampled at ``per_unit`` steps per unit collides.

    VAMP's resolution (32 for the Panda): ``k = max(1, ceil(per_unit |b - a|_2))`` steps,
    the configurations ``a + (i / k)(b - a)``, i = 0 .. k, each checked exactly. A sample,
    not a certificate (:func:`primsel.motion.panda.certify.motion_certified`).

    Returns
    -------
    bool
    """
    ws = workspace(kernel)
    q = ws[5]
    n = a.shape[0]
    d2 = 0.0
    for j in range(n):
        d2 += (b[j] - a[j]) * (b[j] - a[j])
    k = max(1, math.ceil(per_unit * math.sqrt(d2)))
    for i in range(k + 1):
        f = i / k
        for j in range(n):
            q[j] = a[j] + f * (b[j] - a[j])
        if collides_ws(kernel, scene, q, ws):
            return True
    return False


@numba.njit(cache=True)
def clearances(kernel, scene, q, ws, d_link, d_pair, lb):
    """Per-link obstacle clearances and per-pair self clearances of q (lower bounds).

    ``d_link[k]`` is the smallest over obstacles of (distance from a sphere centre of link
    k to the obstacle) - (the sphere's radius) - (the capsule's radius), computed exactly
    for the obstacle whose bound is least and every obstacle whose bound is below the
    running minimum (branch and bound), the bounding sphere's gap otherwise (never larger).
    ``d_pair[i]`` is the same for enabled pair i (centre distance minus both radii), exact
    when the bounding spheres are within :data:`SELF_REFINE`. Contact: a value <= 0.

    Parameters
    ----------
    kernel : PandaKernel
    scene : PandaScene
    q : numpy.ndarray
        float64 (n,).
    ws : tuple
        :func:`workspace`.
    d_link : numpy.ndarray
        float64 (L,), overwritten (:data:`NO_OBSTACLE` for a scene without obstacles).
    d_pair : numpy.ndarray
        float64 (P,), overwritten.
    lb : numpy.ndarray
        float64 scratch of at least n_boxes + n_capsules entries.

    Returns
    -------
    float
        The smallest of all the values.
    """
    R, p, W, B, _done, _q = ws
    joint_frames(kernel, q, R, p)
    rad = kernel.sphere_radius
    start = kernel.link_start
    nl = kernel.link_frame.shape[0]
    nb = scene.n_boxes
    no = nb + scene.n_capsules
    worst = NO_OBSTACLE
    for k in range(nl):
        link_bound(kernel, R, p, k, B)
        link_spheres(kernel, R, p, k, W)
    for k in range(nl):
        br = kernel.link_radius[k]
        first = -1
        least = NO_OBSTACLE
        for o in range(no):
            if o < nb:
                g = math.sqrt(_box_sq(B[k, 0], B[k, 1], B[k, 2], scene, o)) - br
            else:
                c = o - nb
                g = (
                    math.sqrt(_capsule_sq(B[k, 0], B[k, 1], B[k, 2], scene, c))
                    - br
                    - scene.capsule_radius[c]
                )
            lb[o] = g
            if g < least:
                least = g
                first = o
        best = NO_OBSTACLE
        if first >= 0:
            best = _link_obstacle(kernel, scene, W, k, first)
            for o in range(no):
                if o != first and lb[o] < best:
                    best = min(best, _link_obstacle(kernel, scene, W, k, o))
        d_link[k] = best
        if best < worst:
            worst = best
    pairs = kernel.self_pairs
    for i in range(pairs.shape[0]):
        k1 = pairs[i, 0]
        k2 = pairs[i, 1]
        dx = B[k1, 0] - B[k2, 0]
        dy = B[k1, 1] - B[k2, 1]
        dz = B[k1, 2] - B[k2, 2]
        g = math.sqrt(dx * dx + dy * dy + dz * dz) - kernel.link_radius[k1]
        g -= kernel.link_radius[k2]
        if g <= SELF_REFINE:
            g = NO_OBSTACLE
            for s1 in range(start[k1], start[k1 + 1]):
                for s2 in range(start[k2], start[k2 + 1]):
                    dx = W[s1, 0] - W[s2, 0]
                    dy = W[s1, 1] - W[s2, 1]
                    dz = W[s1, 2] - W[s2, 2]
                    h = math.sqrt(dx * dx + dy * dy + dz * dz) - rad[s1] - rad[s2]
                    if h < g:
                        g = h
        d_pair[i] = g
        if g < worst:
            worst = g
    return worst


__all__ = [
    "NO_OBSTACLE",
    "SELF_REFINE",
    "clearances",
    "collides_ws",
    "config_collides",
    "configs_collide",
    "motion_sampled_collides",
    "within_limits",
]
