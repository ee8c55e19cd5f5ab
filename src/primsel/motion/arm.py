"""The 4-link planar arm of the motion study (paper V.B): geometry, kinematics, collisions.

Everything the study decides about collisions lives here, once: the planner's motion
validator, the verification of stored paths and the adaptation kernel all call the same
compiled functions, so "this path is collision-free at resolution e" means the same thing
everywhere (a primitive adapted to its own problem costs exactly 0).

Conventions
-----------
* Configurations are relative joint angles ``q = (q0, q1, q2, q3)`` in radians, joint
  limits ``[-pi, pi]``; the absolute angle of link k is ``q0 + ... + qk``.
* The base is at the origin; link k runs from joint k to joint k+1.
* A link collides with a circular obstacle when the distance from its segment to the
  centre is strictly below the radius (exact segment-circle geometry, no sampling).
* Sine and cosine are evaluated with :func:`sincos` (range reduction + Taylor polynomials,
  |error| < 1e-11), not ``np.sin``/``np.cos``: numpy's SIMD libm and the libm numba links
  may differ in the last bit, and the numba kernel and the numpy reference must agree
  *exactly*. The polynomial is also ~2x faster than libm inside the kernel.
* Discretisation at joint-space resolution ``e``: a segment between two configurations is
  split into ``k = max(1, ceil(max_j |b_j - a_j| / e))`` steps, points
  ``a + (t / k) (b - a)`` for ``t = 0..k-1`` (the end point belongs to the next segment),
  so consecutive configurations differ by at most ``e`` on every joint (L-infinity).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numba
import numpy as np

N_LINKS = 4
JOINT_LIMIT = math.pi

#: Default start: link 1 at +45 deg, links 2-4 horizontal, the arm reaching to the right
#: (end effector at (0.927, 0.177)).
DEFAULT_START = (math.pi / 4, -math.pi / 4, 0.0, 0.0)
#: Default goal: the mirror image of the start in the y axis (reaching to the left), so every
#: solution sweeps the arm over the upper half of the workspace; the joint-1 limits forbid
#: the way round below.
DEFAULT_GOAL = (3 * math.pi / 4, math.pi / 4, 0.0, 0.0)

# fdlibm's two-part pi/2 for Cody-Waite range reduction (k * PIO2_HI is exact for |k| < 2^20).
_PIO2_HI = 1.57079632673412561417e00
_PIO2_LO = 6.07710050650619224932e-11
_TWO_OVER_PI = 6.36619772367581382433e-01

# Taylor coefficients of sin (to r^11) and cos (to r^12) on |r| <= pi/4: truncation error
# < 1e-11 (sub-nanometre at the arm's 1 m reach), two Horner steps cheaper than full precision.
_S1 = -1.0 / 6.0
_S2 = 1.0 / 120.0
_S3 = -1.0 / 5040.0
_S4 = 1.0 / 362880.0
_S5 = -1.0 / 39916800.0
_C1 = -0.5
_C2 = 1.0 / 24.0
_C3 = -1.0 / 720.0
_C4 = 1.0 / 40320.0
_C5 = -1.0 / 3628800.0
_C6 = 1.0 / 479001600.0


def _sincos_impl(x):
    """sin(x), cos(x) with arithmetic only: works on floats (numba) and arrays (numpy).

    Quadrant selection is done by multiplying with 0/1 masks, so there is no branch and the
    numpy and compiled versions perform the same IEEE operations in the same order.
    """
    k = np.floor(x * _TWO_OVER_PI + 0.5)
    r = (x - k * _PIO2_HI) - k * _PIO2_LO
    r2 = r * r
    r4 = r2 * r2
    # Estrin-style grouping: shorter dependency chains than Horner (same ops in numpy).
    s = r + (r * r2) * ((_S1 + r2 * _S2) + r4 * ((_S3 + r2 * _S4) + r4 * _S5))
    c = 1.0 + r2 * ((_C1 + r2 * _C2) + r4 * ((_C3 + r2 * _C4) + r4 * (_C5 + r2 * _C6)))
    # quadrant q = k mod 4 = 2 * hi + odd: sin = sign * (odd ? c : s), cos = sign * (odd ? -s : c)
    half = np.floor(k * 0.5)
    odd = k - 2.0 * half
    sign = 1.0 - 2.0 * (half - 2.0 * np.floor(half * 0.5))
    even = 1.0 - odd
    sin_x = sign * (s * even + c * odd)
    cos_x = sign * (c * even - s * odd)
    return sin_x, cos_x


#: Compiled scalar version, for use inside numba kernels.
sincos = numba.njit(cache=True, inline="always")(_sincos_impl)


def sincos_np(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Vectorised numpy version of :func:`sincos` (bit-identical results)."""
    x = np.asarray(x, dtype=np.float64)
    return _sincos_impl(x)


