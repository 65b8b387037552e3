"""Grading one notebook: the cells run one by one, each test passing only on its own token."""
from __future__ import annotations

import copy
import functools
import os
import time
from pathlib import Path

from ..config import course_source
from ..site import kernel_env
from . import confine
from .helper import _setup_cell, _source_imports, _test_source
from .sources import SKIP, _nbgrader, _read, exercise_id, is_solution, is_test, source_of


# the limits of what the grader collects and waits for
#: the most output the grader collects from one cell [bytes]; a test cell whose output
#: runs past it fails ("output over the limit"), any cell's further output is dropped
OUTPUT_LIMIT = 4 * 2**20
#: the most output the grader collects from all the cells that are not tests [bytes]
OTHER_OUTPUT_LIMIT = 4 * OUTPUT_LIMIT
#: the largest single message the grader accepts from the kernel [bytes]: a larger one
#: is refused by the socket, unread, and the grader stops listening to that kernel (every
#: later exercise fails, "output over the limit")
MESSAGE_LIMIT = 64 * 2**20
#: the largest model cache the kernel is given a copy of [bytes] (a larger one: none, the
#: kernel then derives or copies the shipped models it needs)
CACHE_COPY_LIMIT = 256 * 2**20
#: the time limit of the grader's own first cell [s], which imports what the source imports
SETUP_TIMEOUT = 300.0
#: packages whose modules the grader does not restore before a test (the kernel's and the


def _size(obj, depth=0):
    """Roughly how many bytes a message's content holds."""
    if isinstance(obj, (str, bytes, bytearray, memoryview)):
        return len(obj)
    if depth > 20:
        return 0
    if isinstance(obj, dict):
        return sum(len(str(k)) + _size(v, depth + 1) for k, v in obj.items())
    if isinstance(obj, (list, tuple)):
        return sum(_size(v, depth + 1) for v in obj)
    return 8


@functools.lru_cache(maxsize=None)
def _client_class():
    """nbclient's NotebookClient with the grader's limits and records (built on first use:
    nbclient and pyzmq are imported only to grade)."""
    import zmq
    import zmq.asyncio
    from nbclient import NotebookClient

    class GradingClient(NotebookClient):
        """Collects at most ``output_limit`` bytes per cell and ``other_limit`` from all
        the cells not in ``tests`` together, keeps no widget state, accepts no message
        over ``message_limit``, and records every cell's execute_reply."""

        def __init__(self, nb, tests, output_limit, other_limit, message_limit, **kw):
            super().__init__(nb, store_widget_state=False, **kw)
            self.tests, self.output_limit = frozenset(tests), output_limit
            self.other_limit, self.message_limit = other_limit, message_limit
            self.sizes, self.over, self.replies, self.timed_out = {}, set(), {}, set()
            self.others = 0
            self.on_cell_executed = self._record
            self._context = self._monitor = None

        def _record(self, cell, cell_index, execute_reply):
            self.replies[cell_index] = execute_reply

        async def _async_handle_timeout(self, timeout, cell=None):
            self.timed_out.add(id(cell))
            return await super()._async_handle_timeout(timeout, cell)

        async def async_start_new_kernel_client(self):
            ctx = zmq.asyncio.Context()
            ctx.setsockopt(zmq.MAXMSGSIZE, int(self.message_limit))
            self._context = ctx
            make = self.km.client
            self.km.client = lambda **kw: make(context=ctx, **kw)
            kc = await super().async_start_new_kernel_client()
            try:
                address = f"inproc://biped-course-iopub-{id(self)}"
                kc.iopub_channel.socket.monitor(
                    address, zmq.EVENT_DISCONNECTED | zmq.EVENT_CLOSED)
                self._monitor = zmq.Context.shadow(ctx.underlying).socket(zmq.PAIR)
                self._monitor.connect(address)
            except zmq.ZMQError:
                self._monitor = None
            return kc

        def lost_iopub(self, wait=0.0):
            """Whether the kernel's output connection was dropped (a message over the
            limit is refused by closing it), waiting up to ``wait`` seconds for the
            socket's report of it."""
            if self._monitor is None:
                return False
            try:
                return bool(self._monitor.poll(int(wait * 1000)))
            except zmq.ZMQError:
                return False

        def close(self):
            if self._monitor is not None:
                self._monitor.close(linger=0)
            if self._context is not None:
                self._context.destroy(linger=0)

        def process_message(self, msg, cell, cell_index):
            kind = msg["msg_type"]
            if kind not in ("status", "execute_input"):
                size = _size(msg.get("content")) + sum(len(b) for b in msg.get("buffers") or ())
                n = self.sizes[cell_index] = self.sizes.get(cell_index, 0) + size
                if cell_index not in self.tests:
                    self.others += size
                if n > self.output_limit or (
                        cell_index not in self.tests and self.others > self.other_limit):
                    self.over.add(cell_index)
                    return None                       # dropped, not collected
            return super().process_message(msg, cell, cell_index)

    return GradingClient


