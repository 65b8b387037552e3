"""Every graded check of ``biped_course.course.exercises``, called both ways round.

The table ``CASES`` holds, for each public ``check_*`` function, a right answer that
this file recomputes itself from the textbook formula (a derivation written out here,
never a value read back from the check or from the package function the check builds
its reference with), which the check must accept with a verdict starting with
"\u2714", and the wrong answers a student typically gives (a sign error, a transposed
matrix, a forgotten term, the thesis's printed value, Euler for RK4, plain iteration
for Newton, ...), which it must refuse with a verdict starting with "\u2718".  So a bug
in a check's reference (say ``Az + Bz K`` for ``Az - Bz K``) refuses the right answer
here.  A meta-test keeps the table complete: a new check without a row fails.
"""
import contextlib
import functools
import inspect
import io
import re
from math import comb, factorial
from unittest import mock

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
import sympy as sp  # noqa: E402

import biped_course as bc  # noqa: E402
from biped_course import gait  # noqa: E402
from biped_course.control import lqr  # noqa: E402
from biped_course.course import exercises as ex  # noqa: E402

OK, NO = "\u2714", "\u2718"


def cached(fn):
    """functools.cache, with whatever the computation prints kept out of the verdicts."""
    @functools.cache
    @functools.wraps(fn)
    def quiet(*args):
        with contextlib.redirect_stdout(io.StringIO()):
            return fn(*args)
    return quiet


# -- chapter 1: coordinates ------------------------------------------------------------
#: the thesis's dof-3 initial pose (2.22) and leg length [rad, m]
THESIS_Q0, THESIS_L1 = np.array([0.93, 0.84, 0.16]) * np.pi, 1.0
POSE5 = np.array([0.1, 2.9, 3.4, 0.5, 0.2])


def _u(psi):
    """A unit link at the angle psi, measured clockwise from the upward vertical."""
    return np.array([np.sin(psi), np.cos(psi)])


def _hip3(q, l1, torso=True):
    """(2.22): the hip is l1 up the stance leg, whose absolute angle is q1 + q3."""
    return -l1 * _u(q[0] + (q[2] if torso else 0.0))


def _psi5(q):
    """Absolute link angles of the dof-5 shape coordinates: stance shin, stance thigh,
    swing thigh, swing shin, torso."""
    q1, q2, q3, q4, q5 = q
    return np.array([q1 + q2 + q5, q2 + q5, q3 + q5, q3 + q4 + q5, q5])


def _shape_to_dh(q, knee_sign=1.0):
    """DH angles from the geometry, not from (2.25): a DH angle is the link's absolute
    angle (counter-clockwise from +x) minus its parent's.  The chain runs from the
    stance foot up the stance leg (links pointing against u(psi)), then down the swing
    leg (along u(psi)); the torso hangs on the stance thigh."""
    psi = _psi5(q)
    phi = np.r_[-np.pi / 2 - psi[:2], np.pi / 2 - psi[2:]]
    theta = phi - np.r_[0.0, phi[0], phi[1], phi[2], phi[1]]
    theta[3] *= knee_sign
    return theta


def _points5(q, l):
    """Stance knee, hip, swing knee and swing foot of the dof-5 robot (stance foot at 0)."""
    psi = _psi5(q)
    knee = -l[0] * _u(psi[0])
    hip = knee - l[1] * _u(psi[1])
    sknee = hip + l[2] * _u(psi[2])
    return knee, hip, sknee, sknee + l[3] * _u(psi[3])


def _swing_foot(q, l):
    return _points5(q, l)[3]


# -- chapter 2: Lagrange -----------------------------------------------------------------
D11_RIGHT = "J1 + m1*(l1 - c1)**2 + (m2 + m3)*l1**2"


def _compass_D_G(q, p, coupling=1.0, gravity=1.0, swap_ab=False):
    """The compass gait from its three point masses, by (2.30)-(2.31): D = sum m J'J,
    G = dV/dq.  q = [theta_ns, theta_s] from the vertical; the stance leg's mass is a
    from the foot, the swing leg's b from the hip, l = a + b."""
    tn, ts = q
    m, mH, a, b, g = p["m"], p["m_H"], p["a"], p["b"], p["g"]
    if swap_ab:
        a, b = b, a
    l = a + b
    # positions: stance mass a u(ts), hip l u(ts), swing mass l u(ts) - b u(tn);
    # the Jacobians d/d[tn, ts] of u(x) = [sin x, cos x] are u'(x) = [cos x, -sin x]
    du = lambda x: np.array([np.cos(x), -np.sin(x)])           # noqa: E731
    J = [np.column_stack([np.zeros(2), a * du(ts)]),
         np.column_stack([np.zeros(2), l * du(ts)]),
         np.column_stack([-b * du(tn), l * du(ts)])]
    masses = [m, mH, m]
    D = sum(mi * Ji.T @ Ji for mi, Ji in zip(masses, J))
    D[0, 1] *= coupling
    D[1, 0] *= coupling
    G = sum(mi * g * Ji[1] for mi, Ji in zip(masses, J))     # dV/dq = sum m g dy/dq
    return D, gravity * G


def _dD(D, q, h=1e-6):
    """dD[i] = dD/dq_i by central differences."""
    n = len(q)
    out = np.empty((n, n, n))
    for i in range(n):
        e = np.zeros(n)
        e[i] = h
        out[i] = (np.asarray(D(q + e)) - np.asarray(D(q - e))) / (2 * h)
    return out


def _christoffel(D, q, dq, third_term=True):
    """(2.33): C_kj = sum_i c_ijk dq_i, c_ijk = (dD_kj/dq_i + dD_ki/dq_j - dD_ij/dq_k) / 2."""
    q, dq = np.asarray(q, float), np.asarray(dq, float)
    n = len(q)
    dD = _dD(D, q)
    C = np.zeros((n, n))
    for k in range(n):
        for j in range(n):
            C[k, j] = 0.5 * sum((dD[i][k, j] + dD[j][k, i]
                                 - (dD[k][i, j] if third_term else 0.0)) * dq[i]
                                for i in range(n))
    return C


# -- chapter 3: impact -------------------------------------------------------------------
def _impact_solve(model, q, dq, sign=-1.0):
    """(2.66)-(2.67): [[D_e, -E2'], [E2, 0]] [dq_e+; F] = [D_e [dq; 0; 0]; 0].

    Returns dq_e+ (n + 2 entries, the stance foot's velocity last) and the impulse F."""
    n = len(q)
    De, E2 = np.asarray(model.Di(q)), np.asarray(model.J_end(q))
    A = np.block([[De, sign * E2.T], [E2, np.zeros((2, 2))]])
    sol = np.linalg.solve(A, np.r_[De @ np.r_[dq, 0.0, 0.0], 0.0, 0.0])
    return sol[:n + 2], sol[n + 2:]


