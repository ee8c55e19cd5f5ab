"""The difficulty study (`snakemake difficulty`): levels of n-link arms, apart from the default.

A tiny study of three levels: the main study itself, the paper's 4-link arm by the n-link rule
at the difficulty study's own pools, and a 5-link arm among cluttered discs.
"""

import copy
import hashlib
import json
import shutil

import numpy as np
import pandas as pd
import pytest
import yaml

from workflow.utils import (
    REPO,
    motion_dir,
    motion_settings,
    planned_jobs,
    run_snakemake,
    small_config,
    write_config,
)

# built once, on the small reference run (conftest.py): by the worker that builds that
pytestmark = [pytest.mark.workflow, pytest.mark.xdist_group("small_build")]

TINY = yaml.safe_load((REPO / "tests" / "data" / "tiny_config.yaml").read_text())


def load(path):
    with np.load(path) as z:
        return {k: z[k] for k in z.files}


@pytest.fixture(scope="session")
def study(small_reference, tmp_path_factory):
    """The difficulty study, built in a copy of the small reference run with the levels and a
    second predictor added (the main study's files are the reference's, not built again)."""
    reference, _ = small_reference
    cfg = small_config(copy.deepcopy(TINY))
    cfg["predictors"] = ["constant", "cost_pairwise"]
    cfg["learner_params"]["cost_pairwise"] = TINY["learner_params"]["cost_pairwise"]
    pools, problems = cfg["motion"]["pools"], cfg["motion"]["problems"]
    cfg["difficulty"] = {
        "levels": {
            # the main study itself: only its online comparison runs
            "paper": {
                "n_links": 4,
                "min_obstacles": problems["min_obstacles"],
                "max_obstacles": problems["max_obstacles"],
                "main_study": True,
            },
            # the main study's arm (by the n-link rule) and obstacles at the level's pools
            "planned": {
                "n_links": 4,
                "min_obstacles": problems["min_obstacles"],
                "max_obstacles": problems["max_obstacles"],
            },
            "links5": {"n_links": 5, "min_obstacles": 3, "max_obstacles": 6, "clutter": 0.5},
        },
        # the planned level plans the main study's candidates into a library of its size
        "pools": {
            "library": pools["library"],
            "library_candidates": pools["library_candidates"],
            "train": 6,
            "test": 6,
        },
        "n_trials": 5,
        "online": {
            "n_problems": 2,
            "plan_time_s": 0.1,
            "rrtconnect_cap_s": 1.0,
            "cost_cap_s": 0.3,
            "equal_length_planners": ["prmstar", "bitstar"],
        },
    }
    work = tmp_path_factory.mktemp("difficulty") / "work"
    shutil.copytree(reference, work, symlinks=True)  # file times kept: nothing is stale
    write_config(work, cfg)
    default_jobs = planned_jobs(work)
    run_snakemake(work, "difficulty")
    return work, cfg, default_jobs


def test_the_default_target_builds_nothing_of_the_difficulty_study(study):
    _, _, default_jobs = study
    assert default_jobs and not [r for r, _ in default_jobs if r.startswith("difficulty")]
    # nor a level's motion stages: the default builds the main study's and its sweeps' only
    work, _, _ = study
    levels = {n: s for n, s in motion_settings(work).items() if n.startswith("difficulty/")}
    others = [s for n, s in motion_settings(work).items() if not n.startswith("difficulty/")]
    own = {s["data"] for s in levels.values()} - {s["data"] for s in others}
    assert own and not [w for _, w in default_jobs if any(k in w for k in own)]


def test_the_four_link_level_draws_and_plans_the_main_studys_arrays(study):
    work, _, _ = study
    main = load(motion_dir(work, stage="problems") / "problems.npz")
    level = load(motion_dir(work, "difficulty/planned", "problems") / "problems.npz")
    for split in ("library", "train", "test"):
        n = level[f"{split}_X"].shape[0]
        for key in ("X", "centres", "radii", "counts"):
            np.testing.assert_array_equal(level[f"{split}_{key}"], main[f"{split}_{key}"][:n])
    main_lib = load(motion_dir(work, stage="library") / "library.npz")
    level_lib = load(motion_dir(work, "difficulty/planned", "library") / "library.npz")
    for key in ("candidate_ids", "X", "path_points", "path_offsets"):
        np.testing.assert_array_equal(level_lib[key], main_lib[key])


