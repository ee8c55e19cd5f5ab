"""The MotionBenchMaker study (`snakemake mbm`) on the tiny config's two scenarios."""

import copy
import hashlib

import numpy as np
import pandas as pd
import pytest
import yaml

from primsel.motion.domain import make_domain
from primsel.motion.panda.oracle import collisions_np
from primsel.motion.panda.packing import unpack_problems
from primsel.motion.panda.robot import panda_model
from primsel.motion.problem_files import unpack_paths
from primsel.selection.evaluation import adaptation_loss
from workflow.utils import REPO, make_workdir, motion_settings, planned_jobs, run_snakemake

pytestmark = [pytest.mark.workflow, pytest.mark.xdist_group("mbm_build")]

TINY = yaml.safe_load((REPO / "tests" / "data" / "tiny_config.yaml").read_text())
SCENARIOS = TINY["mbm"]["scenarios"]
#: The oracle's densification: no sphere moves more than this (m) between two samples.
GAP = 2e-3


def load(path):
    with np.load(path) as z:
        return {k: z[k] for k in z.files}


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    """The mbm target built in a fresh work folder (the checkout's package: nothing edits it)."""
    work = make_workdir(tmp_path_factory.mktemp("mbm"), copy.deepcopy(TINY))
    default_jobs = planned_jobs(work)
    run_snakemake(work, "mbm")
    return work, default_jobs


def data_of(work, scenario):
    key = motion_settings(work)[f"mbm/{scenario}"]["data"]
    return work / "results" / "motion" / "data" / key


def test_the_default_target_builds_nothing_of_the_mbm_study(study):
    work, default_jobs = study
    settings = motion_settings(work)
    own = {settings[f"mbm/{s}"][stage] for s in SCENARIOS for stage in ("problems", "data")}
    assert default_jobs and not [r for r, _ in default_jobs if r.startswith("mbm")]
    assert not [w for _, w in default_jobs if any(k in w for k in own)]


def test_every_selector_of_every_scenario_has_its_loss_and_interval(study):
    work, _ = study
    losses = pd.read_csv(work / "results" / "mbm" / "losses.csv")
    assert list(dict.fromkeys(losses["scenario"])) == SCENARIOS
    # the collision-count selectors count the Panda's collisions of the retargeted paths
    methods = {*TINY["learners"], *TINY["predictors"], *TINY["motion"]["baselines"]}
    for _, rows in losses.groupby("scenario"):
        assert set(rows["method"]) == methods
    assert (losses["test_loss_lo"] <= losses["test_loss"] + 1e-12).all()
    assert (losses["test_loss"] <= losses["test_loss_hi"] + 1e-12).all()
    summary = (work / "results" / "mbm" / "summary.md").read_text()
    assert all(f"**{s}**" in summary for s in SCENARIOS)
    scenarios = pd.read_csv(work / "results" / "mbm" / "scenarios.csv")
    assert list(scenarios["scenario"]) == SCENARIOS
    assert (scenarios["library_size"] == TINY["mbm"]["pools"]["library"]).all()


def test_the_online_comparison_of_every_scenario(study):
    work, _ = study
    table = pd.read_csv(work / "results" / "mbm" / "table.csv")
    n = TINY["mbm"]["online"]["n_problems"]
    for scenario in SCENARIOS:
        rows = table[table["scenario"] == scenario].set_index("method")
        assert {"rrtconnect", "prmstar", "prmstar_equal_length"} <= set(rows.index)
        pipelines = rows[rows["fallback"].isin(["prmstar", "rrtconnect"])]
        assert set(pipelines["role"]) == {"metric", "predictor", "fullscan"}
        assert len(pipelines) == 6 and (pipelines["n_problems"] == n).all()
        races = rows[rows["fallback"] == "race"]
        assert set(races["role"]) == {"metric", "predictor", "constant", "fullscan"}
        assert (pipelines["test_loss_lo"] <= pipelines["test_loss"] + 1e-12).all()
        timed = rows[rows["mean_s"].notna()]  # a planner run to a length no pipeline reached: none
        assert "rrtconnect" in timed.index and (timed["mean_s_lo"] <= timed["mean_s"] + 1e-12).all()
        assert (timed["median_s_lo"] <= timed["median_s"] + 1e-12).all()
        assert (timed["median_s"] <= timed["median_s_hi"] + 1e-12).all()
    speedups = pd.read_csv(work / "results" / "mbm" / "speedups.csv")
    first = speedups[
        (speedups["comparison"] == "first_solution") & (speedups["problems"] == "any_solved")
    ]
    assert set(first["scenario"]) == set(SCENARIOS) and (first["reference"] == "rrtconnect").all()
    race = pd.read_csv(work / "results" / "mbm" / "race.csv")
    assert set(race["scenario"]) == set(SCENARIOS) and (race.groupby("scenario").size() == 4).all()
    summary = (work / "results" / "mbm" / "summary.md").read_text()
    assert "beats RRTConnect at the margin" in summary
    planners = pd.read_csv(work / "results" / "mbm" / "planners.csv")
    measured = planners[planners["source"] == "measured here"]
    assert list(measured["scenario"]) == SCENARIOS
    assert (measured["ns_per_check"] > 0).all() and (measured["adapt_attempt_s"] > 0).all()
    vamp = planners[planners["source"].str.startswith("published")]
    assert len(vamp) == 1 and vamp["rrtconnect_median_s"].iloc[0] == pytest.approx(35e-6)
    for ext in ("png", "pdf"):
        assert (work / "results" / "mbm" / f"mbm.{ext}").stat().st_size > 1000


