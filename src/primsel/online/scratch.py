"""Planning from scratch in a child process, the race's second side (not from the paper).

Two planners on two threads of one interpreter do not run in parallel here: OMPL's Python
bindings call the validity checker, the motion validator and the termination condition in
Python, so the interpreter lock serialises the two sides (``benchmarks/bench_race.py``
measures it). OMPL also seeds one process-wide generator (``RNG.setSeed`` before each
planner exists, :mod:`primsel.motion.planning`), so a repair planned on the library's thread
moves the seeds of the scratch side's planner. A :class:`ScratchWorker` is a persistent
child process that holds the robot and the problems and plans one problem at a time with
RRTConnect, seeded as the from-scratch baseline; it has its own interpreter, its own core
and its own OMPL generator, so its searches are the baseline's searches.

The two sides agree on the winner through one shared byte, written under a process-shared
lock: :meth:`ScratchWorker.claim` (the library side, in the parent) and the worker's own
claim after its path is certified both set it only while it is 0, and both sides stop
once it is not (the worker polls it in RRTConnect's termination condition, the library
side between its attempts and inside its repairs). The time of the winning claim is a
``time.monotonic`` stamp, a clock the two processes share.
"""

from __future__ import annotations

import multiprocessing as mp
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from primsel.motion.planning import plan

#: Codes of the shared winner byte (0: no side has answered yet).
NOBODY, LIBRARY, SCRATCH = 0, 1, 2


@dataclass(frozen=True)
class ScratchAnswer:
    """The worker's reply for one problem: ``solved`` (a certified path came out, whether or
    not it won), ``path`` (None without one), ``own_s`` (the worker's time from receiving
    the request to its reply), ``status`` (:class:`~primsel.motion.planning.PlanResult`'s)."""

    solved: bool
    path: np.ndarray | None
    own_s: float
    status: str


def _serve(conn, domain, problems, resolution, cap_s, winner, first_t, lock) -> None:
    """The worker's loop: ``("plan", i, seed)`` -> :class:`ScratchAnswer` (or the exception
    planning raised); None ends it."""

    def stopped() -> bool:
        return winner.value != NOBODY

    empty = domain.empty_problem()  # OMPL and the compiled checks loaded before any request
    plan(empty, domain, time_limit_s=0.05, resolution=resolution, planner="rrtconnect")
    conn.send("ready")
    while True:
        request = conn.recv()
        if request is None:
            return
        _, i, seed = request
        t = time.perf_counter()
        try:
            r = plan(
                problems[i],
                domain,
                seed=seed,
                termination="time",
                time_limit_s=cap_s,
                resolution=resolution,
                planner="rrtconnect",
                stop=stopped,
            )
        except Exception as exc:  # re-raised in the parent by ScratchWorker.result
            conn.send(exc)
            continue
        if r.solved:
            with lock:
                if winner.value == NOBODY:
                    winner.value = SCRATCH
                    first_t.value = time.monotonic()
        conn.send(ScratchAnswer(r.solved, r.path, time.perf_counter() - t, r.status))


class ScratchWorker:
    """RRTConnect from scratch on a persistent child process, one problem at a time.

    Parameters
    ----------
    domain : MotionDomain
        The robot (inherited by a forked worker; pickled where processes are spawned).
    problems : sequence
        The problems the worker may be asked to plan, by index.
    resolution : float
        The resolution e of the motion checks and the verification.
    cap_s : float
        RRTConnect's time cap.
    start_method : str, optional
        The :mod:`multiprocessing` start method (default ``"fork"`` where the platform has
        it, else ``"spawn"``).

    Notes
    -----
    Use it as a context manager, or call :meth:`close`; the worker is a daemon, so it also
    ends with its parent.
    """

    def __init__(
        self,
        domain,
        problems: Sequence,
        resolution: float,
        cap_s: float,
        start_method: str | None = None,
    ) -> None:
        if start_method is None:
            start_method = "fork" if "fork" in mp.get_all_start_methods() else "spawn"
        ctx = mp.get_context(start_method)
        self._winner = ctx.RawValue("b", NOBODY)
        self._first_t = ctx.RawValue("d", 0.0)
        self._lock = ctx.Lock()
        self._conn, child = ctx.Pipe()
        args = (child, domain, list(problems), resolution, cap_s, self._winner, self._first_t)
        self._process = ctx.Process(
            target=_serve, args=(*args, self._lock), name="race-scratch", daemon=True
        )
        self._process.start()
        child.close()
        self._busy = False
        if self._conn.recv() != "ready":
            raise RuntimeError("the scratch worker did not start")

    def start(self, i: int, seed: int) -> None:
        """Ask the worker to plan problem ``i`` with planner seed ``seed``; returns at once."""
        if self._busy:
            raise RuntimeError("the scratch worker is still planning the previous problem")
        self._winner.value = NOBODY
        self._busy = True
        self._conn.send(("plan", int(i), int(seed)))

    def winner(self) -> int:
        """The shared winner code (:data:`NOBODY`, :data:`LIBRARY` or :data:`SCRATCH`)."""
        return self._winner.value

    def claim(self) -> bool:
        """Claim the win for the library side: True if no side had answered yet (the
        worker then stops), False if the scratch side already had."""
        with self._lock:
            if self._winner.value != NOBODY:
                return False
            self._winner.value = LIBRARY
            self._first_t.value = time.monotonic()
            return True

    def first_time(self) -> float:
        """The ``time.monotonic`` stamp of the winning claim (meaningful once one exists)."""
        return self._first_t.value

    def result(self) -> ScratchAnswer:
        """Wait for the worker's reply to the last :meth:`start`.

        Raises
        ------
        Exception
            The exception planning raised in the worker.
        RuntimeError
            If the worker has died.
        """
        if not self._busy:
            raise RuntimeError("the scratch worker has no problem to answer")
        try:
            answer = self._conn.recv()
        except EOFError:
            raise RuntimeError("the scratch worker died while planning") from None
        finally:
            self._busy = False
        if isinstance(answer, BaseException):
            raise answer
        return answer

    def close(self) -> None:
        """End the worker (after its current problem, which is stopped first)."""
        if self._process.is_alive():
            try:
                if self._busy:
                    self._winner.value = LIBRARY  # stop a search still running
                    self.result()
                self._conn.send(None)
            except (OSError, RuntimeError, ValueError):
                pass  # a worker that died or failed is terminated below
            self._process.join(timeout=10)
        if self._process.is_alive():
            self._process.terminate()
        self._conn.close()

    def __enter__(self) -> ScratchWorker:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


__all__ = ["LIBRARY", "NOBODY", "SCRATCH", "ScratchAnswer", "ScratchWorker"]
