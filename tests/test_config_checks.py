"""The config checks without Snakemake: unknown keys, parameter names, the learner registry."""

import copy
from pathlib import Path

import jsonschema
import pytest
import yaml

from primsel.config_checks import (
    ConfigError,
    check_config,
    check_learner_params,
    check_unknown_keys,
    describe_schema_errors,
    unknown_keys,
)
from primsel.report.tables import LEARNER_LABELS
from primsel.selection import registry

REPO = Path(__file__).resolve().parents[1]
SCHEMA = yaml.safe_load((REPO / "workflow" / "schemas" / "config.schema.yaml").read_text())
TINY = yaml.safe_load((REPO / "tests" / "data" / "tiny_config.yaml").read_text())
FULL = yaml.safe_load((REPO / "config.yaml").read_text())


def tiny():
    return copy.deepcopy(TINY)


@pytest.mark.parametrize("config", [TINY, FULL], ids=["tiny", "full"])
def test_the_shipped_configs_have_no_unknown_key(config):
    assert unknown_keys(config, SCHEMA) == []


def test_a_misspelt_top_level_key_names_the_close_match():
    cfg = tiny()
    cfg["synthetc"] = {"seeds": [1]}
    assert unknown_keys(cfg, SCHEMA) == ["synthetc: unknown key; did you mean: synthetic?"]


def test_close_matches_come_closest_first():
    cfg = tiny()
    cfg["motion_sweep"] = {}
    assert unknown_keys(cfg, SCHEMA) == [
        "motion_sweep: unknown key; did you mean: motion_sweeps, motion?"
    ]


@pytest.mark.parametrize(
    "where, key, expected",
    [
        (("motion", "pools"), "libary", "motion.pools.libary: unknown key; did you mean: library?"),
        (("near_far",), "epss", "near_far.epss: unknown key; did you mean: eps?"),
        (
            ("synthetic", "datasets", "basic"),
            "alpah",
            "synthetic.datasets.basic.alpah: unknown key; did you mean: alpha?",
        ),
        (("sweeps", "eps"), "learner", "sweeps.eps.learner: unknown key; did you mean: learners?"),
        (
            ("motion_sweeps", "adapt_budget"),
            "n_tests",
            "motion_sweeps.adapt_budget.n_tests: unknown key; did you mean: n_test?",
        ),
    ],
)
def test_a_misspelt_nested_key_names_its_full_path_and_close_matches(where, key, expected):
    cfg = tiny()
    node = cfg
    for part in where:
        node = node[part]
    node[key] = 1
    assert unknown_keys(cfg, SCHEMA) == [expected]


def test_without_a_close_match_the_allowed_keys_are_listed():
    cfg = tiny()
    cfg["near_far"]["zzz"] = 1
    assert unknown_keys(cfg, SCHEMA) == ["near_far.zzz: unknown key; allowed: eps"]


def test_names_the_user_picks_are_not_unknown_keys():
    cfg = tiny()
    cfg["synthetic"]["datasets"]["my_set"] = dict(cfg["synthetic"]["datasets"]["basic"])
    cfg["sweeps"]["another_sweep"] = dict(cfg["sweeps"]["eps"])
    assert unknown_keys(cfg, SCHEMA) == []


def test_every_unknown_key_is_reported_at_once():
    cfg = tiny()
    cfg["figure_1"] = {}
    cfg["motion"]["adapt"]["sigma"] = 3
    with pytest.raises(ConfigError) as err:
        check_unknown_keys(cfg, SCHEMA)
    assert str(err.value).splitlines() == [
        "figure_1: unknown key; did you mean: figure1?",
        "motion.adapt.sigma: unknown key; did you mean: sigma_deg?",
    ]


def test_schema_error_messages_describe_unknown_keys_the_same_way():
    cfg = tiny()
    cfg["synthetc"] = {}
    cfg["near_far"]["eps"] = -1
    lines = describe_schema_errors(cfg, SCHEMA).splitlines()
    assert "  synthetc: unknown key; did you mean: synthetic?" in lines
    assert any(line.startswith("  near_far.eps: -1 ") for line in lines)