def test_the_euclidean_row_recomputed_from_the_saved_arrays(study):
    work, _ = study
    table = pd.read_csv(work / "results" / "mbm" / "losses.csv").set_index(["scenario", "method"])
    for scenario in SCENARIOS:
        d = load(data_of(work, scenario) / "data.npz")
        dist = np.linalg.norm(d["test_X"][:, None, :] - d["primitives"][None], axis=2)
        loss = adaptation_loss(d["test_cost"], np.argmin(dist, axis=1))["loss"]
        # the table's CSV keeps six significant digits
        assert table.loc[(scenario, "euclidean"), "test_loss"] == pytest.approx(loss, rel=1e-5)


def test_the_pooled_losses_are_the_scenarios_losses_averaged_over_their_problems(study):
    work, _ = study
    losses = pd.read_csv(work / "results" / "mbm" / "losses.csv")
    pooled = pd.read_csv(work / "results" / "mbm" / "pooled.csv").set_index("method")
    n = TINY["mbm"]["pools"]["test"]  # every scenario has as many test problems
    assert (pooled["n_problems"] == n * len(SCENARIOS)).all()
    for method, rows in losses.groupby("method"):
        assert pooled.loc[method, "test_loss"] == pytest.approx(rows["test_loss"].mean(), rel=1e-5)
    assert (pooled["test_loss_lo"] <= pooled["test_loss"] + 1e-9).all()


def test_the_pools_are_the_splits_and_every_library_path_is_free_by_fine_sampling(study):
    """From data.npz alone: the library's paths, densified, touch no obstacle (numpy oracle)."""
    work, _ = study
    model = panda_model()
    bound = model.kernel().axis_bound.max(axis=0)  # per joint: how far any sphere moves per rad
    pools = TINY["mbm"]["pools"]
    for scenario in SCENARIOS:
        d = load(data_of(work, scenario) / "data.npz")
        domain = make_domain(
            {"domain": "panda_mbm", "panda": {"scenario": scenario, "split": TINY["mbm"]["split"]}}
        )
        split = domain.split(TINY["motion"]["seeds"][0])
        np.testing.assert_array_equal(d["test_index"], split["test"][: pools["test"]])
        np.testing.assert_array_equal(d["train_index"], split["train"][: pools["train"]])
        assert set(d["primitive_index"]) <= set(split["library"])
        problems = unpack_problems(
            {k[len("primitive_") :]: v for k, v in d.items() if k.startswith("primitive_")},
            scenario,
        )
        paths = unpack_paths(d["primitive_path_points"], d["primitive_path_offsets"])
        assert len(paths) == len(problems) == pools["library"]
        for problem, path in zip(problems, paths, strict=True):
            np.testing.assert_array_equal(path[[0, -1]], [problem.start, problem.goal])
            for a, b in zip(path[:-1], path[1:], strict=True):
                n = max(2, int(np.ceil(np.abs(b - a) @ bound / GAP)))
                Q = a + np.linspace(0.0, 1.0, n + 1)[:, None] * (b - a)
                assert not collisions_np(model, problem, Q).any(), problem.name


def test_the_manifest_records_every_target_file_as_written(study):
    work, _ = study
    lines = (work / "results" / "mbm" / "manifest.tsv").read_text().splitlines()
    assert lines[0] == "path\tbytes\tsha256"
    rows = [line.split("\t") for line in lines[1:]]
    assert [r[0] for r in rows] == [
        "results/motion/settings.md",
        "results/mbm/table.csv",
        "results/mbm/summary.md",
        "results/mbm/mbm.png",
    ]
    for path, size, digest in rows:
        data = (work / path).read_bytes()
        assert int(size) == len(data) > 0
        assert digest == hashlib.sha256(data).hexdigest()
