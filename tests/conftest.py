import numpy as np
import pytest

# the repository's conftest.py gives every test session a fresh model cache, so the
# tests exercise derivation and code generation themselves


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


def random_params(rng, dof, convention="physical"):
    """A random but valid parameter set."""
    from biped_course.model.lagrange import parameter_symbols
    out = {}
    for name in parameter_symbols(dof, convention):
        out[name] = rng.uniform(0.3, 2.0)
    for name in list(out):
        if name.startswith("c"):
            out[name] = rng.uniform(0.1, 0.9) * out["l" + name[1:]]
    out["g"] = 9.81
    return out