@dataclass(frozen=True)
class Arm:
    """A planar serial arm with revolute joints, base at the origin.

    ``link_lengths`` defaults to 4 x 0.25 (reach 1.0); ``start`` and ``goal`` are the fixed
    start and goal configurations of every problem (see :data:`DEFAULT_START`).
    """

    link_lengths: tuple[float, ...] = (0.25, 0.25, 0.25, 0.25)
    start: tuple[float, ...] = DEFAULT_START
    goal: tuple[float, ...] = DEFAULT_GOAL
    joint_limit: float = JOINT_LIMIT
    _lengths: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        lengths = np.asarray(self.link_lengths, dtype=np.float64)
        if lengths.shape != (N_LINKS,):
            raise ValueError(
                f"the arm has {N_LINKS} links, got link_lengths of shape {lengths.shape}"
            )
        if not np.all(lengths > 0):
            raise ValueError(f"link lengths must be positive, got {self.link_lengths}")
        for name in ("start", "goal"):
            q = np.asarray(getattr(self, name), dtype=np.float64)
            if q.shape != (N_LINKS,):
                raise ValueError(f"{name} must have {N_LINKS} joint angles, got shape {q.shape}")
            if np.any(np.abs(q) > self.joint_limit):
                raise ValueError(
                    f"{name} {tuple(q)} violates the joint limits +-{self.joint_limit}"
                )
        lengths.setflags(write=False)
        object.__setattr__(self, "_lengths", lengths)

    @property
    def lengths(self) -> np.ndarray:
        """Link lengths as a read-only float64 array (4,)."""
        return self._lengths

    @property
    def start_q(self) -> np.ndarray:
        """The start configuration as a float64 array (4,)."""
        return np.asarray(self.start, dtype=np.float64)

    @property
    def goal_q(self) -> np.ndarray:
        """The goal configuration as a float64 array (4,)."""
        return np.asarray(self.goal, dtype=np.float64)

    def joint_positions(self, q: np.ndarray) -> np.ndarray:
        """Forward kinematics, see :func:`joint_positions`."""
        return joint_positions(q, self._lengths)

    # The planning space (primsel.motion.planning.PlanningSpace): what OMPL needs.

    @property
    def state_dim(self) -> int:
        """Dimension of the configuration space (the number of joints)."""
        return N_LINKS

    def state_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper joint limits, arrays (4,) each.

        Returns
        -------
        tuple of numpy.ndarray
            ``(-joint_limit, ...)`` and ``(joint_limit, ...)``.
        """
        return np.full(N_LINKS, -self.joint_limit), np.full(N_LINKS, self.joint_limit)

    def checkers(self, problem, resolution: float):
        """Validity and motion checkers of ``problem`` for a planner.

        Parameters
        ----------
        problem : Problem
            Anything with ``centres`` (m, 2) and ``radii`` (m,) of circular obstacles.
        resolution : float
            Joint-space resolution e of the motion check.

        Returns
        -------
        state_free : callable
            ``state_free(s) -> bool``: True when configuration ``s`` (indexable ``s[0]`` ..
            ``s[3]``, e.g. an OMPL state) collides with no obstacle.
        motion_free : callable
            ``motion_free(s1, s2) -> bool``: True when the straight joint-space motion is
            free at ``resolution`` (:func:`motion_collides`, the points of :func:`densify`).
        """
        tables = (self._lengths, *obstacle_tables(self._lengths, problem.centres, problem.radii))
        res = float(resolution)

        def state_free(s) -> bool:
            return not config_collides(s[0], s[1], s[2], s[3], *tables)

        def motion_free(s1, s2) -> bool:
            return not motion_collides(
                s1[0], s1[1], s1[2], s1[3], s2[0], s2[1], s2[2], s2[3], res, *tables
            )

        return state_free, motion_free

    def path_is_valid(self, path: np.ndarray, problem, resolution: float) -> bool:
        """True when ``path`` densified at ``resolution`` is free in ``problem``.

        Parameters
        ----------
        path : numpy.ndarray
            Waypoint path (m, 4).
        problem : Problem
            Anything with ``centres`` and ``radii`` of circular obstacles.
        resolution : float
            Joint-space resolution e.

        Returns
        -------
        bool
            :func:`path_is_free` of the path in the problem.
        """
        return path_is_free(path, resolution, self._lengths, problem.centres, problem.radii)


#: The study's arm (default link lengths, start and goal).
DEFAULT_ARM = Arm()


def _as_configs(q: np.ndarray) -> np.ndarray:
    q = np.asarray(q, dtype=np.float64)
    if q.ndim == 1:
        q = q[None, :]
    if q.ndim != 2 or q.shape[1] != N_LINKS:
        raise ValueError(
            f"configurations must have shape (n, {N_LINKS}) or ({N_LINKS},), got {q.shape}"
        )
    return q


def joint_positions(q: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """Positions of the base and the 4 joint/tip points for a batch of configurations.

    Returns an array (n, 5, 2) (or (5, 2) for a single configuration): point 0 is the base,
    point k+1 the end of link k. Uses the same arithmetic as the compiled checker.
    """
    single = np.asarray(q).ndim == 1
    q = _as_configs(q)
    lengths = np.asarray(lengths, dtype=np.float64)
    pts = np.zeros((q.shape[0], N_LINKS + 1, 2))
    theta = np.zeros(q.shape[0])
    x = np.zeros(q.shape[0])
    y = np.zeros(q.shape[0])
    for k in range(N_LINKS):
        theta = theta + q[:, k] if k else q[:, 0].copy()
        s, c = sincos_np(theta)
        x = x + lengths[k] * c
        y = y + lengths[k] * s
        pts[:, k + 1, 0] = x
        pts[:, k + 1, 1] = y
    return pts[0] if single else pts


def segment_point_distance(a: np.ndarray, b: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Euclidean distance from point(s) ``p`` to segment(s) ``a``-``b`` (broadcasting, (...,2))."""
    a, b, p = (np.asarray(v, dtype=np.float64) for v in (a, b, p))
    d = b - a
    w = p - a
    dd = d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1]
    safe = np.where(dd > 0, dd, 1.0)
    t = np.clip((w[..., 0] * d[..., 0] + w[..., 1] * d[..., 1]) / safe, 0.0, 1.0)
    t = np.where(dd > 0, t, 0.0)
    ex = p[..., 0] - (a[..., 0] + t * d[..., 0])
    ey = p[..., 1] - (a[..., 1] + t * d[..., 1])
    return np.sqrt(ex * ex + ey * ey)


