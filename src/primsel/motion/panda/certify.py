"""Certified straight motions of the Panda: conservative advancement on sphere clearances.

Along ``q(s) = a + s (b - a)``, s in [0, 1], joint j turns at rate |b_j - a_j|, and a point
at distance rho from its axis moves at speed <= rho |b_j - a_j| through it. With
``kernel.axis_bound[k, j]`` bounding that distance for every sphere centre of link k
(:func:`primsel.motion.panda.robot.axis_distance_bounds`), the centres of link k move at
speed at most

    V_k = sum_j |b_j - a_j| axis_bound[k, j].

A sphere's clearance to an obstacle (distance from its centre minus radii) is 1-Lipschitz
in its centre, so link k's obstacle clearance d_k drops by at most V_k ds over a step ds.
For an enabled pair (k1, k2) with frames f1 <= f2, joints up to f1 move both links as one
rigid body, which keeps their distances, so only joints f1 + 1 .. f2 change them:

    V_(k1,k2) = sum_{f1 < j <= f2} |b_j - a_j| axis_bound[k2, j].

From s, with every clearance above :data:`MIN_CLEARANCE`, the step
``ds = min(d_k / V_k, d_pair / V_pair)`` cannot reach a contact; the advancement evaluates
the clearances (:func:`primsel.motion.panda.checks.clearances`, exact or lower bounds),
steps, and ends at s = 1 (b evaluated too). A motion is certified only when every evaluated
clearance exceeds ``MIN_CLEARANCE``, which bounds the steps by ``max V / MIN_CLEARANCE + 1``
(and :data:`MAX_STEPS` guards them); a motion closer than that to contact is rejected (a
false negative, never a false positive). Joint limits: a box, so a motion between two
configurations within the limits stays within them. The check advances from the
lexicographically smaller end, so ``motion_certified(a, b) == motion_certified(b, a)``.
"""

from __future__ import annotations

import numba
import numpy as np

from primsel.motion.panda.checks import clearances, within_limits, workspace

#: Minimum clearance (m) of every evaluated configuration of a certified motion.
MIN_CLEARANCE = 1e-5

#: Guard on the advancement steps of one motion.
MAX_STEPS = 1 << 20


@numba.njit(cache=True)
def certify_workspace(kernel, scene):
    """Scratch of :func:`motion_certified_ws`: the check's workspace and clearance arrays."""
    nl = kernel.link_frame.shape[0]
    npair = kernel.self_pairs.shape[0]
    no = max(1, scene.n_boxes + scene.n_capsules)
    n = kernel.joint_rot.shape[0]
    return (
        workspace(kernel),
        np.empty(nl),
        np.empty(npair),
        np.empty(no),
        np.empty(nl),
        np.empty(npair),
        np.empty(n),
    )


@numba.njit(cache=True, inline="always")
def _lexicographically_less(a, b):
    for j in range(a.shape[0]):
        if a[j] != b[j]:
            return a[j] < b[j]
    return False


@numba.njit(cache=True)
def motion_certified_ws(kernel, scene, a, b, cws):
    """Whether the straight motion a -> b is certified collision-free (module docstring).

    Parameters
    ----------
    kernel : PandaKernel
    scene : PandaScene
        One problem's obstacles.
    a, b : numpy.ndarray
        float64 (n,) end configurations.
    cws : tuple
        :func:`certify_workspace`.

    Returns
    -------
    bool
    """
    if not (within_limits(kernel, a) and within_limits(kernel, b)):
        return False
    if _lexicographically_less(b, a):
        a, b = b, a
    ws, d_link, d_pair, lb, v_link, v_pair, q = cws
    n = a.shape[0]
    bound = kernel.axis_bound
    frame = kernel.link_frame
    for k in range(frame.shape[0]):
        v = 0.0
        for j in range(n):
            v += abs(b[j] - a[j]) * bound[k, j]
        v_link[k] = v
    pairs = kernel.self_pairs
    for i in range(pairs.shape[0]):
        k1 = pairs[i, 0]
        k2 = pairs[i, 1]
        if frame[k1] > frame[k2]:
            k1, k2 = k2, k1
        v = 0.0
        for j in range(frame[k1], frame[k2]):  # joints f1 + 1 .. f2 (0-based f1 .. f2 - 1)
            v += abs(b[j] - a[j]) * bound[k2, j]
        v_pair[i] = v
    s = 0.0
    for _ in range(MAX_STEPS):
        for j in range(n):
            q[j] = a[j] + s * (b[j] - a[j])
        if s >= 1.0:
            for j in range(n):
                q[j] = b[j]
        clearances(kernel, scene, q, ws, d_link, d_pair, lb)
        step = np.inf
        for k in range(d_link.shape[0]):
            if d_link[k] <= MIN_CLEARANCE:
                return False
            if v_link[k] > 0.0:
                step = min(step, d_link[k] / v_link[k])
        for i in range(d_pair.shape[0]):
            if d_pair[i] <= MIN_CLEARANCE:
                return False
            if v_pair[i] > 0.0:
                step = min(step, d_pair[i] / v_pair[i])
        if s >= 1.0:
            return True
        s = min(1.0, s + step)
    return False


# nogil: the other side of a race (primsel.online.race) runs meanwhile
@numba.njit(cache=True, nogil=True)
def motion_certified(kernel, scene, a, b):
    """:func:`motion_certified_ws` with its own workspace.

    Returns
    -------
    bool
    """
    return motion_certified_ws(kernel, scene, a, b, certify_workspace(kernel, scene))


# nogil: the other side of a race (primsel.online.race) runs meanwhile
@numba.njit(cache=True, nogil=True)
def path_certified(kernel, scene, C):
    """Whether every straight motion between consecutive waypoints C (N, n) is certified.

    Parameters
    ----------
    kernel : PandaKernel
    scene : PandaScene
    C : numpy.ndarray
        float64 (N, n) waypoints; a single waypoint is certified as a motion of length 0.

    Returns
    -------
    bool
    """
    cws = certify_workspace(kernel, scene)
    if C.shape[0] == 1:
        return motion_certified_ws(kernel, scene, C[0], C[0], cws)
    for i in range(C.shape[0] - 1):
        if not motion_certified_ws(kernel, scene, C[i], C[i + 1], cws):
            return False
    return True


__all__ = [
    "MAX_STEPS",
    "MIN_CLEARANCE",
    "certify_workspace",
    "motion_certified",
    "motion_certified_ws",
    "path_certified",
]
