"""The course site (``python -m biped_course site``), built from the repository's notebooks
in fast mode and opened page by page in a real browser: Playwright driving Debian's
Chromium (no browser download; .ci/run installs /usr/bin/chromium), as
tests/test_browser.py does.

For every page: it loads over HTTP from a local server, every image is complete with a
natural width, no cell output shows an error or a traceback, and every local link
resolves to a file of the site.  index.html links every chapter in order.  The browser
reaches nothing but the local server (MathJax's CDN included), so the check is the same
offline.

Building executes every notebook (chapters and solutions) once more, two at a time: a few
minutes.  The build and the page checks are one test so that the site is built once."""
import functools
import json
import http.server
import re
import subprocess
import sys
import threading
import time
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = ROOT / "notebooks"
CHROMIUM = "/usr/bin/chromium"
ARGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync",
        "--disable-dev-shm-usage"]
#: an exception's name followed by its message, as a traceback's last line or the
#: dashboard's status line print it
ERROR_LINE = re.compile(r"\b[A-Z]\w*(Error|Exception): ")


def _chapters():
    return sorted(p.stem + ".html" for p in NOTEBOOKS.glob("[0-9][0-9]_*.ipynb"))


def build(out, jobs=2):
    """Build the site with the command line, as a user would; returns the seconds."""
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "biped_course", "site", "--out", str(out),
                           "--fast", "--jobs", str(jobs)], cwd=ROOT, capture_output=True,
                          text=True, timeout=3000)
    seconds = time.perf_counter() - t0
    assert proc.returncode == 0, f"the site build failed:\n{proc.stderr[-4000:]}"
    print(proc.stdout)
    return seconds


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


def serve(folder):
    """A local HTTP server of ``folder`` on a free port: (server, base URL)."""
    handler = functools.partial(_Quiet, directory=str(folder))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server, f"http://127.0.0.1:{server.server_address[1]}/"


_PAGE_FACTS = """() => {
  const imgs = Array.from(document.images).map(i => ({
      src: (i.getAttribute('src') || '').slice(0, 60), ok: i.complete && i.naturalWidth > 0}));
  const outputs = Array.from(document.querySelectorAll('.jp-OutputArea-output'))
      .map(o => o.innerText);
  const math = document.querySelectorAll('.MathJax, .MathJax_Display, .MathJax_SVG').length;
  return {imgs: imgs, outputs: outputs, math: math,
          errors: document.querySelectorAll('.course-error').length,
          text: document.body ? document.body.innerText : '',
          links: Array.from(document.querySelectorAll('a[href]')).map(a => a.href),
          chapters: Array.from(document.querySelectorAll('.course-chapters a'))
              .map(a => a.getAttribute('href'))};
}"""


def _has_display_math(page, source):
    """Whether the notebook behind a page has display math ($$) in its markdown."""
    nb = Path(source) / "notebooks" / Path(page).with_suffix(".ipynb")
    if not nb.exists():
        return False
    cells = json.loads(nb.read_text())["cells"]
    return any("$$" in "".join(c["source"]) for c in cells if c["cell_type"] == "markdown")


def check_site(folder, source=ROOT):
    """Open every page of a built site in Chromium; return {page: [problem, ...]} and the
    chapter links of index.html.  Pages whose notebook has display math must show it
    typeset by the site's own MathJax (the browser reaches nothing else)."""
    from playwright.sync_api import sync_playwright
    folder = Path(folder)
    pages = sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*.html"))
    server, base = serve(folder)
    problems, chapters = {}, None
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=ARGS)
            try:
                context = browser.new_context(viewport={"width": 1300, "height": 1000})
                # nothing but the local server: the CDN's MathJax is refused, as offline
                context.route("**/*", lambda route: route.continue_()
                              if route.request.url.startswith(base) else route.abort())
                page = context.new_page()
                for name in pages:
                    bad = problems.setdefault(name, [])
                    response = page.goto(base + name, wait_until="load", timeout=120_000)
                    if response is None or response.status != 200:
                        bad.append(f"did not load: {response and response.status}")
                        continue
                    page.wait_for_timeout(200)      # the animations' scripts set frame 0
                    has_math = _has_display_math(name, source)
                    if has_math:
                        # MathJax, copied into the site, typesets offline: wait for its queue
                        try:
                            page.wait_for_function("() => window.MathJax && MathJax.Hub",
                                                   timeout=30_000)
                            page.evaluate("() => new Promise(r => MathJax.Hub.Queue(r))")
                        except Exception as exc:                   # noqa: BLE001
                            bad.append(f"MathJax did not load: {exc}")
                    facts = page.evaluate(_PAGE_FACTS)
                    if has_math and (not facts["math"] or "$$" in facts["text"]):
                        bad.append(f"equations not typeset ({facts['math']} typeset, "
                                   f"raw $$ left: {'$$' in facts['text']})")
                    bad += [f"image not shown: {i['src']!r}" for i in facts["imgs"]
                            if not i["ok"]]
                    if facts["errors"]:
                        bad.append(f"{facts['errors']} error output(s)")
                    if "Traceback (most recent call last)" in facts["text"]:
                        bad.append("a traceback on the page")
                    for o in facts["outputs"]:
                        m = ERROR_LINE.search(o)
                        if m:
                            bad.append(f"an error in an output: {o[m.start():][:200]!r}")
                    for href in facts["links"]:
                        if not href.startswith(base):
                            continue
                        target = unquote(urlsplit(href).path)[len(urlsplit(base).path):]
                        f = folder / target
                        if f.is_dir():
                            f = f / "index.html"
                        if not f.is_file():
                            bad.append(f"a link to a file the site lacks: {target}")
                    if name == "index.html":
                        chapters = facts["chapters"]
            finally:
                browser.close()
    finally:
        server.shutdown()
    return {k: v for k, v in problems.items() if v}, chapters


