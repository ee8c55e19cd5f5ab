"""The motion rules run on a second robot: the point among discs (motion.domain point_disc).

Only the motion study up to Table III and Figure 2 is built; the arm-only extensions
(adaptation report, baselines, online pipeline, scaling, sweeps) are not requested.
"""

import copy
import json

import numpy as np
import pandas as pd
import pytest
import yaml

from workflow.utils import REPO, make_workdir, run_snakemake, small_config

pytestmark = pytest.mark.workflow

TINY = yaml.safe_load((REPO / "tests" / "data" / "tiny_config.yaml").read_text())
START, GOAL = [-1.0, -0.2], [1.0, 0.3]


def clearance(path, centres, radii, step=1e-3):
    """Smallest distance to a disc boundary over points ``step`` apart along the path."""
    pts = []
    for a, b in zip(path[:-1], path[1:], strict=True):
        n = max(2, int(np.ceil(np.linalg.norm(b - a) / step)) + 1)
        pts.append(a + np.linspace(0.0, 1.0, n)[:, None] * (b - a))
    pts = np.concatenate(pts)
    return (np.linalg.norm(pts[:, None, :] - centres[None], axis=2) - radii[None]).min()


@pytest.fixture(scope="module")
def point_study(tmp_path_factory):
    cfg = small_config(copy.deepcopy(TINY))
    m = cfg["motion"]
    m["domain"] = "point_disc"
    m["point_disc"] = {"start": START, "goal": GOAL, "sigma": 0.08, "taper": 3}
    m["pools"].update(library=4, library_candidates=6, train=6, test=6)
    m["scaling"]["sizes"] = [3, 4]
    m["online"]["n_problems"] = 4
    m["figure2"]["problem"] = 1
    cfg["motion_sweeps"] = {}
    work = make_workdir(tmp_path_factory.mktemp("point"), cfg)
    run_snakemake(work, "results/tables/table3_motion.csv", "results/figures/figure2.png")
    return work, cfg


def test_library_paths_are_free_in_their_problems_by_fine_sampling(point_study):
    work, cfg = point_study
    with np.load(work / "results" / "motion" / "seed0" / "library.npz") as z:
        lib = {k: z[k] for k in z.files}
    offsets = lib["path_offsets"]
    assert lib["path_points"].shape[1] == 2 and offsets.shape == (5,)
    for j in range(4):
        path = lib["path_points"][offsets[j] : offsets[j + 1]]
        np.testing.assert_array_equal(path[[0, -1]], [START, GOAL])
        k = lib["problem_counts"][j]
        centres, radii = lib["problem_centres"][j, :k], lib["problem_radii"][j, :k]
        assert k >= 1 and clearance(path, centres, radii) >= -1e-9
        # the problem's features are its grid distances, recomputed here
        grid = np.stack(np.meshgrid(*[np.linspace(-1.2, 1.2, 10)] * 2), -1).reshape(-1, 2)
        d = np.linalg.norm(grid[:, None] - centres[None], axis=2) - radii[None]
        np.testing.assert_allclose(lib["X"][j], np.maximum(d.min(axis=1), 0.0), atol=1e-12)


def test_costs_are_failure_rates_and_the_table_has_every_learner(point_study):
    work, cfg = point_study
    n_trials = cfg["motion"]["adapt"]["n_trials"]
    with np.load(work / "results" / "motion" / "seed0" / "data.npz") as z:
        test_cost, train_cost = z["test_cost"], z["train_cost"]
        colliding = z["test_colliding"]
    assert test_cost.shape == (6, 4) and not np.isnan(test_cost).any()
    known = train_cost[~np.isnan(train_cost)]
    assert known.size == 6 * cfg["motion"]["edges_per_problem"]
    for c in (test_cost.ravel(), known):
        assert np.all((c >= 0) & (c <= 1))
        np.testing.assert_allclose(c * n_trials, np.round(c * n_trials), atol=1e-9)
    assert colliding.any()  # some primitives had to be adapted
    assert np.all(test_cost[~colliding] == 0)  # a free primitive needs no adaptation
    table = pd.read_csv(work / "results" / "tables" / "table3_motion.csv")
    assert sorted(table["learner"]) == sorted(cfg["learners"])
    assert table["test_loss_mean"].between(0, 1).all()
    summary = json.loads(
        (work / "results" / "motion" / "seed0" / "problems_summary.json").read_text()
    )
    assert {pool: s["n_problems"] for pool, s in summary.items()} == {
        "library": 6,
        "train": 6,
        "test": 6,
    }
    assert (work / "results" / "figures" / "figure2.png").stat().st_size > 10_000
    assert not (work / "results" / "motion" / "adaptation_report.md").exists()
