"""The ground's force on the stance foot during a swing phase.

With the stance foot pinned at the origin, the extended model (2.76)-(2.95), whose
coordinates q_I = [q; x; y] add the stance foot's position, gives the contact force
as the Lagrange multiplier of the pin: the last two rows of

    D_I(q) qdd_I + C_I(q, dq_I) dq_I + G_I(q) = B_I u + [0; F],

with dq_I = [dq; 0; 0], qdd_I = [qdd; 0; 0].  D_I does not depend on x, y, so those
rows are D_I[n:, :n] qdd + (d/dt D_I[n:, :n]) dq + [0, m g].  The same force follows
from the total momentum balance F = m a_com + [0, m g] (:func:`ground_reaction_momentum`,
an independent check).  F = [F_x, F_y]: F_y > 0 presses the foot on the ground,
|F_x / F_y| is the friction coefficient the foot needs (2.64).
"""
from __future__ import annotations

import numpy as np


def _g(model):
    return float(model.params.get("g", 9.81))


def ground_reaction(model, q, dq, ddq, eps=1e-6):
    """The stance-foot force from the extended model (the pin's Lagrange multiplier).

    Parameters
    ----------
    model : NumericModel
        The compiled model.
    q, dq, ddq : array_like, shape (n,)
        Pose [rad], velocities [rad/s] and accelerations [rad/s^2] of the swing phase.
    eps : float, optional
        Step of the central difference for d/dt D_I.

    Returns
    -------
    ndarray, shape (2,)
        [F_x, F_y] [N], the ground on the stance foot.
    """
    q, dq, ddq = (np.asarray(v, float) for v in (q, dq, ddq))
    n = model.dof
    rows = model.Di(q)[n:, :n]
    Dp = model.Di(q + eps * dq)[n:, :n]
    Dm = model.Di(q - eps * dq)[n:, :n]
    dD = (Dp - Dm) / (2 * eps)
    return rows @ ddq + dD @ dq + np.array([0.0, model.total_mass * _g(model)])


def ground_reaction_momentum(model, q, dq, ddq, eps=1e-6):
    """The stance-foot force from the total momentum balance F = m a_com + [0, m g].

    Parameters
    ----------
    model : NumericModel
        The compiled model.
    q, dq, ddq : array_like, shape (n,)
        Pose [rad], velocities [rad/s] and accelerations [rad/s^2].
    eps : float, optional
        Step of the central difference in q.

    Returns
    -------
    ndarray, shape (2,)
        [F_x, F_y] [N].
    """
    q, dq, ddq = (np.asarray(v, float) for v in (q, dq, ddq))
    kin, p, m = model.kin, model.p, model.masses

    def v(qq, dd):
        return np.asarray(kin.com_velocity(qq.tolist(), dd.tolist(), p), float)
    a = v(q, ddq) + (v(q + eps * dq, dq) - v(q - eps * dq, dq)) / (2 * eps)
    return m @ a + np.array([0.0, model.total_mass * _g(model)])
