"""Swing-phase model D(q) qdd + C(q, qd) qd + G(q) = B u  (2.27), thesis chapter 2.4.

Two routes to the same matrices:

* :func:`swing_model` -- the fast route used by :func:`biped_course.derive`.  Every
  point of the robot is a sum of terms ``c * u(psi)`` (see :mod:`kinematics`), so the
  velocity products that make up the kinetic energy are ``cos(psi_a - psi_b)`` terms
  that need no simplification.  D is the Hessian of Ek in qd (2.30), C its Christoffel
  form (2.33), G = (dEp/dq)' (2.31), B = d^2 A / dq dM (2.32).
* :func:`lagrange_equations` -- the thesis's literal route, (2.28)-(2.33): form
  c = d/dt(dEk/dqd) - dEk/dq and read D, C off it.  Slow, kept for teaching and tests.
"""
from __future__ import annotations

import sympy as sp

from .kinematics import chain, point_terms, terms_to_vec

from .checks import CONVENTIONS, check_convention  # noqa: F401  (re-exported)


def parameter_symbols(dof, convention="physical"):
    """The model's parameters as an ordered dict name -> positive Symbol.

    physical: l_i, m_i, J_i, c_i for every link, and g.
    thesis: the thesis writes every leg segment with link 1's l1, m1, J1 (2.36)-(2.48),
    so only l1, m1, J1, the torso's l_n, m_n, J_n (odd dof) and g exist.

    Parameters
    ----------
    dof : int
        Number of links.
    convention : {"physical", "thesis"}
        Model convention.

    Returns
    -------
    dict
        Parameter name -> ``sympy.Symbol`` (positive), in the model's order.

    Raises
    ------
    ModelError
        For an unknown convention.
    """
    check_convention(convention)
    names = []
    if convention == "physical":
        for i in range(1, dof + 1):
            names += [f"l{i}", f"m{i}", f"J{i}", f"c{i}"]
    else:
        names += ["l1", "m1", "J1"]
        if dof % 2 == 1:
            names += [f"l{dof}", f"m{dof}", f"J{dof}"]
    names.append("g")
    return {nm: sp.Symbol(nm, positive=True) for nm in names}


def _link_symbols(ch, P, convention):
    """Per link (l, m, J, c) symbols; c is None in the thesis convention."""
    out = []
    for lk in ch.links:
        i = lk.index
        if convention == "thesis" and lk.role != "torso":
            i = 1
        c = P.get(f"c{i}") if convention == "physical" else None
        out.append((P[f"l{i}"], P[f"m{i}"], P[f"J{i}"], c))
    return out


def com_terms(ch, P, convention):
    """Centres of mass as term lists.

    physical: at c_i from the link's hip-side joint, along the link.
    thesis: at p_i / 2, half the endpoint's position vector (errata 1).

    Parameters
    ----------
    ch : Chain
        The walker's skeleton (:func:`kinematics.chain`).
    P : dict
        Parameter name -> symbol, from :func:`parameter_symbols`.
    convention : {"physical", "thesis"}
        Model convention.

    Returns
    -------
    pts : list of list of (sympy.Expr, sympy.Expr)
        The points p_0..p_n as term lists (:func:`kinematics.point_terms`).
    coms : list of list of (sympy.Expr, sympy.Expr)
        Each link's centre of mass as a term list.
    syms : list of tuple
        Each link's (l, m, J, c) symbols; c is None in the thesis convention.
    """
    syms = _link_symbols(ch, P, convention)
    pts = point_terms(ch, [s[0] for s in syms])
    out = []
    for lk, (l, m, J, c) in zip(ch.links, syms):
        if convention == "physical":
            out.append(pts[lk.base] + [(c, lk.psi)])
        else:
            end = lk.index                       # p_i, the endpoint of link i
            out.append([(cf / 2, ps) for cf, ps in pts[end]])
    return pts, out, syms


