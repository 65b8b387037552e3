"""The numbers the chapters state are the numbers the package computes.

Each test recomputes a number from the package and compares it with the value written in
a notebook's markdown (found in its cell by a regular expression), so that the text and
the code cannot drift apart.  The text of chapters 1-10 is read from the instructor's
sources (``notebooks/solutions``; ``release --check`` keeps the student notebooks equal to
them), chapter 11 from ``notebooks/11_dashboard.ipynb``.
"""
import contextlib
import io
import json
import re
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

NB = Path(__file__).resolve().parent.parent / "notebooks"
SOURCES = NB / "solutions"


# -- reading the text --------------------------------------------------------------------
@lru_cache(maxsize=None)
def _cells(path):
    nb = json.loads(Path(path).read_text(encoding="utf-8"))
    return {c.get("id"): ("".join(c["source"]) if isinstance(c["source"], list) else c["source"])
            for c in nb["cells"]}


def text(notebook, cell_id):
    """The source of one cell of a chapter, by the cell's id."""
    path = SOURCES / notebook if (SOURCES / notebook).exists() else NB / notebook
    cells = _cells(str(path))
    assert cell_id in cells, f"{notebook} has no cell {cell_id!r}"
    return cells[cell_id]


def markdown(notebook):
    """All the markdown of a chapter, one string."""
    path = SOURCES / notebook if (SOURCES / notebook).exists() else NB / notebook
    nb = json.loads(path.read_text(encoding="utf-8"))
    return "\n".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "markdown")


_NUM = r"(-?\d+(?:\.\d+)?)"
#: a number as the text writes it: 0.707, -214, 2.3\times10^{-5}, $2.3\times10^{-5}$
_SCI = r"\$?(-?\d+(?:\.\d+)?)(?:\s*\\times\s*10\^\{(-?\d+)\})?\$?"


def numbers(pattern, s, n=None):
    """The numbers captured by ``pattern`` in ``s`` (whitespace in the pattern matches any run
    of whitespace, so line breaks in the markdown do not matter).  ``{x}`` in the pattern
    stands for a plain number, ``{e}`` for one in scientific notation."""
    rx = re.escape(pattern)
    rx = re.sub(r"(\\ )+", r"\\s+", rx)
    rx = rx.replace(r"\{x\}", _NUM).replace(r"\{e\}", _SCI)
    m = re.search(rx, s)
    assert m, f"the text no longer says {pattern!r}"
    g = list(m.groups())
    out = []
    i = 0
    sci_count = pattern.count("{e}")
    parts = re.findall(r"\{[xe]\}", pattern)
    for p in parts:
        if p == "{x}":
            out.append(float(g[i]))
            i += 1
        else:
            mant, exp = g[i], g[i + 1]
            out.append(float(mant) * (10.0 ** int(exp) if exp is not None else 1.0))
            i += 2
    assert sci_count == parts.count("{e}")
    if n is not None:
        assert len(out) == n
    return out


def close(stated, computed, rel=None, digits=None):
    """Is the number the text states the computed one, to the precision it is written with?"""
    if digits is not None:
        return abs(stated - round(computed, digits)) <= 0.51 * 10.0 ** -digits
    return abs(stated - computed) <= rel * abs(computed)


# -- the package's side, computed once ----------------------------------------------------
@lru_cache(maxsize=None)
def walk(name, steps=2):
    from biped_course import gait
    w = gait.build(name)
    return w, w.walk(steps, w.gait["q0"], w.gait["dq0"], progress=False)


def first_impact(name):
    """The outputs and their rates at the first sample after the first impact of a walk."""
    w, r = walk(name)
    k = np.flatnonzero(r.step == 1)[0]
    return r.y[k], r.dy[k], r.dy[k - 1]


def surface_rates(name):
    """The output rates an impact leaves from the end of the constraint surface, per rad/s
    of phase rate before it (``hzd.invariance_error``'s quantity, per output)."""
    from biped_course.control import hzd
    w, _ = walk(name)
    imp = hzd.surface_impact(w.model, w.outputs)
    y, dy, _, _ = w.outputs.evaluate(imp["q_plus"], imp["dq_plus"])
    return y, dy


@lru_cache(maxsize=None)
def limit_cycle_walk3():
    """``python -m biped_course limit-cycle --dof 3 --json``, as the chapters cite it."""
    from biped_course.cli import main
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(["limit-cycle", "--dof", "3", "--json"]) == 0
    return json.loads(out.getvalue())


