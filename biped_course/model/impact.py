"""Rigid impact, thesis chapter 2.5: extended model, impact map, relabelling.

The swing model is extended by the stance-foot position p = [x, y] (2.51), so that
the impulse at the swing foot can act on a free body.  With D_I the extended mass
matrix and J = d p_end / d q_I the swing-foot Jacobian (2.61), conservation of
generalized momentum (2.58), the virtual-work form of the impulse (2.62) and the
no-slip condition (2.65) give the linear system (2.66)

    [ D_I  -J' ] [ qd_I+  ]   [ D_I qd_I- ]
    [ J     0  ] [ F_end  ] = [ 0         ]

solved once per impact (numerically: never an explicit inverse).  The legs then
swap roles, q+ = Q q + Pi, qd+ = Q qd (2.71)-(2.74).
"""
from __future__ import annotations

import numpy as np

from ..errors import ModelError


def extended_model(sw):
    """Build the extended model D_I, C_I, G_I, B_I (2.76)-(2.95) and the foot Jacobian.

    The coordinates are q_I = [q; x; y], with (x, y) the stance-foot position.

    Parameters
    ----------
    sw : dict
        The swing model, as returned by :func:`lagrange.swing_model`.

    Returns
    -------
    dict
        ``qI``, ``dqI`` (extended coordinates and velocities), ``Di``, ``Ci``, ``Gi``,
        ``Bi`` (the extended model), ``p_end`` (swing-foot position), ``J_end`` (its
        Jacobian d p_end / d q_I (2.61)), ``Q``, ``Pi`` (the relabelling), all sympy.
    """
    import sympy as sp

    from .kinematics import relabelling
    from .lagrange import christoffel_C, mass_matrix

    ch = sw["chain"]
    n = ch.dof
    x, y = sp.symbols("x y")
    dx, dy = sp.symbols("dx dy")
    qI = sp.Matrix.vstack(sw["q"], sp.Matrix([x, y]))
    dqI = sp.Matrix.vstack(sw["dq"], sp.Matrix([dx, dy]))
    convention = "physical" if sw["params"].get("c1") is not None else "thesis"
    DI = mass_matrix(ch, sw["com_terms"], sw["link_symbols"], convention, extended=True)
    CI = christoffel_C(DI, sw["q"], dqI)
    g = sw["params"]["g"]
    Ep_I = sw["Ep"] + g * y * sp.Add(*[s[1] for s in sw["link_symbols"]])
    GI = sp.Matrix([sp.diff(Ep_I, v) for v in qI])
    BI = sp.Matrix.vstack(sw["B"], sp.zeros(2, sw["B"].shape[1]))
    p_end = sw["p"][ch.swing_foot] + sp.Matrix([x, y])
    J = p_end.jacobian(qI)
    Q, Pi = relabelling(n, ch.coords)
    return dict(qI=qI, dqI=dqI, Di=DI, Ci=CI, Gi=GI, Bi=BI, p_end=p_end, J_end=J,
                Q=Q, Pi=Pi)


class ImpactResult(tuple):
    """Outcome of one impact: unpacks as ``q_plus, dq_plus, F = model.impact(q, dq)``.

    ``q``, ``dq``: the state after the impact *and* the relabelling (2.71)-(2.72).
    ``F``: the impulse [F_x, F_y] of the ground on the landing foot (N s) (2.66).
    ``dq_extended``: qd_I^+ in the pre-impact labels, [qd; xd; yd] (the old stance
    foot's take-off velocity in the last two entries).

    Parameters
    ----------
    q : ndarray
        Post-impact configuration, relabelled [rad].
    dq : ndarray
        Post-impact velocities, relabelled [rad/s].
    F : ndarray
        Impulse [F_x, F_y] of the ground on the landing foot [N s].
    dq_extended : ndarray
        qd_I^+ in the pre-impact labels, [qd; xd; yd].
    """

    def __new__(cls, q, dq, F, dq_extended):
        obj = super().__new__(cls, (q, dq, F))
        obj.dq_extended = dq_extended
        return obj

    q = property(lambda self: self[0])
    dq = property(lambda self: self[1])
    F = property(lambda self: self[2])

    @property
    def friction_ratio(self):
        """|F_x / F_y|: the impact needs a friction coefficient mu above this (2.64);
        inf when F_y <= 0 (the ground would have to pull the foot down)."""
        Fx, Fy = self.F
        return float(abs(Fx / Fy)) if Fy > 0 else float("inf")


def solve_impact(DI, J, dq, Q, Pi, q):
    """One linear solve of (2.66), then the relabelling (2.71)-(2.72).

    Parameters
    ----------
    DI : ndarray, shape (n+2, n+2)
        Extended mass matrix at the pre-impact q.
    J : ndarray, shape (2, n+2)
        Swing-foot Jacobian at the pre-impact q.
    dq : ndarray, shape (n,)
        Pre-impact joint velocities [rad/s] (the stance foot is still, so
        qd_I- = [dq; 0; 0]).
    Q : ndarray, shape (n, n)
        Relabelling matrix (2.71).
    Pi : ndarray, shape (n,)
        Relabelling offset [rad].
    q : ndarray, shape (n,)
        Pre-impact configuration [rad].

    Returns
    -------
    ImpactResult
        Post-impact ``q``, ``dq`` (relabelled), the impulse ``F`` [N s] and
        ``dq_extended``.

    Raises
    ------
    ModelError
        If the system (2.66) is singular at this pose (the swing foot's Jacobian
        has lost rank).
    """
    n = len(dq)
    N = n + 2
    dqI = np.zeros(N)
    dqI[:n] = dq
    A = np.zeros((N + 2, N + 2))
    A[:N, :N] = DI
    A[:N, N:] = -J.T
    A[N:, :N] = J
    rhs = np.zeros(N + 2)
    rhs[:N] = DI @ dqI
    try:
        sol = np.linalg.solve(A, rhs)
    except np.linalg.LinAlgError:
        raise ModelError("the impact system (2.66) is singular at this pose: the swing "
                         "foot's Jacobian has lost rank (a stretched or folded leg?)") from None
    dq_plus_I = sol[:N]
    F = sol[N:]
    return ImpactResult(Q @ q + Pi, Q @ dq_plus_I[:n], F, dq_plus_I)
