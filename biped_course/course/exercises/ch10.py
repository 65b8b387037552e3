"""Chapter 10, feasibility: the ground's reaction force, a contact verdict, the friction a gait needs."""
from __future__ import annotations

import numpy as np

from .feedback import _array, _call, _report, _scalar


def reaction_case():
    """Chapter 10's ground-reaction case: RABBIT early in a step, motors working.

    RABBIT (the ``rabbit5`` gait's model) right after an impact, on its gait's
    initial state, with a fixed set of hip and knee torques.

    Returns
    -------
    model : NumericModel
        The compiled dof-5 model with the RABBIT parameters.
    q : ndarray, shape (5,)
        The pose [rad], in shape coordinates.
    dq : ndarray, shape (5,)
        The velocities [rad/s].
    u : ndarray, shape (4,)
        The torques [N m].
    """
    from ...gait import spec
    from ...model.loader import numeric_model
    from ...model.presets import RABBIT
    g = spec("rabbit5").gait()
    m = numeric_model(5, RABBIT["params"])
    return m, np.array(g["q0"], float), np.array(g["dq0"], float), \
        np.array([40.0, -60.0, 30.0, 10.0])


#: exercise 10.3's gait and walk: an optimized gait the chapter does not walk
FRICTION_GAIT, FRICTION_STEPS = "rabbit5_v100", 4

#: the walks of a registered gait, walked once and kept: (gait, steps) -> (walk, forces)
_WALKS = {}

#: the conditions of :func:`biped_course.sim.analysis.feasibility` that are the contact's
_CONTACT = frozenset({"normal force", "friction", "impact normal", "impact friction",
                      "lift-off"})


def _walk_of(gait_name, steps):
    """(WalkResult, its contact forces) of a registered gait's walk, walked once and kept."""
    key = (gait_name, int(steps))
    if key not in _WALKS:
        from ...gait import walk
        from ...sim.analysis import walk_forces
        r = walk(gait_name, int(steps), progress=False)
        _WALKS[key] = (r, walk_forces(r))
    return _WALKS[key]


def walk_forces_of(gait_name, steps):
    """The contact forces of a registered gait's walk, walked once and kept.

    Parameters
    ----------
    gait_name : str
        The registered gait.
    steps : int
        Number of steps to walk.

    Returns
    -------
    dict
        What :func:`biped_course.sim.analysis.walk_forces` returns for the walk.
    """
    return _walk_of(gait_name, steps)[1]


def _walk_holds(gait_name, steps, mu):
    """Whether a gait's walk keeps its contact on a floor of friction mu.

    The package's own verdict, from the walk (not from the forces the student sees):
    :func:`biped_course.sim.analysis.feasibility` finds no violation of a contact
    condition (the normal force, the friction cone, the impulses, the lift-off).
    """
    from ...sim.analysis import feasibility
    report = feasibility(_walk_of(gait_name, steps)[0], mu=mu)
    return not any(v.condition in _CONTACT for v in report.violations)


def check_ground_reaction_function(ground_reaction_fn, cases=None):
    """Chapter 10: a function for the ground's force on the stance foot, F = m a_com + [0, m g].

    Calls ``ground_reaction_fn(model, q, dq, ddq)`` on :func:`reaction_case` (or on
    ``cases``) and compares with the extended model's pin force
    (:func:`biped_course.model.forces.ground_reaction`) to within 0.02 N; the
    feedback recognizes a force without the weight, with the wrong sign, the weight
    alone, or a centre of mass without the link masses.

    Parameters
    ----------
    ground_reaction_fn : callable
        The student's function ``(model, q, dq, ddq) -> [F_x, F_y]`` [N].
    cases : list of tuple, optional
        ``(model, q, dq, ddq)`` states to try instead of the exercise's.

    Returns
    -------
    bool
        True if the function is right on every case, False otherwise (the verdict is
        also printed).
    """
    from ...model.forces import ground_reaction
    if cases is None:
        m, q, dq, u = reaction_case()
        todo = [("the exercise's case", m, q, dq, m.accel(q, dq, u))]
    else:
        todo = [(f"case {k}", *c) for k, c in enumerate(cases, start=1)]
    for where, mod, qk, dqk, ddqk in todo:
        F, bad = _call(ground_reaction_fn, "ground_reaction", mod, np.array(qk, float),
                       np.array(dqk, float), np.array(ddqk, float), where=where)
        if bad is not None:
            return bad
        F, bad = _array(F, (2,), "F")
        if F is None:
            return bad
        ref = ground_reaction(mod, qk, dqk, ddqk)
        W = np.array([0.0, mod.total_mass * mod.params["g"]])
        close = lambda a: np.abs(F - a).max() < 2e-2       # noqa: E731
        if close(ref):
            continue
        if close(ref - W):
            return _report(False, f"{where}: that is m a_com alone: the ground also carries "
                                  "the weight, F = m a_com + [0, m g]")
        if close(-ref):
            return _report(False, f"{where}: the sign: F is the force of the ground on the "
                                  "foot (F_y > 0 pushes up)")
        if close(W):
            return _report(False, f"{where}: that is the weight alone: add the rate of "
                                  "change of the momentum, sum_i m_i a_ci")
        if close((ref - W) / mod.total_mass * len(mod.masses) + W) or \
                close((ref - W) / mod.total_mass + W):
            return _report(False, f"{where}: weight each link's acceleration by its own "
                                  "mass, sum_i m_i a_ci (model.masses)")
        return _report(False, f"{where}: F = {np.round(F, 3)} N is not right: "
                              "F = sum_i m_i a_ci + [0, m g], a_ci the second time "
                              "derivative of model.com along q + t dq + t^2/2 ddq")
    return _report(True, f"right on {len(todo)} state(s): F = sum_i m_i a_ci + [0, m g]")


