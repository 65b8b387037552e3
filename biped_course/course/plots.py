"""Figures: stick figures of the robot (more come with the simulator chapters).

Plotting boilerplate lives here, not in notebook cells.
"""
from __future__ import annotations

import numpy as np


def _axes(ax):
    if ax is None:
        import matplotlib.pyplot as plt
        _, ax = plt.subplots(figsize=(5, 5))
    return ax


def stick_figure(model, q, ax=None, origin=(0.0, 0.0), color="C0", label=None,
                 show_com=True, annotate=False, ground=True):
    """Draw the robot of a :class:`NumericModel` at pose ``q``.

    Links are lines between the endpoints p_0..p_n (stance leg solid, swing leg
    dashed, torso thick), the red dot is the centre of gravity (3.3) as in the
    thesis's animation.  Returns the axes.

    Parameters
    ----------
    model : NumericModel
        The compiled model.
    q : array_like, shape (n,)
        The pose [rad], in the model's coordinates.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None makes a new 5 x 5 inch figure.
    origin : tuple of float, optional
        World position (x, y) of the stance foot [m].
    color : str, optional
        Matplotlib colour of the links.
    label : str, optional
        Legend label of the links; when given, the centre of gravity gets a legend
        entry too.
    show_com : bool, optional
        Draw the centre of gravity.
    annotate : bool, optional
        Label the endpoints p_0..p_n.
    ground : bool, optional
        Draw the ground line y = 0 and widen the x limits to 0.5 m beyond the robot.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into (equal aspect, x and y in [m]).
    """
    ax = _axes(ax)
    P = model.positions(q) + np.asarray(origin, float)
    styles = {"stance": dict(ls="-", lw=3), "swing": dict(ls="--", lw=3),
              "torso": dict(ls="-", lw=5)}
    first = True
    for lk_name, (a, b), role in _segments(model):
        ax.plot(P[[a, b], 0], P[[a, b], 1], color=color, solid_capstyle="round",
                label=label if first else None, **styles[role])
        first = False
    ax.plot(P[:, 0], P[:, 1], "o", color="k", ms=4)
    if show_com:
        c = model.cog(q) + np.asarray(origin, float)
        ax.plot(*c, "o", color="red", ms=8, label="centre of gravity" if label else None)
    if annotate:
        for i, (x, y) in enumerate(P):
            ax.annotate(f"$p_{i}$", (x, y), textcoords="offset points", xytext=(5, 5))
    if ground:
        lo, hi = P[:, 0].min() - 0.5, P[:, 0].max() + 0.5
        ax.axhline(0.0, color="0.4", lw=1)
        ax.set_xlim(min(ax.get_xlim()[0], lo), max(ax.get_xlim()[1], hi))
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    return ax


def _segments(model):
    """(name, (base point, tip point), role) of every link, from the chain layout."""
    n, k = model.dof, model.hip
    out = []
    for i, name in enumerate(model.link_names):
        if name == "torso":
            out.append((name, (k, n), "torso"))
        elif i < k:
            out.append((name, (i, i + 1), "stance"))
        else:
            out.append((name, (i, i + 1), "swing"))
    return out


# ---------------------------------------------------------------------------
# walks (thesis 3.4-3.5)
# ---------------------------------------------------------------------------
def _fig(nrows, ncols=1, **kw):
    import matplotlib.pyplot as plt
    return plt.subplots(nrows, ncols, **kw)


def _impacts(ax, times, label=True, color="0.75"):
    """Grey vertical lines at the impact times (the first labelled "impact")."""
    for j, t in enumerate(times):
        ax.axvline(t, color=color, lw=0.8, zorder=0,
                   label="impact" if (label and j == 0) else None)


def walk_signals(res, which=("q", "dq", "M", "y"), axes=None):
    """Time plots of a walk (the GUI's show figs, fig. 3.7-3.8), one panel per signal.

    Signals: q [rad], dq [rad/s], M and u [N m], y [rad] (and dy [rad/s]).  The "M"
    panel also shows the saturated inputs u, dashed.  Grey lines mark impacts.
    Returns the figure.

    Parameters
    ----------
    res : WalkResult
        The walk.
    which : sequence of str, optional
        The signals, one panel each, from "q", "dq", "M", "u", "y" and "dy".
    axes : sequence of matplotlib.axes.Axes, optional
        One axes per signal; None makes a new figure with shared time axes.

    Returns
    -------
    matplotlib.figure.Figure
        The figure of the panels (time t [s]).
    """
    units = {"q": "q [rad]", "dq": "dq [rad/s]", "M": "torque [N m]", "u": "u [N m]",
             "y": "y [rad]", "dy": "dy [rad/s]"}
    if axes is None:
        fig, axes = _fig(len(which), 1, figsize=(8, 2.2 * len(which)), sharex=True)
    axes = np.atleast_1d(axes)
    for ax, w in zip(axes, which):
        data = getattr(res, w)
        for i in range(data.shape[1]):
            ax.plot(res.t, data[:, i], lw=1.2, label=f"{w}{i + 1}" if w != "y"
                    else res.walker.outputs.names[i])
        if w == "M":
            for i in range(res.u.shape[1]):
                ax.plot(res.t, res.u[:, i], "--", lw=1, label=f"u{i + 1} (saturated)")
        _impacts(ax, res.impact_times, label=False, color="0.8")
        ax.set_ylabel(units[w])
        ax.legend(loc="upper right", fontsize=7, ncol=2)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    fig = axes[0].figure
    fig.tight_layout()
    return fig


# -- chapters 5 and 6: poles, the swing foot, RK4's stability, the damping sweep ------
def pole_map(sets, ax=None, title="closed-loop poles"):
    """Poles in the complex plane, one marker style per set (thesis (2.135)-(2.137)).

    Parameters
    ----------
    sets : dict of str to array_like
        Label -> poles [1/s] (real or complex).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None makes a new 6 x 3.5 inch figure.
    title : str, optional
        The axes' title.

    Returns
    -------
    matplotlib.axes.Axes
        The axes (Re s and Im s in [1/s]).
    """
    ax = _axes(ax) if ax is not None else _fig(1, 1, figsize=(6, 3.5))[1]
    styles = [dict(marker="x", ms=11, mew=2, ls="none"),
              dict(marker="o", ms=10, mfc="none", mew=1.5, ls="none"),
              dict(marker="+", ms=13, mew=2, ls="none"),
              dict(marker="s", ms=8, mfc="none", mew=1.5, ls="none")]
    for k, (label, poles) in enumerate(sets.items()):
        p = np.atleast_1d(np.asarray(poles, complex))
        ax.plot(p.real, p.imag, label=label, color=f"C{k}", **styles[k % len(styles)])
    ax.axvline(0, color="0.5", lw=0.8)
    ax.axhline(0, color="0.8", lw=0.6)
    ax.set_xlabel("Re s [1/s]")
    ax.set_ylabel("Im s [1/s]")
    ax.legend(fontsize=8)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    return ax


def swing_foot_height(res, step, ax=None):
    """The swing foot's height during one step of a walk, with its impact marked.

    The guard of the hybrid system is this height crossing zero going down, beyond
    the dead zone (thesis 3.3, (2.75)).

    Parameters
    ----------
    res : WalkResult
        The walk.
    step : int
        The step (0 for the first).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None makes a new 7 x 3 inch figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes (t [s], height [mm]).

    Raises
    ------
    SimulationError
        If the walk has no such step.
    """
    from ..errors import SimulationError
    k = res.step == step
    if not np.any(k):
        raise SimulationError(f"step {step}: the walk has steps 0..{int(res.step.max())}")
    ax = _axes(ax) if ax is not None else _fig(1, 1, figsize=(7, 3))[1]
    w = res.walker
    P = res.points[k]
    sw = w.model.swing_foot_index
    t = res.t[k]
    ax.plot(t, P[:, sw, 1] * 1000, label="swing foot height $y_{end}$")
    dead = P[:, sw, 0] - P[:, 0, 0] <= w.x_dead
    ax.fill_between(t, 0, 1, where=dead, color="C1", alpha=0.15,
                    transform=ax.get_xaxis_transform(),
                    label="crossing ignored: $x_{end} \\leq x_{dead}$")
    if step < len(res.impact_times):
        ax.axvline(res.impact_times[step], color="C3", ls="--", lw=1, label="impact")
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("height [mm]")
    ax.legend(fontsize=8)
    ax.set_title(f"step {step + 1}: the guard $y_{{end}} = 0$ (dead zone "
                 f"$x_{{dead}}$ = {w.x_dead:.3f} m)")
    return ax


