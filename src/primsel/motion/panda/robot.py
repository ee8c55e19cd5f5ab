"""The Panda's kinematic chain, collision spheres and self-collision pairs as arrays.

The spherised URDF (``panda_spherized.urdf``, parsed with yourdfpy) gives the chain: seven
revolute joints, each with its origin transform and axis, and fixed joints (the flange, the
hand, the fingers at their MotionBenchMaker opening) that are folded into the frame of the
last revolute joint before them. Every collision geometry is a sphere; a sphere is stored
in its link's *frame* f (0 = the base, j = the frame after joint j), with its centre in that
frame. The SRDF (``panda.srdf``, parsed with :mod:`xml.etree.ElementTree`) disables self
collision of some link pairs; the remaining pairs of links that carry spheres are checked.

:class:`PandaModel` holds the arrays; :meth:`PandaModel.kernel` packs them for compiled code
(:class:`PandaKernel`), adding each link's bounding sphere and the motion bounds of the
certificate (:func:`axis_distance_bounds`, ``docs/motionbenchmaker.md``).
"""

from __future__ import annotations

import io
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from functools import cache
from typing import NamedTuple

import numpy as np

from primsel.motion.panda.data import data_file

URDF_FILE = "panda_spherized.urdf"
SRDF_FILE = "panda.srdf"

#: MoveIt's "ready" pose of the SRDF: the start of every scenario but table_under_pick.
READY = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])


@dataclass(frozen=True, eq=False)
class PandaModel:
    """The robot as arrays: n revolute joints in a chain, S spheres on L links.

    Parameters
    ----------
    joint_names : tuple of str
        The revolute joints, base to tip (n).
    lower, upper : numpy.ndarray
        Joint limits (n,) from the URDF.
    joint_origin : numpy.ndarray
        (n, 4, 4): joint j's origin in the frame of joint j - 1 (the base for j = 0), the
        fixed joints between them folded in.
    joint_axis : numpy.ndarray
        (n, 3): unit axes in the joint frames.
    link_names : tuple of str
        The links that carry spheres (L), in the URDF's order.
    link_frame : numpy.ndarray
        int64 (L,): the frame each link is rigidly attached to (0 = base, j = after joint j).
    sphere_link : numpy.ndarray
        int64 (S,): each sphere's link; spheres are grouped by link, in link order.
    sphere_centre : numpy.ndarray
        (S, 3): centres in their link's frame.
    sphere_radius : numpy.ndarray
        (S,) radii.
    self_pairs : numpy.ndarray
        int64 (P, 2): the link pairs (indices into ``link_names``, first < second) whose
        self collision the SRDF leaves enabled.
    """

    joint_names: tuple[str, ...]
    lower: np.ndarray
    upper: np.ndarray
    joint_origin: np.ndarray
    joint_axis: np.ndarray
    link_names: tuple[str, ...]
    link_frame: np.ndarray
    sphere_link: np.ndarray
    sphere_centre: np.ndarray
    sphere_radius: np.ndarray
    self_pairs: np.ndarray

    @property
    def n_joints(self) -> int:
        """The number n of revolute joints."""
        return len(self.joint_names)

    @property
    def sphere_frame(self) -> np.ndarray:
        """int64 (S,): the frame of each sphere."""
        return self.link_frame[self.sphere_link]

    def kernel(self) -> PandaKernel:
        """The model packed for compiled code.

        Returns
        -------
        PandaKernel
        """
        n_links = len(self.link_names)
        start = np.searchsorted(self.sphere_link, np.arange(n_links + 1)).astype(np.int64)
        centre = np.zeros((n_links, 3))
        radius = np.zeros(n_links)
        for k in range(n_links):
            c = self.sphere_centre[start[k] : start[k + 1]]
            r = self.sphere_radius[start[k] : start[k + 1]]
            centre[k], radius[k] = bounding_sphere(c, r)
        return PandaKernel(
            lower=np.ascontiguousarray(self.lower),
            upper=np.ascontiguousarray(self.upper),
            joint_rot=np.ascontiguousarray(self.joint_origin[:, :3, :3]),
            joint_pos=np.ascontiguousarray(self.joint_origin[:, :3, 3]),
            joint_axis=np.ascontiguousarray(self.joint_axis),
            link_frame=np.ascontiguousarray(self.link_frame),
            link_start=start,
            link_centre=centre,
            link_radius=radius,
            sphere_centre=np.ascontiguousarray(self.sphere_centre),
            sphere_radius=np.ascontiguousarray(self.sphere_radius),
            self_pairs=np.ascontiguousarray(self.self_pairs),
            axis_bound=axis_distance_bounds(self),
        )


