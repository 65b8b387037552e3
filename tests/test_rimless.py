"""The rimless wheel: its closed-form return map, fixed point and slope against the
generic HybridSystem and poincare.fixed_point, the energy bookkeeping, and bad input."""
import numpy as np
import pytest

from biped_course.errors import ModelError, NoImpactError
from biped_course.sim import poincare
from biped_course.sim import rimless as rw

#: (alpha, gamma, l, g): the chapter's wheel, and others
WHEELS = [
    (np.pi / 8, 0.08, 1.0, 9.81),
    (np.pi / 10, 0.06, 0.7, 9.81),
    (np.pi / 6, 0.2, 1.3, 3.7),
]


def energy(x, l, m, g):
    """Kinetic plus potential energy of the hub, relative to the stance contact."""
    return 0.5 * m * l * l * x[1] ** 2 + m * g * l * np.cos(x[0])


@pytest.mark.parametrize("alpha, gamma, l, g", WHEELS)
def test_closed_form_map_matches_one_integrated_step(alpha, gamma, l, g):
    hs = rw.rimless_wheel(alpha, gamma, l=l, g=g)
    th0 = rw.section_angle(alpha, gamma)
    wmin = rw.minimum_speed(alpha, gamma, l, g)
    for omega in (wmin * 1.02, wmin * 1.5, 2.0 * wmin + 1.0, 5.0):
        x1, T = hs.return_map([th0, omega])
        assert abs(x1[0] - th0) < 1e-12                     # back on the section
        assert abs(x1[1] - rw.return_map(omega, alpha, gamma, l, g)) < 1e-8
        assert abs(T - rw.step_time(omega, alpha, gamma, l, g)) < 1e-8


@pytest.mark.parametrize("alpha, gamma, l, g", WHEELS)
def test_closed_form_fixed_point_and_slope_match_newton(alpha, gamma, l, g):
    hs = rw.rimless_wheel(alpha, gamma, l=l, g=g)
    w = rw.fixed_point(alpha, gamma, l, g)
    fp = poincare.fixed_point(hs, [rw.section_angle(alpha, gamma), 1.3 * w])
    assert abs(fp.x[1] - w) < 1e-8
    assert abs(fp.x[0] - rw.section_angle(alpha, gamma)) < 1e-10
    # one eigenvalue on the (one-dimensional) section: the slope cos^2(2 alpha)
    assert fp.eigenvalues.shape == (1,)
    assert abs(fp.eigenvalues[0] - rw.fixed_point_slope(alpha, gamma, l, g)) < 1e-6
    assert abs(rw.fixed_point_slope(alpha, gamma, l, g) - np.cos(2 * alpha) ** 2) < 1e-15
    # and the structural zero of the full 2 x 2 Jacobian
    assert np.sort(np.abs(fp.eigenvalues_full))[0] < 1e-6
    assert abs(fp.period - rw.step_time(w, alpha, gamma, l, g)) < 1e-8
    assert abs(fp.step_length - 2 * l * np.sin(alpha)) < 1e-15
    assert fp.stable


def test_map_and_slope_formulas():
    a, s = np.pi / 8, 0.08
    w = rw.fixed_point(a, s)
    assert abs(rw.return_map(w, a, s) - w) < 1e-14
    # the slope formula against a central difference, at and away from the fixed point
    for om in (w, 1.7, 3.0):
        h = 1e-6
        fd = (rw.return_map(om + h, a, s) - rw.return_map(om - h, a, s)) / (2 * h)
        assert abs(rw.map_slope(om, a, s) - fd) < 1e-8
    assert abs(rw.map_slope(w, a, s) - rw.fixed_point_slope(a, s)) < 1e-14
    # vectorized, NaN below the minimum speed
    out = rw.return_map([0.5, 2.0], a, s)
    assert np.isnan(out[0]) and np.isfinite(out[1])
    assert np.isnan(rw.map_slope(0.5, a, s))
    # the map is affine in omega^2 with slope cos^2(2 alpha): iterates converge globally
    om = 4.0
    for _ in range(60):
        om = rw.return_map(om, a, s)
    assert abs(om - w) < 1e-12


