"""Kinematics of the planar biped: DH transforms, relative and shape coordinates.

Thesis chapter 2.3.  Two coordinate systems describe the same robot:

* ``relative`` -- a Denavit-Hartenberg chain (2.15)-(2.21), table 2.3: ``q1`` is the
  stance link's absolute angle (counter-clockwise from the x axis), every other
  coordinate is the angle of a link relative to the previous one.  The torso (link n
  for odd dof) hangs at the hip and is measured relative to the stance thigh.
* ``shape`` -- the thesis's shape coordinates (2.22)-(2.24): the torso angle ``q_n`` is
  absolute (from the upward vertical, clockwise positive, i.e. leaning forward), the
  other coordinates are relative angles that fix the robot's shape.

Internally every link carries its *orientation* ``psi``: the direction pointing away
from the hip (hip -> knee, knee -> foot, hip -> torso end), measured clockwise from the
upward vertical, so a unit vector along the link is ``u(psi) = [sin psi, cos psi]``.
``psi`` is a linear form in ``q`` in both coordinate systems; positions, energies,
conversions (2.25)-(2.26) and the relabelling (2.71)-(2.74) all follow from it.

Link order (the thesis's): legs first, from the stance foot to the swing foot, then
the torso.  dof 3: stance leg, swing leg, torso.  dof 5: stance shin, stance thigh,
swing thigh, swing shin, torso.  An even dof has no torso (dof 2 is the compass gait).
Points p0..pn: p0 the stance foot, then the joints along the legs, the swing foot,
and last the torso end (for odd dof).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
import sympy as sp

from ..errors import ModelError

from .checks import COORDS, check_dof  # noqa: F401  (re-exported)


# ---------------------------------------------------------------------------
# Denavit-Hartenberg (2.15)-(2.21)
# ---------------------------------------------------------------------------
def dh(a, alpha, d, theta):
    """DH transform H = Rot_z(theta) Trans(0,0,d) Trans(a,0,0) Rot_x(alpha)  (2.15)-(2.16).

    Parameters
    ----------
    a : sympy.Expr or float
        Link length along the new x axis [m].
    alpha : sympy.Expr or float
        Twist about the new x axis [rad].
    d : sympy.Expr or float
        Offset along the old z axis [m].
    theta : sympy.Expr or float
        Joint angle about the old z axis [rad].

    Returns
    -------
    sympy.Matrix, shape (4, 4)
        The homogeneous transform.
    """
    ct, st, ca, sa = sp.cos(theta), sp.sin(theta), sp.cos(alpha), sp.sin(alpha)
    return sp.Matrix([[ct, -st * ca, st * sa, a * ct],
                      [st, ct * ca, -ct * sa, a * st],
                      [0, sa, ca, d],
                      [0, 0, 0, 1]])


def dh_chain(lengths, angles):
    """Chain the homogeneous transforms of a planar DH chain (2.17), (2.19).

    Table 2.3: a_i = l_i, alpha_i = d_i = 0, theta_i = q_i, and H_0 = E_4.

    Parameters
    ----------
    lengths : sequence of sympy.Expr
        Link lengths l_1..l_n [m].
    angles : sequence of sympy.Expr
        Joint angles q_1..q_n [rad].

    Returns
    -------
    list of sympy.Matrix
        [H_0, H_1, ..., H_n]; the endpoint p_i is H_i [0 0 0 1]' (2.20)-(2.21).
    """
    H = [sp.eye(4)]
    for a, th in zip(lengths, angles):
        H.append(H[-1] * dh(a, 0, 0, th))
    return H


# ---------------------------------------------------------------------------
# the chain
# ---------------------------------------------------------------------------
@dataclass
class Link:
    """One rigid link.  ``psi`` is its hip-outward orientation (clockwise from up).

    Parameters
    ----------
    index : int
        1..n, the thesis's link order.
    name : str
        Human-readable name ("stance shin", "torso", ...).
    role : {"stance", "swing", "torso"}
        Which part of the walker the link belongs to.
    psi : sympy.Expr
        Orientation [rad], linear in q.
    base : int
        Point index of the hip-side end.
    tip : int
        Point index of the far end.
    """
    index: int          # 1..n, the thesis's link order
    name: str
    role: str           # 'stance', 'swing' or 'torso'
    psi: sp.Expr        # linear in q
    base: int           # point index of the hip-side end
    tip: int            # point index of the far end


@dataclass
class Chain:
    """The kinematic skeleton of a walker in one coordinate system.

    Parameters
    ----------
    dof : int
        Number of links.
    coords : {"shape", "relative"}
        Coordinate system.
    q : sympy.Matrix
        Generalized coordinates q1..qn.
    links : list of Link
        The links in the thesis's order.
    k : int
        Links per leg.
    torso : bool
        Whether the walker has a torso (odd dof).
    hip : int
        Point index of the hip.
    swing_foot : int
        Point index of the swing foot.
    point_names : list of str, optional
        Names of the points p0..pn.
    """
    dof: int
    coords: str
    q: sp.Matrix
    links: list
    k: int              # links per leg
    torso: bool
    hip: int            # point index of the hip
    swing_foot: int     # point index of the swing foot
    point_names: list = field(default_factory=list)

    @property
    def psi(self):
        return sp.Matrix([lk.psi for lk in self.links])

    def psi_linear(self):
        """Split the link orientations into their linear form psi = A q + b.

        Returns
        -------
        A : sympy.Matrix, shape (n, n)
            d psi / d q.
        b : sympy.Matrix, shape (n, 1)
            The constant part [rad].
        """
        psi = self.psi
        A = psi.jacobian(self.q)
        b = sp.expand(psi - A * self.q)
        return A, b

    def mirror(self):
        """Map each link to the one it becomes when the legs swap at impact.

        The stance leg's links become the swing leg's, mirrored; the torso stays.

        Returns
        -------
        list of int
            sigma[i] = index (0-based) of the old link that becomes new link i.
        """
        nl = 2 * self.k
        return [nl - 1 - i for i in range(nl)] + ([nl] if self.torso else [])


def _link_names(k, torso):
    if k == 1:
        leg = ["leg"]
    elif k == 2:
        leg = ["thigh", "shin"]        # from the hip outwards
    else:
        leg = ["thigh"] + [f"segment {j}" for j in range(2, k + 1)]
    names = [f"stance {leg[k - 1 - i]}" for i in range(k)]
    names += [f"swing {leg[i]}" for i in range(k)]
    if torso:
        names.append("torso")
    return names


def _point_names(k, torso):
    mid = ["knee"] if k == 2 else [f"joint {j}" for j in range(1, k)]
    names = ["stance foot"] + [f"stance {m}" for m in reversed(mid)] + ["hip"]
    names += [f"swing {m}" for m in mid] + ["swing foot"]
    if torso:
        names.append("torso end")
    return names


@lru_cache(maxsize=None)
def chain(dof, coords="shape"):
    """Build the :class:`Chain` for ``dof`` links in ``coords``.

    Parameters
    ----------
    dof : int
        Number of links.
    coords : {"shape", "relative"}
        Shape coordinates (2.22)-(2.24) or the DH relative chain (2.15)-(2.21).

    Returns
    -------
    Chain
        The skeleton (cached: do not modify it).

    Raises
    ------
    ModelError
        For an unsupported dof / coords pair (from :func:`check_dof`).
    """
    n = check_dof(dof, coords)
    q = sp.Matrix(sp.symbols(f"q1:{n + 1}"))
    torso = n % 2 == 1
    k = (n - 1) // 2 if torso else n // 2
    nl = 2 * k
    psi = [None] * n
    if coords == "shape":
        qn = q[n - 1]
        for i in range(k):                      # stance links 1..k, hip-side is link k
            psi[i] = qn + sum(q[i:k], sp.S.Zero)
        for i in range(k, nl):                  # swing links k+1..2k
            psi[i] = qn + sum(q[k:i + 1], sp.S.Zero)
        psi[n - 1] = qn
    else:
        theta = []                              # DH absolute angles, CCW from x
        for i in range(nl):
            theta.append(q[i] if i == 0 else theta[-1] + q[i])
        for i in range(nl):
            # stance links point towards the hip along the chain: reverse them
            psi[i] = (-sp.pi / 2 - theta[i]) if i < k else (sp.pi / 2 - theta[i])
        if torso:
            psi[n - 1] = sp.pi / 2 - (theta[k - 1] + q[n - 1])
    names = _link_names(k, torso)
    links = []
    for i in range(n):
        if i < k:
            role, base, tip = "stance", i + 1, i
        elif i < nl:
            role, base, tip = "swing", i, i + 1
        else:
            role, base, tip = "torso", k, n
        links.append(Link(i + 1, names[i], role, sp.expand(psi[i]), base, tip))
    return Chain(n, coords, q, links, k, torso, hip=k, swing_foot=nl,
                 point_names=_point_names(k, torso))


def unit(psi):
    """u(psi) = [sin psi, cos psi]: unit vector at angle psi clockwise from up.

    Parameters
    ----------
    psi : sympy.Expr
        Orientation [rad].

    Returns
    -------
    sympy.Matrix, shape (2, 1)
        The unit vector.
    """
    return sp.Matrix([sp.sin(psi), sp.cos(psi)])


def point_terms(ch, lengths):
    """Endpoints p_0..p_n as lists of terms (coef, psi) meaning sum coef * u(psi).

    p0 is the origin (2.20).

    Parameters
    ----------
    ch : Chain
        The walker's skeleton.
    lengths : sequence of sympy.Expr
        ``lengths[i]`` is link i+1's length symbol [m].

    Returns
    -------
    list of list of (sympy.Expr, sympy.Expr)
        For each point p_0..p_n, its terms (coef, psi).
    """
    pts = [None] * (ch.dof + 1)
    pts[0] = []
    for lk in ch.links:
        L = lengths[lk.index - 1]
        if lk.role == "stance":                # walk up from the foot: p_i = p_{i-1} - l u
            pts[lk.base] = pts[lk.tip] + [(-L, lk.psi)]
        else:
            pts[lk.tip] = pts[lk.base] + [(L, lk.psi)]
    return pts


def terms_to_vec(terms):
    """Sum a list of terms into a vector: [x, y] of sum coef * u(psi).

    Parameters
    ----------
    terms : list of (sympy.Expr, sympy.Expr)
        Terms (coef, psi), as from :func:`point_terms`.

    Returns
    -------
    sympy.Matrix, shape (2, 1)
        The position [x, y] [m].
    """
    v = sp.zeros(2, 1)
    for c, psi in terms:
        v += c * unit(psi)
    return v


# ---------------------------------------------------------------------------
# conversions between coordinate systems (2.25)-(2.26)
# ---------------------------------------------------------------------------
def _wrap(x):
    """Wrap a numeric or sympy multiple of pi into (-pi, pi]."""
    r = sp.Mod(sp.nsimplify(x) + sp.pi, 2 * sp.pi) - sp.pi
    return sp.pi if r == -sp.pi else r


@lru_cache(maxsize=None)
def conversion(dof, source="shape", target="relative"):
    """(R, phi) with q_target = R q_source + phi, from equal link orientations.

    For dof 5, shape -> relative is the thesis's (2.25)-(2.26); see the notes for the
    sign of R[3, 3] (the printed +1 contradicts (2.24), which needs -1).  Constants are
    wrapped into (-pi, pi].

    Parameters
    ----------
    dof : int
        Number of links.
    source, target : {"shape", "relative"}
        Coordinate systems to convert from and to.

    Returns
    -------
    R : sympy.Matrix, shape (dof, dof)
        The linear part.
    phi : sympy.Matrix, shape (dof, 1)
        The constant part [rad].
    """
    cs, ct = chain(dof, source), chain(dof, target)
    As, bs = cs.psi_linear()
    At, bt = ct.psi_linear()
    Ati = At.inv()                 # a constant integer matrix: cheap and exact
    R = Ati * As
    phi = (Ati * (bs - bt)).applyfunc(_wrap)
    return R, phi


@lru_cache(maxsize=None)
def _conversion_numeric(dof, source, target):
    R, phi = conversion(dof, source, target)
    return np.array(R, dtype=float), np.array(phi, dtype=float).ravel()


def _convert(q, dof, source, target):
    q = np.asarray(q, dtype=float)
    if q.shape[-1:] != (dof,):
        raise ModelError(f"q has length {q.shape[-1] if q.ndim else 0}, expected {dof} "
                         f"(one angle per link of the dof-{dof} model)")
    R, phi = _conversion_numeric(dof, source, target)
    return q @ R.T + phi


def shape2rel(q, dof=None):
    """Shape coordinates -> relative (DH) coordinates, q_rel = R q_shape + phi (2.25).

    Parameters
    ----------
    q : array_like, shape (..., dof)
        Shape coordinates [rad]; leading axes are kept.
    dof : int, optional
        Number of links; by default the length of ``q``'s last axis.

    Returns
    -------
    ndarray, shape (..., dof)
        Relative coordinates [rad].

    Raises
    ------
    ModelError
        For a dof without shape coordinates, or ``q`` of the wrong length.
    """
    q = np.asarray(q, dtype=float)
    dof = q.shape[-1] if dof is None else dof
    check_dof(dof, "shape")
    return _convert(q, dof, "shape", "relative")


def rel2shape(q, dof=None):
    """Relative (DH) coordinates -> shape coordinates, the inverse of (2.25).

    Parameters
    ----------
    q : array_like, shape (..., dof)
        Relative coordinates [rad]; leading axes are kept.
    dof : int, optional
        Number of links; by default the length of ``q``'s last axis.

    Returns
    -------
    ndarray, shape (..., dof)
        Shape coordinates [rad].

    Raises
    ------
    ModelError
        For a dof without shape coordinates, or ``q`` of the wrong length.
    """
    q = np.asarray(q, dtype=float)
    dof = q.shape[-1] if dof is None else dof
    check_dof(dof, "shape")
    return _convert(q, dof, "relative", "shape")


def convert_velocity(dq, dof, source, target):
    """Velocities convert with R alone: dq_target = R dq_source.

    Parameters
    ----------
    dq : array_like, shape (..., dof)
        Velocities in ``source`` coordinates [rad/s].
    dof : int
        Number of links.
    source, target : {"shape", "relative"}
        Coordinate systems to convert from and to.

    Returns
    -------
    ndarray, shape (..., dof)
        Velocities in ``target`` coordinates [rad/s].
    """
    R, _ = _conversion_numeric(dof, source, target)
    return np.asarray(dq, dtype=float) @ R.T


# ---------------------------------------------------------------------------
# relabelling at impact (2.71)-(2.74)
# ---------------------------------------------------------------------------
@lru_cache(maxsize=None)
def relabelling(dof, coords="shape"):
    """(Q, Pi) of q+ = Q q- + Pi, dq+ = Q dq- (2.71)-(2.72).

    The legs swap roles: the new link i has the orientation the old link sigma(i) had.
    In shape coordinates Q reverses the leg coordinates and Pi = 0 (2.73)-(2.74).

    Parameters
    ----------
    dof : int
        Number of links.
    coords : {"shape", "relative"}
        Coordinate system.

    Returns
    -------
    Q : sympy.Matrix, shape (dof, dof)
        The relabelling matrix.
    Pi : sympy.Matrix, shape (dof, 1)
        The offset [rad], wrapped into (-pi, pi].
    """
    ch = chain(dof, coords)
    A, b = ch.psi_linear()
    sig = ch.mirror()
    As = sp.Matrix([A.row(j) for j in sig])
    bs = sp.Matrix([b[j] for j in sig])
    Ai = A.inv()
    Q = Ai * As
    Pi = (Ai * (bs - b)).applyfunc(_wrap)
    return Q, Pi
