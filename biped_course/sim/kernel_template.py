"""The closed-loop RK4 kernel of the walking simulator, written once for every model.

This file is not imported as a module.  Its source is appended to a model's generated
dynamics and kinematics code (``D``, ``h``, ``positions``) to form that model's
``kernel.py`` in the disk cache, where numba compiles it (``cache=True``: once per
machine).  Without numba (or with BIPED_COURSE_NO_NUMBA=1) the same code runs as
plain Python, slower but identical.
Status codes are those of :data:`biped_course.sim.kernel.STATUS`.
"""
import math
import os

import numpy as np

try:
    if os.environ.get("BIPED_COURSE_NO_NUMBA"):
        raise ImportError("BIPED_COURSE_NO_NUMBA is set")
    from numba import njit as _njit

    def jit(f):
        return _njit(cache=True)(f)
    COMPILED = True
except ImportError:                      # pure-numpy fallback
    def jit(f):
        return f
    COMPILED = False

RUNNING, IMPACT, FALL, TIMEOUT, SINGULAR, DIVERGED = 0, 1, 2, 3, 4, 5


@jit
def binom(n, k):
    r = 1.0
    for i in range(1, k + 1):
        r = r * (n - k + i) / i
    return r


@jit
def bezier3(alpha, s):
    """Bezier polynomial and its first two derivatives in s (see outputs.bezier)."""
    m, K = alpha.shape
    M = K - 1
    b = np.zeros(m)
    d1 = np.zeros(m)
    d2 = np.zeros(m)
    for k in range(K):
        w = binom(M, k) * s ** k * (1.0 - s) ** (M - k)
        for i in range(m):
            b[i] += alpha[i, k] * w
    if M >= 1:
        for k in range(M):
            w = M * binom(M - 1, k) * s ** k * (1.0 - s) ** (M - 1 - k)
            for i in range(m):
                d1[i] += (alpha[i, k + 1] - alpha[i, k]) * w
    if M >= 2:
        for k in range(M - 1):
            w = M * (M - 1) * binom(M - 2, k) * s ** k * (1.0 - s) ** (M - 2 - k)
            for i in range(m):
                d2[i] += (alpha[i, k + 2] - 2 * alpha[i, k + 1] + alpha[i, k]) * w
    return b, d1, d2


@jit
def control(q, dq, p, B, H0, alpha, c, phase, K, umax, cond_max, Bp, out):
    """One evaluation of the closed loop (fig. 3.1): returns (ddq, status) and writes
    [M, u, y, dy, cond] into ``out``.  phase = [theta0, theta_start, theta_end].
    Bp: the plant's joint damping the controller does not know (n x n), or an empty
    (0 x 0) array when the plant is the controller's model."""
    n = q.shape[0]
    m = B.shape[1]
    Dm = D(q, p)          # noqa: F821  (D, h, positions: the generated code above)
    hv = h(q, dq, p)      # noqa: F821
    rhs = np.empty((n, m + 1))
    rhs[:, :m] = B
    rhs[:, m] = hv
    X = np.linalg.solve(Dm, rhs)                      # [D^-1 B, D^-1 h]
    dth = phase[2] - phase[1]
    theta = phase[0]
    th_dot = 0.0
    for j in range(n):
        theta += c[j] * q[j]
        th_dot += c[j] * dq[j]
    s = (theta - phase[1]) / dth
    b, d1, d2 = bezier3(alpha, s)
    H = H0.copy()
    for i in range(m):
        for j in range(n):
            H[i, j] -= d1[i] / dth * c[j]
    y = H0 @ q - b
    dy = H @ dq
    XB = np.ascontiguousarray(X[:, :m])
    Xh = np.ascontiguousarray(X[:, m])
    A = H @ XB
    Lf2 = -d2 / (dth * dth) * th_dot * th_dot - H @ Xh
    v = np.zeros(m)
    for i in range(m):
        for j in range(m):
            v[i] -= K[i, 2 * j] * y[j] + K[i, 2 * j + 1] * dy[j]
    cond = np.linalg.cond(A)
    out[4 * m] = cond
    if not (cond < cond_max):
        return np.zeros(n), SINGULAR
    M = np.linalg.solve(A, v - Lf2)
    for i in range(m):
        u = M[i]
        if umax[i] > 0.0:
            u = min(max(u, -umax[i]), umax[i])
        out[i] = M[i]
        out[m + i] = u
        out[2 * m + i] = y[i]
        out[3 * m + i] = dy[i]
    ddq = XB @ out[m:2 * m].copy() - Xh
    if Bp.shape[0] > 0:                               # model mismatch: the plant's damping
        ddq = ddq - np.linalg.solve(Dm, Bp @ dq)
    return ddq, RUNNING


