import json
import os
import subprocess
import sys
import time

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


COLD_WALK = ("import json, biped_course as bc\n"
             "from biped_course import gait\n"
             "w = gait.build('walk3'); r = w.walk(3, w.gait['q0'], w.gait['dq0'])\n"
             "print(json.dumps({'compiled': w.compiled, 'x': r.x_final.tolist(),"
             " 'T': r.step_times.tolist()}))\n")


@pytest.fixture(scope="session")
def jit_cache(tmp_path_factory):
    """A cold start without the install's ahead-of-time kernel, in a cache of its own.

    The first walk (empty cache, default kernel mode, ``BIPED_COURSE_NO_AOT=1``) runs
    the numpy closed loop while numba compiles the kernel in a background process; the
    fixture waits for that compile.  One just-in-time compile serves every test of that
    path (tests/test_cold_start.py, the numba cache's tests in tests/test_reliability.py).

    Returns
    -------
    dict
        ``root`` (the cache), ``env`` (to run in it), ``code`` (the walk, a Python
        script printing JSON), ``first`` (its first run: compiled, x, T) and ``ready`` (whether the background compile finished in 3 min).
    """
    root = tmp_path_factory.mktemp("jit_cache")
    env = {**os.environ, "BIPED_COURSE_CACHE": str(root), "BIPED_COURSE_KERNEL": "auto",
           "BIPED_COURSE_NO_AOT": "1"}
    env.pop("BIPED_COURSE_NO_NUMBA", None)
    out = subprocess.run([sys.executable, "-c", COLD_WALK], env=env, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    ready = False
    for _ in range(360):                               # the background compile
        ready = bool(list((root / "kernels").glob("*.ready")))
        if ready:
            break
        time.sleep(0.5)
    return {"root": root, "env": env, "code": COLD_WALK, "first": json.loads(out.stdout),
            "ready": ready}
