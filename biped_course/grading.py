"""The exercises, graded the nbgrader way.

Each chapter is written once, by the instructor, in ``notebooks/solutions/NN_name.ipynb``:
the text, the exercises, the solutions and the grading tests.  nbgrader's cell metadata
marks the parts:

- a *solution* cell (``nbgrader.solution``) holds the student's part between
  ``### BEGIN SOLUTION`` and ``### END SOLUTION``;
- a *test* cell (``nbgrader.grade``, ``nbgrader.points``) holds the checks a student
  sees, then ``### BEGIN HIDDEN TESTS`` ... ``### END HIDDEN TESTS`` with the cases the
  student never sees;
- an *explanation* cell (tag ``explanation``) says why the solution is right and why the
  common wrong answer fails.

:func:`release` writes the student notebook ``notebooks/NN_name.ipynb`` of every source
with nbgrader's own preprocessors (solutions replaced by ``raise NotImplementedError()``,
hidden tests removed, outputs cleared), the explanations dropped, the relative links
re-aimed from ``solutions/`` to ``notebooks/``, and the exercise cells tagged
``skip-execution`` so that nbmake runs the rest of the released chapter.

:func:`grade_notebook` grades one filled-in notebook without any course setup: it puts the
instructor's test cells (hidden tests included) back in place of the student's, runs the
notebook in a fresh kernel with a time limit on every cell, and gives each exercise its
points when its test cell ran without an error, else zero with the reason.  The same
sources serve an nbgrader course (``nbgrader generate_assignment``, ``autograde``,
``generate_feedback``, the formgrader): see docs/instructors.md.
"""
from __future__ import annotations

import copy
import os
import re
import time
from pathlib import Path

from .errors import GradingError
from .site import kernel_env

#: the repository the package was loaded from
REPOSITORY = Path(__file__).resolve().parent.parent
#: the instructor's sources, relative to the repository
SOURCES = "notebooks/solutions"
#: the tag of the explanation cells (dropped from the student version)
EXPLANATION = "explanation"
#: the tag that makes nbclient/nbmake skip a cell
SKIP = "skip-execution"
#: a source's file name: a chapter's (the older ``NN_solutions.ipynb`` are not sources)
_SOURCE = re.compile(r"^\d\d_(?!solutions\.ipynb$).+\.ipynb$")
_TEST_ID = re.compile(r"^ex(\d+)_(\d+)_test$")
_LINK = re.compile(r"(\]\()([^)\s]+)(\))")


#: nbgrader's generate_assignment preprocessors (0.9), with the explanations dropped first
ASSIGNMENT_PREPROCESSORS = [
    "biped_course.grading.DropExplanations",
    *(f"nbgrader.preprocessors.{name}" for name in (
        "IncludeHeaderFooter", "InstantiateTests", "LockCells", "ClearSolutions", "ClearOutput",
        "CheckCellMetadata", "ComputeChecksums", "SaveCells", "ClearHiddenTests",
        "ClearMarkScheme", "ComputeChecksums", "CheckCellMetadata"))]


def nbgrader_config(root, course_id="biped_course", db=None):
    """The ``nbgrader_config.py`` of a course built from these sources.

    Parameters
    ----------
    root : str or pathlib.Path
        The course directory (holding ``source/``, ``submitted/``, ...).
    course_id : str, optional
        The course's id.
    db : str or pathlib.Path, optional
        The SQLite gradebook; default ``root/gradebook.db``.

    Returns
    -------
    str
        The configuration: the course, its gradebook, a cell time limit, and
        generate_assignment with the explanation cells dropped along with the solutions.
    """
    db = Path(db) if db is not None else Path(root) / "gradebook.db"
    return ("c = get_config()\n"
            f"c.CourseDirectory.root = {str(root)!r}\n"
            f"c.CourseDirectory.db_url = {'sqlite:///' + str(db)!r}\n"
            f"c.CourseDirectory.course_id = {course_id!r}\n"
            "c.ExecutePreprocessor.timeout = 120\n"
            f"c.GenerateAssignment.preprocessors = {ASSIGNMENT_PREPROCESSORS!r}\n")


def _drop_explanations(nb):
    nb.cells = [c for c in nb.cells if EXPLANATION not in c.get("metadata", {}).get("tags", [])]
    return nb


from nbconvert.preprocessors import Preprocessor as _Preprocessor
from traitlets import Bool as _Bool


class DropExplanations(_Preprocessor):
    """nbgrader/nbconvert preprocessor: drop the cells tagged ``explanation``.

    Parameters
    ----------
    **kw
        Passed to :class:`nbconvert.preprocessors.Preprocessor`.
    """

    #: on when registered by name (nbconvert's preprocessors default to off)
    enabled = _Bool(True).tag(config=True)

    def preprocess(self, nb, resources):
        """Drop the explanation cells.

        Parameters
        ----------
        nb : nbformat.NotebookNode
            The notebook.
        resources : dict
            nbconvert's resources, passed through.

        Returns
        -------
        tuple
            The notebook without its explanation cells, and the resources.
        """
        return _drop_explanations(nb), resources