@jit
def flow(x, p, B, H0, alpha, c, phase, K, umax, cond_max, Bp, out):
    n = x.shape[0] // 2
    ddq, st = control(x[:n].copy(), x[n:].copy(), p, B, H0, alpha, c, phase, K, umax, cond_max, Bp, out)
    dx = np.empty(2 * n)
    dx[:n] = x[n:]
    dx[n:] = ddq
    return dx, st


@jit
def rk4_step(x, dt, p, B, H0, alpha, c, phase, K, umax, cond_max, Bp, out, tmp):
    k1, s1 = flow(x, p, B, H0, alpha, c, phase, K, umax, cond_max, Bp, out)
    k2, s2 = flow(x + 0.5 * dt * k1, p, B, H0, alpha, c, phase, K, umax, cond_max, Bp, tmp)
    k3, s3 = flow(x + 0.5 * dt * k2, p, B, H0, alpha, c, phase, K, umax, cond_max, Bp, tmp)
    k4, s4 = flow(x + dt * k3, p, B, H0, alpha, c, phase, K, umax, cond_max, Bp, tmp)
    st = max(max(s1, s2), max(s3, s4))
    if st != RUNNING and s1 == RUNNING:
        out[out.shape[0] - 1] = tmp[tmp.shape[0] - 1]     # report the failing stage's cond
    return x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4), st


@jit
def foot_state(x, p, sw):
    n = x.shape[0] // 2
    P = positions(x[:n], p)   # noqa: F821
    return P[sw, 0], P[sw, 1], P


@jit
def check_fall(P, sw, hip, fall_height, tol, x_dead):
    """-1 when standing, else the index of the point that fell: a point under the
    ground, the hip too low, or the swing foot through the ground ahead of the dead
    zone."""
    for i in range(1, P.shape[0]):
        if i != sw and P[i, 1] < -tol:
            return i
    if P[hip, 1] < fall_height:
        return hip
    if P[sw, 0] > x_dead and P[sw, 1] < -tol:
        return sw
    return -1


@jit
def rk4_phase(x0, Ts, t_max, p, B, H0, alpha, c, phase, K, umax, cond_max, Bp,
              sw, hip, x_dead, fall_height, tol, contact, dq_max, T, X, CO):
    """Integrate one swing phase with fixed-step RK4 from t = 0.

    Samples every Ts into T, X, CO (controller outputs [M, u, y, dy, cond]); stops at
    the impact (the swing foot's height crosses zero going down, ahead of the dead
    zone x_sw > x_dead; located by bisection on the last step; with ``contact`` the
    thesis's rule (2.75), y_end <= 0, also fires on a foot that is already below the
    ground), a fall, t > t_max,
    a singular decoupling matrix, or a state that diverged (non-finite, or a joint
    rate above dq_max [rad/s]).
    Returns (samples, status, t_event, x_event, info)."""
    nx = x0.shape[0]
    tmp = np.empty(CO.shape[1])
    x = x0.copy()
    t = 0.0
    k = 0
    xs, ys, P = foot_state(x, p, sw)
    kmax = T.shape[0]
    while True:
        out = CO[k]
        x_new, st = rk4_step(x, Ts, p, B, H0, alpha, c, phase, K, umax, cond_max, Bp, out, tmp)
        T[k] = t
        X[k] = x
        k += 1
        if st != RUNNING:
            return k, st, t, x, -1
        ok = True
        for i in range(nx):
            if not math.isfinite(x_new[i]):
                ok = False
        for i in range(nx // 2, nx):
            if abs(x_new[i]) > dq_max:                 # no joint of a walker spins this fast
                ok = False
        if not ok:
            return k, DIVERGED, t, x, -1
        xs_n, ys_n, P = foot_state(x_new, p, sw)
        if k == 1 and contact and ys <= 0.0 and xs > x_dead:
            return k, IMPACT, 0.0, x, -1               # (2.75): already in contact
        if (ys > 0.0 or contact) and ys_n <= 0.0 and xs_n > x_dead:
            lo, hi = 0.0, Ts
            for _ in range(40):                        # bisection on the step size
                mid = 0.5 * (lo + hi)
                xm, _ = rk4_step(x, mid, p, B, H0, alpha, c, phase, K, umax, cond_max, Bp, tmp, tmp)
                if foot_state(xm, p, sw)[1] > 0.0:
                    lo = mid
                else:
                    hi = mid
            xe, _ = rk4_step(x, hi, p, B, H0, alpha, c, phase, K, umax, cond_max, Bp, tmp, tmp)
            return k, IMPACT, t + hi, xe, -1
        x = x_new
        t += Ts
        ys = ys_n
        fell = check_fall(P, sw, hip, fall_height, tol, x_dead)
        if fell >= 0:
            return k, FALL, t, x, fell
        if t > t_max or k >= kmax:
            return k, TIMEOUT, t, x, -1
