"""Chapter 5, LQR: the gain and poles of the thesis's design, Bryson bounds for a settling spec, a closed-form LQR."""
from __future__ import annotations

import numpy as np

from .feedback import _array, _call, _report, _unpack


def check_lqr_gain(K, z_max, v_max):
    """Chapter 5: the LQR gain for the thesis's linear replacement and given bounds.

    Accepts a 2 x 4 gain and compares it with the LQR design for two outputs of
    relative degree 2; the feedback recalls Bryson's weights (2.131) and the
    double-integrator form of each block.

    Parameters
    ----------
    K : array_like, shape (2, 4)
        The student's gain.
    z_max : sequence of float
        Bounds on the four states of z (Bryson's rule (2.131)) [rad, rad/s].
    v_max : sequence of float
        Bounds on the two inputs v [rad/s^2].

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    from ...control.lqr import design
    K, bad = _array(K, (2, 4), "K")
    if K is None:
        return bad
    ref = design([2, 2], z_max, v_max).K
    if np.allclose(K, ref, rtol=1e-6, atol=1e-8):
        return _report(True, "right: K = R^-1 B' P (2.130)")
    return _report(False, "use Q = diag(1/z_max^2), R = diag(1/v_max^2) (2.131) and solve "
                          "(2.129); each block is the double-integrator gain "
                          "[sqrt(q1/r), sqrt(q2/r + 2 sqrt(q1/r))]")


def check_poles(poles, K):
    """Chapter 5: the closed-loop poles of Az - Bz K (2.135)-(2.136).

    Accepts the poles in any order and compares them with the eigenvalues of
    Az - Bz K to within 1e-3; the feedback says how many poles are expected.

    Parameters
    ----------
    poles : array_like of complex
        The student's closed-loop poles [1/s].
    K : array_like, shape (2, 4)
        The gain of the closed loop.

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    from ...control.lqr import linear_replacement_numeric
    Az, Bz, _, _ = linear_replacement_numeric([2, 2])
    ref = np.sort_complex(np.linalg.eigvals(Az - Bz @ np.asarray(K, float)))
    try:
        got = np.sort_complex(np.asarray(poles, complex).ravel())
    except (TypeError, ValueError):
        return _report(False, "poles must be numbers")
    if got.shape == ref.shape and np.allclose(got, ref, atol=1e-3):
        return _report(True, "right: the roots of |sI - (Az - Bz K)| = 0 (2.136)")
    return _report(False, f"expected {len(ref)} poles, the eigenvalues of Az - Bz K")


#: exercise 5.4's spec: initial errors [rad], settling times [s], effort bound, band
SETTLING_SPEC = {"y0": (0.1, 0.2), "T_s": (0.25, 0.35), "v_bound": 40.0, "band": 0.02}


def closed_loop_response(K, z0, T=1.5, dt=1e-3):
    """Response of the linear closed loop z' = (Az - Bz K) z, v = -K z (2.119), (2.135).

    Exact in the sampling (a matrix exponential per step), so it serves as the
    reference for the settling-time exercise.

    Parameters
    ----------
    K : array_like, shape (2, 4)
        The gain.
    z0 : array_like, shape (4,)
        Initial error [rad, rad/s, rad, rad/s].
    T : float, optional
        Horizon [s].
    dt : float, optional
        Sample time [s].

    Returns
    -------
    t : ndarray, shape (n,)
        Sample times [s].
    z : ndarray, shape (n, 4)
        The states at the samples.
    v : ndarray, shape (n, 2)
        The inputs -K z [rad/s^2].
    """
    from scipy.linalg import expm

    from ...control.lqr import linear_replacement_numeric
    Az, Bz, _, _ = linear_replacement_numeric([2, 2])
    K = np.asarray(K, float)
    n = int(round(T / dt)) + 1
    E = expm((Az - Bz @ K) * dt)
    z = np.empty((n, 4))
    z[0] = np.asarray(z0, float)
    for i in range(1, n):
        z[i] = E @ z[i - 1]
    return np.arange(n) * dt, z, -z @ K.T


def settling_time(t, y, band=0.02):
    """The 2 % settling time: the first time after which |y| stays within band |y(0)|.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times [s].
    y : array_like, shape (n,)
        The output, with the reference at 0.
    band : float, optional
        The band as a fraction of |y(0)|.

    Returns
    -------
    float
        The settling time [s]; inf if the output is still outside the band at t[-1].
    """
    t, y = np.asarray(t, float), np.abs(np.asarray(y, float))
    outside = np.nonzero(y > band * y[0])[0]
    if outside.size == 0:
        return float(t[0])
    if outside[-1] == len(t) - 1:
        return float("inf")
    return float(t[outside[-1] + 1])


