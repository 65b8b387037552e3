import os
import tempfile

import numpy as np
import pytest

# A private disk cache per test session, so the tests exercise derivation and code
# generation themselves and never read a stale cache of the user's.
os.environ.setdefault("BIPED_COURSE_CACHE", tempfile.mkdtemp(prefix="biped_course_test_"))


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


def random_params(rng, dof, convention="physical"):
    """A random but valid parameter set."""
    from biped_course.lagrange import parameter_symbols
    out = {}
    for name in parameter_symbols(dof, convention):
        out[name] = rng.uniform(0.3, 2.0)
    for name in list(out):
        if name.startswith("c"):
            out[name] = rng.uniform(0.1, 0.9) * out["l" + name[1:]]
    out["g"] = 9.81
    return out
