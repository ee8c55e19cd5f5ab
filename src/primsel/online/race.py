"""Racing the library against planning from scratch (not from the paper).

Lightning (Berenson et al. 2012) and Thunder (Coleman et al. 2015) run their retrieve-and-
repair side and a planner from scratch at once, on two threads, and take the first answer.
:func:`race` runs any number of such sides: each is a callable ``side(stop) -> answer or
None`` on its own thread; the first side to return an answer (not None) wins, ``stop()``
turns True for every other side, and the race returns when all sides have returned. A side
must only return a certified answer and should poll ``stop`` where it can; the sides here
poll it inside RRTConnect (:func:`primsel.motion.planning.plan` with ``stop``) and between
the library's attempts, so a stopped side returns within one adaptation trial or one
planner iteration.

:func:`run_race` races, per problem:

* **the library side**: the selector ranks the library (its k best primitives, nearest
  first: :func:`make_rank_fn`), then tries them in order until one yields a certified
  path: the paper's perturbation adaptation (``adapt``, one trial at the study's budget),
  the repair of :mod:`primsel.online.repair` (``repair``), or the repair of the adapted
  path when the adaptation fails (``adapt_then_repair``);
* **the scratch side**: RRTConnect from the problem's start to its goal, seeded as the
  from-scratch baseline (:func:`primsel.online.planners.plan_seed`), capped in time.

By default the scratch side runs in a :class:`~primsel.online.scratch.ScratchWorker`, a
child process started once per call, and the library side in the calling thread: two
threads of one interpreter share its lock for the planners' Python callbacks and do not
run in parallel (``benchmarks/bench_race.py``; ``docs/online.md``, "The race").
``scratch_in="thread"`` runs the scratch side on a second thread through :func:`race`
instead, with a short switch interval (:data:`SWITCH_INTERVAL_S`), to measure that.

Times are wall clock from before the scratch side is asked (the thread started, or the
request sent to the worker) until both sides have returned: selection, checks, the
request and reply, thread start and stop are all inside. Which side wins depends on the
machine's timing, so the winner and the path are measurements, not reproducible numbers.
"""

from __future__ import annotations

import math
import sys
import threading
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from primsel.motion.planning import path_length, plan
from primsel.online.planners import check_problems, plan_seed, warm_adaptation
from primsel.online.repair import REPAIR_MODES, repair_path
from primsel.online.scratch import NOBODY, SCRATCH, ScratchWorker

#: The sides of :func:`run_race`, in the order of their codes in ``winner`` (0: neither).
SIDES = ("library", "scratch")

#: Where :func:`run_race` runs the scratch side: a child process (the default; its own
#: interpreter and core) or a second thread of this one (the issue's literal reading,
#: kept to measure what the shared interpreter lock costs).
SCRATCH_IN = ("process", "thread")

#: The interpreter's thread switch interval during a race (s; Python's default is 5 ms).
#: Both sides run Python between their compiled calls, so a side waiting for the
#: interpreter lock waits up to one interval each time: ``benchmarks/bench_race.py``
#: measures the scratch side's slowdown beside a busy library side at both settings.
SWITCH_INTERVAL_S = 0.0005


@dataclass(frozen=True)
class RaceOutcome:
    """Outcome of :func:`race`.

    ``winner`` is the name of the first side that answered (None when none did), ``answer``
    its answer, ``first_s`` the time from the start to that answer (the total when none),
    ``total_s`` the time until every side had returned, ``side_s`` each side's own run time.
    """

    winner: str | None
    answer: Any
    first_s: float
    total_s: float
    side_s: dict[str, float] = field(default_factory=dict)


