"""Nothing silently wrong: a cache that verifies itself, bounded runs, clean command-line
errors, interrupts that keep the result, truthful stop reasons, an RK4 accuracy guard,
strict JSON."""
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import biped_course as bc
from biped_course import errors, gait
from biped_course.model import cache
from biped_course.sim import poincare
from biped_course.sim.outcomes import StopReason


def strict_json(text):
    """json.loads that refuses NaN and Infinity, as any strict parser does."""
    def bad(c):
        raise ValueError(f"not JSON: {c}")
    return json.loads(text, parse_constant=bad)


def run(*args, env=None, **kw):
    return subprocess.run([sys.executable, "-m", "biped_course", *args], capture_output=True,
                          text=True, env={**os.environ, **(env or {})}, **kw)


#: the command line with a probe on the walker: every swing phase that ends prints
#: "phase done" on stderr, and with BIPED_COURSE_PROBE_WORK=refuse a walk or a
#: derivation exits at once with status 99 (work that should not have started)
PROBED_CLI = """import os, sys
from biped_course.model import symbolic
from biped_course.sim import walker
real = walker.Walker.phase
def phase(self, *a, **kw):
    out = real(self, *a, **kw)
    print("phase done", file=sys.stderr, flush=True)
    return out
def refused(*a, **kw):
    os._exit(99)
walker.Walker.phase = phase
if os.environ.get("BIPED_COURSE_PROBE_WORK") == "refuse":
    walker.Walker.walk = refused
    symbolic.derive = refused
from biped_course.cli import main
sys.exit(main())
"""


def probed(*args, code=PROBED_CLI, **kw):
    """The command line under :data:`PROBED_CLI` (a ``Popen`` with text pipes)."""
    return subprocess.Popen([sys.executable, "-c", code, *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **kw)


def wait_for(p, word, count):
    """Read ``p``'s stderr until ``count`` lines start with ``word`` (the event waited
    for); returns what was read."""
    seen = []
    for line in p.stderr:
        seen.append(line)
        if sum(ln.startswith(word) for ln in seen) >= count:
            break
    return "".join(seen)


# ---------------------------------------------------------------------------
# the disk cache verifies itself
# ---------------------------------------------------------------------------
# the kernel compiled just in time, whose numba cache lives in the disk cache (the
# install's ahead-of-time kernel is a module of the package, not a cache file)
JIT = {"BIPED_COURSE_NO_AOT": "1"}


@pytest.fixture(scope="module")
def warm_cache(jit_cache):
    """A cache with walk3's model and the just-in-time kernel in it (conftest.py)."""
    assert jit_cache["ready"], "the background compile did not finish in 3 minutes"
    return jit_cache["root"]


@pytest.fixture
def cache_copy(warm_cache, tmp_path):
    """A private copy of the warm cache (mtimes kept, so numba's cache stays valid) and
    the folder of walk3's model in it."""
    root = tmp_path / "cache"
    shutil.copytree(warm_cache, root, copy_function=shutil.copy2)
    folder = root / "models" / cache.source_hash() / "dof3_shape_physical"
    assert (folder / "dynamics.py").exists()
    return root, folder


PROBE = ("import json, warnings, numpy as np, biped_course as bc\n"
         "from biped_course import gait\n"
         "warnings.simplefilter('always')\n"
         "r = gait.walk('walk3', 2)\n"
         "print(json.dumps({'D22': bc.numeric_model(3, bc.preset('threelink')['params'])"
         ".D([3.0, 3.3, 0.1])[2, 2], 'x': r.x_final.tolist(), 'steps': r.n_steps}))\n")


def probe(root):
    out = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True,
                         env={**os.environ, **JIT, "BIPED_COURSE_CACHE": str(root)})
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout.strip().splitlines()[-1]), out.stderr


@pytest.fixture(scope="module")
def reference(warm_cache):
    m = bc.numeric_model(3, bc.preset("threelink")["params"])
    r = gait.walk("walk3", 2)
    return {"D22": m.D([3.0, 3.3, 0.1])[2, 2], "x": r.x_final}


def cache_warnings(stderr):
    return [ln for ln in stderr.splitlines() if "CacheWarning" in ln]


