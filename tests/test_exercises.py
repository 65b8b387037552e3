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
    lambda: ex.check_compass_period(0.5),
    lambda: ex.check_delta_zero_sq(0.5),
    lambda: ex.check_delta_zero_sq("big"),
    lambda: ex.check_zeta_star(100.0),
    lambda: ex.check_total_mass(20),
    lambda: ex.check_knee_clearance(0.0),
    lambda: ex.check_torque_limit(80.0),
    lambda: ex.check_torque_limit(3.0),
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
