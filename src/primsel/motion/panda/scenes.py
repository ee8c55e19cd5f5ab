"""MotionBenchMaker's Panda problems: MoveIt YAML in the vendored archive -> obstacle arrays.

``problems.tar.bz2`` holds, for each scenario, ``problems/<scenario>_panda/scene%04d.yaml``
and ``request%04d.yaml`` for problems 1..100. A scene's collision objects each have one
primitive and one pose (position; orientation as a quaternion x, y, z, w): a box (its
full side lengths) or a cylinder (height, radius; its axis along the pose's z). A request
gives the start (``start_state.joint_state``, by joint name) and one goal
(``goal_constraints[0].joint_constraints``, one per arm joint).

The collision model is VAMP's (``docs/motionbenchmaker.md``): a box is an oriented box; a
cylinder is the capsule around its axis segment (an over-approximation by the two
hemispherical caps), except in the ``box`` scenario, whose cylinder (the object to pick
from above) is the box of half extents (r, r, L/2) around it.

The archive is read with :mod:`tarfile` from memory, decompressed once per process
(a bz2 stream read member by member with seeks would be decompressed again for every
member), and YAML with PyYAML's safe loader.
"""

from __future__ import annotations

import bz2
import io
import re
import tarfile
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from typing import NamedTuple

import numpy as np
import yaml

from primsel.motion.panda.data import data_file
from primsel.motion.panda.robot import panda_model

ARCHIVE = "problems.tar.bz2"

#: The seven scenarios, in MotionBenchMaker's order; 100 problems each.
SCENARIOS = (
    "table_pick",
    "table_under_pick",
    "box",
    "bookshelf_small",
    "bookshelf_tall",
    "bookshelf_thin",
    "cage",
)

#: The scenario whose cylinders are boxes (VAMP's rule).
CYLINDER_AS_BOX = frozenset({"box"})

#: The scenario whose problems each have their own start (the others start at ``READY``).
VARYING_START = frozenset({"table_under_pick"})

#: Problems whose start or goal is in contact under this collision model, by scenario: left
#: out of the study's splits (``docs/motionbenchmaker.md``; the tests recompute the list).
INVALID_PROBLEMS = {"table_pick": (41,)}

_SafeLoader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_MEMBER = re.compile(r"problems/(?P<scenario>\w+)_panda/(?P<kind>scene|request)(?P<i>\d+)\.yaml")


@dataclass(frozen=True, eq=False)
class PandaProblem:
    """One MotionBenchMaker problem.

    Parameters
    ----------
    scenario : str
        One of :data:`SCENARIOS`.
    index : int
        The problem's number in its scenario (1 .. 100, as in the file names).
    start, goal : numpy.ndarray
        Joint configurations (7,).
    box_centre : numpy.ndarray
        (B, 3) box centres.
    box_axes : numpy.ndarray
        (B, 3, 3): row i is the box's i-th axis in the world frame (local = axes @ (x - c)).
    box_half : numpy.ndarray
        (B, 3) half extents along the axes.
    capsule_a, capsule_b : numpy.ndarray
        (C, 3) end points of the capsules' segments.
    capsule_radius : numpy.ndarray
        (C,) radii.
    names : tuple of str
        The collision objects' ids: the boxes' first, then the capsules'.
    """

    scenario: str
    index: int
    start: np.ndarray
    goal: np.ndarray
    box_centre: np.ndarray
    box_axes: np.ndarray
    box_half: np.ndarray
    capsule_a: np.ndarray
    capsule_b: np.ndarray
    capsule_radius: np.ndarray
    names: tuple[str, ...]

    @property
    def n_boxes(self) -> int:
        """B."""
        return int(self.box_half.shape[0])

    @property
    def n_capsules(self) -> int:
        """C."""
        return int(self.capsule_radius.shape[0])

    @property
    def name(self) -> str:
        """``<scenario>/<index>``, e.g. ``box/7``."""
        return f"{self.scenario}/{self.index}"