def _impact_map(model, q, dq, sign=-1.0, relabel=True, relabel_dq=True):
    """The impact, then the relabelling (2.71)-(2.72): q+ = Q q + Pi, dq+ = Q dq_e+[:n]."""
    n = len(q)
    dqe, F = _impact_solve(model, q, dq, sign)
    q_plus = model.Q @ q + model.Pi if relabel else q
    return q_plus, (model.Q @ dqe[:n] if relabel_dq else dqe[:n]), F


def _friction_ratio():
    m, q, dq = ex.impact_case()
    _, F = _impact_solve(m, q, dq)
    return abs(F[0] / F[1]), F


#: exercise 3.3's case: the torso leans 0.2 rad, the rates before the impact, the floor's mu
LEAN, DQ_DESIGN, MU_DESIGN = 0.2, np.array([0.6, 1.0, -0.2]), 0.6


def _step_feasible(L):
    """Exercise 3.3: legs spread so that the feet are L apart; the impulse pushes up,
    stays in the cone of mu = 0.6, and the trailing foot lifts off."""
    m, _, _ = ex.impact_case()
    a = np.arcsin(L / (2 * m.params["l1"]))
    dqe, F = _impact_solve(m, np.array([np.pi + a - LEAN, np.pi - a - LEAN, LEAN]), DQ_DESIGN)
    return bool(F[1] > 0 and abs(F[0] / F[1]) < MU_DESIGN and dqe[-1] > 0)


@cached
def _step_range():
    """The feasible interval by a grid over (0, 2 l) and a bisection of each end."""
    Ls = np.linspace(0.01, 1.6, 200)
    good = np.flatnonzero([_step_feasible(L) for L in Ls])

    def edge(inside, outside):
        for _ in range(40):
            mid = 0.5 * (inside + outside)
            inside, outside = (mid, outside) if _step_feasible(mid) else (inside, mid)
        return inside
    return edge(Ls[good[0]], Ls[good[0] - 1]), edge(Ls[good[-1]], Ls[good[-1] + 1])


# -- chapter 4: Lie derivatives ------------------------------------------------------------
def _lie_derivative(h, f, x, use_f=True):
    """(2.98): L_f h = sum_i dh/dx_i f_i."""
    return sum(sp.diff(h, xi) * (fi if use_f else 1) for xi, fi in zip(x, f))


def _relative_degree(h, f, g, x, simplify=True, first=1):
    """The smallest r with L_g L_f^(r-1) h not identically zero; None if no r <= n."""
    Lk = h
    for k in range(1, len(x) + 1):
        e = _lie_derivative(Lk, g, x)
        if (sp.simplify(e) if simplify else e) != 0:
            return k - 1 + first
        Lk = _lie_derivative(Lk, f, x)
    return None


def _io_law(model, out, q, dq, v, sign=-1.0, curvature=True, drift=True):
    """(2.107): u = (L_g L_f h)^-1 (v - L_f^2 h), with L_g L_f h = H D^-1 B and
    L_f^2 h = (dH/dt) dq - H D^-1 (C dq + G)."""
    _, _, H, curv = out.evaluate(q, dq)
    D = np.asarray(model.D(q))
    A = H @ np.linalg.solve(D, model.B)
    Lf2 = (curv if curvature else 0.0) - H @ np.linalg.solve(D, model.h(q, dq))
    return np.linalg.solve(A, v + sign * Lf2 if drift else v)


# -- chapter 5: LQR ---------------------------------------------------------------------------
Z_MAX, V_MAX = [0.2, 2.0, 0.05, 0.5], [10.0, 40.0]        # exercise 5.1's bounds


def _block_gain(y_max, ydot_max, v_max):
    """(2.129)-(2.131) for y'' = v with Bryson's q1 = 1/y_max^2, q2 = 1/ydot_max^2,
    r = 1/v_max^2: K = [sqrt(q1/r), sqrt(q2/r + 2 sqrt(q1/r))]."""
    q1, q2, r = 1 / y_max ** 2, 1 / ydot_max ** 2, 1 / v_max ** 2
    k1 = np.sqrt(q1 / r)
    return np.array([k1, np.sqrt(q2 / r + 2 * k1)])


def _lqr_gain(z_max, v_max, bryson=lambda x: x):
    K = np.zeros((2, 4))
    for i in range(2):
        K[i, 2 * i:2 * i + 2] = _block_gain(bryson(z_max[2 * i]), bryson(z_max[2 * i + 1]),
                                            bryson(v_max[i]))
    return K


def _chain_AB():
    """Two double integrators z = [y1, y1', y2, y2'], v = [v1, v2] (2.119), built here."""
    A = np.kron(np.eye(2), [[0.0, 1.0], [0.0, 0.0]])
    B = np.kron(np.eye(2), [[0.0], [1.0]])
    return A, B


def _poles(K, sign=-1.0):
    A, B = _chain_AB()
    return np.linalg.eigvals(A + sign * B @ np.asarray(K, float))


#: exercise 5.4's statement: errors, settling times [s], effort bound, band
Y0, T_SPEC, V_BOUND, BAND = (0.1, 0.2), (0.25, 0.35), 40.0, 0.02


def _bounds_for(omega, zeta, y_max):
    """Bryson bounds of a block with k1 = omega^2 = v/y and k2 = 2 zeta omega:
    k2^2 = v^2 / ydot^2 + 2 k1 gives ydot = v / (omega sqrt(4 zeta^2 - 2))."""
    v = omega ** 2 * y_max
    return y_max, v / (omega * np.sqrt(4 * zeta ** 2 - 2)), v


def _block_response(k, y0, T=1.5, dt=1e-3):
    """The 2 % settling time and the peak |v| of y'' = -k1 y - k2 y' from y0 at rest."""
    from scipy.linalg import expm
    E = expm(np.array([[0.0, 1.0], [-k[0], -k[1]]]) * dt)
    z = np.empty((int(round(T / dt)) + 1, 2))
    z[0] = y0, 0.0
    for i in range(1, len(z)):
        z[i] = E @ z[i - 1]
    out = np.flatnonzero(np.abs(z[:, 0]) > BAND * y0)
    ts = np.inf if out[-1] == len(z) - 1 else (out[-1] + 1) * dt
    return ts, np.abs(z @ k).max()


