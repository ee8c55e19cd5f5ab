"""Checks of the study config: unknown keys, and what the JSON schema cannot say.

The workflow runs :func:`check_unknown_keys` first (a misspelt required key would
otherwise be reported only as missing), then the schema validation, then
:func:`check_config`, so a bad config fails before any job starts, with a message naming
the key and what is allowed.
"""

from __future__ import annotations

import difflib
import inspect
import re

from primsel.codebase import init_parameters
from primsel.motion.domain import ADAPT_KEYS, DEFAULT_DOMAIN
from primsel.selection.registry import PAPER_LEARNERS, PREDICTORS, entry, selector_class


class ConfigError(ValueError):
    """An invalid configuration value (the message names the key)."""


def unknown(path: str, allowed, what: str = "key") -> str:
    """The message for a name that is not allowed, with the close matches to it.

    Parameters
    ----------
    path : str
        Dotted config path of the name (``"synthetic.seeds"``); its last part is the name.
    allowed : iterable of str
        The names allowed there.
    what : str
        What the name is (``"key"``, ``"parameter"``, ``"learner"``).

    Returns
    -------
    str
        ``"<path>: unknown <what>; did you mean: <matches>?"``, or, when nothing is close,
        ``"<path>: unknown <what>; allowed: <allowed>"``.
    """
    allowed = [str(a) for a in allowed]
    matches = difflib.get_close_matches(path.rsplit(".", 1)[-1], allowed)
    if matches:
        return f"{path}: unknown {what}; did you mean: {', '.join(matches)}?"
    return f"{path}: unknown {what}; allowed: {', '.join(allowed) or '(none)'}"


def _extra_keys(err) -> list[str]:
    """Messages for the keys an ``additionalProperties: false`` schema error is about."""
    allowed = list(err.schema.get("properties", {}))
    patterns = list(err.schema.get("patternProperties", {}))
    prefix = "".join(f"{p}." for p in err.absolute_path)
    return [
        unknown(f"{prefix}{key}", allowed)
        for key in err.instance
        if key not in allowed and not any(re.search(p, str(key)) for p in patterns)
    ]


def unknown_keys(config: dict, schema: dict) -> list[str]:
    """Every key of ``config`` that ``schema`` does not allow, at any depth.

    Each object the schema closes (``additionalProperties: false``, the top level included)
    is checked; inside maps keyed by names the user picks (``synthetic.datasets``,
    ``sweeps``, ...) the entries are checked, not the names.

    Parameters
    ----------
    config : dict
        The study config.
    schema : dict
        The JSON schema (``workflow/schemas/config.schema.yaml``, loaded).

    Returns
    -------
    list of str
        One message per unknown key, sorted: its full dotted path and the close matches
        (see :func:`unknown`); empty when there is none.
    """
    import jsonschema

    errors = jsonschema.Draft202012Validator(schema).iter_errors(config)
    return sorted(
        msg
        for err in errors
        if err.validator == "additionalProperties" and err.validator_value is False
        for msg in _extra_keys(err)
    )


def check_unknown_keys(config: dict, schema: dict) -> None:
    """Raise :class:`ConfigError` listing every unknown key (see :func:`unknown_keys`).

    Parameters
    ----------
    config : dict
        The study config.
    schema : dict
        The JSON schema, loaded.
    """
    found = unknown_keys(config, schema)
    if found:
        raise ConfigError("\n".join(found))


def constructor_params(name: str) -> list[str]:
    """The constructor parameters of registered selector ``name``.

    Parameters
    ----------
    name : str
        A name of :data:`primsel.selection.registry.SELECTORS`.

    Returns
    -------
    list of str
        The parameter names of the class's ``__init__``, in order.
    """
    e = entry(name)
    params = init_parameters(e.module, e.cls)  # from the source: no learner is imported
    if params is None:
        sig = inspect.signature(selector_class(name).__init__)
        params = [p for p in sig.parameters if p != "self"]
    return params


def check_selector_params(key: str, name: str, params: dict | None) -> None:
    """Raise :class:`ConfigError` for a parameter selector ``name`` does not take.

    Parameters
    ----------
    key : str
        Dotted config path of the parameters (``"learner_params.lmnn_global"``).
    name : str
        The selector's registry name.
    params : dict or None
        The configured constructor parameters.
    """
    allowed = constructor_params(name)
    for param in params or {}:
        if param not in allowed:
            raise ConfigError(unknown(f"{key}.{param}", allowed, "parameter"))


