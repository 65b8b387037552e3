"""Walking with joint losses: cost of transport, peak torque, the largest damping.

The model with losses (``derive(dof, losses=True)``) damps every motor joint (hips
and knees) by a torque -b_j qd_j.  These functions walk a registered gait with it:

* :func:`cost_of_transport` -- the positive mechanical work of the motors per weight
  and distance;
* :func:`peak_torque` -- the largest motor torque of a walk;
* :func:`damping_walk` -- a gait walked with damping b, known to the controller or
  (``mismatch=True``) felt by the plant alone;
* :func:`largest_damping` -- the largest b at which a gait still walks, by bisection.

Because the damping torque S' diag(b) S qd lies in the range of B = S' (the motors sit
in the damped joints), the IO-linearizing controller that knows it cancels it
exactly: the outputs, the zero dynamics and hence the gait are the same for every b,
and only the torques (and the work) grow.  A controller built on the lossless model
leaves it uncancelled: the outputs no longer track, and the gait fails at some b.
"""
from __future__ import annotations

import numpy as np

from .. import docs
from ..errors import WalkerError
from .registry import build


@docs.fill
def motor_power(res):
    """The mechanical power of each motor along a walk, u_i (B' qd)_i.

    (B' qd)_i is the rate of the coordinate motor i turns (in the physical
    convention the relative joint rate S qd).

    Parameters
    ----------
    {res}

    Returns
    -------
    ndarray, shape (N, m)
        The power of each motor at each sample [W].
    """
    B = np.asarray(res.walker.model.B, float)
    return res.u * (res.dq @ B)


@docs.fill
def cost_of_transport(res):
    """Cost of transport of a walk: positive motor work per weight and distance.

    CoT = sum_i int max(u_i (B' qd)_i, 0) dt / (m g d), with m the robot's mass, g
    gravity and d the distance the stance foot advanced.  Work the motors absorb
    (negative power) is not recovered, as with motors that cannot regenerate.
    Integrated by the trapezoidal rule over the samples.

    Parameters
    ----------
    {res}
        With at least one completed step.

    Returns
    -------
    float
        The dimensionless cost of transport.

    Raises
    ------
    WalkerError
        If the walk advanced no distance.
    """
    P = np.maximum(motor_power(res), 0.0).sum(axis=1)
    work = float(np.sum(0.5 * (P[1:] + P[:-1]) * np.diff(res.t)))
    d = float(res.stance_x_final - res.stance_x[0])
    if not d > 0:
        raise WalkerError("the walk advanced no distance: no cost of transport")
    model = res.walker.model
    return work / (model.total_mass * model.params["g"] * d)


@docs.fill
def peak_torque(res):
    """The largest absolute motor torque of a walk.

    Parameters
    ----------
    {res}

    Returns
    -------
    float
        max |u| over the samples and motors [N m].
    """
    return float(np.abs(res.u).max()) if res.u.size else 0.0


@docs.fill
def damping_walk(name, b, steps=10, mismatch=False, **kw):
    """Walk a registered gait with every joint damped by b.

    Parameters
    ----------
    {walker}
    b : float
        The damping coefficient of every joint [N m s/rad].
    steps : int, optional
        The most steps to walk.
    mismatch : bool, optional
        The controller keeps the lossless model; only the plant is damped.
    {walk_kw}

    Returns
    -------
    WalkResult
        The walk, from the gait's initial state.

    Raises
    ------
    ModelError
        For a negative b.
    """
    w = build(name, plant_damping=b) if mismatch else build(name, damping=b)
    return w.walk(steps, w.gait["q0"], w.gait["dq0"], **kw)