def _velocity_columns(terms, coords):
    """Columns of the CoM Jacobian d p_g / d q as term lists: d/dq_j sum c u(psi)
    = sum c dpsi/dq_j u'(psi), u'(psi) = [cos psi, -sin psi]."""
    cols = []
    for qj in coords:
        col = []
        for c, psi in terms:
            a = sp.diff(psi, qj)
            if a != 0:
                col.append((c * a, psi))
        cols.append(col)
    return cols


def _dot(col_a, col_b):
    """u'(a).u'(b) = cos(a - b): the dot product of two term-list velocities."""
    return sp.Add(*[ca * cb * sp.cos(pa - pb) for ca, pa in col_a for cb, pb in col_b])


def _translation_dot(col, axis):
    """e_x . sum c u'(psi) = sum c cos psi;  e_y . ... = -sum c sin psi."""
    f = sp.cos if axis == 0 else (lambda x: -sp.sin(x))
    return sp.Add(*[c * f(psi) for c, psi in col])


def mass_matrix(ch, coms, syms, convention, extended=False):
    """Assemble the mass matrix D(q) (2.30), or the extended D_I(q_I) (2.51).

    The matrix is sum m_i Jv_i' Jv_i plus the rotational part; the extended one adds
    the stance-foot position [x, y] as two last coordinates.

    Parameters
    ----------
    ch : Chain
        The walker's skeleton (:func:`kinematics.chain`).
    coms : list of list of (sympy.Expr, sympy.Expr)
        Centres of mass as term lists (:func:`com_terms`).
    syms : list of tuple
        Each link's (l, m, J, c) symbols.
    convention : {"physical", "thesis"}
        Model convention.
    extended : bool, optional
        Build D_I of the model extended by the stance-foot position.

    Returns
    -------
    sympy.Matrix
        D, shape (n, n), or D_I, shape (n+2, n+2); symmetric.
    """
    n = ch.dof
    N = n + 2 if extended else n
    D = sp.zeros(N, N)
    for lk, terms, (l, m, J, c) in zip(ch.links, coms, syms):
        cols = _velocity_columns(terms, ch.q)
        for i in range(n):
            for j in range(i, n):
                if cols[i] and cols[j]:
                    D[i, j] += m * _dot(cols[i], cols[j])
            if extended:
                for ax in (0, 1):
                    D[i, n + ax] += m * _translation_dot(cols[i], ax)
        if extended:
            D[n, n] += m
            D[n + 1, n + 1] += m
        if convention == "physical":         # J_i * w_i^2, w_i = dpsi_i/dt
            a = [sp.diff(lk.psi, qj) for qj in ch.q]
            for i in range(n):
                for j in range(i, n):
                    D[i, j] += J * a[i] * a[j]
        else:                                # the thesis: 1/2 qd' J qd
            D[lk.index - 1, lk.index - 1] += J
    for i in range(N):
        for j in range(i + 1, N):
            D[j, i] = D[i, j]
    return D


def christoffel_C(D, q, dq):
    """C_kj = sum_i 1/2 (dD_kj/dq_i + dD_ki/dq_j - dD_ij/dq_k) qd_i.

    This is the thesis's C = 1/2 d/dqd (c - D qdd) (2.33): with it Ddot - 2C is
    skew-symmetric (errata 2: C itself is not symmetric).

    Parameters
    ----------
    D : sympy.Matrix, shape (N, N)
        Mass matrix (possibly extended: N may exceed ``len(q)``; D must not depend
        on the extra coordinates).
    q : sympy.Matrix
        Coordinates D depends on.
    dq : sympy.Matrix
        Velocities, at least ``len(q)`` of them.

    Returns
    -------
    sympy.Matrix, shape (N, N)
        The Coriolis matrix C.
    """
    N = D.shape[0]
    nq = len(q)
    dD = [D.diff(qi) for qi in q]
    C = sp.zeros(N, N)
    for k in range(N):
        for j in range(N):
            s = 0
            for i in range(nq):
                s += (dD[i][k, j] + (dD[j][k, i] if j < nq else 0)
                      - (dD[k][i, j] if k < nq else 0)) * dq[i]
            C[k, j] = s / 2
    # the extended coordinates x, y never appear in D_I: derivatives w.r.t. them vanish
    return C


