"""The closed loop of fig. 3.1: IO linearization (2.107), LQR (2.123), saturation.

Every evaluation is numeric: D^-1 B and D^-1 h come from one linear solve with D,
never from a symbolic inverse.
"""
from __future__ import annotations

import numpy as np

from scipy.linalg import lapack

from .. import docs
from ..errors import DesignError, SingularDecouplingError  # noqa: F401  (re-exported)


def _solve(A, b):
    """A^-1 b by LAPACK's gesv, without numpy's per-call overhead (4 per RK4 step)."""
    x, info = lapack.dgesv(A, b)[2:]
    if info != 0:
        raise np.linalg.LinAlgError("singular matrix")
    return x


def _singular_values(A):
    """Singular values of A, largest first (LAPACK's gesdd)."""
    return lapack.dgesdd(A, compute_uv=0)[1]


@docs.fill
class Controller:
    """u = (L_g L_f h)^-1 (v - L_f^2 h), v = -K z (2.107), (2.123), then saturation.

    Parameters
    ----------
    {model} {outputs}
        As many as the model has inputs.
    K : array_like, shape (m, 2m)
        The LQR gain over z = [y1, y1', y2, y2', ...] (2.121).
    {u_max}
    cond_max : float, optional
        Condition number above which the decoupling matrix counts as singular.

    Raises
    ------
    DesignError
        If the outputs do not fit the model, K has the wrong shape, or a torque
        limit is not positive.
    """

    def __init__(self, model, outputs, K, u_max=None, cond_max=1e8):
        self.model, self.outputs = model, outputs
        self.K = np.atleast_2d(np.asarray(K, float))
        m = outputs.m
        if m != model.n_inputs:
            raise DesignError(f"{m} outputs for {model.n_inputs} inputs: IO linearization "
                             "needs as many outputs as inputs")
        if outputs.n != model.dof:
            raise DesignError(f"outputs are written for dof {outputs.n}, the model has "
                             f"dof {model.dof}")
        if self.K.shape != (m, 2 * m):
            raise DesignError(f"K has shape {self.K.shape}, expected {(m, 2 * m)}")
        if u_max is not None:
            try:
                u_max = np.broadcast_to(np.asarray(u_max, float), (m,)).copy()
            except (TypeError, ValueError):
                raise DesignError(f"u_max = {u_max!r}: give one torque limit, or one per "
                                  f"input ({m}) [N m]") from None
            if not np.all(u_max > 0):             # NaN too: it would switch saturation off
                raise DesignError(f"u_max = {u_max.tolist()}: torque limits must be positive "
                                  "numbers [N m] (inf for none)")
        self.u_max = u_max
        self.cond_max = cond_max
        self._B = model.B
        self._rhs = np.column_stack([model.B, np.zeros(model.dof)])   # [B, h], h per call
        self._dyn, self._p = model.dyn, model.p

    def lie(self, q, dq):
        """(y, dy, L_g L_f h, L_f^2 h) at a state, numerically (2.100)-(2.105).

        Parameters
        ----------
        {q} {dq}

        Returns
        -------
        y, dy : ndarray, shape (m,)
            Outputs [rad] and their rates [rad/s].
        LgLf : ndarray, shape (m, m)
            The decoupling matrix L_g L_f h.
        Lf2 : ndarray, shape (m,)
            L_f^2 h.
        """
        ql, dql = list(q), list(dq)
        D = self._dyn.D(ql, self._p)
        h = self._dyn.h(ql, dql, self._p)
        X = np.linalg.solve(D, np.column_stack([self._B, h]))     # [D^-1 B, D^-1 h]
        y, dy, H, curv = self.outputs.evaluate(q, dq)
        A = H @ X[:, :-1]
        Lf2 = curv - H @ X[:, -1]
        return y, dy, A, Lf2

    def decoupling_cond(self, q, dq=None):
        """Condition number of the decoupling matrix L_g L_f h at a state.

        Parameters
        ----------
        {q} {dq}
            Zero by default.

        Returns
        -------
        float
            The 2-norm condition number.
        """
        dq = np.zeros(len(q)) if dq is None else dq
        return float(np.linalg.cond(self.lie(q, dq)[2]))

    @staticmethod
    def z(y, dy):
        """z = [y1, y1', y2, y2', ...] (2.121).

        Parameters
        ----------
        y, dy : array_like, shape (m,)
            Outputs and their rates.

        Returns
        -------
        ndarray, shape (2m,)
            The interleaved state z.
        """
        return np.column_stack([y, dy]).ravel()

    def _pass(self, q, dq, t=None, v=None):
        """(ddq, M, u, y, dy, cond): one pass of the closed loop of fig. 3.1."""
        ql, dql = list(q), list(dq)
        rhs = self._rhs
        rhs[:, -1] = self._dyn.h(ql, dql, self._p)
        X = _solve(self._dyn.D(ql, self._p), rhs)
        y, dy, H, curv = self.outputs.evaluate(q, dq)
        XB, Xh = X[:, :-1], X[:, -1]
        A = H @ XB
        Lf2 = curv - H @ Xh
        if v is None:
            v = -self.K @ np.column_stack([y, dy]).ravel()
        sv = _singular_values(A)
        cond = sv[0] / sv[-1] if sv[-1] > 0 else np.inf
        if not np.isfinite(cond) or cond > self.cond_max:
            raise SingularDecouplingError(q, dq, cond, t)
        M = _solve(A, v - Lf2)
        u = M if self.u_max is None else np.clip(M, -self.u_max, self.u_max)
        return XB @ u - Xh, M, u, y, dy, cond

    def torques(self, q, dq, t=None, v=None):
        """Evaluate the control law at a state.

        Parameters
        ----------
        {q} {dq}
        t : float, optional
            Time [s], reported in the error if the decoupling matrix is singular.
        v : array_like, shape (m,), optional
            Overrides the LQR law v = -K z (e.g. a step for the linearity check).

        Returns
        -------
        M : ndarray, shape (m,)
            The controller's torques before saturation [N m].
        u : ndarray, shape (m,)
            The saturated input torques [N m].
        y, dy : ndarray, shape (m,)
            The outputs [rad] and their rates [rad/s].

        Raises
        ------
        SingularDecouplingError
            Where L_g L_f h is singular (condition number above ``cond_max``).
        """
        return self._pass(np.asarray(q, float), np.asarray(dq, float), t, v)[1:5]

    def flow(self, t, x, out=None):
        """Evaluate dx/dt of the controlled swing phase in numpy.

        The same closed loop as the compiled kernel's ``flow``.

        Parameters
        ----------
        t : float
            Time [s] (for the error message).
        x : ndarray, shape (2n,)
            State [q; dq].
        out : ndarray, shape (4m + 1,), optional
            Filled with [M, u, y, dy, cond].

        Returns
        -------
        ndarray, shape (2n,)
            [dq; ddq].

        Raises
        ------
        SingularDecouplingError
            Where L_g L_f h is singular.
        """
        n, m = self.model.dof, self.outputs.m
        q, dq = x[:n], x[n:]
        ddq, M, u, y, dy, cond = self._pass(q, dq, t)
        if out is not None:
            out[:m], out[m:2 * m], out[2 * m:3 * m], out[3 * m:4 * m] = M, u, y, dy
            out[4 * m] = cond
        return np.concatenate([dq, ddq])

    def closed_loop(self, v=None):
        """f(t, x) of the controlled swing phase, x = [q; dq].

        Parameters
        ----------
        v : callable, optional
            v(t) overriding the LQR law; None uses v = -K z.

        Returns
        -------
        callable
            f(t, x) -> dx/dt; raises :class:`SingularDecouplingError` where the
            decoupling matrix is singular.
        """
        n = self.model.dof

        def f(t, x):
            x = np.asarray(x, float)
            ddq = self._pass(x[:n], x[n:], t, None if v is None else v(t))[0]
            return np.concatenate([x[n:], ddq])
        return f