def check_lqr_settling(z_max, v_max, spec=None):
    """Chapter 5: Bryson bounds whose LQR meets a settling-time and an effort spec.

    Designs the LQR of the bounds (2.129)-(2.131), starts the linear closed loop from
    an error y_i(0) = spec["y0"][i] in each output (at rest), and asks that each
    output settle within 2 % by spec["T_s"][i] and that |v_i(t)| stay below
    spec["v_bound"].  The feedback gives each output's settling time, peak effort,
    omega_n and zeta, and says which way to move the bounds.

    Parameters
    ----------
    z_max : sequence of float, length 4
        Bounds [rad, rad/s, rad, rad/s].
    v_max : sequence of float, length 2
        Bounds [rad/s^2].
    spec : dict, optional
        Keys "y0" (two initial errors [rad]), "T_s" (two settling times [s]),
        "v_bound" [rad/s^2] and "band"; SETTLING_SPEC by default.

    Returns
    -------
    bool
        True if the spec is met, False otherwise (the verdict is also printed).
    """
    from ...control.lqr import design
    from ...errors import DesignError
    spec = dict(SETTLING_SPEC if spec is None else spec)
    z_max, bad = _array(z_max, (4,), "z_max")
    if z_max is None:
        return bad
    v_max, bad = _array(v_max, (2,), "v_max")
    if v_max is None:
        return bad
    try:
        K = design([2, 2], z_max, v_max).K
    except DesignError as e:
        return _report(False, str(e))
    ok, lines = True, []
    for i, name in enumerate(("torso y1", "swing leg y2")):
        z0 = np.zeros(4)
        z0[2 * i] = spec["y0"][i]
        t, z, v = closed_loop_response(K, z0)
        ts = settling_time(t, z[:, 2 * i], spec["band"])
        vpk = float(np.abs(v[:, i]).max())
        k1, k2 = K[i, 2 * i], K[i, 2 * i + 1]
        wn, zeta = np.sqrt(k1), k2 / (2 * np.sqrt(k1))
        msg = (f"{name}: settles in {ts:.3f} s (spec {spec['T_s'][i]} s), peak |v| = "
               f"{vpk:.1f} (limit {spec['v_bound']}); omega_n = {wn:.2f} rad/s, zeta = {zeta:.3f}")
        if ts > spec["T_s"][i] and vpk > spec["v_bound"] * (1 + 1e-9):
            msg += (" -- too slow AND too much effort: speed alone cannot fix it; lower zeta "
                    "(raise the rate bound) so a smaller omega_n settles in time")
        elif ts > spec["T_s"][i]:
            msg += " -- too slow: raise omega_n = sqrt(v_max/y_max), or bring zeta nearer 0.8"
        elif vpk > spec["v_bound"] * (1 + 1e-9):
            msg += (" -- too much effort: the peak is omega_n^2 y0 at t = 0, so lower "
                    "omega_n (v_max/y_max)")
        ok &= ts <= spec["T_s"][i] and vpk <= spec["v_bound"] * (1 + 1e-9)
        lines.append(msg)
    return _report(ok, ("spec met" if ok else "spec not met") + ":\n  " + "\n  ".join(lines))


#: the weights (q1, q2, r) check_double_integrator_lqr tries by default
_DI_CASES = ((100.0, 1.0, 1 / 400),)


def check_double_integrator_lqr(func, cases=None):
    """Chapter 5: a closed-form LQR (K, P) for one double-integrator block.

    Calls ``func(q1, q2, r)`` for the block y'' = v with cost
    q1 y^2 + q2 y'^2 + r v^2 and compares (K, P) with the Riccati solution (2.129)
    and the gain (2.130); the feedback names the typical slips (a missing square
    root, a P that is not the stabilizing root, K = P B instead of R^-1 B' P).

    Parameters
    ----------
    func : callable
        ``func(q1, q2, r) -> (K, P)`` with K of shape (2,) and P of shape (2, 2).
    cases : list of tuple, optional
        The weights ``(q1, q2, r)`` to try; None takes (100, 1, 1/400).

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    from ...control.lqr import lqr
    cases = _DI_CASES if cases is None else cases
    A, B = np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0]])
    for q1, q2, r in cases:
        at = f"at q1 = {q1}, q2 = {q2}, r = {r}"
        out, bad = _call(func, "double_integrator_lqr", q1, q2, r, where=at)
        if bad is not None:
            return bad
        out, bad = _unpack(out, 2, "double_integrator_lqr", "(K, P)")
        if bad is not None:
            return bad
        K, P = out
        K, bad = _array(np.ravel(np.asarray(K, dtype=object)).tolist(), (2,), "K")
        if K is None:
            return bad
        P, bad = _array(P, (2, 2), "P")
        if P is None:
            return bad
        ref = lqr(A, B, np.diag([q1, q2]), [[r]])
        if np.allclose(K, -ref.K.ravel(), rtol=1e-6):
            return _report(False, "K has the wrong sign: the law is v = -K z, so K is positive")
        if np.allclose(K, [q1 / r, np.sqrt(q2 / r + 2 * q1 / r)], rtol=1e-6):
            return _report(False, "k1 = sqrt(q1/r): the (1,1) Riccati entry gives p12^2 = q1 r")
        res = A.T @ P + P @ A - P @ B @ B.T @ P / r + np.diag([q1, q2])
        if not np.allclose(P, P.T):
            return _report(False, "P must be symmetric")
        if np.abs(res).max() > 1e-6 * np.abs(P).max() * max(1.0, 1 / r):
            return _report(False, f"P does not solve (2.129) {at}: residual "
                                  f"{np.round(res, 4).tolist()}")
        if np.any(np.linalg.eigvalsh(P) <= 0):
            return _report(False, "P solves (2.129) but is not positive definite: take the "
                                  "positive roots (the stabilizing solution)")
        if np.allclose(K, [P[0, 1], P[1, 1]], rtol=1e-6):
            return _report(False, "K = R^-1 B' P (2.130): divide the last row of P by r")
        if not np.allclose(K, ref.K.ravel(), rtol=1e-6):
            return _report(False, "P is right but K is not R^-1 B' P = [p12, p22] / r (2.130)")
    if len(cases) == 1:
        return _report(True, f"right at q = ({q1}, {q2}), r = {r}: K = {np.round(K, 4).tolist()}")
    return _report(True, f"right at all {len(cases)} weights")