def _settling_design(zeta=None, check=False):
    """omega_n = 19 and 13 rad/s (below sqrt(40 / y0): the peak effort omega_n^2 y0 is at
    t = 0), zeta = 0.85 and 0.8 (settles in about 3.8 / omega_n, critical damping in
    5.8 / omega_n); with ``check``, the spec is confirmed by the simulation here."""
    b1 = _bounds_for(19.0, zeta or 0.85, Y0[0])
    b2 = _bounds_for(13.0, zeta or 0.80, Y0[1])
    if check:
        for i, b in enumerate((b1, b2)):
            ts, vpk = _block_response(_block_gain(*b), Y0[i])
            assert ts <= T_SPEC[i] and vpk <= V_BOUND, (i, ts, vpk)
    return [b1[0], b1[1], b2[0], b2[1]], [b1[2], b2[2]]


def _di_lqr(q1, q2, r, root=1.0, sqrt=True, divide=True):
    """The Riccati equation (2.129) of y'' = v entry by entry: (1,1) q1 - p12^2/r = 0,
    (2,2) 2 p12 + q2 - p22^2/r = 0, (1,2) p11 - p12 p22/r = 0; K = R^-1 B' P (2.130)."""
    p12 = root * (np.sqrt(q1 * r) if sqrt else q1 * r)
    p22 = np.sqrt(max(r * (q2 + 2 * p12), 0.0))
    P = np.array([[p12 * p22 / r, p12], [p12, p22]])
    return np.array([p12, p22]) / (r if divide else 1.0), P


# -- chapter 6: simulation ------------------------------------------------------------------
def _rk4_limit(lam=-100.0):
    """|R(z)| = 1 for real z < 0 with R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24 > 0, so
    R(z) = 1: z (z^3 + 4 z^2 + 12 z + 24) = 0, the cubic's real root, Ts = z / lam."""
    z = [r.real for r in np.roots([1, 4, 12, 24]) if abs(r.imag) < 1e-9][0]
    return z / lam


@cached
def _walk3_gait():
    """walk3 walked 40 steps, and its period-one gait by Newton on the return map."""
    from biped_course.sim import poincare
    w = gait.build("walk3")
    r = w.walk(40, w.gait["q0"], w.gait["dq0"], progress=False)
    fp = poincare.fixed_point(w.hybrid_system(), r.x_final)
    return r, fp


def _step_period():
    """The converged step period: the fixed point's, which the walk's last impacts
    confirm (the time between them, not a step record's duration)."""
    r, fp = _walk3_gait()
    assert abs(np.diff(r.impact_times)[-1] - fp.period) < 1e-4
    return fp.period


def _rk4(f, t, x, dt, stage_times=True, weights=(1, 2, 2, 1)):
    """One classical Runge-Kutta step."""
    tt = (lambda s: t + s) if stage_times else (lambda s: t)      # noqa: E731
    k1 = f(t, x)
    k2 = f(tt(dt / 2), x + dt / 2 * k1)
    k3 = f(tt(dt / 2), x + dt / 2 * k2)
    k4 = f(tt(dt), x + dt * k3)
    w = np.asarray(weights, float)
    return x + dt / w.sum() * (w[0] * k1 + w[1] * k2 + w[2] * k3 + w[3] * k4)


TORSO_SPEED = 0.9                                  # exercise 6.4's target [m/s]


def _walk3_lean_speed(torso):
    """walk3 with its torso lean changed: the speed of its last three of 20 steps."""
    g = gait.spec("walk3").gait(torso=float(torso))
    r = gait.build(g).walk(20, g["q0"], g["dq0"], progress=False)
    assert r.n_steps == 20, r.stop_reason
    return r.step_lengths[-3:].sum() / r.step_times[-3:].sum()


@cached
def _torso_for_speed():
    from scipy.optimize import brentq
    return brentq(lambda a: _walk3_lean_speed(a) - TORSO_SPEED, 0.2, 0.35, xtol=1e-3)


# -- chapter 7: Poincare --------------------------------------------------------------------
def _jacobian(P, x, eps=1e-6):
    x = np.atleast_1d(np.asarray(x, float))
    J = np.empty((len(x), len(x)))
    for i in range(len(x)):
        e = np.zeros(len(x))
        e[i] = eps * max(1.0, abs(x[i]))
        J[:, i] = (np.atleast_1d(P(x + e)) - np.atleast_1d(P(x - e))) / (2 * e[i])
    return J


def _fd_stability(P, x_star):
    rho = float(np.abs(np.linalg.eigvals(_jacobian(P, x_star))).max())
    return rho, bool(rho < 1)


def _fd_stability_real_part(P, x_star):
    rho = float(np.abs(np.linalg.eigvals(_jacobian(P, x_star)).real).max())
    return rho, bool(rho < 1)


def _newton(P, w0, minus_one=True, tol=1e-12, h=1e-6):
    """Newton on F(w) = P(w) - w, F'(w) = P'(w) - 1 by a central difference."""
    w = float(w0)
    for _ in range(40):
        F = P(w) - w
        if abs(F) < tol:
            break
        w -= F / ((P(w + h) - P(w - h)) / (2 * h) - (1.0 if minus_one else 0.0))
    return w


#: exercise 7.3: the 8-spoke wheel (spokes 1 m), g, and the target average speed [m/s]
ALPHA8, G, WHEEL_SPEED = np.pi / 8, 9.81, 1.2


def _wheel_rate(gamma, alpha=ALPHA8, l=1.0):
    """The rolling gait's post-impact rate: over a stance theta goes from gamma - alpha to
    gamma + alpha and the hub drops by l (cos(gamma - alpha) - cos(gamma + alpha)), so
    omega-^2 = omega+^2 + (2 g / l) (cos(gamma - alpha) - cos(gamma + alpha)); the
    collision keeps omega+ = cos(2 alpha) omega- (angular momentum about the new spoke)."""
    c2 = np.cos(2 * alpha) ** 2
    return np.sqrt(c2 * 2 * G / l * (np.cos(gamma - alpha) - np.cos(gamma + alpha)) / (1 - c2))


def _wheel_speed(gamma, alpha=ALPHA8, l=1.0, stride=2.0):
    """Step length stride l sin(alpha) over the step time, the integral of dtheta / omega."""
    from scipy.integrate import quad
    w = _wheel_rate(gamma, alpha, l)
    rate = lambda th: np.sqrt(w ** 2 + 2 * G / l * (np.cos(gamma - alpha) - np.cos(th)))  # noqa
    T = quad(lambda th: 1 / rate(th), gamma - alpha, gamma + alpha, epsabs=1e-13)[0]
    return stride * l * np.sin(alpha) / T


