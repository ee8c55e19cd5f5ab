"""What a robot supplies to the trial loop: its compiled checks, and their numpy oracle.

The trial loop (:mod:`primsel.motion.adaptation.loop`) is written once, for any robot whose
configurations are vectors of n joints. Everything it asks of the robot goes through the
six operations below. Each is a stub that a robot implements for its own kernel type with
``numba.extending.overload`` (see :func:`is_robot`); numba then compiles the loop once per
robot type, with the robot's operations inlined, and caches it (the package's source-keyed
cache, :mod:`primsel.compiled`, starts afresh when any compiled module changes).

A robot's *kernel* is a ``typing.NamedTuple`` of its constant arrays (a planar arm's link
lengths); its *scene* is a ``NamedTuple`` of one problem's arrays (the obstacle tables),
and the loop reads the scenes of many problems stacked along a leading axis.

On the Python side a robot is a :class:`LoopRobot`: the kernel, the joint limits the
perturbation is clamped to, how to stack scenes, and an independent numpy check of
configurations (the oracle of :mod:`primsel.motion.adaptation.reference`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numba.core import types


def is_robot(robot_type, kernel_class) -> bool:
    """Whether numba type ``robot_type`` is that of a ``kernel_class`` instance.

    For the typing functions of a robot's overloads: ``if is_robot(robot, MyKernel):``
    return the implementation, else None (numba then tries the other robots' overloads).

    Parameters
    ----------
    robot_type : numba.core.types.Type
        The numba type of the ``robot`` argument.
    kernel_class : type
        The robot's kernel ``NamedTuple`` class.

    Returns
    -------
    bool
        True for a named tuple of exactly that class.
    """
    return (
        isinstance(robot_type, types.BaseNamedTuple) and robot_type.instance_class is kernel_class
    )


def n_joints(robot):
    """The configuration's dimension n, as a compile-time constant where the robot fixes it.

    A robot whose kernel type fixes n (the paper's 4-link arm) returns a literal, so the
    loop's per-joint loops are unrolled; others return n from their arrays.

    Returns
    -------
    int
    """
    raise NotImplementedError("a compiled robot operation: call it from numba code")


def scene_of(robot, scenes, i):
    """The scene of problem ``i`` of stacked ``scenes`` (views, no copy).

    Parameters
    ----------
    robot : NamedTuple
        The robot's kernel.
    scenes : NamedTuple
        Scenes stacked over problems (:attr:`LoopRobot.stack_scenes`).
    i : int
        The problem's index along the leading axis.

    Returns
    -------
    NamedTuple
        The scene of one problem.
    """
    raise NotImplementedError("a compiled robot operation: call it from numba code")


def config_collides(robot, scene, q):
    """Whether configuration ``q`` (n,) collides in ``scene`` (exact).

    The loop checks a path's start and goal with it.

    Returns
    -------
    bool
    """
    raise NotImplementedError("a compiled robot operation: call it from numba code")


def batch_workspace(robot, width):
    """Scratch arrays of :func:`batch_collides` for up to ``width`` configurations.

    Returns
    -------
    tuple
        Whatever the robot's batch check needs; the loop only passes it back.
    """
    raise NotImplementedError("a compiled robot operation: call it from numba code")


def batch_collides(robot, scene, Q, m, workspace, hit):
    """Set ``hit[i]`` to whether configuration i of ``Q`` collides, i = 0 .. m - 1.

    ``Q`` is (n, >= m), configuration i in column i. The flags must equal
    :func:`config_collides`'s, configuration by configuration: the loop's outcomes, rounds
    and checks then do not depend on how the robot batches its work.
    """
    raise NotImplementedError("a compiled robot operation: call it from numba code")


def path_certified(robot, scene, C):
    """Whether the straight motions between the waypoints C (N, n) are collision-free.

    A certificate, not a sample: the loop decides success at resolution e, as the paper
    does, and reports with it whether the adapted path is also certified.

    Returns
    -------
    bool
    """
    raise NotImplementedError("a compiled robot operation: call it from numba code")


@dataclass(frozen=True)
class LoopRobot:
    """A robot as the trial loop and its numpy reference see it.

    Parameters
    ----------
    name : str
        For messages.
    kernel : NamedTuple or None
        The compiled operations' dispatch type (None: the robot has no compiled kernel and
        adapts with the numpy reference only).
    lower, upper : numpy.ndarray
        float64 (n,): the joint limits a perturbed configuration is clamped to.
    stack_scenes : callable
        ``problems -> scenes``: the compiled scenes of problems, stacked.
    oracle_scene : callable
        ``problem -> scene``: what :attr:`oracle_collisions` reads for one problem.
    oracle_collisions : callable
        ``(q, scene) -> bool (p,)``: collision flags of configurations q (p, n), in plain
        numpy, written apart from the compiled checks; the compiled flags must equal these.
    """

    name: str
    kernel: Any
    lower: np.ndarray
    upper: np.ndarray
    stack_scenes: Callable[[Sequence[Any]], Any]
    oracle_scene: Callable[[Any], Any]
    oracle_collisions: Callable[[np.ndarray, Any], np.ndarray]

    @property
    def n_joints(self) -> int:
        """The configuration's dimension n."""
        return int(self.lower.shape[0])


__all__ = [
    "LoopRobot",
    "batch_collides",
    "batch_workspace",
    "config_collides",
    "is_robot",
    "n_joints",
    "path_certified",
    "scene_of",
]
