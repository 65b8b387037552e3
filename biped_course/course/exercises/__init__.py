"""Autograded exercises: ``check_...()`` functions the chapter notebooks call.

Each check prints what is right or wrong in the student's answer, with a hint, and
returns True or False.  The solutions (``notebooks/solutions/``) run through the same
checks in CI.  One module per chapter (:mod:`.ch01` ... :mod:`.ch11`), and
:mod:`.feedback` for what they share: the verdict line, reading an answer, and
``_call``, the one way a check calls a student's function.

A check that grades a function tries it on visible cases built in; ``cases=`` replaces
them with the caller's (the grader's hidden tests pass theirs, in the same form as the
visible ones).  No hidden case and no answer to an implement exercise ships here: they
live in the hidden tests of the instructor's sources, ``notebooks/solutions/NN_*.ipynb``.

``from biped_course.course import exercises as ex`` gives every name below.
"""
from .ch01 import (check_hip_position, check_shape_to_dh, check_shape_to_relative,
                   check_swing_foot)
from .ch02 import check_christoffel, check_compass_D_G, check_D11_physical
from .ch03 import (FRICTION_RTOL, STEP_DESIGN, _feasible_step_range, check_friction,
                   check_impact_map, check_step_range, impact_case, impact_cases)
from .ch04 import (check_io_law, check_lie_derivative, check_relative_degree_fn, io_cases,
                   yddot)
from .ch05 import (SETTLING_SPEC, check_double_integrator_lqr, check_lqr_gain,
                   check_lqr_settling, check_poles, closed_loop_response, settling_time)
from .ch06 import (RK4_CASE, TORSO_TARGET_SPEED, check_rk4_limit, check_rk4_step,
                   check_step_period, check_torso_speed, torso_walk)
from .ch07 import (EXERCISE_7_3_SPEED, check_fd_stability, check_newton_fixed_point,
                   check_wheel_slope, newton_cases, rimless_speed, stability_cases)
from .ch08 import (EXERCISE_8_3, bezier_cases, check_bezier, check_delta_zero_fn,
                   check_hzd_design, delta_zero_cases)
from .ch09 import (KNEE_CLEARANCE, KNEE_MID, KNEE_SAMPLES, TORQUE_GAIT, TORQUE_STEPS,
                   TORQUE_TOL, check_knee_design, check_mass_and_cog,
                   check_rabbit_torque_limit, knee_outputs, mid_swing_clearance)
from .ch10 import (FRICTION_GAIT, FRICTION_STEPS, check_contact_verdict,
                   check_friction_design, check_ground_reaction_function, contact_cases,
                   reaction_case, walk_forces_of)
from .ch11 import DASHBOARD_START, check_dashboard_walk, check_torque_limit
from .feedback import NO, OK

__all__ = [
    # chapter 1
    "check_shape_to_relative", "check_hip_position", "check_shape_to_dh", "check_swing_foot",
    # chapter 2
    "check_D11_physical", "check_compass_D_G", "check_christoffel",
    # chapter 3
    "impact_case", "FRICTION_RTOL", "check_friction", "impact_cases", "check_impact_map",
    "STEP_DESIGN", "check_step_range",
    # chapter 4
    "check_lie_derivative", "check_relative_degree_fn", "io_cases", "yddot", "check_io_law",
    # chapter 5
    "check_lqr_gain", "check_poles", "SETTLING_SPEC", "closed_loop_response",
    "settling_time", "check_lqr_settling", "check_double_integrator_lqr",
    # chapter 6
    "check_rk4_limit", "check_step_period", "RK4_CASE", "check_rk4_step",
    "TORSO_TARGET_SPEED", "torso_walk", "check_torso_speed",
    # chapter 7
    "stability_cases", "check_fd_stability", "newton_cases", "check_newton_fixed_point",
    "EXERCISE_7_3_SPEED", "rimless_speed", "check_wheel_slope",
    # chapter 8
    "bezier_cases", "check_bezier", "delta_zero_cases", "check_delta_zero_fn",
    "EXERCISE_8_3", "check_hzd_design",
    # chapter 9
    "check_mass_and_cog", "knee_outputs", "KNEE_CLEARANCE", "KNEE_MID", "KNEE_SAMPLES",
    "mid_swing_clearance", "check_knee_design", "TORQUE_GAIT", "TORQUE_STEPS", "TORQUE_TOL",
    "check_rabbit_torque_limit",
    # chapter 10
    "reaction_case", "FRICTION_GAIT", "FRICTION_STEPS", "walk_forces_of",
    "check_ground_reaction_function", "contact_cases", "check_contact_verdict",
    "check_friction_design",
    # chapter 11
    "DASHBOARD_START", "check_dashboard_walk", "check_torque_limit",
    # the verdict marks
    "OK", "NO",
]
