"""Gait optimization on the hybrid zero dynamics (Westervelt et al. 2003, 2007 ch. 6).

:func:`optimize` chooses the free Bezier coefficients of an HZD walker
(``walk3_hzd``, ``rabbit5_hzd``) and its step angle by SLSQP.  Every evaluation is on
the HZD: build the impact-invariant constraints, integrate the 2-D zero dynamics to
its fixed point, and compute along it the torques, the ground reaction and the swing
foot -- no simulation of the full model.

Decision variables: the step angle a (theta_end = pi + a; at s = 1 both knees are
straight and the swing thigh is at pi - a, so the swing foot is on the ground), the
torso angle at s = 1, and the coefficient columns alpha_2 .. alpha_{M-1}; alpha_0,
alpha_1 and theta_start follow from the impact (:func:`~biped_course.control.hzd.invariant_outputs`).

Cost: the integral of |u|^2 dt over a step, per metre walked [N^2 m s] (divided by
the starting gait's value inside SLSQP).  Constraints on the periodic orbit (see
:data:`DEFAULTS`): the orbit exists with phase velocity positive over the whole step,
0 < delta_zero^2 <= ``delta_sq_max``; the speed equals the requested one (equality;
reported within 1 %); the normal force at the stance foot >= ``normal_min`` times the
weight; |F_x| <= mu F_y along the step; the impact impulse has F_y > 0 and
|F_x| <= mu F_y; the trailing foot lifts off (vertical velocity >= ``liftoff_min``
right after the impact); the swing foot is above the ground for s in
``ground_window`` and at least ``clearance`` high for s in ``clearance_window``; all
torques within ``u_limit``.
"""
from __future__ import annotations

import copy
import sys
import time

import numpy as np

from .. import docs
from ..control import hzd
from ..errors import DesignError, WalkerError
from ..model.forces import ground_reaction
from .registry import spec

PI = np.pi

#: The default constraint limits of :func:`optimize`.
DEFAULTS = {"mu": 0.6, "u_limit": 150.0, "clearance": 0.02, "clearance_window": (0.35, 0.65),
            "ground_window": (0.1, 0.9), "normal_min": 0.1, "liftoff_min": 0.01,
            "delta_sq_max": 0.95, "samples": 65}

#: what each entry of :func:`evaluate_gait`'s ``g`` (>= 0 when met) holds
CONSTRAINTS = ("phase velocity", "delta_zero^2 limit", "normal force", "friction cone",
               "impact normal", "impact friction cone", "lift-off", "clearance",
               "swing foot above the ground", "torque limit")

_END = {3: lambda a, t: [t, PI - a],                  # torso, swing leg
        5: lambda a, t: [0.0, PI - a, 0.0, t]}        # stance knee, swing thigh, knee, torso


def _torso_row(dof):
    return 0 if dof == 3 else 3


def pack(out):
    """The decision vector of constraints ``out``: [a, torso at s = 1, alpha_2..alpha_{M-1}].

    Parameters
    ----------
    out : VirtualConstraints
        Constraints of the ``walk3``/``rabbit5`` form.

    Returns
    -------
    ndarray
    """
    a = out.theta_end - PI
    t = out.alpha[_torso_row(out.n), -1]
    return np.r_[a, t, out.alpha[:, 2:-1].ravel()]


@docs.fill
def unpack(model, template, x):
    """Invariant constraints from a decision vector (see :func:`pack`).

    Parameters
    ----------
    {model}
    template : VirtualConstraints
        Gives H0, c, theta0, names and the Bezier degree.
    x : array_like
        The decision vector.

    Returns
    -------
    VirtualConstraints
        The impact-invariant constraints.

    Raises
    ------
    DesignError
        When the impact does not map the end of the step into a start.
    """
    x = np.asarray(x, float)
    a, t = x[0], x[1]
    al = template.alpha.copy()
    m, K = al.shape
    al[:, 2:-1] = x[2:].reshape(m, K - 3)
    al[:, -1] = _END[template.n](a, t)
    out = template.copy(alpha=al, theta_end=PI + a, theta_start=PI - a)
    return hzd.invariant_outputs(model, out)


def _foot_min(model, out, window, points=33):
    """Lowest swing-foot height for s in ``window`` (a fixed grid of s)."""
    q = hzd.surface(out, np.linspace(window[0], window[1], points))[0]
    return float(min(model.swing_foot(qk)[1] for qk in q))


