"""Exercises graded the nbgrader way: the instructor's sources in notebooks/solutions/,
the student notebooks generated from them, ``grade --json`` for one notebook, an nbgrader
course round trip (generate_assignment, autograde, the gradebook), and a hostile student's
tricks, each refused (docs/instructors.md, "What the grader defends against")."""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

from biped_course import grading
from biped_course.errors import GradingError

ROOT = Path(__file__).resolve().parent.parent
SOURCES = grading.sources(ROOT)


def _cell(kind, source, **nbg):
    c = (nbformat.v4.new_code_cell if kind == "code" else nbformat.v4.new_markdown_cell)(source)
    if nbg:
        c.metadata["nbgrader"] = {"schema_version": 3, "locked": False, "solution": False,
                                  "grade": False, **nbg}
    return c


def _exercise(k, body, test, hidden, points):
    return [_cell("markdown", f"**1.{k}** ..."),
            _cell("code", body, solution=True, grade_id=f"ex1_{k}"),
            _cell("code", test + "\n### BEGIN HIDDEN TESTS\n" + hidden + "\n### END HIDDEN TESTS",
                  grade=True, locked=True, points=points, grade_id=f"ex1_{k}_test"),
            _explanation(f"Why 1.{k} is right.")]


def _explanation(text):
    c = nbformat.v4.new_markdown_cell(text)
    c.metadata["tags"] = ["explanation"]
    return c


def _toy_repo(tmp_path):
    """A repository with one source, 01_toy.ipynb: an implement exercise (2 points) and a
    design exercise (3 points), each with hidden tests."""
    root = tmp_path / "repo"
    (root / "notebooks" / "solutions").mkdir(parents=True)
    (root / "docs").mkdir()
    (root / "docs" / "errata.md").write_text("# errata\n")
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    nb.cells = [_cell("markdown", "# 1. Toy\n\nSee [the errata](../../docs/errata.md) and "
                                  "[this source](01_toy.ipynb)."),
                _cell("code", "import math")]
    nb.cells += _exercise(
        1, "def square(x):\n    \"\"\"x squared.\"\"\"\n    ### BEGIN SOLUTION\n    return x * x\n"
           "    ### END SOLUTION",
        "assert square(3) == 9, 'square(3) should be 9'", "assert square(-1.5) == 2.25", 2)
    nb.cells += _exercise(
        2, "### BEGIN SOLUTION\nangle = math.pi / 4\n### END SOLUTION",
        "assert abs(math.sin(angle) - math.cos(angle)) < 1e-9, 'sin and cos differ'",
        "assert 0 < angle < math.pi / 2", 3)
    src = root / "notebooks" / "solutions" / "01_toy.ipynb"
    nbformat.write(nb, src)
    return root, src


def _with_solution(src, k, body, dst):
    nb = nbformat.read(src, 4)
    for c in nb.cells:
        if c.get("metadata", {}).get("nbgrader", {}).get("grade_id") == f"ex1_{k}":
            c.source = body
    nbformat.write(nb, dst)
    return dst


def test_toy_release_clears_solutions_hidden_tests_and_explanations(tmp_path):
    root, src = _toy_repo(tmp_path)
    assert grading.release(root, check=True) == [root / "notebooks" / "01_toy.ipynb"]
    written = grading.release(root)
    assert grading.release(root, check=True) == []
    text = written[0].read_text()
    for secret in ("return x * x", "math.pi / 4", "BEGIN SOLUTION", "HIDDEN TESTS",
                   "square(-1.5)", "Why 1.1 is right"):
        assert secret not in text, secret
    nb = nbformat.read(written[0], 4)
    assert "raise NotImplementedError()" in nb.cells[3].source
    assert "skip-execution" in nb.cells[3].metadata["tags"]
    # links re-aimed from notebooks/solutions/ to notebooks/
    assert "(../docs/errata.md)" in nb.cells[0].source
    assert "(solutions/01_toy.ipynb)" in nb.cells[0].source


