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
def jit_cache():
    """A cold start without the install's ahead-of-time kernel, in a cache of its own.

    The first walk (empty cache, default kernel mode, ``BIPED_COURSE_NO_AOT=1``) runs
    the numpy closed loop while numba compiles the kernel in a background process; the
    fixture waits for that compile.  One just-in-time compile serves every test of that
    path (tests/test_cold_start.py, the numba cache's tests in tests/test_reliability.py),
    in every pytest-xdist worker: the cache sits beside the session's model cache, and
    a lock makes the other workers wait for the first and read its result.

    Returns
    -------
    dict
        ``root`` (the cache), ``env`` (to run in it), ``code`` (the walk, a Python
        script printing JSON), ``first`` (its first run: compiled, x, T) and ``ready``
        (whether the background compile finished in 3 min).
    """
    import fcntl
    from pathlib import Path
    session = Path(os.environ["BIPED_COURSE_CACHE"])
    root = session.parent / f"{session.name}_jit"
    env = {**os.environ, "BIPED_COURSE_CACHE": str(root), "BIPED_COURSE_KERNEL": "auto",
           "BIPED_COURSE_NO_AOT": "1"}
    env.pop("BIPED_COURSE_NO_NUMBA", None)
    root.mkdir(exist_ok=True)
    with open(session.parent / f"{session.name}_jit.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        done = root / "first_walk.json"
        if not done.exists():
            out = subprocess.run([sys.executable, "-c", COLD_WALK], env=env,
                                 capture_output=True, text=True, timeout=120)
            assert out.returncode == 0, out.stderr
            for _ in range(360):                       # the background compile
                if list((root / "kernels").rglob("*.ready")):
                    break
                time.sleep(0.5)
            done.write_text(out.stdout)
        first = json.loads(done.read_text())
    ready = bool(list((root / "kernels").rglob("*.ready")))
    return {"root": root, "env": env, "code": COLD_WALK, "first": first, "ready": ready}