def _run(nb, tests, timeout, env, cwd, preexec):
    """Run the prepared notebook (its first cell the grader's); stop at the first
    time-out, dead kernel or lost output.

    Returns
    -------
    client, stop
        The client (its ``replies``; ``over``, the cells that ran past an output limit)
        and ``None`` or ``(cell index, kind, detail)``: the cell at which grading stopped
        and why (``"timeout"``, ``"died"``, ``"lost"``, ``"quiet"``, ``"failed"``); that
        cell and every later one did not pass.
    """
    from jupyter_core.utils import run_sync
    from nbclient.exceptions import CellTimeoutError, DeadKernelError
    setup = nb.cells[0]
    client = _client_class()(
        nb, tests, OUTPUT_LIMIT, OTHER_OUTPUT_LIMIT, MESSAGE_LIMIT, kernel_name="python3",
        allow_errors=True,
        timeout_func=lambda cell: max(SETUP_TIMEOUT, timeout) if cell is setup else timeout,
        interrupt_on_timeout=True, raise_on_iopub_timeout=True, shutdown_kernel="immediate",
        error_on_timeout={"ename": "CellTimeoutError",
                          "evalue": f"the cell ran longer than {timeout:g} s and was stopped",
                          "traceback": []},
        resources={"metadata": {"path": str(cwd)}})
    stop = None
    kwargs = {"env": env, "cwd": str(cwd)}
    if preexec is not None:
        kwargs["preexec_fn"] = preexec

    async def go():
        nonlocal stop
        async with client.async_setup_kernel(**kwargs):
            for index, cell in enumerate(nb.cells):
                if cell.cell_type != "code" or not cell.source.strip():
                    continue
                try:
                    await client.async_execute_cell(
                        cell, index, execution_count=client.code_cells_executed + 1)
                except DeadKernelError:
                    stop = (index, "died", "")
                    return
                except CellTimeoutError:          # the reply came, the output never ended
                    stop = (index, "lost" if client.lost_iopub(wait=2.0) else "quiet", "")
                if id(cell) in client.timed_out or "header" not in (
                        client.replies.get(index) or {"header": 0}):
                    # no reply in time: nbclient made one up (and the output never ended)
                    stop = (index, "timeout", max(SETUP_TIMEOUT, timeout) if cell is setup
                            else timeout)
                if stop is not None:
                    return
                if client.lost_iopub():
                    stop = (index, "lost", "")
                    return

    try:
        run_sync(go)()
    except Exception as exc:                    # noqa: BLE001 - report, don't crash
        if stop is None:
            stop = (0, "failed", f"{type(exc).__name__}: {exc}")
    finally:
        client.close()
    return client, stop


def _stopped(stop, own, where):
    """Why a cell at (``own``) or after the one where grading stopped did not pass."""
    _, kind, detail = stop
    if kind == "timeout":
        why = f"{where} ran longer than {detail:g} s and was stopped (a time-out)"
    elif kind == "died":
        why = f"the kernel died while {where} ran"
    elif kind == "lost":
        why = (f"{where} sent a message over {MESSAGE_LIMIT // 2**20} MB: output over "
               "the limit, and the grader stopped listening to the kernel")
    elif kind == "quiet":
        why = f"the output of {where} stopped reaching the grader"
    else:
        why = f"the notebook could not be run ({detail})"
    return why if own else "not run: " + why