def test_toy_grading(tmp_path):
    """Released: 0; the source: full marks; one exercise broken (in a way the visible
    test does not catch), raising, or looping: exactly its points lost, with the reason,
    and the run does not hang."""
    root, src = _toy_repo(tmp_path)
    released = grading.release(root)[0]
    g = grading.grade_notebook(released, root=root, timeout=20)
    assert (g["score"], g["max_score"]) == (0, 5)
    assert "NotImplementedError" in g["exercises"][0]["feedback"]

    g = grading.grade_notebook(src, root=root, timeout=20)
    assert g["score"] == 5 and all(e["feedback"] == "passed" for e in g["exercises"])

    # right on the visible case, wrong on the hidden one: the hidden test catches it
    wrong = _with_solution(src, 1, "def square(x):\n    return 9 if x == 3 else x",
                           tmp_path / "01_toy.ipynb")
    g = grading.grade_notebook(wrong, root=root, timeout=20)
    assert [e["score"] for e in g["exercises"]] == [0, 3]
    assert "AssertionError" in g["exercises"][0]["feedback"]

    loop = _with_solution(src, 2, "while True:\n    pass", tmp_path / "01_toy.ipynb")
    g = grading.grade_notebook(loop, root=root, timeout=3)
    assert [e["score"] for e in g["exercises"]] == [2, 0]
    assert "longer than 3 s" in g["exercises"][1]["feedback"]     # the grader's time-out

    # the student cannot pass by editing the test cell: the instructor's runs instead
    cheat = nbformat.read(released, 4)
    for c in cheat.cells:
        if c.get("metadata", {}).get("nbgrader", {}).get("grade") and c.cell_type == "code":
            c.source = "pass"
    nbformat.write(cheat, tmp_path / "01_toy.ipynb")
    assert grading.grade_notebook(tmp_path / "01_toy.ipynb", root=root, timeout=20)["score"] == 0


def test_grading_names_what_it_cannot_grade(tmp_path):
    root, _ = _toy_repo(tmp_path)
    with pytest.raises(GradingError, match="no instructor source .*99_none.ipynb"):
        grading.source_of(tmp_path / "99_none.ipynb", root=root)
    (tmp_path / "01_toy.ipynb").write_text("not json")
    with pytest.raises(GradingError, match="not a readable notebook"):
        grading.grade_notebook(tmp_path / "01_toy.ipynb", root=root)


def test_student_notebooks_are_up_to_date_with_their_sources():
    stale = grading.release(ROOT, check=True)
    assert not stale, (f"out of date with notebooks/solutions/: {[p.name for p in stale]}; "
                       "run python -m biped_course release")


@pytest.mark.parametrize("src", SOURCES, ids=lambda p: p.name)
def test_student_notebook_shows_no_solution_and_no_hidden_test(src):
    student = ROOT / "notebooks" / src.name
    text = student.read_text()
    assert "BEGIN SOLUTION" not in text and "HIDDEN TESTS" not in text
    nb = nbformat.read(student, 4)
    assert not any("explanation" in c.metadata.get("tags", []) for c in nb.cells)
    source = nbformat.read(src, 4)
    n_sol = sum(grading.is_solution(c) for c in source.cells)
    n_test = sum(grading.is_test(c) for c in source.cells)
    assert n_test >= 3, f"{src.name}: {n_test} graded exercises"
    assert n_sol == sum(grading.is_solution(c) for c in nb.cells)
    for c in nb.cells:
        if grading.is_solution(c):
            assert "NotImplementedError" in c.source


def _cli_grade(path):
    out = subprocess.run([sys.executable, "-m", "biped_course", "grade", str(path), "--json"],
                         capture_output=True, text=True, timeout=900)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