@cached
def _wheel_slope(what="speed"):
    from scipy.optimize import brentq
    f = {"speed": lambda s: _wheel_speed(s) - WHEEL_SPEED,
         "rate": lambda s: _wheel_rate(s) - WHEEL_SPEED,
         "half_stride": lambda s: _wheel_speed(s, stride=1.0) - WHEEL_SPEED}[what]
    return brentq(f, 0.08, 0.38, xtol=1e-12)


# -- chapter 8: zero dynamics -------------------------------------------------------------
def _bezier(alpha, s, binomials=True, factor=True):
    """b(s) = sum_k alpha_k C(M,k) s^k (1-s)^(M-k); db/ds = M sum_k (alpha_(k+1) - alpha_k)
    C(M-1,k) s^k (1-s)^(M-1-k)."""
    alpha = np.asarray(alpha, float)
    M = alpha.shape[1] - 1
    k = np.arange(M + 1)
    C = np.array([comb(M, j) for j in k], float) if binomials else np.ones(M + 1)
    b = alpha @ (C * s ** k * (1 - s) ** (M - k))
    if M == 0:
        return b, np.zeros_like(b)
    k1 = np.arange(M)
    C1 = np.array([comb(M - 1, j) for j in k1], float)
    db = np.diff(alpha, axis=1) @ (C1 * s ** k1 * (1 - s) ** (M - 1 - k1))
    return b, (M if factor else 1) * db


def _surface_state(out, s):
    """The pose and the velocity (at theta_dot = 1) on the surface y = 0 at phase s:
    [H0; c] q = [b(s); theta(s) - theta0], and [H; c] dq = [0; 1] with
    H = H0 - (db/ds / (theta_end - theta_start)) c'."""
    span = out.theta_end - out.theta_start
    b, db = _bezier(out.alpha, s)
    q = np.linalg.solve(np.vstack([out.H0, out.c]),
                        np.r_[b, out.theta_start + s * span - out.theta0])
    H = out.H0 - np.outer(db / span, out.c)
    dq = np.linalg.solve(np.vstack([H, out.c]), np.r_[np.zeros(out.m), 1.0])
    return q, dq


def _delta_zero_sq(model, out, row=None, square=True, invert=False):
    """delta_zero = sigma+ / sigma-, sigma = D(q)[n-1] dq the momentum conjugate to the
    unactuated (last) coordinate, across the impact at the end of the surface (s = 1);
    the impact solved here with (2.66)."""
    n = model.dof
    r = n - 1 if row is None else row
    q_m, dq_m = _surface_state(out, 1.0)
    q_p, dq_p, _ = _impact_map(model, q_m, dq_m)
    d = (np.asarray(model.D(q_p))[r] @ dq_p) / (np.asarray(model.D(q_m))[r] @ dq_m)
    d = d * d if square else d
    return float(1 / d if invert else d)


HZD_DESIGN = (0.32, 0.3, 0.1)            # a longer step and more lead than walk3_hzd's own


def _hzd_design_sq(design):
    from biped_course.gait import walk3_hzd
    return _delta_zero_sq(walk3_hzd.model(), walk3_hzd.outputs(*design))


def _hzd_right():
    """The design's delta_zero^2, computed here, is below the goal 0.69 (exercise 8.3)."""
    assert _hzd_design_sq(HZD_DESIGN) < 0.69
    return ex.check_hzd_design(HZD_DESIGN)


# -- chapter 9: five links -----------------------------------------------------------------
def _coms5(params, q):
    """Centres of mass at c_i from each link's hip-side joint, along the link."""
    l = [params[f"l{i}"] for i in range(1, 6)]
    c = [params[f"c{i}"] for i in range(1, 6)]
    psi = _psi5(q)
    knee, hip, sknee, _ = _points5(q, l)
    return np.array([knee + c[0] * _u(psi[0]), hip + c[1] * _u(psi[1]),
                     hip + c[2] * _u(psi[2]), sknee + c[3] * _u(psi[3]),
                     hip + c[4] * _u(psi[4])])


def _mass_and_cog(params, q, links=5, divide=True, weighted=True):
    m = np.array([params[f"m{i}"] for i in range(1, 6)], float)
    c = _coms5(params, q)
    M = m[:links].sum()
    if not weighted:
        return M, c.mean(axis=0)
    return M, m @ c / (m.sum() if divide else 1.0)


def _rabbit_other():
    """Another five-link robot (heavier torso, longer thigh, an off-centre thigh mass)."""
    p = dict(bc.preset("rabbit")["params"], m5=20.0, l2=0.5, c2=0.2)
    return p, np.array(bc.preset("rabbit")["q0"], float) + 0.1


def _knee_outputs(k):
    """Exercise 9.2's constraints: rabbit5's (step angle and torso 0.25 rad) with the
    swing knee's Bezier coefficients scaled to the peak k."""
    out = gait.spec("rabbit5").outputs(step_angle=0.25, torso=0.25)
    out.alpha[2] = out.alpha[2] / out.alpha[2].max() * k
    return out


def _mid_swing_clearance(k, samples=201):
    """The swing foot's lowest height for 0.25 <= s <= 0.75, from the surface's poses."""
    out = _knee_outputs(k)
    l = [bc.preset("rabbit")["params"][f"l{i}"] for i in range(1, 6)]
    return min(_swing_foot(_surface_state(out, s)[0], l)[1]
               for s in np.linspace(0, 1, samples) if 0.25 <= s <= 0.75)


@cached
def _knee_peak():
    """The smallest peak that keeps 1 cm, by bisection (too low at 0.2, enough at 0.9)."""
    lo, hi = 0.2, 0.9
    assert _mid_swing_clearance(lo) < 0.01 <= _mid_swing_clearance(hi)
    while hi - lo > 1e-4:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if _mid_swing_clearance(mid) >= 0.01 else (mid, hi)
    return hi


@cached
def _torque_limit(name, steps, resolution):
    """The smallest torque limit [N m] at which the gait walks ``steps`` steps, by
    bisection between a limit that falls and one that walks; and the largest torque
    of the unsaturated walk."""
    g = gait.spec(name).gait()

    def walk(U):
        return gait.build({**g, "u_max": U}).walk(steps, g["q0"], g["dq0"], progress=False)

    def walks(U):
        r = walk(U)
        return not r.fell and len(r.step_times) == steps
    lo, hi = 5.0, 200.0
    assert not walks(lo) and walks(hi)
    while hi - lo > resolution:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if walks(mid) else (mid, hi)
    return lo, hi, float(np.abs(walk(None).u).max())


