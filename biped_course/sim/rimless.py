"""The rimless wheel rolling down a slope (McGeer 1990; Coleman, Chatterjee and Ruina
1997): the simplest walker with a return map in closed form.

A point mass m sits at the hub of a wheel without a rim: massless spokes of length l,
2 alpha apart (a wheel of n spokes has alpha = pi / n), on a slope gamma.  One spoke
stands on the ground at a time and the wheel pivots about its tip like an inverted
pendulum; when the next spoke touches the slope the collision is inelastic, the old
spoke leaves the ground and the new one becomes the pivot.

Convention.  The state is x = [theta, omega]: theta is the angle of the stance spoke
from the *vertical* [rad], positive when the hub is ahead of (downhill of) the
contact point, and omega = dtheta/dt [rad/s].  The slope normal sits at theta = gamma,
so a stance phase starts at theta = gamma - alpha (the hub behind the contact point)
and ends at theta = gamma + alpha, when the next spoke touches.  With the angle from
the vertical the stance dynamics is exactly the inverted pendulum

    theta'' = (g / l) sin(theta).

The collision conserves the angular momentum about the new contact point, which gives
omega+ = cos(2 alpha) omega-, and the relabelling theta+ = theta- - 2 alpha.

The section is the post-impact surface theta = gamma - alpha, so the return map acts on
one number, the post-impact rate omega.  Energy conservation over the stance gives

    P(omega) = cos(2 alpha) sqrt(omega^2 + (4 g / l) sin(alpha) sin(gamma)),

defined when the wheel gets over the top (omega > :func:`minimum_speed`).  Its fixed
point is omega* = cot(2 alpha) sqrt((4 g / l) sin(alpha) sin(gamma)) and the slope of
the map there is cos^2(2 alpha): each collision keeps that fraction of the kinetic
energy, whatever the slope.
"""
from __future__ import annotations

import numpy as np

from .. import docs
from ..errors import ModelError, NoImpactError
from .hybrid import HybridSystem

#: the wheel of the chapter: 8 spokes (alpha = pi/8), a slope of 0.08 rad, l = 1 m
DEFAULTS = {"alpha": np.pi / 8, "gamma": 0.08, "l": 1.0, "m": 1.0, "g": 9.81}


def half_angle(spokes):
    """The half-angle alpha = pi / n between two neighbouring spokes of an n-spoke wheel.

    Parameters
    ----------
    spokes : int
        Number of spokes n, at least 3.

    Returns
    -------
    float
        alpha [rad].

    Raises
    ------
    ModelError
        If ``spokes`` is not a whole number of at least 3.
    """
    try:
        n = float(spokes)
    except (TypeError, ValueError):
        raise ModelError(f"rimless wheel: spokes={spokes!r} is not a number") from None
    if not (np.isfinite(n) and n == int(n) and n >= 3):
        raise ModelError(f"rimless wheel: spokes={spokes!r} must be a whole number >= 3 "
                         "(fewer spokes do not make a wheel)")
    return float(np.pi / int(n))


def _check(alpha, gamma, l=1.0, g=9.81, m=1.0):
    """Validate the wheel's parameters; returns them as floats."""
    vals = {}
    for name, v in (("alpha", alpha), ("gamma", gamma), ("l", l), ("g", g), ("m", m)):
        try:
            vals[name] = float(v)
        except (TypeError, ValueError):
            raise ModelError(f"rimless wheel parameter {name}={v!r} is not a number") from None
        if not np.isfinite(vals[name]):
            raise ModelError(f"rimless wheel parameter {name}={v!r} is not finite")
    for name in ("l", "g", "m"):
        if not vals[name] > 0:
            raise ModelError(f"rimless wheel parameter {name}={vals[name]} must be positive")
    a, s = vals["alpha"], vals["gamma"]
    if not 0 < a < np.pi / 2:
        raise ModelError(f"rimless wheel half-angle alpha={a} must lie in (0, pi/2) "
                         "(alpha = pi / spokes, at least 3 spokes)")
    if not 0 <= s < a:
        raise ModelError(f"rimless wheel slope gamma={s} must lie in [0, alpha) = [0, {a:.4g}): "
                         "downhill, and shallow enough for the wheel to stand on two spokes")
    return a, s, vals["l"], vals["g"], vals["m"]