def check_learner_params(learner_params: dict) -> None:
    """Raise :class:`ConfigError` for an unknown learner or learner parameter.

    Parameters
    ----------
    learner_params : dict
        ``learner_params`` of the config: learner or predictor name -> constructor parameters.
    """
    allowed = (*PAPER_LEARNERS, *PREDICTORS)
    for name, params in learner_params.items():
        if name not in allowed:
            raise ConfigError(unknown(f"learner_params.{name}", allowed, "learner"))
        check_selector_params(f"learner_params.{name}", name, params)


def check_config(config: dict) -> None:
    """Raise :class:`ConfigError` for the first semantic problem found.

    Parameters
    ----------
    config : dict
        The study config, already valid against the schema.
    """
    check_learner_params(config.get("learner_params", {}))
    for name, sweep in (config.get("sweeps") or {}).items():
        if name == "library_size":
            raise ConfigError(
                "sweeps.library_size: the name is taken by the motion library-size scaling "
                "(motion.scaling, results/sweeps/library_size/); rename the sweep"
            )
        datasets = set((config.get("synthetic") or {}).get("datasets", {}))
        if sweep["dataset"] not in datasets:
            raise ConfigError(
                f"sweeps.{name}.dataset: unknown dataset {sweep['dataset']!r}; defined in "
                f"synthetic.datasets: {', '.join(sorted(datasets))}"
            )
    motion = config.get("motion")
    if motion:
        check_motion(motion)
        check_motion_sweeps(config.get("motion_sweeps") or {}, motion, config.get("sweeps") or {})
    if config.get("difficulty") and motion:
        check_difficulty(config["difficulty"], motion)
    if config.get("mbm"):
        check_mbm(config["mbm"])
    syn = config.get("synthetic")
    if syn:
        defined = set(syn["datasets"])
        for table, names in syn["tables"].items():
            for name in names:
                if name not in defined:
                    raise ConfigError(
                        f"synthetic.tables.{table}: unknown dataset {name!r}; "
                        f"defined in synthetic.datasets: {', '.join(sorted(defined))}"
                    )


def check_mbm(mbm: dict) -> None:
    """Raise :class:`ConfigError` for MotionBenchMaker settings the study cannot run.

    Every scenario's split must leave test problems, and the pools must fit its parts: the
    library candidates within the library part, the training and test pools within theirs.

    Parameters
    ----------
    mbm : dict
        The ``mbm`` section, valid against the schema.
    """
    from primsel.motion.panda.splits import part_sizes

    check_planning(mbm["planning"], "mbm.planning")
    _check_equal_length_planners(mbm["online"]["equal_length_planners"], "mbm.online")
    split, pools = mbm["split"], mbm["pools"]
    if mbm["online"]["n_problems"] > pools["test"]:
        raise ConfigError(
            f"mbm.online.n_problems ({mbm['online']['n_problems']}) exceeds mbm.pools.test "
            f"({pools['test']})"
        )
    if pools["library"] > pools["library_candidates"]:
        raise ConfigError(
            f"mbm.pools.library ({pools['library']}) exceeds mbm.pools.library_candidates "
            f"({pools['library_candidates']})"
        )
    if mbm["edges_per_problem"] > pools["library"]:
        raise ConfigError(
            f"mbm.edges_per_problem ({mbm['edges_per_problem']}) exceeds mbm.pools.library "
            f"({pools['library']})"
        )
    for scenario in mbm["scenarios"]:
        try:
            parts = part_sizes(scenario, split["library"], split["train"])
        except ValueError as err:
            raise ConfigError(f"mbm.split: {err}") from None
        for pool, part in (("library_candidates", "library"), ("train", "train"), ("test", "test")):
            if pools[pool] > parts[part]:
                raise ConfigError(
                    f"mbm.pools.{pool} ({pools[pool]}) exceeds the {part} part of {scenario} "
                    f"({parts[part]} problems by mbm.split)"
                )