# -- chapter 10: feasibility -------------------------------------------------------------
def _weight(model):
    return np.array([0.0, model.total_mass * model.params["g"]])


def _ground_reaction(model, q, dq, ddq, weight=True, sign=1.0):
    """Newton on the whole robot: F = sum_i m_i a_ci + [0, m g], each a_ci the second
    difference of the link's centre of mass along q + t dq + t^2/2 ddq."""
    h = 1e-4
    com = lambda t: np.asarray(model.com(q + t * dq + 0.5 * t * t * ddq))   # noqa: E731
    F = model.masses @ ((com(h) - 2 * com(0.0) + com(-h)) / h ** 2)
    return sign * (F + (_weight(model) if weight else 0.0))


def _reaction_states():
    """Two more states of the three-link walk3 robot, for the ground-reaction check."""
    m = gait.build("walk3").model
    rng = np.random.default_rng(10)
    out = []
    for _ in range(2):
        q = np.r_[np.pi + rng.uniform(-0.3, 0.3, 2), 0.2]
        dq = rng.uniform(-1.5, 1.5, 3)
        out.append((m, q, dq, m.accel(q, dq, rng.uniform(-30, 30, 2))))
    return out


def _contact_ok(f, mu, use_abs=True, impulses=True, liftoff=True, push=True):
    """(2.64) at every sample and impulse: F_y > 0 and |F_x| <= mu F_y; the trailing
    foot lifts off after every impact."""
    def cone(F):
        F = np.asarray(F, float).reshape(-1, 2)
        fx = np.abs(F[:, 0]) if use_abs else F[:, 0]
        ok = (fx <= mu * F[:, 1]) if push else (fx <= mu * np.abs(F[:, 1]))
        return bool(np.all(ok & ((F[:, 1] > 0) if push else True)))
    return (cone(f["F"]) and (cone(f["impulses"]) if impulses else True)
            and (bool(np.all(np.asarray(f["liftoff"]) > 0)) if liftoff else True))


@cached
def _friction_needed():
    """The friction exercise 10.3's walk needs: the largest |F_x| / F_y of the stance
    forces (by Newton on the whole robot at every sample, from the torques applied)
    and of the impact impulses the walker recorded, after checking F_y > 0 and the
    trailing foot's lift-off.  Returns (both, swing phases only)."""
    r = gait.walk(ex.FRICTION_GAIT, ex.FRICTION_STEPS, progress=False)
    m = r.walker.model
    F = np.array([_ground_reaction(m, q, dq, m.accel(q, dq, u))
                  for q, dq, u in zip(r.q, r.dq, r.u)])
    steps = [s for s in r.steps if s.status == "impact"]
    imp = np.array([s.F for s in steps], float)
    assert F[:, 1].min() > 0 and imp[:, 1].min() > 0 and min(s.liftoff for s in steps) > 0
    swing = float(np.max(np.abs(F[:, 0]) / F[:, 1]))
    return max(swing, float(np.max(np.abs(imp[:, 0]) / imp[:, 1]))), swing


# -- chapter 11: dashboard -----------------------------------------------------------------
def _dashboard(design=ex.DASHBOARD_START, walk=True, **changes):
    """The dashboard as exercise 11.1 opens it, walked 10 steps, then sliders moved."""
    from biped_course.course.widgets import Dashboard
    d = Dashboard("walk3", design=design) if design is not None else Dashboard("walk3")
    d.steps.value = 10
    if walk:
        d.walk()
    for key, value in changes.items():
        slider = d.umax if key == "umax" else d.design_sliders[key]
        slider.value = value                              # a slider walks again
    return d


def _lean_walks(torso, steps=10):
    """walk3 with the torso lean changed walks ``steps`` steps (built here, not by the
    dashboard)."""
    g = gait.spec("walk3").gait(torso=torso)
    r = gait.build(g).walk(steps, g["q0"], g["dq0"], progress=False)
    return not r.fell and r.n_steps == steps


def _dashboard_right():
    assert _lean_walks(0.25) and not _lean_walks(ex.DASHBOARD_START["torso"])
    return ex.check_dashboard_walk(_dashboard(torso=0.25), 10)


# -- the table: check -> (right answer, {wrong answer: ...}) ---------------------------------
def _rk4_case(func):
    return lambda: ex.check_rk4_step(func)