def _nbgrader(cell):
    return cell.get("metadata", {}).get("nbgrader", {})


def is_solution(cell):
    """Whether a cell is an nbgrader solution cell.

    Parameters
    ----------
    cell : dict
        A notebook cell.

    Returns
    -------
    bool
    """
    return bool(_nbgrader(cell).get("solution"))


def is_test(cell):
    """Whether a cell is an nbgrader autograded test cell (``grade`` and code).

    Parameters
    ----------
    cell : dict
        A notebook cell.

    Returns
    -------
    bool
    """
    return bool(_nbgrader(cell).get("grade")) and cell.get("cell_type") == "code"


def exercise_id(grade_id):
    """The exercise a test cell grades: ``"ex2_1_test"`` -> ``"2.1"``.

    Parameters
    ----------
    grade_id : str
        The test cell's nbgrader ``grade_id``.

    Returns
    -------
    str
        ``"N.k"``, or the grade_id itself when it does not follow ``exN_k_test``.
    """
    m = _TEST_ID.match(grade_id or "")
    return f"{int(m.group(1))}.{int(m.group(2))}" if m else grade_id


def sources(root=None):
    """The instructor's chapter sources, in order.

    Parameters
    ----------
    root : str or pathlib.Path, optional
        The repository; default the one the package was loaded from.

    Returns
    -------
    list of pathlib.Path
        ``notebooks/solutions/NN_name.ipynb`` for every chapter written as a source.
    """
    folder = Path(root or REPOSITORY) / SOURCES
    return sorted(p for p in folder.glob("*.ipynb") if _SOURCE.match(p.name))


def _read(path):
    import nbformat
    path = Path(path)
    if not path.is_file():
        raise GradingError(f"{path}: no such notebook")
    try:
        return nbformat.read(path, as_version=4)
    except Exception as exc:                    # noqa: BLE001 - any unreadable file
        raise GradingError(f"{path}: not a readable notebook ({exc})") from None


def _relink(text, src_dir, dst_dir):
    """Re-aim relative markdown links from a notebook in ``src_dir`` to one in ``dst_dir``."""
    def fix(m):
        target = m.group(2)
        if re.match(r"[a-z]+:", target) or target.startswith("#"):
            return m.group(0)
        path, _, anchor = target.partition("#")
        new = Path(os.path.relpath((src_dir / path).resolve(), dst_dir.resolve())).as_posix()
        return m.group(1) + new + ("#" + anchor if anchor else "") + m.group(3)
    return _LINK.sub(fix, text)


def student_version(nb, src_dir=None, dst_dir=None):
    """The student notebook of an instructor source.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        The source (not modified).
    src_dir, dst_dir : pathlib.Path, optional
        The source's and the student notebook's folders, for re-aiming relative links;
        links are left as they are when either is missing.

    Returns
    -------
    nbformat.NotebookNode
        Solutions replaced by nbgrader's stub, hidden tests removed, explanation cells
        dropped, outputs cleared, exercise cells tagged ``skip-execution``.
    """
    from nbgrader.preprocessors import ClearHiddenTests, ClearOutput, ClearSolutions
    nb = _drop_explanations(copy.deepcopy(nb))
    resources = {}
    for pre in (ClearSolutions(), ClearHiddenTests(), ClearOutput()):
        nb, resources = pre.preprocess(nb, resources)
    for cell in nb.cells:
        if cell.cell_type == "code" and (is_solution(cell) or is_test(cell)):
            tags = cell.metadata.setdefault("tags", [])
            if SKIP not in tags:
                tags.append(SKIP)
        if cell.cell_type == "markdown" and src_dir is not None and dst_dir is not None:
            cell.source = _relink(cell.source, Path(src_dir), Path(dst_dir))
    return nb


def release(root=None, check=False):
    """Write (or, with ``check``, compare) the student notebook of every source.

    Parameters
    ----------
    root : str or pathlib.Path, optional
        The repository; default the one the package was loaded from.
    check : bool, optional
        Write nothing; return the student notebooks that differ from what the sources
        generate (missing or stale).

    Returns
    -------
    list of pathlib.Path
        The notebooks written, or with ``check`` the stale ones.
    """
    import nbformat
    root = Path(root or REPOSITORY)
    out = []
    for src in sources(root):
        dst = root / "notebooks" / src.name
        text = nbformat.writes(student_version(_read(src), src.parent, dst.parent)) + "\n"
        if check:
            if not dst.exists() or dst.read_text(encoding="utf-8") != text:
                out.append(dst)
        else:
            dst.write_text(text, encoding="utf-8")
            out.append(dst)
    return out


