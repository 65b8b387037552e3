"""Exercises graded the nbgrader way: the instructor's sources in notebooks/solutions/,
the student notebooks generated from them, ``grade --json`` for one notebook, and an
nbgrader course round trip (generate_assignment, autograde, the gradebook)."""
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
