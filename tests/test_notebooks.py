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


def test_nbmake_timeout_comes_from_conftest(request):
    """With nbmake loaded the notebooks get the 120 s cell timeout of the root
    conftest.py (pyproject no longer passes --nbmake-timeout, so pytest also runs
    without the plugin)."""
    config = request.config
    if not config.pluginmanager.hasplugin("nbmake"):
        assert not hasattr(config.option, "nbmake_timeout")
        return
    explicit = any(a.startswith("--nbmake-timeout") for a in config.invocation_params.args)
    if not explicit:
        assert config.option.nbmake_timeout == 120, \
            f"nbmake cell timeout {config.option.nbmake_timeout} s, expected 120 s"
    import tomllib
    from pathlib import Path
    pyproject = tomllib.loads((Path(__file__).resolve().parent.parent / "pyproject.toml").read_text())
    assert "nbmake" not in pyproject["tool"]["pytest"]["ini_options"].get("addopts", "")


def _relative_links(text):
    """Markdown link targets that are files of the repository (no URL, no anchor only)."""
    for target in re.findall(r"\]\(([^)\s]+)\)", text):
        if re.match(r"[a-z]+:", target) or target.startswith("#"):
            continue
        yield target.split("#")[0]


ROOT = NB.parent
DOCUMENTS = [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md")) + NOTEBOOKS


@pytest.mark.parametrize("path", DOCUMENTS, ids=lambda p: p.name)
def test_every_link_resolves_inside_the_repository(path):
    """The errata page and the chapters link one another; every relative link in the
    README, the errata page and the notebooks' markdown names a file in the repository,
    and none leaves it."""
    if path.suffix == ".ipynb":
        nb = json.loads(path.read_text())
        text = "\n".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "markdown")
    else:
        text = path.read_text()
    for target in _relative_links(text):
        resolved = (path.parent / target).resolve()
        assert resolved.is_relative_to(ROOT), f"{path.name} links {target} outside the repository"
        assert resolved.exists(), f"{path.name} links a missing {target}"


def test_errata_page_is_linked_from_readme_and_chapters():
    assert "docs/errata.md" in (ROOT / "README.md").read_text()
    linking = [p.name for p in NOTEBOOKS if "docs/errata.md" in p.read_text()]
    assert "00_start_here.ipynb" in linking and len(linking) >= 5, linking