class _Sources:
    """The instructor's sources as they were before the kernel started: a notebook that
    writes to them (where the kernel cannot be confined) is caught, and they are put back."""

    def __init__(self, folder):
        self.folder = Path(folder)
        self.files = {}
        for p in sorted(self.folder.rglob("*")):
            if p.is_file() and not p.is_symlink():
                try:
                    self.files[p] = p.read_bytes()
                except OSError:
                    pass

    def restore(self):
        """Put back every file that changed; return the paths that changed or appeared."""
        touched = []
        for p, data in self.files.items():
            try:
                same = not p.is_symlink() and p.read_bytes() == data
            except OSError:
                same = False
            if not same:
                tmp = p.with_name(f".{p.name}.{os.getpid()}.restore")
                tmp.write_bytes(data)
                os.replace(tmp, p)
                touched.append(p)
        if self.folder.is_dir():
            touched += [p for p in sorted(self.folder.rglob("*"))
                        if p not in self.files and (p.is_file() or p.is_symlink())]
        return touched


def _throwaway(tmp):
    """The kernel's folders (working directory, IPython profile, temporary files, model
    cache: a copy of the instructor's) and its environment additions."""
    import shutil
    from ..config import settings
    work, ipython, temp, cache = (tmp / n for n in ("work", "ipython", "tmp", "cache"))
    for d in (work, ipython, temp):
        d.mkdir()
    real = Path(settings.cache or Path.home() / ".cache" / "biped_course")
    try:
        if real.is_dir() and sum(f.stat().st_size for f in real.rglob("*")
                                 if f.is_file() and not f.is_symlink()) < CACHE_COPY_LIMIT:
            shutil.copytree(real, cache, symlinks=True)
    except (OSError, shutil.Error):
        pass
    cache.mkdir(exist_ok=True)
    env = {"IPYTHONDIR": str(ipython), "TMPDIR": str(temp), "BIPED_COURSE_CACHE": str(cache),
           "NUMBA_CACHE_DIR": str(temp / "numba"), "PYTHONDONTWRITEBYTECODE": "1"}
    return work, env


def _error_text(cell):
    for o in cell.get("outputs", []):
        if o.get("output_type") == "error":
            return f"{o.get('ename', 'Error')}: {o.get('evalue', '')}".strip()
    return None


def _stream(cell, name=None):
    return "".join(o.get("text", "") for o in cell.get("outputs", [])
                   if o.get("output_type") == "stream" and name in (None, o.get("name")))


def _stdout(cell, tokens=(), limit=600):
    text = _stream(cell)
    for t in tokens:
        text = text.replace(t, "")
    text = text.strip()
    return text if len(text) <= limit else text[:limit] + " ..."