def actuation(ch, convention):
    """B of (2.32).

    thesis (2.14), (2.49): A = sum_{i>=2} M_i q_i, B = [0; I].  For dof 3 this puts
    the torques on the swing-leg angle q2 and the *absolute* torso angle q3, which
    needs a reaction on the ground (errata 6).

    physical: a point-footed robot with one motor in every joint between two links,
    and none at the stance foot.  Motor j turns link j against its hip-side neighbour
    (the torso for the thighs, the thigh for a shin; for an even dof without a torso,
    the swing thigh against the stance thigh), so A = sum u_j (psi_j - psi_neighbour)
    and B[:, j] = d(psi_j - psi_neighbour)/dq.  In shape coordinates these relative
    angles are the coordinates themselves: B = [I; 0] (dof 3: hip motors on q1, q2;
    dof 5: knees q1, q4 and hips q2, q3).

    Parameters
    ----------
    ch : Chain
        The walker's skeleton (:func:`kinematics.chain`).
    convention : {"physical", "thesis"}
        Model convention.

    Returns
    -------
    sympy.Matrix, shape (n, n-1)
        The input matrix B.
    """
    n = ch.dof
    if convention == "thesis":
        return sp.Matrix.vstack(sp.zeros(1, n - 1), sp.eye(n - 1))
    psi = {lk.index: lk.psi for lk in ch.links}
    k = ch.k
    cols = []
    for lk in ch.links:
        if lk.role == "torso":
            continue
        i = lk.index
        if i == k:                           # stance thigh (hip side)
            if ch.torso:
                nb = n
            else:
                continue                     # the hip motor is counted on the swing thigh
        elif i == k + 1:                     # swing thigh
            nb = n if ch.torso else k
        elif i < k:                          # stance shin segments: neighbour towards hip
            nb = i + 1
        else:                                # swing shin segments
            nb = i - 1
        alpha = psi[i] - psi[nb]
        cols.append([sp.diff(alpha, qj) for qj in ch.q])
    return sp.Matrix(cols).T


def joint_neighbours(ch):
    """The motor joints of a chain: each as (link, its hip-side neighbour).

    One joint between every two adjacent links, in the order of the physical
    convention's B columns (:func:`actuation`): a thigh against the torso (or, without
    a torso, the swing thigh against the stance thigh), a shin segment against the
    segment on its hip side.  The stance foot's contact point is no joint: the point
    foot is a free pivot.

    Parameters
    ----------
    ch : Chain
        The walker's skeleton (:func:`kinematics.chain`).

    Returns
    -------
    list of (int, int)
        ``(i, nb)``: link ``i`` turns against link ``nb`` (1-based link indices); the
        joint angle is psi_i - psi_nb.
    """
    n, k = ch.dof, ch.k
    out = []
    for lk in ch.links:
        if lk.role == "torso":
            continue
        i = lk.index
        if i == k:                           # stance thigh (hip side)
            if not ch.torso:
                continue                     # the hip joint is counted on the swing thigh
            nb = n
        elif i == k + 1:                     # swing thigh
            nb = n if ch.torso else k
        elif i < k:                          # stance shin segments: neighbour towards hip
            nb = i + 1
        else:                                # swing shin segments
            nb = i - 1
        out.append((i, nb))
    return out


def joint_rate_matrix(ch):
    """S with qd_j = S qd: the relative joint rates, the ones the motors turn.

    With the link orientations psi = A q + b of the chain, joint j between link i and
    its hip-side neighbour nb turns at dpsi_i/dt - dpsi_nb/dt, so row j of S is
    A[i] - A[nb] (:func:`joint_neighbours`).  S is constant; in the physical
    convention B = S' (2.32).

    Parameters
    ----------
    ch : Chain
        The walker's skeleton (:func:`kinematics.chain`).

    Returns
    -------
    sympy.Matrix, shape (n_joints, n)
        Integer entries; n_joints = n - 1.
    """
    A = sp.Matrix([lk.psi for lk in ch.links]).jacobian(ch.q)
    return sp.Matrix([list(A[i - 1, :] - A[nb - 1, :]) for i, nb in joint_neighbours(ch)])