def quaternion_matrix(xyzw: Sequence[float]) -> np.ndarray:
    """The rotation matrix (3, 3) of a quaternion (x, y, z, w), normalised first.

    Parameters
    ----------
    xyzw : sequence of float

    Returns
    -------
    numpy.ndarray
    """
    x, y, z, w = np.asarray(xyzw, dtype=np.float64) / np.linalg.norm(xyzw)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def _pose(p) -> tuple[np.ndarray, np.ndarray]:
    return np.asarray(p["position"], dtype=np.float64), quaternion_matrix(p["orientation"])


def parse_problem(
    scenario: str,
    index: int,
    scene: dict,
    request: dict,
    joint_names: Sequence[str],
    *,
    cylinder_as_box: bool | None = None,
) -> PandaProblem:
    """A problem from its parsed scene and request documents.

    Parameters
    ----------
    scenario : str
        The scenario's name.
    index : int
        The problem's number.
    scene, request : dict
        The parsed ``scene%04d.yaml`` and ``request%04d.yaml``.
    joint_names : sequence of str
        The arm's joints, in configuration order.
    cylinder_as_box : bool, optional
        Cylinders as boxes (True) or capsules (False); default VAMP's rule
        (:data:`CYLINDER_AS_BOX`).

    Returns
    -------
    PandaProblem

    Raises
    ------
    ValueError
        For an object with other than one primitive and one pose, an unknown primitive,
        or a request without exactly one goal constraint on every arm joint.
    """
    if cylinder_as_box is None:
        cylinder_as_box = scenario in CYLINDER_AS_BOX
    centres, axes, halves, box_names = [], [], [], []
    caps_a, caps_b, caps_r, cap_names = [], [], [], []
    for obj in scene["world"]["collision_objects"]:
        name = obj["id"]
        if len(obj["primitives"]) != 1 or len(obj["primitive_poses"]) != 1 or "pose" in obj:
            raise ValueError(f"{scenario}/{index}: object {name} is not one posed primitive")
        prim = obj["primitives"][0]
        dims = np.asarray(prim["dimensions"], dtype=np.float64)
        position, rotation = _pose(obj["primitive_poses"][0])
        if prim["type"] == "box":
            half = dims / 2
        elif prim["type"] == "cylinder" and cylinder_as_box:
            height, radius = dims
            half = np.array([radius, radius, height / 2])
        elif prim["type"] == "cylinder":
            height, radius = dims
            tip = rotation[:, 2] * (height / 2)
            caps_a.append(position - tip)
            caps_b.append(position + tip)
            caps_r.append(radius)
            cap_names.append(name)
            continue
        else:
            raise ValueError(f"{scenario}/{index}: object {name}: primitive {prim['type']}")
        centres.append(position)
        axes.append(rotation.T)
        halves.append(half)
        box_names.append(name)

    state = request["start_state"]["joint_state"]
    by_name = dict(zip(state["name"], state["position"], strict=True))
    (goal,) = request["goal_constraints"]
    targets = {c["joint_name"]: c["position"] for c in goal["joint_constraints"]}
    if set(targets) != set(joint_names):
        raise ValueError(f"{scenario}/{index}: the goal constrains {sorted(targets)}")
    return PandaProblem(
        scenario=scenario,
        index=index,
        start=np.array([by_name[j] for j in joint_names], dtype=np.float64),
        goal=np.array([targets[j] for j in joint_names], dtype=np.float64),
        box_centre=np.array(centres, dtype=np.float64).reshape(-1, 3),
        box_axes=np.array(axes, dtype=np.float64).reshape(-1, 3, 3),
        box_half=np.array(halves, dtype=np.float64).reshape(-1, 3),
        capsule_a=np.array(caps_a, dtype=np.float64).reshape(-1, 3),
        capsule_b=np.array(caps_b, dtype=np.float64).reshape(-1, 3),
        capsule_radius=np.array(caps_r, dtype=np.float64),
        names=tuple(box_names + cap_names),
    )