def _open_objects(node, path=""):
    """Paths of the object schemas that accept any key (neither closed nor a typed map)."""
    found = []
    if isinstance(node, dict):
        if node.get("type") == "object" and "additionalProperties" not in node:
            found.append(path)
        for key, value in node.items():
            found += _open_objects(value, f"{path}/{key}")
    return found


def test_the_schema_closes_every_object_but_the_selector_parameters():
    """The only open objects are constructor parameters, which check_config checks by name."""
    assert _open_objects(SCHEMA) == [
        "/properties/learner_params/additionalProperties",
        "/properties/motion/properties/baselines/properties/nca_global",
        "/properties/motion/properties/baselines/properties/lightning",
        "/properties/motion/properties/baselines/properties/fullscan",
    ]
    assert SCHEMA["additionalProperties"] is False


def test_a_misspelt_learner_parameter_names_the_close_match():
    with pytest.raises(ConfigError, match=r"^learner_params\.lmnn_global\.muu: unknown "):
        check_learner_params({"lmnn_global": {"muu": 0.3}})
    with pytest.raises(ConfigError, match=r"did you mean: mu\?$"):
        check_learner_params({"lmnn_global": {"muu": 0.3}})


@pytest.mark.parametrize(
    "name, param, match",
    [
        ("lightning", "n_candidate", r"motion\.baselines\.lightning\.n_candidate: .*n_candidates"),
        ("nca_global", "max_iters", r"motion\.baselines\.nca_global\.max_iters: .*max_iter"),
        ("fullscan", "resolutoin", r"motion\.baselines\.fullscan\.resolutoin: .*resolution"),
    ],
)
def test_a_misspelt_baseline_parameter_is_rejected(name, param, match):
    cfg = tiny()
    cfg["motion"]["baselines"][name][param] = 1
    with pytest.raises(ConfigError, match=match):
        check_config(cfg)


def test_the_valid_baseline_parameters_pass():
    check_config(tiny())
    check_config(copy.deepcopy(FULL))


# --------------------------------------------------------------------------- learner registry


def test_the_schema_learner_names_are_the_registry_paper_learners_in_order():
    assert SCHEMA["$defs"]["learner_name"]["enum"] == list(registry.PAPER_LEARNERS)


def test_config_checks_take_the_learner_names_from_the_registry():
    with pytest.raises(ConfigError) as err:
        check_learner_params({"zzz": {}})
    fitted = [*registry.PAPER_LEARNERS, *registry.PREDICTORS]
    assert str(err.value).split("allowed: ")[1].split(", ") == fitted
    outside = [n for n in registry.SELECTORS if n not in fitted]
    assert outside  # nca_global and the collision-count selectors are fitted elsewhere
    for name in outside:
        with pytest.raises(ConfigError, match=rf"^learner_params\.{name}: unknown learner"):
            check_learner_params({name: {}})
    for name in fitted:
        check_learner_params({name: {}})


def test_the_schema_predictor_names_are_the_registry_predictors():
    assert SCHEMA["$defs"]["predictor_name"]["enum"] == list(registry.PREDICTORS)
    assert SCHEMA["$defs"]["selector_name"]["enum"] == [
        *registry.PAPER_LEARNERS,
        *registry.PREDICTORS,
    ]
    assert SCHEMA["properties"]["predictors"]["default"] == list(registry.PREDICTORS)


def test_the_table_labels_are_the_registry_labels():
    assert list(LEARNER_LABELS) == list(registry.PAPER_LEARNERS)
    assert LEARNER_LABELS == {n: registry.SELECTORS[n].label for n in registry.PAPER_LEARNERS}
    assert LEARNER_LABELS["kissme_global"] == "KISSME global"