def damping_symbols(ch):
    """The joint damping coefficients b_1.. [N m s/rad], one per joint.

    Numbered in the order of :func:`joint_neighbours` (the physical convention's
    inputs, the columns of B).

    Parameters
    ----------
    ch : Chain
        The walker's skeleton (:func:`kinematics.chain`).

    Returns
    -------
    dict
        ``"b1"``.. -> non-negative ``sympy.Symbol``.
    """
    return {f"b{j}": sp.Symbol(f"b{j}", nonnegative=True)
            for j in range(1, len(joint_neighbours(ch)) + 1)}


def dissipation(ch, dq, bsyms):
    """Rayleigh dissipation R = 1/2 qd_j' diag(b) qd_j and its gradient dR/dqd.

    qd_j = S qd are the relative joint rates (:func:`joint_rate_matrix`), so
    dR/dqd = S' diag(b) S qd: the joint torques -b_j qd_j mapped to generalized forces
    by virtual work.  The stance foot's contact is no joint and has no damping.

    Parameters
    ----------
    ch : Chain
        The walker's skeleton (:func:`kinematics.chain`).
    dq : sympy.Matrix
        Velocities.
    bsyms : dict
        Damping symbols, from :func:`damping_symbols`.

    Returns
    -------
    dict
        ``S`` (joint-rate matrix), ``Bd`` = S' diag(b) S (the damping matrix),
        ``R`` (a scalar) and ``dR`` = Bd qd (a column).
    """
    S = joint_rate_matrix(ch)
    bd = sp.diag(*bsyms.values())
    Bd = S.T * bd * S
    w = S * dq
    R = sp.Add(*[b * wj ** 2 for b, wj in zip(bsyms.values(), w)]) / 2
    return dict(S=S, Bd=Bd, R=R, dR=Bd * dq)


def planar_structure(ch, coms, syms, convention):
    """The structure every planar chain shares, used for fast numeric code.

    Each CoM is p_gi = sum_j kappa_ij u(psi_j) with constant kappa, and psi = A q + b.
    With w = A qd the link rates, mu_ab = sum_i m_i kappa_ia kappa_ib and
    gamma_j = sum_i m_i kappa_ij:

        Ek = 1/2 w' M(psi) w + 1/2 qd' D0 qd,   M_ab = mu_ab cos(psi_a - psi_b)
        Ep = g sum_j gamma_j cos(psi_j)
        D  = A' M(psi) A + D0
        h  = C qd + G = A' f,   f_a = sum_b mu_ab sin(psi_a - psi_b) w_b^2 - g gamma_a sin(psi_a)

    (D0 holds the rotational terms, constant: J_i w_i^2 in the physical convention,
    J_i qd_i^2 in the thesis's.)

    Parameters
    ----------
    ch : Chain
        The walker's skeleton (:func:`kinematics.chain`).
    coms : list of list of (sympy.Expr, sympy.Expr)
        Centres of mass as term lists (:func:`com_terms`).
    syms : list of tuple
        Each link's (l, m, J, c) symbols.
    convention : {"physical", "thesis"}
        Model convention.

    Returns
    -------
    dict
        ``A``, ``b`` (psi = A q + b), ``mu``, ``gamma``, ``D0`` and ``kappa`` (the
        centres of mass, p_gi = sum_j kappa_ij u(psi_j)), all sympy matrices.
    """
    n = ch.dof
    psis = [lk.psi for lk in ch.links]
    A = sp.Matrix(psis).jacobian(ch.q)
    b = sp.expand(sp.Matrix(psis) - A * ch.q)
    kappa = sp.zeros(n, n)
    for i, terms in enumerate(coms):
        for c, psi in terms:
            kappa[i, psis.index(psi)] += c
    m = [s[1] for s in syms]
    mu = sp.zeros(n, n)
    gamma = sp.zeros(n, 1)
    for a in range(n):
        gamma[a] = sp.Add(*[m[i] * kappa[i, a] for i in range(n)])
        for bb in range(a, n):
            mu[a, bb] = mu[bb, a] = sp.Add(*[m[i] * kappa[i, a] * kappa[i, bb] for i in range(n)])
    if convention == "physical":
        D0 = A.T * sp.diag(*[s[2] for s in syms]) * A
    else:
        D0 = sp.diag(*[s[2] for s in syms])
    return dict(A=A, b=b, mu=mu, gamma=gamma, D0=D0, kappa=kappa)


