"""A walk's signals over time: joints, torques, outputs, the swing foot and leg (thesis 3.4-3.5)."""
from __future__ import annotations

import numpy as np

from ._common import _axes, _fig, _impacts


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
    from ...errors import SimulationError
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