def rk4_stability(points=None, ax=None, extent=(-4.0, 1.0, -3.5, 3.5)):
    """RK4's region of absolute stability |R(z)| <= 1 in the complex plane, z = lambda Ts.

    R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24; the region is shaded, explicit Euler's
    disc |1 + z| <= 1 is drawn for comparison, and any given z = lambda Ts marked.

    Parameters
    ----------
    points : dict of str to array_like, optional
        Label -> values of z = lambda Ts to mark.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None makes a new 8 x 4.5 inch figure.
    extent : tuple of float, optional
        (Re min, Re max, Im min, Im max) of the plot.

    Returns
    -------
    matplotlib.axes.Axes
        The axes (Re z and Im z, dimensionless).
    """
    ax = _axes(ax) if ax is not None else _fig(1, 1, figsize=(8, 4.5))[1]
    x0, x1, y0, y1 = extent
    X, Y = np.meshgrid(np.linspace(x0, x1, 401), np.linspace(y0, y1, 401))
    Z = X + 1j * Y
    R = np.abs(1 + Z + Z ** 2 / 2 + Z ** 3 / 6 + Z ** 4 / 24)
    ax.contourf(X, Y, R, levels=[0, 1], colors=["C0"], alpha=0.25)
    ax.contour(X, Y, R, levels=[1], colors=["C0"], linewidths=1.5)
    ax.contour(X, Y, np.abs(1 + Z), levels=[1], colors=["0.4"], linestyles="--",
               linewidths=1)
    ax.plot([], [], color="C0", lw=6, alpha=0.4, label="RK4: $|R(z)| \\leq 1$")
    ax.plot([], [], color="0.4", ls="--", label="explicit Euler: $|1 + z| \\leq 1$")
    for k, (label, z) in enumerate((points or {}).items()):
        z = np.atleast_1d(np.asarray(z, complex))
        ax.plot(z.real, z.imag, "x", ms=9, mew=2, color=f"C{k + 1}", label=label)
    ax.axhline(0, color="0.6", lw=0.6)
    ax.axvline(0, color="0.6", lw=0.6)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("Re z,  z = $\\lambda T_s$")
    ax.set_ylabel("Im z")
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.02, 0.5))
    ax.set_title("where one RK4 step does not amplify a mode")
    return ax


def damping_sweep(sweeps, axes=None):
    """Cost of transport and peak torque against the joint damping b, one line per gait.

    Parameters
    ----------
    sweeps : dict of str to dict
        Gait name -> the result of :func:`biped_course.gait.damping_sweep` (arrays
        ``b``, ``cot`` and ``peak_torque``).
    axes : sequence of two matplotlib.axes.Axes, optional
        Where to draw; None makes a new 9 x 3 inch figure.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (b [N m s/rad]; cost of transport, dimensionless; torque [N m]).
    """
    if axes is None:
        fig, axes = _fig(1, 2, figsize=(9, 3))
    for name, sw in sweeps.items():
        axes[0].plot(sw["b"], sw["cot"], "o-", label=name)
        axes[1].plot(sw["b"], sw["peak_torque"], "o-", label=name)
    axes[0].set(xlabel="b [N m s/rad]", ylabel="cost of transport [-]",
                title="positive motor work per weight and distance")
    axes[1].set(xlabel="b [N m s/rad]", ylabel="peak |u| [N m]", title="peak motor torque")
    for a in axes:
        a.legend(fontsize=8)
        a.grid(alpha=0.3)
    fig = axes[0].figure
    fig.tight_layout()
    return fig


