"""The point robot's checks (:mod:`primsel.motion.point_robot`): exact, in numpy and compiled.

Not from the paper.

* A state collides when it lies strictly inside a disc; a straight segment collides when
  its distance to a centre is strictly below the radius (exact, no sampling:
  :func:`segments_hit`).
* As a robot of the trial loop (:func:`point_robot`), the point supplies the operations of
  :mod:`primsel.motion.adaptation.seam` for its kernel type :class:`PointDiscKernel`: the
  point-in-disc test of configurations (one at a time and in batches, the same arithmetic,
  so the flags agree), and the exact segment test as the certificate of an adapted path.
  Its scene is :class:`Discs`, padded with discs of radius 0, which contain no point.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from numba.extending import overload

from primsel.motion.adaptation import seam
from primsel.motion.problems import require_problems


def segments_hit(
    a: np.ndarray, b: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> np.ndarray:
    """Which segments ``a[i]``-``b[i]`` pass strictly inside a disc (exact).

    Parameters
    ----------
    a, b : numpy.ndarray
        Segment end points (n, 2); a segment may have zero length (a point).
    centres, radii : numpy.ndarray
        Discs (m, 2) and (m,).

    Returns
    -------
    numpy.ndarray
        bool (n,): the squared distance from the segment to some centre is below r^2.
    """
    a = np.asarray(a, dtype=np.float64).reshape(-1, 2)
    b = np.asarray(b, dtype=np.float64).reshape(-1, 2)
    c = np.asarray(centres, dtype=np.float64).reshape(-1, 2)
    if c.shape[0] == 0:
        return np.zeros(a.shape[0], dtype=bool)
    d = (b - a)[:, None, :]
    w = c[None, :, :] - a[:, None, :]
    dd = np.sum(d * d, axis=2)
    t = np.clip(np.sum(w * d, axis=2) / np.where(dd > 0, dd, 1.0), 0.0, 1.0)
    e = w - t[:, :, None] * d
    r = np.asarray(radii, dtype=np.float64).reshape(-1)
    return np.any(np.sum(e * e, axis=2) < (r * r)[None, :], axis=1)


class PointDiscKernel(NamedTuple):
    """The point robot in compiled code: its dimension (2); the checks need nothing else."""

    dim: int


class Discs(NamedTuple):
    """One problem's discs for compiled code: ``cx``, ``cy``, ``r2`` (M,), padded with r2 = 0.

    :meth:`stack` builds them stacked over problems, with a leading axis.
    """

    cx: np.ndarray
    cy: np.ndarray
    r2: np.ndarray

    @classmethod
    def stack(cls, problems: Sequence) -> Discs:
        """The discs of ``problems``, padded to the largest count and stacked.

        Parameters
        ----------
        problems : sequence of Problem
            The problems (``centres`` (k, 2), ``radii`` (k,)).

        Returns
        -------
        Discs
            Arrays (len(problems), M).

        Raises
        ------
        TypeError
            If an element is not a :class:`~primsel.motion.problems.Problem`.
        """
        require_problems(problems)
        m = max(1, max((len(p.radii) for p in problems), default=0))
        cx = np.zeros((len(problems), m))
        cy = np.zeros((len(problems), m))
        r2 = np.zeros((len(problems), m))
        for i, p in enumerate(problems):
            k = len(p.radii)
            cx[i, :k] = p.centres[:, 0]
            cy[i, :k] = p.centres[:, 1]
            r2[i, :k] = p.radii * p.radii
        return cls(cx, cy, r2)


def _is_point(robot) -> bool:
    return seam.is_robot(robot, PointDiscKernel)


@overload(seam.n_joints)
def _n_joints(robot):
    if _is_point(robot):

        def impl(robot):
            return 2

        return impl
    return None


@overload(seam.scene_of)
def _scene_of(robot, scenes, i):
    if _is_point(robot):

        def impl(robot, scenes, i):
            return Discs(scenes.cx[i], scenes.cy[i], scenes.r2[i])

        return impl
    return None


@overload(seam.config_collides)
def _config_collides(robot, scene, q):
    if _is_point(robot):

        def impl(robot, scene, q):
            x = q[0]
            y = q[1]
            for o in range(scene.r2.shape[0]):
                wx = scene.cx[o] - x
                wy = scene.cy[o] - y
                if wx * wx + wy * wy < scene.r2[o]:
                    return True
            return False

        return impl
    return None


@overload(seam.batch_workspace)
def _batch_workspace(robot, width):
    if _is_point(robot):

        def impl(robot, width):
            return ()

        return impl
    return None


@overload(seam.batch_collides)
def _batch_collides(robot, scene, Q, m, workspace, hit):
    if _is_point(robot):

        def impl(robot, scene, Q, m, workspace, hit):
            for i in range(m):
                x = Q[0, i]
                y = Q[1, i]
                h = False
                for o in range(scene.r2.shape[0]):
                    wx = scene.cx[o] - x
                    wy = scene.cy[o] - y
                    h = h | (wx * wx + wy * wy < scene.r2[o])
                hit[i] = h

        return impl
    return None


@overload(seam.path_certified)
def _path_certified(robot, scene, C):
    if _is_point(robot):

        def impl(robot, scene, C):
            for s in range(C.shape[0] - 1):
                ax = C[s, 0]
                ay = C[s, 1]
                dx = C[s + 1, 0] - ax
                dy = C[s + 1, 1] - ay
                dd = dx * dx + dy * dy
                for o in range(scene.r2.shape[0]):
                    wx = scene.cx[o] - ax
                    wy = scene.cy[o] - ay
                    t = (wx * dx + wy * dy) / dd if dd > 0 else 0.0
                    t = min(max(t, 0.0), 1.0)
                    ex = wx - t * dx
                    ey = wy - t * dy
                    if ex * ex + ey * ey < scene.r2[o]:
                        return False
            return True

        return impl
    return None


def point_robot(lower: np.ndarray, upper: np.ndarray) -> seam.LoopRobot:
    """The point robot in the box ``[lower, upper]`` as a robot of the trial loop.

    Parameters
    ----------
    lower, upper : numpy.ndarray
        The workspace bounds (2,) a perturbed point is clamped to.

    Returns
    -------
    LoopRobot
        Kernel, bounds, scene stacking and the numpy oracle (:func:`segments_hit` of each
        point with itself).
    """
    return seam.LoopRobot(
        name="point robot",
        kernel=PointDiscKernel(2),
        lower=np.ascontiguousarray(lower, dtype=np.float64),
        upper=np.ascontiguousarray(upper, dtype=np.float64),
        stack_scenes=Discs.stack,
        oracle_scene=lambda problem: (problem.centres, problem.radii),
        oracle_collisions=lambda q, scene: segments_hit(q, q, *scene),
    )


__all__ = ["Discs", "PointDiscKernel", "point_robot", "segments_hit"]
