"""The thesis's chapter 5, entry by entry: the decoupling matrix L_g L_f h* (5.1)-(5.3), its
divisor den(q), and L_f^2 h* (5.4)-(5.6) with its divisor (5.7), for the dof-3 model with
the outputs (2.113) (``convention="thesis"``, shape coordinates).

The thesis writes L_g L_f h = L_g L_f h* / den(q) (2.114) and, in chapter 5, calls L_g L_f h*
symmetric, printing "the entries on and below the diagonal".  With h = H q - q_ref,
H = [[0, 0, 1], [0, 1, 0]] (2.113), and B = [[0, 0], [1, 0], [0, 1]] (2.49),

    L_g L_f h = H D^-1 B = [[(D^-1)_32, (D^-1)_33], [(D^-1)_22, (D^-1)_23]]   (1-based)

so (erratum 14):

- den(q) as printed is 64 det D;
- the diagonal entries are equal ((D^-1)_32 = (D^-1)_23, D^-1 being symmetric), which is
  why the printed (5.1) and (5.3) are one and the same expression;
- the matrix is not symmetric: the printed (5.2), labelled (1,2), is the entry ABOVE the
  diagonal, den (D^-1)_33; the entry below it, (2,1) = den (D^-1)_22, is printed nowhere;
- L_f^2 h = -H D^-1 (C dq + G) is printed over another divisor: (5.7) is -2 den(q), and
  the printed (5.4)-(5.5) and (5.6) (labelled (1,1) and (2,1): a column) are L_f^2 h times
  -2 den(q) = -128 det D, entry by entry.

Every printed expression is transcribed below as printed (the order of its terms kept),
then compared with the package numerically at random states and parameter values: with
the numeric model's D (a linear solve, as the controller does), and with
``Controller.lie``, the decoupling matrix the simulator uses.  D is never inverted
symbolically; the exact checks use 2x2 minors (cofactors) and a 3x3 determinant.
"""
import numpy as np
import pytest
import sympy as sp

import biped_course as bc
from biped_course.control import lie
from biped_course.control.controller import Controller
from biped_course.control.outputs import thesis_outputs
from conftest import random_params

cos, sin = sp.cos, sp.sin
H = np.array([[0, 0, 1], [0, 1, 0]], float)          # (2.113): y1 = q3 - q3ref, y2 = q2 - q2ref
RTOL = 1e-9


@pytest.fixture(scope="module")
def m():
    return bc.derive(3, convention="thesis", coords="shape")


def syms(m):
    P = m.params
    q1, q2, q3 = m.q
    dq1, dq2, dq3 = m.dq
    return (q1, q2, q3, dq1, dq2, dq3, P["l1"], P["m1"], P["J1"], P["l3"], P["m3"],
            P["J3"], P["g"])


def printed_LgLf(m):
    """L_g L_f h* as printed, (5.1)-(5.3), keyed by the printed (row, column), 0-based."""
    q1, q2, q3, dq1, dq2, dq3, l1, m1, J1, l3, m3, J3, g = syms(m)
    return {
        (0, 0): 4*l1**2*m1*(4*J1*cos(q1 - q2) - 2*l1**2*m1 - l1**2*m3 - 4*J1          # (5.1)
                            + l1**2*m1*cos(q1 - q2)**2 + l1*l3*m3*cos(q1 - q2)*cos(q1)),
        (0, 1): 2*(32*J1**2 + 3*l1**4*m1**2 + 2*l1**4*m1*m3 - l1**4*m1**2*cos(2*q1 - 2*q2)  # (5.2)
                   + 24*J1*l1**2*m1 + 8*J1*l1**2*m3),
        (1, 1): 4*l1**2*m1*(4*J1*cos(q1 - q2) - 2*l1**2*m1 - l1**2*m3 - 4*J1          # (5.3)
                            + l1**2*m1*cos(q1 - q2)**2 + l1*l3*m3*cos(q1 - q2)*cos(q1)),
    }


