"""Lie derivatives and input-output linearization, thesis chapter 2.6.

For xi_dot = f(xi) + g(xi) u (2.97) and outputs y = h(xi) (2.103):

    L_f h = dh/dxi f                       (2.98)-(2.100)
    L_g L_f h = d(L_f h)/dxi g             (2.101)
    L_f^k h = d(L_f^(k-1) h)/dxi f         (2.102)
    y^(r) = L_f^r h + L_g L_f^(r-1) h u    (2.104)-(2.106)
    u = (L_g L_f^(r-1) h)^-1 (v - L_f^r h) (2.107)

The functions here are symbolic and generic: the caller supplies f, g and h (a
pendulum, a cart-pole, the biped).  For the biped, :func:`biped_vector_fields` gives
f and g of (2.109)-(2.110) with D^-1 kept as unknown functions, so nothing is ever
inverted symbolically; the simulator evaluates the same quantities numerically
(:mod:`biped_course.control.controller`).
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from .. import docs
from ..errors import DesignError


def _col(v):
    v = sp.Matrix(v)
    return v if v.shape[1] == 1 else v.T


@docs.fill
def lie_derivative(h, f, x):
    """L_f h = (dh/dx) f  (2.98)-(2.100), for a scalar or a column of outputs.

    Parameters
    ----------
    {lie_h}
    f : sequence of sympy.Expr
        The vector field.
    {lie_x}

    Returns
    -------
    sympy.Matrix
        One row per output.
    """
    h = sp.Matrix([h]) if not isinstance(h, sp.MatrixBase) else h
    return h.jacobian(_col(x)) * _col(f)


@docs.fill
def lie_derivative_k(h, f, x, k):
    """L_f^k h by the recursion (2.102); L_f^0 h = h.

    Parameters
    ----------
    {lie_h}
    f : sequence of sympy.Expr
        The vector field.
    {lie_x}
    k : int
        Order, >= 0.

    Returns
    -------
    sympy.Matrix
        One row per output.
    """
    out = sp.Matrix([h]) if not isinstance(h, sp.MatrixBase) else h
    for _ in range(k):
        out = lie_derivative(out, f, x)
    return out


@docs.fill
def LgLf(h, f, g, x, k=1):
    """L_g L_f^k h = d(L_f^k h)/dx g  (2.101); k = 0 gives L_g h.

    Parameters
    ----------
    {lie_h} {lie_f} {lie_g} {lie_x}
    k : int, optional
        Order of the drift derivative.

    Returns
    -------
    sympy.Matrix
        One row per output, one column per input.
    """
    return lie_derivative_k(h, f, x, k).jacobian(_col(x)) * sp.Matrix(g)


def _is_zero(e):
    e = sp.expand(e)
    return e == 0 or sp.simplify(e) == 0


@dataclass
class RelativeDegree:
    """Result of the algorithm of fig. 2.5a.

    Parameters
    ----------
    r : list of int
        Relative degree of each output.
    decoupling : sympy.Matrix
        Rows L_g L_f^(r_i - 1) h_i: the decoupling matrix.
    Lf_r : sympy.Matrix
        Rows L_f^(r_i) h_i.
    """
    r: list                  # relative degree of each output
    decoupling: sp.Matrix    # rows L_g L_f^(r_i - 1) h_i
    Lf_r: sp.Matrix          # rows L_f^(r_i) h_i

    @property
    def total(self):
        return sum(self.r)


@docs.fill
def relative_degree(h, f, g, x, max_order=None):
    """Vector relative degree (fig. 2.5a).

    For every output h_i, the smallest r_i with L_g L_f^(r_i - 1) h_i not identically
    zero.

    Parameters
    ----------
    {lie_h} {lie_f} {lie_g} {lie_x}
    max_order : int, optional
        Most derivatives to try; default the state dimension.

    Returns
    -------
    RelativeDegree
        r, the decoupling matrix and L_f^r h.

    Raises
    ------
    DesignError
        If an output never sees the input within ``max_order`` derivatives.
    """
    h = sp.Matrix([h]) if not isinstance(h, sp.MatrixBase) else h
    x = _col(x)
    max_order = max_order or x.shape[0]
    r, rows, lfr = [], [], []
    for i in range(h.shape[0]):
        Lk = h[i:i + 1, :]
        for k in range(max_order):
            row = Lk.jacobian(x) * sp.Matrix(g)
            if not all(_is_zero(e) for e in row):
                r.append(k + 1)
                rows.append(row)
                lfr.append(lie_derivative(Lk, f, x))
                break
            Lk = lie_derivative(Lk, f, x)
        else:
            raise DesignError(f"output {i + 1} ({h[i]}) does not depend on the input within "
                             f"{max_order} derivatives: its relative degree is undefined")
    return RelativeDegree(r, sp.Matrix.vstack(*rows), sp.Matrix.vstack(*lfr))


def linear_replacement(r):
    """(Az, Bz, Cz, Dz) of the linearized system (2.111)-(2.112), (2.115), fig. 2.5b.

    One chain of r_i integrators per output, z = [y1, y1', ..., y2, y2', ...] (2.121).

    Parameters
    ----------
    r : int or sequence of int
        Relative degrees (one int for a single output).

    Returns
    -------
    Az, Bz, Cz, Dz : sympy.Matrix
        The state-space matrices; Dz is zero.

    Raises
    ------
    DesignError
        If a relative degree is below 1.
    """
    from .lqr import linear_replacement_numeric
    return tuple(sp.Matrix(M.astype(int)) for M in linear_replacement_numeric(r))


def biped_vector_fields(sym):
    """f and g of (2.109)-(2.110) for a symbolic biped model, state xi = [q; dq].

    The accelerations D^-1 (-C dq - G) and the input map D^-1 B are kept as unknown
    functions a_i(q, dq) and b_ij(q) -- the thesis's D^-1, never inverted here.

    Parameters
    ----------
    sym : SymbolicModel
        The biped's symbolic model.

    Returns
    -------
    xi : sympy.Matrix
        The state [q; dq].
    f : sympy.Matrix
        The drift [dq; a].
    g : sympy.Matrix
        The input fields [0; b].
    info : dict
        ``a``, ``b`` and a sentence ``meaning`` saying what they stand for.
    """
    n, m = sym.dof, sym.n_inputs
    q, dq = list(sym.q), list(sym.dq)
    a = sp.Matrix([sp.Function(f"a_{i + 1}")(*q, *dq) for i in range(n)])
    b = sp.Matrix(n, m, lambda i, j: sp.Function(f"b_{i + 1}{j + 1}")(*q))
    xi = sp.Matrix(q + dq)
    f = sp.Matrix.vstack(sym.dq, a)
    g = sp.Matrix.vstack(sp.zeros(n, m), b)
    return xi, f, g, {"a": a, "b": b,
                      "meaning": "a = D^-1 (-C dq - G), b = D^-1 B (2.109)-(2.110)"}
