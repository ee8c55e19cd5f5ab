"""Deterministic seeds from config values and stable ids.

Every random draw in the project comes from a generator built here, keyed by
stable identifiers (dataset name, seed, problem id, ...), never by job order or
shard count, so the same config gives identical numbers on 1 core, 2 cores or a
cluster.
"""

from __future__ import annotations

import hashlib

import numpy as np


def _key_to_int(key: object) -> int:
    if isinstance(key, (int, np.integer)):
        if key < 0:
            raise ValueError(f"seed keys must be non-negative integers or strings, got {key}")
        return int(key)
    if isinstance(key, str):
        # sha256 rather than hash(): Python's str hash is salted per process.
        return int.from_bytes(hashlib.sha256(key.encode()).digest()[:8], "little")
    raise TypeError(f"seed keys must be int or str, got {type(key).__name__}")


def seed_sequence(*keys: object) -> np.random.SeedSequence:
    """A SeedSequence determined by ``keys`` (ints and strings) alone.

    Parameters
    ----------
    *keys : int or str
        Non-negative integers (used as is) and strings (hashed with SHA-256, stable
        across processes).

    Returns
    -------
    numpy.random.SeedSequence

    Raises
    ------
    ValueError
        For a negative integer key.
    TypeError
        For a key that is neither int nor str.
    """
    return np.random.SeedSequence([_key_to_int(k) for k in keys])


def rng(*keys: object) -> np.random.Generator:
    """A numpy Generator determined by ``keys`` alone.

    Parameters
    ----------
    *keys : int or str
        As for :func:`seed_sequence`.

    Returns
    -------
    numpy.random.Generator
        PCG64 generator seeded with ``seed_sequence(*keys)``.
    """
    return np.random.default_rng(seed_sequence(*keys))


def derive_seed(*keys: object) -> int:
    """A 63-bit integer seed determined by ``keys`` (for libraries that take an int).

    Parameters
    ----------
    *keys : int or str
        As for :func:`seed_sequence`.

    Returns
    -------
    int
        In [0, 2**63).
    """
    return int(seed_sequence(*keys).generate_state(1, dtype=np.uint64)[0] >> np.uint64(1))