def contact_cases():
    """Small made-up walks for exercise 10.2, each with its verdict stored.

    The verdict is written down with each walk (what the friction cone (2.64) and the
    lift-off say of it), so that no contact verdict ships as code.

    Returns
    -------
    list of tuple
        ``(description, forces, mu, verdict)``; ``forces`` has the keys ``F``
        (N, 2), ``impulses`` (k, 2) and ``liftoff`` (k,) of
        :func:`biped_course.sim.analysis.walk_forces`.
    """
    good_F = np.array([[10.0, 300.0], [-50.0, 250.0], [80.0, 320.0]])
    good_I = np.array([[-6.0, 15.0], [-7.0, 16.0]])
    lift = np.array([0.4, 0.5])
    def f(F=good_F, imp=good_I, lo=lift):        # noqa: E306
        return {"F": np.array(F, float), "impulses": np.array(imp, float),
                "liftoff": np.array(lo, float)}
    return [
        ("a walk inside the cone", f(), 0.6, True),
        ("a sample that slides forward, |F_x| > mu F_y", f(F=[[10, 300], [200, 250]]), 0.6,
         False),
        ("a sample that slides backward, F_x < -mu F_y", f(F=[[10, 300], [-200, 250]]), 0.6,
         False),
        ("a pin that pulls, F_y < 0, with a small F_x", f(F=[[10, 300], [1.0, -20]]), 0.6,
         False),
        ("an impact impulse outside the cone", f(imp=[[-6, 15], [-12, 16]]), 0.6, False),
        ("an impulse that pulls", f(imp=[[-6, 15], [0.5, -1]]), 0.6, False),
        ("a trailing foot that does not lift off", f(lo=[0.4, -0.1]), 0.6, False),
        ("the same walk on a floor of mu = 0.2", f(), 0.2, False),
    ]


#: the real walk check_contact_verdict also tries, and its two floors
_CONTACT_WALK, _CONTACT_MUS = ("rabbit5", 2), (1.0, 0.3)


def check_contact_verdict(contact_ok, cases=None):
    """Chapter 10: a verdict on a walk's contact, the friction cone and lift-off.

    Calls ``contact_ok(forces, mu)`` on small made-up walks (:func:`contact_cases`,
    each with its verdict) and on the contact forces of a real walk at two friction
    coefficients, whose verdicts the package's
    :func:`~biped_course.sim.analysis.feasibility` gives from the walk; the feedback
    names the first case the verdict gets wrong.

    Parameters
    ----------
    contact_ok : callable
        The student's function ``(forces, mu) -> bool``.
    cases : list of tuple, optional
        Other ``(description, forces, mu, verdict)`` cases to try instead.

    Returns
    -------
    bool
        True if every verdict is right, False otherwise (the verdict is also printed).
    """
    if cases is None:
        gait_name, steps = _CONTACT_WALK
        real = walk_forces_of(gait_name, steps)
        cases = contact_cases() + [(f"{gait_name}'s walk on mu = {mu:g}", real, mu,
                                    _walk_holds(gait_name, steps, mu)) for mu in _CONTACT_MUS]
    for what, f, mu, ref in cases:
        v, bad = _call(contact_ok, "contact_ok", f, mu, where=f"on {what}")
        if bad is not None:
            return bad
        if not isinstance(v, (bool, np.bool_)):
            return _report(False, f"contact_ok must return True or False, got {v!r}")
        if bool(v) != bool(ref):
            return _report(False, f"{what}: the verdict is {bool(v)}, it should be {bool(ref)}")
    return _report(True, f"right on {len(cases)} walks")


def check_friction_design(mu_min, contact_ok=None, gait_name=None, steps=None, tol=2e-3):
    """Chapter 10: the smallest friction coefficient on which a gait keeps its contact.

    The contact conditions must hold on ``mu_min`` and fail on ``mu_min - tol``, by the
    package's :func:`~biped_course.sim.analysis.feasibility` of the walk.  The feedback
    says whether to look higher or lower, and whether the student's own ``contact_ok``
    disagrees at the answer.

    Parameters
    ----------
    mu_min : float
        The student's friction coefficient (dimensionless).
    contact_ok : callable, optional
        The student's verdict of exercise 10.2, to compare.
    gait_name : str, optional
        The registered gait; default :data:`FRICTION_GAIT`.
    steps : int, optional
        Steps of its walk; default :data:`FRICTION_STEPS`.
    tol : float, optional
        How close to the smallest coefficient the answer must be.

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    gait_name = gait_name or FRICTION_GAIT
    steps = steps or FRICTION_STEPS
    v, bad = _scalar(mu_min, "mu_min")
    if v is None:
        return bad
    if v <= tol:
        return _report(False, f"mu_min = {v:g}: a floor without friction holds no walk, "
                              "look higher")
    if not _walk_holds(gait_name, steps, v):
        return _report(False, f"on mu = {v:g} {gait_name} slips or loses contact: look higher")
    if _walk_holds(gait_name, steps, v - tol):
        return _report(False, f"{gait_name} still holds on mu = {v - tol:g}: look lower")
    if contact_ok is not None:
        mine, bad = _call(contact_ok, "contact_ok", walk_forces_of(gait_name, steps), v,
                          where=f"on {gait_name}'s walk")
        if bad is not None:
            return bad
        if not mine:
            return _report(False, f"your contact_ok says {gait_name} fails on mu = {v:g}, "
                                  "but it holds: check exercise 10.2")
    return _report(True, f"right: {gait_name} holds on mu = {v:.3f} and slips on "
                         f"mu = {v - tol:.3f}")