CASES = {
    # chapter 1
    "check_shape_to_relative": (
        # a whole turn on one angle is the same robot: the check compares modulo 2 pi
        lambda: ex.check_shape_to_relative(POSE5, _shape_to_dh(POSE5) + [0, 2 * np.pi, 0, 0, 0]),
        {"knee_sign_erratum_8": lambda: ex.check_shape_to_relative(POSE5, _shape_to_dh(POSE5, -1)),
         "shape_angles_unchanged": lambda: ex.check_shape_to_relative(POSE5, POSE5)}),
    "check_hip_position": (
        lambda: ex.check_hip_position(_hip3(THESIS_Q0, THESIS_L1)),
        {"sign_flipped": lambda: ex.check_hip_position(-_hip3(THESIS_Q0, THESIS_L1)),
         "torso_angle_forgotten": lambda: ex.check_hip_position(
             _hip3(THESIS_Q0, THESIS_L1, torso=False))}),
    "check_shape_to_dh": (
        lambda: ex.check_shape_to_dh(_shape_to_dh),
        {"knee_sign_erratum_8": lambda: ex.check_shape_to_dh(lambda q: _shape_to_dh(q, -1)),
         "returns_shape_coordinates": lambda: ex.check_shape_to_dh(lambda q: np.array(q))}),
    "check_swing_foot": (
        lambda: ex.check_swing_foot(_swing_foot),
        {"x_mirrored": lambda: ex.check_swing_foot(lambda q, l: _swing_foot(q, l) * [-1, 1]),
         "stops_at_the_knee": lambda: ex.check_swing_foot(lambda q, l: _points5(q, l)[2]),
         "one_length_for_all": lambda: ex.check_swing_foot(
             lambda q, l: _swing_foot(q, [l[0]] * 5))}),
    # chapter 2
    "check_D11_physical": (
        lambda: ex.check_D11_physical(D11_RIGHT),
        {"c1_from_the_foot": lambda: ex.check_D11_physical("J1 + m1*c1**2 + (m2 + m3)*l1**2"),
         "torso_forgotten": lambda: ex.check_D11_physical("J1 + m1*(l1 - c1)**2 + m2*l1**2"),
         "all_links_turn": lambda: ex.check_D11_physical(
             "J1 + J2 + J3 + m1*(l1 - c1)**2 + (m2 + m3)*l1**2")}),
    "check_compass_D_G": (
        lambda: ex.check_compass_D_G(_compass_D_G),
        {"gravity_sign": lambda: ex.check_compass_D_G(lambda q, p: _compass_D_G(q, p, gravity=-1)),
         "coupling_sign": lambda: ex.check_compass_D_G(
             lambda q, p: _compass_D_G(q, p, coupling=-1)),
         "a_and_b_swapped": lambda: ex.check_compass_D_G(
             lambda q, p: _compass_D_G(q, p, swap_ab=True))}),
    "check_christoffel": (
        lambda: ex.check_christoffel(_christoffel),
        {"transposed": lambda: ex.check_christoffel(lambda D, q, dq: _christoffel(D, q, dq).T),
         "Ddot_over_2": lambda: ex.check_christoffel(
             lambda D, q, dq: np.einsum("ikj,i->kj", _dD(D, q), dq) / 2),
         "third_term_forgotten": lambda: ex.check_christoffel(
             lambda D, q, dq: _christoffel(D, q, dq, third_term=False))}),
    # chapter 3
    "check_friction": (
        lambda: ex.check_friction(_friction_ratio()[0]),
        {"ratio_inverted": lambda: ex.check_friction(1 / _friction_ratio()[0]),
         "one_digit": lambda: ex.check_friction(round(_friction_ratio()[0], 1))}),
    "check_impact_map": (
        lambda: ex.check_impact_map(_impact_map),
        {"impulse_sign": lambda: ex.check_impact_map(lambda *a: _impact_map(*a, sign=+1.0)),
         "no_relabelling": lambda: ex.check_impact_map(lambda *a: _impact_map(*a, relabel=False)),
         "dq_not_relabelled": lambda: ex.check_impact_map(
             lambda *a: _impact_map(*a, relabel_dq=False))}),
    "check_step_range": (
        lambda: ex.check_step_range(_step_range()),
        {"too_short_steps": lambda: ex.check_step_range(np.array(_step_range()) - 0.02),
         "too_long_steps": lambda: ex.check_step_range(np.array(_step_range()) + 0.02),
         "half_angles": lambda: ex.check_step_range(np.arcsin(np.array(_step_range()) / 2)),
         "too_narrow": lambda: ex.check_step_range((0.3, 0.6))}),
    # chapter 4
    "check_lie_derivative": (
        lambda: ex.check_lie_derivative(_lie_derivative),
        {"f_forgotten": lambda: ex.check_lie_derivative(
            lambda h, f, x: _lie_derivative(h, f, x, use_f=False)),
         "gradient_row_matrix": lambda: ex.check_lie_derivative(
             lambda h, f, x: sp.Matrix([h]).jacobian(x))}),
    "check_relative_degree_fn": (
        lambda: ex.check_relative_degree_fn(_relative_degree),
        {"no_simplify": lambda: ex.check_relative_degree_fn(
            lambda *a: _relative_degree(*a, simplify=False)),
         "off_by_one": lambda: ex.check_relative_degree_fn(
             lambda *a: _relative_degree(*a, first=0)),
         "never_None": lambda: ex.check_relative_degree_fn(
             lambda h, f, g, x: _relative_degree(h, f, g, x) or len(x))}),
    "check_io_law": (
        lambda: ex.check_io_law(_io_law),
        {"drift_sign": lambda: ex.check_io_law(lambda *a: _io_law(*a, sign=+1.0)),
         "curvature_forgotten": lambda: ex.check_io_law(lambda *a: _io_law(*a, curvature=False)),
         "drift_forgotten": lambda: ex.check_io_law(lambda *a: _io_law(*a, drift=False))}),
    # chapter 5
    "check_lqr_gain": (
        lambda: ex.check_lqr_gain(_lqr_gain(Z_MAX, V_MAX), Z_MAX, V_MAX),
        {"bryson_inverted": lambda: ex.check_lqr_gain(
            _lqr_gain(Z_MAX, V_MAX, bryson=lambda x: 1 / x), Z_MAX, V_MAX),
         "thesis_printed_K": lambda: ex.check_lqr_gain(lqr.THESIS_K, Z_MAX, V_MAX),
         "sign": lambda: ex.check_lqr_gain(-_lqr_gain(Z_MAX, V_MAX), Z_MAX, V_MAX),
         "transposed": lambda: ex.check_lqr_gain(_lqr_gain(Z_MAX, V_MAX).T, Z_MAX, V_MAX)}),
    "check_poles": (
        # the roots of s^2 + k2 s + k1 of each block, as the eigenvalues of A - B K (2.135)
        lambda: ex.check_poles(_poles(lqr.THESIS_K), lqr.THESIS_K),
        {"A_plus_BK": lambda: ex.check_poles(_poles(lqr.THESIS_K, sign=+1.0), lqr.THESIS_K),
         "thesis_printed_poles": lambda: ex.check_poles(lqr.THESIS_POLES, lqr.THESIS_K),
         "one_block_only": lambda: ex.check_poles(_poles(lqr.THESIS_K)[:2], lqr.THESIS_K),
         "k1_k2_swapped": lambda: ex.check_poles(np.r_[
             np.roots([1, *lqr.THESIS_K[0, :2]]), np.roots([1, *lqr.THESIS_K[1, 2:]])],
             lqr.THESIS_K)}),
    "check_lqr_settling": (
        lambda: ex.check_lqr_settling(*_settling_design(check=True)),
        {"thesis_bounds_too_slow": lambda: ex.check_lqr_settling(lqr.THESIS_ZMAX, lqr.THESIS_VMAX),
         "too_much_effort": lambda: ex.check_lqr_settling([0.1, 1.0, 0.2, 1.0], [100.0, 100.0]),
         "critically_damped": lambda: ex.check_lqr_settling(*_settling_design(zeta=1.0))}),
    "check_double_integrator_lqr": (
        lambda: ex.check_double_integrator_lqr(_di_lqr),
        {"sqrt_forgotten": lambda: ex.check_double_integrator_lqr(
            lambda *a: _di_lqr(*a, sqrt=False)),
         "K_is_PB": lambda: ex.check_double_integrator_lqr(lambda *a: _di_lqr(*a, divide=False)),
         "negative_root": lambda: ex.check_double_integrator_lqr(lambda *a: _di_lqr(*a, root=-1.0)),
         "K_sign": lambda: ex.check_double_integrator_lqr(
             lambda *a: (-_di_lqr(*a)[0], _di_lqr(*a)[1]))}),
    # chapter 6
    "check_rk4_limit": (
        lambda: ex.check_rk4_limit(_rk4_limit()),
        {"euler_limit": lambda: ex.check_rk4_limit(2 / 100.0),
         "z_not_Ts": lambda: ex.check_rk4_limit(_rk4_limit() * 100.0),
         "half_the_limit": lambda: ex.check_rk4_limit(_rk4_limit() / 2)}),
    "check_step_period": (
        lambda: ex.check_step_period(_step_period()),
        {"first_step_off_the_cycle": lambda: ex.check_step_period(
            _walk3_gait()[0].steps[0].duration),
         "two_ms_long": lambda: ex.check_step_period(_step_period() + 2e-3),
         "whole_walk_over_steps": lambda: ex.check_step_period(
             _walk3_gait()[0].t_final / len(_walk3_gait()[0].steps))}),
    "check_rk4_step": (
        _rk4_case(_rk4),
        {"euler": _rk4_case(lambda f, t, x, dt: x + dt * f(t, x)),
         "midpoint": _rk4_case(lambda f, t, x, dt: x + dt * f(t + dt / 2, x + dt / 2 * f(t, x))),
         "stages_at_t": _rk4_case(lambda *a: _rk4(*a, stage_times=False)),
         "equal_weights": _rk4_case(lambda *a: _rk4(*a, weights=(1, 1, 1, 1)))}),
    "check_torso_speed": (
        lambda: ex.check_torso_speed(_torso_for_speed()),
        {"walk3_as_designed": lambda: ex.check_torso_speed(0.2),
         "degrees": lambda: ex.check_torso_speed(np.degrees(_torso_for_speed())),
         "too_far_forward": lambda: ex.check_torso_speed(0.45)}),
    # chapter 7
    "check_fd_stability": (
        lambda: ex.check_fd_stability(_fd_stability),
        {"real_part": lambda: ex.check_fd_stability(_fd_stability_real_part),
         "jacobian_of_P_minus_x": lambda: ex.check_fd_stability(
             lambda P, x: _fd_stability(lambda y: P(y) - y, x)),
         "always_stable": lambda: ex.check_fd_stability(
             lambda P, x: (_fd_stability(P, x)[0], True))}),
    "check_newton_fixed_point": (
        lambda: ex.check_newton_fixed_point(_newton),
        {"plain_iteration": lambda: ex.check_newton_fixed_point(
            lambda P, w: functools.reduce(lambda a, _: P(a), range(200), w)),
         "derivative_without_minus_one": lambda: ex.check_newton_fixed_point(
             lambda P, w: _newton(P, w, minus_one=False)),
         "returns_the_start": lambda: ex.check_newton_fixed_point(lambda P, w: w),
         "one_step_of_P": lambda: ex.check_newton_fixed_point(lambda P, w: P(w))}),
    "check_wheel_slope": (
        lambda: ex.check_wheel_slope(_wheel_slope("speed")),
        {"rate_for_speed": lambda: ex.check_wheel_slope(_wheel_slope("rate")),
         "stride_l_sin_alpha": lambda: ex.check_wheel_slope(_wheel_slope("half_stride")),
         "degrees": lambda: ex.check_wheel_slope(np.degrees(_wheel_slope("speed")))}),
    # chapter 8
    "check_bezier": (
        lambda: ex.check_bezier(_bezier),
        {"binomials_forgotten": lambda: ex.check_bezier(
            lambda a, s: _bezier(a, s, binomials=False)),
         "derivative_without_M": lambda: ex.check_bezier(lambda a, s: _bezier(a, s, factor=False)),
         "s_and_1_minus_s_swapped": lambda: ex.check_bezier(lambda a, s: _bezier(a, 1 - s))}),
    "check_delta_zero_fn": (
        lambda: ex.check_delta_zero_fn(_delta_zero_sq),
        {"not_squared": lambda: ex.check_delta_zero_fn(
            lambda m, o: _delta_zero_sq(m, o, square=False)),
         "inverted": lambda: ex.check_delta_zero_fn(lambda m, o: _delta_zero_sq(m, o, invert=True)),
         "first_row_of_D": lambda: ex.check_delta_zero_fn(
             lambda m, o: _delta_zero_sq(m, o, row=0))}),
    "check_hzd_design": (
        _hzd_right,
        {"walk3_hzd_as_designed": lambda: ex.check_hzd_design(
            tuple(gait.spec("walk3_hzd").design[k] for k in ("step_angle", "torso", "lead"))),
         "no_periodic_orbit": lambda: ex.check_hzd_design((0.35, 0.3, 0.05)),
         "two_numbers": lambda: ex.check_hzd_design(HZD_DESIGN[:2])}),
    # chapter 9
    "check_mass_and_cog": (
        lambda: ex.check_mass_and_cog(_mass_and_cog, cases=[_rabbit_other()]),
        {"not_divided_by_M": lambda: ex.check_mass_and_cog(
            lambda p, q: _mass_and_cog(p, q, divide=False)),
         "unweighted_mean": lambda: ex.check_mass_and_cog(
             lambda p, q: _mass_and_cog(p, q, weighted=False)),
         "torso_mass_forgotten": lambda: ex.check_mass_and_cog(
             lambda p, q: _mass_and_cog(p, q, links=4)),
         "rabbit_only": lambda: ex.check_mass_and_cog(
             lambda p, q: _mass_and_cog(bc.preset("rabbit")["params"], q),
             cases=[_rabbit_other()])}),
    "check_knee_design": (
        lambda: ex.check_knee_design(_knee_peak()),
        {"too_little_bend": lambda: ex.check_knee_design(_knee_peak() - 0.005),
         "the_gait_s_own_bend": lambda: ex.check_knee_design(
             gait.spec("rabbit5").outputs(step_angle=0.25, torso=0.25).alpha[2].max()),
         "radians_confused": lambda: ex.check_knee_design(np.degrees(_knee_peak()))}),
    "check_rabbit_torque_limit": (
        lambda: ex.check_rabbit_torque_limit(_torque_limit("rabbit5", 10, 0.25)[1]),
        {"falls": lambda: ex.check_rabbit_torque_limit(_torque_limit("rabbit5", 10, 0.25)[0] - 0.5),
         "not_the_smallest": lambda: ex.check_rabbit_torque_limit(
             _torque_limit("rabbit5", 10, 0.25)[1] + 3.0),
         "unsaturated_peak": lambda: ex.check_rabbit_torque_limit(
             _torque_limit("rabbit5", 10, 0.25)[2])}),
    # chapter 10
    "check_ground_reaction_function": (
        lambda: (ex.check_ground_reaction_function(_ground_reaction)
                 and ex.check_ground_reaction_function(_ground_reaction, cases=_reaction_states())),
        {"weight_forgotten": lambda: ex.check_ground_reaction_function(
            lambda *a: _ground_reaction(*a, weight=False)),
         "sign": lambda: ex.check_ground_reaction_function(
             lambda *a: _ground_reaction(*a, sign=-1)),
         "weight_alone": lambda: ex.check_ground_reaction_function(lambda m, *a: _weight(m)),
         # a_ci = J_i ddq alone: the centripetal terms (dJ_i/dt) dq forgotten
         "velocity_terms_forgotten": lambda: ex.check_ground_reaction_function(
             lambda m, q, dq, ddq: _ground_reaction(m, q, 0 * dq, ddq))}),
    "check_contact_verdict": (
        lambda: ex.check_contact_verdict(_contact_ok),
        {"no_abs": lambda: ex.check_contact_verdict(
            lambda f, mu: _contact_ok(f, mu, use_abs=False)),
         "impulses_forgotten": lambda: ex.check_contact_verdict(
             lambda f, mu: _contact_ok(f, mu, impulses=False)),
         "liftoff_forgotten": lambda: ex.check_contact_verdict(
             lambda f, mu: _contact_ok(f, mu, liftoff=False)),
         "pulling_allowed": lambda: ex.check_contact_verdict(
             lambda f, mu: _contact_ok(f, mu, push=False))}),
    "check_friction_design": (
        lambda: ex.check_friction_design(_friction_needed()[0] + 1e-4, _contact_ok),
        {"slips": lambda: ex.check_friction_design(_friction_needed()[0] - 1e-3),
         "not_the_smallest": lambda: ex.check_friction_design(_friction_needed()[0] + 0.01),
         "wet_concrete": lambda: ex.check_friction_design(0.45),
         "verdict_disagrees": lambda: ex.check_friction_design(
             _friction_needed()[0] + 1e-4, lambda f, mu: False)}),
    # chapter 11
    "check_dashboard_walk": (
        _dashboard_right,
        {"settings_unchanged": lambda: ex.check_dashboard_walk(_dashboard(), 10),
         "not_walked": lambda: ex.check_dashboard_walk(_dashboard(walk=False), 10),
         "not_opened_as_the_exercise": lambda: ex.check_dashboard_walk(
             _dashboard(design=None, torso=0.25), 10),
         "motors_too_weak": lambda: ex.check_dashboard_walk(_dashboard(torso=0.25, umax=2.0), 10)}),
    "check_torque_limit": (
        lambda: ex.check_torque_limit(_torque_limit("walk3", 10, 1.0)[1]),
        {"falls": lambda: ex.check_torque_limit(_torque_limit("walk3", 10, 1.0)[0] - 6.0),
         "not_the_smallest": lambda: ex.check_torque_limit(_torque_limit("walk3", 10, 1.0)[1] + 20),
         "unsaturated_peak": lambda: ex.check_torque_limit(_torque_limit("walk3", 10, 1.0)[2])}),
}


