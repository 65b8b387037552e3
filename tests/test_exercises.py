"""Every check accepts the right answer and explains a wrong one (the solutions
notebooks run the right answers through nbmake too)."""
import numpy as np
import pytest

from biped_course.course import exercises as ex
from biped_course.control import lqr


@pytest.mark.parametrize("call", [
    lambda: ex.check_shape_to_relative([0.1, 2.9, 3.4, 0.5, 0.2], [1, 2, 3, 4, 5]),
    lambda: ex.check_shape_to_relative([0.1, 2.9, 3.4, 0.5, 0.2], None),
    lambda: ex.check_hip_position([0.3, 0.9]),
    lambda: ex.check_hip_position("here"),
    lambda: ex.check_D11_physical("J1 + m1*c1**2"),
    lambda: ex.check_D11_physical("not an expression ((("),
    lambda: ex.check_property_of_C("C symmetric"),
    lambda: ex.check_post_impact_velocity([0, 0, 0]),
    lambda: ex.check_friction(0.1),
    lambda: ex.check_relative_degree(2),
    lambda: ex.check_decoupling_matrix(np.eye(2)),
    lambda: ex.check_lqr_gain(np.zeros((2, 4)), [0.1, 1, 0.1, 1], [20, 20]),
    lambda: ex.check_poles([-1, -2, -3, -4], lqr.THESIS_K),
    lambda: ex.check_rk4_limit(0.02),
    lambda: ex.check_step_period(0.5),
    lambda: ex.check_stability([1.1, 0.2], True),
    lambda: ex.check_stability([0.4 + 0.95j, 0.4 - 0.95j, 0.1], None),   # 7.1 left blank
    lambda: ex.check_compass_period(0.5),
    lambda: ex.check_delta_zero_sq(0.5),
    lambda: ex.check_delta_zero_sq("big"),
    lambda: ex.check_zeta_star(100.0),
    lambda: ex.check_total_mass(20),
    lambda: ex.check_knee_clearance(0.0),
    lambda: ex.check_torque_limit(80.0),
    lambda: ex.check_torque_limit(3.0),
    lambda: ex.check_ground_reaction([0.0, 0.0]),
    lambda: ex.check_ground_reaction("up"),
    lambda: ex.check_needed_friction(0.1),
])
def test_wrong_answers_are_refused_with_a_reason(call, capsys):
    assert call() is False
    out = capsys.readouterr().out
    assert out.startswith("\u2718") and len(out) > 20


def test_hints_name_the_mistake(capsys):
    q = np.array([0.1, 2.9, 3.4, 0.5, 0.2])
    q1, q2, q3, q4, q5 = q
    ex.check_shape_to_relative(q, [-np.pi / 2 - q1 - q2 - q5, q1, np.pi + q2 - q3, q4, q2 - np.pi])
    assert "errata 8" in capsys.readouterr().out
    m, qq, dq = ex.impact_case()
    ex.check_post_impact_velocity(m.impact(qq, dq).dq_extended[:3])
    assert "relabelling" in capsys.readouterr().out


def test_right_answers_pass():
    m, q, dq = ex.impact_case()
    assert ex.check_post_impact_velocity(m.impact(q, dq).dq)
    assert ex.check_friction(m.impact(q, dq).friction_ratio)
    assert ex.check_relative_degree(3)
    assert ex.check_lqr_gain(lqr.design([2, 2], [0.2, 2, 0.05, 0.5], [10, 40]).K,
                             [0.2, 2, 0.05, 0.5], [10, 40])
    assert ex.check_total_mass(32.0)


def _d11_feedback(answer, capsys):
    ok = ex.check_D11_physical(answer)
    return ok, capsys.readouterr().out


def test_D11_right_expression_agrees_with_the_compiled_model():
    """The D(1,1) the feedback states, J1 + m1 (l1 - c1)^2 + (m2 + m3) l1^2 with c1
    measured from the hip, is the package's D[0, 0] at random parameters and poses."""
    from biped_course.model.loader import numeric_model
    rng = np.random.default_rng(7)
    for _ in range(5):
        p = {f"{k}{i}": rng.uniform(0.2, 2.0) for i in (1, 2, 3) for k in "lmJ"}
        p.update({f"c{i}": rng.uniform(0.05, 0.95) * p[f"l{i}"] for i in (1, 2, 3)}, g=9.81)
        m = numeric_model(3, p)
        D11 = p["J1"] + p["m1"] * (p["l1"] - p["c1"]) ** 2 + (p["m2"] + p["m3"]) * p["l1"] ** 2
        for q in rng.uniform(-np.pi, np.pi, size=(3, 3)):
            assert abs(m.D(q)[0, 0] - D11) < 1e-12 * D11