@lru_cache(maxsize=None)
def fixed_point(name):
    from biped_course import gait
    from biped_course.sim import poincare
    w = gait.build(name)
    return poincare.fixed_point(w.hybrid_system(), np.r_[w.gait["q0"], w.gait["dq0"]])


# -- item 1: an impact of walk3 or rabbit5 keeps the outputs at zero, their rates jump -----
def test_walk3_and_rabbit5_impacts_leave_the_outputs_at_zero_and_their_rates_moving():
    from biped_course.control import hzd
    s = text("10_feasibility.ipynb", "ch10-torque-2")
    y3, dy3, before3 = first_impact("walk3")
    y5, dy5, before5 = first_impact("rabbit5")
    assert np.abs(y3).max() < 1e-9 and np.abs(y5).max() < 1e-8          # y+ = 0
    assert np.abs(before3).max() < 1e-6 and np.abs(before5).max() < 1e-6  # on Z before it
    a, b = numbers("their rates at {x} and {x} rad/s", s, 2)
    assert close(a, dy3[0], digits=2) and close(b, dy3[1], digits=2), (a, b, dy3)
    (c,) = numbers("rabbit5's rates reach {x} rad/s", s, 1)
    assert close(c, np.abs(dy5).max(), digits=2), (c, dy5)
    # per rad/s of phase rate before the impact, at the end of the constraint surface
    ys3, ds3 = surface_rates("walk3")
    ys5, ds5 = surface_rates("rabbit5")
    assert np.abs(ys3).max() < 1e-12 and np.abs(ys5).max() < 1e-12
    a, b, c = numbers("walk3's are {x} and {x} rad/s and rabbit5's reach {x} rad/s", s, 3)
    assert close(a, ds3[0], digits=2) and close(b, ds3[1], digits=2), (a, b, ds3)
    assert close(c, np.abs(ds5).max(), digits=2), (c, ds5)
    w3, _ = walk("walk3")
    assert hzd.invariance_error(w3.model, w3.outputs)[0] == pytest.approx(0.0, abs=1e-12)
    # chapters 8 and 9 quote the same per-unit-phase-rate numbers
    (d,) = numbers("at up to {x} rad/s for a phase rate of 1 rad/s",
                   text("08_zero_dynamics.ipynb", "cell-18"), 1)
    assert close(d, np.abs(ds3).max(), digits=2)
    (e,) = numbers("at up to {x} rad/s per rad/s of phase rate", text("09_five_link_walker.ipynb", "ch9-22"), 1)
    assert close(e, np.abs(ds5).max(), digits=2)
    assert r"y^+ \neq 0" not in markdown("10_feasibility.ipynb")


def test_hzd_impacts_leave_outputs_and_rates_at_zero():
    for name in ("walk3_hzd", "rabbit5_hzd"):
        y, dy, _ = first_impact(name)
        assert np.abs(y).max() < 1e-8 and np.abs(dy).max() < 1e-6, name   # integration accuracy


# -- item 5: the rates of chapter 3's case and of exercise 3.3 ------------------------------
def _rates(s, which=0):
    found = re.findall(r"\\dot q\^- = \[(-?[\d.]+),\\ (-?[\d.]+),\\ (-?[\d.]+)\]", s)
    assert len(found) > which, s
    return np.array([float(v) for v in found[which]])


def test_chapter_3_states_the_rates_the_functions_use():
    from biped_course.course import exercises as ex
    _, _, dq_case = ex.impact_case()
    assert np.allclose(_rates(text("03_impact.ipynb", "imp-case")), dq_case)
    s = text("03_impact.ipynb", "ex3-3")
    assert np.allclose(_rates(s, 0), dq_case)                       # "whose case ... lands with"
    assert np.allclose(_rates(s, 1), ex.STEP_DESIGN["dq"])          # the exercise's own rates
    assert 'ex.STEP_DESIGN["dq"]' in s


# -- item 6: the compass gait's angles, counter-clockwise in chapters 2 and 3 and the package -
def test_compass_gait_angles_are_chapter_2s_and_the_packages():
    from biped_course.sim import compass
    p_H = r"p_H = p + l \begin{bmatrix} -\sin\theta_s \\ \cos\theta_s \end{bmatrix}"
    assert p_H in text("03_impact.ipynb", "imp-compass")
    assert r"p_H = l \begin{bmatrix} -\sin\theta_s \\ \cos\theta_s \end{bmatrix}" in \
        text("02_lagrange.ipynb", "ex22-statement")
    # in that convention the swing foot lies on the slope on the package's guard
    P = compass.GOSWAMI
    l, gam = P["a"] + P["b"], P["gamma"]
    cg = compass.compass_gait(**P)
    for ts in (-0.3, 0.1, 0.25):
        tn = -2 * gam - ts
        x = np.array([tn, ts, 0.0, 0.0])
        assert abs(cg.guard(0.0, x)) < 1e-15
        foot = l * np.array([np.sin(tn) - np.sin(ts), np.cos(ts) - np.cos(tn)])
        assert abs(foot[1] * np.cos(gam) + foot[0] * np.sin(gam)) < 1e-12
        assert (foot[0] > 0) == (tn > ts)             # ahead when theta_ns > theta_s: `accept`