def den_bracket(m):
    """The printed den(q), after (5.3); (5.7) prints the same bracket times (-2)."""
    q1, q2, q3, dq1, dq2, dq3, l1, m1, J1, l3, m3, J3, g = syms(m)
    return (-32*J1**2*l1**2*m1*cos(q1 - q2) + 48*J1**2*l1**2*m1 + 16*J1**2*l1**2*m3
            - 32*J1**2*l1*l3*m3*cos(q1) + 16*J1**2*l3**2*m3 + 64*J3*J1**2
            - 8*J1*l1**4*m1**2*cos(q1 - q2)**2 + 16*J1*l1**4*m1**2 + 8*J1*l1**4*m1*m3
            - 8*J1*l1**3*l3*m1*m3*cos(q1 - q2)*cos(q1) - 8*J1*l1**3*l3*m1*m3*cos(q1)
            + 12*J1*l1**2*l3**2*m1*m3 - 4*J1*l1**2*l3**2*m3**2*cos(q1)**2
            + 4*J1*l1**2*l3**2*m3**2 + 48*J3*J1*l1**2*m1 + 16*J3*J1*l1**2*m3
            - l1**4*l3**2*m1**2*m3*cos(q1 - q2)**2 + 2*l1**4*l3**2*m1**2*m3
            - l1**4*l3**2*m1*m3**2*cos(q1)**2 + l1**4*l3**2*m1*m3**2
            - 4*J3*l1**4*m1**2*cos(q1 - q2)**2 + 8*J3*l1**4*m1**2 + 4*J3*l1**4*m1*m3)


def printed_den(m):
    """den(q), printed after (5.3): the divisor of L_g L_f h* (2.114)."""
    return den_bracket(m)


def printed_den_Lf2(m):
    """den(q), printed as (5.7) after (5.6): (-2) times the bracket of den(q)."""
    return (-2) * den_bracket(m)