def test_the_four_link_level_takes_the_main_studys_planning_shards(study):
    work, cfg, _ = study
    # planning ran twice, for the main study's arm and candidates and for links5, not for
    # the planned level; the planned level's library read the main study's shards
    planned = work / "results" / "benchmarks" / "motion" / "plan"
    assert len([p for p in planned.iterdir() if list(p.glob("shard*.tsv"))]) == 2
    main, level = motion_dir(work, stage="plan"), motion_dir(work, "difficulty/planned", "plan")
    assert main == level and (planned / main.name).is_dir()
    assert (planned / motion_dir(work, "difficulty/links5", "plan").name).is_dir()
    n = cfg["motion"]["planning"]["shards"]
    assert sorted(p.name for p in main.glob("shard*.npz")) == [f"shard{i}.npz" for i in range(n)]


def test_the_main_study_level_is_the_main_studys_first_seed(study):
    work, cfg, _ = study
    res = work / "results"
    # nothing of the motion study is rebuilt for it: it reads the main study's stages
    settings = motion_settings(work)
    paper, main = settings["difficulty/paper"], settings["motion/seed0"]
    assert {k: v for k, v in paper.items() if k != "group"} == {
        k: v for k, v in main.items() if k != "group"
    }
    # every level's own folder holds only its online comparison
    for name in cfg["difficulty"]["levels"]:
        assert sorted(p.name for p in (res / "difficulty" / name / "seed0").iterdir()) == [
            "online.npz",
            "online_methods.csv",
            "online_roles.json",
            "online_speedups.csv",
            "planners.json",
        ]
    # one data stage per distinct level: the main study's and the other two
    keys = {settings[f"difficulty/{name}"]["data"] for name in cfg["difficulty"]["levels"]}
    assert len(keys) == 3 and main["data"] in keys
    for key in keys:
        assert (res / "motion" / "data" / key / "data.npz").exists()
    losses = pd.read_csv(res / "difficulty" / "losses.csv")
    paper = losses[losses["level"] == "paper"].set_index("method")
    assert paper["main_study"].all() and not losses[losses["level"] != "paper"]["main_study"].any()
    main = pd.read_csv(motion_dir(work) / "table3_baselines.csv").set_index("method")
    np.testing.assert_array_equal(paper.loc[main.index, "test_loss"], main["test_loss"])
    roles = json.loads((res / "difficulty" / "paper" / "seed0" / "online_roles.json").read_text())
    learned = [m for m in cfg["learners"] if m not in ("random", "euclidean")]
    assert main.loc[roles["metric"], "test_loss"] == main.loc[learned, "test_loss"].min()
    summary = (res / "difficulty" / "summary.md").read_text()
    assert "Level `paper` is the main study itself" in summary


def test_the_longer_arm_has_its_own_dimension_and_clutter(study):
    work, cfg, _ = study
    lib = load(motion_dir(work, "difficulty/links5", "library") / "library.npz")
    assert lib["path_points"].shape[1] == 5
    assert lib["X"].shape[0] == cfg["difficulty"]["pools"]["library"]
    data = load(motion_dir(work, "difficulty/links5") / "data.npz")
    assert data["test_cost"].shape == (6, cfg["difficulty"]["pools"]["library"])
    assert np.isfinite(data["test_cost"]).all()
    # rates in steps of 1 / n_trials
    steps = data["test_cost"] * cfg["difficulty"]["n_trials"]
    np.testing.assert_allclose(steps, np.round(steps), atol=1e-12)


def test_every_level_compares_the_pipelines_with_the_planners(study):
    work, cfg, _ = study
    table = pd.read_csv(work / "results" / "difficulty" / "table.csv")
    assert list(dict.fromkeys(table["level"])) == ["paper", "planned", "links5"]
    for _, sub in table.groupby("level"):
        methods = set(sub["method"])
        assert {"rrtconnect", "prmstar", "prmstar_equal_length", "bitstar_equal_length"} <= methods
        pipelines = sub[sub["fallback"].isin(["prmstar", "rrtconnect"])]
        assert len(pipelines) == 6
        assert set(pipelines["role"]) == {"metric", "predictor", "fullscan"}
        races = sub[sub["fallback"] == "race"]
        assert set(races["role"]) == {"metric", "predictor", "constant", "fullscan"}
        assert races["library_win_share"].between(0.0, 1.0).all()
        assert (sub["mean_s_lo"] <= sub["mean_s"]).all() and (
            sub["mean_s"] <= sub["mean_s_hi"]
        ).all()
        assert sub["success"].between(0.0, 1.0).all()
    assert (work / "results" / "difficulty" / "difficulty.png").stat().st_size > 10_000


