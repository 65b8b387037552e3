"""Hybrid zero dynamics: impact-invariant Bezier constraints and the 1-D return map.

Westervelt, Grizzle and Koditschek 2003 (IEEE TAC 48(1)); Westervelt et al. 2007,
"Feedback Control of Dynamic Bipedal Robot Locomotion", ch. 5-6.

On the constraint surface Z = {y = 0, dy = 0} of Bezier virtual constraints
(:class:`~biped_course.control.outputs.VirtualConstraints`) the pose is a function of
the phase variable alone, q = q_d(theta) = A^-1 [h_d(theta); theta - theta0] with
A = [H0; c], and dq = q_d'(theta) theta_dot.  The constraints are *hybrid invariant*
when the impact map sends the end of Z (s = 1) back into Z (s = 0); then
:func:`invariant_outputs` fixes the first two coefficient columns from the last two:

* q- = q_d(theta_end), q+ = Delta_q(q-) (the relabelling); theta_start := theta(q+)
  and alpha_0 = H0 q+;
* dq- = q_d'(theta_end) (unit phase rate), dq+ = Delta_dq(q-) dq- (the impact's
  velocity map, linear in dq-), and alpha_1 = alpha_0 + (theta_end - theta_start) / M
  * H0 dq+ / (c dq+).

In shape coordinates the torso angle q_n is absolute and unactuated (B's last row is
zero) and D does not depend on it, so sigma = D_n(q) dq -- the last row of D times dq,
the robot's angular momentum about the stance foot, clockwise positive (minus
``model.angular_momentum``) -- obeys sigma_dot = -G_n(q).  On Z, sigma = I(theta)
theta_dot with I = D_n(q_d) q_d', and zeta = sigma^2 / 2 evolves as
d zeta / d theta = -I(theta) G_n(q_d(theta)).  With

    V(theta) = integral from theta_start to theta of I G_n,   V_zero = V(theta_end),

zeta(theta) = zeta+ - V(theta) over a step, and the impact gives sigma+ = delta_zero
sigma- (delta_zero = D_n(q+) dq+ / D_n(q-) dq-).  The restricted Poincare map is
rho(zeta-) = delta_zero^2 zeta- - V_zero, with the fixed point
zeta* = -V_zero / (1 - delta_zero^2), exponentially stable for 0 < delta_zero^2 < 1.

Criterion for existence used here (:attr:`ZeroDynamics.exists`): delta_zero > 0
(the impact keeps the direction of the phase), I(theta) keeps one sign over the step,
0 < delta_zero^2 < 1, zeta* > 0, and the phase velocity stays positive over the whole
step at the fixed point: min over theta of (delta_zero^2 zeta* - V(theta)) > 0.

May import: :mod:`biped_course.errors`, :mod:`~biped_course.model` and
:mod:`.outputs`.
"""
from __future__ import annotations

from dataclasses import dataclass
from math import comb

import numpy as np

from .. import docs
from ..errors import DesignError
from .outputs import VirtualConstraints


def _basis(deg, s):
    """Bezier basis C(deg, k) s^k (1-s)^(deg-k), shape (deg+1, len(s))."""
    s = np.atleast_1d(np.asarray(s, float))
    return np.array([comb(deg, k) * s ** k * (1 - s) ** (deg - k) for k in range(deg + 1)])