@pytest.mark.parametrize(
    ("change", "match"),
    [
        (lambda d, m: d["levels"]["links7"].update(min_obstacles=13), "links7: min_obstacles 13"),
        (lambda d, m: d["levels"]["paper"].update(min_radius=0.3), "paper: min_radius 0.3"),
        (lambda d, m: d["pools"].update(library_candidates=50), "library_candidates \\(50\\)"),
        (
            lambda d, m: d["levels"]["links10"].update(library_candidates=99),
            "links10.library_candidates \\(99\\)",
        ),
        (
            lambda d, m: d["levels"]["paper"].update(max_obstacles=9),
            "paper.main_study: the level's arm or obstacles",
        ),
        (lambda d, m: d["levels"]["paper"].update(n_links=5), "paper.main_study"),
        (
            lambda d, m: d["levels"]["paper"].update(library_candidates=330),
            "paper: main_study takes the main study's pools",
        ),
        (lambda d, m: m.update(domain="point_disc"), "motion.domain is 'point_disc'"),
        (
            lambda d, m: d["online"].update(equal_length_planners=["bitstar"]),
            "equal_length_planners must include prmstar",
        ),
        (
            lambda d, m: d["online"].update(equal_length_planners=["prmstar", "aitstar"]),
            "the installed ompl wheel has no aitstar",
        ),
    ],
)
def test_a_difficulty_level_the_study_cannot_run_is_named(change, match):
    cfg = copy.deepcopy(FULL)
    change(cfg["difficulty"], cfg["motion"])
    with pytest.raises(ConfigError, match=match):
        check_config(cfg)


def test_the_shipped_difficulty_levels_pass_and_validate_against_the_schema():
    check_config(copy.deepcopy(FULL))
    assert not unknown_keys(FULL, SCHEMA)
    assert set(FULL["difficulty"]["levels"]) >= {"paper"}


@pytest.mark.parametrize(
    ("change", "match"),
    [
        (lambda b: b["split"].update(library=60, train=40), "mbm.split: split sizes library=60"),
        (lambda b: b["pools"].update(test=30), "mbm.pools.test \\(30\\) exceeds .* table_pick"),
        (lambda b: b["pools"].update(library_candidates=41), "mbm.pools.library_candidates"),
        (lambda b: b["pools"].update(train=31), "mbm.pools.train \\(31\\)"),
        (lambda b: b["pools"].update(library=30), "mbm.pools.library \\(30\\) exceeds"),
        (lambda b: b.update(edges_per_problem=13), "mbm.edges_per_problem \\(13\\)"),
        (
            lambda b: b["planning"].update(termination="vertices"),
            "mbm.planning.termination: rrtconnect stops at its first solution",
        ),
        (lambda b: b["planning"].pop("n_checks"), "mbm.planning.n_checks: termination checks"),
        (lambda b: b["planning"].pop("planner"), "checks caps rrtconnect; set mbm.planning"),
        (lambda b: b["online"].update(n_problems=30), "mbm.online.n_problems \\(30\\)"),
        (
            lambda b: b["online"].update(equal_length_planners=["bitstar"]),
            "mbm.online.equal_length_planners must include prmstar",
        ),
    ],
)
def test_motionbenchmaker_pools_that_do_not_fit_the_split_are_named(change, match):
    cfg = copy.deepcopy(FULL)
    change(cfg["mbm"])
    with pytest.raises(ConfigError, match=match):
        check_config(cfg)


def test_the_test_pool_fits_a_scenario_without_invalid_problems():
    cfg = copy.deepcopy(FULL)
    cfg["mbm"]["scenarios"] = ["box", "cage"]
    cfg["mbm"]["pools"]["test"] = 30  # 100 valid problems: 40 / 30 / 30
    check_config(cfg)
    jsonschema.validate(cfg, SCHEMA)


# --------------------------------------------------------------------------- bad configs


