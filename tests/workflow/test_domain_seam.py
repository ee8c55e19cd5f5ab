"""The workflow on a second robot: the point among discs (motion.domain point_disc).

The default target builds every part the domain supports; the arm-only parts (the
adaptation report, the collision-count selectors Lightning and the full scan) are left out,
and the run says so.
"""

import copy
import json

import numpy as np
import pandas as pd
import pytest
import yaml

from primsel.config_checks import ConfigError, check_motion_sweeps
from workflow.utils import REPO, make_workdir, motion_dir, run_snakemake, small_config

# the study is built once, by the worker that runs all of its users
pytestmark = [pytest.mark.workflow, pytest.mark.xdist_group("point_build")]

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


def load(path):
    with np.load(path) as z:
        return {k: z[k] for k in z.files}


@pytest.fixture(scope="session")
def point_study(tmp_path_factory):
    cfg = small_config(copy.deepcopy(TINY))
    # the synthetic half does not depend on the domain: one dataset is enough here
    syn = cfg["synthetic"]
    syn["datasets"] = {"noisy": syn["datasets"]["noisy"]}
    syn["tables"] = {name: ["noisy"] for name in syn["tables"]}
    m = cfg["motion"]
    m["domain"] = "point_disc"
    m["point_disc"] = {"start": START, "goal": GOAL, "sigma": 0.08, "taper": 3}
    m["pools"].update(library=4, library_candidates=10, train=6, test=6)
    m["scaling"]["sizes"] = [3, 4]
    m["online"]["n_problems"] = 4
    m["figure2"]["problem"] = 1
    work = make_workdir(tmp_path_factory.mktemp("point"), cfg)
    proc = run_snakemake(work)  # rule all
    return work, cfg, proc.stdout + proc.stderr


def test_library_paths_are_free_in_their_problems_by_fine_sampling(point_study):
    work, cfg, _ = point_study
    lib = load(motion_dir(work, stage="library") / "library.npz")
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
    work, cfg, _ = point_study
    n_trials = cfg["motion"]["adapt"]["n_trials"]
    data = load(motion_dir(work) / "data.npz")
    test_cost, train_cost, colliding = data["test_cost"], data["train_cost"], data["test_colliding"]
    assert test_cost.shape == (6, 4) and not np.isnan(test_cost).any()
    known = train_cost[~np.isnan(train_cost)]
    assert known.size == 6 * cfg["motion"]["edges_per_problem"]
    for c in (test_cost.ravel(), known):
        assert np.all((c >= 0) & (c <= 1))
        np.testing.assert_allclose(c * n_trials, np.round(c * n_trials), atol=1e-9)
    assert colliding.any()  # some primitives had to be adapted
    assert np.all(test_cost[~colliding] == 0)  # a free primitive needs no adaptation
    table = pd.read_csv(work / "results" / "tables" / "table3_motion.csv")
    assert sorted(table["learner"]) == sorted([*cfg["learners"], *cfg["predictors"]])
    assert table["test_loss_mean"].between(0, 1).all()
    summary = json.loads((motion_dir(work, stage="problems") / "problems_summary.json").read_text())
    assert {pool: s["n_problems"] for pool, s in summary.items()} == {
        "library": 10,  # motion.pools.library_candidates
        "train": 6,
        "test": 6,
    }
    assert (work / "results" / "figures" / "figure2.png").stat().st_size > 10_000


def test_the_arm_only_parts_are_left_out_and_the_run_says_so(point_study):
    work, cfg, log = point_study
    res = work / "results"
    assert "motion.domain point_disc: the parts that need motion.domain planar_arm" in log
    assert (res / "summary.md").stat().st_size > 1000
    assert not (res / "motion" / "adaptation_report.md").exists()
    learners = [*cfg["learners"], *cfg["predictors"]]
    baselines = pd.read_csv(res / "tables" / "table3_baselines.csv")
    assert list(baselines["method"]) == [*learners, "nca_global"]
    assert (res / "tables" / "table3_baselines.md").exists()
    scaling = pd.read_csv(res / "sweeps" / "library_size" / "table.csv")
    assert sorted(set(scaling["method"])) == sorted(learners)
    assert sorted(set(scaling["size"])) == [3, 4]
    assert (res / "sweeps" / "library_size" / "scaling.png").exists()
    online = pd.read_csv(res / "tables" / "online_summary.csv")
    assert list(online[online["problems"] == "all"]["method"]) == [
        *learners,
        "prmstar",
        "rrtconnect",
    ]
    assert not list((res / "motion" / "online").glob("lightning*"))


def test_the_online_runs_adapt_or_fall_back_on_every_problem(point_study):
    work, cfg, _ = point_study
    data = load(motion_dir(work) / "data.npz")
    for name in [*cfg["learners"], *cfg["predictors"]]:
        run = load(work / "results" / "motion" / "online" / f"{name}_online.npz")
        np.testing.assert_array_equal(run["problem_id"], np.arange(4))
        np.testing.assert_array_equal(run["fallback_ran"], ~run["adapt_success"])
        assert np.all(run["selected"] < data["test_cost"].shape[1])
        # a selected primitive that is already free adapts in round 0
        free = ~data["test_colliding"][np.arange(4), run["selected"]]
        assert np.all(run["adapt_success"][free]) and np.all(run["adapt_rounds"][free] == 0)


def test_the_adaptation_sweep_at_the_study_value_reproduces_the_study_costs(point_study):
    work, cfg, _ = point_study
    sweep = cfg["motion_sweeps"]["adapt_budget"]
    study = cfg["motion"]["adapt"]["max_rounds"]
    assert sweep["param"] == "max_rounds" and study in sweep["values"]
    cell = load(motion_dir(work, f"sweeps/adapt_budget/max_rounds~{study}") / "data.npz")
    data = load(motion_dir(work) / "data.npz")
    n = sweep["n_test"]
    np.testing.assert_array_equal(cell["test_cost"], data["test_cost"][:n])
    table = pd.read_csv(work / "results" / "sweeps" / "adapt_budget" / "table.csv")
    assert sorted(set(table["value"])) == sorted(sweep["values"])


def test_a_sweep_of_a_setting_the_domain_ignores_is_a_config_error():
    motion = {**copy.deepcopy(TINY["motion"]), "domain": "point_disc"}
    sweep = {"param": "sigma_deg", "values": [2, 5], "n_train": 2, "n_test": 2, "learners": []}
    with pytest.raises(ConfigError, match="motion.domain point_disc does not read"):
        check_motion_sweeps({"noise": sweep}, motion, {})
    check_motion_sweeps({"noise": {**sweep, "param": "length_cap"}}, motion, {})
