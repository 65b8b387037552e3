"""The course reads as a textbook: every chapter from 1 to the last before the dashboard
has at least 1,500 words of prose in its markdown cells, derivations in display math,
and the package's diagrams where the text needs them.

Run as a script to print the counts: ``python tests/test_textbook.py [NOTEBOOK ...]``.
"""
import json
import re
import sys
from pathlib import Path

import pytest

NB = Path(__file__).resolve().parent.parent / "notebooks"
#: the textbook chapters (00 is the start page and the last one the dashboard)
CHAPTERS = sorted(p for p in NB.glob("[0-9][0-9]_*.ipynb")
                  if p.name[:2] not in ("00", "11"))
MIN_WORDS = 1500


def _markdown(nb):
    return [("".join(c["source"]) if isinstance(c["source"], list) else c["source"])
            for c in nb["cells"] if c["cell_type"] == "markdown"]


def _code(nb):
    return "\n".join(("".join(c["source"]) if isinstance(c["source"], list) else c["source"])
                     for c in nb["cells"] if c["cell_type"] == "code")


def prose_words(nb):
    """Words of explanation: markdown without display or inline math, code spans,
    HTML tags and link targets."""
    n = 0
    for s in _markdown(nb):
        s = re.sub(r"\$\$.*?\$\$", " ", s, flags=re.S)
        s = re.sub(r"\\begin\{(align|equation)\*?\}.*?\\end\{\1\*?\}", " ", s, flags=re.S)
        s = re.sub(r"\$[^$\n]*\$", " ", s)
        s = re.sub(r"`[^`]*`", " ", s)
        s = re.sub(r"<[^>]+>", " ", s)
        s = re.sub(r"\]\([^)]*\)", "]", s)
        n += len(re.findall(r"[A-Za-z][A-Za-z'’\-]*", s))
    return n


def display_equations(nb):
    """Display-math blocks ($$ ... $$) in the markdown cells."""
    return sum(len(re.findall(r"\$\$.*?\$\$", s, flags=re.S)) for s in _markdown(nb))


def stats(path):
    nb = json.loads(Path(path).read_text())
    return {"words": prose_words(nb), "equations": display_equations(nb)}


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_chapter_has_textbook_prose(path):
    s = stats(path)
    assert s["words"] >= MIN_WORDS, f"{path.name}: {s['words']} words of prose"
    assert s["equations"] >= 3, f"{path.name}: {s['equations']} display equations"


def test_counts_are_of_prose_only():
    nb = {"cells": [{"cell_type": "markdown", "source": "One two $x^2$ `code` $$a=b$$ three"},
                    {"cell_type": "code", "source": "four five six"}]}
    assert prose_words(nb) == 3 and display_equations(nb) == 1


def test_the_three_diagrams_are_drawn_by_the_package():
    """The coordinates of dof 3 and dof 5 (thesis figs 2.3/2.4), the hybrid system
    (fig. 2.2) and the closed loop (figs 2.8/3.1) are drawn by package functions."""
    code = {p.name: _code(json.loads(p.read_text())) for p in CHAPTERS}
    allcode = "\n".join(code.values())
    assert re.search(r"diagrams\.coordinates_figure\(\s*(dof\s*=\s*)?3", allcode)
    assert re.search(r"diagrams\.coordinates_figure\(\s*(dof\s*=\s*)?5", allcode)
    assert "blocks.hybrid_system(" in allcode
    assert "blocks.closed_loop(" in allcode


if __name__ == "__main__":
    for p in (sys.argv[1:] or CHAPTERS):
        print(f"{Path(p).name:32s} {stats(p)}")
