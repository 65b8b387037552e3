"""Repository-wide pytest setup: the notebooks run in fast mode under test (shorter
horizons, the same checks), and tests and notebooks share one fresh model cache."""
import os
import tempfile

os.environ.setdefault("BIPED_COURSE_FAST", "1")
os.environ.setdefault("BIPED_COURSE_CACHE", tempfile.mkdtemp(prefix="biped_course_test_"))