def _verdict(out):
    """The printed verdict: the output, less the "q_shape = (...): " that check_shape_to_dh
    prints before each pose's verdict."""
    return re.sub(r"^(q_shape = \([^)]*\): )+", "", out)


def test_every_check_has_a_row():
    """A new check_* without a right and a wrong answer here fails."""
    public = {name for name in dir(ex)
              if name.startswith("check_") and inspect.isfunction(getattr(ex, name))}
    assert public == set(CASES), (f"missing: {sorted(public - set(CASES))}, "
                                  f"stale: {sorted(set(CASES) - public)}")
    assert all(len(wrong) >= 1 for _, wrong in CASES.values())


@pytest.mark.parametrize("name", list(CASES))
def test_right_answer_is_accepted(name, capsys):
    ok = CASES[name][0]()
    out = capsys.readouterr().out
    assert ok is True, out
    assert _verdict(out).startswith(OK) and NO not in out, out


@pytest.mark.parametrize("name, wrong", [pytest.param(n, w, id=f"{n}-{w}")
                                         for n, (_, ws) in CASES.items() for w in ws])
def test_wrong_answer_is_refused(name, wrong, capsys):
    ok = CASES[name][1][wrong]()
    out = capsys.readouterr().out
    assert ok is False, out
    assert _verdict(out).startswith(NO), out


