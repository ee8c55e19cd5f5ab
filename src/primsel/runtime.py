"""Process-level helpers for workflow jobs: thread caps and logging.

Kept in the package (not in the scripts) so every job caps BLAS and numba
threads the same way; nothing here imports snakemake.
"""

from __future__ import annotations

import logging
import sys
from pathlib import Path


def limit_threads(n_threads: int) -> None:
    """Cap BLAS/OpenMP and numba threads so concurrent jobs do not oversubscribe.

    Parameters
    ----------
    n_threads : int
        Thread limit (values below 1 count as 1); numba's is further capped at its
        configured maximum, and skipped when numba is not installed.
    """
    n_threads = max(1, int(n_threads))
    from threadpoolctl import threadpool_limits

    threadpool_limits(limits=n_threads)
    try:
        import numba

        numba.set_num_threads(min(n_threads, numba.config.NUMBA_NUM_THREADS))
    except ImportError:  # numba is optional for the synthetic study
        pass


def setup_logging(log_path: str | Path | None = None, level: int = logging.INFO) -> logging.Logger:
    """Log to ``log_path`` (a job's log file) and to stderr.

    Replaces any handlers already configured on the root logger. The first line names the
    folder the package was imported from, so a job's log shows which code it ran.

    Parameters
    ----------
    log_path : str or path-like, optional
        Log file, overwritten; its folder is created. Only stderr when ``None``.
    level : int
        Root logging level.

    Returns
    -------
    logging.Logger
        The ``primsel`` logger.
    """
    handlers: list[logging.Handler] = [logging.StreamHandler(sys.stderr)]
    if log_path is not None:
        Path(log_path).parent.mkdir(parents=True, exist_ok=True)
        handlers.append(logging.FileHandler(log_path, mode="w"))
    logging.basicConfig(
        level=level,
        format="%(asctime)s %(levelname)s %(name)s: %(message)s",
        handlers=handlers,
        force=True,
    )
    log = logging.getLogger("primsel")
    log.info("primsel imported from %s", Path(__file__).resolve().parent)
    return log