def source_of(path, root=None):
    """The instructor source a student notebook was released from (same file name).

    Parameters
    ----------
    path : str or pathlib.Path
        The student notebook.
    root : str or pathlib.Path, optional
        The repository; default the one the package was loaded from.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    GradingError
        When no source has that name.
    """
    name = Path(path).name
    src = Path(root or REPOSITORY) / SOURCES / name
    if not src.is_file() or not _SOURCE.match(name):
        known = ", ".join(p.name for p in sources(root)) or "none"
        raise GradingError(f"{name}: no instructor source {SOURCES}/{name} to grade it "
                           f"against (sources: {known})")
    return src


def _error_text(cell, timeout):
    for o in cell.get("outputs", []):
        if o.get("output_type") == "error":
            if o.get("ename") in ("KeyboardInterrupt", "CellTimeoutError"):
                # nbclient interrupts a cell that outlives its time limit
                return f"a time-out: the cell ran longer than {timeout:g} s and was stopped"
            return f"{o.get('ename', 'Error')}: {o.get('evalue', '')}".strip()
    return None


def _stdout(cell, limit=600):
    text = "".join(o.get("text", "") for o in cell.get("outputs", [])
                   if o.get("output_type") == "stream")
    text = text.strip()
    return text if len(text) <= limit else text[:limit] + " ..."


def grade_notebook(path, root=None, timeout=60.0, fast=True):
    """Grade one filled-in notebook against its instructor source, without a course.

    Parameters
    ----------
    path : str or pathlib.Path
        The student's notebook (``NN_name.ipynb``, anywhere).
    root : str or pathlib.Path, optional
        The repository holding the sources; default the one the package was loaded from.
    timeout : float, optional
        The longest a single cell may run [s]; a cell that takes longer is interrupted
        and its exercise scores zero.
    fast : bool, optional
        Run in the course's fast mode (``BIPED_COURSE_FAST=1``), as the tests do.

    Returns
    -------
    dict
        ``{"notebook", "score", "max_score", "exercises": [{"id", "score", "max_score",
        "feedback"}], "seconds"}``: an exercise gets its points when its test cell (the
        instructor's, hidden tests included) ran without an error.

    Raises
    ------
    GradingError
        When the notebook cannot be read or has no instructor source.
    """
    from nbclient import NotebookClient
    from nbclient.exceptions import DeadKernelError
    t0 = time.perf_counter()
    root = Path(root or REPOSITORY)
    student = _read(path)
    src = _read(source_of(path, root))
    tests = [c for c in src.cells if is_test(c)]
    by_id = {_nbgrader(c)["grade_id"]: c for c in tests}
    nb = copy.deepcopy(student)
    present = set()
    for cell in nb.cells:
        gid = _nbgrader(cell).get("grade_id")
        if cell.cell_type == "code" and gid in by_id:
            cell.source = by_id[gid].source          # the instructor's tests, hidden ones too
            present.add(gid)
        tags = cell.get("metadata", {}).get("tags", [])
        if SKIP in tags:
            tags.remove(SKIP)
        if "raises-exception" in tags:
            tags.remove("raises-exception")
        if cell.cell_type == "code":
            cell.outputs, cell.execution_count = [], None
    died = None
    client = NotebookClient(
        nb, timeout=float(timeout), kernel_name="python3", allow_errors=True,
        interrupt_on_timeout=True,
        error_on_timeout={"ename": "CellTimeoutError",
                          "evalue": f"the cell ran longer than {timeout:g} s and was stopped",
                          "traceback": []},
        resources={"metadata": {"path": str(root / "notebooks")}})
    try:
        client.execute(env=kernel_env(fast))
    except DeadKernelError as exc:
        died = f"the kernel died ({exc})"
    except Exception as exc:                    # noqa: BLE001 - report, don't crash
        died = f"the notebook could not be run ({type(exc).__name__}: {exc})"
    ran = {_nbgrader(c).get("grade_id"): c for c in nb.cells if c.cell_type == "code"}
    exercises = []
    for test in tests:
        gid = _nbgrader(test)["grade_id"]
        pts = float(_nbgrader(test).get("points", 0))
        ex = {"id": exercise_id(gid), "score": 0.0, "max_score": pts, "feedback": ""}
        cell = ran.get(gid)
        if gid not in present:
            ex["feedback"] = "the exercise's test cell is missing from the notebook"
        elif cell.get("execution_count") is None and not cell.get("outputs"):
            ex["feedback"] = died or "the test cell did not run"
        else:
            err = _error_text(cell, timeout)
            if err is None:
                ex["score"], ex["feedback"] = pts, "passed"
            else:
                sol = ran.get(gid[:-len("_test")]) if gid.endswith("_test") else None
                sol_err = _error_text(sol, timeout) if sol is not None else None
                hint = _stdout(cell)
                parts = []
                if sol_err:
                    parts.append(f"the solution cell raised {sol_err}")
                parts.append(f"the test raised {err}")
                if hint:
                    parts.append(f"feedback: {hint}")
                ex["feedback"] = "; ".join(parts)
        exercises.append(ex)
    return {"notebook": str(path), "score": sum(e["score"] for e in exercises),
            "max_score": sum(e["max_score"] for e in exercises), "exercises": exercises,
            "seconds": round(time.perf_counter() - t0, 1)}