@docs.fill
def linearity_check(model, outputs, q_free, t_end=0.5, v=None, plant=None, rtol=1e-10,
                    atol=1e-10):
    """Compare the IO-linearized robot with its linear replacement (section 2.7).

    Both are driven with the same step v from y = 0, y' = 0 (2.117)-(2.118) and their
    outputs are compared (fig. 2.6).

    Parameters
    ----------
    {model}
        The one that is linearized.
    {outputs}
    q_free : array_like
        A pose whose uncontrolled coordinates are used; the controlled ones are set
        so that y = 0, and dq = 0.
    t_end : float, optional
        Duration [s].
    v : array_like, shape (m,), optional
        The step input; ones by default.
    plant : NumericModel, optional
        The model that is simulated (default: the one linearized); a different plant
        shows what a model mismatch does (the "gain constants" of fig. 2.7).
    rtol, atol : float, optional
        Tolerances of the integrator (DOP853).

    Returns
    -------
    dict
        ``t``, ``y`` (robot), ``y_lin`` (replacement), ``max_error``, ``gain``
        (y_lin / y at the end) and ``q0`` (the initial pose).

    Raises
    ------
    RuntimeError
        If the integration fails.
    SingularDecouplingError
        If the decoupling matrix becomes singular on the way.
    """
    from scipy.integrate import solve_ivp
    m = outputs.m
    v = np.ones(m) if v is None else np.asarray(v, float)
    q0 = pose_on_outputs(outputs, q_free)
    n = model.dof
    ctrl = Controller(model, outputs, np.zeros((m, 2 * m)))
    plant = plant or model
    pdyn, pp, pB = plant.dyn, plant.p, plant.B

    def f(t, x):
        q, dq = x[:n], x[n:]
        _, u, _, _ = ctrl.torques(q, dq, t, v)
        ddq = np.linalg.solve(pdyn.D(list(q), pp), pB @ u - pdyn.h(list(q), list(dq), pp))
        return np.concatenate([dq, ddq])
    t = np.linspace(0, t_end, 101)
    sol = solve_ivp(f, (0, t_end), np.concatenate([q0, np.zeros(n)]), t_eval=t,
                    method="DOP853", rtol=rtol, atol=atol)
    if not sol.success:
        raise RuntimeError(f"linearity check integration failed: {sol.message}")
    y = np.array([outputs.y(x[:n]) for x in sol.y.T])
    y_lin = np.outer(t ** 2 / 2, v)          # the double integrators from z = 0
    err = float(np.abs(y - y_lin).max())
    with np.errstate(divide="ignore", invalid="ignore"):
        gain = y_lin[-1] / y[-1]
    return {"t": t, "y": y, "y_lin": y_lin, "max_error": err, "gain": gain, "q0": q0}


def pose_on_outputs(outputs, q_free, iters=50):
    """Find a pose with y(q) = 0 that keeps the free coordinates of ``q_free``.

    Newton (least squares) on the controlled combinations; exact in one step for the
    thesis's outputs.

    Parameters
    ----------
    outputs : OutputFamily
        The outputs to zero.
    q_free : array_like, shape (n,)
        Starting pose [rad].
    iters : int, optional
        Most Newton steps.

    Returns
    -------
    ndarray, shape (n,)
        The pose [rad]; the last iterate if it did not converge.
    """
    q = np.array(q_free, float)
    for _ in range(iters):
        y = outputs.y(q)
        if np.abs(y).max() < 1e-13:
            break
        H = outputs.H(q)
        q = q - np.linalg.lstsq(H, y, rcond=None)[0]
    return q
