"""What a walk asks of the robot and the ground: contact forces, impacts, clearance.

:func:`walk_forces` evaluates, along a :class:`~biped_course.sim.walker.WalkResult`,
the stance foot's ground reaction (:func:`biped_course.model.forces.ground_reaction`,
from the accelerations the applied torques give), the impact impulses and the friction
they need, the trailing foot's lift-off, the swing foot's clearance and the torques,
including the largest torque right after each impact against the rest of its step.
"""
from __future__ import annotations

import numpy as np

from ..model.forces import ground_reaction


def walk_forces(res, window=0.02, mid=(0.25, 0.75), every=1):
    """Contact forces, impacts, clearance and torques along a walk.

    Parameters
    ----------
    res : WalkResult
        The walk.
    window : float, optional
        "Right after an impact": this long from a step's start [s].
    mid : tuple of float, optional
        The part of each step (as fractions of its duration) where the swing foot's
        clearance is measured.
    every : int, optional
        Evaluate the ground reaction at every k-th sample.

    Returns
    -------
    dict
        ``t``, ``F`` (shape (N, 2), [N]), ``normal_force_min`` [N],
        ``friction_ratio`` (|F_x/F_y| per sample) and ``friction_ratio_max``;
        ``impulses`` (shape (k, 2), [N s]), ``impact_friction_max``, ``liftoff``
        (trailing-foot vertical velocities after the impacts [m/s]) and
        ``liftoff_min``; ``clearance`` (lowest swing-foot height in ``mid`` of each
        completed step [m]) and ``clearance_min``; ``peak_torque`` [N m] and
        ``spike_ratio`` (per completed step but the first: the largest torque
        within ``window`` of the step's start over the largest of the rest).
    """
    mdl = res.walker.model
    idx = np.arange(0, len(res.t), every)
    F = np.empty((len(idx), 2))
    for j, k in enumerate(idx):
        ddq = mdl.accel(res.q[k], res.dq[k], res.u[k])
        F[j] = ground_reaction(mdl, res.q[k], res.dq[k], ddq)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(F[:, 1] > 0, np.abs(F[:, 0] / F[:, 1]), np.inf)
    done = [s for s in res.steps if s.status == "impact"]
    imp = np.array([s.F for s in done]) if done else np.zeros((0, 2))
    lift = np.array([s.liftoff for s in done])
    clear, spikes = [], []
    U = np.abs(res.M).max(axis=1) if res.M.size else np.zeros(0)
    for s in done:
        sel = np.flatnonzero(res.step == s.index)
        if not len(sel):
            continue
        tt = res.t[sel] - s.t0
        inner = sel[(tt >= mid[0] * s.duration) & (tt <= mid[1] * s.duration)]
        if len(inner):
            clear.append(min(mdl.swing_foot(res.q[k])[1] for k in inner))
        if s.index > 0:
            early, rest = U[sel][tt <= window], U[sel][tt > window]
            if len(early) and len(rest):
                spikes.append(float(early.max() / rest.max()))
    finite = ratio[np.isfinite(ratio)]
    return {"t": res.t[idx], "F": F, "normal_force_min": float(F[:, 1].min()) if len(F) else np.nan,
            "friction_ratio": ratio,
            "friction_ratio_max": float(ratio.max()) if len(ratio) else np.nan,
            "friction_ratio_finite_max": float(finite.max()) if len(finite) else np.nan,
            "impulses": imp,
            "impact_friction_max": float(max((s.friction_ratio for s in done), default=np.nan)),
            "liftoff": lift, "liftoff_min": float(lift.min()) if len(lift) else np.nan,
            "clearance": np.array(clear),
            "clearance_min": float(min(clear)) if clear else np.nan,
            "peak_torque": float(U.max()) if len(U) else np.nan,
            "spike_ratio": np.array(spikes)}