def fast_D(st, q):
    """D = A' M(psi) A + D0 of :func:`planar_structure` (for codegen).

    Parameters
    ----------
    st : dict
        The structure, from :func:`planar_structure`.
    q : sympy.Matrix
        Coordinates.

    Returns
    -------
    sympy.Matrix, shape (n, n)
        The mass matrix D.
    """
    A, b, mu = st["A"], st["b"], st["mu"]
    n = A.shape[0]
    psi = A * q + b
    M = sp.Matrix(n, n, lambda a, c: mu[a, c] * (sp.cos(psi[a] - psi[c]) if a != c else 1))
    return A.T * M * A + st["D0"]


def fast_h(st, q, dq, g):
    """h = A' f of :func:`planar_structure`, as sympy expressions (for codegen).

    Parameters
    ----------
    st : dict
        The structure, from :func:`planar_structure`.
    q, dq : sympy.Matrix
        Coordinates and velocities.
    g : sympy.Expr
        Gravitational acceleration.

    Returns
    -------
    sympy.Matrix, shape (n, 1)
        h = C qd + G.
    """
    A, b, mu, gamma = st["A"], st["b"], st["mu"], st["gamma"]
    n = A.shape[0]
    psi = A * q + b
    w = A * dq
    f = sp.zeros(n, 1)
    for a in range(n):
        f[a] = sp.Add(*[mu[a, c] * sp.sin(psi[a] - psi[c]) * w[c] ** 2
                        for c in range(n) if c != a]) - g * gamma[a] * sp.sin(psi[a])
    return A.T * f


def swing_model(dof, coords="shape", convention="physical", losses=False):
    """All the swing-phase quantities as a dict of sympy objects (2.27)-(2.49).

    With ``losses`` the model carries joint damping: a Rayleigh dissipation
    R = 1/2 qd_j' diag(b) qd_j over the relative joint rates qd_j = S qd (hips and
    knees; the point foot is a free pivot), and the swing model becomes
    D qdd + C qd + G + dR/dqd = B u (:func:`dissipation`).

    Parameters
    ----------
    dof : int
        Number of links.
    coords : {"shape", "relative"}
        Coordinate system.
    convention : {"physical", "thesis"}
        Model convention.
    losses : bool, optional
        Add joint damping: parameters b1.. after the others, and ``S``, ``Bd``,
        ``R``, ``dR`` (:func:`dissipation`); ``h_fast`` stays the lossless A' f.

    Returns
    -------
    dict
        ``chain``, ``q``, ``dq``, ``params``, ``link_symbols``, ``p`` (points),
        ``pg`` (centres of mass), ``com_terms``, ``D``, ``C``, ``G``, ``B``, ``Ek``,
        ``Ep``, ``structure``, the fast forms ``D_fast``, ``h_fast``, and ``S``
        (joint-rate matrix); with losses also ``Bd``, ``R``, ``dR``.

    Raises
    ------
    ModelError
        For an unsupported dof, coords or convention.
    """
    check_convention(convention)
    ch = chain(dof, coords)
    P = parameter_symbols(dof, convention)
    q = ch.q
    dq = sp.Matrix(sp.symbols(f"dq1:{dof + 1}"))
    pts_terms, coms, syms = com_terms(ch, P, convention)
    p = [terms_to_vec(t) for t in pts_terms]
    pg = [terms_to_vec(t) for t in coms]
    D = mass_matrix(ch, coms, syms, convention)
    C = christoffel_C(D, q, dq)
    g = P["g"]
    Ep = sp.Add(*[m * g * pgi[1] for pgi, (l, m, J, c) in zip(pg, syms)])
    G = sp.Matrix([sp.diff(Ep, qi) for qi in q])
    Ek = sp.expand((dq.T * D * dq)[0, 0] / 2)
    B = actuation(ch, convention)
    st = planar_structure(ch, coms, syms, convention)
    out = dict(chain=ch, q=q, dq=dq, params=P, link_symbols=syms, p=p, pg=pg,
               com_terms=coms, D=D, C=C, G=G, B=B, Ek=Ek, Ep=Ep, structure=st,
               D_fast=fast_D(st, q), h_fast=fast_h(st, q, dq, g),
               S=joint_rate_matrix(ch))
    if losses:
        bs = damping_symbols(ch)
        P.update(bs)
        out.update(dissipation(ch, dq, bs))
    return out