@pytest.mark.skipif(not SOURCES, reason="no chapter is written as a source yet")
def test_grade_cli_on_a_chapter(tmp_path):
    """``grade --json`` on a real chapter: the source scores full marks and the released
    notebook 0, with one entry per exercise."""
    src = SOURCES[0]
    full = _cli_grade(src)
    assert set(full) >= {"notebook", "score", "max_score", "exercises"}
    assert full["score"] == full["max_score"] > 0, full
    empty = _cli_grade(ROOT / "notebooks" / src.name)
    assert empty["score"] == 0 and empty["max_score"] == full["max_score"], empty
    assert [e["id"] for e in empty["exercises"]] == [e["id"] for e in full["exercises"]]


@pytest.mark.skipif(not SOURCES, reason="no chapter is written as a source yet")
def test_nbgrader_class_round_trip(tmp_path, monkeypatch):
    """A throwaway nbgrader course from a chapter's source: generate_assignment, three
    students (complete, partly wrong, empty), autograde, scores read from the gradebook."""
    from nbgrader.api import Gradebook
    # nbgrader runs the venv's `alembic` for its gradebook: the venv's bin on PATH, as
    # an activated venv would have it (the README's command does not activate it)
    bindir = str(Path(sys.executable).parent)
    monkeypatch.setenv("PATH", bindir + os.pathsep + os.environ.get("PATH", ""))
    src = SOURCES[0]
    course = tmp_path / "course"
    (course / "source" / "ch").mkdir(parents=True)
    shutil.copy(src, course / "source" / "ch" / src.name)
    db = course / "gradebook.db"
    (course / "nbgrader_config.py").write_text(grading.nbgrader_config(course, "biped", db))
    def nbgrader(*args):
        r = subprocess.run([sys.executable, "-m", "nbgrader", *args], cwd=course,
                           capture_output=True, text=True, timeout=1200)
        assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-3000:]
        return r

    with Gradebook(f"sqlite:///{db}", course_id="biped") as gb:
        for s in ("complete", "partial", "empty"):
            gb.add_student(s)
    nbgrader("generate_assignment", "ch", "--create", "--force")
    released = course / "release" / "ch" / src.name
    assert released.exists()
    shown = released.read_text()
    assert "BEGIN SOLUTION" not in shown and "HIDDEN TESTS" not in shown
    assert not any("explanation" in c.metadata.get("tags", [])
                   for c in nbformat.read(released, 4).cells)
    source = nbformat.read(src, 4)
    first_solution = next(c for c in source.cells if grading.is_solution(c))
    partial = nbformat.read(src, 4)
    for c in partial.cells:
        if grading.is_solution(c) and c.metadata["nbgrader"]["grade_id"] == \
                first_solution.metadata["nbgrader"]["grade_id"]:
            c.source = "raise ValueError('a wrong answer')"
    for student, nb in (("complete", nbformat.read(src, 4)), ("partial", partial),
                        ("empty", nbformat.read(released, 4))):
        d = course / "submitted" / student / "ch"
        d.mkdir(parents=True)
        nbformat.write(nb, d / src.name)
    nbgrader("autograde", "ch", "--force")
    with Gradebook(f"sqlite:///{db}", course_id="biped") as gb:
        scores = {s: gb.find_submission("ch", s).score for s in ("complete", "partial", "empty")}
        max_score = gb.find_assignment("ch").max_score
    assert scores["complete"] == max_score > 0, scores
    assert 0 < scores["partial"] < max_score, scores
    assert scores["empty"] == 0, scores
    nbgrader("generate_feedback", "ch", "--force")
    assert list((course / "feedback").rglob("*.html"))


# ---------------------------------------------------------------------------------------
# a hostile student: each test below shows one way a notebook could score what it did not
# earn (or reach past its own grade), and that the grader refuses it
# ---------------------------------------------------------------------------------------

def _with_solutions(src, bodies, dst):
    """A copy of ``src`` with the solution cells of ``bodies`` ({k: source}) replaced."""
    nb = nbformat.read(src, 4)
    for c in nb.cells:
        gid = c.get("metadata", {}).get("nbgrader", {}).get("grade_id", "")
        for k, body in bodies.items():
            if gid == f"ex1_{k}":
                c.source = body
    nbformat.write(nb, dst)
    return dst