# -- item 4: the sign of sigma, the same in chapters 8 and 10 and in the package -----------
def test_sigma_is_clockwise_and_its_rate_is_m_g_x_c():
    rng = np.random.default_rng(4)
    for name in ("walk3", "rabbit5"):
        m = walk(name)[0].model
        n = m.dof
        for _ in range(3):
            q, dq = rng.uniform(-3, 3, n), rng.uniform(-2, 2, n)
            assert m.D(q)[n - 1] @ dq == pytest.approx(-m.angular_momentum(q, dq), abs=1e-9)
            assert -m.G(q)[n - 1] == pytest.approx(m.total_mass * m.params["g"] * m.cog(q)[0], abs=1e-9)
    for nb, cid in (("08_zero_dynamics.ipynb", "cell-14"), ("10_feasibility.ipynb", "ch10-static")):
        s = text(nb, cid)
        assert re.search(r"\\dot\\sigma = -G_n\(q\) = m g\\,x_c", s), nb
        assert re.search(r"clockwise\s+positive", s) and "counter-clockwise positive" not in s, nb


# -- item 10: walk3's eigenvalues, one set in chapters 7 and 8 -----------------------------
def test_walk3_eigenvalues_are_stated_alike_in_chapters_7_and_8():
    ev = np.sort(limit_cycle_walk3()["eigenvalues_abs"])[::-1]
    assert len(ev) == 3
    texts = {"ch7": text("07_poincare.ipynb", "cell-08"),
             "ch8 8.5": text("08_zero_dynamics.ipynb", "cell-22"),
             "ch8 count": text("08_zero_dynamics.ipynb", "cell-24"),
             "ch8 summary": text("08_zero_dynamics.ipynb", "cell-26")}
    (dom,) = numbers("one eigenvalue of {x}", texts["ch7"], 1)
    assert close(dom, ev[0], digits=3)
    a, b = numbers("two more of {e} and {e}", texts["ch7"], 2)
    assert close(a, ev[1], rel=0.05) and close(b, ev[2], rel=0.05)
    a, b = numbers("{e} and {e} for `walk3`", texts["ch8 8.5"], 2)
    assert close(a, ev[1], rel=0.05) and close(b, ev[2], rel=0.05)
    d, a, b = numbers("reports three eigenvalues for `walk3`'s return map, {x}, {e} and {e}",
                      texts["ch8 count"], 3)
    assert close(d, ev[0], digits=3) and close(a, ev[1], rel=0.05) and close(b, ev[2], rel=0.05)
    a, b = numbers("two transverse eigenvalues measured, {e} and {e}", texts["ch8 summary"], 2)
    assert close(a, ev[1], rel=0.05) and close(b, ev[2], rel=0.05)
    a, b = numbers("({e} and {e} for `walk3`, 0.707", texts["ch8 summary"], 2)
    assert close(a, ev[1], rel=0.05) and close(b, ev[2], rel=0.05)


