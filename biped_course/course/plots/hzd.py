"""Virtual constraints and the hybrid zero dynamics: Bezier polynomials, the restricted map, its orbits, the Jacobians' spectra (chapter 8)."""
from __future__ import annotations

import numpy as np

from ._common import _fig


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
    from ...control.outputs import bezier as _bezier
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
