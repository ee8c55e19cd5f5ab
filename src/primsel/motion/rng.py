"""A counter-based random generator, bit-identical in numba and numpy.

Why not numba's ``np.random``: its per-thread states make the numbers depend on which thread
runs which trial, so shard and core counts would change the results. Here every number is a
pure function of ``(key, counter)``: the key is derived from (seed, problem id, primitive id,
trial index) and the counter counts the draws inside a trial, so a trial's random numbers are
the same whatever runs it, in whatever order.

The mixing function is splitmix64's finaliser (Steele, Lea, Flood 2014). A draw is
``mix64(key ^ mix64(counter * GOLDEN + GOLDEN))``: mixing the counter first keeps streams of
different keys from being shifted copies of each other (which plain splitmix64 streams with
nearby keys would be).

Implementation notes: all integer arithmetic is explicitly uint64 (numba silently promotes
``uint64 op int`` to float64), and the normal deviates use Box-Muller with our own ``log``
(exact ``frexp`` range reduction + atanh series) and :func:`primsel.motion.geometry.sincos`, because
numpy's SIMD libm and the libm numba links may differ in the last bit.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from primsel.motion.geometry import sincos, sincos_np

GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_S30 = np.uint64(30)
_S27 = np.uint64(27)
_S31 = np.uint64(31)
_S11 = np.uint64(11)
_ONE = np.uint64(1)
_TWO53_INV = 1.0 / 9007199254740992.0
_LN2 = 0.6931471805599453094
_SQRT_HALF = 0.7071067811865475244
_TWO_PI = 6.283185307179586477


def _mix64_impl(z):
    z = (z ^ (z >> _S30)) * _M1
    z = (z ^ (z >> _S27)) * _M2
    return z ^ (z >> _S31)


mix64 = numba.njit(cache=True, inline="always")(_mix64_impl)


@numba.njit(cache=True, inline="always")
def combine(key, value):
    """Fold one non-negative integer into a key (order matters); compiled, inlined.

    Parameters
    ----------
    key : uint64
        The key so far.
    value : int
        Non-negative integer to fold in (an id, a trial index or a draw counter).

    Returns
    -------
    uint64
        ``mix64(key ^ mix64(value * GOLDEN + GOLDEN))``, arithmetic modulo 2^64.
    """
    return mix64(np.uint64(key) ^ mix64(np.uint64(value) * GOLDEN + GOLDEN))


def combine_np(key, value):
    """Numpy version of :func:`combine` (bit-identical), broadcasting over arrays.

    Parameters
    ----------
    key : uint64 or array_like of uint64
        The key(s) so far.
    value : int or array_like of int
        Non-negative integer(s) to fold in; converted to uint64.

    Returns
    -------
    numpy.ndarray or numpy.uint64
        The combined keys, uint64 of the broadcast shape (wrap-around is intended).
    """
    key = np.asarray(key, dtype=np.uint64)
    value = np.asarray(value, dtype=np.uint64)
    with np.errstate(over="ignore"):
        return _mix64_impl(key ^ _mix64_impl(value * GOLDEN + GOLDEN))


@numba.njit(cache=True, inline="always")
def trial_key(seed_key, problem_id, primitive_id, trial):
    """Key of one adaptation trial from the run key and the trial's stable ids (compiled).

    Parameters
    ----------
    seed_key : uint64
        The run key (:func:`seed_key` of the seed and the stream).
    problem_id, primitive_id : int
        The caller's ids of the pair's problem and primitive (not positions in a shard).
    trial : int
        Trial index of the pair, ``0 .. n_trials - 1``.

    Returns
    -------
    uint64
        ``combine(combine(combine(seed_key, problem_id), primitive_id), trial)``.
    """
    k = combine(seed_key, problem_id)
    k = combine(k, primitive_id)
    return combine(k, trial)


def trial_key_np(seed_key, problem_id, primitive_id, trial):
    """Numpy version of :func:`trial_key` (bit-identical), broadcasting over arrays.

    Parameters
    ----------
    seed_key : uint64
        The run key.
    problem_id, primitive_id, trial : int or array_like of int
        As for :func:`trial_key`.

    Returns
    -------
    numpy.uint64 or numpy.ndarray
        The trial key(s), uint64 (a scalar for scalar inputs).
    """
    k = combine_np(seed_key, problem_id)
    k = combine_np(k, primitive_id)
    return combine_np(k, trial)[()]


@numba.njit(cache=True, inline="always")
def uniform(key, counter):
    """Uniform float64 in the open interval (0, 1) for draw ``counter`` of stream ``key``.

    Parameters
    ----------
    key : uint64
        The stream's key (a trial key).
    counter : int
        Index of the draw in the stream (non-negative).

    Returns
    -------
    float
        ``(x + 0.5) / 2^53`` with x the top 53 bits of ``combine(key, counter)``.
    """
    x = combine(key, counter) >> _S11
    return (float(x) + 0.5) * _TWO53_INV


def uniform_np(key, counter) -> np.ndarray:
    """Numpy version of :func:`uniform` (bit-identical), broadcasting over arrays.

    Parameters
    ----------
    key : uint64 or array_like of uint64
        The stream key(s).
    counter : int or array_like of int
        Draw index(es), non-negative.

    Returns
    -------
    numpy.ndarray or numpy.float64
        Uniform float64 in (0, 1) of the broadcast shape.
    """
    x = combine_np(key, counter) >> _S11
    return (x.astype(np.float64) + 0.5) * _TWO53_INV


def _log_poly(m, e):
    # m in [sqrt(1/2), sqrt(2)), e integer-valued float; ln(m) = 2 atanh((m-1)/(m+1)).
    s = (m - 1.0) / (m + 1.0)
    z = s * s
    p = 1.0 + z * (
        1.0 / 3.0
        + z
        * (
            1.0 / 5.0
            + z
            * (
                1.0 / 7.0
                + z
                * (
                    1.0 / 9.0
                    + z
                    * (
                        1.0 / 11.0
                        + z
                        * (
                            1.0 / 13.0
                            + z
                            * (1.0 / 15.0 + z * (1.0 / 17.0 + z * (1.0 / 19.0 + z * (1.0 / 21.0))))
                        )
                    )
                )
            )
        )
    )
    return e * _LN2 + 2.0 * s * p


_log_poly_nb = numba.njit(cache=True, inline="always")(_log_poly)


@numba.njit(cache=True, inline="always")
def log(x):
    """Natural log of a positive float (|relative error| ~ 1e-16), identical to :func:`log_np`.

    Parameters
    ----------
    x : float
        Positive and finite (not checked: other values give meaningless numbers, no error).

    Returns
    -------
    float
        ln(x), from the exact ``frexp`` split and an atanh series of the mantissa.
    """
    m, e = math.frexp(x)
    ef = float(e)
    if m < _SQRT_HALF:
        m = m * 2.0
        ef = ef - 1.0
    return _log_poly_nb(m, ef)


def log_np(x: np.ndarray) -> np.ndarray:
    """Numpy version of :func:`log` (bit-identical), elementwise.

    Parameters
    ----------
    x : array_like of float
        Positive finite values (not checked).

    Returns
    -------
    numpy.ndarray or numpy.float64
        ln(x), float64 of the shape of ``x``.
    """
    m, e = np.frexp(np.asarray(x, dtype=np.float64))
    ef = e.astype(np.float64)
    low = m < _SQRT_HALF
    m = np.where(low, m * 2.0, m)
    ef = np.where(low, ef - 1.0, ef)
    return _log_poly(m, ef)


@numba.njit(cache=True, inline="always")
def normal_pair(key, counter):
    """Two independent standard normals from draws ``counter`` and ``counter + 1`` (Box-Muller).

    Parameters
    ----------
    key : uint64
        The stream's key (a trial key).
    counter : int
        Index of the first of the two uniform draws used; the caller advances it by 2.

    Returns
    -------
    z0, z1 : float
        ``r cos(2 pi u2)`` and ``r sin(2 pi u2)`` with ``r = sqrt(-2 log u1)``, u1 and u2 the
        :func:`uniform` draws ``counter`` and ``counter + 1``.
    """
    u1 = uniform(key, counter)
    u2 = uniform(key, np.uint64(counter) + _ONE)
    r = math.sqrt(-2.0 * log(u1))
    s, c = sincos(_TWO_PI * u2)
    return r * c, r * s


def normal_pair_np(key, counter):
    """Numpy version of :func:`normal_pair` (bit-identical), broadcasting over ``counter``.

    Parameters
    ----------
    key : uint64
        The stream's key.
    counter : int or array_like of int
        Index(es) of the first uniform draw of each pair, non-negative.

    Returns
    -------
    z0, z1 : numpy.ndarray or numpy.float64
        The two normals of every pair, float64 of the shape of ``counter``.
    """
    counter = np.asarray(counter, dtype=np.uint64)
    u1 = uniform_np(key, counter)
    u2 = uniform_np(key, counter + _ONE)
    r = np.sqrt(-2.0 * log_np(u1))
    s, c = sincos_np(_TWO_PI * u2)
    return r * c, r * s


def seed_key(seed: int, stream: str = "adapt") -> np.uint64:
    """The uint64 run key for a config seed and a stream name (via primsel.seeding).

    Parameters
    ----------
    seed : int
        The study's seed.
    stream : str
        Name of the random stream, e.g. "adapt-train" or "adapt-test" (the cost splits of
        :data:`primsel.motion.costs.COST_STREAMS`); different streams are independent.

    Returns
    -------
    numpy.uint64
        ``derive_seed(seed, "motion-rng", stream)``, in [0, 2^63).
    """
    from primsel.seeding import derive_seed

    return np.uint64(derive_seed(int(seed), "motion-rng", stream))