@docs.fill
def rimless_wheel(alpha=DEFAULTS["alpha"], gamma=DEFAULTS["gamma"], l=1.0, m=1.0, g=9.81,
                  spokes=None):
    """The rimless wheel as a :class:`~biped_course.sim.hybrid.HybridSystem`.

    State x = [theta, omega]: the stance spoke's angle from the vertical (positive
    downhill) [rad] and its rate [rad/s].  The flow is the inverted pendulum
    theta'' = (g/l) sin(theta); the guard is theta = gamma + alpha (the next spoke
    touches the slope), crossed going down as gamma + alpha - theta; the reset is
    [theta, omega] -> [theta - 2 alpha, cos(2 alpha) omega] (angular momentum about the
    new contact point conserved, and the new spoke becomes the stance spoke).  A phase
    stops with the status "rolled back" when omega turns negative: the wheel did not
    get over the top and rocks back.

    Parameters
    ----------
    {wheel_alpha} {wheel_gamma} {wheel_l} {wheel_m} {wheel_g}
    spokes : int, optional
        Number of spokes; when given it sets alpha = pi / spokes instead.

    Returns
    -------
    HybridSystem
        Named "rimless wheel", dim 2, with ``step_length`` = 2 l sin(alpha), and the
        parameters as attributes ``alpha``, ``gamma``, ``l``, ``m``, ``g``.

    {wheel_raises}
        Also for fewer than 3 spokes.
    """
    if spokes is not None:
        alpha = half_angle(spokes)
    a, s, l, g, m = _check(alpha, gamma, l, g, m)
    w2 = g / l
    c2 = np.cos(2 * a)

    def flow(t, x):
        return np.array([x[1], w2 * np.sin(x[0])])

    def guard(t, x):
        return s + a - x[0]

    def reset(x):
        return np.array([x[0] - 2 * a, c2 * x[1]])

    def check(t, x):
        return "rolled back" if x[1] < 0 else None

    def step_length(x_event):
        return 2 * l * np.sin(a)

    hs = HybridSystem(flow, guard, reset, check=check, step_length=step_length,
                      dead_time=0.0, t_max=10.0, method="DOP853", rtol=1e-12, atol=1e-12,
                      max_step=0.05, name="rimless wheel", dim=2)
    hs.alpha, hs.gamma, hs.l, hs.m, hs.g = a, s, l, m, g
    return hs


@docs.fill
def section_angle(alpha, gamma):
    """The stance angle just after a collision, theta+ = gamma - alpha (the section).

    Parameters
    ----------
    {wheel_alpha} {wheel_gamma}

    Returns
    -------
    float
        theta+ [rad] (negative: the hub is behind the new contact point).

    {wheel_raises}
    """
    a, s, *_ = _check(alpha, gamma)
    return s - a


@docs.fill
def energy_gain(alpha, gamma, l=1.0, g=9.81):
    """omega-^2 - omega+^2 over one stance phase: (4 g / l) sin(alpha) sin(gamma).

    From energy conservation, 1/2 l omega^2 + g cos(theta) constant per unit mass,
    between theta = gamma - alpha and gamma + alpha.

    Parameters
    ----------
    {wheel}

    Returns
    -------
    float
        The gain in squared angular velocity [rad^2/s^2].

    {wheel_raises}
    """
    a, s, l, g, _ = _check(alpha, gamma, l, g)
    return 4 * g / l * np.sin(a) * np.sin(s)


@docs.fill
def minimum_speed(alpha, gamma, l=1.0, g=9.81):
    """The least post-impact rate that carries the hub over the top of the spoke.

    The hub must climb from theta = gamma - alpha to the vertical, theta = 0:
    omega+ > sqrt((2 g / l) (1 - cos(alpha - gamma))).  At exactly this rate the wheel
    creeps up to the upright position forever; below it, it rolls back.

    Parameters
    ----------
    {wheel}

    Returns
    -------
    float
        omega_min [rad/s].

    {wheel_raises}
    """
    a, s, l, g, _ = _check(alpha, gamma, l, g)
    return float(np.sqrt(2 * g / l * (1 - np.cos(a - s))))