def merged(base: dict, override: dict) -> dict:
    """``base`` updated by ``override``, nested keys merged (as Snakemake's --configfile)."""
    out = copy.deepcopy(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merged(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


@pytest.mark.parametrize(
    "override", sorted((REPO / "workflow" / "resources").glob("*.yaml")), ids=lambda p: p.name
)
def test_every_shipped_configfile_passes_the_checks(override):
    cfg = merged(FULL, yaml.safe_load(override.read_text()))
    jsonschema.validate(cfg, SCHEMA)
    assert not unknown_keys(cfg, SCHEMA)
    check_config(cfg)


def workflow_error(cfg: dict) -> str | None:
    """The message the workflow stops with, by its checks in common.smk's order: unknown
    keys, the schema, then :func:`check_config`; None if the config passes them all."""
    found = unknown_keys(cfg, SCHEMA)
    if found:
        return "\n".join(f"invalid config: {line}" for line in found)
    if list(jsonschema.Draft202012Validator(SCHEMA).iter_errors(cfg)):
        return describe_schema_errors(cfg, SCHEMA)
    try:
        check_config(cfg)
    except ConfigError as err:
        return f"invalid config: {err}"
    return None


def test_the_tiny_config_passes_every_check():
    assert workflow_error(tiny()) is None


@pytest.mark.parametrize(
    "override, message",
    [
        ({"synthetc": {"seeds": [1]}}, "synthetc: unknown key; did you mean: synthetic?"),
        (
            {"motion": {"pools": {"libary": 3}}},
            "motion.pools.libary: unknown key; did you mean: library?",
        ),
        (
            {"synthetic": {"datasets": {"basic": {"noise_dim": 2}}}},
            "synthetic.datasets.basic.noise_dim: unknown key; did you mean: noise_dims?",
        ),
        (
            {"sweeps": {"eps": {"learner": ["random"]}}},
            "sweeps.eps.learner: unknown key; did you mean: learners?",
        ),
        (
            {"motion": {"baselines": {"lightning": {"n_candidate": 4}}}},
            "motion.baselines.lightning.n_candidate: unknown parameter; "
            "did you mean: n_candidates?",
        ),
    ],
    ids=["top-level", "section", "dataset-entry", "sweep-entry", "baseline-parameter"],
)
def test_a_misspelt_key_in_an_override_is_named_with_its_close_match(override, message):
    assert f"invalid config: {message}" in workflow_error(merged(TINY, override))


@pytest.mark.parametrize(
    "mutate, key",
    [
        (lambda c: c["synthetic"].update(n_primitives=-3), "n_primitives"),
        (lambda c: c["synthetic"].update(seeds="zero"), "seeds"),
        (lambda c: c["near_far"].update(eps=-0.1), "eps"),
        (lambda c: c["synthetic"]["datasets"]["basic"].update(alpha=0), "alpha"),
        (lambda c: c["synthetic"]["datasets"]["basic"].update(n_train=0), "n_train"),
        (lambda c: c.update(learners=["random", "lmnn"]), "learners"),
        (lambda c: c["synthetic"]["tables"].update(table1_synthetic=["basic", "nosiy"]), "nosiy"),
        (lambda c: c["learner_params"]["lmnn_global"].update(mu_typo=1), "mu_typo"),
        (lambda c: c["synthetic"]["datasets"]["basic"].update(n_test=0), "n_test"),
        (lambda c: c["motion"]["pools"].update(library=50), "library_candidates"),
        (lambda c: c["motion"]["planning"].update(time_limit_s=0), "time_limit_s"),
        (lambda c: c["motion"].update(edges_per_problem=9), "edges_per_problem"),
        (lambda c: c["motion"]["adapt"].update(n_trials=0), "n_trials"),
        (lambda c: c["sweeps"]["eps"].update(param="epsilon"), "param"),
        (lambda c: c["sweeps"]["eps"].update(values="0.1,0.2"), "values"),
        (lambda c: c["motion"]["scaling"].update(sizes=[3, 40]), "motion.scaling.sizes"),
        (lambda c: c["motion"]["online"].update(n_problems=0), "n_problems"),
        (lambda c: c["motion"]["online"].update(n_problems=50), "motion.online.n_problems"),
        (lambda c: c["motion_sweeps"]["adapt_budget"].update(param="budget"), "param"),
        (lambda c: c["motion_sweeps"]["adapt_budget"].update(n_test=99), "n_test"),
        (lambda c: c["motion_sweeps"]["adapt_budget"].update(values=[2.5]), "integers"),
        (lambda c: c["motion_sweeps"].update(eps=c["motion_sweeps"]["adapt_budget"]), "taken"),
    ],
)
def test_an_invalid_value_is_named_by_its_key(mutate, key):
    cfg = tiny()
    mutate(cfg)
    error = workflow_error(cfg)
    assert error is not None and key in error