@docs.fill
def evaluate_gait(model, out, samples=65, limits=None):
    """Everything the optimization asks of one set of invariant constraints.

    Parameters
    ----------
    {model} {invariant_out}
    samples : int, optional
        Grid points over a step.
    limits : dict, optional
        Constraint limits (:data:`DEFAULTS` for missing keys).

    Returns
    -------
    dict
        ``zd`` (:class:`~biped_course.control.hzd.ZeroDynamics`), ``exists``,
        ``delta_zero_sq``, ``zeta_star``, and when the orbit exists ``speed``,
        ``period``, ``cost`` (integral of |u|^2 dt per metre), ``peak_torque``,
        ``normal_force_min``, ``friction_ratio_max``, ``impact_friction``,
        ``impact_Fy``, ``liftoff``, ``clearance_min`` (over ``clearance_window``),
        ``ground_min`` (over ``ground_window``), ``cot`` (mechanical cost of transport:
        integral of sum |u_i dq_i| dt / (m g L)) and ``g`` (the inequality
        constraints, >= 0 when met).
    """
    lim = {**DEFAULTS, **(limits or {})}
    zd = hzd.zero_dynamics(model, out, samples=samples, check=False)
    r = {"zd": zd, "exists": zd.exists, "delta_zero_sq": zd.delta_zero_sq,
         "zeta_star": zd.zeta_star}
    if not zd.exists:
        return r
    tq = hzd.hzd_torques(model, out, zd)
    t, u = tq["t"], tq["u"]
    L = zd.step_length
    r.update(speed=L / tq["period"], period=tq["period"])
    r["cost"] = float(np.trapezoid(np.sum(u * u, axis=1), t) / L)
    W = model.total_mass * float(model.params.get("g", 9.81))
    act = np.abs(u * (tq["dq"] @ np.linalg.pinv(model.B).T)).sum(axis=1)
    r["cot"] = float(np.trapezoid(act, t) / (W * L))
    r["peak_torque"] = float(np.abs(u).max())
    F = np.array([ground_reaction(model, q, dq, ddq)
                  for q, dq, ddq in zip(tq["q"], tq["dq"], tq["ddq"])])
    r["normal_force_min"] = float(F[:, 1].min())
    r["friction_ratio_max"] = float(np.max(np.abs(F[:, 0]) / np.maximum(F[:, 1], 1e-9)))
    th_minus = tq["theta_dot"][-1]
    Fi = zd.impact["F"] * th_minus
    r["impact_Fy"] = float(Fi[1])
    r["impact_friction"] = float(abs(Fi[0]) / Fi[1]) if Fi[1] > 0 else float("inf")
    r["liftoff"] = float(zd.impact["liftoff"] * th_minus)
    cw, gw = lim["clearance_window"], lim["ground_window"]
    r["clearance_min"] = _foot_min(model, out, cw)
    r["ground_min"] = _foot_min(model, out, gw)
    mu = lim["mu"]
    r["g"] = np.r_[
        zd.margin / max(zd.zeta_star, 1e-9),                    # phase velocity > 0
        lim["delta_sq_max"] - zd.delta_zero_sq,
        (r["normal_force_min"] - lim["normal_min"] * W) / W,
        (mu * F[:, 1] - np.abs(F[:, 0])).min() / W,
        Fi[1],
        mu * Fi[1] - abs(Fi[0]),
        r["liftoff"] - lim["liftoff_min"],
        (r["clearance_min"] - lim["clearance"]) * 10,
        r["ground_min"] * 10,
        (lim["u_limit"] - r["peak_torque"]) / lim["u_limit"]]
    return r