@pytest.mark.parametrize("alpha, gamma, l, g", WHEELS)
def test_energy_lost_at_collision_equals_potential_released_per_step(alpha, gamma, l, g):
    m = 2.5
    w = rw.fixed_point(alpha, gamma, l, g)
    w_minus = w / np.cos(2 * alpha)
    loss = rw.collision_loss(w_minus, alpha, l, m)
    assert abs(loss - rw.potential_per_step(alpha, gamma, l, m, g)) < 1e-12
    # the same from the simulated step: energy is conserved over the stance, and the
    # hub's drop in height per step pays for the collision
    hs = rw.rimless_wheel(alpha, gamma, l=l, m=m, g=g)
    x0 = np.array([rw.section_angle(alpha, gamma), w])
    ph = hs.phase(x0)
    assert ph.status == "impact"
    assert abs(energy(ph.x_event, l, m, g) - energy(x0, l, m, g)) < 1e-9
    x1 = hs.reset(ph.x_event)
    lost = 0.5 * m * l * l * (ph.x_event[1] ** 2 - x1[1] ** 2)
    drop = m * g * hs.step_length(ph.x_event) * np.sin(gamma)
    assert abs(lost - drop) < 1e-8
    assert abs(lost - loss) < 1e-8


def test_too_slow_a_wheel_rolls_back():
    a, s = np.pi / 8, 0.08
    hs = rw.rimless_wheel(a, s)
    wmin = rw.minimum_speed(a, s)
    with pytest.raises(NoImpactError, match="rolled back"):
        hs.return_map([rw.section_angle(a, s), 0.98 * wmin])
    with pytest.raises(NoImpactError, match="minimum speed"):
        rw.step_time(0.98 * wmin, a, s)
    # just above the minimum the wheel gets over the top, slowly
    x1, T = hs.return_map([rw.section_angle(a, s), 1.001 * wmin])
    assert T > rw.step_time(2 * wmin, a, s)


def test_spokes_set_the_half_angle():
    assert rw.half_angle(8) == pytest.approx(np.pi / 8)
    hs = rw.rimless_wheel(spokes=10, gamma=0.05)
    assert hs.alpha == pytest.approx(np.pi / 10) and hs.dim == 2


@pytest.mark.parametrize("kw, culprit", [
    (dict(m=0.0), "m=0"),
    (dict(m=-1.0), "m=-1"),
    (dict(l=0.0), "l=0"),
    (dict(g=-9.81), "g=-9.81"),
    (dict(alpha=0.0), "alpha=0"),
    (dict(alpha=np.pi / 2, gamma=0.1), "alpha="),
    (dict(alpha=2.0), "alpha=2"),
    (dict(gamma=-0.01), "gamma=-0.01"),
    (dict(alpha=0.3, gamma=0.3), "gamma=0.3"),
    (dict(alpha=0.3, gamma=0.5), "gamma=0.5"),
    (dict(spokes=2), "spokes=2"),
    (dict(spokes=5.5), "spokes=5.5"),
    (dict(spokes="many"), "spokes='many'"),
    (dict(l="long"), "l='long'"),
    (dict(gamma=np.nan), "gamma=nan"),
])
def test_bad_parameters_raise_model_error_naming_the_culprit(kw, culprit):
    with pytest.raises(ModelError, match=culprit.replace("(", r"\(")):
        rw.rimless_wheel(**kw)


def test_closed_form_functions_check_their_parameters():
    with pytest.raises(ModelError, match="alpha"):
        rw.return_map(1.0, -0.1, 0.0)
    with pytest.raises(ModelError, match="gamma"):
        rw.fixed_point(np.pi / 8, np.pi / 8)
    with pytest.raises(ModelError, match="l="):
        rw.minimum_speed(np.pi / 8, 0.08, l=-1.0)
    with pytest.raises(ModelError, match="m="):
        rw.collision_loss(1.0, np.pi / 8, m=0.0)


@pytest.mark.parametrize("alpha, gamma, reason", [
    (np.pi / 4, 0.1, "pi/4"),             # 4 spokes: the collision stops the wheel
    (np.pi / 3, 0.1, "pi/4"),             # 3 spokes: it reverses it
    (np.pi / 8, 0.0, "level"),            # nothing pays for the collisions
    (np.pi / 8, 0.01, "too shallow"),     # omega* below the speed to get over the top
])
def test_no_rolling_gait_is_reported_with_the_reason(alpha, gamma, reason):
    with pytest.raises(NoImpactError, match=reason):
        rw.fixed_point(alpha, gamma)
    with pytest.raises(NoImpactError, match=reason):
        rw.fixed_point_slope(alpha, gamma)