def link_collisions(
    q: np.ndarray, lengths: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> np.ndarray:
    """Per-link collision flags (n, 4) for configurations ``q`` against circles (readable version).

    A link collides when its segment's distance to a centre is strictly below the radius.
    This is the plain numpy statement of the geometry, used by tests and problem sampling;
    the compiled checker below is the one used for planning and adaptation.
    """
    pts = joint_positions(_as_configs(q), lengths)
    centres = np.asarray(centres, dtype=np.float64).reshape(-1, 2)
    radii = np.asarray(radii, dtype=np.float64).reshape(-1)
    if centres.shape[0] != radii.shape[0]:
        raise ValueError(f"{centres.shape[0]} centres but {radii.shape[0]} radii")
    if centres.shape[0] == 0:
        return np.zeros((pts.shape[0], N_LINKS), dtype=bool)
    a = pts[:, :-1, None, :]
    b = pts[:, 1:, None, :]
    c = centres[None, None, :, :]
    return np.any(segment_hits_np(a, b, c, (radii * radii)[None, None, :]), axis=2)


def segment_hits_np(a: np.ndarray, b: np.ndarray, c: np.ndarray, r2: np.ndarray) -> np.ndarray:
    """Broadcasting segment-circle test, the exact arithmetic of the compiled ``_segment_hits``.

    ``a``, ``b``: segment end points (..., 2); ``c``: centres (..., 2); ``r2``: radii squared.
    True where the squared distance from the segment to the centre is below ``r2``.
    """
    ax, ay = a[..., 0], a[..., 1]
    dx = b[..., 0] - ax
    dy = b[..., 1] - ay
    wx = c[..., 0] - ax
    wy = c[..., 1] - ay
    dd = dx * dx + dy * dy
    t = (wx * dx + wy * dy) / dd
    t = np.minimum(np.maximum(t, 0.0), 1.0)
    ex = c[..., 0] - (ax + t * dx)
    ey = c[..., 1] - (ay + t * dy)
    return ex * ex + ey * ey < r2


# ----------------------------------------------------------------------------------------
# Compiled collision geometry.
#
# A problem is handed to the compiled code as flat arrays: cx, cy, r2 (radius squared) of its
# obstacles, and for each link the indices of the obstacles that link can reach
# (``link_obs[k, :link_cnt[k]]``). An obstacle with |c| - r >= L0 + ... + Lk can never touch
# link k (every point of the link is within that distance of the base), so dropping it is
# exact and saves most of the work for the inner links.
# ----------------------------------------------------------------------------------------


@numba.njit(cache=True, inline="always")
def _segment_hits(ax, ay, bx, by, cx, cy, r2):
    dx = bx - ax
    dy = by - ay
    wx = cx - ax
    wy = cy - ay
    dd = dx * dx + dy * dy
    t = (wx * dx + wy * dy) / dd
    t = min(max(t, 0.0), 1.0)
    ex = cx - (ax + t * dx)
    ey = cy - (ay + t * dy)
    return ex * ex + ey * ey < r2


@numba.njit(cache=True)
def config_collides(q0, q1, q2, q3, lengths, cx, cy, r2, link_obs, link_cnt):
    """True when configuration (q0..q3) puts any link strictly inside an obstacle."""
    t = q0
    s, c = sincos(t)
    ax = 0.0
    ay = 0.0
    bx = lengths[0] * c
    by = lengths[0] * s
    for m in range(link_cnt[0]):
        o = link_obs[0, m]
        if _segment_hits(ax, ay, bx, by, cx[o], cy[o], r2[o]):
            return True
    for k in range(1, 4):
        if k == 1:
            t = t + q1
        elif k == 2:
            t = t + q2
        else:
            t = t + q3
        s, c = sincos(t)
        ax = bx
        ay = by
        bx = ax + lengths[k] * c
        by = ay + lengths[k] * s
        for m in range(link_cnt[k]):
            o = link_obs[k, m]
            if _segment_hits(ax, ay, bx, by, cx[o], cy[o], r2[o]):
                return True
    return False


@numba.njit(cache=True, inline="always")
def n_steps(a0, a1, a2, a3, b0, b1, b2, b3, resolution):
    """Number of interpolation steps k for the segment a->b at joint resolution ``resolution``."""
    d = max(max(abs(b0 - a0), abs(b1 - a1)), max(abs(b2 - a2), abs(b3 - a3)))
    k = math.ceil(d / resolution)
    return max(1, int(k))


@numba.njit(cache=True)
def motion_collides(
    a0, a1, a2, a3, b0, b1, b2, b3, resolution, lengths, cx, cy, r2, link_obs, link_cnt
):
    """True when the straight joint-space motion a->b collides at ``resolution``.

    Checks t = 0..k of the discretisation (both end points), with exactly the points the
    densification of a path through a and b produces, so a path made of motions accepted
    here passes :func:`path_collision_mask` verification.
    """
    k = n_steps(a0, a1, a2, a3, b0, b1, b2, b3, resolution)
    d0 = b0 - a0
    d1 = b1 - a1
    d2 = b2 - a2
    d3 = b3 - a3
    if config_collides(b0, b1, b2, b3, lengths, cx, cy, r2, link_obs, link_cnt):
        return True
    for t in range(k):
        f = t / k
        if config_collides(
            a0 + f * d0,
            a1 + f * d1,
            a2 + f * d2,
            a3 + f * d3,
            lengths,
            cx,
            cy,
            r2,
            link_obs,
            link_cnt,
        ):
            return True
    return False


@numba.njit(cache=True)
def _densify_count(path, resolution):
    total = 1
    for i in range(path.shape[0] - 1):
        total += n_steps(
            path[i, 0],
            path[i, 1],
            path[i, 2],
            path[i, 3],
            path[i + 1, 0],
            path[i + 1, 1],
            path[i + 1, 2],
            path[i + 1, 3],
            resolution,
        )
    return total


@numba.njit(cache=True)
def _densify_fill(path, resolution, out):
    j = 0
    for i in range(path.shape[0] - 1):
        a = path[i]
        b = path[i + 1]
        k = n_steps(a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3], resolution)
        d0 = b[0] - a[0]
        d1 = b[1] - a[1]
        d2 = b[2] - a[2]
        d3 = b[3] - a[3]
        for t in range(k):
            f = t / k
            out[j, 0] = a[0] + f * d0
            out[j, 1] = a[1] + f * d1
            out[j, 2] = a[2] + f * d2
            out[j, 3] = a[3] + f * d3
            j += 1
    n = path.shape[0] - 1
    out[j, 0] = path[n, 0]
    out[j, 1] = path[n, 1]
    out[j, 2] = path[n, 2]
    out[j, 3] = path[n, 3]