@pytest.mark.skipif(not Path(CHROMIUM).exists(),
                    reason="Debian's chromium is not installed (.ci/run installs it)")
def test_site_builds_and_every_page_shows_in_the_browser(tmp_path):
    out = tmp_path / "site"
    seconds = build(out, jobs=2)
    print(f"site built in {seconds:.0f} s (fast mode, 2 jobs)")
    chapters = _chapters()
    assert len(chapters) >= 12
    for name in chapters + ["index.html", "errata.html", "solutions/index.html"]:
        assert (out / name).is_file(), f"the site has no {name}"
    t0 = time.perf_counter()
    problems, index_links = check_site(out)
    print(f"{len(list(out.rglob('*.html')))} pages checked in Chromium in "
          f"{time.perf_counter() - t0:.0f} s")
    assert index_links == chapters, "index.html does not link every chapter in order"
    assert not problems, "pages with problems:\n" + "\n".join(
        f"  {page}: {'; '.join(bad)}" for page, bad in problems.items())


# ---------------------------------------------------------------------------------------
# the builder's parts, without a browser
# ---------------------------------------------------------------------------------------
def _notebook(path, *cells):
    import nbformat
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_markdown_cell(c[3:]) if c.startswith("md:")
                else nbformat.v4.new_code_cell(c) for c in cells]
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, str(path))


def test_links_between_notebooks_become_links_between_pages(tmp_path):
    from biped_course.site import Page, _Links
    nb = tmp_path / "notebooks"
    pages = [Page(nb / "00_a.ipynb", "00_a.html", "A", "chapter"),
             Page(nb / "05_lqr.ipynb", "05_lqr.html", "LQR", "chapter"),
             Page(nb / "solutions" / "05_solutions.ipynb", "solutions/05_solutions.html",
                  "S", "solution")]
    links = _Links(tmp_path, pages)
    chapter = ('<a href="05_lqr.ipynb#the-gain">x</a> <a href="../docs/errata.md">e</a> '
               '<a href="solutions/05_solutions.ipynb">s</a> <a href="solutions/">all</a> '
               '<a href="https://example.org/a.ipynb">out</a> <a href="#top">t</a>')
    got = links.rewrite(chapter, "notebooks", "00_a.html")
    assert got == ('<a href="05_lqr.html#the-gain">x</a> <a href="errata.html">e</a> '
                   '<a href="solutions/05_solutions.html">s</a> '
                   '<a href="solutions/index.html">all</a> '
                   '<a href="https://example.org/a.ipynb">out</a> <a href="#top">t</a>')
    got = links.rewrite('<a href="../05_lqr.ipynb">c</a> <a href="../../docs/errata.md">e</a>',
                        "notebooks/solutions", "solutions/05_solutions.html")
    assert got == '<a href="../05_lqr.html">c</a> <a href="../errata.html">e</a>'
    assert links.warnings == []
    assert links.rewrite('<a href="09_gone.ipynb">g</a>', "notebooks", "00_a.html") \
        == '<a href="09_gone.ipynb">g</a>'
    assert "09_gone.ipynb" in links.warnings[0] and "00_a.html" in links.warnings[0]


def test_a_widget_output_becomes_a_note_and_a_snapshot():
    import nbformat

    from biped_course.site import WIDGET_STATE, WIDGET_VIEW, freeze_widgets
    nb = nbformat.v4.new_notebook()
    png = {"output_type": "display_data", "metadata": {},
           "data": {"image/png": "iVBORw0KGgo=", "text/plain": "<figure>"}}
    state = {"box": {"model_name": "VBoxModel", "state": {"children": [
                 "IPY_MODEL_slider", "IPY_MODEL_status", "IPY_MODEL_out"]}},
             "slider": {"model_name": "FloatSliderModel", "state": {"value": 0.2}},
             "status": {"model_name": "HTMLModel", "state": {"value": "<b>5 steps</b>"}},
             "out": {"model_name": "OutputModel", "state": {"outputs": [png]}}}
    nb.metadata["widgets"] = {WIDGET_STATE: {"state": state}}
    cell = nbformat.v4.new_code_cell("dash.widget")
    cell.outputs = [nbformat.v4.new_output("execute_result", execution_count=1, data={
        WIDGET_VIEW: {"model_id": "box"}, "text/plain": "VBox(...)"})]
    nb.cells = [cell]
    assert freeze_widgets(nb, "11_dashboard.ipynb") == 1
    assert "widgets" not in nb.metadata
    note, figure = cell.outputs
    html = note["data"]["text/html"]
    assert "running Python kernel" in html and "11_dashboard.ipynb" in html
    assert "<b>5 steps</b>" in html and WIDGET_VIEW not in note["data"]
    assert figure["data"]["image/png"] == "iVBORw0KGgo="