# -- the right answers obey the solution notebooks' hidden tests ---------------------------------
@pytest.mark.parametrize("fn, forbidden", [
    (_impact_map, (".impact(",)), (_impact_solve, (".impact(",)),
    (_io_law, ("Controller", ".lie(")), (_lie_derivative, ("lie.",)),
], ids=["impact_map", "impact_solve", "io_law", "lie_derivative"])
def test_right_answers_do_not_call_forbidden_shortcuts(fn, forbidden):
    src = inspect.getsource(fn)
    assert not any(f in src for f in forbidden)


def test_right_implementations_work_without_the_package_solvers():
    """Exercise 5.3 must not call a Riccati solver, exercise 6.3 not the package's RK4."""
    import scipy.linalg

    import biped_course.sim.hybrid as hybrid

    def banned(*a, **k):
        raise AssertionError("a forbidden shortcut was called")
    with mock.patch.object(lqr, "lqr", banned), \
            mock.patch.object(lqr, "double_integrator_gain", banned), \
            mock.patch.object(scipy.linalg, "solve_continuous_are", banned), \
            mock.patch.object(hybrid, "rk4_step", banned):
        K, P = _di_lqr(3.7, 0.2, 0.05)
        rng = np.random.default_rng(61)
        A, x = rng.normal(size=(3, 3)), rng.normal(size=3)
        x1 = _rk4(lambda t, y: A @ y, 0.0, x, 0.1)
    ref = lqr.lqr(np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0]]),
                  np.diag([3.7, 0.2]), [[0.05]])
    assert np.allclose(K, ref.K.ravel()) and np.allclose(P, ref.P)
    R4 = sum(np.linalg.matrix_power(0.1 * A, k) / factorial(k) for k in range(5))
    assert np.allclose(x1, R4 @ x, rtol=1e-12)