@pytest.mark.parametrize("damage", ["garbage", "plausible edit", "truncated"])
def test_a_damaged_generated_module_is_regenerated(cache_copy, reference, damage):
    root, folder = cache_copy
    f = folder / "dynamics.py"
    text = f.read_text()
    f.write_text({"garbage": "this is not python {{{",
                  "plausible edit": text.replace("J3", "50*J3"),
                  "truncated": text[: len(text) // 2]}[damage])
    res, err = probe(root)
    assert res["D22"] == pytest.approx(reference["D22"], rel=1e-14), "D used the damaged file"
    np.testing.assert_allclose(res["x"], reference["x"], atol=1e-12)
    warned = cache_warnings(err)
    assert len(warned) == 1 and str(f) in warned[0] and "regenerating" in warned[0], err
    assert cache.read_verified(f) is not None          # rewritten, and valid


def test_a_damaged_kernel_and_pickle_are_regenerated(cache_copy, reference):
    root, folder = cache_copy
    kern = next((root / "kernels").rglob("kernel.py"))
    kern.write_text("def flow(:\n")
    (folder / "symbolic.pkl").write_bytes(b"\x80\x04 not a pickle")
    res, err = probe(root)
    np.testing.assert_allclose(res["x"], reference["x"], atol=1e-12)
    assert any(str(kern) in w for w in cache_warnings(err)), err
    out = subprocess.run([sys.executable, "-c", "import biped_course as bc; bc.derive(3)"],
                         capture_output=True, text=True,
                         env={**os.environ, "BIPED_COURSE_CACHE": str(root)})
    assert out.returncode == 0 and "symbolic.pkl" in out.stderr, out.stderr


@pytest.mark.parametrize("which", ["nbi", "nbc"])
def test_a_broken_numba_cache_is_recompiled(cache_copy, which):
    """A truncated numba index (.nbi) or code file (.nbc) of a kernel function: the
    function is compiled again, with one warning, and gives the right answer.  (The
    small check_fall keeps the recompilation short; every kernel function goes through
    the same first-call guard.)"""
    root, folder = cache_copy
    files = sorted((root / "kernels").rglob(f"__pycache__/kernel.check_fall-*.{which}"))
    assert files, "the copied cache has no compiled check_fall"
    for f in files:
        f.write_bytes(f.read_bytes()[:40])
    code = ("import warnings, numpy as np\n"
            "from biped_course import gait\n"
            "warnings.simplefilter('always')\n"
            "w = gait.build('walk3')\n"
            "P = np.array([[0, 0], [0.1, 0.9], [0.3, -0.01], [0.0, 1.3]])\n"
            "print(w.kern.check_fall(P, 2, 1, 0.5, 1e-3, 0.05))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={**os.environ, **JIT, "BIPED_COURSE_CACHE": str(root)})
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["2"]              # the swing foot through the ground
    warned = cache_warnings(out.stderr)
    assert len(warned) == 1 and "numba cache" in warned[0], out.stderr


def test_cache_info_and_clear(cache_copy):
    root, folder = cache_copy
    env = {"BIPED_COURSE_CACHE": str(root)}
    info = strict_json(run("cache", "--info", "--json", env=env).stdout)
    assert info["root"] == str(root) and info["code"] == cache.source_hash()
    mine = [e for e in info["entries"] if e["model"] == "dof3_shape_physical" and e["current"]]
    # the three generated modules (copied from the shipped model: no pickle, not derived)
    assert mine and mine[0]["files"] >= 3 and mine[0]["bytes"] > 5_000
    kern = [e for e in info["entries"] if e["model"] == "kernel"]
    assert len(kern) == 1 and kern[0]["current"] and kern[0]["files"] >= 2   # py + ready
    # a user's files beside the cache's, named like ours: none is the cache's to delete
    (root / "notes.txt").write_text("not ours")
    theirs = [root / "0123456789ab", root / "models" / "fedcba987654", root / "kernels"
              / "mine"]
    for d in theirs:
        d.mkdir(parents=True, exist_ok=True)
        (d / "data.csv").write_text("1,2\n")
    out = run("cache", "--clear", "--json", env=env)
    assert out.returncode == 0 and strict_json(out.stdout)["removed"] == 2  # models, kernels
    assert not folder.exists() and (root / "notes.txt").exists()
    assert all((d / "data.csv").read_text() == "1,2\n" for d in theirs)
    assert strict_json(run("cache", "--json", env=env).stdout)["entries"] == []


def test_an_unwritable_cache_falls_back_to_a_temporary_folder(tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    code = ("import biped_course as bc\n"
            "print(bc.derive(3).numeric().D([3.0, 3.3, 0.1])[0, 0])\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={**os.environ, "BIPED_COURSE_CACHE": str(blocker / "cache")})
    assert out.returncode == 0, out.stderr
    assert float(out.stdout) == pytest.approx(bc.numeric_model(3).D([3.0, 3.3, 0.1])[0, 0])
    warned = cache_warnings(out.stderr)
    assert len(warned) == 1 and "cannot write the model cache" in warned[0], out.stderr


def test_a_device_as_the_cache_falls_back_without_reading_it():
    """BIPED_COURSE_CACHE=/dev/zero: the warning names the path in its text; nothing
    reads the device (a warning with the path as its file name made linecache read
    /dev/zero without end)."""
    out = run("walk", "--steps", "1", "--json", env={"BIPED_COURSE_CACHE": "/dev/zero"},
              timeout=120)
    assert out.returncode == 0, out.stderr
    warned = cache_warnings(out.stderr)
    assert len(warned) == 1 and "/dev/zero" in warned[0], out.stderr
    assert len(out.stderr) < 2000, out.stderr[:2000]
    assert strict_json(out.stdout)["steps"] == 1


def test_a_failed_write_leaves_no_temporary_file(tmp_path, monkeypatch):
    target = tmp_path / "dynamics.py"

    def full(self, data):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(Path, "write_text", full)
    with pytest.raises(OSError, match="No space"):
        cache.write_atomic(target, "x = 1\n")
    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------------------
# bounded runs
# ---------------------------------------------------------------------------
@pytest.fixture(scope="module")
def w3():
    return gait.build("walk3")


def test_dof_has_a_stated_maximum():
    from biped_course.model.checks import MAX_DOF
    with pytest.raises(errors.ModelError, match=f"at most {MAX_DOF} links"):
        bc.derive(1000000001, coords="relative")
    out = run("generate", "--dof", "1000000001", "--out", "/tmp/never")
    assert out.returncode == 2 and len(out.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize("kw", [dict(steps=10 ** 9), dict(Ts=1e-9), dict(tstep=1e9)])
def test_walks_that_would_exhaust_memory_are_refused_up_front(w3, kw, monkeypatch):
    args = dict(steps=10)
    args.update(kw)
    def attempted(*a, **k):
        raise AssertionError("the walk was attempted")
    monkeypatch.setattr(w3, "phase", attempted)             # refused, not attempted
    with pytest.raises(errors.SimulationError, match="over the budget of 2 GB"):
        w3.walk(q0=w3.gait["q0"], dq0=w3.gait["dq0"], **args)


def test_keep_every_thins_samples_but_keeps_steps_exact(w3):
    full = w3.walk(8, w3.gait["q0"], w3.gait["dq0"])
    thin = w3.walk(8, w3.gait["q0"], w3.gait["dq0"], keep_every=25)
    assert len(thin.t) == -(-len(full.t) // 25)
    np.testing.assert_array_equal(thin.t, full.t[::25])
    np.testing.assert_array_equal(thin.step_times, full.step_times)
    np.testing.assert_array_equal(thin.x_final, full.x_final)
    assert thin.speed == full.speed


# ---------------------------------------------------------------------------
# operating-system errors: one line, checked before the work
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("args,where", [
    (["walk", "--save", "/nonexistent/w.png"], "/nonexistent"),
    (["generate", "--out", "/etc/hostname"], "/etc/hostname"),
    (["generate", "--out", "/etc/hostname/sub"], "/etc/hostname"),
])
def test_os_errors_are_one_line_naming_the_path(args, where):
    """Checked before walking or deriving: the probe ends any walk or derivation with
    status 99, so status 1 means the path was refused first."""
    p = probed(*args, env={**os.environ, "BIPED_COURSE_PROBE_WORK": "refuse"})
    stdout, stderr = p.communicate(timeout=120)
    assert p.returncode == 1, stderr
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and where in lines[0], stderr
    assert stdout == ""


# ---------------------------------------------------------------------------
# an interrupt keeps the walk
# ---------------------------------------------------------------------------
def test_ctrl_c_returns_the_steps_walked_so_far(w3):
    """SIGINT once three swing phases have ended (the probe's word, not a clock): at
    least the first two steps are recorded (the signal may land in the probe's own
    print, before the third is)."""
    p = probed("walk", "--steps", "2000", "--json",
               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    seen = wait_for(p, "phase done", 3)
    p.send_signal(signal.SIGINT)
    out, rest = p.communicate(timeout=120)
    err = seen + rest
    assert p.returncode == 130, err
    res = strict_json(out)
    assert res["stop_reason"].startswith("interrupted") and 2 <= res["steps"] < 2000
    # the steps kept are the steps walked: the same walk in this process, as far
    # again, has the same speed and final time
    assert res["gait"] == "walk3"
    same = w3.walk(res["steps"], w3.gait["q0"], w3.gait["dq0"])
    assert res["speed"] == pytest.approx(same.speed, rel=1e-12)
    assert res["t_final"] == pytest.approx(same.t_final, rel=1e-12)


def test_a_signal_while_a_step_is_recorded_waits_for_the_record():
    """Interrupts.held: Ctrl-C inside the block is delivered when it ends, whole; with
    deliver=False it is only noted; outside a block it raises at once."""
    from biped_course.sim.interrupts import Interrupts
    done = []
    with Interrupts() as irq:
        with pytest.raises(KeyboardInterrupt):
            with irq.held():
                os.kill(os.getpid(), signal.SIGINT)
                done.append("first")              # still runs: the signal waits
                done.append("second")
        assert done == ["first", "second"] and irq.seen
        with irq.held(deliver=False):
            os.kill(os.getpid(), signal.SIGINT)
            done.append("third")
        with pytest.raises(KeyboardInterrupt):
            os.kill(os.getpid(), signal.SIGINT)
            for _ in range(10 ** 6):              # raised at once, inside the loop
                pass
    assert done == ["first", "second", "third"]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_an_interrupt_inside_a_step_keeps_the_steps_before(w3, monkeypatch):
    calls = {"n": 0}
    real = w3.phase

    def phase(*a, **kw):
        calls["n"] += 1
        if calls["n"] == 4:
            raise KeyboardInterrupt
        return real(*a, **kw)
    monkeypatch.setattr(w3, "phase", phase)
    r = w3.walk(10, w3.gait["q0"], w3.gait["dq0"])
    assert r.outcome.reason is StopReason.INTERRUPTED and r.n_steps == 3
    assert r.outcome.step == 4 and r.t[-1] < r.t_final + 1e-12


# ---------------------------------------------------------------------------
# stop reasons that tell the truth
# ---------------------------------------------------------------------------
def test_a_blow_up_is_divergence_not_a_fall(w3):
    r = w3.with_(speed_limit=0.5).walk(3, w3.gait["q0"], w3.gait["dq0"])
    assert r.outcome.reason is StopReason.DIVERGED and not r.fell
    assert "numerical blow-up, not a fall" in r.stop_reason
    r2 = w3.with_(speed_limit=0.5).walk(3, w3.gait["q0"], w3.gait["dq0"], method="RK45")
    assert r2.outcome.reason is StopReason.DIVERGED


@pytest.mark.parametrize("method", ["rk4", "RK45"])
def test_singular_is_reported_where_it_happened(w3, method):
    q0, dq0 = w3.gait["q0"], w3.gait["dq0"]
    c0 = w3.controller.decoupling_cond(np.asarray(q0), np.asarray(dq0))
    r = w3.with_(cond_max=c0 * 1.02).walk(3, q0, dq0, method=method)
    exc = r.outcome.error
    assert r.outcome.reason is StopReason.SINGULAR and isinstance(exc, errors.SingularDecouplingError)
    assert exc.t > 0.01 and exc.cond > c0 * 1.02
    assert np.abs(exc.q - np.asarray(q0)).max() > 1e-3      # not the initial state
    # the reported q really has that condition number
    assert w3.controller.decoupling_cond(exc.q, exc.dq) == pytest.approx(exc.cond, rel=1e-2)


def test_rk4_accuracy_guard_refuses_an_inaccurate_step(w3):
    """Ts = 0.15 s gave a period of 1.283 s against 0.943 s at 1 ms, silently: now it is
    refused with a suggested Ts, and following the suggestions reaches a walk whose
    period is within 0.1 % of the 1 ms one.  A stiff gait whose fast modes are barely
    excited keeps its small but large-|lambda Ts| step."""
    import re
    q0, dq0 = w3.gait["q0"], w3.gait["dq0"]
    fine = w3.walk(3, q0, dq0)
    Ts, tried = 0.15, []
    for _ in range(4):
        r = w3.walk(3, q0, dq0, Ts=Ts)
        tried.append((Ts, r.n_steps))
        if r.outcome.reason is not StopReason.STEP_TOO_LARGE:
            break
        assert "accurate" in r.stop_reason
        Ts = float(re.search(r"use Ts < ([0-9.e-]+) s", r.stop_reason).group(1))
    assert r.n_steps == 3, tried
    assert tried[0] == (0.15, 0) and len(tried) >= 2
    assert r.period == pytest.approx(fine.period, rel=1e-3)
    stiff = gait.build("walk3", vmax=[5000.0, 5000.0])       # modes at -5000 1/s
    assert stiff.walk(1, q0, dq0, Ts=2e-4).n_steps == 1


# ---------------------------------------------------------------------------
# strict JSON from every command
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("args", [
    ["walk", "--steps", "3", "--Ts", "1.0", "--json"],
    ["walk", "--steps", "2", "--json"],
    ["limit-cycle", "--dof", "3", "--warmup", "5", "--json"],
    ["design", "--dof", "3", "--json"],
    ["cache", "--json"],
    ["bench", "--only", "rhs_dof5", "--json"],
])
def test_every_json_output_is_strict_json(args, tmp_path):
    out = run(*args)
    assert out.returncode == 0, out.stderr
    res = strict_json(out.stdout)
    if args[:4] == ["walk", "--steps", "3", "--Ts"]:
        assert res["period"] is None and res["speed"] is None and res["steps"] == 0
    gen = run("generate", "--dof", "3", "--out", str(tmp_path / "g"), "--json")
    assert gen.returncode == 0 and len(strict_json(gen.stdout)["files"]) == 5


# ---------------------------------------------------------------------------
# the smaller ones: each a one-line error naming the culprit
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("kw,match", [
    (dict(steps=-3), r"steps = -3: must be a whole number >= 1"),
    (dict(steps=2.5), r"steps = 2.5"),
    (dict(steps="3"), r"steps = '3'"),
    (dict(tstep=float("nan")), r"tstep .* = nan: must be a positive, finite number"),
    (dict(rtol=float("nan")), r"rtol = nan"),
    (dict(Tsim=float("nan")), r"Tsim .* = nan"),
    (dict(keep_every=0), r"keep_every = 0"),
])
def test_bad_walk_settings_name_the_culprit(w3, kw, match):
    args = dict(steps=3, q0=w3.gait["q0"], dq0=w3.gait["dq0"])
    args.update(kw)
    with pytest.raises(errors.SimulationError, match=match):
        w3.walk(**args)


def test_gait_walk_with_negative_steps():
    with pytest.raises(errors.SimulationError, match="steps = -3"):
        gait.walk("walk3", -3)


def test_fixed_point_checks_its_initial_state(w3):
    hs = w3.hybrid_system()
    with pytest.raises(errors.SimulationError, match=r"x0 has shape \(4,\), expected \(6,\)"):
        poincare.fixed_point(hs, np.zeros(4))
    with pytest.raises(errors.SimulationError, match="x0 contains NaN"):
        poincare.fixed_point(hs, np.full(6, np.nan))


def test_numeric_model_input_messages():
    num = bc.numeric_model(3)
    with pytest.raises(errors.ModelError, match=r"one torque per input of the dof-3 model \(2 inputs\)"):
        num.accel([3, 3, 0], [0, 0, 0], [1, 2, 3])
    with pytest.raises(errors.ModelError, match="params must be a dict name -> value"):
        bc.numeric_model(3, [1, 2, 3])


def test_bench_with_an_unknown_name():
    out = run("bench", "--only", "bogus")
    assert out.returncode == 2 and "unknown benchmark(s) ['bogus']" in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1


# ---------------------------------------------------------------------------
# the command line: errors as JSON under --json, SIGTERM, flags that conflict
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("args,status,culprit", [
    (["walk", "--steps", "0", "--json"], 2, "--steps"),
    (["walk", "--bogus", "--json"], 2, "--bogus"),
    (["walk", "--dof", "5", "--gait", "walk3", "--json"], 2, "--dof 5"),
    (["walk", "--convention", "thesis", "--gait", "walk3", "--json"], 2, "--convention"),
    (["limit-cycle", "--dof", "5", "--gait", "walk3", "--json"], 2, "--dof 5"),
    (["walk", "--save", "/nonexistent/w.png", "--json"], 1, "/nonexistent"),
])
def test_errors_under_json_are_json(args, status, culprit):
    """Under --json an error is one JSON object on stdout with an ``error`` key (and the
    one line on stderr, as without --json); the conflicting --dof, --convention and
    --gait are refused instead of one of them being ignored."""
    out = run(*args)
    assert out.returncode == status, out.stderr
    err = strict_json(out.stdout)
    assert set(err) == {"error", "status"} and err["status"] == status
    assert culprit in err["error"] and culprit in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1, out.stderr


def test_sigterm_keeps_the_walk_like_ctrl_c(w3):
    """SIGTERM once two phases have ended: the walk walked so far is printed, status 143."""
    p = probed("walk", "--steps", "2000", "--json")
    wait_for(p, "phase done", 3)
    p.send_signal(signal.SIGTERM)
    out, err = p.communicate(timeout=120)
    assert p.returncode == 143, err
    res = strict_json(out)
    assert res["stop_reason"].startswith("interrupted") and 2 <= res["steps"] < 2000
    same = w3.walk(res["steps"], w3.gait["q0"], w3.gait["dq0"])
    assert res["speed"] == pytest.approx(same.speed, rel=1e-12)


@pytest.mark.parametrize("speed", [0, -1, float("nan"), float("inf"), "fast"])
def test_optimize_refuses_a_speed_that_is_no_speed(speed):
    with pytest.raises(errors.DesignError, match="speed = .*positive, finite"):
        gait.optimize("rabbit5_hzd", speed=speed, progress=False)


@pytest.mark.slow
def test_optimize_that_cannot_reach_the_speed_exits_2():
    """100 m/s: the optimizer ends infeasible; the command says which constraint fails
    (the JSON keeps the numbers, with ``feasible`` false and an ``error``), status 2."""
    out = run("optimize", "--speed", "100", "--maxiter", "5", "--json")
    assert out.returncode == 2, out.stderr
    res = strict_json(out.stdout)
    assert res["feasible"] is False and "no feasible gait at --speed 100" in res["error"]
    assert "constraint" in out.stderr.strip().splitlines()[-1]


@pytest.mark.parametrize("u_max", [float("nan"), 0.0, -5.0, [10.0, float("nan")], "big"])
def test_a_torque_limit_that_is_no_limit_is_refused(w3, u_max):
    """NaN used to pass (NaN <= 0 is false) and switched saturation off."""
    with pytest.raises(errors.DesignError, match="u_max"):
        w3.with_(u_max=u_max)


def test_a_walk_of_no_time_has_no_speed_and_no_warning(recwarn):
    """thesis3 under its contact rule: the first 'step' is an impact at t = 0 (the
    printed initial state has the swing foot under the ground, erratum 5)."""
    res = gait.walk("thesis3", 1)
    assert res.n_steps == 1 and res.step_times[0] == 0.0
    assert np.isnan(res.speed)
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]


@pytest.mark.parametrize("kw,culprit", [(dict(atol=1e-300), "atol = 1e-300"),
                                        (dict(rtol=1e-18), "rtol = 1e-18")])
def test_tolerances_finer_than_float64_are_refused(w3, kw, culprit):
    """atol = 1e-300 made RK45 crawl, then end as 'took longer than tstep = 2 s' at
    t = 0.086 s: refused up front now, naming the tolerance."""
    with pytest.raises(errors.SimulationError, match=culprit):
        w3.walk(2, w3.gait["q0"], w3.gait["dq0"], method="RK45", **kw)


def test_a_guard_that_chatters_is_a_stall_not_a_timeout(w3):
    """Guard crossings rejected without end (here: a dead zone the foot never leaves,
    with the guard flipping sign every few ms) end the phase as STALLED, saying why."""
    from biped_course.sim.hybrid import HybridSystem
    hs = HybridSystem(lambda t, x: np.array([1.0, 0.0]), lambda t, x: np.cos(200 * x[0]),
                      lambda x: x, accept=lambda t, x: False, t_max=100.0)
    ph = hs.phase([0.0, 0.0], method="RK45")
    assert ph.status == "stalled" and "crossed zero 1000 times" in ph.info["why"]
    assert ph.t_event < 100.0


@pytest.mark.parametrize("method", ["rk4", "RK45", "LSODA"])
def test_thesis3_walks_alike_under_every_integrator(method):
    """The thesis's contact rule (2.75): its printed initial state has the swing foot
    under the ground (erratum 5), an impact at t = 0; the solve_ivp path applies the
    rule too now (it used to call that a fall at step 1), so every method walks.  Its
    later impacts happen as the foot, under the ground, leaves the dead zone (erratum 9):
    RK4 places those at the end of its 1 ms step, solve_ivp where they happen, and as
    this walk is not a stable gait the difference grows (28 ms by step 16); the first
    eleven steps agree to 2 ms."""
    res = gait.walk("thesis3", 16, method=method)
    ref = gait.walk("thesis3", 16)
    assert res.n_steps == ref.n_steps == 16, res.stop_reason
    assert res.step_times[0] == 0.0
    np.testing.assert_allclose(res.step_times[:11], ref.step_times[:11], rtol=0, atol=2e-3)


def test_step_records_count_against_the_memory_budget(w3):
    """Ten million steps thinned to a sample in a million still keep ten million step
    records: refused up front.  What a step's record really costs, measured here, is
    within what the budget counts for it."""
    import tracemalloc

    from biped_course.sim.walker import STEP_RECORD_BYTES
    with pytest.raises(errors.SimulationError, match="over the budget of 2 GB"):
        w3.walk(10 ** 7, w3.gait["q0"], w3.gait["dq0"], keep_every=10 ** 6)
    w3.walk(3, w3.gait["q0"], w3.gait["dq0"])                  # warm: nothing left to load
    tracemalloc.start()
    try:
        r = w3.walk(1000, w3.gait["q0"], w3.gait["dq0"], keep_every=10 ** 6, progress=False)
        kept, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert r.n_steps == 1000 and len(r.t) <= 2
    assert kept / 1000 < STEP_RECORD_BYTES, f"{kept / 1000:.0f} B a step kept"
    row = 8 * (2 * w3.model.dof + 4 * w3.outputs.m + 4)        # the one step's buffer
    buffer = row * (2.0 / 1e-3 + 3)
    assert (peak - buffer) / 1000 < STEP_RECORD_BYTES, f"{(peak - buffer) / 1000:.0f} B"


# ---------------------------------------------------------------------------
# saves: bounded memory, Ctrl-C, a full disk
# ---------------------------------------------------------------------------
SAVE_RSS = """import json, resource, sys
import matplotlib; matplotlib.use("Agg")
from biped_course import gait
from biped_course.course.plots import save_walk
res = gait.walk("walk3", int(sys.argv[1]))
save_walk(res, sys.argv[2])
print(json.dumps({"rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def test_a_gif_save_holds_one_frame_at_a_time(tmp_path):
    """Ten times the frames, about the same peak memory (matplotlib's Pillow writer
    kept every frame: some 50 MB a step); the file is a looping GIF of all of them, at
    10 frames per simulated second."""
    from PIL import Image
    rss = {}
    for steps in (2, 20):
        out = subprocess.run([sys.executable, "-c", SAVE_RSS, str(steps),
                              str(tmp_path / f"w{steps}.gif")], capture_output=True,
                             text=True, timeout=600)
        assert out.returncode == 0, out.stderr
        rss[steps] = json.loads(out.stdout)["rss_mb"]
    assert rss[20] - rss[2] < 40, rss
    res = gait.walk("walk3", 20)
    im = Image.open(tmp_path / "w20.gif")
    assert im.info["loop"] == 0 and im.info["duration"] == 100
    assert im.n_frames == len(np.arange(res.t[0], res.t[-1] + 1e-12, 0.1))


def test_ctrl_c_while_saving_stops_the_save_and_prints_the_walk(tmp_path):
    """SIGINT after three frames: no file is left, the walk's JSON is printed with the
    reason, status 130 (the save used to go on, and a second Ctrl-C was ignored)."""
    code = PROBED_CLI.replace('from biped_course.cli import main', '''from biped_course.course.plots import gif
real_add = gif.GifWriter.add
def add(self, rgb):
    n = real_add(self, rgb)
    print("frame written", file=sys.stderr, flush=True)
    return n
gif.GifWriter.add = add
from biped_course.cli import main''')
    target = tmp_path / "walk.gif"
    p = probed("walk", "--steps", "20", "--save", str(target), "--json", code=code,
               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    wait_for(p, "frame written", 3)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=120)
    assert p.returncode == 130, err
    res = strict_json(out)
    assert res["steps"] == 20 and res["saved"] is None and "interrupted while saving" in res["error"]
    assert not target.exists()


@pytest.fixture
def full_disk(tmp_path):
    """A 256 kB filesystem of its own (tmpfs; needs root, as CI has), 200 kB of it a
    user's file, unmounted after."""
    mnt = tmp_path / "tiny"
    mnt.mkdir()
    out = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", str(mnt)],
                         capture_output=True, text=True)
    if out.returncode != 0:
        pytest.skip(f"cannot mount a small filesystem here: {out.stderr.strip()}")
    (mnt / "theirs.txt").write_text("a user's file\n" * 14_000)
    try:
        yield mnt
    finally:
        subprocess.run(["umount", str(mnt)], check=True)


def test_a_save_onto_a_full_disk_is_refused_before_drawing_and_leaves_nothing(full_disk):
    """The GIF of 30 steps needs some MB: refused after the first frame (the disk is
    asked before the rest are drawn), naming the path, the walk printed, status 1."""
    target = full_disk / "walk.gif"
    out = run("walk", "--steps", "30", "--save", str(target), "--json", timeout=600)
    assert out.returncode == 1, out.stderr
    res = strict_json(out.stdout)
    assert res["steps"] == 30 and res["saved"] is None
    assert str(target) in res["error"] and "space" in res["error"]
    assert str(target) in out.stderr.strip().splitlines()[-1]
    assert sorted(p.name for p in full_disk.iterdir()) == ["theirs.txt"]


def test_generate_onto_a_full_disk_names_the_path_and_leaves_no_half_model(full_disk):
    out = run("generate", "--dof", "5", "--out", str(full_disk / "rabbit"), timeout=600)
    assert out.returncode == 1, out.stderr
    line = out.stderr.strip().splitlines()[-1]
    assert str(full_disk / "rabbit") in line and "space" in line
    left = sorted(p.relative_to(full_disk).as_posix() for p in full_disk.rglob("*"))
    assert left in (["theirs.txt"], ["rabbit", "theirs.txt"]), left
    assert (full_disk / "theirs.txt").read_text() == "a user's file\n" * 14_000


def test_generate_shipped_writes_where_out_says_and_not_into_the_package(tmp_path):
    from biped_course.model import shipped
    before = (shipped.SHIPPED / "manifest.json").read_bytes()
    out = run("generate", "--shipped", "--out", str(tmp_path / "gen"), "--json", timeout=600)
    assert out.returncode == 0, out.stderr
    files = [Path(f) for f in strict_json(out.stdout)["files"]]
    assert files and all(tmp_path / "gen" in f.parents for f in files)
    assert (tmp_path / "gen" / "manifest.json").read_bytes() == before   # the same models
    assert (shipped.SHIPPED / "manifest.json").read_bytes() == before