def strobe(res, every=0.05, ax=None, cog=True):
    """The gait strobe (the GUI's Gait): stick figures of the walk at fixed intervals.

    Stick figures every ``every`` seconds, and the centre-of-gravity trajectory;
    the title gives the number of steps and the speed.  Returns the axes.

    Parameters
    ----------
    res : WalkResult
        The walk.
    every : float, optional
        Time between two stick figures [s].
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None makes a new 10 x 3 inch figure.
    cog : bool, optional
        Draw the centre-of-gravity trajectory.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into (equal aspect, x and y in [m]).
    """
    ax = _axes(ax) if ax is not None else _fig(1, 1, figsize=(10, 3))[1]
    P = res.points
    d = np.diff(res.t)
    # the sampling period: the typical positive time step (an impact falls between two
    # samples, so the smallest positive step can be far shorter)
    dt = float(np.median(d[d > 0])) if np.any(d > 0) else 1.0
    step = max(1, int(round(every / dt)))
    from matplotlib.collections import LineCollection
    segs = _segments(res.walker.model)
    frames = P[::step]
    for role, color in (("stance", "C0"), ("swing", "C1"), ("torso", "C2")):
        ends = [(a, b) for _, (a, b), r in segs if r == role]
        if ends:                   # one collection a role: a thousand sticks draw at once
            lines = np.concatenate([frames[:, [a, b], :] for a, b in ends])
            ax.add_collection(LineCollection(lines, colors=color, linewidths=1, alpha=0.6))
    ax.update_datalim(frames.reshape(-1, 2))
    ax.autoscale_view()
    if cog:
        c = res.cog
        ax.plot(c[:, 0], c[:, 1], color="red", lw=1.5, label="centre of gravity")
    ax.axhline(0, color="0.3", lw=1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.plot([], [], color="C0", label="stance leg")
    ax.plot([], [], color="C1", label="swing leg")
    ax.plot([], [], color="C2", label="torso")
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(f"{res.n_steps} steps, {res.speed:.2f} m/s")
    return ax


# ---------------------------------------------------------------------------
# is the gait physically possible? (chapter 10, :mod:`biped_course.sim.analysis`)
# ---------------------------------------------------------------------------
def _forces_of(report_or_forces):
    """(forces dict, mu or None, name, clearance limit or None) of a Feasibility
    report or of a :func:`~biped_course.sim.analysis.walk_forces` dict."""
    f = getattr(report_or_forces, "forces", None)
    if f is not None:
        r = report_or_forces
        return f, r.mu, r.name, r.limits.get("clearance")
    if isinstance(report_or_forces, dict) and "F" in report_or_forces:
        return report_or_forces, None, "", None
    from ..errors import SimulationError
    raise SimulationError("give a Feasibility report (analysis.feasibility) or the dict "
                          "of analysis.walk_forces")


def ground_reaction(report_or_forces, mu=None, axes=None):
    """The stance foot's ground reaction along a walk, against the friction cone.

    Top: F_x and F_y [N], with the weight m g for scale (F_y must stay positive: the
    ground can push, never pull).  Bottom: the friction the foot needs, |F_x/F_y|,
    with the impact impulses' ratio at each impact (2.64), against the friction
    coefficient mu.  Grey lines mark the impacts.  Returns the figure.

    Parameters
    ----------
    report_or_forces : Feasibility or dict
        A report of :func:`biped_course.sim.analysis.feasibility`, or the dict of
        :func:`biped_course.sim.analysis.walk_forces`.
    mu : float, optional
        The friction coefficient to draw; default the report's (none for a dict).
    axes : sequence of two matplotlib.axes.Axes, optional
        Axes to draw into; None makes a new figure.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (time t [s]).

    Raises
    ------
    SimulationError
        If ``report_or_forces`` is neither a report nor a walk_forces dict.
    """
    f, mu0, name, _ = _forces_of(report_or_forces)
    mu = mu0 if mu is None else mu
    if axes is None:
        fig, axes = _fig(2, 1, figsize=(9, 5), sharex=True)
    ax1, ax2 = axes
    t, F = f["t"], f["F"]
    ax1.plot(t, F[:, 1], color="C0", lw=1.3, label="$F_y$ (normal)")
    ax1.plot(t, F[:, 0], color="C1", lw=1.3, label="$F_x$ (tangential)")
    ax1.axhline(f["weight"], color="0.3", ls="--", lw=1, label="weight $m g$")
    ax1.axhline(0, color="k", lw=0.6)
    _impacts(ax1, f["impact_t"])
    ax1.set_ylabel("force on the stance foot [N]")
    lo, hi = ax1.get_ylim()
    ax1.set_ylim(lo, hi + 0.3 * (hi - lo))             # room for the legend
    ax1.legend(loc="upper right", fontsize=8, ncol=4)
    ax1.grid(alpha=0.3)
    ratio = np.where(np.isfinite(f["friction_ratio"]), f["friction_ratio"], np.nan)
    ax2.plot(t, ratio, color="C0", lw=1.3, label="$|F_x/F_y|$, swing phase")
    if len(f["impact_t"]):
        ax2.plot(f["impact_t"], f["impact_friction"], "v", color="C3", ms=7,
                 label="$|F_x/F_y|$ of the impact impulse")
    if mu is not None:
        ax2.axhline(mu, color="C3", ls="--", lw=1.2, label=f"friction limit $\\mu$ = {mu:g}")
    _impacts(ax2, f["impact_t"], label=False)
    top = np.nanmax(np.r_[ratio, f["impact_friction"], mu or 0, 0.05])
    ax2.set_ylim(0, 1.5 * top)                         # room for the legend
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("friction needed [-]")
    ax2.legend(loc="upper right", fontsize=8, ncol=3)
    ax2.grid(alpha=0.3)
    ax1.set_title(f"{name + ': ' if name else ''}ground reaction on the stance foot")
    fig = ax1.figure
    fig.tight_layout()
    return fig


def clearance(report_or_forces, limit=None, ax=None):
    """The swing foot's height along a walk, and its lowest point mid-step.

    The height [mm] at every sample, a marker at the lowest point of the middle part
    of each step (where :func:`biped_course.sim.analysis.walk_forces` measures the
    clearance), the ground and the required clearance.  Grey lines mark the impacts.
    Returns the axes.

    Parameters
    ----------
    report_or_forces : Feasibility or dict
        A report of :func:`biped_course.sim.analysis.feasibility`, or the dict of
        :func:`biped_course.sim.analysis.walk_forces`.
    limit : float, optional
        The required clearance [m]; default the report's (none for a dict).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None makes a new 9 x 3 inch figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes (t [s], height [mm]).

    Raises
    ------
    SimulationError
        If ``report_or_forces`` is neither a report nor a walk_forces dict.
    """
    f, _, name, lim0 = _forces_of(report_or_forces)
    limit = lim0 if limit is None else limit
    new = ax is None
    ax = ax if ax is not None else _fig(1, 1, figsize=(9, 3.2))[1]
    ax.plot(f["t"], 1000 * f["foot_height"], color="C1", lw=1.3, label="swing foot height")
    if len(f["clearance"]):
        ax.plot(f["clearance_t"], 1000 * f["clearance"], "o", color="C3", ms=5,
                label="lowest point mid-step")
    ax.axhline(0, color="k", lw=1, label="ground")
    if limit is not None:
        ax.axhline(1000 * limit, color="C3", ls="--", lw=1,
                   label=f"required clearance {1000 * limit:g} mm")
    _impacts(ax, f["impact_t"])
    ax.set_xlabel("t [s]")
    ax.set_ylabel("swing foot height [mm]")
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi + 0.45 * (hi - lo))             # room for the legend
    ax.legend(loc="upper right", fontsize=8, ncol=3)
    ax.grid(alpha=0.3)
    low = f["clearance_min"]
    ax.set_title(f"{name + ': ' if name else ''}swing foot clearance "
                 f"(lowest mid-step {1000 * low:.1f} mm)")
    if new:
        ax.figure.tight_layout()
    return ax


def friction_cone(report_or_forces, mu=None, ax=None):
    """The stance foot's force in the (F_x, F_y) plane, inside the friction cone.

    The force along the walk traces a curve; the cone |F_x| <= mu F_y (2.64) is the
    wedge the ground can provide, its half-angle arctan(mu).  The impulses of the
    impacts (2.66)-(2.67) are drawn as rays from the origin in their direction
    (their size is in N s, not N).  A point outside the wedge slips; one below
    F_y = 0 would need a ground that pulls.  Returns the axes.

    Parameters
    ----------
    report_or_forces : Feasibility or dict
        A report of :func:`biped_course.sim.analysis.feasibility`, or the dict of
        :func:`biped_course.sim.analysis.walk_forces`.
    mu : float, optional
        The friction coefficient of the cone; default the report's (0.6 for a dict).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None makes a new 6 x 4.5 inch figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes (F_x and F_y [N], equal aspect).

    Raises
    ------
    SimulationError
        If ``report_or_forces`` is neither a report nor a walk_forces dict.
    """
    f, mu0, name, _ = _forces_of(report_or_forces)
    mu = (0.6 if mu0 is None else mu0) if mu is None else mu
    new = ax is None
    ax = ax if ax is not None else _fig(1, 1, figsize=(6, 4.5))[1]
    F = f["F"]
    top = 1.15 * max(float(F[:, 1].max()) if len(F) else 0.0, f["weight"])
    ax.fill([0, -mu * top, mu * top], [0, top, top], color="C2", alpha=0.12,
            label=f"friction cone, $\\mu$ = {mu:g}")
    ax.plot([0, -mu * top], [0, top], color="C2", lw=1)
    ax.plot([0, mu * top], [0, top], color="C2", lw=1)
    ax.plot(F[:, 0], F[:, 1], color="C0", lw=1.2, label="stance foot force along the walk")
    for j, (Fx, Fy) in enumerate(f["impulses"]):
        d = np.array([Fx, Fy]) / max(np.hypot(Fx, Fy), 1e-12) * 0.9 * top
        ax.plot([0, d[0]], [0, d[1]], color="C3", ls=":", lw=1.5,
                label="direction of the impact impulses" if j == 0 else None)
    ax.axhline(0, color="k", lw=0.8)
    ax.axvline(0, color="0.6", lw=0.6)
    ax.set_xlim(-1.1 * mu * top, 1.1 * mu * top)
    ax.set_ylim(-0.05 * top, top * 1.25)
    ax.set_aspect("equal")
    ax.set_xlabel("$F_x$ [N]")
    ax.set_ylabel("$F_y$ [N]")
    ax.legend(loc="upper center", fontsize=8, ncol=1)
    ax.set_title(f"{name + ': ' if name else ''}force on the stance foot and the cone")
    if new:
        ax.figure.tight_layout()
    return ax