@docs.fill
def largest_damping(name, steps=100, b_max=10.0, tol=None, mismatch=False, **kw):
    """The largest joint damping at which a gait still walks ``steps`` steps.

    A bisection on b in [0, b_max] (every joint damped by b) on whether the walk
    of :func:`damping_walk` ends WALKED; it assumes one threshold (walks below it,
    not above).

    Parameters
    ----------
    {walker}
    steps : int, optional
        The steps the gait must walk.
    b_max : float, optional
        The upper end of the search [N m s/rad]; returned if the gait walks there.
    tol : float, optional
        Width of the final bracket [N m s/rad]; default b_max / 64.
    mismatch : bool, optional
        The controller keeps the lossless model (see :func:`damping_walk`).
    {walk_kw}

    Returns
    -------
    b : float
        The largest b of the final bracket at which the gait walked.
    info : dict
        ``bracket`` (lo, hi), ``walks`` (list of (b, stop reason)), ``capped``
        (True when it walks at b_max).

    Raises
    ------
    WalkerError
        If the gait does not walk without damping, or for b_max <= 0.
    """
    if not b_max > 0:
        raise WalkerError(f"b_max={b_max}: the search needs a positive upper end")
    tol = b_max / 64 if tol is None else float(tol)
    walks = []

    def ok(b):
        res = damping_walk(name, b, steps, mismatch=mismatch, **kw)
        walks.append((b, res.stop_reason))
        return res.outcome.ok and res.n_steps >= steps

    if ok(b_max):                  # walks at the cap: by the one threshold, below it too
        return b_max, dict(bracket=(b_max, b_max), walks=walks, capped=True)
    if not ok(0.0):
        raise WalkerError(f"{name} does not walk {steps} steps without damping: "
                          f"{walks[-1][1]}")
    lo, hi = 0.0, b_max
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if ok(mid):
            lo = mid
        else:
            hi = mid
    return lo, dict(bracket=(lo, hi), walks=walks, capped=False)


def _sweep_case(name, b, steps, mismatch, kw):
    """One walk of :func:`damping_sweep`, reduced to its numbers (picklable)."""
    res = damping_walk(name, b, steps, mismatch=mismatch, **kw)
    try:
        cot = cost_of_transport(res)
    except WalkerError:
        cot = float("nan")
    last = res.step == res.step.max() if res.step.size else slice(None)
    return {"b": b, "cot": cot, "peak_torque": peak_torque(res),
            "max_y": float(np.abs(res.y[last]).max()) if res.y.size else float("nan"),
            "steps": res.n_steps, "walked": bool(res.outcome.ok and res.n_steps >= steps)}


@docs.fill
def damping_sweep(name, bs, steps=20, mismatch=False, executor=None, **kw):
    """Walk a gait at several joint dampings: cost of transport, peak torque, tracking.

    Parameters
    ----------
    {walker}
    bs : sequence of float
        The damping coefficients to walk [N m s/rad].
    steps : int, optional
        The steps of each walk.
    mismatch : bool, optional
        The controller keeps the lossless model (see :func:`damping_walk`).
    {executor}
    {walk_kw}

    Returns
    -------
    dict
        Arrays over ``bs``: ``b``, ``cot`` (NaN for a walk that advanced nowhere),
        ``peak_torque`` [N m], ``max_y`` (largest output error of the last step
        walked [rad]), ``steps`` (completed), ``walked`` (bool).
    """
    from ..sim.sweep import sweep
    kw.setdefault("progress", False)              # no bars from worker processes
    rows = sweep(_sweep_case, [(name, float(b), steps, mismatch, kw) for b in bs],
                 executor=executor, progress=False, desc="damping")
    keys = ("b", "cot", "peak_torque", "max_y", "steps", "walked")
    return {k: np.asarray([r[k] for r in rows]) for k in keys}


def _limit_case(name, steps, b_max, tol, mismatch, kw):
    return largest_damping(name, steps, b_max, tol, mismatch=mismatch, **kw)


@docs.fill
def damping_limits(names, steps=100, b_max=10.0, tol=None, tol_mismatch=None,
                   executor=None, **kw):
    """:func:`largest_damping` of several gaits, the damping known or not, side by side.

    Each gait is searched with a controller that knows the damping and with one that
    keeps the lossless model; the searches run side by side on an executor.

    Parameters
    ----------
    names : sequence of str
        Registered walker names.
    steps, b_max, tol
        As for :func:`largest_damping`.
    tol_mismatch : float, optional
        The final bracket of the searches with the lossless controller; ``tol`` by
        default.
    {executor}
        Each search is serial (a bisection), so up to ``2 * len(names)`` run at
        once; the results are those of the serial run.
    {walk_kw}

    Returns
    -------
    dict
        name -> {"known": (b, info), "unknown": (b, info)}, each as
        :func:`largest_damping` returns it.

    Raises
    ------
    WalkerError
        As :func:`largest_damping`.
    """
    from ..sim.sweep import sweep
    kw.setdefault("progress", False)              # no bars from worker processes
    tol_m = tol if tol_mismatch is None else tol_mismatch
    cases = [(n, steps, b_max, t, mm, kw) for n in names
             for mm, t in ((False, tol), (True, tol_m))]
    out = sweep(_limit_case, cases, executor=executor, chunksize=1, progress=False,
                desc="damping limits")
    return {n: {"known": out[2 * i], "unknown": out[2 * i + 1]} for i, n in enumerate(names)}