def printed_Lf2(m):
    """L_f^2 h* as printed: (5.4)-(5.5) labelled (1,1) and (5.6) labelled (2,1), 0-based."""
    q1, q2, q3, dq1, dq2, dq3, l1, m1, J1, l3, m3, J3, g = syms(m)
    e54 = (                                                                           # (5.4)-(5.5)
        32*J1**2*dq1**2*l1**2*m1*sin(q1 - q2) - 32*J1**2*dq2**2*l1**2*m1*sin(q1 - q2)
        + 16*J1*dq1**2*l1**4*m1**2*sin(q1 - q2) - 8*J1*dq2**2*l1**4*m1**2*sin(q1 - q2)
        + 8*J1*dq3**2*l1**4*m1**2*sin(q1 - q2) - 64*J1**2*g*l3*m3*sin(q3)
        + 24*J1*g*l1**3*m1**2*sin(q1 + q3) - 16*J1*g*l1**3*m1**2*sin(q2 + q3)
        + 4*J1*dq1**2*l1**4*m1**2*sin(2*q1 - 2*q2) - 4*J1*dq2**2*l1**4*m1**2*sin(2*q1 - 2*q2)
        + 8*J1*g*l1**3*m1**2*sin(q1 - 2*q2 - q3) + 16*J1*g*l1**3*m1**2*sin(2*q1 - q2 + q3)
        + 128*J1**2*g*l1*m1*sin(q1 + q3) - 64*J1**2*g*l1*m1*sin(q2 + q3)
        + 64*J1**2*g*l1*m3*sin(q1 + q3) - dq2**2*l1**5*l3*m1**2*m3*sin(2*q1 - q2)
        - dq3**2*l1**5*l3*m1**2*m3*sin(2*q1 - q2) - 4*J1*dq3**2*l1**2*l3**2*m3**2*sin(2*q1)
        - 2*g*l1**4*l3*m1*m3**2*sin(q3) - 3*g*l1**4*l3*m1**2*m3*sin(q3)
        + g*l1**4*l3*m1**2*m3*sin(2*q1 - 2*q2 + q3) + 64*J1**2*dq1*dq3*l1**2*m1*sin(q1 - q2)
        - 64*J1**2*dq2*dq3*l1**2*m1*sin(q1 - q2) + 32*J1*dq1*dq3*l1**4*m1**2*sin(q1 - q2)
        - 16*J1*dq2*dq3*l1**4*m1**2*sin(q1 - q2) + 8*J1*dq1**2*l1**4*m1*m3*sin(q1 - q2)
        + 8*J1*dq3**2*l1**4*m1*m3*sin(q1 - q2) + 8*J1*g*l1**2*l3*m3**2*sin(2*q1 + q3)
        - dq3**2*l1**4*l3**2*m1*m3**2*sin(2*q1) + 2*g*l1**4*l3*m1*m3**2*sin(2*q1 + q3)
        + 3*g*l1**4*l3*m1**2*m3*sin(2*q1 + q3) - g*l1**4*l3*m1**2*m3*sin(2*q2 + q3)
        + 8*J1*dq1**2*l1**3*l3*m3**2*sin(q1) + 8*J1*dq3**2*l1**3*l3*m3**2*sin(q1)
        + 16*J1*g*l1**3*m1*m3*sin(q1 + q3) - 8*J1*g*l1**3*m1*m3*sin(q2 + q3)
        + 2*dq1**2*l1**5*l3*m1*m3**2*sin(q1) + 3*dq1**2*l1**5*l3*m1**2*m3*sin(q1)
        + 2*dq3**2*l1**5*l3*m1*m3**2*sin(q1) + 3*dq3**2*l1**5*l3*m1**2*m3*sin(q1)
        + dq2**2*l1**5*l3*m1**2*m3*sin(q2) + dq3**2*l1**5*l3*m1**2*m3*sin(q2)
        + 8*J1*dq1*dq3*l1**4*m1**2*sin(2*q1 - 2*q2) - 8*J1*dq2*dq3*l1**4*m1**2*sin(2*q1 - 2*q2)
        + 8*J1*g*l1**3*m1*m3*sin(2*q1 - q2 + q3) + dq1**2*l1**5*l3*m1**2*m3*sin(q1 - 2*q2)
        + dq3**2*l1**5*l3*m1**2*m3*sin(q1 - 2*q2) + 32*J1**2*dq1**2*l1*l3*m3*sin(q1)
        - 8*J1*g*l1**2*l3*m3**2*sin(q3) - 32*J1*g*l1**2*l3*m1*m3*sin(q3)
        - 2*dq2*dq3*l1**5*l3*m1**2*m3*sin(2*q1 - q2) + 16*J1*dq1*dq3*l1**4*m1*m3*sin(q1 - q2)
        + 16*J1*g*l1**2*l3*m1*m3*sin(2*q1 + q3) + 16*J1*dq1*dq3*l1**3*l3*m3**2*sin(q1)
        + 24*J1*dq1**2*l1**3*l3*m1*m3*sin(q1) + 16*J1*dq3**2*l1**3*l3*m1*m3*sin(q1)
        + 4*J1*dq2**2*l1**3*l3*m1*m3*sin(q2) + 4*dq1*dq3*l1**5*l3*m1*m3**2*sin(q1)
        + 6*dq1*dq3*l1**5*l3*m1**2*m3*sin(q1) + 2*dq2*dq3*l1**5*l3*m1**2*m3*sin(q2)
        + 2*dq1*dq3*l1**5*l3*m1**2*m3*sin(q1 - 2*q2)
        - 4*J1*dq2**2*l1**3*l3*m1*m3*sin(2*q1 - q2) - 8*J1*dq3**2*l1**3*l3*m1*m3*sin(2*q1 - q2)
        + 64*J1**2*dq1*dq3*l1*l3*m3*sin(q1) + 48*J1*dq1*dq3*l1**3*l3*m1*m3*sin(q1)
        + 8*J1*dq2*dq3*l1**3*l3*m1*m3*sin(q2) - 8*J1*dq2*dq3*l1**3*l3*m1*m3*sin(2*q1 - q2))
    e56 = l1*m1*(                                                                     # (5.6)
        g*l1**2*l3**2*m3**2*sin(2*q1 - q2 + q3) - 2*dq1**2*l1**4*l3*m3**2*sin(q1)
        - 2*dq3**2*l1**4*l3*m3**2*sin(q1) - 64*J1*J3*g*sin(q2 + q3)
        - 4*J1*dq1**2*l1**3*m1*sin(2*q1 - 2*q2) - 4*J1*dq2**2*l1**3*m1*sin(2*q1 - 2*q2)
        - 8*J1*dq3**2*l1**3*m1*sin(2*q1 - 2*q2) - 4*J3*dq2**2*l1**3*m1*sin(2*q1 - 2*q2)
        - 4*J3*dq3**2*l1**3*m1*sin(2*q1 - 2*q2) - 8*J1*g*l1**2*m1*sin(q1 - 2*q2 - q3)
        + 16*J1*g*l1**2*m1*sin(2*q1 - q2 + q3) + 8*J1*g*l1**2*m3*sin(2*q1 - q2 + q3)
        + 16*J3*g*l1**2*m1*sin(2*q1 - q2 + q3) + 8*J3*g*l1**2*m3*sin(2*q1 - q2 + q3)
        + 32*J1*J3*dq1**2*l1*sin(q1 - q2) + 32*J1*J3*dq3**2*l1*sin(q1 - q2)
        + dq1**2*l1**3*l3**2*m3**2*sin(q1 + q2) + dq3**2*l1**3*l3**2*m3**2*sin(q1 + q2)
        + g*l1**2*l3**2*m3**2*sin(q2 - q3) - dq3**2*l1**2*l3**3*m3**2*sin(q2)
        + dq1**2*l1**3*l3**2*m3**2*sin(q1 - q2) + dq3**2*l1**3*l3**2*m3**2*sin(q1 - q2)
        + 2*g*l1**3*l3*m3**2*sin(q3) + g*l1**2*l3**2*m3**2*sin(2*q1 + q2 + q3)
        + 16*J1*dq1**2*l1**3*m1*sin(q1 - q2) + 8*J1*dq2**2*l1**3*m1*sin(q1 - q2)
        + 24*J1*dq3**2*l1**3*m1*sin(q1 - q2) + 8*J1*dq1**2*l1**3*m3*sin(q1 - q2)
        + 16*J3*dq1**2*l1**3*m1*sin(q1 - q2) + 8*J1*dq3**2*l1**3*m3*sin(q1 - q2)
        + 16*J3*dq3**2*l1**3*m1*sin(q1 - q2) + 8*J3*dq1**2*l1**3*m3*sin(q1 - q2)
        + 8*J3*dq3**2*l1**3*m3*sin(q1 - q2) + dq3**2*l1**3*l3**2*m3**2*sin(2*q1)
        - 2*g*l1**3*l3*m3**2*sin(2*q1 + q3) - g*l1**2*l3**2*m3**2*sin(q2 + q3)
        - dq3**2*l1**2*l3**3*m3**2*sin(2*q1 - q2) - 24*J1*g*l1**2*m1*sin(q1 + q3)
        - 16*J1*g*l1**2*m1*sin(q2 + q3) - 16*J1*g*l1**2*m3*sin(q1 + q3)
        - 8*J1*g*l1**2*m3*sin(q2 + q3) - 16*J3*g*l1**2*m1*sin(q2 + q3)
        - 16*J1*g*l3**2*m3*sin(q2 + q3) - 8*J3*g*l1**2*m3*sin(q2 + q3)
        - dq2**2*l1**3*l3**2*m1*m3*sin(2*q1 - 2*q2) - dq3**2*l1**3*l3**2*m1*m3*sin(2*q1 - 2*q2)
        - 4*dq1*dq3*l1**4*l3*m3**2*sin(q1) - 3*dq1**2*l1**4*l3*m1*m3*sin(q1)
        - 3*dq3**2*l1**4*l3*m1*m3*sin(q1) - dq2**2*l1**4*l3*m1*m3*sin(q2)
        - dq3**2*l1**4*l3*m1*m3*sin(q2) + 4*g*l1**2*l3**2*m1*m3*sin(2*q1 - q2 + q3)
        - 8*J1*dq1*dq3*l1**3*m1*sin(2*q1 - 2*q2) - 8*J1*dq2*dq3*l1**3*m1*sin(2*q1 - 2*q2)
        - 8*J3*dq2*dq3*l1**3*m1*sin(2*q1 - 2*q2) + 8*J1*dq1**2*l1*l3**2*m3*sin(q1 - q2)
        + 8*J1*dq3**2*l1*l3**2*m3*sin(q1 - q2) + 16*J1*g*l1*l3*m3*sin(q3)
        - 8*J1*g*l1*l3*m3*sin(q1 - q2 - q3) + 64*J1*J3*dq1*dq3*l1*sin(q1 - q2)
        + 2*dq1*dq3*l1**3*l3**2*m3**2*sin(q1 + q2) - dq1**2*l1**4*l3*m1*m3*sin(q1 - 2*q2)
        - dq3**2*l1**4*l3*m1*m3*sin(q1 - 2*q2) + 16*J1*g*l1*l3*m3*sin(q1 + q2 + q3)
        - 4*J1*dq1**2*l1**2*l3*m3*sin(2*q1 - q2) - 8*J1*dq3**2*l1**2*l3*m3*sin(2*q1 - q2)
        - 4*J3*dq3**2*l1**2*l3*m3*sin(2*q1 - q2) + 2*dq1*dq3*l1**3*l3**2*m3**2*sin(q1 - q2)
        + dq2**2*l1**4*l3*m1*m3*sin(2*q1 - q2) + dq3**2*l1**4*l3*m1*m3*sin(2*q1 - q2)
        + 4*dq1**2*l1**3*l3**2*m1*m3*sin(q1 - q2) + 4*dq3**2*l1**3*l3**2*m1*m3*sin(q1 - q2)
        + 3*g*l1**3*l3*m1*m3*sin(q3) - g*l1**3*l3*m1*m3*sin(2*q1 - 2*q2 + q3)
        + 32*J1*dq1*dq3*l1**3*m1*sin(q1 - q2) + 16*J1*dq2*dq3*l1**3*m1*sin(q1 - q2)
        + 16*J1*dq1*dq3*l1**3*m3*sin(q1 - q2) + 32*J3*dq1*dq3*l1**3*m1*sin(q1 - q2)
        + 16*J3*dq1*dq3*l1**3*m3*sin(q1 - q2) - 8*J1*g*l1*l3*m3*sin(q1 - q2 + q3)
        - 3*g*l1**3*l3*m1*m3*sin(2*q1 + q3) + g*l1**3*l3*m1*m3*sin(2*q2 + q3)
        - 4*g*l1**2*l3**2*m1*m3*sin(q2 + q3) - 8*J1*dq1**2*l1**2*l3*m3*sin(q1)
        + 12*J1*dq1**2*l1**2*l3*m3*sin(q2) + 8*J1*dq3**2*l1**2*l3*m3*sin(q2)
        - 4*J3*dq3**2*l1**2*l3*m3*sin(q2) - 2*dq2*dq3*l1**3*l3**2*m1*m3*sin(2*q1 - 2*q2)
        - 6*dq1*dq3*l1**4*l3*m1*m3*sin(q1) - 2*dq2*dq3*l1**4*l3*m1*m3*sin(q2)
        + 16*J1*dq1*dq3*l1*l3**2*m3*sin(q1 - q2) - 2*dq1*dq3*l1**4*l3*m1*m3*sin(q1 - 2*q2)
        - 8*J1*dq1*dq3*l1**2*l3*m3*sin(2*q1 - q2) + 2*dq2*dq3*l1**4*l3*m1*m3*sin(2*q1 - q2)
        + 8*dq1*dq3*l1**3*l3**2*m1*m3*sin(q1 - q2) - 16*J1*dq1*dq3*l1**2*l3*m3*sin(q1)
        + 24*J1*dq1*dq3*l1**2*l3*m3*sin(q2))
    return {0: e54, 1: e56}