def check_difficulty(difficulty: dict, motion: dict) -> None:
    """Raise :class:`ConfigError` for a difficulty level the study cannot run.

    Parameters
    ----------
    difficulty : dict
        The ``difficulty`` section, valid against the schema.
    motion : dict
        The ``motion`` section (the levels take its domain, radii, adaptation and planning).
    """
    if motion.get("domain", "planar_arm") != "planar_arm":
        raise ConfigError(
            f"difficulty: the levels are planar arms; motion.domain is {motion['domain']!r}"
        )
    pools = difficulty["pools"]
    if pools["library_candidates"] < pools["library"]:
        raise ConfigError(
            f"difficulty.pools.library_candidates ({pools['library_candidates']}) must be at "
            f"least difficulty.pools.library ({pools['library']})"
        )
    _check_equal_length_planners(difficulty["online"]["equal_length_planners"])
    for name, level in difficulty["levels"].items():
        if level.get("library_candidates", pools["library"]) < pools["library"]:
            raise ConfigError(
                f"difficulty.levels.{name}.library_candidates ({level['library_candidates']}) "
                f"must be at least difficulty.pools.library ({pools['library']})"
            )
        if level["min_obstacles"] > level["max_obstacles"]:
            raise ConfigError(
                f"difficulty.levels.{name}: min_obstacles {level['min_obstacles']} exceeds "
                f"max_obstacles {level['max_obstacles']}"
            )
        lo = level.get("min_radius", motion["problems"]["min_radius"])
        hi = level.get("max_radius", motion["problems"]["max_radius"])
        if lo > hi:
            raise ConfigError(f"difficulty.levels.{name}: min_radius {lo} exceeds max_radius {hi}")
        if level.get("main_study"):
            _check_main_study_level(name, level, motion)


def _check_equal_length_planners(planners: list, section: str = "difficulty.online") -> None:
    """PRM* (the picture's line) and only planners the installed OMPL wheel has."""
    from primsel.motion.planning import available_planners

    key = f"{section}.equal_length_planners"
    if "prmstar" not in planners:
        raise ConfigError(f"{key} must include prmstar (the picture's line), got {planners}")
    missing = [name for name in planners if name not in available_planners()]
    if missing:
        raise ConfigError(
            f"{key}: the installed ompl wheel has no {', '.join(missing)} "
            f"(available: {', '.join(available_planners())})"
        )


def _check_main_study_level(name: str, level: dict, motion: dict) -> None:
    """A ``main_study`` level must be the main study's domain and take its pools."""
    from primsel.difficulty.levels import level_motion, same_domain

    if "library_candidates" in level:
        raise ConfigError(
            f"difficulty.levels.{name}: main_study takes the main study's pools "
            "(motion.pools); drop library_candidates"
        )
    if not same_domain(motion, level_motion(motion, level)):
        raise ConfigError(
            f"difficulty.levels.{name}.main_study: the level's arm or obstacles (n_links, "
            "min_obstacles, max_obstacles, radii, clutter) differ from the main study's "
            "(motion.arm, motion.problems)"
        )


def describe_schema_errors(config: dict, schema: dict) -> str:
    """One line per schema violation: the config key, the bad value, what is allowed.

    Parameters
    ----------
    config : dict
        The study config.
    schema : dict
        The JSON schema, loaded.

    Returns
    -------
    str
        A heading and one indented line per violation (unknown keys as in
        :func:`unknown_keys`).
    """
    import jsonschema

    validator = jsonschema.Draft202012Validator(schema)
    lines = []
    for err in sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.path))):
        if err.validator == "additionalProperties" and err.validator_value is False:
            lines.extend(f"  {msg}" for msg in _extra_keys(err))
            continue
        key = ".".join(str(p) for p in err.absolute_path) or "(top level)"
        lines.append(f"  {key}: {err.message}")
    return "invalid config (workflow/schemas/config.schema.yaml):\n" + "\n".join(lines)


def check_planning(planning: dict, key: str) -> None:
    """Raise :class:`ConfigError` for a planner and termination that do not go together.

    Parameters
    ----------
    planning : dict
        A ``planning`` section, valid against the schema.
    key : str
        Its place in the config, for the message (e.g. ``"mbm.planning"``).
    """
    planner, termination = planning.get("planner", "prmstar"), planning["termination"]
    if planner == "rrtconnect" and termination not in ("time", "checks"):
        raise ConfigError(
            f"{key}.termination: rrtconnect stops at its first solution; use checks "
            f"(n_checks motion checks its cap) or time (time_limit_s), not {termination!r}"
        )
    if termination == "checks" and planner != "rrtconnect":
        raise ConfigError(f"{key}.termination: checks caps rrtconnect; set {key}.planner")
    if termination == "checks" and "n_checks" not in planning:
        raise ConfigError(f"{key}.n_checks: termination checks needs its cap")


