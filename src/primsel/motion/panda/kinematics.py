"""The Panda's forward kinematics in compiled code: joint frames and sphere centres.

Frame 0 is the base (the URDF's root link, at the world origin as in every
MotionBenchMaker scene); frame j + 1 = frame j * joint j's origin * the rotation by q_j
about its axis (Rodrigues' formula). A sphere's world centre is ``R_f c + p_f`` with f its
link's frame. The functions take a :class:`~primsel.motion.panda.robot.PandaKernel` and
write into caller-owned arrays (no allocation), so the checks can run them per
configuration.
"""

from __future__ import annotations

import math

import numba
import numpy as np


@numba.njit(cache=True)
def joint_frames(kernel, q, R, p):
    """Rotations R (n + 1, 3, 3) and origins p (n + 1, 3) of the frames at ``q`` (n,).

    Parameters
    ----------
    kernel : PandaKernel
        The robot.
    q : numpy.ndarray
        float64 (n,) joint angles (rad).
    R, p : numpy.ndarray
        Outputs; frame f is ``R[f]``, ``p[f]`` (world = R x + p).
    """
    for a in range(3):
        p[0, a] = 0.0
        for b in range(3):
            R[0, a, b] = 1.0 if a == b else 0.0
    jr = kernel.joint_rot
    jp = kernel.joint_pos
    ax = kernel.joint_axis
    for j in range(jr.shape[0]):
        c = math.cos(q[j])
        s = math.sin(q[j])
        v = 1.0 - c
        x = ax[j, 0]
        y = ax[j, 1]
        z = ax[j, 2]
        # the rotation by q_j about (x, y, z)
        r00 = c + x * x * v
        r01 = x * y * v - z * s
        r02 = x * z * v + y * s
        r10 = y * x * v + z * s
        r11 = c + y * y * v
        r12 = y * z * v - x * s
        r20 = z * x * v - y * s
        r21 = z * y * v + x * s
        r22 = c + z * z * v
        for a in range(3):
            # row a of M = R[j] @ joint_rot[j], then of M @ rotation
            m0 = R[j, a, 0] * jr[j, 0, 0] + R[j, a, 1] * jr[j, 1, 0] + R[j, a, 2] * jr[j, 2, 0]
            m1 = R[j, a, 0] * jr[j, 0, 1] + R[j, a, 1] * jr[j, 1, 1] + R[j, a, 2] * jr[j, 2, 1]
            m2 = R[j, a, 0] * jr[j, 0, 2] + R[j, a, 1] * jr[j, 1, 2] + R[j, a, 2] * jr[j, 2, 2]
            p[j + 1, a] = (
                p[j, a] + R[j, a, 0] * jp[j, 0] + R[j, a, 1] * jp[j, 1] + R[j, a, 2] * jp[j, 2]
            )
            R[j + 1, a, 0] = m0 * r00 + m1 * r10 + m2 * r20
            R[j + 1, a, 1] = m0 * r01 + m1 * r11 + m2 * r21
            R[j + 1, a, 2] = m0 * r02 + m1 * r12 + m2 * r22


@numba.njit(cache=True, inline="always")
def link_spheres(kernel, R, p, k, W):
    """World centres of link k's spheres into ``W`` (S, 3) (its rows of link k)."""
    f = kernel.link_frame[k]
    c = kernel.sphere_centre
    for s in range(kernel.link_start[k], kernel.link_start[k + 1]):
        for a in range(3):
            W[s, a] = R[f, a, 0] * c[s, 0] + R[f, a, 1] * c[s, 1] + R[f, a, 2] * c[s, 2] + p[f, a]


@numba.njit(cache=True, inline="always")
def link_bound(kernel, R, p, k, B):
    """World centre of link k's bounding sphere into ``B[k]``."""
    f = kernel.link_frame[k]
    c = kernel.link_centre
    for a in range(3):
        B[k, a] = R[f, a, 0] * c[k, 0] + R[f, a, 1] * c[k, 1] + R[f, a, 2] * c[k, 2] + p[f, a]


@numba.njit(cache=True)
def sphere_centres(kernel, q, out):
    """World centres (S, 3) of every sphere at configuration ``q`` into ``out``.

    Parameters
    ----------
    kernel : PandaKernel
    q : numpy.ndarray
        float64 (n,).
    out : numpy.ndarray
        float64 (S, 3), overwritten.
    """
    n = kernel.joint_rot.shape[0]
    R = np.empty((n + 1, 3, 3))
    p = np.empty((n + 1, 3))
    joint_frames(kernel, q, R, p)
    for k in range(kernel.link_frame.shape[0]):
        link_spheres(kernel, R, p, k, out)


__all__ = ["joint_frames", "link_bound", "link_spheres", "sphere_centres"]
