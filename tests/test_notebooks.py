"""Notebooks are committed with outputs stripped, and 00_start_here links what exists."""
import json
import re
from pathlib import Path

import pytest

NB = Path(__file__).resolve().parent.parent / "notebooks"
NOTEBOOKS = sorted(NB.glob("*.ipynb")) + sorted((NB / "solutions").glob("*.ipynb"))


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_outputs_stripped(path):
    nb = json.loads(path.read_text())
    for cell in nb["cells"]:
        if cell["cell_type"] == "code":
            assert not cell.get("outputs"), f"{path.name}: a cell has outputs"
            assert cell.get("execution_count") is None, f"{path.name}: execution count"


def test_start_here_links_exist():
    text = (NB / "00_start_here.ipynb").read_text()
    for target in re.findall(r"\]\(([^)#]+\.ipynb)", text):
        assert (NB / target).exists(), f"00_start_here links a missing {target}"
