"""Semantic checks of the study config, beyond what the JSON schema can say.

The workflow runs these right after schema validation, so a bad config fails before any
job starts, with a message naming the key and what is allowed.
"""

from __future__ import annotations

import inspect


class ConfigError(ValueError):
    """An invalid configuration value (the message names the key)."""


#: Motion sweep parameters taking integers (primsel.motion.sweep uses the same tuple).
MOTION_INTEGER_PARAMS = ("max_rounds", "taper", "merge_gap", "n_trials", "edges_per_problem")


def _allowed_params(learner: str) -> list[str]:
    from primsel.learners import LEARNERS

    sig = inspect.signature(LEARNERS[learner].__init__)
    return [p for p in sig.parameters if p != "self"]


def check_learner_params(learner_params: dict) -> None:
    from primsel.learners import LEARNERS

    for name, params in learner_params.items():
        if name not in LEARNERS:
            raise ConfigError(
                f"learner_params.{name}: unknown learner; allowed: {', '.join(LEARNERS)}"
            )
        allowed = _allowed_params(name)
        for key in params or {}:
            if key not in allowed:
                raise ConfigError(
                    f"learner_params.{name}.{key}: unknown parameter; "
                    f"allowed: {', '.join(allowed) or '(none)'}"
                )


def check_config(config: dict) -> None:
    """Raise :class:`ConfigError` for the first semantic problem found."""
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


def describe_schema_errors(config: dict, schema: dict) -> str:
    """One line per schema violation: the config key, the bad value, what is allowed."""
    import jsonschema

    validator = jsonschema.Draft202012Validator(schema)
    lines = []
    for err in sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.path))):
        key = ".".join(str(p) for p in err.absolute_path) or "(top level)"
        lines.append(f"  {key}: {err.message}")
    return "invalid config (workflow/schemas/config.schema.yaml):\n" + "\n".join(lines)


def check_motion(m: dict) -> None:
    pools, probs = m["pools"], m["problems"]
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
        if param in MOTION_INTEGER_PARAMS and any(float(v) != int(v) for v in values):
            raise ConfigError(f"{key}.values: {param} takes integers, got {values}")
        low = {"n_trials": 1, "edges_per_problem": 1, "length_cap": 1}.get(param, 0)
        if any(v < low for v in values):
            raise ConfigError(f"{key}.values: {param} must be >= {low}, got {values}")
        if param == "edges_per_problem" and max(values) > pools["library"]:
            raise ConfigError(
                f"{key}.values: edges_per_problem must be <= motion.pools.library "
                f"({pools['library']}), got {max(values)}"
            )
