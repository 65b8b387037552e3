"""Chapter 11, the dashboard: a walk from changed settings, the smallest torque limit of a gait."""
from __future__ import annotations

from .feedback import _report, _scalar

#: exercise 11.1 opens the dashboard on this design: walk3 with its torso leaning 0.05 rad
#: (instead of 0.2) falls in its third step
DASHBOARD_START = {"torso": 0.05}


def check_dashboard_walk(dash, steps=10, start=None):
    """Chapter 11: the last walk completed ``steps`` steps, from changed settings.

    The settings must differ from the falling ones the exercise opened the dashboard
    with (:data:`DASHBOARD_START`).

    Accepts a dashboard and looks at its last walk and the settings that walk used; the
    feedback asks for a walk first, gives the reason the walk stopped, says when the
    settings are still those the dashboard opened with (or the dashboard was not opened
    as the exercise opens it), or reports the steps, the speed and what was changed.

    Parameters
    ----------
    dash : Dashboard
        The student's dashboard (its ``result`` is the last walk, ``result_settings``
        what it was walked with, ``start_settings`` what it opened with).
    steps : int, optional
        The fewest steps the walk must complete.
    start : dict, optional
        The design the exercise opens the dashboard with; default
        :data:`DASHBOARD_START`.

    Returns
    -------
    bool
        True if the last walk completed the steps without a fall and with settings
        other than the ones the dashboard opened with, False otherwise (the verdict is
        also printed).
    """
    start = DASHBOARD_START if start is None else start
    opened = getattr(dash, "start_settings", None) or {}
    how = "Dashboard(\"walk3\", design=ex.DASHBOARD_START)"
    if any(opened.get(k) != v for k, v in start.items()):
        return _report(False, f"open the dashboard as the exercise does, {how}: it starts "
                              f"from a setting that falls ({start})")
    r = getattr(dash, "result", None)
    if r is None:
        return _report(False, "press Walk first")
    if r.fell or r.n_steps < steps:
        return _report(False, f"the last walk: {r.stop_reason}. Change a slider (torso lean, "
                              "step angle, ...) and walk again")
    used = getattr(dash, "result_settings", None) or {}
    if used.get("gait") != opened.get("gait"):
        return _report(False, f"the exercise is about {opened.get('gait')}: walk it, not "
                              f"{used.get('gait')}")
    changed = {k: (opened.get(k), v) for k, v in used.items() if opened.get(k) != v}
    if not changed:
        return _report(False, "that walk used the settings the dashboard opened with; "
                              "change them until the robot walks")
    what = ", ".join(f"{k} {a!r} -> {b!r}" for k, (a, b) in changed.items())
    return _report(True, f"right: {r.n_steps} steps at {r.speed:.2f} m/s after changing {what}")


def check_torque_limit(u_limit, gait_name="walk3", steps=10, tol=5.0):
    """Chapter 11: the smallest torque limit u_max at which the gait still walks.

    The smallest torque limit u_max (N m, to within ``tol``) at which the gait
    still walks ``steps`` steps: it must walk at u_limit and fall at
    u_limit - tol.  Accepts a limit and walks the gait at both; the feedback says
    whether to look higher or lower.

    Parameters
    ----------
    u_limit : float
        The student's torque limit [N m].
    gait_name : str, optional
        The registered gait to walk.
    steps : int, optional
        Number of steps the gait must walk.
    tol : float, optional
        How close to the smallest limit the answer must be [N m].

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    from ...gait import build
    u, bad = _scalar(u_limit, "u_limit")
    if u is None:
        return bad
    if u <= tol:
        return _report(False, f"at {u:g} N m the motors cannot hold the torso: look higher")
    w = build(gait_name)
    q0, dq0 = w.gait["q0"], w.gait["dq0"]
    walks = lambda lim: w.with_(u_max=lim).walk(steps, q0, dq0).n_steps == steps  # noqa: E731
    if not walks(u):
        return _report(False, f"at u_max = {u:g} N m the robot does not walk {steps} steps: "
                              "raise the limit")
    if walks(u - tol):
        return _report(False, f"it still walks at {u - tol:g} N m: the limit is lower")
    return _report(True, f"right: it walks at {u:g} N m and not at {u - tol:g} N m")