def race(sides: Mapping[str, Callable[[Callable[[], bool]], Any]]) -> RaceOutcome:
    """Run every side on its own thread; the first answer wins and stops the others.

    Parameters
    ----------
    sides : mapping
        Name -> ``side(stop) -> answer or None``; ``stop() -> bool`` turns True once any
        side has answered.

    Returns
    -------
    RaceOutcome

    Raises
    ------
    ValueError
        For no side.
    BaseException
        The first exception a side raised (after every side has returned).
    """
    if not sides:
        raise ValueError("a race needs at least one side")
    stopped = threading.Event()
    lock = threading.Lock()
    first: dict[str, Any] = {}
    side_s: dict[str, float] = {}
    errors: list[BaseException] = []

    def run(name: str, side: Callable) -> None:
        t = time.perf_counter()
        try:
            answer = side(stopped.is_set)
        except BaseException as exc:  # re-raised in the caller's thread
            answer = None
            errors.append(exc)
            stopped.set()
        now = time.perf_counter()
        side_s[name] = now - t
        if answer is not None:
            with lock:
                if "name" not in first:
                    first.update(name=name, answer=answer, t=now)
                    stopped.set()

    previous = sys.getswitchinterval()
    sys.setswitchinterval(SWITCH_INTERVAL_S)
    try:
        t0 = time.perf_counter()
        threads = [
            threading.Thread(target=run, args=(name, side), name=f"race-{name}", daemon=True)
            for name, side in sides.items()
        ]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        t_end = time.perf_counter()
    finally:
        sys.setswitchinterval(previous)
    if errors:
        raise errors[0]
    if "name" not in first:
        return RaceOutcome(None, None, t_end - t0, t_end - t0, side_s)
    return RaceOutcome(first["name"], first["answer"], first["t"] - t0, t_end - t0, side_s)


def race_worker(library: Callable[[Callable[[], bool]], Any], worker, i: int, seed: int):
    """Race ``library(stop)`` on this thread against ``worker`` planning problem ``i``.

    Parameters
    ----------
    library : callable
        ``library(stop) -> answer or None``, as a side of :func:`race`.
    worker : ScratchWorker
        Holds the problem as its ``i``-th.
    i : int
        The problem's index in the worker.
    seed : int
        RRTConnect's seed (:func:`~primsel.online.planners.plan_seed`).

    Returns
    -------
    RaceOutcome
        Sides ``"library"`` and ``"scratch"``; the scratch side's answer is
        ``(-1, path, False)``, as :func:`run_race`'s scratch side returns it. ``side_s``
        holds the library side's time and the worker's own time for the problem.
    """
    t0 = time.monotonic()
    worker.start(i, seed)
    answer = library(lambda: worker.winner() != NOBODY)
    library_s = time.monotonic() - t0
    library_won = answer is not None and worker.claim()
    reply = worker.result()
    total_s = time.monotonic() - t0
    side_s = {"library": library_s, "scratch": reply.own_s}
    if library_won:
        return RaceOutcome("library", answer, worker.first_time() - t0, total_s, side_s)
    if worker.winner() == SCRATCH:
        won = (-1, reply.path, False)
        return RaceOutcome("scratch", won, worker.first_time() - t0, total_s, side_s)
    return RaceOutcome(None, None, total_s, total_s, side_s)


def make_rank_fn(
    selector,
    *,
    X=None,
    paths: Sequence[np.ndarray] | None = None,
    problems: Sequence | None = None,
    domain=None,
    query_ids=None,
) -> Callable[[int, int], np.ndarray]:
    """A ``rank(i, k) -> (<= k,) primitive indices, best first`` callable.

    Parameters
    ----------
    selector : selector
        A :class:`~primsel.selection.base.PrimitiveSelector` (``select_topk`` on one
        query) or a collision-count selector (``prepare(..., ranked=True)``: candidates by
        increasing invalid-state count).
    X : (n, d) array, optional
        The problems' features (feature-space selectors).
    paths, problems, domain, query_ids
        The library, the problems, the robot and their ids (collision-count selectors).

    Returns
    -------
    callable
        ``rank(i, k)`` for problem ``i``.
    """
    if hasattr(selector, "prepare") and hasattr(selector, "select_problems"):
        if paths is None or problems is None or domain is None:
            raise ValueError("a collision-count selector needs paths, problems and the domain")
        query = selector.prepare(paths, problems, domain, query_ids, ranked=True)

        def rank_cc(i: int, k: int) -> np.ndarray:
            return query(i)[0][:k]

        return rank_cc
    if hasattr(selector, "select_topk"):
        if X is None:
            raise ValueError("a feature-space selector needs the features X")
        X = np.asarray(X, dtype=np.float64)

        def rank_feat(i: int, k: int) -> np.ndarray:
            return selector.select_topk(X[i : i + 1], k)[0]

        return rank_feat
    raise TypeError(f"{type(selector).__name__} cannot rank the library")