def surface(out, s):
    """The constraint surface's pose and its theta-derivatives at phases ``s``.

    Parameters
    ----------
    out : VirtualConstraints
        Bezier constraints whose H0 and c together fix q (A = [H0; c] invertible).
    s : array_like, shape (N,)
        Normalized phases, 0 to 1.

    Returns
    -------
    q, dq, ddq : ndarray, shape (N, n)
        q_d(theta), dq_d/dtheta and d2q_d/dtheta2 at each phase.
    theta : ndarray, shape (N,)
        The phase variable [rad].

    Raises
    ------
    DesignError
        If [H0; c] is singular (the constraints do not fix the pose).
    """
    A = np.vstack([out.H0, out.c])
    if A.shape[0] != A.shape[1] or abs(np.linalg.det(A)) < 1e-12:
        raise DesignError("[H0; c] is not invertible: the constraints and the phase "
                          "variable do not fix the pose")
    Ai = np.linalg.inv(A)
    s = np.atleast_1d(np.asarray(s, float))
    al = out.alpha
    M = al.shape[1] - 1
    dth = out.theta_end - out.theta_start
    theta = out.theta_start + s * dth
    b = al @ _basis(M, s)
    d1 = M * np.diff(al, axis=1) @ _basis(M - 1, s) / dth
    d2 = (M * (M - 1) * np.diff(al, 2, axis=1) @ _basis(M - 2, s) / dth ** 2 if M >= 2
          else np.zeros_like(b))
    N = len(s)
    q = (Ai @ np.vstack([b, theta - out.theta0])).T
    dq = (Ai @ np.vstack([d1, np.ones(N)])).T
    ddq = (Ai @ np.vstack([d2, np.zeros(N)])).T
    return q, dq, ddq, theta


@docs.fill
def surface_impact(model, out):
    """The impact at the end of the constraint surface (s = 1), per unit phase rate.

    Parameters
    ----------
    {model}
        In shape coordinates.
    {out}

    Returns
    -------
    dict
        ``q_minus``, ``dq_minus`` (pre-impact pose and velocity at theta_dot = 1),
        ``q_plus``, ``dq_plus`` (after impact and relabelling), ``F`` (the impulse
        [N s] at theta_dot- = 1 rad/s; it scales with theta_dot-), ``foot_height``
        (the swing foot's height at q-, zero when the step ends on the ground),
        ``liftoff`` (the trailing foot's vertical take-off velocity at
        theta_dot- = 1) and ``step_length`` [m].
    """
    q, dq, _, _ = surface(out, [1.0])
    q, dq = q[0], dq[0]
    r = model.impact(q, dq)
    foot = model.swing_foot(q)
    return {"q_minus": q, "dq_minus": dq, "q_plus": r.q, "dq_plus": r.dq,
            "F": np.asarray(r.F, float), "foot_height": float(foot[1]),
            "liftoff": float(r.dq_extended[-1]), "step_length": float(foot[0])}


@docs.fill
def invariant_outputs(model, out, foot_tol=1e-6):
    """Hybrid-invariant constraints: alpha_0, alpha_1 and theta_start from the impact.

    The last two coefficient columns (alpha_{M-1}, alpha_M), the middle ones and
    theta_end are kept; theta_start becomes theta(q+), alpha_0 = H0 q+ and
    alpha_1 = alpha_0 + (theta_end - theta_start) / M * H0 dq+ / (c dq+), so that
    the impact maps the end of the constraint surface into its start (WGK 2003).

    Parameters
    ----------
    {model}
        In shape coordinates.
    {out}
        Of Bezier degree M >= 3.
    foot_tol : float, optional
        The swing foot must be within this of the ground at s = 1 [m].

    Returns
    -------
    VirtualConstraints
        The invariant constraints.

    Raises
    ------
    DesignError
        For degree below 3, a step that does not end with the swing foot on the
        ground, or a post-impact phase rate of the wrong sign.
    """
    M = out.alpha.shape[1] - 1
    if M < 3:
        raise DesignError(f"invariant constraints need Bezier degree >= 3, not {M}")
    A = np.vstack([out.H0, out.c])
    Ai = np.linalg.inv(A)
    q_minus = Ai @ np.r_[out.alpha[:, -1], out.theta_end - out.theta0]
    foot = model.swing_foot(q_minus)
    if abs(foot[1]) > foot_tol:
        raise DesignError(f"the swing foot is {foot[1]:.3g} m above the ground at s = 1: "
                          "the step must end on the ground (choose alpha_M accordingly)")
    q_plus = model.relabel(q_minus)
    th_start = float(out.c @ q_plus + out.theta0)
    if not th_start < out.theta_end:
        raise DesignError(f"theta(q+) = {th_start:.4g} is not below theta_end = "
                          f"{out.theta_end:.4g}: the phase variable would not advance")
    dth = out.theta_end - th_start
    d1 = M * (out.alpha[:, -1] - out.alpha[:, -2]) / dth
    dq_minus = Ai @ np.r_[d1, 1.0]
    r = model.impact(q_minus, dq_minus)
    rate = float(out.c @ r.dq)
    if rate <= 0:
        raise DesignError(f"the impact reverses the phase variable (c dq+ = {rate:.3g} "
                          "per unit rate before)")
    alpha = out.alpha.copy()
    alpha[:, 0] = out.H0 @ r.q
    alpha[:, 1] = alpha[:, 0] + dth / M * (out.H0 @ r.dq) / rate
    return out.copy(alpha=alpha, theta_start=th_start)