def obstacle_distances(problem: PandaProblem, X: np.ndarray) -> np.ndarray:
    """Distance from each point to each obstacle's surface: the boxes', then the capsules'.

    Parameters
    ----------
    problem : PandaProblem
        The obstacles.
    X : numpy.ndarray
        Points (..., 3).

    Returns
    -------
    numpy.ndarray
        (..., B + C): 0 inside a box, negative inside a capsule (the distance to its axis
        segment minus its radius).
    """
    X = np.asarray(X, dtype=np.float64)
    rel = X[..., None, :] - problem.box_centre  # (..., B, 3)
    local = np.einsum("bij,...bj->...bi", problem.box_axes, rel)
    box = np.linalg.norm(np.maximum(np.abs(local) - problem.box_half, 0.0), axis=-1)
    a = problem.capsule_a
    d = problem.capsule_b - a
    dd = np.sum(d * d, axis=1)
    w = X[..., None, :] - a  # (..., C, 3)
    t = np.einsum("...cj,cj->...c", w, d) / np.where(dd > 0, dd, 1.0)
    t = np.clip(np.where(dd > 0, t, 0.0), 0.0, 1.0)
    cap = np.linalg.norm(w - t[..., None] * d, axis=-1) - problem.capsule_radius
    return np.concatenate([box, cap], axis=-1)


@cache
def _archive_documents() -> dict[tuple[str, str, int], bytes]:
    """(scenario, "scene" | "request", index) -> the YAML text, for the whole archive."""
    raw = bz2.decompress(data_file(ARCHIVE))
    out = {}
    with tarfile.open(fileobj=io.BytesIO(raw), mode="r:") as tar:
        for member in tar:
            m = _MEMBER.fullmatch(member.name)
            if member.isfile() and m:
                key = (m["scenario"], m["kind"], int(m["i"]))
                out[key] = tar.extractfile(member).read()
    return out


def scenario_indices(name: str) -> list[int]:
    """The problem numbers of scenario ``name`` in the archive, sorted.

    Parameters
    ----------
    name : str
        One of :data:`SCENARIOS`.

    Returns
    -------
    list of int

    Raises
    ------
    ValueError
        If the archive has no such scenario.
    """
    docs = _archive_documents()
    indices = sorted(i for s, kind, i in docs if s == name and kind == "scene")
    if not indices:
        raise ValueError(f"no scenario {name!r} (the archive has {', '.join(SCENARIOS)})")
    return indices


def load_problem(name: str, index: int, *, cylinder_as_box: bool | None = None) -> PandaProblem:
    """Problem ``index`` of scenario ``name``.

    Parameters
    ----------
    name : str
        One of :data:`SCENARIOS`.
    index : int
        1 .. 100.
    cylinder_as_box : bool, optional
        See :func:`parse_problem`.

    Returns
    -------
    PandaProblem

    Raises
    ------
    KeyError
        If the archive has no such problem.
    """
    docs = _archive_documents()
    scene = yaml.load(docs[(name, "scene", index)], Loader=_SafeLoader)
    request = yaml.load(docs[(name, "request", index)], Loader=_SafeLoader)
    return parse_problem(
        name,
        index,
        scene,
        request,
        panda_model().joint_names,
        cylinder_as_box=cylinder_as_box,
    )


def load_scenario(name: str, *, cylinder_as_box: bool | None = None) -> list[PandaProblem]:
    """Every problem of scenario ``name``, by index.

    Parameters
    ----------
    name : str
        One of :data:`SCENARIOS`.
    cylinder_as_box : bool, optional
        See :func:`parse_problem`.

    Returns
    -------
    list of PandaProblem
    """
    return [load_problem(name, i, cylinder_as_box=cylinder_as_box) for i in scenario_indices(name)]