def test_D11_check_accepts_the_right_answer_in_every_form(capsys):
    import sympy as sp
    ok, out = _d11_feedback("J1 + m1*(l1 - c1)**2 + (m2 + m3)*l1**2", capsys)
    assert ok and "J1 + m1 (l1 - c1)^2 + (m2 + m3) l1^2" in out
    l1, m1, J1, c1, m2, m3 = sp.symbols("l1 m1 J1 c1 m2 m3")   # no assumptions
    assert ex.check_D11_physical(J1 + m1 * (l1 - c1) ** 2 + (m2 + m3) * l1 ** 2)


def test_D11_feedback_states_the_right_expression_and_names_the_term(capsys):
    right = "J1 + m1 (l1 - c1)^2 + (m2 + m3) l1^2"
    ok, out = _d11_feedback("J1 + m1*c1**2 + (m2 + m3)*l1**2", capsys)
    assert not ok and right in out and "measured from the hip" in out
    assert "m1 c1^2 + J1" not in out                       # the old, wrong statement
    ok, out = _d11_feedback("J1 + m1*(l1 - c1)**2 + m2*l1**2", capsys)
    assert not ok and "missing term l1**2*m3" in out and "torso" in out
    ok, out = _d11_feedback("J1 + J2 + J3 + m1*(l1 - c1)**2 + (m2 + m3)*l1**2", capsys)
    assert not ok and "extra term J2" in out and "extra term J3" in out
    ok, out = _d11_feedback("J1 + m1*(l1 - c1)**2 + (m2 + m3)*(l1 + c2)**2", capsys)
    assert not ok and "the m2 term" in out and "the m3 term" in out
    ok, out = _d11_feedback("J1 + m1*(l1 - c1)**2 + (m2 + m3)*l1**2 + q1", capsys)
    assert not ok and "q1" in out
    ok, out = _d11_feedback(None, capsys)
    assert not ok and "None" in out


def test_friction_check_accepts_the_precision_exercise_3_2_asks_for():
    """Exercise 3.2 asks for four significant digits and says the check accepts 0.1 %
    (relative); nothing in chapter 3 prints the ratio rounded."""
    import json
    from pathlib import Path
    m, q, dq = ex.impact_case()
    ref = m.impact(q, dq).friction_ratio
    assert ex.FRICTION_RTOL == 1e-3
    assert ex.check_friction(float(f"{ref:.4g}"))
    assert ex.check_friction(ref * (1 + 0.9e-3)) and ex.check_friction(ref * (1 - 0.9e-3))
    assert not ex.check_friction(ref * (1 + 2e-3))
    assert not ex.check_friction(round(ref, 1))
    nb = json.loads((Path(__file__).resolve().parent.parent / "notebooks"
                     / "03_impact.ipynb").read_text())
    text = {c["id"]: "".join(c["source"]) for c in nb["cells"]}
    assert "0.1 %" in text["cell-16"] and "four significant digits" in text["cell-16"]
    code = "\n".join(t for c, t in zip(nb["cells"], text.values()) if c["cell_type"] == "code")
    assert "res.friction_ratio" not in code      # the case's ratio is the exercise's answer
def test_chapter_10_checks(capsys):
    from biped_course import gait
    from biped_course.model.forces import ground_reaction
    from biped_course.sim.analysis import walk_forces
    m, q, dq, u = ex.reaction_case()
    F = ground_reaction(m, q, dq, m.accel(q, dq, u))
    W = np.array([0.0, m.total_mass * m.params["g"]])
    assert ex.check_ground_reaction(F)
    capsys.readouterr()
    for wrong, hint in ((F - W, "carries the weight"), (-F, "sign"), (W, "weight alone"),
                        (ground_reaction(m, q, dq, m.accel(q, dq)), "torques")):
        assert not ex.check_ground_reaction(wrong)
        assert hint in capsys.readouterr().out
    f = walk_forces(gait.walk("rabbit5_v100", 6))
    assert f["mu_needed"] == max(f["friction_ratio_max"], f["impact_friction_max"])
    assert ex.check_needed_friction(round(f["mu_needed"], 3))
    assert not ex.check_needed_friction(f["impact_friction_max"])
    assert "impacts alone" in capsys.readouterr().out.splitlines()[-1]
