"""The robot drawn: one pose, a strobe of a walk, an animation, a saved walk (thesis 3.4)."""
from __future__ import annotations

import numpy as np

from ._common import _axes, _fig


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


def _frames(res, idx, ax=None):
    """The figure of a walk's animation and ``draw(j)``, which draws sample ``idx[j]``:
    the links, the centre of gravity and its trail so far."""
    import matplotlib.pyplot as plt
    P = res.points
    c = res.cog
    if ax is None:
        fig, ax = plt.subplots(figsize=(8, 3))
        fig.subplots_adjust(bottom=0.18)             # room for the x label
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

    def draw(j):
        k = idx[j]
        for ln, (_, (a, b), _) in zip(lines, segs):
            ln.set_data(P[k, [a, b], 0], P[k, [a, b], 1])
        dot.set_data([c[k, 0]], [c[k, 1]])
        trail.set_data(c[:k + 1, 0], c[:k + 1, 1])
        title.set_text(f"t = {res.t[k]:.2f} s, step {res.step[k] + 1}")
        return lines + [dot, trail, title]
    return fig, draw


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
    idx = np.arange(0, len(res.t), max(1, int(drop)))
    fig, draw = _frames(res, idx, ax)
    dt = (res.t[1] - res.t[0]) if len(res.t) > 1 else 0.001
    interval = interval or max(10, 1000 * dt * drop)
    anim = FuncAnimation(fig, draw, frames=len(idx), interval=interval, blit=False)
    plt.close(fig)
    return anim


def save_walk(res, path, fps=10):
    """Write a walk as PNG (the strobe figure) or GIF (the animation, in real time).

    The format follows the file name's suffix: ``.png`` saves :func:`strobe` at
    100 dpi; ``.gif`` draws the walk at ``fps`` frames per simulated second and writes
    each frame as it is drawn (:class:`~.gif.GifWriter`), so memory holds one frame,
    whatever the walk's length.  The disk is asked for room before the frames are
    drawn (from the first frame's size); a save that fails or is interrupted (Ctrl-C)
    removes its unfinished file.

    Parameters
    ----------
    res : WalkResult
        The walk.
    path : str or pathlib.Path
        The file to write, ending in ``.png`` or ``.gif``.
    fps : float, optional
        For a GIF: frames per second of simulated (and of played) time.

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    ValueError
        If the file name ends in neither ``.png`` nor ``.gif``.
    OSError
        Naming ``path``, when the disk has no room or a write fails.
    KeyboardInterrupt
        After removing the unfinished file.
    """
    from pathlib import Path

    from ...model.cache import check_free_space
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".gif", ".png"):
        raise ValueError(f"--save {path}: use a .png or .gif file name")
    import matplotlib.pyplot as plt
    created = not path.exists()
    try:
        if suffix == ".png":
            ax = strobe(res)
            check_free_space(path, 2 * 1024 ** 2)
            ax.figure.savefig(path, dpi=100, bbox_inches="tight")
            plt.close(ax.figure)
            return path
        from .gif import GifWriter
        times = np.arange(res.t[0], res.t[-1] + 1e-12, 1.0 / fps) if len(res.t) else []
        idx = np.minimum(np.searchsorted(res.t, times), len(res.t) - 1)
        fig, draw = _frames(res, idx)
        try:
            with open(path, "wb") as fh:
                gif = GifWriter(fh, 1.0 / fps)
                for j in range(len(idx)):
                    draw(j)
                    fig.canvas.draw()
                    size = gif.add(np.asarray(fig.canvas.buffer_rgba()))
                    if j == 0:             # room for all of them, asked before drawing
                        check_free_space(path, int(1.5 * size * len(idx)))
                gif.close()
        finally:
            plt.close(fig)
        return path
    except OSError as exc:
        if created:
            path.unlink(missing_ok=True)
        if exc.filename is None:
            raise OSError(exc.errno, exc.strerror or str(exc), str(path)) from exc
        raise
    except BaseException:
        if created:
            path.unlink(missing_ok=True)
        raise
