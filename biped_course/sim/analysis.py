"""What a walk asks of the robot and the ground: contact forces, impacts, clearance.

The model behind a walk assumes things the simulation never checks: the stance foot is
an ideal pivot (the ground may push it and hold it sideways, but never pull it down),
the impact is a perfectly plastic contact at the landing foot that does not slip
(2.64)-(2.65), and the trailing foot leaves the ground at the impact.  This module
measures, along a :class:`~biped_course.sim.results.WalkResult`, what those
assumptions demand:

* :func:`walk_forces` -- the stance foot's ground reaction (the pin's force,
  :mod:`biped_course.model.forces`, from the accelerations the applied torques give), the impact impulses and the friction they need, the trailing
  foot's lift-off, the swing foot's clearance and the torques, including the largest
  torque right after each impact against the rest of its step;
* :func:`feasibility` -- those numbers against limits (a friction coefficient, a
  motor's torque, a clearance), as a :class:`Feasibility` report whose
  ``violations`` name each condition that fails, where and by how much;
* :func:`feasibility_table` -- several reports side by side, as a Markdown table.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import SimulationError
from ..model.forces import accelerations, ground_reaction_momentum


def _window(mid):
    try:
        lo, hi = (float(v) for v in mid)
    except (TypeError, ValueError):
        raise SimulationError(f"mid = {mid!r}: give two fractions (start, end) of a "
                              "step, e.g. (0.25, 0.75)") from None
    if not 0.0 <= lo < hi <= 1.0:
        raise SimulationError(f"mid = {mid!r}: need 0 <= start < end <= 1")
    return lo, hi


def walk_forces(res, window=0.02, mid=(0.25, 0.75), every=1):
    """Contact forces, impacts, clearance and torques along a walk.

    The ground reaction at each sample is the pin's force at the accelerations that
    the applied (saturated) torques u give the robot that was integrated (the walker's
    plant, joint damping included), computed for all samples at once from the momentum
    balance (:func:`~biped_course.model.forces.ground_reaction_momentum`; it equals the
    extended model's multiplier, :func:`~biped_course.model.forces.ground_reaction`,
    to about 1e-10 of the weight).  The impulses and lift-off velocities are those
    the walker recorded at each impact ((2.66)-(2.67): ``Step.F``,
    ``Step.friction_ratio``, ``Step.liftoff``).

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
        Along the walk (at every ``every``-th sample): ``t`` [s], ``step`` (the step
        index), ``F`` (shape (N, 2), [N]), ``friction_ratio`` (|F_x/F_y|, inf where
        F_y <= 0), ``foot_height`` (the swing foot's height [m]); their extremes
        ``normal_force_min`` [N], ``friction_ratio_max`` and
        ``friction_ratio_finite_max``; ``weight`` (m g [N]).
        Per completed step: ``impact_t`` [s], ``impact_step``, ``impulses``
        (shape (k, 2), [N s]), ``impact_friction`` (|F_x/F_y| of each impulse),
        ``impact_friction_max``, ``impact_normal_min`` [N s], ``liftoff`` (the
        trailing foot's vertical velocity after each impact [m/s]) and
        ``liftoff_min``; ``clearance`` (lowest swing-foot height in ``mid`` of each
        step [m]) with ``clearance_step``, ``clearance_t`` [s] and ``clearance_min``;
        ``spike_ratio`` (per completed step but the first: the largest demanded torque
        |M| within ``window`` of the step's start over the largest of the rest).
        Torques: ``peak_torques`` (per input, largest applied |u| [N m]),
        ``peak_torque`` (their largest) and ``mu_needed`` (the friction coefficient
        the walk needs, swing phases and impacts together).

    Raises
    ------
    SimulationError
        For ``every`` not a whole number >= 1, a negative ``window`` or a ``mid`` that
        is not 0 <= start < end <= 1.
    """
    if isinstance(every, bool) or not isinstance(every, (int, np.integer)) or every < 1:
        raise SimulationError(f"every = {every!r}: must be a whole number >= 1")
    if not float(window) >= 0:
        raise SimulationError(f"window = {window!r}: must be a time >= 0 [s]")
    lo, hi = _window(mid)
    w = res.walker
    mdl = w.model
    plant = w.plant if getattr(w, "plant", None) is not None else mdl
    idx = np.arange(0, len(res.t), every)
    if len(idx):
        q, dq = res.q[idx], res.dq[idx]
        F = ground_reaction_momentum(plant, q, dq, accelerations(plant, q, dq, res.u[idx]))
    else:
        F = np.zeros((0, 2))
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(F[:, 1] > 0, np.abs(F[:, 0] / F[:, 1]), np.inf)
    sw = mdl.swing_foot_index
    foot = res.points[idx, sw, 1] if len(idx) else np.zeros(0)
    done = [s for s in res.steps if s.status == "impact"]
    imp = np.array([s.F for s in done], float).reshape(-1, 2)
    imp_ratio = np.array([s.friction_ratio for s in done], float)
    lift = np.array([s.liftoff for s in done], float)
    clear, clear_step, clear_t, spikes = [], [], [], []
    M = np.abs(res.M) if res.M.size else np.zeros((len(res.t), 0))
    U = M.max(axis=1) if M.shape[1] else np.zeros(len(res.t))
    for s in done:
        sel = np.flatnonzero(res.step == s.index)
        if not len(sel):
            continue
        tt = res.t[sel] - s.t0
        inner = sel[(tt >= lo * s.duration) & (tt <= hi * s.duration)]
        if len(inner):
            heights = res.points[inner, sw, 1]
            j = int(np.argmin(heights))
            clear.append(float(heights[j]))
            clear_step.append(s.index)
            clear_t.append(float(res.t[inner[j]]))
        if s.index > 0:
            early, rest = U[sel][tt <= window], U[sel][tt > window]
            if len(early) and len(rest) and rest.max() > 0:
                spikes.append(float(early.max() / rest.max()))
    finite = ratio[np.isfinite(ratio)]
    peaks = np.abs(res.u).max(axis=0) if res.u.size else np.zeros(0)
    nan = float("nan")
    fr_max = float(ratio.max()) if len(ratio) else nan
    imp_max = float(imp_ratio.max()) if len(imp_ratio) else nan
    return {"t": res.t[idx], "step": res.step[idx], "F": F,
            "weight": float(mdl.total_mass * mdl.params.get("g", 9.81)),
            "normal_force_min": float(F[:, 1].min()) if len(F) else nan,
            "friction_ratio": ratio, "friction_ratio_max": fr_max,
            "friction_ratio_finite_max": float(finite.max()) if len(finite) else nan,
            "foot_height": foot,
            "impact_t": np.array([s.t0 + s.duration for s in done], float),
            "impact_step": np.array([s.index for s in done], int),
            "impulses": imp, "impact_friction": imp_ratio, "impact_friction_max": imp_max,
            "impact_normal_min": float(imp[:, 1].min()) if len(imp) else nan,
            "liftoff": lift, "liftoff_min": float(lift.min()) if len(lift) else nan,
            "clearance": np.array(clear), "clearance_step": np.array(clear_step, int),
            "clearance_t": np.array(clear_t),
            "clearance_min": float(min(clear)) if clear else nan,
            "peak_torques": peaks,
            "peak_torque": float(peaks.max()) if len(peaks) else nan,
            "spike_ratio": np.array(spikes),
            "mu_needed": float(np.nanmax([fr_max, imp_max]))
            if not (math.isnan(fr_max) and math.isnan(imp_max)) else nan}


#: the conditions :func:`feasibility` checks: name -> (what, unit, thesis equation)
CONDITIONS = {
    "normal force": ("F_y, the ground pushing the stance foot", "N", ""),
    "friction": ("|F_x/F_y| of the stance foot", "", "(2.64)"),
    "impact normal": ("F_y of the impact impulse", "N s", "(2.66)-(2.67)"),
    "impact friction": ("|F_x/F_y| of the impact impulse", "", "(2.64), (2.66)-(2.67)"),
    "lift-off": ("vertical velocity of the trailing foot after the impact", "m/s", ""),
    "clearance": ("lowest swing-foot height mid-step", "m", ""),
    "torque": ("largest applied torque |u|", "N m", ""),
}


@dataclass
class Violation:
    """One condition of :func:`feasibility` that a walk fails, at its worst.

    Parameters
    ----------
    condition : str
        A key of :data:`CONDITIONS` ("friction", "torque", ...).
    value : float
        The worst value the walk reaches (in ``unit``).
    limit : float
        The limit it passes.
    unit : str
        Unit of ``value`` and ``limit``.
    step : int
        Index of the step where the worst value is.
    t : float
        Time of the worst value [s].
    count : int
        How many samples (or steps, for the per-step conditions) fail.
    total : int
        Out of how many.
    per : str
        "samples" or "steps".
    detail : str, optional
        More about where (the joint, for the torque).
    """
    condition: str
    value: float
    limit: float
    unit: str
    step: int
    t: float
    count: int
    total: int
    per: str
    detail: str = ""

    def __str__(self):
        what, _, eq = CONDITIONS[self.condition]
        cmp = ">" if self.condition in ("friction", "impact friction", "torque") else "<"
        u = f" {self.unit}" if self.unit else ""
        where = f"step {self.step}, t = {self.t:.3f} s" + (f", {self.detail}" if self.detail else "")
        return (f"{self.condition}{' ' + eq if eq else ''}: {what} = {self.value:.4g}{u} "
                f"{cmp} {self.limit:.4g}{u} at {where} ({self.count} of {self.total} "
                f"{self.per})")


@dataclass
class Feasibility:
    """Whether a walk is physically possible: margins and violated conditions.

    A margin is positive when its condition holds everywhere, and says by how much
    (in the condition's unit; for the friction conditions mu minus the ratio needed);
    NaN when the condition was not checked (no limit given, or nothing to check).

    Parameters
    ----------
    name : str
        The walker's name.
    mu : float
        The friction coefficient assumed.
    u_max : ndarray or None
        The motors' torque limits [N m], one per input; None: not checked.
    limits : dict
        The other limits: ``normal_min`` [N], ``liftoff_min`` [m/s], ``clearance`` [m].
    forces : dict
        What :func:`walk_forces` measured.
    margins : dict
        Condition (a key of :data:`CONDITIONS`) -> margin.
    violations : list of Violation
        The conditions that fail, one entry each, at their worst.
    steps : int
        Completed steps of the walk.
    """
    name: str
    mu: float
    u_max: object
    limits: dict
    forces: dict = field(repr=False)
    margins: dict
    violations: list
    steps: int

    @property
    def ok(self):
        """True when no condition is violated."""
        return not self.violations

    def violated(self, condition):
        """The violation of one condition, or None.

        Parameters
        ----------
        condition : str
            A key of :data:`CONDITIONS`.

        Returns
        -------
        Violation or None
            The violation, if the walk fails that condition.

        Raises
        ------
        SimulationError
            For a name that is not a condition.
        """
        if condition not in CONDITIONS:
            raise SimulationError(f"no condition {condition!r}: use one of "
                                  f"{', '.join(CONDITIONS)}")
        return next((v for v in self.violations if v.condition == condition), None)

    def row(self):
        """The report's main numbers, for a table.

        Returns
        -------
        dict
            ``gait``, ``steps``, ``F_y min [N]`` (with ``m g [N]`` to compare),
            ``mu needed, swing``, ``mu needed, impact``, ``impulse F_y [N s]``,
            ``lift-off [m/s]``, ``clearance [mm]``, ``peak torque [N m]``,
            ``spike ratio`` and ``verdict``.
        """
        f = self.forces
        spike = f["spike_ratio"]
        return {"gait": self.name, "steps": self.steps,
                "F_y min [N]": f["normal_force_min"], "m g [N]": f["weight"],
                "mu needed, swing": f["friction_ratio_max"],
                "mu needed, impact": f["impact_friction_max"],
                "impulse F_y [N s]": f["impact_normal_min"],
                "lift-off [m/s]": f["liftoff_min"],
                "clearance [mm]": 1000 * f["clearance_min"],
                "peak torque [N m]": f["peak_torque"],
                "spike ratio": float(spike.max()) if len(spike) else float("nan"),
                "verdict": "possible" if self.ok else
                           "fails: " + ", ".join(v.condition for v in self.violations)}

    def summary(self):
        """The report in a few lines: the verdict, each margin, each violation.

        Returns
        -------
        str
            A readable summary.
        """
        f = self.forces
        lim = self.limits
        umax = ("not checked" if self.u_max is None else
                "u_max = " + ", ".join(f"{v:g}" for v in np.atleast_1d(self.u_max)) + " N m")
        head = (f"{self.name or 'walk'}: {self.steps} steps, mu = {self.mu:g}, {umax}, "
                f"clearance >= {1000 * lim['clearance']:g} mm -> "
                + ("physically possible" if self.ok else
                   f"{len(self.violations)} condition(s) violated"))
        lines = [head,
                 f"  normal force   min F_y = {f['normal_force_min']:.1f} N "
                 f"(m g = {f['weight']:.1f} N)",
                 f"  friction       needs mu >= {f['friction_ratio_max']:.3f} in the swing, "
                 f"{f['impact_friction_max']:.3f} at the impacts",
                 f"  impact         smallest impulse F_y = {f['impact_normal_min']:.2f} N s",
                 f"  lift-off       trailing foot rises at >= {f['liftoff_min']:.3f} m/s",
                 f"  clearance      lowest swing foot mid-step {1000 * f['clearance_min']:.1f} mm",
                 "  torque         peak |u| = " +
                 ", ".join(f"{v:.1f}" for v in f["peak_torques"]) + " N m"]
        lines += [f"  VIOLATED {v}" for v in self.violations]
        return "\n".join(lines)

    def __str__(self):
        return self.summary()


def _positive(v, name):
    try:
        f = float(v)
    except (TypeError, ValueError):
        raise SimulationError(f"{name} = {v!r}: must be a positive number") from None
    if not (f > 0 and math.isfinite(f)):
        raise SimulationError(f"{name} = {v!r}: must be a positive, finite number")
    return f


def feasibility(res, mu=0.6, u_max=None, clearance=0.0, normal_min=0.0, liftoff_min=0.0,
                every=1, window=0.02, mid=(0.25, 0.75)):
    """Check that a walk is physically possible for a floor and a set of motors.

    The conditions (each a key of :data:`CONDITIONS`):

    * ``normal force``: the ground pushes the stance foot, F_y > normal_min, at every
      sample -- a pin that pulls is no contact;
    * ``friction``: |F_x| <= mu F_y, the foot does not slide (the friction cone, the
      thesis's (2.64) applied to the swing phase);
    * ``impact normal`` and ``impact friction``: the impulse of each impact
      (2.66)-(2.67) pushes, F_y > 0, and lies in the same cone, |F_x| <= mu F_y (2.64);
    * ``lift-off``: after each impact the trailing foot moves up, faster than
      liftoff_min (else it would stay on the ground and the impact model, with one
      foot landing and the other leaving, is wrong);
    * ``clearance``: the swing foot's lowest point in the middle part ``mid`` of each
      step is at least ``clearance`` above the ground (else it scuffs);
    * ``torque``: no applied torque exceeds its motor's limit, |u_j| <= u_max_j.

    Parameters
    ----------
    res : WalkResult
        The walk.
    mu : float, optional
        The floor's friction coefficient (0.6: rubber on dry concrete is about
        0.6-0.85).
    u_max : float or array_like, optional
        The motors' torque limits [N m], one for all or one per input; None does not
        check the torques.
    clearance : float, optional
        The smallest swing-foot height accepted mid-step [m].
    normal_min : float, optional
        The smallest normal force accepted [N].
    liftoff_min : float, optional
        The smallest vertical take-off velocity of the trailing foot accepted [m/s].
    every, window, mid
        As for :func:`walk_forces`.

    Returns
    -------
    Feasibility
        The margins, the violations (each with its step, time and value) and the
        numbers of :func:`walk_forces`.

    Raises
    ------
    SimulationError
        For a mu that is not a positive number, torque limits that are not positive or
        do not match the inputs, a limit that is not a number, or bad ``every``,
        ``window`` or ``mid``.
    """
    mu = _positive(mu, "mu (the friction coefficient)")
    m = res.walker.outputs.m
    if u_max is not None:
        try:
            um = np.broadcast_to(np.asarray(u_max, float), (m,)).copy()
        except ValueError:
            raise SimulationError(f"u_max = {u_max!r}: give one torque limit, or one per "
                                  f"input ({m})") from None
        if not np.all(um > 0) or not np.all(np.isfinite(um)):
            raise SimulationError(f"u_max = {u_max!r}: torque limits must be positive, "
                                  "finite numbers [N m]")
    else:
        um = None
    lims = {}
    for key, v in (("clearance", clearance), ("normal_min", normal_min),
                   ("liftoff_min", liftoff_min)):
        try:
            lims[key] = float(v)
        except (TypeError, ValueError):
            raise SimulationError(f"{key} = {v!r}: must be a number") from None
        if math.isnan(lims[key]):
            raise SimulationError(f"{key} = {v!r}: must be a number")
    f = walk_forces(res, window=window, mid=mid, every=every)
    nan = float("nan")
    viol, margins = [], {}

    def check(cond, values, limit, fails, steps, times, unit, per, detail="", worst=None):
        """One condition over samples (or steps): margin, and a violation if any."""
        values = np.asarray(values, float)
        if not len(values):
            margins[cond] = nan
            return
        bad = fails(values)
        j = int(worst(values)) if worst is not None else int(np.argmin(values))
        margin = (limit - values[j]) if cond in ("friction", "impact friction", "torque") \
            else (values[j] - limit)
        margins[cond] = float(min(margins.get(cond, np.inf), margin))
        if bad.any():
            viol.append(Violation(cond, float(values[j]), float(limit), unit,
                                  int(steps[j]), float(times[j]), int(bad.sum()),
                                  len(values), per, detail))

    t, st = f["t"], f["step"]
    check("normal force", f["F"][:, 1], lims["normal_min"],
          lambda v: v <= lims["normal_min"], st, t, "N", "samples")
    check("friction", f["friction_ratio"], mu, lambda v: v > mu, st, t, "", "samples",
          worst=np.argmax)
    it, ist = f["impact_t"], f["impact_step"]
    check("impact normal", f["impulses"][:, 1], 0.0, lambda v: v <= 0, ist, it, "N s",
          "steps")
    check("impact friction", f["impact_friction"], mu, lambda v: v > mu, ist, it, "",
          "steps", worst=np.argmax)
    check("lift-off", f["liftoff"], lims["liftoff_min"],
          lambda v: v <= lims["liftoff_min"], ist, it, "m/s", "steps")
    check("clearance", f["clearance"], lims["clearance"],
          lambda v: v < lims["clearance"], f["clearance_step"], f["clearance_t"], "m",
          "steps")
    if um is None:
        margins["torque"] = nan
    else:
        names = list(getattr(res.walker.model, "joint_names", []) or [])
        for j in range(m):
            col = np.abs(res.u[:, j])
            joint = f"u{j + 1}" + (f" ({names[j]})" if j < len(names) else "")
            check("torque", col, um[j], lambda v, lim=um[j]: v > lim, res.step, res.t,
                  "N m", "samples", detail=joint, worst=np.argmax)
        # one torque violation: the joint that passes its limit by the most
        tv = [v for v in viol if v.condition == "torque"]
        if len(tv) > 1:
            keep = max(tv, key=lambda v: v.value - v.limit)
            viol = [v for v in viol if v.condition != "torque" or v is keep]
    return Feasibility(getattr(res.walker, "name", "") or "", mu, um, lims, f, margins,
                       viol, res.n_steps)


def feasibility_table(reports, digits=3):
    """Several :class:`Feasibility` reports side by side, as a Markdown table.

    Parameters
    ----------
    reports : sequence of Feasibility
        The reports, one row each.
    digits : int, optional
        Significant digits of the numbers.

    Returns
    -------
    str
        The table in Markdown (show it with ``IPython.display.Markdown``).

    Raises
    ------
    SimulationError
        For an empty sequence, or an item that is not a Feasibility.
    """
    reports = list(reports)
    if not reports or not all(isinstance(r, Feasibility) for r in reports):
        raise SimulationError("feasibility_table needs one or more Feasibility reports")
    rows = [r.row() for r in reports]
    keys = list(rows[0])

    def fmt(v):
        if isinstance(v, str):
            return v
        if isinstance(v, (int, np.integer)):
            return str(int(v))
        return "n/a" if math.isnan(v) else f"{v:.{digits}g}"
    lines = ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
    lines += ["| " + " | ".join(fmt(r[k]) for k in keys) + " |" for r in rows]
    return "\n".join(lines)