@docs.fill
def invariance_error(model, out, theta_dot=1.0):
    """How far the impact throws the end of the constraint surface off it.

    Parameters
    ----------
    {model} {out}
    theta_dot : float, optional
        The pre-impact phase rate [rad/s].

    Returns
    -------
    y_plus, dy_plus : float
        max |y(q+)| [rad] and max |H(q+) dq+| [rad/s]; zero for invariant
        constraints.
    """
    imp = surface_impact(model, out)
    y, dy, _, _ = out.evaluate(imp["q_plus"], theta_dot * imp["dq_plus"])
    return float(np.abs(y).max()), float(np.abs(dy).max())


@docs.fill
@dataclass
class ZeroDynamics:
    """The hybrid zero dynamics of a walker on invariant constraints.

    Parameters
    ----------
    delta_zero : float
        Impact gain sigma+ = delta_zero sigma-.
    V_zero : float
        V(theta_end) [(kg m^2/s)^2].
    theta : ndarray, shape (N,)
        Phase grid over a step [rad].
    V : ndarray, shape (N,)
        V(theta) on the grid (0 at theta_start).
    I : ndarray, shape (N,)
        I(theta) = D_n(q_d) q_d' [kg m^2]: sigma = I theta_dot.
    step_length : float
        Distance covered by one step [m].
    impact : dict
        :func:`surface_impact` at unit phase rate.
    {out} {model}
    """
    delta_zero: float
    V_zero: float
    theta: np.ndarray
    V: np.ndarray
    I: np.ndarray
    step_length: float
    impact: dict
    out: object = None
    model: object = None

    @property
    def delta_zero_sq(self):
        """delta_zero^2: the derivative of the restricted map (its eigenvalue)."""
        return self.delta_zero ** 2

    @property
    def zeta_star(self):
        """Pre-impact zeta of the fixed point, -V_zero / (1 - delta_zero^2)."""
        d2 = self.delta_zero_sq
        return -self.V_zero / (1 - d2) if d2 != 1 else float("nan")

    @property
    def margin(self):
        """min over theta of delta_zero^2 zeta* - V(theta) [(kg m^2/s)^2], > 0 to walk."""
        return float(self.delta_zero_sq * self.zeta_star - self.V.max())

    @property
    def stable(self):
        """0 < delta_zero^2 < 1 (with delta_zero > 0)."""
        return bool(self.delta_zero > 0 and self.delta_zero_sq < 1)

    @property
    def exists(self):
        """The existence criterion of the module docstring (a periodic orbit on Z)."""
        return bool(self.stable and np.all(self.I * self.I[0] > 0) and self.zeta_star > 0
                    and self.margin > 0)

    def rho(self, zeta_minus):
        """The restricted Poincare map rho(zeta-) = delta_zero^2 zeta- - V_zero.

        Parameters
        ----------
        zeta_minus : float or ndarray
            Pre-impact zeta = sigma^2 / 2.

        Returns
        -------
        float or ndarray
            The next pre-impact zeta.
        """
        return self.delta_zero_sq * zeta_minus - self.V_zero

    def orbit(self, zeta_minus=None):
        """Phase rate, time and state along one step of the zero dynamics.

        Parameters
        ----------
        {zeta_minus}

        Returns
        -------
        dict
            ``theta``, ``theta_dot`` [rad/s], ``t`` [s] (from the step's start),
            ``q``, ``dq`` on the grid, ``period`` [s], ``speed`` [m/s].

        Raises
        ------
        DesignError
            When the phase velocity does not stay positive over the step.
        """
        from scipy.integrate import cumulative_simpson
        zm = self.zeta_star if zeta_minus is None else float(zeta_minus)
        zeta = self.delta_zero_sq * zm - self.V
        if not np.all(zeta > 0):
            raise DesignError("the phase velocity vanishes within the step: no gait")
        sigma = np.sign(self.I[0]) * np.sqrt(2 * zeta)
        th_dot = sigma / self.I
        t = cumulative_simpson(1.0 / th_dot, x=self.theta, initial=0.0)
        s = (self.theta - self.theta[0]) / (self.theta[-1] - self.theta[0])
        q, dqd, _, _ = surface(self.out, s)
        return {"theta": self.theta, "theta_dot": th_dot, "t": t, "q": q,
                "dq": dqd * th_dot[:, None], "period": float(t[-1]),
                "speed": self.step_length / float(t[-1])}

    def state(self, zeta_minus=None):
        """The post-impact state [q+; dq+] of the step after pre-impact ``zeta_minus``.

        Parameters
        ----------
        {zeta_minus}

        Returns
        -------
        ndarray, shape (2n,)
            [q+; dq+] on the constraint surface.
        """
        zm = self.zeta_star if zeta_minus is None else float(zeta_minus)
        th_dot_minus = np.sqrt(2 * zm) / abs(self.I[-1])
        return np.r_[self.impact["q_plus"], th_dot_minus * self.impact["dq_plus"]]

    def summary(self):
        """The zero dynamics in a few numbers.

        Returns
        -------
        dict
            ``delta_zero``, ``delta_zero_sq``, ``V_zero``, ``zeta_star``, ``margin``,
            ``exists``, ``stable`` and, when it exists, ``period`` and ``speed``.
        """
        d = {"delta_zero": self.delta_zero, "delta_zero_sq": self.delta_zero_sq,
             "V_zero": self.V_zero, "zeta_star": self.zeta_star, "margin": self.margin,
             "exists": self.exists, "stable": self.stable}
        if self.exists:
            o = self.orbit()
            d.update(period=o["period"], speed=o["speed"])
        return d


