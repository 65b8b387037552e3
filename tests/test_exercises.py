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


# -- chapter 5: the design and implement exercises ----------------------------------------
def _di_lqr(q1, q2, r):
    p12 = np.sqrt(q1 * r)
    p22 = np.sqrt(r * (q2 + 2 * p12))
    return np.array([p12, p22]) / r, np.array([[p12 * p22 / r, p12], [p12, p22]])


def _di_lqr_negative_root(q1, q2, r):
    p12 = -np.sqrt(q1 * r)                     # the other root of the (1,1) entry
    p22 = np.sqrt(max(r * (q2 + 2 * p12), 0.0))
    return np.array([p12, p22]) / r, np.array([[p12 * p22 / r, p12], [p12, p22]])


def test_lqr_settling_accepts_a_design_in_the_window_and_refuses_the_thesis(capsys):
    assert ex.check_lqr_settling([0.1, 2.0, 0.2, 3.5], [36.0, 34.0])
    assert not ex.check_lqr_settling(lqr.THESIS_ZMAX, lqr.THESIS_VMAX)
    assert "too slow" in capsys.readouterr().out
    assert not ex.check_lqr_settling([0.1, 1, 0.2, 1], [100.0, 100.0])      # fast but too hard
    assert "too much effort" in capsys.readouterr().out
    assert not ex.check_lqr_settling([0.1, -1, 0.2, 1], [30.0, 30.0])
    assert "positive" in capsys.readouterr().out
    assert not ex.check_lqr_settling([0.1, 1, 0.2], [30.0, 30.0])
    assert "shape" in capsys.readouterr().out


def test_settling_time_of_a_critically_damped_block():
    K = lqr.design([2, 2], lqr.THESIS_ZMAX, lqr.THESIS_VMAX).K
    t, z, v = ex.closed_loop_response(K, [0.1, 0, 0, 0])
    # (1 + w t) exp(-w t) = 0.02 at w t = 5.834
    assert abs(ex.settling_time(t, z[:, 0]) - 5.834 / np.sqrt(200)) < 2e-3
    assert abs(np.abs(v[:, 0]).max() - 20.0) < 1e-9


def test_double_integrator_lqr_accepts_the_closed_form_and_names_slips(capsys):
    assert ex.check_double_integrator_lqr(_di_lqr)
    capsys.readouterr()
    slips = {
        "wrong sign": lambda a, b, c: (-_di_lqr(a, b, c)[0], _di_lqr(a, b, c)[1]),
        "R^-1": lambda a, b, c: (_di_lqr(a, b, c)[0] * c, _di_lqr(a, b, c)[1]),
        "positive definite": _di_lqr_negative_root,
        "does not solve": lambda a, b, c: (_di_lqr(a, b, c)[0], 2 * _di_lqr(a, b, c)[1]),
        "not implemented": lambda a, b, c: (_ for _ in ()).throw(NotImplementedError()),
        "raised": lambda a, b, c: 1 / 0,
    }
    for hint, f in slips.items():
        assert not ex.check_double_integrator_lqr(f), hint
        assert hint in capsys.readouterr().out, hint


# -- chapter 6: the implement and design exercises ----------------------------------------
def test_rk4_step_check_accepts_rk4_and_names_the_usual_slips(capsys):
    from biped_course.sim.hybrid import rk4_step
    assert ex.check_rk4_step(rk4_step)
    capsys.readouterr()

    def frozen_time(f, t, x, dt):
        return rk4_step(lambda _t, y: f(t, y), t, x, dt)

    def equal_weights(f, t, x, dt):
        k1 = f(t, x); k2 = f(t + dt / 2, x + dt / 2 * k1)
        k3 = f(t + dt / 2, x + dt / 2 * k2); k4 = f(t + dt, x + dt * k3)
        return x + dt / 4 * (k1 + k2 + k3 + k4)

    slips = {"explicit Euler": lambda f, t, x, dt: x + dt * f(t, x),
             "midpoint": lambda f, t, x, dt: x + dt * f(t + dt / 2, x + dt / 2 * f(t, x)),
             "t + dt/2": frozen_time,
             "k1 + 2 k2": equal_weights,
             "not implemented": lambda f, t, x, dt: (_ for _ in ()).throw(NotImplementedError()),
             "shape": lambda f, t, x, dt: np.zeros(3)}
    for hint, func in slips.items():
        assert not ex.check_rk4_step(func), hint
        assert hint in capsys.readouterr().out, hint


def test_torso_speed_check_tells_the_way_to_lean(capsys):
    assert ex.check_torso_speed(0.29, steps=12)
    capsys.readouterr()
    assert not ex.check_torso_speed(0.2, steps=12)
    assert "further forward" in capsys.readouterr().out
    assert not ex.check_torso_speed(0.45, steps=12)
    assert "further back" in capsys.readouterr().out
    assert not ex.check_torso_speed(17.0)
    assert "degrees" in capsys.readouterr().out
    assert not ex.check_torso_speed("lean")
    assert "number" in capsys.readouterr().out
