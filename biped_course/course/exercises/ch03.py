"""Chapter 3, impact: the friction the impact needs, the impact map, a feasible range of step lengths."""
from __future__ import annotations

import numpy as np

from ...errors import DesignError
from .feedback import _angles_equal, _array, _call, _check_scalar, _report, _unpack


def impact_case():
    """Chapter 3's impact case: a three-link biped just before its swing foot lands.

    The three-link biped (presets.THREE_LINK) just before its swing foot lands
    0.59 m ahead, falling at 0.3 m/s.

    Returns
    -------
    model : NumericModel
        The compiled dof-3 model with the ``threelink`` parameters.
    q : ndarray, shape (3,)
        The pre-impact pose [rad], in shape coordinates.
    dq : ndarray, shape (3,)
        The pre-impact velocities [rad/s].
    """
    from ...model.loader import numeric_model
    from ...model.presets import preset
    m = numeric_model(3, preset("threelink")["params"])
    a = 0.3
    q = np.array([np.pi + a - 0.2, np.pi - a - 0.2, 0.2])
    dq = np.array([0.8, 0.2, 0.0])
    return m, q, dq


#: relative tolerance of :func:`check_friction` (exercise 3.2 asks for four significant digits)
FRICTION_RTOL = 1e-3


def check_friction(mu):
    """Chapter 3: the smallest friction coefficient at which the impact does not slip.

    The smallest friction coefficient for which the impact of the chapter's case
    does not slip (2.64).  Accepts a number and compares it with |F_x / F_y| of the
    impact impulse to within :data:`FRICTION_RTOL` (0.1 %, relative), the precision
    the exercise's statement asks for (four significant digits); the feedback says to
    compare the two impulse components.

    Parameters
    ----------
    mu : float
        The student's friction coefficient (dimensionless).

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    m, q, dq = impact_case()
    r = m.impact(q, dq)
    return _check_scalar(mu, "mu", r.friction_ratio, FRICTION_RTOL * r.friction_ratio,
                         f"right: mu > |F_x / F_y| = {r.friction_ratio:.4f}",
                         "compare the two components of the impulse F: mu must exceed |Fx/Fy| "
                         "(give four significant digits: the check accepts 0.1 %)")


def impact_cases():
    """The visible pre-impact states of exercise 3.2: (model, q, dq) tuples.

    RABBIT (dof 5, ``rabbit`` constants) at three states drawn with the seed 3, knees
    slightly bent.  The grader's hidden tests pass other states to
    :func:`check_impact_map` as ``cases``.

    Returns
    -------
    list of tuple
        ``(model, q, dq)``: the model, the pre-impact pose [rad] (shape
        coordinates, swing foot ahead) and velocities [rad/s].
    """
    from ...gait import build
    from ...gait.rabbit5 import pose
    rng = np.random.default_rng(3)
    m5 = build("rabbit5").model
    cases = []
    for _ in range(3):
        q = m5.Q @ pose(rng.uniform(0.15, 0.35), rng.uniform(0.0, 0.3)) + m5.Pi
        q[[0, 3]] += rng.uniform(-0.1, 0.1, 2)               # knees slightly bent
        cases.append((m5, q, rng.normal(size=5) + np.array([1.0, 0, 0, 0, 0])))
    return cases


def check_impact_map(fn, cases=None):
    """Chapter 3, exercise 3.2: a student's impact map (2.66)-(2.67) with the relabelling.

    Calls ``fn(model, q, dq)`` at the states of :func:`impact_cases` and compares the
    post-impact pose, velocities and impulse with ``model.impact``; the feedback
    recognizes a missing relabelling (of q or of dq), the impulse with the wrong
    sign, the old velocities only relabelled, and the extended velocities returned
    whole.

    Parameters
    ----------
    fn : callable
        ``fn(model, q, dq)`` returning ``(q_plus, dq_plus, F)``: the relabelled
        post-impact pose [rad] and velocities [rad/s], shape (n,), and the
        impulse [N s], shape (2,).
    cases : list of tuple, optional
        ``(model, q, dq)``; the visible cases of :func:`impact_cases` by default.

    Returns
    -------
    bool
        True if every case is right, False otherwise (the verdict is also printed).
    """
    cases = impact_cases() if cases is None else cases
    for model, q, dq in cases:
        q, dq = np.asarray(q, float), np.asarray(dq, float)
        n = len(q)
        where = f"dof {n}, q = {np.round(q, 3)}"
        out, bad = _call(fn, "impact_map", model, q.copy(), dq.copy(), where=where)
        if bad is not None:
            return bad
        out, bad = _unpack(out, 3, "impact_map", "(q_plus, dq_plus, F)")
        if bad is not None:
            return bad
        q_plus, dq_plus, F = out
        q_plus, bad = _array(q_plus, (n,), "q_plus")
        if q_plus is None:
            return bad
        F, bad = _array(F, (2,), "F")
        if F is None:
            return bad
        if np.size(dq_plus) == n + 2:
            return _report(False, f"dq_plus has n + 2 = {n + 2} entries: keep the n joint "
                                  "rates of dq_e+ and relabel them")
        dq_plus, bad = _array(dq_plus, (n,), "dq_plus")
        if dq_plus is None:
            return bad
        r = model.impact(q, dq)
        if np.allclose(F, -r.F, atol=1e-8) and not np.allclose(F, r.F, atol=1e-8):
            return _report(False, f"F has the wrong sign ({where}): (2.66) has -J' in the "
                                  "top right block, so the ground pushes up, F_y > 0")
        if not np.allclose(F, r.F, rtol=1e-8, atol=1e-8):
            return _report(False, f"F = {np.round(F, 4)} N s, expected {np.round(r.F, 4)} "
                                  f"({where}): solve [[D_I, -J'], [J, 0]] [dq_I+; F] = "
                                  "[D_I [dq; 0; 0]; 0]")
        if not _angles_equal(q_plus, r.q, 1e-8):
            if _angles_equal(q_plus, q, 1e-8):
                return _report(False, f"q_plus is the old pose: relabel it, Q q + Pi ({where})")
            return _report(False, f"q_plus is not Q q + Pi ({where})")
        if np.allclose(dq_plus, r.dq, atol=1e-8):
            continue
        if np.allclose(dq_plus, r.dq_extended[:n], atol=1e-8):
            return _report(False, f"dq_plus is dq_e+ before the relabelling: apply Q (2.72) "
                                  f"({where})")
        if np.allclose(dq_plus, model.Q @ dq, atol=1e-8):
            return _report(False, "that is only the relabelling of dq-: the impact changes "
                                  "the velocities")
        return _report(False, f"dq_plus = {np.round(dq_plus, 4)}, expected "
                              f"{np.round(r.dq, 4)} ({where})")
    return _report(True, f"right: q+, dq+ and F at all {len(cases)} states")


#: the design case of exercise 3.3: torso lean [rad] and pre-impact rates [rad/s]
STEP_DESIGN = {"lean": 0.2, "dq": (0.6, 1.0, -0.2), "mu": 0.6}


def _step_impact(step_length, scale=1.0):
    """Exercise 3.3: the impact of the three-link biped at one step length.

    The robot of :func:`impact_case` lands with its torso leaning
    ``STEP_DESIGN["lean"]`` forward and the pre-impact rates ``STEP_DESIGN["dq"]``
    times ``scale``; its legs are spread so that the feet are ``step_length`` apart.

    Parameters
    ----------
    step_length : float
        Distance between the feet at the impact [m], 0 < step_length < 2 l.
    scale : float, optional
        Factor on the pre-impact rates (the speed at the impact).

    Returns
    -------
    dict
        ``friction`` (|F_x / F_y|), ``lift_off`` (the trailing foot's vertical
        velocity after the impact [m/s]), ``Fy`` [N s] and ``feasible`` (F_y > 0,
        friction below ``STEP_DESIGN["mu"]`` and lift_off > 0).

    Raises
    ------
    DesignError
        If the step length is not between 0 and twice the leg length.
    """
    m, _, _ = impact_case()
    leg = m.params["l1"]
    if not 0.0 < step_length < 2 * leg:
        raise DesignError(f"step_length must lie in (0, {2 * leg}) m, got {step_length!r}")
    a, lean = np.arcsin(step_length / (2 * leg)), STEP_DESIGN["lean"]
    r = m.impact([np.pi + a - lean, np.pi - a - lean, lean], scale * np.asarray(STEP_DESIGN["dq"]))
    fr, up = r.friction_ratio, r.dq_extended[-1]
    return {"friction": fr, "lift_off": up, "Fy": r.F[1],
            "feasible": bool(r.F[1] > 0 and fr < STEP_DESIGN["mu"] and up > 0)}


def _feasible_step_range(points=400):
    """The interval of feasible step lengths [m], by a grid and bisection.

    What :func:`check_step_range` measures the student's range's coverage against.

    Parameters
    ----------
    points : int, optional
        Grid points over (0, 2 l) before the bisection of each end.

    Returns
    -------
    tuple of float
        (L_min, L_max) [m], the ends of the interval of feasible step lengths.

    Raises
    ------
    DesignError
        If no step length is feasible.
    """
    Ls = np.linspace(0.01, 1.6, points)
    ok = np.array([_step_impact(L)["feasible"] for L in Ls])
    if not ok.any():
        raise DesignError("no feasible step length for STEP_DESIGN")
    i, j = np.flatnonzero(ok)[[0, -1]]

    def edge(lo, hi):                  # lo feasible, hi not
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if _step_impact(mid)["feasible"] else (lo, mid)
        return lo
    return edge(Ls[i], Ls[i - 1]) if i > 0 else Ls[0], edge(Ls[j], Ls[j + 1])


def check_step_range(L_range, coverage=0.9):
    """Chapter 3, exercise 3.3: a range of step lengths whose impacts are feasible.

    Accepts (L_min, L_max) [m] and tests the impacts of ``_step_impact``
    on 41 step lengths across it: every one must need friction below 0.6, push
    up and lift the trailing foot off; the range must also cover ``coverage`` of
    the whole feasible interval.  The feedback names the first failing step length
    and which condition fails, or how much of the interval is missing.

    Parameters
    ----------
    L_range : array_like, shape (2,)
        The student's (L_min, L_max) [m].
    coverage : float, optional
        The fraction of the feasible interval's width the range must cover.

    Returns
    -------
    bool
        True if the range is right, False otherwise (the verdict is also printed).
    """
    L, bad = _array(L_range, (2,), "L_range")
    if L is None:
        return bad
    lo, hi = L
    if not 0 < lo < hi < 2.0:
        return _report(False, f"give 0 < L_min < L_max < 2 m (twice the leg), got {list(L)}; "
                              "step lengths are in metres, not half angles in radians")
    a_lo, a_hi = _feasible_step_range()
    if np.allclose([lo, hi], np.arcsin(np.array([a_lo, a_hi]) / 2), atol=0.02):
        return _report(False, "those look like half angles between the legs [rad]: the "
                              "exercise asks for the distance between the feet, 2 l sin(a) [m]")
    for Lk in np.linspace(lo, hi, 41):
        s = _step_impact(Lk)
        if s["feasible"]:
            continue
        why = []
        if s["friction"] >= STEP_DESIGN["mu"]:
            why.append(f"needs friction {s['friction']:.3f} >= 0.6")
        if s["lift_off"] <= 0:
            why.append(f"pushes the trailing foot into the ground ({s['lift_off']:.3f} m/s)")
        return _report(False, f"at L = {Lk:.3f} m the impact {' and '.join(why)}: shrink "
                              "the range")
    a, b = a_lo, a_hi
    if hi - lo < coverage * (b - a):
        return _report(False, f"every step in the range is feasible, but it covers only "
                              f"{100 * (hi - lo) / (b - a):.0f} % of the feasible interval "
                              f"(at least {100 * coverage:.0f} %): widen it at both ends")
    return _report(True, f"right: feasible from {lo:.3f} m to {hi:.3f} m "
                         f"({100 * (hi - lo) / (b - a):.0f} % of the interval)")