def _check_race_args(mode: str, top_k: int, cap_s: float, scratch_in: str) -> None:
    if scratch_in not in SCRATCH_IN:
        raise ValueError(f"scratch_in must be one of {SCRATCH_IN}, got {scratch_in!r}")
    if mode not in REPAIR_MODES:
        raise ValueError(f"mode must be one of {REPAIR_MODES}, got {mode!r}")
    if isinstance(top_k, bool) or not isinstance(top_k, (int, np.integer)) or top_k < 1:
        raise ValueError(f"top_k must be an integer >= 1, got {top_k!r}")
    if not cap_s > 0:
        raise ValueError(f"rrtconnect_cap_s must be positive, got {cap_s}")


def run_race(
    selector,
    problems: Sequence,
    problem_ids=None,
    X=None,
    paths: Sequence[np.ndarray] | None = None,
    domain=None,
    *,
    adapt_params=None,
    mode: str = "adapt_then_repair",
    top_k: int = 3,
    rrtconnect_cap_s: float = 10.0,
    seed: int = 0,
    stream: str = "online",
    trial: int = 0,
    warmup: bool = True,
    scratch: bool = True,
    scratch_in: str = "process",
    return_paths: bool = False,
    progress: Callable[[int, dict], None] | None = None,
) -> dict[str, np.ndarray]:
    """Race the library side against RRTConnect from scratch on every problem.

    Parameters
    ----------
    selector : selector
        Ranks the library (:func:`make_rank_fn`).
    problems : sequence of n problems
        The online problems (of ``domain``).
    problem_ids : (n,) int array, optional
        Their stable ids (keys of the adaptation, repair and planner seeds; default 0..n-1).
    X : (n, d) array, optional
        Their features (feature-space selectors).
    paths : sequence of (m_j, state_dim) arrays
        The library's paths.
    domain : MotionDomain
        The robot.
    adapt_params : object, optional
        The adaptation's settings (``domain.adapt_params``); None: the domain's defaults.
    mode : {"adapt", "repair", "adapt_then_repair"}
        How the library side turns a primitive into a path (module docstring).
    top_k : int
        Primitives the library side tries, best first.
    rrtconnect_cap_s : float
        The cap of RRTConnect from scratch and of the library side (its repairs get what
        is left of it).
    seed : int
        The run's seed.
    stream, trial
        The adaptation trial's random stream and index (as :func:`run_online`).
    warmup : bool
        Run one untimed race on ``domain.empty_problem()`` first (compiled checks, OMPL,
        threads).
    scratch : bool
        Race against RRTConnect (False: the library side alone, on one thread, timed the
        same way; for measuring it).
    progress : callable, optional
        ``progress(done, out)`` after each problem (untimed).

    Returns
    -------
    dict of (n,) arrays
        ``problem_id``, ``total_s`` (start of the threads to both joined), ``first_s`` (to
        the winning answer), ``winner`` (0 neither, 1 library, 2 scratch),
        ``library_won``, ``success``, ``path_length`` (NaN without a path), ``library_s``
        and ``scratch_s`` (each side's own time), ``attempts`` (primitives the library side
        began), ``selected`` (the primitive of the library's answer, -1 without one),
        ``repaired`` (that answer came from a repair), ``fallback_ran`` (True: the scratch
        side ran, as the pipeline's fallback column).
    """
    _check_race_args(mode, top_k, rrtconnect_cap_s, scratch_in)
    if domain is None:
        raise TypeError("run_race needs the motion domain")
    if paths is None or isinstance(paths, np.ndarray) or len(paths) == 0:
        raise ValueError("paths must be a non-empty sequence of library waypoint paths")
    problems, ids = check_problems(problems, problem_ids)
    paths = list(paths)
    if adapt_params is None:
        adapt_params = domain.adapt_params()
    res = adapt_params.resolution
    rank = make_rank_fn(selector, X=X, paths=paths, problems=problems, domain=domain, query_ids=ids)
    k = int(top_k)

    def library_side(i: int, problem, problem_id: int, note: dict) -> Callable:
        def side(stop: Callable[[], bool]):
            # the library side gives up at the scratch side's cap, so a race never runs
            # longer than planning from scratch alone may
            t_end = time.perf_counter() + rrtconnect_cap_s

            def halt() -> bool:
                return stop() or time.perf_counter() >= t_end

            for j in rank(i, k):
                if halt():
                    return None
                j = int(j)
                note["attempts"] += 1
                base = paths[j]
                if mode != "repair":
                    ok, adapted, _, _ = domain.adapt_once(
                        base,
                        problem,
                        seed=seed,
                        stream=stream,
                        problem_id=problem_id,
                        primitive_id=j,
                        trial=trial,
                        params=adapt_params,
                    )
                    if ok and domain.path_is_valid(adapted, problem, res):
                        return j, adapted, False
                    base = adapted
                if mode != "adapt":
                    if halt():
                        return None
                    r = repair_path(
                        base,
                        problem,
                        domain,
                        seed=seed,
                        problem_id=problem_id,
                        resolution=res,
                        time_limit_s=max(t_end - time.perf_counter(), 1e-3),
                        stop=halt,
                    )
                    if r.success:
                        return j, r.path, True
            return None

        return side

    def scratch_side(problem, problem_id: int) -> Callable:
        def side(stop: Callable[[], bool]):
            r = plan(
                problem,
                domain,
                seed=plan_seed(seed, problem_id),
                termination="time",
                time_limit_s=rrtconnect_cap_s,
                resolution=res,
                planner="rrtconnect",
                stop=stop,
            )
            return (-1, r.path, False) if r.solved else None

        return side

    def one(i: int, problem, problem_id: int, worker) -> tuple[RaceOutcome, dict]:
        note = {"attempts": 0}
        sides = {"library": library_side(i, problem, problem_id, note)}
        if scratch and worker is None:
            sides["scratch"] = scratch_side(problem, problem_id)
        if worker is None:
            return race(sides), note
        return race_worker(sides["library"], worker, i, plan_seed(seed, problem_id)), note

    if warmup:
        some, empty = warm_adaptation(domain, paths, stream, adapt_params)
        repair_path(some, empty, domain, seed=0, problem_id=0, resolution=res)
        if scratch_in == "thread":
            race({"scratch": scratch_side(empty, 0)})
        rank(0, k)

    n = len(problems)
    out = {
        "problem_id": ids.copy(),
        "total_s": np.zeros(n),
        "first_s": np.zeros(n),
        "winner": np.zeros(n, dtype=np.int8),
        "library_won": np.zeros(n, dtype=bool),
        "success": np.zeros(n, dtype=bool),
        "path_length": np.full(n, np.nan),
        "library_s": np.zeros(n),
        "scratch_s": np.zeros(n),
        "attempts": np.zeros(n, dtype=np.int64),
        "selected": np.full(n, -1, dtype=np.int64),
        "repaired": np.zeros(n, dtype=bool),
        "fallback_ran": np.full(n, bool(scratch)),
    }
    final: list[np.ndarray | None] = [None] * n

    def record(i: int, outcome: RaceOutcome, note: dict) -> None:
        out["total_s"][i] = outcome.total_s
        out["first_s"][i] = outcome.first_s
        out["library_s"][i] = outcome.side_s.get("library", math.nan)
        out["scratch_s"][i] = outcome.side_s.get("scratch", 0.0)
        out["attempts"][i] = note["attempts"]
        if outcome.winner is not None:
            j, path, repaired = outcome.answer
            out["winner"][i] = SIDES.index(outcome.winner) + 1
            out["library_won"][i] = outcome.winner == "library"
            out["success"][i] = True
            out["path_length"][i] = path_length(path)
            final[i] = path
            if outcome.winner == "library":
                out["selected"][i] = j
                out["repaired"][i] = repaired
        if progress is not None:
            progress(i + 1, out)

    # the worker warms its own planner before it answers that it is ready
    worker = (
        ScratchWorker(domain, problems, res, rrtconnect_cap_s)
        if scratch and scratch_in == "process"
        else None
    )
    try:
        for i, problem in enumerate(problems):
            record(i, *one(i, problem, int(ids[i]), worker))
    finally:
        if worker is not None:
            worker.close()
    if return_paths:
        out["paths"] = final
    return out


__all__ = [
    "SCRATCH_IN",
    "SIDES",
    "RaceOutcome",
    "make_rank_fn",
    "race",
    "race_worker",
    "run_race",
]