def load_all(scenarios: Sequence[str] = SCENARIOS) -> list[PandaProblem]:
    """The problems of ``scenarios`` (default all seven: 700), scenario by scenario.

    Parameters
    ----------
    scenarios : sequence of str

    Returns
    -------
    list of PandaProblem
    """
    return [p for s in scenarios for p in load_scenario(s)]


class PandaScene(NamedTuple):
    """Obstacles for compiled code, padded; ``n_boxes`` and ``n_capsules`` count the real ones.

    One problem: ``box_centre`` (B, 3), ``box_axes`` (B, 3, 3), ``box_half`` (B, 3),
    ``capsule_a`` (C, 3), ``capsule_d`` (C, 3) = b - a, ``capsule_inv`` (C,) = 1 / |d|^2
    (0 for a point), ``capsule_radius`` (C,), and the counts (ints). :meth:`stack` builds
    them for many problems with a leading axis, the counts int64 (P,).
    """

    box_centre: np.ndarray
    box_axes: np.ndarray
    box_half: np.ndarray
    n_boxes: np.ndarray
    capsule_a: np.ndarray
    capsule_d: np.ndarray
    capsule_inv: np.ndarray
    capsule_radius: np.ndarray
    n_capsules: np.ndarray

    @classmethod
    def stack(cls, problems: Sequence[PandaProblem]) -> PandaScene:
        """The scenes of ``problems``, padded to the largest counts (at least 1) and stacked.

        Parameters
        ----------
        problems : sequence of PandaProblem

        Returns
        -------
        PandaScene
            Arrays with a leading axis of ``len(problems)``.

        Raises
        ------
        TypeError
            If an element is not a :class:`PandaProblem`.
        """
        for i, p in enumerate(problems):
            if not isinstance(p, PandaProblem):
                raise TypeError(f"problems[{i}] is {type(p).__name__}, not PandaProblem")
        n = len(problems)
        mb = max([1, *(p.n_boxes for p in problems)])
        mc = max([1, *(p.n_capsules for p in problems)])
        s = cls(
            np.zeros((n, mb, 3)),
            np.zeros((n, mb, 3, 3)),
            np.zeros((n, mb, 3)),
            np.zeros(n, dtype=np.int64),
            np.zeros((n, mc, 3)),
            np.zeros((n, mc, 3)),
            np.zeros((n, mc)),
            np.zeros((n, mc)),
            np.zeros(n, dtype=np.int64),
        )
        for i, p in enumerate(problems):
            b, c = p.n_boxes, p.n_capsules
            s.box_centre[i, :b] = p.box_centre
            s.box_axes[i, :b] = p.box_axes
            s.box_half[i, :b] = p.box_half
            s.n_boxes[i] = b
            d = p.capsule_b - p.capsule_a
            dd = np.sum(d * d, axis=1)
            s.capsule_a[i, :c] = p.capsule_a
            s.capsule_d[i, :c] = d
            s.capsule_inv[i, :c] = np.where(dd > 0, 1.0 / np.where(dd > 0, dd, 1.0), 0.0)
            s.capsule_radius[i, :c] = p.capsule_radius
            s.n_capsules[i] = c
        return s

    @classmethod
    def of(cls, problem: PandaProblem) -> PandaScene:
        """The scene of one problem (counts as ints).

        Parameters
        ----------
        problem : PandaProblem

        Returns
        -------
        PandaScene
        """
        return cls.stack([problem]).at(0)

    def at(self, i: int) -> PandaScene:
        """Problem ``i`` of stacked scenes (views; counts as ints).

        Parameters
        ----------
        i : int

        Returns
        -------
        PandaScene
        """
        return PandaScene(*(int(a[i]) if a.ndim == 1 else a[i] for a in self))


__all__ = [
    "CYLINDER_AS_BOX",
    "INVALID_PROBLEMS",
    "SCENARIOS",
    "VARYING_START",
    "PandaProblem",
    "PandaScene",
    "load_all",
    "load_problem",
    "load_scenario",
    "obstacle_distances",
    "parse_problem",
    "quaternion_matrix",
    "scenario_indices",
]
