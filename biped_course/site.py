"""The course as a static HTML site: ``python -m biped_course site --out DIR``.

Every chapter of ``notebooks/`` (``NN_*.ipynb``, in order) is executed in a fresh kernel
of its own by nbclient, the executor behind ``jupyter nbconvert --execute`` (the exercise
cells, tagged ``skip-execution`` in the student notebooks, are shown unrun), and exported
by nbconvert's ``lab`` HTML template.  The solutions of ``notebooks/solutions/`` follow,
shown as written without running them and without the instructor's hidden tests.  The pages need nothing but a browser:

- figures are embedded in the page as ``data:`` URIs, and animations
  (``FuncAnimation.to_jshtml``) carry their frames with them;
- an interactive panel (ipywidgets) cannot run without a kernel: its place shows a note
  saying so, followed by what the panel showed when the site was built (its text and
  figures, taken from the widget state nbclient records);
- links between notebooks (``05_lqr.ipynb``) become links between pages
  (``05_lqr.html``); ``../docs/errata.md`` becomes the site's ``errata.html``, rendered
  from ``docs/errata.md`` with mistune (the Markdown parser nbconvert itself uses);
- ``index.html`` lists every chapter in order with the title of its first cell, then
  the solutions and the errata; every page has a bar with the index, the previous and
  the next chapter.

Equations are typeset by MathJax 2.7, copied into the site (``DIR/mathjax/``) from the
``jupyter-server-mathjax`` package, so the pages typeset their equations offline too;
``mathjax_url`` names another copy instead (nbconvert's CDN address is the fallback
when the package is missing).

A notebook that fails to execute fails the build with a :class:`~biped_course.errors.
SiteError` that names the notebook, the cell and its error, unless errors are allowed,
in which case the page shows the error and the build lists it among its warnings.
"""
from __future__ import annotations

import html
import os
import posixpath
import re
import time
from dataclasses import dataclass, field
from pathlib import Path

from .config import course_source
from .errors import SiteError

#: the repository the package was loaded from (an editable install or a checkout)
#: the errata page's source, relative to the repository
ERRATA = "docs/errata.md"
#: the MathJax configuration the pages load (TeX input, HTML-CSS output, Safe mode)
MATHJAX_CONFIG = "TeX-AMS-MML_HTMLorMML-full,Safe"
#: nbconvert's MathJax 2.7 default, used when jupyter-server-mathjax is not installed
MATHJAX_CDN = ("https://cdnjs.cloudflare.com/ajax/libs/mathjax/2.7.7/latest.js"
               "?config=TeX-AMS_CHTML-full,Safe")
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
WIDGET_STATE = "application/vnd.jupyter.widget-state+json"
_CHAPTER = re.compile(r"^\d\d_.+\.ipynb$")
_SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.-]*:")
_BAR_SLOT = "<!-- biped_course: the course bar -->"
_HREF = re.compile(r"""(<a\s[^>]*?\bhref\s*=\s*)(["'])(.*?)\2""", re.IGNORECASE | re.DOTALL)

# ---------------------------------------------------------------------------------------
# the page template (nbconvert's lab template with a course bar, no require.js from a CDN)
# ---------------------------------------------------------------------------------------
_CSS = """
.course-bar { position: sticky; top: 0; z-index: 10; display: flex; gap: 1.5em;
  flex-wrap: wrap; align-items: baseline; padding: 0.5em 1em; margin-bottom: 1em;
  background: #f3f5f7; border-bottom: 1px solid #d0d7de;
  font-family: var(--jp-ui-font-family, sans-serif); font-size: 14px; }
.course-bar a { text-decoration: none; color: #0b5cad; }
.course-bar .course-home { font-weight: bold; }
.course-bar .course-next { margin-left: auto; }
.course-widget { border: 1px solid #d0d7de; border-left: 4px solid #b7791f;
  background: #fffbf2; padding: 0.6em 0.9em; margin: 0.3em 0; }
.course-widget-note { font-style: italic; color: #5c4a1e; margin-bottom: 0.4em; }
.course-widget-html { margin: 0.2em 0; }
"""

