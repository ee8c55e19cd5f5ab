"""Every setting of the motion study, resolved from the config and named by content keys.

The motion study runs in several settings: the main study's seeds, each difficulty level,
each cell of an adaptation sweep (``motion_sweeps``), each library size
(``motion.scaling``) and each MotionBenchMaker scenario (``mbm``). Each is resolved here
into the parameters its jobs read, stage by stage, and every stage gets a key derived from
what its outputs depend on:

``problems``
    the domain (robot and problem distribution), the pool sizes and the seed;
``plan``
    the robot and problem distribution, the number of library candidates, the seed, the
    planning settings and the check resolution (the planning reads only the candidates,
    so settings that differ in their training or test pools share it);
``library``
    the planning, the pool size (the first solved distinct candidates), the library size
    and ``distinct_paths``;
``costs``
    one split of adaptation costs: the problems, the library's pool, the primitives
    (training: the first K with ``edges_per_problem`` edges per problem; test: a block of
    columns), the adaptation settings and the trials per pair;
``data``
    the problems, the library prefix of K primitives, the cost stages and how many leading
    training and test problems the data keeps.

Two settings that resolve to the same parameters of a stage get the same key, so the
workflow (which maps keys to paths, ``results/motion/{stage}/{key}/``) builds that stage
once and reuses it: a budget-sweep cell shares the main study's problems and library, a
library size shares its planning and its test columns, a difficulty level with the main
study's arm and candidates shares its planning, a level or a library size that resolves
to the main study is the main study.

Two properties of the pipeline make a shared stage exact. Problems, pairs and trials are
keyed by (seed, pool, problem id, primitive id, trial) (:func:`primsel.motion.costs.cost_pairs`),
so the first n problems of a larger pool are the problems of a pool of n, and a cost
computed for more problems or columns is the cost of the pair wherever it is computed.
Shard counts and the number of problems a cost stage computes are therefore not part of
the keys: a cost stage computes for the most leading problems any of its settings keeps
(``n_problems``), and each setting's data keeps its own first ones.

Domains compare by value (``repr`` of the frozen domain dataclass, every compared field
spelt out): a difficulty level whose arm is the main study's by the n-link rule is the main
study's domain.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping

from primsel.difficulty.levels import is_main_study, level_motion
from primsel.motion.domain import domain_config, make_domain
from primsel.sweeps.adaptation import motion_cell_setup

#: The stages of a setting, in pipeline order.
STAGES = ("problems", "plan", "library", "costs", "data")

#: Characters of a stage key (hex digits of a SHA-256).
KEY_LENGTH = 12


def stage_key(stage: str, identity: Mapping) -> str:
    """The key of a stage: a digest of its name and what its outputs depend on.

    Parameters
    ----------
    stage : str
        One of :data:`STAGES`.
    identity : mapping
        JSON-ready parameters the stage's outputs depend on.

    Returns
    -------
    str
        :data:`KEY_LENGTH` hex digits, the same for equal identities in any key order.
    """
    text = json.dumps([stage, identity], sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:KEY_LENGTH]


def domain_identity(cfg: Mapping) -> str:
    """The value of the domain a (``motion`` or :func:`domain_config`) section builds."""
    return repr(make_domain(cfg))


def _adapt(motion: Mapping) -> dict:
    """``motion.adapt`` without its execution keys (shards) and ``n_trials``."""
    return {k: v for k, v in motion["adapt"].items() if k not in ("shards", "n_trials")}


def study_pool_size(motion: Mapping) -> int:
    """Primitives the main study plans into its pool: its library and every scaling size."""
    return max([motion["pools"]["library"], *motion.get("scaling", {}).get("sizes", [])])


def _raw_setting(
    motion: Mapping,
    *,
    seed: int,
    pools: Mapping,
    n_pool: int,
    distinct_paths: bool,
    n_library: int | None = None,
    adapt: Mapping | None = None,
    n_trials: int | None = None,
    edges_per_problem: int | None = None,
    n_train: int | None = None,
    n_test: int | None = None,
    group: str,
) -> dict:
    """What one setting computes with, before the stages are keyed."""
    return {
        "motion": motion,
        "seed": int(seed),
        "pools": {k: int(pools[k]) for k in ("library_candidates", "train", "test")},
        "library": int(pools["library"]),
        "n_pool": int(n_pool),
        "distinct_paths": bool(distinct_paths),
        "n_library": int(pools["library"] if n_library is None else n_library),
        "adapt": dict(_adapt(motion) if adapt is None else adapt),
        "n_trials": int(motion["adapt"]["n_trials"] if n_trials is None else n_trials),
        "edges_per_problem": int(
            motion["edges_per_problem"] if edges_per_problem is None else edges_per_problem
        ),
        "n_train": int(pools["train"] if n_train is None else n_train),
        "n_test": int(pools["test"] if n_test is None else n_test),
        "group": group,
    }


def named_settings(config: Mapping, sweep_cells: Mapping | None = None) -> dict[str, dict]:
    """Every motion setting of the config by name, unresolved (see :func:`resolve`).

    Parameters
    ----------
    config : mapping
        The whole config (``motion``, and optionally ``motion_sweeps`` and ``difficulty``).
    sweep_cells : mapping, optional
        Sweep name -> cell name -> value, for the cells of ``motion_sweeps`` (the workflow's
        folder names); None: cells named ``{param}~{value}``.

    Returns
    -------
    dict
        Names ``motion/seed{s}``, ``sweeps/{sweep}/{cell}``, ``sweeps/library_size/size~{s}``,
        ``difficulty/{level}`` and ``mbm/{scenario}``, in this order (the main study first:
        a shared stage takes the parameters of the first setting that has it).
    """
    motion = config["motion"]
    seeds = list(motion["seeds"])
    study = {
        "motion": motion,
        "pools": motion["pools"],
        "n_pool": study_pool_size(motion),
        "distinct_paths": motion["pools"].get("distinct_paths", True),
    }
    out = {f"motion/seed{s}": _raw_setting(**study, seed=s, group="motion") for s in seeds}
    first = seeds[0]
    for name, sweep in (config.get("motion_sweeps") or {}).items():
        cells = (sweep_cells or {}).get(name) or {
            f"{sweep['param']}~{v}": v for v in sweep["values"]
        }
        for cell, value in cells.items():
            adapt, n_trials, edges = motion_cell_setup(
                sweep["param"],
                value,
                _adapt(motion),
                motion["adapt"]["n_trials"],
                motion["edges_per_problem"],
            )
            out[f"sweeps/{name}/{cell}"] = _raw_setting(
                **study,
                seed=first,
                adapt=adapt,
                n_trials=n_trials,
                edges_per_problem=edges,
                n_train=sweep["n_train"],
                n_test=sweep["n_test"],
                group=f"{name}/{cell}",
            )
    for size in motion.get("scaling", {}).get("sizes", []):
        cell = f"library_size/size~{size}"
        out[f"sweeps/{cell}"] = _raw_setting(**study, seed=first, n_library=size, group=cell)
    difficulty = config.get("difficulty") or {}
    for name, level in (difficulty.get("levels") or {}).items():
        lm = level_motion(motion, level)
        if is_main_study(level):  # the main study's pools, library and trials
            own = {**study, "motion": lm}
        else:
            pools = dict(difficulty["pools"])
            pools["library_candidates"] = level.get(
                "library_candidates", pools["library_candidates"]
            )
            own = {"motion": lm, "pools": pools, "n_pool": pools["library"]}
            own.update(distinct_paths=True, n_trials=difficulty["n_trials"])
        out[f"difficulty/{name}"] = _raw_setting(**own, seed=first, group=f"difficulty/{name}")
    mbm = config.get("mbm") or {}
    for scenario in mbm.get("scenarios", []):
        out[f"mbm/{scenario}"] = _raw_setting(
            mbm_motion(motion, mbm, scenario),
            seed=first,
            pools=mbm["pools"],
            n_pool=mbm["pools"]["library"],
            distinct_paths=True,
            group=f"mbm/{scenario}",
        )
    return out


def mbm_motion(motion: Mapping, mbm: Mapping, scenario: str) -> dict:
    """The ``motion`` section of a MotionBenchMaker scenario's setting.

    Parameters
    ----------
    motion : mapping
        The main study's ``motion`` section (what the scenario does not set).
    mbm : mapping
        The ``mbm`` section.
    scenario : str
        One of ``mbm.scenarios``.

    Returns
    -------
    dict
        ``motion`` with the panda_mbm domain of the scenario (split and feature grid), and
        the ``mbm`` pools, planning, adaptation and edges per problem.
    """
    return {
        **motion,
        "domain": "panda_mbm",
        "panda": {"scenario": scenario, "split": dict(mbm["split"]), "grid": dict(mbm["grid"])},
        "pools": dict(mbm["pools"]),
        "planning": dict(mbm["planning"]),
        "adapt": dict(mbm["adapt"]),
        "edges_per_problem": int(mbm["edges_per_problem"]),
    }


def _test_blocks(raw: Mapping[str, dict], keys: Mapping[str, dict]) -> dict[str, list]:
    """The test-cost column blocks of each setting.

    The settings that share problems, pool and adaptation share their test costs: the
    columns of the first one's library, then once the columns beyond it up to the largest
    library among them. A setting takes the blocks that begin below its library size.
    """
    groups: dict[tuple, list[str]] = {}
    for name, s in raw.items():
        group = (keys[name]["problems"], keys[name]["library"], json.dumps(s["adapt"]))
        groups.setdefault((*group, s["n_trials"]), []).append(name)
    out = {}
    for names in groups.values():
        edges = sorted({0, raw[names[0]]["n_library"], max(raw[n]["n_library"] for n in names)})
        blocks = list(zip(edges[:-1], edges[1:], strict=True))
        for name in names:
            out[name] = [(a, b) for a, b in blocks if a < raw[name]["n_library"]]
    return out


def resolve(config: Mapping, sweep_cells: Mapping | None = None) -> dict:
    """Every motion setting of the config, resolved into stages named by their keys.

    Parameters
    ----------
    config : mapping
        The whole config (validated).
    sweep_cells : mapping, optional
        As in :func:`named_settings`.

    Returns
    -------
    dict
        ``settings``: setting name -> ``{"seed", "group", "problems", "plan", "library",
        "train", "test", "data"}`` (stage keys; ``test`` a list of cost keys);
        ``stages``: stage -> key -> the parameters its jobs read (for a stage shared by
        several settings, those of the first).
    """
    raw = named_settings(config, sweep_cells)
    stages: dict[str, dict[str, dict]] = {stage: {} for stage in STAGES}
    keys: dict[str, dict] = {}

    def add(stage, identity, spec):
        key = stage_key(stage, identity)
        stages[stage].setdefault(key, spec)
        return key

    for name, s in raw.items():
        m = s["motion"]
        world = domain_identity(domain_config(m))
        robot = domain_config(m, problems=False)
        resolution = m["adapt"]["resolution"]
        k = {"seed": s["seed"], "group": s["group"]}
        k["problems"] = add(
            "problems",
            {"domain": world, "pools": s["pools"], "seed": s["seed"]},
            {"domain": domain_config(m), "pools": s["pools"], "seed": s["seed"]},
        )
        planning = {key: v for key, v in m["planning"].items() if key != "shards"}
        k["plan"] = add(
            "plan",
            {"domain": world, "candidates": s["pools"]["library_candidates"]}
            | {"seed": s["seed"], "planning": planning, "resolution": resolution},
            {"problems": k["problems"], "domain": robot, "planning": planning}
            | {"resolution": resolution, "seed": s["seed"], "n_shards": m["planning"]["shards"]},
        )
        library = {"n_library": s["library"], "n_pool": s["n_pool"]}
        library["distinct_paths"] = s["distinct_paths"]
        k["library"] = add(
            "library",
            {"plan": k["plan"], **library, "resolution": resolution},
            {"problems": stages["plan"][k["plan"]]["problems"], "plan": k["plan"], **library}
            | {"domain": robot, "resolution": resolution, "n_shards": m["planning"]["shards"]},
        )
        keys[name] = k
    blocks = _test_blocks(raw, keys)
    needed: dict[str, dict] = {}  # cost key -> the most leading problems a setting keeps
    for name, s in raw.items():
        m, k = s["motion"], keys[name]
        common = {"problems": k["problems"], "library": k["library"], "adapt": s["adapt"]}
        common["n_trials"] = s["n_trials"]
        spec = {**common, "domain": domain_config(m, problems=False), "seed": s["seed"]}
        spec["n_shards"] = m["adapt"]["shards"]
        cuts = {"n_library": s["n_library"], "edges_per_problem": s["edges_per_problem"]}
        k["train"] = add(
            "costs",
            {**common, "split": "train", **cuts},
            {**spec, "split": "train", **cuts, "first_test_primitive": 0},
        )
        needed[k["train"]] = max(needed.get(k["train"], 0), s["n_train"])
        k["test"] = []
        for first, last in blocks[name]:
            cols = {"n_library": last, "first_test_primitive": first}
            key = add(
                "costs",
                {**common, "split": "test", **cols},
                {**spec, "split": "test", **cols, "edges_per_problem": s["edges_per_problem"]},
            )
            needed[key] = max(needed.get(key, 0), s["n_test"])
            k["test"].append(key)
        keep = {"n_library": s["n_library"], "n_train": s["n_train"], "n_test": s["n_test"]}
        k["data"] = add(
            "data",
            {"problems": k["problems"], "library": k["library"], "train": k["train"]}
            | {"test": k["test"], **keep},
            {"problems": k["problems"], "library": k["library"], "train": k["train"]}
            | {"test": k["test"], **keep, "seed": s["seed"], "group": s["group"]}
            | {"domain": domain_config(m, problems=False)}
            # a library cut from the pool other than the planned one states its size
            | {"library_size": None if s["n_library"] == s["library"] else s["n_library"]},
        )
    for key, n in needed.items():
        stages["costs"][key]["n_problems"] = n
    return {"settings": keys, "stages": stages}


def settings_markdown(settings: Mapping[str, Mapping]) -> str:
    """The index of the motion settings: which stage keys (folders) each named setting reads.

    Parameters
    ----------
    settings : mapping
        ``resolve(config)["settings"]``.

    Returns
    -------
    str
        A Markdown table, one row per setting in resolution order; a stage's files are
        ``results/motion/{stage}/{key}/`` (the test costs: one folder per column block).
    """
    lines = [
        "# Motion settings",
        "",
        "Each named setting of the motion study and the stage folders it reads, "
        "`results/motion/{stage}/{key}/` (primsel.study_settings). Settings that "
        "resolve to the same stage share its folder.",
        "",
        "| setting | seed | problems | plan | library | costs (train) | costs (test) | data |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, k in settings.items():
        cells = [k["problems"], k["plan"], k["library"], k["train"], " ".join(k["test"])]
        lines.append(f"| {name} | {k['seed']} | " + " | ".join([*cells, k["data"]]) + " |")
    return "\n".join(lines) + "\n"


__all__ = [
    "KEY_LENGTH",
    "STAGES",
    "domain_identity",
    "named_settings",
    "resolve",
    "settings_markdown",
    "stage_key",
    "study_pool_size",
]