class PandaKernel(NamedTuple):
    """The robot's constant arrays for compiled code (:meth:`PandaModel.kernel`).

    ``joint_rot`` (n, 3, 3) and ``joint_pos`` (n, 3) are the joints' origin transforms,
    ``joint_axis`` (n, 3) their axes; the spheres of link k are
    ``link_start[k]:link_start[k + 1]`` of ``sphere_centre`` (S, 3) and ``sphere_radius``
    (S,), in frame ``link_frame[k]``, inside the bounding sphere ``link_centre[k]``,
    ``link_radius[k]``. ``self_pairs`` (P, 2) are the checked link pairs; ``axis_bound``
    (L, n) bounds the distance from joint j's axis to any sphere centre of link k (0 where
    joint j does not move the link).
    """

    lower: np.ndarray
    upper: np.ndarray
    joint_rot: np.ndarray
    joint_pos: np.ndarray
    joint_axis: np.ndarray
    link_frame: np.ndarray
    link_start: np.ndarray
    link_centre: np.ndarray
    link_radius: np.ndarray
    sphere_centre: np.ndarray
    sphere_radius: np.ndarray
    self_pairs: np.ndarray
    axis_bound: np.ndarray


def bounding_sphere(centres: np.ndarray, radii: np.ndarray) -> tuple[np.ndarray, float]:
    """A sphere containing the spheres ``centres`` (m, 3), ``radii`` (m,).

    Centred at the middle of the centres' bounding box; its radius is the largest
    ``|c_i - centre| + r_i``, so every sphere lies inside it (not the smallest such sphere).

    Returns
    -------
    centre : numpy.ndarray
        (3,)
    radius : float
    """
    centre = 0.5 * (centres.min(axis=0) + centres.max(axis=0))
    return centre, float(np.max(np.linalg.norm(centres - centre, axis=1) + radii))


def axis_distance_bounds(model: PandaModel) -> np.ndarray:
    """Bounds (L, n) on the distance from joint j's axis to any sphere centre of link k.

    In joint j's frame (its axis a through the origin) a centre c of a link in frame f > j
    is ``t_{j+1} + R_{j+1} (t_{j+2} + ... + R_f c)``, where t_i is joint i's origin offset;
    only ``t_{j+1}`` is fixed relative to the axis. So its distance from the axis is at most
    ``perp_j(t_{j+1}) + |t_{j+2}| + ... + |t_f| + |c|``; for f = j it is exactly
    ``perp_j(c)``. Joints beyond f do not move the link (bound 0).

    Parameters
    ----------
    model : PandaModel

    Returns
    -------
    numpy.ndarray
        float64 (L, n).
    """

    def perp(v, a):
        return np.linalg.norm(v - np.outer(v @ a, a), axis=-1)

    n = model.n_joints
    offset = np.linalg.norm(model.joint_origin[:, :3, 3], axis=1)
    out = np.zeros((len(model.link_names), n))
    for k, f in enumerate(model.link_frame):
        c = model.sphere_centre[model.sphere_link == k]
        for j in range(1, f + 1):  # joint j (1-based) moves frames j .. n
            a = model.joint_axis[j - 1]
            if j == f:
                out[k, j - 1] = perp(c, a).max()
            else:
                t_next = model.joint_origin[j, :3, 3]  # joint j + 1's offset, in frame j
                rest = offset[j + 1 : f].sum()
                out[k, j - 1] = perp(t_next[None], a)[0] + rest + np.linalg.norm(c, axis=1).max()
    return out


def disabled_collisions(srdf: bytes) -> set[frozenset[str]]:
    """The link pairs of the SRDF's ``disable_collisions`` elements.

    Parameters
    ----------
    srdf : bytes
        The SRDF document.

    Returns
    -------
    set of frozenset
        Unordered pairs of link names.
    """
    root = ET.fromstring(srdf)
    return {frozenset((e.get("link1"), e.get("link2"))) for e in root.iter("disable_collisions")}


