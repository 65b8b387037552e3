"""The block diagrams of the hybrid system (thesis fig. 2.2) and the closed loop
(figs 2.8/3.1): their texts, and arrows that run from one block to another."""
import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

from biped_course.course import blocks  # noqa: E402
from biped_course.errors import DesignError  # noqa: E402


def drawn(fig):
    """The drawn blocks {name: (x, y, w, h)}, edges {(src, dst): points}, labels
    {(src, dst): text} and every text of the figure."""
    ax = fig.axes[0]
    rects = {p.get_gid()[6:]: (p.get_x(), p.get_y(), p.get_width(), p.get_height())
             for p in ax.patches if (p.get_gid() or "").startswith("block:")}
    edges = {tuple(ln.get_gid()[5:].split("->")): ln.get_xydata()
             for ln in ax.lines if (ln.get_gid() or "").startswith("edge:")}
    labels = {tuple(t.get_gid()[6:].split("->")): t.get_text()
              for t in ax.texts if (t.get_gid() or "").startswith("label:")}
    arrows = [p for p in ax.patches if (p.get_gid() or "").startswith("arrow:")]
    texts = "\n".join(t.get_text() for t in ax.texts) + "\n" + ax.get_title()
    return rects, edges, labels, arrows, texts


def on_boundary(point, rect, tol=1e-9):
    (px, py), (x, y, w, h) = point, rect
    in_x, in_y = x - tol <= px <= x + w + tol, y - tol <= py <= y + h + tol
    return ((in_y and min(abs(px - x), abs(px - x - w)) <= tol)
            or (in_x and min(abs(py - y), abs(py - y - h)) <= tol))


def assert_edges_connect_blocks(fig):
    rects, edges, _, arrows, _ = drawn(fig)
    assert edges and len(arrows) == len(edges)
    for (src, dst), pts in edges.items():
        assert src in rects and dst in rects, (src, dst)
        assert on_boundary(pts[0], rects[src]), f"{src}->{dst} starts off {src}"
        assert on_boundary(pts[-1], rects[dst]), f"{src}->{dst} ends off {dst}"
        # axis-parallel segments, as a block diagram draws them
        for a, b in zip(pts[:-1], pts[1:]):
            assert a[0] == b[0] or a[1] == b[1], (src, dst, a, b)


def test_hybrid_system_is_flow_guard_reset_flow():
    fig = blocks.hybrid_system()
    rects, edges, labels, _, texts = drawn(fig)
    assert set(rects) == {"flow", "guard", "reset"}
    assert set(edges) == {("flow", "guard"), ("guard", "reset"), ("reset", "flow")}
    assert blocks.hybrid_system_diagram().graph()[0][:2] == ("flow", "guard")
    assert_edges_connect_blocks(fig)
    for text in ("swing phase", r"\dot x = f(x) + g(x)\,u", r"\mathcal{D}", "guard $S$",
                 "y_{end}(q) = 0", r"\dot y_{end}", "x_{dead}", "dead zone",
                 r"reset $\Delta$", "(2.66)-(2.67)", "(2.71)-(2.72)", "relabel",
                 r"q^+ = Q\,q^-", r"\Delta(x^-)"):
        assert text in texts, text
    plt.close(fig)


def test_closed_loop_blocks_signals_and_arrows():
    fig = blocks.closed_loop()
    rects, edges, labels, _, texts = drawn(fig)
    assert set(rects) == {"lqr", "linearization", "saturation", "plant", "outputs", "stack",
                          "reference"}
    for path in [("lqr", "linearization"), ("linearization", "saturation"),
                 ("saturation", "plant"), ("plant", "outputs"), ("plant", "linearization"),
                 ("outputs", "stack"), ("stack", "lqr"), ("reference", "outputs")]:
        assert path in edges, path
    assert_edges_connect_blocks(fig)
    for text in ("biped model", r"D(q)\ddot q", "IO linearization",
                 r"u = (L_gL_f h)^{-1}\,(v - L_f^2 h)", "LQR", "v = -K z", "saturation",
                 r"|u| \leq u_{max}", "reference", r"z = [y;\ \dot y]", "y = h(q)",
                 r"\dot z = A_z z + B_z v"):
        assert text in texts, text
    # the signals x, y, z, v, u on the lines
    assert labels[("plant", "linearization")] == "$x$"
    assert labels[("outputs", "stack")] == "$y$"
    assert labels[("stack", "lqr")] == "$z$"
    assert labels[("lqr", "linearization")] == "$v$"
    assert labels[("linearization", "saturation")] == "$u$"
    plt.close(fig)


def test_closed_loop_without_saturation_drops_the_block():
    fig = blocks.closed_loop(saturation=False)
    rects, edges, labels, _, texts = drawn(fig)
    assert "saturation" not in rects
    assert not any("saturation" in e for e in edges)
    assert labels[("linearization", "plant")] == "$u$"
    assert "u_{max}" not in texts
    assert_edges_connect_blocks(fig)
    plt.close(fig)


def test_the_loop_is_closed():
    """From the LQR the signal comes back to the LQR through every block."""
    g = {}
    for src, dst, _ in blocks.closed_loop_diagram().graph():
        g.setdefault(src, set()).add(dst)
    path, node = ["lqr"], "lqr"
    order = ["linearization", "saturation", "plant", "outputs", "stack", "lqr"]
    for nxt in order:
        assert nxt in g[node], (node, nxt)
        path.append(nxt)
        node = nxt
    assert path[-1] == "lqr"


def test_draw_into_given_axes():
    fig, (a, b) = plt.subplots(1, 2)
    assert blocks.hybrid_system(ax=a) is fig
    assert blocks.closed_loop(ax=b, saturation=False) is fig
    plt.close(fig)


def test_bad_input_is_refused():
    with pytest.raises(DesignError, match="saturation"):
        blocks.closed_loop(saturation="yes")
    d = blocks.hybrid_system_diagram()
    d.edges.append(blocks.Edge("flow", "nowhere", "$x$", ((0, 0), (1, 1)), (0, 0)))
    with pytest.raises(DesignError, match="nowhere"):
        d.check()
    d = blocks.hybrid_system_diagram()
    d.edges.append(blocks.Edge("flow", "reset", "$x$", ((0, 0), (1, 1)), (0, 0)))
    with pytest.raises(DesignError, match="not on the boundary"):
        d.check()
    with pytest.raises(DesignError, match="side"):
        d.blocks["flow"].side("middle")


def test_chapter_figures_of_poles_and_rk4_stability():
    """The figure helpers chapters 5 and 6 call: labelled, one marker set per group."""
    import numpy as np

    from biped_course.course import plots
    ax = plots.pole_map({"a": [-1, -2], "b": np.array([-3 + 1j, -3 - 1j])})
    assert [ln.get_label() for ln in ax.lines if not ln.get_label().startswith("_")] == ["a", "b"]
    assert ax.get_xlabel() == "Re s [1/s]" and ax.get_title()
    plt.close(ax.figure)
    ax = plots.rk4_stability({"lambda Ts": [-0.014, -3.5]})
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any("RK4" in t for t in labels) and "lambda Ts" in labels
    assert ax.get_xlabel() and ax.get_ylabel() and ax.get_title()
    plt.close(ax.figure)
