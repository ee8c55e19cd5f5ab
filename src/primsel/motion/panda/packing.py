"""Panda problems as arrays for ``.npz`` files, and back.

Every array's first axis is the problem (the study slices pools by it): the problems'
numbers (``index``), ``start`` and ``goal`` (n, 7), and their obstacles padded to the
largest count of the pool with the real counts beside them: ``box_centre`` (n, B, 3),
``box_axes`` (n, B, 3, 3), ``box_half`` (n, B, 3) and ``n_boxes`` (n,); ``capsule_a``,
``capsule_b`` (n, C, 3), ``capsule_radius`` (n, C) and ``n_capsules`` (n,). A scenario's
problems all have the same counts, so nothing is padded in practice. That is every number
the checks read, so a saved library can be checked from its file alone.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from primsel.motion.panda.scenes import PandaProblem

_BOX = {"box_centre": (3,), "box_axes": (3, 3), "box_half": (3,)}
_CAPSULE = {"capsule_a": (3,), "capsule_b": (3,), "capsule_radius": ()}


def _padded(problems: Sequence[PandaProblem], fields: Mapping, counts: list[int]) -> dict:
    width = max([0, *counts])
    out = {}
    for key, tail in fields.items():
        arr = np.zeros((len(problems), width, *tail))
        for i, p in enumerate(problems):
            arr[i, : counts[i]] = getattr(p, key)
        out[key] = arr
    return out


def pack_problems(problems: Sequence[PandaProblem]) -> dict[str, np.ndarray]:
    """The problems as arrays (module docstring).

    Parameters
    ----------
    problems : sequence of PandaProblem
        Problems of one scenario.

    Returns
    -------
    dict of numpy.ndarray
        ``index``, ``start``, ``goal``, the padded box and capsule arrays, ``n_boxes`` and
        ``n_capsules``; the first axis of each is the problem.
    """
    n_boxes = [p.n_boxes for p in problems]
    n_caps = [p.n_capsules for p in problems]
    return {
        "index": np.array([p.index for p in problems], dtype=np.int64),
        "start": np.array([p.start for p in problems], dtype=np.float64).reshape(-1, 7),
        "goal": np.array([p.goal for p in problems], dtype=np.float64).reshape(-1, 7),
        "n_boxes": np.array(n_boxes, dtype=np.int64),
        "n_capsules": np.array(n_caps, dtype=np.int64),
        **_padded(problems, _BOX, n_boxes),
        **_padded(problems, _CAPSULE, n_caps),
    }


def unpack_problems(packed: Mapping[str, np.ndarray], scenario: str) -> list[PandaProblem]:
    """Inverse of :func:`pack_problems` (the objects' names are not stored).

    Parameters
    ----------
    packed : mapping
        The arrays of :func:`pack_problems`, or the leading rows of each (other keys are
        ignored).
    scenario : str
        The problems' scenario.

    Returns
    -------
    list of PandaProblem
    """
    out = []
    for i, index in enumerate(packed["index"]):
        b, c = int(packed["n_boxes"][i]), int(packed["n_capsules"][i])
        boxes = {k: np.array(packed[k][i, :b], dtype=np.float64) for k in _BOX}
        caps = {k: np.array(packed[k][i, :c], dtype=np.float64) for k in _CAPSULE}
        out.append(
            PandaProblem(
                scenario=scenario,
                index=int(index),
                start=np.array(packed["start"][i], dtype=np.float64),
                goal=np.array(packed["goal"][i], dtype=np.float64),
                names=tuple(f"box{j}" for j in range(b)) + tuple(f"capsule{j}" for j in range(c)),
                **boxes,
                **caps,
            )
        )
    return out


__all__ = ["pack_problems", "unpack_problems"]