def test_zero_dynamics_checks(capsys):
    """Chapter 8: the right delta_zero^2 and zeta* pass; the usual slips are named."""
    from biped_course import gait
    from biped_course.control import hzd
    zd = hzd.zero_dynamics(gait.walk3_hzd.model(), gait.spec("walk3_hzd").outputs(step_angle=0.26))
    assert ex.check_delta_zero_sq(zd.delta_zero_sq)
    assert ex.check_zeta_star(-zd.V_zero / (1 - zd.delta_zero_sq))
    capsys.readouterr()
    assert not ex.check_delta_zero_sq(zd.delta_zero)
    assert "square it" in capsys.readouterr().out
    default = hzd.zero_dynamics(gait.walk3_hzd.model(), gait.spec("walk3_hzd").outputs())
    assert not ex.check_delta_zero_sq(default.delta_zero_sq)
    assert "step_angle=0.26" in capsys.readouterr().out
    assert not ex.check_zeta_star(-zd.V_zero)
    assert "1 - delta_zero^2" in capsys.readouterr().out
    assert not ex.check_zeta_star(zd.delta_zero_sq * zd.zeta_star)
    assert "post-impact" in capsys.readouterr().out


# -- chapter 7 (graded exercises 7.1-7.3) ---------------------------------------------
def _fd_stability(P, x_star, eps=1e-6):
    x = np.atleast_1d(np.asarray(x_star, float))
    n = len(x)
    J = np.empty((n, n))
    for i in range(n):
        e = np.zeros(n)
        e[i] = eps * max(1.0, abs(x[i]))
        J[:, i] = (np.atleast_1d(P(x + e)) - np.atleast_1d(P(x - e))) / (2 * e[i])
    rho = float(np.abs(np.linalg.eigvals(J)).max())
    return rho, bool(rho < 1)


def _newton(P, w0, tol=1e-12, max_iter=30, h=1e-6, minus_one=True):
    w = float(w0)
    for _ in range(max_iter):
        F = P(w) - w
        if abs(F) < tol:
            break
        w = w - F / ((P(w + h) - P(w - h)) / (2 * h) - (1.0 if minus_one else 0.0))
    return w


def test_chapter_7_fd_stability_check(capsys):
    """7.1: the right Jacobian passes on seen and unseen maps; real parts, the Jacobian of
    P - x, a wrong verdict and an unimplemented stub are named."""
    from biped_course.sim.hybrid import jacobian
    assert ex.check_fd_stability(_fd_stability)
    assert ex.check_fd_stability(_fd_stability, hidden=True)
    capsys.readouterr()

    def real_part(P, x):
        r = float(np.abs(np.linalg.eigvals(jacobian(P, x)).real).max())
        return r, r < 1
    assert not ex.check_fd_stability(real_part)
    assert "MODULUS" in capsys.readouterr().out

    def minus_identity(P, x):
        r = float(np.abs(np.linalg.eigvals(jacobian(P, x) - np.eye(len(x)))).max())
        return r, r < 1
    assert not ex.check_fd_stability(minus_identity)
    assert "P(x) - x" in capsys.readouterr().out
    assert not ex.check_fd_stability(lambda P, x: (_fd_stability(P, x)[0], True))
    assert "verdict" in capsys.readouterr().out

    def stub(P, x):
        raise NotImplementedError()
    assert not ex.check_fd_stability(stub)
    assert "not implemented" in capsys.readouterr().out


def test_chapter_7_newton_check(capsys):
    """7.2: Newton passes; plain iteration, the missing -1, the start returned are named."""
    assert ex.check_newton_fixed_point(_newton)
    assert ex.check_newton_fixed_point(_newton, hidden=True)
    capsys.readouterr()

    def iterate(P, w0):
        w = w0
        for _ in range(200):
            w = P(w)
        return w
    assert not ex.check_newton_fixed_point(iterate)
    assert "plain iteration" in capsys.readouterr().out
    assert not ex.check_newton_fixed_point(lambda P, w0: _newton(P, w0, minus_one=False))
    assert "P'(w) - 1" in capsys.readouterr().out
    assert not ex.check_newton_fixed_point(lambda P, w0: w0)
    assert "returned the start" in capsys.readouterr().out
    # plain iteration cannot find the unstable fixed point of the hidden map
    name, P, w0, w_star = ex.newton_cases(hidden=True)[-1]
    assert abs(_newton(P, w0) - w_star) < 1e-10


