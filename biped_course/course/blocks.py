"""Block diagrams of the hybrid system and the closed loop (thesis figs 2.2, 2.8 and 3.1).

Two diagrams, drawn with matplotlib patches and arrows only (no external tool):

* :func:`hybrid_system`: the walk as a hybrid system, flow -> guard -> reset -> flow
  (thesis fig. 2.2): the swing phase x' = f(x) + g(x) u on its domain, the guard S
  (the swing foot's height y_end crossing zero going down, outside the dead zone),
  the reset Delta (the impact map (2.66)-(2.67) and the relabelling (2.71)-(2.72));
* :func:`closed_loop`: the controlled robot as a block diagram (thesis figs 2.8 and
  3.1): the biped model, the outputs y = h(q) with their reference, z = [y; y'], the
  LQR v = -K z (2.123), the IO linearization u = (L_g L_f h)^-1 (v - L_f^2 h) (2.107)
  and the saturation |u| <= u_max.

Each diagram is first a :class:`Diagram` (blocks with their rectangles, edges as
polylines from one block's boundary to another's), then drawn by :meth:`Diagram.draw`.
The drawn artists carry ``gid`` names ("block:NAME", "edge:SRC->DST",
"label:SRC->DST") so that a test can check the figure itself.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from ..errors import DesignError

#: colours of the kinds of block
_FACE = {"flow": "#dbe9f6", "guard": "#fbe3c8", "reset": "#f6d5d5", "plant": "#dbe9f6",
         "control": "#e1f0d8", "signal": "#eeeeee", "limit": "#fbe3c8",
         "reference": "#f3f3f3"}


@dataclass(frozen=True)
class Block:
    """One block of a diagram: a rectangle with a title and a formula.

    Parameters
    ----------
    name : str
        Short name, used by the edges ("plant", "lqr", ...).
    title : str
        First line of the block's text.
    detail : str
        Further lines (matplotlib mathtext allowed), joined under the title.
    x, y : float
        Lower-left corner (diagram units).
    width, height : float
        Size (diagram units).
    kind : str
        Colour key: "flow", "guard", "reset", "plant", "control", "signal", "limit"
        or "reference".
    """
    name: str
    title: str
    detail: str
    x: float
    y: float
    width: float
    height: float
    kind: str = "control"

    def side(self, which, frac=0.5):
        """A point on one side of the block.

        Parameters
        ----------
        which : {"left", "right", "top", "bottom"}
            The side.
        frac : float, optional
            Position along the side, 0 at the left/bottom end, 1 at the right/top end.

        Returns
        -------
        tuple of float
            The point (x, y).

        Raises
        ------
        DesignError
            For an unknown side or a fraction outside [0, 1].
        """
        if not 0.0 <= frac <= 1.0:
            raise DesignError(f"frac = {frac}: a point on a side needs 0 <= frac <= 1")
        x0, y0, x1, y1 = self.x, self.y, self.x + self.width, self.y + self.height
        points = {"left": (x0, y0 + frac * self.height), "right": (x1, y0 + frac * self.height),
                  "bottom": (x0 + frac * self.width, y0), "top": (x0 + frac * self.width, y1)}
        if which not in points:
            raise DesignError(f"side {which!r}: use 'left', 'right', 'top' or 'bottom'")
        return points[which]

    def on_boundary(self, point, tol=1e-9):
        """Whether a point lies on the block's rectangle (its outline, not inside).

        Parameters
        ----------
        point : tuple of float
            The point (x, y).
        tol : float, optional
            Distance allowed from the outline.

        Returns
        -------
        bool
            True if the point is on one of the four sides.
        """
        px, py = point
        x0, y0, x1, y1 = self.x, self.y, self.x + self.width, self.y + self.height
        inside_x = x0 - tol <= px <= x1 + tol
        inside_y = y0 - tol <= py <= y1 + tol
        on_vertical = inside_y and (abs(px - x0) <= tol or abs(px - x1) <= tol)
        on_horizontal = inside_x and (abs(py - y0) <= tol or abs(py - y1) <= tol)
        return on_vertical or on_horizontal


@dataclass(frozen=True)
class Edge:
    """A signal line from one block to another: a polyline ending in an arrowhead.

    Parameters
    ----------
    src, dst : str
        Names of the blocks it leaves and enters.
    label : str
        The signal's name (mathtext allowed), e.g. ``"$x$"``.
    points : tuple of tuple of float
        The polyline, from a point on ``src``'s boundary to one on ``dst``'s.
    label_at : tuple of float
        Where the label is written.
    branch_at : tuple of float, optional
        A point of the polyline where it splits off another edge with the same source
        (drawn as a dot).
    """
    src: str
    dst: str
    label: str
    points: tuple
    label_at: tuple
    branch_at: tuple = None


@dataclass
class Diagram:
    """Blocks and the edges between them, ready to draw.

    Parameters
    ----------
    title : str
        The figure's title.
    blocks : dict of str to Block
        The blocks by name.
    edges : list of Edge
        The signal lines.
    frames : list of tuple, optional
        Dashed frames around groups of blocks: (x, y, width, height, caption).
    size : tuple of float, optional
        Figure size [inch].
    limits : tuple of float, optional
        (xmin, xmax, ymin, ymax) of the drawing (diagram units).
    """
    title: str
    blocks: dict
    edges: list
    frames: list = field(default_factory=list)
    size: tuple = (10.0, 4.5)
    limits: tuple = (0.0, 10.0, 0.0, 4.5)

    def graph(self):
        """The edges as (source, destination, label) triples.

        Returns
        -------
        list of tuple of str
            One triple per edge, in drawing order.
        """
        return [(e.src, e.dst, e.label) for e in self.edges]

    def check(self):
        """Check that every edge runs from its source's boundary to its destination's.

        Returns
        -------
        Diagram
            The diagram itself.

        Raises
        ------
        DesignError
            Naming the edge, if it starts or ends off its blocks, or names a block the
            diagram does not have.
        """
        for e in self.edges:
            for end, name in ((e.points[0], e.src), (e.points[-1], e.dst)):
                if name not in self.blocks:
                    raise DesignError(f"edge {e.src}->{e.dst}: no block named {name!r}")
                if not self.blocks[name].on_boundary(end):
                    raise DesignError(f"edge {e.src}->{e.dst}: the point {end} is not on "
                                      f"the boundary of block {name!r}")
        return self

    def draw(self, ax=None):
        """Draw the diagram into ``ax`` (a new figure when None).

        Blocks are rounded rectangles (gid "block:NAME"), their texts centred (gid
        "text:NAME"); each edge is a line (gid "edge:SRC->DST") with an arrowhead on
        its last segment and its label (gid "label:SRC->DST").

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            The axes to draw into.

        Returns
        -------
        matplotlib.figure.Figure
            The figure drawn into.

        Raises
        ------
        DesignError
            If an edge does not connect two blocks (:meth:`check`).
        """
        import matplotlib.pyplot as plt
        from matplotlib.patches import FancyArrowPatch, FancyBboxPatch, Rectangle

        self.check()
        if ax is None:
            _, ax = plt.subplots(figsize=self.size)
        for b in self.blocks.values():
            ax.add_patch(FancyBboxPatch((b.x, b.y), b.width, b.height,
                                        boxstyle="round,pad=0,rounding_size=0.12",
                                        fc=_FACE.get(b.kind, "white"), ec="0.2", lw=1.4,
                                        gid=f"block:{b.name}", zorder=2))
            text = f"{b.title}\n{b.detail}" if b.detail else b.title
            ax.text(b.x + b.width / 2, b.y + b.height / 2, text, ha="center", va="center",
                    fontsize=9.5, linespacing=1.5, gid=f"text:{b.name}", zorder=3)
        for x, y, w, h, caption in self.frames:
            ax.add_patch(Rectangle((x, y), w, h, fill=False, ls="--", ec="0.45", lw=1.0,
                                   gid="frame", zorder=1))
            ax.text(x + 0.1, y - 0.06, caption, ha="left", va="top", fontsize=9,
                    color="0.3", gid="frame-caption", zorder=3)
        for e in self.edges:
            xs, ys = zip(*e.points)
            ax.plot(xs, ys, color="0.15", lw=1.3, solid_joinstyle="miter",
                    gid=f"edge:{e.src}->{e.dst}", zorder=1.5)
            ax.add_patch(FancyArrowPatch(e.points[-2], e.points[-1], arrowstyle="-|>",
                                         mutation_scale=14, color="0.15", lw=0,
                                         shrinkA=0, shrinkB=0,
                                         gid=f"arrow:{e.src}->{e.dst}", zorder=4))
            if e.branch_at is not None:
                ax.plot(*e.branch_at, "o", color="0.15", ms=5, zorder=4, gid="branch")
            ax.text(*e.label_at, e.label, ha="center", va="center", fontsize=10.5,
                    gid=f"label:{e.src}->{e.dst}", zorder=3,
                    bbox=dict(fc="white", ec="none", pad=0.6, alpha=0.9))
        x0, x1, y0, y1 = self.limits
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect("equal")
        ax.axis("off")
        ax.set_title(self.title, fontsize=11)
        return ax.figure


# -- the hybrid system (fig. 2.2) ------------------------------------------------------
def hybrid_system_diagram():
    """The walk as a hybrid system: flow -> guard -> reset -> flow (thesis fig. 2.2).

    Returns
    -------
    Diagram
        Blocks "flow" (the swing phase x' = f(x) + g(x) u on the domain D), "guard"
        (S: y_end = 0 going down, x_end beyond the dead zone) and "reset" (Delta: the
        impact (2.66)-(2.67) and the relabelling (2.71)-(2.72)); three edges.
    """
    B = Block
    blocks = {
        "flow": B("flow", "swing phase (flow)",
                  "$\\dot x = f(x) + g(x)\\,u,\\quad x = [q;\\ \\dot q]$\n"
                  "on the domain $\\mathcal{D} = \\{x:\\ y_{end}(q) \\geq 0\\}$\n"
                  "one foot on the ground, an ideal pivot",
                  0.3, 1.6, 4.6, 2.0, "flow"),
        "guard": B("guard", "guard $S$ (impact surface)",
                   "$y_{end}(q) = 0,\\quad \\dot y_{end}(q,\\dot q) < 0$\n"
                   "$x_{end}(q) > x_{dead}$ (dead zone)",
                   6.4, 3.4, 5.4, 1.5, "guard"),
        "reset": B("reset", "reset $\\Delta$ (impact map)",
                   "impact (2.66)-(2.67): $[\\dot q_e^{\\pm};\\ F_{end}]$ by one solve\n"
                   "relabel the legs (2.71)-(2.72):\n"
                   "$q^+ = Q\\,q^-,\\quad \\dot q^+ = Q\\,\\dot q^{\\pm}$",
                   6.4, 0.2, 5.4, 2.0, "reset"),
    }
    f, g, r = blocks["flow"], blocks["guard"], blocks["reset"]
    p_fg = (f.side("top")[0], f.y + f.height)
    gy = g.y + g.height / 2
    ry = r.y + r.height / 2
    edges = [
        Edge("flow", "guard", "$x(t)$ reaches $S$",
             (p_fg, (p_fg[0], gy), g.side("left")), ((p_fg[0] + g.x) / 2, gy + 0.32)),
        Edge("guard", "reset", "$x^- \\in S$",
             (g.side("right"), (12.4, gy), (12.4, ry), r.side("right")), (12.4, (gy + ry) / 2)),
        Edge("reset", "flow", "$x^+ = \\Delta(x^-)$: a new step",
             (r.side("left"), (f.side("bottom")[0], ry), f.side("bottom")),
             ((f.side("bottom")[0] + r.x) / 2, ry - 0.32)),
    ]
    return Diagram("The walk as a hybrid system: flow, guard, reset (thesis fig. 2.2)",
                   blocks, edges, size=(10.0, 4.4), limits=(0.0, 13.1, 0.0, 5.1))


def hybrid_system(ax=None):
    """Draw the walk as a hybrid system, flow -> guard -> reset -> flow (thesis fig. 2.2).

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        The axes to draw into; None makes a new 10 x 4.6 inch figure.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (the diagram is :func:`hybrid_system_diagram`).
    """
    return hybrid_system_diagram().draw(ax)


# -- the closed loop (figs 2.8, 3.1) ---------------------------------------------------
def closed_loop_diagram(saturation=True):
    """The closed loop as a block diagram (thesis figs 2.8 and 3.1).

    Parameters
    ----------
    saturation : bool, optional
        Draw the torque saturation |u| <= u_max between the IO linearization and the
        robot; False connects them directly.

    Returns
    -------
    Diagram
        Blocks "lqr" (2.123), "linearization" (2.107), "saturation" (only with
        ``saturation``), "plant" (2.27), "outputs" (2.113), "reference" and "stack"
        (z = [y; y'] (2.121)); the edges carry the signals x, y, z, v and u.

    Raises
    ------
    DesignError
        If ``saturation`` is not True or False.
    """
    if not isinstance(saturation, bool):
        raise DesignError(f"saturation = {saturation!r}: use True or False")
    B = Block
    top, h = 3.2, 1.3
    bottom = 0.6
    blocks = {
        "lqr": B("lqr", "LQR (2.123)", "$v = -K z$", 0.3, top, 2.2, h, "control"),
        "linearization": B("linearization", "IO linearization (2.107)",
                           "$u = (L_gL_f h)^{-1}\\,(v - L_f^2 h)$", 3.3, top, 3.6, h, "control"),
        "plant": B("plant", "biped model (plant)",
                   "$D(q)\\ddot q + C(q,\\dot q)\\dot q + G(q) = B u$", 10.2, top, 4.0, h,
                   "plant"),
        "outputs": B("outputs", "outputs (2.113)", "$y = h(q)$", 9.2, bottom, 2.6, h, "signal"),
        "stack": B("stack", "state $z$ (2.121)",
                   "$z = [y;\\ \\dot y]$\n$\\dot y = L_f h$", 4.3, bottom, 3.0, h,
                   "signal"),
        "reference": B("reference", "reference",
                       "$q_{ref}$ (2.113)\nor $h_d(s)$ (ch. 8)", 15.6, bottom, 2.3, h,
                       "reference"),
    }
    if saturation:
        blocks["saturation"] = B("saturation", "saturation", "$|u| \\leq u_{max}$",
                                 7.6, top, 1.8, h, "limit")
    lq, li, pl = blocks["lqr"], blocks["linearization"], blocks["plant"]
    ou, st, rf = blocks["outputs"], blocks["stack"], blocks["reference"]
    ym = top + h / 2
    xr = pl.x + pl.width + 0.5                    # the x line runs down at this abscissa
    xi = li.x + li.width / 2
    y_bus = 2.45                                  # where x branches off to the linearization
    edges = [Edge("lqr", "linearization", "$v$", (lq.side("right"), li.side("left")),
                  ((lq.x + lq.width + li.x) / 2, ym + 0.32))]
    if saturation:
        sa = blocks["saturation"]
        edges += [Edge("linearization", "saturation", "$u$", (li.side("right"), sa.side("left")),
                       ((li.x + li.width + sa.x) / 2, ym + 0.32)),
                  Edge("saturation", "plant", "sat$(u)$", (sa.side("right"), pl.side("left")),
                       ((sa.x + sa.width + pl.x) / 2, ym + 0.32))]
    else:
        edges.append(Edge("linearization", "plant", "$u$", (li.side("right"), pl.side("left")),
                          ((li.x + li.width + pl.x) / 2, ym + 0.32)))
    yo = bottom + h / 2
    xo = ou.x + ou.width / 2
    edges += [
        Edge("plant", "linearization", "$x$",
             (pl.side("right"), (xr, ym), (xr, y_bus), (xi, y_bus), li.side("bottom")),
             (xi + 0.45, y_bus + 0.28)),
        Edge("plant", "outputs", "$x = [q;\\ \\dot q]$",
             (pl.side("right"), (xr, ym), (xr, y_bus), (xo, y_bus), ou.side("top")),
             (xr - 1.2, y_bus + 0.3), branch_at=(xo, y_bus)),
        Edge("reference", "outputs", "$q_{ref},\\ h_d$", (rf.side("left"), ou.side("right")),
             ((rf.x + ou.x + ou.width) / 2, yo + 0.3)),
        Edge("outputs", "stack", "$y$", (ou.side("left"), st.side("right")),
             ((ou.x + st.x + st.width) / 2, yo + 0.3)),
        Edge("stack", "lqr", "$z$", (st.side("left"), (lq.x + lq.width / 2, yo), lq.side("bottom")),
             (lq.x + lq.width / 2 - 0.3, (yo + top) / 2)),
    ]
    frames = [(3.05, 0.3, xr + 0.35 - 3.05, 4.45,
               "from $v$ to $z$: the linear replacement $\\dot z = A_z z + B_z v$ (2.119)"
               + (", exact while $|u| < u_{max}$" if saturation else ""))]
    title = ("The closed loop: LQR on the IO-linearized biped (thesis figs 2.8, 3.1)"
             + ("" if saturation else ", without saturation"))
    return Diagram(title, blocks, edges, frames=frames, size=(12.0, 3.9),
                   limits=(0.0, 18.2, -0.35, 4.9))


def closed_loop(ax=None, saturation=True):
    """Draw the closed loop as a block diagram (thesis figs 2.8 and 3.1).

    The biped model (plant) sends its state x to the outputs y = h(q) (with their
    reference) and to the IO linearization; z = [y; y'] goes to the LQR v = -K z
    (2.123); the IO linearization u = (L_g L_f h)^-1 (v - L_f^2 h) (2.107) turns v into
    torques, clipped by the saturation |u| <= u_max before they reach the robot.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        The axes to draw into; None makes a new 11 x 4.4 inch figure.
    saturation : bool, optional
        Draw the saturation block (the thesis's Saturation of fig. 3.1).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (the diagram is :func:`closed_loop_diagram`).

    Raises
    ------
    DesignError
        If ``saturation`` is not True or False.
    """
    return closed_loop_diagram(saturation).draw(ax)