_TEMPLATE = r"""{%- extends 'index.html.j2' -%}
{%- block html_head_js_requirejs -%}{%- endblock html_head_js_requirejs -%}
{% block extra_css %}
<style type="text/css">{{ resources.course_css }}</style>
{% endblock extra_css %}
{%- block body_header -%}
{{ super() }}
{{ resources.course_bar }}
{%- endblock body_header -%}
{% block error -%}
<div class="jp-RenderedText jp-OutputArea-output course-error" data-mime-type="application/vnd.jupyter.stderr">
<pre>
{{- super() -}}
</pre>
</div>
{%- endblock error %}
"""

_SHELL = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8" />
<meta name="viewport" content="width=device-width, initial-scale=1.0">
<title>{title}</title>
<style type="text/css">
body {{ font-family: -apple-system, "Segoe UI", Roboto, Helvetica, Arial, sans-serif;
  line-height: 1.5; margin: 0; color: #1f2328; }}
main {{ max-width: 72em; margin: 0 auto; padding: 0 1.5em 3em; }}
table {{ border-collapse: collapse; margin: 1em 0; }}
th, td {{ border: 1px solid #d0d7de; padding: 0.35em 0.6em; vertical-align: top; }}
th {{ background: #f6f8fa; }}
code {{ background: #f6f8fa; padding: 0.1em 0.3em; border-radius: 3px;
  overflow-wrap: anywhere; }}
ul.course-chapters {{ list-style: none; padding-left: 1em; }}
ul.course-chapters li {{ margin: 0.3em 0; }}
{css}
</style>
</head>
<body>
{bar}
<main>
{body}
</main>
</body>
</html>
"""


@dataclass
class Page:
    """One notebook of the course and its page in the site.

    Parameters
    ----------
    source : pathlib.Path
        The notebook.
    href : str
        The page's path inside the site, with ``/`` separators (``05_lqr.html``,
        ``solutions/05_solutions.html``).
    title : str
        The first heading of the notebook's first Markdown cell.
    kind : str
        ``"chapter"`` or ``"solution"``.
    """

    source: Path
    href: str
    title: str
    kind: str


@dataclass
class SiteResult:
    """What a site build wrote and found.

    Parameters
    ----------
    out : pathlib.Path
        The site's folder.
    pages : list of Page
        The notebook pages, chapters in order, then solutions.
    seconds : dict
        Execution wall time of each notebook [s], by page ``href``.
    warnings : list of str
        Links that point outside the site and errors shown on pages (with
        ``allow_errors``); empty for a clean build.
    wall : float
        The build's wall time [s].
    """

    out: Path
    pages: list
    seconds: dict = field(default_factory=dict)
    warnings: list = field(default_factory=list)
    wall: float = 0.0

    def files(self):
        """Every file of the site, relative to its folder.

        Returns
        -------
        list of str
            The paths, with ``/`` separators, sorted.
        """
        return sorted(p.relative_to(self.out).as_posix() for p in self.out.rglob("*")
                      if p.is_file())


# ---------------------------------------------------------------------------------------
# the notebooks
# ---------------------------------------------------------------------------------------
def notebook_title(path):
    """The title of a notebook: the first heading of its first Markdown cell.

    Parameters
    ----------
    path : str or pathlib.Path
        The notebook.

    Returns
    -------
    str
        The heading's text without the ``#`` marks, or the file's stem when the first
        Markdown cell has no heading.
    """
    import nbformat
    nb = nbformat.read(str(path), as_version=4)
    for cell in nb.cells:
        if cell.cell_type != "markdown":
            continue
        for line in cell.source.splitlines():
            m = re.match(r"^\s{0,3}#{1,6}\s+(.+?)\s*#*\s*$", line)
            if m:
                return m.group(1).strip()
        break
    return Path(path).stem


def course_pages(source=None):
    """The course's notebooks in reading order, each with its page in the site.

    Parameters
    ----------
    source : str or pathlib.Path, optional
        The repository (holding ``notebooks/``); default the one the package was
        loaded from.

    Returns
    -------
    list of Page
        The chapters ``notebooks/NN_*.ipynb`` sorted by name, then the solutions
        ``notebooks/solutions/*.ipynb`` sorted by name.

    Raises
    ------
    SiteError
        When ``source`` has no ``notebooks/`` folder or it holds no chapter.
    """
    root = course_source(source)
    nbdir = root / "notebooks"
    if not nbdir.is_dir():
        raise SiteError(f"{nbdir}: no notebooks folder (pass the repository's root as the "
                        "source)")
    chapters = sorted(p for p in nbdir.glob("*.ipynb") if _CHAPTER.match(p.name))
    if not chapters:
        raise SiteError(f"{nbdir}: no chapter notebooks (NN_name.ipynb)")
    pages = [Page(p, p.stem + ".html", notebook_title(p), "chapter") for p in chapters]
    pages += [Page(p, f"solutions/{p.stem}.html", notebook_title(p), "solution")
              for p in sorted((nbdir / "solutions").glob("*.ipynb"))]
    return pages


def kernel_env(fast):
    """The environment of the kernels: the build's own, with fast mode set or unset.

    Parameters
    ----------
    fast : bool
        True sets ``BIPED_COURSE_FAST=1`` (what CI uses); False removes it, so the
        notebooks run in full.

    Returns
    -------
    dict
        The environment variables.
    """
    env = dict(os.environ)
    if fast:
        env["BIPED_COURSE_FAST"] = "1"
    else:
        env.pop("BIPED_COURSE_FAST", None)
    return env


def _first_line(src):
    for line in src.splitlines():
        if line.strip():
            return line.strip()[:100]
    return ""


def _cell_errors(nb):
    """(index, cell, ename, evalue) of every error output of an executed notebook."""
    out = []
    for i, cell in enumerate(nb.cells):
        for o in cell.get("outputs", []):
            if o.get("output_type") == "error":
                out.append((i, cell, o.get("ename", "Error"), o.get("evalue", "")))
    return out


def _describe(name, i, cell, what):
    cid = f" (id {cell.get('id')})" if cell.get("id") else ""
    return f"{name}: cell {i}{cid} `{_first_line(cell.source)}`: {what}"


def execute_notebook(path, fast=False, timeout=600, allow_errors=False, name=None):
    """Execute a notebook top to bottom in a fresh kernel, in the notebook's folder.

    Parameters
    ----------
    path : str or pathlib.Path
        The notebook.
    fast : bool, optional
        Run the kernel with ``BIPED_COURSE_FAST=1`` (see :func:`kernel_env`).
    timeout : float, optional
        The longest a single cell may run [s].
    allow_errors : bool, optional
        Go on past a cell that raises (its error stays in the outputs) instead of
        failing.
    name : str, optional
        How messages name the notebook; default its path.

    Returns
    -------
    tuple
        ``(notebook, seconds)``: the executed ``nbformat.NotebookNode`` with the widget
        state recorded in its metadata, and the wall time [s].

    Raises
    ------
    SiteError
        When a cell raises (without ``allow_errors``), runs longer than ``timeout``, or
        the kernel dies; the message names the notebook, the cell (index, id and first
        line) and the error.
    """
    import nbformat
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError, CellTimeoutError, DeadKernelError
    path = Path(path)
    name = name or str(path)
    nb = nbformat.read(str(path), as_version=4)
    current = {"i": None}

    def on_cell_start(cell, cell_index):
        current["i"] = cell_index

    client = NotebookClient(nb, timeout=timeout, kernel_name="python3",
                            allow_errors=allow_errors, store_widget_state=True,
                            resources={"metadata": {"path": str(path.parent)}},
                            on_cell_start=on_cell_start)
    t0 = time.perf_counter()
    try:
        client.execute(env=kernel_env(fast))
    except CellExecutionError as exc:
        errs = _cell_errors(nb)
        if errs:
            i, cell, ename, evalue = errs[0]
            raise SiteError(_describe(name, i, cell, f"{ename}: {evalue}")) from None
        raise SiteError(f"{name}: {str(exc).strip().splitlines()[-1]}") from None
    except CellTimeoutError:
        i = current["i"]
        raise SiteError(_describe(name, i, nb.cells[i], f"still running after {timeout:g} s "
                                  "(the cell timeout; --timeout sets it)")) from None
    except DeadKernelError as exc:
        i = current["i"]
        where = _describe(name, i, nb.cells[i], "") if i is not None else f"{name}: "
        raise SiteError(f"{where}the kernel died ({exc})") from None
    return nb, time.perf_counter() - t0


def solution_page(path):
    """A solutions notebook as its page shows it: not executed, hidden tests left out.

    Parameters
    ----------
    path : str or pathlib.Path
        The notebook in ``notebooks/solutions/``.

    Returns
    -------
    nbformat.NotebookNode
        The notebook with nbgrader's hidden tests cleared, outputs cleared, and a first
        cell saying that the page shows the code without running it.
    """
    import nbformat
    nb = nbformat.read(str(path), as_version=4)
    try:
        from nbgrader.preprocessors import ClearHiddenTests, ClearOutput
    except ImportError:                         # pragma: no cover - nbgrader is a dependency
        pass
    else:
        nb, _ = ClearHiddenTests().preprocess(nb, {})
        nb, _ = ClearOutput().preprocess(nb, {})
    nb.cells.insert(0, nbformat.v4.new_markdown_cell(
        "*The solutions as the instructor wrote them, shown without running them (the "
        "hidden grading tests are left out). Open the notebook in JupyterLab to run it.*"))
    return nb


# ---------------------------------------------------------------------------------------
# widgets: what a static page can show of them
# ---------------------------------------------------------------------------------------
def freeze_widgets(nb, notebook_name="the notebook"):
    """Replace every interactive panel's output by a note and a snapshot of it.

    A static page has no kernel, so sliders and buttons cannot work.  Each output
    that displays a widget becomes a note saying so, followed by the panel's HTML
    texts (status lines) and the outputs of its ``Output`` widgets (figures), as they
    stood when execution ended.  The widget state is removed from the metadata, so the
    page loads no widget manager.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        An executed notebook (changed in place).
    notebook_name : str, optional
        The notebook's file name, for the note ("open ... in JupyterLab").

    Returns
    -------
    int
        The number of widget outputs replaced.
    """
    import nbformat
    meta = nb.metadata.pop("widgets", {}) or {}
    state = (meta.get(WIDGET_STATE) or {}).get("state", {})
    count = 0

    def snapshot(model_id, seen, items):
        """Append ("html", text) and ("output", output) of a widget and its children to
        ``items``, in display order."""
        if model_id in seen or model_id not in state:
            return items
        seen.add(model_id)
        model = state[model_id]
        name, st = model.get("model_name", ""), model.get("state", {})
        if name in ("HTMLModel", "HTMLMathModel") and st.get("value"):
            items.append(("html", st["value"]))
        elif name == "LabelModel" and st.get("value"):
            items.append(("html", html.escape(st["value"])))
        elif name == "OutputModel":
            items.extend(("output", x) for x in st.get("outputs", []))
        for child in st.get("children", []) or []:
            if isinstance(child, str) and child.startswith("IPY_MODEL_"):
                snapshot(child[len("IPY_MODEL_"):], seen, items)
        return items

    for cell in nb.cells:
        if "outputs" not in cell:
            continue
        new = []
        for o in cell.outputs:
            view = o.get("data", {}).get(WIDGET_VIEW)
            if view is None:
                new.append(o)
                continue
            count += 1
            items = snapshot(view.get("model_id", ""), set(), [])
            note = (f"<div class='course-widget-note'>An interactive panel: its sliders and "
                    f"buttons need a running Python kernel, which a static page does not "
                    f"have. Open <code>{html.escape(notebook_name)}</code> in JupyterLab (or "
                    f"Voila) to use it."
                    + (" What it showed when this page was built:" if items else "")
                    + "</div>")
            texts = []
            while items and items[0][0] == "html":      # the first texts join the note
                texts.append(items.pop(0)[1])
            new.append(_html_output(note + "".join(_div(t) for t in texts), "course-widget",
                                    "[interactive panel: it needs a running kernel]"))
            for kind, x in items:
                new.append(_html_output(_div(x)) if kind == "html" else nbformat.from_dict(x))
        cell.outputs = new
    return count


def _div(text):
    return f"<div class='course-widget-html'>{text}</div>"


def _html_output(text, cls="course-widget-snapshot", plain=""):
    import nbformat
    return nbformat.v4.new_output("display_data", data={
        "text/html": f"<div class='{cls}'>{text}</div>", "text/plain": plain})


# ---------------------------------------------------------------------------------------
# links
# ---------------------------------------------------------------------------------------
class _Links:
    """Map links of the repository's files to the site's pages."""

    def __init__(self, root, pages):
        self.root = Path(root).resolve()
        self.targets = {p.source.resolve().relative_to(self.root).as_posix(): p.href
                        for p in pages}
        self.targets[ERRATA] = "errata.html"
        self.targets["notebooks"] = "index.html"
        self.targets["notebooks/solutions"] = "solutions/index.html"
        self.warnings = []

    def rewrite(self, text, source_dir, page_href):
        """Rewrite every ``<a href>`` of ``text`` written in ``source_dir`` (repository
        relative) for the page at ``page_href``."""
        def sub(m):
            new = self.href(m.group(3), source_dir, page_href)
            return f"{m.group(1)}{m.group(2)}{new}{m.group(2)}"
        return _HREF.sub(sub, text)

    def href(self, href, source_dir, page_href):
        raw = html.unescape(href).strip()
        if not raw or raw.startswith(("#", "/")) or _SCHEME.match(raw):
            return href
        path, sep, frag = raw.partition("#")
        path = path.split("?", 1)[0]
        target = posixpath.normpath(posixpath.join(source_dir, path)) if path else ""
        site = self.targets.get(target.rstrip("/"))
        if site is None:
            self.warnings.append(f"{page_href}: the link {raw!r} points to {target}, which is "
                                 "not part of the site")
            return href
        rel = posixpath.relpath(site, posixpath.dirname(page_href) or ".")
        return html.escape(rel + (sep + frag if frag else ""), quote=True)


def _bar(pages, i, out_href):
    """The navigation bar of page ``i`` (or of a page that is not a notebook: i None)."""
    def link(href, text, cls):
        rel = posixpath.relpath(href, posixpath.dirname(out_href) or ".")
        return f"<a class='{cls}' href='{html.escape(rel)}'>{html.escape(text)}</a>"
    parts = [link("index.html", "Walking robots: the course", "course-home")]
    chapters = [p for p in pages if p.kind == "chapter"]
    if i is not None and pages[i].kind == "chapter":
        k = chapters.index(pages[i])
        if k > 0:
            parts.append(link(chapters[k - 1].href, "\u2190 " + chapters[k - 1].title,
                              "course-prev"))
        if k + 1 < len(chapters):
            parts.append(link(chapters[k + 1].href, chapters[k + 1].title + " \u2192",
                              "course-next"))
    else:
        parts.append(link("solutions/index.html", "Solutions", "course-solutions"))
        parts.append(link("errata.html", "Errata", "course-errata"))
    return "<nav class='course-bar'>" + " ".join(parts) + "</nav>"


def _shell(title, body, bar):
    return _SHELL.format(title=html.escape(title), body=body, bar=bar, css=_CSS)


def render_markdown(text):
    """Markdown to HTML with mistune (tables, strikethrough, bare URLs).

    Parameters
    ----------
    text : str
        The Markdown source.

    Returns
    -------
    str
        The HTML fragment.
    """
    import mistune
    md = mistune.create_markdown(escape=False, plugins=["table", "strikethrough", "url"])
    return md(text)


# ---------------------------------------------------------------------------------------
# the build
# ---------------------------------------------------------------------------------------
def _exporter():
    import jinja2
    from nbconvert import HTMLExporter
    return HTMLExporter(template_name="lab",
                        extra_loaders=[jinja2.DictLoader({"course_page.html.j2": _TEMPLATE})],
                        template_file="course_page.html.j2", embed_images=True)


def _mathjax(out, mathjax_url):
    """Where a page at a given depth in the site loads MathJax from: ``mathjax_url``
    when given, else a copy of jupyter-server-mathjax's MathJax 2.7 in ``out/mathjax``,
    else nbconvert's CDN address."""
    if mathjax_url:
        return lambda depth: mathjax_url
    try:
        import jupyter_server_mathjax
    except ImportError:
        return lambda depth: MATHJAX_CDN
    import shutil
    static = Path(jupyter_server_mathjax.__file__).parent / "static"
    shutil.copytree(static, Path(out) / "mathjax", dirs_exist_ok=True)
    return lambda depth: "../" * depth + f"mathjax/MathJax.js?config={MATHJAX_CONFIG}"


def build_site(out, source=None, fast=False, jobs=1, timeout=600, allow_errors=False,
               mathjax_url=None, progress=None):
    """Build the static HTML site of the course.

    Parameters
    ----------
    out : str or pathlib.Path
        The site's folder (created; files of the same names are overwritten).
    source : str or pathlib.Path, optional
        The repository to build from (``notebooks/``, ``docs/errata.md``); default the
        one the package was loaded from.
    fast : bool, optional
        Execute the notebooks in fast mode (``BIPED_COURSE_FAST=1``), as CI does.
    jobs : int, optional
        Notebooks executed at once, each in its own process and kernel.
    timeout : float, optional
        The longest a single cell may run [s].
    allow_errors : bool, optional
        Build the pages of notebooks that raise (showing the error) instead of failing.
    mathjax_url : str, optional
        Where the pages load MathJax 2.7 from; default a copy in ``out/mathjax`` (from
        jupyter-server-mathjax), or nbconvert's CDN address without that package.
    progress : callable, optional
        Called with one line of text per notebook executed.

    Returns
    -------
    SiteResult
        The pages, their execution times and the warnings (links out of the site,
        errors shown with ``allow_errors``).

    Raises
    ------
    SiteError
        When a notebook fails to execute (without ``allow_errors``; every failing
        notebook is named, with its cell and error), when ``jobs`` or ``timeout`` is not
        positive, or when ``source`` holds no notebooks.
    """
    t_start = time.perf_counter()
    if int(jobs) < 1:
        raise SiteError(f"jobs {jobs}: execute at least one notebook at a time")
    if not timeout > 0:
        raise SiteError(f"timeout {timeout}: must be a positive number of seconds")
    root = course_source(source)
    pages = course_pages(root)
    out = Path(out)
    (out / "solutions").mkdir(parents=True, exist_ok=True)
    names = {p.href: p.source.relative_to(root).as_posix() for p in pages}
    say = progress or (lambda line: None)

    links = _Links(root, pages)
    exporter = _exporter()
    mathjax = _mathjax(out, mathjax_url)
    seconds, failures, warnings = {}, [], []

    def write_page(p, nb):
        """One page, written as soon as its notebook is ready (an interrupt keeps it)."""
        for k, cell, ename, evalue in _cell_errors(nb):
            warnings.append(_describe(names[p.href], k, cell, f"{ename}: {evalue} (shown on "
                                      "the page: allow_errors)"))
        freeze_widgets(nb, p.source.name)
        nb.metadata["title"] = p.title
        resources = {"metadata": {"path": str(p.source.parent), "name": p.source.stem},
                     "course_css": _CSS, "course_bar": _BAR_SLOT}
        exporter.mathjax_url = mathjax(p.href.count("/"))
        body, _ = exporter.from_notebook_node(nb, resources=resources)
        body = links.rewrite(body, posixpath.dirname(names[p.href]), p.href)
        body = body.replace(_BAR_SLOT, _bar(pages, pages.index(p), p.href), 1)
        (out / p.href).write_text(body, encoding="utf-8")

    # the solutions are shown as written, not run (the chapters run; their exercises'
    # cells are the student's), with the instructor's hidden tests left out
    for p in pages:
        if p.kind == "solution":
            write_page(p, solution_page(p.source))
            seconds[p.href] = 0.0
    run = [p for p in pages if p.kind != "solution"]
    args = [(str(p.source), fast, timeout, allow_errors, names[p.href]) for p in run]
    if int(jobs) == 1:
        for p, a in zip(run, args):
            try:
                nb, s = execute_notebook(*a)
            except SiteError as exc:
                failures.append(str(exc))
                say(f"FAILED {names[p.href]}")
                continue
            write_page(p, nb)
            seconds[p.href] = s
            say(f"{names[p.href]}: {s:.1f} s")
    else:
        from .site_jobs import execute_side_by_side

        def done(p, nb, s):
            write_page(p, nb)
            seconds[p.href] = s
            say(f"{names[p.href]}: {s:.1f} s")

        def failed(p, message):
            failures.append(message)
            say(f"FAILED {names[p.href]}")
        execute_side_by_side(execute_notebook, run, args, int(jobs), done, failed,
                             name=lambda p: names[p.href])
    if failures:
        order = {names[p.href]: k for k, p in enumerate(pages)}
        failures.sort(key=lambda m: order.get(m.split(":", 1)[0], 0))
        raise SiteError(f"{len(failures)} notebook(s) failed to execute:\n  "
                        + "\n  ".join(failures))

    # the errata, the solutions' index and the course's index
    errata = root / ERRATA
    if errata.exists():
        body = links.rewrite(render_markdown(errata.read_text(encoding="utf-8")), "docs",
                             "errata.html")
        (out / "errata.html").write_text(_shell("Errata of the thesis", body,
                                                _bar(pages, None, "errata.html")),
                                         encoding="utf-8")
    else:
        warnings.append(f"{ERRATA} not found: the errata page says so")
        (out / "errata.html").write_text(_shell(
            "Errata of the thesis", f"<h1>Errata</h1><p><code>{ERRATA}</code> was not found "
            "when this site was built.</p>", _bar(pages, None, "errata.html")),
            encoding="utf-8")
    (out / "solutions" / "index.html").write_text(_solutions_index(pages), encoding="utf-8")
    (out / "index.html").write_text(_index(pages, fast), encoding="utf-8")
    warnings.extend(links.warnings)
    return SiteResult(out, pages, seconds, warnings, time.perf_counter() - t_start)


def _solutions_index(pages):
    items = "\n".join(f"<li><a href='{html.escape(posixpath.basename(p.href))}'>"
                      f"{html.escape(p.title)}</a></li>" for p in pages if p.kind == "solution")
    body = ("<h1>Solutions</h1>\n<p>Worked solutions of the exercises with their "
            "explanations, shown as written (not run).</p>\n<ul>\n" + items + "\n</ul>")
    return _shell("Solutions", body, _bar(pages, None, "solutions/index.html"))


def _index(pages, fast):
    chapters = "\n".join(f"<li><a href='{html.escape(p.href)}'>{html.escape(p.title)}</a></li>"
                         for p in pages if p.kind == "chapter")
    sols = "\n".join(f"<li><a href='{html.escape(p.href)}'>{html.escape(p.title)}</a></li>"
                     for p in pages if p.kind == "solution")
    mode = ("in fast mode (shorter walks and grids, as under test)" if fast
            else "in full mode")
    body = f"""<h1>Walking robots: dynamics and control</h1>
<p>A course on the dynamics and control of planar walking robots, built on a bachelor
thesis whose equations it re-derives. Each chapter below is a notebook executed top to
bottom {mode} on {time.strftime('%Y-%m-%d')}; its figures and animations are part of the
page. The interactive panels (sliders, buttons) need a running kernel: open the notebook in
JupyterLab to use them.</p>
<h2>Chapters</h2>
<ul class="course-chapters">
{chapters}
</ul>
<h2>Solutions</h2>
<ul>
{sols}
</ul>
<h2>Errata</h2>
<p><a href='errata.html'>What re-deriving the thesis found wrong</a>.</p>
"""
    return _shell("Walking robots: dynamics and control", body,
                  "<nav class='course-bar'><a class='course-home' href='index.html'>"
                  "Walking robots: the course</a> <a href='solutions/index.html'>Solutions</a>"
                  " <a href='errata.html'>Errata</a></nav>")
