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
  return {imgs: imgs, outputs: outputs,
          errors: document.querySelectorAll('.course-error').length,
          text: document.body ? document.body.innerText : '',
          links: Array.from(document.querySelectorAll('a[href]')).map(a => a.href),
          chapters: Array.from(document.querySelectorAll('.course-chapters a'))
              .map(a => a.getAttribute('href'))};
}"""


def check_site(folder):
    """Open every page of a built site in Chromium; return {page: [problem, ...]} and the
    chapter links of index.html."""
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
                    facts = page.evaluate(_PAGE_FACTS)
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