def optimize(walker_name="rabbit5_hzd", speed=0.75, start=None, limits=None, maxiter=60,
             progress=True, name=None, tol=1e-6):
    """Optimize an HZD gait for a walking speed (SLSQP on the zero dynamics).

    Parameters
    ----------
    walker_name : str, optional
        An HZD walker (``rabbit5_hzd``, ``walk3_hzd``), or a gait dict with
        invariant Bezier outputs, to start from.
    speed : float, optional
        The requested speed [m/s].
    start : dict, optional
        A gait dict to start from instead of the walker's own gait.
    limits : dict, optional
        Constraint limits, see :data:`DEFAULTS`.
    maxiter : int, optional
        Most SLSQP iterations.
    progress : bool, optional
        Print one line per iteration to stderr.
    name : str, optional
        The name of the new gait; default ``<walker>_opt_<speed>``.
    tol : float, optional
        SLSQP's ``ftol``.

    Returns
    -------
    dict
        ``gait`` (a gait dict that :func:`~biped_course.gait.build` accepts, starting
        on the HZD fixed point), ``speed``, ``cost``, ``cot``, ``peak_torque``,
        ``delta_zero_sq``, ``zeta_star``, ``friction_ratio_max``,
        ``impact_friction``, ``normal_force_min``, ``clearance_min``, ``liftoff``,
        ``constraints`` (the inequality values, >= 0 when met), ``feasible``,
        ``success``, ``message``, ``iterations``, ``evaluations``, ``wall_s`` and
        ``limits``.

    Raises
    ------
    WalkerError
        For a walker whose outputs are not Bezier constraints of the expected form.
    DesignError
        When the starting gait has no HZD periodic orbit.
    """
    from scipy.optimize import minimize

    from .registry import build
    if isinstance(speed, bool) or not isinstance(speed, (int, float, np.floating, np.integer)) \
            or not 0 < float(speed) < np.inf:
        raise DesignError(f"speed = {speed!r}: the requested speed must be a positive, finite "
                          "number [m/s]")
    speed = float(speed)
    t_wall = time.perf_counter()
    lim = {**DEFAULTS, **(limits or {})}
    if start is None:
        start = spec(walker_name).gait() if isinstance(walker_name, str) else walker_name
    g0 = copy.deepcopy(start)
    w = build(g0)
    model, out0 = w.model, w.outputs
    if getattr(out0, "kind", "") != "bezier" or model.dof not in _END:
        raise WalkerError(f"{g0.get('name')!r}: optimize() takes a dof-3 or dof-5 walker "
                          "on Bezier constraints")
    x0 = pack(out0)
    cache = {}

    def ev(x):
        key = tuple(np.round(x, 14))
        if key not in cache:
            try:
                cache[key] = evaluate_gait(model, unpack(model, out0, x), lim["samples"], lim)
            except (DesignError, np.linalg.LinAlgError, ValueError, ZeroDivisionError):
                cache[key] = {"exists": False}
        return cache[key]
    r0 = ev(x0)
    if not r0.get("exists"):
        raise DesignError(f"the starting gait {g0.get('name')!r} has no HZD periodic orbit")
    c_scale = r0["cost"]
    n_con = len(r0["g"])
    BAD = 1e3

    def fun(x):
        r = ev(x)
        return r["cost"] / c_scale if r.get("exists") else BAD

    def eq(x):
        r = ev(x)
        return np.array([r["speed"] / speed - 1.0]) if r.get("exists") else np.array([-1.0])

    def ineq(x):
        r = ev(x)
        return r["g"] if r.get("exists") else -np.ones(n_con)
    it = [0]

    def callback(xk):
        it[0] += 1
        if progress:
            r = ev(xk)
            if r.get("exists"):
                print(f"  iter {it[0]:3d}  cost {r['cost']:.6g}  speed {r['speed']:.4f}  "
                      f"delta^2 {r['delta_zero_sq']:.3f}  peak {r['peak_torque']:.1f} N m  "
                      f"min constraint {r['g'].min():+.3g}", file=sys.stderr, flush=True)
            else:
                print(f"  iter {it[0]:3d}  (no orbit)", file=sys.stderr, flush=True)
    lb = np.r_[0.1, -0.2, np.full(len(x0) - 2, -np.inf)]
    ub = np.r_[0.45, 0.6, np.full(len(x0) - 2, np.inf)]
    sol = minimize(fun, x0, method="SLSQP", callback=callback,
                   bounds=list(zip(lb, ub)),
                   constraints=[{"type": "eq", "fun": eq}, {"type": "ineq", "fun": ineq}],
                   options={"maxiter": maxiter, "ftol": tol})
    x = sol.x
    out = unpack(model, out0, x)
    r = evaluate_gait(model, out, 129, lim)
    if not r.get("exists"):
        raise DesignError(f"the optimization ended without a periodic orbit: {sol.message}")
    state = r["zd"].state()
    n = model.dof
    gname = name or f"{g0.get('name', 'gait').removesuffix('_hzd')}_opt_{speed:g}"
    gait = copy.deepcopy(g0)
    gait.update(name=gname, outputs=out.to_data(), q0=state[:n].tolist(),
                dq0=state[n:].tolist(),
                how=f"optimize({g0.get('name')!r}, speed={speed:g}): SLSQP on the HZD, "
                    f"cost int |u|^2 dt per metre")
    gait["design"] = {"x": x.tolist(), "speed": speed}
    feasible = bool(np.all(r["g"] >= -1e-6) and abs(r["speed"] / speed - 1) <= 0.01)
    keys = ["speed", "cost", "cot", "peak_torque", "delta_zero_sq", "zeta_star",
            "friction_ratio_max", "impact_friction", "normal_force_min", "clearance_min",
            "liftoff", "period"]
    return {"gait": gait, **{k: r[k] for k in keys}, "constraints": r["g"].tolist(),
            "feasible": feasible, "success": bool(sol.success), "message": str(sol.message),
            "iterations": int(sol.get("nit", it[0])), "evaluations": len(cache),
            "wall_s": time.perf_counter() - t_wall,
            "limits": {k: (list(v) if isinstance(v, tuple) else v) for k, v in lim.items()}}