@docs.fill
def return_map(omega, alpha, gamma, l=1.0, g=9.81):
    """The closed-form return map on the post-impact rate: omega_(k+1) = P(omega_k).

    P(omega) = cos(2 alpha) sqrt(omega^2 + (4 g / l) sin(alpha) sin(gamma)): energy
    conservation over the stance (:func:`energy_gain`), then the collision
    omega+ = cos(2 alpha) omega-.

    Parameters
    ----------
    omega : float or array_like
        Post-impact rate(s) omega_k [rad/s].
    {wheel}

    Returns
    -------
    float or ndarray
        omega_(k+1) [rad/s], of the shape of ``omega``; NaN where omega_k is not above
        :func:`minimum_speed`: the wheel does not get over the top, rolls back and
        never reaches the next collision, so the map is not defined there.  (With
        alpha >= pi/4, cos(2 alpha) <= 0 and the collision stops or reverses the wheel:
        the value returned is then <= 0, itself outside the map's domain.)

    {wheel_raises}
    """
    a, s, l, g, _ = _check(alpha, gamma, l, g)
    w = np.asarray(omega, float)
    wmin = minimum_speed(a, s, l, g)
    with np.errstate(invalid="ignore"):
        out = np.where(w > wmin, np.cos(2 * a) * np.sqrt(w * w + energy_gain(a, s, l, g)),
                       np.nan)
    return float(out) if out.ndim == 0 else out


@docs.fill
def map_slope(omega, alpha, gamma, l=1.0, g=9.81):
    """dP/domega = cos(2 alpha) omega / sqrt(omega^2 + (4 g / l) sin(alpha) sin(gamma)).

    Parameters
    ----------
    omega : float or array_like
        Post-impact rate(s) [rad/s].
    {wheel}

    Returns
    -------
    float or ndarray
        The slope of the map (dimensionless); NaN where the map is not defined
        (see :func:`return_map`).

    {wheel_raises}
    """
    a, s, l, g, _ = _check(alpha, gamma, l, g)
    w = np.asarray(omega, float)
    wmin = minimum_speed(a, s, l, g)
    with np.errstate(invalid="ignore"):
        out = np.where(w > wmin, np.cos(2 * a) * w / np.sqrt(w * w + energy_gain(a, s, l, g)),
                       np.nan)
    return float(out) if out.ndim == 0 else out


@docs.fill
def fixed_point(alpha, gamma, l=1.0, g=9.81):
    """The rolling gait: omega* = cot(2 alpha) sqrt((4 g / l) sin(alpha) sin(gamma)).

    The positive root of omega^2 = cos^2(2 alpha) (omega^2 + (4 g / l) sin(alpha)
    sin(gamma)).  It is a gait only if the wheel started at omega* gets over the top,
    omega* > :func:`minimum_speed`; that needs alpha < pi/4 (at least 5 spokes) and a
    slope steep enough.

    Parameters
    ----------
    {wheel}

    Returns
    -------
    float
        omega* [rad/s], the post-impact rate of the period-one rolling gait.

    {wheel_raises}
    NoImpactError
        When no rolling gait exists, with the reason: alpha >= pi/4 (the collision
        stops or reverses the wheel), gamma = 0 (no energy comes in), or omega* below
        the minimum speed (the slope is too shallow: from omega* the wheel rolls back
        before the next collision; it comes to rest instead).
    """
    a, s, l, g, _ = _check(alpha, gamma, l, g)
    if np.cos(2 * a) <= 1e-12:          # a square wheel's cos(pi/2) rounds to 6e-17
        raise NoImpactError(f"rimless wheel with alpha={a:.4g} >= pi/4: cos(2 alpha) <= 0, "
                            "the collision stops or reverses the wheel, so it has no rolling "
                            "gait (it needs at least 5 spokes)")
    if s == 0:
        raise NoImpactError("rimless wheel on a level slope (gamma = 0): nothing replaces the "
                            "energy each collision loses, so it has no rolling gait")
    w = float(np.sqrt(energy_gain(a, s, l, g)) / np.tan(2 * a))
    wmin = minimum_speed(a, s, l, g)
    if not w > wmin:
        raise NoImpactError(f"rimless wheel: the candidate fixed point omega*={w:.4g} rad/s is "
                            f"not above the minimum speed {wmin:.4g} rad/s needed to get over "
                            f"the top: the slope gamma={s:.4g} is too shallow for alpha={a:.4g}, "
                            "and the wheel comes to rest instead of rolling")
    return w


