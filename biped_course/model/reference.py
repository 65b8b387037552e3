"""An independent derivation with sympy.physics.mechanics' ``LagrangesMethod``.

Used by the tests (to check :func:`biped_course.derive` against a model built a
different way) and by the benchmark (as the baseline for derivation time).  It knows
nothing of this package's kinematics: the chain is built from DH frames (2.15)-(2.21)
with mechanics' reference frames and points.
"""
from __future__ import annotations

import sympy as sp


def lagranges_method_model(dof):
    """Derive the swing model independently with ``LagrangesMethod``.

    The model uses relative (DH) coordinates and the physical convention.

    Parameters
    ----------
    dof : int
        Number of links.

    Returns
    -------
    q, dq : list of sympy.Function
        Generalized coordinates [rad] and their time derivatives [rad/s].
    params : dict
        Parameter name (``l1``, ``m1``, ``J1``, ``c1``, ..., ``g``) -> sympy symbol.
    mass_matrix : sympy.Matrix
        The mass matrix M.
    forcing : sympy.Matrix
        The forcing vector, with M qdd = forcing for zero input torques.
    """
    from sympy.physics.mechanics import (LagrangesMethod, Lagrangian, Point, ReferenceFrame,
                                         RigidBody, dynamicsymbols, inertia)
    n = dof
    torso = n % 2 == 1
    k = (n - 1) // 2 if torso else n // 2
    nl = 2 * k
    q = dynamicsymbols(f"q1:{n + 1}")
    dq = [qi.diff() for qi in q]
    P = {}
    for i in range(1, n + 1):
        for s in "lmJc":
            P[f"{s}{i}"] = sp.Symbol(f"{s}{i}", positive=True)
    P["g"] = sp.Symbol("g", positive=True)
    N = ReferenceFrame("N")
    O = Point("O")
    O.set_vel(N, 0)
    frames, points, bodies = [], [O], []
    prev = N
    for i in range(nl):                      # the leg chain, DH: theta_i = q_i
        A = prev.orientnew(f"A{i + 1}", "Axis", [q[i], prev.z])
        Pt = points[-1].locatenew(f"P{i + 1}", P[f"l{i + 1}"] * A.x)
        Pt.v2pt_theory(points[-1], N, A)
        frames.append(A)
        points.append(Pt)
        prev = A
    if torso:
        At = frames[k - 1].orientnew(f"A{n}", "Axis", [q[n - 1], frames[k - 1].z])
        frames.append(At)
    hip = points[k]
    for i in range(n):
        A = frames[i]
        c = P[f"c{i + 1}"]
        if torso and i == n - 1:
            G = hip.locatenew("G_t", c * A.x)
            G.v2pt_theory(hip, N, A)
        elif i < k:                          # stance link: hip side is its far end
            G = points[i + 1].locatenew(f"G{i + 1}", -c * A.x)
            G.v2pt_theory(points[i + 1], N, A)
        else:                                # swing link: hip side is its near end
            G = points[i].locatenew(f"G{i + 1}", c * A.x)
            G.v2pt_theory(points[i], N, A)
        body = RigidBody(f"B{i + 1}", G, A, P[f"m{i + 1}"],
                         (inertia(A, 0, 0, P[f"J{i + 1}"]), G))
        body.potential_energy = P[f"m{i + 1}"] * P["g"] * G.pos_from(O).dot(N.y)
        bodies.append(body)
    L = Lagrangian(N, *bodies)
    lm = LagrangesMethod(L, q)
    lm.form_lagranges_equations()
    return q, dq, P, lm.mass_matrix, lm.forcing