def test_a_failing_notebook_fails_the_build_naming_notebook_cell_and_error(tmp_path):
    src = tmp_path / "repo"
    _notebook(src / "notebooks" / "00_start.ipynb", "md:# 0. Start", "x = 1")
    _notebook(src / "notebooks" / "01_broken.ipynb", "md:# 1. Broken", "y = 2",
              "1 / 0  # the culprit")
    cmd = [sys.executable, "-m", "biped_course", "site", "--out", str(tmp_path / "site"),
           "--source", str(src), "--jobs", "2"]
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 2, proc.stderr
    err = proc.stderr
    assert "notebooks/01_broken.ipynb: cell 2" in err and "ZeroDivisionError" in err, err
    assert "1 / 0  # the culprit" in err and "00_start" not in err.split("error:", 1)[1]
    # with --allow-errors the page is built and shows the error; the build says so
    proc = subprocess.run(cmd + ["--allow-errors"], cwd=ROOT, capture_output=True,
                          text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert "warning: notebooks/01_broken.ipynb: cell 2" in proc.stdout
    page = (tmp_path / "site" / "01_broken.html").read_text()
    assert "course-error" in page and "ZeroDivisionError" in page
    index = (tmp_path / "site" / "index.html").read_text()
    assert index.index("0. Start") < index.index("1. Broken")


def test_site_flags_are_checked_before_any_work(tmp_path):
    base = [sys.executable, "-m", "biped_course", "site", "--out", str(tmp_path / "s")]
    for extra in (["--jobs", "0"], ["--timeout", "-1"]):
        proc = subprocess.run(base + extra, cwd=ROOT, capture_output=True, text=True)
        assert proc.returncode == 2 and "error:" in proc.stderr, proc.stderr
    (tmp_path / "file").write_text("")
    proc = subprocess.run([*base[:-1], str(tmp_path / "file" / "s")], cwd=ROOT,
                          capture_output=True, text=True)
    assert proc.returncode == 1 and "not a folder" in proc.stderr, proc.stderr


def _tagged(tag):
    """The processes whose environment holds ``tag`` (a build's workers and kernels
    inherit it, whatever session they lead)."""
    pids = []
    for env in Path("/proc").glob("[0-9]*/environ"):
        try:
            if tag.encode() in env.read_bytes():
                pids.append(int(env.parent.name))
        except OSError:
            pass
    return pids


@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM"])
def test_an_interrupted_parallel_build_keeps_its_pages_and_leaves_no_process(tmp_path, sig):
    """--jobs 2 on a chapter that never ends: once the quick chapter's page is written,
    a Ctrl-C at the terminal (SIGINT to the whole process group) or a SIGTERM to the
    command: status 130 or 143, the page kept and listed, no traceback, and no worker or
    kernel left running."""
    import os
    import signal
    import uuid
    src = tmp_path / "src"
    _notebook(src / "notebooks" / "01_quick.ipynb", "md:# Quick", "print(1)")
    _notebook(src / "notebooks" / "02_endless.ipynb", "md:# Endless", "while True:\n    pass")
    out = tmp_path / "site"
    tag = f"BIPED_COURSE_TEST_TAG_{uuid.uuid4().hex}"
    p = subprocess.Popen([sys.executable, "-m", "biped_course", "site", "--out", str(out),
                          "--source", str(src), "--jobs", "2", "--json"], cwd=ROOT,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         env={**os.environ, tag: "1"}, start_new_session=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    page = out / "01_quick.html"
    deadline = time.monotonic() + 300                 # a bound on the wait, not a race
    while not page.exists() and p.poll() is None and time.monotonic() < deadline:
        time.sleep(0.2)
    assert page.exists(), p.stderr.read() if p.poll() is not None else "no page in 300 s"
    if sig == "SIGINT":
        os.killpg(p.pid, signal.SIGINT)
    else:
        p.send_signal(signal.SIGTERM)
    stdout, stderr = p.communicate(timeout=120)
    assert p.returncode == (130 if sig == "SIGINT" else 143), stderr
    res = json.loads(stdout)
    assert res["status"] == 130 and "01_quick.html" in res["kept"]
    assert "Traceback" not in stderr, stderr
    assert page.exists() and not (out / "02_endless.html").exists()
    deadline = time.monotonic() + 60                  # the kernels' own shutdown
    while _tagged(tag) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not _tagged(tag), "processes of the build left running"
