"""The Panda as a robot of the trial loop: its compiled seam operations and its oracle.

The kernel is :class:`~primsel.motion.panda.robot.PandaKernel`; a problem's scene is its
:class:`~primsel.motion.panda.scenes.PandaScene`, stacked over problems with the obstacle
counts per problem (``n_boxes``, ``n_capsules``) beside the padded arrays. The operations
of :mod:`primsel.motion.adaptation.seam`:

* ``n_joints``: 7, a compile-time constant (the loop's per-joint loops unroll);
* ``config_collides`` and ``batch_collides``: the exact check
  (:func:`primsel.motion.panda.checks.collides_ws`), the batch one configuration at a time
  with a reused workspace, so the flags are the exact check's by construction;
* ``path_certified``: :func:`primsel.motion.panda.certify.path_certified`.

The oracle is the numpy check :func:`primsel.motion.panda.oracle.collisions_np`.
"""

from __future__ import annotations

import numpy as np
from numba.extending import overload

from primsel.motion.adaptation import seam
from primsel.motion.panda.certify import path_certified
from primsel.motion.panda.checks import collides_ws, workspace
from primsel.motion.panda.oracle import collisions_np
from primsel.motion.panda.robot import PandaKernel, PandaModel, panda_model
from primsel.motion.panda.scenes import PandaScene

#: The Panda's arm joints.
N_JOINTS = 7


def _is_panda(robot) -> bool:
    return seam.is_robot(robot, PandaKernel)


@overload(seam.n_joints)
def _n_joints(robot):
    if _is_panda(robot):

        def impl(robot):
            return 7

        return impl
    return None


@overload(seam.scene_of)
def _scene_of(robot, scenes, i):
    if _is_panda(robot):

        def impl(robot, scenes, i):
            return PandaScene(
                scenes.box_centre[i],
                scenes.box_axes[i],
                scenes.box_half[i],
                scenes.n_boxes[i],
                scenes.capsule_a[i],
                scenes.capsule_d[i],
                scenes.capsule_inv[i],
                scenes.capsule_radius[i],
                scenes.n_capsules[i],
            )

        return impl
    return None


@overload(seam.config_collides)
def _config_collides(robot, scene, q):
    if _is_panda(robot):

        def impl(robot, scene, q):
            return collides_ws(robot, scene, q, workspace(robot))

        return impl
    return None


@overload(seam.batch_workspace)
def _batch_workspace(robot, width):
    if _is_panda(robot):

        def impl(robot, width):
            return workspace(robot)

        return impl
    return None


@overload(seam.batch_collides)
def _batch_collides(robot, scene, Q, m, workspace, hit):
    if _is_panda(robot):

        def impl(robot, scene, Q, m, workspace, hit):
            q = workspace[5]
            for i in range(m):
                for j in range(7):
                    q[j] = Q[j, i]
                hit[i] = collides_ws(robot, scene, q, workspace)

        return impl
    return None


@overload(seam.path_certified)
def _path_certified(robot, scene, C):
    if _is_panda(robot):

        def impl(robot, scene, C):
            return path_certified(robot, scene, C)

        return impl
    return None


def panda_robot(model: PandaModel | None = None) -> seam.LoopRobot:
    """The Panda as a robot of the trial loop.

    Parameters
    ----------
    model : PandaModel, optional
        Default the vendored Panda (:func:`primsel.motion.panda.robot.panda_model`).

    Returns
    -------
    LoopRobot
        Kernel, the URDF's joint limits, scene stacking (:meth:`PandaScene.stack`) and the
        numpy oracle (:func:`primsel.motion.panda.oracle.collisions_np` of the problem).
    """
    model = model if model is not None else panda_model()
    if model.n_joints != N_JOINTS:
        raise ValueError(
            f"the Panda kernel fixes {N_JOINTS} joints, the model has {model.n_joints}"
        )
    return seam.LoopRobot(
        name="Franka Emika Panda",
        kernel=model.kernel(),
        lower=np.ascontiguousarray(model.lower, dtype=np.float64),
        upper=np.ascontiguousarray(model.upper, dtype=np.float64),
        stack_scenes=PandaScene.stack,
        oracle_scene=lambda problem: problem,
        oracle_collisions=lambda q, problem: collisions_np(model, problem, q),
    )


__all__ = ["N_JOINTS", "panda_robot"]