def feasibility_overview(reports, axes=None):
    """Several gaits' demands side by side: friction, torque and clearance.

    Three panels, one bar group per report: the friction coefficient needed in the
    swing phases and at the impacts against each report's mu; the peak torque against
    its motor limit (when one was given); the lowest swing-foot height mid-step
    against the required clearance.  A bar past its line is a violated condition.
    Returns the figure.

    Parameters
    ----------
    reports : sequence of Feasibility
        Reports of :func:`biped_course.sim.analysis.feasibility`.
    axes : sequence of three matplotlib.axes.Axes, optional
        Axes to draw into; None makes a new figure.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    SimulationError
        For an empty sequence, or an item that is not a report.
    """
    reports = list(reports)
    if not reports or not all(hasattr(r, "forces") and hasattr(r, "mu") for r in reports):
        from ..errors import SimulationError
        raise SimulationError("feasibility_overview needs one or more Feasibility reports")
    if axes is None:
        fig, axes = _fig(1, 3, figsize=(12, 3.6))
    ax1, ax2, ax3 = axes
    names = [r.name or f"walk {i + 1}" for i, r in enumerate(reports)]
    x = np.arange(len(reports))
    swing = [r.forces["friction_ratio_max"] for r in reports]
    impact = [r.forces["impact_friction_max"] for r in reports]
    ax1.bar(x - 0.2, swing, 0.4, color="C0", label="swing phase")
    ax1.bar(x + 0.2, impact, 0.4, color="C1", label="impact")
    for i, r in enumerate(reports):
        ax1.plot([i - 0.45, i + 0.45], [r.mu, r.mu], color="C3", ls="--", lw=1.5,
                 label=r"friction limit $\mu$" if i == 0 else None)
    ax1.set_ylabel(r"friction needed $|F_x/F_y|$ [-]")
    ax1.set_title("friction")
    peak = [r.forces["peak_torque"] for r in reports]
    ax2.bar(x, peak, 0.6, color="C2", label="peak $|u|$")
    for i, r in enumerate(reports):
        if r.u_max is not None:
            lim = float(np.max(r.u_max))
            ax2.plot([i - 0.4, i + 0.4], [lim, lim], color="C3", ls="--", lw=1.5,
                     label="motor limit" if i == 0 else None)
    ax2.set_ylabel("peak torque [N m]")
    ax2.set_title("motor torque")
    clear = [1000 * r.forces["clearance_min"] for r in reports]
    ax3.bar(x, clear, 0.6, color="C4", label="lowest swing foot mid-step")
    for i, r in enumerate(reports):
        lim = 1000 * r.limits["clearance"]
        ax3.plot([i - 0.4, i + 0.4], [lim, lim], color="C3", ls="--", lw=1.5,
                 label="required clearance" if i == 0 else None)
    ax3.axhline(0, color="k", lw=0.8)
    ax3.set_ylabel("clearance [mm]")
    ax3.set_title("swing foot clearance")
    for ax in axes:
        ax.set_xticks(x)
        ax.set_xticklabels(names, rotation=30, ha="right", fontsize=8)
        ax.legend(loc="lower right", fontsize=7)
        ax.grid(alpha=0.3, axis="y")
    fig = ax1.figure
    fig.tight_layout()
    return fig


def animate(res, drop=10, interval=None, ax=None):
    """A FuncAnimation of the walk, every ``drop``-th sample (the GUI's Drop).

    Show it with ``IPython.display.HTML(anim.to_jshtml())``.  Each frame draws the
    links, the centre of gravity and its trail so far; the figure is closed so that
    it is not shown a second time as a still image.

    Parameters
    ----------
    res : WalkResult
        The walk.
    drop : int, optional
        Animate every ``drop``-th sample.
    interval : float, optional
        Delay between frames [ms]; None plays the walk in real time (at least
        10 ms per frame).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None makes a new 8 x 3 inch figure.

    Returns
    -------
    matplotlib.animation.FuncAnimation
        The animation.
    """
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation
    P = res.points
    c = res.cog
    idx = np.arange(0, len(res.t), max(1, int(drop)))
    if ax is None:
        fig, ax = plt.subplots(figsize=(8, 3))
    else:
        fig = ax.figure
    segs = _segments(res.walker.model)
    colors = {"stance": "C0", "swing": "C1", "torso": "C2"}
    lines = [ax.plot([], [], color=colors[role], lw=3)[0] for _, _, role in segs]
    dot, = ax.plot([], [], "o", color="red", ms=7)
    trail, = ax.plot([], [], color="red", lw=1)
    ax.axhline(0, color="0.3", lw=1)
    ax.set_xlim(P[:, :, 0].min() - 0.3, P[:, :, 0].max() + 0.3)
    ax.set_ylim(min(-0.1, P[:, :, 1].min()), P[:, :, 1].max() + 0.2)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    title = ax.set_title("")

    def update(j):
        k = idx[j]
        for ln, (_, (a, b), _) in zip(lines, segs):
            ln.set_data(P[k, [a, b], 0], P[k, [a, b], 1])
        dot.set_data([c[k, 0]], [c[k, 1]])
        trail.set_data(c[:k + 1, 0], c[:k + 1, 1])
        title.set_text(f"t = {res.t[k]:.2f} s, step {res.step[k] + 1}")
        return lines + [dot, trail, title]
    dt = (res.t[1] - res.t[0]) if len(res.t) > 1 else 0.001
    interval = interval or max(10, 1000 * dt * drop)
    anim = FuncAnimation(fig, update, frames=len(idx), interval=interval, blit=False)
    plt.close(fig)
    return anim


def state_cut(res, i, ax=None):
    """State-space cut (fig. 3.10, 3.12, 3.14): q_i against dq_i over the walk.

    The post-impact points are marked, and the line is broken at every impact (the
    jump there is the relabelling, not a motion).  Returns the axes.

    Parameters
    ----------
    res : WalkResult
        The walk.
    i : int
        Index of the coordinate, from 0 (plotted as q_(i+1)).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None makes a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into (q_i [rad] against dq_i [rad/s]).
    """
    ax = ax if ax is not None else _fig(1, 1, figsize=(5, 4))[1]
    starts = np.r_[0, np.flatnonzero(np.diff(res.step)) + 1]
    # break the line at impacts: the jump is the relabelling, not a motion
    x = np.insert(res.q[:, i], starts[1:], np.nan)
    v = np.insert(res.dq[:, i], starts[1:], np.nan)
    ax.plot(x, v, lw=1, label="trajectory")
    ax.plot(res.q[starts, i], res.dq[starts, i], "o", ms=4, color="C3", label="after impact")
    ax.set_xlabel(f"q{i + 1} [rad]")
    ax.set_ylabel(f"dq{i + 1} [rad/s]")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return ax


def poincare_map(values, ax=None, label="q", unit=None):
    """The thesis's Poincare maps (fig. 3.11, 3.13, 3.15): (q_i)_k against (q_i)_(k+1).

    The iterates are drawn with the diagonal; a fixed point sits on the diagonal.

    Parameters
    ----------
    values : array_like, shape (K,)
        One coordinate at successive crossings of the section, for example q_i [rad]
        just after each impact.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None makes a new figure.
    label : str, optional
        Name of the coordinate in the axis labels.
    unit : str, optional
        Its unit, added to the axis labels in brackets (e.g. "rad").

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.
    """
    ax = ax if ax is not None else _fig(1, 1, figsize=(4.5, 4.5))[1]
    v = np.asarray(values, float)
    ax.plot(v[:-1], v[1:], "o-", ms=4, lw=0.8, label="iterates")
    lo, hi = v.min(), v.max()
    pad = 0.1 * (hi - lo + 1e-9)
    ax.plot([lo - pad, hi + pad], [lo - pad, hi + pad], "k--", lw=1, label="diagonal")
    u = f" [{unit}]" if unit else ""
    ax.set_xlabel(f"({label})$_k${u}")
    ax.set_ylabel(f"({label})$_{{k+1}}${u}")
    ax.legend(fontsize=8)
    ax.set_aspect("equal")
    return ax


