"""The motion settings resolved from the config: which stages settings share, by their keys."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml

from primsel.study_settings import KEY_LENGTH, resolve, settings_markdown, stage_key

REPO = Path(__file__).resolve().parents[1]
TINY = yaml.safe_load((REPO / "tests" / "data" / "tiny_config.yaml").read_text())
SHIPPED = yaml.safe_load((REPO / "config.yaml").read_text())
UPSTREAM = ("problems", "plan", "library")


def _tiny(**difficulty_levels):
    """The tiny config with difficulty levels (the difficulty study's pools: the main
    study's candidates, fewer training and test problems)."""
    cfg = copy.deepcopy(TINY)
    pools = cfg["motion"]["pools"]
    cfg["difficulty"] = {
        "levels": difficulty_levels,
        "pools": {
            "library": pools["library"],
            "library_candidates": pools["library_candidates"],
            "train": 6,
            "test": 6,
        },
        "n_trials": 5,
    }
    return cfg


def _level(cfg, n_links=4, **keys):
    problems = cfg["motion"]["problems"]
    obstacles = {k: problems[k] for k in ("min_obstacles", "max_obstacles")}
    return {"n_links": n_links, **obstacles, **keys}


def test_a_key_is_a_digest_of_the_content_in_any_key_order():
    a = stage_key("costs", {"adapt": {"sigma_deg": 5.0, "taper": 20}, "n_trials": 10})
    b = stage_key("costs", {"n_trials": 10, "adapt": {"taper": 20, "sigma_deg": 5.0}})
    assert a == b and len(a) == KEY_LENGTH and int(a, 16) >= 0
    assert a != stage_key("data", {"adapt": {"sigma_deg": 5.0, "taper": 20}, "n_trials": 10})
    assert a != stage_key("costs", {"adapt": {"sigma_deg": 5.0, "taper": 20}, "n_trials": 11})


def test_the_same_config_resolves_to_the_same_keys_and_shard_counts_do_not_count():
    first = resolve(TINY)["settings"]
    assert resolve(copy.deepcopy(TINY))["settings"] == first
    resharded = copy.deepcopy(TINY)
    resharded["motion"]["adapt"]["shards"] = 5
    resharded["motion"]["planning"]["shards"] = 3
    assert resolve(resharded)["settings"] == first


def test_an_adaptation_change_changes_the_costs_but_not_the_problems_or_the_library():
    changed = copy.deepcopy(TINY)
    changed["motion"]["adapt"]["sigma_deg"] = 7.5
    a = resolve(TINY)["settings"]["motion/seed0"]
    b = resolve(changed)["settings"]["motion/seed0"]
    assert all(a[stage] == b[stage] for stage in UPSTREAM)
    assert a["train"] != b["train"] and set(a["test"]).isdisjoint(b["test"])
    assert a["data"] != b["data"]


def test_a_planning_change_changes_the_plan_and_everything_after_it():
    changed = copy.deepcopy(TINY)
    changed["motion"]["planning"]["n_vertices"] = 500
    a = resolve(TINY)["settings"]["motion/seed0"]
    b = resolve(changed)["settings"]["motion/seed0"]
    assert a["problems"] == b["problems"]
    assert all(a[s] != b[s] for s in ("plan", "library", "train", "data"))


def test_each_seed_is_a_setting_of_its_own():
    cfg = copy.deepcopy(TINY)
    cfg["motion"]["seeds"] = [0, 1]
    s = resolve(cfg)["settings"]
    assert s["motion/seed0"]["seed"] == 0 and s["motion/seed1"]["seed"] == 1
    assert all(s["motion/seed0"][st] != s["motion/seed1"][st] for st in (*UPSTREAM, "data"))


def test_a_budget_cell_shares_the_problems_and_library_and_the_studys_own_value_its_costs():
    r = resolve(TINY)
    s, costs = r["settings"], r["stages"]["costs"]
    main = s["motion/seed0"]
    sweep = TINY["motion_sweeps"]["adapt_budget"]
    other = s["sweeps/adapt_budget/max_rounds~5"]
    own = s[f"sweeps/adapt_budget/max_rounds~{TINY['motion']['adapt']['max_rounds']}"]
    for cell in (other, own):
        assert all(cell[stage] == main[stage] for stage in UPSTREAM)
    assert other["train"] != main["train"] and other["test"] != main["test"]
    assert costs[other["train"]]["adapt"]["max_rounds"] == 5
    # the cell at the study's value: the study's costs, its own data (fewer problems)
    assert own["train"] == main["train"] and own["test"] == main["test"]
    assert own["data"] != main["data"]
    data = r["stages"]["data"][own["data"]]
    assert (data["n_train"], data["n_test"]) == (sweep["n_train"], sweep["n_test"])
    # a cost stage computes for the most problems a setting of it keeps
    pools = TINY["motion"]["pools"]
    assert costs[main["train"]]["n_problems"] == pools["train"]
    assert costs[main["test"][0]]["n_problems"] == pools["test"]
    assert costs[other["train"]]["n_problems"] == sweep["n_train"]
    assert costs[other["test"][0]]["n_problems"] == sweep["n_test"]


def test_an_edges_cell_shares_the_studys_test_costs():
    cfg = copy.deepcopy(TINY)
    cfg["motion_sweeps"] = {
        "edges": {"param": "edges_per_problem", "values": [2], "n_train": 6, "n_test": 4}
        | {"learners": ["euclidean"]}
    }
    s = resolve(cfg)["settings"]
    cell, main = s["sweeps/edges/edges_per_problem~2"], s["motion/seed0"]
    assert cell["test"] == main["test"] and cell["train"] != main["train"]


def test_library_sizes_take_prefixes_of_the_pool_and_share_the_main_test_columns():
    cfg = copy.deepcopy(TINY)
    main_size = cfg["motion"]["pools"]["library"]  # 5
    cfg["motion"]["scaling"]["sizes"] = [4, 5, 7]
    r = resolve(cfg)
    s, costs = r["settings"], r["stages"]["costs"]
    main = s["motion/seed0"]
    small, same, large = (s[f"sweeps/library_size/size~{n}"] for n in (4, 5, 7))
    assert same == {**main, "group": "library_size/size~5"}  # the main study itself
    for cell in (small, large):
        assert all(cell[stage] == main[stage] for stage in UPSTREAM)
        assert cell["train"] != main["train"] and cell["data"] != main["data"]
    assert costs[small["train"]]["n_library"] == 4 and costs[large["train"]]["n_library"] == 7
    assert small["test"] == main["test"]  # the main columns, the size's first 4 kept
    assert large["test"][0] == main["test"][0] and len(large["test"]) == 2
    block = costs[large["test"][1]]
    assert (block["first_test_primitive"], block["n_library"]) == (main_size, 7)
    data = r["stages"]["data"]
    assert data[small["data"]]["library_size"] == 4 and data[main["data"]]["library_size"] is None


def test_a_level_of_the_main_studys_arm_and_candidates_shares_its_planning_only():
    cfg = _tiny(planned=_level(TINY))
    s = resolve(cfg)["settings"]
    level, main = s["difficulty/planned"], s["motion/seed0"]
    assert level["plan"] == main["plan"]
    # its own training and test pools, library size of the pool and trials per pair
    assert level["problems"] != main["problems"] and level["library"] != main["library"]
    assert level["train"] != main["train"] and level["data"] != main["data"]


@pytest.mark.parametrize(
    "change",
    [
        {"n_links": 5},
        {"clutter": 0.2},
        {"max_obstacles": 9},
        {"library_candidates": 17},
    ],
    ids=lambda c: next(iter(c)),
)
def test_a_level_plans_its_own_on_another_arm_obstacles_or_candidates(change):
    s = resolve(_tiny(other={**_level(TINY), **change}))["settings"]
    assert s["difficulty/other"]["plan"] != s["motion/seed0"]["plan"]


def test_the_four_link_level_plans_its_own_when_the_studys_arm_is_not_the_papers():
    cfg = _tiny(planned=_level(TINY))
    cfg["motion"]["arm"]["start"] = [0.0, 0.0, 0.0, 0.0]
    s = resolve(cfg)["settings"]
    assert s["difficulty/planned"]["plan"] != s["motion/seed0"]["plan"]


def test_a_main_study_level_is_the_main_studys_first_seed():
    s = resolve(_tiny(paper={**_level(TINY), "main_study": True}))["settings"]
    level, main = s["difficulty/paper"], s["motion/seed0"]
    assert {k: v for k, v in level.items() if k != "group"} == {
        k: v for k, v in main.items() if k != "group"
    }


def test_the_shipped_paper_level_is_the_main_study_and_the_long_arms_plan_their_own():
    s = resolve(SHIPPED)["settings"]
    main = s["motion/seed0"]
    assert s["difficulty/paper"]["data"] == main["data"]
    for name in ("links7", "links10"):
        assert all(s[f"difficulty/{name}"][st] != main[st] for st in (*UPSTREAM, "data"))


def test_a_shared_stage_keeps_the_parameters_of_the_first_setting():
    r = resolve(_tiny(paper={**_level(TINY), "main_study": True}))
    key = r["settings"]["difficulty/paper"]["problems"]
    # the main study's own spelling of its arm, not the level's n-link rule
    assert r["stages"]["problems"][key]["domain"]["arm"] == TINY["motion"]["arm"]
    assert r["stages"]["data"][r["settings"]["motion/seed0"]["data"]]["group"] == "motion"


def test_the_index_lists_every_setting_with_its_folders():
    settings = resolve(TINY)["settings"]
    md = settings_markdown(settings)
    rows = [line for line in md.splitlines() if line.startswith("| ") and "---" not in line]
    assert len(rows) == 1 + len(settings)
    for name, keys in settings.items():
        row = next(r for r in rows if r.startswith(f"| {name} |"))
        assert keys["data"] in row and keys["plan"] in row
