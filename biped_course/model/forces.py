"""The ground's force on the stance foot during a swing phase, and at rest.

With the stance foot pinned at the origin, the extended model (2.76)-(2.95), whose
coordinates q_I = [q; x; y] add the stance foot's position, gives the contact force
as the Lagrange multiplier of the pin: the last two rows of

    D_I(q) qdd_I + C_I(q, dq_I) dq_I + G_I(q) = B_I u + [0; F],

with dq_I = [dq; 0; 0], qdd_I = [qdd; 0; 0].  D_I does not depend on x, y, so those
rows are D_I[n:, :n] qdd + (d/dt D_I[n:, :n]) dq + [0, m g]
(:func:`ground_reaction`).  The same force follows from the total momentum balance
F = dP/dt + [0, m g], P = sum_i m_i dc_i/dt the robot's linear momentum
(:func:`ground_reaction_momentum`, an independent check: it uses the centres of mass,
not D_I).  F = [F_x, F_y]: F_y > 0 presses the foot on the ground, |F_x / F_y| is the
friction coefficient the foot needs (2.64).  The impact impulse (2.66)-(2.67) is the
jump of the same momentum, F_imp = P+ - P- (:func:`linear_momentum`).
"""
from __future__ import annotations

import numpy as np

from .. import docs
from ..errors import ModelError


def _g(model):
    return float(model.params.get("g", 9.81))


def _weight(model):
    return np.array([0.0, model.total_mass * _g(model)])


def _states(model, *vs):
    n = model.dof
    out = []
    for name, v in zip(("q", "dq", "ddq"), vs):
        a = np.asarray(v, float)
        if a.shape != (n,) or not np.all(np.isfinite(a)):
            raise ModelError(f"{name} = {v!r}: expected {n} finite numbers for the "
                             f"dof-{n} model")
        out.append(a)
    return out


@docs.fill
def ground_reaction(model, q, dq, ddq, eps=1e-6):
    """The stance-foot force from the extended model (the pin's Lagrange multiplier).

    The last two rows of the extended model (2.76)-(2.95) with the stance foot at rest,
    dq_I = [dq; 0; 0], qdd_I = [qdd; 0; 0]:

        F = D_I[n:, :n](q) qdd + (d/dt D_I[n:, :n]) dq + [0, m g].

    The time derivative d/dt D_I = sum_k dD_I/dq_k dq_k is the directional derivative
    of D_I along dq, taken by a central difference (accurate to about 1e-10 of the
    weight; :func:`ground_reaction_momentum` is exact).

    Parameters
    ----------
    {model} {q} {dq} {ddq}
        The state is one of the swing phase.
    eps : float, optional
        Step of the central difference for d/dt D_I [s].

    Returns
    -------
    ndarray, shape (2,)
        [F_x, F_y] [N], the ground on the stance foot.

    {raises_state}
    """
    q, dq, ddq = _states(model, q, dq, ddq)
    n = model.dof
    rows = model.Di(q)[n:, :n]
    Dp = model.Di(q + eps * dq)[n:, :n]
    Dm = model.Di(q - eps * dq)[n:, :n]
    dD = (Dp - Dm) / (2 * eps)
    return rows @ ddq + dD @ dq + _weight(model)


@docs.fill
def linear_momentum(model, q, dq, base_velocity=(0.0, 0.0)):
    """The robot's linear momentum P = sum_i m_i dc_i/dt.

    Parameters
    ----------
    {model} {q} {dq}
    base_velocity : array_like, shape (2,), optional
        Velocity of the stance foot [m/s] (the last two entries of dq_I of the
        extended model; zero while it is pinned).

    Returns
    -------
    ndarray, shape (2,)
        P [kg m/s]; the impact impulse (2.66) is its jump, P+ - P-.

    {raises_state}
    """
    q, dq = _states(model, q, dq)
    v = np.asarray(model.kin.com_velocity(q.tolist(), dq.tolist(), model.p), float)
    return model.masses @ v + model.total_mass * np.asarray(base_velocity, float)


def _batch(model, q, dq, ddq):
    """q, dq, ddq as (N, n) arrays (one row a state), or ModelError."""
    n = model.dof
    out = []
    for name, v in zip(("q", "dq", "ddq"), (q, dq, ddq)):
        a = np.asarray(v, float)
        if a.ndim not in (1, 2) or a.shape[-1] != n or not np.all(np.isfinite(a)):
            raise ModelError(f"{name}: expected {n} finite numbers per state for the "
                             f"dof-{n} model, got shape {a.shape}")
        out.append(np.atleast_2d(a))
    if len({a.shape for a in out}) != 1:
        raise ModelError(f"q, dq, ddq have different shapes {[a.shape for a in out]}")
    return out