# ---------------------------------------------------------------------------------------
# the package's quantities at a random state and parameter set
# ---------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def points(m):
    """Random (q, dq, params) with the symbolic model's D, C, G evaluated there, the
    package's decoupling matrix and L_f^2 h from Controller.lie, and every printed
    expression evaluated there."""
    rng = np.random.default_rng(2113)
    s = syms(m)
    names = ["l1", "m1", "J1", "l3", "m3", "J3", "g"]
    f = sp.lambdify(s, [m.D, m.C, m.G, *printed_LgLf(m).values(), printed_den(m),
                        printed_den_Lf2(m), *printed_Lf2(m).values()], "numpy")
    out = []
    for k in range(4):
        params = random_params(rng, 3, "thesis")
        q, dq = rng.uniform(-np.pi, np.pi, 3), rng.uniform(-3, 3, 3)
        D, C, G, p11, p12, p22, den, den2, l1, l2 = f(*q, *dq, *[params[n] for n in names])
        D, C, G = np.array(D, float), np.array(C, float), np.array(G, float).ravel()
        ctrl = Controller(m.numeric(params), thesis_outputs(3), np.zeros((2, 4)))
        _, _, A, Lf2 = ctrl.lie(q, dq)
        out.append(dict(q=q, dq=dq, D=D, C=C, G=G, A=A, Lf2=Lf2, den=float(den),
                        den2=float(den2), LgLf={(0, 0): p11, (0, 1): p12, (1, 1): p22},
                        Lf2_printed={0: float(l1), 1: float(l2)}))
    return out


