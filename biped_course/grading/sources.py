"""The instructor's sources and the students' notebooks made from them (nbgrader's metadata, release)."""
from __future__ import annotations

import copy
import os
import re
from pathlib import Path

from ..config import course_source
from ..errors import GradingError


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
    folder = course_source(root) / SOURCES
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
    root = course_source(root)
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
    src = course_source(root) / SOURCES / name
    if not src.is_file() or not _SOURCE.match(name):
        known = ", ".join(p.name for p in sources(root)) or "none"
        raise GradingError(f"{name}: no instructor source {SOURCES}/{name} to grade it "
                           f"against (sources: {known})")
    return src