def cobweb(P, x0, steps=12, lim=None, ax=None, label=r"\omega", unit="rad/s",
           fixed_point=None, n_grid=400, title="cobweb diagram of the return map"):
    """Cobweb diagram of a one-dimensional return map x_(k+1) = P(x_k).

    Draws the map, the diagonal x_(k+1) = x_k and, from every start, the staircase of
    iterates: up (or down) to the map, across to the diagonal, and again.  A fixed
    point is where the map crosses the diagonal; the staircase closes in on it when
    |P'| < 1 there.  Where ``P`` returns NaN (no next step, e.g. the walker does not
    get over the top) the region is shaded.

    Parameters
    ----------
    P : callable
        The map, vectorized: ``P(ndarray) -> ndarray`` (NaN where undefined).
    x0 : float or sequence of float
        Start(s) of the iterates, in ``unit``.
    steps : int, optional
        Most iterates drawn from each start (fewer when the map becomes undefined).
    lim : tuple of float, optional
        (lo, hi) of both axes; None takes 0 to 1.25 times the largest start or fixed
        point.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None makes a new 5 x 5 inch figure.
    label : str, optional
        The variable's name, LaTeX without dollars (subscripts k and k+1 are added).
    unit : str, optional
        Its unit, for the axis labels.
    fixed_point : float, optional
        A fixed point to mark.
    n_grid : int, optional
        Points at which the map's curve is drawn.
    title : str, optional
        The axes' title.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into (x_k [unit] against x_(k+1) [unit]).
    """
    ax = ax if ax is not None else _fig(1, 1, figsize=(5, 5))[1]
    starts = np.atleast_1d(np.asarray(x0, float))
    if lim is None:
        top = max(starts.max(), fixed_point if fixed_point is not None else 0.0)
        lim = (0.0, 1.25 * top if top > 0 else 1.0)
    grid = np.linspace(lim[0], lim[1], n_grid)
    y = np.asarray(P(grid), float)
    ax.plot(grid, y, color="C0", lw=2, label=f"return map ${label}_{{k+1}} = P({label}_k)$")
    ax.plot(lim, lim, "k--", lw=1, label=f"diagonal ${label}_{{k+1}} = {label}_k$")
    bad = ~np.isfinite(y)
    if bad.any():
        # shade each run of undefined grid points
        edges = np.flatnonzero(np.diff(np.r_[0, bad.astype(int), 0]))
        for j, (a, b) in enumerate(zip(edges[::2], edges[1::2])):
            ax.axvspan(grid[a], grid[b - 1], color="0.85", zorder=0,
                       label="no next step" if j == 0 else None)
    for i, x in enumerate(starts):
        px, py = [x], [x]
        for _ in range(int(steps)):
            xn = float(np.asarray(P(np.array([x])), float)[0])
            if not np.isfinite(xn):
                break
            px += [x, xn]
            py += [xn, xn]
            x = xn
        ax.plot(px, py, "-", color=f"C{i + 1}", lw=1, marker="o", ms=2.5,
                label=f"iterates from ${label}_0$ = {starts[i]:.3g} {unit}")
    if fixed_point is not None:
        ax.plot([fixed_point], [fixed_point], "*", color="k", ms=12, zorder=5,
                label=f"fixed point {fixed_point:.4g} {unit}")
    ax.set_xlim(*lim)
    ax.set_ylim(*lim)
    ax.set_aspect("equal")
    ax.set_xlabel(f"${label}_k$ [{unit}]")
    ax.set_ylabel(f"${label}_{{k+1}}$ [{unit}]")
    ax.set_title(title)
    ax.legend(fontsize=7, loc="upper left")
    return ax


def eigenvalues(ev, ax=None, title=None, label="return-map eigenvalues"):
    """Eigenvalues in the complex plane with the unit circle: the stability picture.

    A period-one gait is stable when every eigenvalue of its return map on the section
    lies inside the unit circle.  The default title says whether they do.

    Parameters
    ----------
    ev : array_like of complex, or dict
        The eigenvalues; or {legend label: eigenvalues} to draw several sets.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None makes a new 4 x 4 inch figure.
    title : str, optional
        The title; None gives "stable: all inside the unit circle" or
        "unstable: ... outside", with the spectral radius.
    label : str, optional
        Legend label when ``ev`` is a single set.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into (Re lambda against Im lambda, dimensionless).
    """
    ax = ax if ax is not None else _fig(1, 1, figsize=(4, 4))[1]
    sets = ev if isinstance(ev, dict) else {label: ev}
    t = np.linspace(0, 2 * np.pi, 200)
    ax.plot(np.cos(t), np.sin(t), "k-", lw=0.8, label="unit circle")
    ax.axhline(0, color="0.8", lw=0.6, zorder=0)
    ax.axvline(0, color="0.8", lw=0.6, zorder=0)
    radius = 0.0
    markers = "xo+sd^"
    for i, (name, vals) in enumerate(sets.items()):
        v = np.atleast_1d(np.asarray(vals, complex))
        radius = max(radius, float(np.abs(v).max()) if v.size else 0.0)
        ax.plot(v.real, v.imag, markers[i % len(markers)], ms=9, mew=2, color=f"C{i}",
                fillstyle="none", label=name)
    if title is None:
        title = (f"stable: all inside the unit circle (max |λ| = {radius:.3g})" if radius < 1
                 else f"unstable: max |λ| = {radius:.3g} outside the unit circle")
    r = max(1.2, 1.1 * radius)
    ax.set_xlim(-r, r)
    ax.set_ylim(-r, r)
    ax.set_aspect("equal")
    ax.set_xlabel("Re λ [-]")
    ax.set_ylabel("Im λ [-]")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="lower left")
    return ax


def basin_map(B, rows, cols, centre=None, xlabel="", ylabel="", ax=None,
              title="basin of attraction"):
    """A basin of attraction (:func:`biped_course.sim.poincare.basin`) as a coloured grid.

    Green cells return to the gait, red ones do not (a fall, or another motion).

    Parameters
    ----------
    B : array_like of bool, shape (len(rows), len(cols))
        True where the walker started there returned to the fixed point.
    rows, cols : array_like
        The coordinate values of the grid's rows (vertical axis) and columns
        (horizontal axis), in the units of ``ylabel`` and ``xlabel``.
    centre : tuple of float, optional
        (col value, row value) of the fixed point, marked with a star.
    xlabel, ylabel : str, optional
        Axis labels, with units.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None makes a new 5 x 4 inch figure.
    title : str, optional
        The axes' title.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.
    """
    from matplotlib.patches import Patch
    ax = ax if ax is not None else _fig(1, 1, figsize=(5, 4))[1]
    ax.pcolormesh(np.asarray(cols, float), np.asarray(rows, float),
                  np.asarray(B, float), shading="nearest", cmap="RdYlGn", vmin=0, vmax=1)
    handles = [Patch(color="#1a9850", label="returns to the gait"),
               Patch(color="#d73027", label="does not return")]
    if centre is not None:
        handles += ax.plot(*centre, "k*", ms=12, label="fixed point")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(handles=handles, fontsize=8, loc="upper right")
    return ax


