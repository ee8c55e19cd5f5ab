"""Panda problems as flat arrays for ``.npz`` files, and back.

A pool of n problems is stored as the problems' numbers (``index``), their ``start`` and
``goal`` (n, 7), and the obstacles of all of them concatenated, with offsets: the boxes
(``box_offsets`` (n + 1,), ``box_centre``, ``box_axes``, ``box_half``) and the capsules
(``capsule_offsets``, ``capsule_a``, ``capsule_b``, ``capsule_radius``). That is every
number the checks read, so a saved library can be checked from its file alone.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from primsel.motion.panda.scenes import PandaProblem

_BOX = ("box_centre", "box_axes", "box_half")
_CAPSULE = ("capsule_a", "capsule_b", "capsule_radius")
_TAIL = {"box_centre": (3,), "box_axes": (3, 3), "box_half": (3,)}
_TAIL |= {"capsule_a": (3,), "capsule_b": (3,), "capsule_radius": ()}


def _offsets(counts: Sequence[int]) -> np.ndarray:
    return np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)


def pack_problems(problems: Sequence[PandaProblem]) -> dict[str, np.ndarray]:
    """The problems as arrays (module docstring).

    Parameters
    ----------
    problems : sequence of PandaProblem
        Problems of one scenario.

    Returns
    -------
    dict of numpy.ndarray
        ``index``, ``start``, ``goal``, the box and capsule arrays and their offsets.
    """
    out = {
        "index": np.array([p.index for p in problems], dtype=np.int64),
        "start": np.array([p.start for p in problems], dtype=np.float64).reshape(-1, 7),
        "goal": np.array([p.goal for p in problems], dtype=np.float64).reshape(-1, 7),
        "box_offsets": _offsets([p.n_boxes for p in problems]),
        "capsule_offsets": _offsets([p.n_capsules for p in problems]),
    }
    for key in (*_BOX, *_CAPSULE):
        parts = [getattr(p, key) for p in problems]
        out[key] = np.concatenate(parts) if parts else np.zeros((0, *_TAIL[key]))
    return out


def unpack_problems(packed: Mapping[str, np.ndarray], scenario: str) -> list[PandaProblem]:
    """Inverse of :func:`pack_problems` (the objects' names are not stored).

    Parameters
    ----------
    packed : mapping
        The arrays of :func:`pack_problems` (other keys are ignored).
    scenario : str
        The problems' scenario.

    Returns
    -------
    list of PandaProblem
    """
    bo, co = packed["box_offsets"], packed["capsule_offsets"]
    out = []
    for i, index in enumerate(packed["index"]):
        boxes = {k: np.array(packed[k][bo[i] : bo[i + 1]], dtype=np.float64) for k in _BOX}
        caps = {k: np.array(packed[k][co[i] : co[i + 1]], dtype=np.float64) for k in _CAPSULE}
        names = tuple(f"box{j}" for j in range(bo[i + 1] - bo[i]))
        names += tuple(f"capsule{j}" for j in range(co[i + 1] - co[i]))
        out.append(
            PandaProblem(
                scenario=scenario,
                index=int(index),
                start=np.array(packed["start"][i], dtype=np.float64),
                goal=np.array(packed["goal"][i], dtype=np.float64),
                names=names,
                **boxes,
                **caps,
            )
        )
    return out


__all__ = ["pack_problems", "unpack_problems"]