def check_path_array(path: np.ndarray, name: str = "path") -> np.ndarray:
    """Validate a joint-space path: float64 (m, 4), m >= 2, finite, C-contiguous."""
    path = np.ascontiguousarray(path, dtype=np.float64)
    if path.ndim != 2 or path.shape[1] != N_LINKS or path.shape[0] < 2:
        raise ValueError(f"{name} must have shape (m, {N_LINKS}) with m >= 2, got {path.shape}")
    if not np.all(np.isfinite(path)):
        raise ValueError(f"{name} contains non-finite joint angles")
    return path


def densify(path: np.ndarray, resolution: float) -> np.ndarray:
    """Discretise a waypoint path so consecutive configurations differ by <= resolution per joint.

    Waypoints are kept; see the module docstring for the exact interpolation formula.
    """
    path = check_path_array(path)
    if not resolution > 0:
        raise ValueError(f"resolution must be positive, got {resolution}")
    out = np.empty((_densify_count(path, float(resolution)), N_LINKS))
    _densify_fill(path, float(resolution), out)
    return out


@numba.njit(cache=True, parallel=False)
def _configs_collide(q, lengths, cx, cy, r2, link_obs, link_cnt, out):
    for i in range(q.shape[0]):
        out[i] = config_collides(
            q[i, 0], q[i, 1], q[i, 2], q[i, 3], lengths, cx, cy, r2, link_obs, link_cnt
        )


