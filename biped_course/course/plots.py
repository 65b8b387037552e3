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


def _impact_lines(ax, res):
    for t in res.impact_times:
        ax.axvline(t, color="0.8", lw=0.8, zorder=0)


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
        _impact_lines(ax, res)
        ax.set_ylabel(units[w])
        ax.legend(loc="upper right", fontsize=7, ncol=2)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")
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