def test_chapter_7_wheel_slope_check(capsys):
    """7.3: the slope for 1.2 m/s passes, confirmed by the simulated wheel; the rate taken
    for the speed, too shallow a slope and degrees are named."""
    from scipy.optimize import brentq
    from biped_course.sim import poincare, rimless
    a = rimless.half_angle(8)
    s = brentq(lambda x: ex.rimless_speed(a, x) - ex.EXERCISE_7_3_SPEED, 0.08, 0.38)
    assert ex.check_wheel_slope(s)
    fp = poincare.fixed_point(rimless.rimless_wheel(a, s), [rimless.section_angle(a, s), 2.0])
    assert abs(fp.speed - ex.EXERCISE_7_3_SPEED) < 1e-6
    capsys.readouterr()
    s_rate = brentq(lambda x: rimless.fixed_point(a, x) - ex.EXERCISE_7_3_SPEED, 0.08, 0.38)
    assert not ex.check_wheel_slope(s_rate)
    assert "RATE" in capsys.readouterr().out
    assert not ex.check_wheel_slope(0.08)
    assert "steepen" in capsys.readouterr().out
    assert not ex.check_wheel_slope(np.degrees(s))
    assert "degrees" in capsys.readouterr().out
    assert not ex.check_wheel_slope(0.01)
    assert "no rolling gait" in capsys.readouterr().out


# -- chapter 8 (graded exercises 8.1-8.3) ---------------------------------------------
def _bezier(alpha, s, factor=True):
    from math import comb
    alpha = np.asarray(alpha, float)
    M = alpha.shape[1] - 1
    k = np.arange(M + 1)
    b = alpha @ (np.array([comb(M, j) for j in k], float) * s**k * (1 - s)**(M - k))
    k1 = np.arange(M)
    b1 = np.array([comb(M - 1, j) for j in k1], float) * s**k1 * (1 - s)**(M - 1 - k1)
    return b, (M if factor else 1) * (np.diff(alpha, axis=1) @ b1)


def test_chapter_8_bezier_check(capsys):
    """8.1: the right polynomial passes; missing binomials, factor M and s <-> 1 - s are named."""
    assert ex.check_bezier(_bezier)
    assert ex.check_bezier(_bezier, hidden=True)
    capsys.readouterr()
    assert not ex.check_bezier(lambda a, s: _bezier(a, s, factor=False))
    assert "factor M" in capsys.readouterr().out
    assert not ex.check_bezier(lambda a, s: _bezier(a, 1 - s))
    assert "swapped" in capsys.readouterr().out

    def no_binomials(a, s):
        a = np.asarray(a, float)
        k = np.arange(a.shape[1])
        return a @ (s**k * (1 - s)**(a.shape[1] - 1 - k)), _bezier(a, s)[1]
    assert not ex.check_bezier(no_binomials)
    assert "binomial" in capsys.readouterr().out


def _dz(model, out, row=None):
    from biped_course.control import hzd
    imp = hzd.surface_impact(model, out)
    r = model.dof - 1 if row is None else row
    return float(((model.D(imp["q_plus"])[r] @ imp["dq_plus"])
                  / (model.D(imp["q_minus"])[r] @ imp["dq_minus"])) ** 2)


def test_chapter_8_delta_zero_check(capsys):
    """8.2: sigma from the last row passes (also for RABBIT); unsquared, inverted, row 0 named."""
    assert ex.check_delta_zero_fn(_dz)
    assert ex.check_delta_zero_fn(_dz, hidden=True)
    capsys.readouterr()
    assert not ex.check_delta_zero_fn(lambda m, o: np.sqrt(_dz(m, o)))
    assert "square it" in capsys.readouterr().out
    assert not ex.check_delta_zero_fn(lambda m, o: 1 / _dz(m, o))
    assert "inverted" in capsys.readouterr().out
    assert not ex.check_delta_zero_fn(lambda m, o: _dz(m, o, row=0))
    assert "LAST row" in capsys.readouterr().out


def test_chapter_8_design_check(capsys):
    """8.3: a design below 0.69 that walks passes; walk3_hzd's own and a design without
    an orbit are refused with the reason."""
    assert ex.check_hzd_design((0.32, 0.3, 0.1), steps=6)
    capsys.readouterr()
    assert not ex.check_hzd_design((0.3, 0.3, 0.05), steps=6)
    assert "not below 0.69" in capsys.readouterr().out
    assert not ex.check_hzd_design((0.35, 0.3, 0.05), steps=6)
    assert "no periodic orbit" in capsys.readouterr().out
    assert not ex.check_hzd_design("fast")