def parse_model(urdf: bytes, srdf: bytes) -> PandaModel:
    """The model of a spherised URDF and its SRDF.

    Parameters
    ----------
    urdf : bytes
        A URDF whose collision geometries are all spheres, whose non-fixed joints are
        revolute and form one chain from the root.
    srdf : bytes
        The SRDF whose ``disable_collisions`` pairs are not checked.

    Returns
    -------
    PandaModel

    Raises
    ------
    ValueError
        For a collision geometry that is not a sphere, a joint type other than revolute or
        fixed, or revolute joints that do not form a single chain.
    """
    import yourdfpy  # imports trimesh: only where a URDF is parsed

    robot = yourdfpy.URDF.load(io.BytesIO(urdf), build_scene_graph=False, load_meshes=False).robot
    children: dict[str, list] = {}
    for j in robot.joints:
        children.setdefault(j.parent, []).append(j)
    child_links = {j.child for j in robot.joints}
    (root,) = [link.name for link in robot.links if link.name not in child_links]

    # walk the tree: each link's frame index and its transform in that frame
    place = {root: (0, np.eye(4))}
    origins, axes, names, lower, upper = [], [], [], [], []
    stack = [root]
    while stack:
        parent = stack.pop()
        frame, tf = place[parent]
        for j in children.get(parent, []):
            origin = j.origin if j.origin is not None else np.eye(4)
            if j.type == "fixed":
                place[j.child] = (frame, tf @ origin)
            elif j.type == "revolute":
                if frame != len(origins):
                    raise ValueError(f"joint {j.name}: the revolute joints are not one chain")
                axis = np.asarray(j.axis, dtype=np.float64)
                origins.append(tf @ origin)
                axes.append(axis / np.linalg.norm(axis))
                names.append(j.name)
                lower.append(j.limit.lower)
                upper.append(j.limit.upper)
                place[j.child] = (len(origins), np.eye(4))
            else:
                raise ValueError(f"joint {j.name}: type {j.type} is not supported")
            stack.append(j.child)

    link_names, link_frame, sphere_link, centres, radii = [], [], [], [], []
    for link in robot.links:
        spheres = []
        for c in link.collisions:
            if c.geometry.sphere is None:
                raise ValueError(f"link {link.name}: a collision geometry is not a sphere")
            o = c.origin if c.origin is not None else np.eye(4)
            spheres.append(((place[link.name][1] @ o)[:3, 3], c.geometry.sphere.radius))
        if not spheres:
            continue
        k = len(link_names)
        link_names.append(link.name)
        link_frame.append(place[link.name][0])
        for centre, r in spheres:
            sphere_link.append(k)
            centres.append(centre)
            radii.append(r)

    disabled = disabled_collisions(srdf)
    pairs = [
        (a, b)
        for a in range(len(link_names))
        for b in range(a + 1, len(link_names))
        if frozenset((link_names[a], link_names[b])) not in disabled
    ]
    return PandaModel(
        joint_names=tuple(names),
        lower=np.array(lower, dtype=np.float64),
        upper=np.array(upper, dtype=np.float64),
        joint_origin=np.array(origins),
        joint_axis=np.array(axes),
        link_names=tuple(link_names),
        link_frame=np.array(link_frame, dtype=np.int64),
        sphere_link=np.array(sphere_link, dtype=np.int64),
        sphere_centre=np.array(centres, dtype=np.float64),
        sphere_radius=np.array(radii, dtype=np.float64),
        self_pairs=np.array(pairs, dtype=np.int64).reshape(-1, 2),
    )


@cache
def panda_model() -> PandaModel:
    """The vendored Panda (``panda_spherized.urdf`` and ``panda.srdf``, checksums checked).

    Returns
    -------
    PandaModel
    """
    return parse_model(data_file(URDF_FILE), data_file(SRDF_FILE))


__all__ = [
    "READY",
    "PandaKernel",
    "PandaModel",
    "axis_distance_bounds",
    "bounding_sphere",
    "disabled_collisions",
    "panda_model",
    "parse_model",
]
