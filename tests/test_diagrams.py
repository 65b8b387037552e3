"""The coordinate diagrams (thesis figs 2.3/2.4) draw what the kinematics say: every
label, each arc spanning its coordinate's value from the right reference axis to the
right link, the points where the compiled model puts them, and typed errors."""
import math

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.patches import Arc  # noqa: E402

import biped_course as bc  # noqa: E402
from biped_course.course import diagrams  # noqa: E402
from biped_course.errors import ModelError  # noqa: E402
from biped_course.model.kinematics import shape2rel  # noqa: E402
from biped_course.model.presets import FIGURE_POSES  # noqa: E402

#: what each arc measures, written down from the thesis's figures and (2.15)-(2.24):
#: name -> (centre point, reference axis, link).  An axis is "up", "+x" or a pair of
#: point indices (from, to) whose direction it has.
SHAPE = {
    3: {"q3": (1, "up", (1, 3)), "q1": (1, (1, 3), (1, 0)), "q2": (1, (1, 3), (1, 2))},
    5: {"q5": (2, "up", (2, 5)), "q2": (2, (2, 5), (2, 1)), "q3": (2, (2, 5), (2, 3)),
        "q1": (1, (2, 1), (1, 0)), "q4": (3, (2, 3), (3, 4))},
}
DH = {
    3: {"theta1": (0, "+x", (0, 1)), "theta2": (1, (0, 1), (1, 2)),
        "theta3": (1, (0, 1), (1, 3))},
    5: {"theta1": (0, "+x", (0, 1)), "theta2": (1, (0, 1), (1, 2)),
        "theta3": (2, (1, 2), (2, 3)), "theta4": (3, (2, 3), (3, 4)),
        "theta5": (2, (1, 2), (2, 5))},
}


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def direction(P, axis):
    if axis == "up":
        return 90.0
    if axis == "+x":
        return 0.0
    a, b = axis
    d = P[b] - P[a]
    return math.degrees(math.atan2(d[1], d[0]))


def same_angle(a, b, tol=1e-9):
    return abs((a - b + 180.0) % 360.0 - 180.0) < tol


def texts(ax):
    return {t.get_text() for t in ax.texts}


def check_panel(ax, info, P, C, spec, values, wrapped):
    n = len(values)
    # every label is drawn
    drawn = texts(ax)
    for i in range(n + 1):
        assert f"$p_{i}$" in drawn
    for i in range(1, n + 1):
        assert f"$c_{i}$" in drawn
    for name in spec:
        assert info["arcs"][name]["label"] in drawn
    assert set(info["arcs"]) == set(spec)
    # the markers sit at the kinematics' positions, drawn as markers
    marks = {(round(x, 12), round(y, 12)) for line in ax.lines if line.get_marker() == "o"
             for x, y in zip(line.get_xdata(), line.get_ydata())}
    for i, p in enumerate(P):
        assert info["points"][f"p{i}"] == pytest.approx(tuple(p), abs=1e-12)
        assert (round(p[0], 12), round(p[1], 12)) in marks
    for i, c in enumerate(C, start=1):
        assert info["com"][f"c{i}"] == pytest.approx(tuple(c), abs=1e-12)
        assert (round(c[0], 12), round(c[1], 12)) in marks
    arcs = [p for p in ax.patches if isinstance(p, Arc)]
    assert len(arcs) == len(spec)
    for name, (centre, ref, link) in spec.items():
        a = info["arcs"][name]
        value = values[int(name.replace("theta", "").replace("q", "")) - 1]
        assert a["value"] == pytest.approx(value, abs=1e-12)
        if wrapped:                     # DH angles: the representative in (-pi, pi]
            assert -math.pi < a["drawn"] <= math.pi
            assert same_angle(math.degrees(a["drawn"]), math.degrees(value))
        else:
            assert a["drawn"] == pytest.approx(value, abs=1e-12)
        # the arc's span is the coordinate, in its positive sense ...
        span = a["sense"] * (a["to_deg"] - a["from_deg"])
        assert span == pytest.approx(math.degrees(a["drawn"]), abs=1e-9)
        patch = a["patch"]
        assert patch in arcs
        assert patch.theta2 - patch.theta1 == pytest.approx(abs(math.degrees(a["drawn"])),
                                                            abs=1e-9)
        assert [patch.theta1, patch.theta2] == pytest.approx(
            sorted([a["from_deg"], a["to_deg"]]), abs=1e-9)
        assert tuple(patch.center) == pytest.approx(tuple(P[centre]), abs=1e-12)
        assert a["centre"] == pytest.approx(tuple(P[centre]), abs=1e-12)
        # ... from the reference axis to the link, as the kinematics place them
        assert same_angle(a["from_deg"], direction(P, ref)), name
        assert same_angle(a["to_deg"], direction(P, link)), name