def test_the_closed_loop_over_a_step_and_the_noise_floor():
    from scipy.linalg import expm
    fp3 = fixed_point("walk3")
    A1 = np.array([[0.0, 1.0], [-200.0, -20 * np.sqrt(2)]])        # one output under the LQR
    s7, s8 = text("07_poincare.ipynb", "cell-08"), text("08_zero_dynamics.ipynb", "cell-22")
    lam = -10 * np.sqrt(2)
    (e7,) = numbers(r"e^{\lambda T} = {e}.$$", s7, 1)
    assert close(e7, np.exp(lam * fp3.period), rel=0.05)
    sv3 = np.linalg.svd(expm(A1 * fp3.period), compute_uv=False)
    hi, lo = numbers("singular values, the most and the least it keeps of an error, to {e} and {e}", s7, 2)
    assert close(hi, sv3[0], rel=0.05) and close(lo, sv3[1], rel=0.05)
    fph = fixed_point("walk3_hzd")
    svh = np.linalg.svd(expm(A1 * fph.period), compute_uv=False)
    eh, e3 = numbers("the double eigenvalue $e^{\\lambda T}$: {e} for `walk3_hzd` ($T = 0.693$ s), {e} for", s8, 2)
    assert close(eh, np.exp(lam * fph.period), rel=0.05) and close(e3, np.exp(lam * fp3.period), rel=0.05)
    a, b, c, d = numbers("from {e} to {e} for `walk3_hzd` and from {e} to {e} for `walk3`", s8, 4)
    assert close(a, svh[1], rel=0.05) and close(b, svh[0], rel=0.05)
    assert close(c, sv3[1], rel=0.05) and close(d, sv3[0], rel=0.05)
    (th,) = numbers("{e} and below for `walk3_hzd`", s8, 1)
    evh = np.sort(np.abs(fph.eigenvalues))[::-1]
    assert close(th, evh[1], rel=0.05)
    # the counts: walk3 three, walk3_hzd four of five, rabbit5_hzd eight of nine
    assert len(fp3.eigenvalues) == 3 and len(fph.eigenvalues) == 4
    assert len(fixed_point("rabbit5_hzd").eigenvalues) == 8
    assert "resolves four of the five" in text("08_zero_dynamics.ipynb", "cell-26")
    assert "for `rabbit5_hzd` eight of nine" in text("08_zero_dynamics.ipynb", "cell-26")
    # walk3's singular values at the package's step, and the kept ones' threshold
    sv = np.linalg.svd(fp3.jacobian, compute_uv=False)
    s26 = text("08_zero_dynamics.ipynb", "cell-26")
    a, b, c = numbers("The first three singular values ({x}, {e} and {e})", s26, 3)
    assert close(a, sv[0], digits=1) and close(b, sv[1], rel=0.05) and close(c, sv[2], rel=0.05)
    (f,) = numbers("The fourth singular value ({e})", s26, 1)
    assert close(f, sv[3], rel=0.2)
    (cut,) = numbers("({e} here) keeps the three", s26, 1)
    assert close(cut, 1e-7 * sv[0], rel=0.05)
    assert np.sum(sv > 1e-7 * sv[0]) == 3


# -- items 7 and 8: the zero dynamics of the designs of exercise 8.3 -----------------------
def test_the_designs_of_exercise_8_3_explained_by_the_numbers():
    from biped_course import gait
    from biped_course.control import hzd
    m = gait.walk3_hzd.model()
    zd = lambda *d: hzd.zero_dynamics(m, gait.walk3_hzd.outputs(*d))   # noqa: E731
    s = text("08_zero_dynamics.ipynb", "8cdc9c0f")
    long_ = zd(0.35, 0.3, 0.05)
    (d2,) = numbers(r"$\delta_{\mathrm{zero}}^2$ falls to {x}", s, 1)
    assert close(d2, long_.delta_zero_sq, digits=2)
    left, hump = numbers(r"the impact leaves $\delta_{\mathrm{zero}}^2\zeta^* = {x}$, less than the climb to the top needs, $\max V = {x}$", s, 2)
    assert close(left, long_.delta_zero_sq * long_.zeta_star, digits=0)
    assert close(hump, long_.V.max(), digits=0)
    (mg,) = numbers("and the hip stalls and falls back (`margin` $= {x}$)", s, 1)
    assert close(mg, long_.summary()["margin"], digits=0) and not long_.exists
    low, own = zd(0.3, 0.1, 0.05), zd(0.3, 0.3, 0.05)
    v_low, v_own = numbers(r"($V_{\mathrm{zero}} = {x}$ instead of ${x}$)", s, 2)
    assert close(v_low, low.V_zero, digits=0) and close(v_own, own.V_zero, digits=0)
    (mg2,) = numbers("cannot carry the hip over the top (`margin` $= {x}$)", s, 1)
    assert close(mg2, low.summary()["margin"], digits=0) and not low.exists and own.exists
    # 8.2: sigma is not conserved, the impact multiplies it by delta_zero
    s2 = text("08_zero_dynamics.ipynb", "6f27f956")
    assert "is conserved" not in s2 and "It is not conserved" in s2
    assert own.delta_zero ** 2 == pytest.approx(own.delta_zero_sq) and own.delta_zero < 1


