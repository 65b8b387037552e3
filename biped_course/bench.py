"""Benchmarks: every figure is a ratio to a baseline timed in the same run.

Run ``python -m biped_course bench --json``.  Speed figures live here, never in
timed tests.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time


def _best(fn, repeat=3, number=1):
    """Best wall time of ``number`` calls, over ``repeat`` rounds (seconds per call)."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        best = min(best, (time.perf_counter() - t0) / number)
    return best


def _entry(name, seconds, baseline, baseline_seconds, note=""):
    return {"name": name, "seconds": seconds, "baseline": baseline,
            "baseline_seconds": baseline_seconds,
            "ratio": seconds / baseline_seconds if baseline_seconds else None, "note": note}


def bench_derive_dof5():
    """Deriving dof 5, swing and impact, against LagrangesMethod (swing only) on the
    same DH chain."""
    from .model import SymbolicModel
    from .reference import lagranges_method_model
    ours = _best(lambda: SymbolicModel(5, "relative", "physical"), repeat=2)
    base = _best(lambda: lagranges_method_model(5), repeat=2)
    return _entry("derive_dof5", ours, "LagrangesMethod", base,
                  "ours: swing + extended impact model; baseline: swing model only")


def bench_derive_cached_dof5():
    """A fresh process getting the compiled dof-5 model from the disk cache (imports
    aside), against deriving and generating it with an empty cache."""
    from .numeric import numeric_model
    numeric_model(5)                          # the cache is filled
    code = ("import time, numpy, biped_course as bc\n"
            "t = time.perf_counter(); bc.numeric_model(5); print(time.perf_counter() - t)\n")

    def fresh(env):
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             env=env, check=True)
        return float(out.stdout)
    cached = min(fresh(dict(os.environ)) for _ in range(3))
    with tempfile.TemporaryDirectory() as d:
        base = fresh({**os.environ, "BIPED_COURSE_CACHE": d})
    return _entry("derive_cached_dof5", cached, "derive + codegen (empty cache)", base)


def bench_rhs_dof5(n_states=200):
    """Compiled D(q) and h(q, dq) against plain lambdify (numpy, no cse) of the same
    expressions."""
    import numpy as np
    import sympy as sp

    from .model import derive
    sym = derive(5)
    num = sym.numeric()
    rng = np.random.default_rng(0)
    Q = rng.normal(size=(n_states, 5)).tolist()
    DQ = rng.normal(size=(n_states, 5)).tolist()
    p = num.p
    args = [list(sym.q), list(sym.dq), list(sym.params.values())]
    fD = sp.lambdify(args, sym.D, modules="numpy", cse=False)
    fh = sp.lambdify(args, sym.h, modules="numpy", cse=False)
    D, h = num.dyn.D, num.dyn.h

    def ours():
        for q, dq in zip(Q, DQ):
            D(q, p)
            h(q, dq, p)

    def plain():
        for q, dq in zip(Q, DQ):
            fD(q, dq, p)
            fh(q, dq, p)
    t_ours = _best(ours, repeat=5) / n_states
    t_plain = _best(plain, repeat=3) / n_states
    return _entry("rhs_dof5", t_ours, "plain lambdify", t_plain,
                  "seconds per evaluation of D and h together")


BENCHMARKS = [bench_derive_dof5, bench_derive_cached_dof5, bench_rhs_dof5]


def run(names=None):
    out = []
    for fn in BENCHMARKS:
        name = fn.__name__.removeprefix("bench_")
        if names and name not in names:
            continue
        out.append(fn())
    return {"benchmarks": out}


def main(as_json=False, names=None):
    res = run(names)
    if as_json:
        print(json.dumps(res, indent=2))
    else:
        for b in res["benchmarks"]:
            print(f"{b['name']:22s} {b['seconds']:.3g} s   {b['baseline']}: "
                  f"{b['baseline_seconds']:.3g} s   ratio {b['ratio']:.3f}")
    return res
