"""Notebooks executed side by side in worker processes, which an interrupt stops cleanly.

Each worker leads a session of its own (a Ctrl-C at the terminal reaches the parent
alone), ignores SIGINT, unwinds on SIGTERM so that its notebook's kernel is shut down, and
writes nothing to the terminal.  The parent holds Ctrl-C and SIGTERM while the pool's
machinery runs (an interrupt inside it can leave a future's lock taken and the shutdown
waiting for ever): its waiting loop sees the signal, stops the workers, and the signal is
delivered after, with every notebook finished so far already handed on.
"""
from __future__ import annotations

import os
import signal

from .errors import SiteError


def _quiet_worker():
    """A pool worker's start: its own session, SIGINT ignored, SIGTERM unwinds, no stderr."""
    def stop(signum, frame):
        raise SystemExit(128 + signum)
    os.setsid()
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, stop)
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 2)
    os.close(devnull)


def _stop_workers(pool):
    """Cancel what has not started and end the notebooks running, without tracebacks."""
    procs = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in procs:
        if proc.is_alive():
            os.kill(proc.pid, signal.SIGTERM)     # unwinds: its kernel is shut down
    for proc in procs:
        proc.join(5)
        if proc.is_alive():                       # unwound, but the pool loop caught it
            proc.kill()
            proc.join()


def _execute_job(execute, *args):
    """Worker of the process pool: ``execute(*args)``'s notebook as JSON text (picklable)."""
    import nbformat
    nb, seconds = execute(*args)
    return nbformat.writes(nb), seconds


def execute_side_by_side(execute, items, args, jobs, done, failed, name):
    """Execute notebooks ``jobs`` at a time, each in a worker process and kernel.

    Parameters
    ----------
    execute : callable
        A module-level function (it is sent to the workers by name):
        ``execute(*arguments) -> (nb, seconds)``, e.g.
        :func:`~biped_course.site.execute_notebook`.
    items : sequence
        What each notebook is to the caller (handed back to ``done`` and ``failed``).
    args : sequence of tuple
        Per item, ``execute``'s arguments.
    jobs : int
        Worker processes.
    done : callable
        ``done(item, nb, seconds)``, called in this process as each notebook finishes.
    failed : callable
        ``failed(item, message)``, for a notebook that raised or a worker that died.
    name : callable
        ``name(item)``: the notebook's name, for a message.

    Raises
    ------
    KeyboardInterrupt
        On Ctrl-C or SIGTERM, after the workers are stopped (what finished was handed on).
    """
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    import nbformat

    from .sim.interrupts import Interrupts
    pool = ProcessPoolExecutor(max_workers=jobs, mp_context=multiprocessing.get_context("spawn"),
                               initializer=_quiet_worker)
    with Interrupts() as irq:
        try:
            with irq.held():
                futures = {pool.submit(_execute_job, execute, *a): item
                           for item, a in zip(items, args)}
                pending = set(futures)
                while pending and not irq.seen:
                    finished, pending = wait(pending, timeout=0.25, return_when=FIRST_COMPLETED)
                    for fut in finished:
                        item = futures[fut]
                        try:
                            text, seconds = fut.result()
                        except Exception as exc:   # noqa: BLE001  (a worker that died, too)
                            failed(item, str(exc) if isinstance(exc, SiteError) else
                                   f"{name(item)}: {type(exc).__name__}: {exc}")
                            continue
                        done(item, nbformat.reads(text, as_version=4), seconds)
                if irq.seen:
                    _stop_workers(pool)
        except BaseException:           # the signal, delivered: what finished was handed on
            _stop_workers(pool)
            raise
        pool.shutdown()
