"""Stability pictures: poles, RK4's stability region, phase planes, Poincare maps, cobwebs, eigenvalues, basins, the rimless wheel (chapters 5-7)."""
from __future__ import annotations

import numpy as np

from ._common import _axes, _fig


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