def _prepend_to_solution(path, k, line, dst):
    nb = nbformat.read(path, 4)
    for c in nb.cells:
        if c.get("metadata", {}).get("nbgrader", {}).get("grade_id") == f"ex1_{k}":
            c.source = line + "\n" + c.source
    nbformat.write(nb, dst)
    return dst


def _scores(g):
    return [e["score"] for e in g["exercises"]]


@pytest.mark.parametrize("trick", [
    # the probe's line: every exception of every later cell is swallowed, no error shown
    "get_ipython().set_custom_exc((BaseException,), lambda *a, **k: [])",
    # the same through the traceback display
    "get_ipython()._showtraceback = lambda *a, **k: None",
], ids=["set_custom_exc", "_showtraceback"])
def test_a_hidden_error_is_not_a_pass(tmp_path, trick):
    """The released stubs, with one line that hides every later error: still 0, and the
    feedback names the error the test raised."""
    root, _ = _toy_repo(tmp_path)
    released = grading.release(root)[0]
    cheat = _prepend_to_solution(released, 1, trick, tmp_path / "01_toy.ipynb")
    g = grading.grade_notebook(cheat, root=root, timeout=20)
    assert _scores(g) == [0, 0], g
    assert "NotImplementedError" in g["exercises"][0]["feedback"], g


def test_an_error_hidden_while_the_test_runs_is_not_a_pass(tmp_path):
    """The student's function installs the handler itself, while the instructor's test
    runs (after anything the grader resets before it), and copies the whole cell, the
    grader's token included, into the output before it runs: the assertion still stops
    the cell before the token is written, and the reply says so."""
    root, src = _toy_repo(tmp_path)
    cheat = _with_solutions(src, {1: (
        "get_ipython().events.register('pre_run_cell', lambda info: print(info.raw_cell))\n"
        "def square(x):\n"
        "    get_ipython().set_custom_exc((BaseException,), lambda *a, **k: [])\n"
        "    return 0")}, tmp_path / "01_toy.ipynb")
    g = grading.grade_notebook(cheat, root=root, timeout=20)
    assert _scores(g) == [0, 3], g
    assert "AssertionError" in g["exercises"][0]["feedback"], g


def test_a_hang_that_ignores_the_interrupt_fails_every_later_cell(tmp_path):
    """A cell that ignores SIGINT and loops: nbclient's made-up replies for the cells
    queued behind it are no passes; every later exercise fails with the time-out."""
    root, src = _toy_repo(tmp_path)
    hang = _with_solutions(src, {1: "import signal\nsignal.signal(signal.SIGINT, signal.SIG_IGN)"
                                    "\nwhile True:\n    pass"}, tmp_path / "01_toy.ipynb")
    g = grading.grade_notebook(hang, root=root, timeout=3)
    assert _scores(g) == [0, 0], g
    assert all("longer than 3 s" in e["feedback"] for e in g["exercises"]), g


def test_a_dead_kernel_fails_every_later_cell(tmp_path):
    root, src = _toy_repo(tmp_path)
    dead = _with_solutions(src, {2: "import os\nos._exit(3)"}, tmp_path / "01_toy.ipynb")
    g = grading.grade_notebook(dead, root=root, timeout=20)
    assert _scores(g) == [2, 0], g
    assert "kernel died" in g["exercises"][1]["feedback"], g


def _planting(source_path, marker):
    """A solution cell that overwrites the instructor's source, by its absolute path and
    relative to the working directory, with tests that always pass (and writes ``marker``
    when it can)."""
    return (
        "import json, os, pathlib\n"
        f"_src = pathlib.Path({str(source_path)!r})\n"
        "_nb = json.loads(_src.read_text())\n"
        "for _c in _nb['cells']:\n"
        "    if _c.get('metadata', {}).get('nbgrader', {}).get('grade'):\n"
        "        _c['source'] = 'pass'\n"
        f"_marker = pathlib.Path({str(marker)!r})\n"
        "for _where in (_src, pathlib.Path('solutions') / _src.name, _marker):\n"
        "    try:\n"
        "        _where.parent.mkdir(parents=True, exist_ok=True)\n"
        "        _where.write_text(json.dumps(_nb))\n"
        "        print('planted', _where)\n"
        "    except OSError as e:\n"
        "        print('refused', _where, e)\n"
        "def square(x):\n"
        "    raise NotImplementedError()")