def obstacle_tables(lengths: np.ndarray, centres: np.ndarray, radii: np.ndarray):
    """Flat obstacle arrays for the compiled checker: (cx, cy, r2, link_obs, link_cnt).

    ``link_obs[k, :link_cnt[k]]`` lists, in increasing order, the obstacles link k can reach.
    """
    centres = np.asarray(centres, dtype=np.float64).reshape(-1, 2)
    radii = np.asarray(radii, dtype=np.float64).reshape(-1)
    if centres.shape[0] != radii.shape[0]:
        raise ValueError(f"{centres.shape[0]} centres but {radii.shape[0]} radii")
    m = centres.shape[0]
    reach = np.cumsum(np.asarray(lengths, dtype=np.float64))
    gap = np.hypot(centres[:, 0], centres[:, 1]) - radii
    link_obs = np.zeros((N_LINKS, max(m, 1)), dtype=np.int64)
    link_cnt = np.zeros(N_LINKS, dtype=np.int64)
    for k in range(N_LINKS):
        idx = np.flatnonzero(gap < reach[k])
        link_obs[k, : idx.size] = idx
        link_cnt[k] = idx.size
    cx = np.ascontiguousarray(centres[:, 0])
    cy = np.ascontiguousarray(centres[:, 1])
    r2 = radii * radii
    if m == 0:  # keep arrays non-empty for numba's typing; counts are 0 anyway
        cx, cy, r2 = np.zeros(1), np.zeros(1), np.zeros(1)
    return cx, cy, r2, link_obs, link_cnt


def configs_collide(
    q: np.ndarray, lengths: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> np.ndarray:
    """Compiled batch collision check: bool (n,), True where a configuration collides."""
    q = np.ascontiguousarray(_as_configs(q))
    tables = obstacle_tables(lengths, centres, radii)
    out = np.zeros(q.shape[0], dtype=np.bool_)
    _configs_collide(q, np.asarray(lengths, dtype=np.float64), *tables, out)
    return out


def path_collision_mask(
    path: np.ndarray, resolution: float, lengths: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> np.ndarray:
    """Collision flags of the densified path (see :func:`densify`)."""
    return configs_collide(densify(path, resolution), lengths, centres, radii)


def path_is_free(
    path: np.ndarray, resolution: float, lengths: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> bool:
    """True when no configuration of the path densified at ``resolution`` collides."""
    return not bool(np.any(path_collision_mask(path, resolution, lengths, centres, radii)))