@docs.fill
def fixed_point_slope(alpha, gamma, l=1.0, g=9.81):
    """The slope of the return map at its fixed point: P'(omega*) = cos^2(2 alpha).

    Also the fraction of kinetic energy a collision keeps.  It lies in (0, 1), so the
    rolling gait is stable whenever it exists.

    Parameters
    ----------
    {wheel}

    Returns
    -------
    float
        P'(omega*), the only eigenvalue of the return map on the section.

    {wheel_raises}
    NoImpactError
        When no rolling gait exists (see :func:`fixed_point`).
    """
    fixed_point(alpha, gamma, l, g)
    return float(np.cos(2 * alpha) ** 2)


@docs.fill
def step_time(omega, alpha, gamma, l=1.0, g=9.81):
    """The duration of one stance phase started at the post-impact rate ``omega``.

    T = integral of dtheta / omega(theta) from gamma - alpha to gamma + alpha, with
    omega(theta)^2 = omega^2 + (2 g / l) (cos(gamma - alpha) - cos(theta)) (energy
    conservation); evaluated by quadrature.

    Parameters
    ----------
    omega : float
        Post-impact rate [rad/s], above :func:`minimum_speed`.
    {wheel}

    Returns
    -------
    float
        The step time [s].

    {wheel_raises}
    NoImpactError
        If ``omega`` is not above the minimum speed (the step never ends).
    """
    from scipy.integrate import quad
    a, s, l, g, _ = _check(alpha, gamma, l, g)
    w = float(omega)
    wmin = minimum_speed(a, s, l, g)
    if not w > wmin:
        raise NoImpactError(f"rimless wheel: omega={w:.4g} rad/s is not above the minimum "
                            f"speed {wmin:.4g} rad/s, the wheel does not reach the next collision")
    c0 = np.cos(s - a)
    T, _ = quad(lambda th: 1.0 / np.sqrt(w * w + 2 * g / l * (c0 - np.cos(th))), s - a, s + a,
                epsabs=1e-13, epsrel=1e-12, limit=200)
    return float(T)


@docs.fill
def collision_loss(omega_minus, alpha, l=1.0, m=1.0):
    """Kinetic energy a collision takes: 1/2 m l^2 omega-^2 sin^2(2 alpha).

    Parameters
    ----------
    omega_minus : float or array_like
        Pre-impact rate [rad/s].
    {wheel_alpha} {wheel_l} {wheel_m}

    Returns
    -------
    float or ndarray
        The energy lost [J].

    {wheel_raises}
    """
    a, _, l, _, m = _check(alpha, 0.0, l, 9.81, m)
    w = np.asarray(omega_minus, float)
    out = 0.5 * m * l * l * w * w * np.sin(2 * a) ** 2
    return float(out) if out.ndim == 0 else out


@docs.fill
def potential_per_step(alpha, gamma, l=1.0, m=1.0, g=9.81):
    """Potential energy released by one step: the hub drops 2 l sin(alpha) sin(gamma).

    Parameters
    ----------
    {wheel_alpha} {wheel_gamma} {wheel_l} {wheel_m} {wheel_g}

    Returns
    -------
    float
        m g 2 l sin(alpha) sin(gamma) [J].

    {wheel_raises}
    """
    a, s, l, g, m = _check(alpha, gamma, l, g, m)
    return float(2 * m * g * l * np.sin(a) * np.sin(s))