def rimless_wheel(alpha, gamma, theta=None, l=1.0, ax=None):
    """Diagram of the rimless wheel on its slope (:mod:`biped_course.sim.rimless`).

    Draws the slope, the spokes, the hub mass, the vertical and the slope normal at
    the stance contact, and marks the stance angle theta (from the vertical), the
    angle 2 alpha between two spokes and the slope gamma.  By default the wheel is
    drawn at the instant of a collision, theta = gamma + alpha, when the next spoke
    touches the slope.

    Parameters
    ----------
    alpha : float
        Half the angle between neighbouring spokes [rad].
    gamma : float
        Slope [rad].
    theta : float, optional
        Stance-spoke angle from the vertical, positive downhill [rad]; None draws
        theta = gamma + alpha.
    l : float, optional
        Spoke length [m].
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None makes a new 6 x 4.5 inch figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into (x, y in [m], the stance contact at the origin).
    """
    from matplotlib.patches import Arc
    ax = ax if ax is not None else _fig(1, 1, figsize=(6, 4.5))[1]
    th = gamma + alpha if theta is None else theta
    n = max(3, int(round(np.pi / alpha)))
    hub = l * np.array([np.sin(th), np.cos(th)])
    down = np.array([np.cos(gamma), -np.sin(gamma)])          # down the slope
    s = np.linspace(-1.0 * l, 2.8 * l, 2)
    ax.plot(s * down[0], s * down[1], color="0.3", lw=2, label="slope")
    for k in range(n):
        phi = th + 2 * alpha * k
        tip = hub - l * np.array([np.sin(phi), np.cos(phi)])
        role = {0: ("C0", 3, "stance spoke"), n - 1: ("C1", 3, "next spoke")}.get(k, ("0.55", 1.5, None))
        ax.plot([hub[0], tip[0]], [hub[1], tip[1]], color=role[0], lw=role[1], label=role[2])
    ax.plot(*hub, "o", color="red", ms=12, label="hub, mass m")
    ax.plot([0, 0], [0, 2.0 * l], "k:", lw=1)
    ax.text(-0.05 * l, 2.02 * l, "vertical", fontsize=8, ha="right")
    nrm = np.array([np.sin(gamma), np.cos(gamma)])
    ax.plot([0, 2.0 * l * nrm[0]], [0, 2.0 * l * nrm[1]], "--", color="0.5", lw=1)
    ax.text(2.0 * l * nrm[0] + 0.05 * l, 2.0 * l * nrm[1], "slope normal", fontsize=8)
    new = 2 * l * np.sin(alpha) * down if theta is None else None
    if new is not None:
        ax.plot(*new, "v", color="C1", ms=7)
        ax.annotate("new contact", new, xytext=(new[0] + 0.25 * l, new[1] - 0.35 * l),
                    fontsize=8, arrowprops=dict(arrowstyle="->", lw=0.8))
    ax.plot(0, 0, "v", color="C0", ms=7)
    deg = np.rad2deg
    ax.add_patch(Arc((0, 0), 0.7 * l, 0.7 * l, theta1=90 - deg(th), theta2=90, color="C0"))
    ax.text(0.38 * l * np.sin(th / 2), 0.4 * l * np.cos(th / 2), r"$\theta$", color="C0")
    a0 = 270 - deg(th)
    ax.add_patch(Arc(hub, 0.5 * l, 0.5 * l, theta1=a0, theta2=a0 + deg(2 * alpha), color="C1"))
    mid = np.deg2rad(a0 + deg(alpha))
    ax.text(hub[0] + 0.33 * l * np.cos(mid) + 0.03 * l, hub[1] + 0.33 * l * np.sin(mid),
            r"$2\alpha$", color="C1")
    p = 1.6 * l * down
    ax.plot([p[0], p[0] + 1.2 * l], [p[1], p[1]], color="0.3", lw=0.8)
    ax.add_patch(Arc(p, 2.0 * l, 2.0 * l, theta1=-deg(gamma), theta2=0, color="0.3"))
    ax.text(p[0] + 1.03 * l, p[1] - 0.06 * l, r"$\gamma$", va="center")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"rimless wheel: {n} spokes, α = {alpha:.3g} rad, γ = {gamma:.3g} rad, "
                 f"θ = {th:.3g} rad", fontsize=9)
    ax.legend(fontsize=7, loc="upper right")
    return ax


def phase_portrait(k, trajectory=None, ax=None, lim=None):
    """Phase portrait of one closed-loop output (fig. 3.16).

    The output obeys z' = z_dot, z_dot' = -k1 z - k2 z_dot; the plot shows the
    vector field, isoclines (lines of equal slope) and a trajectory (y, dy) if
    given.

    Parameters
    ----------
    k : sequence of float
        The feedback gains (k1, k2) on z and z_dot.
    trajectory : tuple of array_like, optional
        A trajectory (y [rad], dy [rad/s]) to draw.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None makes a new figure.
    lim : tuple of float, optional
        Half-widths (z [rad], dz/dt [rad/s]) of the plotted region; None takes 1.2
        times the trajectory's largest values, or (1, 1) without a trajectory.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.
    """
    ax = ax if ax is not None else _fig(1, 1, figsize=(5, 4))[1]
    k1, k2 = k
    if lim is None:
        if trajectory is not None:
            y, dy = trajectory
            lim = (1.2 * max(np.abs(y).max(), 1e-3), 1.2 * max(np.abs(dy).max(), 1e-3))
        else:
            lim = (1.0, 1.0)
    Z, V = np.meshgrid(np.linspace(-lim[0], lim[0], 17), np.linspace(-lim[1], lim[1], 17))
    U, W = V, -k1 * Z - k2 * V
    N = np.hypot(U / lim[0], W / lim[1]) + 1e-12
    ax.quiver(Z, V, U / N, W / N, color="0.5", angles="xy", label="vector field")
    zz = np.linspace(-lim[0], lim[0], 2)
    first = True
    for slope in (-4, -2, -1, 0, 1, 2, 4):
        s = slope * lim[1] / lim[0]
        if abs(s + k2) > 1e-9:
            ax.plot(zz, -k1 * zz / (s + k2), color="C2", lw=0.8, alpha=0.7,
                    label="isoclines" if first else None)
            first = False
    if trajectory is not None:
        ax.plot(*trajectory, color="C0", lw=1.2, label="trajectory")
    ax.set_xlim(-lim[0], lim[0])
    ax.set_ylim(-lim[1], lim[1])
    ax.set_xlabel("z [rad]")
    ax.set_ylabel("dz/dt [rad/s]")
    ax.legend(fontsize=8, loc="upper right")
    return ax


# ---------------------------------------------------------------------------
# zero dynamics and virtual constraints (chapter 8)
# ---------------------------------------------------------------------------
def phase_plane(f, xlim, ylim, trajectories=None, ax=None, labels=("x", "dx/dt"),
                title=None, density=1.0):
    """Phase plane of a second-order system x'' = f(x, x'), as a stream plot.

    Used for the zero dynamics of the thesis's outputs (2.113), a 2-D system in the
    free coordinate and its rate.

    Parameters
    ----------
    f : callable
        ``f(x, v)`` -> the acceleration x'' (vectorized over numpy arrays).
    xlim, ylim : tuple of float
        The plotted ranges of x and of its rate v = x'.
    trajectories : dict, optional
        Label -> (x, v) arrays to draw over the stream lines, for example
        separatrices or a simulated motion.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None makes a new figure.
    labels : tuple of str, optional
        Axis labels (with units) of x and v.
    title : str, optional
        The title.
    density : float, optional
        Density of the stream lines.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.
    """
    ax = ax if ax is not None else _fig(1, 1, figsize=(6, 4))[1]
    X, V = np.meshgrid(np.linspace(*xlim, 41), np.linspace(*ylim, 41))
    A = np.asarray(f(X, V), float) * np.ones_like(X)
    ax.streamplot(X, V, V, A, color="0.65", density=density, linewidth=0.8, arrowsize=0.8)
    ax.plot([], [], color="0.65", lw=0.8, label="flow of the zero dynamics")
    for k, (name, (x, v)) in enumerate((trajectories or {}).items()):
        ax.plot(x, v, color=f"C{k}", lw=1.8, label=name)
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_xlabel(labels[0])
    ax.set_ylabel(labels[1])
    ax.legend(fontsize=8, loc="upper left")
    if title:
        ax.set_title(title)
    ax.grid(alpha=0.3)
    return ax


def _leg_angle(hip, foot):
    """Angle of hip -> foot from the downward vertical, positive with the foot ahead."""
    d = foot - hip
    return np.arctan2(d[:, 0], -d[:, 1])


