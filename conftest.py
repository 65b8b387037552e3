"""Repository-wide pytest setup: the notebooks run in fast mode under test (shorter
horizons, the same checks), and tests and notebooks share one fresh model cache.

The notebooks' cell timeout (120 s) is set here rather than in pyproject's addopts, so
that ``pytest tests`` also runs where the nbmake plugin is not installed (or is
disabled with ``-p no:nbmake``); an explicit ``--nbmake-timeout`` still wins."""
import os
import tempfile

os.environ.setdefault("BIPED_COURSE_FAST", "1")
# the compiled kernel is compiled in the foreground (once, shared through the cache), so
# every test takes the same path; the background compile is tested on its own
os.environ.setdefault("BIPED_COURSE_KERNEL", "wait")
os.environ.setdefault("BIPED_COURSE_CACHE", tempfile.mkdtemp(prefix="biped_course_test_"))

NBMAKE_TIMEOUT = 120


def pytest_configure(config):
    """Give nbmake's notebook cells 120 s, when the plugin is loaded and the command line
    does not choose a timeout itself."""
    if not config.pluginmanager.hasplugin("nbmake"):
        return
    if any(a.startswith("--nbmake-timeout") for a in config.invocation_params.args):
        return
    config.option.nbmake_timeout = NBMAKE_TIMEOUT