def check_motion(m: dict) -> None:
    """Raise :class:`ConfigError` for inconsistent ``motion`` settings.

    Parameters
    ----------
    m : dict
        The ``motion`` section, already valid against the schema.
    """
    check_planning(m["planning"], "motion.planning")
    pools, probs = m["pools"], m["problems"]
    for name, params in (m.get("baselines") or {}).items():
        check_selector_params(f"motion.baselines.{name}", name, params)
    if pools["library_candidates"] < pools["library"]:
        raise ConfigError(
            f"motion.pools.library_candidates ({pools['library_candidates']}) must be >= "
            f"motion.pools.library ({pools['library']})"
        )
    sizes = m.get("scaling", {}).get("sizes", [])
    if sizes and max(sizes) > pools["library_candidates"]:
        raise ConfigError(
            f"motion.scaling.sizes: {max(sizes)} is larger than the pool of "
            f"motion.pools.library_candidates ({pools['library_candidates']})"
        )
    online = m.get("online")
    if online and online["n_problems"] > pools["test"]:
        raise ConfigError(
            f"motion.online.n_problems ({online['n_problems']}) must be <= "
            f"motion.pools.test ({pools['test']})"
        )
    if m["edges_per_problem"] > pools["library"]:
        raise ConfigError(
            f"motion.edges_per_problem ({m['edges_per_problem']}) must be <= "
            f"motion.pools.library ({pools['library']})"
        )
    if m["topk_max"] > pools["library"]:
        raise ConfigError(
            f"motion.topk_max ({m['topk_max']}) must be <= motion.pools.library "
            f"({pools['library']})"
        )
    if probs["min_obstacles"] > probs["max_obstacles"]:
        raise ConfigError("motion.problems.min_obstacles must be <= motion.problems.max_obstacles")
    if probs["min_radius"] > probs["max_radius"]:
        raise ConfigError("motion.problems.min_radius must be <= motion.problems.max_radius")
    if not 0 <= m["figure2"]["problem"] < pools["library"]:
        raise ConfigError(
            f"motion.figure2.problem must be a library index in [0, {pools['library']})"
        )


def check_motion_sweeps(sweeps: dict, motion: dict, synthetic_sweeps: dict) -> None:
    """Raise :class:`ConfigError` for a motion sweep the study cannot run.

    Parameters
    ----------
    sweeps : dict
        ``motion_sweeps`` of the config: sweep name -> sweep.
    motion : dict
        The ``motion`` section.
    synthetic_sweeps : dict
        ``sweeps`` of the config (the names are shared with it).
    """
    # imported here: the sweep's own module owns the tuple, and the validator stays out of
    # the pipeline's imports (a job's code inputs)
    from primsel.sweeps.adaptation import INTEGER_PARAMS

    pools = motion["pools"]
    for name, sweep in sweeps.items():
        key = f"motion_sweeps.{name}"
        if name in synthetic_sweeps or name == "library_size":
            raise ConfigError(
                f"{key}: the name is taken (by sweeps.{name} or the library-size scaling); "
                "sweep names share results/sweeps/"
            )
        for split in ("train", "test"):
            if sweep[f"n_{split}"] > pools[split]:
                raise ConfigError(
                    f"{key}.n_{split} ({sweep[f'n_{split}']}) must be <= motion.pools.{split} "
                    f"({pools[split]})"
                )
        param, values = sweep["param"], sweep["values"]
        domain = motion.get("domain", DEFAULT_DOMAIN)
        if param in set().union(*ADAPT_KEYS.values()) - set(ADAPT_KEYS[domain]):
            raise ConfigError(
                f"{key}.param: motion.domain {domain} does not read motion.adapt.{param} "
                f"(every cell would have the same costs); its adaptation reads "
                f"{', '.join(ADAPT_KEYS[domain])}"
            )
        if param in INTEGER_PARAMS and any(float(v) != int(v) for v in values):
            raise ConfigError(f"{key}.values: {param} takes integers, got {values}")
        low = {"n_trials": 1, "edges_per_problem": 1, "length_cap": 1}.get(param, 0)
        if any(v < low for v in values):
            raise ConfigError(f"{key}.values: {param} must be >= {low}, got {values}")
        if param == "edges_per_problem" and max(values) > pools["library"]:
            raise ConfigError(
                f"{key}.values: edges_per_problem must be <= motion.pools.library "
                f"({pools['library']}), got {max(values)}"
            )