def swing_leg(results, labels, t_max=None, axes=None):
    """Why constant references cannot swing the leg: swing-foot height and leg angles.

    For each walk, over time: the swing foot's height; each leg's angle at the hip
    from the downward vertical, positive with its foot ahead of the hip (swing leg
    solid, stance leg dashed); and the angle between the legs (swing minus stance).
    A step needs the swing leg to sweep from behind the hip to ahead of it with the
    foot above the ground; errata 5 and 9.  Lines break at impacts (the legs swap).

    Parameters
    ----------
    results : sequence of WalkResult
        The walks.
    labels : sequence of str
        One legend label per walk.
    t_max : float, optional
        Plot up to this time [s]; None for the whole of each walk.
    axes : sequence of three matplotlib.axes.Axes, optional
        Axes for the height, the leg angles and the inter-leg angle; None makes a new
        figure.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (time t [s] on every panel).

    Raises
    ------
    ValueError
        If ``results`` and ``labels`` differ in length.
    """
    if len(results) != len(labels):
        raise ValueError(f"{len(results)} walks but {len(labels)} labels")
    if axes is None:
        fig, axes = _fig(3, 1, figsize=(8, 7.5), sharex=True)
    ax_h, ax_l, ax_a = axes
    for k, (res, name) in enumerate(zip(results, labels)):
        m = res.walker.model
        P = res.points
        n = len(res.t) if t_max is None else int(np.sum(res.t <= t_max))
        hip, foot, stance = P[:n, m.hip], P[:n, m.swing_foot_index], P[:n, 0]
        b_sw = np.degrees(_leg_angle(hip, foot))
        b_st = np.degrees(_leg_angle(hip, stance))
        cut = np.flatnonzero(np.diff(res.step[:n])) + 1

        def broken(v):
            return np.insert(v, cut, np.nan)
        t, col = broken(res.t[:n]), f"C{k}"
        ax_h.plot(t, broken(1000 * foot[:, 1]), color=col, lw=1.4, label=name)
        ax_l.plot(t, broken(b_sw), color=col, lw=1.4)
        ax_l.plot(t, broken(b_st), color=col, lw=1, ls="--")
        ax_a.plot(t, broken(b_sw - b_st), color=col, lw=1.4, label=name)
    ax_h.set_ylabel("swing foot height [mm]")
    ax_h.set_title("constant references against virtual constraints: does the leg swing?")
    ax_l.set_ylabel("leg angle from vertical\n[deg], foot ahead > 0")
    ax_a.set_ylabel("inter-leg angle [deg]\n(swing minus stance)")
    ax_a.set_xlabel("t [s]")
    ax_l.plot([], [], color="k", lw=1.4, label="swing leg")
    ax_l.plot([], [], color="k", lw=1, ls="--", label="stance leg")
    for ax in axes:
        ax.axhline(0, color="k", lw=0.8)
        ax.legend(fontsize=7, loc="upper right")
        ax.grid(alpha=0.3)
    fig = ax_h.figure
    fig.tight_layout()
    return fig


def bezier_basis(M, ax=None):
    """The Bezier basis polynomials b_k(s) = C(M, k) s^k (1 - s)^(M - k), k = 0..M.

    Parameters
    ----------
    M : int
        The degree (at least 1).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None makes a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into (s from 0 to 1, b_k dimensionless).

    Raises
    ------
    ValueError
        For a degree below 1.
    """
    from math import comb
    M = int(M)
    if M < 1:
        raise ValueError(f"Bezier degree M = {M}: it must be at least 1")
    ax = ax if ax is not None else _fig(1, 1, figsize=(6, 3.5))[1]
    s = np.linspace(0, 1, 201)
    for k in range(M + 1):
        b = comb(M, k) * s ** k * (1 - s) ** (M - k)
        ax.plot(s, b, lw=1.6, label=f"$b_{{{k}}}(s)$")
        ax.plot(k / M, comb(M, k) * (k / M) ** k * (1 - k / M) ** (M - k), "o",
                color=f"C{k}", ms=4)
    ax.plot(s, sum(comb(M, k) * s ** k * (1 - s) ** (M - k) for k in range(M + 1)),
            "k--", lw=1, label="sum (= 1)")
    ax.set_xlabel("normalized phase s")
    ax.set_ylabel("$b_k(s)$")
    ax.set_title(f"Bezier basis of degree M = {M} (dots: each at its peak, s = k/M)")
    ax.legend(fontsize=8, ncol=2, loc="center right")
    ax.grid(alpha=0.3)
    return ax


def bezier(out, axes=None, samples=201):
    """Each virtual constraint's desired curve h_d(s), with its coefficients as control points.

    The coefficient alpha_k is drawn at s = k/M; the dashed control polygon shows
    the end values (alpha_0, alpha_M) and the end slopes (along the first and last
    segments) that the curve takes from its coefficients.

    Parameters
    ----------
    out : VirtualConstraints
        Bezier virtual constraints (degree at least 1).
    axes : sequence of matplotlib.axes.Axes, optional
        One axes per output; None makes a new figure.
    samples : int, optional
        Points along each curve.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (s on the x axes, the desired angles [rad] on the y axes).

    Raises
    ------
    ValueError
        For constant references (degree 0: no curve to draw).
    """
    from ..control.outputs import bezier as _bezier
    al = np.asarray(out.alpha, float)
    M = al.shape[1] - 1
    if M < 1:
        raise ValueError("constant references (Bezier degree 0) have no curve to draw")
    if axes is None:
        fig, axes = _fig(1, out.m, figsize=(4.2 * out.m, 3.4))
    axes = np.atleast_1d(axes)
    s = np.linspace(0, 1, samples)
    h = np.array([_bezier(al, sk)[0] for sk in s])
    for i, ax in enumerate(axes):
        ax.plot(s, h[:, i], color="C0", lw=2, label="$h_d(s)$")
        ax.plot(np.arange(M + 1) / M, al[i], "s--", color="C3", ms=6, lw=1,
                label=r"control points $(k/M,\ \alpha_k)$")
        ax.set_xlabel("normalized phase s")
        ax.set_ylabel(f"{out.names[i]} [rad]")
        ax.set_title(f"output {i + 1}: {out.names[i]}", fontsize=10)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    fig = axes[0].figure
    fig.tight_layout()
    return fig


def restricted_map(zd, zeta0, steps=8, ax=None):
    """Cobweb of the restricted Poincare map rho(zeta) = delta_zero^2 zeta - V_zero.

    The map of the hybrid zero dynamics (Westervelt, Grizzle and Koditschek 2003),
    with the diagonal, the fixed point zeta* and the iterates from ``zeta0``.

    Parameters
    ----------
    zd : ZeroDynamics
        The zero dynamics (:func:`~biped_course.control.hzd.zero_dynamics`).
    zeta0 : float
        The first pre-impact zeta = sigma^2 / 2 [(kg m^2/s)^2].
    steps : int, optional
        Iterates to draw.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None makes a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.
    """
    ax = ax if ax is not None else _fig(1, 1, figsize=(5, 4.5))[1]
    zs = [float(zeta0)]
    for _ in range(int(steps)):
        zs.append(float(zd.rho(zs[-1])))
    zs = np.array(zs)
    star = zd.zeta_star
    lo = min(zs.min(), star) * 0.8
    hi = max(zs.max(), star) * 1.1
    z = np.linspace(lo, hi, 2)
    ax.plot(z, zd.rho(z), color="C0", lw=2,
            label=rf"$\rho(\zeta) = {zd.delta_zero_sq:.4f}\,\zeta {-zd.V_zero:+.1f}$")
    ax.plot(z, z, "k--", lw=1, label="diagonal")
    x, y = [zs[0]], [zs[0]]
    for a, b in zip(zs[:-1], zs[1:]):          # up to the map, across to the diagonal
        x += [a, b]
        y += [b, b]
    ax.plot(x, y, color="C1", lw=1)
    ax.plot(zs[:-1], zs[1:], "o", color="C1", ms=4, label="iterates")
    ax.plot(star, star, "*", color="C3", ms=14, label=rf"fixed point $\zeta^*$ = {star:.1f}")
    ax.set_xlabel(r"$\zeta^-_k$ [(kg m$^2$/s)$^2$]")
    ax.set_ylabel(r"$\zeta^-_{k+1}$ [(kg m$^2$/s)$^2$]")
    ax.set_title(rf"restricted Poincare map: slope $\delta_{{zero}}^2$ = {zd.delta_zero_sq:.4f}")
    ax.legend(fontsize=8, loc="upper left")
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    return ax


