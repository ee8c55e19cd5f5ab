"""Parameters of the adaptation procedure (:class:`AdaptParams`) and their defaults."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from primsel.motion.geometry import sincos_np
from primsel.motion.planning import DEFAULT_RESOLUTION

#: Default round budget, chosen for the default run's time bound (docs/motion.md, "The round
#: budget"); the paper's 0.1 s cutoff is about 200 rounds of a straightforward
#: implementation (calibrated by :func:`primsel.motion.adaptation.adaptation_diagnostics`).
DEFAULT_MAX_ROUNDS = 100


def taper_weights(taper: int) -> np.ndarray:
    """Cosine taper weights of a taper over ``taper`` control points.

    Parameters
    ----------
    taper : int
        Control points on each side of a range, >= 0.

    Returns
    -------
    numpy.ndarray
        ``w[d] = (1 + cos(pi d / (taper + 1))) / 2`` for d = 0..taper, with ``w[0] = 1``.
    """
    d = np.arange(taper + 1, dtype=np.float64)
    _, c = sincos_np(np.pi * d / (taper + 1))
    w = 0.5 * (1.0 + c)
    w[0] = 1.0
    return w


@dataclass(frozen=True)
class AdaptParams:
    """Parameters of the adaptation procedure (see :mod:`primsel.motion.adaptation`).

    Parameters
    ----------
    resolution : float
        Discretisation resolution e in radians per joint.
    sigma_deg : float
        Perturbation standard deviation per joint in degrees (paper: 5 degrees).
    taper : int
        Control points on each side of a colliding range that receive a cosine-tapered share
        of its displacement.
    merge_gap : int
        Colliding ranges closer than this (in control-point indices) share one displacement.
    max_rounds : int
        Deterministic round budget of a trial.
    length_cap : float
        A trial whose dense path exceeds this multiple of its initial length fails.
    time_limit_s : float or None
        Opt-in wall-clock cutoff per trial; None (the reproducible default) disables it.
    """

    resolution: float = DEFAULT_RESOLUTION
    sigma_deg: float = 5.0
    taper: int = 20
    merge_gap: int = 20
    max_rounds: int = DEFAULT_MAX_ROUNDS
    length_cap: float = 4.0
    time_limit_s: float | None = None

    def __post_init__(self):
        if not self.resolution > 0:
            raise ValueError(f"resolution must be positive, got {self.resolution}")
        if not self.sigma_deg >= 0:
            raise ValueError(f"sigma_deg must be >= 0, got {self.sigma_deg}")
        if self.taper < 0 or self.merge_gap < 0:
            raise ValueError("taper and merge_gap must be >= 0")
        if self.max_rounds < 0:
            raise ValueError(f"max_rounds must be >= 0, got {self.max_rounds}")
        if not self.length_cap >= 1.0:
            raise ValueError(f"length_cap must be >= 1, got {self.length_cap}")
        if self.time_limit_s is not None and not self.time_limit_s > 0:
            raise ValueError(f"time_limit_s must be positive or None, got {self.time_limit_s}")

    @property
    def sigma(self) -> float:
        """Perturbation standard deviation per joint in radians."""
        return math.radians(self.sigma_deg)

    def taper_weights(self) -> np.ndarray:
        """Cosine taper weights, shared by the loop and the reference (:func:`taper_weights`)."""
        return taper_weights(self.taper)

    def as_dict(self) -> dict:
        """The parameters as a plain dict (JSON-serialisable)."""
        return asdict(self)


#: The default adaptation parameters.
DEFAULT_PARAMS = AdaptParams()