def test_the_crossovers_follow_the_speedup_intervals(study):
    work, _, _ = study
    d = work / "results" / "difficulty"
    speedups = pd.read_csv(d / "speedups.csv")
    cross = pd.read_csv(d / "crossovers.csv")
    summary = (d / "summary.md").read_text()
    for r in cross.to_dict("records"):
        row = speedups[
            (speedups["level"] == r["level"])
            & (speedups["comparison"] == "first_solution")
            & (speedups["problems"] == "any_solved")
            & (speedups["method"] == f"{r['selector']}+rrtconnect")
        ].iloc[0]
        assert r["beats_rrtconnect"] == (row["speedup_lo"] > 1.0)
        assert (
            f"{row['speedup']:.2f}x [{row['speedup_lo']:.2f}, {row['speedup_hi']:.2f}]" in summary
        )
    if not cross["beats_rrtconnect"].any():
        assert "At no level does the best learned metric beat RRTConnect" in summary


def test_the_race_verdicts_are_recomputed_from_the_saved_runs(study):
    """Each level's races against RRTConnect alone from its online.npz: over the problems
    some run solved, the ratio of means, the ratio of medians, the library's share, and the
    verdict at the margin in race.csv and in the summary."""
    work, cfg, _ = study
    d = work / "results" / "difficulty"
    verdicts = pd.read_csv(d / "race.csv")
    summary = (d / "summary.md").read_text()
    margin = cfg["motion"]["online"]["race"]["margin"]
    for level in cfg["difficulty"]["levels"]:
        (folder,) = (d / level).glob("seed*")
        with np.load(folder / "online.npz") as z:
            runs = {}
            for key in z.files:
                name, _, array = key.rpartition("/")
                runs.setdefault(name, {})[array] = z[key]
        solved = np.any([r["success"] for r in runs.values()], axis=0)
        t_r = runs["rrtconnect"]["total_s"][solved]
        mine = verdicts[verdicts["level"] == level].set_index("method")
        assert set(mine.index) == {n for n in runs if n.endswith("+race")}
        for name, row in mine.iterrows():
            t_m = runs[name]["total_s"][solved]
            assert row["n_left_out"] == (~solved).sum()
            assert row["speedup"] == pytest.approx(t_r.mean() / t_m.mean(), rel=1e-5)
            assert row["median_speedup"] == pytest.approx(np.median(t_r) / np.median(t_m), rel=1e-5)
            won = runs[name]["library_won"][solved]
            assert row["library_win_share"] == pytest.approx(won.mean(), rel=1e-5)
            assert bool(row["beats_at_margin"]) == (row["speedup_lo"] > margin)
        assert f"**{level}**:" in summary


def test_both_optimal_planners_are_compared_at_equal_length(study):
    work, _, _ = study
    speedups = pd.read_csv(work / "results" / "difficulty" / "speedups.csv")
    equal = speedups[speedups["comparison"] == "equal_length"]
    for _, sub in equal.groupby("level"):
        assert set(sub["reference"]) == {"prmstar", "bitstar"}
        both = sub.dropna(subset=["speedup_lo", "speedup_hi"])
        assert (both["speedup_lo"] <= both["speedup_hi"]).all()


def test_the_manifest_records_every_target_file_as_written(study):
    work, _, _ = study
    lines = (work / "results" / "difficulty" / "manifest.tsv").read_text().splitlines()
    assert lines[0] == "path\tbytes\tsha256"
    rows = [line.split("\t") for line in lines[1:]]
    assert {r[0] for r in rows} >= {"results/difficulty/summary.md", "results/difficulty/table.csv"}
    for path, size, digest in rows:
        data = (work / path).read_bytes()
        assert int(size) == len(data) > 0
        assert digest == hashlib.sha256(data).hexdigest()