def grade_notebook(path, root=None, timeout=60.0, fast=True):
    """Grade one filled-in notebook against its instructor source, without a course.

    The instructor's source is read before the kernel starts; its test cells (hidden tests
    included) replace the student's, and the notebook runs in a fresh kernel in a
    throwaway folder (its working directory, IPython profile, temporary files and a copy
    of the model cache), where Linux allows (Landlock) confined to write nowhere else.
    A first cell of the grader's records what the tests rely on; before every test it is
    put back as it was, and a test passes only on positive evidence that it ran to its
    end: the reply says "ok", no error was shown, and the cell printed, as its last
    statement, a token drawn for this run that the student's code cannot know. The
    output collected is capped. docs/instructors.md, "What the grader defends against",
    says what this defends against and what it cannot.

    Parameters
    ----------
    path : str or pathlib.Path
        The student's notebook (``NN_name.ipynb``, anywhere).
    root : str or pathlib.Path, optional
        The repository holding the sources; default the one the package was loaded from.
    timeout : float, optional
        The longest a single cell may run [s]; a cell that takes longer is stopped, its
        exercise and every later one score zero.
    fast : bool, optional
        Run in the course's fast mode (``BIPED_COURSE_FAST=1``), as the tests do.

    Returns
    -------
    dict
        ``{"notebook", "score", "max_score", "exercises": [{"id", "score", "max_score",
        "feedback"}], "seconds", "confined"}``: an exercise gets its points when its test
        cell (the instructor's, hidden tests included) ran to its end without an error;
        ``confined`` says whether the kernel's writes were confined.

    Raises
    ------
    GradingError
        When the notebook cannot be read or has no instructor source.
    """
    import secrets
    import tempfile

    import nbformat
    t0 = time.perf_counter()
    root = course_source(root)
    student = _read(path)
    src_path = source_of(path, root)
    src = _read(src_path)                     # in memory before any student code runs
    tests = [c for c in src.cells if is_test(c)]
    by_id = {_nbgrader(c)["grade_id"]: c for c in tests}
    key = f"_biped_course_grader_{secrets.token_hex(8)}"
    nb = copy.deepcopy(student)
    tokens, at = {}, {}                      # cell index -> token; grade_id -> cell indices
    tokens[0] = secrets.token_hex(16)
    cells = [nbformat.v4.new_code_cell(_setup_cell(key, tokens[0], _source_imports(src)))]
    names = {0: "the grader's first cell"}
    sol_at = {}
    for cell in nb.cells:
        index = len(cells)
        gid = _nbgrader(cell).get("grade_id")
        tags = cell.get("metadata", {}).get("tags", [])
        for tag in (SKIP, "raises-exception"):
            if tag in tags:
                tags.remove(tag)
        if cell.cell_type == "code":
            cell.outputs, cell.execution_count = [], None
            if gid in by_id:
                tokens[index] = secrets.token_hex(16)
                cell.source = _test_source(key, tokens[index], by_id[gid].source)
                at.setdefault(gid, []).append(index)
                names[index] = f"the test of {exercise_id(gid)}"
            elif gid and is_solution(cell):
                sol_at.setdefault(gid, index)
                names[index] = f"the solution of {exercise_id(gid + '_test')}"
        cells.append(cell)
    nb.cells = cells
    confined = confine.confinement_available()
    # unconfined, the kernel could write the sources: they are kept, to be put back (a
    # confined kernel cannot, and a change then is the instructor's own: left alone)
    sources = None if confined else _Sources(src_path.parent)
    with tempfile.TemporaryDirectory(prefix="biped_course-grade-") as tmp:
        tmp = Path(tmp).resolve()
        work, extra = _throwaway(tmp)
        env = {**kernel_env(fast), **extra}
        preexec = confine._confinement([tmp, "/dev"]) if confined else None
        client, stop = _run(nb, tokens, float(timeout), env, work, preexec)
    touched = sources.restore() if sources is not None else []

    def verdict(index):
        """None when the cell at ``index`` ran to its end, else why not."""
        if stop is not None and index >= stop[0]:
            return _stopped(stop, index == stop[0], names.get(stop[0], f"cell {stop[0]}"))
        cell, subject = nb.cells[index], "the test" if index else names[0]
        content = (client.replies.get(index) or {}).get("content", {})
        err = _error_text(cell)
        if index in client.over:
            return f"output over the limit (more than {OUTPUT_LIMIT // 2**20} MB of output)"
        if err:
            return f"{subject} raised {err}"
        if content.get("status") != "ok":
            what = ": ".join(x for x in (content.get("ename") or "an error",
                                         content.get("evalue")) if x)
            return f"{subject} raised {what} (and its error display was hidden)"
        if tokens[index] not in _stream(cell, "stdout"):
            return f"{subject} did not run to its end"
        return None

    if stop is not None and stop[1] == "failed":
        general = f"the notebook could not be run ({stop[2]})"
    else:
        general = verdict(0)
        general = general and f"the grader could not prepare the kernel: {general}"
    exercises = []
    for test in tests:
        gid = _nbgrader(test)["grade_id"]
        pts = float(_nbgrader(test).get("points", 0))
        ex = {"id": exercise_id(gid), "score": 0.0, "max_score": pts, "feedback": ""}
        if gid not in at:
            ex["feedback"] = "the exercise's test cell is missing from the notebook"
        elif touched:
            ex["feedback"] = ("the notebook wrote to the instructor's files ("
                              + ", ".join(str(p) for p in touched[:5])
                              + "): they were put back, and the notebook scores 0")
        elif general:
            ex["feedback"] = general
        else:
            why = next((w for w in map(verdict, at[gid]) if w), None)
            if why is None:
                ex["score"], ex["feedback"] = pts, "passed"
            else:
                parts = []
                sol = sol_at.get(gid[:-len("_test")]) if gid.endswith("_test") else None
                sol_err = _error_text(nb.cells[sol]) if sol is not None else None
                if sol_err:
                    parts.append(f"the solution cell raised {sol_err}")
                parts.append(why)
                hint = _stdout(nb.cells[at[gid][0]], tokens.values())
                if hint and not why.startswith("not run"):
                    parts.append(f"feedback: {hint}")
                ex["feedback"] = "; ".join(parts)
        exercises.append(ex)
    return {"notebook": str(path), "score": sum(e["score"] for e in exercises),
            "max_score": sum(e["max_score"] for e in exercises), "exercises": exercises,
            "seconds": round(time.perf_counter() - t0, 1), "confined": confined}