@pytest.mark.parametrize("dof", [3, 5])
def test_shape_panel_labels_arcs_and_points(dof):
    ax, info = diagrams.shape_coordinates(dof)
    q = np.array(FIGURE_POSES[dof])
    m = bc.numeric_model(dof)
    check_panel(ax, info, m.positions(q), m.com(q), SHAPE[dof], q, wrapped=False)
    assert all(a["sense"] == -1 for a in info["arcs"].values())      # clockwise
    assert ax.get_xlabel() == "x [m]" and ax.get_ylabel() == "y [m]" and ax.get_title()


@pytest.mark.parametrize("dof", [3, 5])
def test_dh_panel_labels_frames_and_arcs(dof):
    ax, info = diagrams.dh_frames(dof)
    q = np.array(FIGURE_POSES[dof])
    qr = shape2rel(q)
    m = bc.numeric_model(dof, coords="relative")
    P = m.positions(qr)
    check_panel(ax, info, P, m.com(qr), DH[dof], qr, wrapped=True)
    assert all(a["sense"] == +1 for a in info["arcs"].values())      # counter-clockwise
    drawn = texts(ax)
    for i in range(dof + 1):
        assert f"$x_{i}$" in drawn and f"$y_{i}$" in drawn
    # frame i sits at the end of link i with x_i along it; frame 0 is the world's
    assert info["frames"]["0"] == {"origin": pytest.approx((0.0, 0.0)), "x_deg": 0.0}
    for name, (start, ref, (a, b)) in DH[dof].items():
        f = info["frames"][name[len("theta"):]]
        assert f["origin"] == pytest.approx(tuple(P[b]), abs=1e-12)
        assert same_angle(f["x_deg"], direction(P, (a, b)))
    # the same pose as the shape panel
    np.testing.assert_allclose(P, bc.numeric_model(dof).positions(q), atol=1e-12)


def test_dh_panel_names_erratum_8():
    _, info = diagrams.dh_frames(5)
    box = [s for s in info["labels"] if s.startswith(r"$\theta_4 =")]
    assert len(box) == 1 and "= - q_{4}$" in box[0] and "erratum 8" in box[0]
    assert info["arcs"]["theta4"]["value"] == pytest.approx(-FIGURE_POSES[5][3])


@pytest.mark.parametrize("dof", [3, 5])
def test_the_diagram_follows_pose_and_parameters(dof, rng):
    q = np.array(FIGURE_POSES[dof]) + rng.uniform(-0.3, 0.3, dof)
    params = dict(bc.numeric_model(dof).params)
    for i in range(1, dof + 1):
        params[f"l{i}"] *= 1.3
        params[f"c{i}"] *= 1.1
    m = bc.numeric_model(dof, params)
    ax, info = diagrams.shape_coordinates(dof, q, params=params)
    check_panel(ax, info, m.positions(q), m.com(q), SHAPE[dof], q, wrapped=False)
    ax, info = diagrams.dh_frames(dof, q, params=params)
    mr = bc.numeric_model(dof, params, coords="relative")
    qr = shape2rel(q)
    check_panel(ax, info, mr.positions(qr), mr.com(qr), DH[dof], qr, wrapped=True)


def test_a_negative_coordinate_sweeps_the_other_way():
    q = np.array(FIGURE_POSES[5])
    q[0] = -0.2                              # the stance knee bent backwards
    _, info = diagrams.shape_coordinates(5, q)
    a = info["arcs"]["q1"]
    assert a["to_deg"] - a["from_deg"] == pytest.approx(math.degrees(0.2))


@pytest.mark.parametrize("dof", [3, 5])
def test_coordinates_figure_has_both_panels(dof):
    fig = diagrams.coordinates_figure(dof)
    a1, a2 = fig.axes
    assert "shape" in a1.get_title() and "DH" in a2.get_title()
    assert fig._suptitle is not None and f"dof-{dof}" in fig._suptitle.get_text()
    assert set(fig.diagram_info) == {"shape", "dh"}
    assert fig.diagram_info["shape"]["arcs"].keys() == SHAPE[dof].keys()
    assert fig.diagram_info["dh"]["arcs"].keys() == DH[dof].keys()
    for ax in fig.axes:
        assert ax.get_legend() is not None


@pytest.mark.parametrize("call,match", [
    (lambda: diagrams.shape_coordinates(4), "unsupported dof 4"),
    (lambda: diagrams.dh_frames(7), "unsupported dof 7"),
    (lambda: diagrams.coordinates_figure(2), "unsupported dof 2"),
    (lambda: diagrams.shape_coordinates("3"), "unsupported dof '3'"),
    (lambda: diagrams.shape_coordinates(3, [0.1, 0.2]), r"q has shape \(2,\), expected \(3,\)"),
    (lambda: diagrams.dh_frames(5, [0.1] * 3), r"q has shape \(3,\), expected \(5,\)"),
    (lambda: diagrams.coordinates_figure(3, [np.nan, 0, 0]), "q contains NaN"),
    (lambda: diagrams.shape_coordinates(3, params={**bc.numeric_model(3).params, "l1": -1.0}),
     "l1=-1.0: a length must be positive"),
])
def test_bad_input_is_a_model_error(call, match):
    with pytest.raises(ModelError, match=match):
        call()