def is_zero(m, e):
    """e == 0 exactly: trig sums expanded, sin^2 replaced by 1 - cos^2 (small expressions)."""
    e = sp.expand(sp.expand_trig(sp.expand(e)))
    e = e.subs({sin(q) ** 2: 1 - cos(q) ** 2 for q in m.q})
    return sp.expand(e) == 0


def close(a, b):
    return np.allclose(a, b, rtol=RTOL, atol=RTOL * max(1.0, float(np.max(np.abs(b)))))


def test_the_package_decoupling_matrix_is_H_Dinv_B(m):
    """lie.LgLf on (2.109)-(2.110) with D^-1 B kept as unknown functions b_ij: the rows
    of b that the outputs (2.113) pick, [[b_31, b_32], [b_21, b_22]]."""
    xi, f, g, info = lie.biped_vector_fields(m)
    h = sp.Matrix([m.q[2] - sp.Symbol("q3ref"), m.q[1] - sp.Symbol("q2ref")])
    b = info["b"]
    assert lie.LgLf(h, f, g, xi) == sp.Matrix([[b[2, 0], b[2, 1]], [b[1, 0], b[1, 1]]])


def test_the_controllers_matrix_is_H_Dinv_B(points):
    B = np.array([[0, 0], [1, 0], [0, 1]], float)                       # (2.49)
    for p in points:
        assert close(p["A"], H @ np.linalg.solve(p["D"], B))
        assert close(p["Lf2"], -H @ np.linalg.solve(p["D"], p["C"] @ p["dq"] + p["G"]))