@docs.fill
def ground_reaction_momentum(model, q, dq, ddq):
    """The stance-foot force from the total momentum balance F = dP/dt + [0, m g].

    Every centre of mass is c_i = sum_j kappa_ij u(psi_j), u(psi) = [sin psi, cos psi],
    with the link orientations psi = A q + b (the model's planar structure), so

        dP/dt = sum_j gamma_j (u'(psi_j) psi_j'' - u(psi_j) psi_j'^2),
        gamma_j = sum_i m_i kappa_ij,

    exactly, without D_I and without a difference quotient.  Many states at once:
    pass arrays of shape (N, n).

    Parameters
    ----------
    {model}
    q, dq, ddq : array_like, shape (n,) or (N, n)
        Pose [rad], velocities [rad/s] and accelerations [rad/s^2], one row a state.

    Returns
    -------
    ndarray, shape (2,) or (N, 2)
        [F_x, F_y] [N].

    Raises
    ------
    ModelError
        For states of the wrong length, of different shapes, or with NaN or inf.
    """
    single = np.ndim(q) == 1
    q, dq, ddq = _batch(model, q, dq, ddq)
    A, b = model.dyn.PSI_A, model.dyn.PSI_B
    kappa = model.dyn.structure(model.p)[4]
    gamma = model.masses @ kappa
    psi, w, dw = q @ A.T + b, dq @ A.T, ddq @ A.T
    s, c = np.sin(psi), np.cos(psi)
    F = np.column_stack([(c * dw - s * w ** 2) @ gamma, (-s * dw - c * w ** 2) @ gamma])
    F += _weight(model)
    return F[0] if single else F


@docs.fill
def accelerations(model, q, dq, u=None):
    """qdd = D^-1 (B u - h) (2.50) for many states at once.

    The same as :meth:`NumericModel.accel` row by row, from the model's planar
    structure (D = A' M(psi) A + D0, h = A' f + Bd dq; see
    :func:`biped_course.model.lagrange.planar_structure`) in a few array operations.

    Parameters
    ----------
    {model}
    q, dq : array_like, shape (N, n)
        Poses [rad] and velocities [rad/s], one row a state.
    u : array_like, shape (N, n_inputs), optional
        Torques [N m]; None for none.

    Returns
    -------
    ndarray, shape (N, n)
        Accelerations [rad/s^2].

    Raises
    ------
    ModelError
        For states or torques of the wrong shape, or with NaN or inf in them.
    """
    q, dq, _ = _batch(model, q, dq, dq)
    A, b = model.dyn.PSI_A, model.dyn.PSI_B
    mu, D0, gg = model.dyn.structure(model.p)[:3]
    psi, w = q @ A.T + b, dq @ A.T
    diff = psi[:, :, None] - psi[:, None, :]
    D = np.einsum("ai,kab,bj->kij", A, mu * np.cos(diff), A) + D0
    f = np.einsum("kab,kb->ka", mu * np.sin(diff), w ** 2) - gg * np.sin(psi)
    rhs = -(f @ A + dq @ model.damping_matrix.T)
    if u is not None:
        u = np.atleast_2d(np.asarray(u, float))
        if u.shape != (len(q), model.n_inputs) or not np.all(np.isfinite(u)):
            raise ModelError(f"u: expected shape {(len(q), model.n_inputs)} of finite "
                             f"torques, got {u.shape}")
        rhs = rhs + u @ model.B.T
    return np.linalg.solve(D, rhs[..., None])[..., 0]


@docs.fill
def static_torques(model, q, tol=1e-9):
    """The torques that hold the robot still at pose q: B u = G(q).

    A point-footed robot can stand still only with its centre of gravity right above
    the stance foot (the unactuated row of the model is the angular-momentum balance
    about the foot, dsigma/dt = -m g x_cog); then the ground carries the weight,
    F = [0, m g].

    Parameters
    ----------
    {model} {q}
    tol : float, optional
        The largest residual |B u - G| accepted, relative to |G|.

    Returns
    -------
    ndarray, shape (n_inputs,)
        The torques [N m].

    Raises
    ------
    ModelError
        If no torques hold the pose (the centre of gravity is not above the foot).
    """
    (q,) = _states(model, q)
    G = model.G(q)
    u, *_ = np.linalg.lstsq(model.B, G, rcond=None)
    res = float(np.abs(model.B @ u - G).max())
    if res > tol * max(1.0, float(np.abs(G).max())):
        x = float(model.cog(q)[0])
        raise ModelError(f"no torques hold this pose: its centre of gravity is {x:+.4f} m "
                         "from the stance foot (it must be right above it)")
    return u