def kinetic_energy_direct(ch, pg, syms, convention, q, dq):
    """Ek = 1/2 sum (m_i |v_gi|^2 + J_i w_i^2) from the CoM positions (2.3)-(2.6).

    Velocities come from the chain rule; no mass matrix is involved.

    Parameters
    ----------
    ch : Chain
        The walker's skeleton (:func:`kinematics.chain`).
    pg : list of sympy.Matrix
        Centre-of-mass positions of the links.
    syms : list of tuple
        Each link's (l, m, J, c) symbols.
    convention : {"physical", "thesis"}
        Model convention.
    q, dq : sympy.Matrix
        Coordinates and velocities.

    Returns
    -------
    sympy.Expr
        The kinetic energy Ek.
    """
    Ek = 0
    for lk, pgi, (l, m, J, c) in zip(ch.links, pg, syms):
        v = pgi.jacobian(q) * dq
        Ek += m * (v.T * v)[0, 0] / 2
        if convention == "physical":
            w = sum(sp.diff(lk.psi, qi) * dqi for qi, dqi in zip(q, dq))
        else:
            w = dq[lk.index - 1]
        Ek += J * w ** 2 / 2
    return Ek


def lagrange_equations(Ek, Ep, q, dq, ddq=None, A=None, M=None):
    """The thesis's literal route (2.28)-(2.33).

    c = d/dt (dEk/dqd) - dEk/dq  (2.29), D = dc/dqdd (2.30), G = (dEp/dq)' (2.31),
    B = d^2 A/dq dM (2.32) when the work A and torques M are given, C = 1/2 d/dqd
    (c - D qdd) (2.33).

    Parameters
    ----------
    Ek, Ep : sympy.Expr
        Kinetic and potential energy.
    q, dq : sympy.Matrix
        Coordinates and velocities.
    ddq : sympy.Matrix, optional
        Accelerations; fresh symbols ``ddq1..`` by default.
    A : sympy.Expr, optional
        Work of the input torques; with ``M`` gives B.
    M : sequence of sympy.Symbol, optional
        The input torques.

    Returns
    -------
    dict
        ``c``, ``D``, ``C``, ``G``, and ``B`` when ``A`` and ``M`` are given.
    """
    n = len(q)
    if ddq is None:
        ddq = sp.Matrix(sp.symbols(f"ddq1:{n + 1}"))
    dEk_dqd = sp.Matrix([sp.diff(Ek, v) for v in dq])
    # d/dt along the motion: chain rule over q and qd
    ddt = dEk_dqd.jacobian(q) * dq + dEk_dqd.jacobian(dq) * ddq
    c = ddt - sp.Matrix([sp.diff(Ek, qi) for qi in q])
    D = c.jacobian(ddq)
    rest = sp.expand(c - D * ddq)
    C = rest.jacobian(dq) / 2
    G = sp.Matrix([sp.diff(Ep, qi) for qi in q])
    out = dict(c=c, D=D, C=C, G=G)
    if A is not None and M is not None:
        out["B"] = sp.Matrix([[sp.diff(A, qi, Mj) for Mj in M] for qi in q])
    return out