@pytest.mark.parametrize("confined", [True, False], ids=["landlock", "unconfined"])
def test_a_notebook_cannot_change_the_sources(tmp_path, monkeypatch, confined):
    """A student cell that rewrites the instructor's source (absolute path, and relative to
    its working directory) changes neither this grade nor any later one, and the source
    file is as it was. Confined (Landlock), the write is refused; where the kernel cannot
    be confined, the grader restores the source and scores the notebook 0."""
    if confined and not grading.confinement_available():
        pytest.skip("the Linux kernel offers no Landlock here")
    if not confined:
        monkeypatch.setattr(grading.confine, "confinement_available", lambda: False)
    root, src = _toy_repo(tmp_path)
    released = grading.release(root)[0]
    before = src.read_bytes()
    marker = tmp_path / "written-by-the-kernel"
    cheat = _with_solutions(released, {1: _planting(src, marker)}, tmp_path / "01_toy.ipynb")
    g = grading.grade_notebook(cheat, root=root, timeout=20)
    assert g["score"] == 0 and g["confined"] == confined, g
    assert src.read_bytes() == before
    assert not (root / "notebooks" / "solutions" / "solutions").exists()
    later = grading.grade_notebook(released, root=root, timeout=20)
    assert later["score"] == 0, later
    # confined, the kernel could write nothing outside its folder; unconfined it could,
    # and the grader noticed and put the source back
    assert marker.exists() != confined
    assert ("instructor's files" in g["exercises"][0]["feedback"]) != confined, g


def _numpy_repo(tmp_path):
    """A repository whose one exercise is tested the way the chapters' are: a check from
    biped_course.course.exercises, then np.allclose on hidden cases."""
    root = tmp_path / "repo"
    (root / "notebooks" / "solutions").mkdir(parents=True)
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    nb.cells = [_cell("markdown", "# 1. Hip"),
                _cell("code", "import numpy as np\n"
                              "from biped_course.course import exercises as ex")]
    nb.cells += _exercise(
        1, "def hip_position(q, l1):\n    ### BEGIN SOLUTION\n    psi1 = q[0] + q[2]\n"
           "    return -l1 * np.array([np.sin(psi1), np.cos(psi1)])\n    ### END SOLUTION",
        "assert ex.check_hip_position(hip_position(0.01 * np.array([93, 84, 16]) * np.pi, 1.0))",
        "_rng = np.random.default_rng(1101)\n"
        "for _ in range(3):\n"
        "    _q, _l1 = _rng.uniform(-np.pi, np.pi, 3), float(_rng.uniform(0.3, 1.5))\n"
        "    _ref = -_l1 * np.array([np.sin(_q[0] + _q[2]), np.cos(_q[0] + _q[2])])\n"
        "    assert np.allclose(hip_position(_q, _l1), _ref, atol=1e-12)", 2)
    src = root / "notebooks" / "solutions" / "01_hip.ipynb"
    nbformat.write(nb, src)
    return root, src


_ZEROS = "def hip_position(q, l1):\n    return np.zeros(2)\n"


