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
    thesis's animation.  Returns the axes."""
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
