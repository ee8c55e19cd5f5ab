"""Figure 1 of the paper: selections of several learners on a 2-D (+1 noise) dataset."""

from __future__ import annotations

import numpy as np

from primsel.selection import make_learner
from primsel.selection.evaluation import selection_accuracy
from primsel.selection.registry import label
from primsel.synthetic.datasets import SyntheticSpec, make_synthetic


def compute_figure1(
    spec: SyntheticSpec,
    seed: int,
    learners: dict[str, dict],
    eps: float = 0.1,
    grid: int = 200,
    noise_value: float = 0.5,
) -> dict:
    """Fit each learner and label a grid over the plane of the first two (relevant) warped
    dimensions; irrelevant dimensions are held at ``noise_value`` on the grid.

    Parameters
    ----------
    spec : SyntheticSpec
        The dataset; must have ``dim == 2`` (``noise_dims`` irrelevant ones may follow).
    seed : int
        Replicate seed of :func:`~primsel.synthetic.datasets.make_synthetic`.
    learners : dict
        Learner name (one of the paper's) -> constructor parameters.
    eps : float
        Near/far tolerance (paper III.D).
    grid : int
        Pixels per side; the pixel centres cover [0, 1]^2 in warped coordinates.
    noise_value : float
        Value of every irrelevant dimension on the grid.

    Returns
    -------
    dict of str to ndarray
        ``primitives`` (k, d), ``ground_truth`` (grid, grid) int labels (nearest primitive
        before the warp), one ``labels_<learner>`` (grid, grid) per learner and the
        test accuracies ``accuracy_<name>`` (float64 scalars, 1.0 for the ground truth).

    Raises
    ------
    ValueError
        If ``spec.dim`` is not 2.
    """
    if spec.dim != 2:
        raise ValueError(f"figure 1 draws the plane of 2 relevant dimensions; got dim={spec.dim}")
    data = make_synthetic(spec, seed)
    axis = (np.arange(grid) + 0.5) / grid  # pixel centres over [0, 1] in warped coordinates
    gx, gy = np.meshgrid(axis, axis)
    plane = np.column_stack([gx.ravel(), gy.ravel()])
    grid_X = np.hstack([plane, np.full((plane.shape[0], spec.noise_dims), noise_value)])
    # Ground truth: the nearest primitive before the warp (the inverse warp is a power).
    plane_raw = plane ** (1.0 / spec.alpha)
    truth = np.argmin(
        ((plane_raw[:, None, :] - data["primitives_raw"][None, :, :]) ** 2).sum(-1), axis=1
    )
    out = {
        "primitives": data["primitives"],
        "ground_truth": truth.reshape(grid, grid),
        "accuracy_ground_truth": np.float64(1.0),
    }
    for name, params in learners.items():
        sel = make_learner(name, **params).fit(
            data["primitives"], data["train_X"], data["train_cost"], eps=eps
        )
        out[f"labels_{name}"] = sel.select(grid_X).reshape(grid, grid)
        out[f"accuracy_{name}"] = np.float64(
            selection_accuracy(data["test_cost"], sel.select(data["test_X"]))
        )
    return out


def figure1_panels(result: dict, learners: list[str]) -> list[dict]:
    """The panels of figure 1: the ground truth, then one per learner, lettered (a), (b), ...

    Parameters
    ----------
    result : dict
        The arrays of :func:`compute_figure1`.
    learners : list of str
        Learners to draw, in panel order (at most nine).

    Returns
    -------
    list of dict
        ``title`` (letter, table label and test accuracy in percent) and ``labels``
        ((grid, grid) primitive indices) per panel, as
        :func:`~primsel.report.plots.plot_selection_panels` takes them.
    """
    letters = "abcdefghij"
    panels = [{"title": "(a) ground truth", "labels": result["ground_truth"]}]
    for i, name in enumerate(learners, start=1):
        acc = float(result[f"accuracy_{name}"])
        panels.append(
            {
                "title": f"({letters[i]}) {label(name)} ({acc:.0%})",
                "labels": result[f"labels_{name}"],
            }
        )
    return panels