def _sigma_terms(model, q, dqd):
    """I = D_n(q) q_d' and G_n(q) at each row of q."""
    dyn, p, n = model.dyn, model.p, model.dof
    I = np.empty(len(q))
    Gn = np.empty(len(q))
    for k, (qk, dk) in enumerate(zip(q, dqd)):
        ql = qk.tolist()
        I[k] = dyn.D(ql, p)[n - 1] @ dk
        Gn[k] = dyn.G(ql, p)[n - 1]
    return I, Gn


@docs.fill
def impact_gain(model, out, imp=None):
    """delta_zero = sigma+ / sigma-, the impact's gain on the angular momentum.

    Parameters
    ----------
    {model} {out}
        Invariant.
    imp : dict, optional
        :func:`surface_impact`, if already computed.

    Returns
    -------
    float
        delta_zero.
    """
    imp = surface_impact(model, out) if imp is None else imp
    n = model.dof
    s_minus = model.D(imp["q_minus"])[n - 1] @ imp["dq_minus"]
    s_plus = model.D(imp["q_plus"])[n - 1] @ imp["dq_plus"]
    return float(s_plus / s_minus)


@docs.fill
def restricted_map(model, out, nodes=16):
    """delta_zero and V_zero alone, by Gauss-Legendre quadrature: the cheap 1-D map.

    Parameters
    ----------
    {model} {out}
        Invariant.
    nodes : int, optional
        Quadrature nodes over the step.

    Returns
    -------
    delta_zero, V_zero : float
        So that rho(zeta-) = delta_zero^2 zeta- - V_zero.
    """
    x, wq = np.polynomial.legendre.leggauss(nodes)
    s = 0.5 * (x + 1)
    q, dqd, _, _ = surface(out, s)
    I, Gn = _sigma_terms(model, q, dqd)
    V_zero = 0.5 * (out.theta_end - out.theta_start) * float(wq @ (I * Gn))
    return impact_gain(model, out), V_zero


