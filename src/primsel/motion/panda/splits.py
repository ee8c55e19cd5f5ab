"""How a scenario's problems are split into library candidates, training and test problems.

The rule: the scenario's valid problems (all 100 but those of
:data:`~primsel.motion.panda.scenes.INVALID_PROBLEMS`), in an order drawn from the study's
seed and the scenario's name, are cut into three consecutive parts: the first
``n_library`` are the library candidates (planned; the library is their first solved
distinct paths), the next ``n_train`` the training problems, the rest the test problems.
A pool of the study takes the leading problems of its part, so a smaller pool is a prefix
of a larger one, as for the generated problems. Every problem selects within its own
scenario's library: a user keeps one library per task family.
"""

from __future__ import annotations

import numpy as np

from primsel.motion.panda.scenes import INVALID_PROBLEMS, SCENARIOS
from primsel.seeding import rng

#: Problems per scenario in MotionBenchMaker's Panda set (numbered 1 .. 100).
N_PROBLEMS = 100

#: The parts of a split, in order: what each pool (sampling stream) draws from.
PARTS = ("library", "train", "test")


def valid_indices(scenario: str) -> np.ndarray:
    """The problem numbers of ``scenario`` left after the invalid ones, ascending.

    Parameters
    ----------
    scenario : str
        One of :data:`~primsel.motion.panda.scenes.SCENARIOS`.

    Returns
    -------
    numpy.ndarray
        int64 numbers in 1 .. 100.

    Raises
    ------
    ValueError
        For an unknown scenario.
    """
    if scenario not in SCENARIOS:
        raise ValueError(f"unknown scenario {scenario!r}; known: {', '.join(SCENARIOS)}")
    bad = set(INVALID_PROBLEMS.get(scenario, ()))
    return np.array([i for i in range(1, N_PROBLEMS + 1) if i not in bad], dtype=np.int64)


def split(scenario: str, seed: int, n_library: int, n_train: int) -> dict[str, np.ndarray]:
    """The scenario's problem numbers by part (:data:`PARTS`) under ``seed``.

    Parameters
    ----------
    scenario : str
        The scenario.
    seed : int
        The study's seed (with the scenario's name, it orders the problems).
    n_library, n_train : int
        Sizes of the first two parts; the test part has the rest.

    Returns
    -------
    dict
        Part -> int64 problem numbers, disjoint, together every valid problem.

    Raises
    ------
    ValueError
        If a size is negative or the two leave no test problem.
    """
    sizes = part_sizes(scenario, n_library, n_train)
    valid = valid_indices(scenario)
    order = valid[rng(seed, "mbm_split", scenario).permutation(valid.size)]
    cuts = np.cumsum([sizes["library"], sizes["train"]])
    return dict(zip(PARTS, np.split(order, cuts), strict=True))


def part_sizes(scenario: str, n_library: int, n_train: int) -> dict[str, int]:
    """How many problems each part holds (without drawing the split).

    Parameters
    ----------
    scenario : str
        The scenario.
    n_library, n_train : int
        Sizes of the first two parts.

    Returns
    -------
    dict
        Part -> size.

    Raises
    ------
    ValueError
        For an unknown scenario, a negative size, or sizes that leave no test problem.
    """
    n = valid_indices(scenario).size
    if n_library < 0 or n_train < 0 or n_library + n_train >= n:
        raise ValueError(
            f"split sizes library={n_library}, train={n_train} must be >= 0 and leave test "
            f"problems of the {n} valid ones of {scenario}"
        )
    return {"library": n_library, "train": n_train, "test": n - n_library - n_train}


__all__ = ["N_PROBLEMS", "PARTS", "part_sizes", "split", "valid_indices"]
