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
notebook in a fresh kernel, in a throwaway folder (confined by Landlock where Linux has
it), with a time limit on every cell and a cap on the output it collects, and gives each
exercise its points when its test cell ran to its end (the reply "ok", no error shown, and
the cell's own token, drawn for the run, printed by its last statement), else zero with
the reason.  What the tests rely on is put back as it was before each of them.
docs/instructors.md, "What the grader defends against", gives the threat model.  The same
sources serve an nbgrader course (``nbgrader generate_assignment``, ``autograde``,
``generate_feedback``, the formgrader): see docs/instructors.md.
"""
from .confine import confinement_available
from .runner import (CACHE_COPY_LIMIT, MESSAGE_LIMIT, OTHER_OUTPUT_LIMIT, OUTPUT_LIMIT,
                     SETUP_TIMEOUT, grade_notebook)
from .sources import (ASSIGNMENT_PREPROCESSORS, EXPLANATION, SKIP, SOURCES, DropExplanations,
                      exercise_id, is_solution, is_test, nbgrader_config, release, source_of,
                      sources, student_version)

__all__ = ["ASSIGNMENT_PREPROCESSORS", "CACHE_COPY_LIMIT", "DropExplanations", "EXPLANATION",
           "MESSAGE_LIMIT", "OTHER_OUTPUT_LIMIT", "OUTPUT_LIMIT", "SETUP_TIMEOUT", "SKIP",
           "SOURCES", "confinement_available", "exercise_id", "grade_notebook", "is_solution",
           "is_test", "nbgrader_config", "release", "source_of", "sources", "student_version"]
