"""Chapter 9, the five-link walker: mass and centre of mass, a knee bend for clearance, rabbit5's smallest torque limit."""
from __future__ import annotations

import numpy as np

from .ch11 import check_torque_limit
from .feedback import _array, _call, _report, _scalar, _unpack


def check_mass_and_cog(mass_and_cog, cases=None):
    """Chapter 9: a function for a five-link robot's total mass and centre of mass.

    Calls ``mass_and_cog(params, q)`` on the RABBIT preset at its mid-stance pose (or
    on ``cases``) and compares with the compiled model's ``total_mass`` and
    ``cog(q)`` to within 1e-9 kg and 1e-9 m; the feedback recognizes a sum without
    the division by the total mass, an unweighted mean of the links' centres, and a
    total mass that leaves links out.

    Parameters
    ----------
    mass_and_cog : callable
        The student's function ``(params, q) -> (M, [x, y])``: the total mass [kg] and
        the centre of mass [m], in the stance-foot frame.
    cases : list of tuple, optional
        ``(params, q)`` robots and poses to try instead of RABBIT's.

    Returns
    -------
    bool
        True if the function is right on every case, False otherwise (the verdict is
        also printed).
    """
    from ...model.loader import numeric_model
    from ...model.presets import RABBIT
    if cases is None:
        todo = [("RABBIT", dict(RABBIT["params"]), np.array(RABBIT["q0"], float))]
    else:
        todo = [(f"case {k}", p, q) for k, (p, q) in enumerate(cases, start=1)]
    for where, params, q in todo:
        q = np.array(q, float)
        got, bad = _call(mass_and_cog, "mass_and_cog", dict(params), q.copy(), where=where)
        if bad is not None:
            return bad
        got, bad = _unpack(got, 2, "mass_and_cog", "(M, [x, y])")
        if bad is not None:
            return bad
        M, bad = _scalar(got[0], "M")
        if M is None:
            return bad
        c, bad = _array(got[1], (2,), "the centre of mass")
        if c is None:
            return bad
        m = numeric_model(5, params)
        if abs(M - m.total_mass) > 1e-9:
            links = ", ".join(f"m{i}" for i in range(1, 6))
            return _report(False, f"{where}: M = {M:g} kg, but the five links ({links}) "
                                  f"weigh {m.total_mass:g} kg together")
        ref = m.cog(q)
        links = m.com(q)
        if np.abs(c - ref).max() < 1e-9:
            continue
        if np.abs(c - ref * m.total_mass).max() < 1e-6:
            return _report(False, f"{where}: that is sum_i m_i c_i: divide by the total mass")
        if np.abs(c - links.mean(axis=0)).max() < 1e-6:
            return _report(False, f"{where}: that is the mean of the links' centres: weight "
                                  "each by its mass")
        return _report(False, f"{where}: the centre of mass is {np.round(c, 4)} m, not "
                              "right: c = sum_i m_i c_i / M, c_i the rows of model.com(q)")
    return _report(True, f"right on {len(todo)} robot(s)")


def knee_outputs(knee_peak):
    """``rabbit5``'s virtual constraints with the swing knee's profile scaled to a peak.

    The Bezier coefficients of the swing knee's output are scaled so that the largest
    is ``knee_peak``; the rest of the gait is unchanged (step angle and torso 0.25 rad).

    Parameters
    ----------
    knee_peak : float
        The peak swing-knee bend [rad].

    Returns
    -------
    VirtualConstraints
        The outputs, for :func:`biped_course.gait.clearance`.

    Raises
    ------
    DesignError
        For a peak that is not a positive, finite number.
    """
    from ...errors import DesignError
    from ...gait import spec
    try:
        k = float(knee_peak)
    except (TypeError, ValueError):
        raise DesignError(f"knee_peak = {knee_peak!r}: must be a number [rad]") from None
    if not (np.isfinite(k) and k > 0):
        raise DesignError(f"knee_peak = {knee_peak!r}: must be a positive, finite bend [rad]")
    out = spec("rabbit5").outputs(step_angle=0.25, torso=0.25)
    out.alpha[2] = out.alpha[2] / out.alpha[2].max() * k
    return out


#: exercise 9.2: the clearance asked for [m], the part of the swing, the samples of s
KNEE_CLEARANCE, KNEE_MID, KNEE_SAMPLES = 0.01, (0.25, 0.75), 201


def mid_swing_clearance(knee_peak, samples=KNEE_SAMPLES):
    """The lowest swing-foot height over the middle half of the swing, for a knee peak.

    Parameters
    ----------
    knee_peak : float
        The peak swing-knee bend [rad] (:func:`knee_outputs`).
    samples : int, optional
        Number of values of s in [0, 1].

    Returns
    -------
    float
        The lowest foot height [m] for s in :data:`KNEE_MID`.

    Raises
    ------
    DesignError
        For a peak that is not a positive, finite number.
    """
    from ...gait import clearance
    from ...model.loader import numeric_model
    _, prof = clearance(numeric_model(5), knee_outputs(knee_peak), -np.inf, samples=samples)
    s, y = prof[:, 0], prof[:, 2]
    return float(y[(s >= KNEE_MID[0]) & (s <= KNEE_MID[1])].min())


def check_knee_design(knee_peak, tol=0.01):
    """Chapter 9: the smallest peak knee bend that keeps the swing foot 1 cm up mid-swing.

    The foot must stay at least :data:`KNEE_CLEARANCE` above the floor over the middle
    half of the swing with ``knee_peak``, and dip below it with ``knee_peak - tol``;
    the feedback gives the clearance in mm and says whether to bend more or less.

    Parameters
    ----------
    knee_peak : float
        The student's peak swing-knee bend [rad].
    tol : float, optional
        How close to the smallest bend the answer must be [rad].

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    k, bad = _scalar(knee_peak, "knee_peak")
    if k is None:
        return bad
    if k <= tol or k > 1.5:
        return _report(False, f"knee_peak = {k:g} rad: look between {tol:g} and 1.5 rad")
    low = mid_swing_clearance(k)
    goal = 1000 * KNEE_CLEARANCE
    if low < KNEE_CLEARANCE:
        return _report(False, f"with a peak of {k:g} rad the foot comes down to "
                              f"{1000 * low:.1f} mm mid-swing, under {goal:g} mm: bend more")
    below = mid_swing_clearance(k - tol)
    if below >= KNEE_CLEARANCE:
        return _report(False, f"{k - tol:g} rad still keeps {1000 * below:.1f} mm: the "
                              "smallest bend is lower")
    return _report(True, f"right: {k:.3f} rad keeps {1000 * low:.1f} mm, {k - tol:.3f} rad "
                         f"only {1000 * below:.1f} mm")


#: exercise 9.3: the gait, the steps it must walk and the answer's tolerance [N m]
TORQUE_GAIT, TORQUE_STEPS, TORQUE_TOL = "rabbit5", 10, 1.0


def check_rabbit_torque_limit(u_limit):
    """Chapter 9: the smallest torque limit at which rabbit5 still walks.

    :func:`~biped_course.course.exercises.ch11.check_torque_limit` for
    :data:`TORQUE_GAIT`: it must walk :data:`TORQUE_STEPS` steps with every motor
    saturated at ``u_limit`` and fall with ``u_limit - TORQUE_TOL``.

    Parameters
    ----------
    u_limit : float
        The student's torque limit [N m].

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    return check_torque_limit(u_limit, TORQUE_GAIT, TORQUE_STEPS, TORQUE_TOL)
