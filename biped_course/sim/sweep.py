"""Sweeps: one function mapped over many independent cases, on any executor.

Basins of attraction (:func:`~biped_course.sim.poincare.basin`), the gait search
(:func:`~biped_course.gait.find_gait`) and parameter studies are grids of independent
simulations.  :func:`sweep` runs such a grid

* in this process (``executor="serial"``),
* on the local cores (the default: a process pool with a worker per core this process
  may use, never more workers than cases), or
* on any :class:`concurrent.futures.Executor` -- including a Dask cluster: pass a
  ``dask.distributed.Client`` (its ``get_executor()`` is used) or that executor.

The cases are grouped into chunks, so the per-task overhead (pickling, scheduling) is
paid once per chunk and not once per case; results come back in the order of the cases,
identical to the serial run (each case is the same deterministic computation wherever it
runs).  Long sweeps show a tqdm progress bar.
"""
from __future__ import annotations

import os
import pickle
from concurrent.futures import Executor, ProcessPoolExecutor

from ..errors import SimulationError

#: the most local worker processes a sweep starts, per core this process may use
PROCESSES_PER_CORE = 4


def local_cores():
    """The cores this process may run on (its CPU affinity where the OS tells it).

    Returns
    -------
    int
        At least 1.
    """
    try:
        return len(os.sched_getaffinity(0)) or 1
    except AttributeError:                       # not on Linux
        return os.cpu_count() or 1


def _run_chunk(fn, chunk):
    return [fn(*args) for args in chunk]


def resolve_executor(executor, tasks=None):
    """Turn an ``executor`` argument into (executor or None, number of workers, owned).

    Parameters
    ----------
    executor : None, "serial", int, Executor or dask Client
        None: a process pool over the local cores; "serial" or 1: this process; an
        int: a process pool of that many workers (at most :data:`PROCESSES_PER_CORE`
        per local core); an Executor; a Dask client.
    tasks : int, optional
        How many tasks there are: a pool of its own never has more workers.

    Returns
    -------
    tuple
        (the executor, or None for serial; its number of workers; whether the caller
        owns it and must shut it down).

    Raises
    ------
    SimulationError
        For a number of processes above the limit, and for anything else.
    """
    if executor == "serial" or executor == 1:
        return None, 1, False
    if executor is None or (isinstance(executor, int) and not isinstance(executor, bool)
                            and executor > 1):
        cores = local_cores()
        if executor is not None and executor > PROCESSES_PER_CORE * cores:
            raise SimulationError(f"executor={executor}: at most {PROCESSES_PER_CORE * cores} "
                                  f"processes on this machine ({PROCESSES_PER_CORE} per "
                                  f"core, {cores} cores)")
        n = cores if executor is None else executor
        n = min(n, tasks) if tasks else n
        if n <= 1:
            return None, 1, False
        import multiprocessing as mp
        return ProcessPoolExecutor(n, mp_context=mp.get_context("fork")), n, True
    if hasattr(executor, "get_executor") and hasattr(executor, "scheduler_info"):
        workers = len(executor.scheduler_info().get("workers", {})) or 1
        return executor.get_executor(), workers, False
    if isinstance(executor, Executor):
        return executor, getattr(executor, "_max_workers", None) or os.cpu_count() or 1, False
    raise SimulationError(f"executor={executor!r}: use None (local cores), 'serial', a "
                          "number of processes, a concurrent.futures.Executor or a "
                          "dask.distributed.Client")


def sweep(fn, cases, executor=None, chunksize=None, progress=None, desc="sweep"):
    """Map ``fn`` over ``cases`` on an executor, in order.

    Parameters
    ----------
    fn : callable
        A picklable function (module level); called as ``fn(*case)``.
    cases : sequence of tuple
        The arguments of each case.
    executor : None, "serial", int, Executor or dask Client
        Where to run (:func:`resolve_executor`).
    chunksize : int, optional
        Cases per task; default: about four tasks per worker.
    progress : bool, optional
        A tqdm bar (default: for more than 20 cases run elsewhere).
    desc : str
        The bar's label.

    Returns
    -------
    list
        ``fn(*case)`` for every case, in order.

    Raises
    ------
    SimulationError
        For a bad ``executor`` or ``chunksize``, and when ``fn`` or a case cannot be
        pickled for a process pool.
    """
    cases = list(cases)
    if len(cases) <= 1 and executor is None:
        return [fn(*c) for c in cases]          # nothing to spread
    if chunksize is not None and (isinstance(chunksize, bool) or not isinstance(chunksize, int)
                                  or chunksize < 1):
        raise SimulationError(f"chunksize={chunksize!r}: must be a whole number >= 1")
    ex, workers, owned = resolve_executor(executor, tasks=len(cases))
    if ex is None:
        return [fn(*c) for c in cases]
    if isinstance(ex, ProcessPoolExecutor) and cases:
        try:
            pickle.dumps((fn, cases[0]))
        except Exception as exc:                # noqa: BLE001  (what pickle raises varies)
            if owned:
                ex.shutdown()
            raise SimulationError(
                f"{desc}: the function or its arguments cannot be sent to worker processes "
                f"({type(exc).__name__}: {exc}); define them at module level (for a "
                "walker, gait.system_factory(name)) or pass executor='serial'") from None
    if chunksize is None:
        chunksize = max(1, -(-len(cases) // (4 * workers)))
    chunks = [cases[i:i + chunksize] for i in range(0, len(cases), chunksize)]
    bar = None
    if progress or (progress is None and len(cases) > 20):
        try:
            from tqdm.auto import tqdm
            bar = tqdm(total=len(cases), desc=desc, unit="case", leave=False)
        except ImportError:
            bar = None
    try:
        futures = [ex.submit(_run_chunk, fn, ch) for ch in chunks]
        out = []
        for fut, ch in zip(futures, chunks):
            out.extend(fut.result())
            if bar is not None:
                bar.update(len(ch))
        return out
    finally:
        if bar is not None:
            bar.close()
        if owned:
            ex.shutdown()