# -- item 2: the optimized gaits' cost of transport ----------------------------------------
def test_cost_of_transport_of_the_optimized_gaits():
    from biped_course import gait
    from biped_course.gait.rabbit5_optimized import OPTIMIZED
    s = text("09_five_link_walker.ipynb", "ch9-22")
    cot = {}
    for name in ("rabbit5_hzd", "rabbit5_v050", "rabbit5_v075", "rabbit5_v100"):
        cot[name] = gait.cost_of_transport(walk(name, 4)[1])
    a, b, c = numbers("grows from {x} at 0.5 m/s through {x} at 0.75 m/s to {x} at 1 m/s", s, 3)
    assert close(a, cot["rabbit5_v050"], digits=3) and close(b, cot["rabbit5_v075"], digits=3)
    assert close(c, cot["rabbit5_v100"], digits=3)
    j = numbers("the squared torque per metre ({x}, {x} and {x} N² m s per", s, 3)
    for stated, name in zip(j, ("rabbit5_v050", "rabbit5_v075", "rabbit5_v100")):
        assert close(stated, OPTIMIZED[name]["cost"], digits=0)
    v75, vh = numbers("`rabbit5_v075` ({x}) is no lower than `rabbit5_hzd`'s ({x})", s, 2)
    assert close(v75, cot["rabbit5_v075"], digits=3) and close(vh, cot["rabbit5_hzd"], digits=3)
    assert "as for people" not in s and "Ralston 1958" in s and "Bertram and Ruina 2001" in s


# -- item 3: what the torso's lean does (chapter 11) ---------------------------------------
def test_the_lean_is_about_angular_momentum_not_energy():
    from biped_course import gait
    from biped_course.control import hzd
    from biped_course.gait import walk3
    s = text("11_dashboard.ipynb", "cell-04")
    assert "feeds the walk with energy" not in s
    w = gait.build("walk3")
    m = w.model
    fp = fixed_point("walk3")
    xm = w.hybrid_system().phase(fp.x).x_event                    # just before the impact
    imp = m.impact(xm[:3], xm[3:])
    Ek_minus, Ep_minus = m.energies(xm[:3], xm[3:])
    Ek_plus, Ep_plus = m.energies(imp.q, imp.dq)
    Ek0, Ep0 = m.energies(fp.x[:3], fp.x[3:])
    assert Ep_plus == pytest.approx(Ep0, abs=1e-9) and Ep_minus == pytest.approx(Ep0, abs=1e-9)  # no net work of gravity
    loss = Ek_minus - Ek_plus
    (stated,) = numbers("dissipates, {x} J per step for `walk3`", s, 1)
    assert close(stated, loss, digits=1)
    r = w.walk(2, fp.x[:3], fp.x[3:], progress=False)            # the motors put it back
    k = r.step == 0
    work = np.trapezoid(np.einsum("ij,ij->i", r.dq[k] @ np.asarray(m.B), r.u[k]), r.t[k])
    assert work == pytest.approx(loss, rel=5e-3)
    v_own, v_low = numbers(r"$V_{\mathrm{zero}}$ is ${x}$ (kg m²/s)² at the designed lean of 0.2 rad but only ${x}$ at 0.05 rad", s, 2)
    z_own = hzd.zero_dynamics(m, walk3.outputs(torso=0.2), check=False)
    z_low = hzd.zero_dynamics(m, walk3.outputs(torso=0.05), check=False)
    assert close(v_own, z_own.V_zero, digits=0) and close(v_low, z_low.V_zero, digits=0)
    assert z_own.exists and not z_low.exists


# -- the rest of the referee's list: credits and notation that must not come back ----------
def test_credits_and_notation():
    assert "Westervelt, Grizzle and Koditschek (2003)" in text("01_coordinates.ipynb", "md-models")
    assert "(HZD) of Grizzle, Abba and Plestan" not in markdown("01_coordinates.ipynb")
    ch7 = markdown("07_poincare.ipynb")
    assert "$n$-dimensional state space" not in ch7 and "$N$-dimensional state space" in ch7
    ch8 = markdown("08_zero_dynamics.ipynb")
    assert "K_p" not in ch8 and "K_d" not in ch8
    assert r"\Pi\, e^{A" not in ch8 and r"\Delta_\eta\, e^{A" in ch8
    assert "README" not in ch8 and "rank cut" not in ch8
    for nb in ("03_impact.ipynb", "06_simulation.ipynb", "10_feasibility.ipynb"):
        md = markdown(nb)
        assert "D_I" in md, nb
        stray = re.findall(r"(?<![\w])(?:D_e|E_2|q_e)(?![a-z])", md)
        # chapter 3 names Westervelt et al.'s symbols once, where it ties them to the thesis's
        assert len(stray) <= (6 if nb == "03_impact.ipynb" else 0), (nb, stray)