@docs.fill
def zero_dynamics(model, out, samples=129, check=True, tol=1e-7):
    """The hybrid zero dynamics of ``out`` on ``model``.

    Parameters
    ----------
    {model}
        In shape coordinates: the last coordinate absolute, unactuated.
    {invariant_out}
    samples : int, optional
        Grid points over the step (odd; Simpson's rule).
    check : bool, optional
        Refuse constraints that are not invariant.
    tol : float, optional
        Invariance tolerance on y+ and dy+ (at unit phase rate).

    Returns
    -------
    ZeroDynamics
        delta_zero, V_zero, the grid with V(theta) and I(theta), the impact.

    Raises
    ------
    DesignError
        If the constraints are not invariant (with ``check``), or the model's last
        coordinate is actuated.
    """
    from scipy.integrate import cumulative_simpson
    n = model.dof
    if np.any(np.abs(model.B[n - 1]) > 0):
        raise DesignError("the zero dynamics here need an unactuated absolute last "
                          "coordinate (shape coordinates)")
    imp = surface_impact(model, out)
    if check:
        y, dy, _, _ = out.evaluate(imp["q_plus"], imp["dq_plus"])
        err = max(np.abs(y).max(), np.abs(dy).max())
        if err > tol:
            raise DesignError(f"the constraints are not impact invariant (|y+|, |dy+| up to "
                              f"{err:.3g}): build them with invariant_outputs()")
    s = np.linspace(0, 1, samples)
    q, dqd, _, theta = surface(out, s)
    I, Gn = _sigma_terms(model, q, dqd)
    V = cumulative_simpson(I * Gn, x=theta, initial=0.0)
    return ZeroDynamics(impact_gain(model, out, imp), float(V[-1]), theta, V, I,
                        imp["step_length"], imp, out, model)


@docs.fill
def periodic_state(model, out, what="these constraints"):
    """The post-impact state of the HZD's periodic orbit, or a clear error.

    Parameters
    ----------
    {model} {invariant_out}
    what : str
        The design, for the message (e.g. "step_angle=0.3, torso=0.3").

    Returns
    -------
    q0, dq0 : ndarray, shape (n,)
        Pose [rad] and velocity [rad/s] on the constraints.

    Raises
    ------
    DesignError
        When the zero dynamics have no periodic orbit.
    """
    zd = zero_dynamics(model, out)
    if not zd.exists:
        raise DesignError(f"no HZD gait for {what}: {zd.summary()}")
    x = zd.state()
    return x[:model.dof], x[model.dof:]


@docs.fill
def hzd_torques(model, out, zd, zeta_minus=None):
    """Torques, accelerations and states along one step of the zero dynamics.

    On Z, y'' = 0 fixes qdd = q_d' theta_ddot + q_d'' theta_dot^2; the unactuated row
    of D qdd + h = B u gives theta_ddot, and the actuated rows give u.

    Parameters
    ----------
    {model} {out}
    zd : ZeroDynamics
        Their zero dynamics.
    {zeta_minus}

    Returns
    -------
    dict
        :meth:`ZeroDynamics.orbit` plus ``ddq`` and ``u`` [N m] on the grid.
    """
    o = zd.orbit(zeta_minus)
    s = (o["theta"] - o["theta"][0]) / (o["theta"][-1] - o["theta"][0])
    q, d1, d2, _ = surface(out, s)
    n = model.dof
    td = o["theta_dot"]
    Bp = np.linalg.pinv(model.B)
    U = np.empty((len(s), model.B.shape[1]))
    DDQ = np.empty_like(q)
    for k in range(len(s)):
        ql = q[k].tolist()
        D = model.dyn.D(ql, model.p)
        h = model.dyn.h(ql, (d1[k] * td[k]).tolist(), model.p)
        a = D @ d1[k]
        b = D @ d2[k] * td[k] ** 2 + h
        tdd = -b[n - 1] / a[n - 1]
        ddq = d1[k] * tdd + d2[k] * td[k] ** 2
        DDQ[k] = ddq
        U[k] = Bp @ (D @ ddq + h)
    return {**o, "ddq": DDQ, "u": U}