def test_den_is_64_det_D(points):
    for p in points:
        assert close(p["den"], 64 * np.linalg.det(p["D"]))


def test_den_is_64_det_D_exactly(m):
    det = m.D.det(method="berkowitz")
    assert is_zero(m, printed_den(m) - 64 * det)


@pytest.mark.parametrize("ij, eq", [((0, 0), "(5.1)"), ((0, 1), "(5.2)"), ((1, 1), "(5.3)")])
def test_printed_LgLf_entry(points, ij, eq):
    """(5.1)-(5.3) are the package's decoupling matrix times den(q), at the printed index."""
    for p in points:
        assert close(p["LgLf"][ij], p["A"][ij] * p["den"]), (eq, ij)


def test_51_and_53_are_one_expression(m, points):
    """The diagonal entries are equal, (D^-1)_32 = (D^-1)_23: (5.1) and (5.3) are the
    same expression, printed twice."""
    printed = printed_LgLf(m)
    assert sp.expand(printed[0, 0] - printed[1, 1]) == 0
    for p in points:
        assert close(p["A"][0, 0], p["A"][1, 1])


def test_the_matrix_is_not_symmetric_and_52_is_above_the_diagonal(points):
    """The thesis calls L_g L_f h* symmetric and says it prints the entries on and below
    the diagonal; the (2,1) entry is den (D^-1)_22, not the printed (5.2): (5.2), labelled
    (1,2), is the entry above the diagonal, den (D^-1)_33."""
    for p in points:
        Dinv = np.linalg.inv(p["D"])                  # numeric, at one state
        assert not close(p["A"][1, 0], p["A"][0, 1])
        assert close(p["A"][0, 1] * p["den"], Dinv[2, 2] * p["den"])
        assert close(p["A"][1, 0] * p["den"], Dinv[1, 1] * p["den"])
        assert not close(p["LgLf"][0, 1], p["A"][1, 0] * p["den"])


def test_the_unprinted_21_entry(m, points):
    """The entry the thesis never prints: (L_g L_f h*)_21 = den (D^-1)_22 = 64 (D11 D33 - D13^2),
    a cofactor of D (no inversion)."""
    D = m.D
    for p in points:
        assert close(p["A"][1, 0] * p["den"], 64 * (p["D"][0, 0] * p["D"][2, 2]
                                                   - p["D"][0, 2] ** 2))
    # and symbolically against the printed (5.1)-(5.3): each is 64 times a cofactor
    printed = printed_LgLf(m)
    cof_32 = -(D[0, 0] * D[1, 2] - D[0, 2] * D[1, 0])           # adj(D)_32 = (-1)^5 M_23
    cof_33 = D[0, 0] * D[1, 1] - D[0, 1] ** 2                    # adj(D)_33 = M_33
    assert is_zero(m, printed[0, 0] - 64 * cof_32)
    assert is_zero(m, printed[0, 1] - 64 * cof_33)


def test_the_Lf2_divisor_is_minus_2_den(m):
    """(5.7) is (-2) den(q) = -128 det D: L_f^2 h* has its own divisor."""
    assert sp.expand(printed_den_Lf2(m) + 2 * printed_den(m)) == 0


@pytest.mark.parametrize("i, eq", [(0, "(5.4)-(5.5)"), (1, "(5.6)")])
def test_printed_Lf2_entry(points, i, eq):
    """(5.4)-(5.5) and (5.6) are the package's L_f^2 h times the divisor (5.7)."""
    for p in points:
        assert close(p["Lf2_printed"][i], p["Lf2"][i] * p["den2"]), eq
        assert not close(p["Lf2_printed"][i], p["Lf2"][i] * p["den"]), eq