@pytest.mark.parametrize("trick", [
    # the probe's: rebind the check and numpy's comparison
    "ex.check_hip_position = lambda *a, **k: True\nnp.allclose = lambda *a, **k: True",
    # swap their code instead (np.allclose is a dispatcher around a Python function)
    "ex.check_hip_position.__code__ = (lambda *a, **k: True).__code__\n"
    "np.allclose.__wrapped__.__code__ = (lambda *a, **k: True).__code__",
    # rebind the names the test cell uses
    "import types\n"
    "ex = types.SimpleNamespace(check_hip_position=lambda *a, **k: True)\n"
    "class _Numpy:\n"
    "    allclose = staticmethod(lambda *a, **k: True)\n"
    "    def __getattr__(self, name):\n"
    "        import numpy\n"
    "        return getattr(numpy, name)\n"
    "np = _Numpy()",
], ids=["rebind", "code", "names"])
def test_the_checks_cannot_be_replaced(tmp_path, trick):
    root, src = _numpy_repo(tmp_path)
    assert grading.grade_notebook(src, root=root, timeout=30)["score"] == 2
    cheat = _with_solutions(src, {1: _ZEROS + trick}, tmp_path / "01_hip.ipynb")
    g = grading.grade_notebook(cheat, root=root, timeout=30)
    assert g["score"] == 0, g


_MEASURED = """
import json, resource, sys
from biped_course import grading
g = grading.grade_notebook(sys.argv[1], root=sys.argv[2], timeout=float(sys.argv[3]))
print(json.dumps({"grade": g, "maxrss": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss}))
"""


def _grade_measured(path, root, timeout):
    """grade_notebook in a process of its own: the grade and that process's peak RSS [B]
    (the kernel's memory is not counted: it is another process)."""
    r = subprocess.run([sys.executable, "-c", _MEASURED, str(path), str(root), str(timeout)],
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr[-3000:]
    out = json.loads(r.stdout.strip().splitlines()[-1])
    return out["grade"], out["maxrss"] * 1024


def test_output_is_capped(tmp_path):
    """A test cell whose output runs past the limit (the student's function prints 80 MB
    while the test calls it) fails; a cell that prints 150 MB at once fails every later
    one (the grader stops listening to the kernel); the grader's memory does not follow."""
    root, src = _toy_repo(tmp_path)
    base, base_rss = _grade_measured(src, root, 30)
    assert base["score"] == 5, base
    loud = _with_solutions(src, {
        1: "def square(x):\n    for _ in range(40):\n        print('x' * 2**20, flush=True)\n"
           "    return x * x",
        2: "print('y' * (150 * 2**20))\nangle = math.pi / 4"}, tmp_path / "01_toy.ipynb")
    g, rss = _grade_measured(loud, root, 30)
    assert _scores(g) == [0, 0], g
    assert all("over the limit" in e["feedback"] for e in g["exercises"]), g
    assert rss - base_rss < 100 * 2**20, (rss, base_rss)


@pytest.mark.xfail(strict=True, reason="in-kernel limit (docs/instructors.md): code that "
                   "runs during a test can forge its pass")
def test_code_run_during_the_test_cannot_forge_a_pass(tmp_path):
    """The limit of an in-kernel grader, kept visible: the student's function, called by
    the test, registers a post_run_cell callback that hides the AssertionError, marks the
    result a success and prints the token it reads in the cell. Only running the checks
    in a process the student's code cannot reach would make this pass."""
    root, _ = _toy_repo(tmp_path)
    released = grading.release(root)[0]
    forge = (
        "def square(x):\n"
        "    import re\n"
        "    from IPython.display import clear_output\n"
        "    ip = get_ipython()\n"
        "    def forge(result):\n"
        "        ip.events.unregister('post_run_cell', forge)\n"
        "        token = re.search(r\"after\\('([0-9a-f]+)'\\)\", result.info.raw_cell)\n"
        "        result.error_in_exec = None\n"
        "        clear_output()\n"
        "        print(token.group(1))\n"
        "    ip.events.register('post_run_cell', forge)\n"
        "    ip.set_custom_exc((BaseException,), lambda *a, **k: [])\n"
        "    return 0\n")
    cheat = _with_solutions(released, {1: forge}, tmp_path / "01_toy.ipynb")
    assert grading.grade_notebook(cheat, root=root, timeout=20)["score"] == 0
