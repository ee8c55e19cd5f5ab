"""The planar arm as a robot of the trial loop: its compiled operations and its oracle.

Two kernel types, one for each of the arm's batch checks
(:mod:`primsel.motion.adaptation.batch`):

:class:`PlanarArm4Kernel`
    The paper's 4-link arm: :func:`~primsel.motion.adaptation.batch.batch_collide`, whose
    kinematics keep the four joints in registers, and the scalar exact check
    :func:`~primsel.motion.collision.config_collides`.
:class:`PlanarArmKernel`
    Any number of links: :func:`~primsel.motion.adaptation.batch.batch_collide_n` and
    :func:`~primsel.motion.collision.config_collides_q`.

Both decide every configuration exactly as the exact checks do, so a 4-link arm has the
same outcomes under either (tested); :func:`arm_robot` takes the first for 4 links, where
it is the faster (``benchmarks/bench_adaptation.py`` times both). The scene of a problem is
its :class:`~primsel.motion.adaptation.packing.ObstacleTables`; a successful trial's path is
certified by :func:`primsel.motion.certify.path_certified`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba.extending import overload

from primsel.motion.adaptation import seam
from primsel.motion.adaptation.batch import (
    batch_collide,
    batch_collide_n,
    batch_workspace,
    batch_workspace_n,
)
from primsel.motion.adaptation.packing import ObstacleTables
from primsel.motion.adaptation.reference import collisions_np
from primsel.motion.arm import DEFAULT_ARM, Arm
from primsel.motion.certify import path_certified
from primsel.motion.collision import config_collides, config_collides_q, obstacle_tables
from primsel.motion.geometry import N_LINKS


class PlanarArm4Kernel(NamedTuple):
    """The paper's 4-link arm in compiled code: its link lengths (4,)."""

    lengths: np.ndarray


class PlanarArmKernel(NamedTuple):
    """A planar arm of any number n of links in compiled code: its link lengths (n,)."""

    lengths: np.ndarray


def _is_arm(robot) -> bool:
    return seam.is_robot(robot, PlanarArm4Kernel) or seam.is_robot(robot, PlanarArmKernel)


@overload(seam.n_joints)
def _n_joints(robot):
    if seam.is_robot(robot, PlanarArm4Kernel):

        def impl4(robot):
            return 4

        return impl4
    if seam.is_robot(robot, PlanarArmKernel):

        def impl(robot):
            return robot.lengths.shape[0]

        return impl
    return None


@overload(seam.scene_of)
def _scene_of(robot, scenes, i):
    if _is_arm(robot):

        def impl(robot, scenes, i):
            return ObstacleTables(
                scenes.cx[i], scenes.cy[i], scenes.r2[i], scenes.link_obs[i], scenes.link_cnt[i]
            )

        return impl
    return None


@overload(seam.config_collides)
def _config_collides(robot, scene, q):
    if seam.is_robot(robot, PlanarArm4Kernel):

        def impl4(robot, scene, q):
            return config_collides(
                q[0],
                q[1],
                q[2],
                q[3],
                robot.lengths,
                scene.cx,
                scene.cy,
                scene.r2,
                scene.link_obs,
                scene.link_cnt,
            )

        return impl4
    if seam.is_robot(robot, PlanarArmKernel):

        def impl(robot, scene, q):
            return config_collides_q(
                q, robot.lengths, scene.cx, scene.cy, scene.r2, scene.link_obs, scene.link_cnt
            )

        return impl
    return None


@overload(seam.batch_workspace)
def _batch_workspace(robot, width):
    if seam.is_robot(robot, PlanarArm4Kernel):

        def impl4(robot, width):
            return batch_workspace(width)

        return impl4
    if seam.is_robot(robot, PlanarArmKernel):

        def impl(robot, width):
            return batch_workspace_n(robot.lengths.shape[0], width)

        return impl
    return None


@overload(seam.batch_collides)
def _batch_collides(robot, scene, Q, m, workspace, hit):
    if seam.is_robot(robot, PlanarArm4Kernel):

        def impl4(robot, scene, Q, m, workspace, hit):
            P, gap = workspace
            batch_collide(Q, m, robot.lengths, scene, P, gap, hit)

        return impl4
    if seam.is_robot(robot, PlanarArmKernel):

        def impl(robot, scene, Q, m, workspace, hit):
            P, acc, gap = workspace
            batch_collide_n(Q, m, robot.lengths, scene, P, acc, gap, hit)

        return impl
    return None


@overload(seam.path_certified)
def _path_certified(robot, scene, C):
    if _is_arm(robot):

        def impl(robot, scene, C):
            return path_certified(
                C, robot.lengths, scene.cx, scene.cy, scene.r2, scene.link_obs, scene.link_cnt
            )

        return impl
    return None


def arm_robot(arm: Arm = DEFAULT_ARM, *, four_link_batch: bool = True) -> seam.LoopRobot:
    """The planar arm ``arm`` as a robot of the trial loop.

    Parameters
    ----------
    arm : Arm
        The arm, of any number of links n >= 2.
    four_link_batch : bool
        For a 4-link arm, use the 4-link batch check (:class:`PlanarArm4Kernel`); False
        takes the n-link one (the same outcomes; the benchmark compares their speed).

    Returns
    -------
    LoopRobot
        Kernel, joint limits, scene stacking and the numpy oracle
        (:func:`primsel.motion.adaptation.reference.collisions_np`).
    """
    lengths = np.ascontiguousarray(arm.lengths, dtype=np.float64)
    four = four_link_batch and arm.n_links == N_LINKS
    kernel = PlanarArm4Kernel(lengths) if four else PlanarArmKernel(lengths)
    lower, upper = arm.state_bounds()
    return seam.LoopRobot(
        name=f"planar arm, {arm.n_links} links",
        kernel=kernel,
        lower=np.ascontiguousarray(lower, dtype=np.float64),
        upper=np.ascontiguousarray(upper, dtype=np.float64),
        stack_scenes=lambda problems: ObstacleTables.stack(problems, lengths),
        oracle_scene=lambda problem: obstacle_tables(lengths, problem.centres, problem.radii),
        oracle_collisions=lambda q, tables: collisions_np(q, lengths, tables),
    )


#: The paper's arm as a robot of the trial loop.
DEFAULT_ROBOT = arm_robot(DEFAULT_ARM)

__all__ = ["DEFAULT_ROBOT", "PlanarArm4Kernel", "PlanarArmKernel", "arm_robot"]