def zero_dynamics_orbits(zd, zeta_minus, steps=6, walk=None, ax=None):
    """The hybrid zero dynamics in the (theta, theta_dot) plane, step after step.

    From the pre-impact ``zeta_minus`` the restricted map gives the next steps; each
    step's orbit theta_dot(theta) on the zero-dynamics surface is drawn, the impacts
    as dashed jumps from theta- back to theta+, and the periodic orbit in black.
    With ``walk``, the phase variable and its rate of a full-order simulation are
    drawn over it (they lie on the same curves when the constraints are hybrid
    invariant).

    Parameters
    ----------
    zd : ZeroDynamics
        The zero dynamics (:func:`~biped_course.control.hzd.zero_dynamics`).
    zeta_minus : float
        Pre-impact zeta of the step before the first one drawn [(kg m^2/s)^2].
    steps : int, optional
        Steps to draw.
    walk : WalkResult, optional
        A simulated walk of the same constraints, to overlay.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; None makes a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into (theta [rad], theta_dot [rad/s]).
    """
    ax = ax if ax is not None else _fig(1, 1, figsize=(6.5, 4.5))[1]
    z = float(zeta_minus)
    prev = None
    for k in range(int(steps)):
        o = zd.orbit(z)
        ax.plot(o["theta"], o["theta_dot"], color="C0", lw=1.2,
                label="zero dynamics, step by step" if k == 0 else None)
        if prev is not None:
            ax.plot([prev[0], o["theta"][0]], [prev[1], o["theta_dot"][0]], ":", color="C0",
                    lw=1, label="impact" if k == 1 else None)
        prev = (o["theta"][-1], o["theta_dot"][-1])
        z = float(zd.rho(z))
    star = zd.orbit()
    ax.plot(star["theta"], star["theta_dot"], color="k", lw=2.2, label="periodic orbit")
    ax.plot([star["theta"][-1], star["theta"][0]], [star["theta_dot"][-1], star["theta_dot"][0]],
            "k--", lw=1.2, label="its impact")
    if walk is not None:
        out = walk.walker.outputs
        th = walk.q @ out.c + out.theta0
        thd = walk.dq @ out.c
        every = max(1, len(th) // 400)
        ax.plot(th[::every], thd[::every], ".", color="C1", ms=3,
                label="full-order simulation (every %d ms)" % every)
    ax.set_xlabel(r"phase variable $\theta$ [rad]")
    ax.set_ylabel(r"$\dot\theta$ [rad/s]")
    ax.set_title("hybrid zero dynamics: orbits converge to the periodic one")
    ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3)
    return ax


def jacobian_spectra(steps, jacobians, rank_tol=1e-7, ax=None):
    """Singular values and eigenvalue magnitudes of finite-difference Jacobians.

    One line per finite-difference step: what stays put as the step changes is a
    property of the map, what moves is noise.  The dotted line is the rank cut of
    :func:`~biped_course.sim.poincare.section_eigenvalues` (``rank_tol`` times the
    largest singular value).

    Parameters
    ----------
    steps : sequence of float
        The relative finite-difference steps.
    jacobians : sequence of ndarray, shape (n, n)
        The Jacobians of the return map computed with them.
    rank_tol : float, optional
        The rank cut, relative to the largest singular value.
    ax : pair of matplotlib.axes.Axes, optional
        Axes for the singular values and the eigenvalues; None makes a new figure.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ValueError
        If ``steps`` and ``jacobians`` differ in length.
    """
    if len(steps) != len(jacobians):
        raise ValueError(f"{len(steps)} steps but {len(jacobians)} Jacobians")
    if ax is None:
        fig, ax = _fig(1, 2, figsize=(10, 3.8), sharey=True)
    a_s, a_e = ax
    smax = 0.0
    for k, (eps, J) in enumerate(zip(steps, jacobians)):
        sv = np.linalg.svd(J, compute_uv=False)
        ev = np.sort(np.abs(np.linalg.eigvals(J)))[::-1]
        i = np.arange(1, len(sv) + 1)
        a_s.semilogy(i, sv, "o-", color=f"C{k}", ms=5, lw=1, label=f"step {eps:g}")
        a_e.semilogy(i, ev, "o-", color=f"C{k}", ms=5, lw=1, label=f"step {eps:g}")
        smax = max(smax, sv[0])
    for a in (a_s, a_e):
        a.axhline(rank_tol * smax, color="k", ls=":", lw=1.2, label="rank cut")
        a.set_xlabel("index (largest first)")
        a.grid(alpha=0.3, which="both")
        a.legend(fontsize=8, loc="upper right")
    a_s.set_ylabel("magnitude")
    a_s.set_title("singular values of dP/dx")
    a_e.set_title("|eigenvalues| of dP/dx")
    fig = a_s.figure
    fig.tight_layout()
    return fig


def torque_profiles(profiles, joint_names=None, axes=None):
    """Motor torques along one step of the hybrid zero dynamics, gait against gait.

    One panel per motor, torque against the normalized time t / T of the periodic
    orbit, one line per gait (the output of
    :func:`~biped_course.control.hzd.hzd_torques`).

    Parameters
    ----------
    profiles : dict
        Gait label -> ``hzd_torques(...)`` dict (with ``t``, ``period`` and ``u``).
    joint_names : sequence of str, optional
        Names of the motors' joints (``model.joint_names``); default u1, u2, ...
    axes : sequence of matplotlib.axes.Axes, optional
        One axes per motor; None makes a new figure.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (t / T on the x axes, torque [N m] on the y axes).

    Raises
    ------
    ValueError
        If ``profiles`` is empty or the gaits have different numbers of motors.
    """
    if not profiles:
        raise ValueError("no torque profiles to draw")
    counts = {np.asarray(pr["u"]).shape[1] for pr in profiles.values()}
    if len(counts) != 1:
        raise ValueError(f"the gaits have different numbers of motors: {sorted(counts)}")
    m = counts.pop()
    names = list(joint_names) if joint_names is not None else [f"u{i + 1}" for i in range(m)]
    if axes is None:
        fig, axes = _fig(1, m, figsize=(3.3 * m, 3.2), sharey=True)
    axes = np.atleast_1d(axes)
    for k, (label, pr) in enumerate(profiles.items()):
        tau = np.asarray(pr["t"]) / pr["period"]
        for i, ax in enumerate(axes):
            ax.plot(tau, np.asarray(pr["u"])[:, i], color=f"C{k}", lw=1.6,
                    label=f"{label} (peak {np.abs(pr['u']).max():.0f} N m)" if i == 0 else None)
    for i, ax in enumerate(axes):
        ax.axhline(0, color="k", lw=0.8)
        ax.set_title(names[i], fontsize=9)
        ax.set_xlabel("t / T (one step)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("torque [N m]")
    axes[0].legend(fontsize=7, loc="best")
    fig = axes[0].figure
    fig.suptitle("motor torques along the periodic orbit of the zero dynamics", fontsize=10)
    fig.tight_layout()
    return fig


def save_walk(res, path, drop=20):
    """Write a walk as PNG (the strobe figure) or GIF (the animation).

    The format follows the file name's suffix: ``.png`` saves :func:`strobe` at
    100 dpi, ``.gif`` saves :func:`animate` at 20 frames per second.

    Parameters
    ----------
    res : WalkResult
        The walk.
    path : str or pathlib.Path
        The file to write, ending in ``.png`` or ``.gif``.
    drop : int, optional
        For a GIF: animate every ``drop``-th sample.

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    ValueError
        If the file name ends in neither ``.png`` nor ``.gif``.
    """
    from pathlib import Path
    path = Path(path)
    if path.suffix.lower() == ".gif":
        from matplotlib.animation import PillowWriter
        animate(res, drop=drop).save(path, writer=PillowWriter(fps=20))
    elif path.suffix.lower() == ".png":
        ax = strobe(res)
        ax.figure.savefig(path, dpi=100, bbox_inches="tight")
    else:
        raise ValueError(f"--save {path}: use a .png or .gif file name")
    return path
